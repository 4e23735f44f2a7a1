"""``ros2 run rotor_rig speed_controller``: PI speed control of the rig's motor.

Reads the rotor speed from ``joint_states`` (joint ``rotor``) and publishes the torque
command ``motor_torque`` (std_msgs/Float64, N m) at ``rate`` Hz of *simulated* time: the
control instants are k/rate on the stamps of the joint states (the sim's clock), so the loop
is the same whatever the pacing, and in the sim's ``lockstep`` pacing deterministic across
processes (a controller that starts or restarts while the sim waits answers the sim's
re-sent last joint state as soon as its command has a subscriber: an instant is answered only
once a command can be heard, so no answer is lost to discovery). The law::

    e = ω_ref − ω,   τ = sat(kp e + ki ∫e dt, ±torque_limit)

with conditional integration as anti-windup (the integral is frozen while the output is
saturated and the error would drive it further). Setpoint: the ``setpoint`` parameter
(rad/s) or the ``speed_setpoint`` topic (std_msgs/Float64, rad/s), followed as ``profile``
says: ``constant`` (the setpoint at once — with the paper gains the torque-limited run-up of
paper §5) or ``ramp`` (linear in simulated time from ``ramp_from`` rad/s at ``ramp_start`` s to
the setpoint over ``ramp_time`` s: a run-up or a coast-down, then held). ``gains: paper`` uses the
paper-like proportional set (kp = 0.1 N m s/rad, ki = 0, limit 5 N m: the spin-up is
torque-limited to ≈ 0.9 s, then proportional, settling ≈ drag/kp below the setpoint — the
paper's 3585 rpm at 3600 rpm rated); ``gains: custom`` uses ``kp``, ``ki``, ``torque_limit``.

The rig's own motor limit (``scenario.max_motor_torque``: the sim refuses a larger command) is
read from the sim's ``/diagnostics`` (``motor_torque_limit_Nm``); a ``torque_limit`` above it
is held at it, with one warning. A joint state the law cannot use — no velocity per joint (a
publisher of positions only, as ``joint_state_publisher`` sends), no ``rotor`` joint, a value
not finite — is skipped and counted (:attr:`SpeedController.skipped`, a throttled warning):
nothing but a finite speed reaches a command.
"""

from __future__ import annotations

import math
import sys

from diagnostic_msgs.msg import DiagnosticArray
from rcl_interfaces.msg import ParameterDescriptor, SetParametersResult
from rclpy.node import Node
from rclpy.parameter import Parameter
from rclpy.qos import QoSProfile
from sensor_msgs.msg import JointState
from std_msgs.msg import Float64

from ..units import RPM
from .blocks import to_seconds
from .common import NAMESPACE, float_param, joint_speeds, run_node

__all__ = ["PAPER_GAINS", "PROFILES", "SpeedController", "main"]

PAPER_GAINS = {"kp": 0.1, "ki": 0.0, "torque_limit": 5.0}
PROFILES = ("constant", "ramp")
MAX_SPEED = 60000 * RPM   # rad/s (60 000 rpm: the config's limit)



