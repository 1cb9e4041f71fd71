"""The public entry points ``solve`` and ``solve_batch``.

Both validate the target(s) and choose the solver (``"auto"`` by structure).
One target is one call into compiled code (:func:`ik_core.pipeline.solve_planned`:
the solver's family kernel, then FK validation, de-duplication, joint limits and
ordering).  A batch runs the family kernel over the targets, then
:func:`ik_core.branches.finalize`; a near-degenerate chain is solved on its
idealized copy and its candidates refined on the true chain before finalize.
"""

from __future__ import annotations

import numpy as np

from .branches import REFINED, BatchSolution, Solution, finalize
from .errors import UnsupportedChain
from .held_joints import full_batch, full_solution, hold
from .pipeline import solve_planned
from .refine import refine_branches
from .solvers import DEFAULT_STRUCTURE_TOLERANCE, choose_solver
from .solvers.reversal import reversed_candidates
from .solvers.base import (FAR_FACTOR, beyond_reach, reach_bound, validate_target_fast,
                           validate_target_rows, validate_targets, validate_tolerances)

DEFAULT_POSITION_TOLERANCE = 1e-6


def _run(chain, targets, solver, respect_limits, position_tolerance, structure_tolerance, batch):
    kind, arr = validate_targets(targets, batch=True) if batch else validate_target_fast(targets)
    choice = choose_solver(chain, solver, structure_tolerance)
    s = choice.solver
    if kind != s.target_kind(chain):
        raise UnsupportedChain(s.name, f"a {chain.n}-joint chain takes {s.target_kind(chain)} targets, not a {kind}")
    far = beyond_reach(chain, arr, position_tolerance)
    if far is not None:  # beyond every configuration's reach: answered here, before any solver arithmetic (1e300 m overflowed)
        return _with_far_rows(chain, arr, far, s.name, lambda sub: _run(chain, sub, solver, respect_limits, position_tolerance,
                                                                         structure_tolerance, batch=True), batch)
    if not batch and not choice.refine and not choice.reversed:  # one call into compiled code: the family kernel and finalize
        return [solve_planned(chain, s.kernel_plan(chain), arr[0], respect_limits, position_tolerance, s.name)]
    cand = reversed_candidates(s, choice.chain, arr) if choice.reversed else s.candidates(choice.chain, arr)
    if choice.refine:
        cand.q = refine_branches(chain, cand.q, arr)
        cand.flags |= REFINED
    return finalize(chain, arr, cand, s.name, respect_limits=respect_limits, tolerance=position_tolerance)


def _with_far_rows(chain, arr, far, solver_name, run_near, batch):
    """Zero branches and the reason for targets beyond :func:`~ik_core.solvers.base.reach_bound`; the others by ``run_near``."""
    mask, dist = far
    N, n = arr.shape[0], chain.n
    out = BatchSolution(np.full((N, 0, n), np.nan), np.zeros(N, dtype=np.int64), np.full((N, 0), np.nan), np.zeros((N, 0), dtype=np.int64),
                        [""] * N, solver_name)
    bound = reach_bound(chain)
    for i in np.flatnonzero(mask).tolist():
        out.reasons[i] = (f"unreachable: the target is at least {dist[i]:.4g} m from joint 1's axis point, beyond the arm's reach "
                          f"(at most {bound:.4g} m: the sum of its links) by more than {FAR_FACTOR:g} times")
    if not np.all(mask):
        near = run_near(arr[~mask])
        K = near.q.shape[1]
        out.q = np.full((N, K, n), np.nan)
        out.residual = np.full((N, K), np.nan)
        out.flag_bits = np.zeros((N, K), dtype=np.int64)
        idx = np.flatnonzero(~mask)
        out.q[idx], out.residual[idx], out.flag_bits[idx], out.count[idx] = near.q, near.residual, near.flag_bits, near.count
        for j, i in enumerate(idx.tolist()):
            out.reasons[i] = near.reasons[j]
    return out if batch else [out[0]]


