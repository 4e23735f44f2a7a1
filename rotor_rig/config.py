"""Scenario configuration: load a YAML file, validate every key, return frozen dataclasses.

Each dataclass field carries its own rule (type, range, unit) in ``field(metadata=…)``, so
the schema, the validation and the documentation are one piece of code.  Every error
names the key path, the offending value and what is allowed::

    rotor.shaft.diameter = -0.015: must be > 0 (m)

Nothing is clamped and no physical parameter has a default: the file states them all.
Derived quantities (masses, inertias, contact radii, preload approach δ0) are properties
computed from the stated values.
"""

from __future__ import annotations

import dataclasses
import math
import re
import typing
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Literal, get_args, get_origin

import yaml

__all__ = [
    "BearingConfig",
    "CageConfig",
    "ConfigError",
    "ContactConfig",
    "DamageConfig",
    "DiscConfig",
    "FrictionConfig",
    "GravityConfig",
    "ImbalanceConfig",
    "MaterialConfig",
    "OuterRingConfig",
    "RigConfig",
    "RotorConfig",
    "ScenarioConfig",
    "ShaftConfig",
    "config_from_dict",
    "config_to_dict",
    "default_config_path",
    "load_config",
    "read_yaml",
    "with_changes",
]


class ConfigError(ValueError):
    """A configuration value is missing, unknown, of the wrong type or out of range."""

    def __init__(self, path: str, value: Any, allowed: str) -> None:
        self.path, self.value, self.allowed = path, value, allowed
        shown = "<missing>" if value is _MISSING else repr(value)
        super().__init__(f"{path} = {shown}: {allowed}")


_MISSING = object()


def _rule(unit: str = "-", *, gt: float | None = None, ge: float | None = None,
          lt: float | None = None, le: float | None = None, length: int | None = None,
          doc: str = "") -> dict[str, Any]:
    return {"unit": unit, "gt": gt, "ge": ge, "lt": lt, "le": le, "length": length, "doc": doc}


def num(unit: str = "-", **kw: Any) -> Any:
    """A required field with a range rule (see :func:`_rule`)."""
    return field(metadata=_rule(unit, **kw))


# --------------------------------------------------------------------------- sections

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
    modal_damping_ratio: float = num("-", ge=0, lt=1)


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
    guidance_stiffness: float = num("N/m", ge=0, doc="k_g, cage centre to inner ring")
    guidance_damping: float = num("N s/m", ge=0, doc="c_g")
    rotational_damping: float = num("N m s", ge=0, doc="c_r (θ̇ − θ̇_c)")


@dataclass(frozen=True)
class BearingConfig:
    designation: str = num(doc="catalogue type, informative")
    outer_diameter: float = num("m", gt=0)
    width: float = num("m", gt=0)
    ball_count: int = num("-", ge=3, le=64)
    ball_diameter: float = num("m", gt=0)
    inner_race_contact_diameter: float = num("m", gt=0)
    outer_race_contact_diameter: float = num("m", gt=0)
    inner_groove_radius: float = num("m", gt=0)
    outer_groove_radius: float = num("m", gt=0)
    ball_model: Literal["dynamic", "quasi_static"] = num(
        doc="dynamic: every ball a planar rigid body (the paper); quasi_static: massless balls on a "
            "kinematic cage, one Hertz contact pair in series per ball (the fast preset)")
    cage: CageConfig

    def check(self, path: str) -> None:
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
    stiffness_inner: float = num("N/m^1.5", gt=0, doc="κ ball-inner race")
    stiffness_outer: float = num("N/m^1.5", gt=0, doc="κ ball-outer race")
    stiffness_cage: float = num("N/m^1.5", gt=0, doc="κ ball-cage pocket")
    damping: float = num("N s/m", ge=0, doc="c in N = κδ^1.5 H(δ) + c δ̇")
    damping_model: Literal["paper", "in_contact"] = num(
        doc="paper: damping regardless of clearance; in_contact: c δ̇ H(δ)")
    friction: FrictionConfig

    @property
    def preload_approach_inner(self) -> float:
        """δ0_i = (F_p/κ_i)^(2/3) in m."""
        return (self.preload / self.stiffness_inner) ** (2.0 / 3.0)

    @property
    def preload_approach_outer(self) -> float:
        """δ0_o = (F_p/κ_o)^(2/3) in m."""
        return (self.preload / self.stiffness_outer) ** (2.0 / 3.0)


