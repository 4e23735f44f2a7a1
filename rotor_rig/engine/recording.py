"""What every integrator step records: the raw streams before anti-aliasing (docs/engine.md §3).

One helper, :func:`record_step`, shared by both integrators, writes one row of each stream
from the state at the start of the step and the outputs of its first right-hand side.
"""

from __future__ import annotations

from typing import NamedTuple

import numba as nb
import numpy as np
from numpy.typing import NDArray

from ..model.contact import CONTACT_INNER, CONTACT_OUTER, OUT_SLIP
from ..model.rotor import section_kinematics

__all__ = ["StepRecords", "record_step"]

Array = NDArray[np.float64]


class StepRecords(NamedTuple):
    """Per-step rows of the raw streams (nsteps rows each)."""
    acc: Array        # (·, n_b·n_s·2) outer-ring radial, circumferential acceleration per sensor (m/s²)
    disp: Array       # (·, 2 n_probes) x, y of each probe section (m)
    speed: Array      # (·, 3 + 2 n_b) rotor θ, θ̇, applied torque, then θ_c, θ̇_c per cage
    internals: Array  # (·, 5 n_b + Σ m) per bearing F_x, F_y on the shaft, cage centre, largest race slip; ring q


@nb.njit(cache=True)
def record_step(step: int, y: Array, rp, shapes: Array, bearings: tuple, rings: tuple,
                ring_offsets: NDArray[np.int64], offsets: NDArray[np.int64], probe_shapes: Array, contacts: Array,
                bearing_out: Array, sensors: Array, torque: float, rec: StepRecords) -> None:
    """Row ``step`` of every stream from state ``y`` and the outputs of f(t, y): ``contacts``
    (n_b, Z, 4, CONTACT_COLS), ``bearing_out`` (n_b, 4), ``sensors`` (n_b, n_s, 2). A quasi-static bearing
    records its kinematic cage (θ_c = ξθ) and the inner ring's centre as the cage's."""
    n = rp.K.shape[0]
    n_b = len(bearings)
    ns = sensors.shape[1]
    k = 0
    for b in range(n_b):
        for s in range(ns):
            rec.acc[step, k] = sensors[b, s, 0]
            rec.acc[step, k + 1] = sensors[b, s, 1]
            k += 2
    for pi in range(probe_shapes.shape[0]):
        px = 0.0
        py = 0.0
        for i in range(n):
            px += probe_shapes[pi, i] * y[i]
            py += probe_shapes[pi, i] * y[n + i]
        rec.disp[step, 2 * pi] = px
        rec.disp[step, 2 * pi + 1] = py
    th = y[2 * n]
    om = y[4 * n + 1]
    rec.speed[step, 0] = th
    rec.speed[step, 1] = om
    rec.speed[step, 2] = torque
    ring_int = 5 * n_b
    for b in range(n_b):
        p = bearings[b]
        if p.quasi_static:
            rx, ry, _, _ = section_kinematics(shapes[b], y[0:n], y[n:2 * n], y[0:n], y[n:2 * n])
            rec.speed[step, 3 + 2 * b] = p.cage_ratio * th
            rec.speed[step, 4 + 2 * b] = p.cage_ratio * om
            cx, cy = rx, ry
        else:
            c0 = offsets[b] + 3 * p.Z
            npos = 3 * p.Z + 3
            cx, cy = y[c0], y[c0 + 1]
            rec.speed[step, 3 + 2 * b] = y[c0 + 2]
            rec.speed[step, 4 + 2 * b] = y[c0 + npos + 2]
        rec.internals[step, 5 * b] = bearing_out[b, 0]
        rec.internals[step, 5 * b + 1] = bearing_out[b, 1]
        rec.internals[step, 5 * b + 2] = cx
        rec.internals[step, 5 * b + 3] = cy
        smax = 0.0
        for j in range(p.Z):
            smax = max(smax, abs(contacts[b, j, CONTACT_INNER, OUT_SLIP]), abs(contacts[b, j, CONTACT_OUTER, OUT_SLIP]))
        rec.internals[step, 5 * b + 4] = smax
        m = rings[b].order.size
        ro = ring_offsets[b]
        for kk in range(m):
            rec.internals[step, ring_int + kk] = y[ro + kk]
        ring_int += m
