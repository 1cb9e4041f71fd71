"""
Layer 5 of ik_core: from raw solver candidates to the returned branches.

Every solver produces *candidates* — joint vectors that the algebra says
reach the target — and this module turns them into what users get:

1. **Wrapping** to ``(-π, π]`` (:func:`~ik_core.geometry.angles.wrap`); a candidate with
   a NaN or infinite angle is absent.
2. **FK validation** of the wrapped angles (they are what is returned: wrapping an angle
   of 4e17 rad keeps none of its digits): the residual is ``|Δp|`` for a point target,
   ``max(|Δp|, rotation angle of R_targetᵀ R)`` for a pose (:func:`fk_residual`);
   candidates off by more than the tolerance are dropped (the algebra's word is never
   taken on trust).
3. **De-duplication**: the candidates, lowest residual first, each merge into the first
   branch kept so far that is within ``MERGE_TOL`` rad of it in every joint (wrap-aware),
   or are kept; a survivor of a merge is flagged ``double_root`` (two branches merging: a
   tangent, near-singular configuration) and takes the merged one's flags.
4. **Joint limits** (with ``respect_limits``; angles within ``LIMIT_TOLERANCE`` outside
   a limit count as inside and are clipped onto it).  When some joint's limits are finite
   and wider than one turn, each branch becomes every combination (first joint slowest)
   of its joints' copies: every ``q + 2πk`` inside limits finite on both sides, for one
   finite limit ``q`` moved by whole turns onto the allowed side only when outside, ``q``
   for none.  Otherwise each branch has one copy at most: the lowest ``q + 2πk`` at or
   above a finite lower limit, with one finite limit ``q`` moved only when outside; a
   branch with a joint outside is dropped, and limits that hold every wrapped angle
   leave the branches as they are.
5. **Order**: branches sorted lexicographically by their wrapped angles (rounded to
   1e-9 rad, so that rounding noise never swaps two branches that share a joint value;
   ties in residual order), the copies of a branch together, so the same target always
   lists its branches in the same order.

All five steps are compiled (:func:`finalize_check`: steps 1–3, 5 and the count of step
4; :func:`finalize_expand`: step 4 into output rows); :func:`finalize_one` runs both for
one target inside other kernels, :func:`finalize_batch` for N targets, and
:func:`finalize` is the Python entry that words the reasons.

Per-branch flags (bit masks in the solvers, names in results):

* ``joint{i}_free`` — joint i does not affect the target here (infinitely
  many solutions); the value returned is a documented representative.
* ``double_root`` — two solution branches merged (see 3).
* ``wrist_singular`` — a 6R spherical wrist with axes 4 and 6 aligned: only
  q4 + q6 is determined (q4 = 0 is returned, with ``joint4_free``).
* ``refined`` — found on the idealized geometry of a near-degenerate chain
  and polished on the true chain by Newton steps (:mod:`ik_core.refine`);
  its residual is the true chain's.
"""

from __future__ import annotations

from dataclasses import dataclass
import math

import numpy as np

from .flags import (  # noqa: F401 (re-exported)
    CHECK_ATTITUDE,
    CHECK_POINT,
    CHECK_POSE,
    DOUBLE_ROOT,
    flag_names,
    joint_free_flag,
    REFINED,
    WRIST_SINGULAR,
)
from .geometry.angles import TWO_PI, wrap, wrap_angle
from .model.chain import LIMIT_TOLERANCE, LIMITS_COPIES, LIMITS_SHIFT

# fk_residual is re-exported
from .model.poe_kernel import fk_residual, poe_frame, poe_point  # noqa: F401
from .numerics.jit import batch_kernel, kernel, prange
from .reasons import Reason, reason_code, ReasonCode
from .solvers.base import Candidates  # noqa: F401 (re-exported)
from .turn_copies import kernel_limit_mode, MAX_BRANCHES, within_bound

MERGE_TOL = 1e-6
# branches are ordered by their angles rounded to 1e-9 rad, so rounding never reorders ties
ORDER_RESOLUTION = 1e9


def angle_distance(q1, q2):
    """Wrap-aware per-joint distance ``|wrap(q1 - q2)|`` in [0, π]."""
    return np.abs(wrap_angle(np.asarray(q1) - np.asarray(q2)))


