"""Flexible outer ring (docs/model.md §4, paper §4): frequencies, rotation, statics, moving load,
and the ring in the assembled model."""

from __future__ import annotations

import dataclasses as dc
import math

import numpy as np
import pytest
from helpers import PAPER_YAML, power_balance_error, radau, with_damage
from kernel_calls import outer_contact, ring_qdd, ring_values
from scipy.integrate import solve_ivp

from rotor_rig.config import load_config
from rotor_rig.engine.reference import scaled_fd_jacobian
from rotor_rig.model.assembly import Drive, RotorBearingSystem
from rotor_rig.model.bearing import Bearing
from rotor_rig.model.contact import CONTACT_COLS, OUT_NORMAL
from rotor_rig.model.ring import OuterRing, ring_deformation, ring_load
from rotor_rig.units import RPM

# the stiff reference's compiled Jacobians, compiled once per run before the first test (conftest)
pytestmark = pytest.mark.usefixtures("reference_jacobians")


@pytest.fixture(scope="module")
def cfg():
    return load_config(PAPER_YAML)


def ring_cfg(cfg, **kw):
    return dc.replace(cfg, outer_ring=dc.replace(cfg.outer_ring, **kw))


def test_free_ring_frequencies(cfg):
    f = OuterRing(cfg).natural_frequencies_hz()
    lowest = {n: f[f"n={n}"][0] for n in (2, 3, 4, 5)}
    expected = {2: 4359.6, 3: 12326.0, 4: 23631.0, 5: 38212.0}   # docs/model.md §4.5
    for n, hz in expected.items():
        assert lowest[n] == pytest.approx(hz, rel=1e-3)
    assert f["n=0"][0] == pytest.approx(49826.0, rel=1e-3)
    assert lowest[2] == pytest.approx(4375.0, rel=5e-3)       # the paper's values
    assert f["n=0"][0] == pytest.approx(50019.0, rel=5e-3)
    # each order at Ω = 0: a doubled bending and a doubled extensional root
    for n in (2, 3, 4, 5):
        b1, b2, e1, e2 = f[f"n={n}"]
        assert b1 == pytest.approx(b2, rel=1e-9) and e1 == pytest.approx(e2, rel=1e-9) and e1 > 5 * b1
    # the stationary form has the same roots; the inextensional one is a little stiffer
    stat = OuterRing(ring_cfg(cfg, variant="stationary")).natural_frequencies_hz()
    inext = OuterRing(ring_cfg(cfg, variant="inextensional")).natural_frequencies_hz()
    for n in (2, 3, 4, 5):
        assert stat[f"n={n}"] == pytest.approx(f[f"n={n}"], rel=1e-9)
        assert 0 < inext[f"n={n}"][0] / lowest[n] - 1 < 5e-3


def direct_order_roots(n, E, rho, h, a, omega, k_r, k_t):
    """Independent 4×4 quadratic eigenproblem of one order, straight from docs/model.md §4.1:
    det(K_n − ω² ρh I + iω ρh Ĝ) = 0, solved through its companion linearisation."""
    D, K = E * h**3 / 12, E * h
    rh = rho * h
    at = n**2 * D / a**4 + K / a**2 + 2 * rh * omega**2
    bt = n**2 * (D / a**4 + K / a**2) + rh * omega**2 + k_t
    ct = n**4 * D / a**4 + K / a**2 + rh * n**2 * omega**2 + k_r
    Kn = np.array([[ct, 0, 0, n * at], [0, ct, -n * at, 0], [0, -n * at, bt, 0], [n * at, 0, 0, bt]])
    Gh = 2 * omega * np.array([[0, 0, -1, 0], [0, 0, 0, -1], [1, 0, 0, 0], [0, 1, 0, 0]])
    A = np.block([[np.zeros((4, 4)), np.eye(4)], [-Kn / rh, -Gh]])
    lam = np.linalg.eigvals(A)
    return np.sort(lam.imag[lam.imag > 0]) / (2 * math.pi)


