"""The machine's background vibration (docs/model.md §7.1): its lines at their frequencies and
levels, the broadband noise's RMS and band, its scaling with speed, chunking, snapshots,
seeds, and an engine whose outputs it changes by exactly itself."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest
from helpers import REPO

from rotor_rig.config import ConfigError, load_config, with_changes
from rotor_rig.engine.background import MachineBackground
from rotor_rig.engine.engine import Engine

RATE = 102400.0
W_REF = 3600.0 * math.pi / 30.0
ANGLES = (0.0, 90.0)


def background(**changes):
    cfg = load_config(REPO / "config" / "fast.yaml").background
    return MachineBackground(dataclasses.replace(cfg, **changes), RATE, 2, ANGLES, seed=7)


def steady(n: int, speed: float = W_REF, step0: int = 0):
    t = (step0 + np.arange(n)) / RATE
    return t, speed * t, np.full(n, speed)


def line_amplitude(x: np.ndarray, f: float, rate: float) -> float:
    """The amplitude of the component at ``f`` (Hz) of ``x`` (a whole number of its periods)."""
    t = np.arange(x.size) / rate
    return 2.0 * abs(np.mean(x * np.exp(-2j * math.pi * f * t)))


def test_shaft_lines_turn_with_the_rotor_at_their_rms_and_phase_and_grow_with_speed_squared():
    bg = background(shaft_harmonics=(0.3, 0.1), shaft_harmonic_phases_deg=(0.0, 30.0))
    n = int(RATE * 0.1)            # 6 turns at 3600 rpm
    _, angle, speed = steady(n)
    x = bg.signal(0, 1.0 / RATE, angle, speed)
    radial0, tangential0, radial90 = x[:, 0], x[:, 1], x[:, 2]
    assert line_amplitude(radial0, 60.0, RATE) == pytest.approx(math.sqrt(2) * 0.3, rel=1e-6)
    assert line_amplitude(radial0, 120.0, RATE) == pytest.approx(math.sqrt(2) * 0.1, rel=1e-6)
    assert np.sqrt(np.mean(radial0 ** 2)) == pytest.approx(math.hypot(0.3, 0.1), rel=1e-6)
    # a turning vector: the 90° sensor sees the 1× line a quarter turn later, the
    # circumferential channel in quadrature
    second = 2 * angle + math.radians(30)
    expected = math.sqrt(2) * (0.3 * np.cos(angle - math.pi / 2) + 0.1 * np.cos(second - math.pi / 2))
    np.testing.assert_allclose(radial90, expected, atol=1e-12)
    np.testing.assert_allclose(tangential0, math.sqrt(2) * (0.3 * np.sin(angle) + 0.1 * np.sin(second)), atol=1e-12)
    np.testing.assert_allclose(x[:, 4:], x[:, :4], atol=0)        # bearing 2 as bearing 1
    half = bg.signal(0, 1.0 / RATE, angle, speed / 2)
    np.testing.assert_allclose(half, x / 4, atol=1e-15)


def test_the_electrical_line_is_constant_and_on_every_channel():
    bg = background(electrical_amplitude=0.05, electrical_frequency=100.0)
    n = int(RATE / 100.0) * 10
    _, angle, speed = steady(n, speed=0.0)
    x = bg.signal(0, 1.0 / RATE, angle, speed)
    for c in range(x.shape[1]):
        assert line_amplitude(x[:, c], 100.0, RATE) == pytest.approx(math.sqrt(2) * 0.05, rel=1e-9)


def test_broadband_noise_has_its_rms_in_its_band_grows_with_speed_and_is_gaussian():
    bg = background(broadband_rms=0.5, broadband_band=(1000.0, 8000.0))
    n = int(RATE * 4)
    _, angle, speed = steady(n)
    x = bg.signal(0, 1.0 / RATE, angle, speed)[int(RATE * 0.05):]      # past the filter's start
    rms = np.sqrt(np.mean(x ** 2, axis=0))
    np.testing.assert_allclose(rms, 0.5, rtol=0.03)
    spectrum = np.abs(np.fft.rfft(x[:, 0])) ** 2
    f = np.fft.rfftfreq(x.shape[0], 1.0 / RATE)
    inside = spectrum[(f > 1000.0) & (f < 8000.0)].sum()
    assert inside / spectrum.sum() > 0.9                               # the skirts hold the rest
    assert spectrum[f > 20000.0].sum() / spectrum.sum() < 0.01
    z = x[:, 0] / x[:, 0].std()
    assert abs(np.mean(z ** 4) - 3.0) < 0.1                            # Gaussian: kurtosis 3
    assert abs(np.corrcoef(x[:, 0], x[:, 2])[0, 1]) < 0.05              # channels independent
    bg.reset()
    slow = bg.signal(0, 1.0 / RATE, angle, speed / 2)[int(RATE * 0.05):]
    np.testing.assert_allclose(slow, x / 2, rtol=1e-12, atol=1e-15)    # the same noise, half the level


def test_broadband_noise_falls_six_db_per_octave_above_its_corner_at_its_rms():
    """With a corner f_c the band's PSD is the flat one × 1/(1 + (ν/ν_c)²), ν = tan(π f/f_s) the
    bilinear transform's frequency: −6 dB per octave well above f_c (×4.3 in power from 8 to
    16 kHz at f_s = 102.4 kHz), flat well below it; RMS as set."""
    bg = background(broadband_rms=0.5, broadband_band=(200.0, 30000.0), broadband_corner=2000.0)
    n = int(RATE * 4)
    _, angle, speed = steady(n)
    x = bg.signal(0, 1.0 / RATE, angle, speed)[int(RATE * 0.05):, 0]
    assert np.sqrt(np.mean(x ** 2)) == pytest.approx(0.5, rel=0.03)
    psd = np.abs(np.fft.rfft(x)) ** 2
    f = np.fft.rfftfreq(x.size, 1.0 / RATE)

    def level(lo: float, hi: float) -> float:
        return float(np.mean(psd[(f > lo) & (f < hi)]))

    def roll_off(f1: float) -> float:
        return 1.0 + (math.tan(math.pi * f1 / RATE) / math.tan(math.pi * 2000.0 / RATE)) ** 2

    assert level(7500.0, 8500.0) / level(15000.0, 17000.0) == pytest.approx(roll_off(16000) / roll_off(8000), rel=0.1)
    assert level(400.0, 600.0) / level(700.0, 900.0) == pytest.approx(roll_off(800) / roll_off(500), rel=0.1)


@pytest.mark.parametrize("band", [(0.001, 1000.0), (0.1, 2000.0)])
def test_a_band_down_to_millihertz_is_scaled_to_its_rms_without_a_buffer_of_its_period(band):
    """A low edge of 0.001 Hz validates, and the background builds at once and holds its RMS:
    the noise power is Parseval's integral of |H|², not an impulse response of 200 periods of
    the low edge (153 GiB at 0.001 Hz before, 1.6 GB at 0.1 Hz). Power in 0.001-0.1 Hz is a
    10⁻⁴ share, so 2 s hold the RMS; the gain is also checked against the band's own
    equivalent noise bandwidth (2/f_s)·(f_high − f_low)·π/(2·4·sin(π/8))."""
    cfg = with_changes(load_config(REPO / "config" / "fast.yaml"),
                       **{"background.broadband_band": list(band), "background.broadband_rms": 0.5})
    bg = MachineBackground(cfg.background, RATE, 2, ANGLES, seed=7)
    lo, hi = band
    enbw = (hi - lo) * (math.pi / 8) / math.sin(math.pi / 8)    # a Butterworth band-pass, 4 poles per edge
    assert bg.broadband_gain ** -2 == pytest.approx(2.0 / RATE * enbw, rel=0.02)
    _, angle, speed = steady(int(RATE * 2))
    x = bg.signal(0, 1.0 / RATE, angle, speed)[int(RATE * 0.05):]
    np.testing.assert_allclose(np.sqrt(np.mean(x ** 2, axis=0)), 0.5, rtol=0.03)


def test_chunking_snapshots_and_seeds():
    bg = background(shaft_harmonics=(0.2,), shaft_harmonic_phases_deg=(10.0,), electrical_amplitude=0.05,
                    broadband_rms=0.4)
    n = 5000
    _, angle, speed = steady(n)
    whole = bg.signal(0, 1.0 / RATE, angle, speed)
    bg.reset()
    parts = [bg.signal(a, 1.0 / RATE, angle[a:b], speed[a:b]) for a, b in ((0, 1234), (1234, 1235), (1235, n))]
    np.testing.assert_array_equal(np.vstack(parts), whole)
    bg.reset()
    bg.signal(0, 1.0 / RATE, angle[:100], speed[:100])
    snap = bg.state()
    after = bg.signal(100, 1.0 / RATE, angle[100:], speed[100:])
    bg.set_state(snap)
    np.testing.assert_array_equal(bg.signal(100, 1.0 / RATE, angle[100:], speed[100:]), after)
    other = MachineBackground(bg.config, RATE, 2, ANGLES, seed=8)
    assert not np.allclose(other.signal(0, 1.0 / RATE, angle, speed), whole)


@pytest.mark.parametrize(("key", "value", "words"), [
    ("background.shaft_harmonic_phases_deg", [0.0], "one phase per line"),
    ("background.broadband_band", [5000.0, 1000.0], "low < high"),
    ("background.broadband_band", [1000.0, 60000.0], "0.4 × the step rate"),
    ("background.broadband_corner", 60000.0, "0.4 × the step rate"),
    ("background.broadband_corner", -1.0, "≥ 0"),
    ("background.electrical_frequency", 0.0, "> 0"),
    ("background.broadband_rms", -1.0, "≥ 0"),
    ("background.shaft_harmonics", [0.1] * 11, "at most 10"),
])
def test_a_bad_background_is_refused_naming_its_key(key, value, words):
    cfg = load_config(REPO / "config" / "fast.yaml")
    changes = {key: value}
    if key == "background.shaft_harmonics":
        changes["background.shaft_harmonic_phases_deg"] = [0.0] * 11
    with pytest.raises(ConfigError, match=key.replace(".", r"\.")) as err:
        with_changes(cfg, **changes)
    assert words in str(err.value)


def test_the_engine_adds_the_background_and_nothing_else():
    """The same run with and without the lines: the accelerometers differ by the lines alone
    (every other stream identical: the background is sensed, not felt)."""
    cfg = load_config(REPO / "config" / "fast.yaml")
    on = with_changes(cfg, **{"background.shaft_harmonics": [0.3, 0.1], "background.shaft_harmonic_phases_deg": [0, 0],
                              "background.electrical_amplitude": 0.05, "background.electrical_frequency": 120.0,
                              "simulation.accelerometer_noise": 0.0})
    off = with_changes(cfg, **{"simulation.accelerometer_noise": 0.0})
    w = 2 * math.pi * 50.0
    runs = {}
    for name, c in (("on", on), ("off", off)):
        e = Engine(c, start="static_equilibrium", speed=w)
        e.set_speed_profile(w, 0.01)
        e.advance(e.h * e.steps_for(0.1))      # past the decimators' start
        runs[name] = e.advance(e.h * e.steps_for(0.2)).blocks
    for stream in ("displacement", "speed", "internals", "tachometer"):
        np.testing.assert_array_equal(runs["on"][stream].data, runs["off"][stream].data)
    acc = runs["on"]["accelerometer"]
    diff = acc.data - runs["off"]["accelerometer"].data
    r = (w / W_REF) ** 2
    for c in (0, 2):    # the radial channels of bearing 1
        assert line_amplitude(diff[:, c], 50.0, acc.rate) == pytest.approx(math.sqrt(2) * 0.3 * r, rel=2e-3)
        assert line_amplitude(diff[:, c], 100.0, acc.rate) == pytest.approx(math.sqrt(2) * 0.1 * r, rel=2e-3)
        assert line_amplitude(diff[:, c], 120.0, acc.rate) == pytest.approx(math.sqrt(2) * 0.05, rel=2e-3)
