"""Fuzzed scenarios: every example scenario (shrunk to a few bodies and a few recording
intervals), mutated at random leaves: keys removed and added, wrong types, NaN and inf, huge,
tiny, zero and negative numbers, empty and odd arrays; and its TOML text cut short or with a
byte flipped. Each mutant must give a valid scenario or a :class:`ScenarioError`; a valid one
small enough is run to its end into a result file and must finish or stop with a named error
(``ScenarioError``, ``ResultError``: a resource refused, a state turned non-finite), never
another exception (the CLI would print a traceback for it).

A seeded random mutation loop (hypothesis is not a dependency); the number of cases is
printed. A longer run: ``MICROSWIM_FUZZ_CASES=5000 MICROSWIM_FUZZ_SEED=1 pytest -s tests/test_fuzz_inputs.py``.
"""

from __future__ import annotations

import copy
import math
import os
import random
import tomllib
from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from microswim.base.toml import dumps_toml
from microswim.config import ScenarioError, scenario_from_dict, scenario_from_toml
from microswim.io import ResultError
from microswim.runner import estimate_resources, run_scenario

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"
FILES = sorted([*EXAMPLES.glob("*.toml"), *(EXAMPLES / "extensions").glob("*.toml")])
CASES = int(os.environ.get("MICROSWIM_FUZZ_CASES", "240"))
SEED = int(os.environ.get("MICROSWIM_FUZZ_SEED", "0"))
#: mutants at most this big are run (bodies, bacteria, steps)
RUN_BODIES, RUN_BACTERIA, RUN_STEPS = 40, 400, 400

NUMBERS = [math.nan, math.inf, -math.inf, 1e300, -1e300, 1e-300, 0, 0.0, -1, -1.5, 2**63, 2**70, 1e15, 7]
ODD = ["", "x", "random", True, None, [], [1], [[1, 2]], {}, {"k": 1}, "1e3", [math.nan, 0, 0], [1e300] * 3]


def _shrunk(path: Path) -> dict:
    """The example with at most 3 bodies per group and 3 recording intervals of at most 40 steps."""
    d = tomllib.loads(path.read_text())
    sim = d["simulation"]
    dt = float(sim.get("dt", 1e-3))
    ri = float(sim.get("record_interval", 0.1))
    if ri / dt > 40:
        ri = 40 * dt if "record_interval" in sim else ri
        sim["record_interval"] = ri
    sim["duration"] = 3 * float(sim["record_interval"] if "record_interval" in sim else ri)
    for kind in ("microswimmers", "free_bacteria"):
        for g in d.get(kind, []):
            g["count"] = min(int(g.get("count", 1)), 3)
            if isinstance(g.get("position"), list) and g["position"] and isinstance(g["position"][0], list):
                g["position"] = g["position"][: g["count"]]
    return d


def _leaves(node, prefix=()):
    """(path, value) of every key and list item below ``node``."""
    items = node.items() if isinstance(node, dict) else enumerate(node) if isinstance(node, list) else ()
    for k, v in items:
        yield prefix + (k,), v
        yield from _leaves(v, prefix + (k,))


def _mutate(d: dict, rng: random.Random) -> tuple[dict, str]:
    d = copy.deepcopy(d)
    leaves = list(_leaves(d))
    path, value = rng.choice(leaves)
    parent = d
    for k in path[:-1]:
        parent = parent[k]
    last = path[-1]
    op = rng.choice(["number", "number", "number", "odd", "remove", "add", "scale"])
    if op == "remove" and isinstance(parent, dict):
        del parent[last]
    elif op == "add" and isinstance(parent, dict):
        parent[rng.choice(["extra", "Radius", "dt ", "units", "um"])] = rng.choice(NUMBERS + ODD)
    elif op == "scale" and isinstance(value, (int, float)) and not isinstance(value, bool):
        parent[last] = (
            type(value)(value * rng.choice([-1, 1e6, 1e-6, 1e150]))
            if isinstance(value, float)
            else value * rng.choice([-1, 0, 10**6])
        )
    elif op == "odd":
        parent[last] = rng.choice(ODD)
    else:
        parent[last] = rng.choice(NUMBERS)
    return d, f"{op} at {'.'.join(map(str, path))}"


