"""What ``ros2 run PKG EXE`` does, for machines without the ros2 CLI (docs/ros2.md §2):
ament index → package prefix → the one executable named EXE under PREFIX/lib/PKG/."""

from __future__ import annotations

import os
from pathlib import Path

from ament_index_python.packages import get_package_prefix


def resolve_executable(package: str, executable: str) -> Path:
    prefix = Path(get_package_prefix(package))
    base = prefix / "lib" / package
    matches = []
    for dirpath, dirnames, filenames in os.walk(base):
        dirnames[:] = [d for d in dirnames if not d.startswith(".")]
        for name in filenames:
            path = Path(dirpath) / name
            if name == executable and os.access(path, os.X_OK):
                matches.append(path)
    if len(matches) != 1:
        raise LookupError(f"{len(matches)} executables named {executable!r} in {base}")
    return matches[0]


if __name__ == "__main__":  # python ros2run.py PKG EXE [args…]: resolve, then exec
    import sys

    exe = resolve_executable(sys.argv[1], sys.argv[2])
    os.execv(str(exe), [str(exe), *sys.argv[3:]])
