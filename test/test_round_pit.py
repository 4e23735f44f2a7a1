"""A round pit inside the contact ellipse (``damage.pit_shape: round``, docs/model.md §3.5): the
share of the Hertz load a disc takes, the ellipse's growth with the approach, the power balance
with the pit passing under a loaded ball, and what a ball does over it (it rides the rim: its
contact keeps most of its load and never strikes an edge)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from helpers import power_balance_error, radau
from scipy.integrate import dblquad

from rotor_rig.config import ConfigError, default_config_path, load_config, with_changes
from rotor_rig.config.hertz_contact import contact_semi_axes, curvature_radii, effective_modulus, hertz_constant
from rotor_rig.engine.engine import Engine
from rotor_rig.model.assembly import RotorBearingSystem
from rotor_rig.model.contact import CONTACT_INNER, CONTACT_OUTER, OUT_NORMAL, OUT_PIT_SHARE
from rotor_rig.model.contact_ellipse import ellipse_scales
from rotor_rig.model.faults import fault_table
from rotor_rig.model.faults.ball import DEFECTIVE_BALL
from rotor_rig.model.surface_defects import (
    FAULT_PHASE,
    FAULT_TRACK_OFFSET,
    round_pit_share,
    round_pits_at_contact,
    wrap_angle,
)
from rotor_rig.units import RPM

# the stiff reference's compiled Jacobians, compiled once per run before the first test (conftest)
pytestmark = pytest.mark.usefixtures("reference_jacobians")


@pytest.fixture(scope="module")
def dataset_cfg():
    return load_config(default_config_path("dataset"))


def pressure_share(x: float, radius: float, a: float, b: float, y: float = 0.0) -> float:
    """The share by adaptive quadrature of the Hertz pressure itself (the reference): a disc
    centred ``x`` along and ``y`` across the rolling direction."""
    def p(yy: float, s: float) -> float:
        v = 1.0 - s * s / (b * b) - yy * yy / (a * a)
        return math.sqrt(v) if v > 0.0 else 0.0
    lo, hi = max(-b, x - radius), min(b, x + radius)
    if hi <= lo:
        return 0.0
    def chord(s: float) -> float:
        return math.sqrt(max(radius * radius - (s - x) ** 2, 0.0))
    val, _ = dblquad(p, lo, hi, lambda s: max(-a, y - chord(s)), lambda s: min(a, y + chord(s)), epsabs=1e-13,
                     epsrel=1e-11)
    return val / (2.0 * math.pi * a * b / 3.0)


@pytest.mark.parametrize(("x", "radius", "y"), [
    (0.0, 0.09e-3, 0.0), (0.05e-3, 0.09e-3, 0.0), (0.1e-3, 0.09e-3, 0.0), (0.0, 0.265e-3, 0.0),
    (0.2e-3, 0.265e-3, 0.0), (0.15e-3, 0.04e-3, 0.0), (-0.07e-3, 0.18e-3, 0.0),
    # beside the middle of the track: a pit on a ball whose rolling track has wandered off it
    (0.0, 0.09e-3, 0.3e-3), (0.03e-3, 0.18e-3, -0.5e-3), (0.0, 0.265e-3, 0.6e-3), (0.0, 0.265e-3, 0.8e-3),
    (-0.05e-3, 0.09e-3, 0.7e-3)])
def test_the_share_is_the_hertz_pressure_over_the_disc(x, radius, y):
    """Against the pressure integrated by adaptive quadrature, for CWRU's pit radii in a 6205's
    inner contact ellipse at ≈ 60 N (a = 0.675 mm across, b = 0.072 mm along the rolling
    direction), on the track and beside it: within 1.5e-3 of the load on the track and 2e-3 beside
    it (the 8-point rule's error where a chord is clipped by the ellipse; largest, 1.8e-3, with the
    disc's centre outside the ellipse)."""
    a, b = 0.675e-3, 0.072e-3
    tolerance = 1.5e-3 if y == 0.0 else 2e-3
    assert round_pit_share(x, y, radius, a, b) == pytest.approx(pressure_share(x, radius, a, b, y), abs=tolerance)


def test_the_share_has_its_limits():
    """A disc over the whole ellipse takes all of the load, one outside it none (ahead of it or
    beside it), a small disc at the centre 3r²/(2ab) (the peak pressure over πr² of the load
    (2/3)πab p₀), and the share is even in the offset across the track."""
    a, b = 1e-3, 1e-4
    assert round_pit_share(0.0, 0.0, 5e-3, a, b) == pytest.approx(1.0, abs=1e-6)
    assert round_pit_share(2.1e-4, 0.0, 1e-4, a, b) == 0.0
    assert round_pit_share(0.0, 1.11e-3, 1e-4, a, b) == 0.0
    assert round_pit_share(0.0, 0.0, 1e-6, a, b) == pytest.approx(1.5e-12 / (a * b), rel=1e-3)
    assert round_pit_share(3e-5, 4e-4, 2e-4, a, b) == round_pit_share(3e-5, -4e-4, 2e-4, a, b) > 0.0


def test_the_ellipse_grows_as_hertz_says_with_the_approach():
    """A√δ, B√δ at the approach δ = (Q/κ)^(2/3) of a load Q are the semi-axes Hertz gives for Q
    (:func:`~rotor_rig.config.hertz_contact.contact_semi_axes`), for both races of the 6205."""
    brg = load_config(default_config_path("cwru_like")).bearing
    scales = ellipse_scales(brg)
    e_prime = effective_modulus(2.08e11, 0.3)
    for i, (race, dia, groove) in enumerate((("inner", brg.inner_race_contact_diameter, brg.inner_groove_radius),
                                              ("outer", brg.outer_race_contact_diameter, brg.outer_groove_radius))):
        rx, ry = curvature_radii(brg.ball_diameter, dia, groove, race)
        kappa = hertz_constant(rx, ry, e_prime)
        for load in (5.0, 60.0, 900.0):
            a, b = contact_semi_axes(rx, ry, e_prime, load)
            root = math.sqrt((load / kappa) ** (2.0 / 3.0))
            assert scales[2 * i] * root == pytest.approx(a, rel=1e-12)
            assert scales[2 * i + 1] * root == pytest.approx(b, rel=1e-12)


def test_a_round_pit_needs_dynamic_balls():
    cfg = load_config(default_config_path("cwru_like"))
    with pytest.raises(ConfigError, match=r"damage\.pit_shape = 'round': needs bearing\.ball_model dynamic"):
        with_changes(cfg, **{"bearing.ball_model": "quasi_static", "bearing.ball_diameter_variation": 0.0,
                             "simulation.integrator": "linearly_implicit_euler"})


def _round_pit_ahead_of_the_loaded_ball(cfg, lead_deg: float):
    """``cfg`` with its inner-race round pit ``lead_deg`` ahead of the most loaded ball of bearing
    1 (the ring turns faster than the train: the ball meets it), and that system's rolling start."""
    system = RotorBearingSystem(cfg)
    y0 = system.rolling(system.paper_start(), 1800 * RPM)
    system.rhs(0.0, y0)
    contacts, _ = system.outputs(0.0, y0)
    lay = system.bearings[0].layout
    ball = int(np.argmax(contacts[0, :, CONTACT_INNER, OUT_NORMAL]))
    alpha = math.atan2(y0[lay.y][ball], y0[lay.x][ball])
    theta = y0[system.rotor.layout.theta]
    return with_changes(cfg, **{"damage.phase_deg": math.degrees(wrap_angle(alpha - theta)) - lead_deg}), ball


def test_the_power_balance_holds_while_a_round_pit_passes_a_loaded_ball(dataset_cfg):
    """The dataset preset's model under 200 N with a round 0.5 mm inner-race pit 2° ahead of the
    most loaded ball, 2 ms against Radau (the pit passes under the ball in ≈ 0.6 ms):
    E(t) − E(0) = W_in − W_diss to 1e-6 — the share's energy (2/5) κ δ^2.5 (1 − f) and its forces
    on the ball, the ring and the approach are one potential's."""
    cfg = with_changes(dataset_cfg, **{"damage.enabled": True, "damage.location": "inner_race",
                                        "damage.pit_shape": "round", "damage.width": 0.5e-3,
                                        "load.radial_force": 200.0, "load.direction_deg": -90.0})
    cfg, ball = _round_pit_ahead_of_the_loaded_ball(cfg, 2.0)
    system = RotorBearingSystem(cfg)
    y0 = system.rolling(system.paper_start(), 1800 * RPM)
    t_eval = np.linspace(0.0, 0.002, 41)
    res = radau(system, y0, 0.002, t_eval)
    shares = []
    for k in range(res.y.shape[1]):
        system.rhs(res.t[k], res.y[:, k])
        shares.append(system.outputs(res.t[k], res.y[:, k])[0][0, ball, CONTACT_INNER, OUT_PIT_SHARE])
    assert max(shares) > 0.2   # the pit did pass under the ball
    worst = power_balance_error(system, y0, res)
    print(f"\n2 ms with a round pit passing: largest share {max(shares):.3f}, balance error {worst:.2e}")
    assert worst < 1e-6


def _ball_pit_passing_its_outer_contact(cfg, drift: float, y_at_pass: float, t_pass: float):
    """``cfg`` with a round pit on ball 1 that meets the ball's outer-race contact at ``t_pass``
    (s) of the rolling start at 1800 rpm, ``y_at_pass`` (m) across the ball's rolling track then,
    the track drifting by ``drift`` (rad/rad); the radial load toward ball 1 (it is loaded)."""
    w = 1800 * RPM
    probe = RotorBearingSystem(cfg)
    y0 = probe.rolling(probe.paper_start(), w)
    lay = probe.bearings[0].layout
    j = DEFECTIVE_BALL
    alpha = math.atan2(y0[lay.y][j], y0[lay.x][j])
    cfg = with_changes(cfg, **{"load.direction_deg": math.degrees(alpha)})
    system = RotorBearingSystem(cfg)
    y0 = system.rolling(system.paper_start(), w)
    dy0 = system.rhs(0.0, y0)
    lay, r_b = system.bearings[0].layout, system.bearings[0].params.r_b
    x, yb, phi = y0[lay.x][j], y0[lay.y][j], y0[lay.phi][j]
    vx, vy, phid = dy0[lay.x][j], dy0[lay.y][j], dy0[lay.phi][j]
    alpha = math.atan2(yb, x)
    alphad = (x * vy - yb * vx) / (x * x + yb * yb)
    # the outer contact at x = r_b wrap(α − φ − θ_D) = 0 at t_pass (docs/model.md §3.5)
    theta_d = alpha - phi + (alphad - phid) * t_pass
    psi = math.asin(y_at_pass / r_b) - drift * (phi + phid * t_pass)
    return with_changes(cfg, **{"damage.phase_deg": math.degrees(wrap_angle(theta_d)),
                                "damage.track_offset_deg": math.degrees(math.asin(math.sin(psi))),
                                "damage.track_drift": drift})


def test_a_drifting_ball_pit_keeps_the_power_balance(dataset_cfg):
    """A round 0.5 mm pit on ball 1 of the dataset preset's 6202 (200 N toward the ball) passing
    its outer-race contact while the rolling track drifts over it (ε = 0.5: y = r_b sin ψ moves
    by ≈ 0.15 mm during the passage): 1 ms against Radau, E(t) − E(0) = W_in − W_diss to 1e-6 —
    the share's dependence on the ball's spin through y (∂f/∂y ∂y/∂φ) is part of the one potential
    (1.2e-8 at Radau's relative tolerance 1e-6; 4.9e-9 at 1e-8, which took 14 times as long: the
    8-point rule's share has a kink in y wherever a chord's end meets the ellipse). Beside the
    track the hook takes nothing (``test_the_share_has_its_limits``)."""
    base = with_changes(dataset_cfg, **{"damage.enabled": True, "damage.location": "ball", "damage.pit_shape": "round",
                                         "damage.width": 0.5e-3, "load.radial_force": 200.0})
    cfg = _ball_pit_passing_its_outer_contact(base, 0.5, 0.15e-3, t_pass=0.5e-3)
    system = RotorBearingSystem(cfg)
    y0 = system.rolling(system.paper_start(), 1800 * RPM)
    t_eval = np.linspace(0.0, 1e-3, 21)
    res = radau(system, y0, 1e-3, t_eval, rtol=1e-6)
    shares = []
    for k in range(res.y.shape[1]):
        system.rhs(res.t[k], res.y[:, k])
        shares.append(system.outputs(res.t[k], res.y[:, k])[0][0, DEFECTIVE_BALL, CONTACT_OUTER, OUT_PIT_SHARE])
    worst = power_balance_error(system, y0, res)
    print(f"\n1 ms, a ball's pit passing its outer contact, the track drifting: largest share {max(shares):.3f}, "
          f"balance error {worst:.2e}")
    assert max(shares) > 0.05   # the pit did pass under the contact
    assert worst < 1e-6


def test_a_drifting_ball_pit_pushes_the_balls_spin_by_the_shares_whole_dependence_on_it(dataset_cfg):
    """With the track drifting, the share depends on the ball's spin through the pit's place
    across the track too: the hook's ∂f/∂φ_ball is the share's central difference over φ. The pit
    centred along the outer contact (x = 0, so nothing through x) and 0.2 mm across the track, ε
    = 0.5, δ = 5 µm: all of ∂f/∂φ comes from y (without ∂f/∂y ∂y/∂φ the hook gives 0)."""
    cfg = with_changes(dataset_cfg, **{"damage.enabled": True, "damage.location": "ball", "damage.pit_shape": "round",
                                        "damage.width": 0.5e-3, "damage.track_drift": 0.5})
    bearing = RotorBearingSystem(cfg).bearings[0]
    p = bearing.params
    faults, count = fault_table([bearing.faults])
    alpha, delta, drift = 0.3, 5e-6, 0.5
    phi = alpha - faults[0, 0, FAULT_PHASE]               # x = r_b wrap(α − φ − θ_D) = 0
    faults[0, 0, FAULT_TRACK_OFFSET] = math.asin(0.2e-3 / p.r_b) - drift * phi

    def hook(ph: float):
        return round_pits_at_contact(faults, int(count[0]), 0, DEFECTIVE_BALL, True, p, math.cos(alpha),
                                     math.sin(alpha), 1.0, 0.0, 0.0, ph, delta)

    f, _, _, _, f_ph = hook(phi)
    h = 1e-5
    numeric = (hook(phi + h)[0] - hook(phi - h)[0]) / (2.0 * h)
    print(f"\nshare {f:.4f}, ∂f/∂φ hook {f_ph:.5f}, central difference {numeric:.5f}")
    assert f > 0.05
    assert abs(numeric) > 0.05 * f
    assert f_ph == pytest.approx(numeric, rel=1e-3)


def test_a_ball_pit_off_the_track_needs_a_round_pit(dataset_cfg):
    """A pit across the track spans it: its place across the track is refused, named by key."""
    for key, value in (("track_drift", 0.1), ("track_offset_deg", 30.0)):
        with pytest.raises(ConfigError, match=rf"damage\.{key} = {value}: a round pit's place on a ball"):
            with_changes(dataset_cfg, **{"damage.location": "ball", "damage.pit_shape": "across_track",
                                         f"damage.{key}": value})


def _passage(cfg, lead_deg: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The most loaded ball's inner-contact force step by step while the inner-race pit of
    ``cfg`` (switched on at the start, ``lead_deg`` short of the ball) passes under it, its
    healthy twin's (N), and the pit centre's arc position from the ball (m)."""
    probe = Engine(cfg, start="static_equilibrium", speed=1800 * RPM)
    contacts, _ = probe.system.outputs(probe.t, probe.y)
    ball = int(np.argmax(contacts[0, :, CONTACT_INNER, OUT_NORMAL]))
    lay, rot = probe.system.bearings[0].layout, probe.system.rotor.layout
    alpha = math.atan2(probe.y[lay.y][ball], probe.y[lay.x][ball])
    cfg = with_changes(cfg, **{"damage.phase_deg": math.degrees(wrap_angle(alpha - probe.y[rot.theta])) - lead_deg})
    damaged, healthy = (Engine(cfg, start="static_equilibrium", speed=1800 * RPM) for _ in range(2))
    for e in (damaged, healthy):
        e.set_speed_profile(1800 * RPM, 0.0)
    damaged.set_damage(True)
    centre = damaged.system.kernel_model().faults[0, 0, FAULT_PHASE]
    r_i = damaged.system.bearings[0].params.r_i
    half = 0.5 * cfg.damage.width
    force, twin, place = [], [], []
    while True:
        x = r_i * wrap_angle(math.atan2(damaged.y[lay.y][ball], damaged.y[lay.x][ball]) - damaged.y[rot.theta] - centre)
        if x < -half - 0.2e-3:
            return np.array(force), np.array(twin), np.array(place)
        for e, out in ((damaged, force), (healthy, twin)):
            e.advance(e.h)
            out.append(e.system.outputs(e.t, e.y)[0][0, ball, CONTACT_INNER, OUT_NORMAL])
        place.append(x)
        assert len(force) < 100_000, "the pit never passed the ball"


def test_over_a_round_pit_the_ball_rides_the_rim(dataset_cfg):
    """A 0.53 mm pit (CWRU's largest), 0.28 mm deep, passing under the most loaded ball (200 N,
    the dataset preset's 6202; its contact force rings between ≈ 30 and 110 N in both twins):
    round, the contact never loses a fifth of its twin's load (the ball rides the rim; it sinks
    a little deeper into the rest of the ellipse, in series with its outer contact) and nothing
    changes before the disc reaches the contact ellipse (b < 0.15 mm); across the track the ball
    falls in and loses at least 0.2 of its load more than over the round pit."""
    base = with_changes(dataset_cfg, **{"damage.enabled": False, "damage.location": "inner_race",
                                         "damage.width": 0.53e-3, "damage.depth": 0.28e-3, "load.radial_force": 200.0,
                                         "load.direction_deg": -90.0, "rotor.imbalances": ()})
    least = {}
    for shape in ("round", "across_track"):
        force, twin, place = _passage(with_changes(base, **{"damage.pit_shape": shape}), 3.0)
        ratio = force / twin
        least[shape] = ratio.min()
        if shape == "round":
            ahead = place > 0.265e-3 + 0.15e-3
            assert ahead.any() and np.abs(ratio[ahead] - 1.0).max() < 1e-12
    print(f"\nleast load over the twin's: {least}")
    assert least["round"] > 0.8
    assert least["across_track"] < least["round"] - 0.2
