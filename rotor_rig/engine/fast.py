"""The fast fixed-step integrator for the assembled model (docs/model.md §6, docs/engine.md).

One step of length h, everything inside one numba loop (no Python per step):

1. Evaluate the assembled right-hand side once (:func:`~rotor_rig.model.assembly.assembly_rhs`):
   accelerations, contact outputs, ring forces, accelerometer values.
2. **Balls — linearly implicit in their own velocities.** The stiff local terms are the
   friction (dμ/ds = 40 s/m: eigenvalues down to −2e7 1/s) and the contact damping, both
   acting on a ball's (ẋ, ẏ, φ̇). Per ball, J = ∂a/∂(ẋ, ẏ, φ̇) by finite differences of that
   ball's own contacts (:func:`~rotor_rig.model.bearing.ball_contacts`), rebuilt every
   ``jac_every`` steps, then (I − hJ) Δv = h a: L-stable for the friction modes, and a fixed
   point of the step is an exact zero of f — the steady slip and drag torque are the
   model's, not an artefact of the step (the RK4 trap of docs/model.md §6.1). Positions follow
   with the new velocity.
3. **Rotor, cages — symplectic Euler** (v += h a, q += h v); their fastest modes (shaft
   modes ≤ 2.6 kHz, guidance 1.3 kHz) are well inside the step's stability.
4. **Rings — exact for the linear modal system** over the step, the contact forces taken
   linear in time with the slope of the last step (first-order hold, extrapolated):
   z⁺ = Φ z + Γ0 Q + Γ1 ΔQ; the bending modes and the 50 kHz breathing mode exactly, the
   111–255 kHz extensional roots (ωh ≈ 3) quasi-statically (:func:`ring_step_matrices`).

   4b. **Quasi-static bearings** (``bearing.ball_model: quasi_static``, no ball states):
   the ball springs act on the ring directly and stiffen its modes to ≈ 26 kHz, beyond an
   explicit coupling at h ≈ 10–20 µs. The forces are still taken linear over the step, but
   towards the end-of-step value Q_{n+1} ≈ Q_n + J_z Δz with the analytic ball-spring
   Jacobian J_z = ∂Q/∂(q, q̇) (:func:`~rotor_rig.model.quasi_static_bearing.quasi_static_ring_jacobian`):
   (I − Γ1 J_z) Δz = (Φ − I) z + Γ0 Q_n, factored every ``jac_every`` steps. The ring's own
   modes stay exact; the contact stiffness is treated implicitly (stable at any h).
5. The accounting states integrate the input and dissipated power (rectangle rule).

The Hertz contact modes (20–40 kHz) of the dynamic balls are resolved explicitly: h ≈ 1–2 µs
keeps ωh ≤ 0.5. With quasi-static bearings the fastest explicit mode is the shaft on the
ball springs (≈ 3.6 kHz), so h ≤ 25 µs is stable; accuracy sets h (the spall's pit-edge
re-contacts last ≈ 20 µs).
"""

from __future__ import annotations

import math

import numba as nb
import numpy as np
from numpy.typing import NDArray
from scipy.linalg import expm

from ..model.assembly import RotorBearingSystem, assembly_rhs, assembly_work_size
from ..model.bearing import ball_contacts
from ..model.contact import CONTACT_COLS
from ..model.quasi_static_bearing import quasi_static_ring_jacobian
from ..model.ring import OuterRing
from ..model.rotor import section_kinematics, smooth_speed_profile
from .recording import StepRecords, record_step

__all__ = ["fast_steps", "lu_factor", "lu_solve", "ring_step_matrices", "system_step_arrays"]

Array = NDArray[np.float64]


def _foh_matrices(A: Array, B: Array, h: float) -> tuple[Array, Array, Array]:
    """Exact step of ż = A z + B u(t) with u linear over the step: (Φ, Γ0, Γ1)."""
    n, m = B.shape
    big = np.zeros((n + 2 * m, n + 2 * m))
    big[:n, :n] = A
    big[:n, n:n + m] = B
    big[n:n + m, n + m:] = np.eye(m) / h
    E = expm(big * h)
    return E[:n, :n], E[:n, n:n + m], E[:n, n + m:]


