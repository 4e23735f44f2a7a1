"""Soak: the sim node for N minutes of wall time with a subscriber attached.

Starts ``sim`` (realtime pacing, fast preset by default) as its own process, subscribes to
every stream from this one, and prints every ``--every`` seconds: simulated time, the
sim's and this subscriber's resident memory, blocks received and lost, and the lag of the
newest block behind /clock (a growing lag would be a growing queue).

    .venv/bin/python benchmarks/soak.py [--minutes 10] [--config config/fast.yaml]
"""

from __future__ import annotations

import argparse
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))
os.environ.setdefault("ROS_AUTOMATIC_DISCOVERY_RANGE", "LOCALHOST")
os.environ.setdefault("ROS_DOMAIN_ID", str(150 + os.getpid() % 50))

import rclpy  # noqa: E402
from rclpy.executors import SingleThreadedExecutor  # noqa: E402
from rosgraph_msgs.msg import Clock  # noqa: E402
from sensor_msgs.msg import JointState, PointCloud2  # noqa: E402

from rotor_rig.nodes.blocks import block_array, to_seconds  # noqa: E402


def rss_mb(pid: int) -> float:
    for line in Path(f"/proc/{pid}/status").read_text().splitlines():
        if line.startswith("VmRSS:"):
            return int(line.split()[1]) / 1024
    return float("nan")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--minutes", type=float, default=10.0)
    ap.add_argument("--config", default=str(ROOT / "config" / "fast.yaml"))
    ap.add_argument("--pacing", default="realtime", choices=["realtime", "max"])
    ap.add_argument("--every", type=float, default=60.0, help="report period (wall s)")
    args = ap.parse_args()
    env = dict(os.environ, PYTHONPATH=str(ROOT))
    sim = subprocess.Popen([sys.executable, "-m", "rotor_rig.nodes.sim", "--ros-args", "-p",
                            f"config_file:={args.config}", "-p", f"pacing:={args.pacing}"], env=env,
                           stderr=subprocess.DEVNULL)
    rclpy.init()
    node = rclpy.create_node("soak_subscriber")
    state = {"acc": 0, "lost": 0, "last": None, "t_block": 0.0, "clock": 0.0, "joints": 0}

    def on_acc(msg: PointCloud2) -> None:
        idx = block_array(msg)["index"]
        if state["last"] is not None and idx[0] != state["last"] + 1:
            state["lost"] += 1
        state["last"] = int(idx[-1])
        state["acc"] += 1
        state["t_block"] = to_seconds(msg.header.stamp)

    node.create_subscription(PointCloud2, "/rotor_rig/accelerometer", on_acc, 500)
    node.create_subscription(PointCloud2, "/rotor_rig/displacement", lambda m: None, 500)
    node.create_subscription(JointState, "/rotor_rig/joint_states",
                             lambda m: state.__setitem__("joints", state["joints"] + 1), 5000)
    node.create_subscription(Clock, "/clock", lambda m: state.__setitem__("clock", to_seconds(m.clock)), 10)
    ex = SingleThreadedExecutor()
    ex.add_node(node)
    t_end = time.monotonic() + 60 * args.minutes
    next_report = time.monotonic() + 10.0
    first = None
    print(f"soak: sim pid {sim.pid}, {args.config}, pacing {args.pacing}, {args.minutes:g} min", flush=True)
    try:
        while time.monotonic() < t_end and sim.poll() is None:
            ex.spin_once(timeout_sec=0.05)
            if time.monotonic() >= next_report:
                row = (time.monotonic(), state["clock"], rss_mb(sim.pid), rss_mb(os.getpid()), state["acc"],
                       state["lost"], state["clock"] - state["t_block"], state["joints"])
                first = first or row
                print(f"wall {row[0] - first[0]:7.1f} s  sim {row[1]:8.2f} s  RSS sim {row[2]:7.1f} MB  "
                      f"subscriber {row[3]:6.1f} MB  blocks {row[4]:7d} lost {row[5]}  "
                      f"lag {row[6] * 1e3:6.1f} ms  joint_states {row[7]}", flush=True)
                next_report += args.every
    finally:
        sim.send_signal(signal.SIGINT)
        rc = sim.wait(timeout=30)
        ex.shutdown()
        node.destroy_node()
        rclpy.try_shutdown()
    if first:
        print(f"RSS sim: start {first[2]:.1f} MB, end {row[2]:.1f} MB; subscriber: start {first[3]:.1f}, end "
              f"{row[3]:.1f} MB; {row[4]} blocks, {row[5]} lost; sim exit code {rc}")


if __name__ == "__main__":
    main()
