"""The streams' named steps (docs/engine.md §4): what a row of
:data:`~rotor_rig.engine.streams.STREAMS` does to its samples besides the anti-aliasing, by
name — ``before`` its decimation, on its raw record's rows at the integrator's rate (the
machine's background, the mounted sensor's resonance), or ``after`` it, on its output samples
(the sensor's noise floor, the tachometer's pulses).

:data:`STEPS` maps each name to a factory that builds the step from the config; a factory
returns None where the config leaves the step out (no background, an ideal sensor, no noise).
A step is carried between chunks (``state``/``set_state`` for the engine's snapshots: feeding
the samples in any chunking gives bit-identical output) and started again at a reset, on the
stream's raw row at the state the engine starts from. Adding a step is one class here and one
entry in :data:`STEPS`.
"""

from __future__ import annotations

import copy
import math
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any, Protocol

import numpy as np
from numpy.typing import NDArray

from ..config import RigConfig
from .background import MachineBackground
from .recording import StepRecords
from .sensors import SensorResonance, tachometer_pulses
from .streams import SPEED_ANGLE, SPEED_SPEED

__all__ = ["STEPS", "Background", "ChunkRecords", "Resonance", "SensorNoise", "StreamStep", "TachometerPulses"]

Array = NDArray[np.float64]


@dataclass(frozen=True)
class ChunkRecords:
    """What a step may read besides its stream's samples: the chunk's raw records
    (``records``), the integrator step of their first row (``step0``) and the step ``h`` (s)."""
    records: StepRecords
    step0: int
    h: float


class StreamStep(Protocol):
    """A step on a stream's samples (rows, channels)."""

    def reset(self, first: Array) -> None:
        """Start again; ``first``: the stream's raw row at the state the engine starts from."""

    def state(self) -> Any:
        """What is carried between chunks (for a snapshot)."""

    def set_state(self, state: Any) -> None:
        """Back to a :meth:`state`."""

    def apply(self, x: Array, chunk: ChunkRecords) -> Array:
        """The samples ``x`` of one chunk after the step (``x`` itself is not modified)."""


class Background:
    """The machine's own vibration (:class:`~rotor_rig.engine.background.MachineBackground`)
    added to the accelerometer's rows, for the rotor angle and speed of the chunk's speed record."""

    def __init__(self, background: MachineBackground) -> None:
        self.background = background

    def reset(self, first: Array) -> None:
        self.background.reset()

    def state(self) -> tuple[dict, Array]:
        return self.background.state()

    def set_state(self, state: tuple[dict, Array]) -> None:
        self.background.set_state(state)

    def apply(self, x: Array, chunk: ChunkRecords) -> Array:
        speed = chunk.records.speed
        return x + self.background.signal(chunk.step0, chunk.h, speed[:, SPEED_ANGLE], speed[:, SPEED_SPEED])


class Resonance:
    """The mounted sensor's resonance (:class:`~rotor_rig.engine.sensors.SensorResonance`), at
    rest on the first row at a reset."""

    def __init__(self, resonance: SensorResonance) -> None:
        self.resonance = resonance

    def reset(self, first: Array) -> None:
        self.resonance.reset(first)

    def state(self) -> Array:
        return self.resonance.state()

    def set_state(self, state: Array) -> None:
        self.resonance.set_state(state)

    def apply(self, x: Array, chunk: ChunkRecords) -> Array:
        return self.resonance.apply(x)


class SensorNoise:
    """The sensor's own noise floor: white Gaussian noise of ``rms`` per channel at the rate of
    the samples it is added to, from a generator seeded by ``seed``, drawn sample by sample in
    order (so chunking changes nothing)."""

    def __init__(self, rms: float, seed: int) -> None:
        self.rms, self.seed = float(rms), int(seed)
        self.reset(np.zeros(0))

    def reset(self, first: Array) -> None:
        self._rng = np.random.default_rng(self.seed)

    def state(self) -> dict:
        return copy.deepcopy(self._rng.bit_generator.state)

    def set_state(self, state: dict) -> None:
        self._rng.bit_generator.state = copy.deepcopy(state)

    def apply(self, x: Array, chunk: ChunkRecords) -> Array:
        return x + self.rms * self._rng.standard_normal(x.shape)


class TachometerPulses:
    """The key-phasor's output for rotor angles (rad):
    :func:`~rotor_rig.engine.sensors.tachometer_pulses` of ``pulse_width`` (rad); no state."""

    def __init__(self, pulse_width: float) -> None:
        self.pulse_width = float(pulse_width)

    def reset(self, first: Array) -> None:
        pass

    def state(self) -> None:
        return None

    def set_state(self, state: None) -> None:
        pass

    def apply(self, x: Array, chunk: ChunkRecords) -> Array:
        return tachometer_pulses(x, self.pulse_width)


def _background(cfg: RigConfig, rate: float, channels: int) -> Background | None:
    sim = cfg.simulation
    if not cfg.background.enabled:
        return None
    return Background(MachineBackground(cfg.background, rate, len(cfg.rotor.bearing_positions),
                                        sim.sensor_angles_deg, sim.noise_seed))


def _resonance(cfg: RigConfig, rate: float, channels: int) -> Resonance | None:
    sim = cfg.simulation
    if sim.accelerometer_resonance <= 0.0:   # an ideal sensor
        return None
    return Resonance(SensorResonance(rate, sim.accelerometer_resonance, sim.accelerometer_resonance_damping,
                                     channels))


def _sensor_noise(cfg: RigConfig, rate: float, channels: int) -> SensorNoise | None:
    sim = cfg.simulation
    return SensorNoise(sim.accelerometer_noise, sim.noise_seed) if sim.accelerometer_noise > 0 else None


def _tachometer_pulses(cfg: RigConfig, rate: float, channels: int) -> TachometerPulses:
    return TachometerPulses(math.radians(cfg.simulation.tachometer_pulse_deg))


STEPS: dict[str, Callable[[RigConfig, float, int], StreamStep | None]] = {
    "background": _background,                # docs/model.md §7.1
    "resonance": _resonance,                  # simulation.accelerometer_resonance, docs/engine.md §4
    "sensor_noise": _sensor_noise,            # simulation.accelerometer_noise
    "tachometer_pulses": _tachometer_pulses,  # simulation.tachometer_pulse_deg
}
"""Each step's factory by name: ``(config, the rate the step runs at in Hz, the stream's
channels)`` → the step, or None where the config leaves it out."""
