"""Deep-groove ball bearing: balls, cage, contacts, friction, damage (MODEL.md §2, paper §3, Fig. 4).

Planar, inertial frame, origin O at the outer-ring centre (fixed).  Bodies of Fig. 4:

- ball j: centre P_j, velocity v_j, spin φ_j (m_b, I_b = 0.4 m_b r_b²)
- cage: P_c, v_c, θ_c (m_c, I_c), guided on the inner ring by a spring–damper pair
- inner ring: the shaft section (position, velocity and spin come from the rotor)
- outer ring: fixed centre; its flexible deformation enters through a ring-coordinate table
  (:func:`ring_deformation`), empty for a rigid ring.

Contacts (one kernel per kind; each returns the force on both bodies, and δ, N, F_t, s):

- :func:`inner_race_contact`  ball–inner race   δ = δ0_i + r_i + r_b − ρ − D
- :func:`outer_race_contact`  ball–outer race   δ = δ0_o + ρ + r_b − r_o − u_R(α) − D
- :func:`pocket_contact`      ball–cage pocket  δ± = ±e − c_p/2 (two flat sides)
- :func:`cage_guidance`       cage–inner ring spring, damper and rotational damper

The normal force of every contact acts along −∂δ/∂(coordinates), so the damage depth D
and the ring deformation u_R(α), both functions of the contact angle α, give their exact
tangential components (the paper's MTF "moving load"); the potential of a contact is
(2/5) κ δ^2.5 H(δ) and power balances with no source terms (MODEL.md §2, §4).

Bearing state (flat, per bearing; :class:`BearingLayout`)::

    [x_1..x_Z, y_1..y_Z, φ_1..φ_Z, x_c, y_c, θ_c,  (positions, 3Z+3)
     ẋ_1..ẋ_Z, ẏ_1..ẏ_Z, φ̇_1..φ̇_Z, ẋ_c, ẏ_c, θ̇_c]  (velocities, 3Z+3)
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import NamedTuple

import numba as nb
import numpy as np
from numpy.typing import NDArray

from ..config import RigConfig
from .ring import ring_deformation, ring_deformation_at, ring_load, ring_load_at, ring_radial_shapes

__all__ = [
    "CONTACT_INNER",
    "CONTACT_OUTER",
    "CONTACT_POCKET_MINUS",
    "CONTACT_POCKET_PLUS",
    "DAMAGE_BALL",
    "DAMAGE_INNER",
    "DAMAGE_NONE",
    "DAMAGE_OUTER",
    "OUT_DELTA",
    "OUT_FRICTION",
    "OUT_NORMAL",
    "OUT_SLIP",
    "Bearing",
    "BearingLayout",
    "BearingParams",
    "bearing_dynamics",
    "cage_guidance",
    "inner_race_contact",
    "kragelsky",
    "normal_force",
    "outer_race_contact",
    "pit_depth",
    "pocket_contact",
    "quasi_static_bearing",
    "quasi_static_ring_jacobian",
    "ring_deformation",
]

Array = NDArray[np.float64]

DAMAGE_NONE, DAMAGE_INNER, DAMAGE_OUTER, DAMAGE_BALL = 0, 1, 2, 3
DAMAGE_CODES = {"inner_race": DAMAGE_INNER, "outer_race": DAMAGE_OUTER, "ball": DAMAGE_BALL}
# contact index and quantity index of the per-contact output table (Z, 4, 4)
CONTACT_INNER, CONTACT_OUTER, CONTACT_POCKET_PLUS, CONTACT_POCKET_MINUS = 0, 1, 2, 3
OUT_DELTA, OUT_NORMAL, OUT_FRICTION, OUT_SLIP = 0, 1, 2, 3


class BearingParams(NamedTuple):
    """Everything the bearing kernels read; SI units."""
    Z: int
    m_b: float          # ball mass (kg)
    I_b: float          # ball moment of inertia (kg m²)
    r_b: float          # ball radius (m)
    r_i: float          # inner race contact radius (m)
    r_o: float          # outer race contact radius (m)
    d0_i: float         # preload approach, inner (m)
    d0_o: float         # preload approach, outer (m)
    k_i: float          # Hertz κ, inner (N/m^1.5)
    k_o: float          # Hertz κ, outer
    k_c: float          # Hertz κ, cage pocket
    c_n: float          # contact damping (N s/m)
    damp_in_contact: bool  # True: c δ̇ H(δ); False: the paper's c δ̇ regardless of clearance
    mu_a: float         # Kragelsky coefficients (eq. 25)
    mu_b: float
    mu_c: float
    mu_d: float
    m_c: float          # cage mass (kg)
    I_c: float          # cage moment of inertia (kg m²)
    c_p: float          # total pocket clearance (m)
    k_g: float          # cage guidance stiffness (N/m)
    c_g: float          # cage guidance damping (N s/m)
    c_r: float          # cage rotational damping (N m s)
    gx: float           # gravity (m/s²)
    gy: float
    dmg_location: int   # DAMAGE_* code
    dmg_depth: float    # h_d (m)
    dmg_width: float    # w_d (m)
    dmg_phase: float    # θ_D (rad): body angle on the inner ring / ball, fixed angle for the outer race
    ring_speed: float   # Ω of the outer ring (rad/s)
    pocket_angle: Array  # (Z,) 2πj/Z
    quasi_static: bool  # massless balls on a kinematic cage (:func:`quasi_static_bearing`)
    k_s: float          # κ of the inner and outer contact in series (N/m^1.5)
    c_s: float          # contact damping of the pair in series, c/2 (N s/m)
    cage_ratio: float   # kinematic cage speed / shaft speed, r_i/(r_i + r_o)
    qs_split: float     # δ_i/δ of the series pair, (κ_s/κ_i)^(2/3)


@dataclass(frozen=True)
class BearingLayout:
    """Index map of one bearing's states inside a system state vector."""
    Z: int
    offset: int = 0
    dynamic: bool = True   # False: the quasi-static bearing, no states of its own

    @property
    def npos(self) -> int:
        return 3 * self.Z + 3 if self.dynamic else 0

    @property
    def size(self) -> int:
        return 2 * self.npos

    def _pos(self, k: int) -> slice:
        return slice(self.offset + k * self.Z, self.offset + (k + 1) * self.Z)

    def _vel(self, k: int) -> slice:
        return slice(self.offset + self.npos + k * self.Z, self.offset + self.npos + (k + 1) * self.Z)

    @property
    def x(self) -> slice:
        return self._pos(0)

    @property
    def y(self) -> slice:
        return self._pos(1)

    @property
    def phi(self) -> slice:
        return self._pos(2)

    @property
    def vx(self) -> slice:
        return self._vel(0)

    @property
    def vy(self) -> slice:
        return self._vel(1)

    @property
    def phid(self) -> slice:
        return self._vel(2)

    @property
    def cage(self) -> slice:
        """x_c, y_c, θ_c."""
        return slice(self.offset + 3 * self.Z, self.offset + 3 * self.Z + 3)

    @property
    def cage_vel(self) -> slice:
        """ẋ_c, ẏ_c, θ̇_c."""
        return slice(self.offset + self.npos + 3 * self.Z, self.offset + self.npos + 3 * self.Z + 3)


