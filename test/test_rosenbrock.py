"""The second-order engine (simulation.integrator: rosenbrock_w2, docs/engine.md §2): its
contracts (chunking, snapshot/restore, roll-back, power balance), its order against the stiff
reference, and the contact linearisation its Jacobian is built from."""

from __future__ import annotations

import numpy as np
import pytest
from helpers import REPO, fast_and_reference
from kernel_calls import inner_contact
from kernel_calls import pocket as pocket_wall

from rotor_rig.config import ConfigError, config_from_dict, load_config, read_scenario, read_yaml, with_changes
from rotor_rig.engine.engine import Engine, NumericalFailure
from rotor_rig.model.bearing import Bearing
from rotor_rig.model.contact import (
    CONTACT_COLS,
    OUT_DAMPING,
    OUT_DELTA,
    OUT_G,
    OUT_G_CAGE,
    OUT_MU,
    OUT_MU_SLOPE,
    OUT_NORMAL,
    OUT_SLIP,
    OUT_STIFFNESS,
    OUT_T,
    OUT_T_CAGE,
    kragelsky,
    kragelsky_slope,
)
from rotor_rig.units import RPM

PAPER = REPO / "config" / "paper.yaml"


def ros2(oversampling: int = 5, **changes):
    """The paper model on rosenbrock_w2 at h = 1/(51.2 kHz × ``oversampling``), W every 4 steps (the
    preset's own 8 is for its h = 1.30 µs)."""
    return with_changes(load_config(PAPER), **{"simulation.integrator": "rosenbrock_w2",
                                               "simulation.oversampling": oversampling,
                                               "simulation.jacobian_every": 4, **changes})


def spun_up(cfg, t=0.004, damaged=False):
    e = Engine(cfg)
    e.set_speed_profile(1800 * RPM, 0.003)
    e.advance(e.h * round(t / e.h))
    if damaged:
        e.set_damage(True)
    return e


# the step's variants (docs/engine.md §2.6, §2.7): the balls' normal damping, the impact sub-steps
VARIANTS = {"strong": {}, "weak": {"simulation.contact_normal_damping": "weak"},
            "weak+substeps": {"simulation.contact_normal_damping": "weak", "simulation.impact_substeps": 4}}


@pytest.mark.parametrize("variant", list(VARIANTS))
def test_chunked_advance_equals_one_long_advance_and_restores(variant):
    """Bit-identical whatever the chunking — J is refreshed on the global step count, so
    chunks of 1, 7, 300 steps (not multiples of jacobian_every) change nothing; the impact
    sub-steps' prediction rate and held set are carried between chunks — and a snapshot
    restores the integrator's own state (its factored W) with everything else."""
    cfg = ros2(**VARIANTS[variant])
    a = spun_up(cfg, damaged=True)
    b = spun_up(cfg, damaged=True)
    snap = b.snapshot()
    total = round(0.004 / a.h)
    one = a.advance(a.h * total)
    parts = [b.advance(b.h * n) for n in (1, 7, 300, total - 308)]
    np.testing.assert_array_equal(a.y, b.y)
    for name in ("accelerometer", "displacement", "speed", "internals"):
        np.testing.assert_array_equal(one.blocks[name].data, np.vstack([p.blocks[name].data for p in parts]))
    b.restore(snap)
    again = b.advance(b.h * total)
    np.testing.assert_array_equal(again.blocks["accelerometer"].data, one.blocks["accelerometer"].data)


def test_numerical_failure_rolls_back():
    e = spun_up(ros2(), 0.001)
    step = e.step
    e.y[e.system.rotor.layout.omega] = 1e300
    poisoned = e.y.copy()
    with pytest.raises(NumericalFailure, match="rolled back"):
        e.advance(e.h * 50)
    np.testing.assert_array_equal(e.y, poisoned)
    assert e.step == step


@pytest.fixture(scope="module", params=list(VARIANTS))
def spall_run(request):
    """20 ms of rolling over the spall at 3600 rpm, h = 3.9 µs, after a 15 ms spin-up, with
    each variant of the step: (engine, the 20 ms chunk)."""
    e = Engine(ros2(**VARIANTS[request.param]))
    e.set_speed_profile(3600 * RPM, 0.01)
    e.advance(e.h * round(0.015 / e.h))
    e.set_damage(True)
    return e, e.advance(e.h * round(0.02 / e.h))


