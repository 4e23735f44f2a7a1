"""The main job, ``rotor-rig run``: the paper's run-up (paper §5) through the ROS nodes, in
one process per case, then the summary and the figures.

``run_case`` starts the ``sim`` node (lockstep pacing, internals on), the
``speed_controller`` (paper gains, the scenario's rated speed) and an MCAP recorder of every
published topic on one executor in a private ROS context (localhost discovery, its own
domain id), runs ``duration`` simulated seconds, drains the recorder and returns the
streams as arrays (also saved as ``<case>_streams.npz``). ``run_cases`` runs the cases in
parallel worker processes and prints their progress; ``run_job`` is the whole job (cases,
``summary.json``, figures).
"""

from __future__ import annotations

import json
import math
import multiprocessing as mp
import os
import sys
import time
from pathlib import Path

import numpy as np

from ..units import RPM

__all__ = ["CASES", "run_case", "run_cases", "run_job"]

CASES = ("undamaged", "damaged")


def _concat(chunks: list, name: str) -> dict[str, np.ndarray]:
    blocks = [c.blocks[name] for c in chunks if c.blocks[name].data.shape[0]]
    data = np.vstack([b.data for b in blocks])
    first = blocks[0].first_index
    rate = blocks[0].rate
    return {"t": (first + np.arange(data.shape[0])) / rate, "data": data, "names": np.array(blocks[0].names),
            "units": np.array(blocks[0].units), "rate": np.array(rate)}


def run_case(config_file: str, case: str, duration: float, out: str | Path, domain_id: int | None = None,
             progress_every: float = 5.0, quiet: bool = False) -> dict[str, dict[str, np.ndarray]]:
    """One case (``undamaged`` | ``damaged``) of the run-up; returns {stream: arrays}."""
    if domain_id is not None:
        os.environ["ROS_DOMAIN_ID"] = str(domain_id)
    os.environ.setdefault("ROS_AUTOMATIC_DISCOVERY_RANGE", "LOCALHOST")
    import rclpy
    from diagnostic_msgs.msg import DiagnosticArray
    from rclpy.executors import SingleThreadedExecutor
    from rclpy.parameter import Parameter
    from rosgraph_msgs.msg import Clock
    from sensor_msgs.msg import JointState, PointCloud2
    from std_msgs.msg import Float64

    from ..nodes.common import NAMESPACE
    from ..nodes.recorder import McapRecorder
    from ..nodes.sim import SimNode
    from ..nodes.speed_controller import SpeedController

    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    ctx = rclpy.Context()
    rclpy.init(context=ctx, args=[])
    nodes = []
    try:
        sim = SimNode(config_file=config_file, context=ctx, parameter_overrides=[
            Parameter("pacing", value="lockstep"), Parameter("publish_internals", value=True),
            Parameter("torque_timeout", value=1e6)])
        nodes.append(sim)
        rated = sim.cfg.scenario.target_speed_rpm * RPM
        ctl = SpeedController(context=ctx, parameter_overrides=[Parameter("gains", value="paper"),
                                                                Parameter("setpoint", value=rated)])
        nodes.append(ctl)
        ns = f"/{NAMESPACE}"
        topics = {f"{ns}/accelerometer": PointCloud2, f"{ns}/displacement": PointCloud2,
                  f"{ns}/internals": PointCloud2, f"{ns}/joint_states": JointState, f"{ns}/motor_torque": Float64,
                  "/clock": Clock, "/diagnostics": DiagnosticArray}
        rec = McapRecorder(out / f"{case}.mcap", topics, context=ctx)
        nodes.append(rec)
        chunks: list = []
        sim.chunk_listeners.append(chunks.append)
        sim.engine.set_damage(case == "damaged")
        sim.stop_at = duration
        ex = SingleThreadedExecutor(context=ctx)
        for n in nodes:
            ex.add_node(n)
        # hold t = 0 until the recorder and the controller are matched (no message lost)
        sim.hold()
        deadline = time.monotonic() + 20.0
        while (sim.pub_joint.get_subscription_count() < 2 or sim.pub_acc.get_subscription_count() < 1
               or sim.pub_clock.get_subscription_count() < 1) and time.monotonic() < deadline:
            ex.spin_once(timeout_sec=0.01)
        sim.release()
        wall0 = time.monotonic()
        next_report = wall0 + progress_every
        while sim.engine.t + sim.chunk <= duration + 1e-9:
            ex.spin_once(timeout_sec=0.01)
            if not quiet and time.monotonic() >= next_report:
                next_report += progress_every
                t, wall = sim.engine.t, time.monotonic() - wall0
                rtf = t / wall if wall > 0 else 0.0
                w = sim.engine.y[sim.engine.system.rotor.layout.omega] / RPM
                eta = (duration - t) / rtf if rtf > 0 else math.inf
                print(f"[{case}] t = {t:7.3f} / {duration:g} s  {w:7.1f} rpm  RTF {rtf:.3f}  ETA {eta:6.0f} s",
                      flush=True)
        # everything published reaches the recorder before the file is closed
        deadline = time.monotonic() + 60.0
        while sum(n for t_, n in rec.counts.items() if t_ not in (f"{ns}/motor_torque", "/diagnostics")) \
                < sim.published and time.monotonic() < deadline:
            ex.spin_once(timeout_sec=0.01)
        rec.close()
        ex.shutdown(timeout_sec=1.0)
        streams = {name: _concat(chunks, name) for name in ("accelerometer", "displacement", "speed", "internals")}
        np.savez_compressed(out / f"{case}_streams.npz",
                            **{f"{s}_{k}": v for s, d in streams.items() for k, v in d.items()})
        if not quiet:
            wall = time.monotonic() - wall0
            print(f"[{case}] done: {sim.engine.t:g} s simulated in {wall:.0f} s (RTF {sim.engine.t / wall:.3f}); "
                  f"{sum(rec.counts.values())} messages in {rec.path}", flush=True)
        return streams
    finally:
        for n in nodes:
            n.destroy_node()
        ctx.try_shutdown()


