"""v ← W⁻¹ v with the factored blocks of :class:`~rotor_rig.engine.rosenbrock_w2_jacobians.RosenbrockState`
(docs/engine.md §2.2): per bearing the balls' arrowhead through the Schur complement of its
hub (the cage and the outer ring), in velocity form; the parts with J = 0 (rotor, accounting)
are unchanged; the integrated contacts' δ rows (docs/model.md §3.11) by
:func:`apply_contact_rows` once the bodies' velocities are solved."""

from __future__ import annotations

import math

import numba as nb
import numpy as np
from numpy.typing import NDArray

from ..model.contact import (
    CONTACT_INNER,
    CONTACT_OUTER,
    CONTACT_POCKET_PLUS,
    OUT_G,
    OUT_G_CAGE,
    OUT_RATE_T,
)
from ..model.ring import ring_radial_shapes
from ..model.rotor import section_kinematics
from ..model.state_layout import (
    BALL_SPIN,
    BALL_X,
    BALL_Y,
    CAGE_ANGLE,
    CAGE_X,
    CAGE_Y,
    CONTACT_STATE_INNER,
    CONTACT_STATE_OUTER,
    CONTACT_STATE_POCKET,
    ball_position,
    ball_velocity,
    cage_position,
    cage_velocity,
    contact_state,
    ring_coordinate,
    ring_rate,
)
from ..model.system_model import SystemModel
from .rosenbrock_w2_jacobians import GAMMA_RING, RosenbrockState
from .small_solvers import lu_solve

__all__ = ["apply_contact_rows", "apply_w_inverse", "solve_work"]

Array = NDArray[np.float64]

@nb.njit(cache=True, inline="always")
def solve_work(Z: int, m_max: int) -> int:
    """Floats of scratch :func:`apply_w_inverse` needs."""
    return 2 * (3 + m_max) + 3 * Z


