"""Rolling-element bearing physics (docs/model.md §3, paper §3): constitutive laws, contact
kernels against the gradient of their potential, statics, kinematics, slip, power balance
and the spall."""

from __future__ import annotations

import dataclasses as dc
import math

import numpy as np
import pytest
from helpers import PAPER_YAML, power_balance_error, radau, with_damage
from kernel_calls import inner_contact, outer_contact, pocket
from scipy.optimize import brentq, minimize_scalar

from rotor_rig.config import load_config
from rotor_rig.model.assembly import BearingRig, Drive, RotorBearingSystem
from rotor_rig.model.bearing import Bearing
from rotor_rig.model.contact import (
    CONTACT_COLS,
    CONTACT_INNER,
    CONTACT_OUTER,
    CONTACT_POCKET_MINUS,
    CONTACT_POCKET_PLUS,
    OUT_DELTA,
    OUT_FRICTION,
    OUT_MU,
    OUT_NORMAL,
    OUT_SLIP,
    OUT_SOURCE,
    kragelsky,
)
from rotor_rig.model.ring import ring_deformation
from rotor_rig.model.surface_defects import SOURCE_RAMP, pit_depth, source_depth
from rotor_rig.units import RPM

# the stiff reference's compiled Jacobians, compiled once per run before the first test (conftest)
pytestmark = pytest.mark.usefixtures("reference_jacobians")


@pytest.fixture(scope="module")
def cfg():
    """The paper's bearing with rigid outer rings (the flexible ring is tested on its own)."""
    c = load_config(PAPER_YAML)
    return dc.replace(c, outer_ring=dc.replace(c.outer_ring, model="rigid"))


# --------------------------------------------------------------------------- laws

def test_kragelsky_friction_law(cfg):
    f = cfg.contact.friction
    mu = lambda s: kragelsky(s, f.a, f.b, f.c, f.d)  # noqa: E731
    best = minimize_scalar(lambda s: -mu(s), bounds=(1e-5, 0.1), method="bounded", options={"xatol": 1e-9})
    assert -best.fun == pytest.approx(0.1200, abs=5e-5)
    assert best.x == pytest.approx(0.0100, abs=5e-5)
    h = 1e-7
    assert (mu(h) - mu(-h)) / (2 * h) == pytest.approx(40.42, abs=0.01)
    for s in (1e-4, 3e-3, 0.05, 1.0):
        assert mu(-s) == -mu(s)
    assert mu(0.0) == 0.0
    assert mu(10.0) == pytest.approx(0.1, abs=1e-12)
    assert mu(0.2) == pytest.approx(0.1, abs=1e-4)


def with_contact(cfg, **kw):
    return dc.replace(cfg, contact=dc.replace(cfg.contact, **kw))


@pytest.mark.parametrize("approach", [0.5e-6, -2.5e-6])
def test_eq26_friction_multiplies_the_unclipped_normal_force(cfg, approach):
    """Eq. 26 (docs/model.md §3.4): with ``friction_normal: paper`` the tangential force is
    −μ(s)[κδ^1.5 H(δ) + c δ̇], so a contact whose damping pulls harder than its spring pushes
    (N < 0: the ball leaving the race fast, in contact or, damping regardless of clearance,
    out of it) has friction of the opposite sign to a loaded one's; ``clipped`` gives it
    none. A loaded contact is the same in both."""
    clipped, paper = (Bearing(with_contact(cfg, friction_normal=f), 0) for f in ("clipped", "paper"))
    p = paper.params
    a, om = math.radians(30.0), 200.0
    r = clipped.pitch_radius - approach                      # δ ≈ δ0 + approach
    bx, by = r * math.cos(a), r * math.sin(a)
    bw = -om * p.r_i / p.r_b + 0.02 / p.r_b                   # a slip of −0.02 m/s against the turning ring
    rows = {}
    for v_out in (0.0, 1.0):                                 # the ball moving out of the race at 1 m/s
        for name, b in (("clipped", clipped), ("paper", paper)):
            row = np.zeros(CONTACT_COLS)
            inner_contact(b, bx, by, v_out * math.cos(a), v_out * math.sin(a), 0, bw, 0, 0, 0, 0, 0.0, om, False, row)
            rows[name, v_out] = row
    f = cfg.contact.friction
    for v_out in (0.0, 1.0):
        c, q = rows["clipped", v_out], rows["paper", v_out]
        assert q[OUT_NORMAL] == c[OUT_NORMAL]
        mu = kragelsky(q[OUT_SLIP], f.a, f.b, f.c, f.d)
        assert q[OUT_FRICTION] == pytest.approx(-mu * q[OUT_NORMAL], rel=1e-12)
        if c[OUT_NORMAL] > 0:
            assert c[OUT_FRICTION] == q[OUT_FRICTION] and c[OUT_MU] == q[OUT_MU]
        else:
            assert c[OUT_FRICTION] == 0.0 and c[OUT_MU] == 0.0
    pulled = rows["paper", 1.0]
    assert pulled[OUT_NORMAL] < -1.0                          # c δ̇ = −36 N plus at most 15 N of spring
    assert pulled[OUT_FRICTION] * rows["paper", 0.0][OUT_FRICTION] < 0 or rows["paper", 0.0][OUT_NORMAL] == 0


