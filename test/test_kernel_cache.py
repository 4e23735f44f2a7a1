"""numba's on-disk cache of the engine's kernels, across processes (docs/engine.md §5): "ready"
only once a child loaded every kernel from the cache, the stamp void when a file it came from is
removed or changed; a damaged cache, or one holding another kernel's code, said and compiled
again in the stoppable child; one compile at a time per package copy (another copy
of the same sources never waits for it); a start that compiles nothing in
its own process; ``rotor-rig compile --force``; a compiling child that cannot start; the child
importing its caller's copy of the package whatever the working folder holds; no writable home.

Each test works on a copy of a cache compiled for this module (``NUMBA_CACHE_DIR`` of its own:
seeded from this tree's cache folder, then ``rotor-rig compile`` of the fast preset into it),
never on the shared one."""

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
STEPS = "linearly_implicit_euler.linearly_implicit_euler_steps-*"   # the fast preset's stepper's cache files
FIR = "sensors.fir_decimate-*"                                        # the decimators' (quick to compile)
REC = "recording.record_step-*"                                       # the recorder's (quick too)
BIQUAD = "sensors.biquad_filter-*"                                    # the sensor resonance's and background's


def own_subfolders() -> set[str]:
    """The cache subfolders of this checkout's kernels: numba files a kernel's cache under a folder
    named by its source folder's path (``engine_<sha1 of the path>``), so a cache that another
    checkout of the same sources compiled into holds that checkout's folders too — a test must
    damage, and count, this checkout's."""
    from numba.core.caching import _CacheLocator

    return {_CacheLocator.get_suitable_cache_subpath(str(REPO / "rotor_rig" / sub / "x.py"))
            for sub in ("engine", "model")}

# a start as the sim node makes one: the kernels made ready, then an engine built and stepped
# here; prints how many kernels this process compiled (numba's compile events)
START = """
import sys
from numba.core import event
from rotor_rig.config import load_config
from rotor_rig.engine.engine import Engine
from rotor_rig.engine.kernels import ensure_compiled
cfg = load_config({config!r})
with event.install_recorder("numba:compile") as rec:
    ready = ensure_compiled({{cfg.simulation.integrator: {config!r}}}, lambda line: print("log:", line, flush=True))
    engine = Engine(cfg)
    engine.advance(10 * engine.h)
print("ready", ready, "compiled_here", sum(1 for _, ev in rec.buffer if ev.is_start))
"""


@pytest.fixture(scope="module")
def compiled_cache(tmp_path_factory) -> Path:
    """A cache folder of this module's own, the fast preset's kernels ready in it: this tree's
    cache copied (nothing compiled if it holds them), then ``rotor-rig compile`` into the copy."""
    import numba

    dst = tmp_path_factory.mktemp("kernels") / "numba"
    src = Path(numba.config.CACHE_DIR)
    own = own_subfolders()
    skipped = shutil.ignore_patterns(".compile*.lock", ".ready-*", "*.tmp.*")

    def ignore(folder: str, names: list[str]) -> set[str]:
        """Another's compile may be writing there (its temporary files, a file gone: skipped), and
        another checkout's kernel folders are not this one's (skipped)."""
        top = Path(folder) == src
        return set(skipped(folder, names)) | {n for n in names if top and (src / n).is_dir() and n not in own}

    if src.is_dir():
        shutil.copytree(src, dst, ignore=ignore, copy_function=copy_if_there)
    dst.mkdir(parents=True, exist_ok=True)
    proc = subprocess.run([sys.executable, "-m", "rotor_rig", "compile", "--config", FAST], env=env_with(dst),
                          cwd=REPO, capture_output=True, text=True, timeout=500)
    assert proc.returncode == 0 and f"{LIE}: ready" in proc.stdout, proc.stdout + proc.stderr[-3000:]
    return dst


@pytest.fixture()
def cache_copy(compiled_cache, tmp_path) -> Path:
    """A copy of this module's compiled kernels, to damage."""
    assert any(compiled_cache.glob(f"ready-{LIE}-*")), f"no compiled {LIE} kernels in {compiled_cache}"
    dst = tmp_path / "numba"
    shutil.copytree(compiled_cache, dst)
    return dst


def copy_if_there(src: str, dst: str) -> None:
    try:
        shutil.copy2(src, dst)
    except FileNotFoundError:
        pass


def env_with(cache: Path) -> dict[str, str]:
    return {**os.environ, "NUMBA_CACHE_DIR": str(cache)}


def python(code: str, cache: Path, timeout: float = 300) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-c", code], env=env_with(cache), cwd=REPO, capture_output=True,
                          text=True, timeout=timeout)


def compile_fast(cache: Path, *flags: str) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "rotor_rig", "compile", *flags, "--config", FAST],
                          env=env_with(cache), cwd=REPO, capture_output=True, text=True, timeout=500)


