"""SIGINT and SIGTERM as a flag, for every node and job of the package (no ROS here)."""

from __future__ import annotations

import signal

__all__ = ["StopSignal"]


class StopSignal:
    """SIGINT and SIGTERM as a flag: the process stops between callbacks, never inside one.

    rclpy's own handlers shut the context down from the signal, under a timer that may be
    publishing at that moment ("publisher's context is invalid"); this one only records the
    signal, and the spinning loop ends, tears down and exits 0.
    """

    def __init__(self) -> None:
        self.signum: int | None = None

    def install(self) -> StopSignal:
        for sig in (signal.SIGINT, signal.SIGTERM):
            signal.signal(sig, self._record)
        return self

    def _record(self, signum: int, frame: object) -> None:
        self.signum = signum

    @property
    def requested(self) -> bool:
        return self.signum is not None
