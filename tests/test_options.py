"""Options once: each physical option is one registered unit (model/option.py), composed into the kernels.

The registry; the places the templates declare (engine/kernels.py) against the templates' source and
against the docs' table; the composer's inlining of an option's functions, its prefixes and its named
errors; the digest of the sources a composed kernel compiles from; the reference's hooks; the
checkpoint's arrays derived from the records' declarations."""

import ast
import importlib.util
import inspect
import re
import sys
import textwrap
from dataclasses import replace
from pathlib import Path
from typing import NamedTuple

import numpy as np
import pytest
from conftest import scenario

from microswim.engine import compose, init, kernels
from microswim.engine.options import OPTIONS, active, checkpointed_arrays
from microswim.model import cluster_mobility, sedimentation
from microswim.model.option import KernelCode, Option, checkpointed, var, variables

ROOT = Path(__file__).resolve().parents[1]
# the places the reference calls (engine/reference.py), per kernel
NUMPY_PLACES = {"swimmer": {"wobble", "frames", "load", "mobility", "velocity", "kick"}, "free": {"move"}}


def test_every_option_is_a_complete_unit():
    names = [opt.name for opt in OPTIONS]
    assert len(set(names)) == len(names)
    assert len({opt.names_prefix for opt in OPTIONS}) == len(OPTIONS)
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
        for place, hook in opt.numpy.items():  # one step record and the option's record
            assert list(inspect.signature(hook).parameters) == ["step", "rec"], (opt.name, place)


def test_with_every_option_off_the_template_itself_runs():
    params, st = init(scenario(microswimmers=[{"count": 3}], free_bacteria=[{"count": 5}]))
    assert active("swimmer", params, st) == () and active("free", params, st) == ()
    assert compose.kernel("swimmer", (), parallel=True) is kernels.advance_swimmers
    assert compose.kernel("free", (), parallel=False) is kernels.advance_free_serial


# ------------------------------------------------------------------------------------- the declarations


def _bound_lines(kind: str) -> dict[str, int]:
    """The first line (of the template's source) at which each name is bound."""
    fn = ast.parse(textwrap.dedent(compose._template_source(kind))).body[0]
    first = {a.arg: fn.lineno for a in fn.args.args}
    for n in ast.walk(fn):
        if isinstance(n, ast.Name) and isinstance(n.ctx, ast.Store):
            first[n.id] = min(first.get(n.id, n.lineno), n.lineno)
    return first


@pytest.mark.parametrize("kind", ["swimmer", "free"])
def test_the_declared_places_are_the_templates(kind):
    """Each declared place is a ``# @option:`` line of the template, in its order, and every name it
    offers is bound there before the place (or is one of the kernels' module constants)."""
    kp = compose.PLACES[kind]
    assert compose.places(kind) == tuple(p.name for p in kp.places)
    src = textwrap.dedent(compose._template_source(kind)).splitlines()
    line_of = {m: i + 1 for i, text in enumerate(src) for m in re.findall(r"# @option: (\w+)", text)}
    bound = _bound_lines(kind)
    levels = [level for level, _ in kp.levels]
    for place in kp.places:
        assert place.level in levels, place
        for name in kp.readable(place):
            if name.isupper() and hasattr(kernels, name):  # a row constant of the work arrays
                continue
            assert bound.get(name, 10**9) < line_of[place.name], (kind, place.name, name)


def test_the_docs_table_of_places_is_generated_from_the_declarations():
    text = (ROOT / "docs" / "architecture.md").read_text()
    m = re.search(r"<!-- places: begin.*?-->\n(.*?)<!-- places: end -->", text, re.S)
    assert m, "docs/architecture.md: no <!-- places: begin --> ... <!-- places: end --> block"
    assert m[1] == compose.places_markdown(), (
        "docs/architecture.md's table of places differs from engine/kernels.py's declarations; put there:\n"
        + compose.places_markdown()
    )
    registered = re.search(r"<!-- options: begin.*?-->\n(.*?)<!-- options: end -->", text, re.S)
    assert registered and registered[1] == compose.options_markdown(OPTIONS)


# ---------------------------------------------------------------------------------------------- inlining


