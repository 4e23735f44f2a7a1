"""The closed-form load distribution of a radially loaded bearing with clearance
(docs/model.md §3.12) and the clearance's config rules."""

from __future__ import annotations

import math

import numpy as np
import pytest

from rotor_rig.analysis.load_distribution import (
    harris_max_load,
    radial_integral,
    solve_load_distribution,
)
from rotor_rig.config import ConfigError, default_config_path, load_config, with_changes
from rotor_rig.model.bearing import Bearing

K_N = load_config(default_config_path()).contact.series_stiffness   # N/m^1.5, the paper's pair


def test_radial_integral_at_zero_clearance_gives_stribecks_constant():
    """ε = ½ (a half circle loaded): Q_max = F_r/(Z J_r) with 1/J_r(½) = 4.37 (Harris Table 7.1)."""
    assert 1.0 / radial_integral(0.5) == pytest.approx(4.37, abs=0.01)


@pytest.mark.parametrize("clearance", [0.0, 5e-6, 20e-6])
def test_the_discrete_sum_carries_the_force_and_approaches_harris_for_many_balls(clearance):
    force = 800.0
    many = solve_load_distribution(force, 2 * np.pi * np.arange(200) / 200, K_N, clearance)
    assert many.loads @ np.cos(many.angles) == pytest.approx(force, rel=1e-9)
    assert many.max_load == pytest.approx(harris_max_load(force, 200, many.epsilon), rel=5e-3)
    # the zone's edge: the last loaded ball lies inside ψ_l, the first unloaded one outside
    loaded = np.abs(np.angle(np.exp(1j * many.angles)))[many.loads > 0]
    assert loaded.max() <= many.zone_half_angle
    assert math.cos(many.zone_half_angle) == pytest.approx(min(0.5 * clearance / many.deflection, 1.0))


def test_clearance_narrows_the_load_zone_and_raises_the_largest_load():
    angles = 2 * np.pi * (np.arange(16) + 0.5) / 16   # straddling the load line: none on the zone's edge
    tight = solve_load_distribution(300.0, angles, K_N, 0.0)
    loose = solve_load_distribution(300.0, angles, K_N, 15e-6)
    assert tight.epsilon == pytest.approx(0.5)
    assert loose.epsilon < tight.epsilon
    assert loose.loaded_balls < tight.loaded_balls
    assert loose.max_load > tight.max_load


def test_a_clearance_opens_every_race_contact_by_a_quarter_of_it():
    base = with_changes(load_config(default_config_path()), **{"contact.preload": 0.0,
                                                              "contact.damping_model": "in_contact"})
    loose = with_changes(base, **{"bearing.clearance": 12e-6})
    p0, p1 = Bearing(base, 0).params, Bearing(loose, 0).params
    assert p0.d0_i == 0.0 and p0.d0_o == 0.0
    assert p1.d0_i == pytest.approx(-3e-6) and p1.d0_o == pytest.approx(-3e-6)


@pytest.mark.parametrize("changes, key", [
    ({"bearing.clearance": 10e-6}, "bearing.clearance"),                        # with the 10 N preload
    ({"bearing.clearance": 10e-6, "contact.preload": 0.0}, "bearing.clearance"),   # the paper's damping
    ({"bearing.clearance": -1e-6}, "bearing.clearance"),
])
def test_bad_clearances_name_the_key(changes, key):
    with pytest.raises(ConfigError) as err:
        with_changes(load_config(default_config_path()), **changes)
    assert key in str(err.value)


# --------------------------------------------------------------------------- the model at rest

def _loaded_at_rest(clearance: float, force: float, direction_deg: float):
    """The paper's rig on rigid rings with ``clearance`` (m; 0: line contact at rest, no
    preload), ``force`` (N) and gravity along ``direction_deg`` (the closed form's displacement
    along the load is exact for a ball set symmetric about it), at its static start: per bearing, the
    inner-race ball loads (N), the balls' angles (rad), the inner ring's displacement (m) and the
    lever-rule load (F_X, F_Y) (N) that the bearing carries."""
    from rotor_rig.model.assembly import RotorBearingSystem
    from rotor_rig.model.contact import CONTACT_INNER, OUT_NORMAL
    from rotor_rig.model.static_load import static_bearing_loads

    down = (math.cos(math.radians(direction_deg)), math.sin(math.radians(direction_deg)))
    changes = {"contact.preload": 0.0, "contact.damping_model": "in_contact", "outer_ring.model": "rigid",
               "load.radial_force": force, "load.direction_deg": direction_deg, "gravity.direction": down}
    if clearance > 0.0:
        changes["bearing.clearance"] = clearance
    cfg = with_changes(load_config(default_config_path()), **changes)
    system = RotorBearingSystem(cfg)
    y = system.static_start()
    contacts, _ = system.outputs(0.0, y)
    centres = system.inner_ring_centres(y)
    return [(contacts[i, :, CONTACT_INNER, OUT_NORMAL], b.pocket_angle, math.hypot(*centres[i]), share)
            for i, (b, share) in enumerate(zip(system.bearings, static_bearing_loads(cfg), strict=True))]


