"""The engine's compiled kernels, made ready before a rig starts (docs/engine.md §5).

numba compiles a kernel on its first call and keeps it in its on-disk cache; on a fresh
install that first call takes a minute or more per integrator, and it cannot be interrupted:
numba's compiler swallows the ``KeyboardInterrupt`` that Ctrl-C raises and carries on. So the
compiling is done by a child process (``python -m rotor_rig.engine.kernels CONFIG``), which the
caller logs and stops (and itself) on a stop request. The child takes this package copy's
compile lock in the cache folder (one compile of a copy at a time: numba's index files are
read, changed and written back, so two compiles at once lose each other's entries; numba files
each source folder's kernels apart, so another copy of the same sources — a second checkout, a
colcon install — compiles beside it, never waiting for it), builds the configured rig and advances it one
step, then runs itself again in a fresh process (``exec``, the lock kept) until a pass loads
every kernel from the cache with nothing compiled and every loaded kernel the one its file is
named for. Only that pass writes the ready stamp, which records a digest of each cache file the
rig's kernels came from (index ``.nbi`` and data ``.nbc``): a file removed, cut short, changed
or swapped since makes the stamp void, and the next start goes through the child again; with
it valid, a start loads the cached kernels in its own process without compiling. A cache that
does not load (damaged files, another kernel's code under a kernel's name, an error in the
step with kernels loaded) is named, its files removed and compiled again in the child. The
child runs the caller's copy of the package (``python -P``, the caller's package first on
``PYTHONPATH``), never one that the working folder happens to hold.

Examples
--------
>>> ready = ensure_compiled({"linearly_implicit_euler": "config/fast.yaml"}, log=print)   # doctest: +SKIP
"""

from __future__ import annotations

import errno
import fcntl
import gc
import glob
import hashlib
import io
import json
import os
import pickletools
import queue
import signal
import stat
import subprocess
import sys
import threading
import time
from collections.abc import Callable, Iterable, Iterator
from contextlib import contextmanager
from pathlib import Path

import numba

__all__ = ["CompileFailed", "CompilerNotStarted", "cache_problems", "clear_cache", "compile_kernels",
           "compile_lock", "compile_lock_path", "ensure_compiled", "kernels_ready"]

POLL = 0.1        # s (wall): how often the caller looks at its stop request while a child compiles
PROGRESS = 15.0   # s (wall): how often it says that the compile is still running
PACKAGE_MARK = "ROTOR_RIG_COMPILE_PACKAGE"   # the package folder the compiling child must import
CACHE_SUFFIXES = (".nbi", ".nbc")            # numba's index and data files
LOCK_PATTERN = ".compile-{key}.lock"         # in the cache folder: one compile of a package copy at a time
PASSES = 6        # a child's passes at most: compile, check; after a cache that did not load, again
MODULE = __spec__.name if __spec__ is not None else __name__   # this module's name, also as ``-m`` main
COMPILED, LOADED = "compiled", "loaded"      # what a pass did


class CompileFailed(RuntimeError):
    """The kernels could not be made ready (the message: one line, what failed)."""


class CompilerNotStarted(CompileFailed):
    """The compiling child process could not be started (an interpreter that is not there or may
    not be run): bad input of the installation, exit code 2 where a command meets it."""


def _package() -> Path:
    return Path(__file__).resolve().parents[1]


def _cache_dir() -> Path:
    return Path(numba.config.CACHE_DIR)


def _copy_key() -> str:
    """A short hash of this package copy's location (its compile lock's and ready stamps' key)."""
    return hashlib.sha1(str(_package()).encode()).hexdigest()[:16]


def _own_subfolders() -> set[str]:
    """The cache subfolders that numba gives this package copy's kernels: one per source folder,
    named by the folder's name and a hash of its absolute path (numba's cache locator), for the
    path as imported and as resolved. Another copy's kernels, in the same cache folder, are in
    folders of their own."""
    from numba.core.caching import _CacheLocator

    names = set()
    for top in {Path(os.path.abspath(__file__)).parents[1], _package()}:
        for folder in {top, *(p for p in top.rglob("*") if p.is_dir())}:
            names.add(_CacheLocator.get_suitable_cache_subpath(str(folder / "x.py")))
    return names


