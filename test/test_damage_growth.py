"""The growth law of a defect (docs/model.md §3.14) and a run-to-failure series' plan
(docs/datasets.md §6): sizes against the laws integrated independently, the load and speed
dependence, snapshots resumed from any state equal to one uninterrupted life."""

from __future__ import annotations

import itertools
import math
from pathlib import Path

import numpy as np
import pytest
import yaml
from scipy.integrate import solve_ivp

from rotor_rig.analysis.bearing_frequencies import defect_orders
from rotor_rig.config import ConfigError, default_config_path, load_config, read_scenario, with_changes
from rotor_rig.jobs.sweep_plan import plan_sweep
from rotor_rig.model.damage_growth import DamageGrowth, GrowthState, OperatingPoint
from rotor_rig.model.faults import FAULT_TYPES

ROOT = Path(__file__).resolve().parents[1]
BASE = load_config(default_config_path("dataset"))
W0 = 0.1e-3


def growth(law: str, location: str = "inner_race", **kw) -> DamageGrowth:
    g = {"law": law, "onset": 3600.0, "initial_width": W0, "rate": 1e-4, "paris_coefficient": 3e-11,
         "paris_exponent": 3.0, "reference_load": 100.0} | kw
    return DamageGrowth(with_changes(BASE, **{"damage.location": location},
                                     **{f"damage.growth.{k}": v for k, v in g.items()}))


def test_over_rolling_cycles_are_the_kinematic_defect_frequencies():
    """Inner race BPFI, outer race BPFO, ball 2·BSF per shaft turn (the closed forms of
    rotor_rig/analysis/bearing_frequencies.py, from the pitch and ball diameters)."""
    orders = defect_orders(BASE.bearing)
    for site, want in (("inner_race", orders["BPFI"]), ("outer_race", orders["BPFO"]), ("ball", 2 * orders["BSF"])):
        assert FAULT_TYPES[site].over_rolling_per_revolution(BASE) == pytest.approx(want, rel=1e-9)


def test_healthy_until_onset_then_exponential():
    law = growth("exponential")
    point = OperatingPoint(1800.0, 100.0)
    s = law.start()
    assert s.width == 0.0
    s = law.advance(s, 3000.0, point)
    assert s.width == 0.0 and s.cycles == 0.0
    for t in (3600.0, 5000.0, 20000.0):
        w = law.advance(law.start(), t, point).width
        assert w == pytest.approx(W0 * math.exp(1e-4 * (t - 3600.0)), rel=1e-12)
    t_fail = law.time_to_width(law.start(), 2e-3, point)
    assert t_fail == pytest.approx(3600.0 + math.log(20.0) / 1e-4, rel=1e-12)


@pytest.mark.parametrize("m", [2.0, 3.0, 4.0])
@pytest.mark.parametrize("site", ["inner_race", "outer_race", "ball"])
def test_paris_law_matches_its_ode_integrated_numerically(site, m):
    """dw/dN = C (w/w0)^(m/2) (F/F_ref)^(m/3), N = over-rolling cycles at the site's rate: the
    closed form against solve_ivp (Radau, rtol 1e-10) in running time, at 150 N and 1200 rpm."""
    law = growth("paris", site, paris_exponent=m, onset=0.0)
    point = OperatingPoint(1200.0, 150.0)
    cps = FAULT_TYPES[site].over_rolling_per_revolution(load_config(default_config_path("dataset"))) * 1200.0 / 60.0
    c = 3e-11 * 1.5 ** (m / 3.0)
    t_end = 0.8 * law.time_to_width(law.start(), 5e-3, point)

    sol = solve_ivp(lambda t, w: [cps * c * (w[0] / W0) ** (m / 2.0)], (0.0, t_end), [W0], method="Radau",
                    rtol=1e-10, atol=1e-16, dense_output=True)
    for t in np.linspace(0.1, 1.0, 5) * t_end:
        assert law.advance(law.start(), t, point).width == pytest.approx(sol.sol(t)[0], rel=1e-7)
    # time to a width: the inverse of the same law
    w_mid = float(sol.sol(0.5 * t_end)[0])
    assert law.time_to_width(law.start(), w_mid, point) == pytest.approx(0.5 * t_end, rel=1e-7)


