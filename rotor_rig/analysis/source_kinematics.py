"""What the paper's velocity source leaves in each contact's δ along given ball paths
(docs/model.md §3.11, reading ii): the kinematic prediction of the integrated contacts' drift.

With v_D a function of the passing angle alone (``damage.source_speed: rated``), a ball that
crosses the source's two lobes at different passing speeds keeps ∫v_D dt ≠ 0 in its δ. Along
sampled angles φ(t) = α_ball − θ_ring − θ_D of a ball, that integral is

    Δδ(t) = ∫₀ᵗ v_D(r_i wrap(φ)) dt,   v_D(x) = −D_s′(x) ẋ_rated,

the same v_D the contact kernel puts on δ̇ (:func:`~rotor_rig.model.surface_defects.defect_profile`
of the source's row of the fault table). The contact's drift δ_state − δ_geometric is that plus the
source depth D_s(x) the geometric δ takes out where the ball is (the two agree between
passages), which is what :func:`source_drift_along` returns. φ is interpolated linearly
between samples, each interval that touches the source subdivided, so the lobes' ramps are
resolved at any sampling step short of a passage.
"""

from __future__ import annotations

import numba as nb
import numpy as np

from ..model.faults import SurfaceDefect, fault_table
from ..model.surface_defects import FAULT_SOURCE_RATE, FAULT_WIDTH, PROFILE_VELOCITY_SOURCE, defect_profile, wrap_angle

__all__ = ["source_drift_along"]

Array = np.ndarray


@nb.njit(cache=True)
def _integrate(t: Array, phi: Array, faults: Array, r_i: float, sub: int) -> Array:
    n_t, n_b = phi.shape
    out = np.zeros((n_t, n_b))
    rate = faults[0, 0, FAULT_SOURCE_RATE]
    reach = 0.5 * faults[0, 0, FAULT_WIDTH]
    for j in range(n_b):
        acc = 0.0
        start = defect_profile(faults, 0, 0, r_i * wrap_angle(phi[0, j]), 0.0)[0]
        for k in range(1, n_t):
            x0 = r_i * wrap_angle(phi[k - 1, j])
            x1 = r_i * wrap_angle(phi[k, j])
            if (abs(x0) < reach or abs(x1) < reach or x0 * x1 < 0.0) and abs(x1 - x0) < reach:
                dt = (t[k] - t[k - 1]) / sub
                total = 0.0
                for m in range(sub + 1):
                    x = r_i * wrap_angle(phi[k - 1, j] + (phi[k, j] - phi[k - 1, j]) * m / sub)
                    v = -defect_profile(faults, 0, 0, x, 0.0)[1] * rate
                    total += 0.5 * v if m == 0 or m == sub else v
                acc += total * dt
            out[k, j] = acc + defect_profile(faults, 0, 0, r_i * wrap_angle(phi[k, j]), 0.0)[0] - start
    return out


def source_drift_along(t: Array, phi: Array, source: SurfaceDefect, substeps: int = 64) -> Array:
    """The drift δ_state − δ_geometric (m) the rated-speed source leaves in each ball's inner
    contact along its path: ∫v_D dt + D_s(x(t)) − D_s(x(t[0])).

    Parameters
    ----------
    t : (n,) sample times (s), increasing; a ball moves less than half the source's span
        between two samples.
    phi : (n, Z) each ball's angle from the damage centre, α − θ − θ_D (rad), unwrapped or not.
    source : the damaged bearing's velocity source (``Bearing.faults[0]``) with ``source_rate``
        ≠ 0: the rated passing speed (m/s) the source's profile is scaled by.
    substeps : subdivisions of each sampling interval that touches the source.

    Returns
    -------
    (n, Z) the drift from t[0] (m; negative: preload taken out).
    """
    if source.profile != PROFILE_VELOCITY_SOURCE or source.source_rate == 0.0:
        raise ValueError("the kinematic drift needs damage.source_speed rated (with passing, ∫v_D dt is 0)")
    table, _ = fault_table([[source]])
    return _integrate(np.ascontiguousarray(t, dtype=float), np.ascontiguousarray(phi, dtype=float), table,
                      source.race_radius, substeps)
