"""
The compiled per-target pipeline, one copy per family, compiled on the family's first use.

Layer 5 of ik_core, above the solvers' registry (:mod:`ik_core.solvers.registry`) and the
finalize kernels (:mod:`ik_core.branches`).

One target goes through :func:`_stage` (the target's checks, the family kernel on the target or,
for a reversed chain, on its inverse, then finalize's FK check, de-duplication and ordering) and
:func:`~ik_core.branches.finalize_expand` (joint limits, 2π copies).  :func:`_solve_point` and
:func:`_solve_pose` run both for one target; a batch runs the same two, :func:`_stage_rows` over
its rows and then :func:`expand_rows`, each split over the batch threads
(:func:`~ik_core.numerics.jit.run_in_chunks`).

Per family
----------
The family kernel is a global name of these functions, ``family_candidates``, and what is done
with its candidates before the FK check another, ``refine_candidates``.  For each family
:func:`family_pipeline` makes copies of them whose globals bind the first to the family's kernel
and the second to :func:`_as_found` (a chain of the family) or :func:`_refined` (a chain near it,
solved on its idealized copy: the refinement is compiled only into those copies), and whose names
carry the family's, so that each has a cache entry of its own.  A chain
therefore compiles only its own family's pipeline and what every family shares (finalize, the FK
check, the numerics it calls), on first use; the other families stay uncompiled.

The plan
--------
:class:`Plan` is what :func:`ik_core.solve` and :func:`ik_core.solve_batch` run: everything that
depends only on the chain and the call's options (the solver choice, the family's constants, the
chain's arrays, the limit mode, the FK tolerance, the reach bound) is packed once into one float64
array, so that a call is one compiled call with three arguments (numba's dispatch costs about
0.15 µs per argument).

The packed array (``blob``), float64::

    [0] family code   [1] n      [2] candidate rows   [3] output rows R   [4] limit mode
    [5] FK tolerance  [6] the far limit (FAR_FACTOR × reach bound + tolerance)
    [7:10] r1 (joint 1's axis point)   [10] the number of constants m
    [11] the FK check: a pose target's (``CHECK_POSE``, or the family's ``KernelPlan.check``), or
         ``CHECK_POINT``
    [12] 1: the family solves the reversed chain (tool to base) for the inverse target, else 0
    [13] the chain's size (m, :attr:`~ik_core.model.chain.Chain.scale`), for the refinement of a
         plan of its idealized copy (which runs the family's refined entry points)
    [14:14+m] the family's constants, then axes (n, 3), points (n, 3), home (4, 4),
    limits (n, 2), each C-ordered: the chain's own (the idealized copy's only in the constants)

The output of one target (``out``), float64, :data:`HEADER` entries then R·n joint values, R
residuals and R flag masks (exact in float64)::

    [0] reason  [1] detail0  [2] detail1  [3] n_unique  [4] status  [5] n_finite  [6] best
    [7] the target's own status (``TARGET_OK``, ``TARGET_NOT_FINITE``, ``TARGET_NOT_RIGID``,
        ``TARGET_FAR``)
"""

from __future__ import annotations

import math
import types

import numpy as np

from .branches import (
    BatchSolution,
    finalize_check,
    finalize_expand,
    no_branch_reason,
    Solution,
)
from .flags import CHECK_POINT, CHECK_POSE, joint_free_flag, REFINED
from .model.chain import LIMITS_COPIES
from .numerics.jit import inline_kernel, kernel, run_in_chunks, say_compiling, will_compile
from .refine import REFINE_ITERATIONS, REFINE_MAX_ITERATIONS, refine_target
from .solvers.base import (
    FAR_FACTOR,
    point_check,
    pose_check,
    reach_bound,
    reach_of,
    TARGET_FAR,
    TARGET_NOT_FINITE,
    TARGET_OK,
    target_words,
)
from .solvers.registry import FAMILIES
from .turn_copies import kernel_limit_mode, MAX_BRANCHES, within_bound

