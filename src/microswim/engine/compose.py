"""The kernels of a run, composed from the template kernels and the run's active options.

``engine/kernels.py``'s ``advance_swimmers`` and ``advance_free`` are the paper's model, with a
``# @option: PLACE`` line at every place an option's code may go; ``kernels.SWIMMER_PLACES`` and
``kernels.FREE_PLACES`` declare the places and the kernel's names each offers. An option's code at a
place is a plain Python function (``model.option.KernelCode``) whose arguments are the names it
reads. For a run with options on, :func:`kernel` writes the template's source with each option's
function bodies inlined at their places (:func:`inline`), its record's fields bound to locals before
the parallel loop, to a file named by the hash of that source in the kernel cache
(:func:`cache_dir`), compiles it with numba (parallel, and a serial twin) and keeps it for the
process; numba's on-disk cache keeps the compiled code between processes (keyed by that file). With
every option off the template itself runs: its compiled step is the paper's model and nothing else.

Inlining is textual on the function's own source, guided by its syntax tree (``ast``): the body's
lines, comments kept, go in at the place's indentation, with each of the option's own names (its
record's fields, the names it hands to later places, its temporaries) prefixed by the option's
prefix (``Option.names_prefix``: ``clu_M``) and the kernel's names left as they are. So an option's
arithmetic is the same as when it was written inside the kernel (bit for bit), and a composed kernel
can be read (the cache file) and stepped through like any other. The composer refuses, with a named
error (:class:`OptionCodeError` and its subclasses): a place the kernel does not have, a name that
is neither offered by the place, nor a field of the option's record, nor handed on by its code at an
earlier place, nor a global of its module; a name that is more than one of these, or a global that
would mean something else in the kernel; an assignment to a kernel name the place does not let it
write; a function of a form it cannot inline.
"""

from __future__ import annotations

import ast
import builtins
import hashlib
import inspect
import io
import os
import re
import sys
import tempfile
import textwrap
import tokenize
import types
from dataclasses import dataclass
from functools import cache
from pathlib import Path

from numba import njit

from ..model.option import Option
from . import kernels
from .kernels import KernelPlaces, Place

PLACE = re.compile(r"^(?P<indent>[ ]*)# @option: (?P<place>\w+)[ ]*$", re.M)
TEMPLATES = {"swimmer": kernels.advance_swimmers, "free": kernels.advance_free}
SERIAL = {"swimmer": kernels.advance_swimmers_serial, "free": kernels.advance_free_serial}
PLACES: dict[str, KernelPlaces] = {"swimmer": kernels.SWIMMER_PLACES, "free": kernels.FREE_PLACES}
FRAMES_PREFIX = "frames"  # the prefix of the names of the kernel's own frames write-back


class OptionCodeError(ValueError):
    """An option's kernel code that the composer refuses; the message names the option, its function,
    the place and what is wrong."""


class UnknownPlaceError(OptionCodeError):
    """Code for a place the kernel does not have."""


class UnknownNameError(OptionCodeError):
    """A name the code reads that is none of: the place's names, the record's fields, the names the
    option's code at earlier places returned, a global of its module."""


class NameClashError(OptionCodeError):
    """A name that means two things: an argument that is both a kernel name and a field (or a handed-on
    name), an own name that is a field's, a global that is also a kernel name or another object there,
    two options of one prefix."""


class PlaceWriteError(OptionCodeError):
    """An assignment the place does not allow: to a kernel name it does not let the code write, to an
    argument, or a kernel name written but not returned."""


class OptionFormError(OptionCodeError):
    """A function the composer cannot inline (defaults, nested functions, a return before the end, ...)."""


def places(kind: str) -> tuple[str, ...]:
    """The places of the ``kind`` template, in the order they appear in its source."""
    return tuple(m["place"] for m in PLACE.finditer(_template_source(kind)))


def _template_source(kind: str) -> str:
    return inspect.getsource(TEMPLATES[kind].py_func)


