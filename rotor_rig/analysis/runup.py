"""Headline numbers and figures of the paper's run-up (paper §5, Figs 9–15) from the
recorded streams of both cases. Pure numpy/matplotlib: no ROS, no engine.

A case's streams: {"accelerometer" | "displacement" | "speed" | "internals": {"t", "data",
"names", "units", "rate"}} as :func:`rotor_rig.nodes.runup.run_case` returns or
``<case>_streams.npz`` holds.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
from numpy.typing import NDArray

from ..config import RigConfig
from .envelope import fault_frequencies, line_to_floor, squared_envelope_spectrum

__all__ = ["ORBIT_TIMES", "figures", "load_streams", "summarize"]

Array = NDArray[np.float64]
RPM = 2 * math.pi / 60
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


def _angle_rate(t: Array, x: Array, y: Array, smooth: float) -> Array:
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
    """Headline numbers of one case (issue 7's list); each from the recorded streams."""
    b = cfg.damage.bearing + 1                       # the bearing that carries the spall site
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
    out["force_angle_rate_hz_after_passage"] = float(np.median(f_rot[after])) if after.any() else None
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
    whirl = _angle_rate(t_d, ix, iy, 0.05)
    w_d = np.interp(t_d, t_s, w) / (2 * math.pi)
    ratio = np.where(w_d > 1.0, whirl / np.maximum(w_d, 1e-9), np.nan)
    out["whirl_to_rotor_speed"] = {f"{tt:g}": float(np.nanmedian(ratio[_window(t_d, tt, 0.1)]))
                                   for tt in (1.0, 5.0, 10.0, 25.0) if tt + 0.1 <= dur}
    out["cage_to_shaft_speed"] = {f"{tt:g}": float(wc[_window(t_s, tt, 0.05)].mean() / w[_window(t_s, tt, 0.05)].mean())
                                  for tt in ORBIT_TIMES if tt + 0.05 <= dur}
    out["kinematic_cage_ratio"] = cfg.bearing.inner_race_radius / (cfg.bearing.inner_race_radius
                                                                   + cfg.bearing.outer_race_radius)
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


# --------------------------------------------------------------------------- figures

def figures(cfg: RigConfig, cases: dict[str, dict], summaries: dict[str, dict], out: str | Path) -> list[Path]:
    """PNG figures mirroring the paper's Figs 9–11, a ring-deformation snapshot (Figs 12–15)
    and the squared-envelope spectra; returns their paths."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    out = Path(out)
    b = cfg.damage.bearing + 1
    paths = []
    colours = {"undamaged": "tab:blue", "damaged": "tab:red"}

    # Fig. 9: lateral displacement of disc and inner ring
    fig, axes = plt.subplots(2, 1, figsize=(9, 6), sharex=True)
    for case, s in cases.items():
        t, x = col(s, "displacement", "disc_y")
        axes[0].plot(t, x * 1e3, lw=0.4, color=colours.get(case), label=case)
        t, x = col(s, "displacement", f"inner_ring{b}_y")
        axes[1].plot(t, x * 1e6, lw=0.4, color=colours.get(case), label=case)
    axes[0].set_ylabel("disc y (mm)")
    axes[1].set_ylabel(f"inner ring {b} y (µm)")
    axes[1].set_xlabel("time (s)")
    axes[0].legend(loc="upper right")
    fig.suptitle("Lateral displacement during the run-up (cf. paper Fig. 9)")
    paths.append(_save(fig, out / "fig09_displacement.png"))

    # Fig. 10: bearing force magnitude, force rotation speed and whirl speed / rotor speed
    fig, axes = plt.subplots(3, 1, figsize=(9, 8), sharex=True)
    for case, s in cases.items():
        t_i, fx = col(s, "internals", f"bearing{b}_force_x")
        _, fy = col(s, "internals", f"bearing{b}_force_y")
        t_s, w = col(s, "speed", "rotor_speed")
        f_rot = _angle_rate(t_i, fx, fy, 0.02)
        wr = np.interp(t_i, t_s, w) / (2 * math.pi)
        axes[0].plot(t_i, np.hypot(fx, fy), lw=0.4, color=colours.get(case), label=case)
        axes[1].plot(t_i, np.where(wr > 1, f_rot / np.maximum(wr, 1e-9), np.nan), lw=0.5, color=colours.get(case))
        t_d, ix = col(s, "displacement", f"inner_ring{b}_x")
        _, iy = col(s, "displacement", f"inner_ring{b}_y")
        whirl = _angle_rate(t_d, ix, iy, 0.05)
        wd = np.interp(t_d, t_s, w) / (2 * math.pi)
        axes[2].plot(t_d, np.where(wd > 1, whirl / np.maximum(wd, 1e-9), np.nan), lw=0.5, color=colours.get(case))
    axes[0].set_ylabel(f"|F| bearing {b} (N)")
    axes[1].set_ylabel("force rotation / rotor speed")
    axes[2].set_ylabel("whirl / rotor speed")
    for ax in axes[1:]:
        ax.set_ylim(-1, 3)
        ax.axhline(1.0, color="k", lw=0.5)
    axes[2].set_xlabel("time (s)")
    axes[0].legend(loc="upper right")
    fig.suptitle("Bearing force and whirl (cf. paper Fig. 10)")
    paths.append(_save(fig, out / "fig10_bearing_force.png"))

    # Fig. 11: inner-ring and cage orbits, two shaft turns at each time, damaged case
    case = "damaged" if "damaged" in cases else next(iter(cases))
    s = cases[case]
    times = [tt for tt in ORBIT_TIMES if tt + 0.05 <= float(s["speed"]["t"][-1])]
    if times:
        fig, axes = plt.subplots(1, len(times), figsize=(3.2 * len(times), 3.4), squeeze=False)
        t_d, ix = col(s, "displacement", f"inner_ring{b}_x")
        _, iy = col(s, "displacement", f"inner_ring{b}_y")
        t_i, cx = col(s, "internals", f"cage{b}_x")
        _, cy = col(s, "internals", f"cage{b}_y")
        t_s, w = col(s, "speed", "rotor_speed")
        for ax, tt in zip(axes[0], times, strict=True):
            span = 2 * 2 * math.pi / max(float(np.interp(tt, t_s, w)), 1.0)
            m1 = (t_d >= tt) & (t_d <= tt + span)
            m2 = (t_i >= tt) & (t_i <= tt + span)
            ax.plot(ix[m1] * 1e6, iy[m1] * 1e6, ".", ms=1.5, label="inner ring")
            ax.plot(cx[m2] * 1e6, cy[m2] * 1e6, ".", ms=2.5, label="cage")
            ax.set_title(f"t = {tt:g} s")
            ax.set_aspect("equal", "datalim")
            ax.set_xlabel("x (µm)")
        axes[0][0].set_ylabel("y (µm)")
        axes[0][0].legend(fontsize=7)
        fig.suptitle(f"Orbits of inner ring and cage centre, bearing {b}, {case} (cf. paper Fig. 11)")
        paths.append(_save(fig, out / "fig11_orbits.png"))

    # outer-ring deformation snapshot (cf. Figs 12–15): u_R(θ) magnified 100×
    from ..model.ring import OuterRing

    ring = OuterRing(cfg)
    if ring.size:
        fig, ax = plt.subplots(figsize=(5, 5))
        t_i = s["internals"]["t"]
        names = [str(n) for n in s["internals"]["names"]]
        q_cols = [names.index(f"ring{b}_{c}") for c in ring.coordinate_names]
        th = np.linspace(0, 2 * np.pi, 361)
        rp = ring.params
        shapes = np.array([[rp.coef[k, 0] * np.cos(rp.order[k] * x) + rp.coef[k, 1] * np.sin(rp.order[k] * x)
                            for k in range(ring.size)] for x in th])
        a = cfg.outer_ring.mean_radius
        ax.plot(a * np.cos(th) * 1e3, a * np.sin(th) * 1e3, "k:", lw=0.6, label="undeformed")
        t_snap = [tt for tt in ORBIT_TIMES if tt <= t_i[-1]] or [float(t_i[-1])]
        for tt in t_snap:
            q = s["internals"]["data"][int(np.argmin(np.abs(t_i - tt))), q_cols]
            u = shapes @ q
            r = a + 100 * u
            ax.plot(r * np.cos(th) * 1e3, r * np.sin(th) * 1e3, lw=1, label=f"t = {tt:g} s")
        ax.set_aspect("equal")
        ax.set_xlabel("x (mm)")
        ax.set_ylabel("y (mm)")
        ax.legend(fontsize=7, loc="upper right")
        ax.set_title(f"Outer ring {b}, radial deformation ×100, {case}")
        paths.append(_save(fig, out / "ring_deformation.png"))

    # squared-envelope spectrum with the fault frequencies
    fig, ax = plt.subplots(figsize=(9, 4))
    for case, s in cases.items():
        env = summaries[case]["envelope"]
        acc = s["accelerometer"]
        names = [str(n) for n in acc["names"]]
        sel = acc["t"] >= acc["t"][-1] - env["window_s"]
        f, spec = squared_envelope_spectrum(acc["data"][sel, names.index(env["channel"])], float(acc["rate"]),
                                            ENVELOPE_BAND)
        keep = f <= 1000
        ax.semilogy(f[keep], spec[keep], lw=0.7, color=colours.get(case), label=case)
    env = summaries[case]["envelope"]
    for name, fr in (("1×", env["shaft_hz"]), ("FTF", env["ftf_hz"]), ("BPFO", env["bpfo_hz"]),
                     ("BPFI", env["bpfi_hz"])):
        ax.axvline(fr, color="k", ls="--", lw=0.6)
        ax.text(fr, ax.get_ylim()[1], f" {name}", rotation=90, va="top", fontsize=8)
    ax.set_xlabel("frequency (Hz)")
    ax.set_ylabel("squared envelope ((m/s²)²)")
    ax.set_title(f"Squared-envelope spectrum, {env['channel']}, last {env['window_s']:g} s")
    ax.legend()
    paths.append(_save(fig, out / "envelope_spectrum.png"))
    return paths


def _save(fig, path: Path) -> Path:
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    import matplotlib.pyplot as plt

    plt.close(fig)
    return path