def test_eq26_friction_keeps_the_power_balance(cfg, spun_up_3600):
    """docs/model.md §3.4, §5.3: with eq. 26's friction and the paper's velocity source, 10 ms
    at 3600 rpm against Radau: E − E0 = W_in − W_diss to 1e-6 — with contacts whose normal
    force is negative (damping pulling) carrying friction along the way."""
    scenario = with_contact(with_damage(cfg, enabled=True, formulation="velocity_source"), friction_normal="paper")
    rig = BearingRig(scenario, inner_ring_mass=0.5, inner_ring_damping=3000.0, drive=Drive.constant_speed(3600 * RPM))
    y0 = spun_up_3600.copy()
    y0[-2:] = 0.0
    t_eval = np.linspace(0.0, 0.01, 1001)
    res = radau(rig, y0, 0.01, t_eval=t_eval)
    assert power_balance_error(rig, y0, res) < 1e-6
    pulled = 0
    for i, t in enumerate(t_eval):
        rows = rig.outputs(t, res.y[:, i])[:, :2]
        pulled += int(np.sum((rows[..., OUT_NORMAL] < 0) & (rows[..., OUT_FRICTION] != 0)))
    assert pulled > 0


def test_pit_profile_matches_model_numbers(cfg):
    """Defaults: the ball drops over 1.19 mm, touches the 0.25 mm bottom for 0.61 mm."""
    d, r_b = cfg.damage, cfg.bearing.ball_radius
    x = np.linspace(-2e-3, 2e-3, 400001)
    D = np.array([pit_depth(v, r_b, d.depth, d.width)[0] for v in x])
    dx = x[1] - x[0]
    bottom = np.sum(D >= d.depth) * dx
    inside = np.sum(D > 0) * dx
    assert D.max() == d.depth
    assert bottom == pytest.approx(0.61e-3, abs=0.01e-3)
    assert (inside - bottom) / 2 == pytest.approx(1.19e-3, abs=0.01e-3)
    # the returned slope is the derivative of the returned depth
    for v in (-1.4e-3, -0.9e-3, 0.5e-3, 1.2e-3):
        h = 1e-9
        num = (pit_depth(v + h, r_b, d.depth, d.width)[0] - pit_depth(v - h, r_b, d.depth, d.width)[0]) / (2 * h)
        assert pit_depth(v, r_b, d.depth, d.width)[1] == pytest.approx(num, rel=1e-5, abs=1e-9)


# --------------------------------------------------------------------------- kernels = −∇V

def _hertz(kappa, delta):
    return 0.4 * kappa * max(delta, 0.0) ** 2.5


def _grad(fun, x, h):
    x = np.asarray(x, float)
    g = np.empty_like(x)
    for i in range(x.size):
        e = np.zeros_like(x)
        e[i] = h[i]
        g[i] = (fun(x + e) - fun(x - e)) / (2 * h[i])
    return g


