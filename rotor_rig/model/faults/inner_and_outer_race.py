"""Combined damage of both rings (docs/model.md §3.5): a spall on the inner race and one on the
outer race of the same bearing, of the same size — the "inner and outer ring" damage class of
condition-monitoring data sets with real, multiple defects. ``damage.phase_deg`` places each as
its own fault type does: the inner spall at that body angle on the inner ring, the outer one
that far from the load-zone centre."""

from __future__ import annotations

from ...config import RigConfig
from . import inner_race, outer_race
from .surface_defect import SurfaceDefect

__all__ = ["ANGLE_REFERENCE", "CODE", "NAME", "defects"]

NAME = "inner_and_outer_race"
CODE = "IROR"                                                  # in data-set file names (docs/datasets.md)
ANGLE_REFERENCE = "inner: body angle on the inner ring; outer: from the load-zone centre"


def defects(cfg: RigConfig, index: int) -> list[SurfaceDefect]:
    """The two pits of ``cfg.damage`` on bearing ``index`` (the pit geometry: the paper's velocity
    source is an inner-race formulation alone, refused by the config)."""
    return inner_race.defects(cfg, index) + outer_race.defects(cfg, index)
