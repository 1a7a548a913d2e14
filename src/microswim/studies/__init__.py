"""Reproductions of every figure of Zhuang, Park and Sitti, "Propulsion and Chemotaxis in
Bacteria-Driven Microswimmers", Adv. Sci. 2017, 4, 1700109 (``microswim reproduce``).

One short module per figure (:mod:`.fig2` ... :mod:`.figs4`), each with ``NAME``, ``TITLE``,
``KEYS`` (the summary's headline numbers), ``run(ctx) -> numbers`` (simulate over the public
API, analyse with :mod:`microswim.analysis`, draw ``figure.png``) and
``report(summary) -> (rows, notes)``; :mod:`.common` holds the shared scenarios and pool,
:mod:`.runner` runs figures, :mod:`.report` writes REPORT.md, :mod:`.cli` is the command.
"""

from .runner import FIGURES, reproduce

__all__ = ["FIGURES", "reproduce"]
