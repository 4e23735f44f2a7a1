"""The second-order step for dynamic balls: the Rosenbrock-W method ROS2 (docs/engine.md §2).

Verwer, Spee, Blom & Hundsdorfer (SIAM J. Sci. Comput. 20, 1999): with W = I − hΓJ for *any*
approximation J of ∂f/∂y (and any Γ),

    W k1 = f(t_n, y_n)
    W k2 = f(t_n + h, y_n + h k1) − 2 k1
    y_{n+1} = y_n + (3/2) h k1 + (1/2) h k2

is second order, needs one factorisation of W and two right-hand sides per step, and is
L-stable for the part J captures. If f(y*) = 0 then k1 = k2 = 0: a fixed point of the model
is a fixed point of the step, so steady slip and drag torque are the model's, not the step's
(docs/model.md §6.1).

J is block-diagonal, each block what makes its part stiff (docs/engine.md §2.2):

- **each bearing**: its balls (x, y, φ; ẋ, ẏ, φ̇) and its cage (x_c, y_c, θ_c and rates)
  with their pocket coupling — an arrowhead solved by the cage's Schur complement — built
  analytically from the linearisation columns the contact kernels write (Hertz slope,
  damping, friction slope, directions; :func:`bearing_jacobians`), γ = 1 + 1/√2;
- **each outer ring** ([q; q̇]): its linear modal system plus the outer contacts' ∂Q/∂(q, q̇),
  per Fourier order (:func:`ring_jacobians`), γ = 1 − 1/√2, which barely damps the ring's
  oscillations;
- rotor, accounting states: J = 0 (Heun's method there; their modes are ≤ 3.6 kHz).

A contact that stiffens within the step (closing, the damping spike at a pit's corner)
rebuilds W from the stiffer of the two linearisations and redoes the stages
(:func:`ros2_stages`); the accelerometer rows are the step's mean ring acceleration
(:func:`record_step_acceleration`). The kernel is composed of named helpers:
:func:`build_w`, :func:`ros2_stages`, :func:`ros2_finish`, :func:`apply_w_inverse`,
:func:`~rotor_rig.engine.recording.record_step`.
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numba as nb
import numpy as np
from numpy.typing import NDArray

from ..model.assembly import RotorBearingSystem, assembly_rhs, assembly_work_size
from ..model.contact import (
    CONTACT_COLS,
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
from ..model.ring import OuterRing, ring_harmonic
from ..model.rotor import smooth_speed_profile
from .recording import StepRecords, record_step

__all__ = ["GAMMA", "DriveInputs", "RingSolve", "RosenbrockState", "SystemModel", "ring_solve",
           "rosenbrock_state", "rosenbrock_steps", "system_model"]

Array = NDArray[np.float64]

GAMMA = 1.0 + 1.0 / math.sqrt(2.0)        # balls and cages: the stiff friction strongly damped
GAMMA_RING = 1.0 - 1.0 / math.sqrt(2.0)   # rings: their oscillating modes barely damped


class SystemModel(NamedTuple):
    """What the kernels read of the assembled system (constant during a run)."""
    rotor: object                    # RotorParams
    shapes: Array                    # (n_b, n) bearing-section shape rows
    bearings: tuple                  # BearingParams per bearing
    offsets: NDArray[np.int64]       # state offset of each bearing
    rings: tuple                     # RingParams per ring
    ring_offsets: NDArray[np.int64]  # state offset of each ring's [q; q̇]
    sensor_angles: Array             # (n_s,) accelerometer angles, rad (ring frame)
    probe_shapes: Array              # (n_p, n) shape rows of the displacement probes


class DriveInputs(NamedTuple):
    """The inputs in force for a chunk (docs/engine.md §1)."""
    damaged: NDArray[np.bool_]
    prescribed: bool
    torque: float
    speed_start: float
    speed_end: float
    ramp_start: float
    ramp_time: float


class RingSolve(NamedTuple):
    """Each ring's coordinates grouped by Fourier order (the ring matrices are block-diagonal
    by order), with the constant blocks of its linear modal system: block g of ring b acts on
    the coordinates ``index[b, g, :size[b, g]]`` and their rates."""
    count: NDArray[np.int64]    # (n_b,) blocks per ring
    size: NDArray[np.int64]     # (n_b, g_max) coordinates per block
    index: NDArray[np.int64]    # (n_b, g_max, k_max) coordinate indices
    m_inv: Array                # (n_b, g_max, k_max, k_max) M⁻¹ of the block
    mk: Array                   # (n_b, g_max, k_max, k_max) M⁻¹K
    md: Array                   # (n_b, g_max, k_max, k_max) M⁻¹D


class RosenbrockState(NamedTuple):
    """Each bearing's W = I − γhJ in factored form, carried between chunks (snapshot with the
    engine). Per ball j: A_q, A_v = ∂a_j/∂(x, y, φ), ∂a_j/∂(ẋ, ẏ, φ̇) of its own contacts
    (A_q kept, S⁻¹ = (I − γh A_v − γ²h² A_q)⁻¹ stored); C_q, C_v = ∂a_cage/∂(ball j);
    P_j = W_jj⁻¹ W_jc (6×6); per cage the inverse of its Schur complement (6×6)."""
    ball_aq: Array    # (n_b, Z, 3, 3)
    ball_sinv: Array  # (n_b, Z, 3, 3)
    ball_cq: Array    # (n_b, Z, 3, 3) ∂a_cage/∂(x_j, y_j, φ_j)
    ball_cv: Array    # (n_b, Z, 3, 3) ∂a_cage/∂(ẋ_j, ẏ_j, φ̇_j)
    ball_p: Array     # (n_b, Z, 6, 6)
    cage_sinv: Array  # (n_b, 6, 6)
    ring_inv: Array   # (n_b, g_max, 2 k_max, 2 k_max) W⁻¹ of each ring's order block
    jac_table: Array  # (n_b, Z, 4, CONTACT_COLS) the contact table J was built from
    jac_h: Array      # (1,) the step W = I − γhJ was factored for (0: not yet)


def rosenbrock_state(n_bearings: int, Z: int, rs: RingSolve) -> RosenbrockState:
    """An empty :class:`RosenbrockState` (rebuilt at the first step)."""
    z3 = np.zeros((n_bearings, Z, 3, 3))
    g_max, k_max = rs.index.shape[1], rs.index.shape[2]
    return RosenbrockState(z3, z3.copy(), z3.copy(), z3.copy(), np.zeros((n_bearings, Z, 6, 6)),
                           np.zeros((n_bearings, 6, 6)), np.zeros((n_bearings, g_max, 2 * k_max, 2 * k_max)),
                           np.zeros((n_bearings, Z, 4, CONTACT_COLS)), np.zeros(1))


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
                rb = built[b, j, c]
                rn = now[b, j, c]
                s_b = a2 * rb[OUT_STIFFNESS] + a1 * (rb[OUT_DAMPING] + rb[OUT_MU_SLOPE])
                s_n = a2 * rn[OUT_STIFFNESS] + a1 * (rn[OUT_DAMPING] + rn[OUT_MU_SLOPE])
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
                rb = built[b, j, c]
                rn = now[b, j, c]
                if rn[OUT_MU_SLOPE] > rb[OUT_MU_SLOPE]:
                    rb[OUT_MU_SLOPE] = rn[OUT_MU_SLOPE]
                    rb[OUT_MU] = rn[OUT_MU]
                rb[OUT_STIFFNESS] = max(rb[OUT_STIFFNESS], rn[OUT_STIFFNESS])
                rb[OUT_DAMPING] = max(rb[OUT_DAMPING], rn[OUT_DAMPING])


def system_model(system: RotorBearingSystem, probe_shapes: Array) -> SystemModel:
    return SystemModel(system.rotor.params, system._shapes, system._bparams, system._offsets, system._rparams,
                       system.ring_offsets, system.sensor_angles, np.ascontiguousarray(probe_shapes))


def ring_solve(rings: list[OuterRing]) -> RingSolve:
    """:class:`RingSolve` of ``rings``."""
    groups = []
    for r in rings:
        order = r.params.order
        groups.append([np.nonzero(order == n)[0] for n in dict.fromkeys(order.tolist())] if r.size else [])
    nb_ = len(rings)
    g_max = max([len(g) for g in groups] + [1])
    k_max = max([len(i) for g in groups for i in g] + [1])
    count = np.zeros(nb_, dtype=np.int64)
    size = np.zeros((nb_, g_max), dtype=np.int64)
    index = np.zeros((nb_, g_max, k_max), dtype=np.int64)
    blocks = np.zeros((3, nb_, g_max, k_max, k_max))
    for b, (r, gs) in enumerate(zip(rings, groups, strict=True)):
        count[b] = len(gs)
        Mi, D, K = r.params.M_inv, r.params.D, r.params.K
        for g, idx in enumerate(gs):
            k = idx.size
            others = np.setdiff1d(np.arange(r.size), idx)
            if np.any(K[np.ix_(idx, others)]) or np.any(D[np.ix_(idx, others)]) or np.any(Mi[np.ix_(idx, others)]):
                raise ValueError("ring matrices couple different orders")
            ix = np.ix_(idx, idx)
            size[b, g] = k
            index[b, g, :k] = idx
            blocks[0, b, g, :k, :k] = Mi[ix]
            blocks[1, b, g, :k, :k] = Mi[ix] @ K[ix]
            blocks[2, b, g, :k, :k] = Mi[ix] @ D[ix]
    return RingSolve(count, size, index, blocks[0].copy(), blocks[1].copy(), blocks[2].copy())


@nb.njit(cache=True)
def ring_jacobians(t: float, h: float, y: Array, contacts: Array, model: SystemModel, rs: RingSolve,
                   st: RosenbrockState) -> None:
    """Rebuild W⁻¹ of every ring's order blocks: the linear modal system plus the outer-race
    contacts' ∂Q/∂(q, q̇) with the balls held, from the contact table of f(t, y): per contact,
    with shapes φ (radial), ψ (circumferential) at its ring angle and the row's k, c, μ, μ′N,
    ∂Q_k/∂q_l = −k φ_l(φ_k + μψ_k), ∂Q_k/∂q̇_l = −c φ_l(φ_k + μψ_k) − μ′N ψ_k ψ_l
    (docs/engine.md §2.2; the terms coupling different orders are left out)."""
    gh = GAMMA_RING * h
    k_max = rs.index.shape[2]
    g_max = rs.index.shape[1]
    dqq = np.empty((g_max, k_max, k_max))
    dqv = np.empty((g_max, k_max, k_max))
    W = np.empty((2 * k_max, 2 * k_max))
    for b in range(len(model.bearings)):
        p = model.bearings[b]
        rg = model.rings[b]
        m = rg.order.size
        if rs.count[b] == 0 or p.quasi_static:
            continue
        o = model.offsets[b]
        Z = p.Z
        phi = np.empty(m)
        psi = np.empty(m)
        dqq[:] = 0.0
        dqv[:] = 0.0
        ca, sa = math.cos(p.ring_speed * t), math.sin(p.ring_speed * t)
        for j in range(Z):
            row = contacts[b, j, CONTACT_OUTER]
            kn = row[OUT_STIFFNESS]
            cn = row[OUT_DAMPING]
            mu = row[OUT_MU]
            mun = row[OUT_MU_SLOPE]
            bx = y[o + j]
            by = y[o + Z + j]
            rho = math.sqrt(bx * bx + by * by)
            c1 = (bx * ca + by * sa) / rho     # material angle α − Ωt of the contact
            s1 = (by * ca - bx * sa) / rho
            n_cur, cs, sn = 0, 1.0, 0.0
            for i in range(m):
                n_cur, cs, sn = ring_harmonic(rg.order[i], n_cur, cs, sn, c1, s1)
                phi[i] = rg.coef[i, 0] * cs + rg.coef[i, 1] * sn
                psi[i] = rg.coef[i, 2] * cs + rg.coef[i, 3] * sn
            for g in range(rs.count[b]):
                for i in range(rs.size[b, g]):
                    ii = rs.index[b, g, i]
                    w_i = phi[ii] + mu * psi[ii]
                    for jj in range(rs.size[b, g]):
                        kk = rs.index[b, g, jj]
                        dqq[g, i, jj] -= kn * phi[kk] * w_i
                        dqv[g, i, jj] -= cn * phi[kk] * w_i + mun * psi[ii] * psi[kk]
        for g in range(rs.count[b]):
            k = rs.size[b, g]
            Mi = rs.m_inv[b, g]
            for i in range(2 * k):
                for jj in range(2 * k):
                    W[i, jj] = 1.0 if i == jj else 0.0
            for i in range(k):
                W[i, k + i] = -gh
                for jj in range(k):
                    aq = -rs.mk[b, g, i, jj]
                    av = -rs.md[b, g, i, jj]
                    for kk in range(k):
                        aq += Mi[i, kk] * dqq[g, kk, jj]
                        av += Mi[i, kk] * dqv[g, kk, jj]
                    W[k + i, jj] -= gh * aq
                    W[k + i, k + jj] -= gh * av
            _inverse(W[:2 * k, :2 * k], st.ring_inv[b, g, :2 * k, :2 * k])


@nb.njit(cache=True, inline="always")
def _inv3(A: Array, out: Array) -> None:
    """out = A⁻¹ (3×3, by cofactors)."""
    c00 = A[1, 1] * A[2, 2] - A[1, 2] * A[2, 1]
    c01 = A[1, 2] * A[2, 0] - A[1, 0] * A[2, 2]
    c02 = A[1, 0] * A[2, 1] - A[1, 1] * A[2, 0]
    det = A[0, 0] * c00 + A[0, 1] * c01 + A[0, 2] * c02
    r = 1.0 / det
    out[0, 0] = c00 * r
    out[1, 0] = c01 * r
    out[2, 0] = c02 * r
    out[0, 1] = (A[0, 2] * A[2, 1] - A[0, 1] * A[2, 2]) * r
    out[1, 1] = (A[0, 0] * A[2, 2] - A[0, 2] * A[2, 0]) * r
    out[2, 1] = (A[0, 1] * A[2, 0] - A[0, 0] * A[2, 1]) * r
    out[0, 2] = (A[0, 1] * A[1, 2] - A[0, 2] * A[1, 1]) * r
    out[1, 2] = (A[0, 2] * A[1, 0] - A[0, 0] * A[1, 2]) * r
    out[2, 2] = (A[0, 0] * A[1, 1] - A[0, 1] * A[1, 0]) * r


@nb.njit(cache=True, inline="always")
def _ball_block_solve(gh: float, Aq: Array, Si: Array, r: Array, out: Array) -> None:
    """out = W_jj⁻¹ r for one ball (r, out: 6 = positions then velocities): the 3×3 Schur
    form k_v = S⁻¹(r_v + γh A_q r_q), k_q = r_q + γh k_v."""
    r0 = r[3] + gh * (Aq[0, 0] * r[0] + Aq[0, 1] * r[1] + Aq[0, 2] * r[2])
    r1 = r[4] + gh * (Aq[1, 0] * r[0] + Aq[1, 1] * r[1] + Aq[1, 2] * r[2])
    r2 = r[5] + gh * (Aq[2, 0] * r[0] + Aq[2, 1] * r[1] + Aq[2, 2] * r[2])
    k0 = Si[0, 0] * r0 + Si[0, 1] * r1 + Si[0, 2] * r2
    k1 = Si[1, 0] * r0 + Si[1, 1] * r1 + Si[1, 2] * r2
    k2 = Si[2, 0] * r0 + Si[2, 1] * r1 + Si[2, 2] * r2
    out[0] = r[0] + gh * k0
    out[1] = r[1] + gh * k1
    out[2] = r[2] + gh * k2
    out[3] = k0
    out[4] = k1
    out[5] = k2


@nb.njit(cache=True)
def bearing_jacobians(h: float, contacts: Array, model: SystemModel, st: RosenbrockState, w: Array) -> None:
    """Rebuild each dynamic bearing's J block — balls, cage and their pocket coupling, the
    races, rotor and rings held — from the linearisation columns of the contact table of
    f(t, y) (``contacts``, docs/engine.md §2.2), and store W = I − γhJ factored in ``st``.

    A contact with directions G = −∂δ/∂q, T = ∂s/∂q̇ over (ball; cage), slope k = dN/dδ,
    damping c, μ and μ′N⁺ exerts N G + F_t T, so with U = G − μT:
    ∂F/∂q = −k U Gᵀ, ∂F/∂q̇ = −c U Gᵀ − μ′N T Tᵀ (the geometric terms N ∂G/∂q, of relative
    size N/(kρ) ≈ 1e-4, are left out: a W-method keeps its order with any J).
    ``w``: scratch of ≥ 60 floats."""
    gh = GAMMA * h
    r = w[0:6]
    col = w[6:12]
    Sc = w[24:60].reshape((6, 6))
    Jq = np.empty((6, 6))
    Jv = np.empty((6, 6))
    g6 = np.empty(6)
    t6 = np.empty(6)
    Bq = np.empty((3, 3))
    Bv = np.empty((3, 3))
    Av = np.empty((3, 3))
    S = np.empty((3, 3))
    Dq = np.empty((3, 3))
    Dv = np.empty((3, 3))
    for b in range(len(model.bearings)):
        p = model.bearings[b]
        if p.quasi_static:
            continue
        Z = p.Z
        inert = np.array([p.m_b, p.m_b, p.I_b, p.m_c, p.m_c, p.I_c])
        # the cage's own block starts with its guidance (linear)
        Dq[:] = 0.0
        Dv[:] = 0.0
        Dq[0, 0] = Dq[1, 1] = -p.k_g / p.m_c
        Dv[0, 0] = Dv[1, 1] = -p.c_g / p.m_c
        Dv[2, 2] = -p.c_r / p.I_c
        for j in range(Z):
            Jq[:] = 0.0
            Jv[:] = 0.0
            for c in range(4):
                row = contacts[b, j, c]
                k = row[OUT_STIFFNESS]
                cd = row[OUT_DAMPING]
                mu = row[OUT_MU]
                mun = row[OUT_MU_SLOPE]
                n6 = 3 if c < 2 else 6   # race contacts touch the ball only
                for i in range(3):
                    g6[i] = row[OUT_G + i]
                    t6[i] = row[OUT_T + i]
                    g6[3 + i] = row[OUT_G_CAGE + i]
                    t6[3 + i] = row[OUT_T_CAGE + i]
                for i in range(n6):
                    ui = (g6[i] - mu * t6[i]) / inert[i]
                    tm = mun * t6[i] / inert[i]
                    for jj in range(n6):
                        Jq[i, jj] -= k * ui * g6[jj]
                        Jv[i, jj] -= cd * ui * g6[jj] + tm * t6[jj]
            Aq = st.ball_aq[b, j]
            Cq = st.ball_cq[b, j]
            Cv = st.ball_cv[b, j]
            for i in range(3):
                for jj in range(3):
                    Aq[i, jj] = Jq[i, jj]
                    Av[i, jj] = Jv[i, jj]
                    Bq[i, jj] = Jq[i, 3 + jj]
                    Bv[i, jj] = Jv[i, 3 + jj]
                    Cq[i, jj] = Jq[3 + i, jj]
                    Cv[i, jj] = Jv[3 + i, jj]
                    Dq[i, jj] += Jq[3 + i, 3 + jj]
                    Dv[i, jj] += Jv[3 + i, 3 + jj]
            for i in range(3):
                for jj in range(3):
                    S[i, jj] = (1.0 if i == jj else 0.0) - gh * Av[i, jj] - gh * gh * Aq[i, jj]
            _inv3(S, st.ball_sinv[b, j])
            P = st.ball_p[b, j]   # P_j = W_jj⁻¹ W_jc, W_jc = −γh [0 0; B_q B_v]
            for kk in range(6):
                r[0] = r[1] = r[2] = 0.0
                for i in range(3):
                    r[3 + i] = -gh * (Bq[i, kk] if kk < 3 else Bv[i, kk - 3])
                _ball_block_solve(gh, Aq, st.ball_sinv[b, j], r, col)
                for i in range(6):
                    P[i, kk] = col[i]
        # cage Schur complement S_c = W_cc − Σ_j W_cj P_j, W_cj = −γh [0 0; C_q C_v]
        for i in range(6):
            for jj in range(6):
                Sc[i, jj] = 1.0 if i == jj else 0.0
        for i in range(3):
            Sc[i, 3 + i] -= gh
            for jj in range(3):
                Sc[3 + i, jj] -= gh * Dq[i, jj]
                Sc[3 + i, 3 + jj] -= gh * Dv[i, jj]
        for j in range(Z):
            Cq = st.ball_cq[b, j]
            Cv = st.ball_cv[b, j]
            P = st.ball_p[b, j]
            for i in range(3):
                for jj in range(6):
                    acc = 0.0
                    for kk in range(3):
                        acc += Cq[i, kk] * P[kk, jj] + Cv[i, kk] * P[3 + kk, jj]
                    Sc[3 + i, jj] += gh * acc
        _inverse(Sc, st.cage_sinv[b])


@nb.njit(cache=True)
def _inverse(A: Array, out: Array) -> None:
    """out = A⁻¹ of a small dense matrix (Gauss–Jordan with partial pivoting); A is overwritten."""
    n = A.shape[0]
    for i in range(n):
        for j in range(n):
            out[i, j] = 1.0 if i == j else 0.0
    for k in range(n):
        pk = k
        for i in range(k + 1, n):
            if abs(A[i, k]) > abs(A[pk, k]):
                pk = i
        if pk != k:
            for j in range(n):
                A[k, j], A[pk, j] = A[pk, j], A[k, j]
                out[k, j], out[pk, j] = out[pk, j], out[k, j]
        inv = 1.0 / A[k, k]
        for j in range(n):
            A[k, j] *= inv
            out[k, j] *= inv
        for i in range(n):
            if i != k:
                f = A[i, k]
                if f != 0.0:
                    for j in range(n):
                        A[i, j] -= f * A[k, j]
                        out[i, j] -= f * out[k, j]


@nb.njit(cache=True)
def apply_w_inverse(h: float, v: Array, model: SystemModel, st: RosenbrockState, rs: RingSolve, buf: Array,
                    tb: Array) -> None:
    """v ← W⁻¹ v, in place, block by block (module docstring); parts with J = 0 unchanged.
    ``buf``: ≥ 4 k_max floats; ``tb``: (Z, 6) scratch."""
    gh = GAMMA * h
    r = np.empty(6)
    for b in range(len(model.bearings)):
        p = model.bearings[b]
        if not p.quasi_static:
            Z = p.Z
            o = model.offsets[b]
            npos = 3 * Z + 3
            ci = o + 3 * Z
            rc = np.empty(6)
            for k in range(3):
                rc[k] = v[ci + k]
                rc[3 + k] = v[ci + npos + k]
            for j in range(Z):   # t_j = W_jj⁻¹ r_j; r_c −= W_cj t_j
                for k in range(3):
                    r[k] = v[o + k * Z + j]
                    r[3 + k] = v[o + k * Z + j + npos]
                t = tb[j]
                _ball_block_solve(gh, st.ball_aq[b, j], st.ball_sinv[b, j], r, t)
                Cq = st.ball_cq[b, j]
                Cv = st.ball_cv[b, j]
                for rr in range(3):
                    rc[3 + rr] += gh * (Cq[rr, 0] * t[0] + Cq[rr, 1] * t[1] + Cq[rr, 2] * t[2]
                                        + Cv[rr, 0] * t[3] + Cv[rr, 1] * t[4] + Cv[rr, 2] * t[5])
            Si = st.cage_sinv[b]
            uc = np.empty(6)
            for rr in range(6):
                acc = 0.0
                for cc in range(6):
                    acc += Si[rr, cc] * rc[cc]
                uc[rr] = acc
            for k in range(3):
                v[ci + k] = uc[k]
                v[ci + npos + k] = uc[3 + k]
            for j in range(Z):   # u_j = t_j − P_j u_c
                P = st.ball_p[b, j]
                t = tb[j]
                for k in range(6):
                    acc = t[k]
                    for cc in range(6):
                        acc -= P[k, cc] * uc[cc]
                    if k < 3:
                        v[o + k * Z + j] = acc
                    else:
                        v[o + (k - 3) * Z + j + npos] = acc
        m = model.rings[b].order.size
        ro = model.ring_offsets[b]
        for g in range(rs.count[b]):
            k = rs.size[b, g]
            inv = st.ring_inv[b, g]
            for i in range(k):
                buf[i] = v[ro + rs.index[b, g, i]]
                buf[k + i] = v[ro + m + rs.index[b, g, i]]
            for i in range(2 * k):
                acc = 0.0
                for jj in range(2 * k):
                    acc += inv[i, jj] * buf[jj]
                buf[2 * k + i] = acc
            for i in range(k):
                v[ro + rs.index[b, g, i]] = buf[2 * k + i]
                v[ro + m + rs.index[b, g, i]] = buf[3 * k + i]


@nb.njit(cache=True)
def record_step_acceleration(step: int, t: float, acc: Array, model: SystemModel, rec: StepRecords) -> None:
    """The accelerometer row of the step: the outer rings' mean acceleration over the step
    (``acc`` = Δẏ/h of the whole state; its ring-rate entries are used) at each sensor angle
    (m/s²). This is what the step applies — the stiff components L-damped — where
    f(t_n, y_n)'s own q̈ carries the O(h²) state error of the contact modes multiplied by
    their ω² (docs/engine.md §2.3)."""
    k = 0
    for b in range(len(model.bearings)):
        rg = model.rings[b]
        m = rg.order.size
        ro = model.ring_offsets[b]
        p = model.bearings[b]
        for s in range(model.sensor_angles.size):
            theta = model.sensor_angles[s] - p.ring_speed * t
            c1, s1 = math.cos(theta), math.sin(theta)
            a_r = 0.0
            a_t = 0.0
            n_cur, cs, sn = 0, 1.0, 0.0
            for i in range(m):
                n_cur, cs, sn = ring_harmonic(rg.order[i], n_cur, cs, sn, c1, s1)
                a = acc[ro + m + i]
                a_r += (rg.coef[i, 0] * cs + rg.coef[i, 1] * sn) * a
                a_t += (rg.coef[i, 2] * cs + rg.coef[i, 3] * sn) * a
            rec.acc[step, k] = a_r
            rec.acc[step, k + 1] = a_t
            k += 2


class StepWork(NamedTuple):
    """Scratch of one ROS2 step (allocated once per chunk by :func:`step_work`)."""
    f1: Array           # f(t_n, y_n)
    k1: Array
    k2: Array
    y2: Array           # the stage-2 state y_n + h k1
    acc: Array          # the step's mean Δẏ/h
    contacts: Array     # contact table of f1
    contacts2: Array    # contact table of the stage-2 evaluation
    bearing_out: Array
    bearing_out2: Array
    sensors: Array
    sensors2: Array
    ring_forces: Array
    ring_forces2: Array
    rhs: Array          # assembly_rhs scratch
    jac: Array          # Jacobian scratch
    balls: Array        # (Z, 6) per-ball solve scratch
    ring: Array         # ring block solve scratch


@nb.njit(cache=True)
def step_work(y: Array, model: SystemModel, rs: RingSolve) -> StepWork:
    n_b = len(model.bearings)
    Z = model.bearings[0].Z
    m_max = 1
    for b in range(n_b):
        m_max = max(m_max, model.rings[b].order.size)
    ns = model.sensor_angles.size
    n = model.rotor.K.shape[0]
    return StepWork(np.empty_like(y), np.empty_like(y), np.empty_like(y), np.empty_like(y), np.zeros_like(y),
                    np.empty((n_b, Z, 4, CONTACT_COLS)), np.empty((n_b, Z, 4, CONTACT_COLS)), np.empty((n_b, 4)),
                    np.empty((n_b, 4)), np.empty((n_b, ns, 2)), np.empty((n_b, ns, 2)), np.zeros((n_b, m_max)),
                    np.zeros((n_b, m_max)), np.empty(assembly_work_size(n, m_max)), np.empty(64), np.empty((Z, 6)),
                    np.empty(4 * max(rs.index.shape[2], 1)))


@nb.njit(cache=True, inline="always")
def _rhs(t: float, y: Array, model: SystemModel, d: DriveInputs, f: Array, contacts: Array, bearing_out: Array,
         sensors: Array, ring_forces: Array, work: Array) -> None:
    assembly_rhs(t, y, model.rotor, model.shapes, model.bearings, model.offsets, model.rings, model.ring_offsets,
                 d.damaged, d.prescribed, d.torque, d.speed_start, d.speed_end, d.ramp_start, d.ramp_time,
                 model.sensor_angles, f, contacts, bearing_out, sensors, ring_forces, work)


@nb.njit(cache=True)
def build_w(hs: float, t: float, y: Array, table: Array, model: SystemModel, rs: RingSolve, st: RosenbrockState,
            w: StepWork) -> None:
    """Factor W = I − γ hs J from the contact table of f(t, y)."""
    st.jac_table[:] = table
    bearing_jacobians(hs, st.jac_table, model, st, w.jac)
    ring_jacobians(t, hs, y, st.jac_table, model, rs, st)
    st.jac_h[0] = hs


@nb.njit(cache=True)
def ros2_stages(hs: float, t: float, y: Array, model: SystemModel, d: DriveInputs, st: RosenbrockState,
                rs: RingSolve, w: StepWork) -> None:
    """k1 = W⁻¹ f1, y2 = y + hs k1, w.k2 ← f(t + hs, y2); when a contact stiffens within the
    step (closing, a pit edge's damping) W is rebuilt from the stiffer of the two
    linearisations and the stages redone (W only changes: still ROS2)."""
    last = y.size
    for attempt in range(3):
        for i in range(last):
            w.k1[i] = w.f1[i]
        apply_w_inverse(hs, w.k1, model, st, rs, w.ring, w.balls)
        for i in range(last):
            w.y2[i] = y[i] + hs * w.k1[i]
        _rhs(t + hs, w.y2, model, d, w.k2, w.contacts2, w.bearing_out2, w.sensors2, w.ring_forces2, w.rhs)
        if attempt == 2 or not linearisation_jumped(hs, st.jac_table, w.contacts2, model):
            break
        merge_linearisation(st.jac_table, w.contacts2)
        bearing_jacobians(hs, st.jac_table, model, st, w.jac)
        ring_jacobians(t, hs, y, st.jac_table, model, rs, st)


@nb.njit(cache=True)
def ros2_finish(hs: float, t: float, y: Array, model: SystemModel, d: DriveInputs, st: RosenbrockState,
                rs: RingSolve, w: StepWork, acc_weight: float) -> None:
    """k2 = W⁻¹(f2 − 2k1), y ← y + hs(3/2 k1 + 1/2 k2); adds acc_weight·(3/2 k1 + 1/2 k2)
    to w.acc; a prescribed spin is set to its profile at t + hs."""
    last = y.size
    for i in range(last):
        w.k2[i] -= 2.0 * w.k1[i]
    apply_w_inverse(hs, w.k2, model, st, rs, w.ring, w.balls)
    for i in range(last):
        inc = 1.5 * w.k1[i] + 0.5 * w.k2[i]
        y[i] += hs * inc
        w.acc[i] += acc_weight * inc
    if d.prescribed:   # the spin follows its profile exactly
        n = model.rotor.K.shape[0]
        w_new, _ = smooth_speed_profile(t + hs, d.speed_start, d.speed_end, d.ramp_start, d.ramp_time)
        y[4 * n + 1] = w_new


@nb.njit(cache=True)
def rosenbrock_steps(nsteps: int, h: float, t0: float, y: Array, model: SystemModel, inputs: DriveInputs,
                     st: RosenbrockState, rs: RingSolve, rec: StepRecords, step0: int, jac_every: int,
) -> bool:
    """Advance ``y`` in place by ``nsteps`` ROS2 steps of h from t0 (module docstring);
    records every step's start values into ``rec`` (:func:`record_step`,
    :func:`record_step_acceleration`). W is refactored when the global step index
    ``step0`` + step is a multiple of ``jac_every`` (or was last built for another step
    size). Returns False (and stops) on a non-finite state."""
    w = step_work(y, model, rs)
    d = inputs
    last = y.size
    for step in range(nsteps):
        t = t0 + step * h
        _rhs(t, y, model, d, w.f1, w.contacts, w.bearing_out, w.sensors, w.ring_forces, w.rhs)
        record_step(step, y, model.rotor, model.shapes, model.bearings, model.rings, model.ring_offsets,
                    model.offsets, model.probe_shapes, w.contacts, w.bearing_out, w.sensors, d.torque, rec)
        if (step0 + step) % jac_every == 0 or st.jac_h[0] != h:
            build_w(h, t, y, w.contacts, model, rs, st, w)
        ros2_stages(h, t, y, model, d, st, rs, w)
        w.acc[:] = 0.0
        ros2_finish(h, t, y, model, d, st, rs, w, 1.0)
        record_step_acceleration(step, t, w.acc, model, rec)
        for i in range(last):
            if not math.isfinite(y[i]):
                return False
    return True