@cache
def template_locals(kind: str) -> frozenset:
    """Every name the ``kind`` template binds (its arguments and the targets of its assignments and loops)."""
    fn = ast.parse(textwrap.dedent(_template_source(kind))).body[0]
    names = {a.arg for a in fn.args.args}
    names |= {n.id for n in ast.walk(fn) if isinstance(n, ast.Name) and isinstance(n.ctx, ast.Store)}
    return frozenset(names)


# -------------------------------------------------------------------------------------------- inlining


@dataclass(frozen=True)
class Inlined:
    """One function's body made ready for its place: ``text`` (dedented, names renamed), the record
    fields it reads, the own names it returns (handed on to later places), the globals it uses and
    its own names as composed (prefixed)."""

    text: str
    fields: tuple[str, ...]
    hands_on: tuple[str, ...]
    globals: dict
    own: frozenset


class _Parsed:
    """The parts of a function the composer needs: its arguments, body lines, names and return."""

    def __init__(self, fn, who: str):
        try:
            src = textwrap.dedent(inspect.getsource(fn))
        except (OSError, TypeError) as err:
            raise OptionFormError(f"{who}: no source to inline ({err})") from None
        node = ast.parse(src).body[0]
        if not isinstance(node, ast.FunctionDef) or node.decorator_list:
            raise OptionFormError(f"{who}: not a plain function (def, no decorators)")
        a = node.args
        if a.vararg or a.kwarg or a.kwonlyargs or a.defaults or a.posonlyargs:
            raise OptionFormError(f"{who}: arguments must be plain names (no defaults, *, ** or /): the names it reads")
        self.src, self.node = src, node
        self.args = tuple(x.arg for x in a.args)
        body = list(node.body)
        start = _header_end(src) + 1
        if body and isinstance(body[0], ast.Expr) and isinstance(getattr(body[0], "value", None), ast.Constant):
            if isinstance(body[0].value.value, str):  # the docstring stays with the function
                start = body[0].end_lineno + 1
                body = body[1:]
        self.returns: tuple[str, ...] = ()
        end = body[-1].end_lineno if body else start - 1
        if body and isinstance(body[-1], ast.Return):
            ret = body.pop()
            end = ret.lineno - 1
            self.returns = _returned_names(ret, who)
        if any(stmt.lineno < start for stmt in body):
            raise OptionFormError(f"{who}: its body must start on a line of its own")
        for n in (n for stmt in body for n in ast.walk(stmt)):
            bad = _FORBIDDEN.get(type(n))
            if bad:
                raise OptionFormError(f"{who}: {bad} (line {n.lineno} of its source)")
        self.body, self.start, self.end = body, start, end
        self.names = [n for stmt in body for n in ast.walk(stmt) if isinstance(n, ast.Name)]
        self.stored = {n.id for n in self.names if not isinstance(n.ctx, ast.Load)}
        self.loaded = {n.id for n in self.names if isinstance(n.ctx, ast.Load)}
        self.written_into = set()  # arrays it writes elements of: x[i] = ..., x[i] += ...
        for n in (n for stmt in body for n in ast.walk(stmt)):
            if isinstance(n, ast.Attribute) and isinstance(n.ctx, ast.Store):
                raise OptionFormError(f"{who}: assigns the attribute {ast.unparse(n)} (records are immutable)")
            if isinstance(n, ast.Subscript) and isinstance(n.ctx, ast.Store):
                base = n.value
                while isinstance(base, (ast.Subscript, ast.Attribute)):
                    base = base.value
                if not isinstance(base, ast.Name):
                    raise OptionFormError(f"{who}: writes into {ast.unparse(n)}, not an array by name")
                self.written_into.add(base.id)

    def text(self, rename: dict[str, str]) -> str:
        """The body's lines (comments kept) with the names renamed, dedented."""
        lines = self.src.splitlines()[self.start - 1 : self.end]
        by_line: dict[int, list] = {}
        for n in self.names:
            if n.id in rename and n.id != rename[n.id]:
                by_line.setdefault(n.lineno - self.start, []).append(n)
        for i, names in by_line.items():
            raw = lines[i].encode()  # ast's column offsets count UTF-8 bytes
            for n in sorted(names, key=lambda n: -n.col_offset):
                raw = raw[: n.col_offset] + rename[n.id].encode() + raw[n.end_col_offset :]
            lines[i] = raw.decode()
        return textwrap.dedent("\n".join(lines)).strip("\n")


