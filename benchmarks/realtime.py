"""Benchmarks (a), (b), (d): real-time factor of the fast engine, and how its cost scales.

(a) paper preset at 3600 rpm with the spall on, accelerometers at 51.2 kHz, ≥ 1 s
    simulated, median of 3 runs, one core;
(b) the same for the fast preset (and the dataset preset, the sweeps' base);
(d) wall time per simulated second for Z = 4, 8, 16 balls and for 2, 4, 8 ring orders;
plus a profile of one step (right-hand side vs the rest of the step).

    .venv/bin/python benchmarks/realtime.py [--seconds 1.0] [--repeats 3]
"""

from __future__ import annotations

import argparse
import dataclasses as dc
import os
import statistics
import sys
import time
from pathlib import Path

os.environ.setdefault("NUMBA_NUM_THREADS", "1")
os.environ.setdefault("OMP_NUM_THREADS", "1")
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import numba as nb
import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from rotor_rig.config import RigConfig, load_config, with_changes  # noqa: E402
from rotor_rig.engine.engine import Engine  # noqa: E402
from rotor_rig.model.assembly import assembly_rhs  # noqa: E402
from rotor_rig.units import RPM  # noqa: E402


def spun_up(cfg: RigConfig) -> Engine:
    e = Engine(cfg)
    e.set_speed_profile(3600 * RPM, 0.02)
    e.advance(e.h * round(0.03 / e.h))
    e.set_damage(True)
    return e


def rtf(cfg: RigConfig, seconds: float, repeats: int) -> tuple[float, list[float]]:
    runs = []
    for _ in range(repeats):
        e = spun_up(cfg)
        chunk = round(0.01 / e.h)
        n_chunks = max(1, round(seconds / (chunk * e.h)))
        tic = time.perf_counter()
        for _ in range(n_chunks):
            e.advance(chunk * e.h)
        wall = time.perf_counter() - tic
        runs.append(n_chunks * chunk * e.h / wall)
    return statistics.median(runs), runs


@nb.njit(cache=True)
def _rhs_loop(n, y, rp, shapes, bearings, offsets, rings, ring_offsets, damaged, sa, dy, c, bo, s, rf, work):
    for _ in range(n):
        assembly_rhs(0.0, y, rp, shapes, bearings, offsets, rings, ring_offsets, damaged, False, 0.0, 0.0, 0.0,
                     0.0, 0.0, sa, dy, c, bo, s, rf, work)


def profile(cfg: RigConfig) -> tuple[float, float]:
    """(wall µs per step in 0.1 s of 10 ms chunks, sensor filtering included; µs per
    right-hand-side evaluation) on the spun-up rig."""
    e = spun_up(cfg)
    n = round(0.01 / e.h)
    tic = time.perf_counter()
    for _ in range(10):
        e.advance(n * e.h)
    per_step = (time.perf_counter() - tic) / (10 * n) * 1e6
    sy = e.system
    dy = np.empty_like(e.y)
    args = (e.y.copy(), sy.rotor.params, sy._shapes, sy._bparams, sy._offsets, sy._rparams, sy.ring_offsets,
            sy.damaged, sy.sensor_angles, dy, sy.contacts, sy.bearing_out, sy.sensors, sy.ring_forces, sy.work)
    _rhs_loop(1, *args)
    tic = time.perf_counter()
    _rhs_loop(2000, *args)
    per_rhs = (time.perf_counter() - tic) / 2000 * 1e6
    return per_step, per_rhs


def variants(paper: RigConfig, fast: RigConfig, dataset: RigConfig) -> list[tuple[str, RigConfig]]:
    ros2 = {"simulation.integrator": "rosenbrock_w2"}
    live = {**ros2, "outer_ring.variant": "inextensional", "outer_ring.orders": [2, 3, 4],
            "outer_ring.breathing_mode": False, "simulation.accelerometer_rate": 25600.0,
            "simulation.oversampling": 4, "simulation.speed_decimation": 25}
    out = [("paper preset", paper)]
    if paper.simulation.integrator != "linearly_implicit_euler":
        out.append(("paper model, first order", with_changes(paper, **{
            "simulation.integrator": "linearly_implicit_euler", "simulation.oversampling": 20})))
    for over in (20, 15, 5):
        if not (paper.simulation.integrator == "rosenbrock_w2" and paper.simulation.oversampling == over):
            out.append(("paper model, ROS2", with_changes(paper, **ros2, **{"simulation.oversampling": over})))
    return [*out, ("reduced ring, ROS2", with_changes(paper, **live)), ("dataset preset", dataset),
            ("fast preset", fast)]


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seconds", type=float, default=1.0, help="simulated seconds per run")
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--only", nargs="*", default=None, help="variant names to run (default: all)")
    ap.add_argument("--scaling", action="store_true", help="also the cost against balls and ring orders")
    ap.add_argument("--scaling-seconds", type=float, default=0.05, help="simulated seconds per scaling point")
    args = ap.parse_args()
    paper = load_config(ROOT / "config" / "paper.yaml")
    fast = load_config(ROOT / "config" / "fast.yaml")
    dataset = load_config(ROOT / "config" / "dataset.yaml")
    print(f"one core (NUMBA_NUM_THREADS={os.environ['NUMBA_NUM_THREADS']}); 3600 rpm, spall on; "
          f"{args.seconds:g} s simulated per run, median of {args.repeats}")
    print(f"{'variant':28s} {'h (µs)':>7s} {'acc. rate':>9s} {'RTF':>7s}  {'runs':24s} {'µs/step':>8s} {'µs/RHS':>7s}")
    for name, cfg in variants(paper, fast, dataset):
        if args.only and name not in args.only:
            continue
        med, runs = rtf(cfg, args.seconds, args.repeats)
        step, rhs = profile(cfg)
        sim = cfg.simulation
        print(f"{name:28s} {sim.step * 1e6:7.3f} {sim.accelerometer_rate / 1e3:7.1f} k {med:7.4f}  "
              f"{', '.join(f'{r:.4f}' for r in runs):24s} {step:8.2f} {rhs:7.2f}")
    if not args.scaling:
        return
    print("wall seconds per simulated second (paper preset):")
    for Z in (4, 8, 16):
        # cost only: 16 balls of this size overlap in a 6202 (the model has no ball–ball contact,
        # so they simply share the races)
        cfg = dc.replace(paper, bearing=dc.replace(paper.bearing, ball_count=Z))
        med, _ = rtf(cfg, args.scaling_seconds, 1)
        print(f"    Z = {Z:2d} balls: {1 / med:8.1f} s")
    for orders in ((2, 3), (2, 3, 4, 5), (2, 3, 4, 5, 6, 7, 8, 9)):
        cfg = dc.replace(paper, outer_ring=dc.replace(paper.outer_ring, orders=orders))
        med, _ = rtf(cfg, args.scaling_seconds, 1)
        print(f"    {len(orders)} ring orders: {1 / med:8.1f} s")


if __name__ == "__main__":
    main()