def joint_difference(a, b, limits):
    """
    Per-joint ``a - b`` as the robot moves.

    Wrapped to (-π, π] for a joint without finite limits (a continuous joint:
    its turns are equivalent), plain for a joint with finite limits (its
    angle is absolute: q and q + 2π are different motions).  ``a`` (..., n),
    ``b`` (n,).
    """
    diff = np.asarray(a, dtype=float) - np.asarray(b, dtype=float)
    return np.where(continuous_joints(limits), wrap_angle(diff), diff)


def continuous_joints(limits):
    """Return True for joints without finite limits on both sides."""
    return ~(np.isfinite(limits[:, 0]) & np.isfinite(limits[:, 1]))


def joint_distance(a, b, limits):
    """Distance between configurations for choosing a branch: ``‖joint_difference(a, b)‖₂``."""
    return np.linalg.norm(joint_difference(a, b, limits), axis=-1)


def closest_branch(branches, reference, limits):
    """
    Index of the branch (k, n) closest to ``reference`` by :func:`joint_distance`.

    None if k = 0.
    """
    if len(branches) == 0:
        return None
    return int(np.argmin(joint_distance(branches, reference, limits)))


class Solution:
    """
    Every branch for one target.

    ``q`` (k, n) radians; ``residual`` (k,) FK error (m for points; for
    poses the larger of the position error in m and the rotation error in
    rad); ``flag_bits`` (k,) the per-branch flags as bit masks and ``flags``
    the same as one frozenset of names per branch (see module doc; built on
    first use); ``reason`` why there are no branches ("" otherwise);
    ``solver`` the solver that produced them; ``joint_names`` the chain's.
    """

    __slots__ = (
        'q',
        'residual',
        '_bits',
        '_flags',
        '_reason',
        'solver',
        'joint_names',
        'offset',
        'copies_left_out',
    )

    def __init__(
        self,
        q,
        residual,
        flag_bits,
        reason,
        solver,
        joint_names=None,
        offset=None,
        copies_left_out=0,
    ):
        self.q = q
        self.residual = residual
        self._bits = flag_bits
        self._flags = None
        self._reason = reason  # a str, or a function of no arguments that words it on first use
        self.solver = solver
        self.joint_names = [] if joint_names is None else joint_names
        self.offset = offset  # (k, 2) arms with < 6 joints: see ik_core.short_arms
        # 2π copies beyond the max_branches rows of the solve, not returned
        self.copies_left_out = int(copies_left_out)

    @property
    def flag_bits(self) -> np.ndarray:
        """Return the flags of each branch as int64 bit masks (k,)."""
        return np.asarray(self._bits, dtype=np.int64)

    @property
    def flags(self) -> list:
        """One frozenset of flag names per branch."""
        if self._flags is None:
            n = self.q.shape[1]
            self._flags = [flag_names(int(b), n) for b in self._bits]
        return self._flags

    @property
    def reason(self) -> str:
        """Why there are no branches ('' when there are)."""
        if not isinstance(self._reason, str):
            self._reason = self._reason()
        return self._reason

    @reason.setter
    def reason(self, text):
        self._reason = text

    @property
    def reason_code(self):
        """Return the :class:`~ik_core.reasons.ReasonCode` of :attr:`reason` (NONE: branches)."""
        return reason_code(self.reason)

    def __reduce__(self):
        """Pickle and copy with the reason worded (a function of it does not pickle)."""
        return (
            Solution,
            (self.q, self.residual, self._bits, self.reason, self.solver, self.joint_names,
             self.offset, self.copies_left_out),
        )

    @property
    def count(self) -> int:
        return self.q.shape[0]

    def keep(self, mask) -> None:
        """Keep only the branches where ``mask`` (k,) is true (q, residual, flags, offset)."""
        mask = np.asarray(mask, dtype=bool)
        self.q, self.residual = self.q[mask], self.residual[mask]
        self._bits = np.asarray(self._bits)[mask]
        self._flags = None
        if self.offset is not None:
            self.offset = self.offset[mask]

    def __len__(self):
        return self.count

    def __repr__(self):
        return (
            f'Solution({self.count} branches, solver={self.solver!r}, reason={self.reason!r}, '
            f'q={self.q!r})'
        )