@nb.njit(cache=True, inline="always")
def apply_w_inverse(h: float, v: Array, model: SystemModel, st: RosenbrockState, w: Array) -> None:
    """v ← W⁻¹ v, in place, bearing by bearing in velocity form (module docstring of
    :mod:`~rotor_rig.engine.rosenbrock_w2_jacobians`): ρ = r_v + hΓA_q r_q for the balls and the hub,
    t_j = V_jj⁻¹ρ_j, the hub's S_h k_h = ρ_h − Σ_j V_hj t_j, then k_j = t_j − X_j k_h and every
    k_q = r_q + hΓk_v — each ball's coupling to the ring through its vectors (rank ≤ 2).
    ``w``: scratch of ≥ :func:`solve_work` floats."""
    sinv, hg, aq, cage, bv, ring = st.ball_sinv, st.ball_hg, st.ball_aq, st.ball_cage, st.ball_vec, st.ball_ring
    hub_aq, hub_hg, hub_lu, hub_piv = st.hub_aq, st.hub_hg, st.hub_lu, st.hub_piv
    rb = model.ring_blocks
    for b in range(len(model.bearings)):
        p = model.bearings[b]
        if p.quasi_static:
            continue
        Z = p.Z
        o = model.offsets[b]
        m = model.ring_size[b]
        mc = model.race_size[b]
        ro = model.ring_offsets[b]
        nh = 3 + m
        rq_h = w[0:nh]
        rho_h = w[nh:2 * nh]
        tj = w[2 * nh:2 * nh + 3 * Z]
        for k in range(3):
            rq_h[k] = v[cage_position(o, Z, k)]
            rho_h[k] = v[cage_velocity(o, Z, k)]
        for k in range(m):
            rq_h[3 + k] = v[ring_coordinate(ro, k)]
            rho_h[3 + k] = v[ring_rate(ro, m, k)]
        for i in range(3):   # hΓ_hA_q r_q of the hub's own (block-diagonal: the cage, the ring's blocks)
            rho_h[i] += hub_aq[b, i, 0] * rq_h[0] + hub_aq[b, i, 1] * rq_h[1] + hub_aq[b, i, 2] * rq_h[2]
        for g in range(rb.count[b]):
            for i in range(rb.size[b, g]):
                ii = 3 + rb.index[b, g, i]
                acc = 0.0
                for k in range(rb.size[b, g]):
                    kk = 3 + rb.index[b, g, k]
                    acc += hub_aq[b, ii, kk] * rq_h[kk]
                rho_h[ii] += acc
        for j in range(Z):
            q0, q1, q2 = (v[ball_position(o, Z, BALL_X, j)], v[ball_position(o, Z, BALL_Y, j)],
                          v[ball_position(o, Z, BALL_SPIN, j)])
            pq = 0.0   # φ·r_q of the ring
            for k in range(mc):
                pq += ring[b, j, 0, k] * rq_h[3 + k]
            c0, c1, c2 = rq_h[0], rq_h[1], rq_h[2]
            r0 = (v[ball_velocity(o, Z, BALL_X, j)] + aq[b, j, 0, 0] * q0 + aq[b, j, 0, 1] * q1 + aq[b, j, 0, 2] * q2
                  + cage[b, j, 0, 0, 0] * c0 + cage[b, j, 0, 0, 1] * c1 + cage[b, j, 0, 0, 2] * c2
                  + bv[b, j, 0, 0] * pq)
            r1 = (v[ball_velocity(o, Z, BALL_Y, j)] + aq[b, j, 1, 0] * q0 + aq[b, j, 1, 1] * q1 + aq[b, j, 1, 2] * q2
                  + cage[b, j, 0, 1, 0] * c0 + cage[b, j, 0, 1, 1] * c1 + cage[b, j, 0, 1, 2] * c2
                  + bv[b, j, 0, 1] * pq)
            r2 = (v[ball_velocity(o, Z, BALL_SPIN, j)] + aq[b, j, 2, 0] * q0 + aq[b, j, 2, 1] * q1 + aq[b, j, 2, 2] * q2
                  + cage[b, j, 0, 2, 0] * c0 + cage[b, j, 0, 2, 1] * c1 + cage[b, j, 0, 2, 2] * c2
                  + bv[b, j, 0, 2] * pq)
            t0 = sinv[b, j, 0, 0] * r0 + sinv[b, j, 0, 1] * r1 + sinv[b, j, 0, 2] * r2
            t1 = sinv[b, j, 1, 0] * r0 + sinv[b, j, 1, 1] * r1 + sinv[b, j, 1, 2] * r2
            t2 = sinv[b, j, 2, 0] * r0 + sinv[b, j, 2, 1] * r1 + sinv[b, j, 2, 2] * r2
            tj[3 * j] = t0
            tj[3 * j + 1] = t1
            tj[3 * j + 2] = t2
            for i in range(3):   # the cage's rows: + hΓ_hC_q q_j − V_hj t_j
                rho_h[i] += (cage[b, j, 3, i, 0] * q0 + cage[b, j, 3, i, 1] * q1 + cage[b, j, 3, i, 2] * q2
                             - cage[b, j, 2, i, 0] * t0 - cage[b, j, 2, i, 1] * t1 - cage[b, j, 2, i, 2] * t2)
            if m > 0:   # the ring's: M_r⁻¹w (f·q_j − a·t_j − kγ_rh φ·r_q) − M_r⁻¹ψ (b·t_j)
                sw = (bv[b, j, 5, 0] * q0 + bv[b, j, 5, 1] * q1 + bv[b, j, 5, 2] * q2
                      - bv[b, j, 3, 0] * t0 - bv[b, j, 3, 1] * t1 - bv[b, j, 3, 2] * t2 + bv[b, j, 6, 0] * pq)
                sp = bv[b, j, 4, 0] * t0 + bv[b, j, 4, 1] * t1 + bv[b, j, 4, 2] * t2
                for k in range(m):
                    rho_h[3 + k] += ring[b, j, 2, k] * sw - ring[b, j, 3, k] * sp
        lu_solve(hub_lu[b], hub_piv[b], rho_h, nh)   # the hub's rates k_h
        for j in range(Z):
            pk = 0.0   # φ·k and ψ·k of the ring
            sk = 0.0
            for k in range(mc):
                pk += ring[b, j, 0, k] * rho_h[3 + k]
                sk += ring[b, j, 1, k] * rho_h[3 + k]
            kc0, kc1, kc2 = rho_h[0], rho_h[1], rho_h[2]
            k0 = (tj[3 * j] - cage[b, j, 1, 0, 0] * kc0 - cage[b, j, 1, 0, 1] * kc1 - cage[b, j, 1, 0, 2] * kc2
                  - bv[b, j, 1, 0] * pk - bv[b, j, 2, 0] * sk)
            k1 = (tj[3 * j + 1] - cage[b, j, 1, 1, 0] * kc0 - cage[b, j, 1, 1, 1] * kc1 - cage[b, j, 1, 1, 2] * kc2
                  - bv[b, j, 1, 1] * pk - bv[b, j, 2, 1] * sk)
            k2 = (tj[3 * j + 2] - cage[b, j, 1, 2, 0] * kc0 - cage[b, j, 1, 2, 1] * kc1 - cage[b, j, 1, 2, 2] * kc2
                  - bv[b, j, 1, 2] * pk - bv[b, j, 2, 2] * sk)
            v[ball_position(o, Z, BALL_X, j)] += hg[b, j, 0, 0] * k0 + hg[b, j, 0, 1] * k1 + hg[b, j, 0, 2] * k2
            v[ball_position(o, Z, BALL_Y, j)] += hg[b, j, 1, 0] * k0 + hg[b, j, 1, 1] * k1 + hg[b, j, 1, 2] * k2
            v[ball_position(o, Z, BALL_SPIN, j)] += hg[b, j, 2, 0] * k0 + hg[b, j, 2, 1] * k1 + hg[b, j, 2, 2] * k2
            v[ball_velocity(o, Z, BALL_X, j)] = k0
            v[ball_velocity(o, Z, BALL_Y, j)] = k1
            v[ball_velocity(o, Z, BALL_SPIN, j)] = k2
        for k in range(3):
            v[cage_position(o, Z, k)] = rq_h[k] + hub_hg[b, k] * rho_h[k]
            v[cage_velocity(o, Z, k)] = rho_h[k]
        for k in range(m):
            v[ring_coordinate(ro, k)] = rq_h[3 + k] + hub_hg[b, 3 + k] * rho_h[3 + k]
            v[ring_rate(ro, m, k)] = rho_h[3 + k]


