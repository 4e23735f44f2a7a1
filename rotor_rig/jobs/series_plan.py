"""Run-to-failure series: a sweep file's ``series:`` expanded into snapshots (docs/datasets.md §6).

A series is one bearing recorded in short snapshots at a fixed interval of running time while
its defect grows by the base scenario's ``damage.growth`` (docs/model.md §3.14) under an
operating condition that may follow a schedule over life. Snapshot k is an independent run at
the running time t_k = k·interval: the defect at its width w(t_k), the condition the schedule
gives at t_k, the noise seed ``seed + k``; labelled with t_k, w(t_k), the over-rolling cycles
so far and the remaining life RUL = t_fail − t_k to the file's failure criterion (the width
reaching ``failure_width``). The growth is integrated in closed form across every schedule
change and snapshot time (:class:`~rotor_rig.model.damage_growth.DamageGrowth`), so each
snapshot's size is that of an uninterrupted life, however the series is run or resumed.
"""

from __future__ import annotations

import math
from typing import Any

from ..config import ConfigError, RigConfig, with_changes
from ..model.damage_growth import DamageGrowth, GrowthState, OperatingPoint

__all__ = ["MAX_SNAPSHOTS", "SCHEDULE_AXES", "SERIES_KEYS", "series_points"]

SERIES_KEYS = ("interval", "life", "failure_width", "seed", "schedule")
SCHEDULE_AXES = ("speed_rpm", "radial_load", "load_direction_deg", "brake_torque")
MAX_SNAPSHOTS = 10000


def _positive(path: str, value: Any, hi: float, unit: str) -> float:
    if (isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value)
            or not 0 < value <= hi):
        raise ConfigError(path, value, f"must be a number > 0 and ≤ {hi:g} ({unit})")
    return float(value)


def _schedule(doc: Any, base: RigConfig) -> list[tuple[float, dict[str, Any]]]:
    """[(from time s, full condition)] — each row's axes held until a later row changes them."""
    if doc is None:
        doc = [{"time": 0.0}]
    if not isinstance(doc, list) or not doc:
        raise ConfigError("series.schedule", doc, "must be a non-empty list of {time, speed_rpm, radial_load, …}")
    held = {"speed_rpm": base.scenario.target_speed_rpm, "radial_load": base.load.radial_force,
            "load_direction_deg": base.load.direction_deg, "brake_torque": base.load.brake_torque}
    rows, last = [], -1.0
    for i, row in enumerate(doc):
        where = f"series.schedule[{i}]"
        if not isinstance(row, dict) or "time" not in row:
            raise ConfigError(where, row, "must be a mapping with a time (s) and any of " + ", ".join(SCHEDULE_AXES))
        for key in row:
            if key != "time" and key not in SCHEDULE_AXES:
                raise ConfigError(f"{where}.{key}", row[key], "unknown key; allowed: time, " + ", ".join(SCHEDULE_AXES))
        t = row["time"]
        if isinstance(t, bool) or not isinstance(t, (int, float)) or not math.isfinite(t) or t < 0:
            raise ConfigError(f"{where}.time", t, "must be a number ≥ 0 (s of running time)")
        if (i == 0 and t != 0) or (i > 0 and t <= last):
            raise ConfigError(f"{where}.time", t, "the first row is at time 0, each next one later")
        held = held | {k: v for k, v in row.items() if k != "time"}
        rows.append((float(t), dict(held)))
        last = t
    return rows


def _row(schedule: list[tuple[float, dict[str, Any]]], t: float) -> int:
    """The schedule's row in force at running time ``t`` (its first row is at 0)."""
    return max(i for i, (t0, _) in enumerate(schedule) if t0 <= t)


