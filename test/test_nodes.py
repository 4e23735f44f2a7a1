"""The ROS 2 node suite in-process: both nodes and a probe on one executor inside
the test, isolated domain (conftest), every wait with a deadline."""

from __future__ import annotations

import math

import numpy as np
import pytest
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus
from helpers import REPO
from rclpy.parameter import Parameter
from rosgraph_msgs.msg import Clock
from rosutil import Harness
from sensor_msgs.msg import JointState, PointCloud2
from std_msgs.msg import Float64
from std_srvs.srv import SetBool, Trigger

from rotor_rig.nodes.blocks import block_array, block_channels, block_rate, to_seconds
from rotor_rig.nodes.sim import SimNode
from rotor_rig.nodes.speed_controller import SpeedController
from rotor_rig.units import RPM

FAST = str(REPO / "config" / "fast.yaml")


class Recorder:
    """Everything the probe hears, by topic."""

    def __init__(self, h: Harness, ns: str = "/rotor_rig") -> None:
        self.msgs: dict[str, list] = {k: [] for k in ("acc", "disp", "joint", "clock", "diag")}
        p = h.probe
        p.create_subscription(PointCloud2, f"{ns}/accelerometer", self.msgs["acc"].append, 500)
        p.create_subscription(PointCloud2, f"{ns}/displacement", self.msgs["disp"].append, 500)
        p.create_subscription(JointState, f"{ns}/joint_states", self.msgs["joint"].append, 5000)
        p.create_subscription(Clock, "/clock", self.msgs["clock"].append, 100)
        p.create_subscription(DiagnosticArray, "/diagnostics", self.msgs["diag"].append, 100)

    def last_diag(self) -> dict[str, str]:
        st = self.msgs["diag"][-1].status[0]
        return {"level": st.level, "message": st.message, **{kv.key: kv.value for kv in st.values}}


def drain(h: Harness, seconds: float = 0.5) -> None:
    """Pause the sim and let the probe take what is queued (one executor serves all: in
    ``max`` pacing the sim's timer is always ready and the probe takes one message per
    subscription and wait)."""
    h.call(h.probe.create_client(SetBool, "/rotor_rig/pause"), SetBool.Request(data=True))
    h.spin_for(seconds)


def sim_node(h: Harness, pacing: str = "max", **params) -> SimNode:
    overrides = [Parameter("pacing", value=pacing), Parameter("diagnostics_period", value=0.1),
                 Parameter("discovery_wait", value=0.0)]   # one sim per test (the check: test_rig_robustness)
    overrides += [Parameter(k, value=v) for k, v in params.items()]
    return h.add(SimNode(config_file=FAST, context=h.ctx, parameter_overrides=overrides))


def spin_up(sim: SimNode, rpm: float = 3600.0) -> None:
    """Test set-up: put the rotor at speed directly (the closed loop is tested on its own)."""
    w = rpm * RPM
    sim.engine.y[sim.engine.system.rotor.layout.omega] = w
    sim.engine.set_speed_profile(w, 0.0)


def test_topics_types_rates_units_and_contiguous_blocks():
    with Harness() as h:
        rec = Recorder(h)
        sim = sim_node(h)
        h.spin_until(lambda: sim.engine.t >= 0.3 and rec.msgs["diag"], 60, "0.3 s simulated")
        drain(h)
        cfg = sim.cfg.simulation
        acc, disp = rec.msgs["acc"], rec.msgs["disp"]
        assert len(acc) >= 25 and len(disp) >= 25
        assert block_channels(acc[0]) == [(f"bearing{b}_{a:g}deg_radial", "m/s^2") for b in (1, 2)
                                          for a in cfg.sensor_angles_deg]
        assert block_channels(disp[0]) == [(n, "m") for n in ("disc_x", "disc_y", "inner_ring1_x", "inner_ring1_y",
                                                              "inner_ring2_x", "inner_ring2_y")]
        disp_rate = cfg.accelerometer_rate / cfg.displacement_decimation
        for blocks, rate in ((acc, cfg.accelerometer_rate), (disp, disp_rate)):
            assert block_rate(blocks[3]) == pytest.approx(rate, rel=1e-9)
            arrays = [block_array(m) for m in blocks]
            idx = np.concatenate([a["index"] for a in arrays])
            np.testing.assert_array_equal(idx, np.arange(idx[0], idx[0] + idx.size))   # no gap, no repeat
            t = np.concatenate([a["t"] for a in arrays])
            np.testing.assert_allclose(t, idx / rate, rtol=0, atol=1e-12)
            for m, a in zip(blocks, arrays, strict=True):
                assert to_seconds(m.header.stamp) == pytest.approx(a["t"][0], abs=1e-9)
                assert all(np.all(np.isfinite(a[name])) for name in a.dtype.names)
        # accelerometer blocks of about 10 ms, one per chunk
        assert acc[3].width == round(cfg.accelerometer_rate * 0.01)
        joint = rec.msgs["joint"]
        stamps = np.array([to_seconds(m.header.stamp) for m in joint])
        assert joint[0].name == ["rotor", "cage_1", "cage_2"]
        rate = (len(stamps) - 1) / (stamps[-1] - stamps[0])
        assert rate >= 1000.0
        assert np.all(np.diff(stamps) > 0)
        clocks = [to_seconds(m.clock) for m in rec.msgs["clock"]]
        assert clocks == sorted(clocks) and clocks[-1] == pytest.approx(sim.engine.t, abs=0.011)
        d = rec.last_diag()
        for key in ("real_time_factor", "power_balance_residual", "mean_race_slip_m_s", "damage",
                    "numerical_failures", "sim_time_s"):
            assert key in d
        assert d["damage"] == "off" and d["numerical_failures"] == "0"
        assert abs(float(d["power_balance_residual"])) < 1e-2
        rtf = max(float(kv.value) for m in rec.msgs["diag"] for kv in m.status[0].values
                  if kv.key == "real_time_factor")
        print(f"\naccelerometer {block_rate(acc[3]):.0f} Hz in blocks of {acc[3].width}, displacement "
              f"{block_rate(disp[3]):.0f} Hz, joint_states {rate:.1f} Hz; RTF up to {rtf:.2f}")


