"""
Look-at targets of a pan–tilt unit: point the tool's axis at a point.

A 2-joint arm whose axes meet at a point ``c`` (a pan–tilt unit) turns every point about ``c``:
each keeps its distance from ``c``.  The tool's axis is the ray ``o + s d`` (``s > 0``) from the
tool frame's origin ``o`` along ``d``, the tool-frame direction ``axis`` at the home pose.  It
points at ``p`` exactly when a point of the ray at distance ``|p - c|`` from ``c`` is carried onto
``p``; the ray meets that sphere in at most two points ``x`` (the roots ``s`` of
``|o + s d - c|² = |p - c|²`` with ``s > 0``), and each is a point target of the arm with its tool
point moved to ``x``, solved by the pan–tilt family (:mod:`ik_core.solvers.pan_tilt`: both
solutions), finalized as every solve's branches
(:func:`ik_core.branches.finalize`: the FK check, the limits and their 2π copies, the order).
The branches of both are the look-at's, every one; a branch's residual is the distance of ``p``
from the point of the ray it brings there (m).

Refused in one line: a chain of another length, axes that do not meet (within ``1e-9`` of the
arm's size), a zero ``axis``, a point at the centre ``c`` (every direction looks at it).  A point
the ray cannot reach (nearer to ``c`` than the ray passes, or behind the tool) is unreachable.
"""

from __future__ import annotations

import math

import numpy as np

from .branches import finalize, ORDER_RESOLUTION, Solution
from .errors import UnsupportedChain
from .geometry import homogeneous
from .model.chain import Chain
from .options import DEFAULT_POSITION_TOLERANCE, solve_options
from .reasons import Reason, ReasonCode
from .short_arms import DEFAULT_PARTIAL_POSE
from .solvers import DEFAULT_STRUCTURE_TOLERANCE
from .solvers.base import Candidates
from .solvers.pan_tilt import pan_tilt_2r, pan_tilt_constants
from .text import shorten
from .turn_copies import MAX_BRANCHES

# the tool frame's x axis: the forward direction of a ROS body frame (REP 103)
DEFAULT_LOOK_AXIS = (1.0, 0.0, 0.0)
SOLVER_NAME = 'look_at'


def _pan_tilt_centre(chain):
    """Return the point where a 2-joint chain's axes meet; UnsupportedChain if they do not."""
    if chain.n != 2:
        raise UnsupportedChain(
            SOLVER_NAME, f'look-at targets need a 2-joint pan–tilt arm; this one has {chain.n}'
        )
    rel = chain.axis_relation(0, 1)
    if rel.kind != 'intersecting':
        raise UnsupportedChain(
            SOLVER_NAME,
            f"look-at targets need a pan–tilt whose axes meet; this one's are {rel.kind} "
            f'({rel.distance:.3g} m apart)',
        )
    return 0.5 * (rel.point_i + rel.point_j)


def check_look_axis(axis):
    """Return None if ``axis`` is three finite numbers, not all zero, else the reason."""
    a = np.asarray(axis, dtype=float)
    if a.shape != (3,) or not np.all(np.isfinite(a)):
        return f'look-at axis must be three finite numbers, got {shorten(a.tolist())}'
    if not np.any(a):
        return 'look-at axis must not be zero: three finite numbers, not all zero (a direction)'
    return None


def look_axis(chain, axis):
    """Return the tool's axis in the base frame at the home pose: ``axis`` (tool frame), unit."""
    reason = check_look_axis(axis)
    if reason is not None:
        raise ValueError(reason)
    a = np.asarray(axis, dtype=float)
    a = a / float(np.max(np.abs(a)))  # scaled first: no overflow or underflow in the norm
    return chain.home[:3, :3] @ (a / np.linalg.norm(a))


def _ray_points(o, d, c, p):
    """Return the points ``o + s d`` (``s > 0``) at ``p``'s distance from ``c``, nearest first."""
    w = o - c
    b = float(w @ d)
    disc = b * b - float(w @ w) + float((p - c) @ (p - c))
    if disc < 0.0:
        return []
    root = math.sqrt(disc)
    out = [s for s in sorted({-b - root, -b + root}) if s > 0.0]
    return [o + s * d for s in out]


