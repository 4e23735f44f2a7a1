"""Defects on the bearing's rolling surfaces, as the contact kernels see them (docs/model.md §3.5).

A defect is a row of the fault table (``SystemModel.faults``, (n_b, F, ``FAULT_COLS``); the
fault types of :mod:`rotor_rig.model.faults` write the rows): the surface it sits on (the inner
race, turning with the shaft; the outer race, fixed; a ball, turning with it), where on it, its
depth and width, and its profile — a pit the ball falls into (:func:`pit_depth`)
or the paper's velocity source on δ̇ (:func:`source_depth`). The
contact kernels call one hook, :func:`defects_at_contact`, for the drop and the slope every row
puts into the contact: they do not know which fault types exist, and a new fault type is a
module that writes rows.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

import numba as nb
import numpy as np
from numpy.typing import NDArray

if TYPE_CHECKING:
    from .contact import BearingParams

__all__ = [
    "FAULT_BALL",
    "FAULT_COLS",
    "FAULT_COS",
    "FAULT_DEPTH",
    "FAULT_PHASE",
    "FAULT_PROFILE",
    "FAULT_REACH",
    "FAULT_SIN",
    "FAULT_SOURCE_LOBE",
    "FAULT_SOURCE_RATE",
    "FAULT_SURFACE",
    "FAULT_WIDTH",
    "PROFILE_PIT",
    "PROFILE_VELOCITY_SOURCE",
    "SOURCE_RAMP",
    "SURFACE_BALL",
    "SURFACE_INNER_RACE",
    "SURFACE_OUTER_RACE",
    "defect_coordinate",
    "defect_kinematics",
    "defect_profile",
    "defects_at_contact",
    "pit_depth",
    "source_depth",
    "source_lobe_depth",
    "wrap_angle",
]

Array = NDArray[np.float64]

# surfaces and profiles (stored as floats in the table)
SURFACE_INNER_RACE, SURFACE_OUTER_RACE, SURFACE_BALL = 0, 1, 2
PROFILE_PIT, PROFILE_VELOCITY_SOURCE = 0, 1
# columns of a row: the surface; the ball it is on (SURFACE_BALL; −1 otherwise); the centre's angle θ_D
# on the surface (rad: body angle on the inner race and the ball, fixed angle on the outer race) and
# its cosine and sine; the cosine of the half-angle a contact's normal must be within to reach it
# (−2: any); depth h_d and width w_d (m; the velocity source's: its depth at the centre and its span);
# the profile; the source's fixed passing speed (m/s; 0: the ball's own) and its one-lobe step (m; 0:
# two lobes)
(FAULT_SURFACE, FAULT_BALL, FAULT_PHASE, FAULT_COS, FAULT_SIN, FAULT_REACH, FAULT_DEPTH, FAULT_WIDTH, FAULT_PROFILE,
 FAULT_SOURCE_RATE, FAULT_SOURCE_LOBE) = range(11)
FAULT_COLS = 11


# --------------------------------------------------------------------------- profiles

@nb.njit(cache=True, inline="always")
def wrap_angle(a: float) -> float:
    """Angle wrapped to [−π, π)."""
    return a - 2.0 * math.pi * math.floor((a + math.pi) / (2.0 * math.pi))


@nb.njit(cache=True, inline="always")
def pit_depth(x: float, radius: float, depth: float, width: float) -> tuple[float, float]:
    """Drop D(x) of a body of radius ``radius`` into a pit, and dD/dx (docs/model.md §3.5).

    D = min(h_d, R − √(R² − u²)), u = w_d/2 − |x| for |x| < w_d/2, else 0; x is the arc
    length from the pit centre.
    """
    half = 0.5 * width
    ax = abs(x)
    if ax >= half:
        return 0.0, 0.0
    u = half - ax
    root = math.sqrt(radius * radius - u * u)
    sag = radius - root
    if sag >= depth:
        return depth, 0.0
    slope = u / root  # dD/du
    return sag, (-slope if x > 0.0 else slope)


SOURCE_RAMP = 0.1   # rise and fall of each trapezoidal lobe, as a fraction of the lobe's length


@nb.njit(cache=True, inline="always")
def _trapezoid(u: float) -> tuple[float, float]:
    """A unit trapezoid g(u) over u ∈ [0, 1] with ramps of ``SOURCE_RAMP``, and its integral
    f(u) = ∫₀ᵘ g (f(1) = 1 − ``SOURCE_RAMP``)."""
    r = SOURCE_RAMP
    if u <= r:
        return 0.5 * u * u / r, u / r
    if u <= 1.0 - r:
        return u - 0.5 * r, 1.0
    return (1.0 - r) - 0.5 * (1.0 - u) * (1.0 - u) / r, (1.0 - u) / r


@nb.njit(cache=True, inline="always")
def source_depth(x: float, depth: float, width: float) -> tuple[float, float]:
    """Depth D(x) the paper's damage velocity source has taken out of δ at arc position x
    from the damage centre, and dD/dx (docs/model.md §3.5, paper §3.5, Fig. 5).

    The source's velocity is v_D = −(dD/dx) ẋ: two trapezoidal lobes, down over the half of
    the spall the ball meets first and up over the other, each with a rise and fall of
    ``SOURCE_RAMP`` of its length; their height makes D reach h_d at the centre, so δ is back
    where it was when the ball leaves (for any passing speed).
    """
    half = 0.5 * width
    ax = abs(x)
    if ax >= half:
        return 0.0, 0.0
    f, g = _trapezoid((half - ax) / half)        # u: 0 at the edge, 1 at the centre
    slope = depth / (half * (1.0 - SOURCE_RAMP))
    return slope * half * f, (-slope * g if x > 0.0 else slope * g)


@nb.njit(cache=True, inline="always")
def source_lobe_depth(x: float, step: float, width: float) -> tuple[float, float]:
    """The single-lobe reading of the paper's source (Fig. 5(b) as printed: v_D below zero
    all through the passage; docs/model.md §3.11, reading iii): the depth D(x) it has taken
    out of δ at arc position x, and dD/dx — one trapezoidal slope over the whole spall
    (ramps of ``SOURCE_RAMP`` of it), D rising from 0 at the edge a ball meets first (x =
    +w_d/2, the ring turning faster than the train) to ``step`` (m) at the other, where it
    stays in an integrated δ: the source removes ``step`` at every passage.
    """
    half = 0.5 * width
    if abs(x) >= half:
        return 0.0, 0.0
    f, g = _trapezoid((half - x) / width)         # u: 0 at x = +w_d/2, 1 at −w_d/2
    slope = step / (width * (1.0 - SOURCE_RAMP))
    return slope * width * f, -slope * g



# --------------------------------------------------------------------------- the contacts' hook


@nb.njit(cache=True, inline="always")
def defect_profile(faults: Array, b: int, k: int, x: float, radius: float) -> tuple[float, float]:
    """Depth D(x) (m) row ``k`` of bearing ``b`` takes out of a contact at arc position ``x``
    (m) from its centre, and dD/dx: a pit a body of radius ``radius`` falls into, or the
    velocity source's depth (two lobes of depth h_d, or one lobe taking its step)."""
    depth, width = faults[b, k, FAULT_DEPTH], faults[b, k, FAULT_WIDTH]
    if faults[b, k, FAULT_PROFILE] == PROFILE_PIT:
        return pit_depth(x, radius, depth, width)
    lobe = faults[b, k, FAULT_SOURCE_LOBE]
    if lobe > 0.0:
        return source_lobe_depth(x, lobe, width)
    return source_depth(x, depth, width)