@pytest.mark.parametrize("variant", ["rotating", "inextensional"])
def test_rotating_ring_bifurcation(cfg, variant):
    """Ω > 0: four distinct frequencies per order (two for the inextensional ring), the
    split independent of the foundation stiffness k_R, k_θ."""
    omega = 500.0
    splits = {}
    for k in (0.0, 2e11):
        r = OuterRing(ring_cfg(cfg, variant=variant, angular_velocity=omega, transverse_stiffness=k,
                               circumferential_stiffness=k))
        f = r.natural_frequencies_hz()
        for n in (2, 3, 4, 5):
            hz = f[f"n={n}"]
            assert len(hz) == (4 if variant == "rotating" else 2)
            assert np.all(np.diff(hz) > 1.0)
            if variant == "rotating":
                np.testing.assert_allclose(hz, direct_order_roots(n, r.E, r.rho, r.h, r.a, omega, k, k), rtol=1e-9)
            splits[(k, n)] = hz[1] - hz[0]
    for n in (2, 3, 4, 5):
        assert splits[(2e11, n)] == pytest.approx(splits[(0.0, n)], rel=1e-2)
        if variant == "inextensional":   # the classical result Δω = 4nΩ/(n² + 1)
            assert splits[(0.0, n)] == pytest.approx(4 * n * omega / (n * n + 1) / (2 * math.pi), rel=2e-3)


@pytest.mark.parametrize(("variant", "orders", "tolerance"), [
    ("rotating", (2, 3, 4, 5), 2e-2),
    ("inextensional", (2, 4, 6, 8, 10, 12), 1e-3),
])
def test_two_opposite_loads_shorten_the_diameter(cfg, variant, orders, tolerance):
    """Two opposite inward radial point loads P: Δd = (π/4 − 2/π) P a³/(E I), I = w h³/12,
    the thin inextensional ring. The default (full) ring with orders 2…5 is within 2 %; the
    inextensional ring converges to the formula (orders 2…12: 0.1 %). The full ring
    converges 0.5 % above it: its neutral axis stretches (h/a = 0.11)."""
    ring = OuterRing(ring_cfg(cfg, orders=orders, variant=variant, breathing_mode=variant == "rotating"))
    p = ring.params
    P = 100.0
    Q = np.zeros(ring.size)
    for theta in (0.0, math.pi):
        ring_load(theta, p.order, p.coef, -P, 0.0, Q)
    q = np.linalg.solve(ring.K, Q)
    shortening = -(ring_values(p, 0.0, q)[0] + ring_values(p, math.pi, q)[0])
    I = ring.w * ring.h**3 / 12
    exact = (math.pi / 4 - 2 / math.pi) * P * ring.a**3 / (ring.E * I)
    print(f"\n{variant} orders {orders}: Δd = {shortening * 1e6:.4f} µm, thin-ring formula {exact * 1e6:.4f} µm "
          f"({100 * (shortening / exact - 1):+.2f} %)")
    assert shortening == pytest.approx(exact, rel=tolerance)


