"""numba's on-disk cache of the engine's kernels, across processes (docs/engine.md §5): a damaged
cache file found, said and compiled again in the stoppable child; a ready stamp that vouches
only for files still there; ``rotor-rig compile --force``; the compiling child importing its
caller's copy of the package whatever the working folder holds; no writable home.

Each test works on a copy of this tree's cache folder (``NUMBA_CACHE_DIR``), never on it."""

from __future__ import annotations

import os
import shutil
import signal
import subprocess
import sys
import threading
import time
from pathlib import Path

import pytest
from helpers import REPO

import rotor_rig  # noqa: F401  (sets numba's cache folder: this tree's version)

FAST = str(REPO / "config" / "fast.yaml")
LIE = "linearly_implicit_euler"   # the fast preset's integrator


@pytest.fixture()
def cache_copy(tmp_path) -> Path:
    """A copy of this tree's compiled kernels (the session compiled them: conftest)."""
    import numba

    src = Path(numba.config.CACHE_DIR)
    assert any(src.glob(f"ready-{LIE}-*")), f"no compiled {LIE} kernels in {src}"
    dst = tmp_path / "numba"
    shutil.copytree(src, dst)
    return dst


def env_with(cache: Path) -> dict[str, str]:
    return {**os.environ, "NUMBA_CACHE_DIR": str(cache)}


def python(code: str, cache: Path, timeout: float = 300) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-c", code], env=env_with(cache), cwd=REPO, capture_output=True,
                          text=True, timeout=timeout)


def one(cache: Path, pattern: str) -> Path:
    found = sorted(cache.rglob(pattern))
    assert found, f"no cache file {pattern} in {cache}"
    return found[0]


