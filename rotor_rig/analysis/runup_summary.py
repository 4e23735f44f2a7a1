"""Headline numbers of the paper's run-up (paper §5) from the recorded streams of a case
(the numbers in ``summary.json``). Pure numpy: no ROS, no engine.

A case's streams: {"accelerometer" | "displacement" | "speed" | "internals": {"t", "data",
"names", "units", "rate"}} as :func:`rotor_rig.jobs.runup_job.run_case` returns or
``<case>_streams.npz`` holds.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
from numpy.typing import NDArray

from ..config import RigConfig
from ..units import RPM
from .envelope import fault_frequencies, line_to_floor, squared_envelope_spectrum

__all__ = ["ENVELOPE_BAND", "ORBIT_TIMES", "angle_rate", "col", "envelope_summary", "load_streams", "summarize"]

Array = NDArray[np.float64]
ORBIT_TIMES = (1.0, 5.4, 10.0, 25.3)   # s, the paper's Fig. 11
ENVELOPE_BAND = (2000.0, 12000.0)      # Hz: the outer ring's loaded resonances (≈ 4–9 kHz)


def load_streams(path: str | Path) -> dict[str, dict[str, Array]]:
    z = np.load(path)
    out: dict[str, dict[str, Array]] = {}
    for key in z.files:
        stream, _, field = key.partition("_")
        out.setdefault(stream, {})[field] = z[key]
    return out


def col(streams: dict, stream: str, name: str) -> tuple[Array, Array]:
    s = streams[stream]
    names = [str(n) for n in s["names"]]
    return s["t"], s["data"][:, names.index(name)]


def _window(t: Array, t0: float, half: float) -> NDArray[np.bool_]:
    return (t >= t0 - half) & (t <= t0 + half)


def angle_rate(t: Array, x: Array, y: Array, smooth: float) -> Array:
    """d/dt of the angle of (x, y) about its running mean (Hz), averaged over ``smooth`` s."""
    rate = 1.0 / (t[1] - t[0])
    n = max(1, round(smooth * rate))
    k = np.ones(n) / n
    xm = x - np.convolve(x, k, mode="same")
    ym = y - np.convolve(y, k, mode="same")
    ang = np.unwrap(np.arctan2(ym, xm))
    w = np.gradient(ang, t) / (2 * math.pi)
    return np.convolve(w, k, mode="same")


def summarize(cfg: RigConfig, streams: dict) -> dict:
    """Headline numbers of one case (the keys of ``summary.json``, docs/reproduction.md); each from
    the recorded streams."""
    b = cfg.damage.bearing                           # the bearing that carries the spall site
    rated = cfg.scenario.target_speed_rpm * RPM
    t_s, w = col(streams, "speed", "rotor_speed")
    _, wc = col(streams, "speed", f"cage{b}_speed")
    dur = float(t_s[-1])
    out: dict = {"simulated_s": round(dur, 6), "rated_rpm": cfg.scenario.target_speed_rpm}
    reached = np.nonzero(w >= 0.99 * rated)[0]
    out["time_to_99pct_rated_s"] = float(t_s[reached[0]]) if reached.size else None
    last = t_s >= dur - min(0.5, 0.2 * dur)
    out["final_speed_rpm"] = float(w[last].mean() / RPM)
    # lateral displacements from the sagged rest position (the mean over the run's last tenth)
    t_d, dx = col(streams, "displacement", "disc_x")
    _, dy = col(streams, "displacement", "disc_y")
    tail = t_d >= 0.9 * dur
    r_disc = np.hypot(dx - dx[tail].mean(), dy - dy[tail].mean())
    # critical-speed passage: the disc's largest swing during the run-up, after the first
    # 0.1 s (the paper start is undeformed: the shaft first drops into its sag)
    run_up = (t_d >= min(0.1, 0.5 * dur)) & (t_d <= (out["time_to_99pct_rated_s"] or dur))
    i_c = int(np.argmax(np.where(run_up, r_disc, -1.0)))
    t_c = float(t_d[i_c])
    out["critical_passage_s"] = t_c
    out["critical_passage_rpm"] = float(np.interp(t_c, t_s, w) / RPM)
    _, ix = col(streams, "displacement", f"inner_ring{b}_x")
    _, iy = col(streams, "displacement", f"inner_ring{b}_y")
    r_ir = np.hypot(ix - ix[tail].mean(), iy - iy[tail].mean())
    near = _window(t_d, t_c, 0.25)
    out["peak_disc_displacement_passage_um"] = float(r_disc[near].max() * 1e6)
    out["peak_inner_ring_displacement_passage_um"] = float(r_ir[near].max() * 1e6)
    end = t_d >= dur - min(1.0, 0.2 * dur)
    out["peak_disc_displacement_end_um"] = float(r_disc[end].max() * 1e6)
    out["peak_inner_ring_displacement_end_um"] = float(r_ir[end].max() * 1e6)
    # bearing force: magnitude, the rotation frequency of its vector, the inner ring's whirl
    t_i, fx = col(streams, "internals", f"bearing{b}_force_x")
    _, fy = col(streams, "internals", f"bearing{b}_force_y")
    f_rot = np.gradient(np.unwrap(np.arctan2(fy - np.median(fy), fx - np.median(fx))), t_i) / (2 * math.pi)
    after = (t_i >= t_c + 0.1) & (t_i <= t_c + 0.6)
    # the force vector's angle rate mixes the synchronous (imbalance) and the free-vibration
    # components; the free one's frequency is the strongest line of the complex spectrum of
    # F_x + i F_y over the half second after the passage, away from the (sweeping) 1×
    out["forceangle_rate_hz_after_passage"] = float(np.median(f_rot[after])) if after.any() else None
    win = (t_i >= t_c) & (t_i <= t_c + 0.5)
    out["force_rotation_hz_after_passage"] = None
    if win.sum() > 64:
        z = (fx[win] - fx[win].mean()) + 1j * (fy[win] - fy[win].mean())
        spec = np.abs(np.fft.fft(z * np.hanning(z.size)))
        fr = np.fft.fftfreq(z.size, t_i[1] - t_i[0])
        w_lo = float(np.interp(t_c, t_s, w)) / (2 * math.pi)
        band = (np.abs(fr) > 5.0) & (np.abs(fr) < 0.95 * w_lo)   # below the 1× of the window
        if band.any():
            out["force_rotation_hz_after_passage"] = float(abs(fr[band][np.argmax(spec[band])]))
    out["bearing_force_max_N"] = float(np.hypot(fx, fy).max())
    whirl = angle_rate(t_d, ix, iy, 0.05)
    w_d = np.interp(t_d, t_s, w) / (2 * math.pi)
    ratio = np.where(w_d > 1.0, whirl / np.maximum(w_d, 1e-9), np.nan)
    out["whirl_to_rotor_speed"] = {f"{tt:g}": float(np.nanmedian(ratio[_window(t_d, tt, 0.1)]))
                                   for tt in (1.0, 5.0, 10.0, 25.0) if tt + 0.1 <= dur}
    out["cage_to_shaft_speed"] = {f"{tt:g}": float(wc[_window(t_s, tt, 0.05)].mean() / w[_window(t_s, tt, 0.05)].mean())
                                  for tt in ORBIT_TIMES if tt + 0.05 <= dur}
    out["kinematic_cage_ratio"] = cfg.bearing.cage_ratio
    t_slip, slip = col(streams, "internals", f"bearing{b}_max_slip")
    k = int(np.argmax(slip))
    out["peak_slip_m_s"], out["peak_slip_at_s"] = float(slip[k]), float(t_slip[k])
    out["envelope"] = envelope_summary(cfg, streams, b)
    return out


def envelope_summary(cfg: RigConfig, streams: dict, b: int, span: float = 2.0) -> dict:
    """Squared-envelope spectrum of bearing b's outer-ring accelerometer over the last
    ``span`` s: amplitude at BPFI (from the measured shaft and cage speeds) and over the floor."""
    acc = streams["accelerometer"]
    rate = float(acc["rate"])
    names = [str(n) for n in acc["names"]]
    ch = names.index(next(n for n in names if n.startswith(f"bearing{b}_") and n.endswith("_radial")))
    t = acc["t"]
    span = min(span, 0.5 * t[-1])
    sel = t >= t[-1] - span
    f, spec = squared_envelope_spectrum(acc["data"][sel, ch], rate, ENVELOPE_BAND)
    t_s, w = col(streams, "speed", "rotor_speed")
    _, wc = col(streams, "speed", f"cage{b}_speed")
    win = t_s >= t[-1] - span
    ff = fault_frequencies(float(w[win].mean()), float(wc[win].mean()), cfg.bearing.ball_count)
    amp, ratio = line_to_floor(f, spec, ff.bpfi)
    _, lo_r = line_to_floor(f, spec, ff.bpfi - ff.shaft)
    _, hi_r = line_to_floor(f, spec, ff.bpfi + ff.shaft)
    return {"channel": names[ch], "window_s": span, "bpfi_hz": ff.bpfi, "bpfo_hz": ff.bpfo, "ftf_hz": ff.ftf,
            "shaft_hz": ff.shaft, "bpfi_amplitude": amp, "bpfi_over_floor": ratio,
            "sidebands_over_floor": [lo_r, hi_r], "band_hz": list(ENVELOPE_BAND)}