@pytest.mark.parametrize("location", [None, "inner_race", "ball"])
def test_inner_contact_force_is_gradient_of_its_potential(cfg, location):
    """At rest (no damping, no friction) the kernel's forces and torques equal −∂V/∂(P_ball, P_ring, θ, φ)
    with V = (2/5) κ δ^2.5: the damage's tangential components included."""
    b = Bearing(with_damage(cfg, enabled=True, location=location or "inner_race"), 0)
    p, f = b.params, b.faults[0]
    a = math.radians(40.0)
    # ball at 40° on the pit's slope 1.2 mm from its centre (pit on the ring) or on the
    # ball defect's slope; then moved radially so that δ = +1 µm
    th = a - f.phase + 1.2e-3 / p.r_i
    bphi = a + math.pi - f.phase - 0.9e-3 / p.r_b
    ring = np.array([2e-6, -1e-6])
    damaged = location is not None
    out = np.zeros(CONTACT_COLS)

    def contact(x):
        return inner_contact(b, x[0], x[1], 0, 0, x[5], 0, x[2], x[3], 0, 0, x[4], 0, damaged, out)

    x0 = np.r_[ring + b.pitch_radius * np.array([math.cos(a), math.sin(a)]), ring, th, bphi]
    contact(x0)
    x0[:2] += (out[OUT_DELTA] - 1e-6) * np.array([math.cos(a), math.sin(a)])

    def V(x):
        contact(x)
        return _hertz(p.k_i, out[OUT_DELTA])

    fx, fy, tq_ball, tq_rotor, _ = contact(x0)
    assert out[OUT_DELTA] == pytest.approx(1e-6, rel=1e-6)
    g = _grad(V, x0, np.array([1e-9, 1e-9, 1e-9, 1e-9, 1e-7, 1e-7]))
    np.testing.assert_allclose([fx, fy, -fx, -fy, tq_rotor, tq_ball], -g, rtol=2e-5, atol=1e-6)
    if location == "inner_race":
        assert abs(tq_rotor) > 1e-3  # the tangential damage force the paper drops is really there


@pytest.mark.parametrize("location", [None, "outer_race", "ball"])
def test_outer_contact_with_ring_deformation_is_gradient_of_its_potential(cfg, location):
    """Ball–outer race with a deformed ring (orders 0, 2, 3; radial and circumferential
    coordinates): force on the ball = −∂V/∂P (the moving-load term ∂u_R/∂α included) and
    the ring's generalized forces = −∂V/∂q."""
    b = Bearing(with_damage(cfg, enabled=True, location=location or "outer_race",
                            # the outer race's angle counts from the load-zone centre (−90° here)
                            phase_deg=38.0 + (90.0 if location == "outer_race" else 0.0)), 0)
    p = b.params
    order = np.array([0, 2, 2, 2, 2, 3, 3], dtype=np.int64)
    kind = np.array([0, 0, 1, 2, 3, 0, 1])
    coef = np.eye(4)[kind]   # pure uR cos / uR sin / uθ cos / uθ sin coordinates
    q = np.array([0.4e-6, 0.8e-6, -0.5e-6, 0.3e-6, 0.2e-6, -0.3e-6, 0.6e-6])
    a = math.radians(40.0)   # ball 0.55 mm from the pit centre (38°), on its slope
    bphi = a - math.radians(38.0) - 0.9e-3 / p.r_b
    damaged = location is not None
    out = np.zeros(CONTACT_COLS)

    def contact(x, Q):
        return outer_contact(b, x[0], x[1], 0, 0, x[2], 0, damaged, order, coef, 1.0, 0.0, x[3:],
                                  np.zeros(q.size), Q, out)

    x0 = np.concatenate([b.pitch_radius * np.array([math.cos(a), math.sin(a)]), [bphi], q])
    contact(x0, np.zeros(q.size))
    x0[:2] -= (out[OUT_DELTA] - 1e-6) * np.array([math.cos(a), math.sin(a)])

    def V(x):
        contact(x, np.zeros(q.size))
        return _hertz(p.k_o, out[OUT_DELTA])

    Q = np.zeros(q.size)
    fx, fy, tq_ball, _, _ = contact(x0, Q)
    assert out[OUT_DELTA] == pytest.approx(1e-6, rel=1e-6)
    r_p = math.hypot(x0[0], x0[1])
    g = _grad(V, x0, np.r_[1e-9, 1e-9, 1e-7, np.full(q.size, 1e-10)])
    np.testing.assert_allclose(np.r_[fx, fy, tq_ball, Q], -g, rtol=2e-5, atol=1e-6)
    # without the ∂u_R/∂α term the ball force would differ: the moving-load coupling matters
    _, dur, _, _ = ring_deformation(a, order, coef, q, q * 0)
    assert abs(out[OUT_NORMAL] * dur / r_p) > 100 * 1e-6  # far above the tolerance above


