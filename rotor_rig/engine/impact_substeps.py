"""Impact sub-steps: the balls at a defect advanced in m steps of h/m inside one rosenbrock_w2 step, the
rest of the rig in one (docs/engine.md §2.6).

The spall is a few millimetres of the race: most of the time one ball of the damaged bearing
is in it, and only that ball's contacts open and strike the far edge — the 20–40 kHz Hertz
transients that a step of several µs damps away. Each step:

1. **Which balls.** A ball is *held* (advanced apart) while its contact with the defect is
   within the defect's half-width plus a margin — the distance it passes in
   ``simulation.impact_margin`` seconds and two steps — of the defect's centre
   (:func:`select_held`): the inner-race pit turning with the shaft, the outer-race pit, the
   ball defect at either race.
2. **The held ball alone, m sub-steps of rosenbrock_w2** (:func:`advance_held_balls`) over its own
   (x, y, φ; ẋ, ẏ, φ̇), its W from its own four contacts (rebuilt every sub-step, and again
   when a contact stiffens within it), everything it touches — inner ring, outer ring, cage —
   moving along the prediction q(τ) = q + τq̇ + ½τ²ā, q̇(τ) = q̇ + τā with ā the previous
   step's mean acceleration Δq̇/h (which carries that ball's own forces).
3. **Its forces, handed over exactly.** A rosenbrock_w2 step advances the ball's velocity by
   (h/2)[(f₁ + γhJk₁) + (f₂ + γhJk₂)]: the trapezoid of each stage's force plus its implicit
   part. Each contact's share of that — its N and F_t at the stage plus dN = k dδ + c dδ̇ and
   dF_t = −μ dN − μ′N ds over the implicit increment γh k — is reacted on the body it touches
   through that body's directions of the contact (:data:`~rotor_rig.model.contact.OUT_G`,
   ``OUT_T``, ``OUT_G_CAGE``, ``OUT_T_CAGE``, ``OUT_G_SPIN``, the ring's shapes), so that the
   impulse the inner ring and the cage receive over the step is minus the ball's momentum
   change through those contacts, to round-off. Their sum over the sub-steps divided by h
   is the held force the global step applies to the rest
   (:attr:`~rotor_rig.model.system_model.RhsOutputs.held_forces`), with the dissipation and
   input power of the ball's contacts (trapezoid per sub-step) into the power accounts.
4. **The rest, one rosenbrock_w2 step**, with the held balls out of its J and its right-hand sides
   (:func:`~rotor_rig.model.bearing.bearing_dynamics`); the held balls then take their
   sub-stepped end states (:func:`place_held_balls`).

A W-method keeps order 2 with any J, so each part is second order; what the splitting adds is
the held ball's coupling error: the bodies it touches follow the prediction, not their own
path, within the step (O(h³) per step in their positions).
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numba as nb
import numpy as np
from numpy.typing import NDArray

from ..model.bearing import bearing_dynamics
from ..model.contact import (
    CONTACT_COLS,
    CONTACT_INNER,
    CONTACT_OUTER,
    OUT_DAMPING,
    OUT_G,
    OUT_G_CAGE,
    OUT_G_SPIN,
    OUT_MU,
    OUT_MU_SLOPE,
    OUT_STIFFNESS,
    OUT_T,
    OUT_T_CAGE,
)
from ..model.rotor import section_kinematics
from ..model.state_layout import (
    BALL_SPIN,
    BALL_X,
    BALL_Y,
    ball_position,
    ball_velocity,
    cage_position,
    cage_velocity,
    ring_coordinate,
    ring_rate,
    rotor_angle,
    rotor_rate_of,
    rotor_speed,
)
from ..model.surface_defects import FAULT_WIDTH, defect_coordinate, defect_kinematics
from ..model.system_model import (
    HELD_CAGE_TORQUE,
    HELD_CAGE_X,
    HELD_CAGE_Y,
    HELD_DISS,
    HELD_FX,
    HELD_FY,
    HELD_POWER,
    HELD_RING,
    HELD_TORQUE,
    DriveInputs,
    RhsOutputs,
    SystemModel,
)
from .rosenbrock_w2_jacobians import ball_block, ball_linearisation_jumped, merge_ball_linearisation
from .small_solvers import inverse3

__all__ = ["ImpactWork", "advance_held_balls", "impact_work", "place_held_balls", "select_held"]

Array = NDArray[np.float64]

class ImpactWork(NamedTuple):
    """Scratch of the impact sub-steps (allocated once per chunk by :func:`impact_work`)."""
    y: Array          # the state a held ball's contacts read: the rest predicted, the ball's own sub-step state
    table: Array      # (n_b, Z, 4, CONTACT_COLS) a sub-step's first-stage rows: its W's linearisation
    table2: Array     # its second-stage rows
    ring_forces: Array  # (n_b, m_max) one ball's reactions on its ring
    shapes: Array     # (2 m_max) the ring's shapes at the outer contact of an evaluation
    shapes_w: Array   # (2 m_max) those of the evaluation W was built from
    react: Array      # (2, HELD_RING + m_max) the reactions of each stage (base + implicit part)
    jac: Array        # the ball's W: A_q, S⁻¹, its 6×6 blocks, directions and inverse inertias (108 floats)
    ends: Array       # (n_b, Z, 6) each held ball's (x, y, φ, ẋ, ẏ, φ̇) at the end of the step
    starts: Array     # (n_b, Z, 6) the same at its start
    vec: Array        # (6, 6) the sub-step's vectors: u, f1, f2, k1, k2, r
    dy: Array         # an evaluation's rates (its ball's rows read)
    none_held: NDArray[np.bool_]  # (n_b, Z) all False: an evaluation leaves no ball out


@nb.njit(cache=True)
def impact_work(y: Array, model: SystemModel) -> ImpactWork:
    n_b = len(model.bearings)
    Z = model.bearings[0].Z
    m_max = model.ring_order.shape[1]
    m = max(m_max, 1)
    return ImpactWork(np.zeros_like(y), np.zeros((n_b, Z, 4, CONTACT_COLS)), np.zeros((n_b, Z, 4, CONTACT_COLS)),
                      np.zeros((n_b, m)), np.zeros(2 * m), np.zeros(2 * m), np.zeros((2, HELD_RING + m)),
                      np.zeros(108), np.zeros((n_b, Z, 6)), np.zeros((n_b, Z, 6)), np.zeros((6, 6)), np.zeros_like(y),
                      np.zeros((n_b, Z), dtype=np.bool_))


@nb.njit(cache=True, inline="always")
def _within(x: float, speed: float, half: float, margin: float) -> bool:
    return abs(x) < half + speed * margin


@nb.njit(cache=True)
def select_held(h: float, y: Array, model: SystemModel, d: DriveInputs, margin_time: float,
                held: NDArray[np.bool_]) -> bool:
    """Mark in ``held`` the balls whose contact with their bearing's defect is within the
    defect's half-width plus the distance the contact point passes in ``margin_time`` + 2h of
    its centre (module docstring, step 1); the rest False. Returns True if any is held."""
    n = model.rotor.K.shape[0]
    th, om = y[rotor_angle(n)], y[rotor_speed(n)]
    margin = margin_time + 2.0 * h
    faults = model.faults
    any_held = False
    for b in range(len(model.bearings)):
        p = model.bearings[b]
        Z = p.Z
        for j in range(Z):
            held[b, j] = False
        n_faults = model.fault_count[b]
        if p.quasi_static or not d.damaged[b] or n_faults == 0:
            continue
        o = model.offsets[b]
        rx, ry, rvx, rvy = section_kinematics(model.section_shapes, b, y)
        for j in range(Z):
            bx, by, bphi = (y[ball_position(o, Z, BALL_X, j)], y[ball_position(o, Z, BALL_Y, j)],
                            y[ball_position(o, Z, BALL_SPIN, j)])
            bvx, bvy, bw = (y[ball_velocity(o, Z, BALL_X, j)], y[ball_velocity(o, Z, BALL_Y, j)],
                            y[ball_velocity(o, Z, BALL_SPIN, j)])
            dx, dyr = bx - rx, by - ry
            ad_i = (dx * (bvy - rvy) - dyr * (bvx - rvx)) / (dx * dx + dyr * dyr)   # α̇ about the inner ring
            ad_o = (bx * bvy - by * bvx) / (bx * bx + by * by)                      # α̇ about the outer ring
            near = False
            for k in range(n_faults):   # each row at the inner contact (about the ring) and the outer
                half = 0.5 * faults[b, k, FAULT_WIDTH]
                for outer in (False, True):
                    on, arm, _, body, rate, offset = defect_kinematics(faults, b, k, j, outer, p, th, bphi,
                                                                       ad_o if outer else ad_i, om, bw)
                    if on:
                        alpha = math.atan2(by, bx) if outer else math.atan2(dyr, dx)
                        near = near or _within(defect_coordinate(faults, b, k, alpha, arm, body, offset),
                                               arm * abs(rate), half, margin)
            if near:
                held[b, j] = True
                any_held = True
    return any_held


@nb.njit(cache=True, inline="always")
def _predict(tau: float, y: Array, rate: Array, model: SystemModel, b: int, ys: Array) -> None:
    """``ys`` ← the rotor, bearing ``b``'s cage and ring ``b`` at t + τ along the prediction
    q + τq̇ + ½τ²ā, q̇ + τā (ā: ``rate``'s acceleration rows)."""
    n = model.rotor.K.shape[0]
    tt = 0.5 * tau * tau
    for i in range(rotor_angle(n) + 1):   # the rotor's positions (modal, spin angle) and rates
        iv = rotor_rate_of(n, i)
        ys[i] = y[i] + tau * y[iv] + tt * rate[iv]
        ys[iv] = y[iv] + tau * rate[iv]
    p = model.bearings[b]
    o = model.offsets[b]
    for k in range(3):
        i = cage_position(o, p.Z, k)
        iv = cage_velocity(o, p.Z, k)
        ys[i] = y[i] + tau * y[iv] + tt * rate[iv]
        ys[iv] = y[iv] + tau * rate[iv]
    ro = model.ring_offsets[b]
    m = model.ring_size[b]
    for k in range(m):
        i = ring_coordinate(ro, k)
        iv = ring_rate(ro, m, k)
        ys[i] = y[i] + tau * y[iv] + tt * rate[iv]
        ys[iv] = y[iv] + tau * rate[iv]


@nb.njit(cache=True, inline="always")
def _set_ball(ys: Array, o: int, Z: int, j: int, u: Array) -> None:
    for k in range(3):
        ys[ball_position(o, Z, k, j)] = u[k]
        ys[ball_velocity(o, Z, k, j)] = u[3 + k]


@nb.njit(cache=True, inline="always")
def _evaluate(model: SystemModel, b: int, j: int, t: float, ys: Array, damaged: bool, iw: ImpactWork, table: Array,
              f: Array, s: int) -> tuple[float, float]:
    """Ball ``j``'s four contacts at (t, ``ys``) (:func:`~rotor_rig.model.bearing.bearing_dynamics`
    over that ball alone, without the cage's own forces): its rate (ẋ, ẏ, φ̇, ẍ, ÿ, φ̈) into
    ``f``, the reactions on the bodies it touches into row ``s`` of ``iw.react`` (columns
    ``HELD_*``, its ring's generalized forces from ``HELD_RING``), its rows into ``table``, the
    ring's shapes at its outer contact into ``iw.shapes``. Returns (dissipated, input power)."""
    p = model.bearings[b]
    o = model.offsets[b]
    Z = p.Z
    n = model.rotor.K.shape[0]
    mc = model.race_size[b]
    rf, react, dy = iw.ring_forces, iw.react, iw.dy
    for k in range(mc):
        rf[b, k] = 0.0
    rx, ry, rvx, rvy = section_kinematics(model.section_shapes, b, ys)
    f_irx, f_iry, tq_rotor, diss, p_in, fcx, fcy, tq_c = bearing_dynamics(
        model, b, t, ys, rx, ry, rvx, rvy, ys[rotor_angle(n)], ys[rotor_speed(n)], damaged, j, j + 1, False,
        iw.none_held, iw.react, dy, table, rf, iw.shapes)
    for k in range(3):
        f[k] = ys[ball_velocity(o, Z, k, j)]
        f[3 + k] = dy[ball_velocity(o, Z, k, j)]
    react[s, HELD_FX] = f_irx
    react[s, HELD_FY] = f_iry
    react[s, HELD_TORQUE] = tq_rotor
    react[s, HELD_CAGE_X] = fcx
    react[s, HELD_CAGE_Y] = fcy
    react[s, HELD_CAGE_TORQUE] = tq_c
    for k in range(mc):
        react[s, HELD_RING + k] = rf[b, k]
    return diss, p_in


@nb.njit(cache=True, inline="always")
def _implicit_part(gh: float, k: Array, w_table: Array, b: int, j: int, r_i: float, shapes_w: Array, mc: int,
                   react: Array, s: int) -> None:
    """Add to row ``s`` of ``react`` the reactions of each contact's share of the implicit part
    γhJk of the ball's stage (``k``: its (q, q̇) stage vector; the rows of ``w_table`` that J was
    built from): dN = k dδ + c dδ̇, dF_t = −μ dN − μ′N ds with dδ = −G·γh k_q, dδ̇ = −G·γh k_v,
    ds = T·γh k_v (module docstring, step 3)."""
    dq0, dq1, dq2 = gh * k[0], gh * k[1], gh * k[2]
    dv0, dv1, dv2 = gh * k[3], gh * k[4], gh * k[5]
    for c in range(4):
        g0, g1, g2 = w_table[b, j, c, OUT_G], w_table[b, j, c, OUT_G + 1], w_table[b, j, c, OUT_G + 2]
        t0, t1, t2 = w_table[b, j, c, OUT_T], w_table[b, j, c, OUT_T + 1], w_table[b, j, c, OUT_T + 2]
        dn = -(w_table[b, j, c, OUT_STIFFNESS] * (g0 * dq0 + g1 * dq1 + g2 * dq2)
               + w_table[b, j, c, OUT_DAMPING] * (g0 * dv0 + g1 * dv1 + g2 * dv2))
        df = -w_table[b, j, c, OUT_MU] * dn - w_table[b, j, c, OUT_MU_SLOPE] * (t0 * dv0 + t1 * dv1 + t2 * dv2)
        if c == CONTACT_INNER:   # the inner ring gets −(N G + F_t T) in x, y; the spin N G_spin − r_i F_t
            react[s, HELD_FX] -= g0 * dn + t0 * df
            react[s, HELD_FY] -= g1 * dn + t1 * df
            react[s, HELD_TORQUE] += w_table[b, j, c, OUT_G_SPIN] * dn - r_i * df
        elif c == CONTACT_OUTER:   # the ring's coordinates: N along the radial shape, −F_t the circumferential
            for kk in range(mc):
                react[s, HELD_RING + kk] += shapes_w[2 * kk] * dn - shapes_w[2 * kk + 1] * df
        else:   # a pocket wall: the cage's directions
            react[s, HELD_CAGE_X] += w_table[b, j, c, OUT_G_CAGE] * dn + w_table[b, j, c, OUT_T_CAGE] * df
            react[s, HELD_CAGE_Y] += w_table[b, j, c, OUT_G_CAGE + 1] * dn + w_table[b, j, c, OUT_T_CAGE + 1] * df
            react[s, HELD_CAGE_TORQUE] += (w_table[b, j, c, OUT_G_CAGE + 2] * dn
                                           + w_table[b, j, c, OUT_T_CAGE + 2] * df)


@nb.njit(cache=True, inline="always")
def _ball_w(gh: float, w_table: Array, model: SystemModel, b: int, j: int, jac: Array) -> None:
    """The ball's W = I − γhJ over its own (q, q̇) from the rows J is built from (the cage,
    rings and rotor held): J's q-block A_q into ``jac[0:9]``, the Schur form
    S⁻¹ = (I − γh A_v − γ²h² A_q)⁻¹ into ``jac[9:18]`` (``jac``: 108 floats)."""
    p = model.bearings[b]
    Jq = jac[18:54].reshape((6, 6))
    Jv = jac[54:90].reshape((6, 6))
    inv_inert = jac[102:108]
    inv_inert[0] = inv_inert[1] = 1.0 / p.m_b
    inv_inert[2] = 1.0 / p.I_b
    inv_inert[3] = inv_inert[4] = 1.0 / p.m_c
    inv_inert[5] = 1.0 / p.I_c
    ball_block(w_table, b, j, inv_inert, Jq, Jv, jac[90:96], jac[96:102])
    for i in range(3):
        for jj in range(3):
            jac[3 * i + jj] = Jq[i, jj]
    g2 = gh * gh
    s00, s01, s02, s10, s11, s12, s20, s21, s22 = inverse3(
        1.0 - gh * Jv[0, 0] - g2 * Jq[0, 0], -gh * Jv[0, 1] - g2 * Jq[0, 1], -gh * Jv[0, 2] - g2 * Jq[0, 2],
        -gh * Jv[1, 0] - g2 * Jq[1, 0], 1.0 - gh * Jv[1, 1] - g2 * Jq[1, 1], -gh * Jv[1, 2] - g2 * Jq[1, 2],
        -gh * Jv[2, 0] - g2 * Jq[2, 0], -gh * Jv[2, 1] - g2 * Jq[2, 1], 1.0 - gh * Jv[2, 2] - g2 * Jq[2, 2])
    jac[9], jac[10], jac[11], jac[12], jac[13], jac[14] = s00, s01, s02, s10, s11, s12
    jac[15], jac[16], jac[17] = s20, s21, s22


@nb.njit(cache=True, inline="always")
def _solve_ball(gh: float, jac: Array, r: Array, k: Array) -> None:
    """k ← W⁻¹ r for the ball's W (:func:`_ball_w`): k_v = S⁻¹(r_v + γh A_q r_q), k_q = r_q + γh k_v."""
    r0 = r[3] + gh * (jac[0] * r[0] + jac[1] * r[1] + jac[2] * r[2])
    r1 = r[4] + gh * (jac[3] * r[0] + jac[4] * r[1] + jac[5] * r[2])
    r2 = r[5] + gh * (jac[6] * r[0] + jac[7] * r[1] + jac[8] * r[2])
    k[3] = jac[9] * r0 + jac[10] * r1 + jac[11] * r2
    k[4] = jac[12] * r0 + jac[13] * r1 + jac[14] * r2
    k[5] = jac[15] * r0 + jac[16] * r1 + jac[17] * r2
    k[0] = r[0] + gh * k[3]
    k[1] = r[1] + gh * k[4]
    k[2] = r[2] + gh * k[5]


@nb.njit(cache=True)
def advance_held_balls(h: float, m: int, t: float, y: Array, model: SystemModel, d: DriveInputs, rate: Array,
                       held: NDArray[np.bool_], stage1: RhsOutputs, iw: ImpactWork, gamma: float) -> None:
    """Advance each ``held`` ball m rosenbrock_w2 sub-steps of h/m over [t, t + h] (module docstring,
    steps 2–3), the bodies it touches along the prediction from ``y`` with the mean rate
    ``rate``: its end state into ``iw.ends`` (its start into ``iw.starts``), its contact rows
    at t into ``stage1.contacts``, and per bearing the mean force the held balls exert on the
    rest over the step, with their dissipated and input power, into ``stage1.held_forces``."""
    hs = h / m
    gh = gamma * hs
    ys, table, table2, shapes, shapes_w, react, jac, vec = (iw.y, iw.table, iw.table2, iw.shapes, iw.shapes_w,
                                                            iw.react, iw.jac, iw.vec)
    ends, starts = iw.ends, iw.starts
    hf = stage1.held_forces
    contacts = stage1.contacts
    u, f1, f2, k1, k2, r = vec[0], vec[1], vec[2], vec[3], vec[4], vec[5]
    for i in range(y.size):
        ys[i] = y[i]
    for b in range(len(model.bearings)):
        p = model.bearings[b]
        Z = p.Z
        o = model.offsets[b]
        mc = model.race_size[b]
        any_held = False
        for j in range(Z):
            any_held = any_held or held[b, j]
        if not any_held:
            continue
        for c in range(hf.shape[1]):
            hf[b, c] = 0.0
        for j in range(Z):
            if not held[b, j]:
                continue
            for k in range(3):
                u[k] = y[ball_position(o, Z, k, j)]
                u[3 + k] = y[ball_velocity(o, Z, k, j)]
                starts[b, j, k] = u[k]
                starts[b, j, 3 + k] = u[3 + k]
            for s in range(m):
                tau = s * hs
                _predict(tau, y, rate, model, b, ys)
                _set_ball(ys, o, Z, j, u)
                d1, p1 = _evaluate(model, b, j, t + tau, ys, d.damaged[b], iw, table, f1, 0)
                if s == 0:   # the step's record of this ball's contacts at t
                    for c in range(4):
                        for col in range(table.shape[3]):
                            contacts[b, j, c, col] = table[b, j, c, col]
                for i in range(shapes.size):
                    shapes_w[i] = shapes[i]
                _ball_w(gh, table, model, b, j, jac)
                for attempt in range(3):
                    _solve_ball(gh, jac, f1, k1)
                    for i in range(6):
                        r[i] = u[i] + hs * k1[i]
                    _predict(tau + hs, y, rate, model, b, ys)
                    _set_ball(ys, o, Z, j, r)
                    d2, p2 = _evaluate(model, b, j, t + tau + hs, ys, d.damaged[b], iw, table2, f2, 1)
                    if attempt == 2 or not ball_linearisation_jumped(hs, p.m_b, table, table2, b, j):
                        break
                    merge_ball_linearisation(table, table2, b, j)   # the stiffer of the two, W rebuilt
                    _ball_w(gh, table, model, b, j, jac)
                for i in range(6):
                    r[i] = f2[i] - 2.0 * k1[i]
                _solve_ball(gh, jac, r, k2)
                _implicit_part(gh, k1, table, b, j, p.r_i, shapes_w, mc, react, 0)
                _implicit_part(gh, k2, table, b, j, p.r_i, shapes_w, mc, react, 1)
                for i in range(6):
                    u[i] += hs * (1.5 * k1[i] + 0.5 * k2[i])
                for c in range(HELD_RING + mc):
                    if c != HELD_DISS and c != HELD_POWER:
                        hf[b, c] += 0.5 * hs * (react[0, c] + react[1, c])
                hf[b, HELD_DISS] += 0.5 * hs * (d1 + d2)
                hf[b, HELD_POWER] += 0.5 * hs * (p1 + p2)
            for k in range(6):
                ends[b, j, k] = u[k]
        for c in range(hf.shape[1]):
            hf[b, c] /= h


@nb.njit(cache=True)
def place_held_balls(h: float, y: Array, model: SystemModel, held: NDArray[np.bool_], iw: ImpactWork,
                     acc: Array) -> None:
    """Each ``held`` ball's rows of ``y`` ← its sub-stepped end state, of ``acc`` (the step's
    mean rate) ← its (end − start)/h (module docstring, step 4)."""
    for b in range(len(model.bearings)):
        Z = model.bearings[b].Z
        o = model.offsets[b]
        for j in range(Z):
            if not held[b, j]:
                continue
            for k in range(3):
                i = ball_position(o, Z, k, j)
                iv = ball_velocity(o, Z, k, j)
                y[i] = iw.ends[b, j, k]
                y[iv] = iw.ends[b, j, 3 + k]
                acc[i] = (iw.ends[b, j, k] - iw.starts[b, j, k]) / h
                acc[iv] = (iw.ends[b, j, 3 + k] - iw.starts[b, j, 3 + k]) / h
