"""What every integrator step records: the raw streams before anti-aliasing (docs/engine.md §4).

One helper, :func:`record_step`, shared by both integrators, writes one row of each stream
from the state at the start of the step and the outputs of its first right-hand side.
"""

from __future__ import annotations

from typing import NamedTuple

import numba as nb
import numpy as np
from numpy.typing import NDArray

from ..model.contact import (
    CONTACT_INNER,
    CONTACT_OUTER,
    CONTACT_POCKET_PLUS,
    OUT_DRIFT,
    OUT_FRICTION,
    OUT_G_CAGE,
    OUT_MU_SLOPE,
    OUT_NORMAL,
    OUT_SLIP,
    OUT_SOURCE,
    OUT_T_CAGE,
)
from ..model.rotor import section_kinematics
from ..model.state_layout import (
    CAGE_ANGLE,
    CAGE_X,
    CAGE_Y,
    cage_position,
    cage_velocity,
    ring_coordinate,
    rotor_angle,
    rotor_speed,
)
from ..model.system_model import RhsOutputs, SystemModel
from .streams import (
    ACC_N_PER_SENSOR,
    ACC_RADIAL,
    ACC_TANGENTIAL,
    INT_CAGE_X,
    INT_CAGE_Y,
    INT_DAMAGE_POWER,
    INT_FORCE_X,
    INT_FORCE_Y,
    INT_GUIDANCE_TORQUE,
    INT_INNER_DRIFT,
    INT_INNER_LOAD,
    INT_INNER_TRACTION,
    INT_MAX_SLIP,
    INT_N_PER_BEARING,
    INT_POCKET_TORQUE,
    INT_SLIDING,
    SPEED_ANGLE,
    SPEED_CAGE_ANGLE,
    SPEED_CAGE_SPEED,
    SPEED_N_FIXED,
    SPEED_N_PER_BEARING,
    SPEED_SPEED,
    SPEED_TORQUE,
)

__all__ = ["StepRecords", "record_step"]

Array = NDArray[np.float64]


class StepRecords(NamedTuple):
    """Per-step rows of the raw streams (nsteps rows each), columns as
    :func:`~rotor_rig.engine.streams.stream_layout` names them."""
    acc: Array        # accelerometer: per bearing, per sensor, radial and circumferential (m/s²)
    disp: Array       # displacement: x, y of each probe section (m)
    speed: Array      # speed: rotor θ, θ̇, applied torque, then θ_c, θ̇_c per cage
    internals: Array  # internals: per bearing F_x, F_y on the shaft, cage centre, largest race slip; ring q


@nb.njit(cache=True)
def record_step(step: int, y: Array, model: SystemModel, out: RhsOutputs, torque: float, rec: StepRecords) -> None:
    """Row ``step`` of every stream from state ``y`` and the outputs ``out`` of f(t, y) (the
    accelerometer row from ``out.sensors`` when the right-hand side computed them). A
    quasi-static bearing records its kinematic cage (θ_c = ξθ) and the inner ring's centre as
    the cage's."""
    n = model.rotor.K.shape[0]
    n_b = len(model.bearings)
    ns = out.sensors.shape[1]
    contacts = out.contacts
    k = 0
    for b in range(n_b):
        for s in range(ns):
            rec.acc[step, k + ACC_RADIAL] = out.sensors[b, s, 0]
            rec.acc[step, k + ACC_TANGENTIAL] = out.sensors[b, s, 1]
            k += ACC_N_PER_SENSOR
    for pi in range(model.probe_shapes.shape[0]):
        px = 0.0
        py = 0.0
        for i in range(n):
            px += model.probe_shapes[pi, i] * y[i]
            py += model.probe_shapes[pi, i] * y[n + i]
        rec.disp[step, 2 * pi] = px
        rec.disp[step, 2 * pi + 1] = py
    th = y[rotor_angle(n)]
    om = y[rotor_speed(n)]
    rec.speed[step, SPEED_ANGLE] = th
    rec.speed[step, SPEED_SPEED] = om
    rec.speed[step, SPEED_TORQUE] = torque
    ring_int = INT_N_PER_BEARING * n_b
    for b in range(n_b):
        p = model.bearings[b]
        sp = SPEED_N_FIXED + SPEED_N_PER_BEARING * b
        ib = INT_N_PER_BEARING * b
        pocket = traction = sliding = source = drift = 0.0
        if p.quasi_static:
            cx, cy, _, _ = section_kinematics(model.section_shapes, b, y)   # the inner ring's centre
            rec.speed[step, sp + SPEED_CAGE_ANGLE] = p.cage_ratio * th
            rec.speed[step, sp + SPEED_CAGE_SPEED] = p.cage_ratio * om
            guide = p.c_r * (1.0 - p.cage_ratio) * om
        else:
            o = model.offsets[b]
            cx, cy = y[cage_position(o, p.Z, CAGE_X)], y[cage_position(o, p.Z, CAGE_Y)]
            rec.speed[step, sp + SPEED_CAGE_ANGLE] = y[cage_position(o, p.Z, CAGE_ANGLE)]
            rec.speed[step, sp + SPEED_CAGE_SPEED] = y[cage_velocity(o, p.Z, CAGE_ANGLE)]
            guide = p.c_r * (om - y[cage_velocity(o, p.Z, CAGE_ANGLE)])
            for j in range(p.Z):
                for k in range(2):
                    c = CONTACT_POCKET_PLUS + k
                    pocket += (contacts[b, j, c, OUT_NORMAL] * contacts[b, j, c, OUT_G_CAGE + 2]
                               + contacts[b, j, c, OUT_FRICTION] * contacts[b, j, c, OUT_T_CAGE + 2])
                for k in (CONTACT_INNER, CONTACT_OUTER):
                    if contacts[b, j, k, OUT_NORMAL] > 0.0 and contacts[b, j, k, OUT_MU_SLOPE] == 0.0:
                        sliding += 1.0
                traction += abs(contacts[b, j, CONTACT_INNER, OUT_FRICTION])
                source += contacts[b, j, CONTACT_INNER, OUT_SOURCE]
                drift += contacts[b, j, CONTACT_INNER, OUT_DRIFT]
        load = 0.0
        smax = 0.0
        for j in range(p.Z):
            load += max(contacts[b, j, CONTACT_INNER, OUT_NORMAL], 0.0)
            smax = max(smax, abs(contacts[b, j, CONTACT_INNER, OUT_SLIP]), abs(contacts[b, j, CONTACT_OUTER, OUT_SLIP]))
        rec.internals[step, ib + INT_GUIDANCE_TORQUE] = guide
        rec.internals[step, ib + INT_POCKET_TORQUE] = pocket
        rec.internals[step, ib + INT_INNER_LOAD] = load
        rec.internals[step, ib + INT_INNER_TRACTION] = traction
        rec.internals[step, ib + INT_SLIDING] = sliding
        rec.internals[step, ib + INT_DAMAGE_POWER] = source
        rec.internals[step, ib + INT_INNER_DRIFT] = drift / p.Z
        rec.internals[step, ib + INT_FORCE_X] = out.bearing_out[b, 0]
        rec.internals[step, ib + INT_FORCE_Y] = out.bearing_out[b, 1]
        rec.internals[step, ib + INT_CAGE_X] = cx
        rec.internals[step, ib + INT_CAGE_Y] = cy
        rec.internals[step, ib + INT_MAX_SLIP] = smax
        m = model.ring_size[b]
        ro = model.ring_offsets[b]
        for kk in range(m):
            rec.internals[step, ring_int + kk] = y[ring_coordinate(ro, kk)]
        ring_int += m
