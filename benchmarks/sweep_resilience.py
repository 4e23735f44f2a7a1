"""The sweep's idempotence and resumption, measured (docs/datasets.md §1).

1. ``rotor-rig sweep SWEEP --out DIR`` is started and its driver killed with SIGKILL once half
   of the runs are on disk;
2. the same command is started again; once it has finished one more run, one Ray worker
   (``ray::_task``) is killed with SIGKILL mid-task;
3. then: every run of the plan is in DIR exactly once (file names = run ids), the index
   lists each once, no file finished before the kill was written again (modification times),
   no partial file is left, and no Ray process is left behind.

    python benchmarks/sweep_resilience.py [SWEEP.yaml] [--out DIR] [--json FILE]

Prints a JSON report; exit 1 if any check fails.
"""

from __future__ import annotations

import argparse
import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pandas as pd

from rotor_rig.jobs.process_guard import ray_processes
from rotor_rig.jobs.sweep_plan import load_sweep

ROOT = Path(__file__).resolve().parents[1]


def _ray_processes() -> list[int]:
    return list(ray_processes())


def _workers() -> list[int]:
    return [p for p, cmd in ray_processes().items() if cmd.startswith(b"ray::_task")]


def _runs(out: Path) -> dict[str, float]:
    return {p.name: p.stat().st_mtime_ns for p in out.glob("*.h5")}


def main() -> int:
    ap = argparse.ArgumentParser()
    ap.add_argument("sweep", nargs="?", default=str(ROOT / "sweeps" / "catalogue.yaml"))
    ap.add_argument("--out", default="/tmp/rotor_rig_sweep_resilience")
    ap.add_argument("--json", default=None)
    args = ap.parse_args()
    out = Path(args.out)
    subprocess.run(["rm", "-rf", str(out)], check=True)
    plan = load_sweep(args.sweep)
    n = len(plan.runs)
    cmd = [sys.executable, "-m", "rotor_rig", "sweep", args.sweep, "--out", str(out), "--no-progress"]
    t0 = time.monotonic()
    first = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    while len(_runs(out)) < n // 2 and first.poll() is None:
        time.sleep(0.2)
    first.send_signal(signal.SIGKILL)
    first.wait()
    killed_at = _runs(out)
    time.sleep(2.0)   # the guard takes Ray's processes down
    left_after_kill = _ray_processes()
    second = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, text=True)
    worker_killed = None
    while second.poll() is None:
        if worker_killed is None and len(_runs(out)) > len(killed_at) and _workers():
            worker_killed = _workers()[0]
            os.kill(worker_killed, signal.SIGKILL)
        time.sleep(0.2)
    summary = json.loads(second.stdout.read().strip().splitlines()[-1])
    wall = time.monotonic() - t0
    time.sleep(2.0)
    final = _runs(out)
    index = pd.read_parquet(out / "index.parquet")
    expected = {s.file_name for s in plan.runs}
    report = {
        "runs_planned": n, "on_disk_when_driver_killed": len(killed_at),
        "ray_processes_left_after_driver_kill": len(left_after_kill), "worker_killed_pid": worker_killed,
        "second_command": summary, "files": len(final), "files_expected_and_present": len(expected & set(final)),
        "index_rows": len(index), "index_unique_run_ids": int(index["run_id"].nunique()),
        "index_matches_plan": set(index["file"]) == expected,
        "rewritten_after_kill": sorted(k for k, t in killed_at.items() if final.get(k) != t),
        "partial_files": [p.name for p in out.glob(".*")],
        "ray_processes_left": len(_ray_processes()), "wall_s": round(wall, 1),
    }
    ok = (report["files"] == n and report["files_expected_and_present"] == n and report["index_rows"] == n
          and report["index_unique_run_ids"] == n and report["index_matches_plan"]
          and not report["rewritten_after_kill"]
          and not report["partial_files"] and report["ray_processes_left"] == 0
          and report["ray_processes_left_after_driver_kill"] == 0 and worker_killed is not None
          and summary["skipped"] == len(killed_at))
    report["ok"] = ok
    text = json.dumps(report, indent=1)
    print(text)
    if args.json:
        Path(args.json).write_text(text + "\n")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
