"""``ros2 run rotor_rig envelope_monitor``: an example condition-monitoring node.

Subscribes to the rig's ``accelerometer`` blocks and ``joint_states``, keeps a sliding
window of one accelerometer channel, and every ``update_period`` simulated seconds computes
its squared-envelope spectrum (band-passed around the outer ring's resonances). The fault
lines come from the *measured* speeds — BPFI = Z (f_shaft − f_cage), BPFO = Z f_cage — so
cage slip does not smear them. On ``/diagnostics`` (``rotor_rig/envelope_monitor``) it
reports each line's amplitude over the spectrum's median floor around it; WARN when a line
exceeds ``threshold`` (inner- or outer-race fault suspected), OK otherwise. A joint state
without finite velocities of the rotor and the cage (another publisher's, positions only) is
skipped and counted (:attr:`EnvelopeMonitor.skipped`).
"""

from __future__ import annotations

import sys
from collections import deque

import numpy as np
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
from rcl_interfaces.msg import ParameterDescriptor
from rclpy.node import Node
from rclpy.qos import QoSProfile
from sensor_msgs.msg import JointState, PointCloud2

from ..analysis.envelope import fault_frequencies, line_to_floor, squared_envelope_spectrum
from .blocks import block_array, stamp, to_seconds
from .common import NAMESPACE, float_param, int_param, joint_speeds, run_node

__all__ = ["EnvelopeMonitor", "main"]



class EnvelopeMonitor(Node):
    """Squared-envelope bearing monitor (module docstring)."""

    def __init__(self, **kwargs) -> None:
        kwargs.setdefault("namespace", NAMESPACE)
        super().__init__("envelope_monitor", **kwargs)
        self.declare_parameter("channel", "bearing1_0deg_radial", ParameterDescriptor(
            description="accelerometer channel to watch (a field of the accelerometer blocks)"))
        self.declare_parameter("bearing", 1, int_param("bearing whose cage speed sets the fault frequencies (1, 2)",
                                                       1, 2))
        self.declare_parameter("balls", 8, int_param("number of balls Z", 3, 64))
        self.declare_parameter("window", 1.0, float_param("analysis window (simulated s)", 0.05, 60.0))
        self.declare_parameter("update_period", 0.5, float_param("simulated s between analyses", 0.01, 60.0))
        self.declare_parameter("band_low", 2000.0, float_param("band-pass low edge (Hz)", 1.0, 1e5))
        self.declare_parameter("band_high", 12000.0, float_param("band-pass high edge (Hz)", 10.0, 1e5))
        self.declare_parameter("threshold", 5.0, float_param("line / floor ratio that raises a WARN", 1.0, 1e6))
        self.pub = self.create_publisher(DiagnosticArray, "/diagnostics", QoSProfile(depth=10))
        self.create_subscription(PointCloud2, "accelerometer", self._on_block, QoSProfile(depth=200))
        self.create_subscription(JointState, "joint_states", self._on_joints, QoSProfile(depth=2000))
        self._x: deque = deque()
        self._t: deque = deque()
        self._speeds: deque = deque()   # (t, shaft, cage)
        self._last_index: int | None = None
        self._rate = 0.0
        self._next_t = 0.0
        self.last: dict = {}   # the last analysis
        self.skipped = 0       # joint states skipped: without finite velocities of the rotor and the cage

    def _on_joints(self, msg: JointState) -> None:
        speeds = joint_speeds(msg, ("rotor", f"cage_{self.get_parameter('bearing').value}"))
        if speeds is None:   # another publisher's joint state (positions only, other joints) or a non-finite one
            self.skipped += 1
            self.get_logger().warning("joint_states without finite velocities of the rotor and the cage skipped "
                                      f"({self.skipped} so far)", throttle_duration_sec=5.0)
            return
        self._speeds.append((to_seconds(msg.header.stamp), *speeds))

    def _on_block(self, msg: PointCloud2) -> None:
        a = block_array(msg)
        key = next((n for n in a.dtype.names if n.partition("[")[0] == self.get_parameter("channel").value), None)
        if key is None or a.size < 2:
            return
        if self._last_index is not None and int(a["index"][0]) != self._last_index + 1:   # gap or reset
            self._x.clear()
            self._t.clear()
            self._speeds.clear()
            self._next_t = 0.0
        self._last_index = int(a["index"][-1])
        self._rate = float((a["index"][-1] - a["index"][0]) / (a["t"][-1] - a["t"][0]))
        self._x.extend(a[key].astype(float))
        self._t.extend(a["t"])
        n_keep = round(self.get_parameter("window").value * self._rate)
        while len(self._x) > n_keep:
            self._x.popleft()
            self._t.popleft()
        t_now = self._t[-1]
        # speeds of the window; the newest one is kept even if older (joint states may lag)
        while len(self._speeds) > 1 and self._speeds[0][0] < t_now - self.get_parameter("window").value:
            self._speeds.popleft()
        if len(self._x) >= n_keep and t_now >= self._next_t and self._speeds:
            self._next_t = t_now + self.get_parameter("update_period").value
            self._analyse(t_now)

    def _analyse(self, t_now: float) -> None:
        sp = np.array(self._speeds)
        ff = fault_frequencies(float(sp[:, 1].mean()), float(sp[:, 2].mean()), int(self.get_parameter("balls").value))
        band = (self.get_parameter("band_low").value, self.get_parameter("band_high").value)
        f, spec = squared_envelope_spectrum(np.fromiter(self._x, float), self._rate, band)
        tol = max(2 * (f[1] - f[0]), 0.01 * ff.bpfi)
        _, r_bpfi = line_to_floor(f, spec, ff.bpfi, tol)
        _, r_bpfo = line_to_floor(f, spec, ff.bpfo, tol)
        thr = self.get_parameter("threshold").value
        # the stronger family names the fault (an inner-race fault's 1× sidebands can lift the
        # BPFO bin too: BPFO sits 1–3 Hz from 3× shaft speed in this bearing)
        found = sorted([(r, name) for name, r in (("inner race (BPFI)", r_bpfi), ("outer race (BPFO)", r_bpfo))
                        if r > thr], reverse=True)
        level = DiagnosticStatus.WARN if found else DiagnosticStatus.OK
        message = (f"bearing fault suspected: {found[0][1]}, line {found[0][0]:.1f}x the envelope floor" if found
                   else "no bearing fault signature")
        self.last = {"t": t_now, "bpfi_hz": ff.bpfi, "bpfo_hz": ff.bpfo, "shaft_hz": ff.shaft,
                     "bpfi_over_floor": r_bpfi, "bpfo_over_floor": r_bpfo, "level": level, "message": message}
        values = [KeyValue(key=k, value=f"{v:.6g}") for k, v in self.last.items() if isinstance(v, float)]
        st = DiagnosticStatus(level=level, name=f"{self.get_namespace().strip('/')}/envelope_monitor",
                              message=message, hardware_id=str(self.get_parameter("channel").value), values=values)
        arr = DiagnosticArray(status=[st])
        arr.header.stamp = stamp(t_now)
        self.pub.publish(arr)
        if found:
            self.get_logger().warning(f"t = {t_now:.2f} s: {message} (BPFI {r_bpfi:.1f}x, BPFO {r_bpfo:.1f}x)")


def main(args: list[str] | None = None) -> int:
    """Entry point of ``ros2 run rotor_rig envelope_monitor``."""
    return run_node(EnvelopeMonitor, "envelope_monitor", args)


if __name__ == "__main__":
    sys.exit(main())
