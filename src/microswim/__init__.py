"""microswim: bacteria-driven microswimmers and chemotactic E. coli (Zhuang, Park, Sitti 2017).

The public API, for ``import microswim as ms``::

    sc = ms.load_scenario("examples/helical_swimmer.toml")   # a validated Scenario
    ds = ms.simulate(sc)                                     # the result in memory (xarray.Dataset)
    ms.run(sc, "out/run.nc")                                 # or written to a result file
    with ms.open_result("out/run.nc") as ds:
        tracks = ms.tracks_table(ds)                         # particle, frame, t, x, y, z (um, s)
    summary = ms.analyze(tracks, what="msd,helix", plots_on=False)

The packages under it: :mod:`microswim.model` (the physics), :mod:`microswim.engine` (the time
stepper and its two backends), :mod:`microswim.io` (result files), :mod:`microswim.analysis`,
:mod:`microswim.observation` (what a microscope sees of a run),
:mod:`microswim.studies` (the paper's figures), :mod:`microswim.sweep` (sweeps and design
optimisation), :mod:`microswim.calibration` (fitting the model to measured swimmers);
``docs/architecture.md`` says what each owns.
"""

from __future__ import annotations

from importlib import import_module
from importlib.metadata import PackageNotFoundError, version

try:
    __version__ = version("microswim")
except PackageNotFoundError:  # pragma: no cover - running from a source tree
    __version__ = "0.0.0+unknown"

#: public name -> "module:attribute". Imported on first use (PEP 562), because importing them all
#: costs 1.1 s (the analysis package: SciPy, pandas, matplotlib) against 0.07 s for the package
#: alone (measured, ``python -X importtime``), and every ``microswim`` command starts here.
_API = {
    "Scenario": "microswim.config:Scenario",
    "ScenarioError": "microswim.config:ScenarioError",
    "load_scenario": "microswim.config:load_scenario",
    "scenario_from_dict": "microswim.config:scenario_from_dict",
    "simulate": "microswim.runner:simulate",
    "run": "microswim.runner:run_scenario",
    "resume": "microswim.runner:resume_run",
    "open_result": "microswim.io:open_result",
    "ResultError": "microswim.io:ResultError",
    "tracks_table": "microswim.io:tracks_table",
    "export_tracks": "microswim.io:export_tracks",
    "analyze": "microswim.analysis:analyze",
    "observe": "microswim.observation:observe",
    "load_observation": "microswim.observation:load_observation",
}

__all__ = ["__version__", *_API]


def __getattr__(name: str):
    try:
        module, attr = _API[name].split(":")
    except KeyError:
        raise AttributeError(f"module 'microswim' has no attribute {name!r}") from None
    value = getattr(import_module(module), attr)
    globals()[name] = value
    return value


def __dir__():
    return sorted(set(globals()) | set(_API))