# --------------------------------------------------------------------------- constitutive laws

@nb.njit(cache=True, inline="always")
def kragelsky(s: float, a: float, b: float, c: float, d: float) -> float:
    """μ(s) = sign(s)[(a + b|s|) e^(−c|s|) + d] (paper eq. 25), s in m/s."""
    if s == 0.0:
        return 0.0
    x = abs(s)
    mu = (a + b * x) * math.exp(-c * x) + d
    return mu if s > 0.0 else -mu


@nb.njit(cache=True, inline="always")
def normal_force(delta: float, ddelta: float, kappa: float, c: float, in_contact: bool) -> float:
    """N = κ δ^1.5 H(δ) + c δ̇ (paper eq. 26); with ``in_contact`` the damping is c δ̇ H(δ)."""
    if delta > 0.0:
        return kappa * delta * math.sqrt(delta) + c * ddelta
    return 0.0 if in_contact else c * ddelta


@nb.njit(cache=True, inline="always")
def damping_applies(delta: float, in_contact: bool) -> bool:
    return delta > 0.0 or not in_contact


@nb.njit(cache=True, inline="always")
def wrap_angle(a: float) -> float:
    """Angle wrapped to [−π, π)."""
    return a - 2.0 * math.pi * math.floor((a + math.pi) / (2.0 * math.pi))


@nb.njit(cache=True, inline="always")
def pit_depth(x: float, radius: float, depth: float, width: float) -> tuple[float, float]:
    """Drop D(x) of a body of radius ``radius`` into a pit, and dD/dx (MODEL.md §2 "Damage").

    D = min(h_d, R − √(R² − u²)), u = w_d/2 − |x| for |x| < w_d/2, else 0; x is the arc
    length from the pit centre.
    """
    half = 0.5 * width
    ax = abs(x)
    if ax >= half:
        return 0.0, 0.0
    u = half - ax
    root = math.sqrt(radius * radius - u * u)
    sag = radius - root
    if sag >= depth:
        return depth, 0.0
    slope = u / root  # dD/du
    return sag, (-slope if x > 0.0 else slope)


# --------------------------------------------------------------------------- contacts

