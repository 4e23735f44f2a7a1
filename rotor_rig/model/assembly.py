"""Assembled systems (docs/model.md §5, paper §5): the rotor on its two ball bearings, and a
single bearing on a rigid inner-ring body (the bearing's own test stand).

Both are a flat state vector, a layout, and one numba right-hand side that wires the
bodies and contacts together exactly as the bond graph does: the rotor's bearing sections
give the inner-ring flows (Y(s_b)·q̇), the bearing kernels return the efforts, and
Y(s_b)ᵀF maps them back to the modal coordinates (the paper's TF m(z)). Two accounting
states close each state vector: W_in (work of the drive, of external loads and of the damage
velocity source) and W_diss (all dissipation), so the power balance E(t) − E(0) =
W_in − W_diss is integrated at the solver's accuracy.
"""

from __future__ import annotations

import math

import numba as nb
import numpy as np
from numpy.typing import NDArray

from ..config import RigConfig
from .bearing import Bearing, bearing_dynamics
from .contact import CONTACT_COLS, CONTACT_INNER, CONTACT_OUTER, CONTACT_POCKET_PLUS, OUT_DRIFT
from .faults import fault_table
from .kernel_entry import KernelEntry
from .quasi_static_bearing import quasi_static_bearing
from .ring import OuterRing, ring_accelerations, ring_blocks, ring_point_values
from .rotor import (
    Drive,
    Rotor,
    RotorParams,
    add_section_force,
    rotor_state_derivative,
    section_kinematics,
    smooth_speed_profile,
)
from .state_layout import (
    ROTOR_X,
    ROTOR_Y,
    ContactStateLayout,
    RingLayout,
    bearing_size,
    ring_rate,
    rotor_angle,
    rotor_rate,
    rotor_speed,
    work_dissipated_index,
    work_in_index,
)
from .static_load import static_bearing_loads
from .system_model import DriveInputs, RhsOutputs, SystemModel, kernel_time_state, rhs_outputs
from .waviness import stacked_tables

__all__ = ["BearingRig", "Drive", "RotorBearingSystem", "assembly_rhs", "bearing_rig_rhs", "kernel_model"]

Array = NDArray[np.float64]

BRAKE_SPEED = 1.0   # rad/s: below it the brake's torque fades out linearly, so it never drives the spin


# --------------------------------------------------------------------------- rotor + bearings

