"""``microswim reproduce FIGURE... [--quick] [-o DIR] [--seed S] [--workers N] [--preset NAME|FILE]``.

The click command object is :data:`reproduce`; the main CLI registers it with
``main.add_command(reproduce)``.
"""

from __future__ import annotations

import time
from pathlib import Path

import click

from .runner import FIGURES


@click.command("reproduce")
@click.argument("figures", nargs=-1, required=True, type=click.Choice([*FIGURES, "all"]))
@click.option("--quick", is_flag=True, help="shrunken sizes (all figures in ~2 min on 2 cores)")
@click.option(
    "-o",
    "--output",
    "out",
    type=click.Path(file_okay=False, path_type=Path),
    default=Path("reproduction"),
    show_default=True,
    help="output folder",
)
@click.option("--seed", type=click.IntRange(min=0), default=1, show_default=True, help="root seed of every simulation")
@click.option(
    "--workers",
    type=click.IntRange(min=1),
    default=None,
    help="processes for independent simulations (default: all cores)",
)
@click.option(
    "--preset",
    metavar="NAME|FILE",
    default=None,
    help="parameters for every bead group: a preset of examples/presets (paper_calibrated) or a scenario "
    "file, whose first group's propulsion and drag factors are taken (default: the as-printed model)",
)
def reproduce(figures, quick, out, seed, workers, preset):
    """Reproduce the paper's FIGUREs (fig2 ... figS4, or all): DIR/FIGURE/figure.png,
    DIR/FIGURE/summary.json and DIR/REPORT.md with each result beside the paper's."""
    from .runner import ScenarioError  # lazy, with the runner
    from .runner import reproduce as run  # lazy: 0.36 s at import (measured); `microswim --help` lists this command

    t0 = time.perf_counter()
    cmd = " ".join(
        [
            "microswim reproduce",
            *figures,
            *(["--quick"] if quick else []),
            f"--seed {seed}",
            *([f"--workers {workers}"] if workers else []),
            *([f"--preset {preset}"] if preset else []),
        ]
    )
    try:
        run(figures, out, quick=quick, seed=seed, workers=workers, echo=click.echo, command=cmd, preset=preset)
    except ScenarioError as e:
        raise click.ClickException(str(e)) from None
    click.echo(f"wrote {out / 'REPORT.md'} ({time.perf_counter() - t0:.0f} s)")