def test_the_composed_source_holds_each_options_code_at_its_places():
    for opt in OPTIONS:
        for kind in ("swimmer", "free"):
            code = getattr(opt, kind)
            if code is None:
                continue
            composed = compose.compose(kind, (opt,), "k")
            src = composed.source
            assert src.startswith("def k(") and "@njit" not in src
            lines = [line.strip() for line in src.splitlines()]
            for place, fn in code.places.items():
                at = lines.index(f"# option {opt.name}: {fn.__module__}.{fn.__qualname__}")
                body = [line.strip() for line in composed.parts[opt.name, place].text.splitlines()]
                assert lines[at + 1 : at + 1 + len(body)] == body, (opt.name, place)
                assert f"# @option: {place}" not in lines  # the place's line gave way to the code
                # the place's comment line sits where the template has it: before the next place's
                later = [p.name for p in compose.PLACES[kind].places]
                for nxt in later[later.index(place) + 1 :]:
                    if f"# @option: {nxt}" in lines:
                        assert at < lines.index(f"# @option: {nxt}"), (opt.name, place, nxt)


def test_the_options_names_are_prefixed_and_the_kernels_are_not():
    src = compose.source("swimmer", (sedimentation.OPTION,), "k")
    assert "sed_weight = opts[0].weight  # option sedimentation: its record's fields" in src
    assert "Flx, Fly, Flz = Flx + sed_weight[s, 0], Fly + sed_weight[s, 1], Flz + sed_weight[s, 2]" in src
    src = compose.source("swimmer", (cluster_mobility.OPTION,), "k")
    assert "clu_M[s, clu_i6, 0] * clu_bfx" in src and "clu_cu6 = np.empty(6)" in src  # fields, own names
    assert "vx, vy, vz = quat_rotate(qw, qx, qy, qz, clu_cu6[0]" in src  # the kernel's names as they are


def test_an_options_kernel_function_is_a_function():
    """Inlined at its place, or called: the same code (here in plain Python)."""
    w = np.array([[1.0, 2.0, 3.0], [4.0, 5.0, 6.0]])
    assert sedimentation._kernel_load(1, w, 0.5, 0.0, 0.0) == (4.5, 5.0, 6.0)


class _Rec(NamedTuple):
    weight: var("(S, 3)", "pN", "a test field")


def _option(tmp_path, body: str, place: str = "load", kind: str = "swimmer", record=_Rec, **kw) -> Option:
    """An option whose code at ``place`` is the functions of ``body`` (a module of its own; the last
    function is the place's, and ``name_at_place`` functions go to other places)."""
    path = tmp_path / f"opt_{abs(hash(body))}.py"
    path.write_text("import numpy as np\n\n" + textwrap.dedent(body))
    spec = importlib.util.spec_from_file_location(path.stem, path)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    fns = {name[len("at_") :]: fn for name, fn in vars(mod).items() if name.startswith("at_")}
    places = fns or {place: [fn for fn in vars(mod).values() if inspect.isfunction(fn)][-1]}
    code = KernelCode(places=places, active=lambda params, rec: True)
    return Option(name="test", summary="a test", record=record, build=None, **{kind: code}, **kw)


ERRORS = [
    # a place the kernel does not have
    ("def f(s):\n    pass\n", "nowhere", compose.UnknownPlaceError, "no place"),
    # an argument the place does not offer (the bead index at a block), or no name at all
    ("def f(s):\n    pass\n", "block", compose.UnknownNameError, "argument 's' is none of"),
    ("def f(nothing):\n    pass\n", "load", compose.UnknownNameError, "argument 'nothing'"),
    # a kernel name read without taking it as an argument
    ("s = 0\n\n\ndef f(Flx):\n    Flx = Flx + s\n    return Flx\n", "load", compose.UnknownNameError, "reads 's'"),
    # a global the module does not have
    ("def f(Flx):\n    Flx = Flx + missing\n    return Flx\n", "load", compose.UnknownNameError, "no global"),
    # a global that would mean the kernel's local there
    ("q = 1.0\n\n\ndef f(Flx):\n    Flx = Flx + q\n    return Flx\n", "load", compose.NameClashError, "also a name"),
    # a global of the kernels' name that is another object
    (
        "def cross(a):\n    return a\n\n\ndef f(Flx):\n    Flx = cross(Flx)\n    return Flx\n",
        "load",
        compose.NameClashError,
        "another object",
    ),
    # an own name that is a field's name (it would overwrite the field's binding)
    ("def f(s):\n    weight = 1.0\n", "load", compose.NameClashError, "record's field"),
    # assigning a kernel name the place lets it read only, and one it may write but does not return
    ("def f(s, Flx):\n    Flx = 1.0\n    return Flx\n", "mobility", compose.PlaceWriteError, "does not let it write"),
    ("def f(Flx):\n    Flx = Flx + 1.0\n", "load", compose.PlaceWriteError, "without returning it"),
    # writing into a kernel array the place does not let it write
    ("def f(s, pos):\n    pos[s, 0] = 0.0\n", "load", compose.PlaceWriteError, "writes into 'pos'"),
    # forms the composer does not inline
    ("def f(s, Flx=0.0):\n    return Flx\n", "load", compose.OptionFormError, "plain names"),
    ("def f(s):\n    if s:\n        return\n", "load", compose.OptionFormError, "returns before its end"),
    ("def f(s):\n    g = lambda x: x\n", "load", compose.OptionFormError, "lambda"),
    ("def f(Flx):\n    return Flx + 1.0\n", "load", compose.OptionFormError, "allowed: names"),
]