@nb.njit(cache=True)
def assembly_rhs(t: float, y: Array, model: SystemModel, drive: DriveInputs, out: RhsOutputs) -> None:
    """dy/dt of [rotor, bearings, outer rings (q, q̇ each), W_in, W_diss] into ``out.dy``.

    Also written (:class:`~rotor_rig.model.system_model.RhsOutputs`): the contact table, per
    bearing the force on the shaft, the torque on the rotor and the dissipated power, the
    outer-ring accelerations at the sensor angles (m/s²; none when ``out.sensors`` has no
    sensor column) and the generalized forces on the rings' coordinates. Allocates nothing.
    """
    rp = model.rotor
    dy, work, contacts, ring_forces, sensors, bearing_out = (out.dy, out.work, out.contacts, out.ring_forces,
                                                             out.sensors, out.bearing_out)
    section_shapes, ring_offsets, ring_size, ring_order, sensor_coef, blocks, sensor_angles = (
        model.section_shapes, model.ring_offsets, model.ring_size, model.ring_order, model.sensor_coef,
        model.ring_blocks, model.sensor_angles)
    held, held_forces = out.held, out.held_forces
    damaged = drive.damaged
    load_shape, C = rp.load_shape, rp.C
    n = rp.K.shape[0]
    th, om = y[rotor_angle(n)], y[rotor_speed(n)]
    QX, QY = work[0:n], work[n:2 * n]
    rwork = work[2 * n:8 * n]
    ring_shapes = work[8 * n:]   # the ring's shapes at one contact angle
    for i in range(n):
        QX[i] = 0.0
        QY[i] = 0.0
    # operating load (docs/model.md §2.5): the static radial force's work is external (W_in),
    # the brake's T_b tanh(θ̇/ω_b) is dissipated
    brake = drive.brake_torque * math.tanh(om / BRAKE_SPEED)
    tq = drive.torque - brake
    p_in = 0.0
    diss = brake * om
    if drive.load_x != 0.0 or drive.load_y != 0.0:
        for i in range(n):
            QX[i] = drive.load_x * load_shape[i]
            QY[i] = drive.load_y * load_shape[i]
            p_in += QX[i] * y[rotor_rate(n, ROTOR_X, i)] + QY[i] * y[rotor_rate(n, ROTOR_Y, i)]
    for i in range(n):   # shaft modal damping (loops: BLAS calls cost more at this size)
        cx = 0.0
        cy = 0.0
        for j in range(n):
            cx += C[i, j] * y[rotor_rate(n, ROTOR_X, j)]
            cy += C[i, j] * y[rotor_rate(n, ROTOR_Y, j)]
        diss += y[rotor_rate(n, ROTOR_X, i)] * cx + y[rotor_rate(n, ROTOR_Y, i)] * cy
    n_sensors = sensors.shape[1]
    for b in range(len(model.bearings)):
        p = model.bearings[b]
        m = ring_size[b]
        ro = ring_offsets[b]
        for k in range(m):
            ring_forces[b, k] = 0.0
        x, yy, vx, vy = section_kinematics(section_shapes, b, y)   # the inner ring's centre and velocity
        if p.quasi_static:
            fx, fy, tb, d, pr = quasi_static_bearing(model, b, t, y, x, yy, vx, vy, th, om, damaged[b], contacts,
                                                     ring_forces, ring_shapes)
        else:
            fx, fy, tb, d, pr, _, _, _ = bearing_dynamics(model, b, t, y, x, yy, vx, vy, th, om, damaged[b], 0, p.Z,
                                                          True, held, held_forces, dy, contacts, ring_forces,
                                                          ring_shapes)
        add_section_force(section_shapes, b, fx, fy, QX, QY)
        tq += tb
        p_in += pr
        diss += d + ring_accelerations(blocks, b, m, y, ro, ring_forces, dy)
        for k in range(n_sensors):
            a_r, a_t = ring_point_values(ring_order, sensor_coef, b, m, sensor_angles[k] - p.ring_speed * t, dy,
                                         ring_rate(ro, m, 0))
            sensors[b, k, 0] = a_r
            sensors[b, k, 1] = a_t
        bearing_out[b, 0] = fx
        bearing_out[b, 1] = fy
        bearing_out[b, 2] = tb
        bearing_out[b, 3] = d
    extra = rotor_state_derivative(rp, t, y, QX, QY, tq, drive.prescribed, drive.speed_start, drive.speed_end,
                                   drive.ramp_start, drive.ramp_time, dy, rwork)
    dy[work_in_index(y.size)] = (drive.torque + extra) * om + p_in
    dy[work_dissipated_index(y.size)] = diss


