"""Options once: each physical option is one registered unit (model/option.py), composed into the kernels.

The registry, the places of the templates, the composed source, the reference's places, and the
checkpoint's arrays derived from the records' declarations."""

import numpy as np
import pytest
from conftest import scenario

from microswim.engine import compose, init
from microswim.engine.options import OPTIONS, active, checkpointed_arrays
from microswim.model.option import checkpointed, variables

# the places the reference calls (engine/reference.py), per kernel
NUMPY_PLACES = {"swimmer": {"wobble", "frames", "load", "mobility", "velocity", "kick"}, "free": {"move"}}


def test_every_option_is_a_complete_unit():
    names = [opt.name for opt in OPTIONS]
    assert len(set(names)) == len(names)
    for opt in OPTIONS:
        assert opt.summary and variables(opt.record), opt.name  # declared arrays with units
        for kind in ("swimmer", "free"):
            code = getattr(opt, kind)
            if code is None:
                continue
            assert set(code.places) <= set(compose.places(kind)), (opt.name, kind)
            # per-step code in both backends: every place with kernel code that the reference has
            steps = set(code.places) & NUMPY_PLACES[kind]
            assert steps <= set(opt.numpy), (opt.name, kind, steps - set(opt.numpy))


def test_with_every_option_off_the_template_itself_runs():
    params, st = init(scenario(microswimmers=[{"count": 3}], free_bacteria=[{"count": 5}]))
    assert active("swimmer", params, st) == () and active("free", params, st) == ()
    from microswim.engine import kernels

    assert compose.kernel("swimmer", (), parallel=True) is kernels.advance_swimmers
    assert compose.kernel("free", (), parallel=False) is kernels.advance_free_serial


def test_the_composed_source_holds_each_options_code_at_its_places():
    for opt in OPTIONS:
        for kind in ("swimmer", "free"):
            code = getattr(opt, kind)
            if code is None:
                continue
            src = compose.source(kind, (opt,), "k")
            assert src.startswith("def k(")
            assert f"# option {opt.name}" in src
            for text in code.places.values():
                first = text.strip().splitlines()[0].strip()
                assert first in src, (opt.name, first)
            assert "@njit" not in src
    # a place that does not exist is refused, naming the known ones
    from dataclasses import replace

    bad = replace(OPTIONS[0], swimmer=replace(OPTIONS[0].swimmer, places={"nowhere": "x = 1"}))
    with pytest.raises(ValueError, match="no place"):
        compose.source("swimmer", (bad,), "k")


def test_the_checkpoint_follows_the_declarations():
    sc = scenario(
        microswimmers=[{"count": 2, "bacteria": 3, "propulsion": {"oscillation_correlation_time": 0.05}}],
        free_bacteria=[{"count": 4}],
    )
    _, st = init(sc)
    keys = {key: optional for key, _, optional in checkpointed_arrays(st)}
    for name in checkpointed(type(st.swimmers)):
        assert f"Swimmers_{name}" in keys
    assert {"FreeCells_pos", "FreeCells_m", "Swimmers_osc"} <= set(keys)
    assert "Swimmers_radius" not in keys and "Swimmers_start" not in keys  # constants are not checkpointed
    assert keys["Swimmers_e"] and not keys["Swimmers_pos"]  # frames: optional while nothing moves them
    soft = scenario(microswimmers=[{"count": 2, "propulsion": {"flagella": "soft", "bundle_length": 3.0}}])
    keys = {key: optional for key, _, optional in checkpointed_arrays(init(soft)[1])}
    assert not keys["Swimmers_e"]  # soft flagella move the frames: every checkpoint holds them


def test_an_option_that_moves_frames_decides_from_its_record_alone():
    """checkpointed_arrays has no Params: a moves_frames option's active() reads only its record."""
    sc = scenario(
        microswimmers=[
            {"count": 2, "propulsion": {"flagella": "soft", "bundle_length": 3.0, "tumble_swivel_diffusion": 5.0}}
        ]
    )
    params, st = init(sc)
    movers = [opt for opt in OPTIONS if opt.moves_frames]
    assert movers
    for opt in movers:
        rec = st.options[opt.name]
        assert opt.swimmer.active(None, rec) == opt.swimmer.active(params, rec) is True


def test_state_records_are_built_by_name_and_copied_whole():
    _, st = init(scenario(microswimmers=[{"count": 2, "propulsion": {"oscillation_correlation_time": 0.05}}]))
    c = st.copy()
    for rec, other in ((st.swimmers, c.swimmers), *((st.options[k], c.options[k]) for k in st.options)):
        for a, b in zip(rec, other):
            assert (a is not b or not isinstance(a, np.ndarray)) and np.array_equal(a, b)  # arrays copied
    with pytest.raises(TypeError):
        type(st.swimmers)(st.swimmers.pos)  # a missing field is an error, not a silent shift