@nb.njit(cache=True)
def inner_race_contact(p: BearingParams, bx: float, by: float, bvx: float, bvy: float, bphi: float, bw: float,
                       rx: float, ry: float, rvx: float, rvy: float, th: float, om: float, damaged: bool,
                       out: Array) -> tuple[float, float, float, float, float]:
    """Ball–inner race. Ball (centre, velocity, spin angle/speed), inner ring (centre, velocity,
    spin angle/speed). Returns (F_x, F_y on the ball, torque on the ball, torque on the
    rotor, dissipated power); the inner ring gets −F. Writes δ, N, F_t, s into ``out``."""
    dx = bx - rx
    dy = by - ry
    rho = math.sqrt(dx * dx + dy * dy)
    nx = dx / rho
    ny = dy / rho
    tx = -ny
    ty = nx
    ux = bvx - rvx
    uy = bvy - rvy
    ut = ux * tx + uy * ty
    delta = p.d0_i + p.r_i + p.r_b - rho
    ddelta = -(ux * nx + uy * ny)
    g_t = 0.0        # tangential share of the normal force, −∂δ/∂α / ρ
    dmg_ball = 0.0   # −∂δ/∂φ_ball per unit N
    dmg_ring = 0.0   # −∂δ/∂θ per unit N
    if damaged and (p.dmg_location == DAMAGE_INNER or p.dmg_location == DAMAGE_BALL):
        alpha = math.atan2(ny, nx)
        alphad = ut / rho
        if p.dmg_location == DAMAGE_INNER:   # pit on the inner race, moving with the shaft
            x = p.r_i * wrap_angle(alpha - th - p.dmg_phase)
            D, dD = pit_depth(x, p.r_b, p.dmg_depth, p.dmg_width)
            delta -= D
            ddelta -= dD * p.r_i * (alphad - om)
            g_t = dD * p.r_i / rho
            dmg_ring = -dD * p.r_i
        else:                                 # defect on the ball, touching at −n
            x = p.r_b * wrap_angle(alpha + math.pi - bphi - p.dmg_phase)
            D, dD = pit_depth(x, p.r_i, p.dmg_depth, p.dmg_width)
            delta -= D
            ddelta -= dD * p.r_b * (alphad - bw)
            g_t = dD * p.r_b / rho
            dmg_ball = -dD * p.r_b
    N = normal_force(delta, ddelta, p.k_i, p.c_n, p.damp_in_contact)
    s = ut - p.r_b * bw - p.r_i * om
    Ft = -kragelsky(s, p.mu_a, p.mu_b, p.mu_c, p.mu_d) * max(N, 0.0)
    ft_total = N * g_t + Ft
    fx = N * nx + ft_total * tx
    fy = N * ny + ft_total * ty
    diss = -Ft * s
    if damping_applies(delta, p.damp_in_contact):
        diss += p.c_n * ddelta * ddelta
    out[OUT_DELTA] = delta
    out[OUT_NORMAL] = N
    out[OUT_FRICTION] = Ft
    out[OUT_SLIP] = s
    return fx, fy, -p.r_b * Ft + N * dmg_ball, -p.r_i * Ft + N * dmg_ring, diss