def test_paris_growth_scales_with_load_and_speed():
    law = growth("paris", onset=0.0)
    dt = 1.0   # s: a width change small against the width (the rate at w0)
    base = law.advance(law.start(), dt, OperatingPoint(1800.0, 100.0)).width - W0
    heavy = law.advance(law.start(), dt, OperatingPoint(1800.0, 200.0)).width - W0
    fast = law.advance(law.start(), dt, OperatingPoint(3600.0, 100.0)).width - W0
    assert heavy / base == pytest.approx(2.0 ** (3.0 / 3.0), rel=1e-4)   # (F/F_ref)^(m/3), m = 3
    assert fast / base == pytest.approx(2.0, rel=1e-4)                   # cycles ∝ speed


def test_a_table_is_linear_between_its_points_and_never_heals():
    law = growth("table", table_time=[0.0, 1000.0, 3000.0], table_width=[0.0, 0.2e-3, 1.0e-3])
    point = OperatingPoint(1800.0, 100.0)
    assert law.advance(law.start(), 500.0, point).width == pytest.approx(0.1e-3)
    assert law.advance(law.start(), 2000.0, point).width == pytest.approx(0.6e-3)
    assert law.advance(law.start(), 9000.0, point).width == pytest.approx(1.0e-3)
    assert law.time_to_width(law.start(), 0.6e-3, point) == pytest.approx(2000.0)
    assert math.isinf(law.time_to_width(law.start(), 2e-3, point))
    with pytest.raises(ConfigError, match="table_width"):
        growth("table", table_time=[0.0, 10.0], table_width=[0.2e-3, 0.1e-3])


@pytest.mark.parametrize("law", ["exponential", "paris"])
def test_a_life_resumed_from_any_state_equals_the_uninterrupted_one(law):
    """Advanced in steps of 1 200 s, or resumed from the state recorded at any step (as a
    snapshot's labels carry it), or in one interval: the same widths (closed form between events)."""
    g = growth(law)
    point = OperatingPoint(1800.0, 100.0)
    states = [g.start()]
    for _ in range(30):
        states.append(g.advance(states[-1], 1200.0, point))
    for k in (3, 10, 17):
        st = GrowthState(states[k].running_time, states[k].width, states[k].cycles)   # as read back from a file
        for j in range(k, 30):
            st = g.advance(st, 1200.0, point)
            assert st.width == states[j + 1].width and st.cycles == states[j + 1].cycles
    one_go = g.advance(g.start(), 30 * 1200.0, point)
    assert one_go.width == pytest.approx(states[-1].width, rel=1e-12)


def series_doc(**series) -> dict:
    return {"base": "config/dataset.yaml", "settle": 0.1, "duration": 0.1,
            "set": {"damage.bearing": 1, "damage.location": "outer_race", "damage.depth": 0.1e-3,
                    "damage.phase_deg": 0.0, "damage.growth.law": "paris", "damage.growth.onset": 3600.0,
                    "damage.growth.initial_width": W0, "damage.growth.paris_coefficient": 4e-11,
                    "damage.growth.paris_exponent": 3.0, "damage.growth.reference_load": 100.0},
            "series": {"interval": 1800.0, "life": 36000.0, "failure_width": 2e-3, "seed": 7} | series}


def test_a_series_plan_labels_every_snapshot_with_time_size_and_remaining_life():
    runs = plan_sweep(series_doc(), ROOT).runs
    labs = [r.labels for r in runs]
    t = np.array([lab["running_time"] for lab in labs])
    rul = np.array([lab["rul"] for lab in labs])
    assert np.allclose(np.diff(t), 1800.0) and t[0] == 0.0
    assert np.allclose(t + rul, labs[0]["failure_time"])   # one failure time, RUL counted down
    assert all(lab["fault"] == "healthy" for lab in labs if lab["running_time"] < 3600.0)
    widths = [lab["fault_width"] for lab in labs if lab["fault"] != "healthy"]
    assert widths[0] == pytest.approx(W0) and all(b > a for a, b in itertools.pairwise(widths))
    assert [lab["seed"] for lab in labs] == [7 + k for k in range(len(labs))]
    assert [r.cfg.damage.width for r in runs if r.labels["fault"] != "healthy"] == widths
    assert sorted(r.file_name for r in runs) == [r.file_name for r in runs]   # names in order of time
    assert len({r.run_id for r in runs}) == len(runs)