_FORBIDDEN = {
    ast.FunctionDef: "defines a function inside (write it at module level, register_jitable)",
    ast.AsyncFunctionDef: "defines a function inside",
    ast.Lambda: "uses a lambda",
    ast.ClassDef: "defines a class inside",
    ast.Global: "declares a global",
    ast.Nonlocal: "declares a nonlocal",
    ast.Yield: "yields",
    ast.YieldFrom: "yields",
    ast.Await: "awaits",
    ast.Return: "returns before its end (one return, the last statement)",
    ast.Delete: "deletes a name",
    ast.Import: "imports inside (import at the top of its module)",
    ast.ImportFrom: "imports inside (import at the top of its module)",
}


def _header_end(src: str) -> int:
    """The line of the ``:`` that ends the ``def`` header."""
    depth, seen_def = 0, False
    for tok in tokenize.generate_tokens(io.StringIO(src).readline):
        if tok.type == tokenize.NAME and tok.string == "def":
            seen_def = True
        elif seen_def and tok.type == tokenize.OP:
            if tok.string in "([{":
                depth += 1
            elif tok.string in ")]}":
                depth -= 1
            elif tok.string == ":" and depth == 0:
                return tok.start[0]
    raise OptionFormError("no def header")  # pragma: no cover - ast parsed a def


def _returned_names(ret: ast.Return, who: str) -> tuple[str, ...]:
    if ret.value is None:
        return ()
    items = ret.value.elts if isinstance(ret.value, ast.Tuple) else [ret.value]
    if not all(isinstance(x, ast.Name) for x in items):
        raise OptionFormError(
            f"{who}: returns {ast.unparse(ret.value)}; allowed: names (the ones it writes or hands on)"
        )
    return tuple(x.id for x in items)


def inline(
    fn,
    kp: KernelPlaces,
    place: Place,
    prefix: str,
    fields: tuple[str, ...] = (),
    handed: frozenset = frozenset(),
    who: str | None = None,
) -> Inlined:
    """``fn``'s body made ready for ``place`` of the kernel ``kp``: its own names prefixed by ``prefix``.

    ``fields``: the option's record fields; ``handed``: the own names its functions at earlier places
    returned. Raises the named errors of the module docs."""
    who = who or f"{fn.__module__}.{fn.__qualname__} at the {kp.kernel} kernel's {place.name!r} place"
    p = _Parsed(fn, who)
    ctx = _Context(who, kp.readable(place), place.writes, fields, handed)
    rename = _resolve_arguments(p, ctx, prefix)
    rename |= _check_assignments(p, ctx, prefix)
    _check_returns(p, ctx)
    used_globals = _resolve_globals(p, ctx, fn, kp.kernel)
    kernel_names, kernel_globals = template_locals(kp.kernel), vars(kernels)
    for new in set(rename.values()):
        if new in kernel_names or new in kernel_globals:
            raise NameClashError(f"{who}: its name {new!r} is also a name of the kernel")
    hands_on = tuple(name for name in p.returns if name not in place.writes)
    used_fields = tuple(a for a in p.args if a in fields)
    return Inlined(p.text(rename), used_fields, hands_on, used_globals, frozenset(rename.values()))


@dataclass(frozen=True)
class _Context:
    who: str
    offered: frozenset  # the kernel names the place offers
    writes: tuple[str, ...]  # those it lets the code write
    fields: tuple[str, ...]  # the option's record fields
    handed: frozenset  # the names its code at earlier places handed on