@nb.njit(cache=True)
def outer_race_contact(p: BearingParams, bx: float, by: float, bvx: float, bvy: float, bphi: float, bw: float,
                       damaged: bool, ring_order: NDArray[np.int64], ring_coef: Array, ring_angle: float,
                       ring_q: Array, ring_qd: Array, ring_Q: Array, out: Array
                       ) -> tuple[float, float, float, float, float]:
    """Ball–outer race (ring centre fixed at O, ring turned by ``ring_angle`` = Ωt).

    The ring deformation is evaluated at the material angle θ_c = α − Ωt (MODEL.md §2–3).
    Returns (F_x, F_y, torque on the ball, dissipated power, ring-drive power); adds the
    reaction (radial N outward, tangential −F_t) to ``ring_Q``.  The ring-drive power
    Ω (N ∂u_R/∂θ + F_t r_o) is what keeps a loaded ring turning at Ω (0 for Ω = 0).
    """
    rho = math.sqrt(bx * bx + by * by)
    nx = bx / rho
    ny = by / rho
    tx = -ny
    ty = nx
    alpha = math.atan2(ny, nx)
    vt = bvx * tx + bvy * ty
    alphad = vt / rho
    theta_c = alpha - ring_angle
    uR, duR, uRd, uthd = ring_deformation(theta_c, ring_order, ring_coef, ring_q, ring_qd)
    delta = p.d0_o + rho + p.r_b - p.r_o - uR
    ddelta = (bvx * nx + bvy * ny) - uRd - duR * (alphad - p.ring_speed)
    g_t = duR / rho   # the moving-load term (paper MTF2)
    dmg_ball = 0.0
    if damaged and p.dmg_location == DAMAGE_OUTER:   # pit fixed in the outer race
        x = p.r_o * wrap_angle(alpha - p.dmg_phase)
        D, dD = pit_depth(x, p.r_b, p.dmg_depth, p.dmg_width)
        delta -= D
        ddelta -= dD * p.r_o * alphad
        g_t += dD * p.r_o / rho
    elif damaged and p.dmg_location == DAMAGE_BALL:  # defect on the ball, touching at +n
        x = p.r_b * wrap_angle(alpha - bphi - p.dmg_phase)
        D, dD = pit_depth(x, p.r_o, p.dmg_depth, p.dmg_width)
        delta -= D
        ddelta -= dD * p.r_b * (alphad - bw)
        g_t += dD * p.r_b / rho
        dmg_ball = -dD * p.r_b
    N = normal_force(delta, ddelta, p.k_o, p.c_n, p.damp_in_contact)
    s = vt + p.r_b * bw - uthd - p.ring_speed * p.r_o
    Ft = -kragelsky(s, p.mu_a, p.mu_b, p.mu_c, p.mu_d) * max(N, 0.0)
    ft_total = N * g_t + Ft
    fx = -N * nx + ft_total * tx
    fy = -N * ny + ft_total * ty
    if ring_Q.size > 0:
        ring_load(theta_c, ring_order, ring_coef, N, -Ft, ring_Q)
    diss = -Ft * s
    if damping_applies(delta, p.damp_in_contact):
        diss += p.c_n * ddelta * ddelta
    out[OUT_DELTA] = delta
    out[OUT_NORMAL] = N
    out[OUT_FRICTION] = Ft
    out[OUT_SLIP] = s
    return fx, fy, p.r_b * Ft + N * dmg_ball, diss, p.ring_speed * (N * duR + Ft * p.r_o)


@nb.njit(cache=True)
def pocket_contact(p: BearingParams, side: float, bx: float, by: float, bvx: float, bvy: float, bw: float,
                   cx: float, cy: float, cvx: float, cvy: float, psi: float, cw: float, out: Array
                   ) -> tuple[float, float, float, float, float, float]:
    """Ball–cage pocket side ``side`` = +1 or −1 (flat wall at e = ±c_p/2 along e_t(ψ)).

    Returns (F_x, F_y, torque on the ball, torque on the cage about P_c, dissipated power,
    e); the cage gets −F at the contact point P_j ± r_b e_t (variable arms, paper eqs 18–19).
    """
    erx = math.cos(psi)
    ery = math.sin(psi)
    etx = -ery
    ety = erx
    rx = bx - cx
    ry = by - cy
    e = rx * etx + ry * ety
    a = rx * erx + ry * ery
    ux = bvx - cvx
    uy = bvy - cvy
    edot = ux * etx + uy * ety - cw * a
    delta = side * e - 0.5 * p.c_p
    ddelta = side * edot
    N = normal_force(delta, ddelta, p.k_c, p.c_n, p.damp_in_contact)
    # sliding along e_r of the ball surface point P_j + side r_b e_t against the cage there
    arm_t = e + side * p.r_b            # e_t-coordinate of the contact point from P_c
    v_ball = bvx * erx + bvy * ery - side * p.r_b * bw
    v_cage = cvx * erx + cvy * ery - cw * arm_t
    s = v_ball - v_cage
    Ff = -kragelsky(s, p.mu_a, p.mu_b, p.mu_c, p.mu_d) * max(N, 0.0)
    fx = -N * side * etx + Ff * erx
    fy = -N * side * ety + Ff * ery
    tq_ball = -side * p.r_b * Ff
    tq_cage = N * side * a + Ff * arm_t
    diss = -Ff * s
    if damping_applies(delta, p.damp_in_contact):
        diss += p.c_n * ddelta * ddelta
    out[OUT_DELTA] = delta
    out[OUT_NORMAL] = N
    out[OUT_FRICTION] = Ff
    out[OUT_SLIP] = s
    return fx, fy, tq_ball, tq_cage, diss, e


@nb.njit(cache=True)
def cage_guidance(p: BearingParams, cx: float, cy: float, cvx: float, cvy: float, cw: float,
                  rx: float, ry: float, rvx: float, rvy: float, om: float
                  ) -> tuple[float, float, float, float]:
    """Cage guided on the inner ring: F = −k_g(P_c − P_ir) − c_g(v_c − v_ir), τ = c_r(θ̇ − θ̇_c)
    on the cage (the inner ring gets −F, the rotor −τ). Returns (F_x, F_y, τ, dissipated power)."""
    dvx = cvx - rvx
    dvy = cvy - rvy
    dw = om - cw
    fx = -p.k_g * (cx - rx) - p.c_g * dvx
    fy = -p.k_g * (cy - ry) - p.c_g * dvy
    return fx, fy, p.c_r * dw, p.c_g * (dvx * dvx + dvy * dvy) + p.c_r * dw * dw


