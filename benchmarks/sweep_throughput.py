"""Sweep throughput: runs per hour per core through Ray against the same runs in plain
processes (docs/datasets.md §4).

The plan (default: 4 faults × 2 speeds on the dataset preset, 1.5 s recorded after 0.3 s of
settling) is run four ways into fresh folders, each as a fresh process timed from its start to
its exit (interpreter, imports, kernels from the cache, Ray's start and shutdown, writing the
files — everything a user waits for):

- ``plain``: one process running the runs one after another (``execute_run``);
- ``plain_N``: N such processes side by side, the runs split between them (what the
  machine's cores give without any scheduler);
- ``ray_1``: ``rotor-rig sweep`` on a one-CPU Ray instance;
- ``ray_N``: ``rotor-rig sweep`` on every core.

This machine's speed drifts over minutes, so the four are run in ``--rounds`` interleaved
rounds and each variant's best round is kept. Besides the wall times, the runs' own compute
time (``compute_s`` in each file's metadata) splits Ray's cost into a fixed part (start-up,
shutdown) and a per-run part. Ray's overhead = 1 − (runs/h/core through Ray) / (runs/h/core
of the plain processes on the same number of cores); the literal comparison with the one
plain process is given too.

    python benchmarks/sweep_throughput.py [--duration 1.5] [--rounds 2] [--sweep SWEEP.yaml] [--json FILE]
"""

from __future__ import annotations

import argparse
import json
import os
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import yaml

ROOT = Path(__file__).resolve().parents[1]


def plan_doc(config: str, duration: float, settle: float) -> dict:
    return {"base": config, "settle": settle, "duration": duration,
            "grid": {"fault": ["healthy", "inner_race", "outer_race", "ball"], "fault_width": [1e-3],
                     "fault_depth": [1e-4], "speed_rpm": [1800, 3000]}}


def plain_worker(sweep: str, out: str, part: int, parts: int) -> None:
    from rotor_rig.jobs.dataset_run import execute_run
    from rotor_rig.jobs.sweep_plan import load_sweep

    for spec in load_sweep(sweep).runs[part::parts]:
        execute_run(spec, out)


def timed(cmds: list[list[str]]) -> float:
    t0 = time.monotonic()
    procs = [subprocess.Popen(c, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True) for c in cmds]
    for p in procs:
        _, err = p.communicate()
        if p.returncode != 0:
            raise RuntimeError(err[-2000:])
    return time.monotonic() - t0


