"""What a sweep will cost before it starts: runs, simulated seconds, wall time, disk.

The wall time is measured, not guessed: each distinct model of the runs still to make (ball
model, integrator, step, rates) is stepped for ``PROBE_DURATION`` simulated seconds in this
process once its kernels are compiled (the driver compiles them before the fan-out anyway), and
the runs' settle + recording times are spread over the CPUs. The disk is that of the finished
files, or, before any, the run file's samples × 8 bytes (float64, uncompressed): each stream a
run file holds (:data:`~rotor_rig.engine.streams.STREAMS`) at its rate.
"""

from __future__ import annotations

import os
import time
from pathlib import Path
from typing import Any

from ..engine.streams import STREAMS, stream_layout
from ..stop_signal import StopSignal
from .sweep_plan import RunSpec, SweepPlan

__all__ = ["PROBE_DURATION", "describe", "estimate_sweep"]

PROBE_DURATION = 0.02   # s simulated per distinct model, timed
RECORD_MARGIN = 0.05    # s simulated past each recording (the anti-aliasing filters' delay and a margin)


def _model_key(spec: RunSpec) -> tuple:
    s = spec.cfg.simulation
    return (spec.cfg.bearing.ball_model, s.integrator, s.step, s.accelerometer_rate, spec.cfg.outer_ring.model,
            tuple(spec.cfg.outer_ring.orders))


def _wall_per_simulated_second(spec: RunSpec) -> tuple[float, float, float]:
    """(wall s per simulated s, wall s of the start: the static equilibrium, spun up, wall s of
    loading the kernels from the cache: once per worker process) of a run's model, at the run's
    speed."""
    from ..engine.engine import Engine

    tic = time.perf_counter()
    warm = Engine(spec.cfg, start="paper")   # the kernels loaded from the cache first: once per worker, not per run
    warm.advance(warm.h * spec.cfg.simulation.oversampling)
    load = time.perf_counter() - tic
    tic = time.perf_counter()
    e = Engine(spec.cfg, start="static_equilibrium", speed=spec.speed_start)   # as the run starts
    e.set_speed_profile(spec.speed_start, 0.0)
    e.advance(e.h * spec.cfg.simulation.oversampling)
    setup = time.perf_counter() - tic
    n = max(1, round(PROBE_DURATION / e.h))
    tic = time.perf_counter()
    e.advance(n * e.h)
    per_second = (time.perf_counter() - tic) / (n * e.h)
    return per_second, setup, load


def _bytes_per_run(spec: RunSpec) -> float:
    """Samples × 8 bytes of a run's file: each stream it holds at its rate, or at the export's
    where the export resamples it."""
    s = spec.cfg.simulation
    export = spec.export.sample_rate if isinstance(spec.export.sample_rate, int | float) else None
    n_bearings = len(spec.cfg.rotor.bearing_positions)
    # no outer-ring coordinates: they are the internals' alone, which no run file holds
    layout = stream_layout(n_bearings, s.sensor_angles_deg, [()] * n_bearings)
    channels_rate = sum((row.rate(s) if export is None or row.run_file == "native" else export)
                        * len(layout[row.name][0]) for row in STREAMS if row.run_file is not None)
    return 8.0 * channels_rate * spec.duration


def estimate_sweep(plan: SweepPlan, out: Path, num_cpus: int | None = None,
                   stop: StopSignal | None = None) -> dict[str, Any]:
    """The plan's size and cost: runs planned, finished in ``out``, to make; simulated seconds
    (settle + recording) to make; the measured wall time per simulated second of each model; the
    estimated wall time on ``num_cpus`` (default: this machine's cores; one run per CPU); the disk
    the files will take. A ``stop`` requested ends the measuring early (the result then partial)."""
    from .dataset_export import check_run_file, read_index

    recorded = read_index(out)
    done = {s.file_name for s in plan.runs if (out / s.file_name).exists()   # a corrupt file is made again
            and check_run_file(out / s.file_name, s.run_id, recorded.get(s.file_name)) is None}
    todo = [s for s in plan.runs if s.file_name not in done]
    finished = [out / name for name in sorted(done)]
    cpus = max(1, num_cpus or os.cpu_count() or 1)
    cost: dict[tuple, tuple[float, float, float]] = {}
    for spec in todo:
        key = _model_key(spec)
        if stop is not None and stop.requested:
            break
        if key not in cost:
            cost[key] = _wall_per_simulated_second(spec)
    simulated = sum(s.settle + s.duration for s in todo)
    # the recording runs past its end by the filters' delay and a margin (dataset_run.simulate_run)
    cpu_s = sum((s.settle + s.duration + RECORD_MARGIN) * cost[_model_key(s)][0] + cost[_model_key(s)][1]
                for s in todo if _model_key(s) in cost)
    per_file = (sum(p.stat().st_size for p in finished) / len(finished) if finished
                else sum(_bytes_per_run(s) for s in plan.runs) / max(len(plan.runs), 1))
    return {"planned": len(plan.runs), "finished": len(finished), "to_make": len(todo),
            "simulated_s": round(simulated, 3), "cpus": cpus,
            "wall_per_simulated_s": sorted(round(v[0], 3) for v in cost.values()),
            # each worker loads each model's kernels once (from the cache the driver filled)
            "estimated_wall_s": round(cpu_s / min(cpus, max(len(todo), 1)) + sum(v[2] for v in cost.values()), 1),
            "estimated_bytes": round(per_file * len(todo))}


def describe(est: dict[str, Any]) -> str:
    """One line for the terminal."""
    wall = est["estimated_wall_s"]
    when = f"{wall / 3600:.1f} h" if wall >= 3600 else f"{wall / 60:.1f} min" if wall >= 60 else f"{wall:.0f} s"
    return (f"{est['planned']} runs ({est['finished']} finished, {est['to_make']} to make): "
            f"{est['simulated_s']:g} s simulated, ≈ {when} on {est['cpus']} CPUs, "
            f"≈ {est['estimated_bytes'] / 1e9:.2f} GB")
