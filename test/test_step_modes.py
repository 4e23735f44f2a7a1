"""The rosenbrock_w2 step rings the rig's ring modes as the model does (docs/engine.md §2.6).

The live rig linearised about healthy rolling at 3600 rpm: its ring-dominated modes below 15 kHz
(the 7.2–7.4 kHz and 13.3–13.4 kHz pairs, where the balls take part by 3–11 %) against the
engine's own rosenbrock_w2 step at the live preset's h (rotor_rig.engine.step_modes: W as the engine
factors it, applied column by column). With the balls' normal damping weak and the ball–ring
coupling in W, each decays within 10 % of its own rate and rings within 3 % of its frequency;
with the normal damping strong at least one of them decays 30 % too fast (the check tells the
two apart).
"""

from __future__ import annotations

import pytest
from helpers import REPO

from rotor_rig.config import load_config, with_changes
from rotor_rig.engine.engine import Engine
from rotor_rig.engine.step_modes import linearised, mode_table, step_amplification, w_inverse
from rotor_rig.units import RPM


@pytest.fixture(scope="module")
def ring_modes():
    cfg = with_changes(load_config(REPO / "config" / "live.yaml"), **{"damage.enabled": False})
    e = Engine(cfg)
    e.set_speed_profile(3600 * RPM, 0.02)
    e.advance(e.h * round(0.05 / e.h))
    sysm, t, y, h = e.system, e.t, e.y.copy(), e.h
    J = linearised(sysm, t, y)
    steps = {d: (step_amplification(J, w_inverse(sysm, t, y, h, d), h), h) for d in ("weak", "strong")}
    rows = mode_table(sysm, J, steps, band=(2000.0, 15000.0), min_ring=0.5)
    assert len(rows) >= 4, rows   # the two pairs of ring modes
    return rows


def test_weak_normal_damping_keeps_the_ring_modes(ring_modes):
    for r in ring_modes:
        decay, freq = r["weak"]
        assert 0.9 <= decay <= 1.1, r
        assert abs(freq - 1.0) <= 0.03, r


def test_strong_normal_damping_damps_a_ring_mode(ring_modes):
    assert max(r["strong"][0] for r in ring_modes) > 1.3, ring_modes