def test_a_load_schedule_speeds_the_growth_and_a_split_schedule_changes_nothing():
    steady = plan_sweep(series_doc(schedule=[{"time": 0.0, "speed_rpm": 1800, "radial_load": 100.0}]), ROOT).runs
    split = plan_sweep(series_doc(schedule=[{"time": 0.0, "speed_rpm": 1800, "radial_load": 100.0},
                                            {"time": 5000.0, "radial_load": 100.0}]), ROOT).runs
    heavier = plan_sweep(series_doc(schedule=[{"time": 0.0, "speed_rpm": 1800, "radial_load": 100.0},
                                              {"time": 9000.0, "radial_load": 200.0}]), ROOT).runs
    for a, b in zip(steady, split, strict=True):
        assert a.labels.get("fault_width") == pytest.approx(b.labels.get("fault_width"), rel=1e-12)
    assert heavier[-1].labels["running_time"] < steady[-1].labels["running_time"]   # it fails sooner
    after = [r for r in heavier if r.labels["running_time"] >= 9000.0]
    assert all(r.labels["radial_load"] == 200.0 and r.cfg.load.radial_force == 200.0 for r in after)


@pytest.mark.parametrize(("edit", "words"), [
    ({"failure_width": 6e-3}, "series.failure_width"),
    ({"schedule": [{"time": 10.0}]}, "series.schedule[0].time"),
    ({"schedule": [{"time": 0.0, "speed": 1800}]}, "series.schedule[0].speed"),
    ({"interval": 0.0}, "series.interval"),
])
def test_a_bad_series_names_its_key(edit, words):
    with pytest.raises(ConfigError, match=words.replace("[", r"\[").replace("]", r"\]")):
        plan_sweep(series_doc(**edit), ROOT)


def test_a_series_needs_a_growth_law_and_takes_no_grid():
    doc = series_doc()
    doc["set"]["damage.growth.law"] = "none"
    with pytest.raises(ConfigError, match=r"damage\.growth\.law"):
        plan_sweep(doc, ROOT)
    with pytest.raises(ConfigError, match="grid"):
        plan_sweep(series_doc() | {"grid": {"fault": ["healthy"]}}, ROOT)
    short = series_doc()
    short["set"] |= {"damage.growth.law": "table", "damage.growth.table_time": [0.0, 3600.0],
                     "damage.growth.table_width": [0.0, 1e-3]}
    with pytest.raises(ConfigError, match="never reaches"):   # never fails: no remaining life to label
        plan_sweep(short, ROOT)


def test_growth_far_past_the_failure_is_inf_not_an_overflow():
    """An interval of 1e7 s (a unit slip) or a reference load of 1e-300 N at m = 10: the closed
    forms in logarithms where they pass the largest float — a width of inf, a time of 0 to any
    width (docs/model.md §3.14)."""
    point = OperatingPoint(1800.0, 100.0)
    exp = growth("exponential", rate=1e-3)
    assert math.isinf(exp.advance(exp.start(), 1e7, point).width)
    for m in (10.0, 3.0, 2.0, 1.0):
        fast = growth("paris", paris_exponent=m, onset=0.0, reference_load=1e-300)
        assert fast.advance(fast.start(), 1.0, point).width > 1.0   # m: past every failure width, or inf
        assert 0.0 <= fast.time_to_width(fast.start(), 2e-3, point) < 1e-60   # s
    slow = growth("paris", onset=0.0, paris_exponent=1.0)   # a < 1: u grows past every float
    assert math.isinf(slow.advance(slow.start(), 1e300, point).width)