def ring_step_matrices(ring: OuterRing, h: float, quasi_static_above_hz: float | None = None
                       ) -> tuple[Array, Array, Array]:
    """(Φ, Γ0, Γ1) of the ring over a step h: [q; q̇]⁺ = Φ [q; q̇] + Γ0 Q_n + Γ1 ΔQ, the
    contact forces taken linear in time with the last step's slope ΔQ = Q_n − Q_{n−1}.

    Modes (of M, K) below ``quasi_static_above_hz`` (default 0.2/h) are integrated exactly;
    those above — the 111–255 kHz extensional roots — follow the forces quasi-statically,
    q = φ φᵀ(Q_n + ΔQ)/ω². Those roots lie far above any sensor band, respond quasi-statically
    to the smooth contact forces, and resolved dynamically at ωh ≈ 3 they put spurious
    circumferential velocity into the contact slip.
    """
    from scipy.linalg import eigh

    m = ring.size
    if m == 0:
        return np.zeros((0, 0)), np.zeros((0, 0)), np.zeros((0, 0))
    f_cut = 0.2 / h if quasi_static_above_hz is None else quasi_static_above_hz
    w2, V = eigh(ring.K, ring.M)          # VᵀMV = I, VᵀKV = diag(ω²)
    slow = np.sqrt(np.maximum(w2, 0.0)) < 2 * np.pi * f_cut
    Vr, Vf = V[:, slow], V[:, ~slow]
    r = Vr.shape[1]
    A = np.zeros((2 * r, 2 * r))
    A[:r, r:] = np.eye(r)
    A[r:, :r] = -np.diag(w2[slow])
    A[r:, r:] = -Vr.T @ ring.params.D @ Vr
    B = np.zeros((2 * r, r))
    B[r:, :] = np.eye(r)
    Pr, G0r, G1r = _foh_matrices(A, B, h)
    to_modal = np.zeros((2 * r, 2 * m))
    to_modal[:r, :m] = Vr.T @ ring.M
    to_modal[r:, m:] = Vr.T @ ring.M
    from_modal = np.zeros((2 * m, 2 * r))
    from_modal[:m, :r] = Vr
    from_modal[m:, r:] = Vr
    S = Vf @ np.diag(1.0 / w2[~slow]) @ Vf.T if Vf.shape[1] else np.zeros((m, m))
    phi = from_modal @ Pr @ to_modal
    gam0 = from_modal @ G0r @ Vr.T
    gam1 = from_modal @ G1r @ Vr.T
    gam0[:m] += S
    gam1[:m] += S
    gam1[m:] += S / h
    return np.ascontiguousarray(phi), np.ascontiguousarray(gam0), np.ascontiguousarray(gam1)


@nb.njit(cache=True)
def _solve3(A: Array, b0: float, b1: float, b2: float) -> tuple[float, float, float]:
    """3×3 solve by Cramer's rule, no allocation."""
    c00 = A[1, 1] * A[2, 2] - A[1, 2] * A[2, 1]
    c01 = A[1, 2] * A[2, 0] - A[1, 0] * A[2, 2]
    c02 = A[1, 0] * A[2, 1] - A[1, 1] * A[2, 0]
    det = A[0, 0] * c00 + A[0, 1] * c01 + A[0, 2] * c02
    x0 = (b0 * c00 + A[0, 1] * (A[1, 2] * b2 - b1 * A[2, 2]) + A[0, 2] * (b1 * A[2, 1] - A[1, 1] * b2)) / det
    x1 = (A[0, 0] * (b1 * A[2, 2] - A[1, 2] * b2) + b0 * c01 + A[0, 2] * (A[1, 0] * b2 - b1 * A[2, 0])) / det
    x2 = (A[0, 0] * (A[1, 1] * b2 - b1 * A[2, 1]) + A[0, 1] * (b1 * A[2, 0] - A[1, 0] * b2) + b0 * c02) / det
    return x0, x1, x2


