"""The kinematic prediction of the rated-speed source's drift (analysis/source_kinematics.py,
docs/model.md §3.11, reading ii) against its closed form, and the study job's bad input."""

from __future__ import annotations

import math

import numpy as np
import pytest
from helpers import REPO

from rotor_rig.analysis.source_kinematics import source_drift_along
from rotor_rig.config import load_config
from rotor_rig.jobs import source_drift
from rotor_rig.model.bearing import Bearing

PI64 = REPO / "config" / "study" / "integrated_rated_pi64.yaml"


def _path(source, speeds: tuple[float, float], dt: float = 2e-6) -> tuple[np.ndarray, np.ndarray]:
    """A ball's angle from the damage centre, crossing the source from its + edge at passing
    speed speeds[0] (m/s, < 0) to the centre and on at speeds[1]."""
    half = 0.6 * source.width
    t1, t2 = half / abs(speeds[0]), half / abs(speeds[1])
    n1, n2 = (20 * math.ceil(tt / dt / 20) for tt in (t1, t2))   # the speed changes on a 20th sample
    t = np.concatenate([np.linspace(0.0, t1, n1 + 1), t1 + np.linspace(0.0, t2, n2 + 1)[1:]])
    x = np.where(t <= t1, half + speeds[0] * t, speeds[1] * (t - t1))
    r_i = source.race_radius
    return t, np.column_stack([x / r_i, x / r_i + 2 * math.pi])   # one ball, and one a whole turn on


@pytest.mark.parametrize(("entry", "exit_"), [(1.0, 1.0), (0.5, 1.0), (1.0, 0.25)])
def test_a_passage_leaves_the_rated_depth_times_the_difference_of_the_inverse_speeds(entry, exit_):
    """Entry half at ẋ₁, exit half at ẋ₂ (fractions of ẋ_rated): the drift left is
    ∫v_D dt = D_s ẋ_rated (1/ẋ₂ − 1/ẋ₁), D_s = v w_s (1 − r)/(2|ẋ_rated|) — 0 at a steady speed,
    −D_s when the ball enters at half speed — and at the centre D_s (1 − ẋ_rated/ẋ₁)."""
    cfg = load_config(PI64)
    p = Bearing(cfg, cfg.damage.bearing_index).faults[0]
    rate = p.source_rate
    t, phi = _path(p, (entry * rate, exit_ * rate))
    drift = source_drift_along(t, phi, p)
    left = drift[-1]
    expected = p.depth * rate * (1.0 / (exit_ * rate) - 1.0 / (entry * rate))
    assert left == pytest.approx([expected, expected], abs=1e-3 * p.depth)
    # at the centre: −D_s ẋ_rated/ẋ₁ from the entry lobe, less the D_s the geometric δ takes out there
    centre = int(np.argmin(np.abs(phi[:, 0])))
    assert drift[centre, 0] == pytest.approx(p.depth * (1.0 - 1.0 / entry), abs=1e-3 * p.depth)
    coarse = source_drift_along(t[::20], phi[::20], p)[-1]          # ≈ 40 µs samples, subdivided
    assert coarse == pytest.approx(left, abs=1e-3 * p.depth)


def test_the_job_refuses_a_source_that_follows_the_ball(tmp_path, capsys):
    """A --source with source_speed passing (∫v_D over a passage is 0): one line, exit 2."""
    rc = source_drift.main(["--config", str(PI64), "--source", str(REPO / "config" / "paper_20sim.yaml"),
                            "--out", str(tmp_path / "x.json")])
    err = capsys.readouterr().err.strip().splitlines()
    assert rc == 2 and len(err) == 1 and "source_speed" in err[0]
    assert not (tmp_path / "x.json").exists()
