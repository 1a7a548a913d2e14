"""Figure 3: motion of microswimmers propelled by 1-3 bacteria (paper 2.3, Figure 3e-h).

Setup (paper: "conditions similar to those of the experiments"): 2.2 um diameter beads with
1-3 randomly attached E. coli (drawn uniformly per bead), unbounded fluid, no gradient,
20 C, 1 cP, Table 1 propulsion with 10% white oscillation; about 90 tracks of 15 s (the
paper's simulated tracks are "about 15 s", its experiment has 87). dt = 1 ms (bead rotation
up to ~25 rad/s, so <= 0.025 rad per step), positions recorded every 10 ms.

Measures (microswim.analysis.analyze, "msd" and "speed"): the pair-weighted ensemble MSD;
the persistent-random-walk fit MSD = 2 v^2 tau^2 (t/tau - 1 + exp(-t/tau)) gives tau_R; the
ballistic fit MSD = v^2 t^2 on lags <= tau_R/3 gives the speed; the line MSD = 6 D t + c on
lags >= 3 tau_R gives D (the paper's windows).

Scale check (MODEL.md section 1): one running cell on a 2.2 um bead moves at
f / (6 pi eta R) = 0.3 / (6 pi 1e-3 1.1) = 14.5 um/s; a 3D persistent random walk has
D = v^2 tau_R / 3 (Lovely and Dahlquist 1975).
"""

from __future__ import annotations

import math

from ..analysis import analyze, fit_diffusive, prw_msd, tracks_from_dataset
from ..config import Pathway
from ..model.pathway import adapted_activity, switching_rates
from . import common
from .report import compare, fmt

NAME = "fig3"
TITLE = "Motion of microswimmers propelled by 1-3 bacteria: trajectories and MSD"
KEYS = (
    "speed_ballistic_um_s",
    "diffusion_um2_s",
    "tau_R_s",
    "speed_prw_um_s",
    "diffusion_prw_um2_s",
    "speed_mean_um_s",
    "n_tracks",
    "track_duration_s",
)

RADIUS_UM = 1.1  # 2.2 um PMMA beads
BACTERIA = [1, 3]
DT_S = 1e-3
RECORD_S = 0.01


def motion_scenario(seed: int, count: int, duration_s: float, record=("position",)) -> dict:
    """The motion study: ``count`` beads of 2.2 um with 1-3 bacteria, open fluid."""
    return common.scenario(
        "motion_study",
        duration=duration_s,
        dt=DT_S,
        record_interval=RECORD_S,
        seed=seed,
        record=record,
        microswimmers=[common.beads(count, RADIUS_UM, BACTERIA)],
    )


def stokes_speed_um_s(force_pN=0.3, radius_um=RADIUS_UM, viscosity=1e-3) -> float:
    """Speed of a bead pushed by one running cell, f / (6 pi eta R), um/s."""
    return force_pN / (6 * math.pi * viscosity * radius_um)


def adapted_run_time_s() -> float:
    """Mean run of an adapted cell, 1 / k_minus at Yp = beta a0 (docs/model.md: 1.77 s), s."""

    p = Pathway()
    a0 = adapted_activity(p.K_R, p.K_B)
    return float(1.0 / switching_rates(p.beta * a0, p.omega0, p.g0, p.g1, p.K_D)[1])


def _tracks(d):

    return tracks_from_dataset(common.simulate_dict(d))


