"""The bearing with massless balls on a kinematic cage (``bearing.ball_model: quasi_static``,
docs/model.md §3.7): one Hertz pair in series per ball, no states of its own.
"""

from __future__ import annotations

import math

import numba as nb
import numpy as np
from numpy.typing import NDArray

from .contact import CONTACT_INNER, CONTACT_OUTER, OUT_DELTA, OUT_NORMAL
from .ring import ring_deformation_at, ring_load_at, ring_radial_shapes
from .surface_defects import defect_coordinate, defect_kinematics, defect_profile
from .system_model import SystemModel
from .waviness import waviness_at

__all__ = ["quasi_static_bearing", "quasi_static_ring_jacobian"]

Array = NDArray[np.float64]



@nb.njit(cache=True, inline="always")
def quasi_static_bearing(model: SystemModel, b: int, t: float, y: Array, rx: float, ry: float, rvx: float,
                         rvy: float, th: float, om: float, damaged: bool, contacts: Array, ring_forces: Array,
                         ring_shapes: Array) -> tuple[float, float, float, float, float]:
    """Bearing ``b`` with massless balls on a kinematic cage (``bearing.ball_model: quasi_static``).

    The cage angle is tied to the shaft's, θ_c = ξ θ with the cage ratio ξ = r_i/(r_i + r_o) (rolling
    without slip, outer ring still), ball j sits at ψ_j = θ_c + 2πj/Z, and its two race
    contacts act in series along e_r(ψ_j): a massless ball is always in radial equilibrium,
    so one Hertz law with κ_s = (κ_i^−2/3 + κ_o^−2/3)^−3/2 carries the total approach

        δ_j = δ0_i + δ0_o + e·e_r(ψ_j) − u_R(ψ_j − Ωt) − D(ψ_j, θ)

    (e: inner-ring centre; u_R: outer-ring deformation; D: the pit's drop, inner race
    turning with θ or outer race fixed). The model is holonomic: the potential (2/5)κ_s δ^2.5
    depends on e, θ (also through ψ_j = ξθ + 2πj/Z) and the ring coordinates, and every
    force is −N ∂δ/∂(coordinate), so power balances exactly: the rotor pays the work of
    rolling the balls over the pit and the ring's moving load through dδ/dθ. Damping
    c_s δ̇ acts in contact only and N ≥ 0 (a massless ball cannot pull). The cage's
    rotational damper c_r(θ̇ − θ̇_c) becomes the drag −c_r (1 − ξ)² θ̇ on the rotor. Ball
    and cage inertia (≈ 1e-6 of the rotor's spin inertia) and weight are left out; so are
    the slip and friction of the dynamic model (its steady slip is ~0.1 % of rolling).

    Inner ring: centre (rx, ry), velocity (rvx, rvy), spin angle th and speed om; the outer
    ring's coordinates are ring b's in the system state ``y``. Returns the force (F_x, F_y) on
    the inner ring, the torque on the rotor, the dissipated power and the ring-drive power
    Ω N ∂u_R/∂θ; adds the ring loads to ``ring_forces[b]``; writes δ_i, N (inner) and δ_o, N
    (outer) per ball into ``contacts[b]`` (F_t = s = 0, pockets 0); ``ring_shapes``: ≥ 2 m_max
    floats of scratch.
    """
    p = model.bearings[b]
    m = model.ring_size[b]
    mc = model.race_size[b]
    ro = model.ring_offsets[b]
    ring_order, ring_coef, wav_inner, wav_outer = model.ring_order, model.ring_coef, model.wav_inner, model.wav_outer
    ball_size = model.ball_size
    faults = model.faults
    n_faults = model.fault_count[b] if damaged else 0
    ring_angle = p.ring_speed * t
    xi = p.cage_ratio
    psi_c = xi * th
    fx = 0.0
    fy = 0.0
    tq = -p.c_r * (1.0 - xi) * (1.0 - xi) * om
    diss = p.c_r * ((1.0 - xi) * om) ** 2
    p_ring = 0.0
    d0 = p.d0_i + p.d0_o
    c = math.cos(psi_c)          # e_r(ψ_j) by angle addition, ball to ball
    s = math.sin(psi_c)
    cz = math.cos(2.0 * math.pi / p.Z)
    sz = math.sin(2.0 * math.pi / p.Z)
    cr = math.cos(ring_angle)
    sr = math.sin(ring_angle)
    ct, st = (math.cos(th), math.sin(th)) if p.wavy_inner else (1.0, 0.0)
    for j in range(p.Z):
        psi = psi_c + 2.0 * math.pi * j / p.Z
        if j > 0:
            c, s = c * cz - s * sz, s * cz + c * sz
        e_n = rx * c + ry * s
        e_t = -rx * s + ry * c
        c_r = c * cr + s * sr    # cos, sin of θ_r = ψ − Ωt
        s_r = s * cr - c * sr
        uR, duR, uRd, _ = ring_deformation_at(c_r, s_r, ring_order, ring_coef, b, m, mc, y, ro, ring_shapes)
        if p.wavy_outer:   # outer race radius r_o + W(θ_r) (docs/model.md §3.10)
            W, dW = waviness_at(c_r, s_r, wav_outer, b)
            uR += W
            duR += dW
        delta = d0 + 2.0 * ball_size[b, j] + e_n - uR   # a ball larger by Δd: Δd more approach (§3.15)
        d_psi = e_t - duR            # ∂δ/∂ψ
        d_th = 0.0                   # ∂δ/∂θ at fixed ψ
        if p.wavy_inner:             # inner race radius r_i + W(ψ − θ), turning with the shaft
            W, dW = waviness_at(c * ct + s * st, s * ct - c * st, wav_inner, b)
            delta += W
            d_psi += dW
            d_th -= dW
        for k in range(n_faults):   # pits on the races (docs/model.md §3.5; no ball defect on massless balls)
            for outer in (False, True):   # the inner race's turns with the shaft, the outer race's is fixed
                on, arm, radius, body, _, offset = defect_kinematics(faults, b, k, j, outer, p, th, 0.0, 0.0, 0.0, 0.0)
                if not on:
                    continue
                D, dD = defect_profile(faults, b, k, defect_coordinate(faults, b, k, psi, arm, body, offset), radius)
                delta -= D
                d_psi -= dD * arm
                if not outer:
                    d_th += dD * arm
        dd_th = xi * d_psi + d_th   # dδ/dθ along the kinematic cage
        ddelta = rvx * c + rvy * s - uRd + dd_th * om + duR * p.ring_speed
        for k in range(4):
            for q in range(4):
                contacts[b, j, k, q] = 0.0
        N = 0.0
        if delta > 0.0:
            n_el = p.k_s * delta * math.sqrt(delta)
            N = max(n_el + p.c_s * ddelta, 0.0)
            diss += (N - n_el) * ddelta
            d_i = delta * p.qs_split     # κ_i δ_i^1.5 = κ_o δ_o^1.5 = κ_s δ^1.5
            contacts[b, j, CONTACT_INNER, OUT_DELTA] = d_i
            contacts[b, j, CONTACT_OUTER, OUT_DELTA] = delta - d_i
        else:
            contacts[b, j, CONTACT_INNER, OUT_DELTA] = 0.5 * delta
            contacts[b, j, CONTACT_OUTER, OUT_DELTA] = 0.5 * delta
        contacts[b, j, CONTACT_INNER, OUT_NORMAL] = N
        contacts[b, j, CONTACT_OUTER, OUT_NORMAL] = N
        if N > 0.0:
            fx -= N * c
            fy -= N * s
            tq -= N * dd_th
            p_ring += N * duR * p.ring_speed
            ring_load_at(ring_shapes, mc, N, 0.0, ring_forces, b)
    return fx, fy, tq, diss, p_ring


