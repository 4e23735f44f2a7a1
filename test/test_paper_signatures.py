"""The paper's damaged-bearing signatures (analysis/paper_signatures.py, docs/reproduction.md)
measured on synthetic streams whose answer is known in closed form."""

from __future__ import annotations

import math

import numpy as np
import pytest
from helpers import PAPER_YAML

from rotor_rig.analysis.paper_signatures import (
    free_vibration,
    friction_peak,
    inner_drift,
    slip_bursts,
    vibration_growth,
    whirl_ratios,
)
from rotor_rig.config import load_config
from rotor_rig.model.contact import kragelsky

F_ROT = 60.0   # Hz, rotor
DUR = 30.0


def _stream(rate: float, names: list[str], columns: list[np.ndarray], t: np.ndarray) -> dict:
    return {"t": t, "data": np.column_stack(columns), "names": np.array(names), "rate": np.array(rate)}


def synthetic(force, orbit, slip) -> dict:
    """Streams of a rig at constant 60 Hz: bearing-1 force F(t) (complex, N), inner-ring
    orbit (complex, m) and largest race slip (m/s) given as functions of time."""
    t_i = np.arange(0, DUR, 1 / 1024.0)
    t_d = np.arange(0, DUR, 1 / 10240.0)
    w = 2 * math.pi * F_ROT
    f, z = force(t_i), orbit(t_d)
    zeros_i = np.zeros_like(t_i)
    return {
        "speed": _stream(1024.0, ["rotor_angle", "rotor_speed", "cage1_angle", "cage1_speed"],
                         [w * t_i, np.full_like(t_i, w), 0.38 * w * t_i, 0.38 * w + zeros_i], t_i),
        "internals": _stream(1024.0, ["bearing1_force_x", "bearing1_force_y", "bearing1_max_slip"],
                             [f.real, f.imag, slip(t_i)], t_i),
        "displacement": _stream(10240.0, ["inner_ring1_x", "inner_ring1_y"], [z.real, z.imag], t_d),
    }


def test_free_vibration_outlasts_the_synchronous_force_until_their_amplitudes_cross():
    """F = 50 e^{iΩt} + 400 e^{−0.5(t − 0.6)} e^{i2π·34t}: the free line is at 34 Hz, decays at
    0.5 1/s and falls below the synchronous one at 0.6 + ln 8 / 0.5 = 4.76 s."""
    w = 2 * math.pi * F_ROT

    def force(t):
        return 50 * np.exp(1j * w * t) + 400 * np.exp(-0.5 * (t - 0.6)) * np.exp(1j * 2 * math.pi * 34 * t)

    s = synthetic(force, lambda t: 0 * t + 0j, lambda t: 0 * t)
    fv = free_vibration(s, 1, 0.6)
    assert fv["line_hz"] == pytest.approx(34.0, abs=2.0)
    assert fv["free_below_synchronous_s"] == pytest.approx(0.6 + math.log(8) / 0.5, abs=0.15)
    assert fv["decay_rate_1_s"] == pytest.approx(0.5, rel=0.05)


def test_whirl_and_force_rotation_count_revolutions_per_shaft_turn():
    """An orbit about an offset centre turning 1.5× per shaft turn, a force vector at 2×, the
    cage at 0.38×: in axes turning at −Ω the orbit turns 2.5×, relative to the rotor the force
    1×, and the orbit's direction passes 8 (1.5 − 0.38) = 8.96 balls per shaft turn."""
    w = 2 * math.pi * F_ROT
    s = synthetic(lambda t: 80 * np.exp(2j * w * t), lambda t: 3e-6 + 1e-6j + 2e-6 * np.exp(1.5j * w * t),
                  lambda t: 0 * t)
    r = whirl_ratios(s, 1, ball_count=8)
    for tt in ("1", "5.4", "10", "25.3"):
        assert r["whirl"][tt] == pytest.approx(1.5, abs=0.01)
        assert r["force_rotation"][tt] == pytest.approx(2.0, abs=0.01)
        assert r["whirl_minus_omega_frame"][tt] == pytest.approx(2.5, abs=0.01)
        assert r["force_rotation_rotor_frame"][tt] == pytest.approx(1.0, abs=0.01)
        assert r["ball_passes_per_turn"][tt] == pytest.approx(8.96, abs=0.05)


def test_slip_bursts_are_counted_above_the_spall_level():
    """A 0.03 m/s slip at every spall passage, and three bursts to 0.3, 0.4 and 0.25 m/s."""
    bursts = ((5.0, 0.3), (5.4, 0.4), (8.0, 0.25))

    def slip(t):
        s = 0.03 * (np.sin(2 * math.pi * 295 * t) > 0.9)
        for t0, v in bursts:
            s = np.where(np.abs(t - t0) < 0.03, v, s)
        return s

    r = slip_bursts(synthetic(lambda t: 0j * t, lambda t: 0j * t, slip), 1)
    assert r["count"] == 3
    assert r["highest_m_s"] == pytest.approx(0.4)
    assert r["highest_at_s"] == pytest.approx(5.4, abs=0.05)
    assert r["median_envelope_m_s"] == pytest.approx(0.03)


def test_vibration_growth_finds_the_plateau():
    """An orbit growing as 1 − e^{−t/6}: the level reaches 90 % of its final value at
    t = −6 ln(0.1 + 0.9 e^{−29/6}) ≈ 13.5 s (final ≈ the 27–30 s mean)."""
    w = 2 * math.pi * F_ROT
    s = synthetic(lambda t: 0j * t, lambda t: 1e-6 * (1 - np.exp(-t / 6)) * np.exp(1j * w * t), lambda t: 0 * t)
    r = vibration_growth(s, 1)
    final = 1 - math.exp(-28.5 / 6)
    expected = -6 * math.log(1 - 0.9 * final)
    assert r["final_um"] == pytest.approx(final, rel=0.01)
    assert r["reaches_90pct_of_final_s"] == pytest.approx(expected, abs=0.6)
    assert r["final_over_lowest"] > 2


def test_friction_peak_is_the_kragelsky_maximum():
    cfg = load_config(PAPER_YAML)
    mu_max, s_star = friction_peak(cfg)
    f = cfg.contact.friction
    grid = np.linspace(1e-4, 0.1, 20001)
    mu = np.array([kragelsky(x, f.a, f.b, f.c, f.d) for x in grid])
    assert mu_max == pytest.approx(mu.max(), rel=1e-6)
    assert s_star == pytest.approx(grid[np.argmax(mu)], abs=1e-5)


def test_inner_drift_is_the_mean_contact_drift_at_each_time():
    """A drift falling at 0.2 µm/s from 2 s: −600 nm at 5 s, −4660 nm at 25.3 s, read at the
    report times (0.1 s means); no drift channel, none reported."""
    t = np.arange(0, DUR, 1 / 1024.0)
    d = -0.2e-6 * np.clip(t - 2.0, 0.0, None)
    s = {"internals": _stream(1024.0, ["bearing1_inner_drift"], [d], t)}
    r = inner_drift(s, 1)
    assert r["mean_nm"]["1"] == 0.0
    assert r["mean_nm"]["5"] == pytest.approx(-600.0, rel=1e-3)
    assert r["mean_nm"]["25.3"] == pytest.approx(-4660.0, rel=1e-3)
    assert r["largest_nm"] == pytest.approx(0.2e3 * (t[-1] - 2.0), rel=1e-9)
    assert "30" not in r["mean_nm"] or r["mean_nm"]["30"] < -5500
    assert inner_drift({"internals": _stream(1024.0, ["bearing1_force_x"], [d], t)}, 1)["mean_nm"] == {}
