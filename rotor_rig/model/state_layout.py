"""The state vector's layout, defined once (docs/engine.md §8).

Every index into a state vector comes from here: small functions that numba inlines into the
kernels (the index arithmetic of a kernel is the same machine code as a hand-written offset),
and the Python layouts built on them (:class:`RotorLayout`, :class:`BearingLayout`,
:class:`ContactStateLayout`, :class:`RingLayout`) that the object layer slices with. Blocks of
the system state (docs/model.md §5)::

    [rotor, bearing 1, bearing 2, ring 1, ring 2, contact states 1, 2, W_in, W_diss]

- rotor (n modal coordinates per plane): ``[q_X(n), q_Y(n), θ, q̇_X(n), q̇_Y(n), θ̇]``;
- bearing (Z balls, at offset o): ``[x(Z), y(Z), φ(Z), x_c, y_c, θ_c, ẋ(Z), ẏ(Z), φ̇(Z), ẋ_c, ẏ_c, θ̇_c]``
  (none for the quasi-static bearing);
- ring (m coordinates, at offset r): ``[q(m), q̇(m)]`` (none for a rigid ring);
- contact states (integrated causality, docs/model.md §3.11, at offset s): ``[δ_i(Z), δ_o(Z), e(Z)]``;
- the two accounting states last.

Examples
--------
>>> L = BearingLayout(Z=8, offset=10)
>>> y = list(range(L.offset + L.size))
>>> y[L.phid][0] == ball_velocity.py_func(10, 8, BALL_SPIN, 0)
True
"""

from __future__ import annotations

from dataclasses import dataclass

import numba as nb

__all__ = [
    "BALL_SPIN",
    "BALL_X",
    "BALL_Y",
    "CAGE_ANGLE",
    "CAGE_X",
    "CAGE_Y",
    "CONTACT_STATE_INNER",
    "CONTACT_STATE_OUTER",
    "CONTACT_STATE_POCKET",
    "ROTOR_X",
    "ROTOR_Y",
    "BearingLayout",
    "ContactStateLayout",
    "RingLayout",
    "RotorLayout",
    "ball_position",
    "ball_velocity",
    "bearing_positions",
    "bearing_rate_of",
    "bearing_size",
    "cage_position",
    "cage_velocity",
    "contact_state",
    "ring_coordinate",
    "ring_rate",
    "ring_state",
    "rotor_angle",
    "rotor_coordinate",
    "rotor_rate",
    "rotor_rate_of",
    "rotor_size",
    "rotor_speed",
    "work_dissipated_index",
    "work_in_index",
]

ROTOR_X, ROTOR_Y = 0, 1                 # the rotor's planes
BALL_X, BALL_Y, BALL_SPIN = 0, 1, 2     # a ball's coordinates: centre x, y (m), spin angle φ (rad)
CAGE_X, CAGE_Y, CAGE_ANGLE = 0, 1, 2    # the cage's: centre x_c, y_c (m), angle θ_c (rad)
CONTACT_STATE_INNER, CONTACT_STATE_OUTER, CONTACT_STATE_POCKET = 0, 1, 2   # δ_i, δ_o, e of a ball


# --------------------------------------------------------------------------- rotor

@nb.njit(cache=True, inline="always")
def rotor_size(n: int) -> int:
    """States of a rotor with ``n`` modal coordinates per plane."""
    return 4 * n + 2


@nb.njit(cache=True, inline="always")
def rotor_coordinate(n: int, plane: int, i: int) -> int:
    """Index of modal coordinate ``i`` of plane ``plane`` (``ROTOR_X``, ``ROTOR_Y``)."""
    return plane * n + i


@nb.njit(cache=True, inline="always")
def rotor_angle(n: int) -> int:
    """Index of the spin angle θ."""
    return 2 * n


@nb.njit(cache=True, inline="always")
def rotor_rate_of(n: int, i: int) -> int:
    """Index of the rate of the rotor's position state ``i`` (0 ≤ i ≤ 2n: the coordinates, then θ)."""
    return 2 * n + 1 + i


