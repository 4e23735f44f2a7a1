"""One surface defect as the object layer holds it, and the kernels' fault table built from them."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from ...config import RigConfig
from ..contact_ellipse import ellipse_scales
from ..surface_defects import (
    FAULT_BALL,
    FAULT_COLS,
    FAULT_COS,
    FAULT_DEPTH,
    FAULT_ELLIPSE,
    FAULT_PHASE,
    FAULT_PROFILE,
    FAULT_REACH,
    FAULT_SIN,
    FAULT_SOURCE_LOBE,
    FAULT_SOURCE_RATE,
    FAULT_SURFACE,
    FAULT_TRACK_DRIFT,
    FAULT_TRACK_OFFSET,
    FAULT_WIDTH,
    PROFILE_PIT,
    PROFILE_ROUND,
    SURFACE_BALL,
    SURFACE_OUTER_RACE,
)

# the largest approach a round pit's reach allows for (m): the contact ellipse at 0.2 mm, far beyond any
# elastic contact of a rolling bearing, so that a pit is never passed over while the ellipse touches it
ROUND_PIT_REACH_APPROACH = 2e-4

__all__ = ["SurfaceDefect", "fault_table", "pit_shape"]


@dataclass(frozen=True)
class SurfaceDefect:
    """A defect on a rolling surface (SI units; a row of the fault table, docs/model.md §3.5).

    ``surface``: ``SURFACE_INNER_RACE``, ``SURFACE_OUTER_RACE`` or ``SURFACE_BALL``
    (:mod:`~rotor_rig.model.surface_defects`); ``phase``: θ_D (rad), the centre's body angle on
    the inner race or the ball, its fixed angle on the outer race; ``depth``, ``width`` (m);
    ``race_radius``: the radius of the race it is on (m; the reach test of a contact's normal);
    ``ball``: the ball it is on (0-based; ``SURFACE_BALL``); ``profile``: ``PROFILE_PIT``,
    ``PROFILE_VELOCITY_SOURCE`` or ``PROFILE_ROUND`` (a round pit of diameter ``width``);
    ``source_rate``: the source's fixed passing speed (m/s; 0: the ball's own); ``source_lobe``:
    its one-lobe step per passage (m; 0: two lobes); ``ellipse``: a round pit's contact-ellipse
    scales (A_i, B_i, A_o, B_o) in m^½ (:func:`~rotor_rig.model.contact_ellipse.ellipse_scales`);
    ``track_offset``, ``track_drift``: a round pit on a ball, its angle ψ₀ from the ball's rolling
    track (rad) and the track's drift ∂ψ/∂φ_ball (rad/rad; docs/model.md §3.5).
    """
    surface: int
    phase: float
    depth: float
    width: float
    race_radius: float
    ball: int = -1
    profile: int = PROFILE_PIT
    source_rate: float = 0.0
    source_lobe: float = 0.0
    ellipse: tuple[float, float, float, float] = (0.0, 0.0, 0.0, 0.0)
    track_offset: float = 0.0
    track_drift: float = 0.0

    def row(self) -> NDArray[np.float64]:
        """The defect's row of the fault table (columns ``FAULT_*``)."""
        r = np.zeros(FAULT_COLS)
        r[FAULT_SURFACE] = self.surface
        r[FAULT_BALL] = self.ball
        r[FAULT_PHASE] = self.phase
        r[FAULT_COS], r[FAULT_SIN] = math.cos(self.phase), math.sin(self.phase)
        # the cosine of the half-angle (with a margin) a race contact's normal must be within
        extent = 0.5 * self.width
        if self.profile == PROFILE_ROUND:   # and the contact ellipse's half-length along the race
            extent += self.ellipse[3 if self.surface == SURFACE_OUTER_RACE else 1] * math.sqrt(ROUND_PIT_REACH_APPROACH)
        half = extent / self.race_radius * 1.01 + 1e-6
        r[FAULT_REACH] = math.cos(half) if half < math.pi and self.surface != SURFACE_BALL else -2.0
        r[FAULT_DEPTH] = self.depth
        r[FAULT_WIDTH] = self.width
        r[FAULT_PROFILE] = self.profile
        r[FAULT_SOURCE_RATE] = self.source_rate
        r[FAULT_SOURCE_LOBE] = self.source_lobe
        r[FAULT_ELLIPSE:FAULT_ELLIPSE + 4] = self.ellipse
        r[FAULT_TRACK_OFFSET] = self.track_offset
        r[FAULT_TRACK_DRIFT] = self.track_drift
        return r


def pit_shape(cfg: RigConfig) -> dict[str, object]:
    """The profile (and for a round pit the contact-ellipse scales) of a pit of scenario ``cfg``
    (``damage.pit_shape``, docs/model.md §3.5): keyword arguments of :class:`SurfaceDefect`."""
    if cfg.damage.pit_shape == "round":
        return {"profile": PROFILE_ROUND, "ellipse": ellipse_scales(cfg.bearing)}
    return {"profile": PROFILE_PIT}


def fault_table(per_bearing: list[list[SurfaceDefect]]) -> tuple[NDArray[np.float64], NDArray[np.int64]]:
    """The kernels' fault table (n_b, F, FAULT_COLS) with F ≥ 1 (unused rows zero), and each
    bearing's number of rows."""
    rows = max([len(d) for d in per_bearing] + [1])
    table = np.zeros((len(per_bearing), rows, FAULT_COLS))
    for b, defects in enumerate(per_bearing):
        for k, d in enumerate(defects):
            table[b, k] = d.row()
    return table, np.array([len(d) for d in per_bearing], dtype=np.int64)
