"""The engine's streams, defined once (docs/engine.md §4): :data:`STREAMS`, one row per stream —
its name, its channels (name, unit), the raw record it is produced from, the ``simulation.*``
key of its rate, its anti-aliasing window, the named steps before and after its decimation
(:mod:`rotor_rig.engine.stream_steps`) and where the jobs keep it. The Engine builds its
decimation chains and sample blocks from it, the sim node its stream topics (with
:mod:`rotor_rig.nodes.rig_topics`), the data set's run files, the run job's streams file and
the sweep's size estimate their streams; the recording kernel
(:func:`~rotor_rig.engine.recording.record_step`) writes the raw records by the column
constants here.

A stream's channels are fixed channels, then a group per bearing (``{b}`` is the bearing
number), then — for the internals — every outer-ring coordinate. Adding a channel is one entry
in its tuple here and one write in the recording kernel, at the column named here; adding a
stream is one row of :data:`STREAMS` and its producer: a raw record the kernel writes, or a
named step (:mod:`rotor_rig.engine.stream_steps`) on the columns of one.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import TYPE_CHECKING, Literal

if TYPE_CHECKING:
    from ..config.schema import SimulationConfig

__all__ = ["ACCELEROMETER_PER_SENSOR", "DISPLACEMENT_PROBES", "INTERNALS_PER_BEARING", "SPEED_FIXED",
           "SPEED_PER_BEARING", "STREAMS", "TACHOMETER", "Stream", "stream", "stream_layout"]

# (name, unit); per-bearing names carry {b}, per-sensor names {angle}
ACCELEROMETER_PER_SENSOR = (("bearing{b}_{angle}deg_radial", "m/s^2"), ("bearing{b}_{angle}deg_tangential", "m/s^2"))
DISPLACEMENT_PROBES = ("disc", "inner_ring{b}")   # x, y of each, m: the disc, then each inner ring
# the once-per-revolution key-phasor, at the accelerometer rate (docs/engine.md §4)
TACHOMETER = (("tachometer", "V"),)
SPEED_FIXED = (("rotor_angle", "rad"), ("rotor_speed", "rad/s"), ("motor_torque", "N m"))
SPEED_PER_BEARING = (("cage{b}_angle", "rad"), ("cage{b}_speed", "rad/s"))
# the train's torque and traction balance (docs/model.md §3.3, §3.4): on the cage, the guidance's
# rotational damping c_r(θ̇ − θ̇_c) and the balls' push through the pockets; at the inner race,
# the sum of the loads N⁺, the sum of the tractions |F_t|, the loaded race contacts past the
# friction peak (μ′ < 0: sliding), the damage velocity source's power, and the inner contacts'
# mean drift δ_state − δ_geometric (integrated causality, docs/model.md §3.11; 0 otherwise)
INTERNALS_PER_BEARING = (("bearing{b}_force_x", "N"), ("bearing{b}_force_y", "N"), ("cage{b}_x", "m"),
                         ("cage{b}_y", "m"), ("bearing{b}_max_slip", "m/s"),
                         ("cage{b}_guidance_torque", "N m"), ("cage{b}_pocket_torque", "N m"),
                         ("bearing{b}_inner_load", "N"), ("bearing{b}_inner_traction", "N"),
                         ("bearing{b}_sliding_contacts", "-"), ("bearing{b}_damage_power", "W"),
                         ("bearing{b}_inner_drift", "m"))


def _column(channels: tuple, name: str) -> int:
    return [c[0] for c in channels].index(name)


# columns the recording kernel writes (numba reads module constants at compile time)
SPEED_ANGLE = _column(SPEED_FIXED, "rotor_angle")
SPEED_SPEED = _column(SPEED_FIXED, "rotor_speed")
SPEED_TORQUE = _column(SPEED_FIXED, "motor_torque")
SPEED_N_FIXED = len(SPEED_FIXED)
SPEED_CAGE_ANGLE = _column(SPEED_PER_BEARING, "cage{b}_angle")
SPEED_CAGE_SPEED = _column(SPEED_PER_BEARING, "cage{b}_speed")
SPEED_N_PER_BEARING = len(SPEED_PER_BEARING)
INT_FORCE_X = _column(INTERNALS_PER_BEARING, "bearing{b}_force_x")
INT_FORCE_Y = _column(INTERNALS_PER_BEARING, "bearing{b}_force_y")
INT_CAGE_X = _column(INTERNALS_PER_BEARING, "cage{b}_x")
INT_CAGE_Y = _column(INTERNALS_PER_BEARING, "cage{b}_y")
INT_MAX_SLIP = _column(INTERNALS_PER_BEARING, "bearing{b}_max_slip")
INT_GUIDANCE_TORQUE = _column(INTERNALS_PER_BEARING, "cage{b}_guidance_torque")
INT_POCKET_TORQUE = _column(INTERNALS_PER_BEARING, "cage{b}_pocket_torque")
INT_INNER_LOAD = _column(INTERNALS_PER_BEARING, "bearing{b}_inner_load")
INT_INNER_TRACTION = _column(INTERNALS_PER_BEARING, "bearing{b}_inner_traction")
INT_SLIDING = _column(INTERNALS_PER_BEARING, "bearing{b}_sliding_contacts")
INT_DAMAGE_POWER = _column(INTERNALS_PER_BEARING, "bearing{b}_damage_power")
INT_INNER_DRIFT = _column(INTERNALS_PER_BEARING, "bearing{b}_inner_drift")
INT_N_PER_BEARING = len(INTERNALS_PER_BEARING)
ACC_RADIAL = _column(ACCELEROMETER_PER_SENSOR, "bearing{b}_{angle}deg_radial")
ACC_TANGENTIAL = _column(ACCELEROMETER_PER_SENSOR, "bearing{b}_{angle}deg_tangential")
ACC_N_PER_SENSOR = len(ACCELEROMETER_PER_SENSOR)


Channels = list[tuple[str, str]]


def _accelerometer(n_bearings: int, sensor_angles_deg: tuple[float, ...],
                   ring_coordinates: list[tuple[str, ...]]) -> Channels:
    return [(n.format(b=b, angle=f"{a:g}"), u) for b in range(1, n_bearings + 1) for a in sensor_angles_deg
            for n, u in ACCELEROMETER_PER_SENSOR]


def _displacement(n_bearings: int, sensor_angles_deg: tuple[float, ...],
                  ring_coordinates: list[tuple[str, ...]]) -> Channels:
    probes = [DISPLACEMENT_PROBES[0]] + [DISPLACEMENT_PROBES[1].format(b=b) for b in range(1, n_bearings + 1)]
    return [(f"{p}_{ax}", "m") for p in probes for ax in "xy"]


def _speed(n_bearings: int, sensor_angles_deg: tuple[float, ...],
           ring_coordinates: list[tuple[str, ...]]) -> Channels:
    return list(SPEED_FIXED) + [(n.format(b=b), u) for b in range(1, n_bearings + 1) for n, u in SPEED_PER_BEARING]


def _internals(n_bearings: int, sensor_angles_deg: tuple[float, ...],
               ring_coordinates: list[tuple[str, ...]]) -> Channels:
    bearings = range(1, n_bearings + 1)
    internals = [(n.format(b=b), u) for b in bearings for n, u in INTERNALS_PER_BEARING]
    for b, coords in zip(bearings, ring_coordinates, strict=True):
        internals += [(f"ring{b}_{c}", "m") for c in coords]
    return internals


def _tachometer(n_bearings: int, sensor_angles_deg: tuple[float, ...],
                ring_coordinates: list[tuple[str, ...]]) -> Channels:
    return list(TACHOMETER)


@dataclass(frozen=True)
class Stream:
    """One stream of the engine (a row of :data:`STREAMS`).

    Attributes
    ----------
    name : str
        The stream's name: the key of its sample blocks, its topic's, its dataset's in a run file.
    channels : Callable
        ``(n_bearings, sensor_angles_deg, ring_coordinates)`` → its channels, [(name, unit)].
    record : str
        The raw record (a field of :class:`~rotor_rig.engine.recording.StepRecords`) it is
        produced from, one row per integrator step.
    columns : slice or None
        Its columns of that record; None: the whole record, whose columns are this stream's
        channels (the record's width is their number).
    decimation : str or None
        The ``simulation.*`` key that gives its rate: accelerometer samples per output sample
        (None: at the accelerometer rate).
    window : {"kaiser", "bartlett"}
        Its anti-aliasing (:class:`~rotor_rig.engine.sensors.DecimationChain`): the sharp
        linear-phase low-pass, or interval averaging (one sample of delay).
    before : tuple of str
        Steps (:data:`~rotor_rig.engine.stream_steps.STEPS`) on its record's rows at the
        integrator's rate, in order, before the decimation.
    after : tuple of str
        Steps on its output samples, in order.
    run_file : {"polyphase", "hold", "native"} or None
        In a data set's run file (docs/datasets.md §2), and how an export at another rate
        resamples it: polyphase filtering, the level at each new instant (an acquisition card's
        sampling of a pulse train), or not at all (kept at its rate); None: not in the file.
    runup_file : bool
        In the run job's ``<case>_streams.npz`` (the run-up's summary and figures read it).
    """
    name: str
    channels: Callable[[int, tuple[float, ...], list[tuple[str, ...]]], Channels]
    record: str
    columns: slice | None = None
    decimation: str | None = None
    window: Literal["kaiser", "bartlett"] = "kaiser"
    before: tuple[str, ...] = ()
    after: tuple[str, ...] = ()
    run_file: Literal["polyphase", "hold", "native"] | None = None
    runup_file: bool = False

    def factors(self, sim: SimulationConfig) -> tuple[int, ...]:
        """The decimation factors from the integrator's rate to this stream's: the oversampling,
        then its ``decimation`` key's value."""
        return (sim.oversampling,) + (() if self.decimation is None else (getattr(sim, self.decimation),))

    def rate(self, sim: SimulationConfig) -> float:
        """Its output rate (Hz) under ``sim`` (the ``simulation`` section)."""
        return sim.accelerometer_rate if self.decimation is None else sim.accelerometer_rate / getattr(
            sim, self.decimation)


