"""Assembled systems (docs/model.md §5, paper §5): the rotor on its two ball bearings, and a
single bearing on a rigid inner-ring body (the bearing's own test stand).

Both are a flat state vector, a layout, and one numba right-hand side that wires the
bodies and contacts together exactly as the bond graph does: the rotor's bearing sections
give the inner-ring flows (:func:`~rotor_rig.model.rotor.section_kinematics`), the bearing
kernels return the efforts, and :func:`~rotor_rig.model.rotor.add_section_force` maps them
back to the modal coordinates.  Two accounting states close each state vector:
W_in (work of the drive, of external loads and of the damage velocity source) and W_diss (all dissipation), so the power
balance E(t) − E(0) = W_in − W_diss is integrated at the solver's accuracy.
"""

from __future__ import annotations

import math

import numba as nb
import numpy as np
from numpy.typing import NDArray

from ..config import RigConfig
from .bearing import Bearing, bearing_dynamics
from .contact import CONTACT_COLS, BearingParams
from .quasi_static_bearing import quasi_static_bearing
from .ring import OuterRing, ring_accelerations, ring_point_values
from .rotor import (
    Drive,
    Rotor,
    RotorParams,
    add_section_force,
    rotor_state_derivative,
    section_kinematics,
    smooth_speed_profile,
)

__all__ = ["BearingRig", "Drive", "RotorBearingSystem", "assembly_rhs", "assembly_work_size", "bearing_rig_rhs"]

Array = NDArray[np.float64]

BRAKE_SPEED = 1.0   # rad/s: below it the brake's torque fades out linearly, so it never drives the spin


# --------------------------------------------------------------------------- rotor + bearings

@nb.njit(cache=True)
def assembly_rhs(t: float, y: Array, rp: RotorParams, shapes: Array, bearings: tuple, offsets: NDArray[np.int64],
                 rings: tuple, ring_offsets: NDArray[np.int64], damaged: NDArray[np.bool_], prescribed: bool,
                 torque: float, speed_start: float, speed_end: float, ramp_start: float,
                 ramp_time: float, sensor_angles: Array, dy: Array, contacts: Array, bearing_out: Array,
                 sensors: Array, ring_forces: Array, work: Array) -> None:
    """dy/dt of [rotor, bearings, outer rings (q, q̇ each), W_in, W_diss].

    Per-step outputs: ``contacts`` (n_b, Z, 4, 4: δ, N, F_t, s of every contact),
    ``bearing_out`` (n_b, 4: F_x, F_y on the shaft, torque on the rotor, dissipated
    power), ``sensors`` (n_b, n_sensors, 2: outer-ring radial and circumferential
    acceleration at each sensor angle, m/s²), ``ring_forces`` (n_b, m_max: generalized
    forces on each ring's coordinates). ``work``: scratch of ≥ 8n + m_max floats
    (:func:`assembly_work_size`); the kernel allocates nothing.
    """
    n = rp.K.shape[0]
    qX, qY, th = y[0:n], y[n:2 * n], y[2 * n]
    vX, vY, om = y[2 * n + 1:3 * n + 1], y[3 * n + 1:4 * n + 1], y[4 * n + 1]
    QX, QY = work[0:n], work[n:2 * n]
    QX[:] = 0.0
    QY[:] = 0.0
    rwork = work[2 * n:]
    # operating load (docs/model.md §2.5): the static radial force's work is external (W_in),
    # the brake's T_b tanh(θ̇/ω_b) is dissipated
    brake = rp.load[2] * math.tanh(om / BRAKE_SPEED)
    tq = torque - brake
    p_in = 0.0
    diss = brake * om
    if rp.load[0] != 0.0 or rp.load[1] != 0.0:
        for i in range(n):
            QX[i] = rp.load[0] * rp.load_shape[i]
            QY[i] = rp.load[1] * rp.load_shape[i]
            p_in += QX[i] * vX[i] + QY[i] * vY[i]
    for i in range(n):   # shaft modal damping (loops: BLAS calls cost more at this size)
        cx = 0.0
        cy = 0.0
        for j in range(n):
            cx += rp.C[i, j] * vX[j]
            cy += rp.C[i, j] * vY[j]
        diss += vX[i] * cx + vY[i] * cy
    for b in range(len(bearings)):
        p = bearings[b]
        rg = rings[b]
        o = offsets[b]
        size = 0 if p.quasi_static else 6 * p.Z + 6
        m = rg.order.size
        ro = ring_offsets[b]
        q = y[ro:ro + m]
        qd = y[ro + m:ro + 2 * m]
        Q = ring_forces[b, :m]
        Q[:] = 0.0
        x, yy, vx, vy = section_kinematics(shapes[b], qX, qY, vX, vY)
        if p.quasi_static:
            fx, fy, tb, d, pr = quasi_static_bearing(p, x, yy, vx, vy, th, om, damaged[b], rg.order, rg.coef,
                                                     p.ring_speed * t, q, qd, Q, contacts[b])
        else:
            fx, fy, tb, d, pr = bearing_dynamics(p, y[o:o + size], x, yy, vx, vy, th, om, damaged[b], rg.order,
                                                 rg.coef, p.ring_speed * t, q, qd, Q, dy[o:o + size], contacts[b])
        add_section_force(shapes[b], fx, fy, QX, QY)
        tq += tb
        p_in += pr
        qdd = dy[ro + m:ro + 2 * m]
        diss += d + ring_accelerations(rg, q, qd, Q, qdd, rwork)
        dy[ro:ro + m] = qd
        for k in range(sensor_angles.size):
            a_r, a_t = ring_point_values(rg, sensor_angles[k] - p.ring_speed * t, qdd)
            sensors[b, k, 0] = a_r
            sensors[b, k, 1] = a_t
        bearing_out[b, 0] = fx
        bearing_out[b, 1] = fy
        bearing_out[b, 2] = tb
        bearing_out[b, 3] = d
    extra = rotor_state_derivative(rp, t, y, QX, QY, tq, prescribed, speed_start, speed_end, ramp_start, ramp_time,
                                   dy, rwork)
    last = y.size
    dy[last - 2] = (torque + extra) * om + p_in
    dy[last - 1] = diss