def series_points(doc: Any, base: RigConfig, axis_value: Any) -> list[tuple[str, dict[str, Any], dict[str, Any]]]:
    """The snapshots of the sweep file's ``series`` mapping on ``base``: [(where, axis values,
    series labels)]; ``axis_value(path, axis, value)`` validates an axis value as the grid's.
    ConfigError (key named) on anything wrong, before anything runs."""
    if not isinstance(doc, dict):
        raise ConfigError("series", doc, "must be a mapping with keys " + ", ".join(SERIES_KEYS))
    for key in doc:
        if key not in SERIES_KEYS:
            raise ConfigError(f"series.{key}", doc[key], "unknown key; allowed keys: " + ", ".join(SERIES_KEYS))
    for key in ("interval", "life", "failure_width"):
        if key not in doc:
            raise ConfigError(f"series.{key}", "<missing>", "required key is missing")
    growth = base.damage.growth
    if growth.law == "none":
        raise ConfigError("damage.growth.law", "none", "a series needs a growth law in the base or its set: "
                                                       "exponential, paris or table (docs/model.md §3.14)")
    interval = _positive("series.interval", doc["interval"], 1e9, "s")
    life = _positive("series.life", doc["life"], 1e10, "s")
    failure = _positive("series.failure_width", doc["failure_width"], 5e-3, "m")
    seed = axis_value("series.seed", "seed", doc.get("seed", base.simulation.noise_seed))
    schedule = _schedule(doc.get("schedule"), base)
    for i, (_, cond) in enumerate(schedule):
        for axis, value in cond.items():
            axis_value(f"series.schedule[{i}].{axis}", axis, value)

    law = DamageGrowth(base)

    def point(cond: dict[str, Any]) -> OperatingPoint:
        cfg = with_changes(base, **{"load.radial_force": cond["radial_load"], "load.direction_deg":
                                    cond["load_direction_deg"]})
        return OperatingPoint.of(cfg, cond["speed_rpm"])

    points = [point(c) for _, c in schedule]

    def point_at(t: float) -> OperatingPoint:
        return points[_row(schedule, t)]

    n_snap = math.floor(life / interval + 1e-9) + 1
    if n_snap > MAX_SNAPSHOTS:
        raise ConfigError("series.interval", interval,
                          f"gives {n_snap} snapshots over the life; at most {MAX_SNAPSHOTS}")
    # the life, event by event: snapshot times and schedule changes, the growth exact between them
    state, t_fail = law.start(), math.inf
    states: list[GrowthState] = []
    snapshot_times = {k * interval for k in range(n_snap)}
    events = sorted(snapshot_times | {t0 for t0, _ in schedule if t0 <= life})
    for i, t in enumerate(events):
        if t > t_fail:
            break
        if t in snapshot_times:
            states.append(state)
        nxt = events[i + 1] if i + 1 < len(events) else math.inf
        if math.isinf(t_fail):
            to_fail = law.time_to_width(state, failure, point_at(t))
            if to_fail <= nxt - t:
                t_fail = t + to_fail
        if math.isinf(nxt):
            break
        state = law.advance(state, nxt - t, point_at(t))
    if math.isinf(t_fail):   # past the life: the last condition held
        raise ConfigError("series.failure_width", failure,
                          f"the growth ({growth.law}) never reaches it under the schedule's last condition; "
                          "a smaller failure_width or a faster law")
    out = []
    for k, st in enumerate(states):
        cond = schedule[_row(schedule, st.running_time)][1]
        where = f"series: snapshot {k} (t = {st.running_time:g} s)"
        axes: dict[str, Any] = {**cond, "seed": seed + k, "fault": "healthy" if st.width == 0 else base.damage.location}
        if st.width > 0:
            axes |= {"fault_width": st.width, "fault_depth": base.damage.depth,
                     "fault_angle_deg": base.damage.phase_deg}
        labels = {"snapshot": k, "running_time": st.running_time, "rul": t_fail - st.running_time,
                  "over_rolling_cycles": st.cycles, "failure_width": failure, "failure_time": t_fail,
                  "growth_law": growth.law, "series_fault": base.damage.location}
        out.append((where, axes, labels))
    return out