STREAMS = (
    # each bearing, each sensor angle, radial and circumferential: the machine's background added,
    # then the mounted sensor's resonance, at the integrator's rate; its noise floor at the output rate
    Stream("accelerometer", _accelerometer, "acc", before=("background", "resonance"), after=("sensor_noise",),
           run_file="polyphase", runup_file=True),
    Stream("displacement", _displacement, "disp", decimation="displacement_decimation", run_file="native",
           runup_file=True),
    Stream("speed", _speed, "speed", decimation="speed_decimation", window="bartlett", run_file="native",
           runup_file=True),
    Stream("internals", _internals, "internals", decimation="internals_decimation", runup_file=True),
    # the rotor angle at the accelerometer rate (interval-averaged: exact for a steady spin), then
    # the key-phasor's pulses
    Stream("tachometer", _tachometer, "speed", columns=slice(SPEED_ANGLE, SPEED_ANGLE + 1), window="bartlett",
           after=("tachometer_pulses",), run_file="hold"),
)
"""Every stream of the engine, in the order of its sample blocks (docs/engine.md §4)."""


def stream(name: str) -> Stream:
    """The row of :data:`STREAMS` named ``name`` (KeyError if none).

    Examples
    --------
    >>> stream("speed").decimation
    'speed_decimation'
    """
    for row in STREAMS:
        if row.name == name:
            return row
    raise KeyError(name)


def stream_layout(n_bearings: int, sensor_angles_deg: tuple[float, ...],
                  ring_coordinates: list[tuple[str, ...]]) -> dict[str, tuple[tuple[str, ...], tuple[str, ...]]]:
    """(names, units) of every stream of :data:`STREAMS`, by name, in its order;
    ``ring_coordinates``: the coordinate names of each bearing's outer ring.

    Examples
    --------
    >>> stream_layout(2, (0.0,), [(), ()])["speed"][0]
    ('rotor_angle', 'rotor_speed', 'motor_torque', 'cage1_angle', 'cage1_speed', 'cage2_angle', 'cage2_speed')
    """
    layout = {}
    for row in STREAMS:
        chans = row.channels(n_bearings, sensor_angles_deg, ring_coordinates)
        layout[row.name] = (tuple(n for n, _ in chans), tuple(u for _, u in chans))
    return layout
