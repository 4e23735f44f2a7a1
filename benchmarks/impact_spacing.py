"""Benchmark: how regular an inner-race spall's impacts are — the interval between successive
impacts and its coefficient of variation (CV), from the contact forces and from the
accelerometer's envelope, for the model's own sources of irregularity.

Per case — the ``--base`` preset as it is (its ball set's diameter scatter included), with
equal balls, with a set at grade G28's limit (1.4 µm; docs/model.md §3.15), without race
waviness, preloaded (P_d 0, 10 N, the paper's damping, dry) and that without waviness — the
sweep's own start (docs/datasets.md §2: the static
equilibrium under the load, rolling at ``--speed``, ``--settle`` s), then ``--seconds`` recorded
step by step:

- from the contact forces: each ball's impact on the spall — the largest jump of its inner-race
  force's rate within ±0.3 ms of its centre passing the pit's centre (the impact of a ball
  bridging the pit: docs/model.md §3.5), counted where the ball lost at least 10 % of its load in
  the pit; the intervals between successive impacts of any balls (those within 0.5–1.5 of the
  nominal 1/BPFI: one ball pitch apart);
- from the accelerometer (the damaged bearing's vertical channel at the output rate): the peaks of
  the band-passed (``--band``) envelope at least 0.5/BPFI apart and over a quarter of the largest,
  and their intervals as above.

Printed per case: the impacts, the mean interval over 1/BPFI, the CV (%), both ways. Real
bearings are quoted at 1–2 % (the random slip that makes bearing signals cyclostationary).

    .venv/bin/python benchmarks/impact_spacing.py [--base config/dataset.yaml] [--speed 1800]
        [--load 100] [--width 0.53e-3] [--depth 0.1e-3] [--settle 0.3] [--seconds 0.5] [--json out.json]
"""

from __future__ import annotations

import argparse
import json
import math
import sys
import time
from pathlib import Path

import numpy as np
from scipy.signal import butter, find_peaks, hilbert, sosfiltfilt

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from rotor_rig.config import default_config_path, load_config, with_changes  # noqa: E402
from rotor_rig.engine.engine import Engine  # noqa: E402
from rotor_rig.jobs.runup_job import concat_blocks  # noqa: E402
from rotor_rig.jobs.sweep_plan import plan_sweep  # noqa: E402
from rotor_rig.model.contact import CONTACT_INNER, OUT_NORMAL  # noqa: E402
from rotor_rig.model.surface_defects import FAULT_PHASE, wrap_angle  # noqa: E402
from rotor_rig.units import RPM  # noqa: E402

PRELOADED = load_config(default_config_path("paper")).bearing_support()   # the paper's 10 N, dry
ROUND = {"bearing.waviness.inner.orders": [], "bearing.waviness.inner.amplitudes": [],
         "bearing.waviness.inner.phases_deg": [], "bearing.waviness.outer.orders": [],
         "bearing.waviness.outer.amplitudes": [], "bearing.waviness.outer.phases_deg": []}


def spacing(intervals: np.ndarray, nominal: float) -> tuple[int, float, float]:
    """(count, mean over nominal, CV %) of the intervals within 0.5–1.5 × nominal."""
    keep = intervals[(intervals > 0.5 * nominal) & (intervals < 1.5 * nominal)]
    if keep.size < 3:
        return int(keep.size), float("nan"), float("nan")
    return int(keep.size), float(keep.mean() / nominal), float(100 * keep.std() / keep.mean())


