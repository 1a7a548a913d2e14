"""Biology: the chemotaxis pathway, the propulsion of attached cells, microswimmers and free bacteria."""

from __future__ import annotations

from typing import Literal, Union

import numpy as np
from pydantic import Field, field_validator, model_validator

from .common import Vec3, _Model, _unit_vector
from .simulation import MATERIALS, Material


class Pathway(_Model):
    """Chemotaxis signalling pathway (paper Experimental Section, Eq. 5-8; MODEL.md section 2)."""

    N: float = Field(6.0, gt=0, description="receptors per MWC cluster (6 Tar, 13 Tsr)")
    alpha: float = Field(1.7, gt=0, description="free energy per methyl group, kT")
    m0: float = Field(1.0, description="methylation offset m0")
    K_a: float = Field(3.0, gt=0, description="ligand dissociation constant of active receptors, mM")
    K_i: float = Field(0.0182, gt=0, description="ligand dissociation constant of inactive receptors, mM")
    K_R: float = Field(0.008, ge=0, description="methylation rate, 1/s (paper: fitted)")
    K_B: float = Field(0.008, ge=0, description="demethylation rate, 1/s (paper: fitted)")
    beta: float = Field(
        5.18, gt=0, description="CheY-P per unit kinase activity, uM (REFERENCE.md: adapted Yp = 2.59 uM)"
    )
    omega0: float = Field(1.3, ge=0, description="motor switching attempt rate, 1/s")
    g0: float = Field(40.0, description="motor free-energy scale g0, kT")
    g1: float = Field(40.0, description="motor free-energy scale g1, kT")
    K_D: float = Field(3.06, gt=0, description="CheY-P dissociation constant of the motor, uM")
    # ---- extensions (docs/extensions.md); the defaults are the paper's Tar cluster ----
    EXTENSIONS = ("receptors", "tsr_N", "tsr_K_i", "tsr_K_a", "K_shift")
    receptors: Literal["tar", "tsr", "mixture"] = Field(
        "tar",
        description="receptor cluster: 'tar' (N receptors with K_i, K_a: the paper), 'tsr' (tsr_N receptors with "
        "tsr_K_i, "
        "tsr_K_a), 'mixture' (N Tar and tsr_N Tsr in one MWC cluster: N_tot F = N f_Tar + tsr_N f_Tsr)",
    )
    tsr_N: float = Field(
        13.0, gt=0, description="Tsr receptors per cluster (paper: 13), for receptors = 'tsr' or 'mixture'"
    )
    tsr_K_i: float = Field(
        100.0,
        gt=0,
        description="ligand dissociation constant of inactive Tsr, mM (Keymer et al. 2006, MeAsp: 100 mM; "
        "aspartate hardly binds Tsr)",
    )
    tsr_K_a: float = Field(
        1.0e6, gt=0, description="ligand dissociation constant of active Tsr, mM (Keymer et al. 2006, MeAsp: 1e6 mM)"
    )
    K_shift: float = Field(
        1.0,
        gt=0,
        description="factor on every K_i and K_a (dimensionless): the paper's shift of the dissociation "
        "constants 'to match the most sensitive ligand concentration'; moves the dose response along L by this factor",
    )

    @model_validator(mode="after")
    def _rates(self) -> "Pathway":
        if self.K_R + self.K_B <= 0:
            raise ValueError("K_R + K_B must be > 0 (the adapted activity K_R/(K_R+K_B) is undefined otherwise)")
        tsr = {"tsr_N", "tsr_K_i", "tsr_K_a"} & self.model_fields_set
        if self.receptors == "tar" and tsr:
            raise ValueError(
                f"{', '.join(sorted(tsr))} only apply with receptors = 'tsr' or 'mixture' (receptors is 'tar')"
            )
        if self.receptors == "tsr" and {"N", "K_i", "K_a"} & self.model_fields_set:
            raise ValueError(
                "with receptors = 'tsr' the cluster is tsr_N receptors with tsr_K_i, tsr_K_a; N, K_i, K_a are Tar's "
                "(use receptors = 'mixture' for both)"
            )
        return self

    def cluster(self) -> tuple[float, float, float, float, float, float]:
        """(N_total, K_i, K_a, w_Tsr, K_i Tsr, K_a Tsr) of the cluster, K_shift applied: the ligand
        energy per receptor is (1 - w) ln((1 + L/K_i)/(1 + L/K_a)) + w ln((1 + L/K_i')/(1 + L/K_a')),
        w = 0 for one species."""
        s = self.K_shift
        if self.receptors == "tar":
            return self.N, self.K_i * s, self.K_a * s, 0.0, 1.0, 1.0
        if self.receptors == "tsr":
            return self.tsr_N, self.tsr_K_i * s, self.tsr_K_a * s, 0.0, 1.0, 1.0
        n = self.N + self.tsr_N
        return n, self.K_i * s, self.K_a * s, self.tsr_N / n, self.tsr_K_i * s, self.tsr_K_a * s


