"""
The self-motion of a redundant arm: every branch for one pose as one joint sweeps its range.

Layer 5 of ik_core, beside :mod:`ik_core.paths`.  A 7R arm reaches a pose along curves in
joint space (its self-motion manifold: Burdick, *On the inverse kinematics of redundant
manipulators: characterization of the self-motion manifolds*, ICRA 1989).  Holding one
joint at a value leaves a 6R whose branches are exact (:func:`ik_core.solve` with
``fixed_joints``); :func:`self_motion` solves it at ``samples`` values of that joint, over its
limits (``[-π, π)`` for a joint without finite limits), and links the branches of
consecutive samples into continuous *tracks*, as :func:`ik_core.paths.follow_branches`
follows a path: each branch continues the track it is closest to
(:func:`ik_core.branches.joint_difference`, largest joint change), pairs taken closest
first, none farther than ``jump_threshold``; a branch that continues none starts a new
track.  Samples where the 6R has no branch are the *gaps* (unreachable there, or outside
the other joints' limits); each sample keeps its reason.
"""

from __future__ import annotations

from dataclasses import dataclass
import math

import numpy as np

from .api import DEFAULT_POSITION_TOLERANCE, solve
from .branches import joint_difference
from .errors import UnsupportedChain
from .model.held import held_indices
from .reasons import Reason, ReasonCode
from .solvers import DEFAULT_STRUCTURE_TOLERANCE
from .solvers.redundancy import hold_refusal, holdable_words


@dataclass
class SelfMotion:
    """
    The branches along a held joint's range.

    ``joint`` (0-based) and ``joint_name``: the swept joint; ``values`` (S,) its samples, rad;
    ``q`` (S, T, n): track t's full joint vector at sample s, NaN where the track has no
    branch; ``residual`` (S, T) likewise; ``count`` (S,) branches per sample; ``reasons`` (S,)
    why a sample has none ("" otherwise); ``solver`` the solver's name at the first sample.
    """

    joint: int
    joint_name: str
    values: np.ndarray
    q: np.ndarray
    residual: np.ndarray
    count: np.ndarray
    reasons: list
    solver: str

    @property
    def tracks(self) -> int:
        return self.q.shape[1]

    @property
    def gaps(self):
        """``[(first, last)]`` sample indices of each run of samples without a branch."""
        out, start = [], None
        for s, k in enumerate(self.count.tolist() + [1]):
            if k == 0 and start is None:
                start = s
            elif k != 0 and start is not None:
                out.append((start, s - 1))
                start = None
        return out

    def track_spans(self, t):
        """``[(first, last)]`` sample runs where track ``t`` has a branch."""
        on = np.isfinite(self.q[:, t, 0]).tolist() + [False]
        out, start = [], None
        for s, v in enumerate(on):
            if v and start is None:
                start = s
            elif not v and start is not None:
                out.append((start, s - 1))
                start = None
        return out


def sweep_values(chain, joint, samples):
    """
    Return ``samples`` values over joint ``joint``'s limits, ends included.

    Limits that are not finite are swept as ``[-π, π)``.
    """
    lo, hi = chain.limits[joint].tolist()
    if math.isfinite(lo) and math.isfinite(hi):
        return np.linspace(lo, hi, samples)
    return np.linspace(-math.pi, math.pi, samples, endpoint=False)


def self_motion(
    chain,
    target,
    joint,
    samples=181,
    solver='auto',
    respect_limits=True,
    position_tolerance=DEFAULT_POSITION_TOLERANCE,
    structure_tolerance=DEFAULT_STRUCTURE_TOLERANCE,
    jump_threshold=math.radians(20.0),
):
    """
    Return every branch for ``target`` as ``joint`` sweeps its range (see the module doc).

    A sample where the held geometry degenerates (a family lost at that value) is a gap with
    that reason.

    Parameters
    ----------
    chain : Chain
        The arm, typically with 7 joints.
    target : array_like, shape (3,) or (4, 4)
        A point (m) or a rigid pose in the base frame, as the chain without ``joint`` takes.
    joint : str or int
        The held joint: a name or a 0-based index.
    samples : int
        The number of values over the joint's limits (``[-π, π)`` if they are not finite);
        at least 2.
    solver, respect_limits, position_tolerance, structure_tolerance
        As in :func:`ik_core.solve`.
    jump_threshold : float
        The largest step (rad) a track may take between samples and stay one track.

    Returns
    -------
    SelfMotion
        ``values`` (S,), ``q`` (S, T, n) NaN-padded tracks, ``residual`` (S, T), ``count`` (S,)
        and ``reasons`` (S,).

    Raises
    ------
    ValueError
        For ``samples`` not an integer >= 2, an unknown joint, or a bad target or tolerance.
    UnsupportedChain
        When holding ``joint`` leaves no solvable chain (at generic values:
        :func:`ik_core.solvers.redundancy.hold_refusal`), with the reason and the joints that
        may be held instead.

    """
    if isinstance(samples, bool) or not isinstance(samples, (int, np.integer)) or samples < 2:
        raise ValueError(f'samples must be an integer >= 2, got {samples!r}')
    j = next(iter(held_indices(chain, {joint: 0.0})))
    refusal = hold_refusal(chain, j, solver, structure_tolerance)
    if refusal is not None:
        why = f'holding {chain.joint_names[j]!r}: {refusal}'
        if chain.n == 7:
            why += (
                '; joints that may be held instead: '
                f'{holdable_words(chain, solver, structure_tolerance)}'
            )
        raise UnsupportedChain(solver, why)
    values = sweep_values(chain, j, int(samples))
    S, n = values.shape[0], chain.n
    per_sample, count, reasons, name = [], np.zeros(S, dtype=np.int64), [''] * S, ''
    for s, v in enumerate(values.tolist()):
        try:
            sol = solve(
                chain,
                target,
                solver,
                respect_limits,
                position_tolerance,
                structure_tolerance,
                fixed_joints={j: v},
            )
        except UnsupportedChain as e:
            per_sample.append((np.empty((0, n)), np.empty(0)))
            reasons[s] = Reason(ReasonCode.REFUSED, f'at this value: {e.reason}')
            continue
        name = name or sol.solver
        per_sample.append((sol.q, sol.residual))
        count[s] = sol.count
        reasons[s] = sol.reason
    assignment, tracks = _link(per_sample, chain.limits, jump_threshold)
    q = np.full((S, tracks, n), np.nan)
    res = np.full((S, tracks), np.nan)
    for s, (bq, br) in enumerate(per_sample):
        for b, t in enumerate(assignment[s]):
            q[s, t], res[s, t] = bq[b], br[b]
    return SelfMotion(j, chain.joint_names[j], values, q, res, count, reasons, name)


def _link(per_sample, limits, jump_threshold):
    """Track numbers of every sample's branches (module doc) and how many tracks there are."""
    assignment, alive, tracks = [], {}, 0  # alive: {track: its branch at the previous sample}
    for bq, _ in per_sample:
        k = bq.shape[0]
        pairs = []
        for t, last in alive.items():
            step = np.max(np.abs(joint_difference(bq, last, limits)), axis=1) if k else []
            pairs += [(float(d), t, b) for b, d in enumerate(step) if d <= jump_threshold]
        pairs.sort()
        track_of, taken = [-1] * k, set()
        for _, t, b in pairs:
            if track_of[b] < 0 and t not in taken:
                track_of[b] = t
                taken.add(t)
        for b in range(k):
            if track_of[b] < 0:
                track_of[b] = tracks
                tracks += 1
        alive = {t: bq[b] for b, t in enumerate(track_of)}
        assignment.append(track_of)
    return assignment, tracks