@nb.njit(cache=True, inline="always")
def defect_kinematics(faults: Array, b: int, k: int, j: int, outer: bool, p: BearingParams, th: float, bphi: float,
                      alphad: float, om: float, bw: float) -> tuple[bool, float, float, float, float, float]:
    """How ball ``j``'s race contact (``outer``: the outer race's, else the inner's) sees row ``k``
    of bearing ``b``: whether the row is on one of the contact's two surfaces, the surface's
    radius a (m), the radius of the body that falls into it (m), the angle β of the body the
    surface turns with (rad; the inner ring at ``th``, the ball at ``bphi``, 0 for the outer
    race), the contact point's rate α̇ − β̇ over it (rad/s; ``alphad`` the contact angle's rate,
    ``om``, ``bw`` the ring's and the ball's spin), and π_c (π for a ball defect at its inner
    contact, −n; else 0) — so that the contact is at x = a wrap(α + π_c − β − θ_D) on it."""
    surface = faults[b, k, FAULT_SURFACE]
    if surface == SURFACE_BALL:
        if j != int(faults[b, k, FAULT_BALL]):
            return False, 0.0, 0.0, 0.0, 0.0, 0.0
        if outer:
            return True, p.r_b, p.r_o, bphi, alphad - bw, 0.0
        return True, p.r_b, p.r_i, bphi, alphad - bw, math.pi
    if surface == SURFACE_INNER_RACE:
        if outer:
            return False, 0.0, 0.0, 0.0, 0.0, 0.0
        return True, p.r_i, p.r_b, th, alphad - om, 0.0
    if not outer:
        return False, 0.0, 0.0, 0.0, 0.0, 0.0
    return True, p.r_o, p.r_b, 0.0, alphad, 0.0


