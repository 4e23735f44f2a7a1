"""One rig per namespace: a sim refuses to run beside another sim of its namespace.

Two sims in one namespace would interleave their streams and both obey every service call
(README, "One rig per namespace"). At start the guard looks for another node of the sim's
name in its namespace every 0.25 s for ``discovery_wait`` s (the rig holds at t = 0 meanwhile);
for as long as the rig runs, a sim of its namespace that started earlier — its
``/diagnostics`` carry ``started_ns`` and ``instance`` — makes this one stop, whenever
discovery brings it in. Two sims that start at the same instant see each other in the graph
during their windows: neither refuses on that alone; each waits (up to ``PEER_GRACE`` s past
its window) for the other's ``/diagnostics``, and the later started of the two (ties: the
instance name) stops, the other runs. A peer in the graph not heard by then: this one stops.
"""

from __future__ import annotations

import os
import socket
import time
from collections.abc import Callable

from diagnostic_msgs.msg import DiagnosticArray
from rclpy.node import Node
from rclpy.qos import QoSProfile

__all__ = ["NamespaceGuard"]

LOOK_EVERY = 0.25   # s (wall) between looks at the graph during the start-up check
PEER_GRACE = 5.0    # s (wall) past the window to hear a peer's /diagnostics (they come every diagnostics_period)


class NamespaceGuard:
    """The guard of ``node`` (a sim). ``wait``: the start-up check's length (s of wall time; 0:
    no check at all, neither at start nor later); ``on_clear()`` is called once the start-up
    check has found no other sim, ``on_refuse(message)`` when this rig must not run (the
    message says why and what to do)."""

    _made = 0   # guards made in this process

    def __init__(self, node: Node, wait: float, on_clear: Callable[[], None],
                 on_refuse: Callable[[str], None]) -> None:
        self._node, self._on_clear, self._on_refuse = node, on_clear, on_refuse
        self.started_ns = time.time_ns()
        NamespaceGuard._made += 1   # a second sim of this process (a test's) is another instance
        self.instance = f"{os.getpid()}@{socket.gethostname()}" + (f"#{self._made}" if self._made > 1 else "")
        self.refused: str | None = None
        self.checking = wait > 0.0
        self._until = time.monotonic() + wait
        self._later_peers: set[str] = set()   # instances of this namespace's sims heard to have started later
        self._timer = node.create_timer(min(wait, LOOK_EVERY), self._look) if self.checking else None
        if wait > 0.0:
            node.create_subscription(DiagnosticArray, "/diagnostics", self._on_diagnostics, QoSProfile(depth=10))

    @property
    def status_name(self) -> str:
        """The sim's name on ``/diagnostics`` (``<namespace>/sim``, no leading slash)."""
        return f"{self._node.get_namespace().rstrip('/')}/{self._node.get_name()}".lstrip("/")

    def _look(self) -> None:
        node = self._node
        ns = node.get_namespace()
        names = [n for n, s in node.get_node_names_and_namespaces() if n == node.get_name() and s == ns]
        now = time.monotonic()
        if now < self._until or self.refused:
            return
        if len(names) > 1 and not self._later_peers:
            if now < self._until + PEER_GRACE:
                return   # a peer in the graph: which started first, its /diagnostics say
            self._refuse(f"another sim is already running in namespace {ns}")
        node.destroy_timer(self._timer)
        self._timer = None
        self.checking = False
        if self.refused:
            return
        if node.count_publishers("/clock") > 1:
            node.get_logger().warning(
                "another node publishes /clock: sim-time subscribers will see two clocks; give each rig its own "
                "ROS_DOMAIN_ID (or remap /clock)")
        self._on_clear()

    def _on_diagnostics(self, msg: DiagnosticArray) -> None:
        """Another sim of this namespace on /diagnostics: the later started of the two stops."""
        for st in msg.status:
            if st.name != self.status_name:
                continue
            kv = {v.key: v.value for v in st.values}
            other = (int(kv.get("started_ns", "0") or 0), kv.get("instance", ""))
            if other[1] == self.instance or self.refused:
                continue
            if other < (self.started_ns, self.instance):
                self._refuse(f"another sim is already running in namespace {self._node.get_namespace()} "
                             f"(started earlier, {other[1]})")
            else:
                self._later_peers.add(other[1])
                self._node.get_logger().warning(f"a second sim ({other[1]}) appeared in this namespace; it will "
                                                "stop", throttle_duration_sec=10.0)

    def _refuse(self, why: str) -> None:
        self.refused = (f"{why}: start this one in a namespace of its own (--ros-args -r __ns:=/rig2) or "
                        "another ROS_DOMAIN_ID")
        self._node.get_logger().error(self.refused)
        self._on_refuse(self.refused)
