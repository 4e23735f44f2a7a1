"""Shaft basis and rotor elements (docs/model.md §2, paper §2; the rotor I/IC-field of Fig. 2).

Like ROSS, each physical part is a small element that contributes its matrices in the
shared generalized coordinates; :class:`rotor_rig.model.rotor.Rotor` assembles them.
All matrices are per transverse plane (the X and Y planes share them), in SI units:
coordinates q are metres (translation, flexible modes) or radians (rigid tilt).

Basis (per plane)::

    Y(s) = Φ(s) T,   Φ(s) = [1, L(s − ½), φ_1(s), …, φ_Next(s)]

``free_free``: T selects the 2 rigid and first N flexible columns (the paper's basis).
``free_free_attachment``: adds residual-flexibility attachment modes — the static
deflection under a unit force at each bearing section s_b, and under a unit force and a
unit moment at each disc s_d, not already carried by the first N modes::

    ψ_F(s) = Σ_{n>N} φ_n(s) φ_n(s_b)/β_n⁴,    ψ_M(s) = Σ_{n>N} φ_n(s) φ_n'(s_d)/β_n⁴

(normalised to unit peak).  The free–free modes are smooth, so they converge slowly on
the shear jump at a stiff support and on the curvature jump under a disc's rocking
inertia (docs/model.md §2.1); these few shapes carry exactly those jumps.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import cached_property

import numpy as np
from numpy.typing import NDArray

from .beam import free_free_betas, free_free_shapes, gauss_legendre_01

__all__ = ["DiscElement", "ElementMatrices", "ImbalanceElement", "ShaftBasis", "ShaftElement"]

Array = NDArray[np.float64]


class ShaftBasis:
    """Shape functions Y(s) of one transverse plane, ``s = z/L`` (docs/model.md §2.1).

    Parameters
    ----------
    length : shaft length L (m)
    flexible_modes : number N of free–free flexible modes kept
    kind : ``"free_free"`` or ``"free_free_attachment"``
    attachments : (s, 0 | 1, label) per attachment mode: 0 = unit force, 1 = unit moment at s
    residual_modes : free–free modes beyond N summed into each attachment mode
    """

    def __init__(self, length: float, flexible_modes: int, kind: str = "free_free",
                 attachments: tuple[tuple[float, int, str], ...] = (), residual_modes: int = 200) -> None:
        if kind not in ("free_free", "free_free_attachment"):
            raise ValueError(f"unknown basis kind {kind!r}")
        self.length = float(length)
        self.flexible_modes = int(flexible_modes)
        self.kind = kind
        n_flex = flexible_modes if kind == "free_free" else flexible_modes + residual_modes
        self.betas_ext: Array = free_free_betas(n_flex)
        columns = [np.eye(2 + n_flex)[:, : 2 + flexible_modes]]
        labels = ["translation", "tilt"] + [f"free-free mode {i + 1}" for i in range(flexible_modes)]
        if kind == "free_free_attachment":
            tail = slice(2 + flexible_modes, None)
            for sb, deriv, what in attachments:
                # static response to a unit force (deriv 0) or moment (deriv 1) at sb carried
                # by the modes beyond N: ψ = Σ_{n>N} φ_n(s) φ_n^(deriv)(sb)/β_n⁴
                load = free_free_shapes(self.betas_ext, np.array([sb]), deriv)[0]
                c = np.zeros(2 + n_flex)
                c[tail] = load[flexible_modes:] / self.betas_ext[flexible_modes:] ** 4
                c /= np.max(np.abs(free_free_shapes(self.betas_ext, np.linspace(0, 1, 601)) @ c[2:]))
                columns.append(c[:, None])
                labels.append(f"{what} attachment at s={sb:.5g}")
        self.transform: Array = np.hstack(columns)
        self.labels: tuple[str, ...] = tuple(labels)

    @property
    def size(self) -> int:
        """Number of generalized coordinates per plane."""
        return self.transform.shape[1]

    def shapes(self, s: Array | float, derivative: int = 0) -> Array:
        """d^k Y/ds^k at positions ``s``; shape (len(s), size)."""
        s = np.atleast_1d(np.asarray(s, dtype=float))
        rigid = np.zeros((s.size, 2))
        if derivative == 0:
            rigid[:, 0] = 1.0
            rigid[:, 1] = self.length * (s - 0.5)
        elif derivative == 1:
            rigid[:, 1] = self.length
        phi = free_free_shapes(self.betas_ext, s, derivative)
        return np.hstack([rigid, phi]) @ self.transform

    @cached_property
    def quadrature(self) -> tuple[Array, Array]:
        """Composite Gauss–Legendre rule on [0, 1] resolving the highest mode kept."""
        panels = max(64, math.ceil(self.betas_ext[-1] / 1.5))
        return gauss_legendre_01(panels, 10)

    def integral(self, da: int, db: int) -> Array:
        """∫₀¹ (d^da Y/ds^da)ᵀ (d^db Y/ds^db) ds, shape (size, size)."""
        s, w = self.quadrature
        a = self.shapes(s, da)
        b = a if db == da else self.shapes(s, db)
        return (a * w[:, None]).T @ b


@dataclass(frozen=True)
class ElementMatrices:
    """One element's contribution, per plane.

    M: mass (kg), G: gyroscopic (kg m², enters as 2θ̇G), K: stiffness (N/m), C: damping
    (N s/m), Jz: polar moment (kg m²), gravity_load: ∫ mass·Y (kg), so Q = g·gravity_load.
    """
    M: Array
    G: Array
    K: Array
    C: Array
    Jz: float
    gravity_load: Array

    def __add__(self, other: ElementMatrices) -> ElementMatrices:
        return ElementMatrices(self.M + other.M, self.G + other.G, self.K + other.K,
                               self.C + other.C, self.Jz + other.Jz, self.gravity_load + other.gravity_load)


@dataclass(frozen=True)
class ShaftElement:
    """Uniform Euler–Bernoulli shaft with rotary inertia and modal damping.

    length (m), diameter (m), youngs_modulus (Pa), density (kg/m³), ``damping``: Table 1's
    modal damping coefficient as ``damping_reading`` reads it — ``ratio``: ζ_s on each flexible
    free–free mode; ``mass_normalised_coefficient``: c (1/s) on the mass-normalised modal
    velocities, i.e. ζ_n = c/(2ω_n) (docs/model.md §2.2).
    """
    length: float
    diameter: float
    youngs_modulus: float
    density: float
    damping: float
    damping_reading: str = "ratio"

    @property
    def area(self) -> float:
        return math.pi * self.diameter**2 / 4

    @property
    def second_moment(self) -> float:
        """I_A = π d⁴/64 (m⁴)."""
        return math.pi * self.diameter**4 / 64

    @property
    def mass(self) -> float:
        return self.density * self.area * self.length

    def free_free_omegas(self, betas: Array) -> Array:
        """Bare-shaft Euler–Bernoulli free–free ω_n = β_n² √(EI/(ρA L⁴)) in rad/s."""
        return betas**2 * math.sqrt(self.youngs_modulus * self.second_moment /
                                    (self.density * self.area * self.length**4))

    def modal_damping_ratios(self, betas: Array) -> Array:
        """ζ_n of the flexible free–free modes (β_n ``betas``) under the damping reading."""
        if self.damping_reading == "ratio":
            return np.full(betas.shape, self.damping)
        return self.damping / (2 * self.free_free_omegas(betas))

    def matrices(self, basis: ShaftBasis) -> ElementMatrices:
        """M = ρAL∫YᵀY + ρI_A L∫Y'ᵀY'/L², G = ρI_A L∫Y'ᵀY'/L², K = EI_A L∫Y''ᵀY''/L⁴,
        C = Tᵀ diag(2ζ ω_n m_n) T on the flexible free–free coordinates (docs/model.md §2.2)."""
        L, rho, A, IA = self.length, self.density, self.area, self.second_moment
        s, w = basis.quadrature
        Y = basis.shapes(s)
        rot = rho * IA / L * basis.integral(1, 1)
        M = rho * A * L * basis.integral(0, 0) + rot
        K = self.youngs_modulus * IA / L**3 * basis.integral(2, 2)
        n_flex = basis.betas_ext.size
        c_ext = np.zeros(2 + n_flex)
        # m_n = ρAL∫φ_n² = ρAL for unit-mean-square modes; ω_n of the bare shaft.
        zeta = self.modal_damping_ratios(basis.betas_ext)
        c_ext[2:] = 2 * zeta * self.free_free_omegas(basis.betas_ext) * rho * A * L
        T = basis.transform
        C = T.T @ (c_ext[:, None] * T)
        gravity_load = rho * A * L * (w @ Y)
        Jz = 2 * rho * IA * L
        return ElementMatrices(M, rot.copy(), K, C, Jz, gravity_load)


@dataclass(frozen=True)
class DiscElement:
    """Rigid disc at z = ``position`` (m): mass (kg), diametral I_x and polar I_z (kg m²)."""
    position: float
    mass: float
    inertia_diametral: float
    inertia_polar: float

    def matrices(self, basis: ShaftBasis) -> ElementMatrices:
        """M += m YᵀY + I_x Y'ᵀY'/L²,  G += (I_z/2) Y'ᵀY'/L²  at s_d (docs/model.md §2.2)."""
        s = self.position / basis.length
        y = basis.shapes(s)[0]
        dy = basis.shapes(s, 1)[0] / basis.length
        M = self.mass * np.outer(y, y) + self.inertia_diametral * np.outer(dy, dy)
        G = 0.5 * self.inertia_polar * np.outer(dy, dy)
        zero = np.zeros_like(M)
        return ElementMatrices(M, G, zero, zero.copy(), self.inertia_polar, self.mass * y)


@dataclass(frozen=True)
class ImbalanceElement:
    """Point mass ``mass`` (kg) at radius ``radius`` ε (m), body angle ``phase`` Δθ (rad),
    at z = ``position`` (m) (docs/model.md §2.4, paper §2.2)."""
    position: float
    mass: float
    radius: float
    phase: float

    def shape(self, basis: ShaftBasis) -> Array:
        return basis.shapes(self.position / basis.length)[0]
