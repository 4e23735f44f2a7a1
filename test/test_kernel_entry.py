"""The right-hand sides called from Python (docs/engine.md §8): one compiled signature whatever
the caller hands over, and the dispatch-free call giving the dispatcher's results bit for bit."""

from __future__ import annotations

import numpy as np
import pytest
from helpers import PAPER_YAML, with_damage

from rotor_rig.config import load_config
from rotor_rig.model.assembly import BearingRig, Drive, RotorBearingSystem, assembly_rhs, bearing_rig_rhs
from rotor_rig.model.kernel_entry import KernelEntry
from rotor_rig.model.rotor import Rotor
from rotor_rig.model.supports import LinearSupports, RotorOnSupports, rotor_on_supports_rhs
from rotor_rig.units import RPM


@pytest.fixture(scope="module")
def cfg():
    return load_config(PAPER_YAML)


def states(system, n: int = 4) -> np.ndarray:
    """(size, n) states around the system's start, as a solver's solution holds them (columns)."""
    rng = np.random.default_rng(7)
    y0 = system.paper_start()
    return y0[:, None] + 1e-9 * rng.standard_normal((y0.size, n)) * system.state_scale()[:, None]


def test_a_strided_column_and_an_int_time_compile_no_new_signature(cfg):
    """``system.outputs(0, res.y[:, i])`` — an int time and a strided view — used to make numba
    compile a second and a third copy of the whole right-hand side in the calling process
    (minutes each, in no cache ``rotor-rig compile`` fills)."""
    system = RotorBearingSystem(cfg)
    rig = BearingRig(with_damage(cfg, enabled=True), inner_ring_mass=1, inner_ring_damping=3000,
                     drive=Drive.constant_speed(3600 * RPM), load=(0, 50))
    rotor = RotorOnSupports(Rotor.from_config(cfg), LinearSupports(10_000_000, 150), Drive(torque=1))
    Y, R = states(system), states(rig)
    S = np.zeros((rotor.size, 3))
    assert not Y[:, 0].flags.c_contiguous
    system.rhs(0.0, np.ascontiguousarray(Y[:, 0]))
    rig.rhs(0.0, np.ascontiguousarray(R[:, 0]))
    rotor.rhs(0.0, np.ascontiguousarray(S[:, 0]))
    kernels = (assembly_rhs, bearing_rig_rhs, rotor_on_supports_rhs)
    known = [len(k.signatures) for k in kernels]
    for i in range(Y.shape[1]):
        system.outputs(0, Y[:, i])
        system.ring_accelerations_at_sensors(i, Y[:, i])
        rig.rhs(0, R[:, i])
        rotor.rhs(i, S[:, i % 3])
    assert [len(k.signatures) for k in kernels] == known


def test_the_dispatch_free_call_gives_the_dispatchers_results_bit_for_bit(cfg):
    system = RotorBearingSystem(with_damage(cfg, enabled=True), drive=Drive(torque=0.3))
    Y = np.ascontiguousarray(states(system).T)
    for y in Y:
        fast = system.rhs(1e-3, y)
        model = system.kernel_model()
        assembly_rhs(1e-3, y, model, system.kernel_drive(), system.buffers)   # numba's dispatch
        np.testing.assert_array_equal(fast, system.buffers.dy)


def test_a_new_model_dispatches_again(cfg):
    """After :meth:`set_damage_site` the system holds a new model: the entry dispatches it
    (the spall moved away from the ball takes effect at once), and the same model keeps the
    found entry."""
    system = RotorBearingSystem(with_damage(cfg, enabled=True))
    y = system.paper_start()
    b = system.bearings[cfg.damage.bearing_index]
    ang = np.radians(cfg.damage.phase_deg)    # ball 0 over the pit's centre
    y[b.layout.x][0] = b.pitch_radius * np.cos(ang)
    y[b.layout.y][0] = b.pitch_radius * np.sin(ang)
    before = system.rhs(0.0, y)
    entry = system._assembly_rhs._entry
    assert entry is not None
    system.rhs(0.0, y)
    assert system._assembly_rhs._entry is entry
    moved = with_damage(cfg, enabled=True, phase_deg=cfg.damage.phase_deg + 90.0)   # away from ball 0
    system.set_damage_site(moved)
    after = system.rhs(0.0, y)
    reference = RotorBearingSystem(moved).rhs(0.0, y)
    np.testing.assert_array_equal(after, reference)
    assert not np.array_equal(after, before)


def test_an_entry_with_a_new_key_dispatches_and_a_missing_overload_falls_back():
    calls = []

    class Kernel:   # a stand-in dispatcher whose overloads do not hold the call's types
        def __init__(self) -> None:
            self.overloads: dict = {}

        def __call__(self, *args):
            calls.append(args)
            return sum(args)

        def typeof_pyval(self, value):
            return type(value)

    entry = KernelEntry(Kernel())
    key = (object(),)
    assert entry(key, 1, 2) == 3
    assert entry(key, 2, 2) == 4        # no overload found: numba's dispatch every time
    assert len(calls) == 2
