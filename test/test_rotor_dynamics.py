"""Time-domain physics of the rotor alone: energy conservation, power balance, forced
imbalance response against the closed form (docs/model.md §2, §5.3 power balance)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from helpers import PAPER_YAML, make_config

from rotor_rig.config import read_yaml
from rotor_rig.engine.reference import integrate_reference
from rotor_rig.model.rotor import Rotor
from rotor_rig.model.supports import Drive, LinearSupports, RotorOnSupports


def paper(**edits):
    return make_config(read_yaml(PAPER_YAML), **edits)


def lateral_start(rotor: Rotor, omega: float, seed: int = 1) -> np.ndarray:
    """Rotor at spin ``omega`` with a displaced, moving shaft (all coordinates excited)."""
    rng = np.random.default_rng(seed)
    L = rotor.layout
    y = np.zeros(rotor.layout.size + 2)
    decay = 1.0 / np.arange(1, rotor.n + 1) ** 2
    y[L.qX] = 1e-4 * rng.standard_normal(rotor.n) * decay
    y[L.qY] = 1e-4 * rng.standard_normal(rotor.n) * decay
    y[L.vX] = 2e-2 * rng.standard_normal(rotor.n) * decay
    y[L.vY] = 2e-2 * rng.standard_normal(rotor.n) * decay
    y[L.omega] = omega
    return y


def test_free_spinning_rotor_conserves_energy():
    """No damping, no torque, gravity and the exact imbalance on: T + U + V_g + springs is
    constant; the spin exchanges energy with the lateral motion through G and the imbalance."""
    cfg = paper(**{"rotor.shaft.modal_damping": 0.0})
    rotor = Rotor.from_config(cfg)
    system = RotorOnSupports(rotor, LinearSupports(1e7, 0.0))
    y0 = lateral_start(rotor, 2 * math.pi * 60)
    res = integrate_reference(system.rhs, y0, 1.0, t_eval=np.linspace(0, 1, 201), rtol=1e-12, atol=1e-16)
    energy = np.array([system.energy(res.y[:, i]) for i in range(res.t.size)])
    spin = 0.5 * rotor.J_total * res.y[rotor.layout.omega] ** 2
    lateral = energy - spin
    drift = np.abs(energy - energy[0]).max()
    print(f"\nenergy drift over 1 s: {drift / energy[0]:.2e} of E, {drift / lateral[0]:.2e} of the lateral energy")
    assert drift / energy[0] < 1e-8
    assert drift / lateral[0] < 1e-8
    # the exchange is real: spin speed and lateral energy vary far more than the drift
    assert np.ptp(lateral) > 1e3 * drift


@pytest.mark.parametrize("drive", ["torque", "speed"])
def test_power_balance_with_torque_and_damping(drive):
    """E(t) − E(0) = ∫(drive torque·θ̇ − dissipation) dt, to 1e-6 of the work done."""
    rotor = Rotor.from_config(paper())
    if drive == "torque":
        d = Drive(torque=0.5)
    else:
        d = Drive(mode="speed", speed_start=0.0, speed_end=2 * math.pi * 50, ramp_time=0.4)
    system = RotorOnSupports(rotor, LinearSupports(1e7, 150.0), d)
    y0 = lateral_start(rotor, 0.0)
    res = integrate_reference(system.rhs, y0, 0.5, t_eval=np.linspace(0, 0.5, 51), rtol=1e-11)
    worst = 0.0
    for i in range(res.t.size):
        y = res.y[:, i]
        change = system.energy(y) - system.energy(y0)
        budget = system.work_in(y) - system.work_dissipated(y)
        scale = max(abs(system.work_in(y)), system.work_dissipated(y), 1e-30)
        worst = max(worst, abs(change - budget) / scale)
    y = res.y[:, -1]
    print(f"\n{drive}: W_in = {system.work_in(y):.6g} J, W_diss = {system.work_dissipated(y):.6g} J, "
          f"max balance error {worst:.2e}")
    assert system.work_in(y) > 1.0 and system.work_dissipated(y) > 1e-6
    assert worst < 1e-6


def test_imbalance_response_matches_closed_form():
    """Exact imbalance at constant 3600 rpm on damped linear supports, gravity off: the
    settled orbit at the disc equals the linear model's forced response

        [K + k B − Ω² M̃ + iΩ(C + c B) + 2Ω² G] Z = m ε Ω² e^{iΔθ} Y(s_u)ᵀ.
    """
    cfg = paper()
    rotor = Rotor.from_config(cfg, gravity=False)
    k, c = 1e7, 100.0
    omega = 2 * math.pi * 60
    system = RotorOnSupports(rotor, LinearSupports(k, c), Drive.constant_speed(omega))
    B = rotor.bearing_shapes.T @ rotor.bearing_shapes
    mat = rotor.matrices
    A = mat.K + k * B - omega**2 * rotor.M_total + 1j * omega * (mat.C + c * B) + 2 * omega**2 * mat.G
    u = rotor.imbalances[0]
    Z = np.linalg.solve(A, u.mass * u.radius * omega**2 * np.exp(1j * u.phase) * rotor.imb_shape[0])
    y_disc = rotor.section_shape(cfg.rotor.discs[0].position)
    steady = abs(y_disc @ Z)
    y0 = system.initial_state(omega)
    period = 1 / 60
    t_settle = 3.0
    t_eval = np.linspace(t_settle - 2 * period, t_settle, 101)
    res = integrate_reference(system.rhs, y0, t_settle, t_eval=t_eval, rtol=1e-9, atol=1e-13)
    L = rotor.layout
    radius = np.hypot(y_disc @ res.y[L.qX], y_disc @ res.y[L.qY])
    # and the phase: the orbit leads/lags the imbalance by arg(Y·Z)
    z = (y_disc @ res.y[L.qX] + 1j * (y_disc @ res.y[L.qY])) * np.exp(-1j * omega * res.t)
    print(f"\ndisc orbit radius {radius.min() * 1e6:.3f}–{radius.max() * 1e6:.3f} µm, "
          f"closed form {steady * 1e6:.3f} µm")
    assert steady > 1e-6
    assert np.all(np.abs(radius / steady - 1) < 1e-2)
    assert np.all(np.abs(z / (y_disc @ Z) - 1) < 1e-2)