def case(cfg, args: argparse.Namespace) -> dict:
    speed = args.speed * RPM
    e = Engine(cfg, start="static_equilibrium", speed=speed)
    e.set_speed_profile(speed, 0.0)
    e.advance(e.h * round(args.settle / e.h))
    system = e.system
    b = cfg.damage.bearing - 1
    bearing, rotor = system.bearings[b], system.rotor.layout
    centre = system.kernel_model().faults[b, 0, FAULT_PHASE]
    z = cfg.bearing.ball_count
    bpfi = z * (1.0 - cfg.bearing.cage_ratio) * args.speed / 60.0
    n = round(args.seconds / e.h)
    t, q, x, chunks = np.empty(n), np.empty((n, z)), np.empty((n, z)), []
    t0 = time.monotonic()
    for k in range(n):
        chunks.append(e.advance(e.h))
        contacts, _ = system.outputs(e.t, e.y)
        t[k] = e.t
        q[k] = contacts[b, :, CONTACT_INNER, OUT_NORMAL]
        a = np.arctan2(e.y[bearing.layout.y], e.y[bearing.layout.x])
        x[k] = [wrap_angle(ai - e.y[rotor.theta] - centre) for ai in a]   # rad from the pit's centre
    wall = time.monotonic() - t0
    impacts = []
    window = round(0.3e-3 / e.h)
    for j in range(z):
        rate = np.gradient(q[:, j], t)
        jump = np.abs(np.diff(rate, prepend=rate[0]))
        crossings = np.nonzero((x[:-1, j] > 0.0) & (x[1:, j] <= 0.0))[0]   # the ball runs backwards over the race
        for c in crossings:
            lo, hi = max(c - window, 0), min(c + window, n - 1)
            before = q[max(lo - window, 0), j]
            if before <= 0.0 or q[lo:hi, j].min() > 0.9 * before:
                continue   # an unloaded ball, or one the pit barely unloaded
            impacts.append(t[lo + int(np.argmax(jump[lo:hi]))])
    force = spacing(np.diff(np.sort(impacts)), 1.0 / bpfi) if len(impacts) > 3 else (len(impacts), math.nan, math.nan)
    acc = concat_blocks(chunks, "accelerometer")
    rate = float(np.ravel(acc["rate"])[0])
    sig = np.asarray(acc["data"])[:, list(acc["names"]).index(f"bearing{b + 1}_90deg_radial")]
    env = np.abs(hilbert(sosfiltfilt(butter(4, args.band, btype="bandpass", fs=rate, output="sos"), sig)))
    peaks, _ = find_peaks(env, distance=max(1, int(0.5 * rate / bpfi)), height=0.25 * env.max())
    accel = spacing(np.diff(peaks) / rate, 1.0 / bpfi)
    return {"bpfi_hz": bpfi, "force": force, "accel": accel, "wall_s": wall}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--base", default="config/dataset.yaml")
    ap.add_argument("--speed", type=float, default=1800.0, help="rpm")
    ap.add_argument("--load", type=float, default=100.0, help="radial load (N)")
    ap.add_argument("--width", type=float, default=0.53e-3)
    ap.add_argument("--depth", type=float, default=0.1e-3)
    ap.add_argument("--settle", type=float, default=0.3)
    ap.add_argument("--seconds", type=float, default=0.5)
    ap.add_argument("--band", type=float, nargs=2, default=[8000.0, 24000.0])
    ap.add_argument("--json", default=None)
    args = ap.parse_args()
    doc = {"base": args.base, "settle": args.settle, "duration": args.seconds, "set": {"damage.bearing": 1},
           "grid": {"fault": ["inner_race"], "fault_width": [args.width], "fault_depth": [args.depth],
                    "speed_rpm": [args.speed], "radial_load": [args.load]}}
    (spec,) = plan_sweep(doc, ROOT).runs
    equal, g28 = {"bearing.ball_diameter_variation": 0.0}, {"bearing.ball_diameter_variation": 1.4e-6}
    cases = {"preset": spec.cfg, "preset, equal balls": with_changes(spec.cfg, **equal),
             "preset, G28 set (1.4 um)": with_changes(spec.cfg, **g28),
             "preset, round races": with_changes(spec.cfg, **ROUND),
             "preloaded": with_changes(spec.cfg, **PRELOADED),
             "preloaded, round races": with_changes(spec.cfg, **PRELOADED, **ROUND)}
    print(f"{args.base}: inner race {args.width * 1e3:.2f} mm, {args.speed:.0f} rpm, {args.load:.0f} N, "
          f"{args.seconds} s after {args.settle} s; {time.strftime('%Y-%m-%d %H:%M')}")
    print(f"{'case':<26} {'force: n':>9} {'mean/T':>7} {'CV %':>6} | {'accel: n':>8} {'mean/T':>7} {'CV %':>6}")
    rows = {}
    for name, cfg in cases.items():
        r = case(cfg, args)
        (nf, mf, cf), (na, ma, ca) = r["force"], r["accel"]
        print(f"{name:<26} {nf:9d} {mf:7.4f} {cf:6.2f} | {na:8d} {ma:7.4f} {ca:6.2f}")
        rows[name] = r
    if args.json:
        Path(args.json).write_text(json.dumps({"args": vars(args), "rows": rows}, indent=1))


if __name__ == "__main__":
    main()