def main() -> int:
    ap = argparse.ArgumentParser()
    ap.add_argument("--config", default=str(ROOT / "config" / "dataset.yaml"))
    ap.add_argument("--duration", type=float, default=1.5)
    ap.add_argument("--settle", type=float, default=0.3)
    ap.add_argument("--rounds", type=int, default=2)
    ap.add_argument("--sweep", default=None, help="a sweep file to time instead (e.g. sweeps/catalogue.yaml)")
    ap.add_argument("--concurrent", action="store_true",
                    help="run the plain process and the one-CPU Ray sweep at the same time, one core each: both "
                         "see the same machine speed (this machine drifts by ±15 %% over minutes)")
    ap.add_argument("--json", default=None)
    ap.add_argument("--plain-worker", nargs=4, metavar=("SWEEP", "OUT", "PART", "PARTS"), help=argparse.SUPPRESS)
    args = ap.parse_args()
    if args.plain_worker:
        sweep, out, part, parts = args.plain_worker
        plain_worker(sweep, out, int(part), int(parts))
        return 0
    cores = os.cpu_count() or 1
    base = Path(tempfile.mkdtemp(prefix="rotor_rig_throughput_"))
    rows = {}
    try:
        sweep = base / "sweep.yaml"
        if args.sweep:
            shutil.copy(args.sweep, sweep)
            doc = yaml.safe_load(sweep.read_text())
            doc["base"] = str((Path(args.sweep).resolve().parent / doc["base"]).resolve())
            sweep.write_text(yaml.safe_dump(doc))
        else:
            sweep.write_text(yaml.safe_dump(plan_doc(args.config, args.duration, args.settle)))
        from rotor_rig.jobs.sweep import warm_kernels
        from rotor_rig.jobs.sweep_plan import load_sweep

        plan = load_sweep(sweep)
        n = len(plan.runs)
        warm_kernels(plan)   # the cache on disk, for every variant alike
        me = [sys.executable, __file__, "--plain-worker", str(sweep)]
        cli = [sys.executable, "-m", "rotor_rig", "sweep", str(sweep), "--no-progress", "--out"]
        variants = {"plain": (1, [[*me, str(base / "plain"), "0", "1"]]),
                    f"plain_{cores}": (cores, [[*me, str(base / f"plain_{cores}"), str(k), str(cores)]
                                               for k in range(cores)]),
                    "ray_1": (1, [[*cli, str(base / "ray_1"), "--num-cpus", "1"]]),
                    f"ray_{cores}": (cores, [[*cli, str(base / f"ray_{cores}"), "--num-cpus", str(cores)]])}
        from rotor_rig.jobs.dataset_export import read_metadata

        if args.concurrent:   # plain and ray_1 side by side, one core each
            variants = {"plain": variants["plain"], "ray_1": variants["ray_1"]}
            for name in variants:
                shutil.rmtree(base / name, ignore_errors=True)
                (base / name).mkdir()
            t0 = time.monotonic()
            procs = {k: subprocess.Popen(v[1][0], stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
                     for k, v in variants.items()}
            ends: dict[str, float] = {}
            while len(ends) < len(procs):
                for name, p in procs.items():
                    if name not in ends and p.poll() is not None:
                        ends[name] = time.monotonic() - t0
                time.sleep(0.05)
            for name, p in procs.items():
                _, err = p.communicate()
                if p.returncode != 0:
                    raise RuntimeError(err[-2000:])
                wall = ends[name]
                metas = [read_metadata(f) for f in (base / name).glob("*.h5")]
                assert len(metas) == n, (name, len(metas))
                compute = sum(m["compute_s"] for m in metas)
                rows[name] = {"cores": 1, "wall_s": round(wall, 2), "runs_per_hour_per_core": round(n / wall * 3600, 1),
                              "compute_s": round(compute, 2), "outside_runs_core_s": round(wall - compute, 2),
                              "round": "concurrent"}
            args.rounds = 0
        for r in range(args.rounds):
            for name, (c, cmds) in variants.items():
                folder = base / name
                shutil.rmtree(folder, ignore_errors=True)
                folder.mkdir()
                wall = timed(cmds)
                metas = [read_metadata(p) for p in folder.glob("*.h5")]
                assert len(metas) == n, (name, len(metas))
                compute = sum(m["compute_s"] for m in metas)
                row = {"cores": c, "wall_s": round(wall, 2), "runs_per_hour_per_core": round(n / wall * 3600 / c, 1),
                       "compute_s": round(compute, 2), "outside_runs_core_s": round(wall * c - compute, 2),
                       "round": r}
                if name not in rows or row["runs_per_hour_per_core"] > rows[name]["runs_per_hour_per_core"]:
                    rows[name] = row
    finally:
        shutil.rmtree(base, ignore_errors=True)
    per = {k: v["runs_per_hour_per_core"] for k, v in rows.items()}
    if args.concurrent:
        report = {"command": "python benchmarks/sweep_throughput.py " + " ".join(sys.argv[1:]), "runs": n,
                  "duration_s": plan.runs[0].duration, "settle_s": plan.runs[0].settle, "machine_cores": cores,
                  "results": rows, "ray_overhead_1_core": round(1 - per["ray_1"] / per["plain"], 4),
                  "ray_per_run_compute_vs_plain": round(rows["ray_1"]["compute_s"] / rows["plain"]["compute_s"] - 1, 4)}
        text = json.dumps(report, indent=1)
        print(text)
        if args.json:
            Path(args.json).write_text(text + "\n")
        return 0
    report = {"command": "python benchmarks/sweep_throughput.py " + " ".join(sys.argv[1:]), "runs": n,
              "duration_s": plan.runs[0].duration, "settle_s": plan.runs[0].settle,
              "config": args.sweep or Path(args.config).name,
              "machine_cores": cores, "results": rows,
              "ray_overhead_1_core": round(1 - per["ray_1"] / per["plain"], 4),
              f"ray_overhead_{cores}_cores": round(1 - per[f"ray_{cores}"] / per[f"plain_{cores}"], 4),
              f"ray_{cores}_cores_vs_one_plain_process": round(1 - per[f"ray_{cores}"] / per["plain"], 4),
              f"machine_scaling_{cores}_plain_processes": round(per[f"plain_{cores}"] / per["plain"], 4)}
    text = json.dumps(report, indent=1)
    print(text)
    if args.json:
        Path(args.json).write_text(text + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
