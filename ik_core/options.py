"""
The options of a solve, checked once at the entry point and passed on as one frozen object.

:func:`ik_core.solve` and :func:`ik_core.solve_batch` take them as keyword arguments and turn
them into a :class:`SolveOptions` (:func:`solve_options`); every route below them (held joints,
short arms, refinement, the compiled plan) takes that object, and the caches of the chain key on
it (it is a tuple: hashing it costs what hashing its six values does).
"""

from __future__ import annotations

import math
from typing import NamedTuple

from .short_arms import check_partial_pose, DEFAULT_PARTIAL_POSE
from .solvers import DEFAULT_STRUCTURE_TOLERANCE, SOLVERS, unknown_solver_words
from .solvers.base import validate_tolerances
from .text import shorten
from .turn_copies import COPIES_BUFFER_ROWS, MAX_BRANCHES

DEFAULT_POSITION_TOLERANCE = 1e-6
# option sets kept checked (a program uses a few; beyond this each new one is checked again)
_KEPT = 256


class SolveOptions(NamedTuple):
    """
    One solve's options, checked (:func:`solve_options`); the parameters of :func:`ik_core.solve`.

    ``solver`` a name in :data:`ik_core.SOLVERS` or ``'auto'``; ``respect_limits`` a bool;
    ``position_tolerance`` (m, and rad for a pose's rotation) > 0 and ``structure_tolerance``
    (relative to the arm's size, and rad) >= 0, finite floats; ``partial_pose`` ``'closest'`` or
    ``'reject'``; ``max_branches`` the most branches (2π copies included) one target gets.
    """

    solver: str = 'auto'
    respect_limits: bool = True
    position_tolerance: float = DEFAULT_POSITION_TOLERANCE
    structure_tolerance: float = DEFAULT_STRUCTURE_TOLERANCE
    partial_pose: str = DEFAULT_PARTIAL_POSE
    max_branches: int = MAX_BRANCHES


_CHECKED = {}


def solve_options(
    solver='auto',
    respect_limits=True,
    position_tolerance=DEFAULT_POSITION_TOLERANCE,
    structure_tolerance=DEFAULT_STRUCTURE_TOLERANCE,
    partial_pose=DEFAULT_PARTIAL_POSE,
    max_branches=MAX_BRANCHES,
) -> SolveOptions:
    """
    Return the checked :class:`SolveOptions` of these values.

    ``ValueError`` naming the option and its value: an unknown solver; a tolerance that is not a
    number, NaN, infinite or negative (``position_tolerance`` also 0); a ``partial_pose`` other
    than ``'closest'`` or ``'reject'``; a ``max_branches`` that is not an integer from 1 to
    :data:`~ik_core.turn_copies.COPIES_BUFFER_ROWS`.  Option sets already checked are looked up.
    """
    # the type of max_branches too: True == 1, but only 1 is a count
    key = (solver, respect_limits, position_tolerance, structure_tolerance, partial_pose,
           max_branches, type(max_branches))
    try:
        return _CHECKED[key]
    except (KeyError, TypeError):  # new, or unhashable (which the checks word)
        pass
    opts = _checked(*key[:-1])
    if len(_CHECKED) < _KEPT:
        _CHECKED[key] = opts
    return opts


def _checked(solver, respect_limits, position_tolerance, structure_tolerance, partial_pose,
             max_branches):
    if not isinstance(solver, str) or solver != 'auto' and solver not in SOLVERS:
        raise ValueError(unknown_solver_words(solver))
    validate_tolerances(position_tolerance, structure_tolerance)
    check_partial_pose(partial_pose)
    if (
        isinstance(max_branches, bool)
        or not isinstance(max_branches, (int, float))
        or not (isinstance(max_branches, int) or math.isfinite(max_branches)
                and max_branches == int(max_branches))
        or not 1 <= max_branches <= COPIES_BUFFER_ROWS
    ):
        raise ValueError(
            f'max_branches must be an integer from 1 to {COPIES_BUFFER_ROWS}, got '
            f'{shorten(max_branches)}'
        )
    return SolveOptions(
        solver,
        bool(respect_limits),
        float(position_tolerance),
        float(structure_tolerance),
        partial_pose,
        int(max_branches),
    )
