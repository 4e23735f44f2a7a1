"""Flexible outer ring: thin Euler–Bernoulli ring in Fourier modal coordinates
(docs/model.md §4, paper §4, the IC-field of Fig. 8).

Per order n the full model has q = (q1, q2, q3, q4) with
u_R = q1 cos nθ + q2 sin nθ, u_θ = q3 cos nθ + q4 sin nθ, and per unit area (eqs 51–53)::

    ρh (q̈ + Ĝ q̇) + Λ q̇ + K_n q = T_n,   T_n = Y_n γ [F_R, F_θ] / (a ν w)

Multiplying by the coordinate's area a w ν (ν = π, or 2π for n = 0) gives the generalized
form used here, M q̈ + (M Ĝ + C) q̇ + K q = Q with Q = Y_n γ F, so that Q·q̇ = F·u̇.

Variants (one component, one coordinate table each; the contact kernel sees only the
deformation its caller evaluates with the table, :func:`ring_deformation_at`):

- ``rotating`` — the general form above, ring spin Ω (Coriolis Ĝ, centrifugal terms).
- ``inextensional`` (§4.8) — two coordinates per order under u_R = −∂u_θ/∂θ, i.e.
  q3 = q2/n, q4 = −q1/n; the matrices are the full ones projected on that constraint
  (a Rayleigh–Ritz reduction: power-consistent, Q_r = Pᵀ Q), damping on its own root.
- ``stationary`` (§4.9) — Ω = 0, each order's modal pairs (q1, q4) and (q2, q3) in their own
  eigenbasis (amplitude ratio C_nk), uncoupled, with ζ_r applied per eigenmode.
- rigid (``outer_ring.model: rigid``) — no coordinates.

The n = 0 "breathing" coordinate q10 (radial) is kept when configured; the n = 0
circumferential coordinate never. The rigid-body n = 1 translation of the ring is a
coordinate pair only in a housing (``housing.enabled``, docs/model.md §7.2): the ring's
centre (x, y) on the seat's spring, the housing's modes behind it (coordinates the contacts do
not see; the accelerometer does with ``simulation.accelerometer_location: housing``).
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numba as nb
import numpy as np
from numpy.typing import NDArray

from ..config import RigConfig
from .state_layout import ring_coordinate, ring_rate

__all__ = ["OuterRing", "RingBlocks", "RingParams", "order_matrices", "ring_accelerations", "ring_blocks",
           "ring_deformation", "ring_deformation_at", "ring_harmonic", "ring_load", "ring_load_at", "ring_point_values",
           "ring_radial_shapes"]

Array = NDArray[np.float64]


class RingParams(NamedTuple):
    """Generalized ring matrices and the coordinate table (m coordinates)."""
    order: NDArray[np.int64]   # (m,) Fourier order of each coordinate
    coef: Array                # (m, 4) shape coefficients (rc, rs, tc, ts), see ring_deformation
    sensor_coef: Array         # (m, 4) the same for the accelerometer's motion (the ring's, or the housing's)
    M_inv: Array               # (m, m) inverse generalized mass (1/kg)
    D: Array                   # (m, m) velocity matrix: gyroscopic M Ĝ (skew) + damping C (N s/m)
    K: Array                   # (m, m) stiffness (N/m)


@nb.njit(cache=True, inline="always")
def ring_harmonic(n: int, n_cur: int, c: float, s: float, c1: float, s1: float) -> tuple[int, float, float]:
    """Advance (cos n_cur θ, sin n_cur θ) to order n by angle addition from (cos θ, sin θ) =
    (c1, s1); orders ascending is the fast path (a lower order restarts from 0)."""
    if n < n_cur:
        n_cur, c, s = 0, 1.0, 0.0
    while n_cur < n:
        c, s = c * c1 - s * s1, s * c1 + c * s1
        n_cur += 1
    return n_cur, c, s


@nb.njit(cache=True, inline="always")
def ring_deformation_at(c1: float, s1: float, orders: NDArray[np.int64], coefs: Array, b: int, m: int, mc: int,
                        y: Array, ro: int, shapes: Array) -> tuple[float, float, float, float]:
    """Deformation of ring ``b`` at the ring angle θ given as (cos θ, sin θ) = (c1, s1), from its
    coordinates q = y[ro:ro + m], q̇ = y[ro + m:ro + 2m] and its rows of the stacked coordinate
    tables (``orders`` (n_b, m_max), ``coefs`` (n_b, m_max, 4)), of which the first ``mc`` move
    the race (the housing's modes, last, do not: :attr:`OuterRing.race_size`); stores each of
    those coordinates' radial and circumferential shape at θ in ``shapes[2k]``, ``shapes[2k + 1]``
    (for :func:`ring_load_at`). Returns (u_R, ∂u_R/∂θ, ∂u_R/∂t, ∂u_θ/∂t) at θ."""
    uR = 0.0
    duR = 0.0
    uRd = 0.0
    uthd = 0.0
    n_cur, c, s = 0, 1.0, 0.0
    for k in range(mc):
        n = orders[b, k]
        n_cur, c, s = ring_harmonic(n, n_cur, c, s, c1, s1)
        c0 = coefs[b, k, 0]
        c1k = coefs[b, k, 1]
        rad = c0 * c + c1k * s
        tan = coefs[b, k, 2] * c + coefs[b, k, 3] * s
        q = y[ring_coordinate(ro, k)]
        qd = y[ring_rate(ro, m, k)]
        uR += rad * q
        duR += n * (c1k * c - c0 * s) * q
        uRd += rad * qd
        uthd += tan * qd
        shapes[2 * k] = rad
        shapes[2 * k + 1] = tan
    return uR, duR, uRd, uthd


@nb.njit(cache=True, inline="always")
def ring_load_at(shapes: Array, mc: int, f_radial: float, f_tangential: float, Q: Array, b: int) -> None:
    """Q[b, k] += shape_k·(F_R, F_θ), k < ``mc``, of a point load on the race at the angle whose
    shapes :func:`ring_deformation_at` stored in ``shapes``; Q·q̇ = F·u̇ (docs/model.md §4.2)."""
    for k in range(mc):
        Q[b, k] += shapes[2 * k] * f_radial + shapes[2 * k + 1] * f_tangential


@nb.njit(cache=True)
def ring_deformation(theta: float, order: NDArray[np.int64], coef: Array, q: Array, qd: Array
                     ) -> tuple[float, float, float, float]:
    """Outer-ring deformation at ring angle θ from its modal coordinates (docs/model.md §4.2).

    Coordinate k has order n = order[k] and shape coefficients coef[k] = (rc, rs, tc, ts):
    u_R += q_k (rc cos nθ + rs sin nθ), u_θ += q_k (tc cos nθ + ts sin nθ) — one table
    serves the full, inextensional and stationary variants; an empty table is the rigid
    ring.  Returns (u_R, ∂u_R/∂θ, ∂u_R/∂t, ∂u_θ/∂t) at θ.
    """
    m = q.size
    y = np.empty(2 * m)
    y[:m] = q
    y[m:] = qd
    return ring_deformation_at(math.cos(theta), math.sin(theta), order.reshape((1, m)),
                               np.ascontiguousarray(coef).reshape((1, m, 4)), 0, m, m, y, 0, np.empty(2 * m))


@nb.njit(cache=True)
def ring_load(theta: float, order: NDArray[np.int64], coef: Array, f_radial: float, f_tangential: float,
              Q: Array) -> None:
    """Generalized forces Q_k += shape_k(θ)·(F_R, F_θ) of a point load at ring angle θ
    (F_R outward, F_θ along +θ); Q·q̇ = F·u̇ (docs/model.md §4.2)."""
    m = Q.size
    shapes = np.empty(2 * m)
    ring_deformation_at(math.cos(theta), math.sin(theta), order.reshape((1, m)),
                        np.ascontiguousarray(coef).reshape((1, m, 4)), 0, m, m, np.zeros(2 * m), 0, shapes)
    Qb = Q.reshape((1, m))
    ring_load_at(shapes, m, f_radial, f_tangential, Qb, 0)


@nb.njit(cache=True, inline="always")
def ring_radial_shapes(c1: float, s1: float, orders: NDArray[np.int64], coefs: Array, b: int, mc: int,
                       out: Array) -> None:
    """Radial shape of the first ``mc`` coordinates of ring ``b`` (those that move the race) at
    ring angle θ: out_k = ∂u_R(θ)/∂q_k."""
    n_cur, c, s = 0, 1.0, 0.0
    for k in range(mc):
        n_cur, c, s = ring_harmonic(orders[b, k], n_cur, c, s, c1, s1)
        out[k] = coefs[b, k, 0] * c + coefs[b, k, 1] * s


class RingBlocks(NamedTuple):
    """The rings' matrices in their blocks (block-diagonal: one per Fourier order, and one per
    direction of the housing, :attr:`OuterRing.groups`), for all rings at once: block g of
    ring b acts on the coordinates ``index[b, g, :size[b, g]]`` and their rates
    (docs/engine.md §2.2)."""
    count: NDArray[np.int64]    # (n_b,) blocks per ring
    size: NDArray[np.int64]     # (n_b, g_max) coordinates per block
    index: NDArray[np.int64]    # (n_b, g_max, k_max) coordinate indices
    m_inv: Array                # (n_b, g_max, k_max, k_max) M⁻¹ of the block (1/kg)
    mk: Array                   # (n_b, g_max, k_max, k_max) M⁻¹K (1/s²)
    md: Array                   # (n_b, g_max, k_max, k_max) M⁻¹D (1/s)
    d: Array                    # (n_b, g_max, k_max, k_max) D = MĜ + C (N s/m)


def ring_blocks(rings: list[OuterRing | None]) -> RingBlocks:
    """:class:`RingBlocks` of ``rings`` (None: a rigid ring); raises ValueError if a ring's
    matrices couple two of its blocks."""
    groups = []
    for r in rings:
        key = np.zeros(0, dtype=np.int64) if r is None else r.groups
        groups.append([np.nonzero(key == g)[0] for g in dict.fromkeys(key.tolist())])
    nb_ = len(rings)
    g_max = max([len(g) for g in groups] + [1])
    k_max = max([len(i) for g in groups for i in g] + [1])
    count = np.zeros(nb_, dtype=np.int64)
    size = np.zeros((nb_, g_max), dtype=np.int64)
    index = np.zeros((nb_, g_max, k_max), dtype=np.int64)
    blocks = np.zeros((4, nb_, g_max, k_max, k_max))
    for b, (r, gs) in enumerate(zip(rings, groups, strict=True)):
        count[b] = len(gs)
        if not gs:
            continue
        Mi, D, K = r.params.M_inv, r.params.D, r.params.K
        for g, idx in enumerate(gs):
            k = idx.size
            others = np.setdiff1d(np.arange(r.size), idx)
            if np.any(K[np.ix_(idx, others)]) or np.any(D[np.ix_(idx, others)]) or np.any(Mi[np.ix_(idx, others)]):
                raise ValueError("ring matrices couple two of its blocks")
            ix = np.ix_(idx, idx)
            size[b, g] = k
            index[b, g, :k] = idx
            blocks[0, b, g, :k, :k] = Mi[ix]
            blocks[1, b, g, :k, :k] = Mi[ix] @ K[ix]
            blocks[2, b, g, :k, :k] = Mi[ix] @ D[ix]
            blocks[3, b, g, :k, :k] = D[ix]
    return RingBlocks(count, size, index, *(np.ascontiguousarray(blocks[i]) for i in range(4)))


@nb.njit(cache=True, inline="always")
def ring_accelerations(rb: RingBlocks, b: int, m: int, y: Array, ro: int, Q: Array, dy: Array) -> float:
    """Ring b's q̈ = M⁻¹Q − M⁻¹K q − M⁻¹D q̇ order block by order block, with q = y[ro:ro + m],
    q̇ = y[ro + m:ro + 2m], Q = Q[b, :m], into dy[ro + m:ro + 2m] (and q̇ into dy[ro:ro + m]);
    returns the dissipated power q̇ᵀ D q̇ (the skew part adds 0)."""
    diss = 0.0
    count, sizes, index, m_inv, mk, md, dmat = rb.count, rb.size, rb.index, rb.m_inv, rb.mk, rb.md, rb.d
    for k in range(m):
        dy[ring_coordinate(ro, k)] = y[ring_rate(ro, m, k)]
    for g in range(count[b]):
        size = sizes[b, g]
        for i in range(size):
            ii = index[b, g, i]
            acc = 0.0
            dq = 0.0
            for jj in range(size):
                kk = index[b, g, jj]
                qd = y[ring_rate(ro, m, kk)]
                acc += (m_inv[b, g, i, jj] * Q[b, kk] - mk[b, g, i, jj] * y[ring_coordinate(ro, kk)]
                        - md[b, g, i, jj] * qd)
                dq += dmat[b, g, i, jj] * qd
            dy[ring_rate(ro, m, ii)] = acc
            diss += y[ring_rate(ro, m, ii)] * dq
    return diss


@nb.njit(cache=True, inline="always")
def ring_point_values(orders: NDArray[np.int64], coefs: Array, b: int, m: int, theta: float, v: Array,
                      vo: int) -> tuple[float, float]:
    """Radial and circumferential values Σ shape_k(θ) v[vo + k] of ring b at ring angle θ
    (v = q, q̇ or q̈): with q̈ this is the accelerometer signal at θ (m/s²)."""
    a_r = 0.0
    a_t = 0.0
    c1 = math.cos(theta)
    s1 = math.sin(theta)
    n_cur, c, s = 0, 1.0, 0.0
    for k in range(m):
        n_cur, c, s = ring_harmonic(orders[b, k], n_cur, c, s, c1, s1)
        a_r += (coefs[b, k, 0] * c + coefs[b, k, 1] * s) * v[vo + k]
        a_t += (coefs[b, k, 2] * c + coefs[b, k, 3] * s) * v[vo + k]
    return a_r, a_t


def order_matrices(n: int, E: float, rho: float, h: float, a: float, omega: float = 0.0, k_r: float = 0.0,
                   k_t: float = 0.0) -> tuple[float, Array, Array]:
    """Per-area matrices of order n ≥ 1 (docs/model.md §4.1): (ρh, Ĝ, K_n) in (q1, q2, q3, q4)."""
    D, K = E * h**3 / 12.0, E * h
    rh = rho * h
    at = n * n * D / a**4 + K / a**2 + 2 * rh * omega**2
    bt = n * n * (D / a**4 + K / a**2) + rh * omega**2 + k_t
    ct = n**4 * D / a**4 + K / a**2 + rh * n * n * omega**2 + k_r
    G = 2 * omega * np.array([[0, 0, -1, 0], [0, 0, 0, -1], [1, 0, 0, 0], [0, 1, 0, 0]], dtype=float)
    Kn = np.array([[ct, 0, 0, n * at], [0, ct, -n * at, 0], [0, -n * at, bt, 0], [n * at, 0, 0, bt]])
    return rh, G, Kn


def _roots(M: Array, G: Array, K: Array) -> Array:
    """Undamped natural frequencies (rad/s, ascending) of M q̈ + G q̇ + K q = 0."""
    m = M.shape[0]
    A = np.zeros((2 * m, 2 * m))
    A[:m, m:] = np.eye(m)
    Mi = np.linalg.inv(M)
    A[m:, :m] = -Mi @ K
    A[m:, m:] = -Mi @ G
    lam = np.linalg.eigvals(A)
    return np.sort(lam.imag[lam.imag > 0])


class OuterRing:
    """The flexible outer ring of one bearing, built from a scenario.

    ``size`` coordinates (state: q then q̇), of which the first ``race_size`` move the race
    (the rest: the housing's modes); ``groups`` gives each coordinate's block of the matrices
    (an order, or one direction of the housing). ``params`` feeds the kernels; ``labels`` names each
    coordinate for humans.
    """

    def __init__(self, cfg: RigConfig) -> None:
        ring, mat = cfg.outer_ring, cfg.material
        self.variant = ring.variant if ring.model == "flexible" else "rigid"
        self.E, self.rho = mat.youngs_modulus, mat.density
        self.h, self.a, self.w = ring.thickness, ring.mean_radius, cfg.bearing.width
        self.omega = ring.angular_velocity   # 0 for the stationary variant (validated)
        self.k_r, self.k_t = ring.transverse_stiffness, ring.circumferential_stiffness
        self.zeta = ring.modal_damping_ratio
        orders, coefs, labels, seen = [], [], [], []   # seen: each coordinate's motion at the accelerometer
        groups: list[int] = []   # each coordinate's block of W (docs/engine.md §2.2): an order, a housing direction
        blocks: list[tuple[Array, Array, Array, Array]] = []   # per block: M, G, C, K (generalized)
        on_ring = cfg.simulation.accelerometer_location == "outer_ring"
        if self.variant != "rigid":
            if ring.breathing_mode:
                area = self.a * self.w * 2 * math.pi
                rh = self.rho * self.h
                k0 = self.E * self.h / self.a**2 + self.k_r
                w0 = math.sqrt(k0 / rh)
                orders.append(0)
                coefs.append([1.0, 0.0, 0.0, 0.0])
                labels.append("n=0 breathing")
                blocks.append((np.array([[rh * area]]), np.zeros((1, 1)), np.array([[2 * self.zeta * w0 * rh * area]]),
                               np.array([[k0 * area]])))
                groups.append(len(set(groups)))
                seen.append(coefs[-1] if on_ring else [0.0] * 4)
            if cfg.housing.enabled:
                o, c, lab, blk, sens = self._housing_block(cfg.housing, on_ring)
                orders += o
                coefs += c
                labels += lab
                blocks.append(blk)
                seen += sens
                g0 = len(set(groups))   # x and y uncoupled in M, C, K: two blocks
                groups += [g0 + i % 2 for i in range(len(o))]
            for n in sorted(ring.orders):
                o, c, lab, blk = self._order_block(n)
                orders += o
                coefs += c
                labels += lab
                blocks.append(blk)
                seen += c if on_ring else [[0.0] * 4 for _ in c]
                groups += [len(set(groups))] * len(o)
        m = len(orders)
        M = np.zeros((m, m))
        G = np.zeros((m, m))
        C = np.zeros((m, m))
        K = np.zeros((m, m))
        i = 0
        for bM, bG, bC, bK in blocks:
            j = i + bM.shape[0]
            M[i:j, i:j], G[i:j, i:j], C[i:j, i:j], K[i:j, i:j] = bM, bG, bC, bK
            i = j
        # the coordinates that move the race first, the housing's modes (no race shape) last,
        # so that the contacts' loops stop at race_size (docs/model.md §7.2)
        coef_arr = np.array(coefs, dtype=float).reshape(m, 4)
        moves_race = np.any(coef_arr != 0.0, axis=1)
        perm = np.concatenate([np.nonzero(moves_race)[0], np.nonzero(~moves_race)[0]]).astype(np.int64)
        ix = np.ix_(perm, perm)
        self.size = m
        self.race_size = int(np.count_nonzero(moves_race))
        self.labels = tuple(labels[k] for k in perm)
        self.groups = np.array(groups, dtype=np.int64)[perm]
        self.M, self.G, self.C, self.K = M[ix], G[ix], C[ix], K[ix]
        self.params = RingParams(order=np.array(orders, dtype=np.int64)[perm],
                                 coef=np.ascontiguousarray(coef_arr[perm]),
                                 sensor_coef=np.array(seen, dtype=float).reshape(m, 4)[perm],
                                 M_inv=np.linalg.inv(self.M) if m else np.zeros((0, 0)),
                                 D=np.ascontiguousarray(self.G + self.C), K=np.ascontiguousarray(self.K))

    @property
    def coordinate_names(self) -> tuple[str, ...]:
        """Identifier-safe coordinate names (``n2_uR_cos``, ``n0_breathing``, …)."""
        return tuple(lab.replace("=", "").replace("θ", "th").replace(" ", "_") for lab in self.labels)

    def _housing_block(self, hs, on_ring: bool) -> tuple[list[int], list[list[float]], list[str],
                                                          tuple[Array, Array, Array, Array], list[list[float]]]:
        """The ring's translation (x, y) and the housing's modes (x, y each), one order-1 block
        (docs/model.md §7.2): per direction the ring's mass m_r on the seat k_s, c_s to the bore,
        whose motion is Σ η_j over the housing's modes (effective mass m_j, stiffness m_j ω_j²,
        damping 2ζ m_j ω_j); the contacts see the ring's translation, the accelerometer either
        it or Σ γ_j η_j."""
        shape = ([1.0, 0.0, 0.0, -1.0], [0.0, 1.0, 1.0, 0.0])   # translation x, y: u_R, u_θ of a rigid shift
        m_ring = self.rho * self.h * self.w * 2 * math.pi * self.a
        n_modes = len(hs.mode_frequencies)
        size = 2 * (1 + n_modes)
        M, C, K = np.zeros((size, size)), np.zeros((size, size)), np.zeros((size, size))
        coef, sensor, labels = [], [], []
        for d in range(2):
            coef.append(shape[d])
            sensor.append(shape[d] if on_ring else [0.0] * 4)
            labels.append(f"n=1 ring {'xy'[d]}")
        for j, gamma in enumerate(hs.sensor_participation):
            for d in range(2):
                coef.append([0.0] * 4)
                sensor.append([0.0] * 4 if on_ring else [gamma * v for v in shape[d]])
                labels.append(f"housing mode{j + 1} {'xy'[d]}")
        for d in range(2):
            ring_i = d
            modes = [2 + 2 * j + d for j in range(n_modes)]
            M[ring_i, ring_i] = m_ring
            # the seat's spring and damper between the ring and the bore (bore motion Σ η_j)
            pattern = [(ring_i, 1.0)] + [(i, -1.0) for i in modes]
            for i, si in pattern:
                for k, sk in pattern:
                    K[i, k] += hs.seat_stiffness * si * sk
                    C[i, k] += hs.seat_damping * si * sk
            for i, f, mj in zip(modes, hs.mode_frequencies, hs.modal_masses, strict=True):
                w = 2 * math.pi * f
                M[i, i] = mj
                K[i, i] += mj * w * w
                C[i, i] += 2 * hs.modal_damping_ratio * mj * w
        return [1] * size, coef, labels, (M, np.zeros((size, size)), C, K), sensor

    def _order_block(self, n: int) -> tuple[list[int], list[list[float]], list[str], tuple[Array, Array, Array, Array]]:
        area = self.a * self.w * math.pi
        rh, Gh, Kn = order_matrices(n, self.E, self.rho, self.h, self.a, self.omega, self.k_r, self.k_t)
        M4 = rh * np.eye(4) * area
        G4 = rh * Gh * area
        K4 = Kn * area
        # bending (lower) and extensional roots of the order at Ω = 0
        _, _, K0 = order_matrices(n, self.E, self.rho, self.h, self.a, 0.0, self.k_r, self.k_t)
        pair = K0[np.ix_([0, 3], [0, 3])]
        w2, vec = np.linalg.eigh(pair / rh)
        w_b, w_e = math.sqrt(w2[0]), math.sqrt(w2[1])
        if self.variant == "rotating":
            C4 = np.diag([w_b, w_b, w_e, w_e]) * 2 * self.zeta * rh * area
            coef = [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]
            labels = [f"n={n} {k}" for k in ("uR cos", "uR sin", "uθ cos", "uθ sin")]
            return [n] * 4, coef, labels, (M4, G4, C4, K4)
        if self.variant == "inextensional":
            P = np.array([[1, 0], [0, 1], [0, 1 / n], [-1 / n, 0]], dtype=float)
            M2, G2, K2 = P.T @ M4 @ P, P.T @ G4 @ P, P.T @ K4 @ P
            w_i = _roots(M2, np.zeros((2, 2)), P.T @ (K0 * area) @ P)[0]
            C2 = 2 * self.zeta * w_i * M2
            coef = [[1, 0, 0, -1 / n], [0, 1, 1 / n, 0]]
            return [n] * 2, coef, [f"n={n} inext cos", f"n={n} inext sin"], (M2, G2, C2, K2)
        # stationary: eigenbasis of the (q1, q4) and (q2, q3) pairs, radial amplitude 1
        ratio = vec[1] / vec[0]   # C_nk = u_θ/u_R amplitude of eigenmode k
        P = np.zeros((4, 4))
        coef, labels = [], []
        for k in range(2):
            P[0, k] = 1.0
            P[3, k] = ratio[k]
            P[1, 2 + k] = 1.0
            P[2, 2 + k] = -ratio[k]
        for k in range(2):
            coef.append([1.0, 0.0, 0.0, ratio[k]])
            labels.append(f"n={n} {'bending' if k == 0 else 'extensional'} cos")
        for k in range(2):
            coef.append([0.0, 1.0, -ratio[k], 0.0])
            labels.append(f"n={n} {'bending' if k == 0 else 'extensional'} sin")
        M4r, K4r = P.T @ M4 @ P, P.T @ K4 @ P
        roots = np.sqrt(np.diag(K4r) / np.diag(M4r))
        C4r = np.diag(2 * self.zeta * roots * np.diag(M4r))
        return [n] * 4, coef, labels, (np.diag(np.diag(M4r)), np.zeros((4, 4)), C4r, np.diag(np.diag(K4r)))

    # -- analysis ---------------------------------------------------------------------
    def natural_frequencies_hz(self) -> dict[str, list[float]]:
        """Undamped natural frequencies per order (Hz, ascending) of this ring at its Ω."""
        out: dict[str, list[float]] = {}
        order = self.params.order
        for n in sorted(set(order.tolist())):
            idx = np.nonzero(order == n)[0]
            ix = np.ix_(idx, idx)
            w = _roots(self.M[ix], self.G[ix], self.K[ix])
            out[f"n={n}"] = [float(v) / (2 * math.pi) for v in w]
        return out

    def energy(self, q: Array, qd: Array) -> float:
        """½ q̇ᵀMq̇ + ½ qᵀKq (J); in the ring's frame for Ω ≠ 0."""
        return float(0.5 * qd @ self.M @ qd + 0.5 * q @ self.K @ q)
