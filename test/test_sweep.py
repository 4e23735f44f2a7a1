"""``rotor-rig sweep``: sweep files validated before anything runs, run ids and file names,
the run files (HDF5, .mat, resampled) and the index, and the sweep across processes — Ray
tasks, a second command skipping every finished run, SIGINT/SIGTERM ending it cleanly with
no partial file and no process left (docs/datasets.md)."""

from __future__ import annotations

import json
import math
import os
import shutil
import signal
import socket
import subprocess
import sys
import threading
import time
import uuid
from pathlib import Path

import h5py
import numpy as np
import pandas as pd
import pytest
import yaml
from helpers import REPO, TAG_VARIABLE, tagged_processes

from rotor_rig.config import read_scenario
from rotor_rig.jobs.dataset_export import metadata, read_run
from rotor_rig.jobs.dataset_run import execute_run
from rotor_rig.jobs.sweep_plan import load_sweep, plan_sweep

FAST = str(REPO / "config" / "fast.yaml")
TINY = {"base": FAST, "settle": 0.02, "duration": 0.05,
        "grid": {"fault": ["healthy", "inner_race"], "speed_rpm": [1800], "radial_load": [0.0, 30.0]}}


def write(tmp_path: Path, doc: dict, name: str = "sweep.yaml") -> Path:
    p = tmp_path / name
    p.write_text(yaml.safe_dump(doc))
    return p


def sweep_cmd(sweep: Path, out: Path, *extra: str) -> list[str]:
    return [sys.executable, "-m", "rotor_rig", "sweep", str(sweep), "--out", str(out), "--no-progress", *extra]


@pytest.fixture(autouse=True)
def own_processes_tag(monkeypatch):
    """A tag in this test's environment: what it starts is told apart from another suite's sweep."""
    monkeypatch.setenv(TAG_VARIABLE, uuid.uuid4().hex)


def ray_processes(timeout: float = 30.0) -> list[str]:
    """This test's processes still alive (Ray's, the guard's, a driver's) after waiting up to
    ``timeout`` s for them to end."""
    deadline = time.monotonic() + timeout
    while (left := tagged_processes(os.environ[TAG_VARIABLE])) and time.monotonic() < deadline:
        time.sleep(0.2)
    return list(left.values())


def await_task(proc: subprocess.Popen, timeout: float = 200.0) -> None:
    """Wait (polling) until one of this test's Ray tasks runs."""
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline and proc.poll() is None and not any(
            "ray::_task" in cmd for cmd in tagged_processes(os.environ[TAG_VARIABLE]).values()):
        time.sleep(0.2)
    assert proc.poll() is None, proc.communicate()[1][-3000:]


@pytest.mark.parametrize("edit, words", [
    ({"colour": 1}, "colour = 1: unknown key"),
    ({"grid": {}}, "grid = {}: must be a non-empty mapping"),
    ({"grid": {"fault": []}}, "grid.fault = []: must be a non-empty list"),
    ({"grid": {"speed_rpm": [-5]}}, "grid.speed_rpm = -5: must be ≥ 1.0"),
    ({"grid": {"fault": ["rust"]}}, "grid.fault = 'rust': must be one of healthy"),
    ({"grid": {"fault": ["ball"]}}, "grid.fault = 'ball': a ball defect needs bearing.ball_model dynamic"),
    ({"grid": {"wind": [1]}}, "grid.wind = [1]: unknown axis"),
    ({"grid": {"fault_width": [0.02]}}, "grid.fault_width = 0.02: must be ≥ 1e-06 and ≤ 0.005"),
    ({"grid": {"radial_load": [1e6]}}, "grid.radial_load = 1000000.0: must be ≥ 0.0 and ≤ 10000.0"),
    ({"set": {"contact.preload": -1}}, "set.contact.preload = -1: must be ≥ 0"),
    ({"export": {"sample_rate": 44100}}, "export.sample_rate = 44100: must be one of native"),
    ({"duration": 0}, "duration = 0: must be ≥ 0.001"),
])
def test_bad_sweep_files_are_rejected_before_anything_runs(tmp_path, edit, words):
    doc = {**TINY, **edit}
    out = tmp_path / "out"
    proc = subprocess.run(sweep_cmd(write(tmp_path, doc), out), capture_output=True, text=True, timeout=120)
    assert proc.returncode == 2, proc.stderr
    assert words in proc.stderr, proc.stderr
    assert len(proc.stderr.strip().splitlines()) == 1 and "Traceback" not in proc.stderr
    assert not out.exists()


