"""Health indicators of a snapshot and the shape of a trend (rotor_rig/analysis/health_indicators.py,
docs/datasets.md §6): their limits on signals whose answer is known."""

from __future__ import annotations

import numpy as np
import pytest

from rotor_rig.analysis.health_indicators import indicators, spectral_kurtosis, trend_shape

RATE = 25600.0


def impacts(f_fault: float, seconds: float = 1.0, seed: int = 0) -> np.ndarray:
    """Gaussian noise plus decaying 5 kHz bursts at ``f_fault`` Hz (an impacting defect)."""
    rng = np.random.default_rng(seed)
    t = np.arange(int(seconds * RATE)) / RATE
    x = rng.normal(0.0, 1.0, t.size)
    for t0 in np.arange(0.0, seconds, 1.0 / f_fault):
        k = t >= t0
        x[k] += 8.0 * np.exp(-(t[k] - t0) / 2e-4) * np.sin(2 * np.pi * 5000.0 * (t[k] - t0))
    return x


def test_gaussian_noise_has_kurtosis_3_and_no_spectral_kurtosis():
    x = np.random.default_rng(1).normal(0.0, 2.0, int(2 * RATE))
    hi = indicators(x, RATE, 120.0, (3000.0, 11000.0))
    assert hi["rms"] == pytest.approx(2.0, rel=0.02)
    assert hi["kurtosis"] == pytest.approx(3.0, abs=0.1)
    assert abs(hi["spectral_kurtosis"]) < 0.05


def test_impacts_raise_kurtosis_the_band_and_the_line_at_their_rate():
    noise = np.random.default_rng(0).normal(0.0, 1.0, int(RATE))
    hi_noise = indicators(noise, RATE, 120.0, (3000.0, 11000.0))
    hi = indicators(impacts(120.0), RATE, 120.0, (3000.0, 11000.0))
    assert hi["kurtosis"] > 5.0
    assert hi["spectral_kurtosis"] > 0.3 > 10 * abs(hi_noise["spectral_kurtosis"])
    assert hi["envelope_line"] > 20 * hi_noise["envelope_line"]
    off = indicators(impacts(120.0), RATE, 157.0, (3000.0, 11000.0))   # a frequency the impacts do not have
    assert hi["envelope_line"] > 10 * off["envelope_line"]
    assert spectral_kurtosis(impacts(120.0), RATE, (100.0, 1000.0)) < 0.5 * hi["spectral_kurtosis"]


def test_trend_shape_tells_monotone_late_rises_from_early_and_noisy_ones():
    t = np.linspace(0.0, 10.0, 41)
    late = 1.0 + np.exp(t - 9.0)                 # flat, then a rise in the last part of life
    early = 1.0 + 5.0 * (1.0 - np.exp(-t))       # a rise that levels off
    noisy = late + np.random.default_rng(2).normal(0.0, 0.5, t.size)
    s_late, s_early, s_noisy = (trend_shape(t, v, healthy_until=1.0) for v in (late, early, noisy))
    assert s_late["monotonicity"] == pytest.approx(1.0) and s_late["late_rise"] > 0.8
    assert s_early["late_rise"] < 0.1
    assert s_noisy["monotonicity"] < 0.8 and s_noisy["noise"] > 5 * s_late["noise"]