def _text_mutant(d: dict, rng: random.Random) -> str:
    text = dumps_toml(d).encode()
    if rng.random() < 0.5:
        return text[: rng.randrange(len(text))].decode("utf-8", "replace")
    b = bytearray(text)
    i = rng.randrange(len(b))
    b[i] ^= 1 << rng.randrange(8)
    return b.decode("utf-8", "replace")


def test_fuzzed_scenarios_give_a_scenario_or_a_named_error(tmp_path):
    rng = random.Random(SEED)
    bases = {p.name: _shrunk(p) for p in FILES}
    for name, d in bases.items():  # the shrunk examples themselves are valid
        scenario_from_dict(d, source=name, base=EXAMPLES)
    counts = {"cases": 0, "refused": 0, "valid": 0, "ran": 0, "run_refused": 0}
    for case in range(CASES):
        name = rng.choice(sorted(bases))
        if case % 8 == 7:
            what = "text"
            try:
                scenario_from_toml(_text_mutant(bases[name], rng), source=name, base=EXAMPLES)
            except ScenarioError:
                pass
            counts["cases"] += 1
            continue
        d, what = _mutate(bases[name], rng)
        counts["cases"] += 1
        try:
            sc = scenario_from_dict(d, source=name, base=EXAMPLES)
        except ScenarioError as e:
            assert str(e).startswith("invalid scenario"), (name, what, e)
            counts["refused"] += 1
            continue
        except Exception as e:  # noqa: BLE001 - the point of the test
            pytest.fail(f"{name}, {what}: {type(e).__name__}: {e}")
        counts["valid"] += 1
        try:
            res = estimate_resources(sc)
        except Exception as e:  # noqa: BLE001
            pytest.fail(f"{name}, {what}: estimate_resources: {type(e).__name__}: {e}")
        steps = sc.simulation.duration / sc.simulation.dt
        if res.bodies > RUN_BODIES or res.bacteria > RUN_BACTERIA or steps > RUN_STEPS:
            continue
        try:
            run_scenario(sc, tmp_path / f"{case}.nc", progress=False, threads=1)
            counts["ran"] += 1
        except (ScenarioError, ResultError):
            counts["run_refused"] += 1
        except Exception as e:  # noqa: BLE001
            pytest.fail(f"{name}, {what}: the run raised {type(e).__name__}: {e}")
        (tmp_path / f"{case}.nc").unlink(missing_ok=True)
    print(f"fuzzed scenarios (seed {SEED}): {counts}")
    assert counts["cases"] == CASES and counts["refused"] > 0 and counts["ran"] > 0


#: the other input files: loader and the one error each may raise (sweeps, the design study,
#: calibrations, observation tables)
FILE_CASES = int(os.environ.get("MICROSWIM_FUZZ_FILE_CASES", "160"))


def _file_loaders():
    from microswim.calibration import CalibrationError, calibration_from_dict
    from microswim.observation import ObservationError, observation_from_dict
    from microswim.sweep.errors import SweepError
    from microswim.sweep.optimize import study_from_dict
    from microswim.sweep.spec import sweep_from_dict

    out = {}
    for p in sorted((EXAMPLES / "sweeps").glob("*.toml")):
        d = tomllib.loads(p.read_text())
        load = study_from_dict if "objective" in d or "search" in d else sweep_from_dict
        out[p.name] = (d, lambda d, p=p, load=load: load(d, source=p.name, folder=p.parent), SweepError)
    for p in sorted((EXAMPLES / "calibration").glob("*.toml")):
        d = tomllib.loads(p.read_text())
        out[p.name] = (d, lambda d, p=p: calibration_from_dict(d, source=p.name, folder=p.parent), CalibrationError)
    p = EXAMPLES / "observation" / "holographic_view.toml"
    d = tomllib.loads(p.read_text())
    out[p.name] = (d, lambda d, p=p: observation_from_dict(d.get("observation", d), p.name), ObservationError)
    return out


