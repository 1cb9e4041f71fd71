"""
The compiled per-target pipeline, one copy per family, compiled on the family's first use.

Layer 5 of ik_core, above the solvers' registry (:mod:`ik_core.solvers.registry`) and the
finalize kernels (:mod:`ik_core.branches`).

A target goes through its checks (:func:`_target_pose`), :func:`_stage` (the family kernel on
the target or, for a reversed chain, on its inverse, then finalize's FK check, de-duplication and
ordering) and :func:`~ik_core.branches.finalize_expand` (joint limits, 2π copies).  One compiled
function does it for a range of rows, :func:`_solve_rows`: one target is a batch of one row,
expanded at once; a batch runs it over its rows split over the batch threads
(:func:`~ik_core.numerics.jit.run_in_chunks`), then :func:`expand_rows` once its largest branch
count is known (so that no row holds room for every 2π copy of every branch).

Per family
----------
The family kernel is a global name of these functions, ``family_candidates``, and what is done
with its candidates before the FK check another, ``refine_candidates``.  For each family
:func:`family_pipeline` makes copies of them whose globals bind the first to the family's kernel
and the second to :func:`_as_found` (a chain of the family) or :func:`_refined` (a chain near it,
solved on its idealized copy: the refinement is compiled only into those copies), and whose names
carry the family's, so that each has a cache entry of its own.  A chain
therefore compiles only its own family's pipeline and what every family shares (finalize, the FK
check, the numerics it calls), on first use; the other families stay uncompiled.  A family has
one entry point (two with the refined copy), one argument type each: numba optimizes again all
the code an entry point links, so each entry point costs about as much compile time as the
family's kernels themselves.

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
         plan of its idealized copy (which runs the family's refined entry point)
    [14:14+m] the family's constants, then axes (n, 3), points (n, 3), home (4, 4),
    limits (n, 2), each C-ordered: the chain's own (the idealized copy's only in the constants)

The output of a target (a row of ``out``), float64, :data:`HEADER` entries then R·n joint
values, R residuals and R flag masks (exact in float64); R is the plan's output rows (one target,
expanded) or the family's candidate rows (a batch, before :func:`expand_rows`)::

    [0] reason  [1] detail0  [2] detail1  [3] n_unique  [4] status  [5] n_finite  [6] best
    [7] the target's own status (``TARGET_OK``, ``TARGET_NOT_FINITE``, ``TARGET_NOT_RIGID``,
        ``TARGET_FAR``)
    [8] the output rows the target makes, 2π copies included (-1: the target was refused)

Targets (``targets``): (N, 3) points or (N, 16) poses, row-major, C-contiguous writeable
float64 (:func:`kernel_rows`): every caller's type is the one the entry point is compiled for.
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
from .shared_stages import start_shared_stages_compile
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

HEADER = 9
# seconds a family's kernels take to compile, for the announcement of a compile: measured by
# ``python -m ik_core warmup`` on an empty cache (2-core machine, two families at a time), with
# the kernels every family shares compiled already; the first family on an empty cache also
# compiles those (finalize_check, finalize_expand, the quartic numerics: SHARED_COMPILE_SECONDS)
COMPILE_SECONDS = {
    'pieper_3r': 8,
    'cga_3r': 13,
    'pk_3r_intersecting_12': 3,
    'pk_3r_intersecting_23': 3,
    'dq_3r': 3,
    'pk_3r_parallel_23': 3,
    'pk_wrist_intersecting_12': 4,
    'cga_spherical_wrist': 7,
    'pieper_spherical_wrist': 4,
    'pk_wrist_intersecting_23': 4,
    'dq_spherical_wrist': 8,
    'pk_wrist_parallel_23': 4,
    'general_6r': 40,
    'pk_three_parallel_56_intersecting': 5,
    'pk_three_parallel_56_skew': 8,
    'planar_2r': 6,
    'planar_3r': 4,
    'yaw_pitch_4': 5,
    'yaw_pitch_5': 5,
    'pan_tilt_2r': 3,
    'position_roll_4': 8,
}
SHARED_COMPILE_SECONDS = 8
# a family's refined entry point also compiles the refinement (refine_target: the Jacobian, an LU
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


def _stage_into(blob, pose, check, row, R, expand, flags):
    """
    :func:`_stage` for a checked target ``pose`` into ``row`` (one row of the output).

    ``R`` the rows ``row`` holds; with ``expand`` also :func:`finalize_expand` (joint limits,
    2π copies) in place.  ``flags`` (R,) int64 scratch.  Returns the output rows the target makes.
    """
    n, mode = int(blob[1]), int(blob[4])
    q = row[HEADER:HEADER + R * n].reshape((R, n))
    res = row[HEADER + R * n:HEADER + R * n + R]
    count = _stage(blob, pose, check, q, res, flags, row)
    kept = int(row[3])  # the distinct branches, before the limits and the copies
    if expand:
        finalize_expand(_chain(blob)[3], mode, q, res, flags, kept, q, res, flags)
        kept = count
    base = HEADER + R * (n + 1)
    for k in range(kept):
        row[base + k] = flags[k]
    return count


@kernel
def _target_pose(blob, target, pose):
    """
    Return a target row's own status, with its pose written into ``pose`` (4, 4).

    ``target``: a point (3,), or a pose (16,) row-major; a point is a translation column (the
    rotation zero).  A point's check is its finiteness, a pose's :func:`pose_check` (only its
    translation's finiteness for a point plan), then the far test.
    """
    if target.shape[0] == 3:
        st = point_check(target)
        pose[:, :] = 0.0
        pose[0, 3], pose[1, 3], pose[2, 3] = target[0], target[1], target[2]
    else:
        for i in range(4):
            for j in range(4):
                pose[i, j] = target[4 * i + j]
        st = TARGET_OK
        if int(blob[11]) != CHECK_POINT:
            st = pose_check(pose)
        else:
            for k in range(3):
                if not math.isfinite(pose[k, 3]):
                    st = TARGET_NOT_FINITE
    if st != TARGET_OK:
        return st
    if not _near(blob, pose[0, 3], pose[1, 3], pose[2, 3]):
        return TARGET_FAR
    return TARGET_OK


def _solve_rows(blob, targets, out, expand, lo, hi):
    """
    Rows ``lo … hi − 1`` of ``targets`` through the pipeline into the same rows of ``out``.

    The one entry point of a family: one target is a batch of one row.  ``targets`` (N, 3)
    points or (N, 16) row-major poses; ``out`` (N, ``HEADER`` + R·(n + 2)) in the layout of the
    module doc.  With ``expand`` a row holds R = the plan's output rows (limits and 2π copies
    applied here); without, the family's candidate rows, expanded by :func:`expand_rows` once
    the batch's largest count is known.  Returns row ``lo``'s output rows (-1: its target was
    refused, ``out[lo, 7]`` says why).
    """
    R = int(blob[3]) if expand else int(blob[2])
    check = int(blob[11])
    pose = np.zeros((4, 4))
    flags = np.empty(R, dtype=np.int64)
    first = -1
    for t in range(lo, hi):
        row = out[t]
        st = _target_pose(blob, targets[t], pose)
        row[7] = st
        count = -1
        if st == TARGET_OK:
            count = _stage_into(blob, pose, check, row, R, expand, flags)
        row[8] = count
        if t == lo:
            first = count
    return first


@kernel
def expand_rows(blob, packed, q, res, flags, lo, hi):
    """
    Rows ``lo … hi − 1`` of a batch's unexpanded output ``packed`` into ``q``, ``res``, ``flags``.

    ``packed`` (N, ``HEADER`` + rows·(n + 2)) as :func:`_solve_rows` writes it without
    ``expand``; ``q`` (N, K, n), ``res`` (N, K), ``flags`` (N, K).  :func:`finalize_expand`
    (joint limits, 2π copies) of each row; every family shares this kernel.
    """
    n, rows, mode = int(blob[1]), int(blob[2]), int(blob[4])
    limits = _chain(blob)[3]
    uflags = np.empty(rows, dtype=np.int64)
    for t in range(lo, hi):
        row = packed[t]
        if row[8] > 0:
            kept = int(row[3])
            base = HEADER + rows * (n + 1)
            for k in range(kept):
                uflags[k] = np.int64(row[base + k])
            finalize_expand(
                limits,
                mode,
                row[HEADER:HEADER + rows * n].reshape((rows, n)),
                row[HEADER + rows * n:HEADER + rows * n + rows],
                uflags,
                kept,
                q[t],
                res[t],
                flags[t],
            )


class FamilyPipeline:
    """
    One family's compiled copies of the pipeline (module doc), each compiled on first call.

    ``run``: :func:`_solve_rows` of a chain of the family, for one target and for a batch's
    rows alike; ``refined_run``: the same for a plan of the chain's idealized copy, whose
    candidates are refined on the chain (:func:`_refined`).  An exact chain's entry point
    compiles no refinement.
    """

    def __init__(self, code):
        tag = FAMILIES[code].name
        self.family = tag
        self.words = FAMILIES[code].words
        self.run = _entry_point(code, tag, _as_found)
        self.refined_run = _entry_point(code, f'{tag}_refined', _refined)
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
        if will_compile(dispatcher):
            start_shared_stages_compile()  # on another core, while this one compiles the family
        seconds = COMPILE_SECONDS.get(self.family)
        if seconds and will_compile(finalize_check):
            seconds += SHARED_COMPILE_SECONDS
        if seconds and dispatcher is self.refined_run and will_compile(refine_target):
            seconds += REFINE_COMPILE_SECONDS
        say_compiling(dispatcher, f'the family {self.words!r}', seconds)


def _entry_point(code, tag, refine):
    """
    Return family ``code``'s compiled :func:`_solve_rows`, named after ``tag``.

    A copy of the stages whose globals bind ``family_candidates`` to the family's kernel and
    ``refine_candidates`` to ``refine``; the copies call one another through that scope, each
    name bound to its copy.  The stages are inlined into the one entry point, so that the
    family's code is typed once and its linked kernels optimized once more, in it: every entry
    point re-optimizes all the code it links (numba links callees' modules into the caller's
    and optimizes the whole), which is why one target and a batch share it.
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

    for fn in (_stage, _stage_into):
        scope[fn.__name__] = inline_kernel(copy(fn))
    scope['_solve_rows'] = kernel(copy(_solve_rows))
    return scope['_solve_rows']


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
        self.run = pipeline.refined_run if refine else pipeline.run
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
        only by the refined entry point, which a moved plan (the chain's own family) does not run.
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
        out2 = np.empty((1, self.out_size))
        count = self.run(self.blob, target.reshape(1, -1), out2, True, 0, 1)
        out = out2[0]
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

    def solve_rows(self, targets) -> BatchSolution:
        """
        Return the :class:`BatchSolution` of ``targets``: (N, 3) points or (N, 4, 4) poses.

        C-contiguous, writeable float64 (:func:`kernel_rows`).  A row that is not finite, not
        rigid or beyond reach gets no branch and its reason.
        """
        N, n, rows = targets.shape[0], self.n, int(self.blob[2])
        flat = targets.reshape(N, 3 if targets.ndim == 2 else 16)
        packed = np.empty((N, HEADER + rows * (n + 2)))
        run_in_chunks(N, self.run, self.blob, flat, packed, False)
        count = packed[:, 8].astype(np.int64)
        np.maximum(count, 0, out=count)
        K = int(count.max()) if N else 0
        q = np.full((N, K, n), np.nan)
        res = np.full((N, K), np.nan)
        flags = np.zeros((N, K), dtype=np.int64)
        run_in_chunks(N, expand_rows, self.blob, packed, q, res, flags)
        q, res, flags, count, left = within_bound(
            self.limits, q, res, flags, count, self.bounded, self.max_branches
        )
        reasons = [''] * N
        for t in np.flatnonzero(count == 0).tolist():
            row = targets[t] if targets.ndim == 2 or self.is_pose else targets[t, :3, 3]
            reasons[t] = self.reason(packed[t, :HEADER].tolist(), row)
        return BatchSolution(q, count, res, flags, reasons, self.solver, copies_left_out=left)

    def reason(self, codes, target):
        """Word why ``target`` has no branch, from the :data:`HEADER` numbers the kernel wrote."""
        code, d0, d1, n_unique, status, n_finite, best, own, _ = codes
        if own != TARGET_OK:
            return target_words(int(own), np.asarray(target), self.r1, self.reach)
        return no_branch_reason(
            status, n_unique, self.reason_text(int(code), d0, d1), n_finite, best, self.tolerance
        )


def kernel_rows(targets):
    """
    Return validated targets (N, 3) or (N, 4, 4) as the kernel takes them.

    C-contiguous, writeable, native float64: the array itself when it is one (no copy), else
    a copy (every type then runs the one compiled specialization).
    """
    if (
        targets.dtype == np.float64
        and targets.flags.c_contiguous
        and targets.flags.writeable
        and targets.dtype.isnative
    ):
        return targets
    return np.array(targets, dtype=np.float64, order='C')
