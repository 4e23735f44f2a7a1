"""The fault catalogue's and operating conditions' model terms (docs/model.md §2.5, §3.5,
§3.10; docs/engine.md §4): race waviness as geometry (forces are the gradient of the Hertz
potential, power balances against Radau in both ball models, with the static radial load
and the brake), the static load shared by the lever rule and the outer-race spall placed
from the load zone, the rolling start, the accelerometer's resonance and the tachometer."""

from __future__ import annotations

import math

import numpy as np
import pytest
from helpers import REPO, power_balance_error, radau
from kernel_calls import inner_contact, outer_contact

from rotor_rig.config import load_config, with_changes
from rotor_rig.engine.engine import Engine
from rotor_rig.engine.sensors import SensorResonance
from rotor_rig.model.assembly import Drive, RotorBearingSystem
from rotor_rig.model.bearing import Bearing
from rotor_rig.model.contact import (
    CONTACT_COLS,
    CONTACT_INNER,
    CONTACT_OUTER,
    OUT_DELTA,
    OUT_NORMAL,
    OUT_SLIP,
)
from rotor_rig.model.static_load import load_zone_angle, static_bearing_loads
from rotor_rig.units import RPM

# the stiff reference's compiled Jacobians, compiled once per run before the first test (conftest)
pytestmark = pytest.mark.usefixtures("reference_jacobians")

FAST = REPO / "config" / "fast.yaml"
DATASET = REPO / "config" / "dataset.yaml"


def wavy(cfg, inner=((5, 0.3e-6, 20.0), (7, 0.2e-6, -60.0)), outer=((3, 0.4e-6, 10.0), (6, 0.2e-6, 75.0))):
    ch = {}
    for race, terms in (("inner", inner), ("outer", outer)):
        ch[f"bearing.waviness.{race}.orders"] = [t[0] for t in terms]
        ch[f"bearing.waviness.{race}.amplitudes"] = [t[1] for t in terms]
        ch[f"bearing.waviness.{race}.phases_deg"] = [t[2] for t in terms]
    return with_changes(cfg, **ch)


def _grad(fun, x, h):
    g = np.empty(x.size)
    for i in range(x.size):
        e = np.zeros(x.size)
        e[i] = h[i]
        g[i] = (fun(x + e) - fun(x - e)) / (2 * h[i])
    return g


@pytest.fixture(scope="module")
def fast_cfg():
    return load_config(FAST)


@pytest.fixture(scope="module")
def dataset_cfg():
    return load_config(DATASET)


