"""The paper's damaged-bearing signatures (paper §5.1–5.2, Figs 9–11), measured the paper's way
from a run's recorded streams (docs/reproduction.md, "The damaged-bearing study").

1. **Free vibration**: after the critical passage the bearing force vector turns at the first
   natural frequency (≈ 33.6 Hz) "until the minimum value of the superposed force fluctuation
   from the rotor imbalance hits zero", i.e. until the free-vibration component of the force
   falls below the synchronous (imbalance) one — :func:`free_vibration`.
2. **Whirl**: the inner ring's orbit rate over rotor speed (≈ 1.5× at 1 s, close to 2×
   later) — :func:`whirl_ratios`.
3. **Slip bursts**: periodic bursts of race slip, the highest near 5.4 s — :func:`slip_bursts`.
4. **Train speed**: cage over shaft speed (the train "breaks free" at ≈ 0.5× by 25 s).
5. **Vibration growth**: the damaged inner ring's vibration rises to a plateau near 25 s —
   :func:`vibration_growth`.

And the train's torque and traction balance along the run (:func:`train_balance`) — which
force holds the cage at its kinematic speed and how close the inner-race traction is to the
μN limit. Pure numpy over the stream dictionaries of
:func:`~rotor_rig.analysis.runup_summary.load_streams`.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray

from ..config import RigConfig
from ..model.contact import kragelsky
from .runup_summary import ORBIT_TIMES, col

__all__ = ["DRIFT_TIMES", "SLIP_BURST_THRESHOLD", "TABLE_HEADER", "free_vibration", "friction_peak", "inner_drift",
           "signatures", "slip_bursts", "table_row", "train_balance", "vibration_growth", "whirl_ratios"]

Array = NDArray[np.float64]
SLIP_BURST_THRESHOLD = 0.05   # m/s: 5× the Kragelsky law's peak slip (≈ 0.01 m/s): gross sliding


def _names(streams: dict, stream: str) -> list[str]:
    return [str(n) for n in streams[stream]["names"]]


def _mean_in(t: Array, x: Array, t0: float, half: float) -> float | None:
    m = (t >= t0 - half) & (t <= t0 + half)
    return float(x[m].mean()) if m.any() else None


def friction_peak(cfg: RigConfig) -> tuple[float, float]:
    """(μ_max, s*): the Kragelsky law's largest coefficient and the slip (m/s) where it peaks
    (paper eq. 25; beyond s* the law falls: gross sliding)."""
    f = cfg.contact.friction
    s_star = (f.b - f.c * f.a) / (f.c * f.b) if f.b > 0 else 0.0
    s_star = max(s_star, 1e-6)
    return float(kragelsky(s_star, f.a, f.b, f.c, f.d)), float(s_star)


def free_vibration(streams: dict, b: int, t_passage: float, window: float = 0.5, step: float = 0.1,
                   line_band: tuple[float, float] = (20.0, 50.0)) -> dict:
    """The bearing force's free vibration after the critical passage.

    In windows of ``window`` s every ``step`` s from the passage on, the complex spectrum of
    F_x + i F_y (mean removed) gives the forward free-vibration line (strongest in
    ``line_band`` Hz) and the synchronous line (at the rotor speed). Returns the free line's
    frequency in the first window (Hz), the time (s) at which it first falls below the
    synchronous line — when the force minimum hits zero and the vector turns synchronous
    again (paper Fig. 10) — and the free line's decay rate (1/s) fitted over the windows
    where it exceeds a tenth of its first value.
    """
    t_i, fx = col(streams, "internals", f"bearing{b}_force_x")
    _, fy = col(streams, "internals", f"bearing{b}_force_y")
    t_s, w = col(streams, "speed", "rotor_speed")
    dt = float(t_i[1] - t_i[0])
    n = round(window / dt)
    win = np.hanning(n)
    fr = np.fft.fftfreq(n, dt)
    t0s, free, sync, f_line = [], [], [], None
    t0 = t_passage
    while t0 + window <= float(t_i[-1]):
        i0 = int(np.searchsorted(t_i, t0))
        if i0 + n > t_i.size:
            break
        z = fx[i0:i0 + n] + 1j * fy[i0:i0 + n]
        spec = np.abs(np.fft.fft((z - z.mean()) * win)) * 2 / win.sum()
        f_rot = float(np.interp(t0 + 0.5 * window, t_s, w)) / (2 * math.pi)
        band = (fr > line_band[0]) & (fr < min(line_band[1], 0.9 * f_rot))
        near = np.abs(fr - f_rot) <= 2.0 / window
        if not band.any() or not near.any():
            break
        k = int(np.argmax(np.where(band, spec, -1.0)))
        if f_line is None:
            f_line = float(fr[k])
        t0s.append(t0 + 0.5 * window)
        free.append(float(spec[k]))
        sync.append(float(spec[near].max()))
        t0 += step
    t0s_a, free_a, sync_a = np.array(t0s), np.array(free), np.array(sync)
    below = np.nonzero(free_a < sync_a)[0]
    t_end = float(t0s_a[below[0]]) if below.size else None
    decay = None
    if free_a.size > 2:
        keep = free_a > 0.1 * free_a[0]
        keep[0] = True
        last = int(np.argmin(keep)) if not keep.all() else keep.size
        if last >= 3:
            decay = float(-np.polyfit(t0s_a[:last], np.log(free_a[:last]), 1)[0])
    return {"line_hz": f_line, "free_below_synchronous_s": t_end,
            "persistence_after_passage_s": None if t_end is None else t_end - t_passage,
            "passage_s": t_passage, "last_window_s": float(t0s_a[-1]) if t0s_a.size else None,
            "decay_rate_1_s": decay,
            "free_amplitude_N": free_a.tolist()[:1] + ([float(free_a[-1])] if free_a.size else []),
            "synchronous_amplitude_N": float(np.median(sync_a)) if sync_a.size else None}


def _revolutions(t: Array, x: Array, y: Array, t0: float, span: float, about_mean: bool,
                 frame: Array | None = None) -> float:
    """Turns of the vector (x, y) over [t0, t0 + span]: its unwrapped angle change / 2π, about
    the window's mean point (an orbit) or about the origin (a force vector); with ``frame`` (rad
    at each sample) in axes turned by that angle, i.e. the angle less ``frame``."""
    m = (t >= t0) & (t <= t0 + span)
    xx, yy = x[m], y[m]
    if about_mean:
        xx, yy = xx - xx.mean(), yy - yy.mean()
    ang = np.unwrap(np.arctan2(yy, xx))
    if frame is not None:
        ang = ang - frame[m]
    tt = t[m]
    return float(ang[-1] - ang[0]) / (2 * math.pi) * span / float(tt[-1] - tt[0])   # per sample span


def whirl_ratios(streams: dict, b: int, times: tuple[float, ...] = ORBIT_TIMES, turns: float = 2.0,
                 ball_count: int | None = None) -> dict:
    """As the paper reads Figs 10 and 11: the revolutions of the inner ring of bearing b's orbit
    (about the orbit's centre) and of the bearing force vector (about the origin) per shaft
    revolution, over ``turns`` shaft rotations from each time (``whirl``, ``force_rotation``:
    in the fixed axes).

    Beside them the frames the paper's numbers might be in (docs/reproduction.md, the whirl's
    frame): ``whirl_minus_omega_frame``, the same orbit in axes turning at −Ω (its angle plus
    the rotor's: ``whirl`` + 1 for a clean orbit), and ``force_rotation_rotor_frame``, the
    force vector relative to the rotor (``force_rotation`` − 1). ``ball_passes_per_turn``:
    Z (whirl − ξ), the balls the orbit's direction passes per shaft turn (Z ``ball_count``, given;
    ξ the measured cage / shaft speed) — the same in every frame, so that a polygonal orbit shows
    Z (whirl − ξ) / its revolutions per turn vertices in the frame it is plotted in."""
    t_d, ix = col(streams, "displacement", f"inner_ring{b}_x")
    _, iy = col(streams, "displacement", f"inner_ring{b}_y")
    t_i, fx = col(streams, "internals", f"bearing{b}_force_x")
    _, fy = col(streams, "internals", f"bearing{b}_force_y")
    t_s, th = col(streams, "speed", "rotor_angle")
    cage = col(streams, "speed", f"cage{b}_angle")[1] if ball_count is not None else None
    out: dict = {"whirl": {}, "force_rotation": {}, "whirl_minus_omega_frame": {}, "force_rotation_rotor_frame": {},
                 "ball_passes_per_turn": {}}
    for tt in times:
        th0 = float(np.interp(tt, t_s, th))
        t_end = float(np.interp(th0 + turns * 2 * math.pi, th, t_s)) if th[-1] > th0 + turns * 2 * math.pi else None
        if t_end is None or t_end > min(float(t_d[-1]), float(t_i[-1])):
            continue
        key, span = f"{tt:g}", t_end - tt
        w = _revolutions(t_d, ix, iy, tt, span, True) / turns
        out["whirl"][key] = w
        out["force_rotation"][key] = _revolutions(t_i, fx, fy, tt, span, False) / turns
        out["whirl_minus_omega_frame"][key] = _revolutions(t_d, ix, iy, tt, span, True,
                                                           frame=-np.interp(t_d, t_s, th)) / turns
        out["force_rotation_rotor_frame"][key] = _revolutions(t_i, fx, fy, tt, span, False,
                                                              frame=np.interp(t_i, t_s, th)) / turns
        if cage is not None:
            xi = (float(np.interp(t_end, t_s, cage)) - float(np.interp(tt, t_s, cage))) / (turns * 2 * math.pi)
            out["ball_passes_per_turn"][key] = ball_count * (w - xi)
    return out


def slip_bursts(streams: dict, b: int, after: float = 2.0, factor: float = 2.0,
                threshold: float = SLIP_BURST_THRESHOLD) -> dict:
    """Bursts of race slip in bearing b after ``after`` s (past the spin-up and the critical
    passage). The slip's envelope is the largest race slip in each shaft revolution; a burst
    is a run of revolutions whose envelope exceeds both ``factor`` × the run's median envelope
    (the level every spall passage reaches) and ``threshold`` (m/s). Returns the median
    envelope, the number of bursts, the highest envelope (m/s) and its time (s)."""
    t, s = col(streams, "internals", f"bearing{b}_max_slip")
    t_s, th = col(streams, "speed", "rotor_angle")
    m = t >= after
    t, s = t[m], s[m]
    rev = np.floor(np.interp(t, t_s, th) / (2 * math.pi)).astype(np.int64)
    if t.size == 0:
        return {"median_envelope_m_s": None, "count": 0, "highest_m_s": None, "highest_at_s": None}
    edges = np.nonzero(np.diff(rev))[0] + 1
    starts = np.concatenate([[0], edges])
    env = np.maximum.reduceat(s, starts)
    t_rev = t[starts]
    level = float(np.median(env))
    hot = env > max(factor * level, threshold)
    count = int(np.sum(hot[1:] & ~hot[:-1]) + (1 if hot.size and hot[0] else 0))
    k = int(np.argmax(env))
    return {"median_envelope_m_s": level, "threshold_m_s": max(factor * level, threshold), "count": count,
            "highest_m_s": float(env[k]), "highest_at_s": float(t_rev[k]),
            "burst_times_s": [float(x) for x in t_rev[hot & ~np.concatenate([[False], hot[:-1]])][:20]]}


DRIFT_TIMES = (0.6, 1.0, 2.0, 5.0, 7.5, 10.0, 15.0, 20.0, 25.3, 30.0)


def inner_drift(streams: dict, b: int, times: tuple[float, ...] = DRIFT_TIMES, half: float = 0.05) -> dict:
    """The mean drift δ_state − δ_geometric of bearing b's inner contacts (internals
    ``bearing{b}_inner_drift``; 0 with geometric contacts; docs/model.md §3.11) over ±``half``
    s about each time (nm), and its largest magnitude over the run (nm)."""
    names = [str(n) for n in streams["internals"]["names"]]
    if f"bearing{b}_inner_drift" not in names:
        return {"mean_nm": {}, "largest_nm": None}
    t, d = col(streams, "internals", f"bearing{b}_inner_drift")
    out = {f"{tt:g}": v * 1e9 for tt in times if (v := _mean_in(t, d, tt, half)) is not None}
    return {"mean_nm": out, "largest_nm": float(np.max(np.abs(d))) * 1e9 if d.size else None}


def vibration_growth(streams: dict, b: int, window: float = 1.0, start: float = 2.0) -> dict:
    """The inner ring of bearing b's vibration level: RMS of its displacement about the
    window's mean orbit centre, in ``window`` s windows from ``start`` s on (µm). Returns the
    levels at 2, 5, 10, 20, 25 s and at the end, the time the level first reaches 90 % of its
    final value (the mean of the last 3 windows), and final over the lowest level."""
    t, x = col(streams, "displacement", f"inner_ring{b}_x")
    _, y = col(streams, "displacement", f"inner_ring{b}_y")
    edges = np.arange(start, float(t[-1]) - window + 1e-9, window)
    level = []
    for e in edges:
        m = (t >= e) & (t < e + window)
        level.append(float(np.sqrt(np.mean((x[m] - x[m].mean()) ** 2 + (y[m] - y[m].mean()) ** 2))) * 1e6)
    lv = np.array(level)
    if lv.size == 0:
        return {"levels_um": {}, "final_um": None, "reaches_90pct_of_final_s": None, "final_over_lowest": None}
    final = float(lv[-3:].mean())
    centres = edges + 0.5 * window
    reach = np.nonzero(lv >= 0.9 * final)[0]
    picks = {f"{tt:g}": float(np.interp(tt, centres, lv)) for tt in (2.5, 5.0, 10.0, 20.0, 25.0) if tt <= centres[-1]}
    return {"levels_um": picks, "final_um": final,
            "reaches_90pct_of_final_s": float(centres[reach[0]]) if reach.size else None,
            "final_over_lowest": final / float(lv.min()) if lv.min() > 0 else None}


def train_balance(cfg: RigConfig, streams: dict, b: int, times: tuple[float, ...] = ORBIT_TIMES,
                  half: float = 0.25) -> dict:
    """The train of bearing b at each time (means over ±``half`` s): the cage's speed over the
    shaft's, the torques on the cage — the guidance's rotational damping c_r(θ̇ − θ̇_c) pulling
    it towards shaft speed, the balls' push through the pockets holding it back (N m) — the
    inner-race traction use Σ|F_t| / (μ_max ΣN⁺), the loaded race contacts past the friction
    peak (sliding), and the damage velocity source's power (W). Channels a run did not record
    (streams from before they existed) are None, but the guidance torque, which the speeds give."""
    mu_max, _ = friction_peak(cfg)
    t_s, w = col(streams, "speed", "rotor_speed")
    _, wc = col(streams, "speed", f"cage{b}_speed")
    names = _names(streams, "internals")
    t_i = streams["internals"]["t"]

    def ch(name: str) -> Array | None:
        n = name.format(b=b)
        return col(streams, "internals", n)[1] if n in names else None

    guide = cfg.bearing.cage.rotational_damping * (w - wc)
    pocket, load, traction = ch("cage{b}_pocket_torque"), ch("bearing{b}_inner_load"), ch("bearing{b}_inner_traction")
    sliding, power = ch("bearing{b}_sliding_contacts"), ch("bearing{b}_damage_power")
    out: dict = {"mu_max": mu_max}
    for tt in times:
        if tt + half > float(t_s[-1]):
            continue
        row = {"cage_to_shaft": _mean_in(t_s, wc, tt, half) / max(_mean_in(t_s, w, tt, half) or 1.0, 1e-9),
               "guidance_torque_N_m": _mean_in(t_s, guide, tt, half)}
        row["pocket_torque_N_m"] = None if pocket is None else _mean_in(t_i, pocket, tt, half)
        if load is not None and traction is not None:
            lo, tr = _mean_in(t_i, load, tt, half), _mean_in(t_i, traction, tt, half)
            row["inner_load_N"] = lo
            row["traction_use"] = tr / (mu_max * lo) if lo else None
        row["sliding_contacts"] = None if sliding is None else _mean_in(t_i, sliding, tt, half)
        row["damage_power_W"] = None if power is None else _mean_in(t_i, power, tt, half)
        out[f"{tt:g}"] = row
    return out


def signatures(cfg: RigConfig, cases: dict[str, dict], summaries: dict[str, dict]) -> dict:
    """The five signatures (module docstring) of a run's cases (``cases``: streams by case name,
    ``summaries``: :func:`~rotor_rig.analysis.runup_summary.summarize` of each), and the
    damaged train's balance."""
    b = cfg.damage.bearing
    out: dict = {}
    for case, s in cases.items():
        t_c = summaries[case]["critical_passage_s"]
        row = {"free_vibration": free_vibration(s, b, t_c), **whirl_ratios(s, b, ball_count=cfg.bearing.ball_count),
               "slip_bursts": slip_bursts(s, b), "cage_to_shaft": summaries[case]["cage_to_shaft_speed"],
               "vibration": vibration_growth(s, b), "inner_drift": inner_drift(s, b)}
        if case == "damaged":
            row["train_balance"] = train_balance(cfg, s, b)
        out[case] = row
    return out