@dataclass
class BatchSolution:
    """
    Branches for N targets: ``q`` (N, K, n) NaN-padded, ``count`` (N,), ``residual`` (N, K).

    ``flag_bits`` (N, K) holds the per-branch flags as bit masks; ``flags``
    gives them as names (built on demand: a large batch need not pay for it).
    """

    q: np.ndarray
    count: np.ndarray
    residual: np.ndarray
    flag_bits: np.ndarray
    reasons: list
    solver: str
    offset: np.ndarray | None = None  # (N, K, 2) arms with < 6 joints: see ik_core.short_arms
    # (N,) 2π copies beyond the max_branches rows of the solve, not returned (None: none)
    copies_left_out: np.ndarray | None = None

    @property
    def reason_codes(self) -> np.ndarray:
        """Return each target's :class:`~ik_core.reasons.ReasonCode` as an int array (N,)."""
        return np.array([reason_code(r) for r in self.reasons], dtype=np.int64).reshape(-1)

    @property
    def flags(self):
        n = self.q.shape[2]
        return [
            [flag_names(int(b), n) for b in self.flag_bits[t, : self.count[t]]]
            for t in range(len(self.count))
        ]

    def __getitem__(self, i) -> Solution:
        k = int(self.count[i])
        return Solution(
            self.q[i, :k].copy(),
            self.residual[i, :k].copy(),
            self.flag_bits[i, :k].copy(),
            self.reasons[i],
            self.solver,
            offset=None if self.offset is None else self.offset[i, :k].copy(),
            copies_left_out=0 if self.copies_left_out is None else self.copies_left_out[i],
        )

    def __len__(self):
        return self.count.shape[0]

    @classmethod
    def empty(cls, N, n, solver):
        """Return N targets without branches (their reasons ''), for :meth:`put_rows`."""
        return cls(
            np.full((N, 0, n), np.nan),
            np.zeros(N, dtype=np.int64),
            np.full((N, 0), np.nan),
            np.zeros((N, 0), dtype=np.int64),
            [''] * N,
            solver,
        )

    def put_rows(self, rows, other):
        """
        Set targets ``rows`` (indices) to those of ``other``, a BatchSolution of ``len(rows)``.

        The branch axis widens to the wider of the two (NaN-padded); offsets and copies left out
        come along when ``other`` has them.
        """
        rows = np.asarray(rows, dtype=np.int64)
        N, K, n = self.q.shape
        width = max(K, other.q.shape[1])
        if width > K:
            pad = width - K
            self.q = np.concatenate([self.q, np.full((N, pad, n), np.nan)], axis=1)
            self.residual = np.concatenate([self.residual, np.full((N, pad), np.nan)], axis=1)
            self.flag_bits = np.concatenate(
                [self.flag_bits, np.zeros((N, pad), dtype=np.int64)], axis=1
            )
            if self.offset is not None:
                self.offset = np.concatenate([self.offset, np.full((N, pad, 2), np.nan)], axis=1)
        k = other.q.shape[1]
        self.q[rows] = np.nan
        self.residual[rows] = np.nan
        self.flag_bits[rows] = 0
        self.q[rows, :k], self.residual[rows, :k] = other.q, other.residual
        self.flag_bits[rows, :k] = other.flag_bits
        self.count[rows] = other.count
        if other.offset is not None:
            if self.offset is None:
                self.offset = np.full((N, width, 2), np.nan)
            self.offset[rows] = np.nan
            self.offset[rows, :k] = other.offset
        if other.copies_left_out is not None:
            if self.copies_left_out is None:
                self.copies_left_out = np.zeros(N, dtype=np.int64)
            self.copies_left_out[rows] = other.copies_left_out
        for j, i in enumerate(rows.tolist()):
            self.reasons[i] = other.reasons[j]


def rotation_angle(R):
    """Angle of rotation matrices (M, 3, 3), accurate near 0 (atan2, not arccos of the trace)."""
    cos = (np.trace(R, axis1=-2, axis2=-1) - 1.0) / 2.0
    v = np.stack(
        [R[..., 2, 1] - R[..., 1, 2], R[..., 0, 2] - R[..., 2, 0], R[..., 1, 0] - R[..., 0, 1]],
        axis=-1,
    )
    return np.arctan2(0.5 * np.linalg.norm(v, axis=-1), cos)


# status codes of the finalize kernels (the Python side words them: see finalize)
FINALIZE_OK = 0  # some branch is returned
FINALIZE_OUTSIDE_LIMITS = 1  # branches passed the FK check, and none has a copy inside the limits
FINALIZE_NO_BRANCH = 2  # no candidate passed the FK check
FINALIZE_OVERFLOW = 3  # finalize_one only: its output arrays have fewer rows than the branches


