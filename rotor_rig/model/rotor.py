"""The rotor: shaft + discs + imbalances + spin, assembled (docs/model.md §2, paper §2, Fig. 2).

State of the rotor (flat float64 array, see :class:`~rotor_rig.model.state_layout.RotorLayout`)::

    [q_X (n), q_Y (n), θ, q̇_X (n), q̇_Y (n), θ̇]

Equations (Lagrange on T − U of docs/model.md §2.2, with exact point-mass imbalances)::

    𝕄(q, θ) v̇ = r(q, v, θ) + Q,    v = (q̇_X, q̇_Y, θ̇)

    𝕄 = [[M̃, 0, c_X], [0, M̃, c_Y], [c_Xᵀ, c_Yᵀ, J̃]]     (an "arrow" matrix)
    M̃ = M + Σ_u m_u y_u y_uᵀ,    J̃ = J_z + Σ_u m_u ε_u²
    c_X = −Σ_u m_u ε_u sin φ_u y_u,   c_Y = −2 G q_X + Σ_u m_u ε_u cos φ_u y_u,  φ_u = θ + Δθ_u
    r_X = −K q_X − C q̇_X − 2θ̇ G q̇_Y + Σ_u m_u ε_u θ̇² cos φ_u y_u
    r_Y = −K q_Y − C q̇_Y + 2θ̇ G q̇_X + Σ_u m_u ε_u θ̇² sin φ_u y_u
    r_θ = 2 q̇_Xᵀ G q̇_Y

M̃ is constant, so 𝕄 v̇ = f is solved exactly by the Schur complement on the θ row
(one precomputed M̃⁻¹, no factorisation in the time loop).  This is the paper's
IC-field with the configuration-dependent inertia kept; energy
T + U is conserved exactly by the continuous model.

The kernels are pure numba functions over flat arrays; the :class:`Rotor` class owns the
parameters and the state layout and is what the rest of the code talks to.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import NamedTuple

import numba as nb
import numpy as np
from numpy.typing import NDArray

from ..config import RigConfig
from .shaft import DiscElement, ElementMatrices, ImbalanceElement, ShaftBasis, ShaftElement
from .state_layout import (
    ROTOR_X,
    ROTOR_Y,
    RotorLayout,
    rotor_angle,
    rotor_coordinate,
    rotor_rate,
    rotor_rate_of,
    rotor_speed,
)

__all__ = [
    "Rotor",
    "RotorParams",
    "add_section_force",
    "rotor_accelerations",
    "section_kinematics",
    "smooth_speed_profile",
]

Array = NDArray[np.float64]


class RotorParams(NamedTuple):
    """Flat arrays the kernels read (built once by :class:`Rotor`)."""
    M_inv: Array        # (n, n) inverse of M̃ (kg⁻¹)
    G: Array            # (n, n) gyroscopic matrix (kg m²)
    K: Array            # (n, n) stiffness (N/m)
    C: Array            # (n, n) modal damping (N s/m)
    J: float            # J̃ = J_z + Σ m_u ε_u² (kg m²)
    gravity_force: Array  # (2, n) generalized gravity force per plane (N)
    gravity: Array      # (2,) g vector (m/s²)
    imb_shape: Array    # (k, n) Y(s_u)
    imb_mass: Array     # (k,) kg
    imb_radius: Array   # (k,) m
    imb_phase: Array    # (k,) rad
    imb_exact: bool     # point mass in T (True) or the paper's force-only eq. 11 (False)
    load_shape: Array   # (n,) Y(z_load), the section the radial load acts on


@dataclass(frozen=True, kw_only=True)
class Drive:
    """Spin input, built with keywords: ``mode="torque"`` with ``torque`` (N m, constant motor
    torque), or ``mode="speed"``, a prescribed speed profile (cubic smoothstep from
    ``speed_start`` to ``speed_end`` rad/s over ``ramp_time`` s, beginning at ``ramp_start``
    s; :func:`smooth_speed_profile`).

    Examples
    --------
    >>> Drive(torque=0.3).prescribed
    False
    >>> Drive(mode="speed", speed_end=376.99, ramp_time=1.0).speed_end
    376.99
    """
    mode: str = "torque"   # "torque" | "speed"
    torque: float = 0.0
    speed_start: float = 0.0
    speed_end: float = 0.0
    ramp_time: float = 0.0
    ramp_start: float = 0.0

    @classmethod
    def constant_speed(cls, omega: float) -> Drive:
        """Spin held at ``omega`` rad/s."""
        return cls(mode="speed", speed_start=omega, speed_end=omega)

    @property
    def prescribed(self) -> bool:
        return self.mode == "speed"


# --------------------------------------------------------------------------- kernels

@nb.njit(cache=True, inline="always")
def smooth_speed_profile(t: float, speed_start: float, speed_end: float, ramp_start: float,
                         ramp_time: float) -> tuple[float, float]:
    """Prescribed spin speed at time ``t`` (s): cubic smoothstep from ``speed_start`` (t ≤
    ``ramp_start``) to ``speed_end`` rad/s (t ≥ ``ramp_start + ramp_time``), the fields of
    :class:`Drive`.

    Returns (θ̇, θ̈) in rad/s, rad/s².
    """
    tau = t - ramp_start
    if ramp_time <= 0.0 or tau >= ramp_time:
        return speed_end, 0.0
    if tau <= 0.0:
        return speed_start, 0.0
    x = tau / ramp_time
    dw = speed_end - speed_start
    return speed_start + dw * x * x * (3.0 - 2.0 * x), dw * 6.0 * x * (1.0 - x) / ramp_time


@nb.njit(cache=True, inline="always")
def section_kinematics(shapes: Array, b: int, y: Array) -> tuple[float, float, float, float]:
    """Centre (x, y) and velocity (ẋ, ẏ) of the shaft section with shape row Y(s_b) =
    ``shapes[b]``, from the rotor's states at the start of the system state ``y`` (read by
    offset: no views, docs/engine.md §8)."""
    n = shapes.shape[1]
    x = 0.0
    yy = 0.0
    vx = 0.0
    vy = 0.0
    for i in range(n):
        sh = shapes[b, i]
        x += sh * y[rotor_coordinate(n, ROTOR_X, i)]
        yy += sh * y[rotor_coordinate(n, ROTOR_Y, i)]
        vx += sh * y[rotor_rate(n, ROTOR_X, i)]
        vy += sh * y[rotor_rate(n, ROTOR_Y, i)]
    return x, yy, vx, vy


@nb.njit(cache=True, inline="always")
def add_section_force(shapes: Array, b: int, fx: float, fy: float, QX: Array, QY: Array) -> None:
    """Q_X += Y(s_b)ᵀ F_X, Q_Y += Y(s_b)ᵀ F_Y with Y(s_b) = ``shapes[b]``: the paper's TF m(z)
    (docs/model.md §2.3)."""
    for i in range(shapes.shape[1]):
        QX[i] += shapes[b, i] * fx
        QY[i] += shapes[b, i] * fy


@nb.njit(cache=True)
def rotor_accelerations(p: RotorParams, qX: Array, qY: Array, theta: float, vX: Array, vY: Array,
                        omega: float, QX: Array, QY: Array, torque: float, prescribed: bool,
                        alpha_prescribed: float, aX: Array, aY: Array, work: Array) -> tuple[float, float]:
    """Rotor equations of motion (module docstring); writes q̈_X, q̈_Y into aX, aY.

    QX, QY: generalized forces from bearings/supports (N); torque: motor + bearing torque
    about +Z (N m). With ``prescribed`` the spin acceleration is ``alpha_prescribed`` and
    the drive supplies whatever extra torque that takes.  Gravity and imbalance act here.

    ``work``: scratch of ≥ 6n floats (r, c and M̃⁻¹c of both planes; no allocation here).

    Returns (θ̈, extra drive torque): the latter is 0 when not prescribed.
    """
    n = qX.size
    rX, rY, cX, cY = work[0:n], work[n:2 * n], work[2 * n:3 * n], work[3 * n:4 * n]
    mcX, mcY = work[4 * n:5 * n], work[5 * n:6 * n]
    cX[:] = 0.0
    gx, gy = p.gravity[0], p.gravity[1]
    r_th = torque
    # explicit loops: for these small n a BLAS call per product costs more than the product
    for i in range(n):
        sX = QX[i] + gx * p.gravity_force[0, i]
        sY = QY[i] + gy * p.gravity_force[1, i]
        gvx = 0.0
        gvy = 0.0
        gq = 0.0
        for j in range(n):
            sX -= p.K[i, j] * qX[j] + p.C[i, j] * vX[j]
            sY -= p.K[i, j] * qY[j] + p.C[i, j] * vY[j]
            gvx += p.G[i, j] * vX[j]
            gvy += p.G[i, j] * vY[j]
            gq += p.G[i, j] * qX[j]
        rX[i] = sX - 2.0 * omega * gvy
        rY[i] = sY + 2.0 * omega * gvx
        r_th += 2.0 * vX[i] * gvy
        cY[i] = -2.0 * gq
    for u in range(p.imb_mass.size):
        phi = theta + p.imb_phase[u]
        me = p.imb_mass[u] * p.imb_radius[u]
        c, s = math.cos(phi), math.sin(phi)
        y = p.imb_shape[u]
        w2 = me * omega * omega
        for i in range(n):
            rX[i] += w2 * c * y[i]
            rY[i] += w2 * s * y[i]
        if p.imb_exact:
            r_th += me * (-gx * s + gy * c)  # gravity torque on the eccentric mass
            for i in range(n):
                cX[i] -= me * s * y[i]
                cY[i] += me * c * y[i]
    # Schur complement of the arrow matrix on the θ row.
    # aX, aY hold M̃⁻¹ r first; mcX, mcY = M̃⁻¹ c
    c_mr = 0.0
    c_mc = 0.0
    for i in range(n):
        a0 = 0.0
        a1 = 0.0
        a2 = 0.0
        a3 = 0.0
        for j in range(n):
            m = p.M_inv[i, j]
            a0 += m * rX[j]
            a1 += m * rY[j]
            a2 += m * cX[j]
            a3 += m * cY[j]
        aX[i] = a0
        aY[i] = a1
        mcX[i] = a2
        mcY[i] = a3
    for i in range(n):
        c_mr += cX[i] * aX[i] + cY[i] * aY[i]
        c_mc += cX[i] * mcX[i] + cY[i] * mcY[i]
    extra = 0.0
    if prescribed:
        alpha = alpha_prescribed
        # torque the drive must add: J̃α + c·a − r_θ with a = M̃⁻¹(r − c α)
        extra = (p.J - c_mc) * alpha + c_mr - r_th
    else:
        alpha = (r_th - c_mr) / (p.J - c_mc)
    for i in range(n):
        aX[i] -= mcX[i] * alpha
        aY[i] -= mcY[i] * alpha
    return alpha, extra


@nb.njit(cache=True)
def rotor_state_derivative(p: RotorParams, t: float, y: Array, QX: Array, QY: Array, torque: float, prescribed: bool,
                           speed_start: float, speed_end: float, ramp_start: float, ramp_time: float,
                           dy: Array, work: Array) -> float:
    """d/dt of the rotor's states (the first 4n+2 entries of ``y``) into ``dy``, given the
    generalized forces of whatever carries it and the torque on the spin; with
    ``prescribed`` the spin follows :func:`smooth_speed_profile`; ``work`` ≥ 6n floats of
    scratch. Returns the extra torque the prescribed drive supplies (0 otherwise)."""
    n = p.K.shape[0]
    alpha_p = 0.0
    if prescribed:
        _, alpha_p = smooth_speed_profile(t, speed_start, speed_end, ramp_start, ramp_time)
    x0, y0 = rotor_coordinate(n, ROTOR_X, 0), rotor_coordinate(n, ROTOR_Y, 0)
    vx0, vy0 = rotor_rate(n, ROTOR_X, 0), rotor_rate(n, ROTOR_Y, 0)
    alpha, extra = rotor_accelerations(p, y[x0:x0 + n], y[y0:y0 + n], y[rotor_angle(n)], y[vx0:vx0 + n],
                                       y[vy0:vy0 + n], y[rotor_speed(n)], QX, QY, torque, prescribed, alpha_p,
                                       dy[vx0:vx0 + n], dy[vy0:vy0 + n], work)
    for i in range(rotor_angle(n) + 1):   # the positions' rates are the velocity states
        dy[i] = y[rotor_rate_of(n, i)]
    dy[rotor_speed(n)] = alpha
    return extra


# --------------------------------------------------------------------------- object layer

class Rotor:
    """Assembled rotor: owns the matrices, the state layout and the kernel parameters.

    Build with :meth:`from_config`; ``n`` is the number of coordinates per plane.
    """

    def __init__(self, basis: ShaftBasis, shaft: ShaftElement, discs: tuple[DiscElement, ...],
                 imbalances: tuple[ImbalanceElement, ...], imbalance_model: str,
                 gravity: tuple[float, float], bearing_positions: tuple[float, ...],
                 load_position: float = 0.0) -> None:
        self.basis, self.shaft, self.discs, self.imbalances = basis, shaft, discs, imbalances
        self.imbalance_exact = imbalance_model == "exact"
        self.gravity = np.asarray(gravity, dtype=float)
        self.bearing_positions = tuple(bearing_positions)
        parts: ElementMatrices = shaft.matrices(basis)
        for d in discs:
            parts = parts + d.matrices(basis)
        self.matrices = parts
        self.imb_shape = np.array([u.shape(basis) for u in imbalances]).reshape(len(imbalances), basis.size)
        M_t = parts.M.copy()
        J_t = parts.Jz
        fg = parts.gravity_load.copy()
        if self.imbalance_exact:
            for u, y in zip(imbalances, self.imb_shape, strict=False):
                M_t += u.mass * np.outer(y, y)
                J_t += u.mass * u.radius**2
                fg += u.mass * y
        self.M_total, self.J_total = M_t, J_t
        self.M_inv = np.linalg.inv(M_t)
        self.layout = RotorLayout(basis.size)
        self.bearing_shapes = basis.shapes(np.array(bearing_positions) / basis.length)
        self.params = RotorParams(
            M_inv=np.ascontiguousarray(self.M_inv), G=parts.G, K=parts.K, C=parts.C, J=float(J_t),
            gravity_force=np.ascontiguousarray(np.vstack([fg, fg])), gravity=self.gravity.copy(),
            imb_shape=np.ascontiguousarray(self.imb_shape),
            imb_mass=np.array([u.mass for u in imbalances], dtype=float),
            imb_radius=np.array([u.radius for u in imbalances], dtype=float),
            imb_phase=np.array([u.phase for u in imbalances], dtype=float),
            imb_exact=self.imbalance_exact,
            load_shape=np.ascontiguousarray(basis.shapes(np.array([load_position]) / basis.length)[0]))

    @classmethod
    def from_config(cls, cfg: RigConfig, flexible_modes: int | None = None, basis: str | None = None,
                    gravity: bool = True, imbalance: bool = True) -> Rotor:
        """Rotor of a scenario; optional overrides of N, the basis kind, gravity, imbalance."""
        r, mat = cfg.rotor, cfg.material
        L = r.shaft.length
        attachments = tuple((z / L, 0, "bearing force") for z in r.bearing_positions)
        for d in r.discs:
            attachments += ((d.position / L, 0, "disc force"), (d.position / L, 1, "disc moment"))
        shaft_basis = ShaftBasis(L, r.shaft.flexible_modes if flexible_modes is None else flexible_modes,
                                 basis or r.shaft.basis, attachments)
        shaft = ShaftElement(L, r.shaft.diameter, mat.youngs_modulus, mat.density, r.shaft.modal_damping,
                             r.shaft.modal_damping_reading)
        discs = []
        for d in r.discs:
            ix, iz = d.inertias(mat.density)
            discs.append(DiscElement(d.position, d.mass(mat.density), ix, iz))
        imbs = tuple(ImbalanceElement(u.position, u.mass, u.radius, math.radians(u.phase_deg))
                     for u in r.imbalances) if imbalance else ()
        g = cfg.gravity.vector if gravity else (0.0, 0.0)
        rotor = cls(shaft_basis, shaft, tuple(discs), imbs, r.imbalance_model, g, r.bearing_positions,
                    cfg.load.position)
        return rotor

    @property
    def n(self) -> int:
        return self.basis.size

    def section_shape(self, z: float) -> Array:
        """Y(s) row of the section at axial position z (m)."""
        return self.basis.shapes(z / self.basis.length)[0]

    def hanging_angle(self) -> float:
        """Spin angle θ at which the resultant imbalance Σ m ε e^{iΔθ} points along gravity
        (the stable rest position; 0 without imbalance or gravity)."""
        resultant = sum(u.mass * u.radius * complex(math.cos(u.phase), math.sin(u.phase)) for u in self.imbalances)
        if abs(resultant) == 0.0 or not np.any(self.gravity) or not self.imbalance_exact:
            return 0.0
        return math.atan2(self.gravity[1], self.gravity[0]) - math.atan2(resultant.imag, resultant.real)

    def state_scale(self, out: Array) -> None:
        """Typical magnitudes of the rotor's states (for finite-difference Jacobians), in place."""
        L = self.layout
        out[L.qX] = out[L.qY] = 1e-5
        out[L.vX] = out[L.vY] = 1e-3
        out[L.theta] = 1.0
        out[L.omega] = 1.0

    # -- energy (plain NumPy; used by tests and diagnostics, not the time loop) --------
    def coupling(self, qX: Array, theta: float) -> tuple[Array, Array]:
        """(c_X, c_Y): the θ̇ column of the mass matrix 𝕄."""
        cX = np.zeros(self.n)
        cY = -2.0 * self.matrices.G @ qX
        if self.imbalance_exact:
            for u, y in zip(self.imbalances, self.imb_shape, strict=False):
                me = u.mass * u.radius
                cX -= me * math.sin(theta + u.phase) * y
                cY += me * math.cos(theta + u.phase) * y
        return cX, cY

    def kinetic_energy(self, state: Array) -> float:
        L = self.layout
        qX, th, vX, vY, w = state[L.qX], state[L.theta], state[L.vX], state[L.vY], state[L.omega]
        cX, cY = self.coupling(qX, th)
        M = self.M_total
        return float(0.5 * (vX @ M @ vX + vY @ M @ vY + self.J_total * w * w) + w * (cX @ vX + cY @ vY))

    def potential_energy(self, state: Array) -> float:
        """Strain energy + gravity potential (J)."""
        L = self.layout
        qX, qY, th = state[L.qX], state[L.qY], state[L.theta]
        K = self.matrices.K
        fg = self.params.gravity_force[0]
        gx, gy = self.gravity
        v = 0.5 * (qX @ K @ qX + qY @ K @ qY) - (gx * fg @ qX + gy * fg @ qY)
        if self.imbalance_exact:
            for u in self.imbalances:
                v -= u.mass * u.radius * (gx * math.cos(th + u.phase) + gy * math.sin(th + u.phase))
        return float(v)
