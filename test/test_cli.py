"""``rotor-rig modes`` output shape, ``signatures`` and the train-margin job: bad-input handling."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest
from helpers import PAPER_YAML, REPO


def run(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "rotor_rig", *args], capture_output=True, text=True,
                          cwd=REPO, timeout=300)


def test_modes_json_shape():
    proc = run("modes", "--config", str(PAPER_YAML), "--json", "--support-stiffness", "1e7",
               "--speeds", "0,3600", "--shaft-modes", "10", "--count", "6")
    assert proc.returncode == 0, proc.stderr
    out = json.loads(proc.stdout)
    assert len(out["shaft_free_free_hz"]) == 10
    assert out["shaft_free_free_hz"][0] == pytest.approx(192.34, rel=5e-4)
    assert [b["rpm"] for b in out["rotor"]] == [0.0, 3600.0]
    for block in out["rotor"]:
        assert block["support_stiffness"] == 1e7
        assert len(block["modes"]) == 6
        for m in block["modes"]:
            assert m["whirl"] in ("forward", "backward")
            assert m["hz"] > 0 and 0 <= m["damping_ratio"] < 1
    fw = [m["hz"] for m in out["rotor"][1]["modes"] if m["whirl"] == "forward"]
    bw = [m["hz"] for m in out["rotor"][1]["modes"] if m["whirl"] == "backward"]
    assert fw[1] > bw[1]  # the rocking mode split at 3600 rpm
    ring = out["ring"]
    assert ring["variant"] == "rotating" and ring["angular_velocity"] == 0.0
    assert ring["hz"]["n=2"][0] == pytest.approx(4359.6, rel=1e-3)
    assert set(ring["variants"]) == {"rotating", "inextensional", "stationary"}
    assert len(ring["variants"]["inextensional"]["n=3"]) == 2


def test_modes_text_summary():
    proc = run("modes")
    assert proc.returncode == 0, proc.stderr
    assert "free-free" in proc.stdout and "forward" in proc.stdout


@pytest.mark.parametrize("args", [
    ["modes", "--support-stiffness", "-5"],
    ["modes", "--speeds", "fast"],
    ["modes", "--shaft-modes", "x"],
    ["modes", "--basis", "chebyshev"],
    ["modes", "--config", "/nonexistent.yaml"],
    ["bogus"],
    [],
])
def test_bad_input_exit_2_one_line(args):
    proc = run(*args)
    assert proc.returncode == 2
    assert "Traceback" not in proc.stderr
    assert len(proc.stderr.strip().splitlines()) == 1, proc.stderr


def test_run_writes_mcap_summary_and_figures(tmp_path):
    """The main job on a short run (0.3 s of the fast preset, both cases): the MCAPs read
    back with mcap-ros2-support, summary.json has both cases' headline numbers, the figures exist."""
    import json
    from collections import Counter

    from mcap_ros2.reader import read_ros2_messages

    proc = run("run", "--config", str(PAPER_YAML.parent / "fast.yaml"), "--duration", "0.3", "--out", str(tmp_path))
    assert proc.returncode == 0, proc.stderr
    assert "[damaged] done" in proc.stdout and "RTF" in proc.stdout
    summary = json.loads((tmp_path / "summary.json").read_text())
    assert set(summary["cases"]) == {"undamaged", "damaged"}
    for case, sm in summary["cases"].items():
        for key in ("time_to_99pct_rated_s", "final_speed_rpm", "critical_passage_s", "peak_slip_m_s",
                    "peak_disc_displacement_passage_um", "cage_to_shaft_speed", "envelope"):
            assert key in sm, (case, key)
        assert sm["simulated_s"] == pytest.approx(0.3, abs=0.01)
        assert 0 < sm["final_speed_rpm"] < 3600
        counts = Counter()
        last = {}
        for m in read_ros2_messages(str(tmp_path / f"{case}.mcap")):
            counts[m.channel.topic] += 1
            last[m.channel.topic] = m
        assert counts["/rotor_rig/accelerometer"] == counts["/clock"] == 30
        assert counts["/rotor_rig/joint_states"] >= 300 and counts["/rotor_rig/motor_torque"] >= 29
        assert last["/rotor_rig/joint_states"].ros_msg.name == ["rotor", "cage_1", "cage_2"]
        assert last["/rotor_rig/joint_states"].log_time_ns > 0.29e9
    assert summary["cases"]["damaged"]["envelope"]["bpfi_over_floor"] > summary["cases"]["undamaged"]["envelope"][
        "bpfi_over_floor"]
    for name in ("fig09_displacement", "fig10_bearing_force", "ring_deformation", "envelope_spectrum"):
        assert (tmp_path / f"{name}.png").stat().st_size > 10_000


@pytest.mark.parametrize("args", [["run", "--duration", "-1"], ["run", "--case", "broken"]])
def test_run_bad_input_exit_2(args):
    proc = run(*args)
    assert proc.returncode == 2
    assert len(proc.stderr.strip().splitlines()) == 1 and "Traceback" not in proc.stderr


def test_readme_commands_run_as_the_installed_console_script(tmp_path):
    """``./bootstrap.sh`` installs the package into the venv: ``rotor-rig`` is a console script
    on the venv's PATH and runs the README's ``rotor-rig modes`` line as written, from any folder."""
    import shutil

    bin_dir = Path(sys.executable).parent
    exe = shutil.which("rotor-rig", path=str(bin_dir))
    assert exe is not None, f"no rotor-rig console script in {bin_dir}: run ./bootstrap.sh"
    readme = (REPO / "README.md").read_text()
    assert "rotor-rig modes [--config FILE] [--json]" in readme
    env = dict(os.environ, PATH=f"{bin_dir}{os.pathsep}{os.environ.get('PATH', '')}")
    env.pop("PYTHONPATH", None)
    proc = subprocess.run(["rotor-rig", "modes", "--json", "--count", "2"], cwd=tmp_path, env=env,
                          capture_output=True, text=True, timeout=300)
    assert proc.returncode == 0, proc.stderr
    assert len(json.loads(proc.stdout)["shaft_free_free_hz"]) == 5