@kernel
def _merge(q, a, b):
    """
    Step 3's test: wrapped rows ``a``, ``b`` of ``q`` within MERGE_TOL in every joint.

    Wrap-aware.
    """
    # the last joint first: distinct branches nearly always differ there
    for j in range(q.shape[1] - 1, -1, -1):
        d = abs(q[a, j] - q[b, j])
        if d >= MERGE_TOL and abs(d - TWO_PI) >= MERGE_TOL:
            return False
    return True


@kernel
def _order_before(q, a, b):
    """
    Step 5's order: row ``a`` of ``q`` before row ``b``.

    Angles rounded to 1/ORDER_RESOLUTION.
    """
    for j in range(q.shape[1]):
        ka = np.rint(q[a, j] * ORDER_RESOLUTION)
        kb = np.rint(q[b, j] * ORDER_RESOLUTION)
        if ka != kb:
            return ka < kb
    return False


@kernel
def _move_row(q, res, flags, src, dst):
    """Move row ``src`` to ``dst`` ≤ src, rows dst … src − 1 one down (a stable insertion)."""
    for j in range(q.shape[1]):
        v = q[src, j]
        for m in range(src, dst, -1):
            q[m, j] = q[m - 1, j]
        q[dst, j] = v
    r, f = res[src], flags[src]
    for m in range(src, dst, -1):
        res[m] = res[m - 1]
        flags[m] = flags[m - 1]
    res[dst], flags[dst] = r, f


@kernel
def _shift(v, lo, hi):
    """
    Step 4 with one copy at most (:data:`LIMITS_SHIFT`): ``(inside, value)`` of a wrapped angle.

    Both limits finite: the lowest copy ``v + 2πk`` at or above ``lo`` (within
    LIMIT_TOLERANCE); one limit finite: v moved only if outside; clipped onto the limits.
    """
    k = 0.0
    if lo > -np.inf and hi < np.inf:
        k = np.ceil((lo - LIMIT_TOLERANCE - v) / TWO_PI)
    elif lo > -np.inf:
        k = max(np.ceil((lo - LIMIT_TOLERANCE - v) / TWO_PI), 0.0)
    elif hi < np.inf:
        k = min(np.floor((hi + LIMIT_TOLERANCE - v) / TWO_PI), 0.0)
    w = v + TWO_PI * k
    inside = lo - LIMIT_TOLERANCE <= w <= hi + LIMIT_TOLERANCE
    return inside, min(max(w, lo), hi)


@kernel
def _copy_range(v, lo, hi):
    """
    Step 4 with every copy (:data:`LIMITS_COPIES`): ``(k0, count)``, copies ``v + 2π(k0 + i)``.

    Both limits finite: every copy inside (count 0 when none is); one limit finite: the one
    copy on the allowed side (v itself when inside); none: v.
    """
    if lo > -np.inf and hi < np.inf:
        k_lo = np.ceil((lo - LIMIT_TOLERANCE - v) / TWO_PI)
        k_hi = np.floor((hi + LIMIT_TOLERANCE - v) / TWO_PI)
        return k_lo, max(int(k_hi - k_lo) + 1, 0)
    if lo > -np.inf and v < lo - LIMIT_TOLERANCE:
        return np.ceil((lo - LIMIT_TOLERANCE - v) / TWO_PI), 1
    if hi < np.inf and v > hi + LIMIT_TOLERANCE:
        return np.floor((hi + LIMIT_TOLERANCE - v) / TWO_PI), 1
    return 0.0, 1


@kernel
def _copy_value(v, lo, hi, k):
    """
    Return the copy ``v + 2πk`` of :func:`_copy_range`.

    Clipped onto limits finite on both sides.
    """
    w = v + TWO_PI * k
    if lo > -np.inf and hi < np.inf:
        return min(max(w, lo), hi)
    return w


@kernel
def _branch_copies(limits, limit_mode, q, i):
    """How many rows the wrapped branch ``q[i]`` gives in step 4 (0: outside the limits)."""
    if limit_mode == LIMITS_SHIFT:
        for j in range(q.shape[1]):
            if not _shift(q[i, j], limits[j, 0], limits[j, 1])[0]:
                return 0
        return 1
    if limit_mode == LIMITS_COPIES:
        count = 1
        for j in range(q.shape[1]):
            count *= _copy_range(q[i, j], limits[j, 0], limits[j, 1])[1]
        return count
    return 1