def test_pocket_contact_is_gradient_of_its_potential(cfg):
    p = Bearing(cfg, 0).params
    pocket_angle = Bearing(cfg, 0).pocket_angle
    # cage rotated and shifted, ball pushed against the + wall
    cx, cy, cth = 3e-6, -2e-6, 0.05
    psi = cth + pocket_angle[1]
    r_p = Bearing(cfg, 0).pitch_radius
    bx = cx + r_p * math.cos(psi) - (0.5 * p.c_p + 3e-6) * math.sin(psi)
    by = cy + r_p * math.sin(psi) + (0.5 * p.c_p + 3e-6) * math.cos(psi)
    out = np.zeros(CONTACT_COLS)

    def V(x):
        pocket(p, 1.0, x[0], x[1], 0, 0, 0, x[2], x[3], 0, 0, x[4] + pocket_angle[1], 0, out)
        return _hertz(p.k_c, out[OUT_DELTA])

    x0 = np.array([bx, by, cx, cy, cth])
    fx, fy, _, tq_cage, _, _ = pocket(p, 1.0, bx, by, 0, 0, 0, cx, cy, 0, 0, psi, 0, out)
    assert out[OUT_DELTA] == pytest.approx(3e-6, rel=1e-6)
    g = _grad(V, x0, np.array([1e-9, 1e-9, 1e-9, 1e-9, 1e-8]))
    np.testing.assert_allclose([fx, fy, -fx, -fy, tq_cage], -g, rtol=2e-5, atol=1e-6)


# --------------------------------------------------------------------------- statics

def test_paper_start_preload_in_every_contact(cfg):
    system = RotorBearingSystem(cfg)
    contacts, _ = system.outputs(0.0, system.paper_start())
    np.testing.assert_allclose(contacts[:, :, CONTACT_INNER, OUT_NORMAL], cfg.contact.preload, rtol=1e-9)
    np.testing.assert_allclose(contacts[:, :, CONTACT_OUTER, OUT_NORMAL], cfg.contact.preload, rtol=1e-9)
    pockets = [CONTACT_POCKET_PLUS, CONTACT_POCKET_MINUS]
    np.testing.assert_allclose(contacts[:, :, pockets, OUT_DELTA], -cfg.bearing.cage.pocket_clearance / 2, atol=1e-15)
    np.testing.assert_allclose(contacts[:, :, pockets, OUT_NORMAL], 0.0, atol=1e-12)


def series_spring_solution(bearing: Bearing, load: float) -> tuple[float, np.ndarray]:
    """Independent quasi-static model: each ball two Hertz springs in series along its radial
    line, inner ring displaced by e along the load; Σ N_j cos ψ_j = F (brentq)."""
    p = bearing.params
    cos_psi = np.cos(bearing.pocket_angle + math.pi / 2)  # load along −Y
    compliance = p.k_i ** (-2 / 3) + p.k_o ** (-2 / 3)

    def loads(e):
        dt = p.d0_i + p.d0_o + e * cos_psi
        return (np.maximum(dt, 0.0) / compliance) ** 1.5

    e = brentq(lambda e: loads(e) @ cos_psi - load, 0.0, 1e-3, xtol=1e-18)
    return e, loads(e)


