"""The sim node's parts on their own: pacing (when a chunk may run, and why not), the
diagnostics status, and the topic table against the README and the engine's streams (no ROS
graph needed)."""

from __future__ import annotations

import math
import re

import pytest
from diagnostic_msgs.msg import DiagnosticStatus
from helpers import REPO

from rotor_rig.engine.streams import STREAMS
from rotor_rig.nodes.pacing import Pacing, Wait
from rotor_rig.nodes.rig_topics import SIM_INPUTS, SIM_OUTPUTS
from rotor_rig.nodes.sim_diagnostics import RealTimeFactor, sim_status

CHUNK = 0.01


def test_max_pacing_runs_unless_a_hold_or_the_stop_time_says_no():
    p = Pacing("max")
    assert p.wait(0.0, CHUNK, now=0.0) is None
    p.hold("paused")
    p.hold("held")
    assert p.wait(0.0, CHUNK, now=0.0) == Wait("held")          # every hold counts, one named
    p.lift("held")
    assert p.wait(0.0, CHUNK, now=0.0) == Wait("paused") and p.last == Wait("paused")
    p.lift("paused")
    p.lift("never placed")
    p.stop_at = 0.005
    assert p.wait(0.0, CHUNK, now=0.0) == Wait("stop time")
    p.stop_at = math.inf
    assert p.wait(0.0, CHUNK, now=0.0) is None and p.last is None


def test_lockstep_waits_for_one_command_per_chunk():
    p = Pacing("lockstep")
    assert p.wait(0.0, CHUNK, now=0.0) is None
    p.chunk_done()
    w = p.wait(CHUNK, CHUNK, now=1.0)
    assert w is not None and w.seconds is None and "motor_torque" in w.reason
    assert p.waiting_since == 1.0
    p.wait(CHUNK, CHUNK, now=3.0)
    assert p.waiting_since == 1.0                      # since the wait began
    assert p.command() is True                         # ended the wait: wake the rig
    assert p.command() is False                        # a second command ends nothing
    assert p.wait(CHUNK, CHUNK, now=3.0) is None and p.waiting_since is None
    p.chunk_done()
    p.mode = "max"                                     # a new mode: no stale lockstep wait
    assert p.wait(2 * CHUNK, CHUNK, now=3.0) is None


@pytest.mark.parametrize("interruption", ["hold", "mode", "reset"])
def test_realtime_never_runs_ahead_and_takes_a_new_reference_after_every_interruption(interruption):
    p = Pacing("realtime")
    w = p.wait(0.0, CHUNK, now=100.0)
    assert w is not None and w.seconds == pytest.approx(CHUNK)    # the chunk's end is ahead
    assert p.wait(0.0, CHUNK, now=100.0 + CHUNK) is None
    assert p.wait(CHUNK, CHUNK, now=100.0 + 1.5 * CHUNK).seconds == pytest.approx(0.5 * CHUNK)
    # an interruption of 50 wall s: the rig must not then run 50 s of chunks at once
    if interruption == "hold":
        p.hold("paused")
        assert p.wait(CHUNK, CHUNK, now=120.0) == Wait("paused")
        p.lift("paused")
    elif interruption == "mode":
        p.mode = "max"
        assert p.wait(CHUNK, CHUNK, now=120.0) is None
        p.mode = "realtime"
    else:
        p.reset()
    t = 0.0 if interruption == "reset" else 2 * CHUNK
    w = p.wait(t, CHUNK, now=150.0)
    assert w is not None and w.seconds == pytest.approx(CHUNK)
    assert p.wait(t, CHUNK, now=150.0 + CHUNK) is None


def test_a_lifted_hold_does_not_lift_another():
    p = Pacing("max")
    p.hold("numerical failure")
    p.hold("paused")
    p.lift("paused")
    assert p.wait(0.0, CHUNK, now=0.0) == Wait("numerical failure")


def test_real_time_factor_between_readings():
    rtf = RealTimeFactor(now=10.0, t=0.0)
    assert rtf.read(now=12.0, t=1.0) == pytest.approx(0.5)
    assert rtf.read(now=12.0, t=1.0) == pytest.approx(0.5)       # no wall time passed: the last value
    assert rtf.read(now=13.0, t=3.0) == pytest.approx(2.0)
    rtf.restart(now=20.0, t=0.0)
    assert rtf.value == 0.0 and rtf.read(now=21.0, t=0.25) == pytest.approx(0.25)


def test_the_status_is_as_bad_as_its_worst_problem_and_says_it_first():
    ok = sim_status("rotor_rig/sim", "rotor_rig", 1.5, [], {"a": "1"})
    st = ok.status[0]
    assert st.level == DiagnosticStatus.OK and st.message == "running" and st.values[0].key == "a"
    assert ok.header.stamp.sec == 1 and ok.header.stamp.nanosec == 500_000_000
    bad = sim_status("rotor_rig/sim", "rotor_rig", 0.0, [(DiagnosticStatus.OK, "paused"),
                                                         (DiagnosticStatus.ERROR, "numerical failure"),
                                                         (DiagnosticStatus.WARN, "torque 0")], {})
    st = bad.status[0]
    assert st.level == DiagnosticStatus.ERROR
    assert st.message == "numerical failure; torque 0; paused"


def readme_topics() -> dict[str, tuple[str, bool]]:
    """The README's topic table of the sim: name → (message type, an input?)."""
    text = (REPO / "README.md").read_text()
    table = text[text.index("| topic | type |"):]
    table = table[:table.index("\n\n")]
    rows = {}
    for m in re.finditer(r"^\| `([^`]+)`( \([^)]*\))? \| `([^`]+)`", table, re.M):
        name, note, msg = m.group(1), m.group(2) or "", m.group(3)
        if "controller" in note:
            continue
        rows[name] = (msg, "(in" in note)
    return rows


def test_the_readme_lists_the_sim_topics_of_the_table_with_their_types():
    def type_name(cls: type) -> str:
        return f"{cls.__module__.split('.')[0]}/{cls.__name__}"

    expected = {t.name: (type_name(t.message), False) for t in SIM_OUTPUTS} | \
        {t.name: (type_name(t.message), True) for t in SIM_INPUTS}
    assert readme_topics() == expected


def test_every_engine_stream_is_carried_by_a_topic_and_every_topic_stream_is_one_of_the_table():
    carried = {t.stream for t in SIM_OUTPUTS if t.stream is not None}
    assert carried == {row.name for row in STREAMS}
    assert all(t.stream is None for t in SIM_INPUTS)
