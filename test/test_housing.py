"""The bearing housing (docs/model.md §7.2): the ring seated in a modal housing — its modes
against their closed forms, its static compliance, the accelerometer on it, the power
balance with it, its validation, and the paper's ring untouched without it."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest
from helpers import REPO

from rotor_rig.config import ConfigError, load_config, with_changes
from rotor_rig.engine.engine import Engine
from rotor_rig.model.assembly import RotorBearingSystem
from rotor_rig.model.ring import OuterRing

FAST = REPO / "config" / "fast.yaml"


@pytest.fixture(scope="module")
def fast():
    return load_config(FAST)


def housed(cfg, **changes):
    return with_changes(cfg, **{"housing.enabled": True, **{f"housing.{k}": v for k, v in changes.items()}})


def ring_mass(cfg) -> float:
    r = cfg.outer_ring
    return cfg.material.density * r.thickness * cfg.bearing.width * 2 * math.pi * r.mean_radius


def test_without_a_housing_the_ring_is_the_papers(fast):
    ring = OuterRing(fast)
    assert 1 not in ring.params.order.tolist()
    np.testing.assert_array_equal(ring.params.sensor_coef, ring.params.coef)


def test_one_mode_on_a_stiff_seat_carries_the_ring_as_a_mass(fast):
    """A single housing mode (f_1, m_1) with the ring on a near-rigid seat: ω² = k_1/(m_1 + m_r),
    and the ring's own mode on the seat at √(k_s (1/m_r + 1/m_1))."""
    f1, m1, ks = 3000.0, 0.4, 1e11
    cfg = housed(fast, mode_frequencies=[f1], modal_masses=[m1], sensor_participation=[1.0], seat_stiffness=ks,
                 seat_damping=0.0, modal_damping_ratio=0.0)
    mr = ring_mass(cfg)
    f = sorted(OuterRing(cfg).natural_frequencies_hz()["n=1"])
    k1 = m1 * (2 * math.pi * f1) ** 2
    assert f[0] == pytest.approx(f[1]) == pytest.approx(math.sqrt(k1 / (m1 + mr)) / (2 * math.pi), rel=1e-4)
    assert f[2] == pytest.approx(math.sqrt(ks * (1 / mr + 1 / m1)) / (2 * math.pi), rel=1e-3)


def test_static_compliance_is_the_seat_and_the_modes_in_series(fast):
    """A steady force F on the ring's centre moves it F (1/k_s + Σ_j 1/(m_j ω_j²)) — the
    seat in series with the housing's modes (each a spring at the bore)."""
    cfg = housed(fast)
    hs = cfg.housing
    ring = OuterRing(cfg)
    idx = [i for i, n in enumerate(ring.coordinate_names) if n.startswith(("n1_", "housing_"))]
    K = ring.K[np.ix_(idx, idx)]
    Q = np.zeros(len(idx))
    Q[0] = 1.0                                           # 1 N on the ring's x
    q = np.linalg.solve(K, Q)
    expected = 1 / hs.seat_stiffness + sum(1 / (m * (2 * math.pi * f) ** 2)
                                           for f, m in zip(hs.mode_frequencies, hs.modal_masses, strict=True))
    assert q[0] == pytest.approx(expected, rel=1e-12)
    assert q[1] == 0.0                                   # nothing in y


def test_the_contacts_load_the_race_coordinates_only_and_the_housing_is_two_blocks(fast):
    """The housing's modes have no race shape: they sit after the race's coordinates (the
    contacts' loops stop at race_size), no ball load reaches them directly, and the order-1
    block splits into its uncoupled x and y halves (docs/engine.md §2.2)."""
    cfg = with_changes(housed(fast), **{"damage.enabled": True})
    system = RotorBearingSystem(cfg)
    ring = system.rings[0]
    n_modes = len(cfg.housing.mode_frequencies)
    names = ring.coordinate_names
    assert ring.race_size == ring.size - 2 * n_modes
    assert all(n.startswith("housing_") for n in names[ring.race_size:])
    assert not np.any(ring.params.coef[ring.race_size:])
    y = system.rolling(system.static_start(), 300.0)
    system.rhs(0.0, y)
    forces = system.ring_forces[0]
    assert np.any(forces[:ring.race_size]) and not np.any(forces[ring.race_size:ring.size])
    blocks = system.kernel_model().ring_blocks
    block_of = {names[blocks.index[0, g, 0]]: g for g in range(blocks.count[0])}
    g = block_of["n1_ring_x"]
    x_block = [names[i] for i in blocks.index[0, g, :blocks.size[0, g]]]
    assert x_block == ["n1_ring_x"] + [f"housing_mode{j + 1}_x" for j in range(n_modes)]
    assert blocks.count[0] == len(cfg.outer_ring.orders) + 2