def kernel_model(rotor: RotorParams | None, shapes: Array, bearings: list[Bearing], rings: list[OuterRing | None],
                 ring_offsets: NDArray[np.int64], sensor_angles: Array, probe_shapes: Array,
                 contact_offsets: NDArray[np.int64] | None = None) -> SystemModel:
    """The :class:`~rotor_rig.model.system_model.SystemModel` of these parts (``rotor`` None
    for a rig without one: the bearing's test stand); ``contact_offsets``: where each bearing's
    contact states sit (integrated causality; default none, −1)."""
    nb_ = len(bearings)
    Z = bearings[0].params.Z
    m_max = max([r.size for r in rings if r is not None] + [1])
    order = np.zeros((nb_, m_max), dtype=np.int64)
    coef = np.zeros((nb_, m_max, 4))
    sensor_coef = np.zeros((nb_, m_max, 4))
    for b, r in enumerate(rings):
        if r is not None:
            order[b, :r.size] = r.params.order
            coef[b, :r.size] = r.params.coef
            sensor_coef[b, :r.size] = r.params.sensor_coef
    pockets = np.zeros((nb_, Z, 2))
    for b, br in enumerate(bearings):
        pockets[b, :, 0] = np.cos(br.pocket_angle)
        pockets[b, :, 1] = np.sin(br.pocket_angle)
    return SystemModel(rotor, np.ascontiguousarray(shapes, dtype=float), tuple(br.params for br in bearings),
                       np.array([br.layout.offset for br in bearings], dtype=np.int64), pockets,
                       np.ascontiguousarray([br.ball_size for br in bearings], dtype=float),
                       stacked_tables([br.wav_inner for br in bearings]),
                       stacked_tables([br.wav_outer for br in bearings]),
                       np.asarray(ring_offsets, dtype=np.int64),
                       np.full(nb_, -1, dtype=np.int64) if contact_offsets is None
                       else np.asarray(contact_offsets, dtype=np.int64),
                       np.array([0 if r is None else r.size for r in rings], dtype=np.int64),
                       np.array([0 if r is None else r.race_size for r in rings], dtype=np.int64),
                       order, coef, sensor_coef, ring_blocks(rings), np.ascontiguousarray(sensor_angles, dtype=float),
                       np.ascontiguousarray(probe_shapes, dtype=float), *fault_table([br.faults for br in bearings]))


