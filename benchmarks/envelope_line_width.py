"""Benchmark: how sharp an inner-race fault's envelope line is — the model's against a public
record's, at the same resolution.

The squared-envelope spectrum (``rotor_rig.analysis.envelope``: band-pass, |analytic signal|²,
Hann window over the whole record) of a drive-end accelerometer, and per harmonic k = 1, 2, 3
of the line at BPFI: its frequency, its half-power (−3 dB) full width in Hz and in % of its
frequency, against the window's own half-power width (1.44 Δf for a Hann window of T s: a
strictly periodic signal's line). Slip that wanders spreads the line beyond the window and the
k-th harmonic k times as far (a phase that wanders); a jitter of each interval without memory
leaves the line as sharp and takes power out of the harmonics. Also the impacts' spacing from the
envelope (``impact_times``: each period's peak on the line's grid, the strong half kept): mean
interval over 1/BPFI and its CV (%). And the load zone's modulation as
``benchmarks/load_zone_modulation.py`` reads it: the mean of the BPFI ± 1× sidebands (each the
largest bin within ±2 bins) over the BPFI line, and the 1× line over it (dB).

Sources:

- ``--record FILE.mat``: a CWRU Bearing Data Center record (the variables ``X<nnn>_DE_time``
  and ``X<nnn>RPM``, 12 kHz; e.g. 105.mat, the 0.007 in inner-race fault at 0 hp, 1797 rpm, SKF
  6205: BPFI = 5.4152 × the shaft rate). Not part of this repository: the files are published by
  the Case Western Reserve University Bearing Data Center.
- the model: ``--base`` with an inner-race spall (``--width``, ``--depth``) at ``--speed`` and
  ``--load``, the sweep's own start and ``--settle`` s, ``--seconds`` recorded, the damaged
  bearing's vertical accelerometer resampled to the record's 12 kHz as the export does
  (``export.sample_rate: 12000``).

    .venv/bin/python benchmarks/envelope_line_width.py [--record 105.mat 106.mat …] [--base config/dataset.yaml]
        [--preloaded] [--speed 1797] [--load 50 100] [--background-scale 1 3] [--width 0.18e-3] [--seconds 10]
        [--band 2000 5000] [--json out.json]
"""

from __future__ import annotations

import argparse
import itertools
import json
import math
import re
import sys
import time
from pathlib import Path

import numpy as np
from scipy.signal import butter, hilbert, resample_poly, sosfiltfilt

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from rotor_rig.analysis.bearing_frequencies import defect_orders  # noqa: E402
from rotor_rig.analysis.envelope import line_to_floor, squared_envelope_spectrum  # noqa: E402
from rotor_rig.config import default_config_path, load_config  # noqa: E402
from rotor_rig.jobs.dataset_run import simulate_run  # noqa: E402
from rotor_rig.jobs.sweep_plan import plan_sweep  # noqa: E402

CWRU_6205_BPFI = 5.4152   # per shaft Hz, the Data Center's table for the drive-end 6205-2RS JEM SKF
RATE = 12000.0            # Hz, the record's and the comparison's sample rate
HANN_HALF_POWER_BINS = 1.44
PRELOADED = load_config(default_config_path("paper")).bearing_support()   # the paper's 10 N, dry


def half_power_width(f: np.ndarray, p: np.ndarray, k0: int) -> float:
    """Full width (Hz) at half the power of the peak at bin ``k0``, linearly interpolated."""
    half = 0.5 * p[k0]
    lo = k0
    while lo > 0 and p[lo] > half:
        lo -= 1
    hi = k0
    while hi < p.size - 1 and p[hi] > half:
        hi += 1
    f_lo = f[lo] + (half - p[lo]) / (p[lo + 1] - p[lo]) * (f[lo + 1] - f[lo])
    f_hi = f[hi - 1] + (p[hi - 1] - half) / (p[hi - 1] - p[hi]) * (f[hi] - f[hi - 1])
    return float(f_hi - f_lo)


