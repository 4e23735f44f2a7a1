"""Configuration: the paper file loads, derived values are computed, bad input is rejected
with the key path named."""

from __future__ import annotations

import dataclasses as dc
import math
import os
import subprocess
import sys

import pytest
from helpers import PAPER_YAML, REPO, make_config

from rotor_rig.analysis.envelope import fault_frequencies
from rotor_rig.config import ConfigError, config_from_dict, config_to_dict, load_config, read_scenario, read_yaml

# every committed scenario: the presets and the study's variants
SCENARIO_FILES = sorted((REPO / "config").glob("*.yaml")) + sorted((REPO / "config" / "study").glob("*.yaml"))


def test_bearing_kinematic_frequencies():
    """docs/model.md §3.9: rolling without slip, per unit shaft speed, from the geometry alone
    (pitch D, ball d, Z balls): FTF = (1 − d/D)/2, BPFO = Z FTF, BPFI = Z (1 − FTF),
    BSF = (D/2d)(1 − (d/D)²)."""
    b = load_config(PAPER_YAML).bearing
    ratio = b.ball_diameter / b.pitch_diameter
    ftf = b.inner_race_radius / (b.inner_race_radius + b.outer_race_radius)   # the cage ratio ξ
    assert ftf == pytest.approx((1 - ratio) / 2, rel=1e-12)
    ff = fault_frequencies(2 * math.pi, 2 * math.pi * ftf, b.ball_count)     # 1 Hz shaft
    assert (ff.ftf, ff.bpfo, ff.bpfi) == pytest.approx((0.38235, 3.0588, 4.9412), abs=5e-5)
    assert (1 - ratio**2) / (2 * ratio) == pytest.approx(2.0073, abs=5e-5)


def test_every_public_config_name_is_exported_by_the_package():
    """Every public class the schema defines (each section of a scenario file) and every public
    function of the loader is importable from ``rotor_rig.config``, as the object its module
    defines, and listed in its ``__all__`` once; every listed name resolves."""
    import inspect

    import rotor_rig.config as package
    from rotor_rig.config import loader, schema

    defined = {name: obj for mod in (schema, loader)
               for name, obj in inspect.getmembers(mod, lambda o: inspect.isclass(o) or inspect.isfunction(o))
               if obj.__module__ == mod.__name__ and not name.startswith("_")}
    assert {"RigConfig", "HousingConfig", "BackgroundConfig", "load_config"} <= defined.keys()
    missing = sorted(defined.keys() - set(package.__all__))
    assert not missing, f"not exported by rotor_rig.config: {missing}"
    assert all(getattr(package, name) is obj for name, obj in defined.items())
    assert len(package.__all__) == len(set(package.__all__))
    star: dict = {}
    exec("from rotor_rig.config import *", star)
    assert set(package.__all__) <= star.keys()


def test_paper_config_loads_with_derived_quantities():
    cfg = load_config(PAPER_YAML)
    b, c = cfg.bearing, cfg.contact
    # docs/model.md §3.9: preload approach δ0 = (F_p/κ)^(2/3)
    assert c.preload_approach_inner == pytest.approx(1.567e-6, rel=1e-3)
    assert c.preload_approach_outer == pytest.approx(1.368e-6, rel=1e-3)
    # 6202 geometry: d/D = ball diameter / pitch diameter
    assert b.ball_diameter / b.pitch_diameter == pytest.approx(0.23530, abs=5e-5)
    # linearised Hertz stiffness at 10 N, dN/dδ = 1.5 κ δ^0.5 (δ = δ0 at the preload)
    assert 1.5 * c.stiffness_inner * c.preload_approach_inner**0.5 == pytest.approx(9.57e6, rel=1e-3)
    assert 1.5 * c.stiffness_outer * c.preload_approach_outer**0.5 == pytest.approx(1.097e7, rel=1e-3)
    rho = cfg.material.density
    assert b.ball_mass(rho) == pytest.approx(rho * math.pi / 6 * 0.005953**3)
    disc = cfg.rotor.discs[0]
    assert disc.mass(rho) == pytest.approx(rho * math.pi * 0.1**2 * 0.01)
    ix, iz = disc.inertias(rho)
    assert iz == pytest.approx(disc.mass(rho) * 0.1**2 / 2)
    assert ix == pytest.approx(disc.mass(rho) * (3 * 0.1**2 + 0.01**2) / 12)
    assert cfg.gravity.vector == pytest.approx((0.0, -9.81))


