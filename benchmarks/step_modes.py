"""Benchmark: how the rosenbrock_w2 step damps and detunes each of the rig's modes (docs/engine.md §2.6).

The rig linearised about healthy rolling (the config, prescribed speed, spun up for ``--spinup``
s; :mod:`rotor_rig.engine.step_modes`): each oscillating mode in ``--band`` with a ring share of
at least ``--min-ring`` — its frequency, damping ratio and the bodies' shares — and, per step h
and normal damping asked for, the engine's rosenbrock_w2 step's decay and frequency of that mode as
ratios to the model's (decay 2: damped at twice the model's rate; frequency 0.9: 10 % low).

    .venv/bin/python benchmarks/step_modes.py [--config config/live.yaml] [--set KEY=VALUE ...]
        [--steps 9.766e-6 19.53e-6] [--damping strong weak] [--band 1000 30000] [--json out.json]
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from rotor_rig.config import load_config, parse_changes, with_changes  # noqa: E402
from rotor_rig.engine.engine import Engine  # noqa: E402
from rotor_rig.engine.step_modes import linearised, mode_table, step_amplification, w_inverse  # noqa: E402
from rotor_rig.engine.steppers import NORMAL_GAMMA  # noqa: E402
from rotor_rig.units import RPM  # noqa: E402


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--config", default=str(ROOT / "config" / "live.yaml"))
    ap.add_argument("--set", action="append", default=[], metavar="KEY=VALUE")
    ap.add_argument("--steps", type=float, nargs="+", default=None, help="steps h (s); default the config's")
    ap.add_argument("--damping", nargs="+", default=["strong", "weak"], choices=sorted(NORMAL_GAMMA))
    ap.add_argument("--band", type=float, nargs=2, default=(1000.0, 30000.0), help="modes shown (Hz)")
    ap.add_argument("--min-ring", type=float, default=0.3, help="modes shown: a ring share of at least this")
    ap.add_argument("--rpm", type=float, default=3600.0)
    ap.add_argument("--spinup", type=float, default=0.1)
    ap.add_argument("--json", default=None)
    args = ap.parse_args()
    cfg = with_changes(load_config(args.config), **{"damage.enabled": False, **parse_changes(args.set)})
    e = Engine(cfg)
    e.set_speed_profile(args.rpm * RPM, 0.02)
    e.advance(e.h * round(args.spinup / e.h))
    sysm, t, y = e.system, e.t, e.y.copy()
    J = linearised(sysm, t, y)
    steps = {}
    for h in args.steps or [cfg.simulation.step]:
        for d in args.damping:
            steps[f"{h * 1e6:.2f} µs {d}"] = (step_amplification(J, w_inverse(sysm, t, y, h, d), h), h)
    rows = mode_table(sysm, J, steps, tuple(args.band), args.min_ring)
    print(f"{args.config} {' '.join(args.set)}: healthy rolling at {args.rpm:g} rpm, {len(rows)} modes in "
          f"{args.band[0]:g}–{args.band[1]:g} Hz with a ring share ≥ {args.min_ring:g}; {time.strftime('%Y-%m-%d')}")
    print(f"{'f (kHz)':>8} {'ζ':>6} {'ring':>5} {'balls':>5}" + "".join(f" | {n:>16}: decay freq" for n in steps))
    for r in rows:
        print(f"{r['f_hz'] / 1e3:8.3f} {r['zeta']:6.3f} {r['ring']:5.2f} {r['balls']:5.2f}"
              + "".join(f" | {r[n][0]:23.2f} {r[n][1]:6.3f}" for n in steps))
    if args.json:
        Path(args.json).write_text(json.dumps({"args": vars(args), "modes": rows}, indent=1))
    return 0


if __name__ == "__main__":
    sys.exit(main())
