"""The integrators behind one interface (docs/engine.md §1–§3): a stepper advances the state a
whole number of fixed steps inside compiled code, records every step's raw stream rows, and
owns whatever it carries between chunks (factored matrices, the last step's ring forces), so
that :class:`~rotor_rig.engine.engine.Engine` calls one thing whatever the method.

- :class:`RosenbrockW2` — ``simulation.integrator: rosenbrock_w2``, the second-order
  Rosenbrock-W step (:mod:`~rotor_rig.engine.rosenbrock_w2`), dynamic balls;
- :class:`LinearlyImplicitEuler` — ``simulation.integrator: linearly_implicit_euler``, the
  first-order step (:mod:`~rotor_rig.engine.linearly_implicit_euler`), either ball model.
"""

from __future__ import annotations

from typing import Protocol

import numpy as np
from numpy.typing import NDArray

from ..model.assembly import RotorBearingSystem, assembly_rhs
from ..model.system_model import DriveInputs, SystemModel
from .linearly_implicit_euler import linearly_implicit_euler_steps, ring_steps
from .recording import StepRecords
from .rosenbrock_w2 import rosenbrock_w2_steps
from .rosenbrock_w2_jacobians import GAMMA, GAMMA_RING, rosenbrock_state

__all__ = ["NORMAL_GAMMA", "LinearlyImplicitEuler", "RosenbrockW2", "Stepper", "stepper_for"]

# simulation.contact_normal_damping → the rosenbrock_w2 step's γ along each ball's contact normal
# (docs/engine.md §2.6): both roots of the L-stable family
NORMAL_GAMMA = {"strong": GAMMA, "weak": GAMMA_RING}

Array = NDArray[np.float64]


class Stepper(Protocol):
    """What the engine needs of an integrator."""
    name: str

    def reset(self) -> None:
        """Forget everything carried between chunks (a new run)."""

    def state(self) -> tuple:
        """A copy of what is carried between chunks (for a snapshot)."""

    def set_state(self, state: tuple) -> None:
        """Take back a :meth:`state` (copied)."""

    def run(self, nsteps: int, t0: float, y: Array, model: SystemModel, drive: DriveInputs, rec: StepRecords,
            step0: int) -> bool:
        """Advance ``y`` in place by ``nsteps`` steps from t0 (``step0``: the global index of
        the first), one row per step into ``rec``; False (and stopped) on a non-finite state."""


def _copied(arrays: tuple) -> tuple:
    """A copy of a tuple (or NamedTuple) of arrays."""
    copies = [a.copy() for a in arrays]
    return type(arrays)(*copies) if hasattr(arrays, "_fields") else tuple(copies)


class RosenbrockW2:
    """The second-order Rosenbrock-W step rosenbrock_w2 (docs/engine.md §2) with W rebuilt every
    ``jac_every`` steps, the balls' γ along their contact normal from
    ``simulation.contact_normal_damping`` (docs/engine.md §2.6), and the balls at a defect in
    ``simulation.impact_substeps`` sub-steps (docs/engine.md §2.7)."""
    name = "rosenbrock_w2"

    def __init__(self, system: RotorBearingSystem, h: float, jac_every: int) -> None:
        sim = system.cfg.simulation
        self.h, self.jac_every = h, jac_every
        self.substeps, self.margin = sim.impact_substeps, sim.impact_margin
        self.gamma_normal = NORMAL_GAMMA[sim.contact_normal_damping]
        model = system.kernel_model()
        self._blocks, self._m_max = model.ring_blocks, model.ring_order.shape[1]
        self._n_b, self._Z, self._size = len(system.bearings), system.cfg.bearing.ball_count, system.size
        self.reset()

    def reset(self) -> None:
        self._st = rosenbrock_state(self._n_b, self._Z, self._blocks, self._m_max, self._size, self.gamma_normal)

    def state(self) -> tuple:
        return _copied(self._st)

    def set_state(self, state: tuple) -> None:
        self._st = _copied(state)

    def run(self, nsteps: int, t0: float, y: Array, model: SystemModel, drive: DriveInputs, rec: StepRecords,
            step0: int) -> bool:
        return rosenbrock_w2_steps(nsteps, self.h, t0, y, model, drive, self._st, rec, step0, self.jac_every,
                                   self.substeps, self.margin)


class LinearlyImplicitEuler:
    """The first-order step (docs/engine.md §3): balls linearly implicit in their velocities,
    rotor and cages symplectic Euler, rings exact for their linear modal system."""
    name = "linearly_implicit_euler"

    def __init__(self, system: RotorBearingSystem, h: float, jac_every: int) -> None:
        self.h, self.jac_every = h, jac_every
        self._system = system
        self._rings = ring_steps(system, h)
        self.reset()

    def reset(self) -> None:
        n_b = len(self._system.bearings)
        m2 = 2 * self._system.ring_forces.shape[1]
        Z = self._system.cfg.bearing.ball_count
        # the last step's ring forces (None: the start state's own), each ball's I − hJ,
        # each ring's LU factors and pivots
        self._forces_prev: Array | None = None
        self._mats = (np.zeros((n_b, Z, 3, 3)), np.zeros((n_b, m2, m2)), np.zeros((n_b, m2), dtype=np.int64))

    def state(self) -> tuple:
        prev = None if self._forces_prev is None else self._forces_prev.copy()
        return (prev, _copied(self._mats))

    def set_state(self, state: tuple) -> None:
        prev, mats = state
        self._forces_prev = None if prev is None else prev.copy()
        self._mats = _copied(mats)

    def run(self, nsteps: int, t0: float, y: Array, model: SystemModel, drive: DriveInputs, rec: StepRecords,
            step0: int) -> bool:
        if self._forces_prev is None:   # the start state's own ring forces
            out = self._system.rhs_buffers()
            assembly_rhs(t0, y, model, drive, out)
            self._forces_prev = out.ring_forces.copy()
        return linearly_implicit_euler_steps(nsteps, self.h, t0, y, model, drive, self._rings, self._forces_prev,
                                             *self._mats, rec, step0, self.jac_every)


def stepper_for(integrator: str, system: RotorBearingSystem, h: float, jac_every: int) -> Stepper:
    """The stepper named by ``simulation.integrator``."""
    return {"rosenbrock_w2": RosenbrockW2, "linearly_implicit_euler": LinearlyImplicitEuler}[integrator](
        system, h, jac_every)
