"""The command-line options of a run over a calibration's posterior, shared by ``microswim sweep``
and ``microswim reproduce`` (the default number of draws, :data:`~.draws.DEFAULT_DRAWS`, stated in
both helps)."""

from __future__ import annotations

from pathlib import Path

import click

from .draws import DEFAULT_DRAWS

__all__ = ["posterior_options"]


def posterior_options(posterior_help: str, draws_help: str):
    """Decorate a command with ``--posterior DIR``, ``--draws D`` (None when not given) and
    ``--allow-repeats``."""
    opts = [
        click.option(
            "--posterior",
            metavar="DIR",
            type=click.Path(path_type=Path),
            default=None,
            help="a finished ABC calibration's folder (or its posterior.parquet): " + posterior_help,
        ),
        click.option(
            "--draws",
            type=click.IntRange(min=1),
            default=None,
            help=f"with --posterior: {draws_help} (default {DEFAULT_DRAWS})",
        ),
        click.option(
            "--allow-repeats", is_flag=True, help="with --posterior: allow more draws than distinct particles (stated)"
        ),
    ]

    def deco(f):
        for opt in reversed(opts):
            f = opt(f)
        return f

    return deco
