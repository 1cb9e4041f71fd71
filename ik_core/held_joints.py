"""
``fixed_joints`` of :func:`ik_core.solve`.

Hold joints, solve the chain that remains, give full vectors back.

The chain of the free joints is :func:`ik_core.model.held.held_chain`'s (the held joints'
transforms moved past the later joints); it is solved by whichever solver supports it,
reversed included.  With the first or the last joint held, a pose target moves instead
(:class:`EndHold`): one remaining chain serves every held value.  With a middle joint of a 7-joint
arm held, the remaining chain at each value is computed in compiled code and solved on a plan
moved to it (:class:`MiddleHold`): one chain and plan per structure of the remaining chain, not
per value.  Its branches come back as
full vectors of the chain, the held joints at their values, and its flags in the chain's joint
numbers.  With ``respect_limits`` a held
value outside its joint's limits is a ``ValueError``.  A hold that leaves a chain no solver
supports, or a degenerate one (:func:`~ik_core.solvers.redundancy.degenerate_6r`), raises
``UnsupportedChain`` with the reason, and the joints that may be held instead on a 7-joint
arm (:mod:`ik_core.solvers.redundancy`).
"""

from __future__ import annotations

from functools import partial

import numpy as np

from .branches import BatchSolution, Solution
from .errors import UnsupportedChain
from .flags import remap_joint_flags
from .model.chain import LIMIT_TOLERANCE
from .model.held import (
    end_held_target,
    end_hold_constants,
    free_indices,
    held_arrays,
    HELD_CACHE_SIZE,
    held_chain,
    held_indices,
    held_structure,
)
from .pipeline import Plan
from .solvers import choose_solver, GENERAL_FROM, REFINE_DEVIATION
from .solvers.general import general_constants_of, PAIR_TOL
from .solvers.redundancy import degenerate_6r, holdable_words
from .text import shorten


class EndHold:
    """
    The first or last joint held, for every value: the remaining chain, and how a target moves.

    :mod:`ik_core.model.held`'s module doc: the remaining chain is the chain at value 0, and a pose
    target moves by :func:`~ik_core.model.held.end_held_target`; a new held value makes no new
    chain, solver choice or plan.
    """

    __slots__ = ('joint', 'sub', 'consts', 'first')

    def __init__(self, chain, joint, sub):
        self.joint = joint
        self.sub = sub
        self.consts = end_hold_constants(chain, joint)
        self.first = joint == 0

    def target(self, value, pose):
        """Return the remaining chain's target for ``pose`` (4, 4) with the joint at ``value``."""
        out = np.empty((4, 4))
        end_held_target(self.consts, self.first, value, pose, out)
        return out

    def targets(self, value, poses):
        """:meth:`target` for every pose of ``poses`` (N, 4, 4); ``value`` one or (N,)."""
        out = np.empty_like(poses)
        values = np.broadcast_to(np.asarray(value, dtype=np.float64), (poses.shape[0],))
        for i in range(poses.shape[0]):
            end_held_target(self.consts, self.first, float(values[i]), poses[i], out[i])
        return out


