"""Record ROS 2 topics to a rosbag2-compatible MCAP file, from Python (no rosbag2 needed).

Messages are taken serialized (CDR, ``raw=True`` subscriptions) and written unchanged with
``ros2msg`` schemas — the ``.msg`` definition with its dependencies, as rosbag2 writes them —
so ``ros2 bag``, Foxglove, PlotJuggler, ``mcap-ros2-support`` and ``rosbags`` read the file.
Log and publish times are the simulated time (the last ``/clock``), in ns.
"""

from __future__ import annotations

import os
import re
from pathlib import Path

from mcap.writer import CompressionType, Writer
from rclpy.node import Node
from rclpy.qos import QoSProfile, ReliabilityPolicy
from rclpy.serialization import deserialize_message
from rosgraph_msgs.msg import Clock

from .blocks import to_seconds

__all__ = ["McapRecorder", "clock_ns", "msg_definition", "type_name"]

_PRIMITIVE = {"bool", "byte", "char", "float32", "float64", "int8", "uint8", "int16", "uint16", "int32", "uint32",
              "int64", "uint64", "string", "wstring"}
_SEPARATOR = "=" * 80


def _msg_file(pkg: str, name: str) -> Path:
    import sys

    prefixes = [p for p in os.environ.get("AMENT_PREFIX_PATH", "").split(os.pathsep) if p] + [sys.prefix]
    for prefix in prefixes:
        p = Path(prefix) / "share" / pkg / "msg" / f"{name}.msg"
        if p.is_file():
            return p
    raise FileNotFoundError(f"{pkg}/msg/{name}.msg not found under AMENT_PREFIX_PATH or {sys.prefix}")


def type_name(cls: type) -> str:
    """``pkg/msg/Name`` of a message class."""
    return f"{cls.__module__.split('.')[0]}/msg/{cls.__name__}"


def clock_ns(data: bytes) -> int:
    """The time (ns) in a serialized ``rosgraph_msgs/Clock``."""
    return round(to_seconds(deserialize_message(data, Clock).clock) * 1e9)


def msg_definition(type_name: str) -> str:
    """ros2msg schema text of ``pkg/msg/Name``: its .msg file, then each dependency once
    (``MSG: pkg/msg/Dep`` sections, depth first)."""
    pkg, _, name = type_name.partition("/msg/")
    main = _msg_file(pkg, name).read_text()
    out, seen, todo = [main], set(), [(pkg, main)]
    while todo:
        here, text = todo.pop(0)
        for line in text.splitlines():
            tokens = line.split("#", 1)[0].split()
            if len(tokens) < 2:
                continue
            ftype = re.sub(r"<=\d+$", "", re.sub(r"\[.*\]$", "", tokens[0]))
            if ftype in _PRIMITIVE:   # primitives, and constants (always primitive)
                continue
            dep_pkg, _, dep = ftype.rpartition("/")
            dep_pkg = dep_pkg.replace("/msg", "") or here
            key = f"{dep_pkg}/msg/{dep}"
            if key in seen:
                continue
            seen.add(key)
            text_dep = _msg_file(dep_pkg, dep).read_text()
            out.append(f"{_SEPARATOR}\nMSG: {key}\n{text_dep}")
            todo.append((dep_pkg, text_dep))
    return "\n".join(out)


class McapRecorder(Node):
    """Subscribes to ``topics`` (name → message class) and writes every message to ``path``."""

    def __init__(self, path: str | Path, topics: dict[str, type], **kwargs) -> None:
        super().__init__("recorder", **kwargs)
        self.path = Path(path)
        self._file = open(self.path, "wb")
        self._writer = Writer(self._file, compression=CompressionType.LZ4)
        self._writer.start(profile="ros2", library="rotor_rig")
        self._t_ns = 0
        self.counts: dict[str, int] = {}
        qos = QoSProfile(depth=10000, reliability=ReliabilityPolicy.RELIABLE)
        for topic, cls in topics.items():
            name = type_name(cls)
            schema = self._writer.register_schema(name=name, encoding="ros2msg", data=msg_definition(name).encode())
            channel = self._writer.register_channel(topic=topic, message_encoding="cdr", schema_id=schema)
            self.counts[topic] = 0
            self.create_subscription(cls, topic, self._writer_for(topic, channel, cls is Clock), qos, raw=True)

    def _writer_for(self, topic: str, channel: int, is_clock: bool):
        def write(data: bytes) -> None:
            if is_clock:
                self._t_ns = max(self._t_ns, clock_ns(data))
            self._writer.add_message(channel, log_time=self._t_ns, data=data, publish_time=self._t_ns,
                                     sequence=self.counts[topic])
            self.counts[topic] += 1

        return write

    def close(self) -> None:
        if self._file.closed:
            return
        self._writer.finish()
        self._file.close()
