"""
The public entry points ``solve`` and ``solve_batch``.

Both check the options and choose the solver (``"auto"`` by structure), then run the chain's
:class:`~ik_core.pipeline.Plan`, made once per chain and option set: one target is one call into
its family's compiled pipeline (the target's checks, the family kernel, then FK validation,
de-duplication, joint limits and ordering), a batch the same stages over its rows.  Any target
type (a list, a tuple, an array of any layout) is copied into the kernels' array type first.
Held joints are solved on the chain that remains (:mod:`ik_core.held_joints`: a held end joint
moves the target, a held middle joint the plan); arms with fewer than six joints by their
canonical targets (:mod:`ik_core.short_arms`), or on virtual joints
(:mod:`ik_core.augmented_route`).  A near-degenerate chain is solved on its idealized copy and
refined on the true chain (:mod:`ik_core.refined_route`).  A chain with mimic joints is solved as
its free chain, and the branches with each mimic joint at its master's value kept
(:mod:`ik_core.mimic_route`).  The options are checked once, into a
:class:`~ik_core.options.SolveOptions` every route takes.
"""

from __future__ import annotations

import numpy as np

from .augmented_route import solve_augmented
from .branches import BatchSolution, Solution
from .errors import UnsupportedChain
from .flags import DOUBLE_ROOT
from .held_joints import (
    end_hold,
    full_batch,
    full_solution,
    held_columns,
    hold,
    is_recent_hold,
    middle_hold,
)
from .mimic_route import coupled_batch, coupled_solution, free_fixed_joints
from .model.chain import LIMIT_TOLERANCE
from .options import DEFAULT_POSITION_TOLERANCE, solve_options
from .pipeline import kernel_rows, Plan
from .reasons import Reason, ReasonCode
from .refined_route import complete_singular_rows
from .short_arms import (
    apply_partial_pose,
    apply_partial_pose_batch,
    convert,
    DEFAULT_PARTIAL_POSE,
    short_arm_family,
)
from .solvers import choose_solver, DEFAULT_STRUCTURE_TOLERANCE
from .solvers.base import (
    batch_kind,
    pose_check,
    TARGET_OK,
    validate_target_rows,
    validate_targets,
)
from .turn_copies import MAX_BRANCHES

__all__ = ['DEFAULT_POSITION_TOLERANCE', 'solve', 'solve_batch']


def _run(chain, targets, opts, batch, kind=None):
    """
    Solve ``targets`` (N, 3) or (N, 4, 4) of ``kind``, or validate them first (``kind`` None).

    A batch's rows that cannot be solved get no branch and their reason; ``kind`` None (one target,
    or a strict batch) raises for the first.
    """
    kind, arr = validate_targets(targets, batch=batch) if kind is None else (kind, targets)
    choice = choose_solver(chain, opts.solver, opts.structure_tolerance)
    s = choice.solver
    if choice.augmented:
        if kind != s.target_kind(choice.chain):
            raise UnsupportedChain(
                'auto',
                f'a {chain.n}-joint arm off the short-arm families takes '
                f'{s.target_kind(choice.chain)} targets it reaches exactly, not a {kind}',
            )
        return solve_augmented(chain, arr, choice, opts, batch, _run)
    if kind != s.target_kind(chain):
        raise UnsupportedChain(
            s.name, f'a {chain.n}-joint chain takes {s.target_kind(chain)} targets, not a {kind}'
        )
    out = _plan(chain, opts).solve_rows(kernel_rows(arr))
    if choice.singular is not None:
        complete_singular_rows(chain, arr, _choice_plan(chain, choice.singular, opts), out)
    return out if batch else [out[0]]


def _short_arm(chain, opts):
    """
    Return the chain's family if the chosen solver runs it as an arm with < 6 joints.

    Else None.
    """
    family = short_arm_family(chain)
    if (
        family is None
        or choose_solver(chain, opts.solver, opts.structure_tolerance).name != 'paden_kahan'
    ):
        return None
    return family


