"""Linear isotropic bearing supports and the rotor-on-supports system.

Used for modal studies (``rotor-rig modes``), for the rotor's own physics checks, and as
the simplest "bearing" the assembly accepts.  The rolling-element bearing of docs/model.md §3
replaces these in the full model through the same section mapping
(:func:`~rotor_rig.model.rotor.section_kinematics` / :func:`~rotor_rig.model.rotor.add_section_force`).
"""

from __future__ import annotations

from dataclasses import dataclass

import numba as nb
import numpy as np
from numpy.typing import NDArray

from .kernel_entry import KernelEntry
from .rotor import (
    Drive,
    Rotor,
    RotorParams,
    add_section_force,
    rotor_state_derivative,
    section_kinematics,
)
from .state_layout import ROTOR_X, ROTOR_Y, rotor_rate, rotor_speed, work_dissipated_index, work_in_index
from .system_model import kernel_time_state

__all__ = ["Drive", "LinearSupports", "RotorOnSupports", "rotor_on_supports_rhs"]  # Drive re-exported

Array = NDArray[np.float64]


@dataclass(frozen=True)
class LinearSupports:
    """Isotropic spring k (N/m) and damper c (N s/m) at each bearing section."""
    stiffness: float
    damping: float = 0.0


@nb.njit(cache=True)
def rotor_on_supports_rhs(t: float, y: Array, p: RotorParams, shapes: Array, k: float, c: float,
                          prescribed: bool, torque: float, speed_start: float, speed_end: float, ramp_start: float,
                          ramp_time: float, dy: Array) -> None:
    """dy/dt of [rotor states, W_in, W_diss]: W_in = ∫ drive torque·θ̇ dt,
    W_diss = ∫ (q̇ᵀCq̇ + Σ c|v_b|²) dt (J)."""
    n = p.K.shape[0]
    vx0, vy0 = rotor_rate(n, ROTOR_X, 0), rotor_rate(n, ROTOR_Y, 0)
    vX, vY = y[vx0:vx0 + n], y[vy0:vy0 + n]
    QX = np.zeros(n)
    QY = np.zeros(n)
    diss = 0.0
    for b in range(shapes.shape[0]):
        x, yy, vx, vy = section_kinematics(shapes, b, y)
        add_section_force(shapes, b, -k * x - c * vx, -k * yy - c * vy, QX, QY)
        diss += c * (vx * vx + vy * vy)
    extra = rotor_state_derivative(p, t, y, QX, QY, torque, prescribed, speed_start, speed_end, ramp_start,
                                   ramp_time, dy, np.empty(6 * n))
    dy[work_in_index(y.size)] = (torque + extra) * y[rotor_speed(n)]
    dy[work_dissipated_index(y.size)] = diss + np.dot(vX, np.dot(p.C, vX)) + np.dot(vY, np.dot(p.C, vY))


class RotorOnSupports:
    """A rotor on :class:`LinearSupports` at its bearing sections, driven by a :class:`Drive`.

    State: the rotor's (see :class:`~rotor_rig.model.rotor.RotorLayout`) then W_in, W_diss.
    """

    def __init__(self, rotor: Rotor, supports: LinearSupports, drive: Drive | None = None) -> None:
        self.rotor, self.supports, self.drive = rotor, supports, drive or Drive()
        self.size = rotor.layout.size + 2
        self._shapes = np.ascontiguousarray(rotor.bearing_shapes)
        self._rhs = KernelEntry(rotor_on_supports_rhs)   # :meth:`rhs`'s call, dispatched once per model

    def initial_state(self, omega: float = 0.0) -> Array:
        y = np.zeros(self.size)
        y[self.rotor.layout.omega] = omega
        return y

    def rhs(self, t: float, y: Array) -> Array:
        t, y = kernel_time_state(t, y)
        dy = np.empty_like(y)
        d, p = self.drive, self.rotor.params
        self._rhs((p, self._shapes), t, y, p, self._shapes, float(self.supports.stiffness),
                  float(self.supports.damping), d.mode == "speed", float(d.torque), float(d.speed_start),
                  float(d.speed_end), float(d.ramp_start), float(d.ramp_time), dy)
        return dy

    def energy(self, y: Array) -> float:
        """T + U_s + gravity potential + support springs (J)."""
        r = self.rotor
        L = r.layout
        k = self.supports.stiffness
        u = self._shapes @ y[L.qX], self._shapes @ y[L.qY]
        return r.kinetic_energy(y) + r.potential_energy(y) + 0.5 * k * float(u[0] @ u[0] + u[1] @ u[1])

    def work_in(self, y: Array) -> float:
        return float(y[work_in_index.py_func(self.size)])

    def work_dissipated(self, y: Array) -> float:
        return float(y[work_dissipated_index.py_func(self.size)])