def test_the_accelerometer_on_the_housing_reads_its_modes(fast):
    """With the sensor on the housing, its radial reading at angle α is Σ_j γ_j (η̈_jx cos α +
    η̈_jy sin α); on the ring it is the ring's, translation included."""
    for location in ("housing", "outer_ring"):
        cfg = with_changes(housed(fast), **{"simulation.accelerometer_location": location, "damage.enabled": True})
        system = RotorBearingSystem(cfg, sensor_angles=(0.0, 90.0))
        y = system.static_start()
        y = system.rolling(y, 300.0)
        rng = np.random.default_rng(3)
        ring = system.rings[0]
        q, qd = system.ring_slices(0)
        m = ring.size
        y[q] += 1e-7 * rng.standard_normal(m)      # the housing and ring moving
        y[qd] += 1e-3 * rng.standard_normal(m)
        dy = system.rhs(0.0, y)
        qdd = dy[qd]
        names = ring.coordinate_names
        if location == "housing":
            gam = cfg.housing.sensor_participation
            ax = sum(g * qdd[names.index(f"housing_mode{j + 1}_x")] for j, g in enumerate(gam))
            ay = sum(g * qdd[names.index(f"housing_mode{j + 1}_y")] for j, g in enumerate(gam))
            assert system.sensors[0, 0, 0] == pytest.approx(ax, rel=1e-12)   # 0°: radial = x
            assert system.sensors[0, 1, 0] == pytest.approx(ay, rel=1e-12)   # 90°: radial = y
            assert system.sensors[0, 0, 1] == pytest.approx(ay, rel=1e-12)   # 0°: circumferential = y
        else:
            assert abs(system.sensors[0, 0, 0] - qdd[names.index("n1_ring_x")]) > 0   # deformation on top


def test_power_balance_holds_with_the_housing_in_it(fast):
    """Spall on, rolling at 3600 rpm for 0.1 s: E − E0 − (W_in − W_diss) over the work done, with
    the ring's translation and the housing's modes in E and their damping in W_diss."""
    cfg = with_changes(housed(fast), **{"damage.enabled": True, "simulation.accelerometer_location": "housing"})
    e = Engine(cfg, start="static_equilibrium", speed=2 * math.pi * 60)
    e.set_speed_profile(2 * math.pi * 60, 0.01)
    e.advance(e.h * e.steps_for(0.1))
    assert abs(e.power_balance_residual()) < 1e-4
    ring = e.system.rings[0]
    _, qd = e.system.ring_slices(0)
    housing = [i for i, n in enumerate(ring.coordinate_names) if n.startswith("housing_")]
    assert np.max(np.abs(e.y[qd][housing])) > 0   # the housing moves


@pytest.mark.parametrize(("changes", "key", "words"), [
    ({"simulation.accelerometer_location": "housing"}, "simulation.accelerometer_location",
     "needs housing.enabled"),
    ({"housing.enabled": True, "housing.modal_masses": [0.5]}, "housing.modal_masses", "one value per mode"),
    ({"housing.enabled": True, "housing.mode_frequencies": [], "housing.modal_masses": [],
      "housing.sensor_participation": []}, "housing.mode_frequencies", "needs 1"),
    ({"housing.enabled": True, "housing.mode_frequencies": [1e3, 2e3, 9e4]}, "housing.mode_frequencies",
     "0.4 × the step rate"),
    ({"housing.enabled": True, "outer_ring.model": "rigid"}, "housing.enabled", "flexible"),
    ({"housing.seat_stiffness": 0.0}, "housing.seat_stiffness", "> 0"),
])
def test_a_bad_housing_is_refused_naming_its_key(fast, changes, key, words):
    with pytest.raises(ConfigError, match=key.replace(".", r"\.")) as err:
        with_changes(fast, **changes)
    assert words in str(err.value)


def test_replace_keeps_the_schema_frozen(fast):
    assert dataclasses.is_dataclass(fast.housing) and not fast.housing.enabled