@nb.njit(cache=True, inline="always")
def rotor_rate(n: int, plane: int, i: int) -> int:
    """Index of q̇ of modal coordinate ``i`` of plane ``plane``."""
    return 2 * n + 1 + plane * n + i


@nb.njit(cache=True, inline="always")
def rotor_speed(n: int) -> int:
    """Index of the spin speed θ̇."""
    return 4 * n + 1


# --------------------------------------------------------------------------- bearing

@nb.njit(cache=True, inline="always")
def bearing_positions(Z: int) -> int:
    """Position states of a dynamic bearing with ``Z`` balls (the balls' x, y, φ and the cage's)."""
    return 3 * Z + 3


@nb.njit(cache=True, inline="always")
def bearing_size(Z: int) -> int:
    """States of a dynamic bearing with ``Z`` balls."""
    return 6 * Z + 6


@nb.njit(cache=True, inline="always")
def bearing_rate_of(Z: int, i: int) -> int:
    """Index of the rate of the bearing's position state at index ``i``."""
    return i + 3 * Z + 3


@nb.njit(cache=True, inline="always")
def ball_position(o: int, Z: int, k: int, j: int) -> int:
    """Index of coordinate ``k`` (``BALL_X``, ``BALL_Y``, ``BALL_SPIN``) of ball ``j`` of the
    bearing at offset ``o``."""
    return o + k * Z + j


@nb.njit(cache=True, inline="always")
def ball_velocity(o: int, Z: int, k: int, j: int) -> int:
    """Index of the rate of coordinate ``k`` of ball ``j``."""
    return o + 3 * Z + 3 + k * Z + j


@nb.njit(cache=True, inline="always")
def cage_position(o: int, Z: int, k: int) -> int:
    """Index of the cage's coordinate ``k`` (``CAGE_X``, ``CAGE_Y``, ``CAGE_ANGLE``)."""
    return o + 3 * Z + k


@nb.njit(cache=True, inline="always")
def cage_velocity(o: int, Z: int, k: int) -> int:
    """Index of the rate of the cage's coordinate ``k``."""
    return o + 6 * Z + 3 + k


# --------------------------------------------------------------------------- ring, contact states, accounting

@nb.njit(cache=True, inline="always")
def ring_coordinate(r: int, k: int) -> int:
    """Index of coordinate ``k`` of the ring at offset ``r``."""
    return r + k


@nb.njit(cache=True, inline="always")
def ring_rate(r: int, m: int, k: int) -> int:
    """Index of q̇_k of the ring at offset ``r`` with ``m`` coordinates."""
    return r + m + k


@nb.njit(cache=True, inline="always")
def ring_state(r: int, i: int) -> int:
    """Index of element ``i`` of the ring's [q; q̇] (0 ≤ i < 2m; the block is contiguous)."""
    return r + i


@nb.njit(cache=True, inline="always")
def contact_state(s: int, Z: int, k: int, j: int) -> int:
    """Index of contact state ``k`` (``CONTACT_STATE_INNER``, ``_OUTER``, ``_POCKET``) of ball
    ``j``, the bearing's contact states at offset ``s``."""
    return s + k * Z + j


@nb.njit(cache=True, inline="always")
def work_in_index(size: int) -> int:
    """Index of W_in (J) in a state of ``size``."""
    return size - 2


@nb.njit(cache=True, inline="always")
def work_dissipated_index(size: int) -> int:
    """Index of W_diss (J) in a state of ``size``."""
    return size - 1


# --------------------------------------------------------------------------- the object layer's layouts

def _run(start: int, count: int) -> slice:
    return slice(start, start + count)


