"""The load distribution of a radially loaded ball bearing with clearance, in closed form
(docs/model.md §3.12; Harris & Kotzalas, *Essential Concepts of Bearing Technology*, §7.2).

Rigid rings, the inner ring displaced by δ_r along the load and the balls at angles ψ_j from
it: ball j's total approach is δ_j = δ_r cos ψ_j − P_d/2 (P_d the diametral clearance), its
load Q_j = K_n max(δ_j, 0)^1.5 with K_n the two contacts in series, and δ_r solves
F_r = Σ_j Q_j cos ψ_j. The load zone spans |ψ| < ψ_l, cos ψ_l = P_d/(2δ_r), and Harris's
load-distribution factor is ε = ½(1 − P_d/(2δ_r)) (½: zero clearance, a half circle).
:func:`harris_max_load` is the integral form Q_max = F_r/(Z J_r(ε)) (Stribeck's 4.37 F_r/Z
at ε = ½), which the discrete sum approaches for many balls.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray
from scipy.integrate import quad
from scipy.optimize import brentq

__all__ = ["LoadDistribution", "harris_max_load", "radial_integral", "solve_load_distribution"]


@dataclass(frozen=True)
class LoadDistribution:
    """The rigid-ring solution: ``loads`` Q_j (N) at ``angles`` ψ_j (rad, from the load's
    direction); ``deflection`` δ_r (m), ``epsilon`` ε, ``zone_half_angle`` ψ_l (rad)."""
    angles: NDArray[np.float64]
    loads: NDArray[np.float64]
    deflection: float
    epsilon: float
    zone_half_angle: float

    @property
    def max_load(self) -> float:
        """Q_max (N), the largest ball load."""
        return float(self.loads.max())

    @property
    def loaded_balls(self) -> int:
        """The number of balls that carry load (more than 10⁻⁹ Q_max: a ball on the zone's edge,
        cos ψ_j = P_d/(2δ_r) to rounding, carries none)."""
        return int(np.count_nonzero(self.loads > 1e-9 * self.loads.max()))


def solve_load_distribution(force: float, angles: NDArray[np.float64], k_n: float,
                            clearance: float, oversize: NDArray[np.float64] | None = None) -> LoadDistribution:
    """The ball loads under a radial ``force`` (N, > 0) for balls at ``angles`` ψ_j (rad, from
    the force's direction), contacts in series of stiffness ``k_n`` (N/m^1.5) and diametral
    ``clearance`` P_d (m, ≥ 0); ``oversize``: each ball's diameter over the nominal (m; a set's
    scatter, docs/model.md §3.15), an approach δ_j = δ_r cos ψ_j + δ_t sin ψ_j − P_d/2 + Δd_j with
    the ring's shift δ_t across the load that balances an unequal set (0 for equal balls placed
    symmetrically about the load)."""
    psi = np.asarray(angles, dtype=float)
    c, s = np.cos(psi), np.sin(psi)
    extra = np.zeros_like(c) if oversize is None else np.asarray(oversize, dtype=float)

    def loads(dr: float, dt: float = 0.0) -> NDArray[np.float64]:
        return k_n * np.maximum(dr * c + dt * s - 0.5 * clearance + extra, 0.0) ** 1.5

    def along(dt: float) -> float:   # δ_r that carries the force at a shift δ_t across it
        def residual(dr: float) -> float:
            return float(loads(dr, dt) @ c) - force

        lo = 0.0
        hi = 0.5 * clearance + abs(dt) + (force / k_n) ** (2.0 / 3.0) + 1e-12
        while residual(hi) < 0.0:
            hi *= 2.0
        while residual(lo) > 0.0:
            lo -= hi
        return brentq(residual, lo, hi, xtol=1e-16, rtol=1e-13)

    dt = 0.0
    if oversize is not None and np.any(extra != 0.0):
        def across(dt: float) -> float:
            return float(loads(along(dt), dt) @ s)

        span = float(np.ptp(extra)) + 1e-9
        dt = brentq(across, -span, span, xtol=1e-16, rtol=1e-12)
    dr = along(dt)
    q = loads(dr, dt)
    ratio = min(0.5 * clearance / dr, 1.0)
    return LoadDistribution(psi, q, dr, 0.5 * (1.0 - ratio), math.acos(ratio))


def radial_integral(epsilon: float) -> float:
    """Harris's J_r(ε) = (1/2π) ∫ [1 − (1 − cos ψ)/(2ε)]^1.5 cos ψ dψ over the load zone (0 < ε ≤ 1)."""
    half = math.acos(max(1.0 - 2.0 * epsilon, -1.0))
    val, _ = quad(lambda p: (1.0 - (1.0 - math.cos(p)) / (2.0 * epsilon)) ** 1.5 * math.cos(p), -half, half)
    return val / (2.0 * math.pi)


def harris_max_load(force: float, balls: int, epsilon: float) -> float:
    """Q_max = F_r/(Z J_r(ε)) (N): the integral form of the load distribution."""
    return force / (balls * radial_integral(epsilon))
