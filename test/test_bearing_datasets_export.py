"""``export.format: bearing_datasets`` (docs/datasets.md §8): a real ``rotor-rig sweep`` and a
run-to-failure series written in the common bearing-data layout, read back through the
``bearing-datasets`` package (``Dataset(folder)``, its ``schema.validate``), the standard columns
and the samples matched against the rig's labels and its HDF5 export of the same run, and the
same command again adding nothing."""

from __future__ import annotations

import json
import math
import subprocess
import sys
import uuid
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
import yaml
from helpers import REPO, TAG_VARIABLE

from rotor_rig.config import ConfigError
from rotor_rig.jobs import bearing_datasets_export as bdx
from rotor_rig.jobs.dataset_export import read_run
from rotor_rig.jobs.dataset_run import execute_run
from rotor_rig.jobs.sweep_plan import plan_sweep
from rotor_rig.model.faults import FAULT_TYPES

bd = pytest.importorskip("bearing_datasets")   # a test dependency (requirements.txt): it reads the layout back
from bearing_datasets import schema  # noqa: E402

ROTOR_RIG = str(Path(sys.executable).with_name("rotor-rig"))
FAST = str(REPO / "config" / "fast.yaml")
EXPORT = {"format": "bearing_datasets"}
GRID = {"base": FAST, "settle": 0.02, "duration": 0.1, "export": EXPORT,
        "grid": {"fault": ["healthy", "inner_race", "outer_race"], "speed_rpm": [1800], "radial_load": [30.0]}}
SERIES = {"base": FAST, "settle": 0.02, "duration": 0.05, "export": EXPORT,
          "set": {"damage.location": "inner_race", "damage.depth": 0.1e-3, "damage.growth.law": "exponential",
                  "damage.growth.onset": 300.0, "damage.growth.initial_width": 0.2e-3, "damage.growth.rate": 1e-3},
          "series": {"interval": 900.0, "life": 1800.0, "failure_width": 2e-3, "seed": 3,
                     "schedule": [{"time": 0.0, "speed_rpm": 1800, "radial_load": 30.0}]}}


@pytest.fixture(autouse=True)
def own_processes_tag(monkeypatch):
    monkeypatch.setenv(TAG_VARIABLE, uuid.uuid4().hex)


def sweep(doc: dict, folder: Path, out: Path) -> dict:
    path = folder / "sweep.yaml"
    path.write_text(yaml.safe_dump(doc))
    proc = subprocess.run([ROTOR_RIG, "sweep", str(path), "--out", str(out), "--no-progress", "--num-cpus", "1"],
                          capture_output=True, text=True, timeout=500)
    assert proc.returncode == 0, proc.stderr[-3000:]
    return json.loads(proc.stdout.strip().splitlines()[-1])


def opened(out: Path) -> tuple:
    """The folder through the package: the Dataset, its metadata, validated with the manifest's
    column descriptions (the notes a build passes)."""
    ds = bd.Dataset(out)
    meta = ds.metadata()
    schema.validate(meta, ds.manifest["columns"])
    return ds, meta


def stamps(out: Path) -> dict[str, int]:
    """Modification times of the layout's files and parts (the rig's index is rewritten by every
    command, its content the same: docs/datasets.md §1)."""
    return {str(p.relative_to(out)): p.stat().st_mtime_ns for p in out.rglob("*") if p.is_file()
            and not p.name.startswith(".") and not p.name.startswith("index.")}