BAD = [
    # (edit path, value, key path that the message must name, words that must appear)
    ("rotor.shaft.diameter", -0.015, "rotor.shaft.diameter", "> 0"),
    ("rotor.shaft.length", 0.0, "rotor.shaft.length", "> 0"),
    ("material.poisson_ratio", 0.5, "material.poisson_ratio", "< 0.5"),
    ("material.youngs_modulus", "steel", "material.youngs_modulus", "number"),
    ("material.density", float("nan"), "material.density", "finite"),
    ("material.density", float("inf"), "material.density", "finite"),
    ("rotor.shaft.flexible_modes", 5.5, "rotor.shaft.flexible_modes", "integer"),
    ("rotor.shaft.basis", "chebyshev", "rotor.shaft.basis", "one of"),
    ("rotor.bearing_positions", [0.01, 0.65], "rotor.bearing_positions[1]", "on the shaft"),
    ("rotor.bearing_positions", [0.01], "rotor.bearing_positions", "2 items"),
    ("rotor.bearing_positions", [0.59, 0.01], "rotor.bearing_positions", "increasing"),
    ("rotor.discs.0.position", 0.61, "rotor.discs[0].position", "on the shaft"),
    ("rotor.discs.0.bore_diameter", 0.25, "rotor.discs[0].bore_diameter", "< diameter"),
    ("rotor.imbalances.0.mass", -0.05, "rotor.imbalances[0].mass", "≥ 0"),
    ("rotor.imbalance_model", "approx", "rotor.imbalance_model", "exact"),
    ("bearing.ball_diameter", 0.0062, "bearing.ball_diameter", "does not fit between the races"),
    ("bearing.ball_count", 14, "bearing.ball_count", "does not fit around the pitch circle"),
    ("bearing.ball_count", 2, "bearing.ball_count", "≥ 3"),
    ("bearing.inner_groove_radius", 0.002, "bearing.inner_groove_radius", "ball radius"),
    ("bearing.cage.pocket_clearance", 0.0, "bearing.cage.pocket_clearance", "> 0"),
    ("bearing.cage.pocket_shape", "conical", "bearing.cage.pocket_shape", "spherical"),
    ("contact.damping_model", "always", "contact.damping_model", "in_contact"),
    ("contact.friction.c", -1.0, "contact.friction.c", "> 0"),
    ("damage.bearing", 3, "damage.bearing", "≤ 2"),
    ("damage.bearing", 0, "damage.bearing", "numbered 1 and 2"),
    ("damage.enabled", "yes", "damage.enabled", "true or false"),
    ("damage.depth", 0.004, "damage.depth", "ball radius"),
    ("outer_ring.orders", [2, 2, 3], "outer_ring.orders", "distinct"),
    ("outer_ring.orders", [1, 2], "outer_ring.orders[0]", "≥ 2"),
    ("outer_ring.mean_radius", 0.0160, "outer_ring.mean_radius", "outer race"),
    ("outer_ring.thickness", 0.004, "outer_ring.mean_radius", "outer race"),
    ("gravity.direction", [0.0, -2.0], "gravity.direction", "unit vector"),
    ("outer_ring.variant", "floppy", "outer_ring.variant", "inextensional"),
    ("scenario.start", "hot", "scenario.start", "paper"),
    ("simulation.accelerometer_rate", 3000.0, "simulation.oversampling", "h ≤ 20 µs"),
    ("simulation.jacobian_every", 0, "simulation.jacobian_every", "≥ 1"),
    ("simulation.sensor_angles_deg", [], "simulation.sensor_angles_deg", "at least one"),
    ("rotor.discs", {"position": 0.3}, "rotor.discs", "list"),
    ("bearing.ball_model", "massless", "bearing.ball_model", "quasi_static"),
    ("rotor.shaft.modal_damping", 1.5, "rotor.shaft.modal_damping", "< 1 when modal_damping_reading is ratio"),
    ("rotor.shaft.modal_damping_reading", "rayleigh", "rotor.shaft.modal_damping_reading", "mass_normalised"),
    ("damage.formulation", "flow", "damage.formulation", "velocity_source"),
    ("simulation.internals_decimation", 0, "simulation.internals_decimation", "≥ 1"),
    ("simulation.contact_normal_damping", "medium", "simulation.contact_normal_damping", "weak"),
    ("simulation.impact_substeps", 0, "simulation.impact_substeps", "≥ 1"),
    ("simulation.impact_substeps", 65, "simulation.impact_substeps", "≤ 64"),
    ("simulation.impact_margin", -1e-4, "simulation.impact_margin", "≥ 0"),
    ("contact.friction_normal", "signed", "contact.friction_normal", "clipped"),
    ("damage.source_width", 0.0, "damage.source_width", "> 0"),
    ("damage.source_width", 0.2, "damage.source_width", "≤ 0.05"),
]


