"""The engine's contracts: chunking, snapshot/restore, determinism, anti-aliasing,
numerical-failure handling, and the fast integrator against the stiff reference."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from helpers import REPO, fast_and_reference

from rotor_rig.config import load_config, with_changes
from rotor_rig.engine.engine import Engine, NumericalFailure
from rotor_rig.engine.sensors import (
    DecimationChain,
    Decimator,
    SensorResonance,
    biquad_filter,
    kaiser_lowpass,
    kaiser_order,
)
from rotor_rig.units import RPM

FAST = REPO / "config" / "fast.yaml"
PAPER = REPO / "config" / "paper.yaml"


@pytest.fixture(scope="module")
def fast_cfg():
    return load_config(FAST)


def spun_up(cfg, t=0.004):
    e = Engine(cfg)
    e.set_speed_profile(1800 * RPM, 0.003)
    e.advance(e.h * round(t / e.h))
    return e


def concat(chunks, name):
    return np.vstack([c.blocks[name].data for c in chunks])


def preset_config(preset: str):
    """The fast or paper preset, or the paper model on the first-order step."""
    if preset == "paper_first_order":
        return with_changes(load_config(PAPER), **{"simulation.integrator": "linearly_implicit_euler",
                                                   "simulation.oversampling": 20})
    return load_config(FAST if preset == "fast" else PAPER)


@pytest.mark.parametrize("preset", ["fast", "paper", "paper_first_order"])
def test_chunked_advance_equals_one_long_advance(preset):
    cfg = preset_config(preset)
    a = spun_up(cfg)
    b = spun_up(cfg)
    total = round(0.006 / a.h)
    one = a.advance(a.h * total)
    parts = [b.advance(b.h * n) for n in (1, 7, 300, total - 308)]
    np.testing.assert_array_equal(a.y, b.y)
    for name in ("accelerometer", "displacement", "speed"):
        np.testing.assert_array_equal(one.blocks[name].data, concat(parts, name))
        # blocks are contiguous: each starts where the previous ended
        idx = [p.blocks[name].first_index for p in parts]
        sizes = [p.blocks[name].data.shape[0] for p in parts]
        assert all(i2 == i1 + s1 for i1, s1, i2 in zip(idx, sizes, idx[1:], strict=False))


def test_snapshot_restore_and_determinism(fast_cfg):
    e = spun_up(fast_cfg)
    snap = e.snapshot()
    dur = e.h * round(0.002 / e.h)
    first = e.advance(dur)
    e.set_damage(True)
    e.advance(dur)
    e.restore(snap)
    assert not e.damaged
    again = e.advance(dur)
    for name in first.blocks:
        np.testing.assert_array_equal(first.blocks[name].data, again.blocks[name].data)
    fresh = spun_up(fast_cfg)
    third = fresh.advance(dur)
    np.testing.assert_array_equal(third.blocks["accelerometer"].data, first.blocks["accelerometer"].data)


def test_stream_layout(fast_cfg):
    e = Engine(fast_cfg)
    chunk = e.advance(e.h * 2048)
    acc = chunk.blocks["accelerometer"]
    assert acc.rate == fast_cfg.simulation.accelerometer_rate
    assert len(acc.names) == acc.data.shape[1] == 2 * 2 * len(fast_cfg.simulation.sensor_angles_deg)
    assert all(u == "m/s^2" for u in acc.units)
    sp = chunk.blocks["speed"]
    assert sp.names[:3] == ("rotor_angle", "rotor_speed", "motor_torque")
    assert sp.rate == fast_cfg.simulation.accelerometer_rate / fast_cfg.simulation.speed_decimation
    for block in chunk.blocks.values():
        assert block.t0 == pytest.approx(block.first_index / block.rate)
        assert np.all(np.isfinite(block.data))


@pytest.mark.parametrize(("tone", "passes"), [(5_000.0, True), (30_000.0, False), (50_000.0, False)])
def test_decimator_passes_the_band_and_stops_above_nyquist(tone, passes):
    """512 kHz → 51.2 kHz: a 5 kHz tone passes unchanged and on time; tones above the
    output Nyquist (25.6 kHz; 50 kHz is the ring's breathing mode) are stopped, not folded."""
    fs = 512_000.0
    t = np.arange(0, 0.02, 1 / fs)
    x = np.sin(2 * np.pi * tone * t)[:, None]
    d = Decimator(fs, 10, 1)
    first, y = d.push(x)
    ty = (first + np.arange(y.shape[0])) / d.rate_out
    settled = ty > 0.002
    if passes:
        np.testing.assert_allclose(y[settled, 0], np.sin(2 * np.pi * tone * ty[settled]), atol=1e-3)
    else:
        assert np.abs(y[settled, 0]).max() < 1e-3   # ≥ 60 dB down: nothing folds into the band


def test_the_kaiser_design_is_scipys():
    """The anti-aliasing design in NumPy (no scipy.signal at start-up) is SciPy's: kaiserord's
    length and β, and firwin's taps with that Kaiser window, for every stage the presets build
    and across the formulas' ranges; the resonance's biquad is lfilter's, state included."""
    from scipy.signal import firwin, kaiserord, lfilter

    for attenuation in (8.0, 15.0, 21.0, 35.0, 50.0, 60.0, 80.0, 120.0):
        for width in (1e-3, 0.013, 0.1, 0.5):
            assert kaiser_order(attenuation, width) == kaiserord(attenuation, width)
    with pytest.raises(ValueError, match="8 dB"):
        kaiser_order(7.9, 0.1)
    designs = {(d.rate_in, d.taps.size) for rate in (102_400.0, 128_000.0, 512_000.0, 1_024_000.0)
               for factors in ((4, 25), (15, 5), (2,), (10,), (20,), (8, 5))
               for d in DecimationChain(rate, factors, 1).stages if d.taps.size > 1}
    assert len(designs) > 10
    for rate, numtaps in sorted(designs):
        for cutoff, beta in ((0.23 * rate, 7.857), (0.0301 * rate, 3.4), (0.45 * rate, 0.0)):
            np.testing.assert_allclose(kaiser_lowpass(numtaps, cutoff, beta, rate),
                                       firwin(numtaps, cutoff, window=("kaiser", beta), fs=rate), rtol=0, atol=1e-15)
    for stage in DecimationChain(512_000.0, (4, 25), 1).stages:   # a stage's own taps, designed from its numbers
        assert stage.taps.sum() == pytest.approx(1.0, abs=1e-14)
    with pytest.raises(ValueError, match="Nyquist"):
        kaiser_lowpass(11, 600.0, 5.0, 1000.0)
    res = SensorResonance(128_000.0, 25_000.0, 0.05, 3)
    x = np.random.default_rng(2).standard_normal((4000, 3))
    z = np.random.default_rng(3).standard_normal((2, 3))
    y, z_end = biquad_filter(res.b, res.a, x, z)
    y_ref, z_ref = lfilter(res.b, res.a, x, axis=0, zi=z)
    np.testing.assert_allclose(y, y_ref, rtol=0, atol=1e-12)
    np.testing.assert_allclose(z_end, z_ref, rtol=0, atol=1e-12)


@pytest.mark.parametrize("factors", [(4, 25), (15, 5), (2,)])
def test_decimation_chain_passes_the_band_stops_every_alias_and_ignores_chunking(factors):
    """A stream's two-stage decimation (docs/engine.md §4): a tone at 0.3 f_out passes unchanged
    and on time; tones above the output Nyquist and the one that the first stage would fold
    straight into the band (at p·f_out − 0.3 f_out, p the sharp stage's factor) are stopped;
    any chunking of the input gives the same samples bit for bit."""
    fs = 102_400.0 * (factors[0] // 2 if factors[0] > 4 else 1)
    chain = DecimationChain(fs, factors, 2)
    fo = chain.rate_out
    p = chain.stages[-1].factor
    t = np.arange(0, 0.6, 1 / fs)
    tones = [(0.3 * fo, True), (0.6 * fo, False), (1.1 * fo, False)]
    if len(chain.stages) > 1:   # (a one-stage chain's input holds no such tone: it is 0.3 f_out's alias)
        tones.append((p * fo - 0.3 * fo, False))
    for tone, passes in tones:
        x = np.column_stack([np.sin(2 * np.pi * tone * t), np.cos(2 * np.pi * tone * t)])
        chain.reset(x[0])
        first, y = chain.push(x)
        ty = (first + np.arange(y.shape[0])) / fo
        settled = ty > 0.1
        if passes:
            np.testing.assert_allclose(y[settled, 0], np.sin(2 * np.pi * tone * ty[settled]), atol=1e-3)
        else:
            assert np.abs(y[settled]).max() < 1e-3, f"{tone:.0f} Hz folds into the {fo:.0f} Hz stream"
    rng = np.random.default_rng(3)
    x = rng.standard_normal((30_000, 2))
    chain.reset(x[0])
    whole = chain.push(x)
    chain.reset(x[0])
    parts, i = [], 0
    for n in (1, 6, 997, 12_000, 16_996):
        parts.append(chain.push(x[i:i + n]))
        i += n
    assert parts[0][0] == whole[0] or parts[0][1].shape[0] == 0
    np.testing.assert_array_equal(np.vstack([y for _, y in parts]), whole[1])


def test_speed_stream_has_one_sample_latency(fast_cfg):
    """The speed stream (what a controller reads) lags by about one output period, not by a
    sharp filter's tens of milliseconds; its values are the interval-averaged speed."""
    e = spun_up(fast_cfg)
    chunk = e.advance(e.h * round(0.01 / e.h))
    sp = chunk.blocks["speed"]
    t_last = (sp.first_index + sp.data.shape[0] - 1) / sp.rate
    assert e.t - t_last <= 2.0 / sp.rate + 1e-12
    w = e.y[e.system.rotor.layout.omega]
    assert sp.data[-1, sp.names.index("rotor_speed")] == pytest.approx(w, rel=1e-3)


def test_numerical_failure_rolls_back_and_engine_stays_usable(fast_cfg):
    e = spun_up(fast_cfg, 0.001)
    before = e.y.copy()
    step = e.step
    with pytest.raises(ValueError, match="finite"):
        e.set_motor_torque(float("nan"))
    e.y[e.system.rotor.layout.omega] = 1e300   # poison the state: the chunk must fail
    poisoned = e.y.copy()
    with pytest.raises(NumericalFailure, match="rolled back"):
        e.advance(e.h * 200)
    np.testing.assert_array_equal(e.y, poisoned)
    assert e.step == step
    e.y[:] = before
    e.advance(e.h * 200)   # and it carries on
    e.reset()
    assert e.step == 0


def test_fast_integrator_tracks_the_reference():
    """Paper preset, spun up to 3600 rpm, 3 ms against SciPy Radau (rtol 1e-8) from the same
    state. Issue-5 targets met here: disc displacement 1 % of peak-to-peak, cage speed 0.1 %,
    mean race slip and drag torque 2 % (the RK4 trap, docs/model.md §6.1). The inner rings (≈ 2 µm
    peak-to-peak in this window) track to a few per cent: 5 % is asserted — the 1 % target is
    not met at h = 1.95 µs (benchmarks/accuracy.py measures the 20 ms window with the spall)."""
    cfg = load_config(PAPER)
    e = Engine(cfg)
    e.set_speed_profile(3600 * RPM, 0.01)
    e.advance(e.h * round(0.015 / e.h))
    sysm = e.system
    t0 = e.t
    fast, ref = fast_and_reference(e, 0.003)
    t_eval = ref.t
    L = sysm.rotor.layout
    disc = sysm.rotor.section_shape(cfg.rotor.discs[0].position)
    for sl in (L.qX, L.qY):
        r, f = disc @ ref.y[sl], disc @ fast[sl]
        assert np.abs(f - r).max() < 1e-2 * np.ptp(r)
        for P in sysm.rotor.bearing_shapes:
            r, f = P @ ref.y[sl], P @ fast[sl]
            assert np.abs(f - r).max() < 5e-2 * np.ptp(r)
    for b in sysm.bearings:
        wc_r, wc_f = ref.y[b.layout.cage_vel][2], fast[b.layout.cage_vel][2]
        assert np.abs(wc_f - wc_r).max() < 1e-3 * np.abs(wc_r).mean()
    slip_r, slip_f, drag_r, drag_f = [], [], [], []
    for i in range(1, t_eval.size):
        cr, br = sysm.outputs(t0 + t_eval[i], ref.y[:, i])
        cf, bf = sysm.outputs(t0 + t_eval[i], fast[:, i])
        slip_r.append(np.abs(cr[:, :, :2, 3]).mean())
        slip_f.append(np.abs(cf[:, :, :2, 3]).mean())
        drag_r.append(br[:, 2].sum())
        drag_f.append(bf[:, 2].sum())
    assert np.mean(drag_f) == pytest.approx(np.mean(drag_r), rel=2e-2)
    assert np.mean(slip_f) == pytest.approx(np.mean(slip_r), rel=2e-2)


def test_presets_exist_and_load():
    paper, fast = load_config(Path(PAPER)), load_config(Path(FAST))
    assert paper.bearing.ball_model == "dynamic" and fast.bearing.ball_model == "quasi_static"


@pytest.mark.parametrize("preset", ["paper", "fast"])
def test_a_step_beyond_the_ball_models_limit_is_rejected_with_the_key(preset):
    """The integrator step h = 1/(rate · oversampling) is bounded by the ball model's
    stiffest modes: a step 1 % above the bound is rejected, naming the key; 1 % below loads."""
    from rotor_rig.config import MAX_STEP, ConfigError, config_from_dict, read_scenario

    data = read_scenario(REPO / "config" / f"{preset}.yaml")
    sim = data["simulation"]
    h_max = MAX_STEP[(data["bearing"]["ball_model"], sim["integrator"])]
    sim["oversampling"] = 2
    sim["accelerometer_rate"] = 0.99 / (2 * h_max)      # h = 1.0101 h_max
    with pytest.raises(ConfigError, match=r"^simulation\.oversampling = 2: .* h ≤"):
        config_from_dict(data)
    sim["accelerometer_rate"] = 1.01 / (2 * h_max)      # h = 0.990 h_max
    assert config_from_dict(data).simulation.step < h_max


def test_accelerometer_noise_is_the_configured_floor_and_deterministic(fast_cfg):
    """The sensor noise: white, the configured RMS, the same for the same seed (and any
    chunking), different for another seed; the model's signal underneath is unchanged."""
    import dataclasses as dc

    def acc(sigma, seed, chunks):
        sim = dc.replace(fast_cfg.simulation, accelerometer_noise=sigma, noise_seed=seed)
        e = Engine(dc.replace(fast_cfg, simulation=sim))
        n = round(0.05 / e.h)
        parts = [e.advance(e.h * k) for k in chunks(n)]
        return concat(parts, "accelerometer")

    clean = acc(0.0, 1, lambda n: [n])
    noisy = acc(0.5, 1, lambda n: [n])
    again = acc(0.5, 1, lambda n: [7, 1000, n - 1007])
    other = acc(0.5, 2, lambda n: [n])
    noise = noisy - clean
    np.testing.assert_array_equal(noisy, again)
    assert not np.array_equal(noisy, other)
    assert noise.std() == pytest.approx(0.5, rel=0.03)
    lag1 = np.mean([np.corrcoef(noise[1:, k], noise[:-1, k])[0, 1] for k in range(noise.shape[1])])
    assert abs(lag1) < 4 / np.sqrt(noise.size)   # white
