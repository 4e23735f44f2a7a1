"""Shared fixtures. ROS isolation is set before anything can initialise rclpy; the helper
functions the tests import live in ``helpers.py`` (on the path through pytest's
``pythonpath`` setting in pyproject.toml)."""

from __future__ import annotations

import copy
import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest
from helpers import PAPER_YAML, REPO, installed_env

os.environ.setdefault("ROS_DOMAIN_ID", str(100 + os.getpid() % 100))
os.environ["ROS_AUTOMATIC_DISCOVERY_RANGE"] = "LOCALHOST"


@pytest.fixture(scope="session")
def paper_dict() -> dict:
    from rotor_rig.config import read_yaml

    return read_yaml(PAPER_YAML)


@pytest.fixture()
def config_dict(paper_dict: dict) -> dict:
    """A fresh, mutable copy of the paper configuration."""
    return copy.deepcopy(paper_dict)


@pytest.fixture(scope="session")
def colcon_install(tmp_path_factory) -> Path:
    """``colcon build`` of this package into a temporary workspace; returns its install/."""
    colcon = shutil.which("colcon") or str(Path(sys.executable).parent / "colcon")
    ws = tmp_path_factory.mktemp("ws")
    proc = subprocess.run([colcon, "--log-base", str(ws / "log"), "build", "--paths", str(REPO),
                           "--build-base", str(ws / "build"), "--install-base", str(ws / "install")],
                          cwd=ws, capture_output=True, text=True, timeout=300)
    assert proc.returncode == 0, proc.stdout + proc.stderr
    install = ws / "install"
    # compile the installed copy's kernels once, for the preset the process tests run (numba
    # caches them by source path, so this copy starts cold): every node a test starts is then
    # as quick to its first chunk as a user's second start, and no test waits on a compile
    warm = "; ".join(("from rotor_rig.config import load_config", "from rotor_rig.engine.engine import Engine",
                      f"e = Engine(load_config({str(REPO / 'config' / 'fast.yaml')!r}))", "e.advance(100 * e.h)"))
    proc = subprocess.run(["bash", "-c", f'source "{install}/setup.bash" && exec {sys.executable} -c "{warm}"'],
                          cwd="/", env=installed_env(install), capture_output=True, text=True, timeout=900)
    assert proc.returncode == 0, proc.stdout + proc.stderr
    return install
