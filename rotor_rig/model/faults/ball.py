"""The ball defect (docs/model.md §3.5): a pit on ball 1, turning with it, that meets the inner
race at −n and the outer race at +n."""

from __future__ import annotations

import math

from ...config import RigConfig
from ..surface_defects import SURFACE_BALL
from .surface_defect import SurfaceDefect, pit_shape

__all__ = ["ANGLE_REFERENCE", "CODE", "DEFECTIVE_BALL", "NAME", "defects", "over_rolling_per_revolution"]

NAME = "ball"
CODE = "B"                                       # in data-set file names (docs/datasets.md)
ANGLE_REFERENCE = "body angle on the ball"         # what damage.phase_deg counts from
DEFECTIVE_BALL = 0   # the defect is on ball 1 (0-based index)


def over_rolling_per_revolution(cfg: RigConfig) -> float:
    """Contacts of a point of the ball with either race per shaft turn, 2 (1 − ξ) r_i / r_b (twice
    BSF per shaft hertz: it meets the inner race and the outer race once each per turn of the ball
    relative to the cage): the load cycles a growing defect counts (docs/model.md §3.14)."""
    b = cfg.bearing
    return 2.0 * (1.0 - b.cage_ratio) * b.inner_race_radius / b.ball_radius


def defects(cfg: RigConfig, index: int) -> list[SurfaceDefect]:
    """The defect of ``cfg.damage`` on ball 1 of bearing ``index``, at body angle ``damage.phase_deg``;
    a round pit ``damage.track_offset_deg`` from the ball's rolling track, which drifts over the
    ball by ``damage.track_drift`` per radian of its spin (docs/model.md §3.5)."""
    dmg = cfg.damage
    return [SurfaceDefect(SURFACE_BALL, math.radians(dmg.phase_deg), dmg.depth, dmg.width, cfg.bearing.ball_radius,
                          ball=DEFECTIVE_BALL, track_offset=math.radians(dmg.track_offset_deg),
                          track_drift=dmg.track_drift, **pit_shape(cfg))]
