"""The second-order step for dynamic balls: the Rosenbrock-W method rosenbrock_w2 (docs/engine.md §2).

Verwer, Spee, Blom & Hundsdorfer (SIAM J. Sci. Comput. 20, 1999): with W = I − hΓJ for *any*
approximation J of ∂f/∂y (and any Γ),

    W k1 = f(t_n, y_n)
    W k2 = f(t_n + h, y_n + h k1) − 2 k1
    y_{n+1} = y_n + (3/2) h k1 + (1/2) h k2

is second order, needs one factorisation of W and two right-hand sides per step, and is
L-stable for the part J captures. If f(y*) = 0 then k1 = k2 = 0: a fixed point of the model
is a fixed point of the step, so steady slip and drag torque are the model's, not the step's
(docs/model.md §6.1).

J and W: :mod:`~rotor_rig.engine.rosenbrock_w2_jacobians`; the solves: :mod:`~rotor_rig.engine.rosenbrock_w2_solve`.
A contact that stiffens within the step (closing, the damping spike at a pit's corner)
rebuilds W from the stiffer of the two linearisations and redoes the stages
(:func:`rosenbrock_w2_stages`). The step's accelerometer sample is its mean ring acceleration
(:func:`~rotor_rig.engine.step_acceleration.record_step_acceleration`).
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numba as nb
import numpy as np
from numpy.typing import NDArray

from ..model.assembly import assembly_rhs
from ..model.contact import CONTACT_COLS
from ..model.rotor import smooth_speed_profile
from ..model.state_layout import rotor_speed
from ..model.system_model import DriveInputs, RhsOutputs, SystemModel, rhs_outputs
from .impact_substeps import advance_held_balls, impact_work, place_held_balls, select_held
from .recording import StepRecords, record_step
from .rosenbrock_w2_jacobians import (
    RosenbrockState,
    bearing_w,
    build_w,
    held_changed,
    jacobian_work,
    linearisation_jumped,
    merge_linearisation,
)
from .rosenbrock_w2_solve import apply_contact_rows, apply_w_inverse, solve_work
from .step_acceleration import record_step_acceleration

__all__ = ["StepWork", "rosenbrock_w2_steps", "step_work"]

Array = NDArray[np.float64]


class StepWork(NamedTuple):
    """Scratch of one rosenbrock_w2 step (allocated once per chunk by :func:`step_work`)."""
    k1: Array
    y2: Array           # the stage-2 state y_n + h k1
    acc: Array          # the step's mean Δẏ/h
    stage1: RhsOutputs  # f(t_n, y_n) and its outputs (no sensor values: the step records its own)
    stage2: RhsOutputs  # f(t_n + h, y2) — its dy becomes k2
    jac: Array          # W's scratch (:func:`~rotor_rig.engine.rosenbrock_w2_jacobians.jacobian_work`)
    solve: Array        # the solves' scratch
    shape: Array        # a ring's shapes at one contact (m_max)


@nb.njit(cache=True)
def step_work(y: Array, model: SystemModel) -> StepWork:
    m_max = model.ring_order.shape[1]
    Z = model.bearings[0].Z
    n_b = len(model.bearings)
    n = model.rotor.K.shape[0]
    stage1 = rhs_outputs(y.size, n_b, Z, 0, n, m_max, CONTACT_COLS)
    s2 = rhs_outputs(y.size, n_b, Z, 0, n, m_max, CONTACT_COLS)
    # both stages leave out the same held balls and apply the same held forces
    stage2 = RhsOutputs(s2.dy, s2.contacts, s2.bearing_out, s2.sensors, s2.ring_forces, s2.work, stage1.held,
                        stage1.held_forces)
    return StepWork(np.zeros_like(y), np.zeros_like(y), np.zeros_like(y), stage1, stage2,
                    np.zeros(jacobian_work(m_max)), np.zeros(solve_work(Z, m_max)), np.zeros(max(m_max, 1)))


@nb.njit(cache=True, inline="always")
def rosenbrock_w2_stages(hs: float, t: float, y: Array, model: SystemModel, d: DriveInputs, st: RosenbrockState,
                w: StepWork) -> None:
    """k1 = W⁻¹ f1, y2 = y + hs k1, f(t + hs, y2) into ``w.stage2``; when a contact stiffens
    within the step (closing, a pit edge's damping) W is rebuilt from the stiffer of the two
    linearisations and the stages redone (W only changes: still rosenbrock_w2)."""
    last = y.size
    k1 = w.k1
    y2 = w.y2
    f1 = w.stage1.dy
    for attempt in range(3):
        for i in range(last):
            k1[i] = f1[i]
        apply_w_inverse(hs, k1, model, st, w.solve)
        apply_contact_rows(hs, t, k1, y, model, st, w.stage1.contacts, w.shape)
        for i in range(last):
            y2[i] = y[i] + hs * k1[i]
        assembly_rhs(t + hs, y2, model, d, w.stage2)
        if attempt == 2 or not linearisation_jumped(hs, st.jac_table, w.stage2.contacts, model, st.jac_held):
            break
        merge_linearisation(st.jac_table, w.stage2.contacts)
        bearing_w(t, hs, y, st.jac_table, model, st, w.jac)
        st.builds[1] += 1.0


@nb.njit(cache=True, inline="always")
def rosenbrock_w2_finish(hs: float, t: float, y: Array, model: SystemModel, d: DriveInputs, st: RosenbrockState,
                w: StepWork) -> None:
    """k2 = W⁻¹(f2 − 2k1), y ← y + hs(3/2 k1 + 1/2 k2), w.acc ← 3/2 k1 + 1/2 k2 (the step's
    mean Δẏ/h); a prescribed spin is set to its profile at t + hs."""
    last = y.size
    k1 = w.k1
    k2 = w.stage2.dy
    acc = w.acc
    for i in range(last):
        k2[i] -= 2.0 * k1[i]
    apply_w_inverse(hs, k2, model, st, w.solve)
    apply_contact_rows(hs, t, k2, y, model, st, w.stage1.contacts, w.shape)
    for i in range(last):
        inc = 1.5 * k1[i] + 0.5 * k2[i]
        y[i] += hs * inc
        acc[i] = inc
    if d.prescribed:   # the spin follows its profile exactly
        n = model.rotor.K.shape[0]
        w_new, _ = smooth_speed_profile(t + hs, d.speed_start, d.speed_end, d.ramp_start, d.ramp_time)
        y[rotor_speed(n)] = w_new


@nb.njit(cache=True)
def rosenbrock_w2_steps(nsteps: int, h: float, t0: float, y: Array, model: SystemModel, inputs: DriveInputs,
                        st: RosenbrockState, rec: StepRecords, step0: int, jac_every: int, substeps: int,
                        margin: float) -> bool:
    """Advance ``y`` in place by ``nsteps`` rosenbrock_w2 steps of h from t0 (module docstring);
    records every step's start values into ``rec`` (:func:`~rotor_rig.engine.recording.record_step`,
    :func:`~rotor_rig.engine.step_acceleration.record_step_acceleration`). W is refactored when
    the global step index ``step0`` + step is a multiple of ``jac_every`` (or was last built
    for another step size, or for other held balls). With ``substeps`` > 1 the balls at a
    defect (within ``margin`` seconds of its edges) are advanced in that many sub-steps apart
    from the rest (:mod:`~rotor_rig.engine.impact_substeps`, docs/engine.md §2.7). Returns
    False (and stops) on a non-finite state."""
    w = step_work(y, model)
    iw = impact_work(y, model)
    d = inputs
    last = y.size
    held = w.stage1.held
    rate = st.rate
    for step in range(nsteps):
        t = t0 + step * h
        any_held = substeps > 1 and select_held(h, y, model, d, margin, held)
        if any_held:
            if st.rate_known[0] == 0.0:   # a new run: the prediction's rate from f(t, y) with every ball
                full = rhs_outputs(last, held.shape[0], held.shape[1], 0, model.rotor.K.shape[0],
                                   model.ring_order.shape[1], CONTACT_COLS)
                assembly_rhs(t, y, model, d, full)
                for i in range(last):
                    rate[i] = full.dy[i]
            advance_held_balls(h, substeps, t, y, model, d, rate, held, w.stage1, iw, st.gamma[1])
        assembly_rhs(t, y, model, d, w.stage1)
        record_step(step, y, model, w.stage1, d.torque, rec)
        if (step0 + step) % jac_every == 0 or st.jac_h[0] != h or held_changed(st, held):
            build_w(h, t, y, w.stage1.contacts, model, st, w.jac, held)
        rosenbrock_w2_stages(h, t, y, model, d, st, w)
        rosenbrock_w2_finish(h, t, y, model, d, st, w)
        if any_held:
            place_held_balls(h, y, model, held, iw, w.acc)
        record_step_acceleration(step, t, w.acc, model, rec)
        for i in range(last):
            rate[i] = w.acc[i]
        st.rate_known[0] = 1.0
        for i in range(last):
            if not math.isfinite(y[i]):
                return False
    return True
