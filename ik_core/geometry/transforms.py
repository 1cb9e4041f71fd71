"""
Homogeneous transforms (the robotics cheat sheet, "Homogeneous representation").

``T = [[R, p], [0, 1]]`` maps coordinates in frame B to frame A:
``P_A = T_AB @ [P_B, 1]``.  Compound transforms multiply left to right,
``T_AC = T_AB @ T_BC``; the inverse is ``[[Rᵀ, -Rᵀ p], [0, 1]]``.
All functions broadcast over leading dimensions.
"""

from __future__ import annotations

import numpy as np


def homogeneous(R=None, p=None):
    """Assemble a 4×4 transform from a rotation (default I) and translation (default 0)."""
    R = np.eye(3) if R is None else np.asarray(R, dtype=float)
    p = np.zeros(3) if p is None else np.asarray(p, dtype=float)
    lead = np.broadcast_shapes(R.shape[:-2], p.shape[:-1])
    T = np.zeros(lead + (4, 4))
    T[..., :3, :3] = R
    T[..., :3, 3] = p
    T[..., 3, 3] = 1.0
    return T


def translation(x, y=None, z=None):
    """
    Return the pure translation by (x, y, z).

    Takes one 3-vector or three numbers.
    """
    p = np.asarray(x, dtype=float) if y is None else np.array([x, y, z], dtype=float)
    return homogeneous(p=p)


def transform_inverse(T):
    """Inverse of a rigid transform without a general matrix inverse (the robotics cheat sheet)."""
    T = np.asarray(T, dtype=float)
    R = T[..., :3, :3]
    Rt = np.swapaxes(R, -1, -2)
    return homogeneous(Rt, -np.einsum('...ij,...j->...i', Rt, T[..., :3, 3]))


def transform_point(T, p):
    """Apply ``T`` to point(s) ``p`` of shape (..., 3)."""
    T = np.asarray(T, dtype=float)
    p = np.asarray(p, dtype=float)
    return np.einsum('...ij,...j->...i', T[..., :3, :3], p) + T[..., :3, 3]