def moving_load_run(cfg, with_coupling: bool):
    """A ball driven round a flexible ring on a circle (radius giving ≈ 50 N) at 150 rev/s,
    rolling; returns the power-balance residual relative to the work done."""
    bearing = Bearing(ring_cfg(cfg, angular_velocity=0.0), 0)
    ring = OuterRing(cfg)
    p, rp = bearing.params, ring.params
    m = ring.size
    rho0 = p.r_o - p.r_b - p.d0_o + (50.0 / p.k_o) ** (2 / 3)
    w = 2 * math.pi * 150
    out = np.zeros(CONTACT_COLS)

    def ball(t):
        a = w * t
        x, y = rho0 * math.cos(a), rho0 * math.sin(a)
        vx, vy = -rho0 * w * math.sin(a), rho0 * w * math.cos(a)
        spin = -rho0 * w / p.r_b
        return x, y, vx, vy, spin * t, spin

    def rhs(t, s):
        q, qd = s[:m], s[m:2 * m]
        x, y, vx, vy, phi, spin = ball(t)
        Q = np.zeros(m)
        fx, fy, tq, diss, _ = outer_contact(bearing, x, y, vx, vy, phi, spin, False, rp.order, rp.coef, 1.0, 0.0, q,
                                            qd, Q, out)
        if not with_coupling:   # drop the moving-load (MTF2) force on the ball, as if it were not there
            r = math.hypot(x, y)
            _, dur, _, _ = ring_deformation(math.atan2(y, x), rp.order, rp.coef, q, qd)
            fx -= out[OUT_NORMAL] * dur / r * (-y / r)
            fy -= out[OUT_NORMAL] * dur / r * (x / r)
        qdd = np.zeros(m)
        diss += ring_qdd(ring, q, qd, Q, qdd)
        driver = -(fx * vx + fy * vy + tq * spin)   # power the prescribed motion puts in
        return np.concatenate([qd, qdd, [driver, diss]])

    def energy(t, s):
        q, qd = s[:m], s[m:2 * m]
        x, y, vx, vy, phi, spin = ball(t)
        outer_contact(bearing, x, y, vx, vy, phi, spin, False, rp.order, rp.coef, 1.0, 0.0, q, qd, np.zeros(m), out)
        return ring.energy(q, qd) + 0.4 * p.k_o * max(out[0], 0.0) ** 2.5

    s0 = np.zeros(2 * m + 2)
    t_end = 0.01
    sc = np.r_[np.full(m, 1e-7), np.full(m, 1e-3), 1.0, 1.0]
    # rtol 1e-8: the residual with the coupling 1.5e-11 (1.5e-12 at 1e-9, in twice the time), without
    # it 0.35 at either: the integration error is five decades below the test's 1e-6
    sol = solve_ivp(rhs, (0, t_end), s0, method="Radau", rtol=1e-8, atol=1e-8 * sc,
                    jac=scaled_fd_jacobian(rhs, sc), t_eval=np.linspace(0, t_end, 21))
    assert sol.success
    worst = 0.0
    scale = 0.0
    for i in range(1, sol.t.size):
        s = sol.y[:, i]
        residual = energy(sol.t[i], s) - energy(0.0, s0) - (s[-2] - s[-1])
        scale = max(scale, abs(s[-2]), s[-1], abs(energy(sol.t[i], s) - energy(0.0, s0)))
        worst = max(worst, abs(residual))
    return worst / scale


def test_moving_load_power_balance_needs_the_coupling(cfg):
    good = moving_load_run(cfg, True)
    bad = moving_load_run(cfg, False)
    print(f"\nmoving load, 10 ms: balance residual {good:.2e} with ∂u_R/∂α, {bad:.2e} without")
    assert good < 1e-6
    assert bad > 1e-2


@pytest.fixture(scope="module")
def flexible_run(cfg):
    """Rotor + 2 bearings + 2 flexible rings, everything on, 50 ms."""
    system = RotorBearingSystem(with_damage(cfg, enabled=True), drive=Drive(torque=0.3))
    y0 = system.paper_start(omega=1200 * RPM)
    res = radau(system, y0, 0.05, np.linspace(0.0, 0.05, 11))
    return system, y0, res


def test_assembled_flexible_rings_power_balance(flexible_run):
    system, y0, res = flexible_run
    worst = power_balance_error(system, y0, res)
    ring_energy = [r.energy(res.y[system.ring_slices(i)[0], -1], res.y[system.ring_slices(i)[1], -1])
                   for i, r in enumerate(system.rings)]
    print(f"\n50 ms with flexible rings: balance residual {worst:.2e}; ring energies {ring_energy} J")
    assert system.rings[0].size == 17
    assert worst < 1e-6
    assert min(ring_energy) > 0


