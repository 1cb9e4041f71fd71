"""
One target through the compiled pipeline.

The family kernel, then the compiled finalize, in one call.

Layer 5 of ik_core, above the solvers' registry (:mod:`ik_core.solvers.registry`) and
the finalize kernels (:mod:`ik_core.branches`).

:class:`SinglePlan` is what :func:`ik_core.solve` runs for one target: everything that
depends only on the chain and the call's options (the solver choice, the family's
constants, the chain's arrays, the limit mode, the FK tolerance, the reach bound) is
packed once into one float64 array, so that a call is one compiled call with three
arguments (numba's dispatch costs about 0.15 µs per argument).  The kernel
(:func:`solve_point_into`, :func:`solve_pose_into`) checks the target with the kernels
of :func:`~ik_core.solvers.base.validate_targets` and as
:func:`~ik_core.solvers.base.beyond_reach` does; a target that fails a check is handed
back (``-1``) to the Python path, which words the error or the reason.
Batches take the same two stages row by row (``family_candidates_batch`` then
``finalize_batch``).

The packed array (``blob``), float64::

    [0] family code   [1] n      [2] candidate rows   [3] output rows R   [4] limit mode
    [5] FK tolerance  [6] the far limit (FAR_FACTOR × reach bound + tolerance)
    [7:10] r1 (joint 1's axis point)   [10] the number of constants m
    [11] the FK check: a pose target's (``CHECK_POSE``, or the family's ``KernelPlan.check``), or
         ``CHECK_POINT``
    [12] 1: the family solves the reversed chain (tool to base) for the inverse target, else 0
    [13:13+m] the family's constants, then axes (n, 3), points (n, 3), home (4, 4),
    limits (n, 2), each C-ordered

The output array (``out``), float64, :data:`HEADER` entries then R·n joint values, R
residuals and R flag masks (exact in float64)::

    [0] reason  [1] detail0  [2] detail1  [3] n_unique  [4] status  [5] n_finite  [6] best
"""

from __future__ import annotations

import numpy as np

from .branches import finalize_one, no_branch_reason, Solution
from .flags import CHECK_POINT, CHECK_POSE
from .model.chain import LIMITS_COPIES
from .numerics.jit import kernel
from .solvers.base import FAR_FACTOR, point_check, pose_check, reach_bound, TARGET_OK
from .solvers.registry import family_candidates, JOINTS
from .solvers.reversal import inverse_pose_one, unreverse_candidates_one

HEADER = 7
_FIXED = 13  # blob entries before the constants


@kernel
def _solve_into(blob, pose, check, out):
    """
    Return the family kernel and finalize for a checked target ``pose`` (4, 4); returns the count.

    ``check``: the FK check's mode (``CHECK_POINT``, ``CHECK_POSE``, ``CHECK_ATTITUDE``).
    """
    code, n, rows, R, mode = int(blob[0]), int(blob[1]), int(blob[2]), int(blob[3]), int(blob[4])
    tol = blob[5]
    m = int(blob[10])
    o = _FIXED
    consts = blob[o:o + m]
    o += m
    axes = blob[o:o + 3 * n].reshape((n, 3))
    o += 3 * n
    points = blob[o:o + 3 * n].reshape((n, 3))
    o += 3 * n
    home = blob[o:o + 16].reshape((4, 4))
    o += 16
    limits = blob[o:o + 2 * n].reshape((n, 2))
    cand_q = np.empty((rows, n))
    cand_flags = np.empty(rows, dtype=np.int64)
    out_q = out[HEADER:HEADER + R * n].reshape((R, n))
    out_res = out[HEADER + R * n:HEADER + R * n + R]
    out_flags = np.empty(R, dtype=np.int64)
    # the reversed chain's family, for the inverse target, then the chain's joint order
    if blob[12] != 0.0:
        written, reason, d0, d1 = family_candidates(
            code, consts, inverse_pose_one(pose), cand_q, cand_flags
        )
        unreverse_candidates_one(cand_q, cand_flags, written)
    else:
        written, reason, d0, d1 = family_candidates(code, consts, pose, cand_q, cand_flags)
    u, c, st, f, b = finalize_one(
        axes,
        points,
        home,
        limits,
        mode,
        pose,
        check,
        cand_q[:written],
        cand_flags[:written],
        tol,
        out_q,
        out_res,
        out_flags,
    )
    base = HEADER + R * n + R
    for k in range(c):
        out[base + k] = out_flags[k]
    out[0], out[1], out[2], out[3], out[4], out[5], out[6] = reason, d0, d1, u, st, f, b
    return c