@pytest.mark.parametrize(("path", "value", "key", "words"), BAD, ids=[f"{b[0]}={b[1]!r}" for b in BAD])
def test_bad_value_is_rejected_naming_the_key(config_dict, path, value, key, words):
    with pytest.raises(ConfigError) as err:
        make_config(config_dict, **{path: value})
    assert err.value.path == key
    message = str(err.value)
    assert message.startswith(f"{key} = ")
    assert words in message


def test_quasi_static_bearing_rules(config_dict):
    config_dict["bearing"]["ball_model"] = "quasi_static"
    with pytest.raises(ConfigError, match=r"simulation\.integrator = 'rosenbrock_w2': needs bearing\.ball_model"):
        config_from_dict(config_dict)
    config_dict["simulation"]["integrator"] = "linearly_implicit_euler"
    config_dict["damage"]["location"] = "ball"
    with pytest.raises(ConfigError, match=r"damage\.location = 'ball': must be inner_race or outer_race"):
        config_from_dict(config_dict)
    config_dict["damage"]["location"] = "inner_race"
    config_dict["simulation"]["oversampling"] = 1
    with pytest.raises(ConfigError, match=r"simulation\.oversampling = 1: must be ≥ 2"):
        config_from_dict(config_dict)
    config_dict["simulation"]["oversampling"] = 2   # 9.8 µs: fine without ball dynamics
    config_dict["simulation"]["accelerometer_rate"] = 12000.0   # 41.7 µs: not
    with pytest.raises(ConfigError, match=r"h ≤ 25 µs"):
        config_from_dict(config_dict)


def test_impact_substeps_need_the_second_order_step_and_geometric_contacts(config_dict):
    for edits in ({"simulation.integrator": "linearly_implicit_euler"}, {"contact.causality": "integrated"}):
        with pytest.raises(ConfigError) as err:
            make_config(config_dict, **{"simulation.impact_substeps": 4, **edits})
        assert err.value.path == "simulation.impact_substeps"
        assert "rosenbrock_w2" in str(err.value) and "geometric" in str(err.value)
    make_config(config_dict, **{"simulation.impact_substeps": 4})


def test_eq26_friction_needs_the_dynamic_balls(config_dict):
    """contact.friction_normal paper acts on each ball's contact friction: massless balls on a
    kinematic cage have none to change (docs/model.md §3.4)."""
    config_dict["contact"]["friction_normal"] = "paper"
    config_from_dict(config_dict)
    config_dict["bearing"]["ball_model"] = "quasi_static"
    config_dict["simulation"]["integrator"] = "linearly_implicit_euler"
    with pytest.raises(ConfigError, match=r"contact\.friction_normal = 'paper': needs bearing\.ball_model dynamic"):
        config_from_dict(config_dict)


