"""Rotor eigen-analysis: free–free shaft frequencies and whirl modes on linear supports.

At constant spin Ω, about q = 0, the X and Y planes of the rotor on isotropic supports
combine into one complex coordinate z = q_X + i q_Y (docs/model.md §2.6)::

    M̃ z̈ + (C + c_s B − 2iΩG) ż + (K + k_s B) z = 0,   B = Σ_b Y(s_b)ᵀY(s_b)

An eigenvalue λ = σ + iω with ω > 0 is a forward whirl (the orbit turns with the spin,
X towards Y), ω < 0 a backward whirl.  No doubled frequencies, no eigenvector sorting.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..config import RigConfig
from ..model.ring import OuterRing
from ..model.rotor import Rotor
from ..units import RPM

__all__ = ["WhirlMode", "campbell", "rotor_modes", "shaft_free_free_hz"]


@dataclass(frozen=True)
class WhirlMode:
    hz: float             # damped whirl frequency |Im λ|/2π (Hz)
    natural_hz: float     # |λ|/2π (Hz)
    whirl: str            # "forward" | "backward"
    damping_ratio: float  # −Re λ/|λ|

    def as_dict(self) -> dict[str, float | str]:
        return {"hz": self.hz, "natural_hz": self.natural_hz, "whirl": self.whirl,
                "damping_ratio": self.damping_ratio}


def shaft_free_free_hz(rotor: Rotor, count: int | None = None) -> list[float]:
    """Bare shaft's Euler–Bernoulli free–free flexible frequencies (Hz), docs/model.md §2.1."""
    betas = rotor.basis.betas_ext[: count or rotor.basis.flexible_modes]
    return [float(w) / (2 * math.pi) for w in rotor.shaft.free_free_omegas(betas)]


def rotor_modes(rotor: Rotor, support_stiffness: float, rpm: float, support_damping: float = 0.0,
                damped: bool = True, count: int | None = None) -> list[WhirlMode]:
    """Whirl modes of the rotor on isotropic linear supports at its bearing sections.

    support_stiffness (N/m), support_damping (N s/m), rpm: constant spin speed.
    ``damped=False`` drops the shaft's modal damping and the support damping.
    Returns modes sorted by frequency (rigid-body modes with λ ≈ 0 left out).
    """
    omega = rpm * RPM
    B = rotor.bearing_shapes.T @ rotor.bearing_shapes
    K = rotor.matrices.K + support_stiffness * B
    D = -2j * omega * rotor.matrices.G
    if damped:
        D = D + rotor.matrices.C + support_damping * B
    n = rotor.n
    Minv = rotor.M_inv
    A = np.zeros((2 * n, 2 * n), dtype=complex)
    A[:n, n:] = np.eye(n)
    A[n:, :n] = -Minv @ K
    A[n:, n:] = -Minv @ D
    lam = np.linalg.eigvals(A)
    scale = max(1.0, float(np.max(np.abs(lam))))
    modes = []
    for lv in lam:
        if abs(lv.imag) < 1e-9 * scale:
            continue  # rigid-body or overdamped (no whirl)
        mag = abs(lv)
        zeta = float(-lv.real / mag)
        zeta = 0.0 if abs(zeta) < 1e-10 else zeta  # round-off of an undamped system
        modes.append(WhirlMode(abs(lv.imag) / (2 * math.pi), mag / (2 * math.pi),
                               "forward" if lv.imag > 0 else "backward", zeta))
    modes.sort(key=lambda m: (m.hz, m.whirl))
    return modes[:count] if count else modes


def campbell(rotor: Rotor, support_stiffness: float, rpms: list[float], count: int = 8,
             damped: bool = True) -> list[dict[str, object]]:
    """The ``rotor`` block of ``rotor-rig modes --json``: modes at each speed."""
    return [{"rpm": float(rpm), "support_stiffness": float(support_stiffness),
             "modes": [m.as_dict() for m in rotor_modes(rotor, support_stiffness, rpm, damped=damped,
                                                         count=count)]}
            for rpm in rpms]


def ring_summary(cfg: RigConfig) -> dict[str, object]:
    """The ``ring`` block of ``rotor-rig modes --json``: undamped natural frequencies (Hz) per
    order of the free outer ring, for the configured variant and Ω, and for every variant
    at that Ω (the stationary form is Ω = 0 by construction)."""
    import dataclasses

    ring = cfg.outer_ring
    variants = {}
    for v in ("rotating", "inextensional", "stationary"):
        c = dataclasses.replace(cfg, outer_ring=dataclasses.replace(ring, model="flexible", variant=v))
        variants[v] = OuterRing(c).natural_frequencies_hz()
    return {"model": ring.model, "variant": ring.variant, "angular_velocity": ring.angular_velocity,
            "hz": OuterRing(cfg).natural_frequencies_hz(), "variants": variants}
