"""
Forward kinematics with dual quaternions and Plücker lines.

The dual-quaternion paper, eqs. (6), (17), (18).

For a POE :class:`Chain` each joint is the screw ``q̂_i = dq_from_screw(h_i,
p_i, q_i)`` (eq. (4), zero pitch) and ``q̂_1n = q̂_1 ∘ … ∘ q̂_n``.  The tool
frame's X and Z axes at home are the Plücker lines through the home tool
point along the home X and Z directions; eq. (17) moves them,
``l̂' = q̂_1n l̂ q̂_1n*``, and eq. (18) takes the tool point as their
intersection (they are perpendicular, so eq. (5) is exact).  The tool
orientation is ``[X', Z' × X', Z']``.
"""

from __future__ import annotations

import numpy as np

from .chain import Chain
from ..geometry import (
    dq_from_screw,
    dq_multiply,
    dq_transform_line,
    line_intersection,
    plucker_line,
)


def dq_chain_product(chain: Chain, q):
    """``q̂_1 ∘ … ∘ q̂_n`` for q (n,) or (N, n) → (8,) or (N, 8)."""
    q = chain.check_q(q)
    out = dq_from_screw(chain.axes[0], chain.points[0], q[..., 0])
    for i in range(1, chain.n):
        out = dq_multiply(out, dq_from_screw(chain.axes[i], chain.points[i], q[..., i]))
    return out


def dq_fk(chain: Chain, q):
    """Tool pose(s) by eqs. (17)–(18): (4, 4) for q (n,), (N, 4, 4) for (N, n)."""
    Q = dq_chain_product(chain, q)
    P0, R0 = chain.home[:3, 3], chain.home[:3, :3]
    lx = dq_transform_line(Q, plucker_line(P0, R0[:, 0]))
    lz = dq_transform_line(Q, plucker_line(P0, R0[:, 2]))
    P, _ = line_intersection(lx, lz)
    x, z = lx[..., :3], lz[..., :3]
    T = np.zeros(np.shape(P)[:-1] + (4, 4))
    T[..., :3, 0] = x
    T[..., :3, 1] = np.cross(z, x)
    T[..., :3, 2] = z
    T[..., :3, 3] = P
    T[..., 3, 3] = 1.0
    return T