@nb.njit(cache=True)
def lu_factor(A: Array, piv: NDArray[np.int64]) -> None:
    """In-place LU with partial pivoting of a small dense matrix (no LAPACK call overhead)."""
    n = A.shape[0]
    for k in range(n):
        pk = k
        big = abs(A[k, k])
        for i in range(k + 1, n):
            if abs(A[i, k]) > big:
                big = abs(A[i, k])
                pk = i
        piv[k] = pk
        if pk != k:
            for j in range(n):
                A[k, j], A[pk, j] = A[pk, j], A[k, j]
        inv = 1.0 / A[k, k]
        for i in range(k + 1, n):
            A[i, k] *= inv
            f = A[i, k]
            for j in range(k + 1, n):
                A[i, j] -= f * A[k, j]


@nb.njit(cache=True)
def lu_solve(LU: Array, piv: NDArray[np.int64], b: Array) -> None:
    """Solve with the factors of :func:`lu_factor`, in place in ``b``."""
    n = LU.shape[0]
    for k in range(n):
        pk = piv[k]
        if pk != k:
            b[k], b[pk] = b[pk], b[k]
    for i in range(n):
        acc = b[i]
        for j in range(i):
            acc -= LU[i, j] * b[j]
        b[i] = acc
    for i in range(n - 1, -1, -1):
        acc = b[i]
        for j in range(i + 1, n):
            acc -= LU[i, j] * b[j]
        b[i] = acc / LU[i, i]