class SpeedController(Node):
    """PI speed controller (module docstring); keyword arguments go to :class:`rclpy.node.Node`.

    In-process, ``last_command``, ``commands``, ``skipped``, ``rig_torque_limit`` and
    :attr:`integral` say what it did; :meth:`on_joint_state` and :meth:`on_speed_setpoint` are
    its subscriptions' callbacks."""

    def __init__(self, **kwargs) -> None:
        kwargs.setdefault("namespace", NAMESPACE)
        super().__init__("speed_controller", **kwargs)
        self.declare_parameter("setpoint", 3600 * RPM,
                               float_param("speed setpoint (rad/s)", 0.0, MAX_SPEED))
        self.declare_parameter("gains", "paper", ParameterDescriptor(
            description="paper: kp 0.1 N m s/rad, ki 0, limit 5 N m; custom: kp, ki, torque_limit"))
        self.declare_parameter("kp", PAPER_GAINS["kp"], float_param("proportional gain (N m s/rad)", 0.0, 1e3))
        self.declare_parameter("ki", PAPER_GAINS["ki"], float_param("integral gain (N m/rad)", 0.0, 1e5))
        self.declare_parameter("torque_limit", PAPER_GAINS["torque_limit"],
                               float_param("|torque| limit (N m)", 0.0, 1e3))
        self.declare_parameter("rate", 100.0, float_param("control rate in simulated time (Hz)", 1.0, 10000.0))
        self.declare_parameter("profile", "constant", ParameterDescriptor(
            description="constant: the setpoint at once; ramp: linear from ramp_from at ramp_start over ramp_time"))
        self.declare_parameter("ramp_from", 0.0, float_param("ramp's first speed (rad/s)", 0.0, MAX_SPEED))
        self.declare_parameter("ramp_start", 0.0, float_param("ramp's start, simulated time (s)", 0.0, 1e6))
        self.declare_parameter("ramp_time", 10.0, float_param("ramp's duration (s)", 1e-3, 1e6))
        self.add_on_set_parameters_callback(self._on_set_parameters)
        self.pub = self.create_publisher(Float64, "motor_torque", QoSProfile(depth=50))
        self.create_subscription(JointState, "joint_states", self.on_joint_state, QoSProfile(depth=500))
        self.create_subscription(Float64, "speed_setpoint", self.on_speed_setpoint, QoSProfile(depth=10))
        self.create_subscription(DiagnosticArray, "/diagnostics", self._on_diagnostics, QoSProfile(depth=10))
        self._integral = 0.0
        self._next_k: int | None = None
        self._t_last = -math.inf
        self._warned_limit = False
        self.last_command = 0.0   # the last torque command (N m)
        self.commands = 0         # commands published
        self.skipped = 0          # joint states skipped: no rotor velocity, or one not finite
        self.rig_torque_limit: float | None = None   # the sim's motor limit (N m), once its diagnostics came

    def _on_set_parameters(self, params) -> SetParametersResult:
        for p in params:
            if p.name == "gains" and p.value not in ("paper", "custom"):
                return SetParametersResult(successful=False, reason=f"gains = {p.value!r}: must be paper or custom")
            if p.name == "profile" and p.value not in PROFILES:
                return SetParametersResult(successful=False,
                                           reason=f"profile = {p.value!r}: must be one of {', '.join(PROFILES)}")
        return SetParametersResult(successful=True)

    def gains(self) -> tuple[float, float, float]:
        """(kp, ki, the torque limit in force: ``torque_limit``, or the rig's motor limit if lower)."""
        if self.get_parameter("gains").value == "paper":
            kp, ki, limit = PAPER_GAINS["kp"], PAPER_GAINS["ki"], PAPER_GAINS["torque_limit"]
        else:
            kp, ki, limit = (float(self.get_parameter("kp").value), float(self.get_parameter("ki").value),
                             float(self.get_parameter("torque_limit").value))
        rig = self.rig_torque_limit
        if rig is not None and limit > rig:
            if not self._warned_limit:
                self._warned_limit = True
                self.get_logger().warning(f"torque_limit {limit:g} N m is beyond the rig's motor limit {rig:g} N m "
                                          "(scenario.max_motor_torque): commands are held at the rig's limit")
            limit = rig
        return kp, ki, limit

    def _on_diagnostics(self, msg: DiagnosticArray) -> None:
        """The rig's motor limit, from its sim's status (``motor_torque_limit_Nm``)."""
        name = f"{self.get_namespace().strip('/')}/sim".lstrip("/")
        for st in msg.status:
            if st.name != name:
                continue
            for kv in st.values:
                if kv.key == "motor_torque_limit_Nm":
                    try:
                        v = float(kv.value)
                    except ValueError:
                        continue
                    if math.isfinite(v) and v > 0.0:
                        self.rig_torque_limit = v

    def reference(self, t: float) -> float:
        """The speed reference (rad/s) at simulated time ``t`` (s) under ``profile``."""
        target = float(self.get_parameter("setpoint").value)
        if self.get_parameter("profile").value != "ramp":
            return target
        w0 = float(self.get_parameter("ramp_from").value)
        t0 = float(self.get_parameter("ramp_start").value)
        x = min(max((t - t0) / float(self.get_parameter("ramp_time").value), 0.0), 1.0)
        return w0 + (target - w0) * x

    @property
    def integral(self) -> float:
        """The PI law's integral of the speed error, ∫e dt (rad): frozen while the output is
        saturated and the error would drive it further, 0 again when the sim's time goes back."""
        return self._integral

    def on_speed_setpoint(self, msg: Float64) -> None:
        """Take a setpoint (rad/s) as the ``setpoint`` parameter: the ``speed_setpoint``
        subscription's callback. One not finite or outside 0 … 60 000 rpm is rejected with a
        warning, the setpoint unchanged.

        Parameters
        ----------
        msg : std_msgs.msg.Float64
            The setpoint, rad/s.
        """
        v = msg.data
        if not (math.isfinite(v) and 0.0 <= v <= MAX_SPEED):
            self.get_logger().warning(f"speed_setpoint {v!r} rejected: must be finite, 0 … {MAX_SPEED:.0f} rad/s")
            return
        self.set_parameters([Parameter("setpoint", value=float(v))])

    def on_joint_state(self, msg: JointState) -> None:
        """Act on one joint state: the ``joint_states`` subscription's callback (an in-process
        driver may call it directly). At the first sample at or after each control instant
        k/rate of its stamp, and while ``motor_torque`` has a subscriber, publish one command;
        skip and count (:attr:`skipped`) one without a finite rotor speed.

        Parameters
        ----------
        msg : sensor_msgs.msg.JointState
            Stamped in simulated time, with a velocity for joint ``rotor``.
        """
        speeds = joint_speeds(msg, ("rotor",))
        if speeds is None:
            self.skipped += 1
            self.get_logger().warning("joint_states without a finite velocity of joint rotor skipped "
                                      f"({self.skipped} so far)", throttle_duration_sec=5.0)
            return
        t = to_seconds(msg.header.stamp)
        w = speeds[0]
        rate = float(self.get_parameter("rate").value)
        if t < self._t_last:   # the sim was reset: start afresh
            self._integral, self._next_k = 0.0, None
        self._t_last = t
        if self._next_k is None:   # the first sample (a start, a restart, a reset) is acted on at once
            self._next_k = math.floor(t * rate + 1e-9)
        if t < self._next_k / rate - 1e-9:
            return
        if self.pub.get_subscription_count() == 0:
            # nobody hears a command yet (discovery of the sim's subscription is still under way,
            # the usual case right after a start or restart): leave this instant unanswered, so
            # that the sim's re-sent joint state of it (lockstep) is answered once it can be heard
            return
        # one command per control instant k/rate, from the first sample at or after it
        self._next_k = math.floor(t * rate + 1e-9) + 1
        kp, ki, limit = self.gains()
        e = self.reference(t) - w
        u = kp * e + ki * self._integral
        sat = max(-limit, min(limit, u))
        if ki > 0.0 and (sat == u or (u > limit and e < 0) or (u < -limit and e > 0)):
            self._integral += e / rate
            sat = max(-limit, min(limit, kp * e + ki * self._integral))
        self.last_command = sat
        self.commands += 1
        self.pub.publish(Float64(data=sat))


def main(args: list[str] | None = None) -> int:
    """Entry point of ``ros2 run rotor_rig speed_controller``."""
    return run_node(SpeedController, "speed_controller", args)


if __name__ == "__main__":
    sys.exit(main())
