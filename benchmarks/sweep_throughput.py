"""Sweep throughput: runs per hour per core through Ray against the same runs in one plain
process (docs/datasets.md §4).

The plan (default: the fault catalogue on the dataset preset, 4 faults × 2 speeds, 1 s
recorded after 0.2 s of settling) is run three times into fresh folders:

- ``plain``: one process, the runs one after another (``execute_run``), kernels loaded once;
- ``ray_1``: ``run_sweep`` with a one-CPU Ray instance (Ray's own cost: start-up, task
  dispatch, each worker loading the cached kernels);
- ``ray_N``: ``run_sweep`` with every core (one task per core).

Each wall time counts everything from the call to the last file (Ray's start and shutdown
included). Overhead = 1 − (Ray's runs/h/core) / (plain's runs/h/core).

    python benchmarks/sweep_throughput.py [--runs-per-fault 2] [--duration 1.0] [--json FILE]
"""

from __future__ import annotations

import argparse
import json
import os
import shutil
import sys
import tempfile
import time
from pathlib import Path

from rotor_rig.jobs.dataset_run import execute_run
from rotor_rig.jobs.sweep import run_sweep, warm_kernels
from rotor_rig.jobs.sweep_plan import plan_sweep

ROOT = Path(__file__).resolve().parents[1]
SPEEDS = (1200, 1800, 3000, 2400)


def main() -> int:
    ap = argparse.ArgumentParser()
    ap.add_argument("--config", default=str(ROOT / "config" / "dataset.yaml"))
    ap.add_argument("--runs-per-fault", type=int, default=2)
    ap.add_argument("--duration", type=float, default=1.0)
    ap.add_argument("--settle", type=float, default=0.2)
    ap.add_argument("--json", default=None)
    args = ap.parse_args()
    doc = {"base": args.config, "settle": args.settle, "duration": args.duration,
           "grid": {"fault": ["healthy", "inner_race", "outer_race", "ball"], "fault_width": [1e-3],
                    "fault_depth": [1e-4], "speed_rpm": list(SPEEDS[:args.runs_per_fault])}}
    plan = plan_sweep(doc, ROOT)
    n, cores = len(plan.runs), os.cpu_count() or 1
    warm_kernels(plan)
    rows = {}
    base = Path(tempfile.mkdtemp(prefix="rotor_rig_throughput_"))
    try:
        out = base / "plain"
        out.mkdir()
        t0 = time.monotonic()
        for spec in plan.runs:
            execute_run(spec, out)
        wall = time.monotonic() - t0
        rows["plain"] = {"cores": 1, "wall_s": round(wall, 2), "runs_per_hour_per_core": round(n / wall * 3600, 1)}
        for cpus in (1, cores):
            t0 = time.monotonic()
            summary = run_sweep(plan, base / f"ray_{cpus}", num_cpus=cpus, progress=False)
            wall = time.monotonic() - t0
            assert summary["complete"], summary
            rows[f"ray_{cpus}"] = {"cores": cpus, "wall_s": round(wall, 2),
                                   "runs_per_hour_per_core": round(n / wall * 3600 / cpus, 1)}
    finally:
        shutil.rmtree(base, ignore_errors=True)
    plain = rows["plain"]["runs_per_hour_per_core"]
    for r in rows.values():
        r["overhead_vs_plain"] = round(1.0 - r["runs_per_hour_per_core"] / plain, 4)
    report = {"runs": n, "duration_s": args.duration, "settle_s": args.settle, "config": Path(args.config).name,
              "machine_cores": cores, "results": rows}
    text = json.dumps(report, indent=1)
    print(text)
    if args.json:
        Path(args.json).write_text(text + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