def start(cache: Path, config: str = FAST) -> subprocess.CompletedProcess:
    """:data:`START` of ``config`` in a process of its own; asserts that it ran."""
    proc = python(START.format(config=config), cache, timeout=500)
    assert proc.returncode == 0, proc.stdout + proc.stderr[-3000:]
    return proc


def compiled_here(proc: subprocess.CompletedProcess) -> tuple[bool, int]:
    """What :data:`START` printed: ready, and how many kernels its own process compiled."""
    words = proc.stdout.split("\n")[-2].split()
    assert words[0] == "ready" and words[2] == "compiled_here", proc.stdout
    return words[1] == "True", int(words[3])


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


def test_a_rig_with_the_streams_its_compile_did_not_run_compiles_nothing_in_its_own_process(cache_copy, tmp_path):
    """The fast preset with the sensor's resonance and the broadband background on (both off in
    the preset that ``rotor-rig compile`` makes ready), their filter kernel compiled by nothing
    yet (its cache files removed): the compile makes it ready too, and the start loads it from
    the cache, compiling nothing in its own process (before: the stamp did not cover it, and the
    live preset, the sim node's default, compiled it at its first start after ``rotor-rig
    compile``, in its own process, deaf to Ctrl-C)."""
    import yaml

    from rotor_rig.config import read_scenario

    data = read_scenario(FAST)
    data["simulation"]["accelerometer_resonance"] = 0.25 * data["simulation"]["accelerometer_rate"]
    data["background"]["broadband_rms"] = 0.5
    variant = tmp_path / "fast_with_streams.yaml"
    variant.write_text(yaml.safe_dump(data))
    for path in cache_copy.rglob(BIQUAD + ".nb?"):   # as on a fresh install: compiled by nothing yet
        path.unlink()
    proc = compile_fast(cache_copy)
    assert proc.returncode == 0 and f"{LIE}: ready" in proc.stdout, proc.stdout + proc.stderr[-3000:]
    assert compiled_here(start(cache_copy, str(variant))) == (True, 0)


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
    """``rotor-rig compile --force``: this copy's kernels and stamps of this version removed,
    another copy's kept (its kernels in a subfolder of their own, its stamp naming it), the compile
    under way in its child (said), and a Ctrl-C then ends it, exit 0."""
    import json

    from numba.core.caching import _CacheLocator

    theirs = cache_copy / _CacheLocator.get_suitable_cache_subpath("/elsewhere/rotor_rig/engine/x.py")
    theirs.mkdir()
    (theirs / "steppers.step-1.py311.nbi").write_bytes(b"another copy's index")
    (cache_copy / "ready-linearly_implicit_euler-0123456789abcdef").write_text(
        json.dumps({"package": "/elsewhere/rotor_rig", "files": {}}))
    stamps = {p: json.loads(p.read_text())["package"] for p in cache_copy.glob("ready-*")}
    ours = [p for p, package in stamps.items() if package == str(REPO / "rotor_rig")]
    assert ours and any(cache_copy.rglob("*.nbc"))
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
    assert not any(p.exists() for p in ours)
    assert set(cache_copy.glob("ready-*")) == set(stamps) - set(ours)   # other copies' (one planted here)
    assert (theirs / "steppers.step-1.py311.nbi").read_bytes() == b"another copy's index"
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


@pytest.mark.timeout(600)
def test_removed_data_files_are_compiled_again_in_the_child_and_the_start_compiles_nothing(cache_copy):
    """The decimator's data files removed, its index kept (before: `rotor-rig compile` said
    "ready" in about a second from the index files alone, and the start compiled the kernel in
    its own process, silent and deaf to Ctrl-C): the stamp is void, the child compiles it and
    proves that it loads, and the start then compiles nothing in its own process."""
    for path in cache_copy.rglob(FIR + ".nbc"):
        path.unlink()
    assert any(cache_copy.rglob(FIR + ".nbi"))
    proc = compile_fast(cache_copy)
    assert proc.returncode == 0 and "Traceback" not in proc.stderr, proc.stdout + proc.stderr[-3000:]
    assert "checking that they load from the cache" in proc.stdout and f"{LIE}: ready" in proc.stdout, proc.stdout
    assert any(cache_copy.rglob(FIR + ".nbc"))
    assert compiled_here(start(cache_copy)) == (True, 0)