@dataclass(frozen=True)
class DamageConfig:
    enabled: bool = num(doc="spall present at t = 0 (a service toggles it at run time)")
    bearing: int = num("-", ge=0, le=1, doc="index into rotor.bearing_positions")
    location: Literal["inner_race", "outer_race", "ball"] = num()
    depth: float = num("m", gt=0)
    width: float = num("m", gt=0)
    phase_deg: float = num("deg", ge=-360, le=360, doc="body angle θ_D")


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


@dataclass(frozen=True)
class ScenarioConfig:
    """The paper's run-up (§5); later issues extend this section."""
    start: Literal["paper", "static_equilibrium"] = num()
    target_speed_rpm: float = num("rpm", ge=0, le=60000)
    duration: float = num("s", gt=0)


@dataclass(frozen=True)
class SimulationConfig:
    """Fast integrator and sensor sampling (the engine, issue 5)."""
    accelerometer_rate: float = num("Hz", ge=1000, le=200000, doc="outer-ring accelerometer sample rate")
    oversampling: int = num("-", ge=2, le=64, doc="integrator steps per accelerometer sample: h = 1/(rate·this)")
    displacement_decimation: int = num("-", ge=1, le=1000, doc="accelerometer samples per displacement sample")
    speed_decimation: int = num("-", ge=1, le=10000, doc="accelerometer samples per speed/angle sample")
    sensor_angles_deg: tuple[float, ...] = num("deg", ge=-360, le=360, doc="accelerometer angles on each ring")
    jacobian_every: int = num("-", ge=1, le=100, doc="steps between rebuilds of each ball's implicit matrix")
    accelerometer_noise: float = num("m/s^2", ge=0, le=1000,
                                     doc="RMS white noise added to each accelerometer channel (the sensor's floor)")
    noise_seed: int = num("-", ge=0, le=2**31 - 1, doc="seed of the sensor noise (runs stay deterministic)")

    @property
    def step(self) -> float:
        """Integrator step h (s)."""
        return 1.0 / (self.accelerometer_rate * self.oversampling)


# largest integrator step per bearing model: the dynamic balls' Hertz contact modes
# (20–40 kHz) with the explicit contact forces; the quasi-static bearing's stiffest coupled
# modes (shaft and outer ring on the ball springs, ≤ 10 kHz; MODEL.md §5, docs/engine.md)
MAX_STEP = {"dynamic": 5e-6, "quasi_static": 25e-6}


