"""The scenario schema: one frozen dataclass per section of a ``config/*.yaml`` file, each
field with its rule (type, range, unit; :func:`~rotor_rig.config.validation.num`), each
section with its cross-field ``check``. No physical parameter has a default: the file
states them all. Derived quantities (masses, inertias, contact radii, preload approach δ0)
are properties computed from the stated values.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, Literal

from .validation import ConfigError, num

# One numbering wherever a user meets a bearing (config, channel and joint names, node
# parameters): docs/model.md §1.
BEARING_NUMBERING = ("bearings are numbered 1 and 2 along the shaft (1 at rotor.bearing_positions[0]), "
                     "as in the channel names bearing1_…, cage_1")

__all__ = [
    "BEARING_NUMBERING",
    "MAX_STEP",
    "BackgroundConfig",
    "BearingConfig",
    "CageConfig",
    "ContactConfig",
    "DamageConfig",
    "DiscConfig",
    "FrictionConfig",
    "GravityConfig",
    "GrowthConfig",
    "HousingConfig",
    "ImbalanceConfig",
    "LoadConfig",
    "MaterialConfig",
    "OuterRingConfig",
    "RaceWavinessConfig",
    "RigConfig",
    "RotorConfig",
    "ScenarioConfig",
    "ShaftConfig",
    "SimulationConfig",
    "WavinessConfig",
]


@dataclass(frozen=True)
class MaterialConfig:
    """Steel of shaft, disc, balls and rings (Table 1)."""
    youngs_modulus: float = num("Pa", gt=0)
    poisson_ratio: float = num("-", gt=-1.0, lt=0.5)
    density: float = num("kg/m^3", gt=0)


@dataclass(frozen=True)
class GravityConfig:
    magnitude: float = num("m/s^2", ge=0, doc="0 switches gravity off")
    direction: tuple[float, float] = num("-", length=2, doc="unit vector in the X-Y plane")

    def check(self, path: str) -> None:
        n = math.hypot(*self.direction)
        if abs(n - 1.0) > 1e-9:
            raise ConfigError(f"{path}.direction", list(self.direction), "must be a unit vector (|d| = 1)")

    @property
    def vector(self) -> tuple[float, float]:
        """Gravitational acceleration (g_X, g_Y) in m/s²."""
        return (self.magnitude * self.direction[0], self.magnitude * self.direction[1])


@dataclass(frozen=True)
class ShaftConfig:
    diameter: float = num("m", gt=0)
    length: float = num("m", gt=0)
    flexible_modes: int = num("-", ge=0, le=200, doc="free-free flexible modes per plane (N)")
    basis: Literal["free_free", "free_free_attachment"] = num(
        doc="free_free: rigid + N free-free modes (paper); free_free_attachment: plus one "
            "residual-flexibility attachment mode per bearing section")
    modal_damping: float = num("- or 1/s", ge=0, le=1000,
                               doc="Table 1's modal damping coefficient, read as modal_damping_reading says")
    modal_damping_reading: Literal["ratio", "mass_normalised_coefficient"] = num(
        doc="ratio: ζ on each flexible free-free mode (c_n = 2ζω_n m_n); mass_normalised_coefficient: "
            "the value in 1/s on the mass-normalised modal velocities (c_n = value·m_n, ζ_n = value/(2ω_n)); "
            "docs/model.md §2.2")

    def check(self, path: str) -> None:
        if self.modal_damping_reading == "ratio" and self.modal_damping >= 1.0:
            raise ConfigError(f"{path}.modal_damping", self.modal_damping,
                              "must be < 1 when modal_damping_reading is ratio (a damping ratio ζ)")


@dataclass(frozen=True)
class DiscConfig:
    position: float = num("m", ge=0, doc="distance from the shaft's end (z)")
    diameter: float = num("m", gt=0)
    thickness: float = num("m", gt=0)
    bore_diameter: float = num("m", ge=0, doc="0 = solid disc")

    def check(self, path: str) -> None:
        if self.bore_diameter >= self.diameter:
            raise ConfigError(f"{path}.bore_diameter", self.bore_diameter,
                              f"must be < diameter ({self.diameter} m)")

    def mass(self, density: float) -> float:
        """Disc mass m_d (kg) of the annulus."""
        return density * math.pi / 4 * (self.diameter**2 - self.bore_diameter**2) * self.thickness

    def inertias(self, density: float) -> tuple[float, float]:
        """(I_x, I_z) in kg m²: diametral and polar moments of the annulus about its centre."""
        m = self.mass(density)
        r2 = (self.diameter**2 + self.bore_diameter**2) / 4  # R_o² + R_i²
        return m * (3 * r2 + self.thickness**2) / 12, m * r2 / 2


@dataclass(frozen=True)
class ImbalanceConfig:
    mass: float = num("kg", ge=0)
    radius: float = num("m", ge=0, doc="eccentricity ε")
    phase_deg: float = num("deg", ge=-360, le=360, doc="body angle Δθ")
    position: float = num("m", ge=0)


@dataclass(frozen=True)
class RotorConfig:
    shaft: ShaftConfig
    bearing_positions: tuple[float, ...] = num("m", length=2, doc="z of the two bearings")
    discs: tuple[DiscConfig, ...]
    imbalances: tuple[ImbalanceConfig, ...]
    imbalance_model: Literal["exact", "paper"] = num(
        doc="exact: point mass in the kinetic energy; paper: centrifugal force only (eq. 11)")

    def check(self, path: str) -> None:
        length = self.shaft.length
        for i, z in enumerate(self.bearing_positions):
            if not 0.0 <= z <= length:
                raise ConfigError(f"{path}.bearing_positions[{i}]", z, f"must lie on the shaft, 0 ≤ z ≤ {length} m")
        if self.bearing_positions[0] >= self.bearing_positions[1]:
            raise ConfigError(f"{path}.bearing_positions", list(self.bearing_positions),
                              "must be increasing and distinct")
        for kind, items in (("discs", self.discs), ("imbalances", self.imbalances)):
            for i, item in enumerate(items):
                if not 0.0 <= item.position <= length:
                    raise ConfigError(f"{path}.{kind}[{i}].position", item.position,
                                      f"must lie on the shaft, 0 ≤ z ≤ {length} m")


@dataclass(frozen=True)
class CageConfig:
    mass: float = num("kg", gt=0)
    moment_of_inertia: float = num("kg m^2", gt=0)
    pocket_clearance: float = num("m", gt=0, doc="total ball-pocket clearance c_p")
    pocket_shape: Literal["flat", "spherical"] = num(
        doc="the pocket the lubricant film sees (with contact.oil_viscosity > 0): flat, the paper's two flat "
            "sides (the sphere-plane film 6πηr_b²/h); spherical, a pressed-steel cage's pocket of radius "
            "r_b + c_p/2 conforming to the ball (6πηR_e²/h, R_e = r_b R_p/(R_p − r_b): docs/model.md §3.17). "
            "The contact law (stiffness_cage) is the same for both")
    guidance_stiffness: float = num("N/m", ge=0, doc="k_g, cage centre to inner ring")
    guidance_damping: float = num("N s/m", ge=0, doc="c_g")
    rotational_damping: float = num("N m s", ge=0, doc="c_r (θ̇ − θ̇_c)")


@dataclass(frozen=True)
class RaceWavinessConfig:
    """One race's radius profile r + Σ A_k cos(k φ + ψ_k) over its body angle φ (docs/model.md §3.10)."""
    orders: tuple[int, ...] = num("-", ge=1, le=200, doc="lobes per turn k (distinct); [] = a round race")
    amplitudes: tuple[float, ...] = num("m", ge=0, le=1e-4, doc="A_k, one per order")
    phases_deg: tuple[float, ...] = num("deg", ge=-360, le=360, doc="ψ_k, one per order")

    def check(self, path: str) -> None:
        if len(set(self.orders)) != len(self.orders):
            raise ConfigError(f"{path}.orders", list(self.orders), "orders must be distinct")
        for key in ("amplitudes", "phases_deg"):
            if len(getattr(self, key)) != len(self.orders):
                raise ConfigError(f"{path}.{key}", list(getattr(self, key)),
                                  f"needs one value per order ({len(self.orders)} orders)")


