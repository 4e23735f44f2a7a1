"""``ros2 run rotor_rig sim``: the rig on ROS 2.

Runs the :class:`~rotor_rig.engine.engine.Engine` in chunks of simulated time and publishes
what a real rig's sensors would, stamped in simulated time (names relative to the node's
namespace, default ``/rotor_rig``):

- ``accelerometer`` (sensor_msgs/PointCloud2 block, m/s²): radial outer-ring acceleration
  of each bearing at each ``simulation.sensor_angles_deg`` (and the circumferential one with
  ``tangential_accelerometers``), ``simulation.accelerometer_rate``, one block per chunk;
- ``displacement`` (PointCloud2 block, m): disc centre and both inner rings, x and y;
- ``joint_states`` (sensor_msgs/JointState, one per speed sample): ``rotor`` (angle, speed,
  motor torque as effort), ``cage_1``, ``cage_2`` (angle, speed);
- ``internals`` (PointCloud2 block, with ``publish_internals``): what a real rig cannot
  measure — each bearing's force on the shaft (N), cage centre (m), largest race slip (m/s),
  the outer rings' modal coordinates (m), at the joint-state rate;
- ``/clock`` (rosgraph_msgs/Clock) at the end of every chunk;
- ``/diagnostics`` (diagnostic_msgs/DiagnosticArray) every ``diagnostics_period`` wall s.

Input: ``motor_torque`` (std_msgs/Float64, N m). Services: ``set_damage`` (std_srvs/SetBool),
``reset`` (std_srvs/Trigger), ``pause`` (std_srvs/SetBool: true pauses, false resumes).
Block layout: :mod:`rotor_rig.nodes.blocks`. Parameters: README.
"""

from __future__ import annotations

import math
import sys
import time
from collections.abc import Sequence

import numpy as np
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
from rcl_interfaces.msg import ParameterDescriptor, SetParametersResult
from rclpy.node import Node
from rclpy.parameter import Parameter
from rclpy.qos import QoSProfile, ReliabilityPolicy
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import JointState, PointCloud2
from std_msgs.msg import Float64
from std_srvs.srv import SetBool, Trigger

from ..config import ConfigError, default_config_path, load_config
from ..engine.engine import Engine, NumericalFailure
from .blocks import block_message, stamp
from .common import NAMESPACE, float_param, int_param, run_node

__all__ = ["PACING", "SimNode", "main"]

PACING = ("realtime", "max", "lockstep")
DAMAGE_KEYS = ("bearing", "location", "depth", "width", "phase_deg")



