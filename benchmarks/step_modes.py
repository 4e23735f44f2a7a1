"""Benchmark: how the ROS2 step damps and detunes each of the rig's modes (docs/engine.md §2.6).

The rig linearised about healthy rolling (the preset's config, prescribed speed, spun up for
``--spinup`` s): J = ∂f/∂y by central differences of the right-hand side, its eigenvalues λ the
modes (frequency, damping ratio, and each body's share of the mode: ring, balls and cages,
rotor). The ROS2 step applied to ẏ = J y is y ← A y with

    K1 = W⁻¹J,  K2 = W⁻¹(J(I + hK1) − 2K1),  A = I + h(3/2 K1 + 1/2 K2),

W = I − hΓJ_b built as the engine builds it: J_b the blocks of J the step treats implicitly
(each bearing's balls and cage, each ring's order blocks; the rotor and the accounting states
explicit), Γ the balls' γ along their contact normal (``simulation.contact_normal_damping``) and
along the race, the rings' γ = 1 − 1/√2. Each mode's numerical eigenvalue μ of A (the one
nearest e^{λh}) gives its numerical decay rate and frequency, −Re ln μ / h and Im ln μ / h,
printed as ratios to the model's: a decay ratio of 2 is a mode the step damps at twice the
model's own rate.

    .venv/bin/python benchmarks/step_modes.py [--config config/live.yaml] [--set KEY=VALUE ...]
        [--steps 9.766e-6 19.53e-6] [--damping strong weak] [--band 1000 30000] [--json out.json]
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from rotor_rig.config import load_config, parse_changes, with_changes  # noqa: E402
from rotor_rig.engine.engine import Engine  # noqa: E402
from rotor_rig.engine.ros2_jacobians import GAMMA, GAMMA_RING  # noqa: E402
from rotor_rig.engine.steppers import NORMAL_GAMMA  # noqa: E402
from rotor_rig.units import RPM  # noqa: E402


def linearised(cfg, spinup: float, rpm: float):
    """(system, t, y, J) of the rig rolling at ``rpm`` after ``spinup`` s."""
    e = Engine(cfg)
    e.set_speed_profile(rpm * RPM, 0.02)
    e.advance(e.h * round(spinup / e.h))
    sysm, t, y = e.system, e.t, e.y.copy()
    scale = sysm.state_scale()
    J = np.zeros((y.size, y.size))
    for i in range(y.size):
        d = 1e-7 * scale[i]
        yp, ym = y.copy(), y.copy()
        yp[i] += d
        ym[i] -= d
        J[:, i] = (sysm.rhs(t, yp) - sysm.rhs(t, ym)) / (2 * d)
    J[-2:, :] = 0.0                      # the accounting states
    J[sysm.rotor.layout.omega, :] = 0.0  # the prescribed spin
    return sysm, t, y, J


def step_matrix(sysm, y, J, h: float, gamma_normal: float) -> np.ndarray:
    """The ROS2 step's A for ẏ = J y (module docstring)."""
    n = y.size
    M = np.zeros((n, n))
    Z = sysm.cfg.bearing.ball_count
    for b in sysm.bearings:
        L = b.layout
        idx = np.arange(L.offset, L.offset + L.size)
        G = np.eye(idx.size) * GAMMA                 # the cage's rows (and the balls' spin)
        for j in range(Z):
            bx, by = y[L.offset + j], y[L.offset + Z + j]
            nx, ny = np.array([bx, by]) / np.hypot(bx, by)
            for base in (0, L.npos):                 # both the q and the q̇ rows of the ball
                ix, iy = base + j, base + Z + j
                dg = gamma_normal - GAMMA
                G[ix, ix], G[iy, iy] = GAMMA + dg * nx * nx, GAMMA + dg * ny * ny
                G[ix, iy] = G[iy, ix] = dg * nx * ny
        M[np.ix_(idx, idx)] = G @ J[np.ix_(idx, idx)]
    for i, r in enumerate(sysm.rings):
        sq, sqd = sysm.ring_slices(i)
        for g in dict.fromkeys(r.groups.tolist()):
            k = np.nonzero(r.groups == g)[0]
            idx = np.concatenate([np.arange(sq.start, sq.stop)[k], np.arange(sqd.start, sqd.stop)[k]])
            M[np.ix_(idx, idx)] = GAMMA_RING * J[np.ix_(idx, idx)]
    Wi = np.linalg.inv(np.eye(n) - h * M)
    K1 = Wi @ J
    K2 = Wi @ (J @ (np.eye(n) + h * K1) - 2 * K1)
    return np.eye(n) + h * (1.5 * K1 + 0.5 * K2)