@pytest.mark.parametrize("body, place, error, message", ERRORS)
def test_the_composer_refuses_with_named_errors(tmp_path, body, place, error, message):
    opt = _option(tmp_path, body, place)
    with pytest.raises(error, match=re.escape(message)):
        compose.source("swimmer", (opt,), "k")
    assert issubclass(error, compose.OptionCodeError) and issubclass(error, ValueError)


def test_a_name_is_handed_on_to_later_places_only(tmp_path):
    later = "def at_step(t0):\n    x = t0\n    return x\n\n\ndef at_load(Flx, x):\n    Flx = Flx + x\n    return Flx\n"
    src = compose.source("swimmer", (_option(tmp_path, later),), "k")
    assert "test_x = t0" in src and "Flx = Flx + test_x" in src
    earlier = "def at_load(x):\n    pass\n\n\ndef at_writeback(b0):\n    x = b0\n    return x\n"
    with pytest.raises(compose.UnknownNameError, match="argument 'x'"):
        compose.source("swimmer", (_option(tmp_path, earlier),), "k")


def test_an_argument_of_two_meanings_and_two_options_of_one_prefix_are_clashes(tmp_path):
    class Odd(NamedTuple):
        s: var("(S,)", "1", "a field named as the bead index")

    with pytest.raises(compose.NameClashError, match="argument 's' is both"):
        compose.source("swimmer", (_option(tmp_path, "def f(s):\n    pass\n", record=Odd),), "k")
    a = _option(tmp_path, "def f(s, weight):\n    pass\n", prefix="p")
    with pytest.raises(compose.NameClashError, match="one prefix 'p'"):
        compose.source("swimmer", (a, replace(a, name="other")), "k")


def test_a_bad_place_in_a_registered_option_is_refused():
    bad = replace(OPTIONS[0], swimmer=replace(OPTIONS[0].swimmer, places={"nowhere": sedimentation._kernel_load}))
    with pytest.raises(compose.UnknownPlaceError, match="no place"):
        compose.source("swimmer", (bad,), "k")


def test_a_composed_kernels_cache_files_have_names_a_file_system_takes():
    """numba names its cache files after the function twice: the seven swimmer options' names made one
    longer than 255 bytes, and a run of them on one thread (the serial kernel) failed with OSError."""
    every = tuple(opt for opt in OPTIONS if opt.swimmer)
    name = compose.kernel_name("swimmer", every)
    assert name.startswith("advance_swimmer_mag_brown")
    longest = f"{name}_{'0' * 12}.{name}_serial-999.py311.nbi.tmp.{'0' * 16}"  # numba's index file, written
    assert len(longest.encode()) < 255


# ---------------------------------------------------------------------------------------------- the digest


def test_the_digest_covers_every_module_the_kernels_import():
    """model/multiblob/ among them: an edit there makes a new composed file (it did not, issue 31)."""
    pkg = ROOT / "src" / "microswim"
    files = set(compose.kernel_modules(OPTIONS))
    assert {pkg / "engine" / "kernels.py", pkg / "engine" / "state.py", pkg / "numerics" / "rng.py"} <= files
    code = [kc for opt in OPTIONS for kc in (opt.swimmer, opt.free) if kc]
    assert {Path(sys.modules[fn.__module__].__file__) for kc in code for fn in kc.places.values()} <= files
    assert set((pkg / "model" / "multiblob").glob("*.py")) <= files
    assert compose._dependencies_digest(OPTIONS) != compose._dependencies_digest(())


# ----------------------------------------------------------------------------------------- the checkpoint


def test_the_checkpoint_follows_the_declarations():
    sc = scenario(
        microswimmers=[{"count": 2, "bacteria": 3, "propulsion": {"oscillation_correlation_time": 0.05}}],
        free_bacteria=[{"count": 4}],
    )
    _, st = init(sc)
    listed = checkpointed_arrays(st)
    keys = {key: optional for key, _, optional in listed}
    assert len(keys) == len(listed)  # no two arrays under one key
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