HEADER = 8
# seconds a family's kernels take to compile, for the announcement of a compile: measured by
# ``python -m ik_core warmup`` on an empty cache (2-core machine, two families at a time), with
# the kernels every family shares compiled already; the first family on an empty cache also
# compiles those (finalize_check and the eigenvalue and quartic numerics: SHARED_COMPILE_SECONDS)
COMPILE_SECONDS = {
    'pieper_3r': 12,
    'cga_3r': 14,
    'pk_3r_intersecting_12': 8,
    'pk_3r_intersecting_23': 8,
    'dq_3r': 8,
    'pk_3r_parallel_23': 8,
    'pk_wrist_intersecting_12': 7,
    'cga_spherical_wrist': 10,
    'pieper_spherical_wrist': 6,
    'pk_wrist_intersecting_23': 5,
    'dq_spherical_wrist': 9,
    'pk_wrist_parallel_23': 5,
    'general_6r': 39,
    'pk_three_parallel_56_intersecting': 11,
    'pk_three_parallel_56_skew': 13,
    'planar_2r': 6,
    'planar_3r': 3,
    'yaw_pitch_4': 4,
    'yaw_pitch_5': 3,
    'pan_tilt_2r': 5,
    'position_roll_4': 9,
}
SHARED_COMPILE_SECONDS = 8
# a family's refined entry points also compile the refinement (refine_target: the Jacobian, an LU
# solve, the pseudo-inverse) when no entry point has compiled it yet
REFINE_COMPILE_SECONDS = 10
_FIXED = 14  # blob entries before the constants


@inline_kernel
def _consts(blob):
    return blob[_FIXED:_FIXED + int(blob[10])]


@inline_kernel
def _chain(blob):
    """Return the chain's axes (n, 3), points (n, 3), home (4, 4) and limits (n, 2) in ``blob``."""
    n = int(blob[1])
    o = _FIXED + int(blob[10])
    axes = blob[o:o + 3 * n].reshape((n, 3))
    o += 3 * n
    points = blob[o:o + 3 * n].reshape((n, 3))
    o += 3 * n
    home = blob[o:o + 16].reshape((4, 4))
    o += 16
    limits = blob[o:o + 2 * n].reshape((n, 2))
    return axes, points, home, limits


@inline_kernel
def _near(blob, x, y, z):
    """Within the far limit of r1 (largest coordinate difference, as beyond_reach)."""
    dx, dy, dz = abs(x - blob[7]), abs(y - blob[8]), abs(z - blob[9])
    return max(dx, max(dy, dz)) <= blob[6]


@inline_kernel
def _inverse_pose(pose):
    """Return the rigid transform ``pose`` (4, 4) inverted, ``[Rᵀ, -Rᵀ t]``, a new array."""
    out = np.zeros((4, 4))
    for i in range(3):
        for j in range(3):
            out[i, j] = pose[j, i]
        out[i, 3] = -(pose[0, i] * pose[0, 3] + pose[1, i] * pose[1, 3] + pose[2, i] * pose[2, 3])
    out[3, 3] = 1.0
    return out


@inline_kernel
def _unreverse(q, flags, rows):
    """
    Rows ``0 … rows − 1`` of the reversed chain's candidates into the chain's joint order.

    In place: the columns reversed, and each ``joint{r}_free`` bit moved to joint ``n − 1 − r``.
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


def family_candidates(consts, target, out_q, out_flags):
    """Stand for the family kernel: each family's copies bind this name to its own."""
    raise NotImplementedError('only the family copies of the pipeline run a family kernel')


def refine_candidates(blob, pose, check, cand_q, cand_flags):
    """Stand for :func:`_refined` or :func:`_as_found`: each copy of the pipeline binds one."""
    raise NotImplementedError('only the copies of the pipeline refine or keep candidates')


@inline_kernel
def _as_found(blob, pose, check, cand_q, cand_flags):
    """Keep the family kernel's candidates as they are (a plan of the chain's own family)."""