def solve(
    chain,
    target,
    solver='auto',
    respect_limits=True,
    position_tolerance=DEFAULT_POSITION_TOLERANCE,
    structure_tolerance=DEFAULT_STRUCTURE_TOLERANCE,
    partial_pose=DEFAULT_PARTIAL_POSE,
    fixed_joints=None,
    max_branches=MAX_BRANCHES,
) -> Solution:
    """
    Return every IK branch for one target, in the base frame.

    An unreachable target is not an error: it gives zero branches and ``reason``.  3-joint
    chains take points, 6-joint chains poses.  Arms with fewer than six joints take the
    components they control (:mod:`ik_core.short_arms`): an
    :class:`~ik_core.short_arms.ArmTarget`, or a pose (a point for the 2R arm) of which those
    components are used.

    Parameters
    ----------
    chain : Chain
        The arm.
    target : array_like, shape (3,) or (4, 4), or ArmTarget
        A point (m) or a rigid pose in the base frame.
    solver : str
        A name in :data:`ik_core.SOLVERS`, or ``"auto"`` (see
        :func:`~ik_core.solvers.choose_solver`).
    respect_limits : bool
        Keep the branches inside the joint limits (every copy ``q + 2πk`` inside them); with
        False, every branch with its angles wrapped to (-π, π].
    position_tolerance : float
        The FK check: a branch is kept when its residual is at most this (m, and rad for the
        rotation of a pose); finite and > 0.
    structure_tolerance : float
        How far (relative to the robot's size, and in radians) a chain may miss a solvable
        family and still be solved on its idealized geometry plus refinement; finite and >= 0.
    partial_pose : {'closest', 'reject'}
        Arms with fewer than six joints: keep the branches closest to the given pose
        (``offset`` says how far), or only those that reproduce it.
    fixed_joints : dict, optional
        {joint name or 0-based index: radians}: hold those joints and solve the joints that
        remain (a 7-joint arm: hold one, six remain and take poses); the branches are full
        vectors with the held joints at their values (:mod:`ik_core.held_joints`).
    max_branches : int
        The most branches one target gets, 2π copies included (joints that turn more than once:
        every branch first once, then twice, …; ``copies_left_out`` counts the rest); an integer
        from 1 to 65536.

    Returns
    -------
    Solution
        ``q`` (k, n) radians, every branch found; ``residual`` (k,) the FK error of each;
        ``flags`` per branch; ``reason`` why there are none; ``offset`` (k, 2) for arms with
        fewer than six joints.

    Raises
    ------
    ValueError
        For a target of the wrong shape, with a NaN or infinite value, or a pose that is not
        rigid; for a tolerance that is NaN, infinite or negative (``position_tolerance`` also
        0); the message has the offending value.
    UnsupportedChain
        When the solver cannot handle the chain, and for a 7-joint chain without
        ``fixed_joints`` (naming the joints that may be held).

    """
    opts = solve_options(
        solver, respect_limits, position_tolerance, structure_tolerance, partial_pose, max_branches
    )
    if chain.mimic:
        free = _solve_held(chain.free, target, opts, free_fixed_joints(chain, fixed_joints))
        return coupled_solution(chain, free, target, opts)
    return _solve_held(chain, target, opts, fixed_joints)


def _solve_held(chain, target, opts, fixed_joints):
    """:func:`solve` of a chain with no mimic joint, its options checked."""
    if fixed_joints:
        out = _end_held(chain, target, fixed_joints, opts)
        if out is None:
            out = _middle_held(chain, target, fixed_joints, opts)
        if out is not None:
            return out
        held, sub = hold(chain, fixed_joints, opts)
        return full_solution(chain, held, _solve(sub, target, opts))
    return _solve(chain, target, opts)


def _solve(chain, target, opts):
    """:func:`solve` of a chain with no held joint, its options checked."""
    plan = _plan(chain, opts)
    if plan is not None and plan.direct:
        arr = _kernel_target(target, plan.is_pose)
        if arr is not None:
            out = plan.solve(arr)
            if out is not None:
                return out
    family = _short_arm(chain, opts)
    if family is not None:
        canonical, given = convert(chain, family, target, batch=False)
        out = _run(chain, canonical, opts, batch=False)[0]
        if given is not None:
            apply_partial_pose(chain, family, out, *given, opts.partial_pose,
                               opts.position_tolerance)
        out.joint_names = list(chain.joint_names)
        return out
    out = _run(chain, target, opts, batch=False)[0]
    out.joint_names = list(chain.joint_names)
    return out  # a Solution (a BatchSolution's item or the single-target fast path's)