def _f(x, fmt: str) -> str:
    return "—" if x is None else format(x, fmt)


def table_row(name: str, sig: dict) -> str:
    """One markdown row of the variant × signature table (docs/reproduction.md) from
    :func:`signatures`' result: (1) free vibration line and how long after the passage it
    outlasts the synchronous force, undamaged / damaged; (2) whirl per shaft turn at 1 s and
    10–25 s; (3) slip bursts and the highest; (4) cage over shaft speed at 25.3 s; (5) the
    damaged inner ring's vibration level at 5 s and at the end, and when it reaches 90 %."""
    u, d = sig.get("undamaged"), sig.get("damaged")

    def persist(c):
        if c is None:
            return "—"
        fv = c["free_vibration"]
        if fv["persistence_after_passage_s"] is None and fv.get("last_window_s") is not None:   # never crossed
            return f"{_f(fv['line_hz'], '.1f')} Hz, the whole run (> {fv['last_window_s'] - fv['passage_s']:.0f} s)"
        return f"{_f(fv['line_hz'], '.1f')} Hz, {_f(fv['persistence_after_passage_s'], '.2f')} s"

    cells = [name, f"{persist(u)} / {persist(d)}"]
    cw = []
    for c in (u, d):
        if c is None:
            cw.append("—")
            continue
        w = c["whirl"]
        cw.append(f"{_f(w.get('1'), '.2f')}, {_f(w.get('10'), '.2f')}, {_f(w.get('25.3'), '.2f')}")
    cells.append(" / ".join(cw))
    if d is not None:
        sb = d["slip_bursts"]
        cells.append(f"{sb['count']} (highest {_f(sb['highest_m_s'], '.3f')} m/s at {_f(sb['highest_at_s'], '.1f')} s)")
        cells.append(_f(d["cage_to_shaft"].get("25.3"), ".4f"))
        v = d["vibration"]
        cells.append(f"{_f(v['levels_um'].get('5'), '.2f')} → {_f(v['final_um'], '.2f')} µm, 90 % at "
                     f"{_f(v['reaches_90pct_of_final_s'], '.1f')} s")
    else:
        cells += ["—", "—", "—"]
    return "| " + " | ".join(cells) + " |"


TABLE_HEADER = ("| variant | (1) free line, outlasts the 1× by: undamaged / damaged | (2) whirl per turn at 1, 10, "
                "25.3 s: undamaged / damaged | (3) slip bursts after 2 s (damaged) | (4) cage/shaft at 25.3 s "
                "(damaged) | (5) damaged inner-ring vibration, 5 s → end |\n|---|---|---|---|---|---|")
