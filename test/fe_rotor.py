"""Independent finite-element model of the rotor (test yardstick, not product code).

Euler–Bernoulli beam elements (Hermite cubics) with consistent translational and
rotary inertia, the matching gyroscopic matrix, rigid discs lumped at nodes and
isotropic springs at the bearing nodes, in the complex whirl coordinate
z = w_X + i w_Y (same convention as rotor_rig.analysis.modes).
"""

from __future__ import annotations

import math

import numpy as np

from rotor_rig.units import RPM


def fe_whirl_hz(length, diameter, E, rho, discs, springs, stiffness, rpm, elements=120):
    """Whirl frequencies (Hz, sorted) and directions of the undamped FE rotor.

    discs: list of (z, m, I_x, I_z); springs: list of z; stiffness in N/m.
    Returns a list of (hz, "forward"|"backward").
    """
    z_nodes = np.linspace(0.0, length, elements + 1)
    le = length / elements
    A = math.pi * diameter**2 / 4
    I = math.pi * diameter**4 / 64
    ndof = 2 * (elements + 1)
    M = np.zeros((ndof, ndof))
    G = np.zeros((ndof, ndof))
    K = np.zeros((ndof, ndof))
    l = le
    mt = rho * A * l / 420 * np.array([[156, 22 * l, 54, -13 * l], [22 * l, 4 * l * l, 13 * l, -3 * l * l],
                                       [54, 13 * l, 156, -22 * l], [-13 * l, -3 * l * l, -22 * l, 4 * l * l]])
    mr = rho * I / (30 * l) * np.array([[36, 3 * l, -36, 3 * l], [3 * l, 4 * l * l, -3 * l, -l * l],
                                        [-36, -3 * l, 36, -3 * l], [3 * l, -l * l, -3 * l, 4 * l * l]])
    ke = E * I / l**3 * np.array([[12, 6 * l, -12, 6 * l], [6 * l, 4 * l * l, -6 * l, 2 * l * l],
                                  [-12, -6 * l, 12, -6 * l], [6 * l, 2 * l * l, -6 * l, 4 * l * l]])
    for e in range(elements):
        idx = slice(2 * e, 2 * e + 4)
        M[idx, idx] += mt + mr
        G[idx, idx] += mr
        K[idx, idx] += ke

    def node(z):
        i = round(z / le)
        assert abs(z_nodes[i] - z) < 1e-9 * length, "FE mesh must have a node at every attachment"
        return i

    for z, m, ix, iz in discs:
        i = node(z)
        M[2 * i, 2 * i] += m
        M[2 * i + 1, 2 * i + 1] += ix
        G[2 * i + 1, 2 * i + 1] += iz / 2
    for z in springs:
        i = node(z)
        K[2 * i, 2 * i] += stiffness
    omega = rpm * RPM
    Minv = np.linalg.inv(M)
    Astate = np.zeros((2 * ndof, 2 * ndof), dtype=complex)
    Astate[:ndof, ndof:] = np.eye(ndof)
    Astate[ndof:, :ndof] = -Minv @ K
    Astate[ndof:, ndof:] = Minv @ (2j * omega * G)
    lam = np.linalg.eigvals(Astate)
    out = sorted((abs(v.imag) / (2 * math.pi), "forward" if v.imag > 0 else "backward")
                 for v in lam if abs(v.imag) > 1e-6)
    return out