def test_radial_load_statics_match_springs_in_series(cfg):
    load = 500.0
    rig = BearingRig(cfg, load=(0.0, -load), inner_ring_mass=0.5, inner_ring_damping=3000.0, damaged=False)
    res = radau(rig, rig.paper_start(), 0.03, t_eval=[0.02, 0.03], rtol=1e-9)
    y20, y30 = res.y[:, 0], res.y[:, 1]
    c20, c30 = rig.outputs(0.02, y20), rig.outputs(0.03, y30)
    np.testing.assert_allclose(c30[:, :, OUT_NORMAL], c20[:, :, OUT_NORMAL], rtol=1e-3, atol=1e-3)  # settled
    e_ref, n_ref = series_spring_solution(rig.bearing, load)
    e_model = -y30[rig.ir + 1]
    print(f"\ninner-ring deflection {e_model * 1e6:.4f} µm (series springs {e_ref * 1e6:.4f}); ball loads "
          f"{np.round(c30[:, CONTACT_INNER, OUT_NORMAL], 2).tolist()} N (series {np.round(n_ref, 2).tolist()})")
    assert e_model == pytest.approx(e_ref, rel=1e-2)
    loaded = n_ref > 1.0
    np.testing.assert_allclose(c30[loaded, CONTACT_INNER, OUT_NORMAL], n_ref[loaded], rtol=1e-2)
    np.testing.assert_allclose(c30[loaded, CONTACT_OUTER, OUT_NORMAL], n_ref[loaded], rtol=1e-2)
    assert np.all(c30[~loaded, :2, OUT_NORMAL] < 0.05 * load)


def test_static_equilibrium_start_stays_at_rest(cfg):
    system = RotorBearingSystem(cfg)
    y0 = system.static_start()
    L = system.rotor.layout
    disc = system.rotor.section_shape(cfg.rotor.discs[0].position)
    sag = disc @ y0[L.qY]
    _, forces = system.outputs(0.0, y0)
    assert sag < -1e-4  # the shaft hangs
    # the bearings carry the rotor's weight (the imbalance hangs straight down: no spin torque)
    assert forces[:, 1].sum() == pytest.approx(9.81 * system.rotor.M_total[0, 0], rel=1e-9)
    assert abs(forces[:, 0].sum()) < 1e-9
    theta = y0[L.theta] + system.rotor.imbalances[0].phase
    assert math.cos(theta) == pytest.approx(0.0, abs=1e-12) and math.sin(theta) == pytest.approx(-1.0)
    res = radau(system, y0, 0.005)
    moved = abs(disc @ res.y[L.qY, -1] - sag)
    paper = radau(system, system.paper_start(), 0.005)
    fell = abs(disc @ paper.y[L.qY, -1])
    assert moved < 1e-3 * abs(sag)
    assert fell > 0.2 * abs(sag)


# --------------------------------------------------------------------------- dynamics

def test_rolling_kinematics_under_radial_load(cfg):
    """Prescribed inner-ring spin (1500 rpm, after a 10 ms ramp), 500 N radial: the cage
    turns at the fundamental train frequency and loaded balls spin at the rolling value."""
    w = 1500 * RPM
    rig = BearingRig(cfg, load=(0.0, -500.0), inner_ring_mass=0.5, inner_ring_damping=3000.0,
                     drive=Drive(mode="speed", speed_end=w, ramp_time=0.01), damaged=False)
    t_eval = np.linspace(0.03, 0.05, 41)
    res = radau(rig, rig.paper_start(), 0.05, t_eval=t_eval)
    L = rig.bearing.layout
    p = rig.bearing.params
    ratio = res.y[L.cage_vel][2].mean() / w
    kinematic = p.r_i / (p.r_i + p.r_o)
    assert kinematic == pytest.approx(0.38235, abs=5e-6)
    rolling = -w * p.r_i / (2 * p.r_b)  # spin without slip on both races
    spins = []
    for i in range(t_eval.size):
        c = rig.outputs(t_eval[i], res.y[:, i])
        loaded = c[:, CONTACT_INNER, OUT_NORMAL] > 50.0
        spins.extend(res.y[L.phid, i][loaded] / rolling)
    print(f"\ncage/shaft {ratio:.5f} (kinematic {kinematic:.5f}); loaded-ball spin / rolling "
          f"{min(spins):.5f}…{max(spins):.5f}")
    assert ratio == pytest.approx(kinematic, rel=5e-3)
    assert len(spins) > 40
    np.testing.assert_allclose(spins, 1.0, rtol=1e-2)