# --------------------------------------------------------------------------- one bearing

@nb.njit(cache=True)
def ball_contacts(p: BearingParams, j: int, bx: float, by: float, bphi: float, bvx: float, bvy: float, bw: float,
                  cx: float, cy: float, cth: float, cvx: float, cvy: float, cw: float, rx: float, ry: float,
                  rvx: float, rvy: float, th: float, om: float, damaged: bool, ring_order: NDArray[np.int64],
                  ring_coef: Array, ring_angle: float, ring_q: Array, ring_qd: Array, ring_Q: Array, out: Array
                  ) -> tuple[float, float, float, float, float, float, float, float, float, float, float]:
    """All contacts of ball j (inner race, outer race, both pocket sides; the 0-junctions of
    Fig. 4). Returns, in this order: force and torque on the ball (incl. gravity), force on
    the inner ring, torque on the rotor, force and torque on the cage, dissipated power,
    ring-drive power. ``out`` (4, 4) receives δ, N, F_t, s per contact."""
    fx, fy, tq_b, tq_r, diss = inner_race_contact(p, bx, by, bvx, bvy, bphi, bw, rx, ry, rvx, rvy, th, om, damaged,
                                                  out[CONTACT_INNER])
    f_irx = -fx
    f_iry = -fy
    fbx = fx + p.m_b * p.gx
    fby = fy + p.m_b * p.gy
    tqb = tq_b
    fx, fy, tq_b, d, p_ring = outer_race_contact(p, bx, by, bvx, bvy, bphi, bw, damaged, ring_order, ring_coef,
                                                 ring_angle, ring_q, ring_qd, ring_Q, out[CONTACT_OUTER])
    fbx += fx
    fby += fy
    tqb += tq_b
    diss += d
    psi = cth + p.pocket_angle[j]
    fcx = 0.0
    fcy = 0.0
    tq_c = 0.0
    for k in range(2):
        side = 1.0 if k == 0 else -1.0
        fx, fy, tq_b, tq_cage, d, _ = pocket_contact(p, side, bx, by, bvx, bvy, bw, cx, cy, cvx, cvy, psi, cw,
                                                     out[CONTACT_POCKET_PLUS + k])
        fbx += fx
        fby += fy
        tqb += tq_b
        fcx -= fx
        fcy -= fy
        tq_c += tq_cage
        diss += d
    return fbx, fby, tqb, f_irx, f_iry, tq_r, fcx, fcy, tq_c, diss, p_ring


@nb.njit(cache=True)
def bearing_dynamics(p: BearingParams, y: Array, rx: float, ry: float, rvx: float, rvy: float, th: float,
                     om: float, damaged: bool, ring_order: NDArray[np.int64], ring_coef: Array, ring_angle: float,
                     ring_q: Array, ring_qd: Array, ring_Q: Array, dy: Array, contacts: Array
                     ) -> tuple[float, float, float, float, float]:
    """Time derivative of one bearing's state ``y`` (layout in the module docstring) into ``dy``.

    Inner ring: centre (rx, ry), velocity (rvx, rvy), spin angle th and speed om.
    ``contacts`` (Z, 4, 4) receives δ, N, F_t, s of every contact; ``ring_Q`` the generalized
    forces on the outer-ring coordinates (table ``ring_order``/``ring_coef``, empty for a
    rigid ring).  Returns the force on the inner ring (F_x, F_y), the torque on the rotor,
    the power dissipated in the bearing and the ring-drive power.
    """
    Z = p.Z
    npos = 3 * Z + 3
    cx, cy, cth = y[3 * Z], y[3 * Z + 1], y[3 * Z + 2]
    cvx, cvy, cw = y[npos + 3 * Z], y[npos + 3 * Z + 1], y[npos + 3 * Z + 2]
    dy[0:npos] = y[npos:2 * npos]
    fcx, fcy, tq_c, diss = cage_guidance(p, cx, cy, cvx, cvy, cw, rx, ry, rvx, rvy, om)
    f_irx = -fcx
    f_iry = -fcy
    tq_rotor = -tq_c
    p_ring = 0.0
    fcx += p.m_c * p.gx
    fcy += p.m_c * p.gy
    for j in range(Z):
        fbx, fby, tqb, fx, fy, tr, cfx, cfy, ctq, d, pr = ball_contacts(
            p, j, y[j], y[Z + j], y[2 * Z + j], y[npos + j], y[npos + Z + j], y[npos + 2 * Z + j], cx, cy, cth,
            cvx, cvy, cw, rx, ry, rvx, rvy, th, om, damaged, ring_order, ring_coef, ring_angle, ring_q, ring_qd,
            ring_Q, contacts[j])
        f_irx += fx
        f_iry += fy
        tq_rotor += tr
        fcx += cfx
        fcy += cfy
        tq_c += ctq
        diss += d
        p_ring += pr
        dy[npos + j] = fbx / p.m_b
        dy[npos + Z + j] = fby / p.m_b
        dy[npos + 2 * Z + j] = tqb / p.I_b
    dy[npos + 3 * Z] = fcx / p.m_c
    dy[npos + 3 * Z + 1] = fcy / p.m_c
    dy[npos + 3 * Z + 2] = tq_c / p.I_c
    return f_irx, f_iry, tq_rotor, diss, p_ring


