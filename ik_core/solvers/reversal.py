"""Solving a chain by its reversed chain (tool to base): candidates in the chain's own terms.

The reversed chain and the inverse target are :mod:`ik_core.model.reversal`'s; a solver that
supports the reversed chain gives candidates in its joint order (joint k is joint n + 1 - k
of the chain, by the same angle), so their columns are reversed and their ``joint{k}_free``
flags renamed; finalize then checks them by FK on the chain itself, in its joint order and
with its limits.
"""

from __future__ import annotations

import numpy as np

from ..flags import remap_joint_flags
from ..model.reversal import inverse_poses


def reversed_candidates(solver, rev, poses):
    """``solver``'s candidates on ``rev`` (the reversed chain) for ``poses`` (N, 4, 4), in the chain's joint order."""
    cand = solver.candidates(rev, inverse_poses(np.asarray(poses, dtype=np.float64)))
    cand.q = np.ascontiguousarray(cand.q[..., ::-1])
    cand.flags = remap_joint_flags(cand.flags, range(rev.n - 1, -1, -1))
    return cand
