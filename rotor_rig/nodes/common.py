"""What every node of the suite shares: the namespace, parameter descriptors with ranges, the
reading of a joint state's speeds, and the ``main()`` that inits, spins and shuts down cleanly on
SIGINT and SIGTERM (``demo_nodes_py`` style)."""

from __future__ import annotations

import math
import re
import sys
from collections.abc import Callable, Sequence
from pathlib import Path

import rclpy
import yaml
from rcl_interfaces.msg import FloatingPointRange, IntegerRange, ParameterDescriptor
from rclpy.exceptions import ParameterException
from rclpy.executors import ExternalShutdownException, SingleThreadedExecutor
from rclpy.impl.implementation_singleton import rclpy_implementation as _rclpy
from rclpy.node import Node
from rclpy.qos import QoSProfile, ReliabilityPolicy, qos_profile_sensor_data
from rclpy.signals import SignalHandlerOptions

from ..config import ConfigError
from ..stop_signal import StopSignal, ignore_stop_signals

__all__ = ["NAMESPACE", "QOS_PROFILES", "float_param", "int_param", "joint_speeds", "qos_parameters", "run_node"]

NAMESPACE = "rotor_rig"
"""The suite's one namespace: every node's default, the prefix of its relative topic names."""



def float_param(desc: str, lo: float, hi: float, read_only: bool = False) -> ParameterDescriptor:
    """Descriptor of a floating-point parameter limited to [lo, hi]."""
    return ParameterDescriptor(description=desc, read_only=read_only,
                               floating_point_range=[FloatingPointRange(from_value=lo, to_value=hi, step=0.0)])


def int_param(desc: str, lo: int, hi: int, read_only: bool = False) -> ParameterDescriptor:
    """Descriptor of an integer parameter limited to [lo, hi]."""
    return ParameterDescriptor(description=desc, read_only=read_only,
                               integer_range=[IntegerRange(from_value=lo, to_value=hi, step=1)])


QOS_PROFILES = ("reliable", "best_effort", "sensor_data")


def joint_speeds(msg, names: Sequence[str]) -> tuple[float, ...] | None:
    """The velocities of the joints ``names`` in a ``sensor_msgs/JointState`` (rad/s), or None
    when the message cannot give them: a joint missing, no velocity per joint name (a
    publisher of positions only, as ``joint_state_publisher`` sends), or a value not finite.

    Examples
    --------
    >>> from sensor_msgs.msg import JointState
    >>> joint_speeds(JointState(name=["rotor"], position=[1.0]), ["rotor"]) is None
    True
    >>> joint_speeds(JointState(name=["rotor", "cage_1"], velocity=[377.0, 144.5]), ["rotor"])
    (377.0,)
    """
    if len(msg.velocity) != len(msg.name):
        return None
    out = []
    for n in names:
        if n not in msg.name:
            return None
        v = float(msg.velocity[msg.name.index(n)])
        if not math.isfinite(v):
            return None
        out.append(v)
    return tuple(out)


def qos_parameters(node: Node, group: str, depth: int, profile: str = "reliable") -> QoSProfile:
    """Declare ``qos.<group>.profile`` (reliable | best_effort | sensor_data) and
    ``qos.<group>.depth`` (history depth), read-only, and return the QoS they give. A publisher
    with ``reliable`` connects to reliable and best-effort subscribers; ``best_effort`` and
    ``sensor_data`` (rclpy's sensor-data preset: best effort, volatile) only to best-effort ones.
    A value outside the choices raises :class:`ConfigError` (exit 2 at start)."""
    key = f"qos.{group}"
    node.declare_parameter(f"{key}.profile", profile, ParameterDescriptor(
        description=f"QoS of the {group} publishers: reliable | best_effort | sensor_data", read_only=True))
    node.declare_parameter(f"{key}.depth", depth, int_param(f"history depth of the {group} publishers", 1, 100000,
                                                            read_only=True))
    chosen = node.get_parameter(f"{key}.profile").value
    if chosen not in QOS_PROFILES:
        raise ConfigError(f"{key}.profile", chosen, "must be one of " + ", ".join(QOS_PROFILES))
    n = int(node.get_parameter(f"{key}.depth").value)
    if chosen == "sensor_data":
        qos = QoSProfile(**{k: getattr(qos_profile_sensor_data, k) for k in ("reliability", "durability", "history")},
                         depth=n)
    else:
        qos = QoSProfile(depth=n, reliability=ReliabilityPolicy.RELIABLE if chosen == "reliable"
                         else ReliabilityPolicy.BEST_EFFORT)
    return qos


def run_node(make: Callable[[], Node], name: str, args: list[str] | None = None) -> int:
    """Init rclpy (without its signal handlers), spin the node ``make()`` builds until SIGINT,
    SIGTERM or shutdown, tear down, exit 0. Bad input at start ends with one line on stderr and
    exit code 2: ROS arguments that rcl cannot use (a missing or malformed params file), a
    parameter of the wrong type or outside its range (from ``-p`` or a params file, checked as
    a run-time set is), a config error; so does a node that refuses to run (its ``refused``
    attribute set to a message, e.g. a second rig in the same namespace)."""
    stop = StopSignal().install()
    node = None
    executor = None
    try:
        problem = params_file_problem(sys.argv if args is None else args)
        if problem:   # found before rcl, which would log its own line first
            print(f"{name}: bad ROS arguments: {problem}", file=sys.stderr)
            return 2
        try:
            rclpy.init(args=args, signal_handler_options=SignalHandlerOptions.NO)
        except _rclpy.RCLError as exc:
            print(f"{name}: bad ROS arguments: {_rcl_message(exc)}", file=sys.stderr)
            return 2
        executor = SingleThreadedExecutor()
        node = make()
        executor.add_node(node)
        while not stop.requested and rclpy.ok():
            executor.spin_once(timeout_sec=0.1)
            refused = getattr(node, "refused", None)
            if refused:
                print(f"{name}: {refused}", file=sys.stderr)
                return 2
    except ConfigError as exc:
        print(f"{name}: config error: {exc}", file=sys.stderr)
        return 2
    except ParameterException as exc:
        print(f"{name}: parameter error: {exc}", file=sys.stderr)
        return 2
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    finally:
        if executor is not None:
            executor.shutdown(timeout_sec=1.0)
        if node is not None:
            node.destroy_node()
        rclpy.try_shutdown()
        ignore_stop_signals()   # torn down: a stop request during the exit must not kill it
    return 0


def params_file_problem(argv: list[str]) -> str | None:
    """What is wrong with the first ``--params-file`` of the ROS arguments in ``argv`` that rcl
    could not use — missing, unreadable, not YAML, not a mapping — or None."""
    ros = False
    for i, arg in enumerate(argv):
        if arg == "--ros-args":
            ros = True
        elif arg == "--":
            ros = False
        elif ros and arg == "--params-file" and i + 1 < len(argv):
            path = argv[i + 1]
            try:
                doc = yaml.safe_load(Path(path).read_text())
            except OSError as exc:
                return f"--params-file {path}: cannot read it ({exc.strerror or exc})"
            except (yaml.YAMLError, UnicodeDecodeError) as exc:
                return f"--params-file {path}: not valid YAML ({' '.join(str(exc).split())})"
            if not isinstance(doc, dict):
                return f"--params-file {path}: must be a mapping of node names to ros__parameters"
    return None


def _rcl_message(exc: Exception) -> str:
    """rcl's error text without its source locations (``, at /path/file.c:123``)."""
    return re.sub(r", at [^,]+:\d+", "", str(exc)).strip()
