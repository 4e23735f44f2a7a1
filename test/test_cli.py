"""``rotor-rig modes`` output shape and bad-input handling."""

from __future__ import annotations

import json
import subprocess
import sys

import pytest
from conftest import PAPER_YAML, REPO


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


def test_run_writes_streams_and_reports_progress(tmp_path):
    import numpy as np

    proc = run("run", "--config", str(PAPER_YAML.parent / "fast.yaml"), "--duration", "0.02", "--case", "damaged",
               "--ramp-time", "0.01", "--out", str(tmp_path))
    assert proc.returncode == 0, proc.stderr
    assert "real-time factor" in proc.stdout and "ETA" in proc.stdout
    data = np.load(tmp_path / "streams.npz")
    acc = data["accelerometer_data"]
    assert float(data["accelerometer_rate"]) == 25600.0
    assert acc.shape[1] == len(data["accelerometer_names"]) == 8
    assert acc.shape[0] > 0.015 * 25600 and np.all(np.isfinite(acc))
    speed = data["speed_data"]
    names = list(data["speed_names"])
    assert speed[-1, names.index("rotor_speed")] == pytest.approx(3600 * 2 * 3.141592653589793 / 60, rel=1e-3)


@pytest.mark.parametrize("args", [["run", "--duration", "-1"], ["run", "--case", "broken"]])
def test_run_bad_input_exit_2(args):
    proc = run(*args)
    assert proc.returncode == 2
    assert len(proc.stderr.strip().splitlines()) == 1 and "Traceback" not in proc.stderr