@dataclass(frozen=True)
class WavinessConfig:
    """Race waviness, the distributed imperfection of a healthy bearing (docs/model.md §3.10)."""
    inner: RaceWavinessConfig
    outer: RaceWavinessConfig


@dataclass(frozen=True)
class BearingConfig:
    designation: str = num(doc="catalogue type: with bearing.geometry catalogue the catalogue row the dimensions come "
                               "from (the loader fills them in), with stated a label (docs/model.md §3.16)")
    outer_diameter: float = num("m", gt=0)
    width: float = num("m", gt=0)
    ball_count: int = num("-", ge=3, le=64)
    ball_diameter: float = num("m", gt=0)
    inner_race_contact_diameter: float = num("m", gt=0)
    outer_race_contact_diameter: float = num("m", gt=0)
    inner_groove_radius: float = num("m", gt=0)
    outer_groove_radius: float = num("m", gt=0)
    clearance: float = num(
        "m", ge=0, le=1e-4,
        doc="diametral radial clearance P_d = d_o − d_i − 2D of the unmounted bearing (docs/model.md §3.12); 0: none, "
            "the paper's preloaded bearing. A 6202's ISO 5753-1 groups (bore 10–18 mm): C2 0–9 µm, CN 3–18 µm, "
            "C3 11–25 µm, C4 18–33 µm. With P_d > 0 every race contact starts P_d/4 open (contact.preload must be 0)")
    ball_diameter_variation: float = num(
        "m", ge=0, le=2e-5,
        doc="the spread of the ball set's mean diameters, largest − smallest (ISO 3290-1 lot diameter variation "
            "V_DwL: grade G10 0.5 µm, G16 0.8 µm, G28 1.4 µm); the set's diameters evenly spaced over it, in the order "
            "of ball_set_seed (docs/model.md §3.15); 0: equal balls")
    ball_set_seed: int = num("-", ge=0, le=2**31 - 1, doc="the order of the balls' diameters round the cage")
    ball_model: Literal["dynamic", "quasi_static"] = num(
        doc="dynamic: every ball a planar rigid body (the paper); quasi_static: massless balls on a "
            "kinematic cage, one Hertz contact pair in series per ball (the fast preset)")
    cage: CageConfig
    waviness: WavinessConfig

    def check(self, path: str) -> None:
        for race in ("inner", "outer"):
            amps = getattr(self.waviness, race).amplitudes
            if sum(amps) >= 0.5 * self.ball_radius:
                raise ConfigError(f"{path}.waviness.{race}.amplitudes", list(amps),
                                  f"must add up to < half the ball radius ({0.5 * self.ball_radius:.6g} m)")
        gap = (self.outer_race_contact_diameter - self.inner_race_contact_diameter) / 2
        if gap <= 0:
            raise ConfigError(f"{path}.outer_race_contact_diameter", self.outer_race_contact_diameter,
                              f"must exceed inner_race_contact_diameter ({self.inner_race_contact_diameter} m)")
        if self.ball_diameter > gap * (1 + 1e-9):
            raise ConfigError(f"{path}.ball_diameter", self.ball_diameter,
                              f"ball set does not fit between the races: must be ≤ (d_o − d_i)/2 = {gap:.6g} m")
        if self.outer_race_contact_diameter >= self.outer_diameter:
            raise ConfigError(f"{path}.outer_race_contact_diameter", self.outer_race_contact_diameter,
                              f"must be < outer_diameter ({self.outer_diameter} m)")
        chord = self.pitch_diameter * math.sin(math.pi / self.ball_count)
        if self.ball_diameter + self.cage.pocket_clearance >= chord:
            raise ConfigError(f"{path}.ball_count", self.ball_count,
                              f"ball set does not fit around the pitch circle: ball spacing {chord:.6g} m must "
                              f"exceed ball_diameter + pocket_clearance")
        for key in ("inner_groove_radius", "outer_groove_radius"):
            if getattr(self, key) <= self.ball_diameter / 2:
                raise ConfigError(f"{path}.{key}", getattr(self, key),
                                  f"must exceed the ball radius ({self.ball_diameter / 2:.6g} m)")

    @property
    def ball_radius(self) -> float:
        return self.ball_diameter / 2

    @property
    def inner_race_radius(self) -> float:
        """r_i, inner race contact radius (m)."""
        return self.inner_race_contact_diameter / 2

    @property
    def outer_race_radius(self) -> float:
        """r_o, outer race contact radius (m)."""
        return self.outer_race_contact_diameter / 2

    @property
    def pitch_diameter(self) -> float:
        return (self.inner_race_contact_diameter + self.outer_race_contact_diameter) / 2

    @property
    def cage_ratio(self) -> float:
        """ξ = r_i/(r_i + r_o): the kinematic cage's speed over the shaft's (rolling without slip,
        outer ring still; docs/model.md §3.8)."""
        return self.inner_race_radius / (self.inner_race_radius + self.outer_race_radius)

    def ball_mass(self, density: float) -> float:
        return density * math.pi / 6 * self.ball_diameter**3

    def ball_inertia(self, density: float) -> float:
        return 0.4 * self.ball_mass(density) * self.ball_radius**2


