"""The quasi-static bearing (``bearing.ball_model: quasi_static``, the fast preset):
massless balls on a kinematic cage. Its kernel against the gradient of its potential,
statics against the dynamic-ball model, power balance, the ball-pass frequency, and the
fast integrator against the stiff reference."""

from __future__ import annotations

import dataclasses as dc
import math

import numpy as np
import pytest
from helpers import PAPER_YAML, REPO, fast_and_reference, power_balance_error, radau, with_damage
from kernel_calls import quasi_static_call

from rotor_rig.config import load_config
from rotor_rig.engine.engine import Engine
from rotor_rig.model.assembly import Drive, RotorBearingSystem
from rotor_rig.model.bearing import Bearing
from rotor_rig.model.contact import CONTACT_INNER, OUT_DELTA
from rotor_rig.model.ring import OuterRing
from rotor_rig.units import RPM

# the stiff reference's compiled Jacobians, compiled once per run before the first test (conftest)
pytestmark = pytest.mark.usefixtures("reference_jacobians")

FAST = REPO / "config" / "fast.yaml"


@pytest.fixture(scope="module")
def fast_cfg():
    return load_config(FAST)


def quasi_static(cfg):
    return dc.replace(cfg, bearing=dc.replace(cfg.bearing, ball_model="quasi_static"))


@pytest.mark.parametrize("location", ["inner_race", "outer_race"])
def test_kernel_forces_are_the_gradient_of_its_potential(fast_cfg, location):
    """At rest (no damping) the force on the inner ring, the torque on the rotor (through
    the kinematic cage) and the ring loads equal −∂V/∂(e, θ, q), V = Σ (2/5) κ_s δ_j^2.5."""
    # the outer race's angle counts from the load-zone centre (−90°, gravity only): 90° puts it at 0°
    cfg = with_damage(fast_cfg, enabled=True, location=location, phase_deg=0.0 if location == "inner_race" else 90.0)
    bearing = Bearing(cfg, 0)
    p = bearing.params
    outer_ring = OuterRing(cfg)
    m = outer_ring.size
    rng = np.random.default_rng(3)
    q = 2e-6 * rng.standard_normal(m)
    zero = np.zeros(m)
    contacts = np.zeros((p.Z, 4, 4))
    # ball 0 sits on the pit's edge, 1.45 mm of arc from its centre (half-width 1.5 mm)
    th = (0.00145 / p.r_i) / (p.cage_ratio - 1.0) if location == "inner_race" else 0.00145 / p.r_o / p.cage_ratio
    x0 = np.array([4e-6, -15e-6, th, *q])

    def call(x):
        Q = np.zeros(m)
        out = quasi_static_call(bearing, outer_ring, x[0], x[1], 0.0, 0.0, x[2], 0.0, True, x[3:], zero, Q, contacts)
        delta = np.maximum(contacts[:, CONTACT_INNER, OUT_DELTA] / p.qs_split, 0.0)
        return out, Q, 0.4 * p.k_s * float(np.sum(delta**2.5))

    (fx, fy, tq, diss, _), Q, _ = call(x0)
    assert diss == pytest.approx(0.0, abs=1e-12)   # no motion, no damping (c_r θ̇ = 0 too)
    grad = np.empty(x0.size)
    for k in range(x0.size):
        step = 1e-10 if k != 2 else 1e-8
        xp, xm = x0.copy(), x0.copy()
        xp[k] += step
        xm[k] -= step
        grad[k] = (call(xp)[2] - call(xm)[2]) / (2 * step)
    np.testing.assert_allclose([fx, fy, tq, *Q], -grad, rtol=1e-4, atol=1e-6 * np.abs(grad).max())
    assert abs(tq) > 1e-4   # the pit edge is felt by the rotor (≈ 0.7 mN m here)


def test_static_equilibrium_matches_the_dynamic_balls():
    """Rotor weight on the two bearings (rigid rings): the massless-ball model gives the
    dynamic model's sag and load distribution (the balls' own weight, 0.2 % of the load, and
    the linearised ball direction are the difference)."""
    base = load_config(PAPER_YAML)
    # imbalance phase −90°: it hangs at θ = 0, so the kinematic cage puts the balls where the
    # dynamic model's static start has them (pocket angles 2πj/Z)
    imb = tuple(dc.replace(u, phase_deg=-90.0) for u in base.rotor.imbalances)
    base = dc.replace(base, outer_ring=dc.replace(base.outer_ring, model="rigid"),
                      rotor=dc.replace(base.rotor, imbalances=imb))
    out = {}
    for model in ("dynamic", "quasi_static"):
        cfg = dc.replace(base, bearing=dc.replace(base.bearing, ball_model=model))
        system = RotorBearingSystem(cfg)
        y0 = system.static_start()
        contacts, forces = system.outputs(0.0, y0)
        disc = system.rotor.section_shape(cfg.rotor.discs[0].position)
        out[model] = (disc @ y0[system.rotor.layout.qY], forces[:, 1], contacts[0, :, CONTACT_INNER, 1])
        assert forces[:, 1].sum() == pytest.approx(9.81 * system.rotor.M_total[0, 0], rel=1e-9)
    (sag_d, f_d, n_d), (sag_q, f_q, n_q) = out["dynamic"], out["quasi_static"]
    print(f"\nsag dynamic {sag_d * 1e6:.3f} µm, quasi-static {sag_q * 1e6:.3f} µm; "
          f"ball loads {np.round(n_d, 3)} vs {np.round(n_q, 3)} N")
    assert sag_q == pytest.approx(sag_d, rel=2e-3)
    np.testing.assert_allclose(f_q, f_d, rtol=2e-3)
    np.testing.assert_allclose(n_q, n_d, rtol=1e-2, atol=0.05)