# a ball on the load line (-90°: the paper's balls at 2πj/8), and two straddling it (-67.5°)
@pytest.mark.parametrize("clearance, direction_deg", [(0.0, -90.0), (10e-6, -90.0), (20e-6, -90.0), (15e-6, -67.5)])
def test_the_model_at_rest_carries_its_load_as_the_closed_form_does(clearance, direction_deg):
    """The dynamic bearing's static start under a radial load against the rigid-ring closed form
    for the lever-rule share of weight and load (docs/model.md §3.12): every ball's load within
    1 % of Q_max (a ball's own weight, 8.5 mN, is the difference), the loaded balls, Q_max with
    a ball on the load line against Harris's integral form within 5 %, and ε from the inner
    ring's displacement."""
    for loads, angles, shift, (fx, fy) in _loaded_at_rest(clearance, 500.0, direction_deg):
        want = solve_load_distribution(math.hypot(fx, fy), angles - math.atan2(fy, fx), K_N, clearance)
        assert np.abs(loads - want.loads).max() <= 0.01 * want.max_load
        assert np.count_nonzero(loads > 1.0) == want.loaded_balls   # N: past a ball's weight
        if direction_deg == -90.0:
            assert loads.max() == pytest.approx(harris_max_load(math.hypot(fx, fy), loads.size, want.epsilon),
                                                rel=0.05)
        assert shift == pytest.approx(want.deflection, rel=1e-3)
        assert 0.5 * (1.0 - clearance / (2.0 * shift)) == pytest.approx(want.epsilon, rel=1e-3)
        if clearance > 0.0:
            assert want.zone_half_angle < 0.5 * math.pi   # a load zone narrower than the half circle


def test_the_load_zone_at_speed_is_the_closed_forms_between_its_two_ball_positions():
    """At 1800 rpm (the rotor balanced: an imbalance's 1× force would move the load) the balls
    orbit through the zone: over one ball passage the largest ball load runs between the closed
    form's Q_max with a ball on the load line and that with two straddling it (each within 3 %),
    and the loaded balls between the two counts (docs/model.md §3.12)."""
    from rotor_rig.engine.engine import Engine
    from rotor_rig.model.contact import CONTACT_INNER, OUT_NORMAL
    from rotor_rig.model.static_load import static_bearing_loads
    from rotor_rig.units import RPM

    clearance, speed = 10e-6, 1800 * RPM
    cfg = with_changes(load_config(default_config_path()), **{
        "contact.preload": 0.0, "contact.damping_model": "in_contact", "outer_ring.model": "rigid",
        "bearing.clearance": clearance, "load.radial_force": 500.0, "load.direction_deg": -90.0,
        "rotor.imbalances": ()})
    e = Engine(cfg, start="static_equilibrium", speed=speed)
    e.set_speed_profile(speed, 0.0)
    e.advance(e.h * round(0.05 / e.h))                     # the rolling start's free vibration decays
    z = cfg.bearing.ball_count
    passage = 2 * math.pi / (z * cfg.bearing.cage_ratio * speed)   # s: one ball pitch of the cage
    dt = e.h * round(passage / 60 / e.h)
    largest, loaded = [], set()
    for _ in range(round(1.3 * passage / dt)):
        e.advance(dt)
        contacts, _ = e.system.outputs(e.t, e.y)
        q = contacts[0, :, CONTACT_INNER, OUT_NORMAL]
        largest.append(q.max())
        loaded.add(int(np.count_nonzero(q > 1.0)))
    force = math.hypot(*static_bearing_loads(cfg)[0])
    on_line = solve_load_distribution(force, 2 * np.pi * np.arange(z) / z, K_N, clearance)
    straddling = solve_load_distribution(force, 2 * np.pi * (np.arange(z) + 0.5) / z, K_N, clearance)
    assert max(largest) == pytest.approx(on_line.max_load, rel=0.03)
    assert min(largest) == pytest.approx(straddling.max_load, rel=0.03)
    assert loaded == {on_line.loaded_balls, straddling.loaded_balls}


