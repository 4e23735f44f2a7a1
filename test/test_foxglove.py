"""Live view without a ROS install: the ``foxglove_bridge`` executable serves the rig's topics
over the Foxglove WebSocket protocol. A plain WebSocket client that speaks the protocol
(``foxglove.sdk.v1``: serverInfo, advertise, subscribe, binary message data) subscribes and
decodes what arrives; the shipped layout plots what the bridge advertises."""

from __future__ import annotations

import asyncio
import json
import socket
import struct

import numpy as np
import pytest
import websockets
from helpers import REPO
from rclpy.serialization import deserialize_message
from rosutil import start_node, stop_all
from sensor_msgs.msg import JointState, PointCloud2

from rotor_rig.analysis.features import FEATURES
from rotor_rig.nodes.blocks import block_array

FAST = REPO / "config" / "fast.yaml"
MESSAGE_DATA = 0x01      # server → client binary opcodes: message data (subscription id u32, log time u64,
TIME = 0x02              # payload) and the server's time (u64 ns: the rig's simulated time)


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


async def foxglove_session(port: int, topics: list[str], count: int, timeout: float = 120.0) -> dict:
    """Connect, read serverInfo and the channels, subscribe to ``topics``, collect ``count``
    messages of each: {"info", "channels", "messages": {topic: [(log_time, payload)]}}."""
    deadline = asyncio.get_running_loop().time() + timeout
    while True:                                        # the server starts with the node
        try:
            ws = await websockets.connect(f"ws://127.0.0.1:{port}", subprotocols=["foxglove.sdk.v1"])
            break
        except OSError:
            if asyncio.get_running_loop().time() > deadline:
                raise
            await asyncio.sleep(0.2)
    async with ws:
        assert ws.subprotocol == "foxglove.sdk.v1"
        info = json.loads(await ws.recv())
        assert info["op"] == "serverInfo"
        channels: dict[str, dict] = {}
        got: dict[str, list] = {t: [] for t in topics}
        subscribed: dict[int, str] = {}
        times: list[int] = []
        while any(len(v) < count for v in got.values()):
            raw = await asyncio.wait_for(ws.recv(), timeout=max(1.0, deadline - asyncio.get_running_loop().time()))
            if isinstance(raw, str):
                msg = json.loads(raw)
                if msg["op"] == "advertise":
                    new = []
                    for ch in msg["channels"]:
                        channels[ch["topic"]] = ch
                        if ch["topic"] in got and ch["id"] not in subscribed.values():
                            sub_id = len(subscribed)
                            subscribed[sub_id] = ch["topic"]
                            new.append({"id": sub_id, "channelId": ch["id"]})
                    if new:
                        await ws.send(json.dumps({"op": "subscribe", "subscriptions": new}))
                continue
            if raw[0] == TIME:
                times.append(struct.unpack_from("<Q", raw, 1)[0])
                continue
            assert raw[0] == MESSAGE_DATA, raw[0]
            sub_id, log_time = struct.unpack_from("<IQ", raw, 1)
            topic = subscribed[sub_id]
            if len(got[topic]) < count:
                got[topic].append((log_time, bytes(raw[13:])))
    return {"info": info, "channels": channels, "messages": got, "times": times}