def _worker(args: tuple) -> str:
    config_file, case, duration, out, domain_id, quiet = args
    run_case(config_file, case, duration, out, domain_id=domain_id, quiet=quiet)
    return case


def run_cases(config_file: str, cases: list[str], duration: float, out: str | Path, jobs: int = 2,
              quiet: bool = False) -> None:
    """Each case in its own process (its own ROS domain), ``jobs`` at a time."""
    base = 120 + os.getpid() % 60
    work = [(config_file, c, duration, str(out), base + i, quiet) for i, c in enumerate(cases)]
    if jobs <= 1 or len(work) == 1:
        for w in work:
            _worker(w)
        return
    with mp.get_context("spawn").Pool(min(jobs, len(work))) as pool:
        for case in pool.imap_unordered(_worker, work):
            if not quiet:
                print(f"[{case}] finished", file=sys.stderr, flush=True)


def run_job(config_file: str, cases: list[str], duration: float, out: str | Path, jobs: int = 2,
            quiet: bool = False) -> dict:
    """``rotor-rig run``: the cases (:func:`run_cases`), then ``summary.json`` and the figures in
    ``out``; returns the summary."""
    from ..analysis.runup_plots import plot_runup
    from ..analysis.runup_summary import load_streams, summarize
    from ..config import load_config

    cfg = load_config(config_file)
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    tic = time.perf_counter()
    if not quiet:
        print(f"rotor-rig run: {config_file}, {', '.join(cases)}, {duration:g} s simulated each, "
              f"{max(1, min(jobs, len(cases)))} at a time -> {out}/", flush=True)
    run_cases(config_file, cases, duration, out, jobs=max(1, jobs), quiet=quiet)
    streams = {c: load_streams(out / f"{c}_streams.npz") for c in cases}
    summaries = {c: summarize(cfg, s) for c, s in streams.items()}
    wall = time.perf_counter() - tic
    shown = Path(config_file).resolve()   # relative to the working folder where it lies under it
    shown = shown.relative_to(Path.cwd()) if shown.is_relative_to(Path.cwd()) else shown
    result = {"config": str(shown), "duration_s": duration, "wall_s": round(wall, 1), "cases": summaries}
    (out / "summary.json").write_text(json.dumps(result, indent=2) + "\n")
    paths = plot_runup(cfg, streams, summaries, out)
    if not quiet:
        for c, sm in summaries.items():
            env = sm["envelope"]
            print(f"[{c}] 99 % of rated at {sm['time_to_99pct_rated_s']} s, final {sm['final_speed_rpm']:.1f} rpm, "
                  f"BPFI {env['bpfi_hz']:.1f} Hz at {env['bpfi_over_floor']:.1f}x the envelope floor")
        print(f"wrote {out / 'summary.json'}, {', '.join(p.name for p in paths)} and "
              f"{', '.join(c + '.mcap' for c in cases)} in {wall:.0f} s")
    return result
