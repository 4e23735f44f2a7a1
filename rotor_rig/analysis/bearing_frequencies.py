"""Kinematic defect frequencies of a ball bearing, per shaft hertz (docs/datasets.md §3).

Deep-groove bearing, contact angle 0, outer ring still, rolling without slip, with pitch
diameter D = (d_i + d_o)/2 and ball diameter d:

    FTF  = ½ (1 − d/D)                   cage (fundamental train)
    BPFO = Z/2 (1 − d/D)                 a ball passing a point of the outer race
    BPFI = Z/2 (1 + d/D)                 a ball passing a point of the inner race
    BSF  = D/(2d) (1 − (d/D)²)           a point of a ball, once per ball turn (it meets a race
                                         every half turn: a ball defect strikes at 2·BSF)

FTF equals the model's cage ratio ξ = r_i/(r_i + r_o).
"""

from __future__ import annotations

from ..config import BearingConfig

__all__ = ["defect_orders", "waviness_orders"]


def defect_orders(bearing: BearingConfig) -> dict[str, float]:
    """FTF, BPFO, BPFI, BSF of ``bearing`` as multiples of the shaft frequency.

    Examples
    --------
    >>> from rotor_rig.config import load_config, default_config_path
    >>> f = defect_orders(load_config(default_config_path()).bearing)
    >>> round(f["BPFO"], 4), round(f["BPFI"], 4), round(f["FTF"], 4), round(f["BSF"], 4)
    (3.0588, 4.9412, 0.3824, 2.0073)
    """
    D, d, Z = bearing.pitch_diameter, bearing.ball_diameter, bearing.ball_count
    r = d / D
    return {"FTF": 0.5 * (1 - r), "BPFO": 0.5 * Z * (1 - r), "BPFI": 0.5 * Z * (1 + r),
            "BSF": D / (2 * d) * (1 - r * r)}


def waviness_orders(bearing: BearingConfig, ring_orders: tuple[int, ...]) -> list[float]:
    """Lines (multiples of the shaft frequency) the inner race's waviness puts on an outer-ring
    accelerometer (docs/model.md §3.10): order q's load pattern, turning at 1 − ξ relative to
    the cage, reaches the ring's order-n deformation where q + n or q − n is a multiple kZ of the
    ball count, at |q − kZ ξ| per shaft hertz (k ≠ 0; k = 0 is the shaft harmonic q)."""
    xi = defect_orders(bearing)["FTF"]
    Z = bearing.ball_count
    lines = set()
    for q in bearing.waviness.inner.orders:
        for n in ring_orders:
            for m in (q + n, q - n):
                if m != 0 and m % Z == 0:
                    lines.add(round(abs(q - m * xi), 9))
    return sorted(lines)
