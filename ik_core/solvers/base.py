"""
What every solver shares: target validation and the solver interface.

A solver is an object with

* ``name`` — its key in :data:`ik_core.SOLVERS`;
* ``support(chain) -> str | None`` — ``None`` if it can solve the chain,
  else the structural reason it cannot (the text of ``UnsupportedChain``);
* ``target_kind(chain) -> "point" | "pose"`` — what it takes for this chain
  (3-joint chains points, 6-joint chains poses);
* ``kernel_plan(chain)`` — the chain's compiled family
  (:class:`~ik_core.solvers.registry.KernelPlan`, kept in ``chain.cache.plans``),
  which :mod:`ik_core.pipeline` runs with the compiled finalize for one target or a batch.
"""

from __future__ import annotations

from dataclasses import dataclass
import math

import numpy as np

from ..numerics.jit import kernel
from ..reasons import Reason, ReasonCode


@dataclass
class Candidates:
    """
    What a solver returns for a batch of N targets before validation.

    ``q``: (N, K, n) joint vectors, NaN rows for absent candidates.
    ``flags``: (N, K) int bit masks.  ``reasons``: indexable by target (a list, or the
    registry's words read on demand), saying why it has no candidate ("" when it has some).
    """

    q: np.ndarray
    flags: np.ndarray
    reasons: object


class FamilySolver:
    """
    A solver whose families are compiled kernels: its plan for a chain is made once.

    A subclass has a ``name`` and ``_plan(chain)``, which returns the chain's
    :class:`~ik_core.solvers.registry.KernelPlan`.
    """

    def kernel_plan(self, chain):
        """
        Return the compiled family for ``chain`` (made on first use, kept in ``chain.cache``).

        A :class:`~ik_core.solvers.registry.KernelPlan`.
        """
        return chain.cache.get('plans', self.name, lambda: self._plan(chain))


def reach_bound(chain):
    """
    Return an upper bound (m) on the tool point's distance from ``r1`` over every configuration.

    ``r1`` is joint 1's axis point.

    ``|p0 - r_n| + Σ_{i<n} |r_{i+1} - r_i|`` (POE: ``p0`` the home tool point): joint i turns about
    a line through ``r_i``, which keeps the distance to ``r_i`` of everything after it
    (``r_{i+1}``, …, the tool point ride rigidly along), so the triangle inequality adds the links
    up.  Cached per chain.
    """
    return chain.cache.once('reach_bound', lambda: reach_of(chain.points, chain.home))


def reach_of(points, home):
    """:func:`reach_bound` of a chain's axis points (n, 3) and home pose (4, 4), uncached."""
    pts = np.vstack([points, home[:3, 3]])
    return float(np.sum(np.linalg.norm(np.diff(pts, axis=0), axis=1)))


# how many reach bounds away a target is answered "unreachable" before any solver runs (nearer
# ones, reachable or not, get the solver's own reason: which subproblem failed); squares and
# products of a target's coordinates stay far from overflow below it (a 1 m arm: 1e12 m², where a
# 1e300 m target overflowed pieper, the subproblems and linalg)
FAR_FACTOR = 1e6


def beyond_reach(chain, targets, tolerance):
    """
    Return which validated targets lie beyond the reach of the arm, by far.

    The targets are (N, 3) or (N, 4, 4); beyond is farther from ``r1`` than ``FAR_FACTOR`` ×
    :func:`reach_bound` (+ ``tolerance``).

    The distance is measured by the largest coordinate difference (a lower bound of it).  Returns
    ``None`` when none is beyond (the common case; one scalar test for a single target), else
    ``(mask (N,), distances (N,))``.  Such a target is unreachable whatever the solver; answering
    it before any solver runs also keeps a 1e300 m target out of arithmetic that would overflow.
    """
    pos = targets[:, :3, 3] if targets.ndim == 3 else targets
    limit = FAR_FACTOR * reach_bound(chain) + tolerance
    r1 = chain.points[0]
    if pos.shape[0] == 1:
        x, y, z = (pos[0] - r1).tolist()
        if max(abs(x), abs(y), abs(z)) <= limit:
            return None
    # the largest coordinate difference: a lower bound on the distance that needs no squares (no
    # overflow up to 1.8e308)
    dist = np.max(np.abs(pos - r1), axis=1)
    far = dist > limit
    return (far, dist) if np.any(far) else None


