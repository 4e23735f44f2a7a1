"""Read a run-to-failure series (docs/datasets.md §6) into arrays, the way prognostics users read
IMS or PRONOSTIA: one row per snapshot, in order of running time.

    >>> from rotor_rig.jobs.series_loader import load_series
    >>> s = load_series("data/run_to_failure")                 # doctest: +SKIP
    >>> s.time.shape, s.signal.shape, s.rul.shape              # doctest: +SKIP
    ((31,), (31, 12800), (31,))
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from .dataset_export import read_run

__all__ = ["Series", "load_series"]


@dataclass(frozen=True)
class Series:
    """A series' snapshots: ``time`` running time (s), ``signal`` (snapshots, samples) of one
    accelerometer channel (m/s²), ``rul`` remaining life (s), ``width`` the defect's width (m; 0
    healthy), ``sample_rate`` (Hz), ``channel``, ``files`` and each snapshot's ``metadata``."""
    time: NDArray[np.float64]
    signal: NDArray[np.float64]
    rul: NDArray[np.float64]
    width: NDArray[np.float64]
    sample_rate: float
    channel: str
    files: tuple[str, ...]
    metadata: tuple[dict[str, Any], ...]

    @property
    def failure_time(self) -> float:
        """Running time (s) at which the series' failure criterion is met."""
        return float(self.metadata[0]["failure_time"])


def load_series(folder: str | Path, channel: str = "bearing1_90deg_radial") -> Series:
    """The snapshots of the series in ``folder`` (its run files with a ``snapshot`` label),
    sorted by running time; ``channel`` one of the accelerometer's channel names. ValueError if
    the folder holds no series, or snapshots of more than one series or sample rate."""
    folder = Path(folder)
    rows = []
    for path in sorted([*folder.glob("*.h5"), *folder.glob("*.mat")]):
        meta, streams = read_run(path)
        if "snapshot" not in meta:
            continue
        acc = streams["accelerometer"]
        if channel not in acc["channels"]:
            raise ValueError(f"{path.name}: no channel {channel!r}; channels: {', '.join(acc['channels'])}")
        rows.append((float(meta["running_time"]), path.name, meta, acc))
    if not rows:
        raise ValueError(f"{folder}: no run-to-failure snapshots (run files with a 'snapshot' label)")
    rows.sort(key=lambda r: r[0])
    if len({r[2]["failure_time"] for r in rows}) != 1 or len({r[3]["rate"] for r in rows}) != 1:
        raise ValueError(f"{folder}: snapshots of more than one series or sample rate")
    n = min(np.shape(r[3]["data"])[0] for r in rows)
    signal = np.stack([np.asarray(r[3]["data"])[:n, r[3]["channels"].index(channel)] for r in rows])
    return Series(time=np.array([r[0] for r in rows]), signal=signal,
                  rul=np.array([float(r[2]["rul"]) for r in rows]),
                  width=np.array([float(r[2]["fault_width"]) for r in rows]),
                  sample_rate=float(rows[0][3]["rate"]), channel=channel,
                  files=tuple(r[1] for r in rows), metadata=tuple(r[2] for r in rows))
