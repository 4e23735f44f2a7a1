"""Condition indicators of a block of vibration samples (per channel): RMS, peak, crest
factor and kurtosis — the classic time-domain features of bearing monitoring."""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

__all__ = ["FEATURES", "block_features"]

FEATURES = ("rms", "peak", "crest_factor", "kurtosis")
"""Names, in the order of :func:`block_features`'s rows."""


def block_features(block: NDArray[np.floating]) -> NDArray[np.float64]:
    """Features of each column of ``block`` (samples × channels).

    Returns
    -------
    ndarray (4, channels)
        RMS (unit of the samples), peak |x| (same unit), crest factor peak/RMS (-) and
        kurtosis E[(x − μ)⁴]/σ⁴ (-, 3 for Gaussian noise; impacts raise it), the last two 0
        where the block is constant.

    Examples
    --------
    >>> f = block_features(np.array([[1.0], [-1.0], [1.0], [-1.0]]))
    >>> [float(v) for v in f[:, 0]]
    [1.0, 1.0, 1.0, 1.0]
    """
    x = np.asarray(block, dtype=np.float64)
    rms = np.sqrt(np.mean(x * x, axis=0))
    peak = np.max(np.abs(x), axis=0)
    d = x - x.mean(axis=0)
    var = np.mean(d * d, axis=0)
    with np.errstate(divide="ignore", invalid="ignore"):
        crest = np.where(rms > 0, peak / rms, 0.0)
        kurt = np.where(var > 0, np.mean(d**4, axis=0) / var**2, 0.0)
    return np.vstack([rms, peak, crest, kurt])
