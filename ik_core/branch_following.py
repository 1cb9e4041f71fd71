"""
The compiled loop of :func:`ik_core.paths.follow_branches`: the closest branch, step by step.

At step i of a solved path (``count[i]`` branches in ``q[i, :count[i]]``) the branch closest to
the previous step's choice is taken, by :func:`ik_core.branches.joint_distance` (the per-joint
difference wrapped to (-π, π] for a continuous joint, plain for a joint with limits; its 2-norm;
the first of equal ones).  The first step is compared with the start configuration; an
unreachable step (no branch) is skipped, and the step after it has no step size.  Radians.

One compiled loop, releasing the interpreter: numpy calls per step would hold it for tens of
microseconds a step, while a server's other threads (a node's point targets) wait.
"""

from __future__ import annotations

import math

from .geometry.angles import wrap
from .numerics.jit import kernel


@kernel
def follow_closest(q, count, start, continuous, chosen, out_q, steps):
    """
    Choose one branch per step of ``q`` (M, K, n) with ``count`` (M,) branches each.

    ``start`` (n,): the configuration the first step is compared with; ``continuous`` (n,)
    bool.  Writes ``chosen`` (M,) (-1 where unreachable), ``out_q`` (M, n) (NaN rows there)
    and ``steps`` (M,): the largest per-joint change from the previous step (NaN for the first
    step and after an unreachable one).  Returns that change for the first solved step (from
    ``start``), NaN when no step is solved.
    """
    M, n = q.shape[0], q.shape[2]
    prev = start.copy()
    prev_ok = False
    first_offset = math.nan
    first = True
    for i in range(M):
        steps[i] = math.nan
        chosen[i] = -1
        for d in range(n):
            out_q[i, d] = math.nan
        k = count[i]
        if k == 0:
            prev_ok = False
            continue
        best, best_j = math.inf, 0
        for j in range(k):
            s = 0.0
            for d in range(n):
                diff = q[i, j, d] - prev[d]
                if continuous[d]:
                    diff = wrap(diff)
                s += diff * diff
            s = math.sqrt(s)
            if s < best:
                best, best_j = s, j
        largest = 0.0
        for d in range(n):
            diff = q[i, best_j, d] - prev[d]
            if continuous[d]:
                diff = wrap(diff)
            largest = max(largest, abs(diff))
            out_q[i, d] = q[i, best_j, d]
        chosen[i] = best_j
        if first:
            first = False
            first_offset = largest
        if prev_ok:
            steps[i] = largest
        for d in range(n):
            prev[d] = out_q[i, d]
        prev_ok = True
    return first_offset