InitialMotor = Literal["stationary", "run", "tumble"]
Strain = Literal["wild_type", "smooth", "tumbly"]
_STRAIN_DOC = (
    "'wild_type' (the pathway switches the motor), 'smooth' (non-tumbling mutant, e.g. cheY: motor locked "
    "in run) or 'tumbly' (e.g. cheZ with saturating CheY-P: motor locked in tumble); the pathway still runs. "
    "Extension, docs/extensions.md"
)


def _check_strain(strain: str, initial_motor: str, where: str) -> None:
    locked = {"smooth": "run", "tumbly": "tumble"}.get(strain)
    if locked and initial_motor not in ("stationary", locked):
        raise ValueError(
            f"{where}strain = '{strain}' locks the motor in {locked}; initial_motor = '{initial_motor}' contradicts it "
            f"(leave it out or set '{locked}')"
        )


class Propulsion(_Model):
    """Force and motor torque of an attached bacterium (paper Table 1; MODEL.md section 1)."""

    run_force: float = Field(0.3, ge=0, description="propulsive force while running, pN")
    tumble_force: float = Field(0.0, ge=0, description="propulsive force while tumbling, pN")
    run_torque: float = Field(0.7, ge=0, description="motor reaction torque while running, pN um (along +e)")
    tumble_torque: float = Field(0.4, ge=0, description="motor reaction torque while tumbling, pN um (along -e)")
    force_oscillation: float = Field(
        0.1, ge=0, lt=1, description="RMS of the perpendicular force wobble relative to |f| (paper: about 10%)"
    )
    torque_oscillation: float = Field(
        0.1, ge=0, lt=1, description="RMS of the perpendicular torque wobble relative to |tau|"
    )
    # ---- extension (docs/extensions.md); the default is the paper's white noise ----
    EXTENSIONS = ("oscillation_correlation_time", "flagella", "bundle_length", "tumble_swivel_diffusion")
    oscillation_correlation_time: float | None = Field(
        None,
        gt=0,
        description="correlation time tau_c of the force and torque wobbles, s: their Gaussian components follow an "
        "Ornstein-Uhlenbeck process (stationary s.d. as above, autocorrelation exp(-|t|/tau_c)); none = the "
        "paper's white noise, "
        "redrawn every step",
    )
    flagella: Literal["stiff", "soft"] = Field(
        "stiff",
        description="'stiff': force and motor torque along the fixed cell axis (paper); 'soft': the bundle is a hinged "
        "rod of length bundle_length that trails in the flow past its attachment point (flagella.py)",
    )
    bundle_length: float | None = Field(
        None,
        gt=0,
        description="soft flagella: length L of the trailing bundle, um (it turns toward the flow g as "
        "d theta/dt = -(3 |g| / 2L) sin theta; E. coli's filaments: 7.3 +- 2.3 um, Turner et al. 2000); needed "
        "with flagella = 'soft'",
    )

    tumble_swivel_diffusion: float = Field(
        0.0,
        ge=0,
        description="tumble swivel: while a cell tumbles, its frame turns about the bead's surface normal at its "
        "attachment point by in-plane rotational diffusion with this coefficient D, rad^2/s (tumbles as active "
        "rotational diffusion: Saragosti, Silberzan and Buguin 2012); 0 = the paper's fixed axis; about 8 rad^2/s "
        "would turn an attached cell as much as a free one turns itself (<cos> = exp(-D tau) = 0.33 over a 0.14 s "
        "tumble, Berg and Brown 1972): an estimate, not a measurement on attached cells; plausible 0 to ~15 rad^2/s "
        "(docs/extensions.md)",
    )

    @model_validator(mode="after")
    def _flagella(self) -> "Propulsion":
        if self.flagella == "soft" and self.bundle_length is None:
            raise ValueError(
                "flagella = 'soft' needs bundle_length (um), the length of the trailing bundle "
                "(E. coli's filaments are 7.3 +- 2.3 um long, Turner et al. 2000)"
            )
        if self.flagella == "stiff" and self.bundle_length is not None:
            raise ValueError("bundle_length only applies to flagella = 'soft' (a stiff bundle keeps its axis)")
        return self