def test_waviness_contacts_are_the_gradient_of_their_potential(dataset_cfg):
    """Ball–inner race (profile turning with the shaft) and ball–outer race (profile fixed in
    the ring): the kernels' forces and torques equal −∂V/∂(ball, ring centre, θ), V = (2/5) κ δ^2.5,
    and δ carries the profile — W(α − θ) on the inner race, −W(α) on the outer. The preset's
    bearing preloaded (no clearance), so that the ball placed here is in contact with both races."""
    preloaded = with_changes(dataset_cfg, **{"bearing.clearance": 0.0, "contact.preload": 10.0})
    cfg = wavy(preloaded)
    bearing = Bearing(cfg, 0)
    p = bearing.params
    flat = Bearing(wavy(preloaded, inner=(), outer=()), 0)
    a = math.radians(40.0)
    r_p = Bearing(cfg, 0).pitch_radius
    out = np.zeros(CONTACT_COLS)

    def inner(x, b=bearing):
        return inner_contact(b, x[0], x[1], 0, 0, 0.0, 0, x[2], x[3], 0, 0, x[4], 0, False, out)

    def V_inner(x):
        inner(x)
        return 0.4 * p.k_i * max(out[OUT_DELTA], 0.0) ** 2.5

    x0 = np.r_[r_p * math.cos(a) - 1e-6, r_p * math.sin(a), 1e-6, -2e-6, 0.7]
    fx, fy, _, tq_rotor, _ = inner(x0)
    d_wavy = out[OUT_DELTA]
    inner(x0, flat)
    th_body = math.atan2(x0[1] - x0[3], x0[0] - x0[2]) - x0[4]
    w = sum(A * math.cos(k * th_body + math.radians(ph)) for k, A, ph in ((5, 0.3e-6, 20.0), (7, 0.2e-6, -60.0)))
    assert d_wavy - out[OUT_DELTA] == pytest.approx(w, rel=1e-6, abs=1e-13)
    inner(x0)
    g = _grad(V_inner, x0, np.array([1e-9, 1e-9, 1e-9, 1e-9, 1e-7]))
    np.testing.assert_allclose([fx, fy, -fx, -fy, tq_rotor], -g, rtol=2e-5, atol=1e-6)
    # the profile's slope turns the force: a torque on the rotor (none on a round race), itself −∂V/∂θ
    assert tq_rotor == pytest.approx(-g[4], rel=1e-4) and abs(tq_rotor) > 1e-6
    assert inner(x0, flat)[3] == 0.0

    order = np.zeros(0, dtype=np.int64)
    coef = np.zeros((0, 4))
    none = np.zeros(0)

    def outer(x):
        return outer_contact(bearing, x[0], x[1], 0, 0, 0.0, 0, False, order, coef, 1.0, 0.0, none, none, none, out)

    def V_outer(x):
        outer(x)
        return 0.4 * p.k_o * max(out[OUT_DELTA], 0.0) ** 2.5

    y0 = np.r_[r_p * math.cos(a) + 0.5e-6, r_p * math.sin(a)]
    fx, fy, _, _, _ = outer(y0)
    g = _grad(V_outer, y0, np.array([1e-9, 1e-9]))
    np.testing.assert_allclose([fx, fy], -g, rtol=2e-5, atol=1e-6)
    # the tangential share is N W′(α)/ρ, the profile's slope (the ring is at its material angle 0)
    fx, fy, _, _, _ = outer(y0)
    rho = math.hypot(*y0)
    alpha = math.atan2(y0[1], y0[0])
    dw = -sum(k * A * math.sin(k * alpha + math.radians(ph)) for k, A, ph in ((3, 0.4e-6, 10.0), (6, 0.2e-6, 75.0)))
    tangential = -fx * math.sin(alpha) + fy * math.cos(alpha)
    assert tangential == pytest.approx(out[OUT_NORMAL] * dw / rho, rel=1e-9) and abs(tangential) > 1e-5


def test_power_balance_quasi_static_with_waviness_load_brake_and_spall(fast_cfg):
    """Rotor + 2 quasi-static bearings + 2 inextensional rings, both races wavy, a 60 N static
    radial load at 0.2 m, a 0.4 N m brake against a 0.3 N m motor, the inner-race spall: over
    30 ms against Radau E(t) − E(0) = W_in − W_diss (the load's work in W_in, the brake's
    T_b tanh(θ̇) θ̇ in W_diss) to 1e-6; without the load's work or the brake's dissipation the
    balance would be off by more than 1e-3."""
    cfg = with_changes(wavy(fast_cfg), **{"damage.enabled": True, "load.radial_force": 60.0,
                                           "load.direction_deg": 30.0, "load.position": 0.2, "load.brake_torque": 0.4})
    system = RotorBearingSystem(cfg, drive=Drive(torque=0.3))
    y0 = system.paper_start(omega=1500 * RPM)
    t_eval = np.linspace(0.0, 0.03, 7)
    res = radau(system, y0, 0.03, t_eval)
    worst = power_balance_error(system, y0, res)
    y = res.y[:, -1]
    w_in, w_d = system.work_in(y), system.work_dissipated(y)
    brake = 0.4 * math.tanh(y[system.rotor.layout.omega]) * y[system.rotor.layout.omega] * 0.03
    print(f"\n30 ms: W_in {w_in:.5f} J, W_diss {w_d:.5f} J (brake ≈ {brake:.4f} J), balance error {worst:.2e}")
    assert worst < 1e-6
    assert brake > 1e-3 * max(w_in, w_d)