def test_fuzzed_sweep_calibration_and_observation_files_give_a_named_error(monkeypatch):
    """Every example sweep, design study, calibration and observation file, mutated as the scenarios
    are above (and as TOML text cut short or bit-flipped, every 8th case): each mutant validates or
    raises its loader's named error (SweepError, CalibrationError, ObservationError), never another
    exception. A calibration's pilot simulation (population sizing) is skipped: it is a run, fuzzed
    through the scenarios above."""
    import microswim.calibration.spec as cal_spec

    monkeypatch.setattr(cal_spec, "_size_population", lambda spec, base, *a, **k: (base, None))
    rng = random.Random(SEED + 1)
    files = _file_loaders()
    counts = {"cases": 0, "refused": 0, "valid": 0}
    for case in range(FILE_CASES):
        name = rng.choice(sorted(files))
        d, load, error = files[name]
        if case % 8 == 7:
            what = "text"
            try:
                mutant = tomllib.loads(_text_mutant(d, rng))
            except tomllib.TOMLDecodeError:
                counts["cases"] += 1
                counts["refused"] += 1  # the loaders' TOML reader names this error (read_toml)
                continue
        else:
            mutant, what = _mutate(d, rng)
        counts["cases"] += 1
        try:
            load(mutant)
            counts["valid"] += 1
        except error as e:
            assert str(e).strip(), (name, what)
            counts["refused"] += 1
        except Exception as e:  # noqa: BLE001 - the point of the test
            pytest.fail(f"{name}, {what}: {type(e).__name__}: {e}")
    print(f"fuzzed sweep, calibration and observation files (seed {SEED + 1}): {counts}")
    assert counts["cases"] == FILE_CASES and counts["refused"] > 0 and counts["valid"] > 0


#: examples hypothesis draws per run of the property test (derandomized: the same cases every run)
HYPOTHESIS_CASES = int(os.environ.get("MICROSWIM_FUZZ_HYPOTHESIS", "120"))


def _every_file():
    """name -> (dict, loader, named error) for every example scenario (shrunk), sweep, study,
    calibration and observation file."""
    files = dict(_file_loaders())
    for p in FILES:
        files[p.name] = (_shrunk(p), lambda d, p=p: scenario_from_dict(d, source=p.name, base=EXAMPLES), ScenarioError)
    return files


EVERY_FILE = _every_file()


@settings(
    max_examples=HYPOTHESIS_CASES,
    deadline=None,
    derandomize=True,
    database=None,
    suppress_health_check=[HealthCheck.too_slow],
)
@given(name=st.sampled_from(sorted(EVERY_FILE)), rnd=st.randoms(use_true_random=False), steps=st.integers(1, 3))
def test_property_mutated_files_validate_or_name_their_error(name, rnd, steps):
    """Property (hypothesis): any file of examples/, mutated at 1-3 random leaves (keys removed and
    added, wrong types, NaN, inf, huge, tiny and negative numbers, odd values), validates or raises its
    loader's named error, never another exception; hypothesis shrinks a failure to its smallest case.
    The random choices come from hypothesis (``st.randoms``), so a failing case is reproducible and
    minimal. A calibration's pilot simulation is skipped (the runs are fuzzed above)."""
    import microswim.calibration.spec as cal_spec

    d, load, error = EVERY_FILE[name]
    what = []
    for _ in range(steps):
        d, w = _mutate(d, rnd)
        what.append(w)
    with pytest.MonkeyPatch.context() as mp:
        mp.setattr(cal_spec, "_size_population", lambda spec, base, *a, **k: (base, None))
        try:
            load(d)
        except error as e:
            assert str(e).strip(), (name, what)
        except Exception as e:  # noqa: BLE001 - the point of the test
            pytest.fail(f"{name}, {'; '.join(what)}: {type(e).__name__}: {e}")
