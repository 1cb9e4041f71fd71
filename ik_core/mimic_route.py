"""
A chain with mimic joints, solved as its free chain with the couplings applied to the branches.

The free chain (``Chain.free``) has the same joints with no coupling: each mimic joint turns on
its own.  Every configuration of the coupled chain that reaches a target is a configuration of the
free chain that reaches it, so the free chain's branches (whatever route solves it: a family, the
general elimination, held joints, virtual joints) whose mimic joints are at their masters' values
(:data:`MIMIC_TOLERANCE`) are the coupled chain's, and the set is complete wherever the free
chain's is: finitely many branches (at most six joints for a pose, three for a point; a free chain
of seven is refused when the URDF is loaded, naming the mimic joint) and no degenerate structure.

A kept branch gets its mimic joints exactly at ``multiplier q_master + offset`` and, for a point
or pose target, its FK error measured again on those values (and dropped above the tolerance).
With ``respect_limits`` a mimic joint with finite limits is compared as it is (the free chain's
2π copies inside the limits are all there, so the one at the master's value is among them); a
continuous one, or any joint without ``respect_limits``, modulo 2π.  A continuous master has its
angle in (-π, π] as every continuous joint; with a multiplier that is not an integer, its other
turns are other configurations, not returned.
"""

from __future__ import annotations

import numpy as np

from .branches import BatchSolution, rotation_angle, Solution
from .geometry.angles import wrap_angle
from .reasons import Reason, ReasonCode
from .text import shorten

# rad: a free chain's branch is the coupled chain's when each mimic joint is this close to its
# master's value (the free chain's branches are exact to far less: this only absorbs rounding)
MIMIC_TOLERANCE = 1e-7


def _unreachable(chain):
    names = ', '.join(f"'{shorten(chain.joint_names[m.joint])}'" for m in chain.mimic)
    return Reason(
        ReasonCode.UNREACHABLE,
        f'unreachable: the arm reaches this target only with its mimic joints ({names}) away '
        "from their masters' values",
    )


def _joint_index(chain, key):
    """Return the index of a ``fixed_joints`` key (a name or a 0-based index), or None."""
    if isinstance(key, str):
        return chain.joint_names.index(key) if key in chain.joint_names else None
    if isinstance(key, (int, np.integer)) and not isinstance(key, bool) and 0 <= key < chain.n:
        return int(key)
    return None


def free_fixed_joints(chain, fixed_joints):
    """
    ``fixed_joints`` of the coupled chain as the free chain's: each held master's followers too.

    A follower's value is ``multiplier v + offset`` of its master's ``v`` (one number, or one
    per target).  ``ValueError`` for a held mimic joint (its master is the joint to hold); other
    keys and values are the free chain's solve to check.
    """
    if not fixed_joints or not hasattr(fixed_joints, 'items'):
        return fixed_joints
    held = {_joint_index(chain, key): value for key, value in fixed_joints.items()}
    followers = {m.joint: m for m in chain.mimic}
    for i in held:
        if i in followers:
            raise ValueError(
                f'fixed_joints: {shorten(chain.joint_names[i])!r} is a mimic joint of '
                f'{shorten(chain.joint_names[followers[i].master])!r}; hold its master'
            )
    out = dict(fixed_joints)
    for m in chain.mimic:
        if m.master in held:
            try:
                v = m.multiplier * np.asarray(held[m.master], dtype=float) + m.offset
                out[chain.joint_names[m.joint]] = float(v) if v.ndim == 0 else v
            except (TypeError, ValueError):  # not numbers: the free chain's solve words it
                pass
    return out


def _coupled_rows(chain, q, respect_limits):
    """Return ``(keep (k,), q with the mimic joints set)`` of a free chain's branches (k, n)."""
    q = np.array(q, dtype=float)
    keep = np.ones(q.shape[0], dtype=bool)
    for m in chain.mimic:
        want = m.value(q)
        d = q[:, m.joint] - want
        lo, hi = chain.limits[m.joint]
        if not (respect_limits and np.isfinite(lo) and np.isfinite(hi)):
            d = wrap_angle(d)
        keep &= np.abs(d) <= MIMIC_TOLERANCE
        q[:, m.joint] = want
    return keep, q


def _residuals(chain, q, target):
    """FK error of rows ``q`` (k, n) against a point (3,) or pose (4, 4), as the FK check's."""
    target = np.asarray(target, dtype=float)
    if target.shape == (3,):
        return np.linalg.norm(chain.fk_position(q) - target, axis=1)
    T = chain.fk(q)
    dp = np.linalg.norm(T[:, :3, 3] - target[:3, 3], axis=1)
    return np.maximum(dp, rotation_angle(np.swapaxes(T[:, :3, :3], 1, 2) @ target[:3, :3]))


def _full_target(chain, target):
    """Return the target as a point or pose array if the chain takes it as one, else None."""
    try:
        arr = np.asarray(target, dtype=float)
    except (TypeError, ValueError):
        return None
    return arr if arr.shape == ((4, 4) if chain.n == 6 else (3,) if chain.n == 3 else ()) else None


def coupled_solution(chain, sol: Solution, target, opts) -> Solution:
    """
    Return the branches of the free chain's ``sol`` that are ``chain``'s (module doc).

    ``chain`` the coupled chain, ``opts`` the :class:`~ik_core.options.SolveOptions` of the solve.
    """
    if sol.count == 0:
        return sol
    keep, q = _coupled_rows(chain, sol.q, opts.respect_limits)
    residual = np.array(sol.residual, dtype=float)
    full = _full_target(chain, target)
    if full is not None and np.any(keep):
        residual[keep] = _residuals(chain, q[keep], full)
        keep &= residual <= opts.position_tolerance
    sol.q, sol.residual = q, residual
    sol.keep(keep)
    if sol.count == 0:
        sol.reason = _unreachable(chain)
    return sol


def coupled_batch(chain, bat: BatchSolution, targets, opts) -> BatchSolution:
    """:func:`coupled_solution` for every target of a batch (``targets`` its rows)."""
    rows = [coupled_solution(chain, bat[i], targets[i], opts) for i in range(len(bat))]
    K = max([s.count for s in rows] + [0])
    N, n = len(rows), chain.n
    out = BatchSolution(
        np.full((N, K, n), np.nan),
        np.array([s.count for s in rows], dtype=np.int64),
        np.full((N, K), np.nan),
        np.zeros((N, K), dtype=np.int64),
        [s.reason for s in rows],
        bat.solver,
        copies_left_out=bat.copies_left_out,
    )
    if bat.offset is not None:
        out.offset = np.full((N, K, 2), np.nan)
    for i, s in enumerate(rows):
        out.q[i, : s.count], out.residual[i, : s.count] = s.q, s.residual
        out.flag_bits[i, : s.count] = s.flag_bits
        if s.offset is not None:
            out.offset[i, : s.count] = s.offset
    return out
