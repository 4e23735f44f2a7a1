"""The fault types of model/faults/ (docs/model.md §3.5): the registry is what the config, the
sweep's fault axis and the export read, and a fault type is only the rows it writes — the
combined inner-and-outer damage is the inner race's contact on the inner race and the outer
race's on the outer race, and the two add up in one engine run."""

from __future__ import annotations

import math
import typing

import numpy as np
import pytest
from helpers import PAPER_YAML, with_damage
from kernel_calls import inner_contact, outer_contact

from rotor_rig.config import load_config
from rotor_rig.config.schema import DamageConfig
from rotor_rig.engine.engine import Engine
from rotor_rig.jobs.sweep_plan import FAULT_CODES, FAULTS
from rotor_rig.model.bearing import Bearing
from rotor_rig.model.contact import CONTACT_COLS, OUT_DELTA
from rotor_rig.model.faults import FAULT_TYPES
from rotor_rig.model.static_load import load_zone_angle
from rotor_rig.model.surface_defects import SURFACE_INNER_RACE, SURFACE_OUTER_RACE


@pytest.fixture(scope="module")
def cfg():
    return load_config(PAPER_YAML)


def test_the_registry_is_what_the_config_and_the_sweep_accept():
    """damage.location's choices, the sweep's fault axis and the file-name codes are the
    registered fault types (and ``healthy``), each with its code and angle reference."""
    choices = typing.get_args(typing.get_type_hints(DamageConfig)["location"])
    assert set(choices) == set(FAULT_TYPES)
    assert FAULTS == ("healthy", *FAULT_TYPES)
    codes = [FAULT_CODES[name] for name in FAULTS]
    assert len(set(codes)) == len(codes)
    for module in FAULT_TYPES.values():
        assert module.ANGLE_REFERENCE and callable(module.defects)


def test_each_fault_type_writes_its_surfaces(cfg):
    """One row per surface: the inner race at body angle θ_D, the outer race θ_D from the load
    zone, both for the combined damage; none on the undamaged bearing."""
    phase = 30.0
    rows = {name: Bearing(with_damage(cfg, location=name, phase_deg=phase), 0).faults for name in FAULT_TYPES}
    zone = load_zone_angle(cfg, 0)
    assert [f.surface for f in rows["inner_and_outer_race"]] == [SURFACE_INNER_RACE, SURFACE_OUTER_RACE]
    assert rows["inner_and_outer_race"] == rows["inner_race"] + rows["outer_race"]
    assert rows["inner_race"][0].phase == pytest.approx(math.radians(phase))
    assert rows["outer_race"][0].phase == pytest.approx(zone + math.radians(phase))
    assert Bearing(with_damage(cfg, location="inner_race"), 1).faults == []


def test_the_combined_damage_is_each_race_s_pit_in_its_own_contact(cfg):
    """A ball on the inner spall's slope and one on the outer spall's: the combined bearing's
    inner contact equals the inner-race bearing's, its outer contact the outer-race bearing's
    (the contact kernels read rows, not fault types), and both differ from the healthy ones."""
    phase = 20.0
    combined, inner, outer = (Bearing(with_damage(cfg, location=name, phase_deg=phase), 0)
                              for name in ("inner_and_outer_race", "inner_race", "outer_race"))
    r = combined.pitch_radius
    a = math.radians(40.0)
    th = a - inner.faults[0].phase + 1.2e-3 / inner.params.r_i   # the inner pit's slope under the ball
    rows = [np.zeros(CONTACT_COLS) for _ in range(4)]
    bx, by = r * math.cos(a), r * math.sin(a)
    inner_contact(combined, bx, by, 0, 0, 0, 0, 0, 0, 0, 0, th, 0, True, rows[0])
    inner_contact(inner, bx, by, 0, 0, 0, 0, 0, 0, 0, 0, th, 0, True, rows[1])
    np.testing.assert_array_equal(rows[0], rows[1])
    healthy = np.zeros(CONTACT_COLS)
    inner_contact(combined, bx, by, 0, 0, 0, 0, 0, 0, 0, 0, th, 0, False, healthy)
    assert rows[0][OUT_DELTA] < healthy[OUT_DELTA] - 1e-6
    b_out = outer.faults[0].phase + 1.0e-3 / outer.params.r_o     # the outer pit's slope
    bx, by = r * math.cos(b_out), r * math.sin(b_out)
    Q = np.zeros(1)
    outer_contact(combined, bx, by, 0, 0, 0, 0, True, [0], np.zeros((1, 4)), 1.0, 0.0, [0.0], [0.0], Q, rows[2])
    outer_contact(outer, bx, by, 0, 0, 0, 0, True, [0], np.zeros((1, 4)), 1.0, 0.0, [0.0], [0.0], Q, rows[3])
    np.testing.assert_array_equal(rows[2], rows[3])
    outer_contact(combined, bx, by, 0, 0, 0, 0, False, [0], np.zeros((1, 4)), 1.0, 0.0, [0.0], [0.0], Q, healthy)
    assert rows[2][OUT_DELTA] < healthy[OUT_DELTA] - 1e-6


def _rolling_residual(cfg, location: str) -> float:
    """E − E0 − (W_in − W_diss) over the work done after 0.1 s rolling at 1800 rpm with the
    spall(s) of ``location`` on (the paper preset's step)."""
    e = Engine(with_damage(cfg, location=location, phase_deg=0.0, enabled=True), start="static_equilibrium",
               speed=1800 * 2 * math.pi / 60)
    e.set_speed_profile(1800 * 2 * math.pi / 60, 0.01)
    e.advance(e.h * e.steps_for(0.1))
    assert e.damaged and len(e.system.bearings[0].faults) == (2 if location == "inner_and_outer_race" else 1)
    return e.power_balance_residual()


def test_a_run_with_both_spalls_balances_its_power_as_the_two_runs_with_one(cfg):
    """The paper preset rolling at 1800 rpm for 0.1 s (≈ 15 balls over the inner spall, ≈ 10 over
    the outer): the step's energy error E − E0 − (W_in − W_diss) with both spalls is no more than
    the two single spalls' errors together (each pit's impacts cost the fixed step its own error;
    ≈ 2e-3 and 1e-3 of the work done at h = 1.3 µs) — the rows add, nothing is lost between them."""
    inner, outer = (_rolling_residual(cfg, loc) for loc in ("inner_race", "outer_race"))
    both = _rolling_residual(cfg, "inner_and_outer_race")
    assert 0.0 < abs(both) <= 1.2 * (abs(inner) + abs(outer))
    assert abs(both) < 1e-2
