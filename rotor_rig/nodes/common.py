"""What every node of the suite shares: the namespace, parameter descriptors with ranges,
and the ``main()`` that inits, spins and shuts down cleanly on SIGINT and SIGTERM
(``demo_nodes_py`` style)."""

from __future__ import annotations

import sys
from collections.abc import Callable

import rclpy
from rcl_interfaces.msg import FloatingPointRange, IntegerRange, ParameterDescriptor
from rclpy.executors import ExternalShutdownException, SingleThreadedExecutor
from rclpy.node import Node
from rclpy.signals import SignalHandlerOptions

from ..config import ConfigError
from ..stop_signal import StopSignal

__all__ = ["NAMESPACE", "float_param", "int_param", "run_node"]

NAMESPACE = "rotor_rig"
"""The suite's one namespace: every node's default, the prefix of its relative topic names."""


def float_param(desc: str, lo: float, hi: float, read_only: bool = False) -> ParameterDescriptor:
    """Descriptor of a floating-point parameter limited to [lo, hi]."""
    return ParameterDescriptor(description=desc, read_only=read_only,
                               floating_point_range=[FloatingPointRange(from_value=lo, to_value=hi, step=0.0)])


def int_param(desc: str, lo: int, hi: int) -> ParameterDescriptor:
    """Descriptor of an integer parameter limited to [lo, hi]."""
    return ParameterDescriptor(description=desc, integer_range=[IntegerRange(from_value=lo, to_value=hi, step=1)])


def run_node(make: Callable[[], Node], name: str, args: list[str] | None = None) -> int:
    """Init rclpy (without its signal handlers), spin the node ``make()`` builds until SIGINT,
    SIGTERM or shutdown, tear down, exit 0. A config error while building ends with one line
    on stderr and exit code 2; so does a node that refuses to run (its ``refused`` attribute
    set to a message, e.g. a second rig in the same namespace)."""
    stop = StopSignal().install()
    rclpy.init(args=args, signal_handler_options=SignalHandlerOptions.NO)
    node = None
    executor = SingleThreadedExecutor()
    try:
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
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    finally:
        executor.shutdown(timeout_sec=1.0)
        if node is not None:
            node.destroy_node()
        rclpy.try_shutdown()
    return 0