@kernel
def finalize_check(
    axes,
    points,
    home,
    limits,
    limit_mode,
    target,
    is_pose,
    cand_q,
    cand_flags,
    tol,
    uq,
    ures,
    uflags,
):
    """
    Stage 1 of finalize for one target: steps 1–3 and 5 of the module doc, and step 4's count.

    Parameters
    ----------
    axes, points, home, limits : float64 arrays (n, 3), (n, 3), (4, 4), (n, 2)
        The chain (:class:`~ik_core.model.chain.ChainArrays`).
    limit_mode : int
        ``ChainArrays.limit_mode(respect_limits)``.
    target : float64 (4, 4)
        The pose; for a point target its translation column (the rotation is not read).
    is_pose : bool
        Whether the target is a pose (else a point).
    cand_q : float64 (K, n)
        The candidates, any angles; a row with a NaN or infinite entry is absent.
    cand_flags : int64 (K,)
        The candidates' flag bits.
    tol : float
        The FK tolerance.
    uq, ures, uflags : float64 (≥ K, n), float64 (≥ K,), int64 (≥ K,)
        Written: rows ``0 … n_unique − 1`` are the distinct branches, wrapped, in step 5's
        order, with their residuals and flags (a survivor of a merge has ``DOUBLE_ROOT`` and
        the merged one's flags); the other rows are scratch.

    Returns
    -------
    (n_unique, n_out, status, n_finite, best) : (int, int, int, int, float)
        ``n_out`` the rows step 4 makes of them (every copy counted); ``status`` one of
        ``FINALIZE_OK``, ``FINALIZE_OUTSIDE_LIMITS``, ``FINALIZE_NO_BRANCH``; ``n_finite`` the
        candidates without NaN or infinite angles; ``best`` the lowest finite residual (NaN if
        none), passed or not.

    """
    K, n = cand_q.shape
    m = 0  # rows 0 … m − 1: the candidates that passed, by residual (stable)
    n_finite = 0
    best = np.nan
    for k in range(K):
        finite = True
        for j in range(n):
            if not math.isfinite(cand_q[k, j]):
                finite = False
        if not finite:
            continue
        n_finite += 1
        for j in range(n):
            uq[m, j] = wrap(cand_q[k, j])  # the wrapped angles are returned, so FK checks them
        r = fk_residual(axes, points, home, uq[m], target, is_pose)
        if math.isfinite(r) and not r >= best:
            best = r
        if not r <= tol:
            continue
        ures[m] = r
        uflags[m] = cand_flags[k]
        pos = m
        while pos > 0 and ures[pos - 1] > r:
            pos -= 1
        _move_row(uq, ures, uflags, m, pos)
        m += 1
    # step 3: each passed candidate, lowest residual first, merges into the first kept branch it
    # is close to, else is kept; kept rows are compacted to the front (row u ≤ i is free)
    u = 0
    for i in range(m):
        dup = -1
        for s in range(u):
            if _merge(uq, s, i):
                dup = s
                break
        if dup >= 0:
            uflags[dup] |= DOUBLE_ROOT | uflags[i]
            continue
        if u != i:
            for j in range(n):
                uq[u, j] = uq[i, j]
            ures[u] = ures[i]
            uflags[u] = uflags[i]
        u += 1
    # step 5: stable insertion by the rounded wrapped angles (ties keep the residual order)
    for i in range(1, u):
        pos = i
        while pos > 0 and _order_before(uq, i, pos - 1):
            pos -= 1
        _move_row(uq, ures, uflags, i, pos)
    n_out = 0
    for i in range(u):
        n_out += _branch_copies(limits, limit_mode, uq, i)
    status = FINALIZE_OK if n_out else (FINALIZE_OUTSIDE_LIMITS if u else FINALIZE_NO_BRANCH)
    return u, n_out, status, n_finite, best