@pytest.mark.timeout(900)
def test_a_sweep_in_the_layout_opens_validates_matches_the_labels_and_resumes_adding_nothing(tmp_path):
    out = tmp_path / "out"
    summary = sweep(GRID, tmp_path, out)
    assert summary["done"] == 3 and summary["complete"] and [Path(p).name for p in summary["layout"]] == \
        ["metadata.parquet", "manifest.json"]
    plan = plan_sweep(GRID, tmp_path)
    ds, meta = opened(out)
    assert ds.name == "out" and ds.manifest["n_recordings"] == 3 and ds.manifest["n_signals"] == len(meta)
    assert ds.manifest["schema_version"] == schema.SCHEMA_VERSION
    assert sorted(p.name for p in ds.signal_files()) == sorted(Path(s.file_name).name for s in plan.runs)
    index = pd.read_parquet(out / "index.parquet")
    assert sorted(index["file"]) == sorted(s.file_name for s in plan.runs)   # the parts are the sweep's run files

    for spec in plan.runs:
        rows = meta[meta["recording_id"] == spec.stem]
        streams = read_run(out / spec.file_name)[1]
        assert len(rows) == sum(len(s["channels"]) for s in streams.values()) == 22   # 8 acc, tach, 7 speed, 6 disp
        lab = spec.labels
        first = rows.iloc[0]
        want = {"healthy": "normal", "inner_race": "inner", "outer_race": "outer"}[lab["fault"]]
        assert set(rows["fault_type"]) == {want} and set(rows["native_label"]) == {lab["fault"]}
        assert set(rows["fault_location"]) == {"none" if want == "normal" else "test_bearing"}
        assert set(rows["fault_origin"]) == {"none" if want == "normal" else "artificial"}
        assert first["speed_rpm"] == lab["speed_rpm"] and first["load"] == lab["radial_load"] == first["radial_load"]
        assert first["load_unit"] == "N" and first["speed_profile"] == "constant" and first["bearing_model"] == "6202"
        assert first["config_hash"] == spec.run_id and first["seed"] == lab["seed"]
        size = 0.0 if want == "normal" else lab["fault_width"] * 1e3
        assert first["fault_size_mm"] == pytest.approx(size) and first["fault_width"] == pytest.approx(size / 1e3)
        assert first["fault_severity_level"] == (0 if want == "normal" else 1)
        D, d, Z = spec.cfg.bearing.pitch_diameter, spec.cfg.bearing.ball_diameter, spec.cfg.bearing.ball_count
        assert first["bpfi"] == pytest.approx(Z / 2 * (1 + d / D)) and first["ftf"] == pytest.approx((1 - d / D) / 2)
        assert first["bsf"] == pytest.approx(D / (2 * d) * (1 - (d / D) ** 2))
        acc = rows[rows["stream"] == "accelerometer"]
        assert set(acc["quantity"]) == {"acceleration"} and set(acc["unit"]) == {"m/s^2"}
        assert set(acc["fs"]) == {25600.0} and set(acc["n_samples"]) == {round(0.1 * 25600)}
        bearing1 = acc["channel"].str.startswith(f"bearing{lab['bearing']}_")
        assert set(acc[bearing1]["sensor_location"]) == {"test_bearing"}
        assert set(acc[~bearing1]["sensor_location"]) == {"support_bearing"}
        assert list(acc[bearing1]["sensor_at_fault"]) == [want != "normal"] * int(bearing1.sum())
        assert not acc[~bearing1]["sensor_at_fault"].any()
        speed = rows[rows["channel"] == "rotor_speed"].iloc[0]
        assert (speed["quantity"], speed["unit"], speed["rig_unit"]) == ("speed", "rpm", "rad/s")
        # the samples: the package's reader gives the rig's streams (a speed in rpm)
        x = ds.signal(f"{spec.stem}/bearing1_0deg_radial")
        assert np.array_equal(x, streams["accelerometer"]["data"][:, 0]) and np.isfinite(x).all() and x.std() > 0
        rpm = ds.signal(f"{spec.stem}/rotor_speed")
        assert np.allclose(rpm, lab["speed_rpm"], rtol=2e-3)

    # the same run exported as HDF5 (the same config and seed: the same simulation) holds the same samples
    h5 = plan_sweep({**GRID, "export": {"format": "hdf5"}}, tmp_path).runs[1]
    _, streams = read_run(tmp_path / execute_run(h5, tmp_path)["file"])
    stem = plan.runs[1].stem
    for j, channel in enumerate(streams["accelerometer"]["channels"]):
        assert np.array_equal(ds.signal(f"{stem}/{channel}"), streams["accelerometer"]["data"][:, j]), channel
    assert np.allclose(ds.signal(f"{stem}/rotor_speed"), streams["speed"]["data"][:, 1] * 60 / (2 * math.pi))
    assert np.array_equal(ds.signal(f"{stem}/tachometer"), streams["tachometer"]["data"])

    # the same command again: nothing made, nothing rewritten, nothing twice
    before, table = stamps(out), meta
    again = sweep(GRID, tmp_path, out)
    assert again["skipped"] == 3 and again["done"] == 0 and again["complete"]
    assert stamps(out) == before and len(before) == 2 + 3
    pd.testing.assert_frame_equal(pd.read_parquet(out / "index.parquet"), index)
    _, meta2 = opened(out)
    pd.testing.assert_frame_equal(meta2, table)
    assert not meta2["signal_id"].duplicated().any()


@pytest.mark.timeout(900)
def test_a_series_in_the_layout_carries_its_run_time_and_remaining_life(tmp_path):
    out = tmp_path / "series"
    assert sweep(SERIES, tmp_path, out)["done"] == 3
    _, meta = opened(out)
    plan = plan_sweep(SERIES, tmp_path)
    series_id = plan.runs[0].labels["series_id"]
    runs = meta.drop_duplicates("recording_id").sort_values("time_s")
    assert list(runs["time_s"]) == [0.0, 900.0, 1800.0] == list(runs["running_time"])
    t_fail = 300.0 + math.log(10.0) / 1e-3   # 0.2 mm → 2 mm at 1e-3 /s from 300 s
    assert np.allclose(runs["rul_s"], t_fail - runs["time_s"]) and np.allclose(runs["rul"], runs["rul_s"])
    assert set(meta["run_id"]) == {series_id} == set(meta["series_id"])
    assert set(meta["bearing_id"]) == {f"series-{series_id}"}
    assert list(runs["fault_type"]) == ["normal", "inner", "inner"]   # healthy before the onset
    assert list(runs["fault_origin"]) == ["none", "artificial", "artificial"]
    assert list(runs["fault_severity_level"]) == [0, 1, 2]   # the width grows
    assert np.allclose(runs["fault_size_mm"].iloc[1:], 0.2 * np.exp(1e-3 * (np.array([900.0, 1800.0]) - 300.0)))
    assert set(meta["growth_law"]) == {"exponential"} and set(meta["snapshot"]) == {0, 1, 2}