class RotorBearingSystem:
    """The rotor on its two rolling-element bearings with their outer rings (flexible or
    rigid, as configured).

    State: rotor (:class:`~rotor_rig.model.state_layout.RotorLayout`), bearing 1, bearing 2
    (:class:`~rotor_rig.model.state_layout.BearingLayout`), ring 1 (q, q̇), ring 2, W_in, W_diss;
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
        self.ring_layouts: list[RingLayout] = []
        for r in self.rings:
            self.ring_layouts.append(RingLayout(r.size, off))
            off += self.ring_layouts[-1].size
        self.ring_offsets = np.array([L.offset for L in self.ring_layouts], dtype=np.int64)
        # integrated causality (docs/model.md §3.11): per dynamic bearing Z inner δ, Z outer δ, Z pocket e
        self.contact_layouts: list[ContactStateLayout | None] = [None] * len(self.bearings)
        if cfg.contact.causality == "integrated":
            for i, b in enumerate(self.bearings):
                self.contact_layouts[i] = ContactStateLayout(b.params.Z, off)
                off += self.contact_layouts[i].size
        self.contact_offsets = np.array([-1 if L is None else L.offset for L in self.contact_layouts], dtype=np.int64)
        self.size = off + 2   # W_in, W_diss
        self.sensor_angles = np.radians(np.asarray(sensor_angles, dtype=float))
        self.drive = drive or Drive()
        # the operating load in force (docs/model.md §2.5): static radial force F_X, F_Y (N) at the
        # load section, brake torque T_b (N m); the scenario's from the start, changed at run time
        self.operating_load: tuple[float, float, float] = (*cfg.load.force, cfg.load.brake_torque)
        self.damaged = np.array([b.has_damage_site and cfg.damage.enabled for b in self.bearings], dtype=np.bool_)
        self._model: SystemModel | None = None
        self._assembly_rhs = KernelEntry(assembly_rhs)   # :meth:`rhs`'s call, dispatched once per model
        self.buffers = self.rhs_buffers()
        # the outputs of the last :meth:`rhs` (views of ``buffers``)
        self.contacts = self.buffers.contacts
        self.bearing_out = self.buffers.bearing_out
        self.sensors = self.buffers.sensors
        self.ring_forces = self.buffers.ring_forces

    def kernel_model(self, probe_shapes: Array | None = None) -> SystemModel:
        """The constants the kernels read (:class:`~rotor_rig.model.system_model.SystemModel`),
        with the displacement probes at the sections whose shape rows are ``probe_shapes``
        (n_p, n) (default: the bearing sections). Rebuilt after :meth:`set_damage_site`."""
        if self._model is None:
            self._model = kernel_model(self.rotor.params, self.rotor.bearing_shapes, self.bearings, self.rings,
                                       self.ring_offsets, self.sensor_angles, self.rotor.bearing_shapes,
                                       self.contact_offsets)
        if probe_shapes is None:
            return self._model
        return self._model._replace(probe_shapes=np.ascontiguousarray(probe_shapes, dtype=float))

    def kernel_drive(self) -> DriveInputs:
        """The inputs in force (:class:`~rotor_rig.model.system_model.DriveInputs`): the spall
        switch, :attr:`drive` and :attr:`operating_load`."""
        d, load = self.drive, self.operating_load
        return DriveInputs(self.damaged, bool(d.prescribed), float(d.torque), float(d.speed_start),
                           float(d.speed_end), float(d.ramp_start), float(d.ramp_time), float(load[0]),
                           float(load[1]), float(load[2]))

    def rhs_buffers(self) -> RhsOutputs:
        """Fresh output buffers for :func:`assembly_rhs`, with the accelerometer values at the
        sensor angles (the steppers make their own, without: docs/engine.md §2.3)."""
        return rhs_outputs(self.size, len(self.bearings), self.cfg.bearing.ball_count, self.sensor_angles.size,
                           self.rotor.layout.n, max([r.size for r in self.rings] + [1]), CONTACT_COLS)

    @property
    def quasi_static(self) -> bool:
        """True when the bearings are the quasi-static model (``bearing.ball_model``)."""
        return all(b.quasi_static for b in self.bearings)

    def ring_slices(self, i: int) -> tuple[slice, slice]:
        """(q, q̇) slices of ring i in the state vector."""
        L = self.ring_layouts[i]
        return L.q, L.qd

    def set_load(self, force: tuple[float, float], brake_torque: float) -> None:
        """Static radial load (F_X, F_Y) in N at the load section and the brake's torque T_b
        (N m, opposing the spin) from now on (:attr:`operating_load`)."""
        self.operating_load = (float(force[0]), float(force[1]), float(brake_torque))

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
        self._model = None
        self.set_damage(on)

    @property
    def integrated(self) -> bool:
        """True when the contacts' δ are states (``contact.causality: integrated``)."""
        return bool(np.any(self.contact_offsets >= 0))

    def contact_slices(self, i: int) -> tuple[slice, slice, slice]:
        """(δ_inner, δ_outer, e_pocket) slices of bearing i's contact states (integrated
        causality; raises ValueError without them)."""
        L = self.contact_layouts[i]
        if L is None:
            raise ValueError("no contact states: contact.causality is geometric")
        return L.inner, L.outer, L.pocket

    def contact_drift(self, t: float, y: Array) -> Array:
        """Each contact's drift δ_state − δ_geometric (n_b, Z, 4: inner, outer, pocket +, −; m)
        at state ``y``; zero in the geometric causality (docs/model.md §3.11)."""
        self.rhs(t, y)
        return self.contacts[:, :, :, OUT_DRIFT].copy()

    def with_contact_drift(self, t: float, y: Array, drift: Array) -> Array:
        """A copy of ``y`` whose contact states differ from the geometric values of its bodies'
        positions by ``drift`` (as :meth:`contact_drift` gives it)."""
        y = y.copy()
        if not self.integrated:
            return y
        now = self.contact_drift(t, y)
        for i in range(len(self.bearings)):
            if self.contact_offsets[i] < 0:
                continue
            si, so, se = self.contact_slices(i)
            for sl, c in ((si, CONTACT_INNER), (so, CONTACT_OUTER), (se, CONTACT_POCKET_PLUS)):
                y[sl] += drift[i, :, c] - now[i, :, c]
        return y

    def with_geometric_contact_states(self, t: float, y: Array) -> Array:
        """A copy of ``y`` whose contact states are the geometric values of its bodies'
        positions (no drift): how every start state of the integrated causality begins."""
        if not self.integrated:
            return y.copy()
        return self.with_contact_drift(t, y, np.zeros((len(self.bearings), self.cfg.bearing.ball_count, 4)))

    def paper_start(self, omega: float = 0.0) -> Array:
        """Paper §5: everything at rest and undeformed, preloaded contacts, centred pockets (with
        integrated contacts: their δ at the preload approach, the pockets' e at 0, i.e. each wall
        half the clearance away)."""
        y = np.zeros(self.size)
        y[self.rotor.layout.omega] = omega
        for b in self.bearings:
            b.paper_start(y)
        return self.with_geometric_contact_states(0.0, y)

    def rolling(self, y: Array, omega: float) -> Array:
        """A copy of start state ``y`` with the rotor spinning at ``omega`` rad/s and every
        bearing rolling without slip (docs/model.md §3.8): a run at constant speed starts on
        its operating point instead of spinning up."""
        y = y.copy()
        y[self.rotor.layout.omega] = omega
        for b in self.bearings:
            b.set_rolling(y, omega)
        return self.with_geometric_contact_states(0.0, y)

    def static_start(self, tol: float = 1e-10) -> Array:
        """Static equilibrium at rest under gravity, the preload or clearance and the static
        radial load (``load.*``) of :attr:`operating_load` (docs/model.md §3.8).

        Solved for the rotor coordinates and each cage centre with SciPy's hybrid Newton on
        the model's own force kernels; inside each residual every ball's radial position (on
        its nominal pocket angle) is its own one-dimensional equilibrium between its two race
        contacts and its weight, found by bisection on the same kernels (all balls at once).
        A ball the rings do not squeeze — with radial clearance, or a load that takes a ball's
        preload away — rests on the race its weight pushes it onto (the lower one), and one whose
        weight is tangential (a horizontal ball) ends against one race with no force: the ball
        set's free balls have no equilibrium of their own to solve for, and a Newton step over
        them would be singular. The balls' tangential equilibrium is not imposed: at rest
        μ(0) = 0, so the tangential weight of a ball (m_b g ≈ 8.5 mN) can only be carried by a
        pocket wall; the balls start centred in their pockets and settle onto a wall in the
        first milliseconds, as on a real rig at standstill. The rotor's spin angle is set so
        that the resultant imbalance hangs along gravity (the stable rest position; docs/model.md
        §1's body angles are relative to it). With a clearance the solve starts from the rotor's
        sag on stiff linear springs shifted by half the clearance and, where a light load on one
        or two balls defeats it, continues from a heavier load taken off in steps. Raises
        RuntimeError if the solve fails.
        """
        from scipy.optimize import root

        y0 = self.paper_start()
        L = self.rotor.layout
        y0[L.theta] = self.rotor.hanging_angle()
        n = L.n
        balls = [(b, np.cos(b.pocket_angle), np.sin(b.pocket_angle))
                 for b in self.bearings if not b.quasi_static]   # a quasi-static bearing has no ball states
        M = self.rotor.M_total
        # the bracket of a ball's radial offset from the pitch circle (m): both race contacts
        # overlapping far past any static load at its two ends
        reach = 50e-6 + self.cfg.bearing.clearance + 2 * max(self.cfg.contact.preload_approach_inner,
                                                             self.cfg.contact.preload_approach_outer)

        # every dynamic bearing's balls as one set: their state indices, pocket directions, pitch
        # radii and masses, concatenated (the same arithmetic per ball as bearing by bearing)
        every = np.arange(self.size)
        ball_x, ball_y, ball_vx, ball_vy = (np.concatenate([every[getattr(b.layout, k)] for b, _, _ in balls] or
                                                           [np.zeros(0, dtype=np.int64)])
                                            for k in ("x", "y", "vx", "vy"))
        ball_cos, ball_sin, ball_pitch, ball_mass = (np.concatenate(v or [np.zeros(0)]) for v in (
            [c for _, c, _ in balls], [s_ for _, _, s_ in balls],
            [np.full(b.params.Z, b.pitch_radius) for b, _, _ in balls],
            [np.full(b.params.Z, b.params.m_b) for b, _, _ in balls]))
        integrated = self.integrated

        def place(y: Array, offset: Array) -> Array:
            y = y.copy()
            r = ball_pitch + offset
            y[ball_x] = r * ball_cos
            y[ball_y] = r * ball_sin
            return self.with_geometric_contact_states(0.0, y) if integrated else y

        def ball_forces(y: Array) -> Array:
            dy = self.rhs(0.0, y)
            return ball_mass * (dy[ball_vx] * ball_cos + dy[ball_vy] * ball_sin)

        def settle_balls(y: Array) -> Array:
            # each ball's outward radial force falls monotonically with its outward offset:
            # bisection to the float resolution of the bracket, every ball in one kernel call
            lo = np.full(ball_x.size, -reach)
            hi = np.full(ball_x.size, reach)
            for _ in range(64):
                mid = 0.5 * (lo + hi)
                out = ball_forces(place(y, mid)) > 0.0   # pushed outward: the root is further out
                lo[out] = mid[out]
                hi[~out] = mid[~out]
            return place(y, 0.5 * (lo + hi))

        def unpack(u: Array) -> Array:
            y = y0.copy()
            y[L.qX] = u[:n] * 1e-3
            y[L.qY] = u[n:2 * n] * 1e-3
            for k, (b, _, _) in enumerate(balls):
                y[b.layout.cage_centre] = u[2 * n + 2 * k:2 * n + 2 * k + 2] * 1e-6
            return settle_balls(y)

        def residual(u: Array) -> Array:
            dy = self.rhs(0.0, unpack(u))
            out = [M @ dy[L.vX], M @ dy[L.vY]]  # generalized forces (N)
            out += [b.params.m_c * dy[b.layout.cage_centre_vel] for b, _, _ in balls]
            return np.concatenate(out)

        centred = np.zeros(2 * n + 2 * len(balls))

        def first_guess(ext: Array) -> Array:
            # with clearance the centred rotor touches nothing and the Newton step is singular:
            # start from the rotor's sag on stiff linear bearing springs under the external
            # forces ``ext`` (the residual at the centred start), shifted by half the clearance at
            # each bearing along its deflection
            u = centred.copy()
            if self.cfg.bearing.clearance == 0.0:
                return u
            S = self.rotor.bearing_shapes
            stiff = self.rotor.params.K + 1e8 * S.T @ S      # N/m, about a loaded contact pair's slope
            q = [np.linalg.solve(stiff, ext[:n]), np.linalg.solve(stiff, ext[n:2 * n])]
            d = np.array([S @ q[0], S @ q[1]])                # (2, bearings) section deflections (m)
            shift = 0.5 * self.cfg.bearing.clearance * d / np.maximum(np.hypot(*d), 1e-300)
            for k in range(2):
                u[k * n:(k + 1) * n] = (q[k] + np.linalg.lstsq(S, shift[k], rcond=None)[0]) * 1e3
            return u

        def jacobian(u: Array) -> Array:
            # forward differences with an absolute step (1 nm on the rotor, 1 pm on a cage):
            # MINPACK's relative step vanishes on unknowns that start at zero or near it
            f0, step = residual(u), 1e-6
            cols = []
            for j in range(u.size):
                du = u.copy()
                du[j] += step
                cols.append((residual(du) - f0) / step)
            return np.array(cols).T

        def solve(u0: Array) -> tuple[Array, Array, str]:
            sol = root(residual, u0, jac=jacobian, method="hybr", tol=tol)
            # a light load on a few balls leaves the rotor's sideways direction soft (a pendulum on
            # the loaded balls), where the trust region can stall short of the tolerance: Newton
            # steps by least squares, backtracking, finish it
            u, r = sol.x, residual(sol.x)
            for _ in range(20):
                if np.abs(r).max() <= 1e-6:   # N
                    break
                step = np.linalg.lstsq(jacobian(u), r, rcond=None)[0]
                for _ in range(30):
                    trial = residual(u - step)
                    if np.linalg.norm(trial) < np.linalg.norm(r):
                        u, r = u - step, trial
                        break
                    step *= 0.5
                else:
                    break
            return u, r, sol.message

        # the forces' scale: the weight and load at the centred start (N). Resting on one ball a
        # bearing is near neutral sideways (stiffness ~ the load over the rings' radii, 10⁴ N/m
        # under the weight alone), where a residual of 10⁻⁴ of the weight is still well short of
        # a µm from the equilibrium
        external = residual(centred)
        scale = float(np.abs(external).max())

        def converged(r: Array) -> bool:
            return bool(np.all(np.isfinite(r)) and np.abs(r).max() <= max(1e-6, 1e-4 * scale))

        u, r, message = solve(first_guess(external))
        if not converged(r) and self.cfg.bearing.clearance > 0.0:
            # continuation: under a heavier load along the same line the zone is wider and the
            # solve well conditioned; the extra load is then taken off in steps, each solve
            # starting from the last
            load = self.operating_load
            weight = np.sum(static_bearing_loads(self.cfg), axis=0) - np.asarray(self.cfg.load.force)   # N
            down = weight + np.asarray(load[:2])
            down = down / max(float(np.hypot(*down)), 1e-300)
            try:
                for k, extra in enumerate((500.0, 250.0, 120.0, 60.0, 30.0, 15.0, 0.0)):   # N
                    self.operating_load = (load[0] + extra * down[0], load[1] + extra * down[1], load[2])
                    u, r, message = solve(first_guess(residual(centred)) if k == 0 else u)
            finally:
                self.operating_load = load
        if not converged(r):
            raise RuntimeError(f"static equilibrium not found: {message}")
        return unpack(u)

    def rhs(self, t: float, y: Array) -> Array:
        """dy/dt at (t, y) (a new array); the outputs stay in :attr:`buffers`. ``t`` and ``y`` go
        to the kernel as a float and a contiguous float array (:func:`kernel_time_state`)."""
        t, y = kernel_time_state(t, y)
        model = self.kernel_model()
        self._assembly_rhs((model, self.buffers), t, y, model, self.kernel_drive(), self.buffers)
        return self.buffers.dy.copy()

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
        return [(float(s @ y[L.qX]), float(s @ y[L.qY])) for s in self.rotor.bearing_shapes]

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
        return float(y[work_in_index.py_func(y.size)])

    def work_dissipated(self, y: Array) -> float:
        return float(y[work_dissipated_index.py_func(y.size)])