class MiddleHold:
    """
    A middle joint held, for every value: one plan per structure of the remaining chain.

    At a held value :func:`~ik_core.model.held.held_arrays` computes the remaining chain and
    :func:`~ik_core.model.held.held_structure` its structure code (which pairs of axes across the
    held joint meet, are parallel, or miss by how much), both compiled.  The first value of each
    structure code chooses the solver on a :class:`~ik_core.model.chain.Chain` as any hold does;
    where that is the general elimination on the chain itself (every makers' 7-joint file held at
    joint 3), the plan is kept and every later value of that code only moves it
    (:meth:`~ik_core.pipeline.Plan.moved`): no chain, choice or plan is built.  Another choice (a
    structured family, refinement, reversal) leaves that code to :func:`hold`'s route.

    ``singular``: the choice also solves singular targets idealized and refined
    (``SolverChoice.singular``): a target with a double root or no branch takes :func:`hold`'s
    route.
    """

    __slots__ = ('chain', 'joint', 'opts', 'mask', 'thresholds', 'templates')

    # structure codes kept per held joint and options
    TEMPLATES = 16

    def __init__(self, chain, joint, opts):
        self.chain = chain
        self.joint = joint
        self.opts = opts
        self.mask = np.zeros(chain.n, dtype=np.bool_)
        self.mask[joint] = True
        # every threshold a structure test of the remaining chain compares with (module doc of
        # ik_core.solvers: exact, general-from and structure tolerance; the general elimination's
        # opening pair; axis_relation's parallel and meeting tests)
        self.thresholds = np.unique(
            [REFINE_DEVIATION, 1e-9, GENERAL_FROM, PAIR_TOL, opts.structure_tolerance]
        )
        self.templates = {}

    def plan(self, value):
        """
        Return ``(plan, singular)`` of the remaining chain at ``value`` (radians), or None.

        None: the code's first value did not choose the general elimination on the chain itself.
        """
        a = self.chain.arrays
        m = self.chain.n - 1
        axes, points, home = np.empty((m, 3)), np.empty((m, 3)), np.empty((4, 4))
        q = np.zeros(self.chain.n)
        q[self.joint] = value
        held_arrays(a.axes, a.points, a.home, self.mask, q, axes, points, home)
        codes = np.empty(self.joint * (m - self.joint), dtype=np.int64)
        scale = held_structure(axes, points, home, self.joint, self.thresholds, codes)
        key = codes.tobytes()
        try:
            template = self.templates[key]
        except KeyError:
            template = self._template(value)
            if len(self.templates) < self.TEMPLATES:
                self.templates[key] = template
        if template is None:
            return None
        plan, shift, singular = template
        return plan.moved(general_constants_of(axes, points, home, scale, shift), axes, points,
                          home), singular

    def _template(self, value):
        opts = self.opts
        sub = held_chain(self.chain, {self.joint: value})
        try:
            choice = choose_solver(sub, opts.solver, opts.structure_tolerance)
        except UnsupportedChain:
            return None
        s = choice.solver
        if s.name != 'general' or choice.refine or choice.reversed or choice.augmented:
            return None
        plan = Plan(sub, s.kernel_plan(sub), True, opts.respect_limits, opts.position_tolerance,
                    s.name, max_branches=opts.max_branches)
        return plan, s.arrangement(sub), choice.singular is not None


def middle_hold(chain, fixed_joints, opts):
    """
    Return ``(held {index: value}, plan, singular)`` when ``fixed_joints`` holds a middle joint.

    ``plan`` and ``singular`` :meth:`MiddleHold.plan`'s at the held value.  Else None: another
    hold, a chain that is not a 7-joint one (six joints remain, the elimination's), a value
    outside the joint's limits with ``respect_limits`` (:func:`hold` refuses it, in its words),
    or a structure whose choice is not the elimination.  ``opts`` a
    :class:`~ik_core.options.SolveOptions`.
    """
    if not hasattr(fixed_joints, 'items') or len(fixed_joints) != 1 or chain.n != 7:
        return None
    try:
        held = held_indices(chain, fixed_joints)
    except ValueError:
        return None
    (joint, value), = held.items()
    if joint in (0, chain.n - 1):
        return None
    if opts.respect_limits:
        lo, hi = chain.limits[joint].tolist()
        if not lo - LIMIT_TOLERANCE <= value <= hi + LIMIT_TOLERANCE:
            return None
    moved = chain.cache.get(
        'middle_holds', (joint, opts), lambda: MiddleHold(chain, joint, opts)
    ).plan(value)
    return None if moved is None else (held, *moved)


def held_columns(fixed_joints, targets):
    """
    Return ``fixed_joints`` as {key: (N,) radians} when a value is one per target, else None.

    ``targets`` the batch (its first axis N).  ``ValueError`` naming the key for an array of
    another length or of values that are not finite.
    """
    if not hasattr(fixed_joints, 'items') or not any(
        np.ndim(v) > 0 for v in fixed_joints.values()
    ):
        return None
    N = np.shape(targets)[0] if np.ndim(targets) else 0
    out = {}
    for key, value in fixed_joints.items():
        try:
            column = np.asarray(value, dtype=np.float64)
        except (TypeError, ValueError):
            raise ValueError(
                f'fixed_joints: the value of {key!r} must be radians, one number or one per '
                f'target, got {shorten(value)}'
            ) from None
        if column.ndim == 0:
            column = np.full(N, float(column))
        if column.shape != (N,):
            raise ValueError(
                f'fixed_joints: the values of {key!r} must be one number or one per target '
                f'({N}), got shape {column.shape}'
            )
        if not np.all(np.isfinite(column)):
            raise ValueError(f'fixed_joints: the values of {key!r} must be finite')
        out[key] = column
    return out


