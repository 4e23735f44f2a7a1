"""The fault types, registered (docs/model.md §3.5): one module per defect site.

A fault type turns its part of a scenario into :class:`SurfaceDefect` rows of the kernels' fault
table (:mod:`rotor_rig.model.surface_defects`); the contact kernels read the rows through one
hook and never learn which type wrote them. A fault type is a module with ``NAME`` (its
``damage.location``), ``CODE`` (its tag in data-set file names), ``ANGLE_REFERENCE`` (what
``damage.phase_deg`` counts from, a data-set label) and ``defects(cfg, index)``; a single site
also has ``over_rolling_per_revolution(cfg)`` (the load cycles per shaft turn that a growing
defect counts, docs/model.md §3.14); adding one is
that module and its line in :data:`FAULT_TYPES` (the sweep's ``fault`` axis and the export's labels
read the registry).
"""

from __future__ import annotations

from types import ModuleType

from ...config import RigConfig
from . import ball, inner_and_outer_race, inner_race, outer_race
from .surface_defect import SurfaceDefect, fault_table

__all__ = ["FAULT_TYPES", "SurfaceDefect", "defects_of", "fault_table"]

FAULT_TYPES: dict[str, ModuleType] = {m.NAME: m for m in (inner_race, outer_race, ball, inner_and_outer_race)}
"""The fault types by their ``damage.location`` name."""


def defects_of(cfg: RigConfig, index: int) -> list[SurfaceDefect]:
    """The surface defects of bearing ``index`` (0-based) in scenario ``cfg`` (whether switched
    on or not: ``damage.enabled`` is the run-time switch); none on a bearing without the damage."""
    if cfg.damage.bearing_index != index:
        return []
    return FAULT_TYPES[cfg.damage.location].defects(cfg, index)