# --------------------------------------------------------------------------- single bearing rig

@nb.njit(cache=True)
def bearing_rig_rhs(t: float, y: Array, model: SystemModel, m_ir: float, c_ir: float, fx_ext: float, fy_ext: float,
                    gx: float, gy: float, speed_start: float, speed_end: float, ramp_start: float,
                    ramp_time: float, damaged: bool, out: RhsOutputs) -> None:
    """dy/dt of [bearing, inner ring x, y, θ, ẋ, ẏ, θ̇, W_in, W_diss] into ``out.dy``: a rigid
    inner-ring body (mass m_ir, damper c_ir to ground, external force, gravity) with a
    prescribed spin; ``model``: the one bearing on a rigid outer ring."""
    dy = out.dy
    o = bearing_size(model.bearings[0].Z)   # the inner ring's x, y, θ, ẋ, ẏ, θ̇ follow the bearing
    rx, ry, th, rvx, rvy, om = y[o], y[o + 1], y[o + 2], y[o + 3], y[o + 4], y[o + 5]
    fx, fy, tb, d, p_src, _, _, _ = bearing_dynamics(model, 0, t, y, rx, ry, rvx, rvy, th, om, damaged, 0,
                                                     model.bearings[0].Z, True, out.held, out.held_forces, dy,
                                                     out.contacts, out.ring_forces, out.work)
    _, alpha = smooth_speed_profile(t, speed_start, speed_end, ramp_start, ramp_time)
    dy[o] = rvx
    dy[o + 1] = rvy
    dy[o + 2] = om
    dy[o + 3] = (fx + fx_ext + m_ir * gx - c_ir * rvx) / m_ir
    dy[o + 4] = (fy + fy_ext + m_ir * gy - c_ir * rvy) / m_ir
    dy[o + 5] = alpha
    # the drive holds the prescribed spin against the bearing torque (massless spin)
    # + the damage velocity source (§3.5)
    dy[work_in_index(y.size)] = -tb * om + fx_ext * rvx + fy_ext * rvy + p_src
    dy[work_dissipated_index(y.size)] = d + c_ir * (rvx * rvx + rvy * rvy)