@nb.njit(cache=True, inline="always")
def apply_contact_rows(h: float, t: float, v: Array, y: Array, model: SystemModel, st: RosenbrockState,
                       contacts: Array, shape: Array) -> None:
    """The integrated contacts' rows of v ← W⁻¹ v, after :func:`apply_w_inverse` has solved the
    bodies' velocities (docs/model.md §3.11): each contact state's row of J is ∂δ̇/∂q̇ = −G on
    the ball's, the cage's and the ring's velocities (the bodies whose q̇ = v rows J holds, each
    with that body's hΓ — the ball's 3×3 of its rows, ``st.ball_hg``; the rotor's, with J = 0,
    left out), so that W keeps the linear relation δ = δ(q) that the bodies' positions and the
    contact states share — a Rosenbrock step with a J that breaks it drifts δ from the geometry
    by O(h²) per unit time. ``contacts``: the table of the step's first right-hand side (G, the
    same W for both stages), ``y``: the state there; ``shape``: ≥ m_max floats of scratch."""
    hg = st.ball_hg
    for b in range(len(model.bearings)):
        so = model.contact_offsets[b]
        if so < 0:
            continue
        p = model.bearings[b]
        Z = p.Z
        o = model.offsets[b]
        mc = model.race_size[b]
        ro = model.ring_offsets[b]
        m = model.ring_size[b]
        ca, sa = math.cos(p.ring_speed * t), math.sin(p.ring_speed * t)
        gh = st.gamma[0] * h   # the cage's
        ghr = GAMMA_RING * h
        rx, ry, _, _ = section_kinematics(model.section_shapes, b, y)   # the inner ring's centre
        for j in range(Z):
            ux, uy, uw = (v[ball_velocity(o, Z, BALL_X, j)], v[ball_velocity(o, Z, BALL_Y, j)],
                          v[ball_velocity(o, Z, BALL_SPIN, j)])
            vx = hg[b, j, 0, 0] * ux + hg[b, j, 0, 1] * uy + hg[b, j, 0, 2] * uw   # hΓ q̇ of the ball
            vy = hg[b, j, 1, 0] * ux + hg[b, j, 1, 1] * uy + hg[b, j, 1, 2] * uw
            vw = hg[b, j, 2, 0] * ux + hg[b, j, 2, 1] * uy + hg[b, j, 2, 2] * uw
            ci, co, cp = CONTACT_INNER, CONTACT_OUTER, CONTACT_POCKET_PLUS
            si = contact_state(so, Z, CONTACT_STATE_INNER, j)
            v[si] -= (contacts[b, j, ci, OUT_G] * vx + contacts[b, j, ci, OUT_G + 1] * vy
                          + contacts[b, j, ci, OUT_G + 2] * vw)
            rt = contacts[b, j, ci, OUT_RATE_T]
            if rt != 0.0:   # the velocity source's v_D through the ball's tangential velocity
                dx, dyy = y[ball_position(o, Z, BALL_X, j)] - rx, y[ball_position(o, Z, BALL_Y, j)] - ry
                rho = math.sqrt(dx * dx + dyy * dyy)
                v[si] += rt * (-dyy * vx + dx * vy) / rho
            acc = (contacts[b, j, co, OUT_G] * vx + contacts[b, j, co, OUT_G + 1] * vy
                   + contacts[b, j, co, OUT_G + 2] * vw)
            ring = 0.0
            if mc > 0:   # δ_o = … − u_R(θ_c): ∂δ̇_o/∂q̇_k = −φ_k(θ_c)
                bx, by = y[ball_position(o, Z, BALL_X, j)], y[ball_position(o, Z, BALL_Y, j)]
                rho = math.sqrt(bx * bx + by * by)
                nx, ny = bx / rho, by / rho
                ring_radial_shapes(nx * ca + ny * sa, ny * ca - nx * sa, model.ring_order, model.ring_coef, b, mc,
                                   shape)
                for k in range(mc):
                    ring += shape[k] * v[ring_rate(ro, m, k)]
            v[contact_state(so, Z, CONTACT_STATE_OUTER, j)] -= acc + ghr * ring
            # the pocket's e: ė = δ̇ of the + wall
            v[contact_state(so, Z, CONTACT_STATE_POCKET, j)] -= (
                contacts[b, j, cp, OUT_G] * vx + contacts[b, j, cp, OUT_G + 1] * vy + contacts[b, j, cp, OUT_G + 2] * vw
                + gh * (contacts[b, j, cp, OUT_G_CAGE] * v[cage_velocity(o, Z, CAGE_X)]
                        + contacts[b, j, cp, OUT_G_CAGE + 1] * v[cage_velocity(o, Z, CAGE_Y)]
                        + contacts[b, j, cp, OUT_G_CAGE + 2] * v[cage_velocity(o, Z, CAGE_ANGLE)]))