class StartRegion(_Model):
    """A region where bodies start uniformly at random, in the lab frame, with or without a box: a box
    ``{low = [x, y, z], high = [x, y, z]}`` or a ball ``{center = [x, y, z], radius = R}``, um. In open
    fluid this seeds a population around a microscope's view (``microswim.observation``), so that bodies
    enter and leave it as in an experiment."""

    low: Vec3 | None = Field(None, description="box region: low corner, um")
    high: Vec3 | None = Field(None, description="box region: high corner, um")
    center: Vec3 | None = Field(None, description="ball region: centre, um")
    radius: float | None = Field(None, gt=0, description="ball region: radius, um")

    @model_validator(mode="after")
    def _shape(self) -> "StartRegion":
        box, ball = (self.low is not None, self.high is not None), (self.center is not None, self.radius is not None)
        if not (all(box) and not any(ball)) and not (all(ball) and not any(box)):
            raise ValueError("a start region is either {low, high} (a box, um) or {center, radius} (a ball, um)")
        if all(box) and not all(hi > lo for lo, hi in zip(self.low, self.high)):
            raise ValueError(f"every component of high {list(self.high)} must exceed low {list(self.low)}")
        return self

    def bounds(self) -> tuple[np.ndarray, np.ndarray]:
        """The region's bounding box (low, high), um."""
        if self.low is not None:
            return np.asarray(self.low, float), np.asarray(self.high, float)
        c = np.asarray(self.center, float)
        return c - self.radius, c + self.radius


PositionSpec = Union[Literal["random"], Vec3, list[Vec3], StartRegion]


class CellShape(_Model):
    """The attached cells' bodies (and bundles) for the cluster mobility (extension; docs/mobility.md)."""

    length: float = Field(
        2.5, gt=0, le=20.0, description="cell body length (prolate spheroid), um (E. coli 2-3 um; Bionumbers 100002)"
    )
    width: float = Field(0.88, gt=0, le=5.0, description="cell body width, um (E. coli 0.8-1 um)")
    bundle_length: float = Field(
        0.0,
        ge=0,
        le=30.0,
        description="flagellar bundle behind each cell as a slender body of touching blobs, um (0: none; E. coli "
        "about 7.3 um, Turner, Ryu and Berg 2000)",
    )
    bundle_width: float = Field(0.4, gt=0, le=2.0, description="bundle thickness, um")