def _resolve_arguments(p: _Parsed, ctx: _Context, prefix: str) -> dict[str, str]:
    """Each argument's meaning (a kernel name, a field, a handed-on name: exactly one); the renames."""
    rename = {}
    for a in p.args:
        meanings = [
            m
            for m, hit in (
                ("a kernel name", a in ctx.offered),
                ("a record field", a in ctx.fields),
                ("a name its code at an earlier place returned", a in ctx.handed),
            )
            if hit
        ]
        if not meanings:
            raise UnknownNameError(
                f"{ctx.who}: argument {a!r} is none of the place's names ({', '.join(sorted(ctx.offered))}), its "
                f"record's fields ({', '.join(ctx.fields) or 'none'}) or the names its code at earlier places "
                f"returned ({', '.join(sorted(ctx.handed)) or 'none'})"
            )
        if len(meanings) > 1:
            raise NameClashError(f"{ctx.who}: argument {a!r} is both {' and '.join(meanings)}")
        if a not in ctx.offered:
            rename[a] = f"{prefix}_{a}"
    return rename


def _check_assignments(p: _Parsed, ctx: _Context, prefix: str) -> dict[str, str]:
    """The names the body assigns and the arrays it writes into, checked; the renames of its own names."""
    rename = {}
    may = ", ".join(ctx.writes) or "nothing"
    for name in sorted(p.stored):
        if name in ctx.writes:
            if name not in p.returns:
                raise PlaceWriteError(f"{ctx.who}: assigns the kernel's {name!r} without returning it")
        elif name in p.args:
            what = "a name the place does not let it write" if name in ctx.offered else "an argument"
            raise PlaceWriteError(
                f"{ctx.who}: assigns {name!r}, {what} (may write: {may}; return a new name of its own instead)"
            )
        elif name in ctx.fields or name in ctx.handed:
            raise NameClashError(f"{ctx.who}: assigns {name!r}, the name of its record's field or of a handed-on name")
        elif name in vars(kernels):
            raise NameClashError(f"{ctx.who}: assigns {name!r}, a global of the kernels (engine/kernels.py)")
        else:
            rename[name] = f"{prefix}_{name}"
    for name in sorted(p.written_into):
        if name not in p.args and name not in p.stored:
            raise UnknownNameError(f"{ctx.who}: writes into {name!r}, not an argument (take the array as an argument)")
        if name in p.args and name in ctx.offered and name not in ctx.writes:
            raise PlaceWriteError(
                f"{ctx.who}: writes into {name!r}, which the place does not let it write (may write: {may}, "
                "its record's arrays and its own)"
            )
    return rename


def _check_returns(p: _Parsed, ctx: _Context) -> None:
    """What it returns: kernel names the place lets it write, or own names it assigns (handed on)."""
    for name in p.returns:
        if name in ctx.writes:
            if name not in p.args and name not in p.stored:
                raise UnknownNameError(f"{ctx.who}: returns {name!r}, which it neither takes nor assigns")
        elif name in p.args:
            raise PlaceWriteError(f"{ctx.who}: returns its argument {name!r}, which the place does not let it write")
        elif name not in p.stored:
            raise UnknownNameError(f"{ctx.who}: returns {name!r}, which it does not assign")


def _resolve_globals(p: _Parsed, ctx: _Context, fn, kind: str) -> dict:
    """The module globals the body reads (builtins aside), each the same object as the kernels' of that
    name, if they have one, and none a name of the kernel."""
    kernel_names, kernel_globals = template_locals(kind), vars(kernels)
    used = {}
    for name in sorted(p.loaded - p.stored - set(p.args)):
        if name in ctx.offered or name in ctx.fields or name in ctx.handed:
            raise UnknownNameError(f"{ctx.who}: reads {name!r} without taking it as an argument")
        if name not in fn.__globals__:
            if hasattr(builtins, name):
                continue
            raise UnknownNameError(f"{ctx.who}: reads {name!r}, which is no argument and no global of {fn.__module__}")
        value = fn.__globals__[name]
        if name in kernel_names:
            raise NameClashError(
                f"{ctx.who}: the global {name!r} of {fn.__module__} is also a name of the kernel: "
                "import it under another"
            )
        if name in kernel_globals and kernel_globals[name] is not value:
            raise NameClashError(
                f"{ctx.who}: the global {name!r} of {fn.__module__} is another object than the kernels' {name!r}"
            )
        used[name] = value
    return used