def test_rigid_ring_variant_is_the_rigid_bearing(cfg):
    """outer_ring.model = rigid: no ring states; with flexible rings at rest and undeformed
    the contacts are identical."""
    rigid = RotorBearingSystem(ring_cfg(cfg, model="rigid"))
    flexible = RotorBearingSystem(cfg)
    assert rigid.size == flexible.size - 2 * 2 * 17
    cr, fr = rigid.outputs(0.0, rigid.paper_start())
    cf, ff = flexible.outputs(0.0, flexible.paper_start())
    np.testing.assert_array_equal(cr, cf)
    np.testing.assert_array_equal(fr, ff)


def ring_dominated_modes_hz(system, t, y) -> list[tuple[float, float]]:
    """(frequency in Hz, damping ratio) of the linearised assembled model's modes at state y
    that live mostly in the outer-ring coordinates: the rings' resonances on their balls."""
    J = scaled_fd_jacobian(system.rhs, system.state_scale())(t, y)
    lam, vec = np.linalg.eig(J[:-2, :-2])
    L = system.rotor.layout
    ring = np.concatenate([np.r_[system.ring_slices(i)[0]] for i in range(len(system.rings))])
    # translations in metres: rotor, balls, cages, ring coordinates
    metres = [np.r_[L.qX], np.r_[L.qY], ring]
    for b in system.bearings:
        metres += [np.r_[b.layout.x], np.r_[b.layout.y], np.r_[b.layout.cage_centre]]
    metres = np.concatenate(metres)
    out = []
    for k in range(lam.size):
        if lam[k].imag > 2 * math.pi * 1000:
            v = vec[:, k]
            if np.linalg.norm(v[ring]) > 0.5 * np.linalg.norm(v[metres]):
                out.append((lam[k].imag / (2 * math.pi), -lam[k].real / abs(lam[k])))
    return sorted(out)


def test_spall_rings_the_outer_ring_at_ball_pass_rate(cfg):
    """3600 rpm (prescribed), spall on: the outer-ring accelerometer shows a burst after each
    ball's exit from the pit (every 1/BPFI), ringing at a resonance of the ring on its balls (a
    ring-dominated mode of the linearised assembled model). The rig starts rolling at 3600 rpm
    (docs/model.md §3.8: every ball and the cage at their rolling speeds) and settles 5 ms
    before the 20 ms recorded, instead of a spin-up (a 10 ms ramp and 10 ms at speed: four times
    the settling's reference steps) that gave the same picture — 6 exits each way, their spacing
    1/BPFI to 0.2 %, the smallest burst 58× the median (48× after the spin-up), the spectral
    peak inside a ring mode's half-power band; without the spall the bursts and the ringing are
    gone (peaks of 0–2 m/s² against a median of 0.1 m/s²: both checks fail)."""
    w = 3600 * RPM
    c = dc.replace(with_damage(cfg, enabled=True), gravity=dc.replace(cfg.gravity, magnitude=0.0))
    system = RotorBearingSystem(c, drive=Drive.constant_speed(w), gravity=False, sensor_angles=(270.0,))
    y0 = system.rolling(system.paper_start(), w)
    settle = 0.005
    warm = radau(system, y0, settle, rtol=1e-7)
    t0, dt = settle, 5e-6
    t_eval = np.arange(0, 0.02, dt)
    res = radau(system, warm.y[:, -1], t_eval[-1], t_eval, rtol=1e-7)
    b = c.damage.bearing_index
    brg = system.bearings[b]
    p, f = brg.params, brg.faults[0]
    L = system.rotor.layout
    acc = np.array([system.ring_accelerations_at_sensors(t0 + t, res.y[:, i])[b, 0, 0] for i, t in enumerate(t_eval)])
    # pit exits from the geometry: x_j = r_i wrap(α_j − θ − θ_D) crosses −w_d/2
    ir = system.rotor.bearing_shapes[b]
    alpha = np.arctan2(res.y[brg.layout.y] - ir @ res.y[L.qY], res.y[brg.layout.x] - ir @ res.y[L.qX])
    rel = (alpha - res.y[L.theta] - f.phase + math.pi) % (2 * math.pi) - math.pi
    x = p.r_i * rel
    crossed = (x[:, 1:] < -f.width / 2) & (x[:, :-1] >= -f.width / 2) & (np.abs(x[:, :-1]) < 0.01)
    exits = np.sort(t_eval[1:][np.nonzero(crossed)[1]])
    omega_cage = res.y[brg.layout.cage_vel][2].mean()
    period = 2 * math.pi / (c.bearing.ball_count * (w - omega_cage))
    env = np.abs(acc)
    peaks = [env[(t_eval >= e - 0.2e-3) & (t_eval < e + 0.3e-3)].max() for e in exits]
    quiet = np.median(env)
    spectrum = np.abs(np.fft.rfft(acc * np.hanning(acc.size)))
    freqs = np.fft.rfftfreq(acc.size, dt)
    band = freqs > 1000
    f_peak = freqs[band][np.argmax(spectrum[band])]
    system.set_damage(False)   # linearise the running rig (at the last sample, balls rolling)
    modes = ring_dominated_modes_hz(system, t0 + t_eval[-1], res.y[:, -1])
    system.set_damage(True)
    nearest, zeta = min(modes, key=lambda m: abs(m[0] - f_peak))
    print(f"\n{exits.size} pit exits, spacing {np.diff(exits).mean() * 1e3:.3f} ms vs 1/BPFI {period * 1e3:.3f} ms; "
          f"burst peaks {np.round(peaks, 0).tolist()} m/s², median |a| {quiet:.1f} m/s²; spectral peak "
          f"{f_peak:.0f} Hz; nearest ring-dominated mode of the linearised rig {nearest:.0f} Hz (ζ = {zeta:.3f})")
    assert exits.size >= 5
    np.testing.assert_allclose(np.diff(exits), period, rtol=2e-2)
    assert min(peaks) > 5 * quiet
    assert abs(f_peak - nearest) < max(zeta, 0.02) * nearest   # inside the resonance's half-power band