@inline_kernel
def _refined(blob, pose, check, cand_q, cand_flags):
    """Refine the candidates of the chain's idealized copy on the chain itself, flag them."""
    axes, points, home, limits = _chain(blob)
    start = cand_q.copy()
    refine_target(axes, points, home, blob[13], pose, check != CHECK_POINT, start, cand_q,
                  REFINE_ITERATIONS, REFINE_MAX_ITERATIONS)
    for k in range(cand_q.shape[0]):
        cand_flags[k] |= REFINED


def _stage(blob, pose, check, uq, ures, uflags, head):
    """
    Run the family kernel on a checked target ``pose`` (4, 4), then finalize's stage 1.

    ``check``: the FK check's mode (``CHECK_POINT``, ``CHECK_POSE``, ``CHECK_ATTITUDE``).  Writes
    the distinct branches into rows of ``uq``, ``ures``, ``uflags`` (at least the family's
    candidate rows) and ``head[0:7]``; returns how many output rows they make (every copy).
    """
    n, rows, mode, tol = int(blob[1]), int(blob[2]), int(blob[4]), blob[5]
    axes, points, home, limits = _chain(blob)
    cand_q = np.empty((rows, n))
    cand_flags = np.empty(rows, dtype=np.int64)
    if blob[12] != 0.0:  # the reversed chain's family, for the inverse target
        reason, d0, d1 = family_candidates(_consts(blob), _inverse_pose(pose), cand_q, cand_flags)
        _unreverse(cand_q, cand_flags, rows)
    else:
        reason, d0, d1 = family_candidates(_consts(blob), pose, cand_q, cand_flags)
    refine_candidates(blob, pose, check, cand_q, cand_flags)
    u, n_out, st, f, b = finalize_check(
        axes, points, home, limits, mode, pose, check, cand_q, cand_flags, tol, uq, ures, uflags
    )
    head[0], head[1], head[2], head[3], head[4], head[5], head[6] = reason, d0, d1, u, st, f, b
    return n_out


def _solve_into(blob, pose, out):
    """:func:`_stage` then :func:`finalize_expand` for a checked target into ``out``."""
    n, R, mode = int(blob[1]), int(blob[3]), int(blob[4])
    limits = _chain(blob)[3]
    out_q = out[HEADER:HEADER + R * n].reshape((R, n))
    out_res = out[HEADER + R * n:HEADER + R * n + R]
    out_flags = np.empty(R, dtype=np.int64)
    count = _stage(blob, pose, int(blob[11]), out_q, out_res, out_flags, out)
    finalize_expand(
        limits, mode, out_q, out_res, out_flags, int(out[3]), out_q, out_res, out_flags
    )
    base = HEADER + R * n + R
    for k in range(count):
        out[base + k] = out_flags[k]
    out[7] = TARGET_OK
    return count


def _solve_point(blob, point, out):
    """One point target (3,): its branch count into ``out``, or -1 (a bad or far target)."""
    st = point_check(point)
    if st != TARGET_OK:
        out[7] = st
        return -1
    if not _near(blob, point[0], point[1], point[2]):
        out[7] = TARGET_FAR
        return -1
    pose = np.zeros((4, 4))
    pose[0, 3], pose[1, 3], pose[2, 3] = point[0], point[1], point[2]
    return _solve_into(blob, pose, out)


def _solve_pose(blob, pose, out):
    """One pose target (4, 4): its branch count into ``out``, or -1 (a bad or far target)."""
    st = pose_check(pose)
    if st != TARGET_OK:
        out[7] = st
        return -1
    if not _near(blob, pose[0, 3], pose[1, 3], pose[2, 3]):
        out[7] = TARGET_FAR
        return -1
    return _solve_into(blob, pose, out)


def _row_status(blob, pose):
    """Return a batch row's own status: a point's or pose's checks, then the far test."""
    if int(blob[11]) == CHECK_POINT:
        for k in range(3):
            if not math.isfinite(pose[k, 3]):
                return TARGET_NOT_FINITE
    else:
        st = pose_check(pose)
        if st != TARGET_OK:
            return st
    if not _near(blob, pose[0, 3], pose[1, 3], pose[2, 3]):
        return TARGET_FAR
    return TARGET_OK