class Microswimmers(_Model):
    """A group of identical-design microswimmers: a bead of radius R with n attached bacteria."""

    EXTENSIONS = (
        "brownian",
        "drag_factor_translation",
        "drag_factor_rotation",
        "strain",
        "signalling",
        "wall_hydrodynamics",
        "mobility",
    )

    count: int = Field(ge=1, description="number of microswimmers in the group")
    radius: float = Field(1.1, gt=0, description="bead radius R, um (paper Fig. 3: 2.2 um diameter)")
    bacteria: Union[int, tuple[int, int]] = Field(
        1, description="bacteria per bead: a number, or [min, max] drawn uniformly (inclusive)"
    )
    attachment: Literal["random", "explicit"] = Field("random", description="random attachment or explicit points/axes")
    tilt_max_deg: float = Field(
        0.0, ge=0, lt=90, description="random outward tilt of each cell axis, uniform in [0, tilt_max_deg], degrees"
    )
    points: tuple[Vec3, ...] | None = Field(
        None, description="explicit attachment directions in the body frame (scaled to the sphere)"
    )
    axes: tuple[Vec3, ...] | None = Field(
        None, description="explicit cell axes in the body frame (normalised); left out with soft flagella"
    )
    position: PositionSpec | None = Field(
        None,
        description="'random' (uniform in the box), one [x,y,z] for all, one per swimmer, or a start region "
        "({low, high} or {center, radius}, um; open fluid too); default random in a box, origin without one",
    )
    orientation: Literal["random", "identity"] = Field("random", description="initial body orientation")
    initial_motor: InitialMotor = Field(
        "stationary",
        description="initial motor state: drawn from the stationary probabilities, or all run / all tumble",
    )
    propulsion: Propulsion = Field(default_factory=Propulsion)
    # ---- extensions (docs/extensions.md); the defaults are the paper's model ----
    brownian: bool = Field(
        False,
        description="thermal translational and rotational diffusion of the bead, Stokes-Einstein "
        "D = kT mu_t, D_r = kT mu_r at fluid.temperature and viscosity (mu including the drag factors); um^2/s, "
        "rad^2/s",
    )
    drag_factor_translation: float = Field(
        1.0,
        gt=0,
        description="translational drag of bead + attached cells relative to the bare "
        "bead's 6 pi eta R (dimensionless; the paper's 'empirical size factor'; 1 = paper)",
    )
    drag_factor_rotation: float = Field(
        1.0, gt=0, description="rotational drag relative to the bare bead's 8 pi eta R^3 (dimensionless; 1 = paper)"
    )
    strain: Strain = Field("wild_type", description="bacterial strain: " + _STRAIN_DOC)
    signalling: Literal["individual", "shared"] = Field(
        "individual",
        description="'individual': each cell's pathway senses at its attachment point (paper); 'shared': one pathway "
        "state (m, a, CheY-P) per bead sensing at the bead centre, driving every cell's own motor",
    )
    magnetic_moment: Vec3 | None = Field(
        None,
        description="body-frame magnetic moment, pN um / mT (= 1e-15 A m^2); needs "
        "[environment.magnetic_field]; torque m x B",
    )
    wall_hydrodynamics: bool = Field(
        False,
        description="leading-order hydrodynamic mobility reductions near the box walls "
        "(Faxen parallel, Lorentz/Brenner normal, Goldman-Cox-Brenner rotation; factors of the bulk "
        "mobility, dimensionless; docs/extensions.md); needs [environment.box]",
    )
    mobility: Literal["sphere", "cluster"] = Field(
        "sphere",
        description="'sphere' (the paper's): the bead's Stokes mobility 1/(6 pi eta R), 1/(8 pi eta R^3) over the drag "
        "factors; 'cluster': each bead's 6x6 mobility from its own shape (bead and cell bodies, rigid multiblob; "
        "docs/mobility.md), computed at set-up",
    )
    cells: CellShape | None = Field(
        None, description="the attached cells' bodies for mobility = 'cluster' (none: the defaults of [cells])"
    )
    density: float | Material | None = Field(
        None,
        description="bead density for sedimentation, g/cm^3, or a material: 'pmma' (1.18), 'polystyrene' (1.05), "
        "'silica' (2.0); the bead's weight less buoyancy (rho - fluid.density) (4/3 pi R^3) g acts along "
        "environment.gravity; none (the paper's model): neutrally buoyant",
    )

    @field_validator("density")
    @classmethod
    def _density(cls, v):
        if isinstance(v, float) and not 0.0 < v <= 25.0:
            raise ValueError(f"must be a density in (0, 25] g/cm^3 or one of {sorted(MATERIALS)}, got {v}")
        return v

    @property
    def density_g_cm3(self) -> float | None:
        """The bead's density in g/cm^3 (a material's value), or None (neutrally buoyant)."""
        return MATERIALS[self.density] if isinstance(self.density, str) else self.density

    @field_validator("bacteria")
    @classmethod
    def _bacteria(cls, v):
        if isinstance(v, int):
            if v < 1:
                raise ValueError(f"must be >= 1, got {v}")
        else:
            lo, hi = v
            if not 1 <= lo <= hi:
                raise ValueError(f"[min, max] needs 1 <= min <= max, got {list(v)}")
        return v

    @model_validator(mode="after")
    def _explicit(self) -> "Microswimmers":
        if self.attachment == "explicit":
            soft = self.propulsion.flagella == "soft"
            if soft and self.axes is not None:
                raise ValueError(
                    "explicit 'axes' conflict with propulsion.flagella = 'soft': a soft bundle takes its "
                    "direction from "
                    "the flow, not from a fixed axis; leave 'axes' out (the bundles start tangent to the bead in "
                    "random "
                    "directions) or use flagella = 'stiff'"
                )
            if self.points is None or (self.axes is None and not soft):
                raise ValueError("attachment = 'explicit' needs both 'points' and 'axes'")
            if self.axes is not None and len(self.points) != len(self.axes):
                raise ValueError(
                    f"'points' ({len(self.points)}) and 'axes' ({len(self.axes)}) must have the same length"
                )
            if not isinstance(self.bacteria, int) or self.bacteria != len(self.points):
                raise ValueError(
                    f"with explicit attachment, 'bacteria' must equal the number of points ({len(self.points)})"
                )
            for i, p in enumerate(self.points):
                _unit_vector(p, f"points[{i}]")
            for i, a in enumerate(self.axes or ()):
                _unit_vector(a, f"axes[{i}]")
        elif self.points is not None or self.axes is not None:
            raise ValueError("'points' and 'axes' are only allowed with attachment = 'explicit'")
        if isinstance(self.position, list) and len(self.position) != self.count:
            raise ValueError(f"'position' lists {len(self.position)} positions for count = {self.count}")
        _check_strain(self.strain, self.initial_motor, "")
        self._check_cluster()
        return self

    @property
    def cell_shape(self) -> CellShape:
        """The cells' bodies for the cluster mobility (the defaults when ``cells`` is not given)."""
        return self.cells or CellShape()

    def _check_cluster(self) -> None:
        """mobility = 'cluster' replaces the drag factors and assumes cells fixed on the bead."""
        if self.mobility != "cluster":
            if self.cells is not None:
                raise ValueError("'cells' describes the cells' bodies for mobility = 'cluster'; this group is 'sphere'")
            return
        factors = {
            "drag_factor_translation": self.drag_factor_translation,
            "drag_factor_rotation": self.drag_factor_rotation,
        }
        for name, value in factors.items():
            if value != 1.0:
                raise ValueError(
                    f"{name} = {value} cannot be combined with mobility = 'cluster': the cluster's own drag replaces "
                    "the factors; leave them at 1 or use mobility = 'sphere'"
                )
        moving = {
            "propulsion.flagella = 'soft'": self.propulsion.flagella == "soft",
            "propulsion.tumble_swivel_diffusion > 0": self.propulsion.tumble_swivel_diffusion > 0,
            "wall_hydrodynamics": self.wall_hydrodynamics,
        }
        for what, on in moving.items():
            if on:
                raise ValueError(
                    f"{what} cannot be combined with mobility = 'cluster' (refused): the cluster's mobility is "
                    "computed once, at set-up, for cells fixed on the bead in bulk fluid, while soft flagella and the "
                    "swivel move the cells and the wall corrections are a sphere's; use mobility = 'sphere' with them"
                )


