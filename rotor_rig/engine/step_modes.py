"""How the rosenbrock_w2 step damps and detunes each mode of the linearised rig (docs/engine.md §2.6).

About a state y of the rig, J = ∂f/∂y (central differences of the right-hand side) has the
rig's modes as its eigenvalues λ. The rosenbrock_w2 step applied to ẏ = J y is y ← A y with

    K1 = W⁻¹J,  K2 = W⁻¹(J(I + hK1) − 2K1),  A = I + h(3/2 K1 + 1/2 K2),

W the engine's own (factored by :func:`~rotor_rig.engine.rosenbrock_w2_jacobians.build_w` from the
contact table at y, its inverse applied column by column by
:func:`~rotor_rig.engine.rosenbrock_w2_solve.apply_w_inverse`). Each mode's numerical eigenvalue μ of
A (the one nearest e^{λh}) gives its decay rate −Re ln μ / h and frequency Im ln μ / h, as
ratios to the model's: a decay ratio of 2 is a mode the step damps at twice the model's own
rate, a frequency ratio of 0.9 one it rings 10 % low.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from ..model.assembly import RotorBearingSystem
from .rosenbrock_w2_jacobians import build_w, jacobian_work, rosenbrock_state
from .rosenbrock_w2_solve import apply_w_inverse, solve_work
from .steppers import NORMAL_GAMMA

__all__ = ["linearised", "mode_table", "step_amplification", "w_inverse"]

Array = NDArray[np.float64]


def linearised(system: RotorBearingSystem, t: float, y: Array) -> Array:
    """J = ∂f/∂y at (t, y) by central differences (steps 1e-7 of the states' scales), the
    accounting states' rows and a prescribed spin's row zero."""
    scale = system.state_scale()
    J = np.zeros((y.size, y.size))
    for i in range(y.size):
        d = 1e-7 * scale[i]
        yp, ym = y.copy(), y.copy()
        yp[i] += d
        ym[i] -= d
        J[:, i] = (system.rhs(t, yp) - system.rhs(t, ym)) / (2 * d)
    J[-2:, :] = 0.0
    if system.drive.prescribed:
        J[system.rotor.layout.omega, :] = 0.0
    return J


def w_inverse(system: RotorBearingSystem, t: float, y: Array, h: float, normal_damping: str) -> Array:
    """W⁻¹ of the engine's rosenbrock_w2 step of h at (t, y), ``simulation.contact_normal_damping``
    ``normal_damping``, no ball held, as a dense matrix."""
    model = system.kernel_model()
    cfg = system.cfg
    m_max = model.ring_order.shape[1]
    Z = cfg.bearing.ball_count
    st = rosenbrock_state(len(system.bearings), Z, model.ring_blocks, m_max, y.size, NORMAL_GAMMA[normal_damping])
    system.rhs(t, y)
    build_w(h, t, y, system.contacts.copy(), model, st, np.zeros(jacobian_work(m_max)),
            np.zeros((len(system.bearings), Z), dtype=np.bool_))
    work = np.zeros(solve_work(Z, m_max))
    Wi = np.zeros((y.size, y.size))
    for i in range(y.size):
        v = np.zeros(y.size)
        v[i] = 1.0
        apply_w_inverse(h, v, model, st, work)
        Wi[:, i] = v
    return Wi


def step_amplification(J: Array, Wi: Array, h: float) -> Array:
    """A of the rosenbrock_w2 step y ← A y for ẏ = J y with W⁻¹ = ``Wi`` (module docstring)."""
    n = J.shape[0]
    K1 = Wi @ J
    K2 = Wi @ (J @ (np.eye(n) + h * K1) - 2 * K1)
    return np.eye(n) + h * (1.5 * K1 + 0.5 * K2)


def mode_table(system: RotorBearingSystem, J: Array, steps: dict[str, tuple[Array, float]],
               band: tuple[float, float] = (1000.0, 30000.0), min_ring: float = 0.0) -> list[dict]:
    """The oscillating modes of J in ``band`` (Hz) whose ring share is ≥ ``min_ring``: their
    frequency (Hz), damping ratio, the shares of ring, balls and cages, rotor (of the mode's
    states in units of their typical scales), and per entry of ``steps`` (name: (A, h)) the
    step's decay and frequency ratios."""
    lam, V = np.linalg.eig(J)
    Vs = np.abs(V / system.state_scale()[:, None]) ** 2
    ring = np.concatenate([np.arange(s.start, s.stop) for i in range(len(system.rings))
                           for s in system.ring_slices(i)]).astype(int)
    balls = np.concatenate([np.arange(b.layout.states.start, b.layout.states.stop) for b in system.bearings])
    rotor = np.arange(system.rotor.layout.size)
    mus = {name: (np.linalg.eigvals(A).astype(complex), h) for name, (A, h) in steps.items()}
    rows = []
    for i in np.argsort(lam.imag):
        f = lam[i].imag / (2 * np.pi)
        if not band[0] <= f <= band[1]:
            continue
        v = Vs[:, i]
        share = {"ring": float(v[ring].sum() / v.sum()), "balls": float(v[balls].sum() / v.sum()),
                 "rotor": float(v[rotor].sum() / v.sum())}
        if share["ring"] < min_ring:
            continue
        row = {"f_hz": float(f), "zeta": float(-lam[i].real / abs(lam[i])), **share}
        for name, (mu, h) in mus.items():
            k = int(np.argmin(np.abs(mu - np.exp(lam[i] * h))))
            ln = np.log(mu[k]) / h
            row[name] = (float(ln.real / lam[i].real), float(abs(ln.imag) / lam[i].imag))
        rows.append(row)
    return rows
