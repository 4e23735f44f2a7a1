"""Race waviness: a harmonic race-radius profile (docs/model.md §3.10).

The contact radius of a race at its own (body) angle φ is r + W(φ) with

    W(φ) = Σ_k A_k cos(k φ + ψ_k)

over the configured orders k (amplitudes A_k in m, phases ψ_k): the distributed imperfection
every ground race has, so that a healthy bearing's vibration carries its lines. The inner
race's profile turns with the shaft (φ = α − θ), the outer race's is fixed in the ring
(φ = the ring's material angle). The profile enters each race contact's approach δ exactly as
the spall's drop does — geometry, so the normal force acts along −∂δ/∂(coordinates) and the
power balance has no source term.

Kernel input: a table (2, k_max + 1), row 0 the cosine and row 1 the sine coefficient of
each order (A cos ψ and −A sin ψ), column = order; an empty profile is a (2, 1) table of
zeros. The kernels read the tables of all bearings stacked (:func:`stacked_tables`).
"""

from __future__ import annotations

import math

import numba as nb
import numpy as np
from numpy.typing import NDArray

__all__ = ["no_waviness", "stacked_tables", "waviness_at", "waviness_table"]

Array = NDArray[np.float64]


@nb.njit(cache=True, inline="always")
def waviness_at(c1: float, s1: float, tables: Array, b: int) -> tuple[float, float]:
    """W(φ) (m) and dW/dφ (m/rad) of race profile ``tables[b]`` (a stack of :func:`waviness_table`
    tables padded with zero columns) at the body angle φ given as (cos φ, sin φ)."""
    w = 0.0
    dw = 0.0
    c, s = 1.0, 0.0
    for k in range(1, tables.shape[2]):
        c, s = c * c1 - s * s1, s * c1 + c * s1   # cos kφ, sin kφ by angle addition
        a = tables[b, 0, k]
        bk = tables[b, 1, k]
        if a != 0.0 or bk != 0.0:
            w += a * c + bk * s
            dw += k * (bk * c - a * s)
    return w, dw


def waviness_table(orders: tuple[int, ...], amplitudes: tuple[float, ...], phases_deg: tuple[float, ...]) -> Array:
    """The kernel's coefficient table of W(φ) = Σ A_k cos(k φ + ψ_k).

    Parameters
    ----------
    orders : lobes per turn k (≥ 1, distinct)
    amplitudes : A_k (m)
    phases_deg : ψ_k (deg)

    Returns
    -------
    (2, max(orders) + 1) array: A cos ψ and −A sin ψ in the column of each order.

    Examples
    --------
    >>> t = waviness_table((3,), (1e-6,), (0.0,))
    >>> t.shape, float(t[0, 3])
    ((2, 4), 1e-06)
    """
    if not orders:
        return no_waviness()
    table = np.zeros((2, max(orders) + 1))
    for k, a, ph in zip(orders, amplitudes, phases_deg, strict=True):
        table[0, k] = a * math.cos(math.radians(ph))
        table[1, k] = -a * math.sin(math.radians(ph))
    return table


def no_waviness() -> Array:
    """The table of a perfectly round race."""
    return np.zeros((2, 1))


def stacked_tables(tables: list[Array]) -> Array:
    """The tables of several races as one (n, 2, k_max + 1) array, each padded with zero columns
    (a zero column adds nothing to W)."""
    width = max(t.shape[1] for t in tables)
    out = np.zeros((len(tables), 2, width))
    for i, t in enumerate(tables):
        out[i, :, :t.shape[1]] = t
    return out