def test_slip_under_light_load_and_fast_speed_change(cfg):
    """Preload only, 0 → 3000 rpm in 1 ms: the cage lags, slip velocities grow far past the
    friction peak, and no friction force ever exceeds μ_max·N."""
    w = 3000 * RPM
    rig = BearingRig(cfg, load=(0.0, 0.0), inner_ring_mass=0.5, inner_ring_damping=3000.0,
                     drive=Drive(mode="speed", speed_end=w, ramp_time=0.001), damaged=False)
    t_eval = np.linspace(0.0, 0.008, 161)
    res = radau(rig, rig.paper_start(), 0.008, t_eval=t_eval)
    f = cfg.contact.friction
    mu_max = -minimize_scalar(lambda s: -kragelsky(s, f.a, f.b, f.c, f.d), bounds=(1e-5, 0.1), method="bounded").fun
    L = rig.bearing.layout
    worst = 0.0
    max_slip = 0.0
    lag = []
    for i, t in enumerate(t_eval):
        c = rig.outputs(t, res.y[:, i])
        bound = mu_max * np.maximum(c[:, :, OUT_NORMAL], 0.0)
        worst = max(worst, float(np.max(np.abs(c[:, :, OUT_FRICTION]) - bound)))
        max_slip = max(max_slip, float(np.abs(c[:, CONTACT_INNER, OUT_SLIP]).max()))
        if 0.0005 < t <= 0.001:  # during the ramp
            wir = res.y[rig.ir + 5, i]
            lag.append(res.y[L.cage_vel][2][i] / wir)
    print(f"\npeak inner-race slip {max_slip:.3f} m/s; cage/shaft during the ramp {min(lag):.3f}…{max(lag):.3f}")
    assert worst <= 1e-9
    assert max_slip > 0.1   # ten times the friction peak's slip
    assert max(lag) < 0.38235 * 0.95


def test_power_balance_full_model_50ms(cfg):
    """Rotor + 2 bearings, everything on (motor torque, gravity, exact imbalance, modal and
    contact damping, friction, cage guidance, the spall): E(t) − E(0) = W_in − W_diss."""
    system = RotorBearingSystem(with_damage(cfg, enabled=True), drive=Drive(torque=0.3))
    y0 = system.paper_start(omega=1200 * RPM)
    t_eval = np.linspace(0.0, 0.05, 11)
    res = radau(system, y0, 0.05, t_eval=t_eval)
    worst = power_balance_error(system, y0, res)
    y = res.y[:, -1]
    print(f"\n50 ms: W_in {system.work_in(y):.5f} J, W_diss {system.work_dissipated(y):.5f} J, "
          f"max |ΔE − (W_in − W_diss)| / W = {worst:.2e}")
    assert system.work_dissipated(y) > 0.1 * system.work_in(y) > 0
    assert worst < 1e-6


@pytest.fixture(scope="module")
def spun_up_3600(cfg):
    """A single-bearing rig (no load but the preload) 30 ms into a 10 ms ramp to 3600 rpm."""
    spin_up = BearingRig(cfg, inner_ring_mass=0.5, inner_ring_damping=3000.0,
                         drive=Drive(mode="speed", speed_end=3600 * RPM, ramp_time=0.01), damaged=False)
    return radau(spin_up, spin_up.paper_start(), 0.03).y[:, -1]