# ------------------------------------------------------------------------------------------- composing


@dataclass(frozen=True)
class Composed:
    """A composed kernel's source (``source``), the globals its options' code needs beside the kernels',
    and each option's inlined code by (option, place)."""

    source: str
    globals: dict
    parts: dict


def compose(kind: str, options: tuple[Option, ...], name: str) -> Composed:
    """The ``kind`` kernel with the options' code at its places, as function ``name`` (module docs)."""
    kp = PLACES[kind]
    src = _template_source(kind)
    code: dict[str, list[str]] = {}
    extra: dict = {}
    parts: dict[tuple[str, str], Inlined] = {}
    owners: dict[str, str] = {}  # each composed name, and whose it is
    prefixes = [opt.names_prefix for opt in options]
    for pre in prefixes:
        if prefixes.count(pre) > 1 or pre == FRAMES_PREFIX:
            raise NameClashError(f"options {[o.name for o in options if o.names_prefix == pre]}: one prefix {pre!r}")
    for i, opt in enumerate(options):
        kc = getattr(opt, kind)
        unknown = set(kc.places) - {p.name for p in kp.places}
        if unknown:
            raise UnknownPlaceError(
                f"option {opt.name!r}: no place {sorted(unknown)} in the {kind} kernel "
                f"(places: {[p.name for p in kp.places]})"
            )
        handed: set[str] = set()
        fields: list[str] = []
        blocks: dict[str, str] = {}
        own: set[str] = set()
        for place in kp.places:  # in the kernel's order: a name handed on reaches the places after it
            fn = kc.places.get(place.name)
            if fn is None:
                continue
            done = inline(fn, kp, place, opt.names_prefix, tuple(opt.record._fields), frozenset(handed))
            parts[opt.name, place.name] = done
            handed |= set(done.hands_on)
            own |= done.own
            fields += [f for f in done.fields if f not in fields]
            _merge_globals(extra, done.globals, opt.name)
            blocks[place.name] = f"# option {opt.name}: {fn.__module__}.{fn.__qualname__}\n{done.text}"
        for new in sorted(own):
            if owners.setdefault(new, opt.name) != opt.name:
                raise NameClashError(f"options {owners[new]!r} and {opt.name!r}: both name {new!r}")
        if fields:
            line = ", ".join(f"{opt.names_prefix}_{f}" for f in fields) + " = "
            line += ", ".join(f"opts[{i}].{f}" for f in fields) + f"  # option {opt.name}: its record's fields"
            code.setdefault("setup", []).append(line)
        for place_name, text in blocks.items():
            code.setdefault(place_name, []).append(text)
    if kind == "swimmer" and any(opt.moves_frames for opt in options):
        wb = inline(kernels.frames_writeback, kp, kp.place("writeback"), FRAMES_PREFIX)
        _merge_globals(extra, wb.globals, "frames write-back")
        code.setdefault("writeback", []).append(
            "# the frames moved (an option with moves_frames): written back\n" + wb.text
        )

    def fill(m: re.Match) -> str:
        lines = "\n".join(code.get(m["place"], ()))
        return textwrap.indent(lines, m["indent"]) if lines else m[0]

    src = PLACE.sub(fill, src)
    src = re.sub(r"^@njit\(.*\)\n", "", src, flags=re.M)  # compiled below, parallel and serial
    return Composed(re.sub(r"^def advance_\w+\(", f"def {name}(", src, count=1, flags=re.M), extra, parts)


def _merge_globals(into: dict, new: dict, who: str) -> None:
    for name, value in new.items():
        if name in into and into[name] is not value:
            raise NameClashError(f"{who}: the global {name!r} is another object than another option's {name!r}")
        into[name] = value


def source(kind: str, options: tuple[Option, ...], name: str) -> str:
    """The source of the ``kind`` kernel with the options' code at its places, as function ``name``."""
    return compose(kind, options, name).source


# ------------------------------------------------------------------------------------------------ docs


