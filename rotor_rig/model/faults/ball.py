"""The ball defect (docs/model.md §3.5): a pit on ball 1, turning with it, that meets the inner
race at −n and the outer race at +n."""

from __future__ import annotations

import math

from ...config import RigConfig
from ..surface_defects import SURFACE_BALL
from .surface_defect import SurfaceDefect

__all__ = ["ANGLE_REFERENCE", "CODE", "DEFECTIVE_BALL", "NAME", "defects"]

NAME = "ball"
CODE = "B"                                       # in data-set file names (docs/datasets.md)
ANGLE_REFERENCE = "body angle on the ball"         # what damage.phase_deg counts from
DEFECTIVE_BALL = 0   # the defect is on ball 1 (0-based index)


def defects(cfg: RigConfig, index: int) -> list[SurfaceDefect]:
    """The defect of ``cfg.damage`` on ball 1 of bearing ``index``, at body angle ``damage.phase_deg``."""
    dmg = cfg.damage
    return [SurfaceDefect(SURFACE_BALL, math.radians(dmg.phase_deg), dmg.depth, dmg.width, cfg.bearing.ball_radius,
                          ball=DEFECTIVE_BALL)]