def validate_tolerances(position_tolerance, structure_tolerance):
    """
    Raise ``ValueError`` unless both tolerances are finite numbers in their ranges.

    ``position_tolerance`` (m; rad for orientations) must be > 0: at 0 no
    branch passes the FK check.  ``structure_tolerance`` (relative to the
    robot's size, and rad) must be >= 0: 0 means exact families only.
    """
    for name, value, low in (
        ('position_tolerance', position_tolerance, 'a number > 0'),
        ('structure_tolerance', structure_tolerance, 'a number >= 0'),
    ):
        try:
            v = float(value)
        except (TypeError, ValueError):
            raise ValueError(f'{name} must be {low}, got {value!r}') from None
        if not (math.isfinite(v) and (v > 0.0 if name == 'position_tolerance' else v >= 0.0)):
            raise ValueError(f'{name} must be a finite {low[2:]}, got {value!r}')


def batch_kind(arr):
    """``'point'`` for a batch of shape (N, 3), ``'pose'`` for (N, 4, 4), else ``ValueError``."""
    return _kind_of(arr, True)


def _kind_of(arr, batch):
    """``'point'`` or ``'pose'`` from the shape; a ``ValueError`` for any other shape."""
    if batch:
        if arr.ndim == 2 and arr.shape[1] == 3:
            return 'point'
        if arr.ndim == 3 and arr.shape[1:] == (4, 4):
            return 'pose'
        raise ValueError(f'targets must have shape (N, 3) or (N, 4, 4), got {arr.shape}')
    if arr.shape == (3,):
        return 'point'
    if arr.shape == (4, 4):
        return 'pose'
    raise ValueError(
        f'target must be a point of shape (3,) or a pose of shape (4, 4), got shape {arr.shape}'
    )


# a target's own status, before any solver runs; TARGET_FAR: beyond reach by far (beyond_reach)
TARGET_OK, TARGET_NOT_FINITE, TARGET_NOT_RIGID, TARGET_FAR = 0, 1, 2, 3
_STATUS_CODES = {TARGET_NOT_FINITE: ReasonCode.NOT_FINITE, TARGET_NOT_RIGID: ReasonCode.NOT_RIGID}
RIGID_TOLERANCE = 1e-6  # |RᵀR − I| and |det R − 1| of a pose target
ROW_TOLERANCE = 1e-12  # |last row − (0, 0, 0, 1)| of a pose target


@kernel
def point_check(point):
    """``TARGET_OK`` or ``TARGET_NOT_FINITE`` for a point target (3,)."""
    for k in range(3):
        if not math.isfinite(point[k]):
            return TARGET_NOT_FINITE
    return TARGET_OK


@kernel
def pose_check(pose):
    """
    ``TARGET_OK``, ``TARGET_NOT_FINITE`` or ``TARGET_NOT_RIGID`` for a pose target (4, 4).

    Rigid: ``|RᵀR − I| ≤ RIGID_TOLERANCE`` entrywise, ``|det R − 1| ≤ RIGID_TOLERANCE`` and the
    last row within ``ROW_TOLERANCE`` of ``(0, 0, 0, 1)``.
    """
    for i in range(4):
        for j in range(4):
            if not math.isfinite(pose[i, j]):
                return TARGET_NOT_FINITE
    row = max(max(abs(pose[3, 0]), abs(pose[3, 1])), max(abs(pose[3, 2]), abs(pose[3, 3] - 1.0)))
    worst = 0.0
    for i in range(3):
        for j in range(i, 3):
            d = pose[0, i] * pose[0, j] + pose[1, i] * pose[1, j] + pose[2, i] * pose[2, j]
            worst = max(worst, abs(d - (1.0 if i == j else 0.0)))
    det = (
        pose[0, 0] * (pose[1, 1] * pose[2, 2] - pose[1, 2] * pose[2, 1])
        - pose[0, 1] * (pose[1, 0] * pose[2, 2] - pose[1, 2] * pose[2, 0])
        + pose[0, 2] * (pose[1, 0] * pose[2, 1] - pose[1, 1] * pose[2, 0])
    )
    if row > ROW_TOLERANCE or worst > RIGID_TOLERANCE or abs(det - 1.0) > RIGID_TOLERANCE:
        return TARGET_NOT_RIGID
    return TARGET_OK


