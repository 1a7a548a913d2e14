"""Figure S2: benchmarks of the signalling pathway alone (paper 2.2, "benchmark tests were
performed to verify the normal behaviors of the model", its refs. 43-44; Figure S2 is only
described in words, so the tests are ours, the classic ones of those references).

Setup: non-moving cells (run speed 0) in a uniform ligand field, driven through the engine
(``engine.init`` / ``engine.advance``), the concentration changed between calls by new
parameters with a new uniform field (``fields.uniform_ligand``, mM); dt = 10 ms, sampled every
0.5 s; cells start adapted at L0.

Tests and their closed forms (MODEL.md section 2; K_R = K_B = 0.008 /s, N = 6,
alpha = 1.7, K_i = 18.2 uM, K_a = 3 mM, beta = 5.18 uM):

a) step 0 -> 10 uM at 20 s and back at 200 s: the activity drops, recovers to
   a0 = K_R / (K_R + K_B) = 0.5 (perfect adaptation), then overshoots on the step down; the
   late recovery is exponential with tau = 1 / ((K_R + K_B) N alpha a0 (1 - a0)) = 24.5 s.
b) exponential ramps L = 0.1 mM exp(+-r t), r = 0.004 /s: the activity settles where
   dm/dt = (dF_L/dt) / alpha, i.e. a* = (K_R - r s(L) / alpha) / (K_R + K_B) with
   s(L) = L / (K_i + L) - L / (K_a + L).
c) adaptation precision: after a step 0 -> L the activity returns to a0 for every L (the
   time it takes grows with the step, since m moves at most K_R per second).
d) dose response: the activity right after a step 0 -> L (one step of dt), against the
   closed form a = 1 / (1 + exp(N F(m_0, L))), and its half-response concentration.
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np

from ..config import Pathway, scenario_from_dict
from ..engine import advance, init
from ..model.fields import uniform_ligand
from ..model.pathway import activity, adaptation_time, adapted_methylation, tumble_bias
from . import common
from .report import compare, fmt

NAME = "figS2"
TITLE = "Signalling pathway benchmarks: step, ramp, adaptation, dose response"
KEYS = (
    "adaptation_time_s",
    "adaptation_time_predicted_s",
    "step_activity_min",
    "ramp_activity",
    "ramp_activity_predicted",
    "adapted_activity",
    "adapted_L_mM",
    "dose_half_uM",
    "dose_half_predicted_uM",
    "tumble_bias_adapted",
    "tumble_bias_predicted",
)

DT_S, SAMPLE_STEPS = 0.01, 50
STEP_MM = 0.01
RAMP_L0_MM, RAMP_RATE = 0.1, 0.004


def _cells(count, L0, seed):

    d = common.scenario(
        "pathway",
        duration=1.0,
        dt=DT_S,
        record_interval=DT_S,
        seed=seed,
        environment={"ligand": {"kind": "uniform", "concentration": L0}},
        free_bacteria=[{"count": count, "run_speed": 0.0, "rotational_diffusion": 0.0}],
    )
    return init(scenario_from_dict(d))


def _drive(params, state, L_of_t, duration_s):
    """Advance, setting L = L_of_t(t) (mM) every 0.5 s; return t (s), mean activity, tumble
    fraction and the first cell's activity, per sample."""

    n = int(round(duration_s / (DT_S * SAMPLE_STEPS)))
    out = np.zeros((n + 1, 3))
    out[0] = state.free.a.mean(), state.free.motor.mean(), state.free.a[0]
    for k in range(n):
        advance(replace(params, ligand=uniform_ligand(L_of_t(k * DT_S * SAMPLE_STEPS))), state, SAMPLE_STEPS)
        out[k + 1] = state.free.a.mean(), state.free.motor.mean(), state.free.a[0]
    return np.arange(n + 1) * DT_S * SAMPLE_STEPS, out


def _pathway_constants():

    p = Pathway()
    return p, p.K_R / (p.K_R + p.K_B)


def closed_form_activity(L, m, p):
    """a(m, L) = 1 / (1 + exp(N (alpha (m0 - m) + ln((1 + L/K_i) / (1 + L/K_a)))))."""

    return activity(m, np.asarray(L, float), p.N, p.alpha, p.m0, p.K_i, p.K_a)


def _fit_tau(t, a, a0, lo=1e-3, hi=0.05):
    """Time constant of the late exponential recovery: slope of ln|a - a0| on lo..hi."""
    d = np.abs(a - a0)
    sel = (d > lo) & (d < hi)
    if sel.sum() < 5:
        return np.nan
    return float(-1.0 / np.polyfit(t[sel], np.log(d[sel]), 1)[0])