def end_hold(chain, fixed_joints, opts):
    """
    Return ``(held {index: value}, EndHold)`` when ``fixed_joints`` holds the first or last joint.

    Else None.  ``opts`` a :class:`~ik_core.options.SolveOptions`.  The held value is checked (a
    number, inside the limits with ``respect_limits``) on every call; the remaining chain and its
    solver once per joint and options.
    """
    if not hasattr(fixed_joints, 'items') or len(fixed_joints) != 1 or chain.n < 3:
        return None
    held = held_indices(chain, fixed_joints)
    (joint, value), = held.items()
    if joint not in (0, chain.n - 1):
        return None
    if opts.respect_limits:
        _check_limits(chain, held)

    def build():
        sub = _checked_hold(chain, {joint: 0.0}, opts._replace(respect_limits=False))[1]
        return EndHold(chain, joint, sub)

    try:
        return held, chain.cache.get('end_holds', (joint, opts), build)
    except UnsupportedChain:  # refused: hold() words it with the value given
        return None


def hold(chain, fixed_joints, opts):
    """
    ``(held {index: value}, the remaining chain)``, validated and with a solver for it.

    ``opts`` a :class:`~ik_core.options.SolveOptions`.

    The last :data:`~ik_core.model.held.HELD_CACHE_SIZE` holds that passed are kept in
    ``chain.cache.holds`` (a stream of targets at one held value checks it once); one that
    raises is checked, and raises, every time.
    """
    key = _hold_key(fixed_joints, opts)
    check = partial(_checked_hold, chain, fixed_joints, opts)
    if key is None:
        return check()
    return chain.cache.get_recent('holds', key, check, HELD_CACHE_SIZE)


def is_recent_hold(chain, fixed_joints, opts):
    """Return True if :func:`hold` keeps this hold (a value held again: its plan is made)."""
    key = _hold_key(fixed_joints, opts)
    return key is not None and key in chain.cache.holds


def _hold_key(fixed_joints, opts):
    try:
        key = (tuple(fixed_joints.items()), opts)
        hash(key)
    except (AttributeError, TypeError):  # not a mapping, or unhashable: the checks word it
        return None
    return key


def _check_limits(chain, held):
    for i, v in held.items():
        lo, hi = chain.limits[i].tolist()
        if not lo - LIMIT_TOLERANCE <= v <= hi + LIMIT_TOLERANCE:
            raise ValueError(
                f'fixed_joints: {chain.joint_names[i]!r} = {v!r} rad is outside its '
                f'limits [{lo:g}, {hi:g}] rad (respect_limits is on)'
            )


def _checked_hold(chain, fixed_joints, opts):
    held = held_indices(chain, fixed_joints)
    if opts.respect_limits:
        _check_limits(chain, held)
    sub = held_chain(chain, held)
    solver, structure_tolerance = opts.solver, opts.structure_tolerance
    try:
        choose_solver(sub, solver, structure_tolerance)
        reason, name = degenerate_6r(sub), solver
    except UnsupportedChain as e:
        reason, name = e.reason, e.solver
    if reason:
        names = ', '.join(f'{chain.joint_names[i]} = {v:g} rad' for i, v in held.items())
        why = f'with {names} held, the {sub.n} joints that remain: {reason}'
        if chain.n == 7:
            why += (
                '; joints that may be held instead: '
                f'{holdable_words(chain, solver, structure_tolerance)}'
            )
        raise UnsupportedChain(name, why)
    return held, sub


def full_solution(chain, held, sol: Solution) -> Solution:
    """
    Return a solution of the remaining chain as one of ``chain``: full vectors.

    Flags renamed.
    """
    q = np.empty((sol.count, chain.n))
    # the free joints' columns between the held ones, as slices (a third of a fancy index's cost)
    done = used = 0
    for i, v in held.items():  # ascending indices
        q[:, done:i] = sol.q[:, used:used + i - done]
        used += i - done
        q[:, i] = v
        done = i + 1
    q[:, done:] = sol.q[:, used:]
    return Solution(
        q,
        sol.residual,
        remap_joint_flags(sol.flag_bits, free_indices(chain, held)),
        sol.reason,
        sol.solver,
        list(chain.joint_names),
        sol.offset,
        sol.copies_left_out,
    )


def full_batch(chain, held, bat: BatchSolution) -> BatchSolution:
    """:func:`full_solution` for a batch (NaN padding kept)."""
    free = free_indices(chain, held)
    N, K = bat.q.shape[:2]
    q = np.full((N, K, chain.n), np.nan)
    q[:, :, free] = bat.q
    rows = np.arange(K)[None, :] < bat.count[:, None]
    for i, v in held.items():  # one value, or one per target (N,)
        q[:, :, i] = np.where(rows, np.reshape(v, (-1, 1)) if np.ndim(v) else v, np.nan)
    return BatchSolution(
        q,
        bat.count,
        bat.residual,
        remap_joint_flags(bat.flag_bits, free),
        bat.reasons,
        bat.solver,
        copies_left_out=bat.copies_left_out,
    )