def _pointed_at(chain, x, c, p, opts):
    """
    Return the branches that carry the tool-frame point ``x`` (at the home pose) onto ``p``.

    The pan–tilt family's kernel (:func:`~ik_core.solvers.pan_tilt.pan_tilt_2r`) on the arm
    with its tool point at ``x`` (``x`` and ``p`` equally far from ``c``: a point it reaches),
    finalized on that arm (FK check, limits, order).
    """
    pointed = Chain(
        chain.axes, chain.points, homogeneous(chain.home[:3, :3], x), chain.joint_names,
        chain.limits, chain.base_link, chain.tip_link, chain.name,
    )
    q, bits = np.empty((1, 2, 2)), np.empty((1, 2), dtype=np.int64)
    pan_tilt_2r(pan_tilt_constants(pointed), homogeneous(None, p), q[0], bits[0])
    return finalize(
        pointed, p[None], Candidates(q, bits, ['']), SOLVER_NAME, opts.respect_limits,
        opts.position_tolerance, max_branches=opts.max_branches,
    )[0]


def look_at(
    chain,
    point,
    axis=DEFAULT_LOOK_AXIS,
    respect_limits=True,
    position_tolerance=DEFAULT_POSITION_TOLERANCE,
    max_branches=MAX_BRANCHES,
) -> Solution:
    """
    Return every configuration of a pan–tilt unit whose tool axis points at ``point``.

    Parameters
    ----------
    chain : Chain
        A 2-joint arm whose axes meet.
    point : array_like, shape (3,)
        The point to look at (m), in the base frame.
    axis : array_like, shape (3,)
        The tool's looking direction in the tool frame (default its x axis).
    respect_limits, position_tolerance, max_branches
        As :func:`ik_core.solve`; ``position_tolerance`` bounds the distance (m) of ``point``
        from the point of the tool's axis a branch brings to it.

    Returns
    -------
    Solution
        ``q`` (k, 2), every branch; ``reason`` why there is none.

    Raises
    ------
    ValueError
        For a point or axis that is not three finite numbers, a zero axis, a point at the
        axes' meeting point.
    UnsupportedChain
        For a chain of another length, or axes that do not meet.

    """
    opts = solve_options(
        'auto', respect_limits, position_tolerance, DEFAULT_STRUCTURE_TOLERANCE,
        DEFAULT_PARTIAL_POSE, max_branches,
    )
    c = _pan_tilt_centre(chain)
    d = look_axis(chain, axis)
    p = np.asarray(point, dtype=float)
    if p.shape != (3,) or not np.all(np.isfinite(p)):
        raise ValueError(f'look-at point must be three finite numbers, got {p.tolist()}')
    if np.linalg.norm(p - c) <= 1e-9 * chain.scale:
        raise ValueError('the look-at point is the pan–tilt centre: every direction looks at it')
    found = [_pointed_at(chain, x, c, p, opts) for x in _ray_points(chain.home[:3, 3], d, c, p)]
    kept = [s for s in found if s.count]
    if not kept:
        reason = next((s.reason for s in found), '') or Reason(
            ReasonCode.UNREACHABLE,
            'unreachable: the tool axis passes nearer to the pan–tilt centre than this point, '
            'or the point is behind the tool',
        )
        empty = Solution(np.empty((0, 2)), np.empty(0), np.empty(0, dtype=np.int64), reason,
                         SOLVER_NAME, list(chain.joint_names))
        return empty
    q = np.concatenate([s.q for s in kept])
    # the order of every solve's branches (ik_core.branches), and its bound on their number
    order = np.lexsort(np.rint(q * ORDER_RESOLUTION).T[::-1])[:max_branches]
    return Solution(
        q[order],
        np.concatenate([s.residual for s in kept])[order],
        np.concatenate([s.flag_bits for s in kept])[order],
        '',
        SOLVER_NAME,
        list(chain.joint_names),
        copies_left_out=sum(s.copies_left_out for s in kept) + q.shape[0] - order.size,
    )