@pytest.mark.timeout(600)
def test_swapped_data_files_are_found_compiled_again_and_the_rig_runs(cache_copy):
    """The recorder's and the decimator's data files with their contents swapped (before: both
    passed, "ready", and every rig then died, as with the stepper's ``TypeError: euler_work
    expected 2 arguments, got 6``): named as holding another kernel's code, removed and compiled
    again in the child; the rig steps, nothing compiled in its own process."""
    a, b = one(cache_copy, REC + ".1.nbc"), one(cache_copy, FIR + ".1.nbc")
    da, db = a.read_bytes(), b.read_bytes()
    a.write_bytes(db)
    b.write_bytes(da)
    proc = compile_fast(cache_copy)
    assert proc.returncode == 0 and "Traceback" not in proc.stderr, proc.stdout + proc.stderr[-3000:]
    assert "holds another kernel's code" in proc.stdout and f"{LIE}: ready" in proc.stdout, proc.stdout
    assert compiled_here(start(cache_copy)) == (True, 0)


@pytest.mark.timeout(600)
def test_an_interrupted_compile_is_completed_by_the_next_start_in_its_child(cache_copy):
    """Ctrl-C (SIGINT to the process group: the compile and its child) while ``rotor-rig compile``
    compiles the stepper, the recorder and the decimator: it stops, and the next start compiles
    the rest in its stoppable child and proves them loadable; its own process compiles nothing
    (before: the next rig compiled in its own process)."""
    for path in [*(p for k in (STEPS, REC, FIR) for p in cache_copy.rglob(k + ".nb?")), *cache_copy.glob("ready-*")]:
        path.unlink()
    proc = subprocess.Popen([sys.executable, "-m", "rotor_rig", "compile", "--config", FAST],
                            env=env_with(cache_copy), cwd=REPO, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                            text=True, start_new_session=True)
    deadline = time.monotonic() + 300
    while not any(p for k in (STEPS, REC, FIR) for p in cache_copy.rglob(k + ".nbc")) and proc.poll() is None:
        assert time.monotonic() < deadline, "no kernel compiled in 300 s"   # mid-way: a first kernel in
        time.sleep(0.05)
    os.killpg(proc.pid, signal.SIGINT)
    out, err = proc.communicate(timeout=120)
    assert proc.returncode == 0 and "Traceback" not in err, out + err[-3000:]
    assert "stopped" in out and f"{LIE}: ready" not in out, out
    began = start(cache_copy)
    assert "log: compiled" in began.stdout, began.stdout
    assert compiled_here(began) == (True, 0)


@pytest.mark.timeout(600)
def test_an_index_that_lost_its_entry_is_compiled_again_in_the_child(cache_copy):
    """The decimator's index written back without its entry, the data file kept: what two
    compiles at once leave (each reads an index, adds its entry and writes it back; the other
    integrator's overload of a shared kernel won). Before: "ready" (the index file was there) and
    the next rig compiled the kernel in its own process; now the stamp is void, the child
    compiles it and the start compiles nothing."""
    import pickle

    index = one(cache_copy, FIR + ".nbi")
    with index.open("rb") as f:
        version = pickle.load(f)
        source_stamp, overloads = pickle.loads(f.read())
    assert overloads
    with index.open("wb") as f:
        pickle.dump(version, f, protocol=-1)
        f.write(pickle.dumps((source_stamp, {}), protocol=-1))
    began = start(cache_copy)
    assert "log: compiled" in began.stdout, began.stdout
    assert compiled_here(began) == (True, 0)


@pytest.mark.timeout(600)
def test_two_compiles_at_once_take_turns_and_the_start_compiles_nothing(cache_copy):
    """Two ``rotor-rig compile`` on one cache at once, the decimator to compile, while a third
    compile holds this package copy's compile lock (here: this test): both wait, saying so, then take
    turns, both say ready, and the start then compiles nothing in its own process (before: no
    lock, the compiles ran at once, each reading and writing back numba's index files, and the
    next rig compiled in its own process)."""
    import fcntl

    for path in [*cache_copy.rglob(FIR + ".nb?"), *cache_copy.glob("ready-*")]:
        path.unlink()
    from rotor_rig.engine.kernels import compile_lock_path

    fd = os.open(compile_lock_path(cache_copy), os.O_RDWR | os.O_CREAT, 0o600)
    fcntl.flock(fd, fcntl.LOCK_EX)
    procs = [subprocess.Popen([sys.executable, "-m", "rotor_rig", "compile", "--config", FAST],
                              env=env_with(cache_copy), cwd=REPO, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                              text=True) for _ in range(2)]
    lines: list[list[str]] = [[], []]
    readers = [threading.Thread(target=lambda p=proc, s=seen: s.extend(iter(p.stdout.readline, "")), daemon=True)
               for proc, seen in zip(procs, lines, strict=True)]
    for reader in readers:
        reader.start()
    try:
        deadline = time.monotonic() + 200
        while not all(any("waiting for the compile under way" in line for line in seen) for seen in lines):
            assert time.monotonic() < deadline and all(p.poll() is None for p in procs), lines
            time.sleep(0.1)
    finally:
        os.close(fd)   # the lock released: they go on
    for proc, seen, reader in zip(procs, lines, readers, strict=True):
        proc.wait(timeout=500)   # stdout is the reader's (a second reader would take its lines)
        reader.join(timeout=60)
        err = proc.stderr.read()
        assert proc.returncode == 0 and "Traceback" not in err, "".join(seen) + err[-3000:]
        assert any(f"{LIE}: ready" in line for line in seen), seen
    assert compiled_here(start(cache_copy)) == (True, 0)


