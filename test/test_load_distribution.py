"""The closed-form load distribution of a radially loaded bearing with clearance
(docs/model.md §3.12) and the clearance's config rules."""

from __future__ import annotations

import math

import numpy as np
import pytest

from rotor_rig.analysis.load_distribution import (
    harris_max_load,
    radial_integral,
    series_stiffness,
    solve_load_distribution,
)
from rotor_rig.config import ConfigError, default_config_path, load_config, with_changes
from rotor_rig.model.bearing import Bearing

K_N = series_stiffness(1.0e10, 1.2e10)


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
    angles = 2 * np.pi * np.arange(8) / 8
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
