"""
The singular targets of a near-family chain, completed by its idealized family refined.

A 6R chain near a family by :data:`~ik_core.solvers.GENERAL_FROM` or more is solved by the
general elimination on the chain itself; at a singular target (a double root, or no branch) its
branches are completed by those of the chain's idealized family refined on the chain (a
:class:`~ik_core.pipeline.Plan` with ``refine``), which names a self-motion's free joint.
"""

from __future__ import annotations

import numpy as np

from .branches import angle_distance, BatchSolution
from .flags import DOUBLE_ROOT, joint_free_bit
from .pipeline import kernel_rows


def complete_singular_rows(chain, arr, refined, out):
    """
    Complete ``out``'s singular rows (a double root, or no branch) with ``refined``'s branches.

    ``refined``: the :class:`~ik_core.pipeline.Plan` of the chain's idealized family, refined on
    the chain; ``out``: the general elimination's BatchSolution of ``arr`` on the near-family
    chain, changed in place.  At a singular target the elimination returns points of the
    self-motion as double roots, or finds its matrix polynomial degenerate and no branch; the
    idealized-and-refined plan returns the self-motion as one branch with its free joint named.
    Such a row's branches become the refined plan's, then the elimination's other branches that
    none of those is within :data:`SAME_BRANCH_RAD` of (refinement can miss some); a row neither
    finds keeps the elimination's reason.
    """
    K = out.q.shape[1]
    live = np.arange(K)[None, :] < out.count[:, None]
    double = np.any(live & ((out.flag_bits & DOUBLE_ROOT) != 0), axis=1)
    rows = np.flatnonzero(double | (out.count == 0))
    if rows.size == 0:
        return
    extra = refined.solve_rows(kernel_rows(arr[rows]))
    for j, i in enumerate(rows.tolist()):
        k, m = int(out.count[i]), int(extra.count[j])
        known = [(extra.q[j, e], _determined_joints(int(extra.flag_bits[j, e]), chain.n))
                 for e in range(m)]
        keep = [b for b in range(k) if not _among(out.q[i, b], int(out.flag_bits[i, b]), known)]
        row = BatchSolution(
            np.concatenate([extra.q[j, :m], out.q[i, keep]])[None],
            np.array([m + len(keep)]),
            np.concatenate([extra.residual[j, :m], out.residual[i, keep]])[None],
            np.concatenate([extra.flag_bits[j, :m], out.flag_bits[i, keep]])[None],
            [out.reasons[i] if m + len(keep) == 0 else ''],
            out.solver,
        )
        out.put_rows([i], row)


# branches of two routes closer than this in every joint (rad, wrapped) are the same branch
SAME_BRANCH_RAD = 1e-6


def _determined_joints(bits, n):
    """Return the joints a branch with flag ``bits`` fixes: those before its first free joint."""
    free = [i for i in range(n) if bits & joint_free_bit(i)]
    return slice(0, free[0] if free else n)


def _among(q, bits, known):
    """
    Return True if branch ``q`` is one of ``known`` (``(q, determined joints)`` pairs).

    It is when it is within :data:`SAME_BRANCH_RAD` of one, or, a double root, a point of the
    self-motion of one with a free joint (equal in the joints that branch determines).
    """
    for other, fixed in known:
        d = angle_distance(other, q)
        if np.max(d) <= SAME_BRANCH_RAD:
            return True
        if bits & DOUBLE_ROOT and fixed.stop < len(q) and np.max(d[fixed]) <= SAME_BRANCH_RAD:
            return True
    return False