def test_spall_impulse_rate_equals_ball_pass_frequency(cfg, spun_up_3600):
    """Constant 3600 rpm, preload only (every ball loaded), spall on: each ball loses contact
    over the pit and hits its exit edge; the pass rate over 0.1 s equals Z(ω_s − ω_c)/2π
    with the simulated cage speed."""
    w = 3600 * RPM
    y1 = spun_up_3600
    rig = BearingRig(with_damage(cfg, enabled=True), inner_ring_mass=0.5, inner_ring_damping=3000.0,
                     drive=Drive.constant_speed(w))
    t_eval = np.linspace(0.0, 0.1, 50001)
    res = radau(rig, y1, 0.1, t_eval=t_eval)
    N = np.array([rig.outputs(t, res.y[:, i])[:, CONTACT_INNER, OUT_NORMAL] for i, t in enumerate(t_eval)])
    preload = cfg.contact.preload
    passes = []
    for j in range(N.shape[1]):
        low = N[:, j] < 0.1 * preload
        starts = t_eval[1:][low[1:] & ~low[:-1]]
        # one pass = the loss of contact over the pit plus its bounces (a ball returns every ~27 ms)
        group = starts[np.r_[True, np.diff(starts) > 5e-3]] if starts.size else starts
        passes.extend(group)
    passes = np.sort(passes)
    omega_cage = res.y[rig.bearing.layout.cage_vel][2].mean()
    expected = cfg.bearing.ball_count * (w - omega_cage) / (2 * math.pi)
    rate = (passes.size - 1) / (passes[-1] - passes[0])
    print(f"\n{passes.size} passes in 0.1 s, rate {rate:.2f}/s vs Z(ω_s − ω_c)/2π = {expected:.2f}/s "
          f"(cage/shaft {omega_cage / w:.5f}); peak inner contact force {N.max():.1f} N")
    assert 25 <= passes.size <= 35
    assert rate == pytest.approx(expected, rel=1e-2)
    assert N.max() > 2 * preload  # the exit-edge impact
    # the same run without the spall has no such events
    rig.damaged = False
    quiet = radau(rig, y1, 0.01, t_eval=np.linspace(0, 0.01, 1001))
    n_quiet = np.array([rig.outputs(0, quiet.y[:, i])[:, CONTACT_INNER, OUT_NORMAL] for i in range(1001)])
    assert n_quiet.min() > 0.5 * preload


def test_damage_switch_is_model_state(cfg):
    system = RotorBearingSystem(with_damage(cfg, enabled=False))
    y = system.paper_start()
    idx = cfg.damage.bearing_index
    b = system.bearings[idx]
    # put ball 0 over the pit centre (θ = 0, pit at body angle θ_D)
    ang = math.radians(cfg.damage.phase_deg)
    y[b.layout.x][0] = b.pitch_radius * math.cos(ang)
    y[b.layout.y][0] = b.pitch_radius * math.sin(ang)
    off, _ = system.outputs(0.0, y)
    system.set_damage(True)
    on, _ = system.outputs(0.0, y)
    assert off[idx, 0, CONTACT_INNER, OUT_DELTA] - on[idx, 0, CONTACT_INNER, OUT_DELTA] == pytest.approx(
        cfg.damage.depth, rel=1e-9)
    other = 1 - idx
    np.testing.assert_array_equal(on[other], off[other])  # only the chosen bearing carries the spall
    system.set_damage(False)
    again, _ = system.outputs(0.0, y)
    np.testing.assert_array_equal(again, off)


# --------------------------------------------------------------------------- the paper's damage formulation

def test_velocity_source_depth_is_a_trapezoidal_velocity_profile(cfg):
    """docs/model.md §3.5: D(x) reaches h_d at the spall's centre and is 0 outside it; its
    slope (the source's velocity per unit passing speed) is two trapezoids, down then up, of
    height 2h_d/(w_d(1 − r)) with ramps of r = SOURCE_RAMP of each half; D is the slope's integral."""
    h, w = cfg.damage.depth, cfg.damage.width
    x = np.linspace(-0.6 * w, 0.6 * w, 24001)
    D, dD = np.array([source_depth(v, h, w) for v in x]).T
    assert D.max() == pytest.approx(h, rel=1e-6) and D[np.abs(x) >= w / 2].max() == 0.0
    height = 2 * h / (w * (1 - SOURCE_RAMP))
    assert dD.max() == pytest.approx(height, rel=1e-3) and dD.min() == pytest.approx(-height, rel=1e-3)
    flat = np.abs(np.abs(dD) - height) < 1e-9 * height
    assert flat.mean() == pytest.approx((1 - 2 * SOURCE_RAMP) / 1.2, rel=1e-2)   # x spans 1.2 w_d
    np.testing.assert_allclose(np.cumsum(dD) * (x[1] - x[0]), D, atol=1e-3 * h)