@nb.njit(cache=True)
def quasi_static_ring_jacobian(model: SystemModel, b: int, t: float, th: float, contacts: Array, Jz: Array,
                               shape: Array) -> None:
    """∂Q/∂(q, q̇) of the ring loads of :func:`quasi_static_bearing` (the ball springs and
    dampers on the ring), from that call's contact table: ``Jz`` (m, 2m) =
    −Σ_j [k_j φ_j φ_jᵀ, c_s φ_j φ_jᵀ] over the balls in contact, k_j = 1.5 κ_s δ_j^0.5,
    φ_j the radial shapes at the ball; ``contacts``: the system's table. ``shape``: m floats
    of scratch (m: ring b's coordinates)."""
    p = model.bearings[b]
    m = shape.size
    mc = model.race_size[b]
    ring_angle = p.ring_speed * t
    for i in range(m):
        for k in range(2 * m):
            Jz[i, k] = 0.0
    psi_c = p.cage_ratio * th
    for j in range(p.Z):
        if contacts[b, j, CONTACT_INNER, OUT_NORMAL] <= 0.0:
            continue
        delta = contacts[b, j, CONTACT_INNER, OUT_DELTA] / p.qs_split
        kn = 1.5 * p.k_s * math.sqrt(max(delta, 0.0))
        theta_r = psi_c + 2.0 * math.pi * j / p.Z - ring_angle
        ring_radial_shapes(math.cos(theta_r), math.sin(theta_r), model.ring_order, model.ring_coef, b, mc, shape)
        for i in range(mc):   # the housing's modes (k ≥ mc) carry no ball load
            for k in range(mc):
                ff = shape[i] * shape[k]
                Jz[i, k] -= kn * ff
                Jz[i, m + k] -= p.c_s * ff
