"""A calibration's posterior, used for predictions: ``--posterior DIR`` of ``microswim sweep`` and
``microswim reproduce`` (and the weighted quantiles of ``microswim calibrate``'s summary).

It sits above ``analysis`` and below ``sweep``, ``calibration`` and ``studies``, which all use it;
it imports none of them (``tests/test_import_graph.py`` holds the floors).

- :mod:`.particles`: reading: :class:`~.particles.Posterior` (weighted particles over dotted
  scenario paths), :func:`~.particles.load_posterior` (a calibration folder, its ``abc.db`` or a
  ``posterior.parquet``), :func:`~.particles.posterior_from_arrays`, :data:`~.particles.META_COLUMNS`,
  :class:`~.particles.PosteriorError` (every reason a posterior or a point named on the command
  line cannot be used, a ``ValueError`` meant for the user), :func:`~.particles.weighted_quantile`
  and :func:`~.particles.quiet_pyabc`;
- :mod:`.draws`: drawing by weight (:func:`~.draws.draw_particles`, :func:`~.draws.check_draws`)
  and the plan of a run over the draws and the posterior median, with the seeds of each
  (:func:`~.draws.draw_plan`, :data:`~.draws.DRAW_KEY`, :data:`~.draws.MEDIAN_KEY`), the defaults
  :data:`~.draws.DEFAULT_DRAWS` and :data:`~.draws.DEFAULT_REPLICATES`;
- :mod:`.bands`: paired draws as pure functions of a results table: the band over draws, the noise
  at the median set apart from the parameters' spread, paired differences
  (:func:`~.bands.predictive_summary`, :func:`~.bands.paired_difference`, :func:`~.bands.pairs_table`,
  ...), and a band drawn on a plot (:func:`~.bands.draw_band`, :func:`~.bands.band_note`);
- :mod:`.report`: the report's parts: design points named on the command line
  (:func:`~.report.select_point`, :func:`~.report.select_pair`, :func:`~.report.point_label`) and
  Markdown rows of the tables (:func:`~.report.summary_rows`, :func:`~.report.pair_rows`,
  :func:`~.report.p_matrix_rows`, :data:`~.report.READING`);
- :mod:`.options`: the click options ``--posterior``, ``--draws``, ``--allow-repeats`` of both
  commands (not imported here).

What is a sweep's (its points over the draws, ``POSTERIOR.md``) is in :mod:`microswim.sweep.posterior`;
what is a reproduction's (a draw as a preset, ``REPORT.md``) in :mod:`microswim.studies.posterior`.
"""

from .bands import (
    BAND,
    MAX_PAIR_POINTS,
    NOISE_Z,
    band,
    band_note,
    design_points,
    draw_band,
    draws_matrix,
    noise_split,
    paired_difference,
    pairs_table,
    predictive_summary,
)
from .draws import DEFAULT_DRAWS, DEFAULT_REPLICATES, DRAW_KEY, MEDIAN_KEY, check_draws, draw_particles, draw_plan
from .particles import (
    META_COLUMNS,
    Posterior,
    PosteriorError,
    load_posterior,
    posterior_from_arrays,
    quiet_pyabc,
    weighted_quantile,
)
from .report import READING, p_matrix_rows, pair_rows, point_label, select_pair, select_point, summary_rows

__all__ = [
    "BAND",
    "DEFAULT_DRAWS",
    "DEFAULT_REPLICATES",
    "DRAW_KEY",
    "MAX_PAIR_POINTS",
    "MEDIAN_KEY",
    "META_COLUMNS",
    "NOISE_Z",
    "READING",
    "Posterior",
    "PosteriorError",
    "band",
    "band_note",
    "check_draws",
    "design_points",
    "draw_band",
    "draw_particles",
    "draw_plan",
    "draws_matrix",
    "load_posterior",
    "noise_split",
    "p_matrix_rows",
    "pair_rows",
    "paired_difference",
    "pairs_table",
    "point_label",
    "posterior_from_arrays",
    "predictive_summary",
    "quiet_pyabc",
    "select_pair",
    "select_point",
    "summary_rows",
    "weighted_quantile",
]