# takes this package copy's compile lock in the cache folder (NUMBA_CACHE_DIR) and says so;
# holds it until its stdin closes
HOLD_LOCK = """
import sys
from rotor_rig.engine import kernels
with kernels.compile_lock() as path:
    print("locked", path, flush=True)
    sys.stdin.read()
"""


def lock_taker(package_parent: Path, cache: Path) -> subprocess.Popen:
    """A process of the package copy under ``package_parent`` taking its compile lock in ``cache``
    (``python -P``: that copy, whatever the working folder)."""
    env = {**env_with(cache), "PYTHONPATH": str(package_parent)}
    return subprocess.Popen([sys.executable, "-P", "-c", HOLD_LOCK], env=env, cwd=package_parent,
                            stdin=subprocess.PIPE, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)


def said(proc: subprocess.Popen, deadline_s: float = 120.0) -> str:
    """The first line ``proc`` says that names a lock ("locked …" or "waiting …"), or "" if it
    ends or the deadline passes first."""
    lines: list[str] = []
    threading.Thread(target=lambda: lines.extend(iter(proc.stdout.readline, "")), daemon=True).start()
    deadline = time.monotonic() + deadline_s
    while time.monotonic() < deadline and proc.poll() is None:
        for line in list(lines):
            if line.startswith(("locked", "waiting")):
                return line
        time.sleep(0.05)
    return next((line for line in lines if line.startswith(("locked", "waiting"))), "")


def test_a_second_copy_of_the_package_compiles_beside_a_compile_of_the_first(tmp_path):
    """One cache folder, two copies of the same sources (two checkouts, or a checkout and its colcon
    install; numba files each copy's kernels under folders of its own): while this checkout's
    compile holds its lock, the other copy takes its own at once, and a second compile of this
    checkout waits (before: one lock per cache folder, so three fresh clones' compiles ran one
    after another, 7–30 min each under load, and their tests' fixtures timed out queued)."""
    cache = tmp_path / "numba"
    cache.mkdir()
    other = tmp_path / "other"
    shutil.copytree(REPO / "rotor_rig", other / "rotor_rig", ignore=shutil.ignore_patterns("__pycache__"))
    first = lock_taker(REPO, cache)
    takers = [first]
    try:
        held = said(first)
        assert held.startswith("locked"), first.stderr.read() if first.poll() is not None else ""
        beside = lock_taker(other, cache)
        takers.append(beside)
        line = said(beside)
        assert line.startswith("locked") and line != held, (held, line)
        again = lock_taker(REPO, cache)
        takers.append(again)
        assert said(again).startswith("waiting for the compile under way"), "a second compile of one copy must wait"
        locks = sorted(p.name for p in cache.glob(".compile-*.lock"))
        assert len(locks) == 2, locks
    finally:
        for proc in takers:
            proc.stdin.close()
            proc.wait(timeout=60)
            proc.stdout.close()
            proc.stderr.close()
    assert all(proc.returncode == 0 for proc in takers), [proc.returncode for proc in takers]


@pytest.mark.parametrize("command", ["compile", "sim"])
def test_a_compiling_child_that_cannot_start_is_one_line_and_exit_2(cache_copy, tmp_path, command):
    """The interpreter for the child not executable (a broken install; ``sys.executable`` is what
    the child runs), from ``rotor-rig compile`` and from the sim node: one line naming it, exit 2
    (before: a 29-line ``PermissionError`` traceback)."""
    blocked = tmp_path / "python3"
    blocked.write_text("#!/bin/sh\n")
    blocked.chmod(0o644)   # no x bit: execve refuses it even to root
    for stamp in cache_copy.glob("ready-*"):
        stamp.unlink()
    call = (f"from rotor_rig.cli import main\nsys.exit(main(['compile', '--config', {FAST!r}]))" if command == "compile"
            else "from rotor_rig.nodes.sim import main\n"
                 f"sys.exit(main(['sim', '--ros-args', '-p', 'config_file:={FAST}', '-p', 'discovery_wait:=0.0']))")
    proc = python(f"import sys\nsys.executable = {str(blocked)!r}\n{call}", cache_copy)
    assert proc.returncode == 2, proc.stdout + proc.stderr[-3000:]
    problems = [line for line in proc.stderr.splitlines() if "[INFO]" not in line]   # the node logs its start
    assert "Traceback" not in proc.stderr and len(problems) == 1, proc.stderr
    assert f"cannot start the compiling child {blocked}: Permission denied" in problems[0], problems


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
