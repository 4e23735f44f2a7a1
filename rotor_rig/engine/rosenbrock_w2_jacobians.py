"""The rosenbrock_w2 step's W = I − hΓJ: built, factored and kept (docs/engine.md §2.2).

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
the hub's Schur complement (:mod:`~rotor_rig.engine.rosenbrock_w2_solve`).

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
from ..model.state_layout import BALL_X, BALL_Y, ball_position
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
    with the engine); nh = 3 + m_max hub rates (cage, ring), m_max ring coordinates.

    Per ball j: its V_jj⁻¹ (3×3), hΓ_j and hΓ_jA_q of its own positions; its coupling to the
    hub's cage (3×3 blocks: hΓ_jA_q of the cage's positions, X = V_jj⁻¹V_jh of its rates, and
    of the cage's rows V_hj and hΓ_hA_q of the ball's positions); its coupling to the ring, of
    rank ≤ 2 through its outer contact, as vectors (:func:`bearing_w`): e, c′, d′ (ball rows:
    hΓ_jA_q = eφᵀ, X = c′φᵀ + d′ψᵀ over the ring's columns), a, b, f (ring rows:
    V_hj = (M_r⁻¹w)aᵀ + (M_r⁻¹ψ)bᵀ, hΓ_hA_q = (M_r⁻¹w)fᵀ), and the ring vectors φ, ψ, M_r⁻¹w,
    M_r⁻¹ψ at the contact. Per hub: hΓ_hA_q of its own positions without the contacts (the cage's
    guidance and pockets, the ring's modal system: block-diagonal; each outer contact's share,
    −kγ_rh M_r⁻¹w φᵀ, is applied ball by ball), hΓ_h (diagonal), the LU factors of its Schur
    complement S_h = V_hh − Σ_j V_hj X_j."""
    ball_sinv: Array   # (n_b, Z, 3, 3) V_jj⁻¹
    ball_hg: Array     # (n_b, Z, 3, 3) hΓ_j
    ball_aq: Array     # (n_b, Z, 3, 3) hΓ_j A_q(ball j, ball j)
    ball_cage: Array   # (n_b, Z, 4, 3, 3) hΓ_jA_q(j, cage), X(j, cage), V_hj(cage, j), hΓ_hA_q(cage, j)
    ball_vec: Array    # (n_b, Z, 7, 3) e, c′, d′, a, b, f, (−kγ_rh, 0, 0) (the ring held against it)
    ball_ring: Array   # (n_b, Z, 4, m_max) φ, ψ, M_r⁻¹w, M_r⁻¹ψ at its outer contact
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
    return RosenbrockState(z3, z3.copy(), z3.copy(), np.zeros((n_bearings, Z, 4, 3, 3)),
                           np.zeros((n_bearings, Z, 7, 3)), np.zeros((n_bearings, Z, 4, max(m_max, 1))),
                           np.zeros((n_bearings, nh, nh)), np.zeros((n_bearings, nh)), np.zeros((n_bearings, nh, nh)),
                           np.zeros((n_bearings, nh), dtype=np.int64),
                           np.zeros((n_bearings, Z, 4, CONTACT_COLS)), np.zeros(1), np.array([GAMMA, gamma_normal]),
                           np.zeros(2), np.zeros((n_bearings, Z), dtype=np.bool_), np.zeros(n_state), np.zeros(1))


@nb.njit(cache=True, inline="always")
def jacobian_work(m_max: int) -> int:
    """Floats of scratch :func:`bearing_w` needs."""
    nh = 3 + m_max
    return 256 + 3 * nh * nh + m_max * m_max + 4 * m_max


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


@nb.njit(cache=True, inline="always")
def _ring_times(rb: RingBlocks, b: int, x: Array, mc: int, out: Array) -> None:
    """out ← M_r⁻¹ x of ring ``b`` (its blocks), x nonzero in its first ``mc`` coordinates only."""
    for g in range(rb.count[b]):
        for i in range(rb.size[b, g]):
            acc = 0.0
            for k in range(rb.size[b, g]):
                kk = rb.index[b, g, k]
                if kk < mc:
                    acc += rb.m_inv[b, g, i, k] * x[kk]
            out[rb.index[b, g, i]] = acc