def run(ctx: common.Context) -> dict:
    """Simulate, analyse and draw this figure (module doc); return its numbers."""
    with common.one_thread():
        return _run(ctx)


def _run(ctx: common.Context) -> dict:

    p, a0 = _pathway_constants()
    cells = ctx.pick(200, 20)
    dur_step, dur_adapt = ctx.pick(400.0, 300.0), ctx.pick(800.0, 300.0)
    Ls = ctx.pick((0.001, 0.01, 0.1, 1.0, 10.0), (0.01, 1.0))
    ctx.sizes.update(
        cells=cells,
        cells_adaptation_dose=10,
        dt_s=DT_S,
        sample_interval_s=DT_S * SAMPLE_STEPS,
        step_duration_s=dur_step,
        adaptation_duration_s=dur_adapt,
        adaptation_L_mM=list(Ls),
    )
    seed = ctx.seeds(1)[0]
    tau_pred = adaptation_time(p.K_R, p.K_B, p.N, p.alpha, a0)

    # a) step up at 20 s, down at 200 s
    params, state = _cells(cells, 0.0, seed)
    ts, step = _drive(params, state, lambda t: STEP_MM if 20 <= t < 200 else 0.0, dur_step)
    up = (ts > 20) & (ts < 200)
    tau_up = _fit_tau(ts[up] - 20, step[up, 2], a0)
    down = ts > 200
    tau_down = _fit_tau(ts[down] - 200, step[down, 2], a0)
    bias_sim = float(step[(ts > 150) & (ts < 200), 1].mean())

    # b) exponential ramps up (20-170 s) and down (170-320 s) from 0.1 mM
    params, state = _cells(cells, RAMP_L0_MM, seed + 1)

    def L_ramp(t):
        if t < 20:
            return RAMP_L0_MM
        if t < 170:
            return RAMP_L0_MM * np.exp(RAMP_RATE * (t - 20))
        return RAMP_L0_MM * np.exp(RAMP_RATE * (150 - min(t - 170, 150)))

    tr, ramp = _drive(params, state, L_ramp, ctx.pick(400.0, 330.0))
    s_L = lambda L: L / (p.K_i + L) - L / (p.K_a + L)  # noqa: E731
    ramp_sim, ramp_pred = [], []
    for t_end, sign in ((170.0, 1), (320.0, -1)):
        w = (tr > t_end - 30) & (tr <= t_end)
        ramp_sim.append(float(ramp[w, 2].mean()))
        Lm = float(np.mean([L_ramp(t) for t in tr[w]]))
        ramp_pred.append((p.K_R - sign * RAMP_RATE * s_L(Lm) / p.alpha) / (p.K_R + p.K_B))

    # c) adaptation after steps 0 -> L; d) dose response right after the step
    params, state0 = _cells(10, 0.0, seed + 2)  # a and m are deterministic
    adapted, traces = [], []
    for L in Ls:
        st = state0.copy()
        ta, tr_a = _drive(params, st, lambda t, L=L: L, dur_adapt)
        adapted.append(float(tr_a[-1, 2]))
        traces.append(tr_a[:, 2])

    dose_L = np.logspace(-4, 1.5, 40)
    dose = []
    for L in dose_L:
        st = state0.copy()
        advance(replace(params, ligand=uniform_ligand(L)), st, 1)
        dose.append(float(st.free.a[0]))
    dose = np.array(dose)
    m0 = adapted_methylation(0.0, p.N, p.alpha, p.m0, p.K_i, p.K_a, a0)
    fine = np.logspace(-4, 1.5, 400)
    dose_pred = closed_form_activity(fine, m0, p)
    half = lambda L, a: float(np.interp(a0 / 2, a[::-1], L[::-1]) * 1e3)  # noqa: E731

    fig = common.figure(4, size=(3.6, 3.2))
    ax = fig.add_subplot(1, 4, 1)
    ax.plot(ts, step[:, 0], "k-", lw=1, label="activity a")
    ax.plot(ts, step[:, 1], "r-", lw=0.7, alpha=0.7, label="tumble fraction")
    ax.axhline(a0, color="0.6", ls=":")
    common.label(ax, "a", f"step 0 -> {STEP_MM * 1e3:g} uM -> 0")
    ax.set_xlabel("time (s)")
    ax.legend(fontsize=7)
    ax = fig.add_subplot(1, 4, 2)
    ax.plot(tr, ramp[:, 0], "k-", lw=1, label="simulated a")
    for (t_end, _), pr in zip(((170.0, 1), (320.0, -1)), ramp_pred):
        ax.hlines(pr, t_end - 30, t_end, color="b", lw=2)
    ax.plot([], [], "b-", lw=2, label="closed form a*")
    common.label(ax, "b", f"exp. ramps, r = +-{RAMP_RATE} /s")
    ax.set_xlabel("time (s)")
    ax.legend(fontsize=7)
    ax = fig.add_subplot(1, 4, 3)
    for L, y in zip(Ls, traces):
        ax.plot(ta, y, lw=1, label=f"{L:g} mM")
    ax.axhline(a0, color="0.6", ls=":")
    common.label(ax, "c", "adaptation after steps 0 -> L")
    ax.set_xlabel("time (s)")
    ax.set_ylabel("activity a")
    ax.legend(fontsize=6)
    ax = fig.add_subplot(1, 4, 4)
    ax.semilogx(dose_L * 1e3, dose, "ko", ms=3, label="engine")
    ax.semilogx(fine * 1e3, dose_pred, "b-", lw=1, label="closed form")
    common.label(ax, "d", "dose response (cells adapted to 0)")
    ax.set_xlabel("L after the step (uM)")
    ax.set_ylabel("activity a")
    ax.legend(fontsize=7)
    common.save(fig, ctx)
    return {
        "adaptation_time_s": tau_up,
        "adaptation_time_down_s": tau_down,
        "adaptation_time_predicted_s": tau_pred,
        "step_activity_min": float(step[up, 2].min()),
        "step_activity_max_after_down": float(step[down, 2].max()),
        "ramp_rate_per_s": [RAMP_RATE, -RAMP_RATE],
        "ramp_activity": ramp_sim,
        "ramp_activity_predicted": ramp_pred,
        "adapted_L_mM": list(Ls),
        "adapted_activity": adapted,
        "adapted_activity_expected": a0,
        "dose_half_uM": half(dose_L, dose),
        "dose_half_predicted_uM": half(fine, dose_pred),
        "tumble_bias_adapted": bias_sim,
        "tumble_bias_predicted": float(tumble_bias(p.beta * a0, p.g0, p.g1, p.K_D)),
    }


