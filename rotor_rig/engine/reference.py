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
from scipy.integrate import Radau, solve_ivp
from scipy.linalg import LinAlgWarning, get_lapack_funcs
from scipy.sparse import issparse

__all__ = ["LapackRadau", "ReferenceResult", "integrate_reference", "scaled_fd_jacobian"]

Array = NDArray[np.float64]


@dataclass(frozen=True)
class ReferenceResult:
    t: Array          # (m,) output times (s)
    y: Array          # (size, m) states
    nfev: int
    method: str


def scaled_fd_jacobian(rhs: Callable[[float, Array], Array], scale: Array
                       ) -> Callable[[float, Array], Array]:
    """Forward-difference Jacobian with per-state steps h_j = √ε·max(|y_j|, scale_j).

    SciPy's own estimate ties the step of a state near zero to ``atol``; for the contact
    and friction states of a bearing at rest that step is so small that the change in f
    drowns in round-off and Newton fails (steps collapse to ~1e-8 s). ``scale`` is each
    state's typical magnitude (the systems provide it: ``state_scale()``).
    """
    sqrt_eps = np.sqrt(np.finfo(float).eps)
    scale = np.asarray(scale, dtype=float)

    def jac(t: float, y: Array) -> Array:
        f0 = rhs(t, y)
        n = y.size
        J = np.empty((f0.size, n))
        yp = y.copy()
        for j in range(n):
            h = sqrt_eps * max(abs(y[j]), scale[j])
            yp[j] = y[j] + h
            h = yp[j] - y[j]
            J[:, j] = (rhs(t, yp) - f0) / h
            yp[j] = y[j]
        return J

    return jac


class LapackRadau(Radau):
    """SciPy's Radau IIA (order 5), its dense LU factorisations and solves called straight into
    LAPACK (``getrf``/``getrs``, real and complex).

    The same routines on the same matrices as SciPy's ``lu_factor``/``lu_solve`` — the same
    arithmetic, so the same steps and the same solution bit for bit — without the per-call
    layers around them (argument checks, the LAPACK lookup, the batch wrapper): for the
    rig's 60–200 states those cost more than the factorisation itself, and a reference run
    makes one to two hundred thousand solves. Non-finite values still raise the ``ValueError``
    SciPy raises; a singular matrix still warns. Sparse Jacobians keep SciPy's own path.
    """

    def __init__(self, fun, t0, y0, t_bound, **kw) -> None:
        super().__init__(fun, t0, y0, t_bound, **kw)
        if issparse(self.J):
            return   # SciPy's splu
        real = get_lapack_funcs(("getrf", "getrs"), dtype=np.float64)
        cplx = get_lapack_funcs(("getrf", "getrs"), dtype=np.complex128)

        def lu(A):
            self.nlu += 1
            if not np.isfinite(A).all():
                raise ValueError("array must not contain infs or NaNs")
            getrf = cplx[0] if A.dtype.kind == "c" else real[0]
            factors, piv, info = getrf(A, overwrite_a=True)
            if info < 0:
                raise ValueError(f"illegal value in {-info}th argument of internal getrf (lu_factor)")
            if info > 0:
                import warnings

                warnings.warn(f"Diagonal number {info} is exactly zero. Singular matrix.", LinAlgWarning,
                              stacklevel=2)
            return factors, piv

        def solve_lu(LU, b):
            factors, piv = LU
            if not np.isfinite(b).all():
                raise ValueError("array must not contain infs or NaNs")
            getrs = cplx[1] if factors.dtype.kind == "c" else real[1]
            x, info = getrs(factors, piv, b, overwrite_b=True)
            if info != 0:
                raise ValueError(f"illegal value in {-info}th argument of internal gesv|posv")
            return x

        self.lu = lu
        self.solve_lu = solve_lu


def integrate_reference(rhs: Callable[[float, Array], Array], y0: Array, t_end: float,
                        t_eval: Array | None = None, method: str = "DOP853", rtol: float = 1e-11,
                        atol: float | Array = 1e-15, max_step: float = np.inf, scale: Array | None = None,
                        jac: Callable[[float, Array], Array] | None = None) -> ReferenceResult:
    """Integrate ``rhs`` from 0 to ``t_end``; raises RuntimeError when the solver fails.

    For the implicit methods, ``scale`` (typical state magnitudes) switches to
    :func:`scaled_fd_jacobian`; ``jac`` (``jac(t, y)``, for the implicit methods) replaces it,
    e.g. the same differences computed in compiled code.
    """
    kw = {}
    if jac is not None and method in ("Radau", "BDF", "LSODA"):
        kw["jac"] = jac
    elif scale is not None and method in ("Radau", "BDF", "LSODA"):
        kw["jac"] = scaled_fd_jacobian(rhs, scale)
    solver = LapackRadau if method == "Radau" else method
    sol = solve_ivp(rhs, (0.0, t_end), np.ascontiguousarray(y0, dtype=float), method=solver, t_eval=t_eval,
                    rtol=rtol, atol=atol, max_step=max_step, **kw)
    if not sol.success:
        raise RuntimeError(f"reference integration failed: {sol.message}")
    return ReferenceResult(sol.t, sol.y, int(sol.nfev), method)
