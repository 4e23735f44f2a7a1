"""Anti-aliased sensor decimation (streaming, chunk-exact).

The integrator runs at f_in = accelerometer_rate × oversampling. Each output stream is a
linear-phase FIR low-pass followed by decimation by an integer factor k. For the
accelerometer and displacement streams a Kaiser design: passband to 0.4 f_out, stopband
(−80 dB) from the output Nyquist 0.5 f_out, so nothing above it (the 50 kHz breathing mode,
the ring's extensional roots) folds into the band. For the speed/angle stream, which a
controller reads, a triangle over ± one output period (encoder-like interval averaging,
one sample of delay instead of the sharp filter's tens of milliseconds). The filter
history is carried between chunks, so feeding the samples in any chunking gives
bit-identical output; the group delay is compensated in the time stamps (the output
sample i is the signal at t = i/f_out).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numba as nb
import numpy as np
from numpy.typing import NDArray
from scipy.signal import firwin, kaiserord, lfilter

__all__ = ["Decimator", "SampleBlock", "SensorResonance", "tachometer_pulses"]

Array = NDArray[np.float64]


@dataclass(frozen=True)
class SampleBlock:
    """``data`` (samples, channels) at ``rate`` Hz; row i is the signal at t0 + i/rate."""
    t0: float
    rate: float
    names: tuple[str, ...]
    units: tuple[str, ...]
    data: Array
    first_index: int   # running sample index of row 0 (gaps are detectable)


@nb.njit(cache=True)
def _fir_rows(x: Array, rows: NDArray[np.int64], taps: Array, out: Array) -> None:
    """out[w] = Σ_l taps[l] · x[rows[w] − l] (the FIR evaluated at the output rows only)."""
    for w in range(rows.size):
        r = rows[w]
        for lag in range(taps.size):
            t = taps[lag]
            xr = x[r - lag]
            for c in range(out.shape[1]):
                out[w, c] += t * xr[c]


class Decimator:
    """Low-pass + decimate by ``factor`` for ``channels`` signals sampled at ``rate_in``."""

    def __init__(self, rate_in: float, factor: int, channels: int, attenuation_db: float = 80.0,
                 window: str = "kaiser") -> None:
        self.rate_in, self.factor, self.channels = float(rate_in), int(factor), int(channels)
        self.rate_out = self.rate_in / self.factor
        if factor == 1:
            self.taps = np.ones(1)
        elif window == "bartlett":
            # triangle over ± one output period: the average of two consecutive interval means
            # (what an encoder's pulse count gives), sinc² alias suppression, one sample of delay
            taps = np.bartlett(2 * factor + 1)
            self.taps = taps / taps.sum()
        else:
            width = 0.1 * self.rate_out / (0.5 * self.rate_in)   # transition 0.4 → 0.5 of f_out
            numtaps, beta = kaiserord(attenuation_db, width)
            half = math.ceil((numtaps - 1) / (2 * factor))       # delay a whole number of output samples
            numtaps = 2 * half * factor + 1
            self.taps = firwin(numtaps, 0.45 * self.rate_out, window=("kaiser", beta), fs=self.rate_in)
        self.delay_out = (self.taps.size - 1) // (2 * self.factor)   # group delay in output samples
        self.reset()

    def reset(self, first: Array | None = None) -> None:
        """Start a new stream; the history is filled with ``first`` (or zeros)."""
        fill = np.zeros(self.channels) if first is None else np.asarray(first, dtype=float)
        self._hist = np.tile(fill, (self.taps.size - 1, 1))
        self._count = 0          # input samples consumed
        self._next_out = -self.delay_out  # index of the next output sample

    def state(self) -> tuple[Array, int, int]:
        return self._hist.copy(), self._count, self._next_out

    def set_state(self, state: tuple[Array, int, int]) -> None:
        self._hist, self._count, self._next_out = state[0].copy(), state[1], state[2]

    def push(self, x: Array) -> tuple[int, Array]:
        """Feed input rows ``x`` (n, channels); returns (index of the first output row, rows).
        Output row j of the stream is the filtered signal at input sample j·factor."""
        x = np.asarray(x, dtype=float).reshape(-1, self.channels)
        full = np.vstack([self._hist, x])
        L = self.taps.size
        # input sample (global) g sits at full row g − count + L − 1; an output is produced
        # when the newest sample g ≡ 0 (mod factor), covering g − L + 1 … g
        g0 = self._count
        first_g = g0 + (-g0) % self.factor
        gs = np.arange(first_g, g0 + x.shape[0], self.factor)
        rows = gs - g0 + L - 1
        out = np.zeros((gs.size, self.channels))
        _fir_rows(full, rows, self.taps, out)
        self._hist = full[full.shape[0] - (L - 1):]
        self._count += x.shape[0]
        first_out = self._next_out
        self._next_out += gs.size
        if first_out < 0:   # drop the start-up rows that stand for t < 0
            drop = min(-first_out, out.shape[0])
            out = out[drop:]
            first_out += drop
        if out.shape[0] == 0:
            first_out = max(self._next_out, 0)
        return first_out, out


class SensorResonance:
    """A mounted accelerometer's own dynamics: the base-excited second-order response
    H(s) = ω_n² / (s² + 2ζω_n s + ω_n²) (unit gain at DC, 1/(2ζ) at f_n), applied to every
    channel at the integrator's rate before the anti-aliasing (docs/engine.md §4).

    Discretised by the bilinear transform prewarped at f_n (the peak sits exactly at f_n);
    the filter state is carried between chunks (chunk-exact), ``state``/``set_state`` for the
    engine's snapshots. ``frequency`` 0 is the ideal sensor (identity).
    """

    def __init__(self, rate: float, frequency: float, damping: float, channels: int) -> None:
        self.frequency, self.damping, self.channels = float(frequency), float(damping), int(channels)
        if self.frequency > 0.0:
            w = 2.0 * math.pi * self.frequency
            k = w / math.tan(w / (2.0 * rate))
            zw = 2 * damping * w * k
            a = np.array([k * k + zw + w * w, 2 * (w * w - k * k), k * k - zw + w * w])
            self.b = w * w * np.array([1.0, 2.0, 1.0]) / a[0]
            self.a = a / a[0]
        self.reset()

    def reset(self, first: Array | None = None) -> None:
        """At rest on ``first`` (the sensor's steady output for a constant input)."""
        self._z = np.zeros((2, self.channels))
        if self.frequency > 0.0 and first is not None:
            # the steady state of the transposed direct form for a constant input x (unit DC gain)
            x = np.asarray(first, dtype=float)
            self._z[1] = (self.b[2] - self.a[2]) * x
            self._z[0] = (self.b[1] - self.a[1]) * x + self._z[1]

    def state(self) -> Array:
        return self._z.copy()

    def set_state(self, z: Array) -> None:
        self._z = z.copy()

    def apply(self, x: Array) -> Array:
        """The sensed signal of input rows ``x`` (n, channels)."""
        if self.frequency <= 0.0 or x.shape[0] == 0:
            return x
        y, self._z = lfilter(self.b, self.a, x, axis=0, zi=self._z)
        return y


def tachometer_pulses(angle: Array, pulse_width: float, high: float = 5.0) -> Array:
    """A once-per-revolution tachometer's output (V) for rotor angles ``angle`` (rad): ``high``
    while the key mark (body angle 0) is under the pick-up, i.e. θ mod 2π < ``pulse_width`` (rad),
    else 0 — an optical or magnetic key-phasor as a data-acquisition card samples it."""
    return np.where(np.mod(angle, 2.0 * math.pi) < pulse_width, high, 0.0)