def report(s: dict) -> list:
    """(rows, notes) for REPORT.md: each number beside the paper\'s, verdict, why."""

    rows = [
        (
            "adaptation time after a step (s)",
            f"{fmt(s['adaptation_time_s'])} (up), {fmt(s['adaptation_time_down_s'])} (down)",
            "'normal behaviour'",
            "-",
            compare(s["adaptation_time_s"], s["adaptation_time_predicted_s"], 0.1)
            + f" with the closed form {fmt(s['adaptation_time_predicted_s'])} s",
        ),
        (
            "activity in exponential ramps +- 0.004 /s",
            ", ".join(fmt(x, 3) for x in s["ramp_activity"]),
            "-",
            "-",
            "closed form " + ", ".join(fmt(x, 3) for x in s["ramp_activity_predicted"]),
        ),
        (
            "activity after adapting to L = " + ", ".join(f"{x:g}" for x in s["adapted_L_mM"]) + " mM",
            ", ".join(fmt(x, 3) for x in s["adapted_activity"]),
            "-",
            "-",
            "perfect adaptation: 0.5",
        ),
        (
            "half-response step of the dose response (uM)",
            fmt(s["dose_half_uM"], 2),
            "-",
            "-",
            compare(s["dose_half_uM"], s["dose_half_predicted_uM"], 0.05)
            + f" with the closed form {fmt(s['dose_half_predicted_uM'], 2)} uM",
        ),
        (
            "adapted tumble (CW) bias",
            fmt(s["tumble_bias_adapted"], 3),
            "-",
            "0.16 (beta = 5.18 uM)",
            compare(s["tumble_bias_adapted"], s["tumble_bias_predicted"], 0.15),
        ),
    ]
    notes = (
        "The paper only says the pathway passed benchmark tests (its Figure S2 is not in the "
        "text); we ran the standard ones of its refs. 43-44 through the engine and compare "
        "with the closed forms of the model. The activity adapts perfectly (methylation is "
        "unbounded, so a returns to K_R / (K_R + K_B) at every L), the late recovery has the "
        "linear time constant, the exponential ramps give the predicted shifted activity, and "
        "the dose response of adapted cells follows the MWC curve. Adaptation is slow "
        "(24.5 s; real E. coli adapt in seconds to a minute) because K_R = K_B = 0.008 /s is "
        "the paper's fitted value, and a large step takes minutes (the methylation moves at "
        "most K_R per second: the 10 mM step needs about 3 methyl units)."
    )
    return rows, notes