@nb.njit(cache=True, inline="always")
def defect_coordinate(faults: Array, b: int, k: int, alpha: float, arm: float, body: float, offset: float) -> float:
    """The arc position x = a wrap(α + π_c − β − θ_D) (m) of a contact at angle ``alpha`` on row
    ``k``'s surface, from the row's centre (``arm``, ``body``, ``offset``: :func:`defect_kinematics`)."""
    return arm * wrap_angle(alpha + offset - body - faults[b, k, FAULT_PHASE])


@nb.njit(cache=True, inline="always")
def defects_at_contact(faults: Array, n_faults: int, b: int, j: int, outer: bool, p: BearingParams, nx: float,
                       ny: float, rho: float, ct: float, st: float, th: float, bphi: float, alphad: float, om: float,
                       bw: float) -> tuple[float, float, float, float, float, float, float]:
    """What the first ``n_faults`` rows of bearing ``b`` put into ball ``j``'s race contact
    (``outer``: the outer race's, else the inner's): normal n = (``nx``, ``ny``) at distance
    ``rho`` from the race's centre, the contact angle's rate ``alphad``; the inner ring at spin
    angle ``th`` (cosine, sine ``ct``, ``st``) and speed ``om``; the ball at spin ``bphi``, ``bw``.

    Returns (D, Δδ̇, g_t, −∂δ/∂θ, −∂δ/∂φ_ball, v_D, ∂v_D/∂u_t): the depth taken out of δ (m); the
    geometry's share of δ̇ (m/s); the tangential share of the normal force over ρ; the inner
    ring's and the ball's torque arms per unit N (m); the velocity source's v_D (m/s) and its
    derivative over the ball's tangential velocity (docs/model.md §3.5, §3.11). A pit's drop D(x)
    at the contact's place on it (:func:`defect_kinematics`, :func:`defect_coordinate`) enters δ̇
    with its slope times a(α̇ − β̇) and turns the normal force by dD/dx·a/ρ (docs/model.md §3.5).
    A race's row is passed over without the contact angle's atan2 where the normal is farther
    from its centre than it reaches.
    """
    D = 0.0
    dd = 0.0
    g_t = 0.0
    arm_ring = 0.0
    arm_ball = 0.0
    v_src = 0.0
    rate_t = 0.0
    alpha = 0.0
    have_alpha = False
    for k in range(n_faults):
        on, arm, radius, body, rate, offset = defect_kinematics(faults, b, k, j, outer, p, th, bphi, alphad, om, bw)
        if not on:
            continue
        surface = faults[b, k, FAULT_SURFACE]
        if surface == SURFACE_INNER_RACE:   # its centre turned by θ
            c, s = faults[b, k, FAULT_COS], faults[b, k, FAULT_SIN]
            if nx * (ct * c - st * s) + ny * (st * c + ct * s) <= faults[b, k, FAULT_REACH]:
                continue
        elif surface == SURFACE_OUTER_RACE:
            if nx * faults[b, k, FAULT_COS] + ny * faults[b, k, FAULT_SIN] <= faults[b, k, FAULT_REACH]:
                continue
        if not have_alpha:
            alpha = math.atan2(ny, nx)
            have_alpha = True
        d, slope = defect_profile(faults, b, k, defect_coordinate(faults, b, k, alpha, arm, body, offset), radius)
        D += d
        if faults[b, k, FAULT_PROFILE] == PROFILE_PIT:
            sa = slope * arm
            dd -= sa * rate
            g_t += sa / rho
            if surface == SURFACE_INNER_RACE:
                arm_ring -= sa
            elif surface == SURFACE_BALL:
                arm_ball -= sa
        else:   # the paper's flow source on δ̇ (its frame not turned: no tangential share)
            fixed = faults[b, k, FAULT_SOURCE_RATE]
            v_src += -slope * (arm * rate if fixed == 0.0 else fixed)
            rate_t += -slope * arm / rho if fixed == 0.0 else 0.0
    return D, dd, g_t, arm_ring, arm_ball, v_src, rate_t
