"""The machine's own vibration at every accelerometer besides the bearing's (``background:``,
docs/model.md §7.1): what a healthy rig's accelerometer carries from the rest of the machine.

Three parts, each in m/s² RMS per channel, added to the outer ring's acceleration at the
integrator's rate (so the sensor's resonance and the anti-aliasing see them as they see the
ring), chunk-exact and deterministic:

- **shaft-speed lines** k = 1, 2, … (residual imbalance, misalignment): a vector turning with
  kθ (θ the rotor's body angle), of RMS A_k (ω/ω_ref)² — the force of a rotating mass or of a
  misaligned coupling grows with the square of the speed; channel at angle α reads its radial
  component √2 A_k (ω/ω_ref)² cos(kθ + φ_k − α), the circumferential one the sine;
- **the motor's electromagnetic line**: √2 A_e cos(2π f_e t) on every channel (f_e twice the
  supply frequency of a motor on the mains);
- **broadband structure-borne noise**: white Gaussian noise through an 8th-order Butterworth
  band-pass and, with a ``broadband_corner`` f_c, a one-pole low-pass there (−6 dB per octave
  above f_c), scaled to RMS B |ω|/ω_ref, independent per channel, drawn from
  ``simulation.noise_seed`` (a stream of its own, apart from the sensor's noise).
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray

from ..config.schema import BackgroundConfig
from .butterworth import butterworth_sos, sos_filter, sos_response
from .streams import ACC_N_PER_SENSOR, ACC_RADIAL, ACC_TANGENTIAL

__all__ = ["MachineBackground"]

Array = NDArray[np.float64]

BAND_ORDER = 8          # Butterworth order of the broadband noise's band-pass (4 poles per edge, 24 dB per octave)
RNG_STREAM = 2          # SeedSequence([noise_seed, RNG_STREAM]): the background's own random stream


class MachineBackground:
    """The background of ``config`` at the integrator's ``rate`` (Hz) on the accelerometer
    channels of ``n_bearings`` bearings at ``sensor_angles_deg`` (the engine's channel order:
    bearing, angle, radial/circumferential), seeded by ``seed``.

    Examples
    --------
    >>> from rotor_rig.config import load_config
    >>> cfg = load_config("config/dataset.yaml")   # doctest: +SKIP
    >>> bg = MachineBackground(cfg.background, 128000.0, 2, (0.0, 90.0), seed=1)   # doctest: +SKIP
    """

    def __init__(self, config: BackgroundConfig, rate: float, n_bearings: int,
                 sensor_angles_deg: tuple[float, ...], seed: int) -> None:
        self.config, self.rate, self.seed = config, float(rate), int(seed)
        angles = np.radians(np.asarray(sensor_angles_deg, dtype=float))
        self.channels = n_bearings * angles.size * ACC_N_PER_SENSOR
        self._alpha = np.zeros(self.channels)
        self._radial = np.zeros(self.channels, dtype=bool)
        for b in range(n_bearings):
            for i, a in enumerate(angles):
                base = (b * angles.size + i) * ACC_N_PER_SENSOR
                self._alpha[base + ACC_RADIAL] = self._alpha[base + ACC_TANGENTIAL] = a
                self._radial[base + ACC_RADIAL] = True
        self._w_ref = config.reference_speed_rpm * math.pi / 30.0
        self._sos = butterworth_sos(BAND_ORDER // 2, tuple(config.broadband_band), self.rate, "bandpass")
        if config.broadband_corner > 0.0:
            self._sos = np.vstack([self._sos, butterworth_sos(1, config.broadband_corner, self.rate, "lowpass")])
        self._gain = 1.0 / math.sqrt(_noise_power(self._sos, self.rate, config.broadband_band[0]))
        self.reset()

    @property
    def broadband_gain(self) -> float:
        """The white noise's scale (per unit RMS) that makes the band-passed broadband floor
        ``broadband_rms`` at the reference speed: 1/√(the filter's noise power gain)."""
        return self._gain

    def reset(self) -> None:
        """Back to the start of a run (the same noise again)."""
        self._rng = np.random.default_rng(np.random.SeedSequence([self.seed, RNG_STREAM]))
        self._zi = np.zeros((self._sos.shape[0], 2, self.channels))

    def state(self) -> tuple[dict, Array]:
        """What is carried between chunks (for a snapshot)."""
        return self._rng.bit_generator.state, self._zi.copy()

    def set_state(self, state: tuple[dict, Array]) -> None:
        rng_state, zi = state
        self._rng.bit_generator.state = rng_state
        self._zi = zi.copy()

    def signal(self, step0: int, h: float, angle: Array, speed: Array) -> Array:
        """The background (rows of steps step0, step0 + 1, …, of h s each; channels) for the
        rotor angles ``angle`` (rad) and speeds ``speed`` (rad/s) of those steps."""
        cfg = self.config
        n = angle.size
        out = np.zeros((n, self.channels))
        if n == 0:
            return out
        r = speed / self._w_ref
        for k, (amp, phase) in enumerate(zip(cfg.shaft_harmonics, cfg.shaft_harmonic_phases_deg, strict=True),
                                         start=1):
            if amp > 0.0:
                psi = (k * angle + math.radians(phase))[:, None] - self._alpha[None, :]
                wave = np.where(self._radial[None, :], np.cos(psi), np.sin(psi))
                out += (math.sqrt(2.0) * amp) * (r * r)[:, None] * wave
        if cfg.electrical_amplitude > 0.0:
            t = (step0 + np.arange(n)) * h
            out += (math.sqrt(2.0) * cfg.electrical_amplitude * np.cos(2.0 * math.pi * cfg.electrical_frequency
                                                                        * t))[:, None]
        if cfg.broadband_rms > 0.0:
            white = self._rng.standard_normal((n, self.channels))
            band, self._zi = sos_filter(self._sos, white, self._zi)
            out += (cfg.broadband_rms * self._gain) * np.abs(r)[:, None] * band
        return out


def _noise_power(sos: Array, rate: float, low: float) -> float:
    """Σ h[n]², the output variance of the filter for unit white input, as Parseval's integral
    (2/rate) ∫₀^{rate/2} |H(f)|² df over a grid geometric from low/1000 (dense where a low band
    edge is narrow) joined with a linear one to Nyquist: no buffer of the impulse response
    (which a low edge of 0.001 Hz would make 10¹¹ samples long)."""
    nyquist = 0.5 * rate
    f = np.unique(np.concatenate(([0.0], np.geomspace(min(low, nyquist) * 1e-3, nyquist, 40001),
                                  np.linspace(0.0, nyquist, 8193))))
    resp = sos_response(sos, f, rate)
    return float(2.0 / rate * np.trapezoid(np.abs(resp) ** 2, f))