@pytest.mark.timeout(600)
def test_an_interrupted_run_leaves_readable_recordings_and_no_process():
    """``rotor-rig run`` stopped mid-simulation by Ctrl-C (SIGINT to its process group) and by
    SIGTERM to the job: exit 0, no traceback, no worker left, both MCAPs open with the
    standard reader and hold every message of their last complete chunk
    (benchmarks/interrupt_sweep.py, the same check over more runs). 1 s simulated per case: the
    first stop still lands mid-simulation (at 13 % of the full run's span) and the second after
    both cases finished, while the summary and the figures are made (at 85 %), as with 2 s."""
    proc = subprocess.run([sys.executable, str(REPO / "benchmarks" / "interrupt_sweep.py"), "--runs", "2",
                           "--duration", "1"], capture_output=True, text=True, timeout=580)
    print(proc.stdout)
    assert proc.returncode == 0, proc.stdout + proc.stderr
    assert "2 of 2 interrupted runs clean and readable" in proc.stdout


@pytest.mark.parametrize("args, words", [
    (["--out", "{file}/sub"], "--out {file}/sub: cannot write there"),
    (["--out", "/proc/rotor-rig-out"], "--out /proc/rotor-rig-out: cannot write there"),
    (["--duration", "0.001"], "--duration 0.001: must be ≥ 0.1 s"),
    (["--config", "{blob}"], "config error: <file> = '{blob}': is not a text file"),
    (["--jobs", "0"], "argument --jobs: must be 1 … 64 processes, got 0"),
    (["--config", "{cycle}"], "config error: base (in {cycle}) = 'cycle.yaml': the bases make a cycle"),
])
def test_run_rejects_bad_options_with_one_line(tmp_path, args, words):
    file = tmp_path / "a_file"
    file.write_text("x")
    blob = tmp_path / "blob.yaml"
    blob.write_bytes(bytes(range(256)) * 4)
    cycle = tmp_path / "cycle.yaml"
    cycle.write_text("base: cycle.yaml\n")
    args = [a.format(file=file, blob=blob, cycle=cycle) for a in args]
    proc = run("run", "--config", str(PAPER_YAML.parent / "fast.yaml"), *args)
    assert proc.returncode == 2, proc.stderr
    assert proc.stderr.count("\n") == 1 and "Traceback" not in proc.stderr, proc.stderr
    assert words.format(file=file, blob=blob, cycle=cycle) in proc.stderr


def test_signatures_bad_input_is_one_line_exit_2(tmp_path):
    """`rotor-rig signatures` on a folder without a finished run: one line, exit 2."""
    proc = run("signatures", str(tmp_path))
    assert proc.returncode == 2
    assert proc.stderr.count("\n") == 1 and "summary.json" in proc.stderr and "Traceback" not in proc.stderr


@pytest.mark.parametrize("summary, npz", [
    ({"config": "x"}, None),                         # no cases
    ([1, 2], None),                                  # not a mapping
    ({"cases": ["damaged"]}, None),                  # cases without their numbers
    ({"cases": {"damaged": {"critical_passage_s": 1.0}}}, b"PK\x03\x04 truncated"),   # a corrupt .npz
])
def test_signatures_of_a_malformed_run_is_one_line_exit_2(tmp_path, summary, npz):
    """`rotor-rig signatures` on a run whose summary.json is not a run's, or whose streams are
    corrupt: one line naming the run, exit 2, no traceback."""
    if isinstance(summary, dict) and "cases" in summary:
        summary = {**summary, "config": str(PAPER_YAML.parent / "fast.yaml")}
    (tmp_path / "summary.json").write_text(json.dumps(summary))
    if npz is not None:
        (tmp_path / "damaged_streams.npz").write_bytes(npz)
    proc = run("signatures", str(tmp_path))
    assert proc.returncode == 2, proc.stderr
    assert proc.stderr.count("\n") == 1 and str(tmp_path) in proc.stderr and "Traceback" not in proc.stderr, proc.stderr


def test_signatures_of_stored_runs_print_the_study_table():
    """The committed study runs keep their signatures: the table has the header and a row each."""
    runs = sorted((REPO / "docs" / "results" / "study").glob("*/signatures.json"))
    assert len(runs) >= 7
    proc = run("signatures", *(str(r.parent) for r in runs))
    assert proc.returncode == 0, proc.stderr
    lines = proc.stdout.strip().splitlines()
    assert lines[0].startswith("| variant |") and len(lines) == 2 + len(runs)
    assert any(line.startswith("| paper_20sim |") for line in lines)


@pytest.mark.parametrize("args", [["--preloads", "-1"], ["--preloads", "ten"], ["--duration", "0.1"],
                                  ["--config", "/nonexistent.yaml"]])
def test_train_margin_bad_input_is_one_line_exit_2(args):
    proc = subprocess.run([sys.executable, "-m", "rotor_rig.jobs.train_margin", *args], capture_output=True,
                          text=True, cwd=REPO, timeout=120)
    assert proc.returncode == 2
    assert proc.stderr.count("\n") == 1 and "Traceback" not in proc.stderr
