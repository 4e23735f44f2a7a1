"""``rotor-rig sweep SWEEP.yaml --out DIR``: a sweep's runs as Ray tasks (docs/datasets.md §1).

Local by default (a Ray instance of this machine's cores), a cluster when ``RAY_ADDRESS`` is
set. One CPU per task. Before the fan-out the driver compiles (or loads) the numba kernels
once into the on-disk cache, so no worker compiles. A task whose worker dies is retried by
Ray (``max_retries``); each run is idempotent — its file name carries the run id (a hash of
its config), it is written under a hidden temporary name and renamed when complete, and a
run whose file exists is skipped — so the same command resumes a sweep whose driver was
killed. The index (``index.parquet``, ``index.csv``) is rewritten after every completed run
(the finished runs' rows kept in memory, each with its file's size and SHA-256) and once more
from the files at the end. On a resume every finished file is checked first — size and
checksum against the index, or opened and read whole — and one that fails is moved to
``corrupt/``, reported, and made again.
SIGINT/SIGTERM: the running tasks are cancelled, their partial files removed, Ray shut down,
exit 0.
"""

from __future__ import annotations

import os
import sys
import time
from pathlib import Path
from typing import Any

from ..stop_signal import StopSignal
from .dataset_run import PARTIAL_SUFFIX, execute_run
from .process_guard import start_guard
from .sweep_plan import RunSpec, SweepPlan

__all__ = ["CORRUPT_DIR", "MAX_RETRIES", "run_sweep", "warm_kernels"]

MAX_RETRIES = 3
CORRUPT_DIR = "corrupt"   # where a resumed sweep moves the finished files that fail their check


def warm_kernels(plan: SweepPlan) -> None:
    """Compile or load every kernel the plan's runs use, once, in this process (numba's cache
    on disk then serves every worker): one engine step per distinct model kind."""
    from ..engine.engine import Engine

    seen = set()
    for spec in plan.runs:
        c = spec.cfg
        kind = (c.bearing.ball_model, c.simulation.integrator)
        if kind in seen:
            continue
        seen.add(kind)
        e = Engine(c, start="paper")   # compiling needs no equilibrium
        e.advance(e.h * c.simulation.oversampling)


def _remove_partials(out: Path) -> None:
    for p in out.glob(f".*{PARTIAL_SUFFIX}"):
        p.unlink(missing_ok=True)


def _move_aside_corrupt(plan: SweepPlan, out: Path) -> list[dict[str, str]]:
    """Check every finished run file (:func:`~rotor_rig.jobs.dataset_export.check_run_file`,
    against the index's size and checksum where it has them); move a bad one to
    ``out/corrupt/`` (kept for inspection, never overwritten), so that the run is made again.
    Returns what was moved and why; each also one line on stderr."""
    from .dataset_export import check_run_file, read_index

    recorded = read_index(out)
    moved = []
    for spec in plan.runs:
        path = out / spec.file_name
        if not path.exists():
            continue
        problem = check_run_file(path, spec.run_id, recorded.get(spec.file_name))
        if problem is None:
            continue
        (out / CORRUPT_DIR).mkdir(exist_ok=True)
        target = out / CORRUPT_DIR / f"{path.name}.{time.strftime('%Y%m%dT%H%M%S')}.{os.getpid()}"
        os.replace(path, target)
        moved.append({"file": spec.file_name, "problem": problem, "moved_to": str(target.relative_to(out))})
        print(f"rotor-rig: {spec.file_name}: {problem}; moved to {target.relative_to(out)}, the run is made again",
              file=sys.stderr)
    return moved


def _rows_from_files(plan: SweepPlan, out: Path) -> list[dict[str, Any]]:
    from .dataset_export import index_row, read_metadata

    return [index_row(read_metadata(out / s.file_name), out / s.file_name) for s in plan.runs
            if (out / s.file_name).exists()]


def _task(spec: RunSpec, out: str) -> dict[str, Any]:
    """The Ray task: one run; returns its index row (a stop is the driver's: it cancels)."""
    return execute_run(spec, out)


def run_sweep(plan: SweepPlan, out: Path, num_cpus: int | None = None, progress: bool = True,
              stop: StopSignal | None = None) -> dict[str, Any]:
    """Run every run of ``plan`` not yet in ``out``; returns a summary (runs planned, skipped,
    done, failed, wall seconds, the index paths). Ray is started here and shut down on return."""
    import ray
    from tqdm import tqdm

    from .dataset_export import write_index

    stop = stop or StopSignal()
    out.mkdir(parents=True, exist_ok=True)
    _remove_partials(out)   # of a driver or worker killed before
    moved = _move_aside_corrupt(plan, out)
    todo = [s for s in plan.runs if not (out / s.file_name).exists()]
    skipped = len(plan.runs) - len(todo)
    rows = {r["file"]: r for r in _rows_from_files(plan, out)}   # the index so far, kept in memory
    t0 = time.monotonic()
    summary: dict[str, Any] = {"planned": len(plan.runs), "skipped": skipped, "done": 0, "failed": [],
                               "moved_aside": moved}
    if todo:
        warm_kernels(SweepPlan(plan.source, tuple(todo)))
    address = os.environ.get("RAY_ADDRESS")
    if todo and not stop.requested:
        if not address:   # a local instance: the workers at normal priority (Ray nices them to 15)
            os.environ.setdefault("RAY_worker_niceness", "0")
        guard = start_guard(out)   # takes Ray's processes down if this driver is killed
        ray.init(address=address or None, num_cpus=None if address else num_cpus, include_dashboard=False,
                 log_to_driver=False, configure_logging=True, logging_level="ERROR")
        stop.install()   # Ray's core worker installs its own SIGTERM handler (it exits 1): ours again
        remote = ray.remote(num_cpus=1, max_retries=MAX_RETRIES, retry_exceptions=False)(_task)
        pending = {remote.remote(s, str(out)): s for s in todo}
        bar = tqdm(total=len(plan.runs), initial=skipped, unit="run", desc="sweep", disable=not progress,
                   file=sys.stderr, dynamic_ncols=True)
        try:
            while pending and not stop.requested:
                ready, _ = ray.wait(list(pending), num_returns=1, timeout=0.5)
                for ref in ready:
                    spec = pending.pop(ref)
                    try:
                        row = ray.get(ref)
                        rows[row["file"]] = row
                        summary["done"] += 1
                    except Exception as exc:   # a run that failed every retry: reported, the sweep goes on
                        summary["failed"].append({"run_id": spec.run_id, "error": str(exc).splitlines()[-1]})
                    write_index(list(rows.values()), out)
                    bar.update(1)
        finally:
            bar.close()
            for ref in pending:
                ray.cancel(ref, force=True)
            ray.shutdown()
            if pending:
                _remove_partials(out)
            guard.terminate()
            guard.wait()
        summary["cancelled"] = len(pending)
    final = _rows_from_files(plan, out)   # from the files once more: what is on disk is the index
    summary["index"] = [str(p) for p in write_index(final, out)]
    summary["complete"] = len(final) == len(plan.runs)
    summary["wall_s"] = round(time.monotonic() - t0, 2)
    return summary
