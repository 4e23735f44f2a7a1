"""Butterworth filters as cascades of second-order sections (docs/model.md §7.1): the design by
the bilinear transform, prewarped at the band edges, the frequency response, and the cascade run
through :func:`~rotor_rig.engine.sensors.biquad_filter` with its state carried between chunks.

The same design as SciPy's ``butter(..., output="sos")`` (the analogue prototype's poles on the
unit circle, shifted to a band-pass by s → (s² + ω₀²)/(s B), mapped by z = (2f_s + s)/(2f_s − s),
each conjugate pole pair in a section with its two nearest zeros, the sections ordered from the
pole farthest from the unit circle to the nearest and the gain in the first): the same
transfer function to rounding (test/test_butterworth.py). It is here, not imported, because
``scipy.signal`` costs about a second of import at every rig's start (it imports
``scipy.stats``), and a rig needs only these few lines of it.

Examples
--------
>>> sos = butterworth_sos(4, (200.0, 30000.0), 128000.0, "bandpass")
>>> sos.shape
(4, 6)
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray

from .sensors import biquad_filter

__all__ = ["butterworth_sos", "sos_filter", "sos_response"]

Array = NDArray[np.float64]


def _prototype_poles(order: int) -> NDArray[np.complex128]:
    """The analogue Butterworth low-pass prototype's poles (cut-off 1 rad/s): the left half of
    the unit circle, exp(iπ(2k + order + 1)/(2 order)), k = 0 … order − 1."""
    k = np.arange(order)
    return np.exp(1j * math.pi * (2 * k + order + 1) / (2 * order))


def butterworth_sos(order: int, edges: float | tuple[float, float], rate: float, kind: str = "lowpass") -> Array:
    """An ``order``-th order digital Butterworth filter as second-order sections.

    Parameters
    ----------
    order : int
        The prototype's order (≥ 1): a low-pass has ``order`` poles, a band-pass twice as many
        (``order`` per edge).
    edges : float or (float, float)
        Hz: the low-pass's −3 dB corner, or the band-pass's [low, high] edges; each strictly
        between 0 and rate/2.
    rate : float
        Hz: the sampling rate.
    kind : {"lowpass", "bandpass"}

    Returns
    -------
    ndarray, shape (sections, 6)
        Each row b0, b1, b2, 1, a1, a2 (SciPy's ``sos`` layout).
    """
    if order < 1:
        raise ValueError(f"order {order}: must be ≥ 1")
    nyquist = 0.5 * rate
    corners = np.atleast_1d(np.asarray(edges, dtype=float))
    if kind not in ("lowpass", "bandpass") or corners.size != (1 if kind == "lowpass" else 2):
        raise ValueError(f"kind {kind!r} with edges {edges}: a lowpass takes one corner, a bandpass two")
    if not np.all((corners > 0.0) & (corners < nyquist)) or (corners.size == 2 and not corners[0] < corners[1]):
        raise ValueError(f"edges {edges} Hz: must lie strictly between 0 and the Nyquist frequency {nyquist} Hz, "
                         "low below high")
    fs2 = 2.0 * rate
    warped = fs2 * np.tan(math.pi * corners / rate)   # rad/s: the analogue edges the bilinear map puts there
    p = _prototype_poles(order)
    if kind == "lowpass":
        poles_s, zeros_s, gain = warped[0] * p, np.zeros(0, complex), warped[0] ** order
    else:
        bw, w0 = warped[1] - warped[0], math.sqrt(warped[0] * warped[1])
        lp = p * bw / 2.0
        root = np.sqrt(lp * lp - w0 * w0)
        poles_s, zeros_s, gain = np.concatenate([lp + root, lp - root]), np.zeros(order, complex), bw ** order
    poles = (fs2 + poles_s) / (fs2 - poles_s)
    zeros = np.concatenate([(fs2 + zeros_s) / (fs2 - zeros_s), -np.ones(poles.size - zeros_s.size)])
    gain *= float(np.real(np.prod(fs2 - zeros_s) / np.prod(fs2 - poles_s)))
    return _sections(zeros.real, poles, gain)


def _sections(zeros: Array, poles: NDArray[np.complex128], gain: float) -> Array:
    """Second-order sections of the real ``zeros`` (as many as poles), the ``poles`` (conjugate
    pairs and real ones) and the ``gain``: a conjugate pair is one section, real poles two to a
    section (an odd one alone, first order); the section whose pole is nearest the unit circle
    takes its nearest zeros first, and so on; the rows run from the farthest pole to the
    nearest, the gain in the first row."""
    tiny = 1e-12
    pairs = [(q,) for q in poles if q.imag > tiny * abs(q)]          # one of each conjugate pair
    real = sorted((q.real for q in poles if abs(q.imag) <= tiny * abs(q)), key=abs, reverse=True)
    groups: list[tuple] = pairs + [tuple(real[i:i + 2]) for i in range(0, len(real), 2)]
    groups.sort(key=lambda g: max(abs(q) for q in g), reverse=True)   # the nearest the unit circle first
    free = [float(z) for z in zeros]
    rows = []
    for group in groups:
        roots = [group[0], np.conj(group[0])] if isinstance(group[0], complex) and len(group) == 1 else list(group)
        take = sorted(range(len(free)), key=lambda i: abs(free[i] - roots[0]))[:len(roots)]
        b = np.real(np.poly([free[i] for i in take]))
        a = np.real(np.poly(roots))
        free = [z for i, z in enumerate(free) if i not in take]
        rows.append(np.concatenate([np.pad(b, (0, 3 - b.size)), np.pad(a, (0, 3 - a.size))]))
    sos = np.array(rows[::-1])
    sos[0, :3] *= gain
    return sos


def sos_response(sos: Array, f: Array, rate: float) -> NDArray[np.complex128]:
    """The cascade's frequency response H at the frequencies ``f`` (Hz)."""
    z = np.exp(-2j * math.pi * np.asarray(f, dtype=float) / rate)
    h = np.ones(z.shape, dtype=complex)
    for b0, b1, b2, a0, a1, a2 in sos:
        h *= (b0 + z * (b1 + z * b2)) / (a0 + z * (a1 + z * a2))
    return h


def sos_filter(sos: Array, x: Array, state: Array) -> tuple[Array, Array]:
    """The cascade down the rows of ``x`` (n, channels) from ``state`` (sections, 2, channels;
    zeros: at rest); returns (the output rows, the state after the last row), neither input
    modified: a signal split into chunks anywhere gives the same output as one block."""
    y = np.ascontiguousarray(x, dtype=float)
    after = np.empty_like(state)
    for i, row in enumerate(sos):
        y, after[i] = biquad_filter(row[:3] / row[3], row[3:] / row[3], y, state[i])
    return y, after
