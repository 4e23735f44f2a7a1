"""rotor_rig: a ROS 2 emulation of a rotor–bearing test rig (docs/architecture.md)."""

from __future__ import annotations

import hashlib
import os
from pathlib import Path

KERNEL_PACKAGES = ("model", "engine")   # where the numba kernels live (and all they read at compile time)


def _numba_cache_dir() -> None:
    """Key numba's on-disk cache to this package's source (docs/engine.md §5).

    numba re-validates a cached kernel against its own file only, not against the kernels it
    calls in other files: after an edit or an update, a kernel would run the old code of its
    callees. A cache folder named by a hash of every source file of the packages that hold
    jitted kernels (``model/``, ``engine/``) cannot be stale; editing the nodes, the analysis
    or the CLI keeps the compiled kernels. ``NUMBA_CACHE_DIR`` set by the user wins."""
    if os.environ.get("NUMBA_CACHE_DIR"):
        return
    import numba

    root = Path(__file__).resolve().parent
    digest = hashlib.sha1()
    for path in sorted(p for sub in KERNEL_PACKAGES for p in (root / sub).rglob("*.py")):
        digest.update(path.relative_to(root).as_posix().encode())
        digest.update(path.read_bytes())
    base = Path(os.environ.get("XDG_CACHE_HOME") or Path.home() / ".cache") / "rotor_rig" / "numba"
    here = base / digest.hexdigest()[:16]
    numba.config.CACHE_DIR = str(here)
    _prune(base, keep=here)


def _prune(base: Path, keep: Path, versions: int = 4) -> None:
    """Remove all but the ``versions`` most recently created cache folders (other source versions)."""
    import shutil

    try:
        old = sorted((p for p in base.iterdir() if p.is_dir() and p != keep), key=lambda p: p.stat().st_mtime)
    except OSError:
        return
    for path in old[:max(0, len(old) - (versions - 1))]:
        shutil.rmtree(path, ignore_errors=True)


_numba_cache_dir()