def test_an_unwritable_out_is_rejected(tmp_path):
    blocker = tmp_path / "file"
    blocker.write_text("")
    proc = subprocess.run(sweep_cmd(write(tmp_path, TINY), blocker / "sub"), capture_output=True, text=True,
                          timeout=120)
    assert proc.returncode == 2 and "--out" in proc.stderr and "cannot write there" in proc.stderr
    assert len(proc.stderr.strip().splitlines()) == 1


def test_run_ids_are_the_config_and_names_carry_the_condition(tmp_path):
    """Same file → same ids; a changed value → a new id; a grid listing a point twice runs it once."""
    a = load_sweep(write(tmp_path, TINY))
    b = load_sweep(write(tmp_path, TINY, "again.yaml"))
    assert [r.run_id for r in a.runs] == [r.run_id for r in b.runs] and len(a.runs) == 4
    c = plan_sweep({**TINY, "grid": {**TINY["grid"], "seed": [7]}}, tmp_path)
    assert not {r.run_id for r in a.runs} & {r.run_id for r in c.runs}
    d = plan_sweep({**TINY, "runs": [{"fault": "healthy", "speed_rpm": 1800, "radial_load": 0.0}]}, tmp_path)
    assert len(d.runs) == 4
    # a healthy run has no defect size: a grid over sizes runs it once per condition
    e = plan_sweep({**TINY, "grid": {**TINY["grid"], "fault_width": [0.18e-3, 0.53e-3, 1e-3]}}, tmp_path)
    assert sorted(r.labels["fault"] for r in e.runs) == ["healthy"] * 2 + ["inner_race"] * 6
    names = sorted(r.file_name for r in a.runs)
    assert names[0].startswith("H_N1800_F0000_M0.0_S1_") and names[-1].startswith("IR-w3000-d250_N1800_F0030_")


def test_the_background_axis_scales_the_bases_background_and_is_recorded(tmp_path):
    """background_scale: 0 silences the base's background, 2 doubles every level (its shape
    kept); the file name and the metadata say so, with the background's RMS at the run's speed."""
    base = tmp_path / "loud.yaml"
    cfg = read_scenario(FAST)
    cfg["background"].update(shaft_harmonics=[0.3, 0.1], shaft_harmonic_phases_deg=[0.0, 0.0],
                             electrical_amplitude=0.05, broadband_rms=0.4)
    base.write_text(yaml.safe_dump(cfg))
    doc = {**TINY, "base": str(base), "grid": {"fault": ["healthy"], "speed_rpm": [1800],
                                                "background_scale": [0.0, 1.0, 2.0]}}
    runs = {r.labels["background_scale"]: r for r in plan_sweep(doc, tmp_path).runs}
    assert not runs[0.0].cfg.background.enabled
    assert runs[2.0].cfg.background.shaft_harmonics == (0.6, 0.2)
    assert runs[2.0].cfg.background.broadband_rms == 0.8 and runs[2.0].cfg.background.electrical_amplitude == 0.1
    assert runs[1.0].cfg.background == load_sweep(write(tmp_path, {**doc, "grid": {
        "fault": ["healthy"], "speed_rpm": [1800]}})).runs[0].cfg.background
    assert "_B2_" in runs[2.0].file_name and "_B0_" in runs[0.0].file_name and "_B" not in runs[1.0].file_name
    r = 0.5   # 1800 of 3600 rpm
    meta = metadata(runs[2.0], 25600.0)
    assert meta["background_scale"] == 2.0 and meta["sensor_noise_rms"] == 0.02
    assert meta["accelerometer_location"] == "outer_ring"
    assert meta["background_rms"] == pytest.approx(math.sqrt((0.6 * r * r) ** 2 + (0.2 * r * r) ** 2 + 0.1 ** 2
                                                             + (0.8 * r) ** 2))
    assert metadata(runs[0.0], 25600.0)["background_rms"] == 0.0