@pytest.mark.parametrize("m", [2.0, 3.0, 10.0])
def test_a_paris_law_at_zero_load_does_not_grow(m):
    """dw/dN ∝ F^(m/3): at 0 N (no weight, no radial load) the rate is 0 — the width stays, the
    time to any larger width is inf (docs/model.md §3.14)."""
    law = growth("paris", paris_exponent=m, onset=0.0)
    unloaded = OperatingPoint(1800.0, 0.0)
    assert law.advance(law.start(), 1e6, unloaded).width == pytest.approx(W0, rel=1e-12)
    assert math.isinf(law.time_to_width(law.start(), 2e-3, unloaded))


def test_a_tables_over_rolling_cycles_count_from_its_initiation():
    """Cycles since initiation (docs/datasets.md §6): 0 while the table's width is 0, then the
    site's over-rolling rate × the running time since its last zero."""
    law = growth("table", table_time=[0.0, 1000.0, 3000.0], table_width=[0.0, 0.0, 1.0e-3])
    point = OperatingPoint(1800.0, 100.0)
    per_s = law.cycles_per_revolution * 1800.0 / 60.0
    assert law.advance(law.start(), 900.0, point).cycles == 0.0
    assert law.advance(law.start(), 2000.0, point).cycles == pytest.approx(1000.0 * per_s, rel=1e-12)
    stepped = law.advance(law.advance(law.start(), 500.0, point), 1500.0, point)
    assert stepped.cycles == pytest.approx(1000.0 * per_s, rel=1e-12)
    from_start = growth("table", table_time=[10.0, 20.0], table_width=[1e-4, 1e-3])
    assert from_start.advance(from_start.start(), 5.0, point).cycles == pytest.approx(5.0 * per_s, rel=1e-12)


def table_series(times, widths) -> dict:
    doc = series_doc()
    doc["set"] |= {"damage.growth.law": "table", "damage.growth.table_time": times,
                   "damage.growth.table_width": widths}
    return doc


def test_a_table_series_labels_healthy_snapshots_with_no_cycles():
    runs = plan_sweep(table_series([0.0, 7200.0, 20000.0], [0.0, 0.0, 3e-3]), ROOT).runs
    for r in runs:
        lab = r.labels
        assert (lab["over_rolling_cycles"] == 0.0) == (lab["running_time"] <= 7200.0), lab["running_time"]


def paris_zero_load(**kw) -> dict:
    doc = series_doc(**kw)
    doc["set"]["gravity.magnitude"] = 0.0
    return doc


def test_a_paris_series_through_an_unloaded_stretch_pauses_its_growth():
    """No weight and a 0 N row of the schedule: the defect does not grow there (a Paris law
    grows ∝ F^(m/3)), and resumes when the load comes back."""
    rows = [{"time": 0.0, "radial_load": 100.0}, {"time": 5400.0, "radial_load": 0.0},
            {"time": 9000.0, "radial_load": 100.0}]
    labs = [r.labels for r in plan_sweep(paris_zero_load(schedule=rows), ROOT).runs]
    w = {lab["running_time"]: lab.get("fault_width") for lab in labs if lab["fault"] != "healthy"}
    assert w[5400.0] == pytest.approx(w[7200.0], rel=1e-12) == pytest.approx(w[9000.0], rel=1e-12)
    assert w[10800.0] > w[9000.0]
    with pytest.raises(ConfigError, match=r"series\.failure_width.*no load"):   # unloaded to the end
        plan_sweep(paris_zero_load(schedule=[{"time": 0.0, "radial_load": 0.0}]), ROOT)


@pytest.mark.parametrize("law", ["exponential", "paris", "table"])
@pytest.mark.parametrize("interval", [1800.0, 7.0, 2500.0])
def test_no_snapshot_is_past_its_failure(law, interval):
    """Every snapshot's width ≤ failure_width and its RUL ≥ 0; one at the failure time is the
    failure itself (docs/datasets.md §6)."""
    doc = series_doc(interval=interval, life=36000.0 if interval > 100 else 72.0)
    if law == "table":
        doc = table_series([0.0, 3600.0, 9000.0], [0.0, 1e-4, 4e-3]) | {"series": doc["series"]}
    if law == "exponential" or interval < 100:   # fast: λ = 0.1 /s from 0 fails at 30 s
        doc["set"] |= {"damage.growth.law": "exponential", "damage.growth.rate": 1e-3 if interval > 100 else 0.1}
        doc["set"]["damage.growth.onset"] = 3600.0 if interval > 100 else 0.0
    labs = [r.labels for r in plan_sweep(doc, ROOT).runs]
    for lab in labs:
        assert lab["rul"] >= 0.0
        if lab["fault"] != "healthy":
            assert lab["fault_width"] <= 2e-3
        if lab["rul"] == 0.0:
            assert lab["fault_width"] == 2e-3
    assert labs[-1]["running_time"] <= labs[-1]["failure_time"]