def places_markdown() -> str:
    """The places tables of docs/architecture.md, generated from the kernels' declarations."""
    code = lambda names: ", ".join(f"`{n}`" for n in names) or "-"  # noqa: E731
    out = ["| kernel | level | names an option may read there (and at every place inside it) |", "|---|---|---|"]
    for kp in PLACES.values():
        out += [f"| {kp.kernel} | {level} | {code(names)} |" for level, names in kp.levels]
    out += ["", "| kernel | place | level | where | may also read | may write |", "|---|---|---|---|---|---|"]
    for kp in PLACES.values():
        out += [
            f"| {kp.kernel} | `{p.name}` | {p.level} | {p.where} | {code(p.reads)} | {code(p.writes)} |"
            for p in kp.places
        ]
    return "\n".join(out) + "\n"


def options_markdown(options: tuple[Option, ...]) -> str:
    """The table of the registered options for docs/architecture.md: each one's summary, prefix and places."""
    out = ["| option | prefix | what | swimmer kernel | free-cell kernel | reference |", "|---|---|---|---|---|---|"]
    for opt in options:
        cells = [", ".join(f"`{p}`" for p in kc.places) if kc else "-" for kc in (opt.swimmer, opt.free)]
        ref = ", ".join(f"`{p}`" for p in opt.numpy) or "-"
        out.append(f"| `{opt.name}` | `{opt.names_prefix}` | {opt.summary} | {cells[0]} | {cells[1]} | {ref} |")
    return "\n".join(out) + "\n"


# ------------------------------------------------------------------------------------------- compiling


def cache_dir() -> Path:
    """Where composed kernels are written: ``$MICROSWIM_KERNEL_CACHE``, else a ``microswim-kernels``
    folder in numba's cache folder (``$NUMBA_CACHE_DIR``) or the user's cache folder
    (``$XDG_CACHE_HOME`` or ``~/.cache``), else the temporary folder."""
    env = os.environ.get("MICROSWIM_KERNEL_CACHE")
    if env:
        return Path(env)
    base = os.environ.get("NUMBA_CACHE_DIR") or os.environ.get("XDG_CACHE_HOME") or str(Path.home() / ".cache")
    return Path(base) / "microswim-kernels"


def _write(src: str, stem: str) -> Path:
    """The composed source in the cache (written once, atomically: processes may race to write it)."""
    for folder in (cache_dir(), Path(tempfile.gettempdir()) / f"microswim-kernels-{os.getuid()}"):
        path = folder / f"{stem}.py"
        try:
            if not path.exists() or path.read_text() != src:
                folder.mkdir(parents=True, exist_ok=True)
                fd, tmp = tempfile.mkstemp(dir=folder, suffix=".tmp")
                with os.fdopen(fd, "w") as f:
                    f.write(src)
                os.replace(tmp, path)
            return path
        except OSError:
            continue
    raise OSError(f"no writable folder for the composed kernels (tried {cache_dir()} and the temporary folder)")


_COMPOSED: dict = {}
_PACKAGE = Path(kernels.__file__).resolve().parents[1]  # src/microswim


def _module_path(name: str) -> Path | None:
    """The file of the package's module ``name`` (``microswim.a.b``), or None if it is not one of its modules."""
    parts = name.split(".")
    if parts[0] != "microswim":
        return None
    base = _PACKAGE.joinpath(*parts[1:])
    for path in (base.with_suffix(".py"), base / "__init__.py"):
        if path.is_file():
            return path
    return None


#: the packages whose functions numba compiles into a kernel; the modules the kernels import beyond
#: them (the config, the memory check) only set a run up, and are not followed
KERNEL_PACKAGES = ("microswim.engine", "microswim.model", "microswim.numerics")