@dataclass(frozen=True)
class RotorLayout:
    """Index map of the rotor's states (at the start of the system state)."""
    n: int              # coordinates per plane

    @property
    def size(self) -> int:
        return rotor_size.py_func(self.n)

    @property
    def qX(self) -> slice:
        return _run(rotor_coordinate.py_func(self.n, ROTOR_X, 0), self.n)

    @property
    def qY(self) -> slice:
        return _run(rotor_coordinate.py_func(self.n, ROTOR_Y, 0), self.n)

    @property
    def theta(self) -> int:
        return rotor_angle.py_func(self.n)

    @property
    def vX(self) -> slice:
        return _run(rotor_rate.py_func(self.n, ROTOR_X, 0), self.n)

    @property
    def vY(self) -> slice:
        return _run(rotor_rate.py_func(self.n, ROTOR_Y, 0), self.n)

    @property
    def omega(self) -> int:
        return rotor_speed.py_func(self.n)


@dataclass(frozen=True)
class BearingLayout:
    """Index map of one bearing's states inside a system state vector."""
    Z: int
    offset: int = 0
    dynamic: bool = True   # False: the quasi-static bearing, no states of its own

    @property
    def npos(self) -> int:
        return bearing_positions.py_func(self.Z) if self.dynamic else 0

    @property
    def states(self) -> slice:
        """All of the bearing's states."""
        return _run(self.offset, self.size)

    @property
    def size(self) -> int:
        return bearing_size.py_func(self.Z) if self.dynamic else 0

    def _ball(self, k: int) -> slice:
        return _run(ball_position.py_func(self.offset, self.Z, k, 0), self.Z)

    def _ball_rate(self, k: int) -> slice:
        return _run(ball_velocity.py_func(self.offset, self.Z, k, 0), self.Z)

    @property
    def x(self) -> slice:
        return self._ball(BALL_X)

    @property
    def y(self) -> slice:
        return self._ball(BALL_Y)

    @property
    def phi(self) -> slice:
        return self._ball(BALL_SPIN)

    @property
    def vx(self) -> slice:
        return self._ball_rate(BALL_X)

    @property
    def vy(self) -> slice:
        return self._ball_rate(BALL_Y)

    @property
    def phid(self) -> slice:
        return self._ball_rate(BALL_SPIN)

    @property
    def cage(self) -> slice:
        """x_c, y_c, θ_c."""
        return _run(cage_position.py_func(self.offset, self.Z, CAGE_X), 3)

    @property
    def cage_vel(self) -> slice:
        """ẋ_c, ẏ_c, θ̇_c."""
        return _run(cage_velocity.py_func(self.offset, self.Z, CAGE_X), 3)

    @property
    def cage_centre(self) -> slice:
        """x_c, y_c."""
        return _run(cage_position.py_func(self.offset, self.Z, CAGE_X), 2)

    @property
    def cage_centre_vel(self) -> slice:
        """ẋ_c, ẏ_c."""
        return _run(cage_velocity.py_func(self.offset, self.Z, CAGE_X), 2)


@dataclass(frozen=True)
class RingLayout:
    """Index map of one outer ring's coordinates and rates (``m`` = 0: a rigid ring)."""
    m: int
    offset: int

    @property
    def size(self) -> int:
        return 2 * self.m

    @property
    def q(self) -> slice:
        return _run(ring_coordinate.py_func(self.offset, 0), self.m)

    @property
    def qd(self) -> slice:
        return _run(ring_rate.py_func(self.offset, self.m, 0), self.m)


@dataclass(frozen=True)
class ContactStateLayout:
    """Index map of one bearing's contact states (integrated causality, docs/model.md §3.11)."""
    Z: int
    offset: int

    @property
    def size(self) -> int:
        return 3 * self.Z

    def _states(self, k: int) -> slice:
        return _run(contact_state.py_func(self.offset, self.Z, k, 0), self.Z)

    @property
    def inner(self) -> slice:
        """δ of each ball's inner-race contact (m)."""
        return self._states(CONTACT_STATE_INNER)

    @property
    def outer(self) -> slice:
        """δ of each ball's outer-race contact (m)."""
        return self._states(CONTACT_STATE_OUTER)

    @property
    def pocket(self) -> slice:
        """e, each ball's offset in its pocket (m)."""
        return self._states(CONTACT_STATE_POCKET)
