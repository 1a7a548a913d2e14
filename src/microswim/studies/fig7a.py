"""Figure 7a: chemotaxis of microswimmers against the gradient (paper 2.5, Figure 7a).

Setup: the default design (3 um beads, 4-6 bacteria, see :mod:`.design`) in the channel at
gradients 0.001-10 mM/mm (L = 0 at x = 0, as in Figure 2), one simulation per gradient.
Measure: CMC of the final distribution (:mod:`.design`).
"""

from __future__ import annotations

import numpy as np

from . import common, design

NAME = "fig7a"
TITLE = "Microswimmer CMC against the gradient (3 um beads, ~5 bacteria)"
KEYS = ("gradient_mM_mm", "cmc", "cmc_err", "best_gradient_mM_mm")


def run(ctx: common.Context) -> dict:
    gs = ctx.pick(common.GRADIENTS_FULL, common.GRADIENTS_QUICK)
    ctx.sizes.update(gradients_mM_mm=list(gs), bead_diameter_um=2 * common.DEFAULT_RADIUS_UM,
                     bacteria_per_bead=design.AROUND_FIVE)
    pts = design.sweep(ctx, [(common.DEFAULT_RADIUS_UM, design.AROUND_FIVE, g) for g in gs])
    s = design.numbers(pts, "gradient_mM_mm", gs)
    s["best_gradient_mM_mm"] = gs[int(np.nanargmax(s["cmc"]))]
    design.plot(ctx, s, pts, "gradient_mM_mm", "gradient (mM/mm)", "a", logx=True, speed=False)
    return s


def report(s: dict) -> list:
    from .report import fmt

    best = s["best_gradient_mM_mm"]
    rows = [("CMC over the gradients", ", ".join(f"{g:g}: {fmt(c, 2)}" for g, c in
                                               zip(s["gradient_mM_mm"], s["cmc"])),
             "profile like Fig. 2c", "-", "see notes"),
            ("gradient of the largest CMC (mM/mm)", f"{best:g}", "~0.1", "-",
             "agrees" if 0.03 <= best <= 0.3 else "differs")]
    notes = (
        "As for free cells (Figure 2), the response is weak where L stays below K_i "
        "(<= 0.01 mM/mm), strong from ~0.1 mM/mm on, and with L = g x the log-sensing regime "
        "K_i << L << K_a makes a plateau rather than a sharp peak until the receptors saturate "
        "near K_a. The final distributions are mostly beads trapped on the x walls "
        f"(trapped at the end: {', '.join(f'{100 * t:.0f}%' for t in s['trapped_final'])}), "
        "so the CMC is set by which wall the beads reach first. Errors are the sampling error "
        "over beads of one swarm.")
    return rows, notes