def test_closed_loop_reaches_the_setpoint_in_lockstep():
    """Speed controller (paper gains) and sim in lockstep: 0 → 3600 rpm in about 1 s; the
    proportional loop settles drag/kp below the setpoint (the paper's 3585 rpm)."""
    with Harness() as h:
        rec = Recorder(h)
        sim = sim_node(h, pacing="lockstep")
        ctl = h.add(SpeedController(context=h.ctx))
        h.spin_until(lambda: sim.engine.t >= 1.6, 120, "1.6 s simulated")
        joint = rec.msgs["joint"]
        t = np.array([to_seconds(m.header.stamp) for m in joint])
        w = np.array([m.velocity[0] for m in joint])
        sp = ctl.get_parameter("setpoint").value
        t99 = t[np.argmax(w >= 0.99 * sp)] if np.any(w >= 0.99 * sp) else math.inf
        final = w[t > t[-1] - 0.1].mean()
        print(f"\n99 % of {sp / RPM:.0f} rpm at t = {t99:.3f} s; final {final / RPM:.1f} rpm; "
              f"{ctl.commands} commands for {sim.chunks_run} chunks")
        assert 0.7 < t99 < 1.3
        assert 0.99 * sp < final < sp
        assert ctl.commands >= sim.chunks_run - 1   # one command per control period


def test_lockstep_closed_loop_is_deterministic():
    runs = []
    for _ in range(2):
        with Harness() as h:
            sim = sim_node(h, pacing="lockstep")
            h.add(SpeedController(context=h.ctx))
            engine = sim.engine
            h.spin_until(lambda e=engine: e.t >= 0.15, 60, "0.15 s simulated")
            runs.append((engine.y.copy(), engine.t))
    np.testing.assert_array_equal(runs[0][0], runs[1][0])


def test_damage_toggle_changes_the_accelerometer_and_is_reported():
    with Harness() as h:
        rec = Recorder(h)
        sim = sim_node(h)
        spin_up(sim)
        client = h.probe.create_client(SetBool, "/rotor_rig/set_damage")
        h.spin_until(lambda: sim.engine.t >= 0.1, 60, "0.1 s healthy")
        n0 = len(rec.msgs["acc"])
        resp = h.call(client, SetBool.Request(data=True))
        assert resp.success and "spall on" in resp.message and "inner_race" in resp.message
        t_on = sim.engine.t
        h.spin_until(lambda: sim.engine.t >= t_on + 0.1, 60, "0.1 s damaged")
        drain(h)

        def peak(msgs):
            a = np.concatenate([block_array(m)["bearing1_0deg_radial[m/s^2]"] for m in msgs])
            return np.abs(a).max()

        healthy = peak(rec.msgs["acc"][2:n0])
        damaged = peak([m for m in rec.msgs["acc"] if to_seconds(m.header.stamp) > t_on + 0.02])
        print(f"\nbearing 1 accelerometer peak: healthy {healthy:.1f}, spall on {damaged:.1f} m/s²")
        assert damaged > 3 * healthy
        assert rec.last_diag()["damage"] == "on"
        resp = h.call(client, SetBool.Request(data=False))
        assert resp.success and not sim.engine.damaged and "spall off" in resp.message


