"""Progress of long work: a bar on a terminal, a line now and then in a log.

:func:`progress_bar` gives a ``tqdm`` bar where the output is a terminal. Where it is not (a log
file, a pipe, a batch system's output), a bar's carriage-returned updates would be hundreds of
lines of redrawn bars; there :class:`LogProgress` writes one plain line each
:data:`LOG_EVERY_PERCENT` percent of the work or :data:`LOG_EVERY_S` seconds, whichever comes
first, and one at the end.
"""

from __future__ import annotations

import sys
import time
from typing import Any, TextIO

from tqdm import tqdm  # the text bar: tqdm.auto warns in Jupyter without ipywidgets

__all__ = ["LOG_EVERY_PERCENT", "LOG_EVERY_S", "LogProgress", "progress_bar"]

#: a log line at least every this much of the work, percent
LOG_EVERY_PERCENT = 5.0
#: and at least every this many seconds, s (work of unknown size: only this)
LOG_EVERY_S = 30.0


class LogProgress(tqdm):
    """A ``tqdm`` that writes whole lines (no carriage returns): one when the work has advanced by
    :data:`LOG_EVERY_PERCENT` percent or :data:`LOG_EVERY_S` seconds have passed since the last
    line, and one when it is closed. Its lines are tqdm's own text for the state (the bar's
    ``bar_format``, with an ASCII bar)."""

    def __init__(self, *args: Any, **kwargs: Any) -> None:
        self._next_n: float = 0.0
        self._last_line_t = -float("inf")
        kwargs.setdefault("ascii", True)
        kwargs["mininterval"] = 0.0  # every update reaches display(), which decides
        kwargs["dynamic_ncols"] = False
        kwargs.setdefault("ncols", 100)
        super().__init__(*args, **kwargs)

    def display(self, msg: str | None = None, pos: int | None = None) -> bool:
        if msg == "":  # tqdm clearing a bar that is not left: a log keeps its lines
            return True
        closing = self.disable  # close() sets it before its last display
        now = time.monotonic()
        due = now - self._last_line_t >= LOG_EVERY_S
        if self.total:
            due = due or self.n >= self._next_n
        if not (due or closing):
            return True
        self._last_line_t = now
        if self.total:
            step = self.total * LOG_EVERY_PERCENT / 100.0
            self._next_n = (self.n // step + 1) * step
        # close() writes the newline of its last line itself
        self.fp.write(self.__str__() + ("" if closing else "\n"))
        self.fp.flush()
        return True


def progress_bar(*, file: TextIO | None = None, interactive: bool | None = None, **kwargs: Any) -> tqdm:
    """A progress bar over some work: ``tqdm(**kwargs)`` where ``file`` (default: standard error)
    is a terminal, else a :class:`LogProgress` (``interactive`` forces one or the other).
    ``kwargs`` are tqdm's (``total``, ``initial``, ``unit``, ``desc``, ``disable``, ...)."""
    file = sys.stderr if file is None else file
    if interactive is None:
        isatty = getattr(file, "isatty", None)
        interactive = bool(isatty and isatty())
    return (tqdm if interactive else LogProgress)(file=file, **kwargs)