@kernel
def _near(blob, x, y, z):
    """Within the far limit of r1 (largest coordinate difference, as beyond_reach)."""
    dx, dy, dz = abs(x - blob[7]), abs(y - blob[8]), abs(z - blob[9])
    return max(dx, max(dy, dz)) <= blob[6]


@kernel
def solve_point_into(blob, point, out):
    """One point target (3,): the branch count into ``out``, or -1 for the Python path."""
    if point_check(point) != TARGET_OK or not _near(blob, point[0], point[1], point[2]):
        return -1
    pose = np.zeros((4, 4))
    pose[0, 3], pose[1, 3], pose[2, 3] = point[0], point[1], point[2]
    return _solve_into(blob, pose, int(blob[11]), out)  # CHECK_POINT, as a pose's mode: one copy


@kernel
def solve_pose_into(blob, pose, out):
    """One pose target (4, 4): the branch count into ``out``, or -1 for the Python path."""
    if pose_check(pose) != TARGET_OK or not _near(blob, pose[0, 3], pose[1, 3], pose[2, 3]):
        return -1
    return _solve_into(blob, pose, int(blob[11]), out)


class SinglePlan:
    """
    One chain, solver and option set.

    Packed for :func:`solve_point_into` / :func:`solve_pose_into`.
    """

    __slots__ = (
        'blob',
        'n',
        'rows_out',
        'out_size',
        'is_pose',
        'run',
        'solver',
        'reason_text',
        'tolerance',
        'joint_names',
        'direct',
    )

    def __init__(
        self,
        chain,
        kernel_plan,
        is_pose,
        respect_limits,
        tolerance,
        solver_name,
        direct=True,
        reverse=False,
    ):
        a = chain.arrays
        n = JOINTS[kernel_plan.code]
        mode = a.limit_mode(respect_limits)
        rows_out = kernel_plan.rows * (a.max_copies if mode == LIMITS_COPIES else 1)
        far = FAR_FACTOR * reach_bound(chain) + tolerance
        consts = np.asarray(kernel_plan.consts, dtype=np.float64).ravel()
        check = CHECK_POSE if kernel_plan.check < 0 else kernel_plan.check
        if not is_pose:
            check = CHECK_POINT
        head = [
            kernel_plan.code,
            n,
            kernel_plan.rows,
            rows_out,
            mode,
            tolerance,
            far,
            *chain.points[0],
            consts.size,
            check,
            1.0 if reverse else 0.0,
        ]
        self.blob = np.concatenate(
            [
                np.asarray(head, dtype=np.float64),
                consts,
                a.axes.ravel(),
                a.points.ravel(),
                a.home.ravel(),
                a.limits.ravel(),
            ]
        )
        self.blob.setflags(write=False)
        self.n = n
        self.rows_out = rows_out
        self.out_size = HEADER + rows_out * (n + 2)
        self.is_pose = is_pose
        self.run = solve_pose_into if is_pose else solve_point_into
        self.solver = solver_name
        self.reason_text = kernel_plan.reason_text
        self.tolerance = tolerance
        self.joint_names = list(chain.joint_names)
        self.direct = direct  # the user's target is the kernel's (False: an arm with < 6 joints)

    def solve(self, target):
        """
        Return the :class:`Solution` for a C-contiguous float64 target of this plan's kind.

        Or None.

        None: the target needs the Python path (not finite, not rigid, or beyond reach).
        """
        out = np.empty(self.out_size)
        count = self.run(self.blob, target, out)
        if count < 0:
            return None
        n, R = self.n, self.rows_out
        if count:
            return Solution(
                out[HEADER:HEADER + count * n].reshape(count, n),
                out[HEADER + R * n:HEADER + R * n + count],
                out[HEADER + R * (n + 1):HEADER + R * (n + 1) + count],
                '',
                self.solver,
                list(self.joint_names),
            )
        codes = out[:7].tolist()
        return Solution(
            np.empty((0, n)),
            np.empty(0),
            np.empty(0, dtype=np.int64),
            lambda: self.reason(codes),  # worded when read: an unreachable target costs no text
            self.solver,
            list(self.joint_names),
        )

    def reason(self, codes):
        """Word why a target has no branch, from the first seven numbers the kernel wrote."""
        code, d0, d1, n_unique, status, n_finite, best = codes
        return no_branch_reason(
            status, n_unique, self.reason_text(int(code), d0, d1), n_finite, best, self.tolerance
        )