def test_bad_requests_are_rejected_and_the_simulation_continues():
    with Harness() as h:
        rec = Recorder(h)
        sim = sim_node(h)
        h.spin_until(lambda: sim.engine.t >= 0.05, 60)
        # parameters: out of range, not a choice, a geometry the config rules forbid
        for name, value, words in (("pacing", "warp", "must be one of"),
                                   ("damage.depth", 0.01, ""),
                                   ("damage.location", "ball", "inner_race or outer_race"),
                                   ("damage.bearing", 0, ""),          # bearings are 1 and 2
                                   ("torque_timeout", -1.0, "")):
            result = sim.set_parameters([Parameter(name, value=value)])[0]
            assert not result.successful and words in result.reason, (name, result.reason)
        assert sim.get_parameter("pacing").value == "max"
        assert sim.get_parameter("damage.location").value == "inner_race"
        assert sim.get_parameter("damage.bearing").value == 1
        # a geometry change is accepted now and applied at the next toggle
        assert sim.set_parameters([Parameter("damage.depth", value=1e-4)])[0].successful
        assert sim.engine.config.damage.depth == 0.25e-3
        # non-finite torque commands are rejected, the last good one held
        pub = h.probe.create_publisher(Float64, "/rotor_rig/motor_torque", 10)
        h.spin_until(lambda: pub.get_subscription_count() > 0, 10)
        pub.publish(Float64(data=0.2))
        h.spin_until(lambda: sim.applied_torque == 0.2, 10, "torque 0.2")
        for bad in (math.nan, math.inf):
            pub.publish(Float64(data=bad))
        h.spin_until(lambda: sim.rejected_torque_commands == 2, 10, "two rejections")
        assert sim.applied_torque == 0.2
        t = sim.engine.t
        h.spin_until(lambda: sim.engine.t > t + 0.05, 60, "the simulation going on")
        client = h.probe.create_client(SetBool, "/rotor_rig/set_damage")
        assert h.call(client, SetBool.Request(data=True)).success
        assert sim.engine.config.damage.depth == 1e-4
        h.spin_for(0.2)
        assert rec.last_diag()["rejected_torque_commands"] == "2"


def test_torque_timeout_sets_zero_and_warns():
    with Harness() as h:
        rec = Recorder(h)
        sim = sim_node(h, torque_timeout=0.05)
        pub = h.probe.create_publisher(Float64, "/rotor_rig/motor_torque", 10)
        h.spin_until(lambda: pub.get_subscription_count() > 0, 10)
        pub.publish(Float64(data=0.5))
        h.spin_until(lambda: sim.applied_torque == 0.5, 10, "torque applied")
        t_cmd = sim.last_command_time
        h.spin_until(lambda: sim.engine.t > t_cmd + 0.1, 60)
        drain(h)
        # the joint states the sim published past the timeout reach the probe (a loaded machine
        # can hold them back longer than the drain's spin)
        h.spin_until(lambda: any(to_seconds(m.header.stamp) > t_cmd + 0.1 for m in rec.msgs["joint"]), 60,
                     "the joint states past the timeout")
        assert sim.applied_torque == 0.0
        after = [m.effort[0] for m in rec.msgs["joint"] if to_seconds(m.header.stamp) > t_cmd + 0.07]
        assert after and max(after) == 0.0
        d = rec.last_diag()
        assert d["level"] == DiagnosticStatus.WARN and "no motor_torque" in d["message"]
        assert d["torque_timed_out"] == "true"


@pytest.mark.filterwarnings("ignore:overflow:RuntimeWarning")   # the poisoned state's energy
def test_numerical_failure_is_never_published_and_reset_recovers():
    with Harness() as h:
        rec = Recorder(h)
        sim = sim_node(h)
        h.spin_until(lambda: sim.engine.t >= 0.05, 60)
        sim.engine.y[sim.engine.system.rotor.layout.omega] = 1e300   # poison the state
        h.spin_until(lambda: sim.numerical_failures == 1, 30, "the failure")
        t_fail = sim.engine.t
        h.spin_for(0.3)   # what was published before the failure arrives
        n_acc = len(rec.msgs["acc"])
        h.spin_for(0.5)
        assert "numerical failure" in sim.pacing.holds and sim.engine.t == t_fail
        assert len(rec.msgs["acc"]) == n_acc            # nothing published after the failure
        assert all(to_seconds(m.header.stamp) < t_fail for m in rec.msgs["acc"])
        for m in rec.msgs["acc"]:
            a = block_array(m)
            assert all(np.all(np.isfinite(a[name])) for name in a.dtype.names)
        d = rec.last_diag()
        assert d["level"] == DiagnosticStatus.ERROR and "numerical failure" in d["message"]
        resp = h.call(h.probe.create_client(Trigger, "/rotor_rig/reset"), Trigger.Request())
        assert resp.success
        h.spin_until(lambda: sim.engine.t >= 0.05, 60, "running again after reset")
        assert np.all(np.isfinite(sim.engine.y))


def test_pause_resume_and_reset():
    with Harness() as h:
        sim = sim_node(h)
        pause = h.probe.create_client(SetBool, "/rotor_rig/pause")
        h.spin_until(lambda: sim.engine.t >= 0.05, 60)
        assert h.call(pause, SetBool.Request(data=True)).success
        t = sim.engine.t
        h.spin_for(0.3)
        assert sim.engine.t == t
        assert h.call(pause, SetBool.Request(data=False)).success
        h.spin_until(lambda: sim.engine.t > t + 0.02, 30)
        assert h.call(h.probe.create_client(Trigger, "/rotor_rig/reset"), Trigger.Request()).success
        assert sim.engine.t < 0.02


def test_realtime_pacing_never_runs_ahead_of_wall_time():
    import time

    with Harness() as h:
        sim = sim_node(h, pacing="realtime")
        h.spin_until(lambda: sim.engine.t > 0.0, 30)
        t0, w0 = sim.engine.t, time.monotonic()
        h.spin_for(1.0)
        ran = sim.engine.t - t0
        wall = time.monotonic() - w0
        assert ran > 0.0                          # it runs, and
        assert ran <= wall + sim.chunk + 1e-6     # never ahead of wall time (how fast: benchmarks/)