@dataclass(frozen=True)
class RigConfig:
    material: MaterialConfig
    gravity: GravityConfig
    rotor: RotorConfig
    bearing: BearingConfig
    contact: ContactConfig
    damage: DamageConfig
    outer_ring: OuterRingConfig
    scenario: ScenarioConfig
    simulation: SimulationConfig

    def check(self, path: str) -> None:
        ring, brg = self.outer_ring, self.bearing
        if ring.mean_radius - ring.thickness / 2 < brg.outer_race_radius * (1 - 1e-6):
            raise ConfigError(f"{path}outer_ring.mean_radius", ring.mean_radius,
                              f"ring inner surface a − h/2 must not lie inside the outer race "
                              f"(r_o = {brg.outer_race_radius:.6g} m)")
        if ring.mean_radius + ring.thickness / 2 > brg.outer_diameter / 2 * (1 + 1e-9):
            raise ConfigError(f"{path}outer_ring.thickness", ring.thickness,
                              f"ring outer surface a + h/2 must be ≤ outer_diameter/2 = {brg.outer_diameter / 2:.6g} m")
        if self.damage.depth >= brg.ball_radius:
            raise ConfigError(f"{path}damage.depth", self.damage.depth,
                              f"must be < ball radius ({brg.ball_radius:.6g} m)")
        if self.damage.width >= 2 * brg.ball_radius * 0.999:
            raise ConfigError(f"{path}damage.width", self.damage.width,
                              f"must be < ball diameter ({brg.ball_diameter:.6g} m)")
        if ring.variant == "stationary" and ring.angular_velocity != 0.0:
            raise ConfigError(f"{path}outer_ring.angular_velocity", ring.angular_velocity,
                              "must be 0 for the stationary variant (use rotating or inextensional)")
        h_max = MAX_STEP[brg.ball_model]
        if self.simulation.step > h_max:
            raise ConfigError(f"{path}simulation.oversampling", self.simulation.oversampling,
                              f"gives a step of {self.simulation.step * 1e6:.3g} µs; with bearing.ball_model "
                              f"{brg.ball_model} the stiffest modes need h ≤ {h_max * 1e6:g} µs: "
                              "raise the oversampling")
        if brg.ball_model == "quasi_static" and self.damage.location == "ball":
            raise ConfigError(f"{path}damage.location", self.damage.location,
                              "must be inner_race or outer_race with bearing.ball_model quasi_static "
                              "(massless balls have no spin angle to carry a defect)")
        if not self.simulation.sensor_angles_deg:
            raise ConfigError(f"{path}simulation.sensor_angles_deg", [], "needs at least one angle")
        if len(set(ring.orders)) != len(ring.orders):
            raise ConfigError(f"{path}outer_ring.orders", list(ring.orders), "orders must be distinct")


# --------------------------------------------------------------------------- generic loader

def _is_dataclass_type(tp: Any) -> bool:
    return isinstance(tp, type) and dataclasses.is_dataclass(tp)


def _range_text(rule: dict[str, Any]) -> str:
    parts = [f"{word} {rule[key]}" for key, word in (("gt", ">"), ("ge", "≥"), ("lt", "<"), ("le", "≤"))
             if rule.get(key) is not None]
    return " and ".join(parts)


def _check_number(path: str, value: Any, tp: type, rule: dict[str, Any]) -> float | int:
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise ConfigError(path, value, f"must be a {'integer' if tp is int else 'number'} ({rule['unit']})")
    if tp is int and not isinstance(value, int):
        raise ConfigError(path, value, "must be an integer")
    if not math.isfinite(value):
        raise ConfigError(path, value, "must be finite")
    ok = all(bound is None or op(float(value), float(bound)) for bound, op in (
        (rule.get("gt"), float.__gt__), (rule.get("ge"), float.__ge__),
        (rule.get("lt"), float.__lt__), (rule.get("le"), float.__le__)))
    if not ok:
        raise ConfigError(path, value, f"must be {_range_text(rule)} ({rule['unit']})")
    return tp(value)


def _convert(path: str, value: Any, tp: Any, rule: dict[str, Any]) -> Any:
    origin = get_origin(tp)
    if _is_dataclass_type(tp):
        return _build(path, value, tp)
    if origin is Literal:
        choices = get_args(tp)
        if value not in choices:
            raise ConfigError(path, value, "must be one of " + ", ".join(map(str, choices)))
        return value
    if origin is tuple:
        args = get_args(tp)
        if not isinstance(value, (list, tuple)):
            raise ConfigError(path, value, "must be a list")
        want = rule.get("length") or (len(args) if args[-1] is not Ellipsis else None)
        if want is not None and len(value) != want:
            raise ConfigError(path, value, f"must be a list of {want} items")
        item_tp = args[0]
        return tuple(_convert(f"{path}[{i}]", v, item_tp, rule) for i, v in enumerate(value))
    if tp is bool:
        if not isinstance(value, bool):
            raise ConfigError(path, value, "must be true or false")
        return value
    if tp is str:
        if not isinstance(value, str):
            raise ConfigError(path, value, "must be a string")
        return value
    if tp in (int, float):
        return _check_number(path, value, tp, rule)
    raise TypeError(f"unsupported config type {tp!r} at {path}")  # pragma: no cover - schema bug


