"""Record the kernels' outputs on fixed states (docs/engine.md §8): the lean kernels must give
the same numbers to round-off. Run once with the kernels whose outputs are the reference
(recorded with the kernels before the lean rewrite); writes ``kernel_reference.npz`` beside
this file.

    .venv/bin/python test/data/make_kernel_reference.py
    .venv/bin/python test/data/make_kernel_reference.py --states-only dataset_inner paper_inner …

``--states-only``: where a change of the step method moved the integrated states (not the
right-hand side), re-record only those cases' states after the spin-up and after the 40 steps
(``y_spun``, ``y_after``), the recorded right-hand side and its state kept; prints each old and
new state's largest difference relative to its largest entry.

Cases (one pit inside a loaded contact each, rig spun up to 3600 rpm for 30 ms): inner-race pit,
inner-race velocity source, outer-race pit, ball defect — on the dataset model (dynamic balls,
waviness, inextensional ring, rosenbrock_w2) — the inner-race pit on the paper model (rotating ring with
the breathing mode) with rosenbrock_w2 and with the first-order step, and on the fast preset
(quasi-static bearing, first-order step). Per case: the state, and f(t, y) with its contact
table, bearing outputs, sensor values and ring forces; then the state after 40 steps.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from rotor_rig.config import load_config, with_changes
from rotor_rig.engine.engine import Engine
from rotor_rig.model.contact import CONTACT_INNER, CONTACT_OUTER, OUT_NORMAL
from rotor_rig.units import RPM

ROOT = Path(__file__).resolve().parents[2]
# the dataset preset as it was recorded: its ring's centre fixed and the sensor on the ring (the
# preset has since put each ring in a housing, docs/model.md §7.2), the balls' normal damping strong
# (the preset's is now weak, docs/engine.md §2.6), the bearing preloaded with the paper's damping
# and dry (the preset's now has a clearance and an oil film, docs/model.md §3.12, §3.13), its balls
# equal (the preset's are now a G16 set, §3.15)
RING = {"housing.enabled": False, "simulation.accelerometer_location": "outer_ring",
        "simulation.contact_normal_damping": "strong", "bearing.clearance": 0.0, "contact.preload": 10.0,
        "contact.damping_model": "paper", "contact.oil_viscosity": 0.0, "bearing.ball_diameter_variation": 0.0}
CASES = {
    "dataset_inner": ("dataset.yaml", {**RING, "damage.location": "inner_race"}),
    "dataset_source": ("dataset.yaml", {**RING, "damage.location": "inner_race",
                                        "damage.formulation": "velocity_source"}),
    "dataset_outer": ("dataset.yaml", {**RING, "damage.location": "outer_race"}),
    "dataset_ball": ("dataset.yaml", {**RING, "damage.location": "ball"}),
    "paper_inner": ("paper.yaml", {"simulation.jacobian_every": 4}),   # the preset as recorded (now W every 8)
    # the first-order step: dynamic balls (the balls' finite-difference Jacobian), and the fast
    # preset's quasi-static bearing
    "paper_euler": ("paper.yaml", {"simulation.integrator": "linearly_implicit_euler", "simulation.oversampling": 20,
                                   "simulation.jacobian_every": 4}),
    "fast_inner": ("fast.yaml", {}),
}


def pit_under_loaded_ball(e: Engine, location: str) -> None:
    """Turn the rotor (inner race), the ball set (outer race) or ball 1 (ball defect) so that
    the defect's centre is 0.3 half-widths from the most loaded contact's point (the pit's
    slope inside the contact)."""
    sysm = e.system
    b = sysm.bearings[e.cfg.damage.bearing - 1]
    L, p, f = b.layout, b.params, b.faults[0]
    y = e.y
    if b.quasi_static:   # balls at ψ_j = ξθ + 2πj/Z: the θ that puts the pit under the lowest ball
        r = sysm.rotor.layout
        best = None
        for j in range(p.Z):
            for turn in range(-3, 4):
                th = (f.phase + 0.3 * 0.5 * f.width / p.r_i - 2 * math.pi * j / p.Z + 2 * math.pi * turn) \
                    / (p.cage_ratio - 1.0)
                psi = p.cage_ratio * th + 2 * math.pi * j / p.Z
                off = abs(math.remainder(psi + math.pi / 2, 2 * math.pi))
                if best is None or off < best[0]:
                    best = (off, th)
        y[r.theta] = best[1]
        return
    contacts, _ = sysm.outputs(e.t, y)
    k = CONTACT_INNER if location in ("inner_race", "ball") else CONTACT_OUTER
    j = 0 if location == "ball" else int(np.argmax(contacts[b.index, :, k, OUT_NORMAL]))
    alpha = math.atan2(y[L.y][j] - 0.0, y[L.x][j])
    half = 0.5 * f.width
    if location == "inner_race":
        r = sysm.rotor.layout
        y[r.theta] = alpha - f.phase - 0.3 * half / p.r_i
    elif location == "outer_race":
        turn = f.phase + 0.3 * half / p.r_o - alpha
        c, s = math.cos(turn), math.sin(turn)
        x, yy = y[L.x].copy(), y[L.y].copy()
        vx, vy = y[L.vx].copy(), y[L.vy].copy()
        y[L.x], y[L.y] = c * x - s * yy, s * x + c * yy
        y[L.vx], y[L.vy] = c * vx - s * vy, s * vx + c * vy
        cage = L.cage.start
        y[cage + 2] += turn
    else:   # ball defect facing the inner race at −n
        y[L.phi.start] = alpha + math.pi - f.phase - 0.3 * half / p.r_b


def spun_up(name: str) -> Engine:
    """Case ``name``'s engine spun up to 3600 rpm for 30 ms, the defect on and turned under the
    loaded contact (:func:`pit_under_loaded_ball`)."""
    file, changes = CASES[name]
    cfg = with_changes(load_config(ROOT / "config" / file), **changes)
    e = Engine(cfg)
    e.set_speed_profile(3600 * RPM, 0.02)
    e.advance(e.h * round(0.03 / e.h))
    e.set_damage(True)
    pit_under_loaded_ball(e, cfg.damage.location)
    return e


def main() -> None:
    out: dict[str, np.ndarray] = {}
    for name in CASES:
        e = spun_up(name)
        sysm = e.system
        t = e.t
        dy = sysm.rhs(t, e.y)
        healthy = sysm.contacts.copy()
        out[f"{name}/t"] = np.array([t])
        out[f"{name}/y"] = e.y.copy()
        out[f"{name}/drive"] = np.array([float(sysm.drive.prescribed), sysm.drive.torque, sysm.drive.speed_start,
                                         sysm.drive.speed_end, sysm.drive.ramp_start, sysm.drive.ramp_time])
        out[f"{name}/dy"] = dy
        out[f"{name}/contacts"] = sysm.contacts.copy()
        out[f"{name}/bearing_out"] = sysm.bearing_out.copy()
        out[f"{name}/sensors"] = sysm.sensors.copy()
        out[f"{name}/ring_forces"] = sysm.ring_forces.copy()
        sysm.set_damage(False)
        sysm.rhs(t, e.y)
        healthy = sysm.contacts.copy()
        sysm.set_damage(True)
        changed = np.abs(healthy - out[f"{name}/contacts"]).max()
        assert changed > 0.0, f"{name}: the defect is in no contact"
        out[f"{name}/y_spun"] = e.y.copy()
        e.advance(40 * e.h)
        out[f"{name}/y_after"] = e.y.copy()
        print(f"{name}: t = {t:.6f} s, defect changes the contact table by {changed:.3e}")
    np.savez_compressed(FILE, **out)


def spun_and_after(name: str) -> tuple[np.ndarray, np.ndarray]:
    """Case ``name``'s state after the spin-up (the defect turned under the loaded contact) and
    40 steps later, with the step as it is now."""
    e = spun_up(name)
    spun = e.y.copy()
    e.advance(40 * e.h)
    return spun, e.y.copy()


def states_only(names: list[str]) -> None:
    old = dict(np.load(FILE))
    for name in names:
        spun, after = spun_and_after(name)
        for key, new in (("y_spun", spun), ("y_after", after)):
            ref = old.get(f"{name}/{key}", old[f"{name}/y"] if key == "y_spun" else None)
            rel = np.abs(new - ref).max() / np.abs(ref).max()
            print(f"{name}/{key}: re-recorded, old → new differ by {rel:.3e} of the largest entry")
            old[f"{name}/{key}"] = new
    np.savez_compressed(FILE, **old)


FILE = Path(__file__).with_name("kernel_reference.npz")

if __name__ == "__main__":
    import sys

    if len(sys.argv) > 2 and sys.argv[1] == "--states-only":
        states_only(sys.argv[2:])
    else:
        main()