@dataclass(frozen=True)
class FrictionConfig:
    """Kragelsky law μ(s) = sign(s)[(a + b|s|) e^(−c|s|) + d] (paper eq. 25)."""
    a: float = num("-", doc="-0.1 in the paper")
    b: float = num("s/m")
    c: float = num("s/m", gt=0)
    d: float = num("-", ge=0, doc="large-slip coefficient")


@dataclass(frozen=True)
class ContactConfig:
    preload: float = num("N", ge=0, doc="F_p in every race contact at the paper start")
    stiffness_inner: float = num("N/m^1.5", gt=0, doc="κ ball-inner race: stated, or derived from the geometry and "
                                                     "material by contact.stiffness_model hertz (docs/model.md §3.16)")
    stiffness_outer: float = num("N/m^1.5", gt=0, doc="κ ball-outer race (as stiffness_inner)")
    stiffness_cage: float = num("N/m^1.5", gt=0, doc="κ ball-cage pocket")
    damping: float = num("N s/m", ge=0, doc="c in N = κδ^1.5 H(δ) + c δ̇")
    damping_model: Literal["paper", "in_contact"] = num(
        doc="paper: damping regardless of clearance; in_contact: c δ̇ H(δ), and across a gap the lubricant "
            "film's (oil_viscosity)")
    oil_viscosity: float = num("Pa s", ge=0, le=10,
                               doc="dynamic viscosity η of the lubricant: with damping_model in_contact, a "
                                   "ball closing on a race or a pocket wall across a gap h meets the squeeze "
                                   "film's min(c, 6πηR_xR_y/h) δ̇ (docs/model.md §3.13); 0: dry")
    causality: Literal["geometric", "integrated"] = num(
        doc="geometric: each contact's δ from the bodies' positions (docs/model.md §3); integrated: every race "
            "and pocket contact's δ a state, δ̇ integrated from the bodies' velocities (the paper's bond graph, "
            "docs/model.md §3.11)")
    friction_normal: Literal["clipped", "paper"] = num(
        doc="the normal force the friction multiplies: clipped, F_t = −μ(s) max(N, 0) (no traction out of contact or "
            "while the damping pulls); paper, F_t = −μ(s)[κδ^1.5 H(δ) + c δ̇] as eq. 26 writes it, the damping "
            "included and not clipped at zero (docs/model.md §3.4)")
    friction: FrictionConfig

    @property
    def preload_approach_inner(self) -> float:
        """δ0_i = (F_p/κ_i)^(2/3) in m."""
        return (self.preload / self.stiffness_inner) ** (2.0 / 3.0)

    @property
    def preload_approach_outer(self) -> float:
        """δ0_o = (F_p/κ_o)^(2/3) in m."""
        return (self.preload / self.stiffness_outer) ** (2.0 / 3.0)

    @property
    def series_stiffness(self) -> float:
        """K_n (N/m^1.5) of the inner and the outer race contact in series,
        δ = (Q/κ_i)^⅔ + (Q/κ_o)^⅔ ⇔ Q = K_n δ^1.5."""
        return (self.stiffness_inner ** (-2.0 / 3.0) + self.stiffness_outer ** (-2.0 / 3.0)) ** -1.5