class FreeBacteria(_Model):
    """Free-swimming E. coli on the same pathway (MODEL.md section 3).

    Defaults: run speed 20 um/s (MODEL.md; Berg and Brown 1972 report 14-30 um/s); no motion
    while tumbling; at each run->tumble switch the direction turns by an angle drawn from a
    normal distribution of mean 68 deg and s.d. 36 deg folded into [0, 180] deg (Berg and Brown
    1972), about a uniformly random azimuth; rotational diffusion 0.062 rad^2/s during runs
    (Berg, "E. coli in Motion").
    """

    EXTENSIONS = ("brownian", "brownian_radius", "strain")

    count: int = Field(ge=1, description="number of free bacteria")
    run_speed: float = Field(20.0, ge=0, description="swimming speed while running, um/s")
    tumble_speed: float = Field(0.0, ge=0, description="speed while tumbling, um/s")
    rotational_diffusion: float = Field(
        0.062, ge=0, description="rotational diffusion coefficient during runs, rad^2/s"
    )
    tumble_angle_mean_deg: float = Field(68.0, ge=0, le=180, description="mean turn angle of a tumble, degrees")
    tumble_angle_sd_deg: float = Field(36.0, ge=0, description="s.d. of the turn angle, degrees")
    position: PositionSpec | None = Field(
        None, description="as for microswimmers: random, one [x,y,z] for all, one per cell, or a start region, um"
    )
    initial_motor: InitialMotor = Field("stationary", description="initial motor state")
    # ---- extensions (docs/extensions.md); the defaults are the paper's model ----
    brownian: bool = Field(
        False,
        description="thermal translational diffusion of the cell, D = kT / (6 pi eta a), "
        "a = brownian_radius, at fluid.temperature and viscosity; um^2/s",
    )
    brownian_radius: float = Field(
        1.0,
        gt=0,
        description="Stokes radius a of the cell body for its translational diffusion, um "
        "(1 um gives D = 0.21 um^2/s at 20 C in water)",
    )
    strain: Strain = Field("wild_type", description="bacterial strain: " + _STRAIN_DOC)

    @model_validator(mode="after")
    def _strain(self) -> "FreeBacteria":
        _check_strain(self.strain, self.initial_motor, "")
        return self