def test_first_rotor_frequency_on_compliant_bearings_and_rings(cfg):
    """Linearise the assembled model (rotor + bearings + flexible rings) at its static
    equilibrium; the lowest lightly damped mode dominated by the disc is the rotor's first
    bending mode: compare with the paper's 33.6 Hz (§5.1)."""
    system = RotorBearingSystem(cfg)
    y0 = system.static_start()
    J = scaled_fd_jacobian(system.rhs, system.state_scale())(0.0, y0)
    lam, vec = np.linalg.eig(J[:-2, :-2])
    L = system.rotor.layout
    disc = system.rotor.section_shape(cfg.rotor.discs[0].position)
    cand = []
    for k in range(lam.size):
        f = lam[k].imag / (2 * math.pi)
        if 5.0 < f < 100.0 and -lam[k].real / abs(lam[k]) < 0.3:
            v = vec[:, k]
            disc_amp = abs(disc @ v[L.qX]) + abs(disc @ v[L.qY])
            cand.append((f, disc_amp, -lam[k].real / abs(lam[k])))
    f1 = min(c for c in cand if c[1] > 0)[0]
    rigid = RotorBearingSystem(ring_cfg(cfg, model="rigid"))
    y1 = rigid.static_start()
    J1 = scaled_fd_jacobian(rigid.rhs, rigid.state_scale())(0.0, y1)
    lam1 = np.linalg.eigvals(J1[:-2, :-2])
    f_rigid = min(v.imag / (2 * math.pi) for v in lam1 if 5.0 < v.imag / (2 * math.pi) < 100.0
                  and -v.real / abs(v) < 0.3)
    print(f"\nfirst rotor mode, linearised at static equilibrium: {f1:.2f} Hz with flexible rings, "
          f"{f_rigid:.2f} Hz with rigid rings (paper 33.6 Hz)")
    assert f1 == pytest.approx(33.6, rel=1e-2)
    assert f1 <= f_rigid