def _cache_files() -> list[Path]:
    """This package copy's kernel cache files (index and data) in this version's cache folder."""
    root = _cache_dir()
    if not root.is_dir():
        return []
    own = _own_subfolders()
    return sorted(p for p in root.rglob("*")
                  if p.suffix in CACHE_SUFFIXES and p.relative_to(root).parts[0] in own)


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
    """The damaged files of this package copy's kernel cache (path → what is wrong): an index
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
    """Remove this package copy's compiled kernels and ready stamps of this version
    (``rotor-rig compile --force``), under its compile lock (a compile of this copy under way is
    waited for; another copy's kernels are left); returns how many files went."""
    with compile_lock():
        gone = 0
        for path in [*_cache_files(), *_cache_dir().glob(f"ready-*-{_stamp_key()}")]:
            path.unlink(missing_ok=True)
            gone += 1
        return gone


def _stamp_key() -> str:
    from .. import KERNEL_SOURCE_DIGEST

    return hashlib.sha1(f"{_package()}\0{KERNEL_SOURCE_DIGEST}".encode()).hexdigest()[:16]


def _stamp(integrator: str) -> Path:
    """The file that says ``integrator``'s kernels of this package copy load from the cache."""
    return _cache_dir() / f"ready-{integrator}-{_stamp_key()}"


def _digest(path: Path) -> str | None:
    try:
        return hashlib.sha1(path.read_bytes()).hexdigest()
    except OSError:
        return None


def _name(path: Path) -> str:
    """A cache file's name in a stamp: relative to the cache folder (a copied folder keeps its stamps)."""
    try:
        return str(path.relative_to(_cache_dir()))
    except ValueError:
        return str(path)


def kernels_ready(integrator: str) -> bool:
    """True once a compiling child has loaded every kernel of ``integrator`` (``simulation.integrator``)
    of this package copy from the cache, nothing compiled, and each cache file they came from is
    still there with the same bytes (a file removed, cut short, changed or swapped makes it False:
    the start goes through the child again, not compiling in the caller)."""
    try:
        files = json.loads(_stamp(integrator).read_text())["files"]
        return bool(files) and all(_digest(_cache_dir() / name) == sha for name, sha in files.items())
    except (OSError, ValueError, KeyError, TypeError, AttributeError):   # none, or one of an older layout
        return False


# ---- the compiling child ------------------------------------------------------------------------

def _say(line: str) -> None:
    """A line for the caller's log (the child's stdout is read by :func:`ensure_compiled`)."""
    print(line, flush=True)


def _dispatchers() -> list:
    """Every numba dispatcher of this process (the package's kernels and any they brought)."""
    from numba.core.dispatcher import Dispatcher

    return [obj for obj in gc.get_objects() if isinstance(obj, Dispatcher)]


def _kernel_name(disp) -> str:
    func = disp.py_func
    return f"{func.__module__}.{func.__qualname__}"


def _files_of(disp) -> list[Path] | None:
    """The cache files of one kernel: its index and its data files (None: numba's layout unknown)."""
    try:
        index = Path(disp._cache._cache_file._index_path)
    except AttributeError:
        return None
    return [index, *sorted(index.parent.glob(glob.escape(index.stem) + ".*.nbc"))]


def _foreign(disp) -> bool:
    """Whether a kernel loaded from the cache holds another kernel's code (a data file swapped)."""
    func = disp.py_func
    return any(getattr(cres.fndesc, "qualname", func.__qualname__) != func.__qualname__
               or getattr(cres.fndesc, "modname", func.__module__) != func.__module__
               for cres in disp.overloads.values())


def _remove(files: Iterable[Path]) -> None:
    for path in files:
        path.unlink(missing_ok=True)


def _step(config_path: str) -> str:
    """Build a rig from ``config_path``, advance it one step and take the step back; then call
    the kernel of the streams a scenario may switch on whatever this one does (the sensor's
    resonance and the background's filters: :func:`~rotor_rig.engine.sensors.biquad_filter`),
    so that the stamp of one integrator vouches for every rig on it (a start of the live
    preset after ``rotor-rig compile`` of the paper and fast presets compiled it in its own
    process)."""
    import numpy as np

    from ..config import load_config
    from .engine import Engine
    from .sensors import biquad_filter

    cfg = load_config(config_path)
    engine = Engine(cfg)
    snap = engine.snapshot()
    engine.advance(engine.h)
    engine.energy()
    engine.restore(snap)
    biquad_filter(np.array([1.0, 0.0, 0.0]), np.array([1.0, 0.0, 0.0]), np.zeros((1, 1)), np.zeros((2, 1)))
    return cfg.simulation.integrator


def _pass(config_path: str, last: bool) -> str:
    """One pass of the child: the rig's kernels compiled or loaded. Returns LOADED (every kernel
    from the cache, nothing compiled, each the kernel its file is named for: the stamp written)
    or COMPILED (something compiled, or a cache that did not load said and removed: run a fresh
    pass); raises CompileFailed where a further pass cannot help."""
    from numba.core import event

    t0 = time.monotonic()
    failure: Exception | None = None
    with event.install_recorder("numba:compile") as compiles:
        try:
            integrator = _step(config_path)
        except Exception as exc:   # a kernel of another kernel's code fails in any way
            failure = exc
    compiled = sorted({_kernel_name(ev.data["dispatcher"]) for _, ev in compiles.buffer if ev.is_start})
    loaded = [d for d in _dispatchers() if sum(d.stats.cache_hits.values())]
    foreign = [d for d in loaded if _foreign(d)]
    for disp in foreign:
        files = _files_of(disp) or []
        _say(f"the kernel cache of {_kernel_name(disp)} ({files[0] if files else '?'} and its data files) holds "
             "another kernel's code: removed, compiled again")
        _remove(files)
    if foreign:
        return COMPILED
    if failure is not None:
        why = f"{type(failure).__name__}: {str(failure).splitlines()[0] if str(failure) else ''}".rstrip(": ")
        if not loaded or last:
            raise CompileFailed(why) from failure
        _say(f"the kernel cache in {_cache_dir()} does not load ({why}): the {len(loaded)} loaded kernels' files "
             "removed, compiled again")
        for disp in loaded:
            _remove(_files_of(disp) or _cache_files())
        return COMPILED
    if compiled:
        _say(f"compiled {len(compiled)} kernels in {time.monotonic() - t0:.0f} s; checking that they load from the "
             "cache")
        if last:
            raise CompileFailed(f"kernels compiled again in a fresh process, not loaded from {_cache_dir()} "
                                f"(not cached? the folder not writable?): {', '.join(compiled[:5])}")
        return COMPILED
    files: dict[str, str] = {}
    for disp in loaded:
        for path in _files_of(disp) or _cache_files():
            sha = _digest(path)
            if sha is not None:
                files[_name(path)] = sha
    stamp = _stamp(integrator)
    tmp = stamp.with_name(f".{stamp.name}.{os.getpid()}")
    tmp.write_text(json.dumps({"config": config_path, "package": str(_package()), "files": files}) + "\n")
    os.replace(tmp, stamp)
    return LOADED


def compile_kernels(config_path: str) -> tuple[str, float]:
    """Compile (or load) every kernel a rig from ``config_path`` runs in this process (build its
    :class:`~rotor_rig.engine.engine.Engine`, advance it one step, take the step back); returns
    the integrator and the wall seconds taken. It marks nothing ready: only a pass that loads
    every kernel from the cache does (the child of :func:`ensure_compiled`)."""
    t0 = time.monotonic()
    return _step(config_path), time.monotonic() - t0


def compile_lock_path(cache: Path | None = None) -> Path:
    """This package copy's compile lock in the cache folder ``cache`` (default: numba's, this
    version's): ``.compile-<hash of the copy's location>.lock``. The lock is per copy, not per
    cache folder: a copy's kernels live in cache subfolders of their own (numba names them by
    their source folder's path), so two copies' compiles never touch one file, and a second
    checkout or install of the same sources compiles without waiting for the first."""
    return (_cache_dir() if cache is None else cache) / LOCK_PATTERN.format(key=_copy_key())


@contextmanager
def compile_lock() -> Iterator[Path]:
    """Hold this package copy's compile lock (:func:`compile_lock_path`) for the ``with`` block,
    waiting, said, while another compile of this copy holds it; yields the lock's path."""
    fd = _lock(None)
    try:
        yield compile_lock_path()
    finally:
        os.close(fd)


def _lock(fd: int | None) -> int:
    """This package copy's compile lock (``flock`` on :func:`compile_lock_path`, opened without
    following a link and checked to be this user's regular file), waited for if another compile
    of this copy holds it."""
    if fd is not None:
        return fd
    root = _cache_dir()
    root.mkdir(parents=True, exist_ok=True)
    path = compile_lock_path(root)
    try:
        fd = os.open(path, os.O_RDWR | os.O_CREAT | os.O_NOFOLLOW | os.O_CLOEXEC, 0o600)
    except OSError as exc:
        raise CompileFailed(f"cannot open the compile lock {path}: {exc.strerror or exc}") from None
    info = os.fstat(fd)
    if not stat.S_ISREG(info.st_mode) or info.st_uid != os.geteuid():
        os.close(fd)
        raise CompileFailed(f"the compile lock {path} is not a file of this user (uid {info.st_uid}): remove it")
    try:
        fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
    except OSError as exc:
        if exc.errno not in (errno.EAGAIN, errno.EACCES):
            raise
        _say(f"waiting for the compile under way in {root} to finish (this package copy's, {_package()})")
        fcntl.flock(fd, fcntl.LOCK_EX)
    return fd


def _child(config_path: str, passes: int, lock_fd: int | None) -> int:
    """The child's work: the lock, damaged files said and removed, a pass; after a compile, the
    same command again in a fresh process (``exec``: the same pid, the lock kept)."""
    fd = _lock(lock_fd)
    if passes == 0:
        from ..config import load_config

        if kernels_ready(load_config(config_path).simulation.integrator):   # made ready while we waited
            return 0
        for path, why in cache_problems().items():
            _say(f"the kernel cache file {path} is damaged ({why}): removed, its kernels are compiled again")
            path.unlink(missing_ok=True)
    if _pass(config_path, last=passes + 1 >= PASSES) == LOADED:
        return 0
    if passes + 1 >= PASSES:
        raise CompileFailed(f"the kernels of {config_path} still do not load from {_cache_dir()} after {PASSES} "
                            "passes")
    os.set_inheritable(fd, True)
    sys.stdout.flush()
    sys.stderr.flush()
    flags = ["-P"] if sys.flags.safe_path else []
    os.execv(sys.executable, [sys.executable, *flags, "-m", MODULE, "--pass", str(passes + 1),
                              "--lock-fd", str(fd), config_path])
    return 1   # not reached


# ---- the caller ---------------------------------------------------------------------------------

def _child_command(path: str) -> tuple[list[str], dict[str, str]]:
    """The compiling child's command line and environment: this very package copy (``-P``: no
    working folder on the path; the package's parent folder first on ``PYTHONPATH``)."""
    package = _package()
    env = dict(os.environ)
    env["PYTHONPATH"] = os.pathsep.join([str(package.parent), *filter(None, [env.get("PYTHONPATH")])])
    env[PACKAGE_MARK] = str(package)
    return [sys.executable, "-P", "-m", MODULE, path], env


def _read_lines(stream, name: str, lines: queue.Queue) -> None:
    for line in iter(stream.readline, ""):
        lines.put((name, line.rstrip("\n")))


def _run_children(todo: dict[str, str], log: Callable[[str], None], stop_requested: Callable[[], bool],
                  t0: float, names: str) -> list[str] | None:
    """One child per integrator of ``todo``, all at once (they take the cache's lock in turn),
    their lines relayed to ``log``; returns the failures (``name: last line``), None if stopped."""
    import tempfile

    children = {}
    lines: queue.Queue = queue.Queue()
    failures = []
    stopped = False

    def relay() -> None:
        while True:
            try:
                name, line = lines.get_nowait()
            except queue.Empty:
                return
            log(f"{name}: {line}" if len(todo) > 1 else line)

    try:
        for name, path in todo.items():
            err = tempfile.TemporaryFile(mode="w+")
            command, env = _child_command(path)
            try:
                child = subprocess.Popen(command, stdin=subprocess.DEVNULL, stdout=subprocess.PIPE, stderr=err,
                                         text=True, env=env)
            except OSError as exc:
                err.close()
                raise CompilerNotStarted(f"cannot start the compiling child {command[0]}: "
                                         f"{exc.strerror or exc}") from None
            reader = threading.Thread(target=_read_lines, args=(child.stdout, name, lines), daemon=True)
            reader.start()
            children[name] = (child, err, reader)
        said = time.monotonic()
        while any(child.poll() is None for child, _, _ in children.values()):
            relay()
            if stop_requested():
                stopped = True
                return None
            time.sleep(POLL)
            if time.monotonic() - said >= PROGRESS:
                said = time.monotonic()
                log(f"still compiling the {names} kernels ({said - t0:.0f} s)")
    finally:
        for name, (child, err, reader) in children.items():
            if child.poll() is None:
                child.terminate()
                try:
                    child.wait(timeout=5.0)
                except subprocess.TimeoutExpired:
                    child.kill()
                    child.wait()
            reader.join(timeout=5.0)
            err.seek(0)
            text = err.read().strip()
            err.close()
            if child.returncode != 0:
                failures.append(f"{name}: {text.splitlines()[-1] if text else f'exit code {child.returncode}'}")
        if not stopped:
            relay()
    return failures


def ensure_compiled(configs: dict[str, str], log: Callable[[str], None],
                    stop_requested: Callable[[], bool] = lambda: False) -> bool:
    """Make the kernels of each integrator of ``configs`` (integrator → a config path that uses
    it) ready: nothing to do for those :func:`kernels_ready`, the others through one child
    process each (compiled there, then loaded there from the cache to prove that they load),
    logging through ``log`` before, every ``PROGRESS`` s, what the children say, and after.
    Returns False (every child stopped, nothing left behind but numba's complete cache files) as
    soon as ``stop_requested()``; raises :class:`CompilerNotStarted` when a child cannot be
    started, :class:`CompileFailed` with a failed child's last line. Nothing compiles in this
    process: when it returns True, each kernel loads here from the cache."""
    todo = {name: path for name, path in configs.items() if not kernels_ready(name)}
    if not todo:
        return True
    names = " and ".join(todo)
    log(f"compiling the {names} kernels in a child process, or checking that they load from the cache (the "
        "first start after an install: about a minute on an idle core; `rotor-rig compile` does it at install time)")
    t0 = time.monotonic()
    for _ in range(2):   # a later child's compile may have rewritten an index an earlier one vouched for
        failures = _run_children(todo, log, stop_requested, t0, names)
        if failures is None or stop_requested():
            return False
        if failures:
            raise CompileFailed("compiling the kernels failed: " + "; ".join(failures))
        todo = {name: path for name, path in todo.items() if not kernels_ready(name)}
        if not todo:
            log(f"compiled the {names} kernels in {time.monotonic() - t0:.0f} s (cached for later starts)")
            return True
    raise CompileFailed("compiling the kernels failed: " + "; ".join(
        f"{name}: exit code 0 without a valid ready stamp {_stamp(name)}" for name in todo))


def main(argv: list[str] | None = None) -> int:
    """``python -m rotor_rig.engine.kernels CONFIG``: make a rig's kernels ready (the child of
    :func:`ensure_compiled`; Ctrl-C ignored, its caller stops it with SIGTERM, left at its default)."""
    args = sys.argv[1:] if argv is None else argv
    passes, lock_fd = 0, None
    try:
        while len(args) > 1 and args[0] in ("--pass", "--lock-fd"):
            if args[0] == "--pass":
                passes = int(args[1])
            else:
                lock_fd = int(args[1])
            args = args[2:]
    except ValueError:
        args = []
    if len(args) != 1:
        print("usage: python -m rotor_rig.engine.kernels CONFIG", file=sys.stderr)
        return 2
    expected = os.environ.get(PACKAGE_MARK)
    if expected and Path(expected) != _package():
        print(f"the compiling child imported {_package()}, not its caller's {expected}", file=sys.stderr)
        return 3
    signal.signal(signal.SIGINT, signal.SIG_IGN)   # a terminal's Ctrl-C is the caller's to handle
    try:
        return _child(args[0], passes, lock_fd)
    except CompileFailed as exc:
        print(exc, file=sys.stderr)
        return 1


if __name__ == "__main__":
    sys.exit(main())