@kernel
def _check_pose_rows(arr, out):
    """:func:`pose_check` of every pose (N, 4, 4) into ``out`` (N,)."""
    for i in range(arr.shape[0]):
        out[i] = pose_check(arr[i])


@kernel
def _check_point_rows(arr, out):
    """:func:`point_check` of every point (N, 3) into ``out`` (N,)."""
    for i in range(arr.shape[0]):
        out[i] = point_check(arr[i])


def _bad_rows(arr, kind):
    """
    ``{row: status}`` of the targets ``arr`` (N, ...) that cannot be solved.

    NaN or infinite values (``TARGET_NOT_FINITE``), and poses that are not rigid transforms
    (``TARGET_NOT_RIGID``, :func:`pose_check`).
    """
    codes = np.empty(arr.shape[0], dtype=np.int64)
    check = _check_pose_rows if kind == 'pose' else _check_point_rows
    check(np.ascontiguousarray(arr, dtype=np.float64), codes)
    return {i: int(codes[i]) for i in np.flatnonzero(codes).tolist()}


def _target_what_why(status, target):
    if status == TARGET_NOT_FINITE:
        return 'target', f'contains NaN or infinite values: {np.asarray(target).tolist()}'
    return 'target pose', f'is not a rigid transform: {np.asarray(target).tolist()}'


def target_words(status, target, r1, reach):
    """
    Why a target of status ``status`` (not ``TARGET_OK``) gets no branch: a ``Reason``.

    ``target`` (3,) or (4, 4); ``r1`` joint 1's axis point and ``reach`` the chain's
    :func:`reach_bound`, for ``TARGET_FAR``.
    """
    if status != TARGET_FAR:
        return Reason(_STATUS_CODES[status], ' '.join(_target_what_why(status, target)))
    target = np.asarray(target)
    pos = target[:3, 3] if target.ndim == 2 else target
    dist = float(np.max(np.abs(pos - r1)))
    return Reason(
        ReasonCode.UNREACHABLE,
        f"unreachable: the target is at least {dist:.4g} m from joint 1's axis point, "
        "beyond the arm's reach "
        f'(at most {reach:.4g} m: the sum of its links) by more than {FAR_FACTOR:g} times',
    )


def _writeable(arr):
    """
    ``arr``, or a copy of it if it is read-only: the kernels are compiled for writeable arrays.

    A read-only array (``chain.home``, a buffer from a message) is another numba type: it would
    compile every kernel again on first use.
    """
    return arr if arr.flags.writeable else arr.copy()


def validate_targets(targets, batch: bool):
    """
    Check and classify targets: returns ``(kind, array)``.

    ``kind`` is ``"point"`` for shape (3,) / (N, 3) or ``"pose"`` for
    (4, 4) / (N, 4, 4); the array always has a leading batch axis.  NaN,
    infinity or any other shape is a ``ValueError`` naming the value.  A
    pose must have an orthonormal rotation block and a ``[0, 0, 0, 1]`` row.
    """
    arr = _writeable(np.asarray(targets, dtype=float))
    kind = _kind_of(arr, batch)
    if not batch:
        arr = arr[None]
    bad = _bad_rows(arr, kind)
    if bad:
        i = min(bad)
        what, why = _target_what_why(bad[i], arr[i])
        raise ValueError(f'{what} {"#" + str(i) + " " if batch else ""}{why}')
    return kind, arr


def validate_target_rows(targets):
    """
    Return a batch's ``(kind, array (N, ...), {row: reason})``.

    The dict names the rows that cannot be solved, and why.

    A wrong shape of the whole batch is a ``ValueError``; a bad row is not
    (``solve_batch`` answers it with zero branches and its reason).
    """
    arr = _writeable(np.asarray(targets, dtype=float))
    kind = _kind_of(arr, True)
    return kind, arr, {
        i: Reason(_STATUS_CODES[st], ' '.join(_target_what_why(st, arr[i])))
        for i, st in _bad_rows(arr, kind).items()
    }