@dataclass(frozen=True)
class GrowthConfig:
    """How the defect's width grows with running time (docs/model.md §3.14,
    ``rotor_rig/model/damage_growth.py``): healthy until ``onset``, then a defect of
    ``initial_width`` that grows by ``law``; read by a run-to-failure series (docs/datasets.md §6),
    not by a single run (its defect is ``damage.width``)."""
    law: Literal["none", "exponential", "paris", "table"] = num(
        doc="none: no growth; exponential: dw/dt = rate·w (the spall length's exponential growth in run-to-failure "
            "tests); paris: dw/dN = paris_coefficient (w/initial_width)^(m/2) (F/reference_load)^(m/3), N the "
            "defect's over-rolling cycles, F the bearing's radial load, m paris_exponent (a Paris law on the "
            "stress-intensity range Δσ√(πw), Δσ ∝ the Hertz pressure ∝ F^(1/3)); table: the width at the running "
            "times of table_time, linear between them")
    onset: float = num("s", ge=0, le=1e9, doc="running time at which the defect initiates (healthy before; not used "
                                                "by table)")
    initial_width: float = num("m", gt=0, le=5e-3, doc="the defect's width at initiation (exponential, paris)")
    rate: float = num("1/s", ge=0, le=1.0, doc="exponential: the growth rate λ, w = initial_width·e^(λ(t − onset))")
    paris_coefficient: float = num("m", ge=0, le=1e-3,
                                   doc="paris: dw/dN at initial_width under reference_load, m per over-rolling cycle")
    paris_exponent: float = num("-", ge=0.5, le=10, doc="paris: the exponent m on the stress-intensity range "
                                                        "(2–4 for bearing steels)")
    reference_load: float = num("N", gt=0, le=1e5,
                                doc="paris: the bearing's radial load at which paris_coefficient holds")
    table_time: tuple[float, ...] = num("s", ge=0, le=1e9, doc="table: running times, increasing")
    table_width: tuple[float, ...] = num("m", ge=0, le=5e-3, doc="table: the width at each time (0: healthy), "
                                                                 "non-decreasing")

    def check(self, path: str) -> None:
        if self.law == "table":
            if len(self.table_time) < 2 or len(self.table_width) != len(self.table_time):
                raise ConfigError(f"{path}.table_width", list(self.table_width),
                                  f"table needs at least two times and one width per time ({len(self.table_time)})")
            if any(b <= a for a, b in zip(self.table_time, self.table_time[1:], strict=False)):
                raise ConfigError(f"{path}.table_time", list(self.table_time), "must increase")
            if any(b < a for a, b in zip(self.table_width, self.table_width[1:], strict=False)):
                raise ConfigError(f"{path}.table_width", list(self.table_width), "must not decrease (a spall "
                                                                                 "does not heal)")
        if self.law == "exponential" and self.rate <= 0:
            raise ConfigError(f"{path}.rate", self.rate, "exponential needs rate > 0 (1/s)")
        if self.law == "paris" and self.paris_coefficient <= 0:
            raise ConfigError(f"{path}.paris_coefficient", self.paris_coefficient,
                              "paris needs paris_coefficient > 0 (m per cycle)")


@dataclass(frozen=True)
class DamageConfig:
    enabled: bool = num(doc="spall present at t = 0 (a service toggles it at run time)")
    bearing: int = num("-", ge=1, le=2, doc="bearing number: 1 at rotor.bearing_positions[0], 2 at [1]",
                       hint=BEARING_NUMBERING)
    location: Literal["inner_race", "outer_race", "ball", "inner_and_outer_race"] = num(
        doc="the fault type (rotor_rig/model/faults/): a spall on the inner or the outer race, a defect on ball 1, or "
            "both races (a spall of this size on each)")
    depth: float = num("m", gt=0)
    width: float = num("m", gt=0)
    pit_shape: Literal["across_track", "round"] = num(
        doc="pit_geometry's pit: across_track, a spall spanning the contact's width, which a ball falls into as "
            "a point contact; round, a round pit of diameter width centred on the track (an EDM hole, as the "
            "CWRU Bearing Data Center's), narrower than the contact ellipse's long axis: the ball rides its rim "
            "and the pit takes away the Hertz pressure it covers (docs/model.md §3.5); velocity_source ignores it")
    phase_deg: float = num("deg", ge=-360, le=360,
                           doc="inner race, ball: body angle θ_D; outer race: angle from the load-zone centre "
                               "(the direction of the bearing's static load, docs/model.md §3.5)")
    track_offset_deg: float = num(
        "deg", ge=-90, le=90,
        doc="ball, round pit: the pit's angle ψ₀ from the ball's rolling track at the ball's spin angle 0 (0: on "
            "the track, where the races meet it); the races' pits ignore it, a ball's across the track refuses it "
            "(docs/model.md §3.5)")
    track_drift: float = num(
        "rad/rad", ge=0, le=0.5,
        doc="ball, round pit: ε = ∂ψ/∂φ_ball, how fast the rolling track wanders over the ball as its spin axis "
            "turns in it (ψ = ψ₀ + ε φ_ball: the pit meets the races only while it is within the contact "
            "ellipse's reach of the track); 0: the spin axis fixed in the ball, the planar model's ball. CHOSEN, "
            "not measured (docs/model.md §3.5); the races' pits ignore it (a ball's pit across the track refuses it)")
    formulation: Literal["pit_geometry", "velocity_source"] = num(
        doc="pit_geometry: the pit's depth in the contact geometry, its normal force turned with the "
            "pit's slope (conservative); velocity_source: the paper's §3.5 / Fig. 5 modulated flow source, a "
            "trapezoidal velocity profile on δ̇ of the inner-race contact, frame not turned, no tangential "
            "force (a power source; docs/model.md §3.5)")
    source_speed: Literal["passing", "rated"] = num(
        doc="the velocity source's v_D = −D_s′(x) ẋ with passing: ẋ the ball's own passing speed (reading i); "
            "rated: ẋ its nominal value at scenario.target_speed_rpm (reading ii: the profile a function of the "
            "passing angle alone; needs contact.causality integrated, docs/model.md §3.11)")
    source_profile: Literal["two_lobes", "one_lobe"] = num(
        doc="the velocity source's profile over the spall: two_lobes, v_D down over the half a ball meets first and "
            "up over the other (the depth's slope, Fig. 5(b)'s symmetric profile: ∫v_D over a passage 0 at a steady "
            "speed); one_lobe, v_D of one sign all through the passage (reading iii, not the paper's: every passage "
            "takes a fixed step out of δ; needs contact.causality integrated, docs/model.md §3.11)")
    source_velocity: float = num(
        "m/s", gt=0, le=1,
        doc="with source_speed rated, or source_profile one_lobe: |v_D| on the profile's flat at the rated speed "
            "(Fig. 5(b)'s ordinate reaches 0.015); two_lobes then take out source_velocity · source_width (1 − 0.1) "
            "/ (2 × the rated passing speed) at the centre, one_lobe that twice per passage (docs/model.md §3.11)")
    source_width: float = num(
        "m", gt=0, le=0.05,
        doc="the velocity source's span along the inner race, 2 r_i φ for a profile over the passing angle ±φ "
            "(Fig. 5(b): ±π/32, ticks at ±π/64; docs/model.md §3.11); pit_geometry ignores it")
    growth: GrowthConfig

    def check(self, path: str) -> None:
        for key in ("track_offset_deg", "track_drift"):
            if getattr(self, key) != 0.0 and self.location == "ball" and self.pit_shape != "round":
                raise ConfigError(f"{path}.{key}", getattr(self, key),
                                  "a round pit's place on a ball: needs pit_shape round (a pit across the track "
                                  "spans it)")
        if self.formulation == "velocity_source" and self.location != "inner_race":
            raise ConfigError(f"{path}.formulation", self.formulation,
                              "velocity_source is the paper's inner-race damage: needs location inner_race")
        if self.growth.law != "none" and self.location == "inner_and_outer_race":
            raise ConfigError(f"{path}.growth.law", self.growth.law,
                              "grows one defect site (inner_race, outer_race, ball): two spalls grow at two rates")

    @property
    def bearing_index(self) -> int:
        """0-based position of the damaged bearing in the system's bearing list."""
        return self.bearing - 1