def test_velocity_source_contact_is_radial_and_puts_in_n_times_v(cfg):
    """The paper's formulation (§3.5): on the source's down-slope the contact force stays
    along the ball–ring line (no tangential component, no torque on the rotor but friction's),
    δ is the geometric one less D(x), and the contact's source power is N v_D with
    v_D = −(dD/dx) r_i (α̇ − θ̇)."""
    b = Bearing(with_damage(cfg, enabled=True, formulation="velocity_source"), 0)
    healthy = Bearing(cfg, 0)
    p, f = b.params, b.faults[0]
    a = math.radians(40.0)
    om = 300.0
    th = a - f.phase + 0.9e-3 / p.r_i   # 0.9 mm from the centre: on a lobe's flat slope
    r = b.pitch_radius - 2e-6
    bx, by = r * math.cos(a), r * math.sin(a)
    bw = -om * p.r_i / p.r_b             # rolling spin: no slip against the turning ring
    out, ref = np.zeros(CONTACT_COLS), np.zeros(CONTACT_COLS)
    fx, fy, _, tq_rotor, _ = inner_contact(b, bx, by, 0, 0, 0, bw, 0, 0, 0, 0, th, om, True, out)
    inner_contact(healthy, bx, by, 0, 0, 0, bw, 0, 0, 0, 0, th, om, False, ref)
    x = p.r_i * (a - th - f.phase)
    D, dD = source_depth(x, f.depth, f.width)
    assert D > 0.3 * f.depth
    assert out[OUT_DELTA] == pytest.approx(ref[OUT_DELTA] - D, rel=1e-9)
    assert abs(fx * math.sin(a) - fy * math.cos(a)) < 1e-9 * math.hypot(fx, fy)   # along n
    assert tq_rotor == pytest.approx(-p.r_i * out[OUT_FRICTION], abs=1e-12)
    v_source = -dD * p.r_i * (0.0 - om)
    assert out[OUT_SOURCE] == pytest.approx(out[OUT_NORMAL] * v_source, rel=1e-9)
    assert abs(out[OUT_SOURCE]) > 1e-3


def test_velocity_source_power_enters_the_balance(cfg, spun_up_3600):
    """docs/model.md §3.5, §5.3: with the paper's velocity source on, 20 ms at 3600 rpm against
    Radau: E − E0 = W_in − W_diss holds to 1e-6 with the source's power in W_in — and the
    source's own work is a thousand times that tolerance, so the balance needs it."""
    rig = BearingRig(with_damage(cfg, enabled=True, formulation="velocity_source"), inner_ring_mass=0.5,
                     inner_ring_damping=3000.0, drive=Drive.constant_speed(3600 * RPM))
    y0 = spun_up_3600.copy()
    y0[-2:] = 0.0   # W_in, W_diss counted from here
    t_eval = np.linspace(0.0, 0.02, 8001)
    res = radau(rig, y0, 0.02, t_eval=t_eval)
    worst = power_balance_error(rig, y0, res)
    p_src = np.array([rig.outputs(t, res.y[:, i])[:, CONTACT_INNER, OUT_SOURCE].sum() for i, t in enumerate(t_eval)])
    w_src = float(np.sum(0.5 * (p_src[1:] + p_src[:-1]) * np.diff(t_eval)))
    y = res.y[:, -1]
    scale = max(rig.work_in(y), rig.work_dissipated(y))
    print(f"\nvelocity source: ∫N v_D dt = {w_src:.3e} J of W = {scale:.3e} J; balance error {worst:.2e}")
    assert worst < 1e-6
    assert abs(w_src) > 1e-3 * scale