def test_every_fault_type_has_a_layout_fault_type_and_a_location_per_part():
    assert set(bdx.FAULT_TYPE) == {"healthy", *FAULT_TYPES}
    assert set(p for v in bdx.FAULT_TYPE.values() for p in v.split("+")) <= set(schema.FAULT_TYPES)
    assert bdx.channel_labels("speed", "cage2_speed", "rad/s", 1, "housing")["sensor_location"] == "support_bearing"
    lab = bdx.channel_labels("accelerometer", "bearing2_90deg_tangential", "m/s^2", 2, "housing")
    assert (lab["axis"], lab["sensor_location"], lab["sensor_mounting"]) == ("tangential", "test_bearing", "pedestal")
    assert bdx.channel_labels("displacement", "disc_y", "m", 1, "outer_ring")["axis"] == "y"
    for stream in ("accelerometer", "speed", "displacement", "tachometer"):   # units and locations in the vocabulary
        for unit in bdx.UNITS:
            lab = bdx.channel_labels(stream, "x", unit, 1, "outer_ring")
            assert lab["unit"] in schema.allowed_units(lab["quantity"]) or lab["quantity"] == "tachometer"
            assert lab["sensor_location"] in schema.LOCATIONS and lab["sensor_mounting"] in \
                schema.VOCABULARIES["sensor_mounting"]


def test_a_folder_of_a_series_and_other_runs_leaves_the_series_columns_out_and_says_so(tmp_path):
    """The layout fills a column for every row or leaves it out: a series' run_id, time_s, rul_s
    beside a run of no series go; an unreadable part is left out and named."""
    grid = plan_sweep({**GRID, "duration": 0.02, "grid": {"fault": ["outer_race"], "speed_rpm": [1800]}}, tmp_path)
    series = plan_sweep({**SERIES, "duration": 0.02}, tmp_path)
    (tmp_path / "mixed").mkdir()
    for spec in (grid.runs[0], series.runs[1]):
        execute_run(spec, tmp_path / "mixed")
    (tmp_path / "mixed" / "signals" / "part-broken.parquet").write_bytes(b"PAR1 not a parquet file")
    paths, skipped = bdx.write_layout(tmp_path / "mixed")
    assert skipped == ["part-broken.parquet"] and [p.name for p in paths] == list(bdx.LAYOUT_FILES)
    (tmp_path / "mixed" / "signals" / "part-broken.parquet").unlink()
    ds, meta = opened(tmp_path / "mixed")
    assert not {"run_id", "time_s", "rul_s", "snapshot", "series_id"} & set(meta.columns)
    assert "run_id" in ds.manifest["notes"]["columns_left_out"]
    assert sorted(meta["fault_type"].unique()) == ["inner", "outer"]


def test_a_bad_format_names_the_formats_and_a_signals_file_is_one_line(tmp_path):
    with pytest.raises(ConfigError, match="must be one of hdf5, mat, bearing_datasets"):
        plan_sweep({**GRID, "export": {"format": "parquet"}}, tmp_path)
    out = tmp_path / "out"
    out.mkdir()
    (out / "signals").write_text("not a folder")
    path = tmp_path / "sweep.yaml"
    path.write_text(yaml.safe_dump(GRID))
    proc = subprocess.run([ROTOR_RIG, "sweep", str(path), "--out", str(out), "--no-progress"],
                          capture_output=True, text=True, timeout=120)
    assert proc.returncode == 2 and "Traceback" not in proc.stderr, proc.stderr[-3000:]
    assert proc.stderr.strip().splitlines() == [f"rotor-rig: error: --out {out}: signals is not a folder (a file or a "
                                                "link); the bearing_datasets export keeps its runs there: move it "
                                                "away"]


def test_fault_sizes_are_the_millimetres_a_scenario_states():
    """``fault_size_mm`` is compared as a catalogue's users compare it (``== 0.18``): CWRU's
    0.007, 0.014, 0.021 in and 1 mm come out as those decimals, not as their binary products
    with 1e3; a grown width keeps its nine decimals."""
    assert [bdx.millimetres(w) for w in (0.18e-3, 0.36e-3, 0.53e-3, 1.0e-3)] == [0.18, 0.36, 0.53, 1.0]
    assert 0.18e-3 * 1e3 != 0.18   # what the row held before
    grown = 0.2e-3 * math.exp(0.6)
    assert bdx.millimetres(grown) == pytest.approx(grown * 1e3, abs=1e-9)

