"""The engine's compiled kernels, made ready before a rig starts (docs/engine.md §5).

numba compiles a kernel on its first call and keeps it in its on-disk cache; on a fresh
install that first call takes a minute or more per integrator, and it cannot be interrupted:
numba's compiler swallows the ``KeyboardInterrupt`` that Ctrl-C raises and carries on. So the
compiling is done by a child process (``python -m rotor_rig.engine.kernels CONFIG``) that
builds the configured rig and advances it one step, while the caller logs its progress and
stops it, and itself, on a stop request. A stamp in the cache folder, named by the integrator,
the package's location and its kernel sources, records a finished compile and the cache's index
files then: with it, and those files there and whole, a start loads the cached kernels in its
own process in well under a second. A cache file cut short, emptied or overwritten (a full
disk, a killed copy) is found before anything loads it (each file's pickle stream walked to its
end, nothing unpickled), said, removed, and compiled again in the child. The child runs the
caller's copy of the package (``python -P``, the caller's package first on ``PYTHONPATH``), never
one that the working folder happens to hold.

Examples
--------
>>> ready = ensure_compiled("config/live.yaml", log=print)   # doctest: +SKIP
"""

from __future__ import annotations

import hashlib
import io
import json
import os
import pickletools
import subprocess
import sys
import tempfile
import time
from collections.abc import Callable
from pathlib import Path

import numba

__all__ = ["cache_problems", "clear_cache", "compile_kernels", "ensure_compiled", "kernels_ready"]

POLL = 0.1        # s (wall): how often the caller looks at its stop request while a child compiles
PROGRESS = 15.0   # s (wall): how often it says that the compile is still running
PACKAGE_MARK = "ROTOR_RIG_COMPILE_PACKAGE"   # the package folder the compiling child must import
CACHE_SUFFIXES = (".nbi", ".nbc")            # numba's index and data files


def _package() -> Path:
    return Path(__file__).resolve().parents[1]


def _cache_dir() -> Path:
    return Path(numba.config.CACHE_DIR)


def _cache_files() -> list[Path]:
    root = _cache_dir()
    return sorted(p for p in root.rglob("*") if p.suffix in CACHE_SUFFIXES) if root.is_dir() else []


def _walk_pickles(data: bytes, count: int) -> None:
    """Walk ``count`` pickle streams of ``data`` to their STOP and the bytes to their end,
    unpickling nothing; raises ValueError on a stream cut short, an unknown opcode or bytes left."""
    stream = io.BytesIO(data)
    for _ in range(count):
        for _ in pickletools.genops(stream):
            pass
    if stream.read(1):
        raise ValueError("bytes after the last pickle")


def cache_problems() -> dict[Path, str]:
    """The damaged files of this version's kernel cache (path → what is wrong): an index
    (``.nbi``: numba's version, then the source stamp and overloads) or a data file (``.nbc``)
    whose pickle streams do not read whole."""
    problems = {}
    for path in _cache_files():
        try:
            _walk_pickles(path.read_bytes(), 2 if path.suffix == ".nbi" else 1)
        except (OSError, ValueError) as exc:
            problems[path] = f"{type(exc).__name__}: {exc}" if str(exc) else type(exc).__name__
    return problems


def clear_cache() -> int:
    """Remove this version's compiled kernels and ready stamps (``rotor-rig compile --force``);
    returns how many files went."""
    gone = 0
    for path in [*_cache_files(), *_cache_dir().glob("ready-*")]:
        path.unlink(missing_ok=True)
        gone += 1
    return gone


def _stamp(integrator: str) -> Path:
    """The file that says ``integrator``'s kernels of this package copy are in the cache."""
    from .. import KERNEL_SOURCE_DIGEST

    key = hashlib.sha1(f"{_package()}\0{KERNEL_SOURCE_DIGEST}".encode()).hexdigest()[:16]
    return _cache_dir() / f"ready-{integrator}-{key}"


def kernels_ready(integrator: str) -> bool:
    """True once :func:`compile_kernels` has finished for ``integrator`` (``simulation.integrator``)
    with this package's sources and cache folder, and every index file the compile left is still
    there (a cache emptied by hand is compiled again in the child, not silently in the caller)."""
    try:
        files = json.loads(_stamp(integrator).read_text())["index_files"]
    except (OSError, ValueError, KeyError, TypeError):   # none, or one of an older layout
        return False
    return bool(files) and all((_cache_dir() / f).is_file() for f in files)