@nb.njit(cache=True)
def assembly_work_size(n: int, m_max: int) -> int:
    """Scratch floats :func:`assembly_rhs` needs for n rotor modes per plane and m_max ring coordinates."""
    return 8 * n + m_max


class RotorBearingSystem:
    """The rotor on its two rolling-element bearings with their outer rings (flexible or
    rigid, as configured).

    State: rotor (:class:`~rotor_rig.model.rotor.RotorLayout`), bearing 1, bearing 2
    (:class:`~rotor_rig.model.bearing.BearingLayout`), ring 1 (q, q̇), ring 2, W_in, W_diss;
    ``bearings[0]`` is bearing 1 (docs/model.md §1).
    ``sensor_angles`` (deg, ring frame) are where the outer-ring accelerations are output.
    ``damaged`` (bool per bearing) is the run-time spall switch; the spall sits on bearing
    number ``cfg.damage.bearing``.
    """

    def __init__(self, cfg: RigConfig, rotor: Rotor | None = None, drive: Drive | None = None,
                 gravity: bool = True, sensor_angles: tuple[float, ...] = (0.0, 90.0)) -> None:
        self.cfg = cfg
        self._gravity = gravity
        self.rotor = rotor or Rotor.from_config(cfg, gravity=gravity)
        off = self.rotor.layout.size
        self.bearings = []
        for i in range(len(cfg.rotor.bearing_positions)):
            b = Bearing(cfg, i, gravity=gravity, offset=off)
            self.bearings.append(b)
            off += b.layout.size
        self.rings = [OuterRing(cfg) for _ in self.bearings]
        self.ring_offsets = np.zeros(len(self.rings), dtype=np.int64)
        for i, r in enumerate(self.rings):
            self.ring_offsets[i] = off
            off += 2 * r.size
        self.size = off + 2
        self.sensor_angles = np.radians(np.asarray(sensor_angles, dtype=float))
        self._rparams = tuple(r.params for r in self.rings)
        self.drive = drive or Drive()
        self.damaged = np.array([b.has_damage_site and cfg.damage.enabled for b in self.bearings], dtype=np.bool_)
        self._shapes = np.ascontiguousarray(self.rotor.bearing_shapes)
        self._bparams = tuple(b.params for b in self.bearings)
        self._offsets = np.array([b.layout.offset for b in self.bearings], dtype=np.int64)
        Z = cfg.bearing.ball_count
        self.contacts = np.zeros((len(self.bearings), Z, 4, CONTACT_COLS))
        self.bearing_out = np.zeros((len(self.bearings), 4))
        self.sensors = np.zeros((len(self.bearings), self.sensor_angles.size, 2))
        self.ring_forces = np.zeros((len(self.rings), max([r.size for r in self.rings] + [1])))
        self.work = np.empty(assembly_work_size(self.rotor.layout.n, self.ring_forces.shape[1]))

    @property
    def quasi_static(self) -> bool:
        """True when the bearings are the quasi-static model (``bearing.ball_model``)."""
        return all(b.quasi_static for b in self.bearings)

    def ring_slices(self, i: int) -> tuple[slice, slice]:
        """(q, q̇) slices of ring i in the state vector."""
        o, m = int(self.ring_offsets[i]), self.rings[i].size
        return slice(o, o + m), slice(o + m, o + 2 * m)

    def set_damage(self, on: bool) -> None:
        """Switch the spall on/off (only the bearing that carries the damage site)."""
        for i, b in enumerate(self.bearings):
            self.damaged[i] = bool(on) and b.has_damage_site

    def set_damage_site(self, cfg: RigConfig) -> None:
        """Take the damage geometry (bearing, location, depth, width, phase) of ``cfg`` — a
        validated config of the same rig — keeping the spall switch as it is."""
        on = bool(self.damaged.any())
        self.bearings = [Bearing(cfg, i, gravity=self._gravity, offset=b.layout.offset)
                         for i, b in enumerate(self.bearings)]
        self._bparams = tuple(b.params for b in self.bearings)
        self.set_damage(on)

    def paper_start(self, omega: float = 0.0) -> Array:
        """Paper §5: everything at rest and undeformed, preloaded contacts, centred pockets."""
        y = np.zeros(self.size)
        y[self.rotor.layout.omega] = omega
        for b in self.bearings:
            b.paper_start(y)
        return y

    def rolling(self, y: Array, omega: float) -> Array:
        """A copy of start state ``y`` with the rotor spinning at ``omega`` rad/s and every
        bearing rolling without slip (docs/model.md §3.8): a run at constant speed starts on
        its operating point instead of spinning up."""
        y = y.copy()
        y[self.rotor.layout.omega] = omega
        for b in self.bearings:
            b.set_rolling(y, omega)
        return y

    def static_start(self, tol: float = 1e-10) -> Array:
        """Static equilibrium under gravity and preload, at rest (docs/model.md §3.8); the static
        radial load (``load.*``) is left out of the solve and acts from t = 0.

        Solved for the rotor coordinates, every ball's radial position (on its nominal
        pocket angle) and each cage centre, with SciPy's hybrid Newton on the model's own
        force kernels. The balls' tangential equilibrium is not imposed: at rest μ(0) = 0, so
        the tangential weight of a ball (m_b g ≈ 8.5 mN against the 10 N preload) can only be
        carried by a pocket wall 0.1 mm away; the balls start centred in their pockets and
        settle onto a wall in the first milliseconds, as on a real rig at standstill.
        The rotor's spin angle is set so that the resultant imbalance hangs along gravity
        (the stable rest position; docs/model.md §1's body angles are relative to it).
        Raises RuntimeError if the solve fails.
        """
        from scipy.optimize import root

        y0 = self.paper_start()
        L = self.rotor.layout
        y0[L.theta] = self.rotor.hanging_angle()
        n = L.n
        rad = []  # (bearing, unit radial vectors) of the balls
        for b in self.bearings:
            if not b.quasi_static:   # a quasi-static bearing has no states of its own
                ang = b.params.pocket_angle
                rad.append((b, np.cos(ang), np.sin(ang)))
        Z = self.cfg.bearing.ball_count
        nb_ = len(rad)
        M = self.rotor.M_total

        def unpack(u: Array) -> Array:
            y = y0.copy()
            y[L.qX] = u[:n] * 1e-3
            y[L.qY] = u[n:2 * n] * 1e-3
            k = 2 * n
            for b, c, s_ in rad:
                r = b.pitch_radius + u[k:k + Z] * 1e-6
                y[b.layout.x] = r * c
                y[b.layout.y] = r * s_
                y[b.layout.cage.start:b.layout.cage.start + 2] = u[k + Z:k + Z + 2] * 1e-6
                k += Z + 2
            return y

        def residual(u: Array) -> Array:
            y = unpack(u)
            dy = self.rhs(0.0, y)
            out = [M @ dy[L.vX], M @ dy[L.vY]]  # generalized forces (N)
            for b, c, s_ in rad:
                p = b.params
                out.append(p.m_b * (dy[b.layout.vx] * c + dy[b.layout.vy] * s_))
                cv = b.layout.cage_vel
                out.append(p.m_c * dy[cv.start:cv.start + 2])
            return np.concatenate(out)

        # without the static radial load: a load that unloads part of a ball set leaves those
        # balls free in their clearance (no unique equilibrium); a run takes the load on
        # gradually from this state (docs/datasets.md §2)
        load = self.rotor.params.load.copy()
        self.rotor.params.load[:2] = 0.0
        try:
            sol = root(residual, np.zeros(2 * n + nb_ * (Z + 2)), method="hybr", tol=tol)
            if not sol.success or np.abs(residual(sol.x)).max() > 1e-6:
                raise RuntimeError(f"static equilibrium not found: {sol.message}")
        finally:
            self.rotor.params.load[:] = load
        return unpack(sol.x)

    def rhs(self, t: float, y: Array) -> Array:
        dy = np.empty_like(y)
        d = self.drive
        assembly_rhs(t, y, self.rotor.params, self._shapes, self._bparams, self._offsets, self._rparams,
                     self.ring_offsets, self.damaged, d.prescribed, d.torque, d.speed_start, d.speed_end, d.ramp_start,
                     d.ramp_time,
                     self.sensor_angles, dy, self.contacts, self.bearing_out, self.sensors, self.ring_forces,
                     self.work)
        return dy

    def outputs(self, t: float, y: Array) -> tuple[Array, Array]:
        """(contacts (n_b, Z, 4, CONTACT_COLS), bearing_out (n_b, 4)) at state y: copies."""
        self.rhs(t, y)
        return self.contacts.copy(), self.bearing_out.copy()

    def ring_accelerations_at_sensors(self, t: float, y: Array) -> Array:
        """Outer-ring (radial, circumferential) acceleration (n_b, n_sensors, 2) at state y, m/s²."""
        self.rhs(t, y)
        return self.sensors.copy()

    def state_scale(self) -> Array:
        """Typical state magnitudes (finite-difference Jacobian steps of the reference solver)."""
        out = np.ones(self.size)
        self.rotor.state_scale(out)
        for b in self.bearings:
            b.state_scale(out)
        for i in range(len(self.rings)):
            sq, sqd = self.ring_slices(i)
            out[sq] = 1e-7
            out[sqd] = 1e-3
        return out

    def inner_ring_centres(self, y: Array) -> list[tuple[float, float]]:
        L = self.rotor.layout
        return [(float(s @ y[L.qX]), float(s @ y[L.qY])) for s in self._shapes]

    def energy(self, t: float, y: Array) -> float:
        """Rotor T + U + gravity, balls and cage kinetic, Hertz potentials, guidance springs,
        bearing gravity (J)."""
        contacts, _ = self.outputs(t, y)
        e = self.rotor.kinetic_energy(y) + self.rotor.potential_energy(y)
        for b, c, ir in zip(self.bearings, contacts, self.inner_ring_centres(y), strict=True):
            e += b.kinetic_energy(y) + b.potential_energy(y, c, ir)
        for i, r in enumerate(self.rings):
            sq, sqd = self.ring_slices(i)
            e += r.energy(y[sq], y[sqd])
        return e

    def work_in(self, y: Array) -> float:
        return float(y[-2])

    def work_dissipated(self, y: Array) -> float:
        return float(y[-1])