def run(ctx: common.Context) -> dict:
    """Simulate, analyse and draw this figure (module doc); return its numbers."""

    n, dur = ctx.pick(90, 30), ctx.pick(15.0, 15.0)
    ctx.sizes.update(
        tracks=n,
        track_duration_s=dur,
        dt_s=DT_S,
        record_interval_s=RECORD_S,
        bead_diameter_um=2 * RADIUS_UM,
        bacteria_per_bead=BACTERIA,
    )
    tracks = ctx.map(_tracks, [motion_scenario(ctx.seeds(1)[0], n, dur)])[0]
    res = analyze(tracks, what=["msd", "speed"])
    em = res["tables"]["msd"]
    tau, v_prw = res["tau_R_s"], res["speed_prw_um_s"]
    dif = fit_diffusive(em["lag_s"], em["msd_um2"], min_lag_s=3 * tau, sigma=em["msd_sem_um2"])

    fig = common.figure(4, size=(3.8, 3.4))
    ax3 = fig.add_subplot(1, 4, 1, projection="3d")
    ax2, axb, axd = (fig.add_subplot(1, 4, k) for k in (2, 3, 4))
    for _, g in list(tracks.groupby("particle"))[:10]:
        ax3.plot(g["x"], g["y"], g["z"], lw=0.7)
        ax2.plot(g["x"], g["y"], lw=0.7)
    common.label(ax3, "e", "3D trajectories (um)")
    common.label(ax2, "f", "xy projections")
    ax2.set_xlabel("x (um)")
    ax2.set_ylabel("y (um)")
    ax2.set_aspect("equal", adjustable="datalim")
    lag, m = em["lag_s"].to_numpy(), em["msd_um2"].to_numpy()
    short = lag <= tau
    axb.plot(lag[short], m[short], "k.", ms=3, label="simulation")
    axb.plot(
        lag[short],
        res["speed_ballistic_um_s"] ** 2 * lag[short] ** 2,
        "r-",
        label=f"v^2 t^2, v = {res['speed_ballistic_um_s']:.1f} um/s",
    )
    axb.axvline(tau / 3, color="0.6", ls=":", lw=1)
    common.label(axb, "g", "MSD, ballistic regime")
    axb.set_xlabel("lag (s)")
    axb.set_ylabel("MSD (um^2)")
    axb.legend(fontsize=7)
    axd.plot(lag, m, "k.", ms=2, label="simulation")
    axd.plot(lag, prw_msd(lag, v_prw, tau), "b--", lw=1, label=f"PRW fit, tau_R = {tau:.2f} s")
    far = lag >= 3 * tau
    axd.plot(lag[far], 6 * dif.D * lag[far] + dif.c, "g-", lw=2, label=f"6 D t + c, D = {dif.D:.0f} um^2/s")
    axd.axvspan(3 * tau, lag.max(), color="g", alpha=0.12)
    common.label(axd, "h", "MSD, diffusive regime")
    axd.set_xlabel("lag (s)")
    axd.set_ylabel("MSD (um^2)")
    axd.legend(fontsize=7)
    common.save(fig, ctx)
    keep = (
        "speed_ballistic_um_s",
        "speed_ballistic_err_um_s",
        "diffusion_um2_s",
        "diffusion_err_um2_s",
        "tau_R_s",
        "tau_R_err_s",
        "speed_prw_um_s",
        "diffusion_prw_um2_s",
        "speed_mean_um_s",
        "ballistic_max_lag_s",
        "diffusive_min_lag_s",
        "n_tracks",
    )
    out = {k: res[k] for k in keep}
    out.update(
        track_duration_s=dur,
        stokes_speed_one_cell_um_s=stokes_speed_um_s(),
        adapted_run_time_s=adapted_run_time_s(),
        paper_prw_D_from_v_tau_um2_s=9.9**2 * 1.26 / 3,
    )
    return out


def report(s: dict) -> list:
    """Rows (quantity, reproduction, paper simulation, paper experiment, verdict) and notes."""

    v, D, tau = s["speed_ballistic_um_s"], s["diffusion_um2_s"], s["tau_R_s"]
    rows = [
        ("ballistic speed (um/s)", fmt(v), "9.9", "10.9", compare(v, 9.9)),
        ("effective diffusion D, lags > 3 tau_R (um^2/s)", fmt(D), "5.0", "3.7", compare(D, 5.0)),
        ("crossover time tau_R (s)", fmt(tau, 2), "1.26", "-", compare(tau, 1.26)),
        (
            "D of the PRW fit, v^2 tau_R / 3 (um^2/s)",
            fmt(s["diffusion_prw_um2_s"]),
            "41 (from 9.9 and 1.26)",
            "-",
            compare(s["diffusion_prw_um2_s"], 41.2),
        ),
    ]
    notes = (
        f"The model as specified makes faster swimmers than the paper's 9.9 um/s: one running "
        f"cell alone pushes a 2.2 um bead at f/(6 pi eta R) = "
        f"{s['stokes_speed_one_cell_um_s']:.1f} um/s (Table 1 force, Stokes drag, no drag of "
        f"the attached cells), and two or three cells add up to more on average. The ballistic "
        f"fit ({fmt(v)} um/s) is the RMS speed over short lags, close to the mean chord speed "
        f"{fmt(s['speed_mean_um_s'])} um/s. The reproduction's three MSD numbers are one "
        f"consistent persistent random walk: v^2 tau_R / 3 = {fmt(s['diffusion_prw_um2_s'])} "
        f"um^2/s against the line fit's {fmt(D)} um^2/s. The paper's three numbers are not: "
        f"9.9 um/s and 1.26 s predict 41 um^2/s, eight times its 5.0 um^2/s, so at least one "
        f"of them cannot come from a walk like this one; we do not tune anything to match it. "
        f"Part of the difference is the speed (D grows like v^2), part the persistence "
        f"(tau_R = {fmt(tau, 2)} s here: adapted cells run {fmt(s['adapted_run_time_s'], 2)} s "
        f"on average "
        f"and a bead's tumble only turns its helix axis partly, see Figure 4)."
    )
    return rows, notes
