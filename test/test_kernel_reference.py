"""The lean kernels compute what the kernels before them computed (docs/engine.md §8): on seven
recorded states with a defect inside a loaded contact — inner-race pit, velocity source,
outer-race pit, ball defect on the dataset model (waviness, inextensional ring, rosenbrock_w2), the
inner-race pit on the paper model (rotating ring, breathing mode) with rosenbrock_w2 and with the
first-order step, and on the fast preset (quasi-static bearing) — the right-hand side, its
contact table, bearing outputs, sensor values and ring forces, and the state 40 steps later,
equal the recorded ones (test/data/kernel_reference.npz, written by
test/data/make_kernel_reference.py) to round-off.

Round-off here: the contact table to 1e-14 of its largest entry; dy to 1e-13 of its largest
entry; the ring accelerations and the sensor values (M⁻¹(Q − Kq − Dq̇), whose terms cancel to
1e-5 of their size at the extensional roots) to 1e-9; the state after the spin-up and 40 steps
to 1e-12, and 10× that 40 steps through the pit later (1e-9 for the first-order step with
dynamic balls: its finite-difference Jacobian).
The rosenbrock_w2 cases' states after the spin-up and the 40 steps are those of the step with the ring in
W (docs/engine.md §2.2), re-recorded when it came (``make_kernel_reference.py --states-only``:
before it they differed by 4.2e-7 (dataset model) and 1.4e-7 (paper model) of the largest
entry; the right-hand side and its recorded state are unchanged).
"""

from __future__ import annotations

import sys

import numpy as np
import pytest
from helpers import REPO

from rotor_rig.config import load_config, with_changes
from rotor_rig.engine.engine import Engine
from rotor_rig.model.rotor import Drive
from rotor_rig.units import RPM

sys.path.insert(0, str(REPO / "test" / "data"))
from make_kernel_reference import CASES, pit_under_loaded_ball

REFERENCE = np.load(REPO / "test" / "data" / "kernel_reference.npz")


def _rel(a: np.ndarray, b: np.ndarray) -> float:
    return float(np.abs(a - b).max() / max(np.abs(b).max(), 1e-300))


@pytest.fixture(scope="module", params=list(CASES))
def case(request):
    file, changes = CASES[request.param]
    return request.param, with_changes(load_config(REPO / "config" / file), **changes)


def test_right_hand_side_equals_the_recorded_one(case):
    name, cfg = case
    e = Engine(cfg)
    sysm = e.system
    y = REFERENCE[f"{name}/y"].copy()
    t = float(REFERENCE[f"{name}/t"][0])
    dr = REFERENCE[f"{name}/drive"]
    sysm.drive = Drive(mode="speed" if dr[0] else "torque", torque=dr[1], speed_start=dr[2], speed_end=dr[3],
                       ramp_start=dr[4], ramp_time=dr[5])
    sysm.set_damage(True)
    dy = sysm.rhs(t, y)
    ref_contacts = REFERENCE[f"{name}/contacts"]
    healthy = sysm.contacts.copy()
    # the columns recorded (the table has since grown the integrated causality's δ̇ and drift)
    assert _rel(sysm.contacts[..., :ref_contacts.shape[-1]], ref_contacts) <= 1e-14
    assert _rel(sysm.bearing_out, REFERENCE[f"{name}/bearing_out"]) <= 1e-13
    assert _rel(sysm.ring_forces, REFERENCE[f"{name}/ring_forces"]) <= 1e-13
    assert _rel(dy, REFERENCE[f"{name}/dy"]) <= 1e-13
    assert _rel(sysm.sensors, REFERENCE[f"{name}/sensors"]) <= 1e-9
    # the defect is inside a contact: without it the table is another
    sysm.set_damage(False)
    sysm.rhs(t, y)
    assert np.abs(sysm.contacts - healthy).max() > 1e-3 * np.abs(healthy).max()


def test_forty_steps_end_where_the_recorded_ones_did(case):
    name, cfg = case
    e = Engine(cfg)
    e.set_speed_profile(3600 * RPM, 0.02)
    e.advance(e.h * round(0.03 / e.h))
    e.set_damage(True)
    pit_under_loaded_ball(e, cfg.damage.location)
    # the first-order step with dynamic balls differentiates each ball's contacts by finite
    # differences (a step of 1e-7 of the velocity): a round-off change in the state moves its
    # Jacobian at 1e-9, and the spin-up and the 40 steps through the pit carry that
    tol = 1e-9 if cfg.simulation.integrator == "linearly_implicit_euler" and cfg.bearing.ball_model == "dynamic" \
        else 1e-12
    assert _rel(e.y, REFERENCE[f"{name}/y_spun"]) <= tol
    e.advance(40 * e.h)
    # the 40 steps through the pit amplify a last-bit difference of the compiled code (another
    # host of the same CPU family and build gave 1.1e-12 on the dataset inner-race case): 10×
    # the spin-up's bound, still 4 decades below the smallest real change recorded (4.2e-7)
    assert _rel(e.y, REFERENCE[f"{name}/y_after"]) <= 10.0 * tol
