"""One target through the compiled pipeline: the family kernel, then the compiled finalize, in one call.

Layer 5 of ik_core, above the solvers' registry (:mod:`ik_core.solvers.registry`) and
the finalize kernels (:mod:`ik_core.branches`).  :func:`solve_one` is the kernel;
:func:`solve_planned` is what :func:`ik_core.solve` calls for a chain whose solver
has a :class:`~ik_core.solvers.registry.KernelPlan` (every step compiled, one Python
call into compiled code).  Batches take the same two stages row by row
(``family_candidates_batch`` then ``finalize_batch``).
"""

from __future__ import annotations

import numpy as np

from .branches import Solution, finalize_one, flag_names, no_branch_reason
from .model.chain import LIMITS_COPIES
from .numerics.jit import kernel
from .solvers.registry import JOINTS, family_candidates


@kernel
def solve_one(code, consts, axes, points, home, limits, limit_mode, target, is_pose, tol, cand_q, cand_flags,
              out_q, out_res, out_flags):
    """Candidates of family ``code`` for ``target`` (4, 4), then finalize them into ``out_*``.

    ``cand_q`` (≥ rows, n), ``cand_flags`` (≥ rows,) are scratch; ``out_q`` (R, n),
    ``out_res`` (R,), ``out_flags`` (R,) with R as :func:`~ik_core.branches.finalize_one`
    needs.  Returns ``(reason, detail0, detail1, n_unique, n_out, status, n_finite, best)``.
    """
    rows, reason, d0, d1 = family_candidates(code, consts, target, cand_q, cand_flags)
    u, c, st, f, b = finalize_one(axes, points, home, limits, limit_mode, target, is_pose, cand_q[:rows],
                                  cand_flags[:rows], tol, out_q, out_res, out_flags)
    return reason, d0, d1, u, c, st, f, b


def solve_planned(chain, plan, target, respect_limits, tolerance, solver_name) -> Solution:
    """Every branch for one validated target, (3,) point or (4, 4) pose, by ``plan``'s kernel."""
    a = chain.arrays
    n = JOINTS[plan.code]
    if target.shape == (3,):
        pose = np.zeros((4, 4))
        pose[:3, 3] = target
        is_pose = False
    else:
        pose, is_pose = np.ascontiguousarray(target, dtype=np.float64), True
        if plan.check >= 0:
            is_pose = plan.check  # the family's FK check mode (branches.CHECK_*)
    mode = a.limit_mode(respect_limits)
    rows = plan.rows * (a.max_copies if mode == LIMITS_COPIES else 1)
    cand_q, cand_flags = np.empty((plan.rows, n)), np.empty(plan.rows, dtype=np.int64)
    out_q, out_res, out_flags = np.empty((rows, n)), np.empty(rows), np.empty(rows, dtype=np.int64)
    reason, d0, d1, n_unique, count, status, n_finite, best = solve_one(
        plan.code, plan.consts, a.axes, a.points, a.home, a.limits, mode, pose, is_pose, tolerance, cand_q,
        cand_flags, out_q, out_res, out_flags)
    if count:
        return Solution(out_q[:count].copy(), out_res[:count].copy(),
                        [flag_names(b, n) for b in out_flags[:count].tolist()], '', solver_name)
    why = no_branch_reason(status, n_unique, plan.reason_text(reason, d0, d1), n_finite, best, tolerance)
    return Solution(np.empty((0, n)), np.empty(0), [], why, solver_name)