# N: the largest static radial load. Beyond ≈ 2.7× the 6202's static load rating (C0 ≈ 3.75 kN)
# a real bearing deforms permanently, which the elastic Hertz contacts do not describe; every
# preset survives it, at rest and at 3600 rpm (tested; the live and fast presets failed
# numerically from ≈ 80 kN and ≈ 32 kN at rest)
MAX_RADIAL_LOAD = 1e4


@dataclass(frozen=True)
class LoadConfig:
    """Operating load (docs/model.md §2.5): a static radial force on the shaft and a brake."""
    radial_force: float = num("N", ge=0, le=MAX_RADIAL_LOAD, doc="magnitude of the static radial load")
    direction_deg: float = num("deg", ge=-360, le=360, doc="its direction in the X-Y plane, from +X toward +Y")
    position: float = num("m", ge=0, doc="axial position z of the load on the shaft")
    brake_torque: float = num("N m", ge=0, le=1e4, doc="load torque T_b opposing the spin, T_b tanh(θ̇/1 rad/s)")

    @property
    def force(self) -> tuple[float, float]:
        """(F_X, F_Y) of the radial load (N)."""
        a = math.radians(self.direction_deg)
        return (self.radial_force * math.cos(a), self.radial_force * math.sin(a))


@dataclass(frozen=True)
class OuterRingConfig:
    model: Literal["flexible", "rigid"] = num()
    variant: Literal["rotating", "stationary", "inextensional"] = num(
        doc="rotating: general modal form (§4.6); stationary: §4.9; inextensional: §4.8")
    thickness: float = num("m", gt=0, doc="h")
    mean_radius: float = num("m", gt=0, doc="a, reference-plane radius")
    angular_velocity: float = num("rad/s", doc="Ω")
    circumferential_stiffness: float = num("N/m^3", ge=0, doc="k_θ, distributed per unit mid-surface area")
    transverse_stiffness: float = num("N/m^3", ge=0, doc="k_R, distributed per unit mid-surface area")
    modal_damping_ratio: float = num("-", ge=0, lt=1)
    orders: tuple[int, ...] = num("-", ge=2, le=40, doc="bending orders n")
    breathing_mode: bool = num(doc="include the n = 0 transverse coordinate")


MAX_BACKGROUND_HARMONICS = 10   # shaft-speed lines of the background (1×, 2×, …)