@kernel
def finalize_expand(limits, limit_mode, uq, ures, uflags, n_unique, out_q, out_res, out_flags):
    """
    Stage 2 of finalize for one target: step 4, the branches of stage 1 into output rows.

    ``uq``, ``ures``, ``uflags``: :func:`finalize_check`'s rows ``0 … n_unique − 1``.  Writes
    rows ``0 … n_out − 1`` of ``out_q`` (≥ n_out, n), ``out_res``, ``out_flags`` and returns
    n_out (as stage 1 counted it): each branch inside the limits in stage 1's order, with
    :data:`LIMITS_COPIES` every copy of it, consecutive, in ``itertools.product`` order of the
    joints' copies (the first joint's slowest), each with its branch's residual and flags.
    The outputs may be the inputs themselves (then they need max(K, n_out) rows): survivors
    move to lower rows first, then each survivor's copies, from the last survivor back, go to
    rows at or after its own.
    """
    n = uq.shape[1]
    s = 0  # survivors so far
    n_out = 0
    for i in range(n_unique):
        c = _branch_copies(limits, limit_mode, uq, i)
        if c == 0:
            continue
        n_out += c
        for j in range(n):
            v = uq[i, j]
            if limit_mode == LIMITS_SHIFT:
                v = _shift(v, limits[j, 0], limits[j, 1])[1]
            out_q[s, j] = v
        out_res[s] = ures[i]
        out_flags[s] = uflags[i]
        s += 1
    if limit_mode != LIMITS_COPIES:
        return n_out
    end = n_out
    for r in range(s - 1, -1, -1):  # row r's copies go to rows start … end − 1, start ≥ r
        c = _branch_copies(limits, limit_mode, out_q, r)
        start = end - c
        res, flags = out_res[r], out_flags[r]
        # column by column, the last joint first (column j of row r is read before it is written);
        # stride: rows between one joint's successive values, the product of later joints' counts
        stride = 1
        for j in range(n - 1, -1, -1):
            lo, hi = limits[j, 0], limits[j, 1]
            v = out_q[r, j]
            k0, count = _copy_range(v, lo, hi)
            row = start
            for _ in range(c // (stride * count)):
                for i in range(count):
                    w = _copy_value(v, lo, hi, k0 + i)
                    for _ in range(stride):
                        out_q[row, j] = w
                        row += 1
            stride *= count
        for row in range(start, end):
            out_res[row] = res
            out_flags[row] = flags
        end = start
    return n_out


@kernel
def finalize_one(
    axes,
    points,
    home,
    limits,
    limit_mode,
    target,
    is_pose,
    cand_q,
    cand_flags,
    tol,
    out_q,
    out_res,
    out_flags,
):
    """
    Finalize for one target, compiled: :func:`finalize_check` then :func:`finalize_expand`.

    Arguments as :func:`finalize_check`'s; ``out_q`` float64 (R, n), ``out_res`` float64 (R,),
    ``out_flags`` int64 (R,) with ``R ≥ K · max_copies`` rows (``ChainArrays.max_copies``;
    ``K`` rows suffice when ``limit_mode`` is not :data:`LIMITS_COPIES`) hold stage 1's
    rows, then the ``n_out`` returned branches.  Returns ``(n_unique, n_out, status, n_finite,
    best)`` as :func:`finalize_check`; status ``FINALIZE_OVERFLOW`` (and the rows as stage 1
    left them) when R < max(K, n_out).
    """
    if out_q.shape[0] < cand_q.shape[0]:
        return 0, 0, FINALIZE_OVERFLOW, 0, np.nan
    n_unique, n_out, status, n_finite, best = finalize_check(
        axes,
        points,
        home,
        limits,
        limit_mode,
        target,
        is_pose,
        cand_q,
        cand_flags,
        tol,
        out_q,
        out_res,
        out_flags,
    )
    if n_out > out_q.shape[0]:
        return n_unique, n_out, FINALIZE_OVERFLOW, n_finite, best
    finalize_expand(
        limits, limit_mode, out_q, out_res, out_flags, n_unique, out_q, out_res, out_flags
    )
    return n_unique, n_out, status, n_finite, best


@batch_kernel
def finalize_batch(
    axes, points, home, limits, limit_mode, targets, is_pose, cand_q, cand_flags, tol
):
    """
    Finalize N targets: :func:`finalize_check` over them in prange, then :func:`finalize_expand`.

    Called as ``finalize_batch(N, axes, …)`` (a :class:`~ik_core.numerics.jit.BatchKernel`:
    a few targets run on the calling thread).  ``targets`` float64 (N, 4, 4), ``cand_q``
    float64 (N, K, n), ``cand_flags`` int64 (N, K), the rest as :func:`finalize_check`.
    Returns ``(q, residual, flags, count, status, n_unique, n_finite, best)``: ``q`` (N, Kmax,
    n) NaN-padded, ``residual`` (N, Kmax) NaN-padded, ``flags`` (N, Kmax) 0-padded with Kmax
    the most rows of a target, and per target (N,) what :func:`finalize_check` returns
    (``count`` its n_out).
    """
    N, K, n = cand_q.shape
    uq = np.empty((N, K, n))
    ures = np.empty((N, K))
    uflags = np.empty((N, K), dtype=np.int64)
    n_unique = np.empty(N, dtype=np.int64)
    count = np.empty(N, dtype=np.int64)
    status = np.empty(N, dtype=np.int64)
    n_finite = np.empty(N, dtype=np.int64)
    best = np.empty(N)
    for t in prange(N):
        u, c, st, f, b = finalize_check(
            axes,
            points,
            home,
            limits,
            limit_mode,
            targets[t],
            is_pose,
            cand_q[t],
            cand_flags[t],
            tol,
            uq[t],
            ures[t],
            uflags[t],
        )
        n_unique[t] = u
        count[t] = c
        status[t] = st
        n_finite[t] = f
        best[t] = b
    kmax = 0
    for t in range(N):
        kmax = max(kmax, count[t])
    q = np.full((N, kmax, n), np.nan)
    res = np.full((N, kmax), np.nan)
    flags = np.zeros((N, kmax), dtype=np.int64)
    for t in prange(N):
        finalize_expand(
            limits, limit_mode, uq[t], ures[t], uflags[t], n_unique[t], q[t], res[t], flags[t]
        )
    return q, res, flags, count, status, n_unique, n_finite, best


def finalize(
    chain,
    targets,
    cand: Candidates,
    solver: str,
    respect_limits=True,
    tolerance=1e-6,
    check=-1,
    max_branches=MAX_BRANCHES,
) -> BatchSolution:
    """
    Validate, wrap, de-duplicate, apply limits and order (module doc, steps 1–5) for N targets.

    ``targets`` (N, 3) points or (N, 4, 4) poses; ``cand`` the solver's :class:`Candidates`.
    The work is :func:`finalize_batch`'s (for one target as for many); the reasons of targets
    without a branch are worded here from its status codes.  ``check`` (≥ 0) overrides the FK
    check's mode for pose targets (``CHECK_*``; a plan's ``check``).  A target gets at most
    ``max_branches`` rows (:func:`~ik_core.turn_copies.within_bound`).
    """
    a = chain.arrays
    q = np.ascontiguousarray(cand.q, dtype=np.float64)
    bits = np.ascontiguousarray(cand.flags, dtype=np.int64)
    N = q.shape[0]
    mode, bounded = kernel_limit_mode(a, respect_limits, q.shape[1])
    targets = np.asarray(targets, dtype=np.float64)
    # the FK check's mode (CHECK_*): a pose target's is the family plan's when it names one
    is_pose = CHECK_POSE if targets.ndim == 3 else CHECK_POINT
    if targets.ndim == 3 and check >= 0:
        is_pose = check
    if targets.ndim == 3:
        poses = np.ascontiguousarray(targets)
    else:
        poses = np.zeros((N, 4, 4))
        poses[:, :3, 3] = targets
    q_out, r_out, b_out, count, status, n_unique, n_finite, best = finalize_batch(
        N,
        a.axes,
        a.points,
        a.home,
        a.limits,
        mode,
        poses,
        is_pose,
        q,
        bits,
        tolerance,
    )
    q_out, r_out, b_out, count, left_out = within_bound(a.limits, q_out, r_out, b_out, count,
                                                        bounded, max_branches)
    reasons = [''] * N
    for t in np.flatnonzero(count == 0).tolist():
        reasons[t] = no_branch_reason(
            status[t], n_unique[t], cand.reasons[t], n_finite[t], best[t], tolerance
        )
    return BatchSolution(q_out, count, r_out, b_out, reasons, solver, copies_left_out=left_out)


def no_branch_reason(status, n_unique, solver_reason, n_finite, best, tolerance):
    """
    Why a target has no branch: a :class:`~ik_core.reasons.Reason`.

    From what the finalize kernels return and the solver's own reason.
    """
    if status == FINALIZE_OUTSIDE_LIMITS:
        return Reason(
            ReasonCode.OUTSIDE_LIMITS, f'all {int(n_unique)} branches lie outside the joint limits'
        )
    if solver_reason:
        return solver_reason
    return Reason(
        ReasonCode.FK_CHECK,
        f'no candidate passed the FK check ({int(n_finite)} candidates, best residual '
        f'{float(best):.3g} > tolerance {tolerance:g})',
    )
