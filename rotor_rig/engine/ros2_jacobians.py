"""The ROS2 step's W = I − hΓJ: built, factored and kept (docs/engine.md §2.2).

J is block-diagonal, one block per bearing with its outer ring — what makes the bearing stiff
and what the ring's modes are made of:

- its **balls** (x, y, φ; ẋ, ẏ, φ̇), each coupled to
- its **hub**: the cage (x_c, y_c, θ_c and rates), through the pocket contacts, and the outer
  ring's coordinates ([q; q̇], its housing's included), through the outer race contact — the
  ring's linear modal system plus every outer contact's ∂Q/∂(q, q̇) with the balls held, and
  each ball's ∂a/∂(q, q̇) of the ring and ∂q̈/∂(ball) across (:func:`bearing_w`);

built analytically from the linearisation columns the contact kernels write (Hertz slope,
damping, friction slope, directions) and the ring's shapes at each contact. The rotor and the
accounting states are explicit (J = 0: Heun's method there; their modes are ≤ 3.6 kHz).

Γ per body: on each ball γ_n along its contact normal (``simulation.contact_normal_damping``)
and γ_t = 1 + 1/√2 along the race and on its spin (the stiff friction damped at once); γ_t on
the cage; γ_r = 1 − 1/√2 on the ring, which barely damps its oscillations (docs/engine.md §2.6).
A W-method keeps order 2 with any J and any Γ.

W is solved in velocity form: every q row reads k_q − hΓk_v = r_q, so k_q = r_q + hΓk_v and the
q̇ rows become V k_v = ρ with V = I − hΓ(A_v + A_q hΓ) and ρ = r_v + hΓA_q r_q — per bearing an
arrowhead of 3×3 ball blocks around the hub (3 cage rates + m ring rates), eliminated through
the hub's Schur complement (:mod:`~rotor_rig.engine.ros2_solve`).

A contact that stiffens within the step (closing, the damping spike at a pit's corner) is
caught by :func:`linearisation_jumped`; W is then rebuilt from the stiffer of the two
linearisations (:func:`merge_linearisation`).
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
from .small_solvers import inverse3, lu_factor

__all__ = ["GAMMA", "GAMMA_RING", "RosenbrockState", "ball_block", "ball_gamma", "ball_linearisation_jumped",
           "bearing_w", "build_w", "held_changed", "jacobian_work", "linearisation_jumped", "merge_ball_linearisation",
           "merge_linearisation", "rosenbrock_state"]

Array = NDArray[np.float64]

GAMMA = 1.0 + 1.0 / math.sqrt(2.0)        # balls along the race and on their spin, cages: the stiff friction damped
GAMMA_RING = 1.0 - 1.0 / math.sqrt(2.0)   # rings: their oscillating modes barely damped


class RosenbrockState(NamedTuple):
    """Each bearing's W = I − hΓJ in velocity form, factored, carried between chunks (snapshot
    with the engine); nh = 3 + m_max hub rates (cage, ring).

    Per ball j (rows of its rates, columns as named): its V_jj⁻¹ (3×3), hΓ_j, hΓ_jA_q of its own
    positions and of the hub's positions, X_j = V_jj⁻¹V_jh (its coupling to the hub's rates);
    of the hub's rows: V_hj (the balls' rates) and hΓ_hA_q of the ball's positions. Per hub:
    hΓ_hA_q of its own positions, hΓ_h (diagonal), the LU factors of its Schur complement
    S_h = V_hh − Σ_j V_hj X_j."""
    ball_sinv: Array   # (n_b, Z, 3, 3) V_jj⁻¹
    ball_hg: Array     # (n_b, Z, 3, 3) hΓ_j
    ball_aq: Array     # (n_b, Z, 3, 3) hΓ_j A_q(ball j, ball j)
    ball_aqh: Array    # (n_b, Z, 3, nh) hΓ_j A_q(ball j, hub)
    ball_x: Array      # (n_b, Z, 3, nh) V_jj⁻¹ V_jh
    hub_v: Array       # (n_b, Z, nh, 3) V_hj
    hub_aqb: Array     # (n_b, Z, nh, 3) hΓ_h A_q(hub, ball j)
    hub_aq: Array      # (n_b, nh, nh) hΓ_h A_q(hub, hub)
    hub_hg: Array      # (n_b, nh) hΓ_h (γ_t h on the cage's, γ_r h on the ring's)
    hub_lu: Array      # (n_b, nh, nh) LU factors of S_h
    hub_piv: NDArray[np.int64]  # (n_b, nh) their pivots
    jac_table: Array   # (n_b, Z, 4, CONTACT_COLS) the contact table J was built from
    jac_h: Array       # (1,) the step W = I − γhJ was factored for (0: not yet)
    gamma: Array       # (2,) γ_t (balls along the race and on their spin, cages), γ_n (balls along their normal)
    builds: Array      # (2,) W's factorisations so far: on schedule, and again within a step (a contact stiffened)
    jac_held: NDArray[np.bool_]  # (n_b, Z) the balls W leaves out: those the step advances apart (docs/engine.md §2.7)
    rate: Array        # the last step's mean rate Δy/h (the impact sub-steps' prediction)
    rate_known: Array  # (1,) 1 once ``rate`` holds a step's (0: a new run)


def rosenbrock_state(n_bearings: int, Z: int, rb: RingBlocks, m_max: int, n_state: int,
                     gamma_normal: float = GAMMA) -> RosenbrockState:
    """An empty :class:`RosenbrockState` (rebuilt at the first step) of a system of
    ``n_state`` states, with the balls' γ_n ``gamma_normal`` along their contact normal
    (γ_t = :data:`GAMMA` elsewhere)."""
    nh = 3 + m_max   # a hub's rates: the cage's 3 and its ring's coordinates
    z3 = np.zeros((n_bearings, Z, 3, 3))
    return RosenbrockState(z3, z3.copy(), z3.copy(), np.zeros((n_bearings, Z, 3, nh)),
                           np.zeros((n_bearings, Z, 3, nh)), np.zeros((n_bearings, Z, nh, 3)),
                           np.zeros((n_bearings, Z, nh, 3)), np.zeros((n_bearings, nh, nh)),
                           np.zeros((n_bearings, nh)), np.zeros((n_bearings, nh, nh)),
                           np.zeros((n_bearings, nh), dtype=np.int64),
                           np.zeros((n_bearings, Z, 4, CONTACT_COLS)), np.zeros(1), np.array([GAMMA, gamma_normal]),
                           np.zeros(2), np.zeros((n_bearings, Z), dtype=np.bool_), np.zeros(n_state), np.zeros(1))


@nb.njit(cache=True, inline="always")
def jacobian_work(m_max: int) -> int:
    """Floats of scratch :func:`bearing_w` needs."""
    nh = 3 + m_max
    return 256 + 4 * nh * nh + 16 * nh + 4 * m_max * m_max + 4 * m_max


@nb.njit(cache=True, inline="always")
def ball_linearisation_jumped(h: float, m_b: float, built: Array, now: Array, b: int, j: int) -> bool:
    """True when a contact of ball ``j`` of bearing ``b`` in ``now`` (a stage-2 table) is much
    stiffer for the implicit step than in the table J was ``built`` from — a contact closing,
    a pit edge's damping spike: measured on the ball as σ = h²k/m_b + h(c + μ′N)/m_b, jumped
    when σ_now > 2σ_built + 0.1."""
    a2 = h * h / m_b
    a1 = h / m_b
    for c in range(4):
        s_b = a2 * built[b, j, c, OUT_STIFFNESS] + a1 * (built[b, j, c, OUT_DAMPING] + built[b, j, c, OUT_MU_SLOPE])
        s_n = a2 * now[b, j, c, OUT_STIFFNESS] + a1 * (now[b, j, c, OUT_DAMPING] + now[b, j, c, OUT_MU_SLOPE])
        if s_n > 2.0 * s_b + 0.1:
            return True
    return False


@nb.njit(cache=True)
def linearisation_jumped(h: float, built: Array, now: Array, model: SystemModel, held: NDArray[np.bool_]) -> bool:
    """True when a ball's contacts have jumped (:func:`ball_linearisation_jumped`) between the
    table J was ``built`` from and ``now`` (the stage-2 table); the ``held`` balls (advanced
    apart, their stage-2 rows not evaluated) are not looked at."""
    for b in range(len(model.bearings)):
        p = model.bearings[b]
        if p.quasi_static:
            continue
        for j in range(p.Z):
            if not held[b, j] and ball_linearisation_jumped(h, p.m_b, built, now, b, j):
                return True
    return False


@nb.njit(cache=True, inline="always")
def merge_ball_linearisation(built: Array, now: Array, b: int, j: int) -> None:
    """Rows ``built[b, j]`` ← per contact the stiffer of the two linearisations (k, c, μ′N each
    the larger; μ from the row with the larger μ′N), its directions kept."""
    for c in range(4):
        if now[b, j, c, OUT_MU_SLOPE] > built[b, j, c, OUT_MU_SLOPE]:
            built[b, j, c, OUT_MU_SLOPE] = now[b, j, c, OUT_MU_SLOPE]
            built[b, j, c, OUT_MU] = now[b, j, c, OUT_MU]
        built[b, j, c, OUT_STIFFNESS] = max(built[b, j, c, OUT_STIFFNESS], now[b, j, c, OUT_STIFFNESS])
        built[b, j, c, OUT_DAMPING] = max(built[b, j, c, OUT_DAMPING], now[b, j, c, OUT_DAMPING])


@nb.njit(cache=True)
def merge_linearisation(built: Array, now: Array) -> None:
    """``built`` ← per contact the stiffer of the two linearisations (:func:`merge_ball_linearisation`)."""
    for b in range(built.shape[0]):
        for j in range(built.shape[1]):
            merge_ball_linearisation(built, now, b, j)


@nb.njit(cache=True, inline="always")
def held_changed(st: RosenbrockState, held: NDArray[np.bool_]) -> bool:
    """True when ``held`` is not the set of balls W was built without."""
    for b in range(held.shape[0]):
        for j in range(held.shape[1]):
            if held[b, j] != st.jac_held[b, j]:
                return True
    return False


@nb.njit(cache=True, inline="always")
def ball_block(contacts: Array, b: int, j: int, inv_inert: Array, Jq: Array, Jv: Array, g6: Array, t6: Array) -> None:
    """Ball ``j``'s J block over (x, y, φ) of the ball and (x_c, y_c, θ_c) of the cage,
    Jq = ∂a/∂q and Jv = ∂a/∂q̇ (6×6; ``inv_inert`` the six inverse inertias), from its four
    contact rows: a contact with directions G = −∂δ/∂q, T = ∂s/∂q̇, slope k = dN/dδ, damping
    c, μ and μ′N⁺ exerts N G + F_t T, so with U = G − μT: ∂F/∂q = −k U Gᵀ,
    ∂F/∂q̇ = −c U Gᵀ − μ′N T Tᵀ (the geometric terms N ∂G/∂q, of relative size N/(kρ) ≈ 1e-4,
    left out); the race contacts touch the ball only (their other bodies: :func:`bearing_w`).
    ``g6``, ``t6``: 6 floats of scratch each."""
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
def bearing_w(t: float, h: float, y: Array, contacts: Array, model: SystemModel, st: RosenbrockState,
              w: Array) -> None:
    """Rebuild every dynamic bearing's W = I − hΓJ with its ring (module docstring) from the
    contact table of f(t, y) (``contacts``) and the balls' positions in ``y``, and store it
    factored in velocity form in ``st``.

    Per ball j: J's 6×6 over the ball and the cage (:func:`ball_block`) and, through its outer
    contact with the ring's radial and circumferential shapes φ, ψ at the contact and
    w = φ + μψ: ∂a_j/∂q_ring = −k U φᵀ/M_b, ∂a_j/∂q̇_ring = (−c U φᵀ + μ′N T ψᵀ)/M_b,
    ∂q̈_ring/∂q_j = M_r⁻¹(−k w Gᵀ), ∂q̈_ring/∂q̇_j = M_r⁻¹(−c w Gᵀ + μ′N ψ Tᵀ), and the ring's
    own ∂Q/∂q = −k w φᵀ, ∂Q/∂q̇ = −c w φᵀ − μ′N ψ ψᵀ with the balls held.
    ``w``: scratch of ≥ :func:`jacobian_work` floats."""
    g_t = st.gamma[0]
    g_n = st.gamma[1]
    rb = model.ring_blocks
    m_max = model.ring_order.shape[1]
    nh_max = 3 + m_max
    Jq = w[0:36].reshape((6, 6))
    Jv = w[36:72].reshape((6, 6))
    g6 = w[72:78]
    t6 = w[78:84]
    inv_inert = w[84:90]
    hG = w[90:99].reshape((3, 3))
    F = w[99:108].reshape((3, 3))
    o2 = 256
    Aq = w[o2:o2 + nh_max * nh_max].reshape((nh_max, nh_max))     # the hub's A_q, A_v
    o2 += nh_max * nh_max
    Av = w[o2:o2 + nh_max * nh_max].reshape((nh_max, nh_max))
    o2 += nh_max * nh_max
    S = w[o2:o2 + nh_max * nh_max].reshape((nh_max, nh_max))      # its Schur complement
    o2 += nh_max * nh_max
    Minv = w[o2:o2 + m_max * m_max].reshape((m_max, m_max))       # the ring's M⁻¹
    o2 += m_max * m_max
    Bq = w[o2:o2 + 3 * nh_max].reshape((3, nh_max))               # ball rows, hub columns: A_q, A_v
    o2 += 3 * nh_max
    Bv = w[o2:o2 + 3 * nh_max].reshape((3, nh_max))
    o2 += 3 * nh_max
    Vjh = w[o2:o2 + 3 * nh_max].reshape((3, nh_max))
    o2 += 3 * nh_max
    Cq = w[o2:o2 + 3 * nh_max].reshape((nh_max, 3))               # hub rows, ball columns: A_q, A_v
    o2 += 3 * nh_max
    Cv = w[o2:o2 + 3 * nh_max].reshape((nh_max, 3))
    o2 += 3 * nh_max
    phi = w[o2:o2 + m_max]
    o2 += m_max
    psi = w[o2:o2 + m_max]
    o2 += m_max
    mw = w[o2:o2 + m_max]      # M_r⁻¹ w
    o2 += m_max
    mpsi = w[o2:o2 + m_max]    # M_r⁻¹ ψ
    sinv, hg, aq, aqh, xj, hv, haqb = (st.ball_sinv, st.ball_hg, st.ball_aq, st.ball_aqh, st.ball_x, st.hub_v,
                                       st.hub_aqb)
    hub_aq, hub_hg, hub_lu, hub_piv = st.hub_aq, st.hub_hg, st.hub_lu, st.hub_piv
    ring_order, ring_coef = model.ring_order, model.ring_coef
    for b in range(len(model.bearings)):
        p = model.bearings[b]
        if p.quasi_static:
            continue
        Z = p.Z
        o = model.offsets[b]
        m = model.ring_size[b]
        mc = model.race_size[b]
        nh = 3 + m
        inv_inert[0] = inv_inert[1] = 1.0 / p.m_b
        inv_inert[2] = 1.0 / p.I_b
        inv_inert[3] = inv_inert[4] = 1.0 / p.m_c
        inv_inert[5] = 1.0 / p.I_c
        for i in range(nh):
            hub_hg[b, i] = h * (g_t if i < 3 else GAMMA_RING)
            for jj in range(nh):
                Aq[i, jj] = 0.0
                Av[i, jj] = 0.0
                S[i, jj] = 0.0
        # the hub's own J: the cage's guidance (linear), the ring's modal system M⁻¹(−K q − D q̇)
        Aq[0, 0] = Aq[1, 1] = -p.k_g / p.m_c
        Av[0, 0] = Av[1, 1] = -p.c_g / p.m_c
        Av[2, 2] = -p.c_r / p.I_c
        for i in range(m):
            for jj in range(m):
                Minv[i, jj] = 0.0
        for g in range(rb.count[b]):
            for i in range(rb.size[b, g]):
                ii = rb.index[b, g, i]
                for jj in range(rb.size[b, g]):
                    kk = rb.index[b, g, jj]
                    Minv[ii, kk] = rb.m_inv[b, g, i, jj]
                    Aq[3 + ii, 3 + kk] = -rb.mk[b, g, i, jj]
                    Av[3 + ii, 3 + kk] = -rb.md[b, g, i, jj]
        for i in range(mc, m):   # the housing's modes: no race shape
            phi[i] = 0.0
            psi[i] = 0.0
        ca, sa = math.cos(p.ring_speed * t), math.sin(p.ring_speed * t)
        for j in range(Z):
            if st.jac_held[b, j]:   # advanced apart (docs/engine.md §2.7): no block, no coupling, its rows 0
                for i in range(3):
                    for jj in range(3):
                        sinv[b, j, i, jj] = 0.0
                        hg[b, j, i, jj] = 0.0
                        aq[b, j, i, jj] = 0.0
                    for jj in range(nh_max):
                        aqh[b, j, i, jj] = 0.0
                        xj[b, j, i, jj] = 0.0
                        hv[b, j, jj, i] = 0.0
                        haqb[b, j, jj, i] = 0.0
                continue
            ball_block(contacts, b, j, inv_inert, Jq, Jv, g6, t6)
            ball_gamma(h, g_t, g_n, contacts, b, j, hG)
            # the ball's coupling to the hub: the cage's columns and rows from its block, the
            # ring's through its outer contact
            for i in range(3):
                for jj in range(3):
                    Bq[i, jj] = Jq[i, 3 + jj]
                    Bv[i, jj] = Jv[i, 3 + jj]
                    Cq[jj, i] = Jq[3 + jj, i]
                    Cv[jj, i] = Jv[3 + jj, i]
            for i in range(3):
                for jj in range(3):
                    Aq[i, jj] += Jq[3 + i, 3 + jj]
                    Av[i, jj] += Jv[3 + i, 3 + jj]
            if m > 0:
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
                    n_cur, cs, sn = ring_harmonic(ring_order[b, i], n_cur, cs, sn, c1, s1)
                    phi[i] = ring_coef[b, i, 0] * cs + ring_coef[b, i, 1] * sn
                    psi[i] = ring_coef[b, i, 2] * cs + ring_coef[b, i, 3] * sn
                for i in range(m):
                    a_w = 0.0
                    a_p = 0.0
                    for jj in range(mc):
                        a_w += Minv[i, jj] * (phi[jj] + mu * psi[jj])
                        a_p += Minv[i, jj] * psi[jj]
                    mw[i] = a_w
                    mpsi[i] = a_p
                for i in range(3):
                    gi = contacts[b, j, CONTACT_OUTER, OUT_G + i]
                    ti = contacts[b, j, CONTACT_OUTER, OUT_T + i]
                    ui = (gi - mu * ti) * inv_inert[i]
                    for jj in range(m):
                        Bq[i, 3 + jj] = -kn * ui * phi[jj]
                        Bv[i, 3 + jj] = -cn * ui * phi[jj] + mun * ti * inv_inert[i] * psi[jj]
                        Cq[3 + jj, i] = -kn * mw[jj] * gi
                        Cv[3 + jj, i] = -cn * mw[jj] * gi + mun * mpsi[jj] * ti
                for i in range(m):   # the ring's own, the ball held
                    for jj in range(mc):
                        Aq[3 + i, 3 + jj] -= kn * mw[i] * phi[jj]
                        Av[3 + i, 3 + jj] -= cn * mw[i] * phi[jj] + mun * mpsi[i] * psi[jj]
            # V_jj = I − hΓ(A_v + A_q hΓ) of the ball's own rows, its inverse, hΓA_q
            for i in range(3):
                for jj in range(3):
                    a_q = 0.0
                    for kk in range(3):
                        a_q += hG[i, kk] * Jq[kk, jj]
                    aq[b, j, i, jj] = a_q
                    hg[b, j, i, jj] = hG[i, jj]
            for i in range(3):
                for jj in range(3):
                    acc = 0.0
                    for kk in range(3):
                        acc += hG[i, kk] * Jv[kk, jj] + aq[b, j, i, kk] * hG[kk, jj]
                    F[i, jj] = (1.0 if i == jj else 0.0) - acc
            s00, s01, s02, s10, s11, s12, s20, s21, s22 = inverse3(
                F[0, 0], F[0, 1], F[0, 2], F[1, 0], F[1, 1], F[1, 2], F[2, 0], F[2, 1], F[2, 2])
            sinv[b, j, 0, 0], sinv[b, j, 0, 1], sinv[b, j, 0, 2] = s00, s01, s02
            sinv[b, j, 1, 0], sinv[b, j, 1, 1], sinv[b, j, 1, 2] = s10, s11, s12
            sinv[b, j, 2, 0], sinv[b, j, 2, 1], sinv[b, j, 2, 2] = s20, s21, s22
            # V_jh = −hΓ_j(B_v + B_q hΓ_h), X_j = V_jj⁻¹V_jh, hΓ_jB_q
            for i in range(3):
                for jj in range(nh):
                    a_v = 0.0
                    a_q = 0.0
                    for kk in range(3):
                        a_v += hG[i, kk] * Bv[kk, jj]
                        a_q += hG[i, kk] * Bq[kk, jj]
                    Vjh[i, jj] = -(a_v + a_q * hub_hg[b, jj])
                    aqh[b, j, i, jj] = a_q
            for i in range(3):
                for jj in range(nh):
                    xj[b, j, i, jj] = sinv[b, j, i, 0] * Vjh[0, jj] + sinv[b, j, i, 1] * Vjh[1, jj] \
                        + sinv[b, j, i, 2] * Vjh[2, jj]
            # V_hj = −hΓ_h(C_v + C_q hΓ_j), hΓ_hC_q; S_h −= V_hj X_j
            for i in range(nh):
                for jj in range(3):
                    a_q = 0.0
                    for kk in range(3):
                        a_q += Cq[i, kk] * hG[kk, jj]
                    hv[b, j, i, jj] = -hub_hg[b, i] * (Cv[i, jj] + a_q)
                    haqb[b, j, i, jj] = hub_hg[b, i] * Cq[i, jj]
            for i in range(nh):
                v0, v1, v2 = hv[b, j, i, 0], hv[b, j, i, 1], hv[b, j, i, 2]
                for jj in range(nh):
                    S[i, jj] -= v0 * xj[b, j, 0, jj] + v1 * xj[b, j, 1, jj] + v2 * xj[b, j, 2, jj]
        # V_hh = I − hΓ_h(A_v + A_q hΓ_h), hΓ_hA_q; then S_h's LU
        for i in range(nh):
            for jj in range(nh):
                hub_aq[b, i, jj] = hub_hg[b, i] * Aq[i, jj]
                S[i, jj] += (1.0 if i == jj else 0.0) - hub_hg[b, i] * (Av[i, jj] + Aq[i, jj] * hub_hg[b, jj])
        lu_factor(S, hub_piv[b], nh)
        for i in range(nh):
            for jj in range(nh):
                hub_lu[b, i, jj] = S[i, jj]


@nb.njit(cache=True)
def build_w(hs: float, t: float, y: Array, table: Array, model: SystemModel, st: RosenbrockState,
            w: Array, held: NDArray[np.bool_]) -> None:
    """Factor W = I − hΓJ from the contact table of f(t, y) (kept in ``st.jac_table``),
    without the ``held`` balls (kept in ``st.jac_held``: those the step advances apart)."""
    jt = st.jac_table
    for b in range(table.shape[0]):
        for j in range(table.shape[1]):
            st.jac_held[b, j] = held[b, j]
            for c in range(4):
                for k in range(table.shape[3]):
                    jt[b, j, c, k] = table[b, j, c, k]
    bearing_w(t, hs, y, jt, model, st, w)
    st.jac_h[0] = hs
    st.builds[0] += 1.0
