"""Figures for the documentation (PNG, matplotlib with the Agg backend).

    python -m rotor_rig.analysis.doc_figures [--config FILE] [--out docs/figures]

- ``campbell.png``: the rotor's whirl frequencies against speed on 1e7 N/m supports
  (forward/backward), with the 1× line — docs/model.md §2.6, the gyroscopic split of the rocking mode.
- ``spall_burst.png``: outer-ring radial acceleration of the damaged bearing at 3600 rpm from
  the fast engine (51.2 kHz stream), with the ball-pass period marked — the spall's bursts.
"""

from __future__ import annotations

import argparse
import math
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

from ..config import RigConfig, default_config_path, load_config
from ..model.rotor import Rotor
from ..units import RPM
from .modes import rotor_modes

__all__ = ["campbell_figure", "spall_burst_figure"]


def campbell_figure(cfg: RigConfig, path: Path, stiffness: float = 1e7, max_rpm: float = 6000.0) -> Path:
    """Campbell diagram of the first four whirl pairs on linear supports (basis with attachment modes)."""
    rotor = Rotor.from_config(cfg, basis="free_free_attachment")
    rpms = np.linspace(0.0, max_rpm, 31)
    fw, bw = [], []
    for rpm in rpms:
        modes = rotor_modes(rotor, stiffness, rpm, damped=False)
        fw.append([m.hz for m in modes if m.whirl == "forward"][:3])
        bw.append([m.hz for m in modes if m.whirl == "backward"][:3])
    fw, bw = np.array(fw), np.array(bw)
    fig, ax = plt.subplots(figsize=(6.4, 4.2), dpi=120)
    for k in range(fw.shape[1]):
        ax.plot(rpms, fw[:, k], "C0-", label="forward" if k == 0 else None)
        ax.plot(rpms, bw[:, k], "C3--", label="backward" if k == 0 else None)
    ax.plot(rpms, rpms / 60, "k:", label="1× rotor speed")
    ax.set_xlabel("rotor speed (rpm)")
    ax.set_ylabel("whirl frequency (Hz)")
    ax.set_ylim(0, 700)
    ax.set_title(f"Campbell diagram, supports {stiffness:.0e} N/m (undamped)")
    ax.legend(loc="upper left")
    ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)
    return path


def spall_burst_figure(cfg: RigConfig, path: Path, window: float = 0.012) -> Path:
    """Damaged bearing's outer-ring radial acceleration at 3600 rpm (fast engine)."""
    import dataclasses

    from ..engine.engine import Engine

    cfg = dataclasses.replace(cfg, damage=dataclasses.replace(cfg.damage, enabled=True))
    e = Engine(cfg)
    w = 3600 * RPM
    e.set_speed_profile(w, 0.02)
    e.advance(e.h * round(0.04 / e.h))
    chunk = e.advance(e.h * round(window / e.h))
    acc = chunk.blocks["accelerometer"]
    speed = chunk.blocks["speed"]
    b = cfg.damage.bearing_index
    ch = acc.names.index(f"bearing{b + 1}_{cfg.simulation.sensor_angles_deg[0]:g}deg_radial")
    t = acc.t0 + np.arange(acc.data.shape[0]) / acc.rate
    cage = speed.data[:, speed.names.index(f"cage{b + 1}_speed")].mean()
    period = 2 * math.pi / (cfg.bearing.ball_count * (w - cage))
    fig, ax = plt.subplots(figsize=(6.4, 3.6), dpi=120)
    ax.plot((t - t[0]) * 1e3, acc.data[:, ch], lw=0.7)
    ax.set_xlabel("time (ms)")
    ax.set_ylabel("radial acceleration (m/s²)")
    ax.set_title(f"Outer ring of bearing {b + 1}, inner-race spall, 3600 rpm ({acc.rate / 1000:g} kHz stream); "
                 f"1/BPFI = {period * 1e3:.2f} ms", fontsize=9)
    ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)
    return path


def main() -> None:
    ap = argparse.ArgumentParser(description="documentation figures")
    ap.add_argument("--config", default=None)
    ap.add_argument("--out", default="docs/figures")
    args = ap.parse_args()
    cfg = load_config(args.config or default_config_path())
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    print(campbell_figure(cfg, out / "campbell.png"))
    print(spall_burst_figure(cfg, out / "spall_burst.png"))


if __name__ == "__main__":
    main()
