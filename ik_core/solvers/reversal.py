"""
Solving a chain by its reversed chain (tool to base): candidates in the chain's own terms.

The reversed chain and the inverse target are :mod:`ik_core.model.reversal`'s; a solver that
supports the reversed chain gives candidates in its joint order (joint k is joint n + 1 - k
of the chain, by the same angle), so their columns are reversed and their ``joint{k}_free``
flags renamed; finalize then checks them by FK on the chain itself, in its joint order and
with its limits.
"""

from __future__ import annotations

import numpy as np

from .registry import candidates
from ..flags import joint_free_flag, remap_joint_flags
from ..model.reversal import inverse_poses
from ..numerics.jit import kernel


def reversed_candidates(solver, rev, poses):
    """
    Return ``solver``'s candidates on ``rev`` (the reversed chain) for ``poses`` (N, 4, 4).

    They come in the chain's joint order.
    """
    cand = candidates(solver, rev, inverse_poses(np.asarray(poses, dtype=np.float64)))
    cand.q = np.ascontiguousarray(cand.q[..., ::-1])
    cand.flags = remap_joint_flags(cand.flags, range(rev.n - 1, -1, -1))
    return cand


@kernel
def inverse_pose_one(pose):
    """Return the rigid transform ``pose`` (4, 4) inverted, ``[Rᵀ, -Rᵀ t]``, a new (4, 4) array."""
    out = np.zeros((4, 4))
    for i in range(3):
        for j in range(3):
            out[i, j] = pose[j, i]
        out[i, 3] = -(pose[0, i] * pose[0, 3] + pose[1, i] * pose[1, 3] + pose[2, i] * pose[2, 3])
    out[3, 3] = 1.0
    return out


@kernel
def unreverse_candidates_one(q, flags, rows):
    """
    Put rows ``0 … rows − 1`` of the reversed chain's candidates into the chain's joint order.

    The rows are changed in place.

    The columns reversed, and each ``joint{r}_free`` bit moved to joint ``n − 1 − r``
    (as :func:`reversed_candidates` does for a batch).
    """
    n = q.shape[1]
    for k in range(rows):
        for j in range(n // 2):
            a = q[k, j]
            q[k, j] = q[k, n - 1 - j]
            q[k, n - 1 - j] = a
        bits = flags[k]
        out = bits
        for r in range(n):
            out &= ~joint_free_flag(r)
        for r in range(n):
            if bits & joint_free_flag(r):
                out |= joint_free_flag(n - 1 - r)
        flags[k] = out
