"""
A short arm that no family takes, solved as the arm with virtual joints appended.

:func:`~ik_core.solvers.choose_solver` chooses this route (``SolverChoice.augmented``) for a 4-
or 5-joint arm off the short-arm families: :mod:`ik_core.model.augmented` appends joints to
make the arm a 6R, the general elimination solves that one, and the branches
whose virtual joints are at zero are the short arm's (polished on it where they are not exactly),
finalized on the short arm.
"""

from __future__ import annotations

import numpy as np

from .branches import BatchSolution, finalize
from .flags import joint_free_bit
from .model.augmented import short_arm_rows
from .reasons import Reason, ReasonCode
from .refine import refine_branches
from .solvers import DEFAULT_STRUCTURE_TOLERANCE
from .solvers.base import Candidates, validate_target_rows

# Gauss–Newton steps on the short arm for a kept branch whose virtual joints are not within
# VIRTUAL_EXACT of zero (within VIRTUAL_ZERO, it is that close to the short arm's branch:
# quadratic convergence); one not converged by VIRTUAL_POLISH_MAX_STEPS is not a branch of the
# short arm (an arm 1e-9 rad off its family has near-branches, where its family has branches,
# that miss the target by about that much and never converge) and is dropped
VIRTUAL_POLISH_STEPS = 3
VIRTUAL_POLISH_MAX_STEPS = 8
# the reason of a target the augmented arm reaches only with its virtual joints turned
VIRTUAL_WORDS = Reason(
    ReasonCode.UNREACHABLE,
    'unreachable: this arm cannot take this pose (the arm with virtual joints reaches it only '
    'with them turned)',
)


def solve_augmented(chain, arr, choice, opts, batch, run):
    """
    Solve a short arm on its augmented arm (``choice.chain``), keep the branches at zero virtual.

    ``run(chain, targets, opts, batch, kind)`` solves the augmented arm (:func:`ik_core.api._run`).

    The augmented arm's branches without limits; those whose virtual joints are at zero
    (:func:`~ik_core.model.augmented.short_arm_rows`; polished on the short arm where they are
    not exactly) are finalized on the short arm (its limits, the FK check, 2π copies).
    """
    _, arr, bad = validate_target_rows(arr) if batch else (None, arr, {})
    name = choice.solver.name
    longer = opts._replace(
        solver='general',
        respect_limits=False,
        structure_tolerance=DEFAULT_STRUCTURE_TOLERANCE,
    )
    virtual = sum(joint_free_bit(i) for i in range(chain.n, choice.chain.n))
    good = np.setdiff1d(np.arange(arr.shape[0]), list(bad))
    out = BatchSolution.empty(arr.shape[0], chain.n, name)
    if good.size:
        sub = arr[good]
        longer = run(choice.chain, sub, longer, True, 'pose' if sub.ndim == 3 else 'point')
        q, keep, polish = short_arm_rows(longer.q, chain.n)
        bits = np.where(keep, longer.flag_bits & ~virtual, 0)
        if np.any(polish):
            rows = np.flatnonzero(np.any(polish, axis=1))
            near = np.where(polish[rows, :, None], q[rows], np.nan)
            done = refine_branches(
                chain, near, sub[rows], VIRTUAL_POLISH_STEPS, VIRTUAL_POLISH_MAX_STEPS
            )
            q[rows] = np.where(polish[rows, :, None], done, q[rows])
        reasons = [
            longer.reasons[i] or ('' if np.any(keep[i]) else VIRTUAL_WORDS)
            for i in range(len(good))
        ]
        out.put_rows(
            good,
            finalize(
                chain,
                sub,
                Candidates(q, bits, reasons),
                name,
                respect_limits=opts.respect_limits,
                tolerance=opts.position_tolerance,
                max_branches=opts.max_branches,
            ),
        )
    for i, reason in bad.items():
        out.reasons[i] = reason
    return out if batch else [out[0]]
