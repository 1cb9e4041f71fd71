"""
The routes that refine on the true chain.

:func:`solve_refined`: a chain within ``structure_tolerance`` of a family (and nearer it than
:data:`~ik_core.solvers.GENERAL_FROM`), solved on its idealized copy and its candidates refined
on the chain (:func:`~ik_core.refine.refine_branches`) before finalize.
:func:`complete_singular_rows`: the singular targets of a near-family chain that the general
elimination solves on the chain itself (a double root, or no branch), completed by the refined
route's branches.
"""

from __future__ import annotations

import numpy as np

from .branches import angle_distance, BatchSolution, finalize, REFINED
from .flags import DOUBLE_ROOT, joint_free_bit
from .pipeline import candidates, reversed_candidates
from .refine import refine_branches
from .solvers.base import beyond_reach, reach_bound, TARGET_FAR, target_words, validate_target_rows


def complete_singular_rows(chain, arr, kind, refined, out, opts):
    """
    Complete ``out``'s singular rows (a double root, or no branch) with ``refined``'s branches.

    ``out``: the general elimination's BatchSolution of ``arr`` on a near-family chain, changed in
    place.  At a singular target the elimination returns points of the self-motion as double
    roots, or finds its matrix polynomial degenerate and no branch; the idealized-and-refined
    route returns the self-motion as one branch with its free joint named.  Such a row's
    branches become the refined route's, then the elimination's other branches that none of
    those is within :data:`SAME_BRANCH_RAD` of (refinement can miss some); a row neither finds
    keeps the elimination's reason.
    """
    K = out.q.shape[1]
    live = np.arange(K)[None, :] < out.count[:, None]
    double = np.any(live & ((out.flag_bits & DOUBLE_ROOT) != 0), axis=1)
    rows = np.flatnonzero(double | (out.count == 0))
    if rows.size == 0:
        return
    extra = solve_refined(chain, arr[rows], kind, refined, opts, True)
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


def solve_refined(chain, arr, kind, choice, opts, batch):
    """Solve on the chain's idealized family, refine the candidates on the true chain, finalize."""
    _, arr, bad = validate_target_rows(arr) if batch else (kind, arr, {})
    s = choice.solver

    def run_good(sub):
        far = beyond_reach(chain, sub, opts.position_tolerance)
        if far is not None:
            return with_far_rows(chain, sub, far, s.name, run_good, True)
        cand = (
            reversed_candidates(s, choice.chain, sub)
            if choice.reversed
            else candidates(s, choice.chain, sub)
        )
        cand.q = refine_branches(chain, cand.q, sub)
        cand.flags |= REFINED
        check = s.kernel_plan(choice.chain).check if hasattr(s, 'kernel_plan') else -1
        return finalize(
            chain,
            sub,
            cand,
            s.name,
            respect_limits=opts.respect_limits,
            tolerance=opts.position_tolerance,
            check=check,
            max_branches=opts.max_branches,
        )

    if bad or arr.shape[0] == 0:
        mask = np.zeros(arr.shape[0], dtype=bool)
        mask[list(bad)] = True
        out = with_far_rows(chain, arr, (mask, None), s.name, run_good, True)
        for i, reason in bad.items():
            out.reasons[i] = reason
    else:
        out = run_good(arr)
    return out if batch else [out[0]]


def with_far_rows(chain, arr, far, solver_name, run_near, batch):
    """
    Zero branches for the rows of ``far`` (``(mask, distances)``; distances None: refused rows).

    Their reason is ``unreachable`` beyond the reach (:func:`~ik_core.solvers.base.reach_bound`);
    the other rows by ``run_near``.
    """
    mask, dist = far
    out = BatchSolution.empty(arr.shape[0], chain.n, solver_name)
    if dist is not None:
        for i in np.flatnonzero(mask).tolist():
            out.reasons[i] = target_words(TARGET_FAR, arr[i], chain.points[0], reach_bound(chain))
    if not np.all(mask):
        out.put_rows(np.flatnonzero(~mask), run_near(arr[~mask]))
    return out if batch else [out[0]]
