"""The ROS2 step's W = I − γhJ: built, factored and kept (docs/engine.md §2.2).

J is block-diagonal, each block what makes its part stiff:

- **each bearing**: its balls (x, y, φ; ẋ, ẏ, φ̇) and its cage (x_c, y_c, θ_c and rates)
  with their pocket coupling — an arrowhead solved by the cage's Schur complement — built
  analytically from the linearisation columns the contact kernels write (Hertz slope,
  damping, friction slope, directions; :func:`bearing_jacobians`), γ = 1 + 1/√2;
- **each outer ring** ([q; q̇]): its linear modal system plus the outer contacts' ∂Q/∂(q, q̇),
  per Fourier order (:func:`ring_jacobians`), γ = 1 − 1/√2, which barely damps the ring's
  oscillations;
- rotor, accounting states: J = 0 (Heun's method there; their modes are ≤ 3.6 kHz).

A contact that stiffens within the step (closing, the damping spike at a pit's corner) is
caught by :func:`linearisation_jumped`; W is then rebuilt from the stiffer of the two
linearisations (:func:`merge_linearisation`). The solves with W are in
:mod:`~rotor_rig.engine.ros2_solve`.
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numba as nb
import numpy as np
from numpy.typing import NDArray

from ..model.contact import (
    CONTACT_COLS,
    CONTACT_INNER,
    CONTACT_OUTER,
    OUT_DAMPING,
    OUT_G,
    OUT_G_CAGE,
    OUT_MU,
    OUT_MU_SLOPE,
    OUT_STIFFNESS,
    OUT_T,
    OUT_T_CAGE,
)
from ..model.ring import RingBlocks, ring_harmonic
from ..model.system_model import SystemModel
from .small_solvers import inverse, inverse3

__all__ = ["GAMMA", "GAMMA_RING", "JACOBIAN_WORK", "RosenbrockState", "ball_block", "ball_gamma",
           "bearing_jacobians", "build_bearing_w", "build_w",
           "linearisation_jumped", "merge_linearisation", "ring_jacobians", "rosenbrock_state"]

Array = NDArray[np.float64]

GAMMA = 1.0 + 1.0 / math.sqrt(2.0)        # balls and cages: the stiff friction strongly damped
GAMMA_RING = 1.0 - 1.0 / math.sqrt(2.0)   # rings: their oscillating modes barely damped
JACOBIAN_WORK = 256                        # floats of scratch :func:`bearing_jacobians` needs


class RosenbrockState(NamedTuple):
    """Each bearing's W = I − hΓJ in factored form, carried between chunks (snapshot with the
    engine). Per ball j: A_q, A_v = ∂a_j/∂(x, y, φ), ∂a_j/∂(ẋ, ẏ, φ̇) of its own contacts
    (hΓA_q kept, S⁻¹ = (I − hΓA_v − hΓA_q hΓ)⁻¹ stored, and hΓ); C_q, C_v = ∂a_cage/∂(ball j);
    its coupling to the cage F B (:func:`bearing_jacobians`); per cage the inverse of its
    Schur complement (6×6); Γ itself."""
    ball_aq: Array    # (n_b, Z, 3, 3) hΓA_q
    ball_sinv: Array  # (n_b, Z, 3, 3)
    ball_cq: Array    # (n_b, Z, 3, 3) ∂a_cage/∂(x_j, y_j, φ_j)
    ball_cv: Array    # (n_b, Z, 3, 3) ∂a_cage/∂(ẋ_j, ẏ_j, φ̇_j)
    ball_fb: Array    # (n_b, Z, 3, 6) F B = S⁻¹hΓ [B_q B_v]: its coupling to the cage (bearing_jacobians)
    cage_sinv: Array  # (n_b, 6, 6)
    ring_inv: Array   # (n_b, g_max, 2 k_max, 2 k_max) W⁻¹ of each ring's order block
    jac_table: Array  # (n_b, Z, 4, CONTACT_COLS) the contact table J was built from
    jac_h: Array      # (1,) the step W = I − γhJ was factored for (0: not yet)
    ball_hg: Array    # (n_b, Z, 3, 3) each ball's hΓ
    gamma: Array      # (2,) γ_t (balls along the race and on their spin, cages), γ_n (balls along their contact normal)


def rosenbrock_state(n_bearings: int, Z: int, rb: RingBlocks, gamma_normal: float = GAMMA) -> RosenbrockState:
    """An empty :class:`RosenbrockState` (rebuilt at the first step) with the balls' γ_n
    ``gamma_normal`` along their contact normal (γ_t = :data:`GAMMA` elsewhere)."""
    z3 = np.zeros((n_bearings, Z, 3, 3))
    g_max, k_max = rb.index.shape[1], rb.index.shape[2]
    return RosenbrockState(z3, z3.copy(), z3.copy(), z3.copy(), np.zeros((n_bearings, Z, 3, 6)),
                           np.zeros((n_bearings, 6, 6)), np.zeros((n_bearings, g_max, 2 * k_max, 2 * k_max)),
                           np.zeros((n_bearings, Z, 4, CONTACT_COLS)), np.zeros(1), z3.copy(),
                           np.array([GAMMA, gamma_normal]))


@nb.njit(cache=True)
def linearisation_jumped(h: float, built: Array, now: Array, model: SystemModel) -> bool:
    """True when a contact of ``now`` (the stage-2 table) is much stiffer for the implicit
    step than in the table J was ``built`` from — a contact closing, a pit edge's damping
    spike: measured on the ball as σ = h²k/m_b + h(c + μ′N)/m_b, jumped when σ_now > 2σ_built + 0.1."""
    for b in range(len(model.bearings)):
        p = model.bearings[b]
        if p.quasi_static:
            continue
        a2 = h * h / p.m_b
        a1 = h / p.m_b
        for j in range(p.Z):
            for c in range(4):
                s_b = a2 * built[b, j, c, OUT_STIFFNESS] + a1 * (built[b, j, c, OUT_DAMPING]
                                                                 + built[b, j, c, OUT_MU_SLOPE])
                s_n = a2 * now[b, j, c, OUT_STIFFNESS] + a1 * (now[b, j, c, OUT_DAMPING] + now[b, j, c, OUT_MU_SLOPE])
                if s_n > 2.0 * s_b + 0.1:
                    return True
    return False


@nb.njit(cache=True)
def merge_linearisation(built: Array, now: Array) -> None:
    """``built`` ← per contact the stiffer of the two linearisations (k, c, μ′N each the
    larger; μ from the row with the larger μ′N), its directions kept."""
    for b in range(built.shape[0]):
        for j in range(built.shape[1]):
            for c in range(4):
                if now[b, j, c, OUT_MU_SLOPE] > built[b, j, c, OUT_MU_SLOPE]:
                    built[b, j, c, OUT_MU_SLOPE] = now[b, j, c, OUT_MU_SLOPE]
                    built[b, j, c, OUT_MU] = now[b, j, c, OUT_MU]
                built[b, j, c, OUT_STIFFNESS] = max(built[b, j, c, OUT_STIFFNESS], now[b, j, c, OUT_STIFFNESS])
                built[b, j, c, OUT_DAMPING] = max(built[b, j, c, OUT_DAMPING], now[b, j, c, OUT_DAMPING])


@nb.njit(cache=True)
def ring_jacobians(t: float, h: float, y: Array, contacts: Array, model: SystemModel, st: RosenbrockState,
                   w: Array) -> None:
    """Rebuild W⁻¹ of every ring's order blocks: the linear modal system plus the outer-race
    contacts' ∂Q/∂(q, q̇) with the balls held, from the contact table of f(t, y): per contact,
    with shapes φ (radial), ψ (circumferential) at its ring angle and the row's k, c, μ, μ′N,
    ∂Q_k/∂q_l = −k φ_l(φ_k + μψ_k), ∂Q_k/∂q̇_l = −c φ_l(φ_k + μψ_k) − μ′N ψ_k ψ_l
    (docs/engine.md §2.2; the terms coupling different orders are left out).
    ``w``: scratch of ≥ 2 m_max + 2 g_max k_max² + 8 k_max² floats."""
    gh = GAMMA_RING * h
    rb = model.ring_blocks
    k_max = rb.index.shape[2]
    g_max = rb.index.shape[1]
    m_max = model.ring_order.shape[1]
    phi = w[0:m_max]
    psi = w[m_max:2 * m_max]
    o2 = 2 * m_max
    dqq = w[o2:o2 + g_max * k_max * k_max].reshape((g_max, k_max, k_max))
    o2 += g_max * k_max * k_max
    dqv = w[o2:o2 + g_max * k_max * k_max].reshape((g_max, k_max, k_max))
    o2 += g_max * k_max * k_max
    W = w[o2:o2 + 4 * k_max * k_max].reshape((2 * k_max, 2 * k_max))
    o2 += 4 * k_max * k_max
    Wi = w[o2:o2 + 4 * k_max * k_max].reshape((2 * k_max, 2 * k_max))
    ring_inv = st.ring_inv
    for b in range(len(model.bearings)):
        p = model.bearings[b]
        m = model.ring_size[b]
        mc = model.race_size[b]
        if rb.count[b] == 0 or p.quasi_static:
            continue
        for i in range(mc, m):   # the housing's modes: no race shape
            phi[i] = 0.0
            psi[i] = 0.0
        o = model.offsets[b]
        Z = p.Z
        for g in range(g_max):
            for i in range(k_max):
                for jj in range(k_max):
                    dqq[g, i, jj] = 0.0
                    dqv[g, i, jj] = 0.0
        ca, sa = math.cos(p.ring_speed * t), math.sin(p.ring_speed * t)
        for j in range(Z):
            kn = contacts[b, j, CONTACT_OUTER, OUT_STIFFNESS]
            cn = contacts[b, j, CONTACT_OUTER, OUT_DAMPING]
            mu = contacts[b, j, CONTACT_OUTER, OUT_MU]
            mun = contacts[b, j, CONTACT_OUTER, OUT_MU_SLOPE]
            bx = y[o + j]
            by = y[o + Z + j]
            rho = math.sqrt(bx * bx + by * by)
            c1 = (bx * ca + by * sa) / rho     # material angle α − Ωt of the contact
            s1 = (by * ca - bx * sa) / rho
            n_cur, cs, sn = 0, 1.0, 0.0
            for i in range(mc):
                n_cur, cs, sn = ring_harmonic(model.ring_order[b, i], n_cur, cs, sn, c1, s1)
                phi[i] = model.ring_coef[b, i, 0] * cs + model.ring_coef[b, i, 1] * sn
                psi[i] = model.ring_coef[b, i, 2] * cs + model.ring_coef[b, i, 3] * sn
            for g in range(rb.count[b]):
                for i in range(rb.size[b, g]):
                    ii = rb.index[b, g, i]
                    w_i = phi[ii] + mu * psi[ii]
                    for jj in range(rb.size[b, g]):
                        kk = rb.index[b, g, jj]
                        dqq[g, i, jj] -= kn * phi[kk] * w_i
                        dqv[g, i, jj] -= cn * phi[kk] * w_i + mun * psi[ii] * psi[kk]
        for g in range(rb.count[b]):
            k = rb.size[b, g]
            for i in range(2 * k):
                for jj in range(2 * k):
                    W[i, jj] = 1.0 if i == jj else 0.0
            for i in range(k):
                W[i, k + i] = -gh
                for jj in range(k):
                    aq = -rb.mk[b, g, i, jj]
                    av = -rb.md[b, g, i, jj]
                    for kk in range(k):
                        aq += rb.m_inv[b, g, i, kk] * dqq[g, kk, jj]
                        av += rb.m_inv[b, g, i, kk] * dqv[g, kk, jj]
                    W[k + i, jj] -= gh * aq
                    W[k + i, k + jj] -= gh * av
            inverse(W, Wi, 2 * k)
            for i in range(2 * k):
                for jj in range(2 * k):
                    ring_inv[b, g, i, jj] = Wi[i, jj]


@nb.njit(cache=True, inline="always")
def ball_block(contacts: Array, b: int, j: int, inv_inert: Array, Jq: Array, Jv: Array, g6: Array, t6: Array) -> None:
    """Ball ``j``'s J block over (x, y, φ) of the ball and (x_c, y_c, θ_c) of the cage,
    Jq = ∂a/∂q and Jv = ∂a/∂q̇ (6×6; ``inv_inert`` the six inverse inertias), from its four
    contact rows: a contact with directions G, T, slope k, damping c, μ and μ′N⁺ adds
    ∂F/∂q = −k U Gᵀ, ∂F/∂q̇ = −c U Gᵀ − μ′N T Tᵀ with U = G − μT (:func:`bearing_jacobians`);
    the race contacts touch the ball only. ``g6``, ``t6``: 6 floats of scratch each."""
    for i in range(6):
        for jj in range(6):
            Jq[i, jj] = 0.0
            Jv[i, jj] = 0.0
    for c in range(4):
        k = contacts[b, j, c, OUT_STIFFNESS]
        cd = contacts[b, j, c, OUT_DAMPING]
        mu = contacts[b, j, c, OUT_MU]
        mun = contacts[b, j, c, OUT_MU_SLOPE]
        n6 = 3 if c < 2 else 6   # race contacts touch the ball only
        for i in range(3):
            g6[i] = contacts[b, j, c, OUT_G + i]
            t6[i] = contacts[b, j, c, OUT_T + i]
            g6[3 + i] = contacts[b, j, c, OUT_G_CAGE + i]
            t6[3 + i] = contacts[b, j, c, OUT_T_CAGE + i]
        for i in range(n6):
            ui = (g6[i] - mu * t6[i]) * inv_inert[i]
            tm = mun * t6[i] * inv_inert[i]
            for jj in range(n6):
                Jq[i, jj] -= k * ui * g6[jj]
                Jv[i, jj] -= cd * ui * g6[jj] + tm * t6[jj]


@nb.njit(cache=True, inline="always")
def ball_gamma(h: float, g_t: float, g_n: float, contacts: Array, b: int, j: int, hG: Array) -> None:
    """hΓ of ball ``j`` (3×3 over its x, y, φ): γ_n along its contact normal n, γ_t along the
    race and on its spin (n from the inner contact's tangent T = (−n_y, n_x))."""
    nx = contacts[b, j, CONTACT_INNER, OUT_T + 1]
    ny = -contacts[b, j, CONTACT_INNER, OUT_T]
    dg = g_n - g_t
    hG[0, 0] = h * (g_t + dg * nx * nx)
    hG[0, 1] = hG[1, 0] = h * dg * nx * ny
    hG[1, 1] = h * (g_t + dg * ny * ny)
    hG[0, 2] = hG[1, 2] = hG[2, 0] = hG[2, 1] = 0.0
    hG[2, 2] = h * g_t


@nb.njit(cache=True)
def bearing_jacobians(h: float, contacts: Array, model: SystemModel, st: RosenbrockState, w: Array) -> None:
    """Rebuild each dynamic bearing's J block — balls, cage and their pocket coupling, the
    races, rotor and rings held — from the linearisation columns of the contact table of
    f(t, y) (``contacts``, docs/engine.md §2.2), and store W = I − hΓJ factored in ``st``.

    A contact with directions G = −∂δ/∂q, T = ∂s/∂q̇ over (ball; cage), slope k = dN/dδ,
    damping c, μ and μ′N⁺ exerts N G + F_t T, so with U = G − μT:
    ∂F/∂q = −k U Gᵀ, ∂F/∂q̇ = −c U Gᵀ − μ′N T Tᵀ (the geometric terms N ∂G/∂q, of relative
    size N/(kρ) ≈ 1e-4, are left out: a W-method keeps its order with any J).

    Γ: on each ball's rows hΓ (:func:`ball_gamma`: γ_n = ``st.gamma[1]`` along its contact
    normal, γ_t = ``st.gamma[0]`` along the race and on its spin), on the cage's γ_t. The
    arrowhead W = [W_jj W_jc; W_cj W_cc] is solved through the cage's Schur complement
    S_c = W_cc − Σ_j W_cj W_jj⁻¹ W_jc: with W_jc = −hΓ[0 0; B_q B_v] (B: the ball rows' cage
    columns), W_cj = −γ_t h [0 0; C_q C_v] and W_jj⁻¹ in its Schur form (k_v = S⁻¹ r_v,
    k_q = hΓ k_v for a right-hand side (0; r_v)), W_jj⁻¹ W_jc = −[hΓ F B; F B] with
    F = S⁻¹hΓ, and W_cj W_jj⁻¹ W_jc = γ_t h [0; (C_q hΓ + C_v) F B]: per ball ``st.ball_fb``
    = F B (3×6) is all the solve needs of the coupling.
    ``w``: scratch of ≥ :data:`JACOBIAN_WORK` floats."""
    g_t = st.gamma[0]
    g_n = st.gamma[1]
    gh = g_t * h   # the cage's rows
    Jq = w[0:36].reshape((6, 6))
    Jv = w[36:72].reshape((6, 6))
    Sc = w[72:108].reshape((6, 6))
    Sci = w[108:144].reshape((6, 6))
    Dq = w[144:153].reshape((3, 3))
    Dv = w[153:162].reshape((3, 3))
    g6 = w[162:168]
    t6 = w[168:174]
    inv_inert = w[174:180]
    hG = w[180:189].reshape((3, 3))
    E = w[189:198].reshape((3, 3))
    F = w[198:207].reshape((3, 3))
    aq, sinv, cq, cv, fb, hg, csinv = (st.ball_aq, st.ball_sinv, st.ball_cq, st.ball_cv, st.ball_fb, st.ball_hg,
                                       st.cage_sinv)
    for b in range(len(model.bearings)):
        p = model.bearings[b]
        if p.quasi_static:
            continue
        Z = p.Z
        inv_inert[0] = inv_inert[1] = 1.0 / p.m_b
        inv_inert[2] = 1.0 / p.I_b
        inv_inert[3] = inv_inert[4] = 1.0 / p.m_c
        inv_inert[5] = 1.0 / p.I_c
        # the cage's own block starts with its guidance (linear)
        for i in range(3):
            for jj in range(3):
                Dq[i, jj] = 0.0
                Dv[i, jj] = 0.0
        Dq[0, 0] = Dq[1, 1] = -p.k_g / p.m_c
        Dv[0, 0] = Dv[1, 1] = -p.c_g / p.m_c
        Dv[2, 2] = -p.c_r / p.I_c
        for i in range(6):
            for jj in range(6):
                Sc[i, jj] = 1.0 if i == jj else 0.0
        for j in range(Z):
            ball_block(contacts, b, j, inv_inert, Jq, Jv, g6, t6)
            ball_gamma(h, g_t, g_n, contacts, b, j, hG)
            for i in range(3):
                for jj in range(3):
                    cq[b, j, i, jj] = Jq[3 + i, jj]
                    cv[b, j, i, jj] = Jv[3 + i, jj]
                    hg[b, j, i, jj] = hG[i, jj]
                    Dq[i, jj] += Jq[3 + i, 3 + jj]
                    Dv[i, jj] += Jv[3 + i, 3 + jj]
            # hΓA_q, then S = I − hΓA_v − hΓA_q hΓ (E: hΓA_v)
            for i in range(3):
                for jj in range(3):
                    a_q = 0.0
                    a_v = 0.0
                    for kk in range(3):
                        a_q += hG[i, kk] * Jq[kk, jj]
                        a_v += hG[i, kk] * Jv[kk, jj]
                    aq[b, j, i, jj] = a_q
                    E[i, jj] = a_v
            for i in range(3):
                for jj in range(3):
                    acc = 0.0
                    for kk in range(3):
                        acc += aq[b, j, i, kk] * hG[kk, jj]
                    F[i, jj] = (1.0 if i == jj else 0.0) - E[i, jj] - acc
            s00, s01, s02, s10, s11, s12, s20, s21, s22 = inverse3(
                F[0, 0], F[0, 1], F[0, 2], F[1, 0], F[1, 1], F[1, 2], F[2, 0], F[2, 1], F[2, 2])
            sinv[b, j, 0, 0], sinv[b, j, 0, 1], sinv[b, j, 0, 2] = s00, s01, s02
            sinv[b, j, 1, 0], sinv[b, j, 1, 1], sinv[b, j, 1, 2] = s10, s11, s12
            sinv[b, j, 2, 0], sinv[b, j, 2, 1], sinv[b, j, 2, 2] = s20, s21, s22
            # F = S⁻¹hΓ, E = C_q hΓ + C_v, F B into st.ball_fb, then S_c −= γ_t h [0; E F B]
            for i in range(3):
                for jj in range(3):
                    f_ = 0.0
                    e_ = Jv[3 + i, jj]
                    for kk in range(3):
                        f_ += sinv[b, j, i, kk] * hG[kk, jj]
                        e_ += Jq[3 + i, kk] * hG[kk, jj]
                    F[i, jj] = f_
                    E[i, jj] = e_
            for i in range(3):
                for jj in range(6):
                    acc = 0.0
                    for kk in range(3):
                        acc += F[i, kk] * (Jq[kk, 3 + jj] if jj < 3 else Jv[kk, jj])
                    fb[b, j, i, jj] = acc
            for i in range(3):
                for jj in range(6):
                    acc = 0.0
                    for kk in range(3):
                        acc += E[i, kk] * fb[b, j, kk, jj]
                    Sc[3 + i, jj] -= gh * acc
        # cage Schur complement S_c = W_cc − Σ_j W_cj W_jj⁻¹ W_jc (the balls' terms above)
        for i in range(3):
            Sc[i, 3 + i] -= gh
            for jj in range(3):
                Sc[3 + i, jj] -= gh * Dq[i, jj]
                Sc[3 + i, 3 + jj] -= gh * Dv[i, jj]
        inverse(Sc, Sci, 6)
        for i in range(6):
            for jj in range(6):
                csinv[b, i, jj] = Sci[i, jj]


@nb.njit(cache=True)
def build_bearing_w(hs: float, table: Array, model: SystemModel, st: RosenbrockState, w_bearing: Array) -> None:
    """Factor the bearings' blocks of W (balls and cages, :func:`bearing_jacobians`) from the
    contact table of f(t, y), kept in ``st.jac_table``; the rings' blocks stay (W is one fixed
    matrix over the step's two stages either way: still ROS2). (Each ball's own block alone,
    with its coupling to the cage and the cage's Schur complement of an older table, is another
    W but not a good one: measured, the slip went wrong tenfold.)"""
    jt = st.jac_table
    for b in range(table.shape[0]):
        for j in range(table.shape[1]):
            for c in range(4):
                for k in range(table.shape[3]):
                    jt[b, j, c, k] = table[b, j, c, k]
    bearing_jacobians(hs, jt, model, st, w_bearing)


@nb.njit(cache=True)
def build_w(hs: float, t: float, y: Array, table: Array, model: SystemModel, st: RosenbrockState, w_bearing: Array,
            w_ring: Array) -> None:
    """Factor W = I − γ hs J from the contact table of f(t, y) (kept in ``st.jac_table``)."""
    build_bearing_w(hs, table, model, st, w_bearing)
    ring_jacobians(t, hs, y, st.jac_table, model, st, w_ring)
    st.jac_h[0] = hs