def test_power_balance_through_the_spall(spall_run):
    """E − E0 = W_in − W_diss (docs/model.md §5.3) holds to the step's accuracy through 20 ms
    of rolling over the spall at 3600 rpm, h = 3.9 µs — with the impact sub-steps too: the
    held balls' work and dissipation reach the accounts through their held forces."""
    e, _ = spall_run
    assert abs(e.power_balance_residual()) < 1e-3


def test_the_train_balance_channels_close_the_cage_torque(spall_run):
    """The internals' train channels (docs/engine.md §4): at steady speed the cage guidance's
    pull c_r(θ̇ − θ̇_c) and the balls' push through the pockets cancel (I_c θ̈_c ≈ 0) to 2 %;
    the inner-race load is the balls' preload and more; the pit (no velocity source) puts in
    no power; the traction use stays below the friction limit."""
    e, chunk = spall_run
    blk = chunk.blocks["internals"]
    ch = {n: blk.data[:, i] for i, n in enumerate(blk.names)}
    guide, pocket = ch["cage1_guidance_torque"].mean(), ch["cage1_pocket_torque"].mean()
    assert guide == pytest.approx(e.cfg.bearing.cage.rotational_damping * (1 - 0.3824) * 3600 * RPM, rel=0.02)
    assert abs(guide + pocket) < 0.02 * guide
    assert ch["bearing1_inner_load"].mean() > 0.9 * e.cfg.bearing.ball_count * e.cfg.contact.preload
    assert np.all(ch["bearing1_damage_power"] == 0.0)
    assert 0.0 < ch["bearing1_inner_traction"].mean() < 0.12 * ch["bearing1_inner_load"].mean()


@pytest.mark.parametrize("damping", ["strong", "weak"])
def test_second_order_against_the_reference(damping):
    """Healthy rolling at 3600 rpm, 3 ms against Radau (rtol 1e-8) from the same state: the
    errors at h = 3.9 µs and 1.95 µs fall by ≥ 3 (order ≥ 1.6; the first-order step halves
    them), and at 3.9 µs the targets of benchmarks/accuracy.py hold: inner rings 1 % of
    peak-to-peak, cage speed 0.1 %, mean race slip and drag torque 2 % — with either normal
    damping (a W-method is second order with any Γ)."""
    errs = {}
    for over in (5, 10):
        e = Engine(ros2(over, **{"simulation.contact_normal_damping": damping}))
        e.set_speed_profile(3600 * RPM, 0.01)
        e.advance(e.h * round(0.015 / e.h))
        fast, ref = fast_and_reference(e, 0.003, n_out=30)
        sysm = e.system
        L = sysm.rotor.layout
        err = 0.0
        for P in sysm.rotor.bearing_shapes:
            for sl in (L.qX, L.qY):
                r, f = P @ ref.y[sl], P @ fast[sl]
                err = max(err, np.abs(f - r).max() / np.ptp(r))
        errs[over] = err
        if over == 5:
            assert err < 1e-2
            for b in sysm.bearings:
                wr, wf = ref.y[b.layout.cage_vel][2], fast[b.layout.cage_vel][2]
                assert np.abs(wf - wr).max() < 1e-3 * np.abs(wr).mean()
            slip, drag = [], []
            for i in range(1, ref.t.size):
                cr, br = sysm.outputs(e.t, ref.y[:, i])
                cf, bf = sysm.outputs(e.t, fast[:, i])
                slip.append((np.abs(cf[:, :, :2, OUT_SLIP]).mean(), np.abs(cr[:, :, :2, OUT_SLIP]).mean()))
                drag.append((bf[:, 2].sum(), br[:, 2].sum()))
            for pairs in (slip, drag):
                f, r = np.mean(pairs, axis=0)
                assert f == pytest.approx(r, rel=2e-2)
    assert errs[5] > 3.0 * errs[10], errs


