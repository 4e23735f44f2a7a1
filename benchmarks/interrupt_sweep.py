"""Interrupt ``rotor-rig run`` at random points and check what it leaves behind.

    .venv/bin/python benchmarks/interrupt_sweep.py [--runs 10] [--duration 3] [--config config/fast.yaml]

One full run first (the reference message counts and its length), then ``--runs``
interrupted runs, alternating Ctrl-C (SIGINT to the whole process group, as a terminal
sends it) and SIGTERM to the job's own process (as a supervisor sends it), each at a random
wall time between the opening of both recordings and the end of the full run (simulation,
summary, figures). For every run: the exit code, whether stderr holds a traceback,
processes left behind, and for each MCAP whether the standard reader opens it
(``mcap.reader.make_reader``: summary and footer present), whether it holds every message of
its last complete chunk (one ``/clock``, accelerometer and displacement block per chunk) and
how many messages it kept against the full run.
"""

from __future__ import annotations

import argparse
import os
import random
import signal
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from mcap.reader import make_reader

REPO = Path(__file__).resolve().parents[1]
CASES = ("undamaged", "damaged")


def descendants(pid: int) -> set[int]:
    out, todo = set(), [pid]
    while todo:
        p = todo.pop()
        for task in Path(f"/proc/{p}/task").glob("*"):
            try:
                kids = [int(k) for k in (task / "children").read_text().split()]
            except OSError:
                continue
            todo += [k for k in kids if k not in out]
            out.update(kids)
    return out


def alive(pid: int) -> bool:
    try:
        return Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()[0] != "Z"
    except OSError:
        return False


def inspect(path: Path) -> dict:
    """Opens with the standard reader? Per-topic counts; the chunk-consistency check."""
    try:
        with open(path, "rb") as f:
            reader = make_reader(f)
            summary = reader.get_summary()
            counts: dict[str, int] = {}
            for _, channel, _ in reader.iter_messages():
                counts[channel.topic] = counts.get(channel.topic, 0) + 1
    except Exception as exc:   # what a user's tool would raise
        return {"readable": False, "error": f"{type(exc).__name__}: {exc}"[:120], "counts": {}}
    clocks = counts.get("/clock", 0)
    whole = (summary is not None and clocks == counts.get("/rotor_rig/accelerometer", 0)
             == counts.get("/rotor_rig/displacement", 0))
    return {"readable": summary is not None, "whole_chunks": whole, "counts": counts, "chunks": clocks}


def run(args: list[str], out: Path, interrupt: tuple[int, float, bool] | None) -> dict:
    """The job; ``interrupt`` = (signal, delay after both MCAPs exist, to the process group)."""
    exe = Path(sys.executable).parent / "rotor-rig"
    proc = subprocess.Popen([str(exe), "run", *args, "--out", str(out), "--quiet"], cwd=REPO,
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, start_new_session=True)
    kids: set[int] = set()
    deadline = time.monotonic() + 120
    while not all((out / f"{c}.mcap").exists() for c in CASES) and time.monotonic() < deadline \
            and proc.poll() is None:
        time.sleep(0.05)
    opened = time.monotonic()
    if interrupt is not None:
        sig, delay, group = interrupt
        time.sleep(delay)
        kids = descendants(proc.pid)
        if group:
            os.killpg(proc.pid, sig)
        else:
            proc.send_signal(sig)
    _, err = proc.communicate(timeout=600)
    span = time.monotonic() - opened
    time.sleep(0.5)
    left = sorted(k for k in kids if alive(k))
    files = {c: inspect(out / f"{c}.mcap") for c in CASES}
    return {"rc": proc.returncode, "traceback": "Traceback" in err, "left": left, "files": files, "stderr": err,
            "span": span}


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--runs", type=int, default=10)
    ap.add_argument("--duration", type=float, default=3.0, help="simulated s per case")
    ap.add_argument("--config", default="config/fast.yaml")
    ap.add_argument("--seed", type=int, default=1)
    a = ap.parse_args()
    rng = random.Random(a.seed)
    job = ["--config", a.config, "--duration", str(a.duration)]
    with tempfile.TemporaryDirectory() as tmp:
        full = run(job, Path(tmp) / "full", None)
        ref = {c: sum(f["counts"].values()) for c, f in full["files"].items()}
        print(f"full run: exit {full['rc']}, messages {ref}, {full['span']:.1f} s from the recordings' start "
              "to the end")
        good = 0
        for i in range(a.runs):
            sig, group = (signal.SIGINT, True) if i % 2 == 0 else (signal.SIGTERM, False)
            delay = rng.uniform(0.0, full["span"])   # anywhere from the recordings' start to the job's end
            r = run(job, Path(tmp) / f"cut{i}", (sig, delay, group))
            files = r["files"]
            kept = {c: sum(f["counts"].values()) for c, f in files.items()}
            ok = (r["rc"] == 0 and not r["traceback"] and not r["left"]
                  and all(f["readable"] and f["whole_chunks"] for f in files.values()))
            good += ok
            print(f"run {i + 1}: {signal.Signals(sig).name:7s} {'group' if group else 'job  '} at +{delay:4.2f} s: "
                  f"exit {r['rc']}, traceback {r['traceback']}, left behind {r['left'] or 'none'}; "
                  + "; ".join(f"{c}: {'readable' if f['readable'] else f.get('error')}, {f.get('chunks', 0)} chunks, "
                              f"{kept[c]}/{ref[c]} messages ({100 * kept[c] / max(ref[c], 1):.0f} %)"
                              for c, f in files.items()) + ("" if ok else "  <-- FAIL"))
        print(f"{good} of {a.runs} interrupted runs clean and readable")
    return 0 if good == a.runs else 1


if __name__ == "__main__":
    sys.exit(main())
