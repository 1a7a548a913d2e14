"""``microswim reproduce FIGURE... [--quick] [-o DIR] [--seed S] [--workers N] [--preset NAME|FILE]
[--posterior DIR [--draws D] [--replicates R] [--allow-repeats]] [--bead-scale F]``.

The click command object is :data:`reproduce`; the main CLI registers it with
``main.add_command(reproduce)``.
"""

from __future__ import annotations

import time
from pathlib import Path

import click

from ..posterior.draws import DEFAULT_DRAWS, DEFAULT_REPLICATES
from ..posterior.options import posterior_options
from ..posterior.particles import PosteriorError, load_posterior
from .runner import FIGURES


def _command(figures, quick, seed, workers, preset, posterior, draws, replicates, allow_repeats, bead_scale) -> str:
    """The command line as a report quotes it."""
    opts = [
        *(["--quick"] if quick else []),
        f"--seed {seed}",
        *([f"--workers {workers}"] if workers else []),
        *([f"--preset {preset}"] if preset else []),
        *([f"--posterior {posterior}", f"--draws {draws}", f"--replicates {replicates}"] if posterior else []),
        *(["--allow-repeats"] if allow_repeats else []),
        *([f"--bead-scale {bead_scale:g}"] if bead_scale != 1.0 else []),
    ]
    return " ".join(["microswim reproduce", *figures, *opts])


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
@posterior_options(
    "reproduce at --draws draws from its weighted posterior, each as a --preset of the draw's values with "
    "--seed S+d, and --replicates runs at the posterior median; writes DIR/REPORT.md with bands and paired differences",
    "posterior draws",
)
@click.option(
    "--replicates",
    type=click.IntRange(min=1),
    default=None,
    help=f"with --posterior: reproductions at the posterior median, for the simulation noise (default "
    f"{DEFAULT_REPLICATES})",
)
@click.option(
    "--bead-scale",
    type=click.FloatRange(min=0.0, max=1.0, min_open=True),
    default=1.0,
    show_default=True,
    help="factor on the beads per design point of the channel studies (fig7a-c): the final frame's CMC is a mean "
    "over independent beads, whose expectation does not depend on F and whose noise grows like 1/sqrt(F); the "
    "steady-state window is found less surely with fewer beads",
)
def reproduce(figures, quick, out, seed, workers, preset, posterior, draws, replicates, allow_repeats, bead_scale):
    """Reproduce the paper's FIGUREs (fig2 ... figS4, or all): DIR/FIGURE/figure.png,
    DIR/FIGURE/summary.json and DIR/REPORT.md with each result beside the paper's."""
    from .posterior import reproduce_posterior  # lazy, with the runner
    from .runner import ScenarioError  # lazy, with the runner
    from .runner import reproduce as run  # lazy: 0.36 s at import (measured); `microswim --help` lists this command

    if posterior is None and (draws or replicates or allow_repeats):
        raise click.UsageError("--draws, --replicates and --allow-repeats go with --posterior DIR")
    if posterior is not None and preset:
        raise click.UsageError("give --preset or --posterior, not both (each draw of the posterior is a preset)")
    draws, replicates = draws or DEFAULT_DRAWS, replicates or DEFAULT_REPLICATES
    t0 = time.perf_counter()
    cmd = _command(figures, quick, seed, workers, preset, posterior, draws, replicates, allow_repeats, bead_scale)
    try:
        if posterior is None:
            run(
                figures,
                out,
                quick=quick,
                seed=seed,
                workers=workers,
                echo=click.echo,
                command=cmd,
                preset=preset,
                bead_scale=bead_scale,
            )
        else:
            reproduce_posterior(
                figures,
                out,
                load_posterior(posterior),
                draws=draws,
                replicates=replicates,
                seed=seed,
                quick=quick,
                workers=workers,
                bead_scale=bead_scale,
                allow_repeats=allow_repeats,
                echo=click.echo,
                command=cmd,
            )
    except (ScenarioError, PosteriorError) as e:
        raise click.ClickException(str(e)) from None
    except KeyboardInterrupt:
        click.echo(
            f"interrupted; the finished reproductions are kept in {out}; run the same command to continue", err=True
        )
        raise SystemExit(130) from None
    click.echo(f"wrote {out / 'REPORT.md'} ({time.perf_counter() - t0:.0f} s)")
