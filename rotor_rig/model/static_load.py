"""The static load each bearing carries, and so its load zone (docs/model.md §2.5, §3.5).

The rotor's weight (shaft, discs, imbalance masses, each at its centre) and the configured
static radial load, shared between the two bearings by the lever rule (the shaft as a rigid
beam on two supports: statically determinate). The load-zone centre of a bearing is the
direction in which the shaft presses its ball set: the angle of that bearing's share.
"""

from __future__ import annotations

import math

from ..config import RigConfig

__all__ = ["load_zone_angle", "static_bearing_loads"]


def static_bearing_loads(cfg: RigConfig) -> tuple[tuple[float, float], tuple[float, float]]:
    """(F_X, F_Y) (N) the shaft puts on bearing 1 and on bearing 2 at rest.

    Examples
    --------
    >>> from rotor_rig.config import load_config, default_config_path
    >>> (f1x, f1y), (f2x, f2y) = static_bearing_loads(load_config(default_config_path()))
    >>> round(f1y + f2y, 1)   # the rotor's weight, along −Y
    -32.7
    """
    rho = cfg.material.density
    r = cfg.rotor
    masses = [(rho * math.pi / 4 * r.shaft.diameter**2 * r.shaft.length, r.shaft.length / 2)]
    masses += [(d.mass(rho), d.position) for d in r.discs]
    masses += [(u.mass, u.position) for u in r.imbalances]
    gx, gy = cfg.gravity.vector
    forces = [(m * gx, m * gy, z) for m, z in masses]
    fx, fy = cfg.load.force
    forces.append((fx, fy, cfg.load.position))
    z1, z2 = r.bearing_positions
    out = []
    for share in (lambda z: (z2 - z) / (z2 - z1), lambda z: (z - z1) / (z2 - z1)):
        out.append((sum(f[0] * share(f[2]) for f in forces), sum(f[1] * share(f[2]) for f in forces)))
    return out[0], out[1]


def load_zone_angle(cfg: RigConfig, bearing_index: int) -> float:
    """Angle (rad, from +X toward +Y) of the load-zone centre of bearing ``bearing_index``
    (0-based): the direction of its static load; −π/2 (downwards) when it carries none."""
    fx, fy = static_bearing_loads(cfg)[bearing_index]
    if math.hypot(fx, fy) < 1e-12:
        return -0.5 * math.pi
    return math.atan2(fy, fx)