def _stage_rows(blob, poses, uq, ures, uflags, head, count, lo, hi):
    """
    Rows ``lo … hi − 1`` of targets ``poses`` (N, 4, 4) through their checks and :func:`_stage`.

    A point target is a translation column.  Writes row t's distinct branches into ``uq[t]``,
    ``ures[t]``, ``uflags[t]`` (N, rows, …), its :data:`HEADER` numbers into ``head[t]`` and the
    output rows they make into ``count[t]``.
    """
    check = int(blob[11])
    for t in range(lo, hi):
        st = _row_status(blob, poses[t])
        head[t, 7] = st
        count[t] = 0
        if st == TARGET_OK:
            count[t] = _stage(blob, poses[t], check, uq[t], ures[t], uflags[t], head[t])


@kernel
def expand_rows(blob, uq, ures, uflags, head, count, q, res, flags, lo, hi):
    """
    Rows ``lo … hi − 1`` of :func:`_stage_rows`' output into ``q``, ``res``, ``flags`` (N, K, …).

    :func:`~ik_core.branches.finalize_expand` (joint limits, 2π copies) of each row; every
    family shares this kernel.
    """
    mode = int(blob[4])
    limits = _chain(blob)[3]
    for t in range(lo, hi):
        if count[t]:
            finalize_expand(
                limits, mode, uq[t], ures[t], uflags[t], int(head[t, 3]), q[t], res[t], flags[t]
            )


class FamilyPipeline:
    """
    One family's compiled copies of the pipeline (module doc), each compiled on first call.

    ``point`` and ``pose``: one target; ``rows``: a range of a batch's rows (:func:`_stage_rows`,
    run by :meth:`Plan.solve_rows` on the batch threads).  ``refined_point``, ``refined_pose``
    and ``refined_rows``: the same for a plan of the chain's idealized copy, whose candidates are
    refined on the chain (:func:`_refined`); an exact chain's entry points compile no refinement.
    """

    def __init__(self, code):
        tag = FAMILIES[code].name
        self.family = tag
        self.words = FAMILIES[code].words
        self.point, self.pose, self.rows = _entry_points(code, tag, _as_found)
        self.refined_point, self.refined_pose, self.refined_rows = _entry_points(
            code, f'{tag}_refined', _refined
        )
        self.announced = set()  # ids of the entry points announce has checked

    def announce(self, dispatcher):
        """
        Say that ``dispatcher`` (one of this family's entry points) compiles, if it will.

        It will when this process has not compiled or loaded it and the cache holds no entry of
        it (:func:`~ik_core.numerics.jit.say_compiling`).  Checked once per entry point: a later
        call costs a set lookup.
        """
        if id(dispatcher) in self.announced:
            return
        self.announced.add(id(dispatcher))
        seconds = COMPILE_SECONDS.get(self.family)
        if seconds and will_compile(finalize_check):
            seconds += SHARED_COMPILE_SECONDS
        refined = dispatcher in (self.refined_point, self.refined_pose, self.refined_rows)
        if seconds and refined and will_compile(refine_target):
            seconds += REFINE_COMPILE_SECONDS
        say_compiling(dispatcher, f'the family {self.words!r}', seconds)


def _entry_points(code, tag, refine):
    """
    Return family ``code``'s compiled ``(point, pose, rows)`` entry points, named after ``tag``.

    Copies of the stages whose globals bind ``family_candidates`` to the family's kernel and
    ``refine_candidates`` to ``refine``; the copies call one another through that scope, each
    name bound to its copy.  The stages are inlined into the entry points: each is compiled once,
    as part of them, and not as a layer whose linked code the compiler optimizes again.
    """
    scope = dict(globals())
    scope['family_candidates'] = FAMILIES[code].kernel
    scope['refine_candidates'] = refine

    def copy(fn):
        code_ = fn.__code__.replace(
            co_name=f'{fn.__name__}_{tag}', co_qualname=f'{fn.__qualname__}_{tag}'
        )
        twin = types.FunctionType(code_, scope, code_.co_name, fn.__defaults__)
        twin.__module__, twin.__doc__ = fn.__module__, fn.__doc__
        return twin

    for fn in (_stage, _solve_into, _row_status):
        scope[fn.__name__] = inline_kernel(copy(fn))
    for fn in (_solve_point, _solve_pose, _stage_rows):
        scope[fn.__name__] = kernel(copy(fn))
    return scope['_solve_point'], scope['_solve_pose'], scope['_stage_rows']