def modes(sysm, J, band: tuple[float, float]) -> list[dict]:
    """The oscillating modes of J in ``band`` (Hz): λ, frequency, damping ratio, body shares."""
    lam, V = np.linalg.eig(J)
    Vs = V / sysm.state_scale()[:, None]
    ring = np.concatenate([np.arange(s.start, s.stop) for i in range(len(sysm.rings)) for s in sysm.ring_slices(i)])
    balls = np.concatenate([np.arange(b.layout.offset, b.layout.offset + b.layout.size) for b in sysm.bearings])
    rotor = np.arange(sysm.rotor.layout.size)
    out = []
    for i in np.argsort(np.abs(lam.imag)):
        f = lam[i].imag / (2 * np.pi)
        if not band[0] <= f <= band[1]:
            continue
        v = np.abs(Vs[:, i]) ** 2
        out.append({"lam": lam[i], "f_hz": float(f), "zeta": float(-lam[i].real / abs(lam[i])),
                    "ring": float(v[ring].sum() / v.sum()), "balls": float(v[balls].sum() / v.sum()),
                    "rotor": float(v[rotor].sum() / v.sum())})
    return out


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--config", default=str(ROOT / "config" / "live.yaml"))
    ap.add_argument("--set", action="append", default=[], metavar="KEY=VALUE")
    ap.add_argument("--steps", type=float, nargs="+", default=None, help="steps h (s); default the preset's")
    ap.add_argument("--damping", nargs="+", default=["strong", "weak"], choices=sorted(NORMAL_GAMMA))
    ap.add_argument("--band", type=float, nargs=2, default=(1000.0, 30000.0), help="modes shown (Hz)")
    ap.add_argument("--min-ring", type=float, default=0.3, help="modes shown: ring share at least this")
    ap.add_argument("--rpm", type=float, default=3600.0)
    ap.add_argument("--spinup", type=float, default=0.1)
    ap.add_argument("--json", default=None)
    args = ap.parse_args()
    cfg = with_changes(load_config(args.config), **{"damage.enabled": False, **parse_changes(args.set)})
    sysm, t, y, J = linearised(cfg, args.spinup, args.rpm)
    ms = [m for m in modes(sysm, J, tuple(args.band)) if m["ring"] >= args.min_ring]
    steps = args.steps or [cfg.simulation.step]
    print(f"{args.config} {' '.join(args.set)}: healthy rolling at {args.rpm:g} rpm, {len(ms)} modes in "
          f"{args.band[0]:g}–{args.band[1]:g} Hz with a ring share ≥ {args.min_ring:g}")
    head = f"{'f (kHz)':>8} {'ζ':>6} {'ring':>5} {'balls':>5}"
    cols = [(h, d) for h in steps for d in args.damping]
    print(head + "".join(f" | {h * 1e6:5.2f} µs {d:>6}: decay, freq" for h, d in cols))
    table = []
    ratios = {}
    for h, d in cols:
        mu = np.linalg.eigvals(step_matrix(sysm, y, J, h, NORMAL_GAMMA[d])).astype(complex)
        for k, m in enumerate(ms):
            i = np.argmin(np.abs(mu - np.exp(m["lam"] * h)))
            ln = np.log(mu[i]) / h
            ratios[(h, d, k)] = (float(-ln.real / -m["lam"].real), float(abs(ln.imag) / m["lam"].imag))
    for k, m in enumerate(ms):
        cells = "".join(f" | {ratios[(h, d, k)][0]:21.2f}{ratios[(h, d, k)][1]:8.3f}" for h, d in cols)
        print(f"{m['f_hz'] / 1e3:8.3f} {m['zeta']:6.3f} {m['ring']:5.2f} {m['balls']:5.2f}" + cells)
        table.append({**{key: val for key, val in m.items() if key != "lam"},
                      "steps": {f"{h:g}/{d}": ratios[(h, d, k)] for h, d in cols}})
    if args.json:
        Path(args.json).write_text(json.dumps({"args": vars(args), "modes": table}, indent=1))
    return 0


if __name__ == "__main__":
    sys.exit(main())