# --------------------------------------------------------------------------- reduced bearing

@nb.njit(cache=True)
def quasi_static_bearing(p: BearingParams, rx: float, ry: float, rvx: float, rvy: float, th: float, om: float,
                         damaged: bool, ring_order: NDArray[np.int64], ring_coef: Array, ring_angle: float,
                         ring_q: Array, ring_qd: Array, ring_Q: Array, contacts: Array
                         ) -> tuple[float, float, float, float, float]:
    """The bearing with massless balls on a kinematic cage (``bearing.ball_model: quasi_static``).

    The cage angle is tied to the shaft's, θ_c = κ θ with κ = r_i/(r_i + r_o) (rolling
    without slip, outer ring still), ball j sits at ψ_j = θ_c + 2πj/Z, and its two race
    contacts act in series along e_r(ψ_j): a massless ball is always in radial equilibrium,
    so one Hertz law with κ_s = (κ_i^−2/3 + κ_o^−2/3)^−3/2 carries the total approach

        δ_j = δ0_i + δ0_o + e·e_r(ψ_j) − u_R(ψ_j − Ωt) − D(ψ_j, θ)

    (e: inner-ring centre; u_R: outer-ring deformation; D: the pit's drop, inner race
    turning with θ or outer race fixed). The model is holonomic: the potential (2/5)κ_s δ^2.5
    depends on e, θ (also through ψ_j = κθ + 2πj/Z) and the ring coordinates, and every
    force is −N ∂δ/∂(coordinate), so power balances exactly: the rotor pays the work of
    rolling the balls over the pit and the ring's moving load through dδ/dθ. Damping
    c_s δ̇ acts in contact only and N ≥ 0 (a massless ball cannot pull). The cage's
    rotational damper c_r(θ̇ − θ̇_c) becomes the drag −c_r (1 − κ)² θ̇ on the rotor. Ball
    and cage inertia (≈ 1e-6 of the rotor's spin inertia) and weight are left out; so are
    the slip and friction of the dynamic model (its steady slip is ~0.1 % of rolling).

    Returns the force (F_x, F_y) on the inner ring, the torque on the rotor, the dissipated
    power and the ring-drive power Ω N ∂u_R/∂θ; adds the ring loads to ``ring_Q``; writes
    δ_i, N (inner) and δ_o, N (outer) per ball into ``contacts`` (F_t = s = 0, pockets 0).
    """
    kap = p.cage_ratio
    psi_c = kap * th
    fx = 0.0
    fy = 0.0
    tq = -p.c_r * (1.0 - kap) * (1.0 - kap) * om
    diss = p.c_r * ((1.0 - kap) * om) ** 2
    p_ring = 0.0
    d0 = p.d0_i + p.d0_o
    c = math.cos(psi_c)          # e_r(ψ_j) by angle addition, ball to ball
    s = math.sin(psi_c)
    cz = math.cos(2.0 * math.pi / p.Z)
    sz = math.sin(2.0 * math.pi / p.Z)
    cr = math.cos(ring_angle)
    sr = math.sin(ring_angle)
    for j in range(p.Z):
        psi = psi_c + p.pocket_angle[j]
        if j > 0:
            c, s = c * cz - s * sz, s * cz + c * sz
        e_n = rx * c + ry * s
        e_t = -rx * s + ry * c
        theta_r = psi - ring_angle
        c_r = c * cr + s * sr    # cos, sin of θ_r = ψ − Ωt
        s_r = s * cr - c * sr
        uR, duR, uRd, _ = ring_deformation_at(c_r, s_r, theta_r, ring_order, ring_coef, ring_q, ring_qd)
        delta = d0 + e_n - uR
        d_psi = e_t - duR            # ∂δ/∂ψ
        d_th = 0.0                   # ∂δ/∂θ at fixed ψ
        if damaged and p.dmg_location == DAMAGE_INNER:     # pit turning with the shaft
            D, dD = pit_depth(p.r_i * wrap_angle(psi - th - p.dmg_phase), p.r_b, p.dmg_depth, p.dmg_width)
            delta -= D
            d_psi -= dD * p.r_i
            d_th += dD * p.r_i
        elif damaged and p.dmg_location == DAMAGE_OUTER:   # pit fixed in the outer race
            D, dD = pit_depth(p.r_o * wrap_angle(psi - p.dmg_phase), p.r_b, p.dmg_depth, p.dmg_width)
            delta -= D
            d_psi -= dD * p.r_o
        dd_th = kap * d_psi + d_th   # dδ/dθ along the kinematic cage
        ddelta = rvx * c + rvy * s - uRd + dd_th * om + duR * p.ring_speed
        out = contacts[j]
        for k in range(4):
            for q in range(4):
                out[k, q] = 0.0
        N = 0.0
        if delta > 0.0:
            n_el = p.k_s * delta * math.sqrt(delta)
            N = max(n_el + p.c_s * ddelta, 0.0)
            diss += (N - n_el) * ddelta
            d_i = delta * p.qs_split     # κ_i δ_i^1.5 = κ_o δ_o^1.5 = κ_s δ^1.5
            out[CONTACT_INNER, OUT_DELTA] = d_i
            out[CONTACT_OUTER, OUT_DELTA] = delta - d_i
        else:
            out[CONTACT_INNER, OUT_DELTA] = 0.5 * delta
            out[CONTACT_OUTER, OUT_DELTA] = 0.5 * delta
        out[CONTACT_INNER, OUT_NORMAL] = N
        out[CONTACT_OUTER, OUT_NORMAL] = N
        if N > 0.0:
            fx -= N * c
            fy -= N * s
            tq -= N * dd_th
            p_ring += N * duR * p.ring_speed
            if ring_Q.size > 0:
                ring_load_at(c_r, s_r, theta_r, ring_order, ring_coef, N, 0.0, ring_Q)
    return fx, fy, tq, diss, p_ring