def _joint(t: float, w: float) -> JointState:
    from rotor_rig.nodes.blocks import stamp

    m = JointState()
    m.header.stamp = stamp(t)
    m.name = ["rotor", "cage_1", "cage_2"]
    m.velocity = [w, 0.0, 0.0]
    return m


def test_speed_controller_pi_limits_and_anti_windup():
    """The law on synthetic joint states (no sim): one command per control instant, torque
    within the limit, no windup while saturated, the integral removes the steady error, bad
    setpoints rejected."""
    with Harness() as h:
        ctl = h.add(SpeedController(context=h.ctx, parameter_overrides=[
            Parameter("gains", value="custom"), Parameter("kp", value=0.05), Parameter("ki", value=0.5),
            Parameter("torque_limit", value=2.0), Parameter("rate", value=100.0)]))
        heard: list = []
        h.probe.create_subscription(Float64, "/rotor_rig/motor_torque", heard.append, 100)
        h.spin_until(lambda: ctl.pub.get_subscription_count() > 0, 60, "a subscriber of motor_torque")
        sp = ctl.get_parameter("setpoint").value
        for i in range(200):                         # 1 kHz samples, far below the setpoint: saturated
            ctl.on_joint_state(_joint(i / 1000, 0.0))
        assert ctl.commands == 20 and ctl.last_command == 2.0
        assert ctl.integral == 0.0                   # frozen while saturated: no windup
        for i in range(200, 4000):                   # at the setpoint less 1 rad/s: the integral grows
            ctl.on_joint_state(_joint(i / 1000, sp - 1.0))
        assert ctl.last_command == pytest.approx(0.05 + 0.5 * ctl.integral)
        assert ctl.integral == pytest.approx(3.8, rel=0.02)
        ctl.on_joint_state(_joint(0.0, 0.0))         # time went back (sim reset): start afresh
        assert ctl.integral == 0.0
        assert not ctl.set_parameters([Parameter("gains", value="fuzzy")])[0].successful
        assert not ctl.set_parameters([Parameter("kp", value=-1.0)])[0].successful
        ctl.on_speed_setpoint(Float64(data=math.nan))
        assert ctl.get_parameter("setpoint").value == sp
        ctl.on_speed_setpoint(Float64(data=100.0))
        assert ctl.get_parameter("setpoint").value == 100.0


def test_foreign_and_non_finite_joint_states_are_skipped_and_counted():
    """A joint state with positions only (``joint_state_publisher``'s), one without the rotor, one
    whose rotor speed is NaN: the speed controller and the envelope monitor skip and count each
    (attribute ``skipped``), no command comes of them, and both answer the next good one."""
    from rotor_rig.nodes.envelope_monitor import EnvelopeMonitor

    with Harness() as h:
        ctl = h.add(SpeedController(context=h.ctx))
        mon = h.add(EnvelopeMonitor(context=h.ctx))
        heard: list = []
        h.probe.create_subscription(Float64, "/rotor_rig/motor_torque", heard.append, 100)
        pub = h.probe.create_publisher(JointState, "/rotor_rig/joint_states", 100)
        h.spin_until(lambda: ctl.pub.get_subscription_count() > 0 and pub.get_subscription_count() >= 2, 60,
                     "the nodes' subscriptions")
        positions = JointState(name=["rotor", "cage_1", "cage_2"], position=[0.1, 0.2, 0.3])
        other = JointState(name=["shaft"], velocity=[1.0])
        for m in (positions, other, _joint(0.0, math.nan)):
            pub.publish(m)
        h.spin_until(lambda: ctl.skipped == 3 and mon.skipped == 3, 30, "three skipped by each")
        h.spin_for(0.2)
        assert heard == [] and ctl.commands == 0
        pub.publish(_joint(0.01, 100.0))
        h.spin_until(lambda: heard, 30, "the good one answered")
        assert ctl.commands == 1 and math.isfinite(heard[0].data)


def test_a_controller_limit_beyond_the_rigs_is_held_at_the_rigs():
    """``torque_limit`` 30 N m against the rig's 20 N m (``scenario.max_motor_torque``), in
    lockstep: the commands sent before the sim's first /diagnostics are refused yet still answer
    their instants (the rig runs on, holding its torque), the controller then holds its commands
    at the rig's limit, the sim refuses no more, and the rotor spins up (before: the first refused
    command stalled the lockstep rig for ever, and a controller saturated at 30 N m was refused on
    every command)."""
    with Harness() as h:
        rec = Recorder(h)
        sim = sim_node(h, pacing="lockstep")
        ctl = h.add(SpeedController(context=h.ctx, parameter_overrides=[
            Parameter("gains", value="custom"), Parameter("kp", value=1.0), Parameter("ki", value=0.0),
            Parameter("torque_limit", value=30.0)]))
        limit = sim.cfg.scenario.max_motor_torque
        h.spin_until(lambda: ctl.rig_torque_limit == limit and ctl.last_command == limit, 120,
                     "commands at the rig's limit")
        refused = sim.rejected_torque_commands
        start = sim.engine.t
        h.spin_until(lambda: sim.engine.t > start + 0.1, 120, "0.1 s more simulated")
        h.spin_until(lambda: rec.msgs["diag"] and float(rec.last_diag()["sim_time_s"]) > start + 0.1, 60)
        d = rec.last_diag()
        assert d["rejected_torque_commands"] == str(refused) and d["motor_torque_limit_Nm"] == f"{limit:g}"
        assert ctl.last_command == pytest.approx(limit)
        assert rec.msgs["joint"][-1].velocity[0] > 10.0   # spinning up under the rig's full torque


