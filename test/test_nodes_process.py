"""The node executables across processes: resolved the way ``ros2 run`` does from
a colcon install, started as subprocesses, heard by a subscriber in the test process,
stopped with SIGINT; and the throughput of the blocks at the default rates."""

from __future__ import annotations

import numpy as np
import pytest
import yaml
from helpers import REPO
from rosutil import Harness, start_node, stop_all, stop_node
from sensor_msgs.msg import JointState, PointCloud2

from rotor_rig.config import read_scenario, read_yaml
from rotor_rig.nodes.blocks import block_array, to_seconds


def test_executables_run_across_processes_and_stop_on_sigint(colcon_install):
    fast = REPO / "config" / "fast.yaml"
    sim = start_node(colcon_install, "sim", "-p", f"config_file:={fast}", "-p", "pacing:=lockstep")
    ctl = start_node(colcon_install, "speed_controller")
    try:
        with Harness() as h:
            joints, blocks = [], []
            h.probe.create_subscription(JointState, "/rotor_rig/joint_states", joints.append, 5000)
            h.probe.create_subscription(PointCloud2, "/rotor_rig/accelerometer", blocks.append, 500)
            h.spin_until(lambda: joints and joints[-1].velocity[0] > 50.0, 120, "the rotor spinning up")
            assert blocks and blocks[-1].width > 0
            assert joints[-1].effort[0] > 0   # the controller's torque, reported back by the sim
    finally:
        (rc_sim, err_sim), (rc_ctl, err_ctl) = stop_all(sim, ctl)
    assert rc_sim == 0 and "Traceback" not in err_sim, err_sim
    assert rc_ctl == 0 and "Traceback" not in err_ctl, err_ctl


def test_bad_config_exits_with_one_line_naming_the_key(colcon_install, tmp_path):
    data = read_scenario(REPO / "config" / "fast.yaml")
    data["bearing"]["ball_count"] = 2
    bad = tmp_path / "bad.yaml"
    bad.write_text(yaml.safe_dump(data))
    proc = start_node(colcon_install, "sim", "-p", f"config_file:={bad}")
    _, err = proc.communicate(timeout=120)
    rc = proc.returncode
    lines = [ln for ln in err.splitlines() if ln.strip()]
    assert rc == 2
    assert lines[-1].startswith("sim: config error: bearing.ball_count = 2:"), err
    assert "Traceback" not in err


@pytest.mark.timeout(300)
def test_no_block_dropped_at_the_default_rates_over_10_s(colcon_install, tmp_path):
    """The fast model at the paper preset's rates (accelerometers 51.2 kHz, displacements
    10.24 kHz, joint states 1.024 kHz), pacing ``max``: a subscriber in another process gets
    every block of 10 s of simulated time."""
    data = read_scenario(REPO / "config" / "fast.yaml")
    paper = read_yaml(REPO / "config" / "paper.yaml")["simulation"]
    data["simulation"].update(accelerometer_rate=paper["accelerometer_rate"], oversampling=2,
                              displacement_decimation=paper["displacement_decimation"],
                              speed_decimation=paper["speed_decimation"])
    cfg = tmp_path / "rates.yaml"
    cfg.write_text(yaml.safe_dump(data))
    sim = start_node(colcon_install, "sim", "-p", f"config_file:={cfg}", "-p", "pacing:=max")
    try:
        with Harness() as h:
            acc, disp, joints = [], [], []
            h.probe.create_subscription(PointCloud2, "/rotor_rig/accelerometer",
                                        lambda m: acc.append(block_array(m)["index"][[0, -1]]), 1000)
            h.probe.create_subscription(PointCloud2, "/rotor_rig/displacement",
                                        lambda m: disp.append(block_array(m)["index"][[0, -1]]), 1000)
            h.probe.create_subscription(JointState, "/rotor_rig/joint_states",
                                        lambda m: joints.append(to_seconds(m.header.stamp)), 20000)
            h.spin_until(lambda: acc, 60, "the first block")
            first = acc[0][0]
            h.spin_until(lambda: acc[-1][1] - first >= 10.0 * 51200, 240, "10 s simulated")
    finally:
        rc, err = stop_node(sim)
    assert rc == 0, err
    for name, got in (("accelerometer", acc), ("displacement", disp)):
        idx = np.array(got)
        gaps = int(np.sum(idx[1:, 0] != idx[:-1, 1] + 1))
        assert gaps == 0, f"{gaps} {name} blocks lost"
    js = np.array(joints)
    expected = (js[-1] - js[0]) * 1024 + 1
    print(f"\n{len(acc)} accelerometer + {len(disp)} displacement blocks, none lost; joint_states "
          f"{len(js)} of {expected:.0f}")
    assert len(js) == pytest.approx(expected, abs=2)