# --------------------------------------------------------------------------- single bearing rig

@nb.njit(cache=True)
def bearing_rig_rhs(t: float, y: Array, p: BearingParams, m_ir: float, c_ir: float, fx_ext: float, fy_ext: float,
                    gx: float, gy: float, speed_start: float, speed_end: float, ramp_start: float,
                    ramp_time: float, damaged: bool, dy: Array, contacts: Array) -> None:
    """dy/dt of [bearing, inner ring x, y, θ, ẋ, ẏ, θ̇, W_in, W_diss]: a rigid inner-ring body
    (mass m_ir, damper c_ir to ground, external force, gravity) with a prescribed spin."""
    size = 6 * p.Z + 6
    o = size
    rx, ry, th, rvx, rvy, om = y[o], y[o + 1], y[o + 2], y[o + 3], y[o + 4], y[o + 5]
    no_order = np.zeros(0, dtype=np.int64)   # rigid outer ring
    no_coef = np.zeros((0, 4))
    no_q = np.zeros(0)
    fx, fy, tb, d, p_src = bearing_dynamics(p, y[0:size], rx, ry, rvx, rvy, th, om, damaged, no_order, no_coef,
                                            0.0, no_q, no_q, no_q, dy[0:size], contacts)
    _, alpha = smooth_speed_profile(t, speed_start, speed_end, ramp_start, ramp_time)
    dy[o] = rvx
    dy[o + 1] = rvy
    dy[o + 2] = om
    dy[o + 3] = (fx + fx_ext + m_ir * gx - c_ir * rvx) / m_ir
    dy[o + 4] = (fy + fy_ext + m_ir * gy - c_ir * rvy) / m_ir
    dy[o + 5] = alpha
    # the drive holds the prescribed spin against the bearing torque (massless spin)
    dy[o + 6] = -tb * om + fx_ext * rvx + fy_ext * rvy + p_src   # + the damage velocity source (§3.5)
    dy[o + 7] = d + c_ir * (rvx * rvx + rvy * rvy)


