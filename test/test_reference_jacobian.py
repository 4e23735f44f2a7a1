"""The stiff reference's compiled Jacobian (test/reference_jacobian.py) is the Python loop's
matrix bit for bit, so a Radau run with it is the same run."""

from __future__ import annotations

import numpy as np
import pytest
from helpers import PAPER_YAML, with_damage
from reference_jacobian import compiled_fd_jacobian

from rotor_rig.config import load_config
from rotor_rig.engine.reference import integrate_reference, scaled_fd_jacobian
from rotor_rig.model.assembly import BearingRig, Drive, RotorBearingSystem
from rotor_rig.units import RPM

# the stiff reference's compiled Jacobians, compiled once per run before the first test (conftest)
pytestmark = pytest.mark.usefixtures("reference_jacobians")


@pytest.fixture(scope="module")
def cfg():
    return load_config(PAPER_YAML)


def systems(cfg):
    """Both assembled systems, spall on, in a state off their start (balls moved, spinning)."""
    rng = np.random.default_rng(5)
    rotor = RotorBearingSystem(with_damage(cfg, enabled=True), drive=Drive(torque=0.3))
    rig = BearingRig(with_damage(cfg, enabled=True), load=(3.0, -40.0), inner_ring_mass=0.5,
                     inner_ring_damping=3000.0, drive=Drive(mode="speed", speed_end=3600 * RPM, ramp_time=0.01))
    out = []
    for system, y in ((rotor, rotor.paper_start(omega=1200 * RPM)), (rig, rig.paper_start())):
        y = y + 1e-7 * system.state_scale() * rng.standard_normal(y.size)
        out.append((system, y))
    return out


def test_the_compiled_jacobian_is_the_python_loops_bit_for_bit(cfg):
    for system, y in systems(cfg):
        sc = system.state_scale()
        for t in (0.0, 0.0042):
            expected = scaled_fd_jacobian(system.rhs, sc)(t, y)
            got = compiled_fd_jacobian(system, sc)(t, y)
            assert np.count_nonzero(expected) > 10 * y.size
            np.testing.assert_array_equal(got, expected)
        if isinstance(system, RotorBearingSystem):   # the drive and the load read at each call, as rhs reads them
            system.set_load((20.0, -35.0), 0.05)
            system.set_damage(False)
            np.testing.assert_array_equal(compiled_fd_jacobian(system, sc)(0.001, y),
                                          scaled_fd_jacobian(system.rhs, sc)(0.001, y))
    assert compiled_fd_jacobian(object(), np.ones(3)) is None


def test_a_radau_run_with_it_is_the_same_run(cfg):
    system, y0 = systems(cfg)[1]
    sc = system.state_scale()
    kw = {"t_eval": np.linspace(0.0, 2e-4, 5), "method": "Radau", "rtol": 1e-8, "atol": 1e-8 * sc, "scale": sc}
    python = integrate_reference(system.rhs, y0, 2e-4, **kw)
    compiled = integrate_reference(system.rhs, y0, 2e-4, jac=compiled_fd_jacobian(system, sc), **kw)
    assert python.nfev == compiled.nfev
    np.testing.assert_array_equal(compiled.y, python.y)
