"""The sim's topics, defined once: what it publishes and what it listens to, with their
message types, QoS groups and the engine stream each output carries
(:data:`~rotor_rig.engine.streams.STREAMS`). The node creates its publishers and subscriptions
from this table and publishes each chunk's streams on the topics that carry them, in the
table's order; the run job records and the Foxglove bridge forwards from it, and the README's
topic table is checked against it (test/test_sim_parts.py); units and rates: README, "Topics"."""

from __future__ import annotations

from dataclasses import dataclass

from diagnostic_msgs.msg import DiagnosticArray
from geometry_msgs.msg import WrenchStamped
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import JointState, PointCloud2
from std_msgs.msg import Float64

__all__ = ["GLOBAL_TOPICS", "RIG_TOPICS", "SIM_INPUTS", "SIM_OUTPUTS", "Topic"]


@dataclass(frozen=True)
class Topic:
    """One topic of the sim: ``name`` relative to the rig's namespace (or absolute, ``/…``),
    its message class, the ``qos.<group>`` parameters that set its QoS (None: a fixed QoS),
    the parameter that switches it on (None: always there), and the engine stream whose
    samples it carries, each chunk's (None: not a stream's) — as PointCloud2 blocks, or, for
    ``joint_states`` and ``features``, the messages the sim makes of them."""
    name: str
    message: type
    qos_group: str | None = None
    switch: str | None = None
    stream: str | None = None


SIM_OUTPUTS = (
    Topic("accelerometer", PointCloud2, "blocks", stream="accelerometer"),
    Topic("features", JointState, "features", stream="accelerometer"),
    Topic("tachometer", PointCloud2, "blocks", stream="tachometer"),
    Topic("displacement", PointCloud2, "blocks", stream="displacement"),
    Topic("internals", PointCloud2, "blocks", switch="publish_internals", stream="internals"),
    Topic("joint_states", JointState, "joint_states", stream="speed"),
    Topic("/clock", Clock),
    Topic("/diagnostics", DiagnosticArray),
)
"""What the sim publishes, in the order it publishes each chunk."""

SIM_INPUTS = (
    Topic("motor_torque", Float64, switch="control_surface"),
    Topic("joint_commands", JointState, switch="control_surface"),
    Topic("load", WrenchStamped, switch="control_surface"),
)
"""What the sim subscribes to (its control surface)."""

RIG_TOPICS = {t.name: t.message for t in SIM_OUTPUTS if not t.name.startswith("/")}
"""What the sim publishes under its namespace (relative name → message class)."""
GLOBAL_TOPICS = {t.name: t.message for t in SIM_OUTPUTS if t.name.startswith("/")}
"""What the sim publishes under global names."""
