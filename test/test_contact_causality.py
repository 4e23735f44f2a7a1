"""The integrated causality (docs/model.md §3.11): every race contact's δ and every pocket's e a
state whose rate is the contact's δ̇ — the paper's bond graph, whose Hertz contacts are C
elements. Checks: that rate is the time derivative of the geometric δ; a healthy rig's steady
rolling is the geometric one's and its contacts do not drift; the power balance holds with the
states' energy; switching the spall keeps each contact's drift; the causality needs the dynamic
balls and the ROS2 step."""

from __future__ import annotations

import math

import numpy as np
import pytest
from helpers import REPO

from rotor_rig.config import ConfigError, load_config, with_changes
from rotor_rig.engine.engine import Engine
from rotor_rig.model.assembly import RotorBearingSystem
from rotor_rig.model.contact import CONTACT_INNER, CONTACT_OUTER, CONTACT_POCKET_PLUS, OUT_DELTA, OUT_DRIFT, OUT_RATE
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


def test_switching_the_spall_keeps_every_contacts_drift():
    e = rolling_engine(integrated(), 0.005)
    e.set_damage(True)
    e.advance(e.h * e.steps_for(0.01))
    before = e.system.contact_drift(e.t, e.y)
    assert np.abs(before).max() > 0
    e.set_damage(False)
    np.testing.assert_allclose(e.system.contact_drift(e.t, e.y), before, rtol=0, atol=1e-15)


@pytest.mark.parametrize("changes", [{"simulation.integrator": "linearly_implicit_euler",
                                      "simulation.oversampling": 20},
                                     {"bearing.ball_model": "quasi_static",
                                      "simulation.integrator": "linearly_implicit_euler",
                                      "simulation.oversampling": 20}])
def test_integrated_contacts_need_dynamic_balls_and_the_ros2_step(changes):
    with pytest.raises(ConfigError) as err:
        integrated(**changes)
    assert err.value.path.endswith("contact.causality")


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