def test_power_balance_with_spall_and_moving_ring_frame(fast_cfg):
    """Rotor + 2 quasi-static bearings + 2 inextensional rings turning at Ω, motor torque,
    gravity, imbalance, contact and cage damping, the spall: E(t) − E(0) = W_in − W_diss."""
    cfg = with_damage(fast_cfg, enabled=True)
    cfg = dc.replace(cfg, outer_ring=dc.replace(cfg.outer_ring, angular_velocity=300.0))
    system = RotorBearingSystem(cfg, drive=Drive(torque=0.3))
    y0 = system.paper_start(omega=1500 * RPM)
    t_eval = np.linspace(0.0, 0.03, 7)
    res = radau(system, y0, 0.03, t_eval=t_eval)
    worst = power_balance_error(system, y0, res)
    y = res.y[:, -1]
    print(f"\n30 ms: W_in {system.work_in(y):.5f} J, W_diss {system.work_dissipated(y):.5f} J, "
          f"max |ΔE − (W_in − W_diss)| / W = {worst:.2e}")
    assert system.work_dissipated(y) > 0.01 * system.work_in(y) > 0
    assert worst < 1e-6


def envelope_spectrum(x, rate):
    from scipy.signal import hilbert

    env = np.abs(hilbert(x - x.mean())) ** 2
    spec = np.abs(np.fft.rfft((env - env.mean()) * np.hanning(env.size)))
    return np.fft.rfftfreq(env.size, 1 / rate), spec


def test_spall_bursts_at_the_kinematic_ball_pass_frequency(fast_cfg):
    """3600 rpm, inner-race spall: the squared-envelope spectrum of the outer-ring
    accelerometer has its lines at the harmonics of BPFI = Z (1 − ξ) f_s, ξ = r_i/(r_i + r_o)
    = 0.3824 (the kinematic cage), the fundamental far above the floor."""
    e = Engine(with_damage(fast_cfg, enabled=True))
    w = 3600 * RPM
    e.set_speed_profile(w, 0.0)
    e.y[e.system.rotor.layout.omega] = w
    e.advance(e.h * round(0.02 / e.h))
    chunk = e.advance(e.h * round(0.4 / e.h))
    acc = chunk.blocks["accelerometer"]
    cage = chunk.blocks["speed"].data[:, chunk.blocks["speed"].names.index("cage1_speed")]
    kappa = e.system.bearings[0].params.cage_ratio
    assert kappa == pytest.approx(0.3824, abs=1e-4)
    np.testing.assert_allclose(cage, kappa * w, rtol=1e-9)
    bpfi = fast_cfg.bearing.ball_count * (1 - kappa) * w / (2 * math.pi)
    f, spec = envelope_spectrum(acc.data[:, acc.names.index("bearing1_0deg_radial")], acc.rate)
    df = f[1]
    sel = (f > 100.0) & (f < 1000.0)
    peak = f[sel][np.argmax(spec[sel])]
    k = round(peak / bpfi)
    near = np.abs(f - bpfi) <= 2 * df
    ratio = spec[near].max() / np.median(spec[sel])
    print(f"\nstrongest envelope line {peak:.2f} Hz = {peak / bpfi:.4f} BPFI (BPFI {bpfi:.2f} Hz, resolution "
          f"{df:.2f} Hz); BPFI line / median floor = {ratio:.0f}")
    assert k >= 1 and abs(peak - k * bpfi) <= df
    assert ratio > 10


def test_fast_integrator_tracks_the_reference(fast_cfg):
    """Fast preset at 3600 rpm with the spall, 10 ms from the same state against Radau
    (rtol 1e-8) on the same model: disc within 1 % of its peak-to-peak; the inner rings
    (≈ 2 µm peak-to-peak, driven by the spall's pit-edge re-contacts, ~20 µs events at
    h = 9.8 µs) to ≈ 2 %: 5 % is asserted."""
    e = Engine(with_damage(fast_cfg, enabled=True))
    w = 3600 * RPM
    e.set_speed_profile(w, 0.0)
    e.y[e.system.rotor.layout.omega] = w
    e.advance(e.h * round(0.02 / e.h))
    sysm = e.system
    fast, ref = fast_and_reference(e, 0.01)
    L = sysm.rotor.layout
    worst = []
    for shape in (sysm.rotor.section_shape(fast_cfg.rotor.discs[0].position), *sysm.rotor.bearing_shapes):
        for sl in (L.qX, L.qY):
            r, f = shape @ ref.y[sl], shape @ fast[sl]
            worst.append(np.abs(f - r).max() / np.ptp(r))
    print(f"\nmax error / peak-to-peak: disc {max(worst[:2]):.4f}, inner rings {max(worst[2:]):.4f}")
    assert max(worst[:2]) < 1e-2
    assert max(worst[2:]) < 5e-2
