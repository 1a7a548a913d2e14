"""Sedimentation (extension, docs/extensions.md): a bead's weight less its buoyancy.

A bead of radius R (um) and density rho_b in a fluid of density rho_f (g/cm^3) under the
gravitational acceleration g (a lab-frame vector, m/s^2) feels the constant lab-frame force

    F_g = (rho_b - rho_f) (4/3 pi R^3) g,   in pN: F_g = 1e-3 (rho_b - rho_f) V g  (V in um^3)

(1 g/cm^3 um^3 m/s^2 = 1e3 kg/m^3 1e-18 m^3 m/s^2 = 1e-15 N = 1e-3 pN), added to the bead's
lab-frame force before its mobility (engine step 3), at its centre: no torque. Alone it gives
the Stokes settling velocity

    v_s = mu_t F_g = 2/9 (rho_b - rho_f) g R^2 / eta   (over the translational drag factor)

0.48 um/s for a 2.2 um PMMA bead in water, about 12 um/s for an 11 um one; with Brownian motion
above a reflecting floor the heights follow the barometric law p(h) ~ exp(-h / l),
l = kT / |F_g| (Perrin 1909). The attached cells' own weight (E. coli about 1.1 g/cm^3, about
0.7-1 um^3 each: 0.7-1e-3 pN, against 0.01 pN for a 2.2 um PMMA bead) and the torque of the centre of mass
they shift are left out.
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np

from .option import KernelCode, Option, var

PN_PER_G_CM3_UM3_M_S2 = 1e-3  # pN per (g/cm^3) um^3 (m/s^2)


def buoyant_weight(radius: float, density: float, fluid_density: float, gravity) -> np.ndarray:
    """(3,) lab-frame force (rho_b - rho_f) (4/3 pi R^3) g, pN, of a bead (R in um, densities in
    g/cm^3, g in m/s^2)."""
    volume = 4.0 / 3.0 * math.pi * radius**3
    return PN_PER_G_CM3_UM3_M_S2 * (density - fluid_density) * volume * np.asarray(gravity, float)


def settling_velocity(radius: float, density: float, fluid_density: float, g: float, eta: float) -> float:
    """The Stokes settling speed 2/9 (rho_b - rho_f) g R^2 / eta, um/s (eta in pN s/um^2)."""
    return 2.0 / 9.0 * PN_PER_G_CM3_UM3_M_S2 * (density - fluid_density) * g * radius**2 / eta


class Sedimentation(NamedTuple):
    """The sedimentation option's record."""

    weight: var("(S, 3)", "pN", "lab-frame weight less buoyancy of each bead (0: neutrally buoyant)")


def build(scenario, params, sw, layout) -> Sedimentation:
    rho_f, g = scenario.fluid.density, scenario.environment.gravity
    rows = [
        np.zeros(3) if grp.density is None else buoyant_weight(grp.radius, grp.density_g_cm3, rho_f, g)
        for grp in layout.swimmer_groups
    ]
    return Sedimentation(weight=layout.per_bead(rows, (3,)))


def _kernel_load(s, weight, Flx, Fly, Flz):
    """Kernel, each mobile bead: the weight added to its lab-frame force."""
    Flx, Fly, Flz = Flx + weight[s, 0], Fly + weight[s, 1], Flz + weight[s, 2]
    return Flx, Fly, Flz


def _numpy_load(step, rec):
    """Reference: the weight added to the beads' lab-frame forces (S, 3)."""
    return step._replace(force=step.force + rec.weight)


OPTION = Option(
    name="sedimentation",
    summary="sedimentation: a bead's weight less buoyancy, (rho_b - rho_f) V g, at its centre",
    record=Sedimentation,
    build=build,
    swimmer=KernelCode(active=lambda params, rec: bool(rec.weight.any()), places={"load": _kernel_load}),
    numpy={"load": _numpy_load},
    prefix="sed",
)