def test_a_refused_command_answers_its_lockstep_instant():
    """Lockstep with a controller whose every command is refused (beyond the motor's limit): each
    still answers its instant, so the rig runs on at its held torque (0 N m here) and counts them,
    instead of waiting for ever."""
    with Harness() as h:
        sim = sim_node(h, pacing="lockstep")
        limit = sim.cfg.scenario.max_motor_torque
        pub = h.probe.create_publisher(Float64, "/rotor_rig/motor_torque", 50)

        def answer(msg):
            pub.publish(Float64(data=2.0 * limit))
        h.probe.create_subscription(JointState, "/rotor_rig/joint_states", answer, 50)
        h.spin_until(lambda: sim.engine.t >= 0.1, 120, "0.1 s simulated on refused commands")
        assert sim.rejected_torque_commands >= 5 and sim.applied_torque == 0.0
        assert sim.engine.y[sim.engine.system.rotor.layout.omega] == pytest.approx(0.0, abs=1.0)


def test_two_sims_starting_together_in_one_namespace_leave_exactly_one_running():
    """Two sims whose start-up windows overlap (each sees the other in the graph): the later
    started one (its ``started_ns`` on /diagnostics) refuses, the earlier runs (before: each
    refused on seeing the other, and neither ran)."""
    with Harness() as h:
        a, b = (sim_node(h, discovery_wait=1.0) for _ in range(2))
        assert (a.guard.started_ns, a.guard.instance) < (b.guard.started_ns, b.guard.instance)
        h.spin_until(lambda: b.refused and not a.guard.checking, 60, "the start-up checks decided")
        assert a.refused is None and "another sim is already running" in b.refused
        h.spin_until(lambda: a.engine.t > 0.05, 60, "the earlier sim running")
        assert b.engine.t == 0.0


@pytest.mark.parametrize("damaged", [True, False])
def test_envelope_monitor_flags_the_damaged_bearing_only(damaged):
    """The example monitor on a short run at 3600 rpm: WARN (inner race) with the spall,
    OK without; its BPFI comes from the measured speeds."""
    from rotor_rig.nodes.envelope_monitor import EnvelopeMonitor

    with Harness() as h:
        sim = sim_node(h)
        spin_up(sim)
        sim.engine.set_damage(damaged)
        mon = h.add(EnvelopeMonitor(context=h.ctx, parameter_overrides=[Parameter("window", value=0.5),
                                                                        Parameter("update_period", value=0.1)]))
        h.spin_until(lambda: sim.engine.t >= 0.8, 120, "0.8 s simulated")
        drain(h, 1.0)
        h.spin_until(lambda: mon.last and mon.last["t"] > 0.6, 30, "a monitor verdict")
        last = mon.last
        kappa = sim.engine.system.bearings[0].params.cage_ratio
        print(f"\nspall {'on' if damaged else 'off'}: BPFI {last['bpfi_hz']:.2f} Hz at {last['bpfi_over_floor']:.1f}x, "
              f"BPFO at {last['bpfo_over_floor']:.1f}x the floor -> {last['message']}")
        assert last["bpfi_hz"] == pytest.approx(8 * (1 - kappa) * 60.0, rel=5e-3)   # measured speeds
        if damaged:
            assert last["level"] == DiagnosticStatus.WARN and "inner race" in last["message"]
            assert last["bpfi_over_floor"] > 10
        else:
            assert last["level"] == DiagnosticStatus.OK
            assert last["bpfi_over_floor"] < 3


@pytest.mark.filterwarnings("ignore:overflow:RuntimeWarning")   # the poisoned state's energy
def test_diagnostics_say_what_is_true_now():
    """A recovered numerical failure does not colour a later user pause; the lockstep warning
    goes with the lockstep; a new diagnostics_period takes effect."""
    with Harness() as h:
        rec = Recorder(h)
        sim = sim_node(h)
        pause = h.probe.create_client(SetBool, "/rotor_rig/pause")
        h.spin_until(lambda: sim.engine.t >= 0.05, 60)
        sim.engine.y[sim.engine.system.rotor.layout.omega] = 1e300   # poison the state
        h.spin_until(lambda: sim.numerical_failures == 1, 30, "the failure")
        h.spin_until(lambda: rec.msgs["diag"] and rec.last_diag()["level"] == DiagnosticStatus.ERROR, 10)
        assert h.call(h.probe.create_client(Trigger, "/rotor_rig/reset"), Trigger.Request()).success
        h.spin_until(lambda: sim.engine.t >= 0.05, 60, "running again")
        assert h.call(pause, SetBool.Request(data=True)).success
        n = len(rec.msgs["diag"])
        h.spin_until(lambda: len(rec.msgs["diag"]) > n + 2, 10)
        d = rec.last_diag()
        assert d["level"] == DiagnosticStatus.OK and d["message"] == "paused", d
        assert d["numerical_failures"] == "1"          # counted, not reported as the state
        assert h.call(pause, SetBool.Request(data=False)).success
        # lockstep with nobody commanding: WARN after 2 s; switching to realtime clears it
        assert sim.set_parameters([Parameter("pacing", value="lockstep")])[0].successful
        h.spin_until(lambda: "lockstep" in rec.last_diag()["message"], 20, "the lockstep warning")
        assert rec.last_diag()["level"] == DiagnosticStatus.WARN
        assert sim.set_parameters([Parameter("pacing", value="realtime")])[0].successful
        n = len(rec.msgs["diag"])
        h.spin_until(lambda: len(rec.msgs["diag"]) > n + 1, 10)
        assert "lockstep" not in rec.last_diag()["message"]
        assert rec.last_diag()["level"] == DiagnosticStatus.OK
        # the period is applied: 0.1 s → 0.5 s
        assert sim.set_parameters([Parameter("diagnostics_period", value=0.5)])[0].successful
        h.spin_for(0.3)
        n = len(rec.msgs["diag"])
        h.spin_for(2.0)
        assert 2 <= len(rec.msgs["diag"]) - n <= 6      # 4 expected at 0.5 s (20 at the old 0.1 s)


