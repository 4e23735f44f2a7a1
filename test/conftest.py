"""Shared fixtures. ROS isolation is set before anything can initialise rclpy; the helper
functions the tests import live in ``helpers.py`` (on the path through pytest's
``pythonpath`` setting in pyproject.toml)."""

from __future__ import annotations

import copy
import fcntl
import hashlib
import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest
from helpers import PAPER_YAML, REPO, installed_env

# one BLAS thread per process: the suite runs on several workers (pyproject.toml), and two
# processes each spinning a BLAS thread per core on a 2-core machine made the stiff reference
# solves (an LU every Radau step) 5-20x slower. The test command (bootstrap.sh) sets these
# before Python starts (pytest has loaded NumPy by the time it reads this file, for its warning
# filters); here they reach the processes the tests start
for _var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")


# the test processes' ROS domains, in Linux's safe range (0–101: higher ids put the participants'
# ports into the ephemeral range); `rotor-rig run` leases its cases' from 60–101 (jobs/ros_domains.py)
TEST_DOMAINS = (20, 60)


def _domain_id() -> int:
    """A ROS domain of this test process's own (discovery is localhost-only besides): under
    pytest-xdist one per worker of the run (gw0, gw1, …), so the workers' nodes never meet, and
    none that a main job started by a test (its cases leased from 60–101) could take."""
    lo, hi = TEST_DOMAINS
    worker = os.environ.get("PYTEST_XDIST_WORKER")
    if worker is None:
        return lo + os.getpid() % (hi - lo)
    count = int(os.environ.get("PYTEST_XDIST_WORKER_COUNT", "1"))
    run = int(hashlib.sha1(os.environ.get("PYTEST_XDIST_TESTRUNUID", "").encode()).hexdigest(), 16)
    return lo + run % max(1, (hi - lo) // count) * count + int(worker.removeprefix("gw"))


if os.environ.get("PYTEST_XDIST_WORKER"):
    # a worker inherits the controller's environment, this variable included: its own domain
    os.environ["ROS_DOMAIN_ID"] = str(_domain_id())
else:
    os.environ.setdefault("ROS_DOMAIN_ID", str(_domain_id()))
os.environ["ROS_AUTOMATIC_DISCOVERY_RANGE"] = "LOCALHOST"


@pytest.fixture(scope="session")
def paper_dict() -> dict:
    from rotor_rig.config import read_yaml

    return read_yaml(PAPER_YAML)


@pytest.fixture()
def config_dict(paper_dict: dict) -> dict:
    """A fresh, mutable copy of the paper configuration."""
    return copy.deepcopy(paper_dict)


def share_compiled_kernels(install: Path) -> None:
    """Copy the compiled kernels of this tree's ``rotor_rig`` to where numba looks for those of
    the copy installed under ``install``."""
    import numba
    from numba.core.caching import _CacheLocator

    import rotor_rig

    cache = Path(numba.config.CACHE_DIR)
    installed = next(install.rglob("site-packages/rotor_rig"))
    for sub in rotor_rig.KERNEL_PACKAGES:
        src, dst = (cache / _CacheLocator.get_suitable_cache_subpath(str(root / sub / "__init__.py"))
                    for root in (REPO / "rotor_rig", installed))
        if src.is_dir():
            shutil.copytree(src, dst, dirs_exist_ok=True)


def pytest_xdist_auto_num_workers(config: pytest.Config) -> int:
    """``-n auto``: one worker more than the cores this process may use (its CPU affinity), at
    most one per two of :data:`TEST_DOMAINS`' ids; ``PYTEST_XDIST_AUTO_NUM_WORKERS`` overrides.
    A worker waits for a fifth of its time (on the processes it started, on ROS discovery, on
    conditions with deadlines): with two workers on this project's two cores the suite used 165 %
    of them and took 540 s; with three, 178 % and 454–470 s (2026-12-25, idle)."""
    given = os.environ.get("PYTEST_XDIST_AUTO_NUM_WORKERS")
    if given:
        return int(given)
    lo, hi = TEST_DOMAINS
    return min(len(os.sched_getaffinity(0)) + 1, (hi - lo) // 2)


COLCON_INSTALL_BUDGET = 300 + 900   # s: the colcon build's and the installed copy's compile's own limits below
# s: the first compile of the stiff reference's Jacobians (:func:`reference_jacobians`): 5 min for the
# bearing rig's beside one CPU-bound process in a fresh clone, over 10 min with three suites at once
# (2026-12-25, 2 cores)
REFERENCE_JACOBIANS_BUDGET = 1200
# the session fixtures that build something once per run, and the seconds a test that takes one
# may spend on it beyond its own timeout (the first test of a worker that needs it builds or waits)
SESSION_BUILD_BUDGETS = {"colcon_install": COLCON_INSTALL_BUDGET, "reference_jacobians": REFERENCE_JACOBIANS_BUDGET}


# the suite's longest files, longest first (by their CPU and, for the Ray sweeps, their wall time
# on 2 shared cores, 2026-12-25: 160, 130, 125, 75, 70, 60, 60, 50, 50, 35, 20 and 20 s with -n 0):
# the workers take them first and the short files fill in at the end, so neither is left with a
# long file while the other waits idle (xdist hands a worker its next file while it still has
# two tests to go, and left to itself orders the files by their number of tests)
LONGEST_FIRST = ("test_rig_robustness.py", "test_sweep.py", "test_ring.py", "test_kernel_cache.py",
                 "test_load_distribution.py", "test_operating_conditions.py", "test_bearing.py", "test_cli.py",
                 "test_rotor_dynamics.py", "test_nodes_process.py", "test_series.py", "test_sweep_disk_full.py")


def pytest_collection_modifyitems(config: pytest.Config, items: list[pytest.Item]) -> None:
    """A test's timeout is for its own work: pytest-timeout counts the fixtures' set-up too, and
    the first test of a worker that takes a fixture of :data:`SESSION_BUILD_BUDGETS` builds it
    (:func:`colcon_install`: a colcon build and a compile of the installed copy's kernels;
    :func:`reference_jacobians`: a compile; minutes on a loaded machine) or waits for another
    worker's build, so such a test gets the fixture's budget on top of its timeout (the global
    one or its mark).

    The files of :data:`LONGEST_FIRST` first, in that order, then the rest in theirs (each file's
    tests in theirs: ``--dist loadfile --no-loadscope-reorder`` hands them out in this order)."""
    rank = {name: i for i, name in enumerate(LONGEST_FIRST)}
    items.sort(key=lambda item: rank.get(item.path.name, len(rank)))
    default = float(config.getini("timeout") or 0)
    for item in items:
        extra = sum(budget for name, budget in SESSION_BUILD_BUDGETS.items()
                    if name in getattr(item, "fixturenames", ()))
        if extra:
            mark = item.get_closest_marker("timeout")
            own = float(mark.args[0]) if mark and mark.args else default
            item.add_marker(pytest.mark.timeout(own + extra), append=False)


@pytest.fixture(scope="session")
def colcon_install(tmp_path_factory) -> Path:
    """``colcon build`` of this package into a temporary workspace; returns its install/. One
    install for the whole run: the first worker that needs it builds it under a lock in the
    run's own temporary folder (pytest-xdist's workers share its parent), the others wait for it
    and use it — the tests only read it (those that compile start with a cache of their own)."""
    base = tmp_path_factory.getbasetemp()
    shared = base.parent if os.environ.get("PYTEST_XDIST_WORKER") else base
    ws = shared / "colcon_ws"
    with open(shared / "colcon_ws.lock", "w") as lock:
        fcntl.flock(lock, fcntl.LOCK_EX)
        ready = ws / "install.ready"
        if not ready.is_file():
            shutil.rmtree(ws, ignore_errors=True)   # a worker's build that failed part-way
            ws.mkdir()
            _build_install(ws)
            ready.write_text("")
    return ws / "install"


@pytest.fixture(scope="session")
def reference_jacobians(tmp_path_factory) -> None:
    """The stiff reference's compiled Jacobians (``reference_jacobian.py``) and right-hand sides
    of both assembled systems, compiled or loaded from numba's cache before this worker's first
    test that integrates one (a module that integrates one takes this fixture). In a fresh
    clone the first compile takes minutes on a loaded machine — the bearing rig's 5 min beside
    one CPU-bound process — which is set-up, not the test's own work; the workers take turns
    under a lock in the run's temporary folder (as :func:`colcon_install`), so one compiles and
    the others load what it cached instead of compiling the same code at once."""
    base = tmp_path_factory.getbasetemp()
    shared = base.parent if os.environ.get("PYTEST_XDIST_WORKER") else base
    with open(shared / "reference_jacobians.lock", "w") as lock:
        fcntl.flock(lock, fcntl.LOCK_EX)
        _call_reference_jacobians()


def _call_reference_jacobians() -> None:
    """One Jacobian and one right-hand side of each assembled system (the paper's rig; the
    bearing rig as the bearing tests build it): whatever numba has not cached, it compiles."""
    import dataclasses as dc

    from reference_jacobian import compiled_fd_jacobian

    from rotor_rig.config import load_config
    from rotor_rig.model.assembly import BearingRig, RotorBearingSystem

    cfg = load_config(PAPER_YAML)
    rigid = dc.replace(cfg, outer_ring=dc.replace(cfg.outer_ring, model="rigid"))
    for system in (RotorBearingSystem(cfg), BearingRig(rigid, inner_ring_mass=0.5, inner_ring_damping=3000.0)):
        y0 = system.paper_start()
        compiled_fd_jacobian(system, system.state_scale())(0.0, y0)
        system.rhs(0.0, y0)


def _build_install(ws: Path) -> None:
    """The colcon build into ``ws`` and its kernels, as :func:`colcon_install` documents."""
    colcon = shutil.which("colcon") or str(Path(sys.executable).parent / "colcon")
    proc = subprocess.run([colcon, "--log-base", str(ws / "log"), "build", "--paths", str(REPO),
                           "--build-base", str(ws / "build"), "--install-base", str(ws / "install")],
                          cwd=ws, capture_output=True, text=True, timeout=300)
    assert proc.returncode == 0, proc.stdout + proc.stderr
    install = ws / "install"
    # numba files a kernel's cache under its source folder's path, so the installed copy would
    # start cold: hand it the source tree's compiled kernels (the same sources, so the same
    # cache version folder, docs/engine.md §5), then run the documented step after a build,
    # `rotor-rig compile` (both integrators: the process tests run the fast preset and the
    # node's default; it compiles whatever the source tree has not compiled yet): every node a
    # test starts is then as quick to its first chunk as a user's second start, and no test
    # waits on a compile
    share_compiled_kernels(install)
    line = f"exec {sys.executable} -m rotor_rig compile --quiet"
    proc = subprocess.run(["bash", "-c", f'source "{install}/setup.bash" && {line}'],
                          cwd="/", env=installed_env(install), capture_output=True, text=True, timeout=900)
    assert proc.returncode == 0, proc.stdout + proc.stderr
