"""The engine's raw streams, defined once (docs/engine.md §4): every channel's name, unit and
column, for the Engine (names and units of its sample blocks), the recording kernel
(:func:`~rotor_rig.engine.recording.record_step` writes by the column constants here) and
everything downstream (topics, MCAP, figures read the names).

A stream is fixed channels, then a group per bearing (``{b}`` is the bearing number), then —
for the internals — every outer-ring coordinate. Adding a channel is one entry in its tuple
here and one write in the recording kernel, at the column named here.
"""

from __future__ import annotations

__all__ = ["ACCELEROMETER_PER_SENSOR", "DISPLACEMENT_PROBES", "INTERNALS_PER_BEARING", "SPEED_FIXED",
           "SPEED_PER_BEARING", "TACHOMETER", "stream_layout"]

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


def stream_layout(n_bearings: int, sensor_angles_deg: tuple[float, ...],
                  ring_coordinates: list[tuple[str, ...]]) -> dict[str, tuple[tuple[str, ...], tuple[str, ...]]]:
    """(names, units) of every stream: ``accelerometer``, ``displacement``, ``speed``,
    ``internals``, ``tachometer``; ``ring_coordinates``: the coordinate names of each bearing's outer ring.

    Examples
    --------
    >>> stream_layout(2, (0.0,), [(), ()])["speed"][0]
    ('rotor_angle', 'rotor_speed', 'motor_torque', 'cage1_angle', 'cage1_speed', 'cage2_angle', 'cage2_speed')
    """
    bearings = range(1, n_bearings + 1)
    acc = [(n.format(b=b, angle=f"{a:g}"), u) for b in bearings for a in sensor_angles_deg
           for n, u in ACCELEROMETER_PER_SENSOR]
    probes = [DISPLACEMENT_PROBES[0]] + [DISPLACEMENT_PROBES[1].format(b=b) for b in bearings]
    disp = [(f"{p}_{ax}", "m") for p in probes for ax in "xy"]
    speed = list(SPEED_FIXED) + [(n.format(b=b), u) for b in bearings for n, u in SPEED_PER_BEARING]
    internals = [(n.format(b=b), u) for b in bearings for n, u in INTERNALS_PER_BEARING]
    for b, coords in zip(bearings, ring_coordinates, strict=True):
        internals += [(f"ring{b}_{c}", "m") for c in coords]
    return {name: (tuple(c[0] for c in chans), tuple(c[1] for c in chans))
            for name, chans in (("accelerometer", acc), ("displacement", disp), ("speed", speed),
                                ("internals", internals), ("tachometer", TACHOMETER))}
