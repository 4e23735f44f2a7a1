"""What the kernels read and write, as a few typed groups (docs/engine.md §8).

- :class:`SystemModel` — the assembled rig's constants: the rotor's parameters, each
  bearing's scalar parameters and the bearings' tables stacked by bearing (pocket angles,
  waviness profiles, the fault table), the rings' coordinate tables and order blocks, the
  state layout and the sensors' places. Built once by
  :meth:`~rotor_rig.model.assembly.RotorBearingSystem.kernel_model`.
- :class:`DriveInputs` — what may change between chunks: the spall switch and the drive.
- :class:`RhsOutputs` — the right-hand side's outputs and scratch.
- :func:`kernel_time_state` — the time and state as the kernels' one signature takes them.

Why groups of flat arrays: in numba an array held in a tuple indexed at run time, an array
view, or an array handed to a helper costs an atomic reference-count pair; a table stacked by
bearing and indexed ``[b, j]`` costs nothing (docs/engine.md §8). The bearings' own
parameters are scalars (:class:`~rotor_rig.model.contact.BearingParams`), so the tuple of
them is indexed freely.
"""

from __future__ import annotations

from typing import NamedTuple

import numba as nb
import numpy as np
from numpy.typing import NDArray

from .ring import RingBlocks
from .rotor import RotorParams

__all__ = ["HELD_CAGE_TORQUE", "HELD_CAGE_X", "HELD_CAGE_Y", "HELD_DISS", "HELD_FX", "HELD_FY", "HELD_POWER",
           "HELD_RING", "HELD_TORQUE", "DriveInputs", "RhsOutputs", "SystemModel", "kernel_time_state",
           "rhs_outputs"]

Array = NDArray[np.float64]


class SystemModel(NamedTuple):
    """The assembled rig's constants (SI units)."""
    rotor: RotorParams
    section_shapes: Array           # (n_b, n) shape rows Y(s_b) of the bearing sections
    bearings: tuple                 # BearingParams per bearing (scalars only)
    offsets: NDArray[np.int64]      # (n_b,) state offset of each bearing
    pockets: Array                  # (n_b, Z, 2) cos, sin of each pocket's angle 2πj/Z
    ball_size: Array                # (n_b, Z) each ball's radius over r_b (m): the set's diameter scatter
    wav_inner: Array                # (n_b, 2, k + 1) inner-race waviness tables (model/waviness.py), zero-padded
    wav_outer: Array                # (n_b, 2, k + 1) outer-race waviness tables
    ring_offsets: NDArray[np.int64]  # (n_b,) state offset of each ring's [q; q̇]
    contact_offsets: NDArray[np.int64]  # (n_b,) state offset of each bearing's contact states [δ_i; δ_o; e] (−1: none)
    ring_size: NDArray[np.int64]    # (n_b,) coordinates of each ring (0: rigid)
    race_size: NDArray[np.int64]    # (n_b,) of those, the leading ones that move the race (the housing's modes follow)
    ring_order: NDArray[np.int64]   # (n_b, m_max) Fourier order of each coordinate
    ring_coef: Array                # (n_b, m_max, 4) shape coefficients (rc, rs, tc, ts)
    sensor_coef: Array              # (n_b, m_max, 4) the same for the accelerometer's motion (ring or housing)
    ring_blocks: RingBlocks         # the ring matrices by order block
    sensor_angles: Array            # (n_s,) accelerometer angles, rad (ring frame)
    probe_shapes: Array             # (n_p, n) shape rows of the displacement probes
    faults: Array                   # (n_b, F, FAULT_COLS) the defects on the bearings (model/surface_defects.py)
    fault_count: NDArray[np.int64]  # (n_b,) rows of each bearing's in ``faults``


class DriveInputs(NamedTuple):
    """What may change between chunks (docs/engine.md §1): the spall switch per bearing, the
    drive — a motor torque (N m) or a prescribed spin speed profile (rad/s, s) — and the
    operating load: the static radial force at the load section (N) and the brake's torque
    (N m, docs/model.md §2.5)."""
    damaged: NDArray[np.bool_]
    prescribed: bool
    torque: float
    speed_start: float
    speed_end: float
    ramp_start: float
    ramp_time: float
    load_x: float
    load_y: float
    brake_torque: float


# columns of :attr:`RhsOutputs.held_forces`: what the balls a step advances apart exert on
# the rest over the step, per bearing (docs/engine.md §2.6) — the force on the inner ring
# (N), the torque on the rotor (N m), the force and torque on the cage, the power they
# dissipate and put in (W), then the generalized forces on the ring's coordinates
HELD_FX, HELD_FY, HELD_TORQUE, HELD_CAGE_X, HELD_CAGE_Y, HELD_CAGE_TORQUE, HELD_DISS, HELD_POWER = range(8)
HELD_RING = 8


class RhsOutputs(NamedTuple):
    """What :func:`~rotor_rig.model.assembly.assembly_rhs` writes: dy/dt, the contact table
    (n_b, Z, 4, CONTACT_COLS), per bearing F_x, F_y on the shaft, torque on the rotor and
    dissipated power (n_b, 4), the outer-ring accelerations at the sensors (n_b, n_s, 2; with
    n_s = 0 none are computed), the generalized forces on each ring's coordinates (n_b, m_max),
    and scratch — and what it reads besides the state: the balls a step advances apart
    (``held``, (n_b, Z); their contacts are skipped and their rows of dy zero) and the mean
    forces those balls exert on the rest over the step (``held_forces``, (n_b, HELD_RING +
    m_max), columns ``HELD_*``), both zero but in the impact sub-steps of docs/engine.md §2.6."""
    dy: Array
    contacts: Array
    bearing_out: Array
    sensors: Array
    ring_forces: Array
    work: Array
    held: NDArray[np.bool_]
    held_forces: Array


@nb.njit(cache=True)
def rhs_outputs(n_state: int, n_bearings: int, Z: int, n_sensors: int, n_rotor: int, m_max: int,
                contact_cols: int) -> RhsOutputs:
    """Zeroed :class:`RhsOutputs` for a system of these sizes (``n_sensors`` 0: the caller
    takes the accelerometer sample from the step instead, docs/engine.md §2.3). The scratch:
    the rotor's generalized forces and its accelerations' work (8 n), a ring's shapes at one
    contact angle (2 m_max)."""
    m = max(m_max, 1)
    return RhsOutputs(np.zeros(n_state), np.zeros((n_bearings, Z, 4, contact_cols)), np.zeros((n_bearings, 4)),
                      np.zeros((n_bearings, n_sensors, 2)), np.zeros((n_bearings, m)), np.zeros(8 * n_rotor + 2 * m),
                      np.zeros((n_bearings, Z), dtype=np.bool_), np.zeros((n_bearings, HELD_RING + m)))


def kernel_time_state(t: float, y: Array) -> tuple[float, Array]:
    """``(float(t), y)`` with ``y`` a C-contiguous float64 array (itself when it is one).

    A jitted kernel is compiled once per type signature, and the right-hand sides inline the
    whole model (minutes to compile, docs/engine.md §5): a state handed over as a column of a
    solution (``res.y[:, i]``, a strided view) or a time as an ``int`` would make numba compile
    a second and a third copy of each in the process that asks — neither in the compiled
    cache that ``rotor-rig compile`` fills nor shared between checkouts. Copying the column
    (a few hundred bytes) costs microseconds."""
    return float(t), np.ascontiguousarray(y, dtype=np.float64)