def compile_kernels(config_path: str) -> tuple[str, float]:
    """Compile (or load) every kernel a rig from ``config_path`` runs: build its
    :class:`~rotor_rig.engine.engine.Engine` (the start state's kernels), advance it one step
    (the integrator's, the recording's and the decimators'), take the step back. Marks the
    integrator ready; returns its name and the wall seconds taken."""
    from ..config import load_config
    from .engine import Engine

    t0 = time.monotonic()
    cfg = load_config(config_path)
    engine = Engine(cfg)
    snap = engine.snapshot()
    engine.advance(engine.h)
    engine.energy()
    engine.restore(snap)
    stamp = _stamp(cfg.simulation.integrator)
    stamp.parent.mkdir(parents=True, exist_ok=True)
    index = [str(p.relative_to(_cache_dir())) for p in _cache_files() if p.suffix == ".nbi"]
    tmp = stamp.with_name(f".{stamp.name}.{os.getpid()}")
    tmp.write_text(json.dumps({"config": config_path, "package": str(_package()), "index_files": index}) + "\n")
    os.replace(tmp, stamp)
    return cfg.simulation.integrator, time.monotonic() - t0


def _remove_damaged(log: Callable[[str], None]) -> None:
    """Say and remove what :func:`cache_problems` finds (and every ready stamp: what they vouched
    for is gone), so that the child compiles those kernels again."""
    problems = cache_problems()
    if not problems:
        return
    for path, why in problems.items():
        log(f"the kernel cache file {path} is damaged ({why}): removed, its kernels are compiled again")
        path.unlink(missing_ok=True)
    for stamp in _cache_dir().glob("ready-*"):
        stamp.unlink(missing_ok=True)


def _child_command(path: str) -> tuple[list[str], dict[str, str]]:
    """The compiling child's command line and environment: this very package copy (``-P``: no
    working folder on the path; the package's parent folder first on ``PYTHONPATH``)."""
    package = _package()
    env = dict(os.environ)
    env["PYTHONPATH"] = os.pathsep.join([str(package.parent), *filter(None, [env.get("PYTHONPATH")])])
    env[PACKAGE_MARK] = str(package)
    return [sys.executable, "-P", "-m", __name__, path], env


def ensure_compiled(configs: dict[str, str], log: Callable[[str], None],
                    stop_requested: Callable[[], bool] = lambda: False) -> bool:
    """Make the kernels of each integrator of ``configs`` (integrator → a config path that uses
    it) ready: nothing to do for those :func:`kernels_ready`, the others compiled in one child
    process each, all at once (on two cores the two integrators take the time of one),
    logging through ``log`` before, every ``PROGRESS`` s and after. Returns False (every child
    stopped, nothing left behind but numba's complete cache files) as soon as
    ``stop_requested()``; raises RuntimeError with a failed child's last line."""
    _remove_damaged(log)
    todo = {name: path for name, path in configs.items() if not kernels_ready(name)}
    if not todo:
        return True
    names = " and ".join(todo)
    log(f"compiling the {names} kernels (the first start after an install: about a minute on an idle core; "
        "`rotor-rig compile` does it at install time)")
    t0 = time.monotonic()
    children = {}
    try:
        for name, path in todo.items():
            err = tempfile.TemporaryFile(mode="w+")
            command, env = _child_command(path)
            children[name] = (subprocess.Popen(command, stdin=subprocess.DEVNULL, stdout=subprocess.DEVNULL,
                                               stderr=err, text=True, env=env), err)
        said = t0
        while any(child.poll() is None for child, _ in children.values()):
            if stop_requested():
                return False
            time.sleep(POLL)
            if time.monotonic() - said >= PROGRESS:
                said = time.monotonic()
                log(f"still compiling the {names} kernels ({said - t0:.0f} s)")
    finally:
        failures = []
        for name, (child, err) in children.items():
            if child.poll() is None:
                child.terminate()
                try:
                    child.wait(timeout=5.0)
                except subprocess.TimeoutExpired:
                    child.kill()
                    child.wait()
            err.seek(0)
            text = err.read().strip()
            err.close()
            if child.returncode != 0 or not kernels_ready(name):
                why = (text.splitlines()[-1] if text else f"exit code {child.returncode}" if child.returncode
                       else f"exit code 0 without its ready stamp {_stamp(name)}")
                failures.append(f"{name}: {why}")
    if failures and not stop_requested():
        raise RuntimeError("compiling the kernels failed: " + "; ".join(failures))
    log(f"compiled the {names} kernels in {time.monotonic() - t0:.0f} s (cached for later starts)")
    return True


def main(argv: list[str] | None = None) -> int:
    """``python -m rotor_rig.engine.kernels CONFIG``: compile a rig's kernels (the child of
    :func:`ensure_compiled`; stopped by SIGTERM, which it leaves at its default)."""
    args = sys.argv[1:] if argv is None else argv
    if len(args) != 1:
        print("usage: python -m rotor_rig.engine.kernels CONFIG", file=sys.stderr)
        return 2
    expected = os.environ.get(PACKAGE_MARK)
    if expected and Path(expected) != _package():
        print(f"the compiling child imported {_package()}, not its caller's {expected}", file=sys.stderr)
        return 3
    compile_kernels(args[0])
    return 0


if __name__ == "__main__":
    sys.exit(main())