@dataclass(frozen=True)
class BackgroundConfig:
    """The machine's own vibration at every accelerometer besides the bearing's
    (docs/model.md §7.1): shaft-speed lines (residual imbalance, misalignment), the motor's
    electromagnetic line and broadband structure-borne noise, each in m/s² RMS at the
    reference speed; all zero: the paper's rig, the bearing alone."""
    reference_speed_rpm: float = num("rpm", gt=0, le=60000, doc="the shaft speed at which the levels are stated")
    shaft_harmonics: tuple[float, ...] = num("m/s^2", ge=0, le=1000,
                                             doc="RMS of the 1×, 2×, … shaft-speed lines at the reference speed "
                                                 "(∝ speed²: forces of a rotating mass or a misalignment)")
    shaft_harmonic_phases_deg: tuple[float, ...] = num("deg", ge=-360, le=360,
                                                       doc="each line's phase against the rotor's body angle")
    electrical_frequency: float = num("Hz", gt=0, le=1e5,
                                      doc="the motor's electromagnetic line (twice its supply frequency)")
    electrical_amplitude: float = num("m/s^2", ge=0, le=1000, doc="RMS of that line (while the motor turns)")
    broadband_rms: float = num("m/s^2", ge=0, le=1000,
                               doc="RMS of the structure-borne noise at the reference speed (∝ speed)")
    broadband_band: tuple[float, ...] = num("Hz", gt=0, le=1e6, length=2,
                                            doc="its band [low, high] (an 8th-order Butterworth band-pass)")
    broadband_corner: float = num("Hz", ge=0, le=1e6,
                                  doc="above it the noise falls 6 dB per octave (a one-pole roll-off); 0: flat "
                                      "over its band")

    def check(self, path: str) -> None:
        if len(self.shaft_harmonics) > MAX_BACKGROUND_HARMONICS:
            raise ConfigError(f"{path}.shaft_harmonics", list(self.shaft_harmonics),
                              f"at most {MAX_BACKGROUND_HARMONICS} lines")
        if len(self.shaft_harmonic_phases_deg) != len(self.shaft_harmonics):
            raise ConfigError(f"{path}.shaft_harmonic_phases_deg", list(self.shaft_harmonic_phases_deg),
                              f"needs one phase per line of shaft_harmonics ({len(self.shaft_harmonics)})")
        lo, hi = self.broadband_band
        if not lo < hi:
            raise ConfigError(f"{path}.broadband_band", list(self.broadband_band),
                              "must be [low, high] with low < high")

    @property
    def enabled(self) -> bool:
        """Any background at all."""
        return any(self.shaft_harmonics) or self.electrical_amplitude > 0 or self.broadband_rms > 0

    def scaled(self, factor: float) -> dict[str, Any]:
        """The config changes (dotted keys under ``background``) that make every level ``factor``
        times this one's, its shape kept: 0 is the bearing alone."""
        return {"background.shaft_harmonics": [factor * a for a in self.shaft_harmonics],
                "background.electrical_amplitude": factor * self.electrical_amplitude,
                "background.broadband_rms": factor * self.broadband_rms}


MAX_HOUSING_MODES = 6


@dataclass(frozen=True)
class HousingConfig:
    """Each bearing's housing (docs/model.md §7.2): the outer ring seated in its bore by the
    seat's stiffness and damping, the housing a modal body at its bore — modes with their
    frequencies, effective masses at the bore and damping — and where an accelerometer on it
    moves per unit of each mode (``simulation.accelerometer_location: housing``). Disabled:
    the paper's ring, its centre fixed."""
    enabled: bool = num(doc="the outer ring in a housing (false: its centre fixed, as in the paper)")
    seat_stiffness: float = num("N/m", gt=0, le=1e12, doc="between the ring and the bore, per direction")
    seat_damping: float = num("N s/m", ge=0, le=1e6, doc="of the seat, per direction")
    mode_frequencies: tuple[float, ...] = num("Hz", gt=0, le=1e6,
                                              doc="the housing's modes at its bore, clamped to its base")
    modal_masses: tuple[float, ...] = num("kg", gt=0, le=1e4, doc="each mode's effective mass at the bore")
    modal_damping_ratio: float = num("-", ge=0, lt=1, doc="ζ of every housing mode")
    sensor_participation: tuple[float, ...] = num("-", ge=-100, le=100,
                                                  doc="the accelerometer's motion per unit bore motion of each mode")

    def check(self, path: str) -> None:
        n = len(self.mode_frequencies)
        if self.enabled and not 1 <= n <= MAX_HOUSING_MODES:
            raise ConfigError(f"{path}.mode_frequencies", list(self.mode_frequencies),
                              f"needs 1 … {MAX_HOUSING_MODES} modes")
        for key in ("modal_masses", "sensor_participation"):
            if len(getattr(self, key)) != n:
                raise ConfigError(f"{path}.{key}", list(getattr(self, key)),
                                  f"needs one value per mode of mode_frequencies ({n})")


@dataclass(frozen=True)
class ScenarioConfig:
    """The paper's run-up (paper §5) and the rig's drive."""
    start: Literal["paper", "static_equilibrium"] = num()
    target_speed_rpm: float = num("rpm", ge=0, le=60000)
    duration: float = num("s", gt=0)
    max_motor_torque: float = num("N m", gt=0, le=1e4,
                                  doc="the motor's torque limit: larger commands are rejected, not clamped")


