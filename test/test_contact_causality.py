"""The integrated causality (docs/model.md §3.11): every race contact's δ and every pocket's e a
state whose rate is the contact's δ̇ — the paper's bond graph, whose Hertz contacts are C
elements. Checks: that rate is the time derivative of the geometric δ; a healthy rig's steady
rolling is the geometric one's and its contacts do not drift; the power balance holds with the
states' energy; switching the spall keeps each contact's drift; the causality needs the dynamic
balls and the rosenbrock_w2 step."""

from __future__ import annotations

import math

import numpy as np
import pytest
from helpers import REPO
from kernel_calls import inner_contact

from rotor_rig.config import ConfigError, load_config, with_changes
from rotor_rig.engine.engine import Engine
from rotor_rig.model.assembly import RotorBearingSystem
from rotor_rig.model.bearing import Bearing
from rotor_rig.model.contact import (
    CONTACT_COLS,
    CONTACT_INNER,
    CONTACT_OUTER,
    CONTACT_POCKET_PLUS,
    OUT_DELTA,
    OUT_DRIFT,
    OUT_RATE,
)
from rotor_rig.model.surface_defects import SOURCE_RAMP
from rotor_rig.units import RPM

PAPER = REPO / "config" / "paper.yaml"
SPEED = 3600 * RPM


def integrated(**changes):
    return with_changes(load_config(PAPER), **{"contact.causality": "integrated", **changes})


def rolling_engine(cfg, window: float) -> Engine:
    e = Engine(cfg, start="static_equilibrium", speed=SPEED)
    e.set_speed_profile(SPEED, 0.001)
    e.advance(e.h * e.steps_for(window))
    return e


@pytest.fixture(scope="module")
def healthy_pair():
    """50 ms of steady rolling at 3600 rpm on the paper preset, both causalities."""
    return {c: rolling_engine(with_changes(load_config(PAPER), **{"contact.causality": c}), 0.05)
            for c in ("geometric", "integrated")}


def test_each_contact_state_moves_at_the_rate_of_its_geometric_delta():
    """dδ_geometric/dt along the flow (central differences, spall inside a contact) equals the
    rate the kernel gives the state, for every race and pocket contact."""
    s = RotorBearingSystem(integrated())
    y = s.rolling(s.static_start(), SPEED)
    s.set_damage(True)
    y = y + 1e-3 * s.state_scale() * np.random.default_rng(1).standard_normal(y.size)
    dy = s.rhs(0.0, y)
    rate = s.contacts[..., OUT_RATE].copy()
    eps = 1e-8
    s.rhs(eps, y + eps * dy)
    ahead = s.contacts[..., OUT_DELTA] - s.contacts[..., OUT_DRIFT]   # δ_geometric = δ_state − drift
    s.rhs(-eps, y - eps * dy)
    behind = s.contacts[..., OUT_DELTA] - s.contacts[..., OUT_DRIFT]
    fd = (ahead - behind) / (2 * eps)
    assert np.abs(fd - rate).max() < 1e-8 * np.abs(rate).max() + 1e-9
    # and the state's own rate in dy
    si, so, se = s.contact_slices(0)
    np.testing.assert_array_equal(dy[si], rate[0, :, CONTACT_INNER])
    np.testing.assert_array_equal(dy[so], rate[0, :, CONTACT_OUTER])
    np.testing.assert_array_equal(dy[se], rate[0, :, CONTACT_POCKET_PLUS])


def test_a_healthy_rig_rolls_as_with_geometric_contacts_and_does_not_drift(healthy_pair):
    """Steady rolling: the contact states stay on the geometry (drift ≪ δ0 ≈ 1.6 µm) and the
    bodies where the geometric causality has them."""
    geo, intg = healthy_pair["geometric"], healthy_pair["integrated"]
    drift = intg.system.contact_drift(intg.t, intg.y)
    assert np.abs(drift[:, :, :2]).max() < 1e-9            # race contacts: m
    assert np.abs(drift[:, :, 2:]).max() < 1e-8            # pockets (100 µm clearance): m
    bl = geo.system.bearings[0].layout
    np.testing.assert_allclose(intg.y[bl.x], geo.y[bl.x], rtol=0, atol=2e-9)
    np.testing.assert_allclose(intg.y[bl.cage_vel][2], geo.y[bl.cage_vel][2], rtol=1e-6)