def _imports(name: str, path: Path) -> set[str]:
    """The package's modules that module ``name`` (file ``path``) imports (``from pkg import name``: the
    module pkg.name if it is one, else pkg; a package's ``__init__`` is not counted for its modules, as
    in tests/test_import_graph.py: it only re-exports)."""
    is_pkg = path.name == "__init__.py"
    out = set()
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.Import):
            targets = [a.name for a in node.names]
        elif isinstance(node, ast.ImportFrom):
            mod = node.module or ""
            if node.level:
                base = name.split(".") if is_pkg else name.split(".")[:-1]
                base = base[: len(base) - (node.level - 1)]
                mod = ".".join(base + ([mod] if mod else []))
            targets = [f"{mod}.{a.name}" if _module_path(f"{mod}.{a.name}") else mod for a in node.names]
        else:
            continue
        out |= {t for t in targets if _module_path(t)}
    return out


def kernel_modules(options: tuple[Option, ...] = ()) -> tuple[Path, ...]:
    """The files of the modules a composed kernel compiles from: engine/kernels.py, the options' modules
    and every module of :data:`KERNEL_PACKAGES` they import, directly or not (``model/multiblob/``
    for the cluster mobility)."""
    todo = ["microswim.engine.kernels"] + [
        fn.__module__ for opt in options for kc in (opt.swimmer, opt.free) if kc for fn in kc.places.values()
    ]
    seen: dict[str, Path] = {}
    while todo:
        name = todo.pop()
        path = _module_path(name)
        if name in seen or path is None or not name.startswith(KERNEL_PACKAGES):
            continue
        seen[name] = path
        todo += sorted(_imports(name, path) - set(seen))
    return tuple(sorted(set(seen.values())))


def _dependencies_digest(options: tuple[Option, ...]) -> str:
    """A hash of the sources a composed kernel compiles from (:func:`kernel_modules`): written into the
    composed file, so that an edit of any of them makes a new file, and numba's cache (keyed by the
    file) compiles afresh instead of loading code compiled from the old source."""
    h = hashlib.sha256()
    for path in kernel_modules(options):
        h.update(str(path.relative_to(_PACKAGE)).encode())
        h.update(path.read_bytes())
    return h.hexdigest()[:16]


MAX_TAG = 48  # characters of the options' prefixes in a kernel's name (numba's cache files repeat it twice)


def kernel_name(kind: str, options: tuple[Option, ...]) -> str:
    """The composed function's name: ``advance_{kind}_`` and the options' prefixes, shortened with a hash
    past MAX_TAG characters (numba's cache file names hold it twice, and a file name has at most 255
    bytes: the seven swimmer options' names made one too long, and the run failed on one thread)."""
    tag = "_".join(opt.names_prefix for opt in options)
    if len(tag) > MAX_TAG:
        tag = f"{tag[: MAX_TAG - 9]}_{hashlib.sha256(tag.encode()).hexdigest()[:8]}"
    return f"advance_{kind}_{tag}"


def kernel(kind: str, options: tuple[Option, ...], parallel: bool):
    """The compiled ``kind`` kernel ("swimmer" or "free") of these active options (parallel, or its
    serial twin); the template itself when there are none."""
    if not options:
        return TEMPLATES[kind] if parallel else SERIAL[kind]
    key = (kind, tuple(opt.name for opt in options))
    if key not in _COMPOSED:
        name = kernel_name(kind, options)
        composed = compose(kind, options, name)
        header = f"# ruff: noqa\n# composed by microswim.engine.compose; sources {_dependencies_digest(options)}\n"
        src = header + composed.source
        digest = hashlib.sha256(src.encode()).hexdigest()[:12]
        path = _write(src, f"{name}_{digest}")
        # a module of its own, in sys.modules: numba's cache imports a function's module to load it
        module = types.ModuleType(f"microswim_kernel_{path.stem}")
        ns = module.__dict__
        ns.update({k: v for k, v in vars(kernels).items() if not k.startswith("__")})
        ns.update(composed.globals)
        ns["__file__"] = str(path)
        sys.modules[module.__name__] = module
        exec(compile(src, str(path), "exec"), ns)
        fn = ns[name]
        _COMPOSED[key] = (
            njit(parallel=True, **kernels._OPTS)(fn),
            njit(**kernels._OPTS)(kernels._renamed(fn, name + "_serial")),
        )
    par, ser = _COMPOSED[key]
    return par if parallel else ser