class BearingRig:
    """One bearing (rigid outer ring) on a rigid inner-ring body with prescribed spin and a
    constant external load (N) — the bearing's own test stand (docs/model.md §3.9).

    State: bearing (:class:`~rotor_rig.model.state_layout.BearingLayout`), inner ring x, y, θ,
    ẋ, ẏ, θ̇, W_in, W_diss.
    """

    def __init__(self, cfg: RigConfig, load: tuple[float, float] = (0.0, 0.0), inner_ring_mass: float = 0.5,
                 inner_ring_damping: float = 0.0, drive: Drive | None = None, gravity: bool = False,
                 bearing_index: int | None = None, damaged: bool | None = None) -> None:
        if cfg.contact.causality == "integrated":
            raise ValueError("BearingRig: contact.causality integrated needs the rotor-bearing system's contact states")
        index = cfg.damage.bearing_index if bearing_index is None else bearing_index
        self.bearing = Bearing(cfg, index, gravity=gravity)
        # floats and a bool, whatever the caller passed: one compiled signature (docs/engine.md §8)
        self.load = (float(load[0]), float(load[1]))
        self.m_ir = float(inner_ring_mass)
        self.c_ir = float(inner_ring_damping)
        self.gravity = tuple(float(g) for g in cfg.gravity.vector) if gravity else (0.0, 0.0)
        drive = drive or Drive.constant_speed(0.0)
        if not drive.prescribed:
            raise ValueError("BearingRig needs a prescribed spin (Drive mode 'speed')")
        self.drive = drive
        self.damaged = bool(cfg.damage.enabled if damaged is None else damaged)
        self.ir = self.bearing.layout.size
        self.size = self.ir + 8
        Z = cfg.bearing.ball_count
        self.model = kernel_model(None, np.zeros((1, 0)), [self.bearing], [None], np.zeros(1, dtype=np.int64),
                                  np.zeros(0), np.zeros((0, 0)))
        self.buffers = rhs_outputs(self.size, 1, Z, 0, 0, 1, CONTACT_COLS)
        self._rhs = KernelEntry(bearing_rig_rhs)   # :meth:`rhs`'s call, dispatched once per model
        self.contacts = self.buffers.contacts[0]   # (Z, 4, CONTACT_COLS) of the last rhs

    def paper_start(self) -> Array:
        y = np.zeros(self.size)
        self.bearing.paper_start(y)
        y[self.ir + 5] = self.drive.speed_start
        return y

    def rhs(self, t: float, y: Array) -> Array:
        """dy/dt at (t, y) (a new array); the outputs stay in :attr:`buffers`."""
        t, y = kernel_time_state(t, y)
        d = self.drive
        self._rhs((self.model, self.buffers), t, y, self.model, self.m_ir, self.c_ir, self.load[0], self.load[1],
                  self.gravity[0], self.gravity[1], float(d.speed_start), float(d.speed_end), float(d.ramp_start),
                  float(d.ramp_time), bool(self.damaged), self.buffers)
        return self.buffers.dy.copy()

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
        return float(y[work_in_index.py_func(y.size)])

    def work_dissipated(self, y: Array) -> float:
        return float(y[work_dissipated_index.py_func(y.size)])
