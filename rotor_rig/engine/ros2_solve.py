"""v ← W⁻¹ v with the factored blocks of :class:`~rotor_rig.engine.ros2_jacobians.RosenbrockState`
(docs/engine.md §2.2): per bearing the balls' arrowhead through the cage's Schur complement,
per ring each order block; the parts with J = 0 (rotor, accounting) are unchanged; the
integrated contacts' δ rows (docs/model.md §3.11) by :func:`apply_contact_rows` once the
bodies' velocities are solved."""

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
from ..model.system_model import SystemModel
from .ros2_jacobians import GAMMA_RING, RosenbrockState

__all__ = ["SOLVE_WORK", "apply_contact_rows", "apply_w_inverse"]

Array = NDArray[np.float64]

# floats of scratch of :func:`apply_w_inverse` for the cage; plus 6 per ball and 4 k_max for a ring block
SOLVE_WORK = 12


@nb.njit(cache=True, inline="always")
def apply_w_inverse(h: float, v: Array, model: SystemModel, st: RosenbrockState, w: Array) -> None:
    """v ← W⁻¹ v, in place, block by block (module docstring). ``w``: scratch of
    ≥ 6 Z + 12 + 4 k_max floats."""
    gh = st.gamma[0] * h   # the cage's rows
    aq, sinv, cq, cv, fb, hg, csinv, ring_inv = (st.ball_aq, st.ball_sinv, st.ball_cq, st.ball_cv, st.ball_fb,
                                                 st.ball_hg, st.cage_sinv, st.ring_inv)
    rb = model.ring_blocks
    for b in range(len(model.bearings)):
        p = model.bearings[b]
        if not p.quasi_static:
            Z = p.Z
            o = model.offsets[b]
            npos = 3 * Z + 3
            ci = o + 3 * Z
            tb = 12          # t_j of ball j at w[tb + 6j:tb + 6j + 6]; the cage's r_c at w[0:6], u_c at w[6:12]
            for k in range(3):
                w[k] = v[ci + k]
                w[3 + k] = v[ci + npos + k]
            for j in range(Z):   # t_j = W_jj⁻¹ r_j (the 3×3 Schur form); r_c −= W_cj t_j
                rq0 = v[o + j]
                rq1 = v[o + Z + j]
                rq2 = v[o + 2 * Z + j]
                r0 = v[o + j + npos] + aq[b, j, 0, 0] * rq0 + aq[b, j, 0, 1] * rq1 + aq[b, j, 0, 2] * rq2
                r1 = v[o + Z + j + npos] + aq[b, j, 1, 0] * rq0 + aq[b, j, 1, 1] * rq1 + aq[b, j, 1, 2] * rq2
                r2 = v[o + 2 * Z + j + npos] + aq[b, j, 2, 0] * rq0 + aq[b, j, 2, 1] * rq1 + aq[b, j, 2, 2] * rq2
                k0 = sinv[b, j, 0, 0] * r0 + sinv[b, j, 0, 1] * r1 + sinv[b, j, 0, 2] * r2
                k1 = sinv[b, j, 1, 0] * r0 + sinv[b, j, 1, 1] * r1 + sinv[b, j, 1, 2] * r2
                k2 = sinv[b, j, 2, 0] * r0 + sinv[b, j, 2, 1] * r1 + sinv[b, j, 2, 2] * r2
                t0 = rq0 + hg[b, j, 0, 0] * k0 + hg[b, j, 0, 1] * k1 + hg[b, j, 0, 2] * k2
                t1 = rq1 + hg[b, j, 1, 0] * k0 + hg[b, j, 1, 1] * k1 + hg[b, j, 1, 2] * k2
                t2 = rq2 + hg[b, j, 2, 0] * k0 + hg[b, j, 2, 1] * k1 + hg[b, j, 2, 2] * k2
                o6 = tb + 6 * j
                w[o6] = t0
                w[o6 + 1] = t1
                w[o6 + 2] = t2
                w[o6 + 3] = k0
                w[o6 + 4] = k1
                w[o6 + 5] = k2
                for rr in range(3):
                    w[3 + rr] += gh * (cq[b, j, rr, 0] * t0 + cq[b, j, rr, 1] * t1 + cq[b, j, rr, 2] * t2
                                       + cv[b, j, rr, 0] * k0 + cv[b, j, rr, 1] * k1 + cv[b, j, rr, 2] * k2)
            for rr in range(6):
                acc = 0.0
                for cc in range(6):
                    acc += csinv[b, rr, cc] * w[cc]
                w[6 + rr] = acc
            for k in range(3):
                v[ci + k] = w[6 + k]
                v[ci + npos + k] = w[9 + k]
            for j in range(Z):   # u_j = t_j − W_jj⁻¹W_jc u_c = t_j + [hΓ F B u_c; F B u_c]
                o6 = tb + 6 * j
                c0 = c1 = c2 = 0.0
                for cc in range(6):
                    c0 += fb[b, j, 0, cc] * w[6 + cc]
                    c1 += fb[b, j, 1, cc] * w[6 + cc]
                    c2 += fb[b, j, 2, cc] * w[6 + cc]
                v[o + j] = w[o6] + hg[b, j, 0, 0] * c0 + hg[b, j, 0, 1] * c1 + hg[b, j, 0, 2] * c2
                v[o + Z + j] = w[o6 + 1] + hg[b, j, 1, 0] * c0 + hg[b, j, 1, 1] * c1 + hg[b, j, 1, 2] * c2
                v[o + 2 * Z + j] = w[o6 + 2] + hg[b, j, 2, 0] * c0 + hg[b, j, 2, 1] * c1 + hg[b, j, 2, 2] * c2
                v[o + j + npos] = w[o6 + 3] + c0
                v[o + Z + j + npos] = w[o6 + 4] + c1
                v[o + 2 * Z + j + npos] = w[o6 + 5] + c2
        m = model.ring_size[b]
        ro = model.ring_offsets[b]
        for g in range(rb.count[b]):
            k = rb.size[b, g]
            for i in range(k):
                w[i] = v[ro + rb.index[b, g, i]]
                w[k + i] = v[ro + m + rb.index[b, g, i]]
            for i in range(2 * k):
                acc = 0.0
                for jj in range(2 * k):
                    acc += ring_inv[b, g, i, jj] * w[jj]
                w[2 * k + i] = acc
            for i in range(k):
                v[ro + rb.index[b, g, i]] = w[2 * k + i]
                v[ro + m + rb.index[b, g, i]] = w[3 * k + i]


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
        npos = 3 * Z + 3
        vc = o + npos + 3 * Z          # the cage's rates in v
        mc = model.race_size[b]
        ro = model.ring_offsets[b]
        m = model.ring_size[b]
        ca, sa = math.cos(p.ring_speed * t), math.sin(p.ring_speed * t)
        gh = st.gamma[0] * h   # the cage's
        ghr = GAMMA_RING * h
        rx, ry, _, _ = section_kinematics(model.section_shapes, b, y)   # the inner ring's centre
        for j in range(Z):
            ux, uy, uw = v[o + npos + j], v[o + npos + Z + j], v[o + npos + 2 * Z + j]
            vx = hg[b, j, 0, 0] * ux + hg[b, j, 0, 1] * uy + hg[b, j, 0, 2] * uw   # hΓ q̇ of the ball
            vy = hg[b, j, 1, 0] * ux + hg[b, j, 1, 1] * uy + hg[b, j, 1, 2] * uw
            vw = hg[b, j, 2, 0] * ux + hg[b, j, 2, 1] * uy + hg[b, j, 2, 2] * uw
            ci, co, cp = CONTACT_INNER, CONTACT_OUTER, CONTACT_POCKET_PLUS
            v[so + j] -= (contacts[b, j, ci, OUT_G] * vx + contacts[b, j, ci, OUT_G + 1] * vy
                          + contacts[b, j, ci, OUT_G + 2] * vw)
            rt = contacts[b, j, ci, OUT_RATE_T]
            if rt != 0.0:   # the velocity source's v_D through the ball's tangential velocity
                dx, dyy = y[o + j] - rx, y[o + Z + j] - ry
                rho = math.sqrt(dx * dx + dyy * dyy)
                v[so + j] += rt * (-dyy * vx + dx * vy) / rho
            acc = (contacts[b, j, co, OUT_G] * vx + contacts[b, j, co, OUT_G + 1] * vy
                   + contacts[b, j, co, OUT_G + 2] * vw)
            ring = 0.0
            if mc > 0:   # δ_o = … − u_R(θ_c): ∂δ̇_o/∂q̇_k = −φ_k(θ_c)
                bx, by = y[o + j], y[o + Z + j]
                rho = math.sqrt(bx * bx + by * by)
                nx, ny = bx / rho, by / rho
                ring_radial_shapes(nx * ca + ny * sa, ny * ca - nx * sa, model.ring_order, model.ring_coef, b, mc,
                                   shape)
                for k in range(mc):
                    ring += shape[k] * v[ro + m + k]
            v[so + Z + j] -= acc + ghr * ring
            # the pocket's e: ė = δ̇ of the + wall
            v[so + 2 * Z + j] -= (contacts[b, j, cp, OUT_G] * vx + contacts[b, j, cp, OUT_G + 1] * vy
                                  + contacts[b, j, cp, OUT_G + 2] * vw
                                  + gh * (contacts[b, j, cp, OUT_G_CAGE] * v[vc]
                                          + contacts[b, j, cp, OUT_G_CAGE + 1] * v[vc + 1]
                                          + contacts[b, j, cp, OUT_G_CAGE + 2] * v[vc + 2]))