def test_run_files_hold_the_streams_and_metadata(tmp_path):
    """HDF5 and .mat carry the same data; resampled to 12 kHz the accelerometer has 12 000
    samples per second; the metadata name the fault, the condition and the defect orders."""
    doc = {**TINY, "grid": {"fault": ["inner_race"], "speed_rpm": [1800], "radial_load": [30.0]}}
    spec = load_sweep(write(tmp_path, doc)).runs[0]
    row = execute_run(spec, tmp_path)
    meta, streams = read_run(tmp_path / row["file"])
    assert row["label"] == meta["fault"] == "inner_race" and meta["run_id"] == spec.run_id
    assert meta["BPFI_per_shaft_hz"] == pytest.approx(4.9412, abs=1e-4) and meta["radial_load"] == 30.0
    acc = streams["accelerometer"]
    assert acc["rate"] == 25600.0 and acc["data"].shape == (round(0.05 * 25600), 8)
    assert streams["tachometer"]["data"].shape == (acc["data"].shape[0],)
    assert np.isfinite(acc["data"]).all() and set(np.unique(streams["tachometer"]["data"])) <= {0.0, 5.0}
    with h5py.File(tmp_path / row["file"]) as f:
        assert str(f["accelerometer"].attrs["channels"][0]) == "bearing1_0deg_radial"
        assert "damage:" in f.attrs["config_yaml"]
    mat = plan_sweep({**doc, "export": {"format": "mat", "sample_rate": 12000}}, tmp_path).runs[0]
    row_m = execute_run(mat, tmp_path)
    meta_m, streams_m = read_run(tmp_path / row_m["file"])
    assert row_m["file"].endswith(".mat") and meta_m["fault"] == "inner_race"
    assert streams_m["accelerometer"]["rate"] == 12000.0
    assert streams_m["accelerometer"]["data"].shape == (round(0.05 * 12000), 8)
    # the same run (same id) again: nothing is written
    before = (tmp_path / row["file"]).stat().st_mtime_ns
    execute_run(spec, tmp_path)
    assert (tmp_path / row["file"]).stat().st_mtime_ns == before


@pytest.mark.timeout(300)
def test_a_sweep_says_its_size_and_cost_and_dry_run_starts_nothing(tmp_path):
    """``--dry-run``: the plan's size (runs, simulated seconds), its measured cost (wall time per
    simulated second of each model, the estimated wall time on the CPUs) and its disk, as JSON;
    no file, no index, no Ray process. A 10 000-run grid says so in one line before anything."""
    big = {**TINY, "grid": {**TINY["grid"], "seed": list(range(1, 2501))}}   # 2 × 2 × 2500 runs
    sweep, out = write(tmp_path, big), tmp_path / "out"
    proc = subprocess.run(sweep_cmd(sweep, out, "--dry-run", "--num-cpus", "4"), capture_output=True, text=True,
                          timeout=280)
    assert proc.returncode == 0, proc.stderr[-3000:]
    est = json.loads(proc.stdout.strip().splitlines()[-1])
    assert est["planned"] == est["to_make"] == 10_000 and est["finished"] == 0 and est["cpus"] == 4
    assert est["simulated_s"] == pytest.approx(10_000 * (TINY["settle"] + TINY["duration"]))
    assert len(est["wall_per_simulated_s"]) == 1 and est["wall_per_simulated_s"][0] > 0
    assert est["estimated_wall_s"] >= est["simulated_s"] * est["wall_per_simulated_s"][0] / 4   # + starts, margins
    assert est["estimated_bytes"] > 0
    assert "10000 runs (0 finished, 10000 to make)" in proc.stderr and "on 4 CPUs" in proc.stderr
    assert not any(out.glob("*")) if out.exists() else True
    assert not ray_processes()