def test_velocity_source_damage_rules(config_dict):
    """The paper's damage formulation is an inner-race contact's source on dynamic balls."""
    config_dict["damage"]["formulation"] = "velocity_source"
    config_dict["damage"]["location"] = "outer_race"
    with pytest.raises(ConfigError, match=r"damage\.formulation = 'velocity_source': .* needs location inner_race"):
        config_from_dict(config_dict)
    config_dict["damage"]["location"] = "inner_race"
    config_dict["bearing"]["ball_model"] = "quasi_static"
    config_dict["simulation"]["integrator"] = "linearly_implicit_euler"
    with pytest.raises(ConfigError, match=r"damage\.formulation = 'velocity_source': needs bearing\.ball_model"):
        config_from_dict(config_dict)


def test_every_scenario_file_loads():
    """Every committed scenario (config/ and the study's config/study/) passes validation."""
    assert len(SCENARIO_FILES) >= 4
    for f in SCENARIO_FILES:
        load_config(f)


def test_a_config_s_plain_data_is_dataclasses_asdict_and_reads_back_as_itself():
    """``config_to_dict`` (``plain_data``, made without ``asdict``'s deep copies) gives what
    ``dataclasses.asdict`` gives — the same mapping, the same types down to tuples, so the same
    run ids — for every committed scenario, and reads back as the same config."""
    for f in SCENARIO_FILES:
        cfg = load_config(f)
        plain, asdict = config_to_dict(cfg, sources=False), dc.asdict(cfg)
        assert plain == asdict and repr(plain) == repr(asdict), f.name
        assert config_from_dict(config_to_dict(cfg)) == cfg, f.name


def test_a_scenario_is_its_base_with_its_own_keys_merged_over_it_and_bases_chain(tmp_path):
    """README, Configuration: ``base:`` relative to the file's folder, chained; a section merges
    key by key, a list replaces the base's whole; validated once, after the merge."""
    (tmp_path / "sub").mkdir()
    mid = tmp_path / "sub" / "mid.yaml"
    mid.write_text(f"base: {os.path.relpath(PAPER_YAML, mid.parent)}\n"
                   "rotor: {shaft: {modal_damping: 0.05}}\ngravity: {direction: [1.0, 0.0]}\n")
    top = tmp_path / "top.yaml"
    top.write_text("base: sub/mid.yaml\ncontact: {preload: 5.0}\n")
    paper, cfg = load_config(PAPER_YAML), load_config(top)
    assert cfg.rotor.shaft.modal_damping == 0.05 and cfg.contact.preload == 5.0
    assert cfg.gravity.direction == (1.0, 0.0)
    shaft = dc.replace(paper.rotor.shaft, modal_damping=0.05)
    assert cfg == dc.replace(paper, rotor=dc.replace(paper.rotor, shaft=shaft),
                             contact=dc.replace(paper.contact, preload=5.0),
                             gravity=dc.replace(paper.gravity, direction=(1.0, 0.0)))
    assert "base" not in read_scenario(top) and read_scenario(top)["material"] == read_yaml(PAPER_YAML)["material"]
    # a merged value is validated as any other, named by its key
    top.write_text("base: sub/mid.yaml\ncontact: {preload: -5.0}\n")
    with pytest.raises(ConfigError, match=r"^contact\.preload = -5\.0: must be"):
        load_config(top)


@pytest.mark.parametrize("case, words", [
    ("cycle", "the bases make a cycle: {a} → {b} → {a}"),
    ("self", "the bases make a cycle: {a} → {a}"),
    ("missing", "{folder}/nowhere.yaml cannot be read (No such file or directory)"),
    ("number", "must be the path of a scenario file"),
    ("list", "is not a scenario (a mapping of sections)"),
])
def test_a_bad_base_is_one_error_naming_the_file_that_says_it(tmp_path, case, words):
    a, b = tmp_path / "a.yaml", tmp_path / "b.yaml"
    b.write_text("base: a.yaml\n" if case == "cycle" else "- 1\n- 2\n")
    a.write_text({"cycle": "base: b.yaml\n", "self": "base: a.yaml\n", "missing": "base: nowhere.yaml\n",
                  "number": "base: 3\n", "list": "base: b.yaml\n"}[case] + "contact: {preload: 5.0}\n")
    with pytest.raises(ConfigError) as err:
        load_config(a)
    message = str(err.value)
    said_by = b.resolve() if case == "cycle" else a   # the file whose base closes the cycle
    assert message.startswith(f"base (in {said_by})")
    assert words.format(a=a.resolve(), b=b.resolve(), folder=tmp_path.resolve()) in message
    assert "\n" not in message