@pytest.mark.timeout(300)
def test_a_foxglove_client_subscribes_and_decodes_the_rig(colcon_install):
    port = free_port()
    sim = start_node(colcon_install, "sim", "-p", f"config_file:={FAST}", "-p", "pacing:=max")
    bridge = start_node(colcon_install, "foxglove_bridge", "-p", f"port:={port}")
    try:
        topics = ["/rotor_rig/accelerometer", "/rotor_rig/features", "/rotor_rig/joint_states", "/diagnostics"]
        session = asyncio.run(foxglove_session(port, topics, count=3))
    finally:
        results = stop_all(bridge, sim)
    for rc, err in results:
        assert rc == 0 and "Traceback" not in err, err[-2000:]
    info, channels, msgs = session["info"], session["channels"], session["messages"]
    assert "clientPublish" not in info["capabilities"]          # no client-to-rig publishing by default
    assert "time" in info["capabilities"]
    for topic in topics:
        assert channels[topic]["encoding"] == "cdr" and channels[topic]["schemaEncoding"] == "ros2msg"
    assert channels["/rotor_rig/accelerometer"]["schemaName"] == "sensor_msgs/msg/PointCloud2"
    block = block_array(deserialize_message(msgs["/rotor_rig/accelerometer"][-1][1], PointCloud2))
    assert block.size > 0 and np.all(np.isfinite(block["bearing1_0deg_radial[m/s^2]"]))
    feats = deserialize_message(msgs["/rotor_rig/features"][-1][1], JointState)
    assert feats.name[0] == "bearing1_0deg_radial/rms" and len(feats.name) == len(FEATURES) * 4
    joints = deserialize_message(msgs["/rotor_rig/joint_states"][-1][1], JointState)
    assert joints.name == ["rotor", "cage_1", "cage_2"]
    log_times = [t for t, _ in msgs["/rotor_rig/accelerometer"]]
    assert log_times == sorted(log_times) and log_times[-1] > 0    # stamped in simulated time
    assert session["times"] == sorted(session["times"]) and session["times"][0] > 0   # the rig's clock


def test_the_shipped_layout_plots_what_the_rig_publishes(colcon_install):
    """Every topic the installed Foxglove layout plots is one the bridge serves, and the
    feature indices it plots name the features it says."""
    layout = json.loads((colcon_install / "rotor_rig" / "share" / "rotor_rig"
                         / "rotor_rig.foxglove-layout.json").read_text())
    served = {"/rotor_rig/accelerometer", "/rotor_rig/displacement", "/rotor_rig/features",
              "/rotor_rig/joint_states", "/rotor_rig/internals", "/diagnostics", "/clock"}
    names = [f"{c}/{f}" for f in FEATURES for c in ("bearing1_0deg_radial", "bearing1_90deg_radial",
                                                    "bearing2_0deg_radial", "bearing2_90deg_radial")]
    for panel, cfg in layout["configById"].items():
        for path in cfg.get("paths", []):
            topic = path["value"].split(".")[0]
            assert topic in served, (panel, path)
            if topic == "/rotor_rig/features":
                channel, feature = names[int(path["value"].split("[")[1].rstrip("]"))].split("/")
                assert feature.replace("_", " ") in (cfg["title"] + " " + path["label"]).lower(), (path, feature)
                if path["label"].startswith("bearing"):
                    assert path["label"].replace("°", "deg").replace(" ", "_") == channel, (path, channel)
        for key in ("topicPath", "topicToRender"):
            if key in cfg:
                assert cfg[key] in served, (panel, cfg[key])


def test_a_malformed_client_message_is_dropped_and_never_poisons_the_channel():
    """With ``client_publish``, a client's message that is not the topic's CDR (empty,
    truncated) is dropped and counted; the next good one reaches the rig's subscribers."""
    from types import SimpleNamespace

    from rclpy.parameter import Parameter
    from rclpy.serialization import serialize_message
    from rosutil import Harness
    from std_msgs.msg import Float64

    from rotor_rig.nodes.foxglove_bridge import FoxgloveBridge

    with Harness() as h:
        bridge = h.add(FoxgloveBridge(context=h.ctx, parameter_overrides=[
            Parameter("port", value=0), Parameter("client_publish", value=True)]))
        heard: list = []
        h.probe.create_subscription(Float64, "/rotor_rig/motor_torque", heard.append, 10)
        inputs = bridge.client_inputs
        client, channel = SimpleNamespace(id=1), SimpleNamespace(id=7, topic="/rotor_rig/motor_torque", encoding="cdr")
        inputs.on_client_advertise(client, channel)
        h.spin_until(lambda: bridge.count_subscribers("/rotor_rig/motor_torque") > 0, 30, "the probe matched")
        for payload in (b"", b"\x00\x01\x00", serialize_message(Float64(data=0.25))):
            inputs.on_message_data(client, 7, payload)
        h.spin_until(lambda: heard, 30, "the good command")
        h.spin_for(0.3)
        assert [m.data for m in heard] == [0.25]
        assert inputs.dropped == 2 and inputs.forwarded == 1
        bridge.server.stop()