@nb.njit(cache=True)
def fast_steps(nsteps: int, h: float, t0: float, y: Array, rp, shapes: Array, bearings: tuple,
               offsets: NDArray[np.int64], rings: tuple, ring_offsets: NDArray[np.int64], ring_phi: tuple,
               ring_gamma: tuple, ring_gamma1: tuple, ring_forces_prev: Array, damaged: NDArray[np.bool_],
               prescribed: bool, torque: float, speed_start: float, speed_end: float, ramp_start: float,
               ramp_time: float, sensor_angles: Array, probe_shapes: Array, records: StepRecords, step0: int,
               jac_every: int, ball_mats: Array, ring_mats: Array,
               ring_piv: NDArray[np.int64]) -> bool:
    """Advance ``y`` in place by ``nsteps`` steps of h from time t0 (module docstring).

    ``ring_forces_prev`` (n_b, m_max) holds the previous step's ring forces (for the slope ΔQ)
    and is updated. ``ball_mats`` (n_b, Z, 3, 3) holds each ball's I − hJ; it is rebuilt when
    the global step index (``step0`` + step) is a multiple of ``jac_every`` and reused in
    between (a stale J changes neither the fixed points nor the chunking invariance).
    ``ring_mats`` (n_b, 2m, 2m) and ``ring_piv`` (n_b, 2m) hold the LU factors of each ring's
    implicit matrix (quasi-static bearings), rebuilt on the same schedule.
    Records every step's start values into ``records`` (:func:`~rotor_rig.engine.recording.record_step`;
    ``probe_shapes``: rows Y(s) of the displacement probes). Returns False (and stops) on a
    non-finite state.
    """
    n_b = len(bearings)
    n = rp.K.shape[0]
    Z = bearings[0].Z
    ns = sensor_angles.size
    m_max = 1
    for b in range(n_b):
        m_max = max(m_max, rings[b].order.size)
    dy = np.empty_like(y)
    contacts = np.empty((n_b, Z, 4, CONTACT_COLS))
    bearing_out = np.empty((n_b, 4))
    sensors = np.empty((n_b, ns, 2))
    ring_forces = np.zeros((n_b, m_max))
    scratch_out = np.empty((4, CONTACT_COLS))
    scratch_Q = np.zeros(m_max)   # ring forces of the Jacobian probes (discarded)
    a0 = np.empty(3)
    work = np.empty(assembly_work_size(n, m_max))
    zbuf = np.empty(2 * m_max)
    jbuf = np.empty((m_max, 2 * m_max))
    shape_buf = np.empty(m_max)
    t = t0
    last = y.size
    for step in range(nsteps):
        assembly_rhs(t, y, rp, shapes, bearings, offsets, rings, ring_offsets, damaged, prescribed, torque,
                     speed_start, speed_end, ramp_start, ramp_time, sensor_angles, dy, contacts, bearing_out, sensors,
                     ring_forces, work)
        record_step(step, y, rp, shapes, bearings, rings, ring_offsets, offsets, probe_shapes, contacts, bearing_out,
                    sensors, torque, records)
        # -- balls: linearly implicit in their own velocities (before anything moves)
        qX, qY, th = y[0:n], y[n:2 * n], y[2 * n]
        vX, vY, om = y[2 * n + 1:3 * n + 1], y[3 * n + 1:4 * n + 1], y[4 * n + 1]
        for b in range(n_b):
            p = bearings[b]
            o = offsets[b]
            npos = 3 * Z + 3
            rx, ry, rvx, rvy = section_kinematics(shapes[b], qX, qY, vX, vY)
            rg = rings[b]
            m = rg.order.size
            ro = ring_offsets[b]
            rq = y[ro:ro + m]
            rqd = y[ro + m:ro + 2 * m]
            dummy_Q = scratch_Q[:m]
            Z_dyn = 0 if p.quasi_static else Z   # the quasi-static bearing has no states
            c0 = o + 3 * Z
            cx = cy = cth = cvx = cvy = cw = 0.0
            if Z_dyn > 0:
                cx, cy, cth = y[c0], y[c0 + 1], y[c0 + 2]
                cvx, cvy, cw = y[c0 + npos], y[c0 + npos + 1], y[c0 + npos + 2]
            c_cage, s_cage, c_ring, s_ring = 1.0, 0.0, 1.0, 0.0
            if Z_dyn > 0 and (step0 + step) % jac_every == 0:   # for the Jacobian probes below
                c_cage, s_cage = math.cos(cth), math.sin(cth)
                c_ring, s_ring = math.cos(p.ring_speed * t), math.sin(p.ring_speed * t)
            for j in range(Z_dyn):
                ix = o + j
                iy = o + Z + j
                ip = o + 2 * Z + j
                vx0, vy0, w0b = y[ix + npos], y[iy + npos], y[ip + npos]
                a0[0] = dy[ix + npos]
                a0[1] = dy[iy + npos]
                a0[2] = dy[ip + npos]
                Jm = ball_mats[b, j]
                if (step0 + step) % jac_every == 0:
                    for kk in range(3):
                        vx, vy, wb = vx0, vy0, w0b
                        if kk == 0:
                            e = 1e-7 * max(abs(vx0), 1e-2)
                            vx += e
                        elif kk == 1:
                            e = 1e-7 * max(abs(vy0), 1e-2)
                            vy += e
                        else:
                            e = 1e-7 * max(abs(w0b), 1.0)
                            wb += e
                        fbx, fby, tqb, _, _, _, _, _, _, _, _ = ball_contacts(
                            p, j, y[ix], y[iy], y[ip], vx, vy, wb, cx, cy, c_cage, s_cage, cvx, cvy, cw, rx, ry,
                            rvx, rvy, th, om, damaged[b], rg.order, rg.coef, c_ring, s_ring, rq, rqd, dummy_Q,
                            scratch_out)
                        Jm[0, kk] = -h * (fbx / p.m_b - a0[0]) / e
                        Jm[1, kk] = -h * (fby / p.m_b - a0[1]) / e
                        Jm[2, kk] = -h * (tqb / p.I_b - a0[2]) / e
                    for kk in range(3):
                        Jm[kk, kk] += 1.0
                d0, d1, d2 = _solve3(Jm, a0[0] * h, a0[1] * h, a0[2] * h)
                y[ix + npos] += d0
                y[iy + npos] += d1
                y[ip + npos] += d2
                y[ix] += h * y[ix + npos]
                y[iy] += h * y[iy + npos]
                y[ip] += h * y[ip + npos]
            for kk in range(3 if Z_dyn > 0 else 0):   # cage: symplectic Euler
                y[c0 + npos + kk] += h * dy[c0 + npos + kk]
                y[c0 + kk] += h * y[c0 + npos + kk]
            if m > 0:   # ring: exact over the step, forces linear in time ([q; q̇] is contiguous)
                Qn = ring_forces[b, :m]
                z = y[ro:ro + 2 * m]
                Phi = ring_phi[b]
                G0 = ring_gamma[b]
                G1 = ring_gamma1[b]
                dz = zbuf[:2 * m]
                if p.quasi_static:
                    # the ball springs act on the ring directly: Q_{n+1} ≈ Q_n + J_z Δz taken
                    # implicitly, (I − Γ1 J_z) Δz = (Φ − I) z + Γ0 Q_n (module docstring, 4b)
                    Mi = ring_mats[b, :2 * m, :2 * m]
                    pv = ring_piv[b, :2 * m]
                    if (step0 + step) % jac_every == 0:
                        Jz = jbuf[:m, :2 * m]
                        quasi_static_ring_jacobian(p, th, rg.order, rg.coef, p.ring_speed * t, contacts[b],
                                                   Jz, shape_buf[:m])
                        for i in range(2 * m):
                            for jj in range(2 * m):
                                acc = 1.0 if i == jj else 0.0
                                for kk in range(m):
                                    acc -= G1[i, kk] * Jz[kk, jj]
                                Mi[i, jj] = acc
                        lu_factor(Mi, pv)
                    for i in range(2 * m):
                        acc = -z[i]
                        for jj in range(2 * m):
                            acc += Phi[i, jj] * z[jj]
                        for jj in range(m):
                            acc += G0[i, jj] * Qn[jj]
                        dz[i] = acc
                    lu_solve(Mi, pv, dz)
                    for i in range(2 * m):
                        z[i] += dz[i]
                else:       # slope of the last step (extrapolated first-order hold)
                    for i in range(2 * m):
                        acc = 0.0
                        for jj in range(2 * m):
                            acc += Phi[i, jj] * z[jj]
                        for jj in range(m):
                            acc += G0[i, jj] * Qn[jj] + G1[i, jj] * (Qn[jj] - ring_forces_prev[b, jj])
                        dz[i] = acc
                    z[:] = dz
                ring_forces_prev[b, :m] = Qn
        # -- rotor: symplectic Euler (spin prescribed or free)
        for i in range(2 * n):
            y[2 * n + 1 + i] += h * dy[2 * n + 1 + i]
        if prescribed:
            w_new, _ = smooth_speed_profile(t0 + (step + 1) * h, speed_start, speed_end, ramp_start, ramp_time)
            y[4 * n + 1] = w_new
        else:
            y[4 * n + 1] += h * dy[4 * n + 1]
        for i in range(2 * n + 1):
            y[i] += h * y[2 * n + 1 + i]
        y[last - 2] += h * dy[last - 2]
        y[last - 1] += h * dy[last - 1]
        t = t0 + (step + 1) * h
        if not np.all(np.isfinite(y)):
            return False
    return True


def system_step_arrays(system: RotorBearingSystem, h: float) -> tuple[tuple, tuple, tuple]:
    """(Φ, Γ0, Γ1) tuples for every ring of ``system`` (see :func:`ring_step_matrices`).

    With quasi-static bearings every ring mode below the step's Nyquist frequency 0.5/h is
    integrated exactly (the implicit ball springs keep them stable); with dynamic balls
    those above 0.2/h follow quasi-statically."""
    cut = 0.5 / h if system.quasi_static else None
    mats = [ring_step_matrices(r, h, cut) for r in system.rings]
    return tuple(m[0] for m in mats), tuple(m[1] for m in mats), tuple(m[2] for m in mats)
