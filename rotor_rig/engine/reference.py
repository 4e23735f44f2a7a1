"""Tight-tolerance SciPy reference integration: the accuracy yardstick for fast integrators.

Any system object with ``rhs(t, y) -> dy`` (numba-backed) can be integrated here.  Use
``DOP853`` for the smooth rotor-only problems and ``Radau``/``BDF`` once stiff contacts
are present.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray
from scipy.integrate import solve_ivp

__all__ = ["ReferenceResult", "integrate_reference"]

Array = NDArray[np.float64]


@dataclass(frozen=True)
class ReferenceResult:
    t: Array          # (m,) output times (s)
    y: Array          # (size, m) states
    nfev: int
    method: str


def integrate_reference(rhs: Callable[[float, Array], Array], y0: Array, t_end: float,
                        t_eval: Array | None = None, method: str = "DOP853", rtol: float = 1e-11,
                        atol: float | Array = 1e-15, max_step: float = np.inf) -> ReferenceResult:
    """Integrate ``rhs`` from 0 to ``t_end``; raises RuntimeError when the solver fails."""
    sol = solve_ivp(rhs, (0.0, t_end), np.ascontiguousarray(y0, dtype=float), method=method, t_eval=t_eval,
                    rtol=rtol, atol=atol, max_step=max_step)
    if not sol.success:
        raise RuntimeError(f"reference integration failed: {sol.message}")
    return ReferenceResult(sol.t, sol.y, int(sol.nfev), method)