def test_power_balance_holds_with_the_states_energy():
    """Spall on, 30 ms of rolling: E (its Hertz potentials from the states) − E0 = W_in − W_diss
    to the step's accuracy — as closely as with geometric contacts (1.9e-3 of the work at
    h = 1.30 µs, measured)."""
    residual = {}
    for causality in ("geometric", "integrated"):
        e = rolling_engine(integrated(**{"contact.causality": causality}), 0.01)
        e.set_damage(True)
        e.advance(e.h * e.steps_for(0.03))
        residual[causality] = abs(e.power_balance_residual())
    assert residual["integrated"] < 3e-3
    assert residual["integrated"] < 1.2 * residual["geometric"]


def test_switching_the_spall_keeps_every_contacts_drift_and_the_internals_carry_it():
    e = rolling_engine(integrated(), 0.005)
    e.set_damage(True)
    chunk = e.advance(e.h * e.steps_for(0.01))
    before = e.system.contact_drift(e.t, e.y)
    blk = chunk.blocks["internals"]
    recorded = blk.data[:, blk.names.index("bearing1_inner_drift")]
    assert np.all(np.isfinite(recorded)) and np.abs(recorded).max() > 0
    assert np.abs(recorded).max() < 2 * np.abs(before[0, :, CONTACT_INNER]).max() + 1e-9
    assert np.abs(before).max() > 0
    e.set_damage(False)
    np.testing.assert_allclose(e.system.contact_drift(e.t, e.y), before, rtol=0, atol=1e-15)


@pytest.mark.parametrize("changes", [{"simulation.integrator": "linearly_implicit_euler",
                                      "simulation.oversampling": 20},
                                     {"bearing.ball_model": "quasi_static",
                                      "simulation.integrator": "linearly_implicit_euler",
                                      "simulation.oversampling": 20}])
def test_integrated_contacts_need_dynamic_balls_and_the_rosenbrock_w2_step(changes):
    with pytest.raises(ConfigError) as err:
        integrated(**changes)
    assert err.value.path.endswith("contact.causality")


@pytest.mark.parametrize(("key", "value"), [("damage.source_speed", "rated"),
                                            ("damage.source_profile", "one_lobe")])
def test_a_source_that_is_no_surfaces_shape_needs_integrated_contacts(key, value):
    """Readings ii and iii leave in δ what no position gives: refused with geometric contacts
    and with the pit geometry, each error naming the key."""
    for changes in ({"contact.causality": "geometric", "damage.formulation": "velocity_source"},
                    {"damage.formulation": "pit_geometry"}):
        with pytest.raises(ConfigError) as err:
            integrated(**{key: value, **changes})
        assert err.value.path.endswith(key)


def test_the_paper_start_preloads_every_state():
    """Paper §5: the race contacts' δ at the preload approach, each pocket's e at 0 (each wall
    half the clearance away)."""
    cfg = integrated()
    s = RotorBearingSystem(cfg)
    y = s.paper_start()
    si, so, se = s.contact_slices(0)
    c = cfg.contact
    np.testing.assert_allclose(y[si], c.preload_approach_inner, rtol=1e-9)
    np.testing.assert_allclose(y[so], c.preload_approach_outer, rtol=1e-9)
    np.testing.assert_allclose(y[se], 0.0, atol=1e-15)
    assert math.isclose(float(np.abs(s.contact_drift(0.0, y)).max()), 0.0, abs_tol=1e-15)


@pytest.mark.parametrize(("source_profile", "source_speed"),
                         [("two_lobes", "passing"), ("two_lobes", "rated"), ("one_lobe", "passing"),
                          ("one_lobe", "rated")])
