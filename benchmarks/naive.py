"""The same model written the way a typical research script would be: a Python loop over
swimmers and bacteria with small NumPy operations (one bacterium at a time).

It is the baseline of ``bench_engine.py``: same physics (pathway, switching, oscillation,
Stokes motion, a linear gradient, a box), its own random numbers (numpy's default_rng), no
compilation. Not used by the package.

    python benchmarks/naive.py [--swimmers 10] [--bacteria 5] [--steps 200]   # its speed alone
"""

from __future__ import annotations

import argparse
import time

import numpy as np
from scipy.spatial.transform import Rotation


def naive_swarm(
    n_swimmers: int, n_bacteria: int, n_steps: int, dt: float = 0.002, R: float = 1.5, seed: int = 0
) -> float:
    """Simulate and return the final mean x (so the work cannot be skipped)."""
    rng = np.random.default_rng(seed)
    eta = 1e-3
    N, alpha, m0, K_i, K_a, K_R, K_B, beta, omega0, g0, g1, K_D = (
        6,
        1.7,
        1.0,
        0.0182,
        3.0,
        0.008,
        0.008,
        5.18,
        1.3,
        40.0,
        40.0,
        3.06,
    )
    low, high = np.zeros(3), np.array([500.0, 500.0, 250.0])
    grad = 0.1e-3
    swimmers = []
    for _ in range(n_swimmers):
        pts = rng.standard_normal((n_bacteria, 3))
        pts /= np.linalg.norm(pts, axis=1, keepdims=True)
        axes = np.cross(pts, rng.standard_normal((n_bacteria, 3)))
        axes /= np.linalg.norm(axes, axis=1, keepdims=True)
        swimmers.append(
            {
                "x": rng.uniform(low + R, high - R),
                "rot": Rotation.random(random_state=rng),
                "r": pts * R,
                "e": axes,
                "m": np.full(n_bacteria, m0),
                "run": rng.random(n_bacteria) > 0.16,
            }
        )
    for _ in range(n_steps):
        for sw in swimmers:
            F = np.zeros(3)
            T = np.zeros(3)
            for i in range(n_bacteria):
                pos = sw["x"] + sw["rot"].apply(sw["r"][i])
                L = max(0.0, grad * pos[0])
                Fe = alpha * (m0 - sw["m"][i]) + np.log(1 + L / K_i) - np.log(1 + L / K_a)
                a = 1 / (1 + np.exp(N * Fe))
                sw["m"][i] += dt * (K_R * (1 - a) - K_B * a)
                dG = g0 / 4 - g1 / 2 * beta * a / (beta * a + K_D)
                k = omega0 * np.exp(-dG) if sw["run"][i] else omega0 * np.exp(dG)
                if rng.random() < 1 - np.exp(-k * dt):
                    sw["run"][i] = not sw["run"][i]
                e = sw["e"][i]
                perp = rng.standard_normal(3) * 0.1 / np.sqrt(2)
                perp -= perp.dot(e) * e
                f_dir = (e + perp) / np.linalg.norm(e + perp)
                perp = rng.standard_normal(3) * 0.1 / np.sqrt(2)
                perp -= perp.dot(e) * e
                t_dir = (e + perp) / np.linalg.norm(e + perp)
                f = 0.3 * f_dir if sw["run"][i] else np.zeros(3)
                F += f
                T += np.cross(sw["r"][i], f) + (0.7 * t_dir if sw["run"][i] else -0.4 * t_dir)
            v = sw["rot"].apply(F) / (6 * np.pi * eta * R)
            w = sw["rot"].apply(T) / (8 * np.pi * eta * R**3)
            sw["x"] = np.clip(sw["x"] + v * dt, low + R, high - R)
            sw["rot"] = Rotation.from_rotvec(w * dt) * sw["rot"]
    return float(np.mean([sw["x"][0] for sw in swimmers]))


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--swimmers", type=int, default=10)
    ap.add_argument("--bacteria", type=int, default=5, help="bacteria per swimmer")
    ap.add_argument("--steps", type=int, default=200)
    a = ap.parse_args()
    t = time.perf_counter()
    naive_swarm(a.swimmers, a.bacteria, a.steps)
    el = time.perf_counter() - t
    n = a.swimmers * a.bacteria * a.steps
    print(f"naive: {a.swimmers} swimmers x {a.bacteria} bacteria, {a.steps} steps: {el:.2f} s")
    print(f"{n / el:.3e} bacterium-steps/s, {el / n * 1e9:.0f} ns per bacterium-step")


if __name__ == "__main__":
    main()