_PIPELINES = {}


def family_pipeline(code) -> FamilyPipeline:
    """Return the :class:`FamilyPipeline` of family ``code``, made on first use."""
    try:
        return _PIPELINES[code]
    except KeyError:
        return _PIPELINES.setdefault(code, FamilyPipeline(code))


class Plan:
    """
    One chain, solver and option set, packed for its family's pipeline (module doc).

    :meth:`solve` runs one target, :meth:`solve_rows` a batch; both the same compiled stages.
    ``kernel_plan`` is the family's plan of the chain, of its reversed chain (``reverse``), or of
    its idealized copy (``refine``: the candidates refined on ``chain`` before the FK check).
    """

    __slots__ = (
        'blob',
        'n',
        'rows_out',
        'out_size',
        'is_pose',
        'run',
        'rows',
        'solver',
        'reason_text',
        'tolerance',
        'joint_names',
        'direct',
        'reach',
        'r1',
        'bounded',
        'limits',
        'max_branches',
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
        max_branches=MAX_BRANCHES,
        refine=False,
    ):
        a = chain.arrays
        n = FAMILIES[kernel_plan.code].joints
        mode, self.bounded = kernel_limit_mode(a, respect_limits, kernel_plan.rows)
        self.limits = a.limits
        self.max_branches = max_branches
        rows_out = kernel_plan.rows * (a.max_copies if mode == LIMITS_COPIES else 1)
        self.reach = reach_bound(chain)
        far = FAR_FACTOR * self.reach + tolerance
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
            chain.scale,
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
        self.r1 = chain.points[0].copy()
        self.n = n
        self.rows_out = rows_out
        self.out_size = HEADER + rows_out * (n + 2)
        self.is_pose = is_pose
        pipeline = family_pipeline(kernel_plan.code)
        if refine:
            self.run = pipeline.refined_pose if is_pose else pipeline.refined_point
            self.rows = pipeline.refined_rows
        else:
            self.run = pipeline.pose if is_pose else pipeline.point
            self.rows = pipeline.rows
        pipeline.announce(self.run)
        self.solver = solver_name
        self.reason_text = kernel_plan.reason_text
        self.tolerance = tolerance
        self.joint_names = list(chain.joint_names)
        # the user's target is the kernel's (False: an arm with < 6 joints, or a singular target
        # also solved on the refined route)
        self.direct = direct

    def moved(self, consts, axes, points, home):
        """
        Return this plan for a chain of the same family, joints and options in another geometry.

        ``consts`` the family's constants of that chain (as many as this plan's), ``axes``,
        ``points`` (n, 3) and ``home`` (4, 4) its POE arrays, the first axis point the same: a
        held middle joint's remaining chain at another value
        (:class:`~ik_core.held_joints.MiddleHold`), with no :class:`~ik_core.model.chain.Chain`
        built.  The far limit is the moved chain's reach bound's; the size kept ([13]) is read
        only by the refined entry points, which a moved plan (the chain's own family) does not run.
        """
        twin = object.__new__(Plan)
        for name in Plan.__slots__:
            setattr(twin, name, getattr(self, name))
        n, m = self.n, consts.size
        assert m == int(self.blob[10])
        blob = self.blob.copy()
        twin.reach = reach_of(points, home)
        blob[6] = FAR_FACTOR * twin.reach + self.tolerance
        o = _FIXED
        blob[o:o + m] = consts
        o += m
        blob[o:o + 3 * n] = axes.ravel()
        blob[o + 3 * n:o + 6 * n] = points.ravel()
        blob[o + 6 * n:o + 6 * n + 16] = home.ravel()
        blob.setflags(write=False)
        twin.blob = blob
        return twin

    def solve(self, target):
        """
        Return the :class:`Solution` for a C-contiguous float64 target of this plan's kind.

        None for a target that is not finite or not rigid (:func:`ik_core.solve` raises, naming
        the value); one beyond reach by far gets no branch and its reason.
        """
        out = np.empty(self.out_size)
        count = self.run(self.blob, target, out)
        if count < 0 and out[7] != TARGET_FAR:
            return None
        n, R = self.n, self.rows_out
        if count > 0:
            q = out[HEADER:HEADER + count * n].reshape(count, n)
            res = out[HEADER + R * n:HEADER + R * n + count]
            bits = out[HEADER + R * (n + 1):HEADER + R * (n + 1) + count]
            left = 0
            if self.bounded or count > self.max_branches:
                q, res, bits, kept, left = within_bound(
                    self.limits, q[None], res[None], bits[None].astype(np.int64),
                    np.array([count]), self.bounded, self.max_branches,
                )
                m = int(kept[0])
                q, res, bits = q[0, :m], res[0, :m], bits[0, :m]
                left = 0 if left is None else left[0]
            return Solution(q, res, bits, '', self.solver, list(self.joint_names),
                            copies_left_out=left)
        codes = out[:HEADER].tolist()
        return Solution(
            np.empty((0, n)),
            np.empty(0),
            np.empty(0, dtype=np.int64),
            lambda: self.reason(codes, target),  # worded when read: no text for most targets
            self.solver,
            list(self.joint_names),
        )

    def solve_rows(self, poses) -> BatchSolution:
        """
        Return the :class:`BatchSolution` of targets ``poses`` (N, 4, 4) C-contiguous float64.

        A point target is a translation column (:func:`as_poses`).  A row that is not finite, not
        rigid or beyond reach gets no branch and its reason.
        """
        N, n, rows = poses.shape[0], self.n, int(self.blob[2])
        family_pipeline(int(self.blob[0])).announce(self.rows)
        uq = np.empty((N, rows, n))
        ures = np.empty((N, rows))
        uflags = np.empty((N, rows), dtype=np.int64)
        head = np.zeros((N, HEADER))
        count = np.zeros(N, dtype=np.int64)
        run_in_chunks(N, self.rows, self.blob, poses, uq, ures, uflags, head, count)
        K = int(count.max()) if N else 0
        q = np.full((N, K, n), np.nan)
        res = np.full((N, K), np.nan)
        flags = np.zeros((N, K), dtype=np.int64)
        run_in_chunks(N, expand_rows, self.blob, uq, ures, uflags, head, count, q, res, flags)
        q, res, flags, count, left = within_bound(
            self.limits, q, res, flags, count, self.bounded, self.max_branches
        )
        reasons = [''] * N
        for t in np.flatnonzero(count == 0).tolist():
            row = poses[t, :3, 3] if not self.is_pose else poses[t]
            reasons[t] = self.reason(head[t].tolist(), row)
        return BatchSolution(q, count, res, flags, reasons, self.solver, copies_left_out=left)

    def reason(self, codes, target):
        """Word why ``target`` has no branch, from the :data:`HEADER` numbers the kernel wrote."""
        code, d0, d1, n_unique, status, n_finite, best, own = codes
        if own != TARGET_OK:
            return target_words(int(own), np.asarray(target), self.r1, self.reach)
        return no_branch_reason(
            status, n_unique, self.reason_text(int(code), d0, d1), n_finite, best, self.tolerance
        )


def as_poses(targets):
    """
    Return validated targets (N, 3) or (N, 4, 4) as (N, 4, 4) C-contiguous float64.

    A point is a translation column.
    """
    if targets.ndim == 3:
        return np.ascontiguousarray(targets, dtype=np.float64)
    poses = np.zeros((targets.shape[0], 4, 4))
    poses[:, :3, 3] = targets
    return poses