def test_the_velocity_sources_integral_over_one_passage_at_constant_speed(source_profile, source_speed):
    """A ball crossing the inner-race source, spanning Fig. 5(b)'s ±π/64 of passing angle
    (2 r_i π/64 of race, narrower than the 3 mm spall), at a constant passing speed ẋ = r_i α̇,
    half the rated one (docs/model.md §3.11). Two lobes: ∫v_D dt over the passage is 0 for both
    readings of ẋ; what it has taken out of δ at the centre is h_d with the ball's own ẋ
    (reading i), and with the rated one (reading ii) D_s ẋ_rated/ẋ = 2 D_s, D_s = v_D,rated w_s
    (1 − r)/(2|ẋ_rated|), the flat's |v_D| the configured one at any speed. One lobe (reading
    iii): the passage takes out the step A = v_D,rated w_s (1 − r)/|ẋ_rated| with the ball's own
    ẋ and 2A with the rated one (the flat's |v_D| again the configured one), half of it at the
    centre."""
    r_i = load_config(PAPER).bearing.inner_race_radius
    cfg = integrated(**{"damage.formulation": "velocity_source", "damage.source_speed": source_speed,
                        "damage.source_profile": source_profile, "damage.phase_deg": 0.0,
                        "damage.source_width": 2.0 * r_i * math.pi / 64})
    bearing = Bearing(cfg, cfg.damage.bearing - 1, gravity=False)
    p, f = bearing.params, bearing.faults[0]
    x_rated = p.r_i * (p.r_i / (p.r_i + p.r_o) - 1.0) * SPEED      # ẋ at the rated speed (m/s, < 0)
    alpha_dot = 0.5 * x_rated / p.r_i                                # the ball's angular speed, ring at rest
    rho = p.r_i + p.r_b                                              # ball centre on the race
    half = 0.5 * f.width / p.r_i
    alphas = np.linspace(half * 1.02, -half * 1.02, 40001)           # the ball meets the spall's + edge first
    row = np.zeros(CONTACT_COLS)
    v_d = np.empty(alphas.size)
    for k, a in enumerate(alphas):
        c, s = math.cos(a), math.sin(a)
        inner_contact(bearing, rho * c, rho * s, -rho * alpha_dot * s, rho * alpha_dot * c, 0.0, 0.0,
                      0.0, 0.0, 0.0, 0.0, 0.0, 0.0, True, row)
        v_d[k] = row[OUT_RATE]                                       # no normal motion: δ̇ = v_D
    dt = (alphas[1] - alphas[0]) / alpha_dot
    taken = np.concatenate([[0.0], np.cumsum(0.5 * (v_d[1:] + v_d[:-1]) * dt)])
    scale = 1.0 if source_speed == "passing" else 2.0                # ẋ_rated / ẋ
    assert f.width == cfg.damage.source_width
    step = cfg.damage.source_velocity * cfg.damage.source_width * (1.0 - SOURCE_RAMP) / abs(x_rated)
    if source_profile == "two_lobes":
        depth = (cfg.damage.depth if source_speed == "passing" else 0.5 * step) * scale
        assert abs(taken[-1]) < 1e-6 * depth
        assert taken[alphas.size // 2] == pytest.approx(-depth, rel=1e-4)
        if source_speed == "rated":   # each lobe's flat (a quarter of the span about its middle)
            lobe = np.abs(np.abs(alphas) - 0.5 * half) < 0.25 * half
            assert np.abs(v_d[lobe]) == pytest.approx(cfg.damage.source_velocity, rel=1e-9)
    else:
        assert f.source_lobe == pytest.approx(step, rel=1e-12)
        assert taken[-1] == pytest.approx(-scale * step, rel=1e-4)
        assert taken[alphas.size // 2] == pytest.approx(-0.5 * scale * step, rel=1e-4)
        flat = np.abs(v_d[np.abs(alphas) < 0.5 * half])
        # on the flat: |v_D| = v_D,rated ẋ/ẋ_rated with the ball's own ẋ, v_D,rated with the rated one
        assert flat == pytest.approx(cfg.damage.source_velocity * scale / 2.0, rel=1e-9)
