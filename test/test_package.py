"""The package builds with colcon and its executables resolve the way ``ros2 run`` does."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

from helpers import REPO

HERE = Path(__file__).resolve().parent


def test_colcon_build_installs_executables_under_lib(colcon_install):
    for name in ("rotor-rig", "sim", "speed_controller"):
        exe = colcon_install / "rotor_rig" / "lib" / "rotor_rig" / name
        assert exe.is_file() and os.access(exe, os.X_OK), name
    assert (colcon_install / "rotor_rig" / "share" / "rotor_rig" / "config" / "paper.yaml").is_file()
    assert (colcon_install / "rotor_rig" / "share" / "ament_index" / "resource_index" / "packages"
            / "rotor_rig").is_file()
    # the build leaves the source tree clean
    assert not list(REPO.glob("*.egg-info"))


def test_ros2_run_resolution_runs_the_installed_package(colcon_install, tmp_path):
    """source install/setup.bash; ament index → prefix → lib/rotor_rig/rotor-rig, run from
    an unrelated folder so only the installed copy (and its share/ config) can be used."""
    script = (f'source "{colcon_install}/setup.bash" && '
              f'exec "{sys.executable}" "{HERE / "ros2run.py"}" rotor_rig rotor-rig modes --json --count 2')
    env = dict(os.environ)
    env["AMENT_PREFIX_PATH"] = str(Path(sys.prefix))
    env.pop("PYTHONPATH", None)
    proc = subprocess.run(["bash", "-c", script], cwd=tmp_path, env=env, capture_output=True, text=True,
                          timeout=300)
    assert proc.returncode == 0, proc.stderr
    out = json.loads(proc.stdout)
    assert len(out["shaft_free_free_hz"]) == 5
    assert [b["rpm"] for b in out["rotor"]] == [0.0, 3600.0]