def test_power_balance_dynamic_balls_with_waviness_load_brake_and_ball_defect(dataset_cfg):
    """The dataset preset's model (dynamic balls, wavy races, inextensional rings) rolling at
    1800 rpm under a 40 N load, a brake and the motor, the defect on ball 1: 4 ms against Radau,
    E(t) − E(0) = W_in − W_diss to 1e-6."""
    cfg = with_changes(dataset_cfg, **{"damage.enabled": True, "damage.location": "ball", "load.radial_force": 40.0,
                                        "load.brake_torque": 0.2})
    system = RotorBearingSystem(cfg, drive=Drive(torque=0.5))
    y0 = system.rolling(system.paper_start(), 1800 * RPM)
    t_eval = np.linspace(0.0, 0.004, 5)
    res = radau(system, y0, 0.004, t_eval)
    worst = power_balance_error(system, y0, res)
    print(f"\n4 ms dynamic balls: balance error {worst:.2e}")
    assert worst < 1e-6


def test_static_bearing_loads_follow_the_lever_rule(fast_cfg):
    """The static start's bearing reactions (gravity only) are static_bearing_loads' shares, and
    a radial load adds its lever-rule share: at 0.05 m, 100 N along +X puts (0.59 − 0.05)/0.58 of
    it on bearing 1."""
    system = RotorBearingSystem(fast_cfg)
    y = system.static_start()
    system.rhs(0.0, y)
    (_, f1y), (_, f2y) = static_bearing_loads(fast_cfg)
    np.testing.assert_allclose(-system.bearing_out[:, 1], [f1y, f2y], rtol=1e-6)
    cfg = with_changes(fast_cfg, **{"load.radial_force": 100.0, "load.direction_deg": 0.0, "load.position": 0.05})
    (g1x, g1y), (g2x, _) = static_bearing_loads(cfg)
    z1, z2 = cfg.rotor.bearing_positions
    assert g1x == pytest.approx(100.0 * (z2 - 0.05) / (z2 - z1), rel=1e-12)
    assert g1x + g2x == pytest.approx(100.0, rel=1e-12) and g1y == pytest.approx(f1y, rel=1e-12)
    assert load_zone_angle(cfg, 0) == pytest.approx(math.atan2(g1y, g1x), abs=1e-12)


def test_outer_race_spall_angle_counts_from_the_load_zone(fast_cfg):
    """damage.phase_deg of an outer-race spall is its angle from the load-zone centre: 0 puts the
    spall where the bearing's static load points, whichever way the radial load turns it."""
    for direction in (-90.0, 0.0, 135.0):
        cfg = with_changes(fast_cfg, **{"damage.location": "outer_race", "damage.phase_deg": 0.0,
                                         "load.radial_force": 200.0, "load.direction_deg": direction})
        (fx, fy), _ = static_bearing_loads(cfg)
        assert Bearing(cfg, 0).faults[0].phase == pytest.approx(math.atan2(fy, fx), abs=1e-12)
    cfg = with_changes(fast_cfg, **{"damage.location": "inner_race", "damage.phase_deg": 30.0})
    assert Bearing(cfg, 0).faults[0].phase == pytest.approx(math.radians(30.0))   # body angle, as before


def test_rolling_start_has_no_slip(dataset_cfg):
    """The rolling start at 3000 rpm: every race contact's slip is zero to round-off on the
    pitch circle (balls on their orbit at the cage speed, spinning at the rolling speed)."""
    system = RotorBearingSystem(dataset_cfg)
    w = 3000 * RPM
    y = system.rolling(system.paper_start(), w)
    contacts, _ = system.outputs(0.0, y)
    slip = np.abs(contacts[:, :, [CONTACT_INNER, CONTACT_OUTER], OUT_SLIP]).max()
    assert slip < 1e-9 * w * dataset_cfg.bearing.inner_race_radius
    b = system.bearings[0]
    assert b.cage(y, 0.0, w)[1] == pytest.approx(b.params.cage_ratio * w, rel=1e-12)