def line_report(sig: np.ndarray, rate: float, bpfi: float, shaft_hz: float, band: tuple[float, float]) -> dict:
    """The SES lines at k·BPFI (k = 1, 2, 3), the load zone's modulation and the impacts' spacing."""
    f, amp = squared_envelope_spectrum(sig, rate, band)
    p = amp ** 2
    df = float(f[1] - f[0])
    lines = []
    for k in (1, 2, 3):
        near = np.nonzero(np.abs(f - k * bpfi) <= 0.02 * k * bpfi)[0]   # within ±2 %: the slip
        k0 = int(near[np.argmax(p[near])])
        width = half_power_width(f, p, k0)
        lines.append({"k": k, "hz": float(f[k0]), "width_hz": width, "width_pct": 100 * width / float(f[k0])})
    f1 = lines[0]["hz"]
    side = 0.5 * (line_to_floor(f, amp, f1 - shaft_hz)[0] + line_to_floor(f, amp, f1 + shaft_hz)[0])
    modulation = {"sidebands_db": 20 * math.log10(side / amp[np.argmin(np.abs(f - f1))]),
                  "shaft_line_db": 20 * math.log10(line_to_floor(f, amp, shaft_hz)[0] / amp[np.argmin(np.abs(f - f1))])}
    env = np.abs(hilbert(sosfiltfilt(butter(4, band, btype="bandpass", fs=rate, output="sos"), sig)))
    return {"seconds": sig.size / rate, "resolution_hz": df, "window_width_hz": HANN_HALF_POWER_BINS * df,
            "lines": lines, **modulation, **impact_times(env, rate, f1)}


def grid_peaks(env: np.ndarray, rate: float, start: float, period: float, n_per: int
               ) -> tuple[np.ndarray, np.ndarray]:
    """(time s, height) of the envelope's largest sample within ±0.3 period of each grid point
    start + k period (samples), the time refined by a parabola through it and its neighbours."""
    half = int(0.3 * period)
    times, heights = np.empty(n_per), np.empty(n_per)
    for k in range(n_per):
        c = round(start + k * period)
        lo, hi = max(c - half, 1), min(c + half, env.size - 2)
        i = lo + int(np.argmax(env[lo:hi]))
        a, b, cc = env[i - 1], env[i], env[i + 1]
        den = a - 2 * b + cc
        times[k] = (i + (0.5 * (a - cc) / den if den < 0 else 0.0)) / rate
        heights[k] = b
    return times, heights


def impact_times(env: np.ndarray, rate: float, f_line: float) -> dict:
    """The impacts on the line's grid: per period k the envelope's largest sample within ±0.3 T of
    t0 + k T (T = 1/f_line, t0 the phase that collects the most envelope; the grid then refitted
    three times to the strong impacts' times by least squares), its time refined by a parabola
    through it and its neighbours (the sample step is ≈ 1 % of T at 12 kHz); kept where its height
    is over the median of the grid's peaks (the load zone's impacts); the intervals of kept
    neighbours (k, k + 1): count, the grid's frequency, mean over T, CV (%)."""
    period = rate / f_line   # samples
    n_per = int(env.size / period) - 1
    phases = np.linspace(0.0, period, 32, endpoint=False)
    score = [env[(p + period * np.arange(n_per)).astype(int)].sum() for p in phases]
    start = phases[int(np.argmax(score))]
    for _ in range(3):   # the grid refitted to its strong impacts: the SES bin leaves f_line ±Δf/2
        times, heights = grid_peaks(env, rate, start, period, n_per)
        strong = heights > np.median(heights)
        k = np.arange(n_per)[strong]
        slope, icpt = np.polyfit(k, times[strong] * rate, 1)
        period, start = float(slope), float(icpt)
        n_per = int((env.size - start) / period) - 1
    f_line = rate / period
    times, heights = grid_peaks(env, rate, start, period, n_per)
    strong = heights > np.median(heights)
    both = strong[:-1] & strong[1:]
    iv = np.diff(times)[both]
    return {"intervals": int(iv.size), "grid_hz": f_line, "mean_over_T": float(iv.mean() * f_line),
            "cv_pct": float(100 * iv.std() / iv.mean())}


def read_record(path: Path) -> tuple[np.ndarray, float]:
    """(drive-end signal, shaft rpm) of a CWRU .mat record."""
    from scipy.io import loadmat

    m = loadmat(path)
    de = next(k for k in m if re.fullmatch(r"X\d+_DE_time", k))
    rpm = next((k for k in m if re.fullmatch(r"X\d+RPM", k)), None)
    return np.ravel(m[de]).astype(float), float(np.ravel(m[rpm])[0]) if rpm else math.nan