def _build(path: str, data: Any, cls: type) -> Any:
    names = [f.name for f in dataclasses.fields(cls)]
    if not isinstance(data, dict):
        raise ConfigError(path or "<top level>", data, f"must be a mapping with keys {', '.join(names)}")
    hints = typing.get_type_hints(cls)
    for key in data:
        if key not in names:
            raise ConfigError(f"{path}.{key}" if path else str(key), data[key],
                              f"unknown key; allowed keys: {', '.join(names)}")
    values = {}
    prefix = f"{path}." if path else ""
    for f in dataclasses.fields(cls):
        key_path = prefix + f.name
        if f.name not in data:
            raise ConfigError(key_path, _MISSING, "required key is missing")
        values[f.name] = _convert(key_path, data[f.name], hints[f.name], dict(f.metadata) or _rule())
    obj = cls(**values)
    check = getattr(obj, "check", None)
    if check is not None:
        check(prefix if cls is RigConfig else path)
    return obj


class _Loader(yaml.SafeLoader):
    """SafeLoader that also reads ``1e9`` / ``2.5e-3`` as floats (YAML 1.2 style; PyYAML's
    YAML 1.1 resolver would return the string '1e9')."""


_Loader.add_implicit_resolver(
    "tag:yaml.org,2002:float",
    re.compile(r"""^[-+]?(?:[0-9][0-9_]*)(?:\.[0-9_]*)?(?:[eE][-+]?[0-9]+)$
                 |^[-+]?(?:[0-9][0-9_]*)\.[0-9_]*$|^[-+]?\.[0-9_]+(?:[eE][-+]?[0-9]+)?$
                 |^[-+]?\.(?:inf|Inf|INF)$|^\.(?:nan|NaN|NAN)$""", re.X),
    list("-+0123456789."))


def config_from_dict(data: Any) -> RigConfig:
    """Validate a parsed YAML document and return the frozen :class:`RigConfig`."""
    return _build("", data, RigConfig)


def config_to_dict(cfg: RigConfig) -> dict[str, Any]:
    """The plain-data form of a config (what :func:`config_from_dict` reads back)."""
    return dataclasses.asdict(cfg)


def with_changes(cfg: RigConfig, **changes: Any) -> RigConfig:
    """A new config with dotted-path edits (``{"damage.depth": 1e-4}``), validated exactly as
    a file is: a bad value raises :class:`ConfigError` naming its key, and ``cfg`` is untouched."""
    data = config_to_dict(cfg)
    for path, value in changes.items():
        node = data
        keys = path.split(".")
        for k in keys[:-1]:
            if not isinstance(node, dict) or k not in node:
                raise ConfigError(path, value, "unknown key")
            node = node[k]
        if not isinstance(node, dict) or keys[-1] not in node:
            raise ConfigError(path, value, "unknown key")
        node[keys[-1]] = value
    return config_from_dict(data)


def read_yaml(path: str | Path) -> Any:
    """Parse a scenario file into plain Python data (no validation); ConfigError if unreadable."""
    p = Path(path)
    try:
        text = p.read_text()
    except OSError as exc:
        raise ConfigError("<file>", str(p), f"cannot be read ({exc.strerror})") from None
    try:
        data = yaml.load(text, Loader=_Loader)  # a SafeLoader subclass
    except yaml.YAMLError as exc:
        raise ConfigError("<file>", str(p), f"is not valid YAML ({exc})".replace("\n", " ")) from None
    return data


def load_config(path: str | Path) -> RigConfig:
    """Read and validate a scenario file; raises :class:`ConfigError` on any bad value."""
    return config_from_dict(read_yaml(path))


def default_config_path() -> Path:
    """``config/paper.yaml``: from the source tree, else from the installed share folder."""
    here = Path(__file__).resolve().parent
    candidates = [here.parent / "config" / "paper.yaml"]
    try:
        from ament_index_python.packages import get_package_share_directory
        candidates.append(Path(get_package_share_directory("rotor_rig")) / "config" / "paper.yaml")
    except Exception:
        pass
    import sys
    candidates.append(Path(sys.prefix) / "share" / "rotor_rig" / "config" / "paper.yaml")
    for c in candidates:
        if c.is_file():
            return c
    return candidates[0]
