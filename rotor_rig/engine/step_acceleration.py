"""The accelerometer sample of a step, defined once for every integrator (docs/engine.md §2.3, §4).

The sample is the outer rings' mean acceleration over the step, Δq̇/h, at each sensor angle:
what the step applies — for the second-order step the stiff components L-damped, for the
first-order step the ring's exact propagation — where f(t_n, y_n)'s own q̈ carries the O(h²)
state error of the contact modes multiplied by their ω².
"""

from __future__ import annotations

import math

import numba as nb
import numpy as np
from numpy.typing import NDArray

from ..model.ring import ring_harmonic
from ..model.system_model import SystemModel
from .recording import StepRecords

__all__ = ["record_step_acceleration"]

Array = NDArray[np.float64]


@nb.njit(cache=True, inline="always")
def record_step_acceleration(step: int, t: float, acc: Array, model: SystemModel, rec: StepRecords) -> None:
    """Row ``step`` of the accelerometer stream: each ring's radial and circumferential
    acceleration at each sensor angle (m/s²), from ``acc`` = Δẏ/h of the whole state over the
    step from t (its ring-rate entries are used)."""
    k = 0
    for b in range(len(model.bearings)):
        m = model.ring_size[b]
        ro = model.ring_offsets[b]
        p = model.bearings[b]
        for s in range(model.sensor_angles.size):
            theta = model.sensor_angles[s] - p.ring_speed * t
            c1, s1 = math.cos(theta), math.sin(theta)
            a_r = 0.0
            a_t = 0.0
            n_cur, cs, sn = 0, 1.0, 0.0
            for i in range(m):
                n_cur, cs, sn = ring_harmonic(model.ring_order[b, i], n_cur, cs, sn, c1, s1)
                a = acc[ro + m + i]
                a_r += (model.ring_coef[b, i, 0] * cs + model.ring_coef[b, i, 1] * sn) * a
                a_t += (model.ring_coef[b, i, 2] * cs + model.ring_coef[b, i, 3] * sn) * a
            rec.acc[step, k] = a_r
            rec.acc[step, k + 1] = a_t
            k += 2