def _repeated(own: dict, base: dict, path: str = "") -> list[str]:
    """The keys of ``own`` (``base:`` aside) whose value is the one ``base`` has."""
    return [p for k, v in own.items() if k != "base" for p in (
        _repeated(v, base[k], f"{path}{k}.") if isinstance(v, dict) else
        ([f"{path}{k}"] if base.get(k) == v else []))]


def test_every_study_file_is_a_base_and_what_it_changes():
    """The study variants (config/study/) name a base, and every file that names one (the
    study's and the presets that are another preset but …) states only what it changes: no
    file repeats a key with its base's value."""
    for f in SCENARIO_FILES:
        own = read_yaml(f)
        if f.parent.name == "study":
            assert isinstance(own.get("base"), str), f.name
        if "base" in own:
            repeated = _repeated(own, read_scenario((f.parent / own["base"]).resolve()))
            assert not repeated, (f.name, repeated)


def test_stationary_ring_cannot_spin(config_dict):
    config_dict["outer_ring"]["variant"] = "stationary"
    config_dict["outer_ring"]["angular_velocity"] = 10.0
    with pytest.raises(ConfigError, match=r"outer_ring\.angular_velocity = 10\.0: must be 0 for the stationary"):
        config_from_dict(config_dict)


def test_unknown_key_rejected(config_dict):
    config_dict["rotor"]["shaft"]["colour"] = "blue"
    with pytest.raises(ConfigError, match=r"rotor\.shaft\.colour = 'blue': unknown key; allowed keys: diameter"):
        config_from_dict(config_dict)


def test_missing_key_rejected_no_default(config_dict):
    del config_dict["contact"]["stiffness_outer"]
    with pytest.raises(ConfigError, match=r"contact\.stiffness_outer = <missing>: required key"):
        config_from_dict(config_dict)


def test_missing_section_and_wrong_document():
    with pytest.raises(ConfigError, match="<top level>"):
        config_from_dict([1, 2])


def test_yaml_exponent_floats_are_numbers(tmp_path):
    text = PAPER_YAML.read_text().replace("210.0e9", "2.1e11")
    p = tmp_path / "c.yaml"
    p.write_text(text)
    assert load_config(p).material.youngs_modulus == 2.1e11


def test_error_value_is_shown_and_values_are_not_clamped(config_dict):
    with pytest.raises(ConfigError) as err:
        make_config(config_dict, **{"rotor.shaft.modal_damping": 1.5})
    assert "1.5" in str(err.value) and "< 1" in str(err.value)


@pytest.mark.parametrize("content", ["rotor: [1, 2", "material: {youngs_modulus: 1}\n"])
def test_cli_bad_config_exit_2_one_line(tmp_path, content):
    p = tmp_path / "bad.yaml"
    p.write_text(content)
    proc = subprocess.run([sys.executable, "-m", "rotor_rig", "modes", "--config", str(p)],
                          capture_output=True, text=True, cwd=REPO, timeout=120)
    assert proc.returncode == 2
    assert proc.stdout == ""
    assert len(proc.stderr.strip().splitlines()) == 1
    assert "Traceback" not in proc.stderr
    assert "config error" in proc.stderr


def test_set_items_are_dotted_edits_with_yaml_values():
    """``--set KEY=VALUE`` of the benchmarks: each value read as YAML (numbers, lists, booleans,
    words), an item without ``=`` refused naming it."""
    from rotor_rig.config import parse_changes

    assert parse_changes(["simulation.oversampling=5", "contact.damping=1e-3", "housing.enabled=true",
                          "background.broadband_band=[200, 30000]", "simulation.integrator=rosenbrock_w2"]) == {
        "simulation.oversampling": 5, "contact.damping": 1e-3, "housing.enabled": True,
        "background.broadband_band": [200, 30000], "simulation.integrator": "rosenbrock_w2"}
    with pytest.raises(ConfigError, match="must be KEY=VALUE"):
        parse_changes(["simulation.oversampling"])
