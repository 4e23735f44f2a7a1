"""The second-order engine for dynamic balls: Rosenbrock-W method ROS2 (docs/engine.md §2).

Verwer, Spee, Blom & Hundsdorfer (SIAM J. Sci. Comput. 20, 1999): with γ = 1 + 1/√2 and
W = I − γ h J for *any* approximation J of ∂f/∂y,

    W k1 = f(t_n, y_n)
    W k2 = f(t_n + h, y_n + h k1) − 2 k1
    y_{n+1} = y_n + (3/2) h k1 + (1/2) h k2

is second order, L-stable for the part J captures, and needs one factorisation of W and two
right-hand sides per step. If f(y*) = 0 then k1 = k2 = 0: a fixed point of the model is a
fixed point of the step, so steady slip and drag torque are the model's, not the step's
(docs/model.md §6.1).

J is block-diagonal, each block what makes its part stiff (docs/engine.md §2):

- **each ball** (x, y, φ; ẋ, ẏ, φ̇): the derivatives of its own contact forces (Hertz
  stiffness, contact damping, friction slope) with the races, the cage and the rings held —
  by finite differences of :func:`~rotor_rig.model.bearing.ball_contacts`, rebuilt every
  ``jac_every`` steps (a W-method keeps its order with a stale J). The 6×6 solve reduces to
  one 3×3 solve with the Schur complement S = I − γh A_v − γ²h² A_q (stored inverted);
- **each outer ring** ([q; q̇], its linear modal system): exact and constant, W⁻¹
  precomputed per Fourier order (the ring matrices are block-diagonal by order); its
  extensional roots (111–255 kHz) are L-damped instead of resolved;
- rotor, cages, accounting states: J = 0 (the step is Heun's there; their modes are ≤ 3.6 kHz).

The kernel is composed of named helpers: :func:`record_step` (the streams),
:func:`ball_jacobians`, :func:`apply_w_inverse` and the right-hand side
:func:`~rotor_rig.model.assembly.assembly_rhs`.
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numba as nb
import numpy as np
from numpy.typing import NDArray

from ..model.assembly import RotorBearingSystem, assembly_rhs, assembly_work_size
from ..model.bearing import ball_contacts
from ..model.contact import CONTACT_OUTER, OUT_DELTA, OUT_NORMAL, OUT_SLIP, damping_applies, kragelsky, pocket_contact
from ..model.ring import OuterRing
from ..model.rotor import smooth_speed_profile
from .recording import StepRecords, record_step

__all__ = ["GAMMA", "DriveInputs", "RingSolve", "RosenbrockState", "SystemModel", "ring_solve",
           "rosenbrock_state", "rosenbrock_steps", "system_model"]

Array = NDArray[np.float64]

GAMMA = 1.0 + 1.0 / math.sqrt(2.0)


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


def rosenbrock_state(n_bearings: int, Z: int, rs: RingSolve) -> RosenbrockState:
    """An empty :class:`RosenbrockState` (rebuilt at the first step)."""
    z3 = np.zeros((n_bearings, Z, 3, 3))
    g_max, k_max = rs.index.shape[1], rs.index.shape[2]
    return RosenbrockState(z3, z3.copy(), z3.copy(), z3.copy(), np.zeros((n_bearings, Z, 6, 6)),
                           np.zeros((n_bearings, 6, 6)), np.zeros((n_bearings, g_max, 2 * k_max, 2 * k_max)))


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
    contacts' ∂Q/∂(q, q̇) with the balls held (analytic, from the contact table of f(t, y)):
    per contact, with shapes φ (radial), ψ (circumferential) at its ring angle, Hertz slope
    k = 1.5κ√δ, damping c, μ and μ′N of the Kragelsky law,
    ∂Q_k/∂q_l = −k φ_l(φ_k + μψ_k), ∂Q_k/∂q̇_l = −c φ_l(φ_k + μψ_k) − μ′N ψ_k ψ_l."""
    gh = GAMMA * h
    for b in range(len(model.bearings)):
        p = model.bearings[b]
        rg = model.rings[b]
        if rs.count[b] == 0:
            continue
        o = model.offsets[b]
        Z = p.Z
        for g in range(rs.count[b]):
            k = rs.size[b, g]
            dqq = np.zeros((k, k))
            dqv = np.zeros((k, k))
            phi = np.empty(k)
            psi = np.empty(k)
            for j in range(Z):
                c = contacts[b, j, CONTACT_OUTER]
                delta, N, s = c[OUT_DELTA], c[OUT_NORMAL], c[OUT_SLIP]
                kn = 1.5 * p.k_o * math.sqrt(delta) if delta > 0.0 else 0.0
                cn = p.c_n if damping_applies(delta, p.damp_in_contact) else 0.0
                if N > 0.0:
                    mu = kragelsky(s, p.mu_a, p.mu_b, p.mu_c, p.mu_d)
                    x = abs(s)
                    dmu_n = (p.mu_b - p.mu_c * (p.mu_a + p.mu_b * x)) * math.exp(-p.mu_c * x) * N
                else:
                    mu = 0.0
                    dmu_n = 0.0
                    kn = 0.0
                if p.quasi_static:
                    continue
                bx = y[o + j]
                by = y[o + Z + j]
                theta = math.atan2(by, bx) - p.ring_speed * t
                for i in range(k):
                    ci = rs.index[b, g, i]
                    n = rg.order[ci]
                    cs = math.cos(n * theta)
                    sn = math.sin(n * theta)
                    phi[i] = rg.coef[ci, 0] * cs + rg.coef[ci, 1] * sn
                    psi[i] = rg.coef[ci, 2] * cs + rg.coef[ci, 3] * sn
                for i in range(k):
                    w_i = phi[i] + mu * psi[i]
                    for jj in range(k):
                        dqq[i, jj] -= kn * phi[jj] * w_i
                        dqv[i, jj] -= cn * phi[jj] * w_i + dmu_n * psi[i] * psi[jj]
            W = np.zeros((2 * k, 2 * k))
            Mi = rs.m_inv[b, g]
            for i in range(k):
                W[i, i] = 1.0
                W[k + i, k + i] = 1.0
                W[i, k + i] = -gh
                for jj in range(k):
                    aq = -rs.mk[b, g, i, jj]
                    av = -rs.md[b, g, i, jj]
                    for kk in range(k):
                        aq += Mi[i, kk] * dqq[kk, jj]
                        av += Mi[i, kk] * dqv[kk, jj]
                    W[k + i, jj] -= gh * aq
                    W[k + i, k + jj] -= gh * av
            _inverse(W, st.ring_inv[b, g, :2 * k, :2 * k])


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
def _pocket_pair(p, j: int, bx: float, by: float, bvx: float, bvy: float, bw: float, cx: float, cy: float,
                 cth: float, cvx: float, cvy: float, cw: float, out: Array
                 ) -> tuple[float, float, float, float, float, float]:
    """Both pocket sides of ball j: (force, torque on the ball; force, torque on the cage)."""
    psi = cth + p.pocket_angle[j]
    fbx = fby = tb = fcx = fcy = tc = 0.0
    for k in range(2):
        side = 1.0 if k == 0 else -1.0
        fx, fy, tq_b, tq_c, _, _ = pocket_contact(p, side, bx, by, bvx, bvy, bw, cx, cy, cvx, cvy, psi, cw, out[k])
        fbx += fx
        fby += fy
        tb += tq_b
        fcx -= fx
        fcy -= fy
        tc += tq_c
    return fbx, fby, tb, fcx, fcy, tc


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
def bearing_jacobians(t: float, h: float, y: Array, dy: Array, model: SystemModel, inputs: DriveInputs,
                      st: RosenbrockState, w: Array) -> None:
    """Rebuild each dynamic bearing's J block (balls, cage, their pocket coupling; races,
    rotor and rings held) by finite differences of the contact kernels at (t, y), ``dy`` =
    f(t, y), and store W = I − γhJ factored in ``st`` (:class:`RosenbrockState`).
    ``w``: scratch of ≥ 64 floats."""
    rp = model.rotor
    n = rp.K.shape[0]
    qX, qY, th = y[0:n], y[n:2 * n], y[2 * n]
    vX, vY, om = y[2 * n + 1:3 * n + 1], y[3 * n + 1:4 * n + 1], y[4 * n + 1]
    gh = GAMMA * h
    out = np.empty((4, 4))
    r = w[0:6]
    col = w[6:12]
    u = w[12:18]
    c0v = w[18:24]
    Sc = w[24:60].reshape((6, 6))
    for b in range(len(model.bearings)):
        p = model.bearings[b]
        if p.quasi_static:
            continue
        Z = p.Z
        o = model.offsets[b]
        npos = 3 * Z + 3
        sh = model.shapes[b]
        rx = ry = rvx = rvy = 0.0
        for i in range(n):
            rx += sh[i] * qX[i]
            ry += sh[i] * qY[i]
            rvx += sh[i] * vX[i]
            rvy += sh[i] * vY[i]
        rg = model.rings[b]
        m = rg.order.size
        ro = model.ring_offsets[b]
        rq = y[ro:ro + m]
        rqd = y[ro + m:ro + 2 * m]
        ring_Q = np.zeros(m)
        ci = o + 3 * Z
        for k in range(3):
            c0v[k] = y[ci + k]
            c0v[3 + k] = y[ci + npos + k]
        ring_angle = p.ring_speed * t
        dmg = inputs.damaged[b]
        # the cage's own block: guidance (linear), plus every pocket below
        Dq = np.zeros((3, 3))
        Dv = np.zeros((3, 3))
        Dq[0, 0] = Dq[1, 1] = -p.k_g / p.m_c
        Dv[0, 0] = Dv[1, 1] = -p.c_g / p.m_c
        Dv[2, 2] = -p.c_r / p.I_c
        inert_c = (p.m_c, p.m_c, p.I_c)
        inert_b = (p.m_b, p.m_b, p.I_b)
        for j in range(Z):
            idx = (o + j, o + Z + j, o + 2 * Z + j)
            for k in range(3):
                u[k] = y[idx[k]]
                u[3 + k] = y[idx[k] + npos]
            a0 = (dy[idx[0] + npos], dy[idx[1] + npos], dy[idx[2] + npos])
            _, _, _, _, _, _, fc0x, fc0y, tc0, _, _ = ball_contacts(
                p, j, u[0], u[1], u[2], u[3], u[4], u[5], c0v[0], c0v[1], c0v[2], c0v[3], c0v[4], c0v[5], rx, ry, rvx,
                rvy, th, om, dmg, rg.order, rg.coef, ring_angle, rq, rqd, ring_Q, out)
            fc0 = (fc0x, fc0y, tc0)
            Aq = st.ball_aq[b, j]
            Av = np.empty((3, 3))
            Cq = st.ball_cq[b, j]
            Cv = st.ball_cv[b, j]
            for kk in range(6):   # ball columns x, y, φ, ẋ, ẏ, φ̇ (φ only moves a ball defect)
                if kk == 2:
                    for rr in range(3):
                        Aq[rr, 2] = 0.0
                        Cq[rr, 2] = 0.0
                    continue
                e = 1e-10 if kk < 2 else 1e-7 * max(abs(u[kk]), 1e-2 if kk < 5 else 1.0)
                save = u[kk]
                u[kk] = save + e
                fbx, fby, tqb, _, _, _, fcx, fcy, tqc, _, _ = ball_contacts(
                    p, j, u[0], u[1], u[2], u[3], u[4], u[5], c0v[0], c0v[1], c0v[2], c0v[3], c0v[4], c0v[5], rx, ry,
                    rvx, rvy, th, om, dmg, rg.order, rg.coef, ring_angle, rq, rqd, ring_Q, out)
                u[kk] = save
                da = ((fbx / inert_b[0] - a0[0]) / e, (fby / inert_b[1] - a0[1]) / e, (tqb / inert_b[2] - a0[2]) / e)
                dc = ((fcx - fc0[0]) / (inert_c[0] * e), (fcy - fc0[1]) / (inert_c[1] * e),
                      (tqc - fc0[2]) / (inert_c[2] * e))
                for rr in range(3):
                    if kk < 3:
                        Aq[rr, kk] = da[rr]
                        Cq[rr, kk] = dc[rr]
                    else:
                        Av[rr, kk - 3] = da[rr]
                        Cv[rr, kk - 3] = dc[rr]
            S = np.empty((3, 3))
            for rr in range(3):
                for cc in range(3):
                    S[rr, cc] = (1.0 if rr == cc else 0.0) - gh * Av[rr, cc] - gh * gh * Aq[rr, cc]
            _inv3(S, st.ball_sinv[b, j])
            # cage columns: only the pockets of ball j depend on the cage
            pb = _pocket_pair(p, j, u[0], u[1], u[3], u[4], u[5], c0v[0], c0v[1], c0v[2], c0v[3], c0v[4], c0v[5], out)
            P = st.ball_p[b, j]
            for kk in range(6):
                e = 1e-10 if kk < 2 else (1e-9 if kk == 2 else 1e-7 * max(abs(c0v[kk]), 1e-2 if kk < 5 else 1.0))
                save = c0v[kk]
                c0v[kk] = save + e
                pf = _pocket_pair(p, j, u[0], u[1], u[3], u[4], u[5], c0v[0], c0v[1], c0v[2], c0v[3], c0v[4],
                                  c0v[5], out)
                c0v[kk] = save
                # ∂a_ball/∂cage (W_jc = −γh [0; that]) → P_j column = W_jj⁻¹ W_jc column
                r[0] = r[1] = r[2] = 0.0
                for rr in range(3):
                    r[3 + rr] = -gh * (pf[rr] - pb[rr]) / (inert_b[rr] * e)
                _ball_block_solve(gh, Aq, st.ball_sinv[b, j], r, col)
                for rr in range(6):
                    P[rr, kk] = col[rr]
                for rr in range(3):   # the cage's own derivative, this pocket's share
                    dcage = (pf[3 + rr] - pb[3 + rr]) / (inert_c[rr] * e)
                    if kk < 3:
                        Dq[rr, kk] += dcage
                    else:
                        Dv[rr, kk - 3] += dcage
        # cage Schur complement S_c = W_cc − Σ_j W_cj P_j, W_cj = −γh [0; C_q C_v]
        for rr in range(6):
            for cc in range(6):
                Sc[rr, cc] = 1.0 if rr == cc else 0.0
        for rr in range(3):
            Sc[rr, 3 + rr] -= gh
            for cc in range(3):
                Sc[3 + rr, cc] -= gh * Dq[rr, cc]
                Sc[3 + rr, 3 + cc] -= gh * Dv[rr, cc]
        for j in range(Z):
            Cq = st.ball_cq[b, j]
            Cv = st.ball_cv[b, j]
            P = st.ball_p[b, j]
            for rr in range(3):
                for cc in range(6):
                    acc = 0.0
                    for kk in range(3):
                        acc += Cq[rr, kk] * P[kk, cc] + Cv[rr, kk] * P[3 + kk, cc]
                    Sc[3 + rr, cc] += gh * acc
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
def rosenbrock_steps(nsteps: int, h: float, t0: float, y: Array, model: SystemModel, inputs: DriveInputs,
                     st: RosenbrockState, rs: RingSolve, rec: StepRecords, step0: int, jac_every: int) -> bool:
    """Advance ``y`` in place by ``nsteps`` ROS2 steps of h from t0 (module docstring);
    records every step's start values into ``rec`` (:func:`record_step`). J is rebuilt when
    the global step index ``step0`` + step is a multiple of ``jac_every``. Returns False (and
    stops) on a non-finite state."""
    rp = model.rotor
    n = rp.K.shape[0]
    n_b = len(model.bearings)
    Z = model.bearings[0].Z
    m_max = 1
    for b in range(n_b):
        m_max = max(m_max, model.rings[b].order.size)
    ns = model.sensor_angles.size
    k1 = np.empty_like(y)
    k2 = np.empty_like(y)
    y2 = np.empty_like(y)
    contacts = np.empty((n_b, Z, 4, 4))
    contacts2 = np.empty((n_b, Z, 4, 4))
    bearing_out = np.empty((n_b, 4))
    bearing_out2 = np.empty((n_b, 4))
    sensors = np.empty((n_b, ns, 2))
    sensors2 = np.empty((n_b, ns, 2))
    ring_forces = np.zeros((n_b, m_max))
    ring_forces2 = np.zeros((n_b, m_max))
    work = np.empty(assembly_work_size(n, m_max))
    jw = np.empty(64)
    tb = np.empty((Z, 6))
    k_max = rs.index.shape[2]
    buf = np.empty(4 * max(k_max, 1))
    last = y.size
    d = inputs
    for step in range(nsteps):
        t = t0 + step * h
        assembly_rhs(t, y, rp, model.shapes, model.bearings, model.offsets, model.rings, model.ring_offsets,
                     d.damaged, d.prescribed, d.torque, d.speed_start, d.speed_end, d.ramp_start, d.ramp_time,
                     model.sensor_angles, k1, contacts, bearing_out, sensors, ring_forces, work)
        record_step(step, y, model.rotor, model.shapes, model.bearings, model.rings, model.ring_offsets,
                    model.offsets, model.probe_shapes, contacts, bearing_out, sensors, d.torque, rec)
        if (step0 + step) % jac_every == 0:
            bearing_jacobians(t, h, y, k1, model, d, st, jw)
            ring_jacobians(t, h, y, contacts, model, rs, st)
        apply_w_inverse(h, k1, model, st, rs, buf, tb)
        for i in range(last):
            y2[i] = y[i] + h * k1[i]
        assembly_rhs(t + h, y2, rp, model.shapes, model.bearings, model.offsets, model.rings, model.ring_offsets,
                     d.damaged, d.prescribed, d.torque, d.speed_start, d.speed_end, d.ramp_start, d.ramp_time,
                     model.sensor_angles, k2, contacts2, bearing_out2, sensors2, ring_forces2, work)
        for i in range(last):
            k2[i] -= 2.0 * k1[i]
        apply_w_inverse(h, k2, model, st, rs, buf, tb)
        for i in range(last):
            y[i] += h * (1.5 * k1[i] + 0.5 * k2[i])
        if d.prescribed:   # the spin follows its profile exactly
            w_new, _ = smooth_speed_profile(t0 + (step + 1) * h, d.speed_start, d.speed_end, d.ramp_start,
                                            d.ramp_time)
            y[4 * n + 1] = w_new
        if not np.all(np.isfinite(y)):
            return False
    return True
