"""The accelerometer sample of a step, defined once for every integrator (docs/engine.md §2.3, §4).

The sample is the outer rings' mean acceleration over the step, Δq̇/h, at each sensor angle:
what the step applies — for the second-order step the stiff components L-damped, for the
first-order step the ring's exact propagation — where f(t_n, y_n)'s own q̈ carries the O(h²)
state error of the contact modes multiplied by their ω².
"""

from __future__ import annotations

import numba as nb
import numpy as np
from numpy.typing import NDArray

from ..model.ring import ring_point_values
from ..model.state_layout import ring_rate
from ..model.system_model import SystemModel
from .recording import StepRecords
from .streams import ACC_N_PER_SENSOR, ACC_RADIAL, ACC_TANGENTIAL

__all__ = ["record_step_acceleration"]

Array = NDArray[np.float64]


@nb.njit(cache=True, inline="always")
def record_step_acceleration(step: int, t: float, acc: Array, model: SystemModel, rec: StepRecords) -> None:
    """Row ``step`` of the accelerometer stream: each ring's radial and circumferential
    acceleration at each sensor angle (m/s²), from ``acc`` = Δẏ/h of the whole state over the
    step from t (its ring-rate entries are used)."""
    ring_order, sensor_coef, sensor_angles = model.ring_order, model.sensor_coef, model.sensor_angles
    k = 0
    for b in range(len(model.bearings)):
        m = model.ring_size[b]
        ro = model.ring_offsets[b]
        p = model.bearings[b]
        for s in range(sensor_angles.size):
            a_r, a_t = ring_point_values(ring_order, sensor_coef, b, m, sensor_angles[s] - p.ring_speed * t, acc,
                                         ring_rate(ro, m, 0))
            rec.acc[step, k + ACC_RADIAL] = a_r
            rec.acc[step, k + ACC_TANGENTIAL] = a_t
            k += ACC_N_PER_SENSOR
