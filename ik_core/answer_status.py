"""
One target's (or one path's) status for a client: a level, a one-line message, key/values.

Plain Python, no ROS: the node turns the triple into a diagnostic_msgs/DiagnosticStatus on
``~/status``.  Levels follow diagnostic_msgs: :data:`OK` (every branch is regular),
:data:`WARN` (answered, with something to know: a near-singular target where branches merged
into one (``double_root``: the copies are left out), singular representatives published, a
joint jump from the previous answer), :data:`ERROR` (no branch: the reason is the message).

The values, every one a string:

* ``stamp`` (``sec.nanosec`` of the target's header) and ``frame_id`` (shortened): which target;
* ``solver``: the solver that answered;
* ``branches``: how many branches the answer carries (0 on ERROR);
* ``max_residual``: the worst FK residual over the branches (m for points; for poses the larger
  of the position error in m and the rotation error in rad), ``''`` without branches.
* ``reason`` (targets): ``''`` when answered, else the kind of the reason, the same word as the
  node's ``/diagnostics`` counter ``rejected: <kind>`` (a solver's reason by its code).

Paths have one status per path: ``branches`` is the fewest branches of any step, ``steps`` the
number of poses, ``max_residual`` the worst residual of the followed branches.
"""

from __future__ import annotations

import math

from .reasons import reason_code
from .text import REASON_LIMIT, shorten

OK, WARN, ERROR = 0, 1, 2


def _stamp_text(stamp):
    sec, nanosec = stamp
    return f'{int(sec)}.{int(nanosec):09d}'


def _residual_text(residuals):
    worst = max((float(r) for r in residuals), default=math.nan)
    return '' if math.isnan(worst) else f'{worst:.3g}'


def target_status(result, solver, stamp, frame_id, reason_key=None):
    """
    ``(level, message, values)`` of one target's :class:`~ik_core.session.TargetResult`.

    ``solver`` names the solver in use, ``stamp`` is the target's ``(sec, nanosec)`` and
    ``frame_id`` its frame as sent.  ``reason_key``: the kind of an unanswered target's reason
    (the ``reason`` value; by default its :class:`~ik_core.reasons.ReasonCode`'s key, or
    ``'other'`` for words without a code).
    """
    values = {
        'stamp': _stamp_text(stamp),
        'frame_id': shorten(frame_id),
        'solver': solver,
        'branches': str(len(result.q) if result.ok else 0),
        'max_residual': _residual_text(result.residual if result.ok else ()),
        'reason': '' if result.ok else reason_key or _reason_key(result.error),
    }
    if not result.ok:
        return ERROR, shorten(result.error, REASON_LIMIT), values
    merged = any('double_root' in f for f in result.flags)
    notes = [result.warning] if result.warning else []
    if merged:
        notes.append('near-singular target: branches merged, copies left out (double_root)')
    if notes:
        return WARN, shorten('; '.join(notes), REASON_LIMIT), values
    return OK, f'{len(result.q)} branches', values


def _reason_key(error):
    code = reason_code(error)
    return code.key if code else 'other'


def path_status(result, solver, stamp, frame_id, steps):
    """
    ``(level, message, values)`` of one path's :class:`~ik_core.session.PathResult`.

    ERROR when no trajectory is published (its reason), WARN when it is published with joint
    jumps, singular representatives or near-singular steps, else OK.  ``steps`` is the number of
    poses the path had (0 when it was refused before it was read).
    """
    report = result.report
    values = {
        'stamp': _stamp_text(stamp),
        'frame_id': shorten(frame_id),
        'solver': solver,
        'steps': str(int(steps)),
        'branches': str(int(min(report.counts))) if report is not None and steps else '0',
        'max_residual': _residual_text(result.residual if result.ok else ()),
    }
    if not result.ok:
        return ERROR, shorten(result.error, REASON_LIMIT), values
    notes = []
    if result.warning:
        notes.append(result.warning)
    if report.jumps:
        notes.append(f'joint jumps at steps {report.as_dict()["path_jumps"]}')
    if report.singular:
        notes.append(f'near-singular steps {report.as_dict()["path_singular_steps"]}')
    if notes:
        return WARN, shorten('; '.join(notes), REASON_LIMIT), values
    return OK, f'{int(steps)} steps solved', values
