"""The simulation engine: owns the state of the assembled rig and advances it in chunks.

``Engine.advance(duration)`` runs the configured integrator (its stepper,
:mod:`rotor_rig.engine.steppers`) for a whole number of steps and returns the sensor
samples produced in that chunk, already anti-aliased and decimated
(:mod:`rotor_rig.engine.sensors`). Inputs (motor torque, a prescribed speed profile, the
spall switch) may change between chunks. Runs are deterministic: the same config and
inputs give bit-identical outputs, whatever the chunking. A numerical failure (non-finite
state) raises :class:`NumericalFailure` and leaves the engine exactly as it was before the
chunk.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, replace

import numpy as np
from numpy.typing import NDArray

from ..config import ConfigError, RigConfig, with_changes
from ..model.assembly import RotorBearingSystem
from ..model.contact import CONTACT_INNER, CONTACT_OUTER, OUT_SLIP
from ..model.rotor import Drive
from .recording import StepRecords, record_step
from .sensors import DecimationChain, SampleBlock
from .steppers import stepper_for
from .stream_steps import STEPS, ChunkRecords, StreamStep
from .streams import STREAMS, Stream, stream_layout

__all__ = ["Chunk", "Engine", "EngineSnapshot", "NumericalFailure"]

Array = NDArray[np.float64]


class NumericalFailure(RuntimeError):
    """The state became non-finite; the engine was rolled back to the start of the chunk."""


@dataclass
class EngineSnapshot:
    y: Array
    step: int
    integrator_state: tuple   # what the stepper carries between chunks (:meth:`Stepper.state`)
    drive: Drive
    damaged: Array
    energy_offset: float
    load: tuple[float, float, float]   # the operating load in force (RotorBearingSystem.operating_load)
    decimators: list          # each stream's decimation chain's state, in the order of STREAMS
    steps: list               # each stream step's state (:mod:`~rotor_rig.engine.stream_steps`), in order


@dataclass(frozen=True)
class Chunk:
    """What one ``advance`` produced: sample blocks by stream name, and the time reached."""
    t_end: float
    blocks: dict[str, SampleBlock]


class Engine:
    """Assembled rig (rotor + 2 bearings + outer rings) on the configured integrator (``stepper``).

    Its streams are those of :data:`~rotor_rig.engine.streams.STREAMS` (docs/engine.md §4):
    each chunk has a sample block of every row, its raw record through the row's steps and
    decimation chain; ``streams`` holds their (names, units) by name.
    """

    def __init__(self, cfg: RigConfig, start: str | None = None, speed: float = 0.0) -> None:
        """``start``: ``paper`` | ``static_equilibrium`` (default ``scenario.start``); ``speed``
        (rad/s): that start rolling at this shaft speed (:meth:`RotorBearingSystem.rolling`)."""
        self.cfg = cfg        # the scenario the engine was built from (what :meth:`reset` returns to)
        self.config = cfg     # the config in force: the scenario with the run-time load and spall geometry
        sim = cfg.simulation
        self.system = RotorBearingSystem(cfg, drive=Drive(), sensor_angles=sim.sensor_angles_deg)
        self.h = sim.step
        self.rate_internal = sim.accelerometer_rate * sim.oversampling
        start = start or cfg.scenario.start
        if start == "static_equilibrium":   # of the undamaged rig: a pit edge has no smooth equilibrium
            self.system.set_damage(False)
            self._y0 = self.system.static_start()
        else:
            self._y0 = self.system.paper_start()
        if speed != 0.0:
            self._y0 = self.system.rolling(self._y0, float(speed))
        rotor = self.system.rotor
        self._probes = np.ascontiguousarray(np.vstack([rotor.section_shape(cfg.rotor.discs[0].position),
                                                       rotor.bearing_shapes]))
        if sim.integrator == "rosenbrock_w2" and any(b.quasi_static for b in self.system.bearings):
            # a config changed past its validation (dataclasses.replace): the same rule
            raise ConfigError("simulation.integrator", sim.integrator,
                              "needs bearing.ball_model dynamic (quasi-static bearings use linearly_implicit_euler)")
        self.stepper = stepper_for(sim.integrator, self.system, self.h, sim.jacobian_every)
        self.streams = stream_layout(len(self.system.bearings), sim.sensor_angles_deg,
                                     [ring.coordinate_names for ring in self.system.rings])
        # each raw record's width: the channels of the stream that is the whole record
        self._widths = {row.record: len(self.streams[row.name][0]) for row in STREAMS if row.columns is None}
        self._dec: dict[str, DecimationChain] = {}
        self._before: dict[str, list[StreamStep]] = {}
        self._after: dict[str, list[StreamStep]] = {}
        for row in STREAMS:
            channels = len(self.streams[row.name][0])
            chain = DecimationChain(self.rate_internal, row.factors(sim), channels, window=row.window)
            self._dec[row.name] = chain
            self._before[row.name] = _steps(row.before, cfg, self.rate_internal, channels)
            self._after[row.name] = _steps(row.after, cfg, chain.rate_out, channels)
        self.reset()

    # -- state ---------------------------------------------------------------------------
    def reset(self) -> None:
        """Back to the initial state (t = 0), inputs cleared, the spall as configured."""
        self.y = self._y0.copy()
        self.step = 0
        self.stepper.reset()
        self.system.drive = Drive()
        self.config = replace(self.config, load=self.cfg.load)   # the spall's geometry stays
        self.system.set_load(self.cfg.load.force, self.cfg.load.brake_torque)
        self.system.set_damage(self.cfg.damage.enabled)
        self.y = self.system.with_geometric_contact_states(0.0, self.y)   # the spall's geometry included
        self._e0 = self.system.energy(0.0, self.y)
        self._e_offset = 0.0   # energy put in by switching the spall (the potential jumps)
        first = self._record_now()
        for row in STREAMS:
            for step in self._before[row.name] + self._after[row.name]:
                step.reset(first[row.name])
            self._dec[row.name].reset(first[row.name])

    @property
    def output_delay(self) -> float:
        """Longest delay (s) from a state to its sample in any stream (the anti-aliasing
        filters' group delay): advance this much past an instant to have every stream's
        samples up to it."""
        return max(chain.delay for chain in self._dec.values())

    @property
    def t(self) -> float:
        """Simulated time (s)."""
        return self.step * self.h

    def _steps(self) -> list[StreamStep]:
        """Every stream's steps, in the order of STREAMS (before, then after, each)."""
        return [step for row in STREAMS for step in self._before[row.name] + self._after[row.name]]

    def snapshot(self) -> EngineSnapshot:
        return EngineSnapshot(self.y.copy(), self.step, self.stepper.state(), self.system.drive,
                              self.system.damaged.copy(), self._e_offset, self.system.operating_load,
                              [chain.state() for chain in self._dec.values()],
                              [step.state() for step in self._steps()])

    def restore(self, snap: EngineSnapshot) -> None:
        self.y = snap.y.copy()
        self.step = snap.step
        self.stepper.set_state(snap.integrator_state)
        self.system.drive = snap.drive
        self.system.damaged[:] = snap.damaged
        self._e_offset = snap.energy_offset
        self.system.operating_load = snap.load
        for chain, state in zip(self._dec.values(), snap.decimators, strict=True):
            chain.set_state(state)
        for step, state in zip(self._steps(), snap.steps, strict=True):
            step.set_state(state)

    # -- inputs --------------------------------------------------------------------------
    def set_motor_torque(self, torque: float) -> None:
        """Constant motor torque (N m) from now on; the spin is free."""
        if not math.isfinite(torque):
            raise ValueError(f"motor torque must be finite, got {torque!r}")
        self.system.drive = Drive(torque=float(torque))

    def set_speed_profile(self, w_end: float, ramp_time: float) -> None:
        """Prescribe the spin: smoothstep from the present speed to ``w_end`` rad/s over
        ``ramp_time`` s, starting now."""
        w_now = float(self.y[self.system.rotor.layout.omega])
        self.system.drive = Drive(mode="speed", speed_start=w_now, speed_end=float(w_end), ramp_time=float(ramp_time),
                                  ramp_start=self.t)

    def set_load(self, radial_force: float | None = None, direction_deg: float | None = None,
                 brake_torque: float | None = None) -> RigConfig:
        """Operating load from now on (``load.*`` keys: the static radial force in N, its direction
        in deg, the brake torque in N m; the axial position stays as configured), validated like
        the config file (ConfigError naming the key, nothing changed). Returns the config now
        in force (:attr:`config`). The radial load's work is external (W_in), so no energy offset."""
        changes = {k: v for k, v in (("radial_force", radial_force), ("direction_deg", direction_deg),
                                     ("brake_torque", brake_torque)) if v is not None}
        new = with_changes(self.config, **{f"load.{k}": v for k, v in changes.items()})
        self.system.set_load(new.load.force, new.load.brake_torque)
        self.config = new
        return new

    def set_damage(self, on: bool) -> None:
        """Switch the spall on/off (the bearing and geometry in force, see set_damage_geometry)."""
        self._change_geometry(lambda: self.system.set_damage(on))

    def _change_geometry(self, change: Callable[[], None]) -> None:
        """Apply a change of the races' geometry (the spall switched or moved), booking the
        potential's jump as energy put in; with integrated contacts each contact state moves with
        the geometry, so that its drift stays what it was (docs/model.md §3.11)."""
        before = self.energy()
        drift = self.system.contact_drift(self.t, self.y) if self.system.integrated else None
        change()
        if drift is not None:
            self.y = self.system.with_contact_drift(self.t, self.y, drift)
        self._e_offset += self.energy() - before

    def set_damage_geometry(self, **changes: object) -> RigConfig:
        """New spall geometry from ``damage.*`` keys (``bearing``, ``location``, ``depth``,
        ``width``, ``phase_deg``), validated like the config file (ConfigError naming the key,
        nothing changed); the switch stays as it is. Returns the config now in force
        (:attr:`config`; an outer-race spall counts from the load zone of the load in force)."""
        new = self.damage_geometry(**changes)
        self._change_geometry(lambda: self.system.set_damage_site(new))
        self.config = new
        return new

    def damage_geometry(self, **changes: object) -> RigConfig:
        """The config with these ``damage.*`` changes, validated (ConfigError naming the key);
        changes nothing."""
        bad = [k for k in changes if k not in ("bearing", "location", "depth", "width", "phase_deg")]
        if bad:
            raise ConfigError(f"damage.{bad[0]}", changes[bad[0]], "not a run-time damage key")
        return with_changes(self.config, **{f"damage.{k}": v for k, v in changes.items()})

    # -- health --------------------------------------------------------------------------
    def energy(self) -> float:
        """Mechanical energy of the rig now (J): kinetic, strain, Hertz, gravity."""
        return self.system.energy(self.t, self.y)

    def power_balance_residual(self) -> float:
        """(E − E0 − (W_in − W_diss)) / max(W_in, W_diss) since the last reset: the fast
        integrator's energy error relative to the work done (spall switching accounted for)."""
        w_in, w_d = self.system.work_in(self.y), self.system.work_dissipated(self.y)
        res = self.energy() - self._e0 - self._e_offset - (w_in - w_d)
        return float(res / max(abs(w_in), abs(w_d), 1e-12))

    def mean_race_slip(self) -> float:
        """Mean |slip velocity| over all race contacts now (m/s); 0 for quasi-static bearings."""
        contacts, _ = self.system.outputs(self.t, self.y)
        return float(np.abs(contacts[:, :, [CONTACT_INNER, CONTACT_OUTER], OUT_SLIP]).mean())

    @property
    def damaged(self) -> bool:
        return bool(self.system.damaged.any())

    # -- running -------------------------------------------------------------------------
    def steps_for(self, duration: float) -> int:
        n = round(duration / self.h)
        if n < 0 or abs(n * self.h - duration) > 1e-9 * max(duration, self.h):
            raise ValueError(f"duration {duration!r} s is not a whole number of steps of {self.h!r} s")
        return n

    def advance(self, duration: float) -> Chunk:
        """Advance by ``duration`` (a whole number of steps); returns the samples produced."""
        n = self.steps_for(duration)
        snap = self.snapshot()
        sysm = self.system
        records = self._records(n)
        ok = self.stepper.run(n, self.t, self.y, sysm.kernel_model(self._probes), sysm.kernel_drive(), records,
                              self.step)
        if not ok or not np.all(np.isfinite(records.acc)):
            self.restore(snap)
            raise NumericalFailure(f"non-finite state within [{self.t:.6f}, {self.t + duration:.6f}] s; "
                                   "rolled back to the start of the chunk")
        chunk = ChunkRecords(records, self.step, self.h)
        self.step += n
        blocks = {}
        for row in STREAMS:
            x = _columns(records, row)
            for step in self._before[row.name]:
                x = step.apply(x, chunk)
            chain = self._dec[row.name]
            first, data = chain.push(x)
            for step in self._after[row.name]:
                data = step.apply(data, chunk)
            names, units = self.streams[row.name]
            blocks[row.name] = SampleBlock(first / chain.rate_out, chain.rate_out, names, units, data, first)
        return Chunk(self.t, blocks)

    def _records(self, n: int) -> StepRecords:
        """Empty raw records for ``n`` steps."""
        return StepRecords(*(np.empty((n, self._widths[f])) for f in StepRecords._fields))

    def _record_now(self) -> dict[str, Array]:
        """Each stream's raw row at the present state (to prime the filters): one row of the
        recording kernel from f(t, y)'s outputs."""
        sysm = self.system
        sysm.rhs(self.t, self.y)
        rows = self._records(1)
        record_step(0, self.y, sysm.kernel_model(self._probes), sysm.buffers, sysm.drive.torque, rows)
        return {row.name: _columns(rows, row)[0] for row in STREAMS}


def _columns(records: StepRecords, row: Stream) -> Array:
    """The rows of ``records`` that stream ``row`` is produced from."""
    record = getattr(records, row.record)
    return record if row.columns is None else record[:, row.columns]


def _steps(names: tuple[str, ...], cfg: RigConfig, rate: float, channels: int) -> list[StreamStep]:
    """The steps ``names`` (:data:`~rotor_rig.engine.stream_steps.STEPS`) that ``cfg`` has, for a
    stream of ``channels`` channels at ``rate`` Hz."""
    built = (STEPS[name](cfg, rate, channels) for name in names)
    return [step for step in built if step is not None]
