"""Defects on the bearing's rolling surfaces, as the contact kernels see them (docs/model.md §3.5).

A defect is a row of the fault table (``SystemModel.faults``, (n_b, F, ``FAULT_COLS``); the
fault types of :mod:`rotor_rig.model.faults` write the rows): the surface it sits on (the inner
race, turning with the shaft; the outer race, fixed; a ball, turning with it), where on it, its
depth and width, and its profile — a pit across the track the ball falls into (:func:`pit_depth`),
the paper's velocity source on δ̇ (:func:`source_depth`), or a round pit inside the contact
ellipse that takes away the Hertz pressure it covers (:func:`round_pit_share`). The contact
kernels call two hooks, :func:`defects_at_contact` for the drop and the slope the first two put
into the contact and :func:`round_pits_at_contact` for the share of its load the round pits take:
they do not know which fault types exist, and a new fault type is a module that writes rows.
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
    "FAULT_ELLIPSE",
    "FAULT_PHASE",
    "FAULT_PROFILE",
    "FAULT_REACH",
    "FAULT_SIN",
    "FAULT_SOURCE_LOBE",
    "FAULT_SOURCE_RATE",
    "FAULT_SURFACE",
    "FAULT_TRACK_DRIFT",
    "FAULT_TRACK_OFFSET",
    "FAULT_WIDTH",
    "PROFILE_PIT",
    "PROFILE_ROUND",
    "PROFILE_VELOCITY_SOURCE",
    "SOURCE_RAMP",
    "SURFACE_BALL",
    "SURFACE_INNER_RACE",
    "SURFACE_OUTER_RACE",
    "defect_coordinate",
    "defect_kinematics",
    "defect_profile",
    "defects_at_contact",
    "has_round_pits",
    "pit_depth",
    "round_pit_share",
    "round_pits_at_contact",
    "source_depth",
    "source_lobe_depth",
    "within_reach",
    "wrap_angle",
]

Array = NDArray[np.float64]

# surfaces and profiles (stored as floats in the table)
SURFACE_INNER_RACE, SURFACE_OUTER_RACE, SURFACE_BALL = 0, 1, 2
PROFILE_PIT, PROFILE_VELOCITY_SOURCE, PROFILE_ROUND = 0, 1, 2
# columns of a row: the surface; the ball it is on (SURFACE_BALL; −1 otherwise); the centre's angle θ_D
# on the surface (rad: body angle on the inner race and the ball, fixed angle on the outer race) and
# its cosine and sine; the cosine of the half-angle a contact's normal must be within to reach it
# (−2: any); depth h_d and width w_d (m; the velocity source's: its depth at the centre and its span);
# the profile; the source's fixed passing speed (m/s; 0: the ball's own) and its one-lobe step (m; 0:
# two lobes); a round pit's (its diameter the width) four contact-ellipse scales A_i, B_i, A_o, B_o (m^½): the
# semi-axes across and along the rolling direction of the inner and the outer race contact are A √δ and
# B √δ (docs/model.md §3.5; zero for the other profiles); a round pit on a ball: its angle ψ₀ (rad) from the
# ball's rolling track at the ball's spin angle 0 and the track's drift over it, ∂ψ/∂φ_ball (rad/rad), so that
# the pit sits r_b sin(ψ₀ + ε φ_ball) across the track (docs/model.md §3.5; zero: on the track)
(FAULT_SURFACE, FAULT_BALL, FAULT_PHASE, FAULT_COS, FAULT_SIN, FAULT_REACH, FAULT_DEPTH, FAULT_WIDTH, FAULT_PROFILE,
 FAULT_SOURCE_RATE, FAULT_SOURCE_LOBE, FAULT_ELLIPSE) = range(12)
FAULT_TRACK_OFFSET, FAULT_TRACK_DRIFT = FAULT_ELLIPSE + 4, FAULT_ELLIPSE + 5
FAULT_COLS = 18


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



# Gauss–Legendre nodes and weights on [−1, 1] (8 points) for the round pit's share
_GL_X = (-0.9602898564975363, -0.7966664774136267, -0.5255324099163290, -0.1834346424956498,
         0.1834346424956498, 0.5255324099163290, 0.7966664774136267, 0.9602898564975363)
_GL_W = (0.1012285362903763, 0.2223810344533745, 0.3137066458778873, 0.3626837833783620,
         0.3626837833783620, 0.3137066458778873, 0.2223810344533745, 0.1012285362903763)


@nb.njit(cache=True, inline="always")
def _pressure_chord(eta: float, c: float, c2: float) -> float:
    """∫₀^η √(c² − s²) ds times 2: η√(c² − η²) + c² asin(η/c), for |η| ≤ c."""
    return eta * math.sqrt(max(c2 - eta * eta, 0.0)) + c2 * math.asin(max(-1.0, min(1.0, eta / c)))


@nb.njit(cache=True)
def round_pit_share(x: float, y: float, radius: float, a: float, b: float) -> float:
    """The share of a Hertz contact's load that a round pit takes away (docs/model.md §3.5): the
    integral of the Hertz pressure p₀√(1 − X²/b² − Y²/a²) over a disc of radius ``radius`` (m)
    centred ``x`` (m) from the ellipse's centre along the rolling direction and ``y`` (m) across
    it, over the load (2/3)πab p₀. ``a``, ``b``: the ellipse's semi-axes across and along the
    rolling direction (m).

    In the ellipse's units (ξ = X/b, η = Y/a) the pressure over a chord of the disc at ξ, from
    η₁ to η₂ (the chord's ends clipped to ±c, c² = 1 − ξ²), integrates in closed form,
    ½[F(η₂) − F(η₁)] with F(η) = η√(c² − η²) + c² asin(η/c); the chords are summed by 8-point
    Gauss–Legendre in θ with ξ = mid + half·sin θ, which takes the square-root ends of both the
    disc and the ellipse smoothly. 1 for a disc over the whole ellipse, 3r²/(2ab) for a small one
    at its centre, 0 for one beside it across the track (|y| ≥ a + r).
    """
    if a <= 0.0 or b <= 0.0:
        return 0.0
    xc = x / b
    yc = y / a
    rx = radius / b
    ry = radius / a
    if abs(yc) >= 1.0 + ry:
        return 0.0
    lo = max(-1.0, xc - rx)
    hi = min(1.0, xc + rx)
    if hi <= lo:
        return 0.0
    mid = 0.5 * (lo + hi)
    half = 0.5 * (hi - lo)
    total = 0.0
    for i in range(8):
        th = 0.5 * math.pi * _GL_X[i]
        xi = mid + half * math.sin(th)
        c2 = 1.0 - xi * xi
        t = (xi - xc) / rx
        h2 = 1.0 - t * t
        if c2 <= 0.0 or h2 <= 0.0:
            continue
        u = ry * math.sqrt(h2)
        c = math.sqrt(c2)
        e1 = max(-c, yc - u)
        e2 = min(c, yc + u)
        if e2 <= e1:
            continue
        g = 0.5 * (_pressure_chord(e2, c, c2) - _pressure_chord(e1, c, c2))
        total += _GL_W[i] * math.cos(th) * g
    return 1.5 / math.pi * total * half * 0.5 * math.pi


# --------------------------------------------------------------------------- the contacts' hook


@nb.njit(cache=True, inline="always")
def defect_profile(faults: Array, b: int, k: int, x: float, radius: float) -> tuple[float, float]:
    """Depth D(x) (m) row ``k`` of bearing ``b`` takes out of a contact at arc position ``x``
    (m) from its centre, and dD/dx: a pit a body of radius ``radius`` falls into, or the
    velocity source's depth (two lobes of depth h_d, or one lobe taking its step); none for a
    round pit (:func:`round_pits_at_contact`)."""
    depth, width = faults[b, k, FAULT_DEPTH], faults[b, k, FAULT_WIDTH]
    profile = faults[b, k, FAULT_PROFILE]
    if profile == PROFILE_PIT:
        return pit_depth(x, radius, depth, width)
    if profile == PROFILE_ROUND:   # no drop: the ball rides the rim (round_pits_at_contact)
        return 0.0, 0.0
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
def within_reach(faults: Array, b: int, k: int, surface: float, nx: float, ny: float, ct: float, st: float) -> bool:
    """Whether a race contact of normal n = (``nx``, ``ny``) is within row ``k``'s reach: its
    normal within the row's half-angle of the centre (an inner-race row's centre turned by the
    ring's θ, cosine and sine ``ct``, ``st``), so that the contact angle's atan2 is spent only
    there; a ball's row always is."""
    if surface == SURFACE_INNER_RACE:
        c, s = faults[b, k, FAULT_COS], faults[b, k, FAULT_SIN]
        return nx * (ct * c - st * s) + ny * (st * c + ct * s) > faults[b, k, FAULT_REACH]
    if surface == SURFACE_OUTER_RACE:
        return nx * faults[b, k, FAULT_COS] + ny * faults[b, k, FAULT_SIN] > faults[b, k, FAULT_REACH]
    return True


@nb.njit(cache=True, inline="always")
def has_round_pits(faults: Array, n_faults: int, b: int) -> bool:
    """Whether any of the first ``n_faults`` rows of bearing ``b`` is a round pit: the contacts
    call :func:`round_pits_at_contact` (not inlined) only then."""
    for k in range(n_faults):
        if faults[b, k, FAULT_PROFILE] == PROFILE_ROUND:
            return True
    return False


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
    from its centre than it reaches. Round pits are :func:`round_pits_at_contact`'s.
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
        if faults[b, k, FAULT_PROFILE] == PROFILE_ROUND:
            continue
        on, arm, radius, body, rate, offset = defect_kinematics(faults, b, k, j, outer, p, th, bphi, alphad, om, bw)
        if not on:
            continue
        surface = faults[b, k, FAULT_SURFACE]
        if not within_reach(faults, b, k, surface, nx, ny, ct, st):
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


@nb.njit(cache=True)  # not inlined: it runs only near a round pit, and inlined it slows the kernels' compile
def round_pits_at_contact(faults: Array, n_faults: int, b: int, j: int, outer: bool, p: BearingParams, nx: float,
                          ny: float, ct: float, st: float, th: float, bphi: float,
                          delta: float) -> tuple[float, float, float, float, float]:
    """What the round pits among the first ``n_faults`` rows of bearing ``b`` take from ball
    ``j``'s race contact (``outer``: the outer race's, else the inner's) at approach ``delta``
    (m; normal n = (``nx``, ``ny``), the inner ring at ``th`` with cosine, sine ``ct``, ``st``,
    the ball at spin angle ``bphi``), docs/model.md §3.5.

    A round pit (an EDM hole) narrower than the contact ellipse's long axis does not let the
    ball fall: the ball rides its rim on either side, and the pit takes away the Hertz pressure
    over it, a share f of the load (:func:`round_pit_share`; the ellipse's semi-axes A√δ, B√δ
    grow with the approach). The contact's elastic energy is V = (2/5) κ δ^2.5 (1 − f(x, δ)),
    so its normal force is ∂V/∂δ = κ δ^1.5 (1 − f − (2/5) δ ∂f/∂δ) and the pit's position on
    the surface (x = a wrap(α + π_c − β − θ_D)) puts −∂V/∂q = (2/5) κ δ^2.5 ∂f/∂q on the ball's
    angle α, the ring's spin θ and the ball's spin φ. A pit on a ball sits y = r_b sin ψ across the
    ball's rolling track, ψ = ψ₀ + ε φ_ball (the track wandering over the ball as its spin axis
    does; ``FAULT_TRACK_OFFSET``, ``FAULT_TRACK_DRIFT``), so it meets the races only while the
    ellipse reaches it (|y| < A√δ + r), and ∂f/∂y ∂y/∂φ joins the force on φ.

    Returns (f, s ∂f/∂s, ∂f/∂α, ∂f/∂θ, ∂f/∂φ_ball): the share, its logarithmic derivative over
    the ellipse's scale s = √δ (2 δ ∂f/∂δ) and its derivatives over the three angles (1/rad);
    all 0 out of contact (δ ≤ 0). The derivatives are central differences of the share (steps
    10⁻³ of b along x and of s).
    """
    f = 0.0
    f_s = 0.0
    f_a = 0.0
    f_th = 0.0
    f_ph = 0.0
    if delta <= 0.0:
        return f, f_s, f_a, f_th, f_ph
    scale = math.sqrt(delta)
    alpha = 0.0
    have_alpha = False
    for k in range(n_faults):
        if faults[b, k, FAULT_PROFILE] != PROFILE_ROUND:
            continue
        on, arm, _, body, _, offset = defect_kinematics(faults, b, k, j, outer, p, th, bphi, 0.0, 0.0, 0.0)
        if not on:
            continue
        surface = faults[b, k, FAULT_SURFACE]
        if not within_reach(faults, b, k, surface, nx, ny, ct, st):
            continue
        if not have_alpha:
            alpha = math.atan2(ny, nx)
            have_alpha = True
        x = defect_coordinate(faults, b, k, alpha, arm, body, offset)
        col = FAULT_ELLIPSE + 2 if outer else FAULT_ELLIPSE
        a_e = faults[b, k, col] * scale
        b_e = faults[b, k, col + 1] * scale
        radius = 0.5 * faults[b, k, FAULT_WIDTH]
        y = 0.0
        dy = 0.0   # ∂y/∂φ_ball
        if surface == SURFACE_BALL:
            drift = faults[b, k, FAULT_TRACK_DRIFT]
            psi = faults[b, k, FAULT_TRACK_OFFSET] + drift * bphi
            y = p.r_b * math.sin(psi)
            dy = p.r_b * math.cos(psi) * drift
            if abs(y) >= a_e + radius:   # beside the track: the ellipse does not reach it
                continue
        f += round_pit_share(x, y, radius, a_e, b_e)
        step = 1e-3 * b_e
        dfx = (round_pit_share(x + step, y, radius, a_e, b_e)
               - round_pit_share(x - step, y, radius, a_e, b_e)) / (2.0 * step)
        f_s += (round_pit_share(x, y, radius, a_e * 1.001, b_e * 1.001)
                - round_pit_share(x, y, radius, a_e * 0.999, b_e * 0.999)) / 2e-3
        f_a += dfx * arm
        if surface == SURFACE_INNER_RACE:
            f_th -= dfx * arm
        elif surface == SURFACE_BALL:
            f_ph -= dfx * arm
            if dy != 0.0:
                step_y = 1e-3 * a_e
                f_ph += (round_pit_share(x, y + step_y, radius, a_e, b_e)
                         - round_pit_share(x, y - step_y, radius, a_e, b_e)) / (2.0 * step_y) * dy
    return f, f_s, f_a, f_th, f_ph