def test_torque_beyond_the_motors_limit_is_rejected_and_reset_keeps_a_pause():
    """A finite but absurd command (1e308 N m) is rejected and counted like a NaN, the rig runs
    on; reset clears a numerical failure but keeps the user's pause (README, Services)."""
    with Harness() as h:
        rec = Recorder(h)
        sim = sim_node(h)
        limit = sim.cfg.scenario.max_motor_torque
        pub = h.probe.create_publisher(Float64, "/rotor_rig/motor_torque", 10)
        h.spin_until(lambda: pub.get_subscription_count() > 0, 10)
        for value in (1e308, -1e308, 1.01 * limit):
            pub.publish(Float64(data=value))
        pub.publish(Float64(data=0.25))
        h.spin_until(lambda: sim.applied_torque == 0.25, 10, "the good command")
        t = sim.engine.t
        h.spin_until(lambda: sim.engine.t > t + 0.05, 30, "running on")
        assert sim.rejected_torque_commands == 3 and sim.numerical_failures == 0
        h.spin_until(lambda: rec.msgs["diag"] and rec.last_diag()["rejected_torque_commands"] == "3", 10)
        pause = h.probe.create_client(SetBool, "/rotor_rig/pause")
        assert h.call(pause, SetBool.Request(data=True)).success
        resp = h.call(h.probe.create_client(Trigger, "/rotor_rig/reset"), Trigger.Request())
        assert resp.success and "still paused" in resp.message
        h.spin_for(0.3)
        assert sim.engine.t == 0.0                      # reset, and still paused
        assert h.call(pause, SetBool.Request(data=False)).success
        h.spin_until(lambda: sim.engine.t > 0.02, 30, "running after resume")


@pytest.mark.parametrize("profile, reliable_hears",
                         [("reliable", True), ("best_effort", False), ("sensor_data", False)])
def test_qos_per_topic_group_and_which_subscriber_connects(profile, reliable_hears):
    """A reliable publisher reaches reliable and best-effort subscribers; a best-effort one
    (or the sensor-data preset) only best-effort ones (README, QoS table)."""
    from rclpy.qos import QoSProfile, ReliabilityPolicy

    with Harness() as h:
        got = {"reliable": [], "best_effort": []}
        for name, rel in (("reliable", ReliabilityPolicy.RELIABLE), ("best_effort", ReliabilityPolicy.BEST_EFFORT)):
            h.probe.create_subscription(PointCloud2, "/rotor_rig/accelerometer", got[name].append,
                                        QoSProfile(depth=100, reliability=rel))
        sim = sim_node(h, **{"qos.blocks.profile": profile, "qos.blocks.depth": 50})
        h.spin_until(lambda: len(got["best_effort"]) >= 3, 60, "blocks at the best-effort subscriber")
        h.spin_for(0.5)
        assert bool(got["reliable"]) == reliable_hears
        assert sim.get_parameter("qos.blocks.depth").value == 50


def test_features_are_named_per_channel_and_match_the_block():
    """``features`` (sensor_msgs/JointState): one entry per feature and channel,
    ``<channel>/<feature>`` in ``name``, the value in ``position``, stamped with the block."""
    from rotor_rig.analysis.features import FEATURES, block_features

    with Harness() as h:
        rec = Recorder(h)
        feats: list = []
        h.probe.create_subscription(JointState, "/rotor_rig/features", feats.append, 500)
        sim_node(h)
        h.spin_until(lambda: len(feats) >= 5 and len(rec.msgs["acc"]) >= 5, 60, "features")
        drain(h)
        blocks = {to_seconds(m.header.stamp): m for m in rec.msgs["acc"]}
        f = feats[2]
        acc = blocks[to_seconds(f.header.stamp)]
        a = block_array(acc)
        channels = [n for n in a.dtype.names if n not in ("t", "index")]
        assert f.name == [f"{c.split('[')[0]}/{k}" for k in FEATURES for c in channels]
        want = block_features(np.column_stack([a[c] for c in channels])).ravel()
        np.testing.assert_allclose(f.position, want, rtol=1e-5)   # the block travels as float32
        values = dict(zip(f.name, f.position, strict=True))
        rms, peak = values[f"{channels[0].split('[')[0]}/rms"], values[f"{channels[0].split('[')[0]}/peak"]
        assert values[f"{channels[0].split('[')[0]}/crest_factor"] == pytest.approx(peak / rms)