def _end_held(chain, target, fixed_joints, opts):
    """
    :func:`solve` of a pose with the first or last joint held, by moving the pose (EndHold).

    None where that does not apply (another hold, a point target, a target the kernels refuse):
    the general route of held joints answers then, with its own words.
    """
    end = end_hold(chain, fixed_joints, opts)
    if end is None:
        return None
    held, eh = end
    plan = _plan(eh.sub, opts)
    arr = _kernel_target(target, True)
    if plan is None or not plan.direct or not plan.is_pose or arr is None:
        return None
    if pose_check(arr) != TARGET_OK:
        return None
    out = plan.solve(eh.target(held[eh.joint], arr))
    return None if out is None else full_solution(chain, held, out)


def _middle_held(chain, target, fixed_joints, opts):
    """
    :func:`solve` of a pose with a middle joint of a 7-joint arm held (MiddleHold).

    None where that does not apply (another hold or choice, a target the kernels refuse, a
    singular target of a near-family chain) and for a value :func:`hold` keeps (its plan made
    already, for any solver): the general route of held joints answers then.
    """
    if is_recent_hold(chain, fixed_joints, opts):
        return None  # a value held again: hold()'s chain and plan are made
    arr = _kernel_target(target, True)
    mid = middle_hold(chain, fixed_joints, opts) if arr is not None else None
    if mid is None or pose_check(arr) != TARGET_OK:
        return None
    held, plan, singular = mid
    out = plan.solve(arr)
    if out is None or singular and (out.count == 0 or np.any(out.flag_bits & DOUBLE_ROOT)):
        return None
    return full_solution(chain, held, out)


def _kernel_target(target, is_pose):
    """
    ``target`` as the array type the single-target kernels are compiled for, or None.

    That type is a C-contiguous, writeable, native float64 array of shape (4, 4) or (3,); any
    other array, list or tuple is copied into one (a fraction of a microsecond), so every
    target type takes the compiled path.  None: not such a shape (the Python path words why).
    """
    shape = (4, 4) if is_pose else (3,)
    if (
        type(target) is np.ndarray
        and target.dtype == np.float64
        and target.flags.c_contiguous
        and target.flags.writeable
        and target.dtype.isnative
    ):
        return target if target.shape == shape else None
    try:
        arr = np.array(target, dtype=np.float64)
    except (TypeError, ValueError):
        return None
    return arr if arr.shape == shape else None


def _plan(chain, opts):
    """
    Return the chain's :class:`~ik_core.pipeline.Plan` for the options ``opts``, made on first use.

    None where :func:`solve` takes the Python path for every target: a solver choice that appends
    virtual joints, or one that raises (the Python path raises it, after the target's own checks).
    An arm with fewer than six joints has a plan for its canonical targets (``direct`` False:
    :func:`solve` converts its target first).
    """
    plans = chain.cache.single_plans
    try:
        return plans[opts]
    except KeyError:
        pass
    try:
        choice = choose_solver(chain, opts.solver, opts.structure_tolerance)
    except UnsupportedChain:
        return None
    plan = plans[opts] = None if choice.augmented else _choice_plan(chain, choice, opts)
    return plan


def _choice_plan(chain, choice, opts):
    """
    Return the :class:`~ik_core.pipeline.Plan` of a :class:`~ik_core.solvers.SolverChoice`.

    Kept per chain, choice and options (a near-family chain's ``singular`` choice has one too).
    """
    s = choice.solver
    # not direct: the target is converted first (a short arm), or a singular one also takes the
    # refined plan (the general elimination on a near-family chain: complete_singular_rows)
    direct = (
        short_arm_family(chain) is None or s.name != 'paden_kahan'
    ) and choice.singular is None
    return chain.cache.get(
        'choice_plans',
        (id(choice), opts),  # the entry keeps the choice: its id stays its own
        lambda: (choice, Plan(
            chain,
            s.kernel_plan(choice.chain),
            s.target_kind(choice.chain) == 'pose',
            opts.respect_limits,
            opts.position_tolerance,
            s.name,
            direct,
            choice.reversed,
            opts.max_branches,
            choice.refine,
        )),
    )[1]