def test_accelerometer_resonance_peaks_at_its_frequency_and_is_chunk_exact():
    """The mounted resonance (f_n = 25 kHz, ζ = 0.05) at a 128 kHz step rate: unit gain at DC,
    1/(2ζ) = 10 at f_n (the bilinear transform is prewarped there), and two chunks give the
    samples of one."""
    rate, fn, zeta = 128000.0, 25000.0, 0.05
    t = np.arange(40000) / rate
    for f, gain in ((fn, 1 / (2 * zeta)), (1.0, 1.0)):
        x = np.sin(2 * np.pi * f * t)[:, None]
        y = SensorResonance(rate, fn, zeta, 1).apply(x)
        assert np.abs(y[-rate.__int__() // 10:]).max() == pytest.approx(gain, rel=2e-3 if f == fn else 1e-3)
    x = np.random.default_rng(1).standard_normal((5000, 2))
    whole = SensorResonance(rate, fn, zeta, 2).apply(x)
    split = SensorResonance(rate, fn, zeta, 2)
    np.testing.assert_array_equal(np.vstack([split.apply(x[:1234]), split.apply(x[1234:])]), whole)
    assert SensorResonance(rate, 0.0, zeta, 2).apply(x) is x   # 0 Hz: the ideal sensor


def test_tachometer_gives_the_speed(fast_cfg):
    """Fast preset held at 1500 rpm for 0.25 s: the once-per-revolution pulse's rising edges give
    the shaft speed to 0.1 %, and its width is tachometer_pulse_deg of a turn."""
    w = 1500 * RPM
    e = Engine(fast_cfg, speed=w)
    e.system.drive = Drive.constant_speed(w)
    chunk = e.advance(round(0.25 / e.h) * e.h)
    tach = chunk.blocks["tachometer"]
    v = tach.data[:, 0]
    high = v > 2.5
    edges = np.flatnonzero(~high[:-1] & high[1:]) + 1
    speed = (edges.size - 1) / ((edges[-1] - edges[0]) / tach.rate) * 2 * np.pi
    assert speed == pytest.approx(w, rel=1e-3)   # edges on the 25.6 kHz grid over 6 turns: ≤ 3e-4
    falls = np.flatnonzero(high[:-1] & ~high[1:]) + 1
    widths = falls[falls > edges[0]][:edges.size - 1] - edges[:-1][:falls[falls > edges[0]].size]
    want = fast_cfg.simulation.tachometer_pulse_deg / 360.0 * tach.rate / (w / (2 * np.pi))
    assert np.abs(widths - want).max() <= 1.0   # samples


@pytest.mark.parametrize("preset", ["paper", "live", "fast", "dataset", "paper_20sim"])
def test_the_largest_radial_load_allowed_is_one_every_preset_survives(preset):
    """``load.radial_force`` up to its limit (MAX_RADIAL_LOAD): taken on at rest and at 3600 rpm
    from the next chunk, as the ``load`` topic does, the rig runs on (no numerical failure); one
    newton more is refused naming the key."""
    from rotor_rig.config import ConfigError, default_config_path, load_config
    from rotor_rig.config.schema import MAX_RADIAL_LOAD
    from rotor_rig.engine.engine import Engine

    cfg = load_config(default_config_path(preset))
    for speed in (0.0, 3600 * RPM):
        e = Engine(cfg, start="static_equilibrium", speed=speed)
        e.set_speed_profile(speed, 0.0)
        chunk = e.h * round(0.01 / e.h)
        e.advance(chunk)
        e.set_load(radial_force=MAX_RADIAL_LOAD)
        for _ in range(5):
            e.advance(chunk)   # a NumericalFailure fails the test
        assert np.all(np.isfinite(e.y))
    with pytest.raises(ConfigError, match=r"load\.radial_force"):
        e.set_load(radial_force=MAX_RADIAL_LOAD + 1.0)