def test_ros2_control_effort_commands_drive_the_rotor():
    """The topic-based ros2_control interface: sensor_msgs/JointState on ``joint_commands``
    with an effort for ``rotor`` sets the motor torque (limits as for motor_torque); a command
    whose efforts do not pair with its names is rejected and counted."""
    with Harness() as h:
        sim = sim_node(h)
        pub = h.probe.create_publisher(JointState, "/rotor_rig/joint_commands", 10)
        h.spin_until(lambda: pub.get_subscription_count() > 0, 10)
        pub.publish(JointState(name=["cage_1", "rotor"], effort=[0.0, 0.4]))
        h.spin_until(lambda: sim.applied_torque == 0.4, 10, "the effort applied")
        pub.publish(JointState(name=["rotor"], effort=[1e9]))
        h.spin_until(lambda: sim.rejected_torque_commands == 1, 10, "the absurd effort rejected")
        assert sim.applied_torque == 0.4
        pub.publish(JointState(name=["rotor"], effort=[0.3, 0.9]))      # efforts and names that do not pair
        pub.publish(JointState(name=["rotor", "cage_1"], effort=[0.3]))
        h.spin_until(lambda: sim.rejected_torque_commands == 3, 10, "the mismatched commands rejected")
        assert sim.applied_torque == 0.4


def test_control_surface_off_is_a_read_only_rig():
    with Harness() as h:
        rec = Recorder(h)
        sim = sim_node(h, control_surface=False)
        h.spin_until(lambda: len(rec.msgs["acc"]) >= 2, 60, "publishing")
        result = sim.set_parameters([Parameter("pacing", value="realtime")])[0]
        assert not result.successful and "control surface is off" in result.reason
        names = {n for n, _ in sim.get_service_names_and_types_by_node("sim", "/rotor_rig")}
        assert not names & {"/rotor_rig/set_damage", "/rotor_rig/reset", "/rotor_rig/pause"}
        assert sim.count_subscribers("/rotor_rig/motor_torque") == 0
        assert sim.count_subscribers("/rotor_rig/joint_commands") == 0


def test_tachometer_topic_and_load_input_reach_the_engine():
    """The sim publishes the key-phasor as a block at the accelerometer rate (V, 0 or 5), and
    a WrenchStamped on ``load`` sets the static radial load and the brake; a load with an axial
    force is rejected and the last good one kept."""
    from geometry_msgs.msg import WrenchStamped

    with Harness() as h:
        tach = []
        h.probe.create_subscription(PointCloud2, "/rotor_rig/tachometer", tach.append, 500)
        pub = h.probe.create_publisher(WrenchStamped, "/rotor_rig/load", 10)
        sim = sim_node(h)
        spin_up(sim, 1500.0)
        h.spin_until(lambda: len(tach) >= 5, 60, "tachometer blocks")
        msg = WrenchStamped()
        msg.wrench.force.x, msg.wrench.force.y, msg.wrench.torque.z = 30.0, -40.0, 0.25
        h.spin_until(lambda: pub.get_subscription_count() > 0, 10, "load subscription")
        pub.publish(msg)
        h.spin_until(lambda: sim.engine.config.load.radial_force == pytest.approx(50.0), 30, "load taken")
        assert sim.engine.config.load.direction_deg == pytest.approx(math.degrees(math.atan2(-40, 30)))
        np.testing.assert_allclose(sim.engine.system.operating_load, [30.0, -40.0, 0.25], atol=1e-12)
        bad = WrenchStamped()
        bad.wrench.force.z = 5.0
        pub.publish(bad)
        h.spin_for(0.5)
        np.testing.assert_allclose(sim.engine.system.operating_load, [30.0, -40.0, 0.25], atol=1e-12)
        rec = Recorder(h)   # a rejected load is counted as a load, not as a torque command
        h.spin_until(lambda: rec.msgs["diag"] and rec.last_diag()["rejected_load_commands"] == "1", 30,
                     "the load's rejection reported")
        assert rec.last_diag()["rejected_torque_commands"] == "0"
        drain(h)
        assert block_channels(tach[0]) == [("tachometer", "V")]
        assert block_rate(tach[0]) == pytest.approx(sim.cfg.simulation.accelerometer_rate)
        values = np.concatenate([block_array(m)["tachometer[V]"] for m in tach])
        assert set(np.unique(values)) == {0.0, 5.0}