@nb.njit(cache=True)
def quasi_static_ring_jacobian(p: BearingParams, th: float, ring_order: NDArray[np.int64], ring_coef: Array,
                               ring_angle: float, contacts: Array, Jz: Array, shape: Array) -> None:
    """∂Q/∂(q, q̇) of the ring loads of :func:`quasi_static_bearing` (the ball springs and
    dampers on the ring), from that call's contact table: ``Jz`` (m, 2m) =
    −Σ_j [k_j φ_j φ_jᵀ, c_s φ_j φ_jᵀ] over the balls in contact, k_j = 1.5 κ_s δ_j^0.5,
    φ_j the radial shapes at the ball. ``shape``: m floats of scratch."""
    m = shape.size
    for i in range(m):
        for k in range(2 * m):
            Jz[i, k] = 0.0
    psi_c = p.cage_ratio * th
    for j in range(p.Z):
        if contacts[j, CONTACT_INNER, OUT_NORMAL] <= 0.0:
            continue
        delta = contacts[j, CONTACT_INNER, OUT_DELTA] / p.qs_split
        kn = 1.5 * p.k_s * math.sqrt(max(delta, 0.0))
        theta_r = psi_c + p.pocket_angle[j] - ring_angle
        ring_radial_shapes(math.cos(theta_r), math.sin(theta_r), theta_r, ring_order, ring_coef, shape)
        for i in range(m):
            for k in range(m):
                ff = shape[i] * shape[k]
                Jz[i, k] -= kn * ff
                Jz[i, m + k] -= p.c_s * ff


# --------------------------------------------------------------------------- object layer