def test_the_linearisation_columns_are_the_contact_derivatives():
    """G = −∂δ/∂q and T = ∂s/∂q̇ of a contact row (ball and cage coordinates), k = dN/dδ,
    μ and max(μ′, 0)N: against finite differences of the kernels themselves — the inner race
    over the spall, a loaded pocket."""
    cfg = load_config(PAPER)
    bearing = Bearing(cfg, 0, gravity=False)
    p = bearing.params
    r = 0.5 * (p.r_i + p.r_o)
    out = np.zeros(CONTACT_COLS)
    probe = np.zeros(CONTACT_COLS)
    # ball j at the pit's flank (damage phase), rolling; inner ring centred, spinning
    f = bearing.faults[0]
    a = f.phase + (0.5 * f.width - 4e-5) / p.r_i   # 40 µm inside the pit edge: still loaded
    ball = np.array([r * np.cos(a), r * np.sin(a), 0.0, -2.0 * np.sin(a), 2.0 * np.cos(a), -600.0])

    def inner(u):
        inner_contact(bearing, u[0], u[1], u[3], u[4], u[2], u[5], 0.0, 0.0, 0.0, 0.0, 0.0, 377.0, True, probe)
        return probe.copy()

    row = inner(ball)
    assert row[OUT_NORMAL] > 0 and row[OUT_STIFFNESS] > 0
    for k in range(2):
        e = 1e-10
        du = np.zeros(6)
        du[k] = e
        d_delta = (inner(ball + du)[OUT_DELTA] - inner(ball - du)[OUT_DELTA]) / (2 * e)
        assert -d_delta == pytest.approx(row[OUT_G + k], rel=1e-5, abs=1e-9)
    for k in range(3):
        e = 1e-6
        du = np.zeros(6)
        du[3 + k] = e
        ds = (inner(ball + du)[OUT_SLIP] - inner(ball - du)[OUT_SLIP]) / (2 * e)
        assert ds == pytest.approx(row[OUT_T + k], rel=1e-6, abs=1e-12)
    assert row[OUT_STIFFNESS] == pytest.approx(1.5 * p.k_i * np.sqrt(row[OUT_DELTA]))
    assert row[OUT_MU] == kragelsky(row[OUT_SLIP], p.mu_a, p.mu_b, p.mu_c, p.mu_d)
    assert row[OUT_MU_SLOPE] == max(kragelsky_slope(row[OUT_SLIP], p.mu_a, p.mu_b, p.mu_c, p.mu_d), 0.0) * \
        row[OUT_NORMAL]
    assert row[OUT_DAMPING] == p.c_n

    # a pocket side pressed by 1 µm: ball (x, y, φ) and cage (x_c, y_c, θ_c)
    psi = 0.3
    state = np.array([r * np.cos(psi) - np.sin(psi) * (0.5 * p.c_p + 1e-6),
                      r * np.sin(psi) + np.cos(psi) * (0.5 * p.c_p + 1e-6), 0.0, 1e-6, -2e-6, 0.0,
                      0.1, 0.2, -300.0, 1e-3, 2e-3, 140.0])   # ball x, y, φ, cage x, y, θ; ball v, w; cage v, ω

    def pocket(u):
        pocket_wall(p, 1.0, u[0], u[1], u[6], u[7], u[8], u[3], u[4], u[9], u[10], psi + u[5], u[11], out)
        return out.copy()

    row = pocket(state)
    assert row[OUT_DELTA] > 0
    G = np.r_[row[OUT_G:OUT_G + 3], row[OUT_G_CAGE:OUT_G_CAGE + 3]]
    T = np.r_[row[OUT_T:OUT_T + 3], row[OUT_T_CAGE:OUT_T_CAGE + 3]]
    for k in (0, 1, 3, 4, 5):   # positions (the ball's spin angle moves nothing)
        e = 1e-10 if k != 5 else 1e-8
        du = np.zeros(12)
        du[k] = e
        d_delta = (pocket(state + du)[OUT_DELTA] - pocket(state - du)[OUT_DELTA]) / (2 * e)
        assert -d_delta == pytest.approx(G[k], rel=1e-4, abs=1e-9)
    for k, idx in enumerate((6, 7, 8, 9, 10, 11)):   # velocities: ball ẋ, ẏ, φ̇, cage ẋ, ẏ, θ̇
        e = 1e-6
        du = np.zeros(12)
        du[idx] = e
        ds = (pocket(state + du)[OUT_SLIP] - pocket(state - du)[OUT_SLIP]) / (2 * e)
        assert ds == pytest.approx(T[k], rel=1e-5, abs=1e-12)


def test_the_integrator_is_validated_with_its_key():
    data = read_yaml(PAPER)
    data["simulation"]["integrator"] = "rk4"
    with pytest.raises(ConfigError, match=r"^simulation\.integrator = 'rk4'"):
        config_from_dict(data)
    data = read_scenario(REPO / "config" / "fast.yaml")
    data["simulation"]["integrator"] = "rosenbrock_w2"
    with pytest.raises(ConfigError, match=r"^simulation\.integrator = 'rosenbrock_w2': needs bearing\.ball_model"):
        config_from_dict(data)