def test_the_controller_answers_an_instant_only_once_a_command_can_be_heard():
    """A controller that starts (or restarts) while a lockstep sim waits answers the sim's
    re-sent joint state; an answer published before discovery has matched the sim's
    subscription would be lost and the loop would wait for ever. So an instant is left
    unanswered while nobody subscribes to the command, answered at its re-send once someone
    does, and answered once only."""
    with Harness() as h:
        ctl = h.add(SpeedController(context=h.ctx))
        assert ctl.pub.get_subscription_count() == 0
        ctl.on_joint_state(_joint(0.5, 0.0))            # the sim's last joint state, nobody listening yet
        assert ctl.commands == 0
        heard: list = []
        h.probe.create_subscription(Float64, "/rotor_rig/motor_torque", heard.append, 100)
        h.spin_until(lambda: ctl.pub.get_subscription_count() > 0, 60, "a subscriber of motor_torque")
        ctl.on_joint_state(_joint(0.5, 0.0))            # its re-send (the sim's heartbeat)
        h.spin_until(lambda: heard, 30, "the command")
        assert ctl.commands == 1 and heard[0].data == ctl.last_command > 0
        ctl.on_joint_state(_joint(0.5, 0.0))            # another re-send of the same instant
        h.spin_for(0.5)
        assert ctl.commands == 1 and len(heard) == 1


def test_speed_controller_ramp_profile():
    """profile ramp: the reference goes linearly from ramp_from at ramp_start to the setpoint
    over ramp_time, then holds; an unknown profile is rejected."""
    with Harness() as h:
        ctl = h.add(SpeedController(context=h.ctx, parameter_overrides=[
            Parameter("profile", value="ramp"), Parameter("ramp_from", value=100.0), Parameter("setpoint", value=300.0),
            Parameter("ramp_start", value=1.0), Parameter("ramp_time", value=2.0)]))
        assert [ctl.reference(t) for t in (0.0, 1.0, 2.0, 3.0, 9.0)] == pytest.approx([100, 100, 200, 300, 300])
        ctl.set_parameters([Parameter("setpoint", value=50.0)])   # a coast-down
        assert ctl.reference(2.0) == pytest.approx(75.0)
        assert not ctl.set_parameters([Parameter("profile", value="sine")])[0].successful


def test_the_sim_starts_the_live_preset_by_default():
    """``ros2 run rotor_rig sim`` with no config_file runs config/live.yaml: every ball a body
    with friction, the cage with pocket play, a flexible ring, the second-order step and
    accelerometers at ≥ 25.6 kHz — and publishes them."""
    from rotor_rig.config import load_config

    with Harness() as h:
        rec = Recorder(h)
        sim = h.add(SimNode(context=h.ctx, parameter_overrides=[
            Parameter("pacing", value="max"), Parameter("discovery_wait", value=0.0)]))
        assert sim.get_parameter("config_file").value == str(REPO / "config" / "live.yaml")
        cfg = sim.cfg
        assert cfg == load_config(REPO / "config" / "live.yaml")
        assert cfg.bearing.ball_model == "dynamic" and cfg.simulation.integrator == "rosenbrock_w2"
        assert cfg.outer_ring.model == "flexible" and cfg.bearing.cage.pocket_clearance > 0
        assert cfg.contact.friction.b > 0 and cfg.simulation.accelerometer_rate >= 25600
        h.spin_until(lambda: len(rec.msgs["acc"]) >= 3, 120, "three accelerometer blocks")
        assert block_rate(rec.msgs["acc"][0]) == pytest.approx(cfg.simulation.accelerometer_rate)


def test_the_live_rig_carries_the_machine_and_one_parameter_takes_it_away():
    """The live preset's sim publishes the bearing inside its machine (the background on);
    ``machine_background:=false`` is the bearing alone (every level × 0, nothing else changed);
    ``housing:=true`` seats the rings in the scenario's housing with the accelerometers on it,
    and that rig runs and publishes."""
    from rotor_rig.config import load_config, with_changes

    live = load_config(REPO / "config" / "live.yaml")
    assert live.background.enabled and not live.housing.enabled
    base = [Parameter("pacing", value="max"), Parameter("discovery_wait", value=0.0)]
    with Harness() as h:
        sim = h.add(SimNode(context=h.ctx, parameter_overrides=[*base, Parameter("machine_background", value=False)]))
        assert not sim.cfg.background.enabled
        assert sim.cfg == with_changes(live, **live.background.scaled(0.0))
    with Harness() as h:
        rec = Recorder(h)
        sim = h.add(SimNode(context=h.ctx, parameter_overrides=[*base, Parameter("housing", value=True)]))
        assert sim.cfg.housing.enabled and sim.cfg.simulation.accelerometer_location == "housing"
        assert sim.cfg.background == live.background
        spin_up(sim, 1800.0)
        h.spin_until(lambda: len(rec.msgs["acc"]) >= 3, 120, "three accelerometer blocks")


def test_a_lockstep_rig_waiting_for_its_command_re_sends_its_clock():
    """A node that subscribes to ``/clock`` after a lockstep rig's first chunk (and so missed its
    one ``/clock``) learns the time the rig holds at from the heartbeat that re-sends it, as it
    does the last joint state, while the rig waits for its command."""
    with Harness() as h:
        sim = sim_node(h, pacing="lockstep")
        h.spin_until(lambda: sim.chunks_run >= 1 and sim.pacing.awaiting, 120, "the first chunk, then waiting")
        late: list[float] = []
        h.probe.create_subscription(Clock, "/clock", lambda m: late.append(to_seconds(m.clock)), 10)
        h.spin_until(lambda: bool(late), 60, "a /clock while the rig waits")
        assert late[-1] == pytest.approx(sim.engine.t)
        assert sim.chunks_run == 1   # no command came: the rig held