def test_a_failure_at_a_snapshot_time_is_that_snapshot():
    """onset 0, λ = ln 20 / 9000 s: the width reaches 20 w0 = 2 mm at 9000 s, snapshot 5 of an
    interval of 1800 s — the last snapshot, at width failure_width and RUL 0."""
    doc = series_doc()
    doc["set"] |= {"damage.growth.law": "exponential", "damage.growth.onset": 0.0,
                   "damage.growth.rate": math.log(20.0) / 9000.0}
    labs = [r.labels for r in plan_sweep(doc, ROOT).runs]
    assert [lab["running_time"] for lab in labs] == [1800.0 * k for k in range(6)]
    assert labs[-1]["fault_width"] == 2e-3 and labs[-1]["rul"] == 0.0


@pytest.mark.parametrize(("edit", "series", "words"), [
    ({"damage.growth.law": "exponential", "damage.growth.rate": 1e-3}, {"interval": 1e7, "life": 1e8},
     r"series\.interval = 1.*gives 1 snapshot"),
    ({}, {"interval": 1e-300, "life": 1e10}, r"series\.interval = 1e-300.*more than 10000"),
    ({}, {"failure_width": 0.05e-3}, r"series\.failure_width.*initial_width"),
    ({}, {"failure_width": 0.1e-3}, r"series\.failure_width.*initial_width"),
    ({"damage.growth.initial_width": 5e-7}, {}, r"^set\.damage\.growth\.initial_width = 5e-07"),
    ({"damage.depth": 5e-3}, {}, r"^set\.damage\.depth = 0\.005"),
    ({}, {"seed": 2**31 - 3}, r"^series\.seed"),
    ({"damage.growth.reference_load": 1e-300, "damage.growth.paris_exponent": 10.0}, {},
     r"^set\.damage\.growth\.reference_load = 1e-300: gives a Paris rate .* past every float"),
    ({"damage.growth.law": "table", "damage.growth.table_time": [0.0, 3600.0],
      "damage.growth.table_width": [3e-3, 4e-3]}, {}, r"series\.failure_width.*first width"),
    ({"damage.growth.law": "table", "damage.growth.table_time": [0.0, 3600.0, 9000.0],
      "damage.growth.table_width": [0.0, 5e-7, 4e-3]}, {}, r"^set\.damage\.growth\.table_width = 5e-07"),
    ({"damage.growth.law": "table", "damage.growth.table_time": [0.0, 1e6],
      "damage.growth.table_width": [0.0, 4e-3]}, {"interval": 0.1, "life": 100.0},
     r"^set\.damage\.growth\.table_width = \[.*snapshot 1 \(t = 0\.1 s\)"),
])
def test_impossible_series_input_names_the_users_key(edit, series, words):
    """Refused before anything runs, the key named as the user wrote it (the series' key, or the
    set's): never an overflow, a division by zero, or an error on a snapshot's label."""
    doc = series_doc(**series)
    doc["set"] |= edit
    with pytest.raises(ConfigError, match=words):
        plan_sweep(doc, ROOT)


def test_a_growth_key_in_the_base_file_is_named_there(tmp_path):
    scenario = read_scenario(ROOT / "config" / "dataset.yaml")
    scenario["damage"].setdefault("growth", {})["initial_width"] = 5e-7
    base = tmp_path / "base.yaml"
    base.write_text(yaml.safe_dump(scenario))
    doc = series_doc()
    del doc["set"]["damage.growth.initial_width"]
    doc["base"] = str(base)
    with pytest.raises(ConfigError, match=r"^base: damage\.growth\.initial_width = 5e-07"):
        plan_sweep(doc, ROOT)
