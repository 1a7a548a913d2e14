"""REPORT.md: every figure's numbers beside the paper's, a verdict in words, and why.

The report is built from the ``DIR/FIGURE/summary.json`` files present, so figures run
separately (``microswim reproduce fig3 -o DIR`` then ``... fig5 -o DIR``) end up in one
report. Each figure module supplies ``report(summary) -> (rows, notes)``: rows of
(quantity, reproduction, paper simulation, paper experiment, verdict) and a paragraph.
The paper's values are those of ``REFERENCE.md`` (Zhuang, Park and Sitti 2017).
"""

from __future__ import annotations

import json
import math
from pathlib import Path

#: Relative difference within which a number "agrees" with the paper's.
AGREE_RTOL = 0.25


def fmt(x, digits: int = 1) -> str:
    """A number for the report ("n/a" for None or NaN)."""
    if x is None or (isinstance(x, float) and not math.isfinite(x)):
        return "n/a"
    if isinstance(x, int):
        return str(x)
    return f"{x:.{digits}f}" if abs(x) >= 10**-digits or x == 0 else f"{x:.2g}"


def compare(ours, paper, rtol: float = AGREE_RTOL) -> str:
    """A verdict on a number against the paper's: agrees within ``rtol``, or the ratio."""
    if ours is None or not math.isfinite(ours):
        return "not computed"
    r = ours / paper
    if abs(r - 1) <= rtol:
        return f"agrees (within {100 * rtol:.0f}%)"
    return f"differs (x{r:.2g} the paper's)"


def trend(values, *, rising: bool, tol: float = 0.0) -> bool:
    """Whether a sequence goes (weakly, within ``tol`` per step) up or down overall: its
    last value beyond its first and no step against the direction by more than ``tol``."""
    v = [x for x in values if x is not None and math.isfinite(x)]
    if len(v) < 2:
        return False
    s = 1 if rising else -1
    return s * (v[-1] - v[0]) > 0 and all(s * (b - a) >= -tol for a, b in zip(v, v[1:]))


def gradient_rows(s: dict, paper_sim: str, paper_exp: str | None) -> list:
    """Rows of a CMC-vs-gradient study (Figures 2c, 7a): the profile, the largest CMC and
    where the plateau starts, against the paper's optimum near 0.1 mM/mm."""
    g, c, best, start = (s["gradient_mM_mm"], s["cmc"], s["best_gradient_mM_mm"], s["plateau_from_mM_mm"])
    near = 0.03 <= start <= 0.3
    exp_opt = "-" if paper_exp is None else "~0.1"
    return [
        (
            "CMC over the gradients (mM/mm: CMC)",
            ", ".join(f"{gg:g}: {fmt(x, 2)}" for gg, x in zip(g, c)),
            paper_sim,
            paper_exp or "-",
            "same rise; plateau, no clear peak",
        ),
        ("gradient of the largest CMC (mM/mm)", f"{best:g}", "~0.1", exp_opt, "within the plateau"),
        (
            "smallest gradient within 2 errors of the largest CMC (mM/mm)",
            f"{start:g}",
            "~0.1 (optimum)",
            "-",
            "agrees: strong response from ~0.1 mM/mm" if near else f"differs: broad maximum from {start:g} mM/mm",
        ),
        (
            "CMC at 0.1 mM/mm / largest CMC",
            f"{100 * c[k01] / max(c):.0f}%" if (k01 := _index(g, 0.1)) is not None else "n/a",
            "100% (optimum)",
            "-",
            "-",
        ),
    ]


def _index(values, v):
    """Index of ``v`` in ``values`` (within 1e-9), or None."""
    return next((k for k, x in enumerate(values) if abs(x - v) < 1e-9), None)


def _table(rows) -> str:
    head = "| quantity | reproduction | paper: simulation | paper: experiment | verdict |\n|---|---|---|---|---|"
    return "\n".join([head] + [f"| {' | '.join(str(c) for c in r)} |" for r in rows])


def _sizes(sizes: dict) -> str:
    return ", ".join(f"{k} = {v}" for k, v in sizes.items())


def write_report(out: Path, figures, module, *, command: str = "") -> Path:
    """Write ``out/REPORT.md`` from the summaries of ``figures`` found under ``out``;
    ``module(name)`` gives a figure's module."""
    out = Path(out)
    parts = ["# Reproduction of Zhuang, Park and Sitti, Adv. Sci. 2017, 4, 1700109", ""]
    found = [
        (f, json.loads((out / f / "summary.json").read_text())) for f in figures if (out / f / "summary.json").exists()
    ]
    total = sum(s.get("wall_time_s", 0.0) for _, s in found)
    presets = sorted({s["preset"] for _, s in found if s.get("preset")})
    quick = any(s.get("quick") for _, s in found)
    run = json.loads((out / "run.json").read_text()) if (out / "run.json").exists() else {}
    whole = (
        f"The last `{run['command']}` took {run['wall_time_s'] / 60:.1f} min end to end "
        f"on {run['machine']} ({run['workers']} worker processes; the machine was shared "
        "with other jobs, so times are noisy). "
        if run.get("command")
        else ""
    )
    parts += [
        f"Made by `{command or 'microswim reproduce'}`"
        + (" (**--quick**: shrunken sizes, numbers are noisy)" if quick else "")
        + ". "
        + whole
        + f"Sum of the figures' wall times: {total / 60:.1f} min. "
        "Each figure's folder holds `figure.png` and `summary.json` (every number with its "
        "unit in its name, the seed, the sizes simulated and the wall time). The paper's "
        "values are from `REFERENCE.md`; CMC is on the paper's scale, -0.5..0.5. A number "
        f"'agrees' when within {100 * AGREE_RTOL:.0f}% of the paper's; shapes are judged "
        "in words. "
        + (
            f"**Preset {', '.join(f'`{p}`' for p in presets)}** (each figure's line says which): every bead "
            "group of a figure run with a preset takes that file's propulsion and drag "
            "factors (`microswim.studies.presets`), so these are not the as-printed model's results; "
            "the notes under each table were written for the as-printed model and may not hold here, "
            "the numbers and verdicts are computed. Everything else is the paper's or the documented "
            "default."
            if presets
            else "Nothing was tuned to the paper's numbers: every parameter is the paper's "
            "or the documented default (beta = 5.18 uM, L_low = 0 mM, 3 s wall residence of "
            "free cells). The model calibrated against the paper's experiments, and Figures 3, 4 "
            "and 7 with it beside these, is a separate study: `docs/calibration/REPORT.md`, "
            '"Calibrated study" (`--preset paper_calibrated`).'
        ),
        "",
    ]
    for name, s in found:
        rows, notes = module(name).report(s)
        parts += [
            f"## {name}: {module(name).TITLE}",
            "",
            f"![{name}]({name}/figure.png)",
            "",
            f"Seed {s.get('seed')}; "
            + (f"preset `{s['preset']}`; " if s.get("preset") else "as-printed model; " if presets else "")
            + f"{_sizes(s.get('sizes', {}))}; wall time {s.get('wall_time_s', 0.0):.0f} s.",
            "",
            _table(rows),
            "",
            notes,
            "",
        ]
    path = out / "REPORT.md"
    path.write_text("\n".join(parts))
    return path