class SimNode(Node):
    """The simulation node (module docstring). ``config_file`` overrides the parameter's
    default; further keyword arguments go to :class:`rclpy.node.Node`."""

    def __init__(self, config_file: str | None = None, **kwargs) -> None:
        kwargs.setdefault("namespace", NAMESPACE)
        super().__init__("sim", **kwargs)
        self.declare_parameter("config_file", str(config_file or default_config_path()), ParameterDescriptor(
            description="scenario YAML (config/paper.yaml by default); read at start", read_only=True))
        self.declare_parameter("pacing", "realtime", ParameterDescriptor(
            description="realtime: never faster than wall time; max: as fast as possible (follow /clock); "
                        "lockstep: each chunk waits for a motor_torque command"))
        self.declare_parameter("chunk_duration", 0.01, float_param(
            "simulated seconds per chunk = block length = lockstep control period", 0.001, 0.1, read_only=True))
        self.declare_parameter("torque_timeout", 0.5, float_param(
            "simulated s without a motor_torque command before the torque is set to 0", 0.001, 1e6))
        self.declare_parameter("diagnostics_period", 1.0, float_param("wall seconds between /diagnostics", 0.05, 60.0))
        self.declare_parameter("tangential_accelerometers", False, ParameterDescriptor(
            description="also publish the circumferential accelerations", read_only=True))
        self.declare_parameter("publish_internals", False, ParameterDescriptor(
            description="also publish 'internals': bearing forces, cage centres, slip, ring coordinates",
            read_only=True))
        cfg = load_config(self.get_parameter("config_file").value)   # ConfigError propagates
        self.cfg = cfg
        d = cfg.damage
        self.declare_parameter("damage.bearing", d.bearing, int_param(
            "bearing carrying the spall, 1 or 2 (1 at rotor.bearing_positions[0]); next set_damage", 1, 2))
        self.declare_parameter("damage.location", d.location, ParameterDescriptor(
            description="inner_race | outer_race | ball; takes effect at the next set_damage"))
        self.declare_parameter("damage.depth", d.depth, float_param("spall depth (m); next set_damage", 1e-6,
                                                               cfg.bearing.ball_radius))
        self.declare_parameter("damage.width", d.width, float_param("spall width (m); next set_damage", 1e-5,
                                                               cfg.bearing.ball_diameter))
        self.declare_parameter("damage.phase_deg", d.phase_deg, float_param("spall angle (deg); next set_damage",
                                                                       -360.0, 360.0))
        self.add_on_set_parameters_callback(self._on_set_parameters)

        self.engine = Engine(cfg)
        self.chunk = self.engine.h * max(1, round(self.get_parameter("chunk_duration").value / self.engine.h))
        acc_names = self.engine.streams["accelerometer"][0]
        keep_t = bool(self.get_parameter("tangential_accelerometers").value)
        self._acc_cols = [i for i, n in enumerate(acc_names) if keep_t or n.endswith("_radial")]

        blocks_qos = QoSProfile(depth=200, reliability=ReliabilityPolicy.RELIABLE)   # ≈ 2 s of blocks
        self.pub_acc = self.create_publisher(PointCloud2, "accelerometer", blocks_qos)
        self.pub_disp = self.create_publisher(PointCloud2, "displacement", blocks_qos)
        self.pub_int = (self.create_publisher(PointCloud2, "internals", blocks_qos)
                        if self.get_parameter("publish_internals").value else None)
        self.pub_joint = self.create_publisher(JointState, "joint_states", QoSProfile(depth=500))
        self.pub_clock = self.create_publisher(Clock, "/clock", QoSProfile(depth=10))
        self.pub_diag = self.create_publisher(DiagnosticArray, "/diagnostics", QoSProfile(depth=10))
        self.create_subscription(Float64, "motor_torque", self._on_torque, QoSProfile(depth=50))
        self.create_service(SetBool, "set_damage", self._on_set_damage)
        self.create_service(Trigger, "reset", self._on_reset)
        self.create_service(SetBool, "pause", self._on_pause)

        self._torque = 0.0
        self._torque_count = 0
        self._chunks = 0
        self._last_cmd_t = 0.0
        self._timed_out = False
        self._paused = False             # a user's pause (service) or a numerical failure
        self._held = False               # an orchestrator's hold (:meth:`hold`), apart from the user's pause
        self._failures = 0
        self._last_failure = ""
        self._rejected = 0
        self._waiting_since: float | None = None
        self._wall0 = time.monotonic()
        self._sim0 = 0.0
        self._rtf_mark = (time.monotonic(), 0.0)
        self._rtf = 0.0
        self.stop_at = math.inf          # simulated time at which to pause (the run job's duration)
        self.chunk_listeners: list = []  # in-process consumers of every published chunk
        self.published = 0               # messages published (blocks, joint states, clock)
        self.create_timer(0.0005, self._tick)
        self.create_timer(float(self.get_parameter("diagnostics_period").value), self._publish_diagnostics)
        self.get_logger().info(
            f"rig from {self.get_parameter('config_file').value}: h = {self.engine.h * 1e6:.3f} µs, "
            f"chunks of {self.chunk * 1e3:.2f} ms, pacing {self.get_parameter('pacing').value}")

    # -- parameters ------------------------------------------------------------------------
    def _on_set_parameters(self, params: Sequence[Parameter]) -> SetParametersResult:
        changes = {}
        for p in params:
            if p.name == "pacing" and p.value not in PACING:
                return SetParametersResult(successful=False,
                                           reason=f"pacing = {p.value!r}: must be one of {', '.join(PACING)}")
            if p.name.startswith("damage."):
                changes[p.name.split(".", 1)[1]] = p.value
            if p.name == "pacing":
                self._wall0, self._sim0 = time.monotonic(), self.engine.t
        if changes:
            current = {k: self.get_parameter(f"damage.{k}").value for k in DAMAGE_KEYS}
            current.update(changes)
            try:   # validate the whole geometry as the config loader would (applied at the next toggle)
                self.engine.damage_geometry(**current)
            except ConfigError as exc:
                return SetParametersResult(successful=False, reason=str(exc))
        return SetParametersResult(successful=True)

    # -- inputs ----------------------------------------------------------------------------
    def _on_torque(self, msg: Float64) -> None:
        if not math.isfinite(msg.data):
            self._rejected += 1
            self.get_logger().warning(f"motor_torque {msg.data!r} rejected: not finite; holding {self._torque:g} N m")
            return
        self._torque = float(msg.data)
        self._torque_count += 1
        self._last_cmd_t = self.engine.t
        if self._timed_out:
            self.get_logger().info("motor_torque commands resumed")
        self._timed_out = False

    def _on_set_damage(self, req: SetBool.Request, resp: SetBool.Response) -> SetBool.Response:
        geometry = {k: self.get_parameter(f"damage.{k}").value for k in DAMAGE_KEYS}
        try:
            self.engine.set_damage_geometry(**geometry)
        except ConfigError as exc:
            resp.success, resp.message = False, f"rejected, damage unchanged: {exc}"
            return resp
        self.engine.set_damage(bool(req.data))
        g = self.engine.damage_config.damage
        state = "on" if self.engine.damaged else "off"
        resp.success = True
        resp.message = (f"spall {state} at t = {self.engine.t:.6f} s: bearing {g.bearing}, {g.location}, "
                        f"depth {g.depth:g} m, width {g.width:g} m, at {g.phase_deg:g} deg")
        self.get_logger().info(resp.message)
        return resp

    def _on_reset(self, req: Trigger.Request, resp: Trigger.Response) -> Trigger.Response:
        self.engine.reset()
        self._torque, self._last_cmd_t, self._timed_out = 0.0, 0.0, False
        self._chunks, self._torque_count = 0, 0
        self._paused = False
        self._waiting_since = None
        self._wall0, self._sim0 = time.monotonic(), 0.0
        self._rtf_mark = (time.monotonic(), 0.0)
        resp.success, resp.message = True, "reset to the initial state (t = 0, torque 0)"
        self.get_logger().info(resp.message)
        return resp

    def _on_pause(self, req: SetBool.Request, resp: SetBool.Response) -> SetBool.Response:
        self._paused = bool(req.data)
        if not self._paused:
            self._wall0, self._sim0 = time.monotonic(), self.engine.t
        resp.success = True
        resp.message = f"{'paused' if self._paused else 'running'} at t = {self.engine.t:.6f} s"
        return resp

    # -- orchestration -----------------------------------------------------------------------
    def hold(self) -> None:
        """Keep the rig at its current time (e.g. until every subscriber is matched); the
        ``pause`` service and a numerical failure's pause are separate and untouched."""
        self._held = True

    def release(self) -> None:
        """End a :meth:`hold`; realtime pacing restarts its wall-clock reference here."""
        self._held = False
        self._wall0, self._sim0 = time.monotonic(), self.engine.t

    @property
    def held(self) -> bool:
        """True between :meth:`hold` and :meth:`release`."""
        return self._held

    # -- running ---------------------------------------------------------------------------
    def _may_advance(self) -> bool:
        if self._paused or self._held or self.engine.t + self.chunk > self.stop_at + 1e-9:
            return False
        pacing = self.get_parameter("pacing").value
        if pacing == "realtime":
            return self.engine.t + self.chunk <= self._sim0 + (time.monotonic() - self._wall0) + 1e-9
        if pacing == "lockstep" and self._chunks > 0 and self._torque_count < self._chunks:
            if self._waiting_since is None:
                self._waiting_since = time.monotonic()
            return False
        self._waiting_since = None
        return True

    def _tick(self) -> None:
        if not self._may_advance():
            return
        e = self.engine
        if e.t - self._last_cmd_t > self.get_parameter("torque_timeout").value and not self._timed_out:
            self._timed_out = True
            if self._torque != 0.0:
                self.get_logger().warning(f"no motor_torque for {e.t - self._last_cmd_t:.3f} s (simulated): "
                                          "torque set to 0")
            self._torque = 0.0
        e.set_motor_torque(self._torque)
        try:
            chunk = e.advance(self.chunk)
        except NumericalFailure as exc:
            self._failures += 1
            self._paused = True
            self._last_failure = str(exc)
            self.get_logger().error(f"numerical failure: {exc}; paused (reset or pause:=false to go on)")
            self._publish_diagnostics()
            return
        self._chunks += 1
        self._publish(chunk)

    def _publish(self, chunk) -> None:
        acc = chunk.blocks["accelerometer"]
        cols = self._acc_cols
        if acc.data.shape[0]:
            self.pub_acc.publish(block_message(f"{NAMESPACE}/accelerometer", acc.t0, acc.rate, acc.first_index,
                                               [acc.names[i] for i in cols], [acc.units[i] for i in cols],
                                               acc.data[:, cols]))
        disp = chunk.blocks["displacement"]
        if disp.data.shape[0]:
            self.pub_disp.publish(block_message(f"{NAMESPACE}/displacement", disp.t0, disp.rate, disp.first_index,
                                                disp.names, disp.units, disp.data))
        internals = chunk.blocks["internals"]
        if self.pub_int is not None and internals.data.shape[0]:
            self.pub_int.publish(block_message(f"{NAMESPACE}/internals", internals.t0, internals.rate,
                                               internals.first_index, internals.names, internals.units,
                                               internals.data))
        sp = chunk.blocks["speed"]
        ix = {n: i for i, n in enumerate(sp.names)}
        nb = len(self.engine.system.bearings)
        names = ["rotor"] + [f"cage_{b + 1}" for b in range(nb)]
        for r, row in enumerate(sp.data):
            msg = JointState()
            msg.header.stamp = stamp(sp.t0 + r / sp.rate)
            msg.name = names
            msg.position = [row[ix["rotor_angle"]]] + [row[ix[f"cage{b + 1}_angle"]] for b in range(nb)]
            msg.velocity = [row[ix["rotor_speed"]]] + [row[ix[f"cage{b + 1}_speed"]] for b in range(nb)]
            msg.effort = [row[ix["motor_torque"]]] + [0.0] * nb
            self.pub_joint.publish(msg)
        self.pub_clock.publish(Clock(clock=stamp(chunk.t_end)))
        self.published += 1 + sp.data.shape[0] + int(acc.data.shape[0] > 0) + int(disp.data.shape[0] > 0) + int(
            self.pub_int is not None and internals.data.shape[0] > 0)
        for listener in self.chunk_listeners:
            listener(chunk)

    def _publish_diagnostics(self) -> None:
        e = self.engine
        now = time.monotonic()
        w0, s0 = self._rtf_mark
        if now > w0:
            self._rtf = (e.t - s0) / (now - w0)
        self._rtf_mark = (now, e.t)
        g = e.damage_config.damage
        problems = []   # (level, text), worst first in the message
        if self._failures and self._paused:
            problems.append((DiagnosticStatus.ERROR, f"numerical failure, paused: {self._last_failure}"))
        if self._timed_out:
            problems.append((DiagnosticStatus.WARN, f"no motor_torque command for > "
                                                    f"{self.get_parameter('torque_timeout').value:g} s: torque 0"))
        if self._waiting_since is not None and now - self._waiting_since > 2.0:
            problems.append((DiagnosticStatus.WARN, "lockstep: waiting for a motor_torque command"))
        if self._paused and not self._failures:
            problems.append((DiagnosticStatus.OK, "paused"))
        problems.sort(key=lambda p: -p[0][0])   # levels are one byte: OK b"\x00" … ERROR b"\x02"
        level = problems[0][0] if problems else DiagnosticStatus.OK
        message = "; ".join(text for _, text in problems) if problems else "running"
        healthy = bool(np.all(np.isfinite(e.y)))
        values = {
            "sim_time_s": f"{e.t:.6f}",
            "real_time_factor": f"{self._rtf:.4f}",
            "pacing": str(self.get_parameter("pacing").value),
            "paused": str(self._paused).lower(),
            "motor_torque_Nm": f"{self._torque:.6g}",
            "torque_timed_out": str(self._timed_out).lower(),
            "power_balance_residual": f"{e.power_balance_residual():.3e}" if healthy else "n/a",
            "mean_race_slip_m_s": f"{e.mean_race_slip():.6g}" if healthy else "n/a",
            "damage": "on" if e.damaged else "off",
            "damage_geometry": f"bearing {g.bearing}, {g.location}, depth {g.depth:g} m, width {g.width:g} m, "
                               f"{g.phase_deg:g} deg",
            "numerical_failures": str(self._failures),
            "rejected_torque_commands": str(self._rejected),
        }
        st = DiagnosticStatus(level=level, name=f"{self.get_namespace().rstrip('/')}/sim".lstrip("/"),
                              message=message, hardware_id=NAMESPACE,
                              values=[KeyValue(key=k, value=v) for k, v in values.items()])
        arr = DiagnosticArray(status=[st])
        arr.header.stamp = stamp(e.t)
        self.pub_diag.publish(arr)


def main(args: list[str] | None = None) -> int:
    """Entry point of ``ros2 run rotor_rig sim``."""
    return run_node(SimNode, "sim", args)


if __name__ == "__main__":
    sys.exit(main())
