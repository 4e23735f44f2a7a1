"""Benchmark: the shaft-rate modulation of an inner-race fault's envelope, with radial
clearance against the preloaded bearing under the same load (docs/model.md §3.12).

An inner-race spall turns with the shaft through the load zone: with clearance its impacts are
strong in the zone and weak or absent outside it, so the squared-envelope spectrum carries
sidebands at BPFI ± 1× beside the BPFI line; a preloaded bearing loads every ball, and its
impacts vary less over a turn. Per case (the ``--base`` preset preloaded — P_d 0,
``contact.preload`` 10 N, the paper's damping, dry — and with each ``--clearance``: P_d,
``contact.preload`` 0, ``contact.damping_model`` in_contact, the base's oil), the sweep's own run
(docs/datasets.md §2) of an inner-race fault; on the damaged bearing's vertical radial
accelerometer, band-passed to ``--band``: the squared envelope's BPFI line, its ±1× sidebands
(each the largest bin within ±2 bins of BPFI ± f_shaft, f_shaft from the run's speed) and their
mean over the line (dB), and the envelope's 1× line over its BPFI line.

    .venv/bin/python benchmarks/load_zone_modulation.py [--base config/dataset.yaml]
        [--clearance 10e-6 18e-6] [--speed 1800] [--load 100] [--width 0.53e-3] [--depth 0.1e-3]
        [--settle 0.3] [--duration 2.0] [--band 8000 24000] [--json out.json]
"""

from __future__ import annotations

import argparse
import json
import math
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from rotor_rig.analysis.envelope import line_to_floor, squared_envelope_spectrum  # noqa: E402
from rotor_rig.config import default_config_path, load_config  # noqa: E402
from rotor_rig.jobs.dataset_export import metadata  # noqa: E402
from rotor_rig.jobs.dataset_run import simulate_run  # noqa: E402
from rotor_rig.jobs.sweep_plan import plan_sweep  # noqa: E402

SENSOR = "90deg_radial"   # vertical, in line with the load zone


def case(base: str, changes: dict, args: argparse.Namespace) -> dict:
    doc = {"base": base, "settle": args.settle, "duration": args.duration,
           "set": {"damage.bearing": 1, **changes},
           "grid": {"fault": ["inner_race"], "fault_width": [args.width], "fault_depth": [args.depth],
                    "speed_rpm": [args.speed], "radial_load": [args.load]}}
    (spec,) = plan_sweep(doc, ROOT).runs
    t0 = time.monotonic()
    acc = simulate_run(spec)["accelerometer"]
    wall = time.monotonic() - t0
    rate = float(acc["rate"])
    meta = metadata(spec, rate)
    names = list(acc["names"])
    x = np.asarray(acc["data"])[:, names.index(f"bearing{int(meta['bearing'])}_{SENSOR}")]
    f, spec_env = squared_envelope_spectrum(x, rate, tuple(args.band))
    shaft = args.speed / 60.0
    bpfi = meta["BPFI_per_shaft_hz"] * shaft
    # the measured line: the largest bin within ±1.5 % of the rated BPFI (slip moves it)
    near = np.abs(f - bpfi) <= 0.015 * bpfi
    bpfi = float(f[near][np.argmax(spec_env[near])])
    a0, lo, hi = (line_to_floor(f, spec_env, f0)[0] for f0 in (bpfi, bpfi - shaft, bpfi + shaft))
    return {"changes": changes, "bpfi_hz": bpfi, "line": a0, "lower": lo, "upper": hi,
            "sidebands_db": 20 * math.log10(0.5 * (lo + hi) / a0), "shaft_line_db": 20 * math.log10(
                line_to_floor(f, spec_env, shaft)[0] / a0), "wall_s": wall, "rtf": (args.settle + args.duration) / wall}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--base", default="config/dataset.yaml")
    ap.add_argument("--clearance", type=float, nargs="+", default=[10e-6, 18e-6], help="P_d (m)")
    ap.add_argument("--speed", type=float, default=1800.0, help="rpm")
    ap.add_argument("--load", type=float, default=100.0, help="radial load (N)")
    ap.add_argument("--width", type=float, default=0.53e-3, help="spall width (m)")
    ap.add_argument("--depth", type=float, default=0.1e-3, help="spall depth (m)")
    ap.add_argument("--settle", type=float, default=0.3)
    ap.add_argument("--duration", type=float, default=2.0)
    ap.add_argument("--band", type=float, nargs=2, default=[8000.0, 24000.0])
    ap.add_argument("--json", default=None)
    args = ap.parse_args()
    preloaded = load_config(default_config_path("paper")).bearing_support()   # the paper's 10 N, dry
    cases = [preloaded] + [{"bearing.clearance": c, "contact.preload": 0.0, "contact.damping_model": "in_contact"}
                           for c in args.clearance]
    print(f"{args.base}: inner race {args.width * 1e3:.2f} mm × {args.depth * 1e6:.0f} µm, {args.speed:.0f} rpm, "
          f"{args.load:.0f} N, {args.duration} s after {args.settle} s, band {args.band} Hz; "
          f"{time.strftime('%Y-%m-%d %H:%M')}")
    print(f"{'case':<28} {'BPFI (Hz)':>9} {'line':>10} {'-1x':>10} {'+1x':>10} "
          f"{'sidebands':>10} {'1x line':>9} {'RTF':>6}")
    rows = []
    for changes in cases:
        r = case(args.base, changes, args)
        label = ("preload 10 N" if changes is preloaded
                 else f"clearance {changes['bearing.clearance'] * 1e6:.0f} µm")
        print(f"{label:<28} {r['bpfi_hz']:9.2f} {r['line']:10.4g} {r['lower']:10.4g} {r['upper']:10.4g} "
              f"{r['sidebands_db']:+8.1f}dB {r['shaft_line_db']:+7.1f}dB {r['rtf']:6.3f}")
        rows.append({"case": label, **r})
    if args.json:
        Path(args.json).write_text(json.dumps({"args": vars(args), "rows": rows}, indent=1))


if __name__ == "__main__":
    main()
