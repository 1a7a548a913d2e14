"""Scenario files: frozen, validated models of everything a run needs.

A scenario is a TOML file. Every number of the model is a field here, with the paper's value
(Zhuang, Park, Sitti 2017; see MODEL.md) as its default, and its unit in the field's
description. Unknown keys are errors, so a typo is never silently ignored.

Units: um, s, pN, mM (ligand), uM (CheY-P), degrees where a name ends in ``_deg``.

Use :func:`load_scenario` for a file and :func:`scenario_from_dict` for a dict; both raise
:class:`ScenarioError`, whose message names each bad field, says what is wrong and what is
allowed.

The records are split by topic, one module each: :mod:`.simulation` (time step, duration, seed,
records; the fluid), :mod:`.biology` (the pathway, propulsion, microswimmers, free bacteria),
:mod:`.environment` (the chemical field, box, walls, magnetic field), :mod:`.scenario` (the whole
scenario and loading it), :mod:`.points` (a scenario with fields set by dotted paths, as sweeps,
studies and calibrations make them) and :mod:`.common` (the base record and small validators).
Import them from here, ``microswim.config``: that is the public path.
"""

from .biology import (
    CellShape,
    FreeBacteria,
    InitialMotor,
    Microswimmers,
    Pathway,
    PositionSpec,
    Propulsion,
    StartRegion,
    Strain,
)
from .common import AXES, ScenarioError, Vec3
from .environment import (
    FACES,
    Box,
    DiffusingSourceField,
    Direction,
    Environment,
    ExponentialField,
    GaussianField,
    GridField,
    LigandField,
    LinearField,
    MagneticField,
    RampField,
    StepField,
    UniformField,
    Wall,
    Walls,
)
from .points import point_scenario, resolve_base
from .scenario import Scenario, as_scenario, load_scenario, scenario_from_dict, scenario_from_toml
from .simulation import MATERIALS, MAX_STEPS, Fluid, Material, RecordName, Simulation

__all__ = [
    "as_scenario",
    "point_scenario",
    "resolve_base",
    "Vec3",
    "ScenarioError",
    "AXES",
    "RecordName",
    "MAX_STEPS",
    "Simulation",
    "Fluid",
    "MATERIALS",
    "Material",
    "Pathway",
    "InitialMotor",
    "Strain",
    "Propulsion",
    "StartRegion",
    "PositionSpec",
    "CellShape",
    "Microswimmers",
    "FreeBacteria",
    "Direction",
    "UniformField",
    "LinearField",
    "ExponentialField",
    "GaussianField",
    "StepField",
    "RampField",
    "GridField",
    "DiffusingSourceField",
    "LigandField",
    "Wall",
    "FACES",
    "Walls",
    "Box",
    "MagneticField",
    "Environment",
    "Scenario",
    "scenario_from_dict",
    "load_scenario",
    "scenario_from_toml",
]