class BearingRig:
    """One bearing (rigid outer ring) on a rigid inner-ring body with prescribed spin and a
    constant external load (N) — the bearing's own test stand (docs/model.md §3.9).

    State: bearing (:class:`~rotor_rig.model.bearing.BearingLayout`), inner ring x, y, θ,
    ẋ, ẏ, θ̇, W_in, W_diss.
    """

    def __init__(self, cfg: RigConfig, load: tuple[float, float] = (0.0, 0.0), inner_ring_mass: float = 0.5,
                 inner_ring_damping: float = 0.0, drive: Drive | None = None, gravity: bool = False,
                 bearing_index: int | None = None, damaged: bool | None = None) -> None:
        index = cfg.damage.bearing_index if bearing_index is None else bearing_index
        self.bearing = Bearing(cfg, index, gravity=gravity)
        self.load = load
        self.m_ir = inner_ring_mass
        self.c_ir = inner_ring_damping
        self.gravity = cfg.gravity.vector if gravity else (0.0, 0.0)
        drive = drive or Drive.constant_speed(0.0)
        if not drive.prescribed:
            raise ValueError("BearingRig needs a prescribed spin (Drive mode 'speed')")
        self.drive = drive
        self.damaged = cfg.damage.enabled if damaged is None else damaged
        self.ir = self.bearing.layout.size
        self.size = self.ir + 8
        Z = cfg.bearing.ball_count
        self.contacts = np.zeros((Z, 4, CONTACT_COLS))

    def paper_start(self) -> Array:
        y = np.zeros(self.size)
        self.bearing.paper_start(y)
        y[self.ir + 5] = self.drive.speed_start
        return y

    def rhs(self, t: float, y: Array) -> Array:
        dy = np.empty_like(y)
        d = self.drive
        bearing_rig_rhs(t, y, self.bearing.params, self.m_ir, self.c_ir, self.load[0], self.load[1],
                        self.gravity[0], self.gravity[1], d.speed_start, d.speed_end, d.ramp_start, d.ramp_time,
                        self.damaged,
                        dy, self.contacts)
        return dy

    def state_scale(self) -> Array:
        out = np.ones(self.size)
        self.bearing.state_scale(out)
        out[self.ir:self.ir + 2] = 1e-5
        out[self.ir + 3:self.ir + 5] = 1e-3
        return out

    def outputs(self, t: float, y: Array) -> Array:
        """Contact table (Z, 4, CONTACT_COLS) at state y: a copy."""
        self.rhs(t, y)
        return self.contacts.copy()

    def energy(self, t: float, y: Array) -> float:
        """Balls and cage kinetic, Hertz potentials, guidance spring, gravity; the inner ring's
        translation (its spin is prescribed and massless: the drive's work is in W_in) (J)."""
        o = self.ir
        contacts = self.outputs(t, y)
        ring = (float(y[o]), float(y[o + 1]))
        return (self.bearing.kinetic_energy(y) + self.bearing.potential_energy(y, contacts, ring)
                + 0.5 * self.m_ir * (y[o + 3] ** 2 + y[o + 4] ** 2)
                - self.m_ir * (self.gravity[0] * ring[0] + self.gravity[1] * ring[1]))

    def work_in(self, y: Array) -> float:
        """Work of the drive, the external load and the damage velocity source (J)."""
        return float(y[-2])

    def work_dissipated(self, y: Array) -> float:
        return float(y[-1])