@pytest.mark.timeout(600)
def test_damaged_cache_files_are_said_removed_and_compiled_again_and_the_start_runs(cache_copy):
    """An index cut short, a data file emptied, an index of garbage (before: every start died in
    ``Engine.__init__`` with UnpicklingError/EOFError and a traceback, and ``rotor-rig compile``
    said "ready" from its stamp): ``rotor-rig compile`` names each, compiles in its child, the
    cache is whole again, and an engine then starts and steps."""
    cut = one(cache_copy, "sensors.fir_decimate-*.nbi")
    cut.write_bytes(cut.read_bytes()[: cut.stat().st_size // 2])
    emptied = one(cache_copy, "small_solvers.lu_solve-*.nbc")
    emptied.write_bytes(b"")
    garbage = one(cache_copy, "recording.record_step-*.nbi")
    garbage.write_bytes(b"not a pickle at all\n" * 10)
    proc = subprocess.run([sys.executable, "-m", "rotor_rig", "compile", "--config", FAST], env=env_with(cache_copy),
                          cwd=REPO, capture_output=True, text=True, timeout=500)
    assert proc.returncode == 0 and "Traceback" not in proc.stderr, proc.stdout + proc.stderr[-3000:]
    for path in (cut, emptied, garbage):
        assert f"the kernel cache file {path} is damaged" in proc.stdout, proc.stdout
    assert f"compiled the {LIE} kernels" in proc.stdout and f"{LIE}: ready" in proc.stdout
    check = python("from rotor_rig.engine.kernels import cache_problems, kernels_ready\n"
                   f"print(len(cache_problems()), kernels_ready({LIE!r}))\n"
                   "from rotor_rig.config import load_config\nfrom rotor_rig.engine.engine import Engine\n"
                   f"e = Engine(load_config({FAST!r}))\ne.advance(10 * e.h)\nprint('stepped')", cache_copy)
    assert check.returncode == 0, check.stderr[-3000:]
    assert check.stdout.split() == ["0", "True", "stepped"]


def test_a_stamp_without_its_cache_files_is_not_ready(cache_copy):
    """Stamps there, the compiled files gone (a cache emptied by hand): not ready, so the start
    compiles in the stoppable child, saying so (before: ready, and the sim compiled in its own
    process, silent, 25-29 s deaf to SIGINT)."""
    for path in [*cache_copy.rglob("*.nbi"), *cache_copy.rglob("*.nbc")]:
        path.unlink()
    assert any(cache_copy.glob(f"ready-{LIE}-*"))
    check = python(f"from rotor_rig.engine.kernels import kernels_ready\nprint(kernels_ready({LIE!r}))", cache_copy)
    assert check.returncode == 0 and check.stdout.split() == ["False"], check.stderr[-2000:]


@pytest.mark.timeout(300)
def test_compile_force_clears_the_cache_and_compiles_in_a_stoppable_child(cache_copy):
    """``rotor-rig compile --force``: this version's kernels and stamps removed, the compile under
    way in its child (said), and a Ctrl-C then ends it, exit 0."""
    proc = subprocess.Popen([sys.executable, "-m", "rotor_rig", "compile", "--force", "--config", FAST],
                            env=env_with(cache_copy), cwd=REPO, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                            text=True, start_new_session=True)
    lines: list[str] = []
    threading.Thread(target=lambda: lines.extend(iter(proc.stdout.readline, "")), daemon=True).start()
    deadline = time.monotonic() + 200
    while not any(f"compiling the {LIE} kernels" in line for line in lines) and proc.poll() is None:
        assert time.monotonic() < deadline, "".join(lines)
        time.sleep(0.1)
    assert any("--force:" in line and "files removed" in line for line in lines), lines
    assert not any(cache_copy.glob("ready-*"))
    os.killpg(proc.pid, signal.SIGINT)
    _, err = proc.communicate(timeout=60)
    assert proc.returncode == 0 and "Traceback" not in err, err[-2000:]


@pytest.mark.timeout(600)
def test_the_compiling_child_imports_its_callers_package_whatever_the_working_folder_holds(cache_copy, tmp_path):
    """Started from a folder that holds another copy of the package (a source checkout beside a
    colcon install): the child compiles the caller's copy and marks it ready (before: ``python
    -m`` put the working folder first, the child compiled that copy, and the caller found no
    stamp of its own: "compiling the kernels failed: …: exit code 0")."""
    shutil.copytree(REPO / "rotor_rig", tmp_path / "cwd" / "rotor_rig")
    for stamp in cache_copy.glob(f"ready-{LIE}-*"):
        stamp.unlink()
    script = Path(sys.executable).with_name("rotor-rig")
    proc = subprocess.run([str(script), "compile", "--config", FAST], env=env_with(cache_copy), cwd=tmp_path / "cwd",
                          capture_output=True, text=True, timeout=500)
    assert proc.returncode == 0, proc.stdout + proc.stderr[-3000:]
    assert f"{LIE}: ready" in proc.stdout
    assert any(cache_copy.glob(f"ready-{LIE}-*"))


@pytest.mark.parametrize("case", ["home_not_a_folder", "no_home"])
def test_without_a_writable_home_the_kernels_go_to_a_temporary_cache_said_once(tmp_path, case):
    """A home that cannot hold ``~/.cache`` (here: below a file), or none at all (an unknown uid:
    ``Path.home()`` raises): one line naming the temporary cache folder and how to choose one,
    and the package works (before: RuntimeError at import, or numba's 41-line traceback)."""
    blocker = tmp_path / "file"
    blocker.write_text("")
    env = {k: v for k, v in os.environ.items() if k not in ("NUMBA_CACHE_DIR", "XDG_CACHE_HOME",
                                                            "ROTOR_RIG_NUMBA_CACHE_DIR", "ROTOR_RIG_CACHE_FALLBACK")}
    env["HOME"] = str(blocker / "home")
    prelude = ""
    if case == "no_home":
        env.pop("HOME")
        prelude = ("import pathlib\n"
                   "def home(cls):\n    raise RuntimeError('Could not determine home directory.')\n"
                   "pathlib.Path.home = classmethod(home)\n")
    code = prelude + ("import os, numba, rotor_rig.engine.kernels\n"
                      "print(os.environ['NUMBA_CACHE_DIR'], numba.config.CACHE_DIR)\n")
    proc = subprocess.run([sys.executable, "-c", code], env=env, cwd=REPO, capture_output=True, text=True, timeout=120)
    assert proc.returncode == 0, proc.stderr[-3000:]
    folder, seen_by_numba = proc.stdout.split()
    assert folder == seen_by_numba and f"rotor_rig-{os.getuid()}" in folder
    assert proc.stderr.count("the compiled kernels go to") == 1 and "Traceback" not in proc.stderr
    assert len(proc.stderr.strip().splitlines()) == 1 and "XDG_CACHE_HOME" in proc.stderr
