"""Small dense solvers shared by the integrators (no LAPACK: at these sizes a call costs more
than the arithmetic; no allocation). Matrices are C-contiguous 2-D arrays; a solver of size n
works on their top-left n×n block."""

from __future__ import annotations

import numba as nb
import numpy as np
from numpy.typing import NDArray

__all__ = ["inverse", "inverse3", "lu_factor", "lu_solve", "solve3"]

Array = NDArray[np.float64]


@nb.njit(cache=True, inline="always")
def inverse3(a00: float, a01: float, a02: float, a10: float, a11: float, a12: float, a20: float, a21: float,
             a22: float) -> tuple[float, float, float, float, float, float, float, float, float]:
    """The inverse of a 3×3 matrix by cofactors, row by row."""
    c00 = a11 * a22 - a12 * a21
    c01 = a12 * a20 - a10 * a22
    c02 = a10 * a21 - a11 * a20
    r = 1.0 / (a00 * c00 + a01 * c01 + a02 * c02)
    return (c00 * r, (a02 * a21 - a01 * a22) * r, (a01 * a12 - a02 * a11) * r,
            c01 * r, (a00 * a22 - a02 * a20) * r, (a02 * a10 - a00 * a12) * r,
            c02 * r, (a01 * a20 - a00 * a21) * r, (a00 * a11 - a01 * a10) * r)


@nb.njit(cache=True, inline="always")
def solve3(A: Array, b0: float, b1: float, b2: float) -> tuple[float, float, float]:
    """x = A⁻¹ b for a 3×3 A by Cramer's rule."""
    c00 = A[1, 1] * A[2, 2] - A[1, 2] * A[2, 1]
    c01 = A[1, 2] * A[2, 0] - A[1, 0] * A[2, 2]
    c02 = A[1, 0] * A[2, 1] - A[1, 1] * A[2, 0]
    det = A[0, 0] * c00 + A[0, 1] * c01 + A[0, 2] * c02
    x0 = (b0 * c00 + A[0, 1] * (A[1, 2] * b2 - b1 * A[2, 2]) + A[0, 2] * (b1 * A[2, 1] - A[1, 1] * b2)) / det
    x1 = (A[0, 0] * (b1 * A[2, 2] - A[1, 2] * b2) + b0 * c01 + A[0, 2] * (A[1, 0] * b2 - b1 * A[2, 0])) / det
    x2 = (A[0, 0] * (A[1, 1] * b2 - b1 * A[2, 1]) + A[0, 1] * (b1 * A[2, 0] - A[1, 0] * b2) + b0 * c02) / det
    return x0, x1, x2


@nb.njit(cache=True)
def inverse(A: Array, out: Array, n: int) -> None:
    """out[:n, :n] = A[:n, :n]⁻¹ (Gauss–Jordan with partial pivoting); A is overwritten."""
    for i in range(n):
        for j in range(n):
            out[i, j] = 1.0 if i == j else 0.0
    for k in range(n):
        pk = k
        for i in range(k + 1, n):
            if abs(A[i, k]) > abs(A[pk, k]):
                pk = i
        if pk != k:
            for j in range(n):
                A[k, j], A[pk, j] = A[pk, j], A[k, j]
                out[k, j], out[pk, j] = out[pk, j], out[k, j]
        inv = 1.0 / A[k, k]
        for j in range(n):
            A[k, j] *= inv
            out[k, j] *= inv
        for i in range(n):
            if i != k:
                f = A[i, k]
                if f != 0.0:
                    for j in range(n):
                        A[i, j] -= f * A[k, j]
                        out[i, j] -= f * out[k, j]


@nb.njit(cache=True)
def lu_factor(A: Array, piv: NDArray[np.int64], n: int) -> None:
    """In-place LU with partial pivoting of A[:n, :n] (pivots in piv[:n])."""
    for k in range(n):
        pk = k
        big = abs(A[k, k])
        for i in range(k + 1, n):
            if abs(A[i, k]) > big:
                big = abs(A[i, k])
                pk = i
        piv[k] = pk
        if pk != k:
            for j in range(n):
                A[k, j], A[pk, j] = A[pk, j], A[k, j]
        inv = 1.0 / A[k, k]
        for i in range(k + 1, n):
            A[i, k] *= inv
            f = A[i, k]
            for j in range(k + 1, n):
                A[i, j] -= f * A[k, j]


@nb.njit(cache=True)
def lu_solve(LU: Array, piv: NDArray[np.int64], b: Array, n: int) -> None:
    """Solve with the factors of :func:`lu_factor`, in place in b[:n]."""
    for k in range(n):
        pk = piv[k]
        if pk != k:
            b[k], b[pk] = b[pk], b[k]
    for i in range(n):
        acc = b[i]
        for j in range(i):
            acc -= LU[i, j] * b[j]
        b[i] = acc
    for i in range(n - 1, -1, -1):
        acc = b[i]
        for j in range(i + 1, n):
            acc -= LU[i, j] * b[j]
        b[i] = acc / LU[i, i]