@dataclass(frozen=True)
class SimulationConfig:
    """Integrator and sensor sampling (docs/engine.md)."""
    integrator: Literal["rosenbrock_w2", "linearly_implicit_euler"] = num(
        doc="rosenbrock_w2: second-order Rosenbrock-W step (dynamic balls, docs/engine.md §2); "
            "linearly_implicit_euler: the first-order step (either ball model, docs/engine.md §3)")
    accelerometer_rate: float = num("Hz", ge=1000, le=200000, doc="outer-ring accelerometer sample rate")
    oversampling: int = num("-", ge=2, le=64, doc="integrator steps per accelerometer sample: h = 1/(rate·this)")
    displacement_decimation: int = num("-", ge=1, le=1000, doc="accelerometer samples per displacement sample")
    speed_decimation: int = num("-", ge=1, le=10000, doc="accelerometer samples per speed/angle sample")
    internals_decimation: int = num("-", ge=1, le=10000,
                                    doc="accelerometer samples per internals sample (forces, cage centres, sums)")
    sensor_angles_deg: tuple[float, ...] = num("deg", ge=-360, le=360, doc="accelerometer angles on each ring")
    jacobian_every: int = num("-", ge=1, le=100,
                              doc="steps between rebuilds of the implicit matrices (balls; rosenbrock_w2: W)")
    impact_substeps: int = num("-", ge=1, le=64,
                               doc="rosenbrock_w2: sub-steps of each step for the balls at a defect (1: none), "
                                   "docs/engine.md §2.7")
    impact_margin: float = num("s", ge=0, le=0.01,
                               doc="how long before and after its contact with a defect a ball is sub-stepped")
    contact_normal_damping: Literal["strong", "weak"] = num(
        doc="rosenbrock_w2: the step's damping along each ball's contact normal — strong: γ = 1 + 1/√2 (the ring modes "
            "the balls take part in damped 2–3× their own damping at ωh ≈ 0.4); weak: γ = 1 − 1/√2 "
            "(oscillations below ωh ≈ 2 barely damped); docs/engine.md §2.6")
    accelerometer_noise: float = num("m/s^2", ge=0, le=1000,
                                     doc="RMS white noise added to each accelerometer channel (the sensor's floor)")
    noise_seed: int = num("-", ge=0, le=2**31 - 1, doc="seed of the sensor noise (runs stay deterministic)")
    accelerometer_resonance: float = num("Hz", ge=0, le=1e6,
                                         doc="mounted resonance f_n of each accelerometer (0: an ideal sensor), "
                                             "docs/engine.md §4")
    accelerometer_resonance_damping: float = num("-", gt=0, lt=1, doc="its damping ratio ζ")
    tachometer_pulse_deg: float = num("deg", gt=0, lt=360,
                                      doc="once-per-revolution tachometer: the high pulse's angular width")
    accelerometer_location: Literal["outer_ring", "housing"] = num(
        doc="outer_ring: on the ring (the paper's sensor); housing: on the bearing housing (housing.enabled)")

    @property
    def step(self) -> float:
        """Integrator step h (s)."""
        return 1.0 / (self.accelerometer_rate * self.oversampling)


# largest integrator step per bearing model: the dynamic balls' Hertz contact modes
# (20–40 kHz) with the explicit contact forces; the quasi-static bearing's stiffest coupled
# modes (shaft and outer ring on the ball springs, ≤ 10 kHz; docs/model.md §6.1, docs/engine.md)
# with the second-order step every ball's contact stiffness, damping and friction slope and the
# cage's pocket coupling are implicit: the bound is then the explicit rotor on the ball springs
# (≤ 3.6 kHz) and the largest step measured stable through the spall (19.5 µs, docs/engine.md §2.5)
MAX_STEP = {("dynamic", "linearly_implicit_euler"): 5e-6, ("quasi_static", "linearly_implicit_euler"): 25e-6,
            ("dynamic", "rosenbrock_w2"): 20e-6}