@pytest.mark.parametrize("preset", ["paper", "dataset"])
@pytest.mark.parametrize("clearance", [10e-6, 18e-6, 40e-6])
@pytest.mark.parametrize("force", [0.0, 100.0])
def test_the_static_start_solves_with_any_clearance_under_a_light_or_a_heavy_load(preset, clearance, force):
    """The rest state with a clearance, from the weight alone (one or two balls loaded a bearing:
    near-neutral sideways) to 100 N (docs/model.md §3.8): it solves, and each bearing's balls
    carry the lever-rule share of weight and load (the balls' own weight on the outer race aside)."""
    from rotor_rig.model.assembly import RotorBearingSystem
    from rotor_rig.model.contact import CONTACT_INNER, OUT_NORMAL
    from rotor_rig.model.static_load import static_bearing_loads

    cfg = with_changes(load_config(default_config_path(preset)), **{
        "contact.preload": 0.0, "contact.damping_model": "in_contact", "bearing.clearance": clearance,
        "load.radial_force": force, "load.direction_deg": -90.0})
    system = RotorBearingSystem(cfg)
    contacts, _ = system.outputs(0.0, system.static_start())
    for i, (b, (fx, fy)) in enumerate(zip(system.bearings, static_bearing_loads(cfg), strict=True)):
        q = contacts[i, :, CONTACT_INNER, OUT_NORMAL]
        carried = (q * np.cos(b.pocket_angle)).sum(), (q * np.sin(b.pocket_angle)).sum()
        assert carried == pytest.approx((fx, fy), abs=0.02 * math.hypot(fx, fy) + 0.05)


@pytest.mark.parametrize("force", [50.0, 100.0])
def test_a_scattered_ball_set_carries_its_load_as_the_closed_form_with_unequal_balls(force):
    """A set at ISO 3290-1 grade G28's lot limit (1.4 µm, docs/model.md §3.15) in a 10 µm clearance:
    each ball's load at rest within 0.5 % of Q_max of the closed form with each ball's diameter in
    its approach (and the ring's shift across the load that balances the unequal set), where the
    closed form for equal balls is more than 1 % off (the check can tell)."""
    from rotor_rig.model.assembly import RotorBearingSystem
    from rotor_rig.model.contact import CONTACT_INNER, OUT_NORMAL
    from rotor_rig.model.static_load import static_bearing_loads

    clearance, spread = 10e-6, 1.4e-6
    cfg = with_changes(load_config(default_config_path()), **{
        "contact.preload": 0.0, "contact.damping_model": "in_contact", "outer_ring.model": "rigid",
        "load.radial_force": force, "load.direction_deg": -90.0, "bearing.clearance": clearance,
        "bearing.ball_diameter_variation": spread, "bearing.ball_set_seed": 3})
    system = RotorBearingSystem(cfg)
    contacts, _ = system.outputs(0.0, system.static_start())
    for i, (b, (fx, fy)) in enumerate(zip(system.bearings, static_bearing_loads(cfg), strict=True)):
        assert np.ptp(2 * b.ball_size) == pytest.approx(spread)
        loads = contacts[i, :, CONTACT_INNER, OUT_NORMAL]
        angles = b.pocket_angle - math.atan2(fy, fx)
        want = solve_load_distribution(math.hypot(fx, fy), angles, K_N, clearance, oversize=2 * b.ball_size)
        equal = solve_load_distribution(math.hypot(fx, fy), angles, K_N, clearance)
        assert np.abs(loads - want.loads).max() <= 0.005 * want.max_load
        assert np.abs(equal.loads - want.loads).max() > 0.01 * want.max_load


def test_a_ball_set_spans_its_grade_in_the_order_of_its_seed():
    from rotor_rig.model.bearing import ball_set_radii

    b = load_config(default_config_path("dataset")).bearing
    d = 2 * ball_set_radii(b)
    assert np.ptp(d) == pytest.approx(b.ball_diameter_variation) and abs(d.mean()) < 1e-15
    assert len(set(np.round(d * 1e9))) == b.ball_count   # evenly spaced: every ball its own size
    other = 2 * ball_set_radii(with_changes(load_config(default_config_path("dataset")),
                                            **{"bearing.ball_set_seed": 2}).bearing)
    assert sorted(other) == pytest.approx(sorted(d)) and not np.allclose(other, d)
    assert not np.any(ball_set_radii(load_config(default_config_path()).bearing))   # the paper's: equal balls
    with pytest.raises(ConfigError, match="ball_diameter_variation"):
        with_changes(load_config(default_config_path()), **{"bearing.ball_diameter_variation": -1e-6})