class Bearing:
    """One deep-groove ball bearing built from a scenario: owns its parameters and layout.

    ``index`` selects the bearing (0 or 1, along the shaft); the damage of the scenario
    applies to the bearing ``cfg.damage.bearing``.
    """

    def __init__(self, cfg: RigConfig, index: int, gravity: bool = True, offset: int = 0) -> None:
        b, c, dmg = cfg.bearing, cfg.contact, cfg.damage
        rho = cfg.material.density
        k_series = (c.stiffness_inner ** (-2.0 / 3.0) + c.stiffness_outer ** (-2.0 / 3.0)) ** -1.5
        g = cfg.gravity.vector if gravity else (0.0, 0.0)
        Z = b.ball_count
        self.index = index
        self.has_damage_site = dmg.bearing == index
        self.params = BearingParams(
            Z=Z, m_b=b.ball_mass(rho), I_b=b.ball_inertia(rho), r_b=b.ball_radius, r_i=b.inner_race_radius,
            r_o=b.outer_race_radius, d0_i=c.preload_approach_inner, d0_o=c.preload_approach_outer,
            k_i=c.stiffness_inner, k_o=c.stiffness_outer, k_c=c.stiffness_cage, c_n=c.damping,
            damp_in_contact=c.damping_model == "in_contact", mu_a=c.friction.a, mu_b=c.friction.b,
            mu_c=c.friction.c, mu_d=c.friction.d, m_c=b.cage.mass, I_c=b.cage.moment_of_inertia,
            c_p=b.cage.pocket_clearance, k_g=b.cage.guidance_stiffness, c_g=b.cage.guidance_damping,
            c_r=b.cage.rotational_damping, gx=g[0], gy=g[1],
            dmg_location=DAMAGE_CODES[dmg.location] if self.has_damage_site else DAMAGE_NONE,
            dmg_depth=dmg.depth, dmg_width=dmg.width, dmg_phase=math.radians(dmg.phase_deg),
            ring_speed=cfg.outer_ring.angular_velocity,
            pocket_angle=2 * np.pi * np.arange(Z) / Z,
            quasi_static=b.ball_model == "quasi_static",
            k_s=k_series,
            c_s=0.5 * c.damping,
            qs_split=(k_series / c.stiffness_inner) ** (2.0 / 3.0),
            cage_ratio=b.inner_race_radius / (b.inner_race_radius + b.outer_race_radius))
        self.quasi_static = self.params.quasi_static
        self.layout = BearingLayout(Z, offset, dynamic=not self.quasi_static)

    @property
    def pitch_radius(self) -> float:
        p = self.params
        return 0.5 * (p.r_i + p.r_o)

    def paper_start(self, y: Array, inner_ring: tuple[float, float] = (0.0, 0.0)) -> None:
        """Paper §5 start, in place: balls at rest on the pitch circle at 2πj/Z (preload δ0 in
        both races when the inner ring is centred), pockets centred, cage on the inner ring.
        The quasi-static bearing has no states: nothing to set."""
        if self.quasi_static:
            return
        L, p = self.layout, self.params
        ang = p.pocket_angle
        y[L.x] = inner_ring[0] + self.pitch_radius * np.cos(ang)
        y[L.y] = inner_ring[1] + self.pitch_radius * np.sin(ang)
        y[L.phi] = 0.0
        y[L.cage] = (inner_ring[0], inner_ring[1], 0.0)
        y[L.vx] = y[L.vy] = y[L.phid] = 0.0
        y[L.cage_vel] = 0.0

    def state_scale(self, out: Array) -> None:
        """Typical magnitudes of this bearing's states (for finite-difference Jacobians), in place."""
        if self.quasi_static:
            return
        L = self.layout
        for sl, v in ((L.x, 1e-3), (L.y, 1e-3), (L.phi, 1.0), (L.cage, 1e-3), (L.vx, 1e-2), (L.vy, 1e-2),
                      (L.phid, 1.0), (L.cage_vel, 1e-2)):
            out[sl] = v

    def cage(self, y: Array, theta: float, omega: float) -> tuple[float, float]:
        """Cage angle θ_c (rad) and speed θ̇_c (rad/s): states of the dynamic bearing, κθ and
        κθ̇ of the quasi-static one (rotor spin angle ``theta``, speed ``omega``)."""
        if self.quasi_static:
            return self.params.cage_ratio * theta, self.params.cage_ratio * omega
        L = self.layout
        return float(y[L.cage][2]), float(y[L.cage_vel][2])

    def kinetic_energy(self, y: Array) -> float:
        if self.quasi_static:
            return 0.0
        L, p = self.layout, self.params
        cv = y[L.cage_vel]
        return float(0.5 * p.m_b * (y[L.vx] @ y[L.vx] + y[L.vy] @ y[L.vy]) + 0.5 * p.I_b * (y[L.phid] @ y[L.phid])
                     + 0.5 * p.m_c * (cv[0] ** 2 + cv[1] ** 2) + 0.5 * p.I_c * cv[2] ** 2)

    def potential_energy(self, y: Array, contacts: Array, inner_ring: tuple[float, float]) -> float:
        """Hertz (2/5) κ δ^2.5 H(δ) of every contact (δ from ``contacts``), guidance spring, gravity."""
        L, p = self.layout, self.params
        d = np.maximum(contacts[:, :, OUT_DELTA], 0.0)
        kap = np.array([p.k_i, p.k_o, p.k_c, p.k_c])
        hertz = 0.4 * float(np.sum(kap[None, :] * d**2.5))
        if self.quasi_static:   # δ_i, δ_o of each series pair: (2/5)(κ_i δ_i^2.5 + κ_o δ_o^2.5) = (2/5) κ_s δ^2.5
            return hertz
        cx, cy, _ = y[L.cage]
        guide = 0.5 * p.k_g * ((cx - inner_ring[0]) ** 2 + (cy - inner_ring[1]) ** 2)
        grav = -(p.m_b * (p.gx * y[L.x].sum() + p.gy * y[L.y].sum()) + p.m_c * (p.gx * cx + p.gy * cy))
        return hertz + guide + grav