@nb.njit(cache=True)
def bearing_w(t: float, h: float, y: Array, contacts: Array, model: SystemModel, st: RosenbrockState,
              w: Array) -> None:
    """Rebuild every dynamic bearing's W = I − hΓJ with its ring (module docstring) from the
    contact table of f(t, y) (``contacts``) and the balls' positions in ``y``, and store it
    factored in velocity form in ``st``.

    Per ball j: J's 6×6 over the ball and the cage (:func:`ball_block`) and, through its outer
    contact with the ring's radial and circumferential shapes φ, ψ at the contact, w = φ + μψ,
    u = (G − μT)/M_b, τ = T/M_b: ∂a_j/∂q_ring = −k uφᵀ, ∂a_j/∂q̇_ring = −c uφᵀ + μ′N τψᵀ,
    ∂q̈_ring/∂q_j = −k M_r⁻¹w Gᵀ, ∂q̈_ring/∂q̇_j = −c M_r⁻¹w Gᵀ + μ′N M_r⁻¹ψ Tᵀ, and the ring's
    own ∂Q/∂q = −k wφᵀ, ∂Q/∂q̇ = −c wφᵀ − μ′N ψψᵀ with the ball held. Every block that reaches
    the ring is of rank ≤ 2 in φ, ψ (rows) or M_r⁻¹w, M_r⁻¹ψ (columns): with c = (c + kγ_rh)hΓu,
    d = −μ′N hΓτ, a = γ_rh(cG + k hΓG), b = −γ_rh μ′N T, the ball's X over the ring is c′φᵀ + d′ψᵀ
    (c′ = V_jj⁻¹c, d′ = V_jj⁻¹d), the ring's V_hj is (M_r⁻¹w)aᵀ + (M_r⁻¹ψ)bᵀ, and their product
    in S_h is M_r⁻¹ times four outer products of φ and ψ, summed over the balls before one
    product with M_r⁻¹ (block-diagonal). ``w``: scratch of ≥ :func:`jacobian_work` floats."""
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
    Vc = w[108:117].reshape((3, 3))   # V_jh over the cage's columns
    vec = w[117:153].reshape((12, 3))  # u, τ, hΓu, hΓτ, c, d, a, b, and scratch
    o2 = 256
    Aq = w[o2:o2 + nh_max * nh_max].reshape((nh_max, nh_max))     # the hub's own A_q, A_v (no contacts)
    o2 += nh_max * nh_max
    Av = w[o2:o2 + nh_max * nh_max].reshape((nh_max, nh_max))
    o2 += nh_max * nh_max
    S = w[o2:o2 + nh_max * nh_max].reshape((nh_max, nh_max))      # its Schur complement
    o2 += nh_max * nh_max
    Rs = w[o2:o2 + m_max * m_max].reshape((m_max, m_max))         # S's ring sums over the balls before M_r⁻¹
    o2 += m_max * m_max
    wv = w[o2:o2 + m_max]
    sinv, hg, aq, cage, bv, ring = st.ball_sinv, st.ball_hg, st.ball_aq, st.ball_cage, st.ball_vec, st.ball_ring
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
        ghc = g_t * h          # the cage's hΓ
        ghr = GAMMA_RING * h   # the ring's
        inv_inert[0] = inv_inert[1] = 1.0 / p.m_b
        inv_inert[2] = 1.0 / p.I_b
        inv_inert[3] = inv_inert[4] = 1.0 / p.m_c
        inv_inert[5] = 1.0 / p.I_c
        for i in range(nh):
            hub_hg[b, i] = ghc if i < 3 else ghr
            for jj in range(nh):
                Aq[i, jj] = 0.0
                Av[i, jj] = 0.0
                S[i, jj] = 0.0
        for i in range(mc):
            for jj in range(mc):
                Rs[i, jj] = 0.0
        # the hub's own J: the cage's guidance (linear), the ring's modal system M⁻¹(−K q − D q̇)
        Aq[0, 0] = Aq[1, 1] = -p.k_g / p.m_c
        Av[0, 0] = Av[1, 1] = -p.c_g / p.m_c
        Av[2, 2] = -p.c_r / p.I_c
        for g in range(rb.count[b]):
            for i in range(rb.size[b, g]):
                ii = rb.index[b, g, i]
                for jj in range(rb.size[b, g]):
                    kk = rb.index[b, g, jj]
                    Aq[3 + ii, 3 + kk] = -rb.mk[b, g, i, jj]
                    Av[3 + ii, 3 + kk] = -rb.md[b, g, i, jj]
        ca, sa = math.cos(p.ring_speed * t), math.sin(p.ring_speed * t)
        for j in range(Z):
            if st.jac_held[b, j]:   # advanced apart (docs/engine.md §2.7): no block, no coupling, its rows 0
                for i in range(3):
                    for jj in range(3):
                        sinv[b, j, i, jj] = 0.0
                        hg[b, j, i, jj] = 0.0
                        aq[b, j, i, jj] = 0.0
                        for k in range(4):
                            cage[b, j, k, i, jj] = 0.0
                    for k in range(7):
                        bv[b, j, k, i] = 0.0
                for k in range(4):
                    for i in range(m):
                        ring[b, j, k, i] = 0.0
                continue
            ball_block(contacts, b, j, inv_inert, Jq, Jv, g6, t6)
            ball_gamma(h, g_t, g_n, contacts, b, j, hG)
            for i in range(3):
                for jj in range(3):
                    Aq[i, jj] += Jq[3 + i, 3 + jj]   # the cage's own, through this ball's pockets
                    Av[i, jj] += Jv[3 + i, 3 + jj]
                    hg[b, j, i, jj] = hG[i, jj]
            # V_jj = I − hΓ(A_v + A_q hΓ) of the ball's own rows, its inverse, hΓA_q
            for i in range(3):
                for jj in range(3):
                    a_q = 0.0
                    for kk in range(3):
                        a_q += hG[i, kk] * Jq[kk, jj]
                    aq[b, j, i, jj] = a_q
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
            # the cage's columns and rows: hΓA_q, V_jh = −hΓ(B_v + B_q γ_t h), X = V_jj⁻¹V_jh;
            # V_hj = −γ_t h(C_v + C_q hΓ), hΓ_hC_q
            for i in range(3):
                for jj in range(3):
                    a_q = 0.0
                    a_v = 0.0
                    c_q = 0.0
                    for kk in range(3):
                        a_q += hG[i, kk] * Jq[kk, 3 + jj]
                        a_v += hG[i, kk] * Jv[kk, 3 + jj]
                        c_q += Jq[3 + i, kk] * hG[kk, jj]
                    cage[b, j, 0, i, jj] = a_q
                    Vc[i, jj] = -(a_v + a_q * ghc)
                    cage[b, j, 2, i, jj] = -ghc * (Jv[3 + i, jj] + c_q)
                    cage[b, j, 3, i, jj] = ghc * Jq[3 + i, jj]
            for i in range(3):
                for jj in range(3):
                    cage[b, j, 1, i, jj] = sinv[b, j, i, 0] * Vc[0, jj] + sinv[b, j, i, 1] * Vc[1, jj] \
                        + sinv[b, j, i, 2] * Vc[2, jj]
            # S_h's cage block: − V_hj X over the cage
            for i in range(3):
                for jj in range(3):
                    S[i, jj] -= (cage[b, j, 2, i, 0] * cage[b, j, 1, 0, jj] + cage[b, j, 2, i, 1] * cage[b, j, 1, 1, jj]
                                 + cage[b, j, 2, i, 2] * cage[b, j, 1, 2, jj])
            if m == 0:
                continue
            # the ring, through the outer contact: its shapes at the contact's material angle
            kn = contacts[b, j, CONTACT_OUTER, OUT_STIFFNESS]
            cn = contacts[b, j, CONTACT_OUTER, OUT_DAMPING]
            mu = contacts[b, j, CONTACT_OUTER, OUT_MU]
            mun = contacts[b, j, CONTACT_OUTER, OUT_MU_SLOPE]
            bx = y[ball_position(o, Z, BALL_X, j)]
            by = y[ball_position(o, Z, BALL_Y, j)]
            rho = math.sqrt(bx * bx + by * by)
            c1 = (bx * ca + by * sa) / rho     # material angle α − Ωt of the contact
            s1 = (by * ca - bx * sa) / rho
            n_cur, cs, sn = 0, 1.0, 0.0
            for i in range(mc):
                n_cur, cs, sn = ring_harmonic(ring_order[b, i], n_cur, cs, sn, c1, s1)
                ring[b, j, 0, i] = ring_coef[b, i, 0] * cs + ring_coef[b, i, 1] * sn
                ring[b, j, 1, i] = ring_coef[b, i, 2] * cs + ring_coef[b, i, 3] * sn
                wv[i] = ring[b, j, 0, i] + mu * ring[b, j, 1, i]
            for i in range(mc, m):   # the housing's modes: no race shape
                ring[b, j, 0, i] = 0.0
                ring[b, j, 1, i] = 0.0
            _ring_times(rb, b, wv, mc, ring[b, j, 2])
            _ring_times(rb, b, ring[b, j, 1], mc, ring[b, j, 3])
            for i in range(3):
                gi = contacts[b, j, CONTACT_OUTER, OUT_G + i]
                ti = contacts[b, j, CONTACT_OUTER, OUT_T + i]
                vec[0, i] = (gi - mu * ti) * inv_inert[i]   # u
                vec[1, i] = ti * inv_inert[i]               # τ
            for i in range(3):
                hu = 0.0
                ht = 0.0
                hgi = 0.0
                for kk in range(3):
                    hu += hG[i, kk] * vec[0, kk]
                    ht += hG[i, kk] * vec[1, kk]
                    hgi += hG[i, kk] * contacts[b, j, CONTACT_OUTER, OUT_G + kk]
                bv[b, j, 0, i] = -kn * hu                                   # e
                vec[4, i] = (cn + kn * ghr) * hu                            # c
                vec[5, i] = -mun * ht                                       # d
                bv[b, j, 3, i] = ghr * (cn * contacts[b, j, CONTACT_OUTER, OUT_G + i] + kn * hgi)   # a
                bv[b, j, 4, i] = -ghr * mun * contacts[b, j, CONTACT_OUTER, OUT_T + i]              # b
                bv[b, j, 5, i] = -ghr * kn * contacts[b, j, CONTACT_OUTER, OUT_G + i]               # f
            for i in range(3):   # c′ = V_jj⁻¹c, d′ = V_jj⁻¹d
                bv[b, j, 1, i] = (sinv[b, j, i, 0] * vec[4, 0] + sinv[b, j, i, 1] * vec[4, 1]
                                  + sinv[b, j, i, 2] * vec[4, 2])
                bv[b, j, 2, i] = (sinv[b, j, i, 0] * vec[5, 0] + sinv[b, j, i, 1] * vec[5, 1]
                                  + sinv[b, j, i, 2] * vec[5, 2])
            # S_h's cage–ring blocks: −(V_hj,c c′)φᵀ − (V_hj,c d′)ψᵀ and −M_r⁻¹w (X_cᵀa)ᵀ − M_r⁻¹ψ (X_cᵀb)ᵀ
            for i in range(3):
                vc1 = 0.0
                vd1 = 0.0
                xa = 0.0
                xb = 0.0
                for kk in range(3):
                    vc1 += cage[b, j, 2, i, kk] * bv[b, j, 1, kk]
                    vd1 += cage[b, j, 2, i, kk] * bv[b, j, 2, kk]
                    xa += cage[b, j, 1, kk, i] * bv[b, j, 3, kk]
                    xb += cage[b, j, 1, kk, i] * bv[b, j, 4, kk]
                for k in range(mc):
                    S[i, 3 + k] -= vc1 * ring[b, j, 0, k] + vd1 * ring[b, j, 1, k]
                for k in range(m):
                    S[3 + k, i] -= xa * ring[b, j, 2, k] + xb * ring[b, j, 3, k]
            # ring–ring, before M_r⁻¹: S's A1 wφᵀ + A2 wψᵀ + A3 ψφᵀ + A4 ψψᵀ (the Schur term and
            # V_hh's contact part); A_q's −kγ_rh wφᵀ is kept as its factor (the solve applies it)
            ac = bv[b, j, 3, 0] * bv[b, j, 1, 0] + bv[b, j, 3, 1] * bv[b, j, 1, 1] + bv[b, j, 3, 2] * bv[b, j, 1, 2]
            ad = bv[b, j, 3, 0] * bv[b, j, 2, 0] + bv[b, j, 3, 1] * bv[b, j, 2, 1] + bv[b, j, 3, 2] * bv[b, j, 2, 2]
            bc = bv[b, j, 4, 0] * bv[b, j, 1, 0] + bv[b, j, 4, 1] * bv[b, j, 1, 1] + bv[b, j, 4, 2] * bv[b, j, 1, 2]
            bd = bv[b, j, 4, 0] * bv[b, j, 2, 0] + bv[b, j, 4, 1] * bv[b, j, 2, 1] + bv[b, j, 4, 2] * bv[b, j, 2, 2]
            A1 = -ac + ghr * (cn + kn * ghr)
            A2 = -ad
            A3 = -bc
            A4 = -bd + ghr * mun
            K21 = A1 * mu + A3
            K22 = A2 * mu + A4
            bv[b, j, 6, 0] = -ghr * kn
            for i in range(mc):
                phi_i = ring[b, j, 0, i]
                psi_i = ring[b, j, 1, i]
                pp = A1 * phi_i + K21 * psi_i
                ss = A2 * phi_i + K22 * psi_i
                for jj in range(mc):
                    Rs[i, jj] += pp * ring[b, j, 0, jj] + ss * ring[b, j, 1, jj]
        # the ring's contact sums through M_r⁻¹ (its blocks)
        for g in range(rb.count[b]):
            for i in range(rb.size[b, g]):
                ii = rb.index[b, g, i]
                for jj in range(mc):
                    acc_s = 0.0
                    for k in range(rb.size[b, g]):
                        kk = rb.index[b, g, k]
                        if kk < mc:
                            acc_s += rb.m_inv[b, g, i, k] * Rs[kk, jj]
                    S[3 + ii, 3 + jj] += acc_s
        # V_hh's own part I − hΓ_h(A_v + A_q hΓ_h), hΓ_hA_q without the contacts; then S_h's LU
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