@pytest.mark.timeout(600)
def test_sweep_runs_on_ray_and_a_second_command_skips_every_finished_run(tmp_path):
    sweep, out = write(tmp_path, TINY), tmp_path / "out"
    proc = subprocess.run(sweep_cmd(sweep, out, "--num-cpus", "2"), capture_output=True, text=True, timeout=500)
    assert proc.returncode == 0, proc.stderr[-3000:]
    summary = json.loads(proc.stdout.strip().splitlines()[-1])
    assert summary["done"] == 4 and summary["complete"] and not summary["failed"]
    index = pd.read_parquet(out / "index.parquet")
    assert len(index) == 4 and index["run_id"].nunique() == 4
    assert sorted(index["label"]) == ["healthy", "healthy", "inner_race", "inner_race"]
    csv = pd.read_csv(out / "index.csv")
    assert list(csv["file"]) == list(index["file"])
    times = {p.name: p.stat().st_mtime_ns for p in out.glob("*.h5")}
    again = subprocess.run(sweep_cmd(sweep, out), capture_output=True, text=True, timeout=300)
    assert again.returncode == 0, again.stderr[-3000:]
    assert json.loads(again.stdout.strip().splitlines()[-1])["skipped"] == 4
    assert {p.name: p.stat().st_mtime_ns for p in out.glob("*.h5")} == times
    assert not ray_processes()
    # finished files damaged afterwards: truncated, emptied, one byte altered (the size kept);
    # then the index lost as well, with a truncated file: the same command finds each, moves it
    # aside, makes it again and says so
    files = sorted(out.glob("*.h5"))
    assert all(len(r) == 64 for r in index["sha256"]) and list(index["bytes"]) == [p.stat().st_size for p in files]
    files[0].write_bytes(files[0].read_bytes()[: files[0].stat().st_size // 2])
    files[1].write_bytes(b"")
    data = bytearray(files[2].read_bytes())
    data[len(data) // 2] ^= 0xFF
    files[2].write_bytes(bytes(data))
    for damaged in ([0, 1, 2], [3]):
        if damaged == [3]:
            (out / "index.parquet").unlink()
            files[3].write_bytes(files[3].read_bytes()[:4096])
        fixed = subprocess.run(sweep_cmd(sweep, out), capture_output=True, text=True, timeout=300)
        assert fixed.returncode == 0, fixed.stderr[-3000:]
        summary = json.loads(fixed.stdout.strip().splitlines()[-1])
        assert sorted(m["file"] for m in summary["moved_aside"]) == [files[i].name for i in damaged], summary
        assert summary["done"] == len(damaged) and summary["complete"]
        assert all(f"{files[i].name}: " in fixed.stderr for i in damaged), fixed.stderr[-3000:]
        assert len(list((out / "corrupt").iterdir())) == (3 if damaged == [0, 1, 2] else 4)
        for i in damaged:
            with h5py.File(files[i]) as f:
                assert f["accelerometer"].shape[0] > 0
    assert not ray_processes()


@pytest.mark.timeout(600)
@pytest.mark.parametrize("sig", [signal.SIGINT, signal.SIGTERM])
def test_a_stopped_sweep_exits_0_and_leaves_no_partial_file_and_no_process(tmp_path, sig):
    doc = {**TINY, "duration": 2.0}
    sweep, out = write(tmp_path, doc), tmp_path / "out"
    proc = subprocess.Popen(sweep_cmd(sweep, out), stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    await_task(proc)
    proc.send_signal(sig)
    _, stderr = proc.communicate(timeout=120)
    assert proc.returncode == 0, stderr[-3000:]
    assert "Traceback" not in stderr
    # the stop line counts the run files on disk
    assert f"{len(list(out.glob('*.h5')))} of 4 runs in {out}; the same command resumes" in stderr, stderr[-2000:]
    assert not list(out.glob(".*partial"))
    assert not ray_processes()
    for p in out.glob("*.h5"):   # whatever finished is whole
        with h5py.File(p) as f:
            assert f["accelerometer"].shape[0] == round(2.0 * 25600)


def test_a_ramp_run_records_the_speed_profile(tmp_path):
    """profile ramp: the recording starts at speed_rpm and ends at speed_end_rpm (a smoothstep
    over the recorded duration), the label says so."""
    doc = {**TINY, "profile": "ramp", "duration": 0.1,
           "grid": {"fault": ["healthy"], "speed_rpm": [1200], "speed_end_rpm": [1800]}}
    spec = plan_sweep(doc, tmp_path).runs[0]
    meta, streams = read_run(tmp_path / execute_run(spec, tmp_path)["file"])
    sp = streams["speed"]
    rpm = sp["data"][:, sp["channels"].index("rotor_speed")] * 60 / (2 * np.pi)
    assert rpm[0] == pytest.approx(1200, rel=2e-3) and rpm[-1] == pytest.approx(1800, rel=2e-3)
    assert np.all(np.diff(rpm) >= -1e-6) and meta["profile"] == "ramp" and meta["speed_end_rpm"] == 1800
    with pytest.raises(Exception, match="speed_end_rpm"):
        plan_sweep({**doc, "grid": {"fault": ["healthy"], "speed_rpm": [1200]}}, tmp_path)


def stderr_lines(proc: subprocess.Popen) -> list[str]:
    """A list that a thread fills with ``proc``'s stderr lines as they come."""
    lines: list[str] = []
    threading.Thread(target=lambda: lines.extend(iter(proc.stderr.readline, "")), daemon=True).start()
    return lines


def wait_for(condition, timeout: float, what: str) -> None:
    deadline = time.monotonic() + timeout
    while not condition():
        assert time.monotonic() < deadline, f"{what} not within {timeout:g} s"
        time.sleep(0.1)


@pytest.mark.timeout(120)
def test_a_cluster_address_where_no_cluster_answers_is_one_line_and_exit_2(tmp_path):
    """``RAY_ADDRESS=127.0.0.1:1`` (nothing listens): one line naming the address, exit 2, at once
    (before: the driver retried for ever and ignored Ctrl-C)."""
    sweep, out = write(tmp_path, TINY), tmp_path / "out"
    proc = subprocess.run(sweep_cmd(sweep, out), capture_output=True, text=True, timeout=100,
                          env={**os.environ, "RAY_ADDRESS": "127.0.0.1:1"})
    assert proc.returncode == 2, proc.stderr[-3000:]
    assert proc.stderr.strip().splitlines() == [proc.stderr.strip()] and "RAY_ADDRESS=127.0.0.1:1" in proc.stderr
    assert "Traceback" not in proc.stderr and not ray_processes()


@pytest.mark.timeout(900)
@pytest.mark.parametrize("sig", [signal.SIGINT, signal.SIGTERM])
def test_a_stop_while_ray_connects_to_a_silent_cluster_ends_the_sweep_cleanly(tmp_path, sig):
    """A port that accepts and never answers (Ray's connect retries inside its C++ core, the main
    thread there): a stop request ends the driver at once, exit 0, the stop line, no process left.
    The second connection accepted is the connect's own probe (the command probes first), so the
    stop lands just before ``ray.init`` or inside it — on a loaded machine also where the watchdog
    does not hear it (test/test_ray_connect_stop.py). Deadlines generous for a loaded machine:
    the driver compiles or loads the kernels and measures the runs before it connects."""
    server = socket.create_server(("127.0.0.1", 0))
    accepted: list = []
    threading.Thread(target=lambda: [accepted.append(server.accept()) for _ in range(100)], daemon=True).start()
    sweep, out = write(tmp_path, TINY), tmp_path / "out"
    proc = subprocess.Popen(sweep_cmd(sweep, out), stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                            env={**os.environ, "RAY_ADDRESS": f"127.0.0.1:{server.getsockname()[1]}"})
    err = stderr_lines(proc)
    try:
        wait_for(lambda: (any("4 runs (0 finished" in line for line in err) and len(accepted) >= 2)
                 or proc.poll() is not None, 500, "the driver connecting")
        assert proc.poll() is None, "".join(err)[-3000:]
        proc.send_signal(sig)
        proc.wait(timeout=120)   # the connect's own deadline is 60 s: a stop not heard ends later, exit 2
    finally:
        if proc.poll() is None:
            proc.kill()
        server.close()
    text = "".join(err)
    assert proc.returncode == 0 and "Traceback" not in text, text[-3000:]
    assert "0 of 4 runs in" in text and "the same command resumes" in text
    assert not ray_processes(60)


@pytest.mark.timeout(300)
def test_ctrl_c_during_the_first_compile_ends_the_sweep_at_once(tmp_path):
    """An empty kernel cache (a fresh install): the sweep compiles in a stoppable child, saying so;
    SIGINT then ends it within seconds, exit 0, no compiling child left (before: the driver
    compiled in its own process and ignored Ctrl-C for about a minute)."""
    sweep, out = write(tmp_path, TINY), tmp_path / "out"
    proc = subprocess.Popen(sweep_cmd(sweep, out), stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                            env={**os.environ, "NUMBA_CACHE_DIR": str(tmp_path / "cache")})
    err = stderr_lines(proc)
    wait_for(lambda: any("compiling the linearly_implicit_euler kernels" in line for line in err)
             or proc.poll() is not None, 200, "the compile's first line")
    proc.send_signal(signal.SIGINT)
    tic = time.monotonic()
    proc.wait(timeout=60)
    text = "".join(err)
    assert proc.returncode == 0 and "Traceback" not in text, text[-3000:]
    assert time.monotonic() - tic < 30 and "0 of 4 runs in" in text
    assert not ray_processes()


def test_two_processes_writing_one_index_never_collide(tmp_path):
    """Two processes each rewriting ``index.parquet``/``index.csv`` of one folder 150 times (before:
    fixed temporary names, ≈ a third of the writes failed with FileNotFoundError)."""
    script = ("import sys; from pathlib import Path; from rotor_rig.jobs.dataset_export import write_index\n"
              "rows = [{'file': f'{sys.argv[2]}{i}.h5', 'run_id': str(i)} for i in range(20)]\n"
              "for _ in range(150): write_index(rows, Path(sys.argv[1]))\n")
    procs = [subprocess.Popen([sys.executable, "-c", script, str(tmp_path), name], stderr=subprocess.PIPE, text=True)
             for name in ("a", "b")]
    for p in procs:
        _, err = p.communicate(timeout=200)
        assert p.returncode == 0, err[-2000:]
    index = pd.read_parquet(tmp_path / "index.parquet")
    assert len(index) == 20 and index["file"].str[0].nunique() == 1            # one writer's whole table
    assert list(pd.read_csv(tmp_path / "index.csv")["file"]) == list(index["file"])
    assert sorted(p.name for p in tmp_path.iterdir()) == [".index.lock", "index.csv", "index.parquet"]


@pytest.mark.timeout(600)
def test_a_second_sweep_into_a_folder_indexes_both_and_a_second_driver_is_refused(tmp_path):
    """A folder holding a first sweep's runs: a second, different sweep keeps them in the index
    (before: it rewrote the index from its own plan, the first sweep's files left out); a driver
    started on a folder that another driver writes is refused with one line, exit 2."""
    out = tmp_path / "out"
    first = plan_sweep({**TINY, "grid": {"fault": ["healthy"], "speed_rpm": [1200], "radial_load": [0.0, 30.0]}},
                       tmp_path)
    out.mkdir()
    for spec in first.runs:
        execute_run(spec, out)
    doc = {**TINY, "duration": 1.0, "grid": {"fault": ["healthy", "inner_race"], "speed_rpm": [1800]}}
    sweep = write(tmp_path, doc)
    proc = subprocess.Popen(sweep_cmd(sweep, out, "--num-cpus", "1"), stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True)
    await_task(proc)
    second = subprocess.run(sweep_cmd(sweep, out), capture_output=True, text=True, timeout=200)
    assert second.returncode == 2 and "another rotor-rig sweep writes there" in second.stderr, second.stderr[-2000:]
    assert f"pid {proc.pid}" in second.stderr and len(second.stderr.strip().splitlines()) == 1
    _, err = proc.communicate(timeout=400)
    assert proc.returncode == 0, err[-3000:]
    index = pd.read_parquet(out / "index.parquet")
    expected = sorted([s.file_name for s in first.runs] + [s.file_name for s in load_sweep(sweep).runs])
    assert sorted(index["file"]) == expected == sorted(p.name for p in out.glob("*.h5"))
    assert index["sha256"].str.len().eq(64).all()
    assert not ray_processes()


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def end_processes(tag: str) -> None:
    """SIGTERM, then SIGKILL, every process of this test (a cluster it started with `ray start`)."""
    for sig in (signal.SIGTERM, signal.SIGKILL):
        for pid in tagged_processes(tag):
            try:
                os.kill(pid, sig)
            except OSError:
                pass
        deadline = time.monotonic() + 15
        while tagged_processes(tag) and time.monotonic() < deadline:
            time.sleep(0.2)


@pytest.mark.timeout(600)
def test_a_sweep_on_a_two_node_cluster_with_token_authentication_runs_every_run_once(tmp_path):
    """The README's cluster line on one machine: ``ray start --head``, a second raylet joining with
    ``ray start --address=HEAD:PORT``, both and the driver with ``RAY_AUTH_MODE=token`` and the
    cluster's token (Ray ≥ 2.60 turns token authentication on); a sweep through ``RAY_ADDRESS``
    runs each run once on the two nodes: 4 of 4, the index complete (before: the workers got the
    driver's relative ``--out`` and wrote nowhere)."""
    import tempfile

    ray_cli = str(Path(sys.executable).with_name("ray"))
    temp = tempfile.mkdtemp(prefix="rr-ray-", dir="/tmp")   # short: Ray's socket paths have a length limit
    port = free_port()
    # a home of its own (Ray keeps its token there), this tree's kernel cache named as the user's choice
    env = {k: v for k, v in os.environ.items() if k != "ROTOR_RIG_NUMBA_CACHE_DIR"}
    env |= {"HOME": str(tmp_path / "home"), "RAY_AUTH_MODE": "token", "RAY_AUTH_TOKEN": uuid.uuid4().hex}
    (tmp_path / "home").mkdir()
    try:
        for cmd in ([ray_cli, "start", "--head", f"--port={port}", "--num-cpus=1", "--include-dashboard=false",
                     "--disable-usage-stats", f"--temp-dir={temp}"],
                    [ray_cli, "start", f"--address=127.0.0.1:{port}", "--num-cpus=1", "--disable-usage-stats"]):
            started = subprocess.run(cmd, env=env, capture_output=True, text=True, timeout=120)
            assert started.returncode == 0, started.stdout[-2000:] + started.stderr[-2000:]
        nodes = subprocess.run([sys.executable, "-c", "import ray\nray.init(logging_level='ERROR')\n"
                                "print(sum(n['Alive'] for n in ray.nodes()))"], capture_output=True, text=True,
                               env={**env, "RAY_ADDRESS": f"127.0.0.1:{port}"}, timeout=120)
        assert nodes.stdout.split()[-1:] == ["2"], nodes.stderr[-2000:]
        sweep = write(tmp_path, TINY)
        proc = subprocess.run(sweep_cmd(sweep, Path("out")), cwd=tmp_path, capture_output=True, text=True,
                              env={**env, "RAY_ADDRESS": f"127.0.0.1:{port}"}, timeout=400)
        assert proc.returncode == 0, proc.stderr[-3000:]
        summary = json.loads(proc.stdout.strip().splitlines()[-1])
        assert summary["done"] == 4 and summary["complete"] and not summary["failed"], summary
        index = pd.read_parquet(tmp_path / "out" / "index.parquet")
        assert sorted(index["file"]) == sorted(p.name for p in (tmp_path / "out").glob("*.h5")) and len(index) == 4
    finally:
        end_processes(os.environ[TAG_VARIABLE])
        shutil.rmtree(temp, ignore_errors=True)
    assert not ray_processes()