def solve_batch(
    chain,
    targets,
    solver='auto',
    respect_limits=True,
    position_tolerance=DEFAULT_POSITION_TOLERANCE,
    structure_tolerance=DEFAULT_STRUCTURE_TOLERANCE,
    strict=False,
    partial_pose=DEFAULT_PARTIAL_POSE,
    fixed_joints=None,
    max_branches=MAX_BRANCHES,
) -> BatchSolution:
    """
    Return every branch for N targets: the same branches as :func:`solve`, target by target.

    A row that cannot be solved (NaN or infinite values, a pose that is not rigid) gets zero
    branches and its reason in ``reasons``, like an unreachable one, and the other rows are
    solved.  An empty batch, (0, 3) or (0, 4, 4), gives an empty result (K = 0).

    Parameters
    ----------
    chain : Chain
        The arm.
    targets : array_like, shape (N, 3) or (N, 4, 4)
        Points (m) or rigid poses in the base frame.
    solver : str
        A name in :data:`ik_core.SOLVERS`, or ``"auto"`` (see
        :func:`~ik_core.solvers.choose_solver`).
    respect_limits : bool
        Keep the branches inside the joint limits (every copy ``q + 2πk`` inside them); with
        False, every branch with its angles wrapped to (-π, π].
    position_tolerance : float
        The FK check: a branch is kept when its residual is at most this (m, and rad for the
        rotation of a pose); finite and > 0.
    structure_tolerance : float
        How far (relative to the robot's size, and in radians) a chain may miss a solvable
        family and still be solved on its idealized geometry plus refinement; finite and >= 0.
    partial_pose : {'closest', 'reject'}
        Arms with fewer than six joints: keep the branches closest to the given pose
        (``offset`` says how far), or only those that reproduce it.
    fixed_joints : dict, optional
        {joint name or 0-based index: radians}: hold those joints and solve the joints that
        remain (a 7-joint arm: hold one, six remain and take poses); the branches are full
        vectors with the held joints at their values.  A value is one number for every target
        or an array of one per target (N,): the first or last joint held that way moves each
        pose by its own value and solves the batch at once; other joints are solved in groups
        of equal values.
    strict : bool
        Raise ``ValueError`` for the first row that cannot be solved, as :func:`solve` does.
    max_branches : int
        The most branches one target gets, 2π copies included (joints that turn more than once:
        every branch first once, then twice, …; ``copies_left_out`` counts the rest); an integer
        from 1 to 65536.

    Returns
    -------
    BatchSolution
        ``q`` (N, K, n) radians, NaN-padded; ``count`` (N,) branches per target; ``residual``
        (N, K); ``flag_bits`` (N, K); ``reasons`` (N,); ``offset`` (N, K, 2) for arms with fewer
        than six joints.

    Raises
    ------
    ValueError
        For a batch of the wrong shape, a bad tolerance, or (``strict=True``) a bad row.
    UnsupportedChain
        As :func:`solve`.

    """
    opts = solve_options(
        solver, respect_limits, position_tolerance, structure_tolerance, partial_pose, max_branches
    )
    return _batch(chain, targets, opts, strict, fixed_joints)


def _batch(chain, targets, opts, strict, fixed_joints=None):
    """:func:`solve_batch` with its options checked."""
    if chain.mimic:
        free = _batch(chain.free, targets, opts, strict, free_fixed_joints(chain, fixed_joints))
        return coupled_batch(chain, free, _target_rows(targets, len(free)), opts)
    columns = held_columns(fixed_joints, targets)
    if columns is not None:
        return _solve_batch_held_columns(chain, targets, columns, opts, strict)
    if fixed_joints:
        end = end_hold(chain, fixed_joints, opts)
        poses = np.asarray(targets, dtype=np.float64) if end is not None else None
        if poses is not None and poses.ndim == 3 and poses.shape[1:] == (4, 4):
            held, eh = end
            return _end_held_batch(chain, poses, eh, held[eh.joint], opts, strict)
        out = _middle_held_batch(chain, targets, fixed_joints, opts, strict)
        if out is not None:
            return out
        held, sub = hold(chain, fixed_joints, opts)
        return full_batch(chain, held, _batch(sub, targets, opts, strict))
    family = _short_arm(chain, opts)
    if family is not None:
        canonical, (kind, given) = convert(chain, family, targets, batch=True)
        out = _solve_batch(chain, canonical, opts, strict)
        return apply_partial_pose_batch(
            chain, family, out, kind, given, opts.partial_pose, opts.position_tolerance
        )
    return _solve_batch(chain, targets, opts, strict)


def _target_rows(targets, count):
    """Return the rows of a batch as float arrays where they are numbers, else ``count`` Nones."""
    try:
        rows = np.asarray(targets, dtype=np.float64)
    except (TypeError, ValueError):
        return [None] * count
    return rows if rows.shape[:1] == (count,) else [None] * count