def solve(chain, target, solver="auto", respect_limits=True, position_tolerance=DEFAULT_POSITION_TOLERANCE,
          structure_tolerance=DEFAULT_STRUCTURE_TOLERANCE, fixed_joints=None) -> Solution:
    """Every IK branch for one target: a point (3,) or a pose (4, 4), base frame, metres.

    Returns a :class:`~ik_core.branches.Solution`.  An unreachable target gives
    zero branches and ``reason``; a bad target raises ``ValueError``; a chain
    the solver cannot handle raises ``UnsupportedChain``.  3-joint chains take
    points, 6-joint chains poses.  ``structure_tolerance`` (relative to the
    robot's size, and in radians) is how far a chain may miss a solvable
    family and still be solved on its idealized geometry plus refinement.
    A tolerance that is NaN, infinite or negative (``position_tolerance``
    also 0) raises ``ValueError``.

    ``fixed_joints`` ({joint name or 0-based index: radians}) holds those joints and solves
    the joints that remain (a 7-joint arm: hold one, six remain and take poses); the
    branches are full vectors with the held joints at their values
    (:mod:`ik_core.held_joints`).  A 7-joint chain without it raises ``UnsupportedChain``
    naming the joints that may be held.
    """
    validate_tolerances(position_tolerance, structure_tolerance)
    if fixed_joints:
        held, sub = hold(chain, fixed_joints, solver, respect_limits, structure_tolerance)
        return full_solution(chain, held, solve(sub, target, solver, respect_limits, position_tolerance,
                                                structure_tolerance))
    out = _run(chain, target, solver, respect_limits, position_tolerance, structure_tolerance, batch=False)[0]
    out.joint_names = list(chain.joint_names)
    return out  # a Solution (a BatchSolution's item or the single-target fast path's)


def solve_batch(chain, targets, solver="auto", respect_limits=True, position_tolerance=DEFAULT_POSITION_TOLERANCE,
                structure_tolerance=DEFAULT_STRUCTURE_TOLERANCE, strict=False, fixed_joints=None) -> BatchSolution:
    """Every branch for N targets, (N, 3) or (N, 4, 4): ``q`` (N, K, n) NaN-padded, ``count`` (N,).

    A row that cannot be solved (NaN or infinite values, a pose that is not
    rigid) gets zero branches and its reason in ``reasons``, like an
    unreachable one, and the other rows are solved; with ``strict=True``
    it raises ``ValueError`` instead, as :func:`solve` does.  An empty
    batch, (0, 3) or (0, 4, 4), gives an empty result (K = 0).  A wrong
    shape of the whole batch, or a bad tolerance, raises ``ValueError``.
    ``fixed_joints`` as in :func:`solve` (the same held values for every target).
    """
    validate_tolerances(position_tolerance, structure_tolerance)
    if fixed_joints:
        held, sub = hold(chain, fixed_joints, solver, respect_limits, structure_tolerance)
        return full_batch(chain, held, solve_batch(sub, targets, solver, respect_limits, position_tolerance,
                                                   structure_tolerance, strict))
    if not strict:
        kind, arr, bad = validate_target_rows(targets)
        if bad or arr.shape[0] == 0:
            def run_good(sub):
                return _run(chain, sub, solver, respect_limits, position_tolerance,
                            structure_tolerance, batch=True)

            return _with_refused_rows(chain, arr, kind, bad, solver, structure_tolerance, run_good)
    return _run(chain, targets, solver, respect_limits, position_tolerance, structure_tolerance, batch=True)


def _with_refused_rows(chain, arr, kind, bad, solver, structure_tolerance, run_good):
    """Rows ``bad`` ({row: reason}) with zero branches and their reason; the rest by ``run_good``.

    The merge is :func:`_with_far_rows`'s, with these rows' own reasons.  The
    solver choice and the target kind are checked first, so that an empty or
    all-bad batch is refused where a good one would be.
    """
    s = choose_solver(chain, solver, structure_tolerance).solver
    if kind != s.target_kind(chain):
        raise UnsupportedChain(
            s.name, f'a {chain.n}-joint chain takes {s.target_kind(chain)} targets, not a {kind}')
    mask = np.zeros(arr.shape[0], dtype=bool)
    mask[list(bad)] = True
    out = _with_far_rows(chain, arr, (mask, np.zeros(arr.shape[0])), s.name, run_good, batch=True)
    for i, reason in bad.items():
        out.reasons[i] = reason
    return out