def model_signal(args: argparse.Namespace, load: float, scale: float, support: dict) -> tuple[np.ndarray, float, dict]:
    """(vertical accelerometer of the damaged bearing at 12 kHz, BPFI Hz, facts) of one model run."""
    doc = {"base": args.base, "settle": args.settle, "duration": args.seconds, "set": {"damage.bearing": 1, **support},
           "grid": {"fault": ["inner_race"], "fault_width": [args.width], "fault_depth": [args.depth],
                    "speed_rpm": [args.speed], "radial_load": [load],
                    "background_scale": [scale]}}
    (spec,) = plan_sweep(doc, ROOT).runs
    t0 = time.monotonic()
    acc = simulate_run(spec)["accelerometer"]
    wall = time.monotonic() - t0
    rate = float(np.ravel(acc["rate"])[0])
    sig = np.asarray(acc["data"])[:, list(acc["names"]).index("bearing1_90deg_radial")]
    up, down = int(RATE), round(rate)
    g = math.gcd(up, down)
    sig = resample_poly(sig, up // g, down // g)
    bpfi = defect_orders(spec.cfg.bearing)["BPFI"] * args.speed / 60.0
    return sig, bpfi, {"wall_s": wall, "native_rate": rate, "nominal_bpfi_hz": bpfi}


def show(name: str, r: dict) -> None:
    cells = " | ".join(f"{ln['k']}×: {ln['hz']:8.2f} Hz {ln['width_hz']:5.2f} Hz {ln['width_pct']:5.2f} %"
                       for ln in r["lines"])
    print(f"{name:<38} T {r['seconds']:5.2f} s, window {r['window_width_hz']:.3f} Hz | {cells} | "
          f"±1× {r['sidebands_db']:+5.1f} dB, 1× {r['shaft_line_db']:+6.1f} dB | "
          f"impacts {r['intervals']:4d}, mean/T {r['mean_over_T']:.4f}, CV {r['cv_pct']:.2f} %")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--record", type=Path, nargs="*", default=[], help="CWRU .mat records (12 kHz drive end)")
    ap.add_argument("--base", default="config/dataset.yaml")
    ap.add_argument("--speed", type=float, default=1797.0, help="rpm")
    ap.add_argument("--load", type=float, nargs="*", default=[50.0, 100.0], help="radial loads (N), a run each")
    ap.add_argument("--width", type=float, default=0.18e-3)
    ap.add_argument("--depth", type=float, default=0.1e-3)
    ap.add_argument("--settle", type=float, default=0.3)
    ap.add_argument("--seconds", type=float, default=10.0)
    ap.add_argument("--band", type=float, nargs=2, default=[2000.0, 5000.0], help="Hz, at 12 kHz")
    ap.add_argument("--background-scale", type=float, nargs="+", default=[1.0],
                    help="× the base's background levels (a run per load and scale)")
    ap.add_argument("--preloaded", action="store_true",
                    help="also the base with the paper's preloaded bearing (P_d 0, 10 N, dry): the bearing before "
                         "the clearance")
    ap.add_argument("--json", default=None)
    args = ap.parse_args()
    band = (args.band[0], args.band[1])
    rows: dict[str, dict] = {}
    print(f"squared envelope spectrum at {RATE:g} Hz, band {band[0]:g}-{band[1]:g} Hz, half-power widths; "
          f"{time.strftime('%Y-%m-%d %H:%M')}")
    for record in args.record:
        sig, rpm = read_record(record)
        n = min(sig.size, round(args.seconds * RATE))
        name = f"{record.stem} (CWRU, {rpm:.0f} rpm)"
        rows[name] = line_report(sig[:n], RATE, CWRU_6205_BPFI * rpm / 60.0, rpm / 60.0, band)
        show(name, rows[name])
    supports = {"": {}} | ({", preloaded": PRELOADED} if args.preloaded else {})
    for (label, support), load, scale in itertools.product(supports.items(), args.load, args.background_scale):
        sig, bpfi, facts = model_signal(args, load, scale, support)
        name = (f"model: {Path(args.base).name}{label}, {load:g} N"
                + (f", background ×{scale:g}" if scale != 1.0 else ""))
        rows[name] = line_report(sig, RATE, bpfi, args.speed / 60.0, band) | facts
        show(name, rows[name])
    if args.json:
        Path(args.json).write_text(json.dumps({"args": {k: [r.name for r in v] if k == "record" else v
                                                        for k, v in vars(args).items()}, "rows": rows}, indent=1))


if __name__ == "__main__":
    main()