def _end_held_batch(chain, poses, eh, value, opts, strict):
    """
    :func:`solve_batch` of ``poses`` with the first or last joint (``eh``) held at ``value``.

    ``value`` one number or one per pose (N,): each pose is moved by its value
    (:class:`~ik_core.held_joints.EndHold`) and the batch solved once on the remaining chain.
    """
    bad = {} if strict else validate_target_rows(poses)[2]
    if strict:
        validate_targets(poses, batch=True)
    out = _solve_batch(eh.sub, eh.targets(value, np.ascontiguousarray(poses)), opts, strict)
    for i, reason in bad.items():  # worded with the given values, not the moved ones
        out.reasons[i] = reason
    return full_batch(chain, {eh.joint: value}, out)


def _middle_held_batch(chain, targets, fixed_joints, opts, strict):
    """
    :func:`solve_batch` of poses with a middle joint of a 7-joint arm held (MiddleHold).

    The batch runs on the moved plan; a row with a double root or no branch of a near-family
    chain is solved again on the remaining chain (:func:`hold`'s route), as :func:`solve` does.
    None where that does not apply (as :func:`_middle_held`).
    """
    poses = np.asarray(targets, dtype=np.float64)
    if poses.ndim != 3 or poses.shape[1:] != (4, 4):
        return None
    mid = middle_hold(chain, fixed_joints, opts)
    if mid is None:
        return None
    held, plan, singular = mid
    if strict:
        validate_targets(poses, batch=True)
    out = plan.solve_rows(kernel_rows(poses))
    if singular:
        rows = np.flatnonzero((out.count == 0) | np.any(out.flag_bits & DOUBLE_ROOT, axis=1))
        if rows.size:
            sub = hold(chain, fixed_joints, opts)[1]
            out.put_rows(rows, _batch(sub, poses[rows], opts, False))
    return full_batch(chain, held, out)


def _solve_batch_held_columns(chain, targets, columns, opts, strict):
    """
    :func:`solve_batch` with a held value per target (``columns``: {joint key: (N,) radians}).

    One joint, the first or last, and pose targets: each pose moved by its own held value
    (:class:`~ik_core.held_joints.EndHold`) and the batch solved once on the remaining chain.
    Otherwise the targets are solved in groups of equal held values (a middle joint: each group
    on its moved plan).  A group whose values :func:`solve_batch` refuses (outside the joint's
    limits) gets no branch and that reason, unless ``strict``.
    """
    arr = np.asarray(targets, dtype=np.float64)
    keys = list(columns)
    values = np.stack([columns[k] for k in keys], axis=1)  # (N, held joints)
    if len(keys) == 1 and arr.ndim == 3 and arr.shape[1:] == (4, 4) and len(arr):
        end = end_hold(chain, {keys[0]: float(values[0, 0])}, opts._replace(respect_limits=False))
        if end is not None:
            eh = end[1]
            lo, hi = chain.limits[eh.joint].tolist()
            column = values[:, 0]
            inside = (column >= lo - LIMIT_TOLERANCE) & (column <= hi + LIMIT_TOLERANCE)
            if not opts.respect_limits or np.all(inside):
                return _end_held_batch(chain, arr, eh, column, opts, strict)
    groups, which = np.unique(values, axis=0, return_inverse=True)
    out = BatchSolution.empty(len(arr), chain.n, opts.solver)
    for g, held in enumerate(groups.tolist()):
        rows = np.flatnonzero(which.ravel() == g)
        try:
            part = _batch(chain, arr[rows], opts, strict, dict(zip(keys, held)))
        except (ValueError, UnsupportedChain) as e:
            if strict:
                raise
            part = BatchSolution.empty(len(rows), chain.n, opts.solver)
            part.reasons = [Reason(ReasonCode.REFUSED, str(e))] * len(rows)
        out.solver = part.solver
        out.put_rows(rows, part)
    return out


def _solve_batch(chain, targets, opts, strict):
    """:func:`solve_batch` of checked options, its targets as the solver's kernel takes them."""
    if strict:
        kind, arr = validate_targets(targets, batch=True)
    else:
        arr = np.asarray(targets, dtype=np.float64)
        kind = batch_kind(arr)
    return _run(chain, arr, opts, True, kind)