@dataclass(frozen=True)
class RigConfig:
    material: MaterialConfig
    gravity: GravityConfig
    rotor: RotorConfig
    bearing: BearingConfig
    contact: ContactConfig
    damage: DamageConfig
    outer_ring: OuterRingConfig
    load: LoadConfig
    scenario: ScenarioConfig
    simulation: SimulationConfig
    background: BackgroundConfig
    housing: HousingConfig

    def bearing_support(self) -> dict[str, Any]:
        """The config changes (dotted keys) that give another scenario this one's bearing support:
        its clearance or preload, its contact damping model and its oil (docs/model.md §3.12, §3.13)."""
        return {"bearing.clearance": self.bearing.clearance, "contact.preload": self.contact.preload,
                "contact.damping_model": self.contact.damping_model,
                "contact.oil_viscosity": self.contact.oil_viscosity}

    @staticmethod
    def housed(enabled: bool) -> dict[str, Any]:
        """The config changes that seat each outer ring in the scenario's housing with the
        accelerometers on it (``enabled``), or fix the rings' centres with the accelerometers on
        the rings (docs/model.md §7.2)."""
        return {"housing.enabled": enabled, "simulation.accelerometer_location": "housing" if enabled else "outer_ring"}

    def check(self, path: str) -> None:
        pre = f"{path}." if path else ""   # the top level has no path of its own
        ring, brg = self.outer_ring, self.bearing
        if ring.mean_radius - ring.thickness / 2 < brg.outer_race_radius * (1 - 1e-6):
            raise ConfigError(f"{pre}outer_ring.mean_radius", ring.mean_radius,
                              f"ring inner surface a − h/2 must not lie inside the outer race "
                              f"(r_o = {brg.outer_race_radius:.6g} m)")
        if ring.mean_radius + ring.thickness / 2 > brg.outer_diameter / 2 * (1 + 1e-9):
            raise ConfigError(f"{pre}outer_ring.thickness", ring.thickness,
                              f"ring outer surface a + h/2 must be ≤ outer_diameter/2 = {brg.outer_diameter / 2:.6g} m")
        if brg.clearance > 0.0 and self.contact.preload > 0.0:
            raise ConfigError(f"{pre}bearing.clearance", brg.clearance,
                              f"a bearing has a clearance or a preload: contact.preload must be 0 with a clearance "
                              f"(it is {self.contact.preload} N)")
        if self.contact.oil_viscosity > 0.0 and self.contact.damping_model != "in_contact":
            raise ConfigError(f"{pre}contact.oil_viscosity", self.contact.oil_viscosity,
                              "needs contact.damping_model in_contact (the paper's damping acts across any gap "
                              "at full strength already)")
        if brg.clearance > 0.0 and self.contact.damping_model != "in_contact":
            raise ConfigError(f"{pre}bearing.clearance", brg.clearance,
                              "needs contact.damping_model in_contact (the paper's damping acts across an open gap)")
        if self.damage.depth >= brg.ball_radius:
            raise ConfigError(f"{pre}damage.depth", self.damage.depth,
                              f"must be < ball radius ({brg.ball_radius:.6g} m)")
        if self.damage.width >= 2 * brg.ball_radius * 0.999:
            raise ConfigError(f"{pre}damage.width", self.damage.width,
                              f"must be < ball diameter ({brg.ball_diameter:.6g} m)")
        if ring.variant == "stationary" and ring.angular_velocity != 0.0:
            raise ConfigError(f"{pre}outer_ring.angular_velocity", ring.angular_velocity,
                              "must be 0 for the stationary variant (use rotating or inextensional)")
        if self.simulation.integrator == "rosenbrock_w2" and brg.ball_model != "dynamic":
            raise ConfigError(f"{pre}simulation.integrator", self.simulation.integrator,
                              "needs bearing.ball_model dynamic (quasi-static bearings use linearly_implicit_euler)")
        h_max = MAX_STEP[(brg.ball_model, self.simulation.integrator)]
        if self.simulation.step > h_max:
            raise ConfigError(f"{pre}simulation.oversampling", self.simulation.oversampling,
                              f"gives a step of {self.simulation.step * 1e6:.3g} µs; with bearing.ball_model "
                              f"{brg.ball_model} and simulation.integrator {self.simulation.integrator} the "
                              f"stiffest modes need h ≤ {h_max * 1e6:g} µs: "
                              "raise the oversampling")
        if self.simulation.impact_substeps > 1 and (self.simulation.integrator != "rosenbrock_w2"
                                                    or self.contact.causality != "geometric"):
            raise ConfigError(f"{pre}simulation.impact_substeps", self.simulation.impact_substeps,
                              "sub-steps need simulation.integrator rosenbrock_w2 and contact.causality geometric "
                              "(1 otherwise)")
        if brg.ball_model == "quasi_static" and self.damage.location == "ball":
            raise ConfigError(f"{pre}damage.location", self.damage.location,
                              "must be inner_race or outer_race with bearing.ball_model quasi_static "
                              "(massless balls have no spin angle to carry a defect)")
        if self.damage.source_speed == "rated" and (self.contact.causality != "integrated"
                                                    or self.damage.formulation != "velocity_source"):
            raise ConfigError(f"{pre}damage.source_speed", "rated",
                              "needs damage.formulation velocity_source and contact.causality integrated (a v_D "
                              "that is no position's derivative can only be integrated)")
        if self.damage.source_profile == "one_lobe" and (self.contact.causality != "integrated"
                                                         or self.damage.formulation != "velocity_source"):
            raise ConfigError(f"{pre}damage.source_profile", "one_lobe",
                              "needs damage.formulation velocity_source and contact.causality integrated (a v_D "
                              "that never returns what it took is no surface's shape: only a state can carry it)")
        if self.contact.causality == "integrated" and (brg.ball_model != "dynamic"
                                                      or self.simulation.integrator != "rosenbrock_w2"):
            raise ConfigError(f"{pre}contact.causality", "integrated",
                              "needs bearing.ball_model dynamic and simulation.integrator rosenbrock_w2 (each "
                              "contact's δ a state of the step)")
        if brg.ball_model == "quasi_static" and self.contact.friction_normal == "paper":
            raise ConfigError(f"{pre}contact.friction_normal", "paper",
                              "needs bearing.ball_model dynamic (massless balls on a kinematic cage have no "
                              "contact friction)")
        if brg.ball_model == "quasi_static" and self.damage.pit_shape == "round":
            raise ConfigError(f"{pre}damage.pit_shape", "round",
                              "needs bearing.ball_model dynamic (a round pit takes its share of each ball's own "
                              "race contact; massless balls have one series contact)")
        if brg.ball_model == "quasi_static" and self.damage.formulation == "velocity_source":
            raise ConfigError(f"{pre}damage.formulation", self.damage.formulation,
                              "needs bearing.ball_model dynamic (the source acts on each ball's own contact)")
        if not 0.0 <= self.load.position <= self.rotor.shaft.length:
            raise ConfigError(f"{pre}load.position", self.load.position,
                              f"must lie on the shaft, 0 ≤ z ≤ {self.rotor.shaft.length} m")
        f_step = 1.0 / self.simulation.step
        if self.simulation.accelerometer_resonance >= 0.4 * f_step:
            raise ConfigError(f"{pre}simulation.accelerometer_resonance", self.simulation.accelerometer_resonance,
                              f"must be < 0.4 × the step rate ({0.4 * f_step:.6g} Hz; raise simulation.oversampling)")
        hs = self.housing
        if self.simulation.accelerometer_location == "housing" and not hs.enabled:
            raise ConfigError(f"{pre}simulation.accelerometer_location", "housing", "needs housing.enabled true")
        if hs.enabled and (ring.model != "flexible" or ring.angular_velocity != 0.0):
            raise ConfigError(f"{pre}housing.enabled", True, "needs outer_ring.model flexible with angular_velocity 0 "
                                                              "(a ring seated in a fixed housing)")
        if hs.enabled and max(hs.mode_frequencies) >= 0.4 * f_step:
            raise ConfigError(f"{pre}housing.mode_frequencies", list(hs.mode_frequencies),
                              f"must lie below 0.4 × the step rate ({0.4 * f_step:.6g} Hz)")
        bg = self.background
        for key, f in (("broadband_band", max(bg.broadband_band)), ("electrical_frequency", bg.electrical_frequency),
                       ("broadband_corner", bg.broadband_corner)):
            if f >= 0.4 * f_step:
                raise ConfigError(f"{pre}background.{key}", getattr(bg, key),
                                  f"must lie below 0.4 × the step rate ({0.4 * f_step:.6g} Hz; raise "
                                  "simulation.oversampling)")
        if not self.simulation.sensor_angles_deg:
            raise ConfigError(f"{pre}simulation.sensor_angles_deg", [], "needs at least one angle")
        if len(set(ring.orders)) != len(ring.orders):
            raise ConfigError(f"{pre}outer_ring.orders", list(ring.orders), "orders must be distinct")
