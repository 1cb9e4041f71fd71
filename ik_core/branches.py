"""Layer 5 of ik_core: from raw solver candidates to the returned branches.

Every solver produces *candidates* — joint vectors that the algebra says
reach the target — and this module turns them into what users get:

1. **FK validation**: each candidate's forward kinematics is compared with
   the target; candidates off by more than the tolerance are dropped (the
   algebra's word is never taken on trust).
2. **Wrapping** to ``(-π, π]``.
3. **De-duplication**: candidates closer than ``MERGE_TOL`` rad (wrap-aware,
   per joint) are one branch; the survivor is flagged ``double_root``
   (two branches merging: a tangent, near-singular configuration).
4. **Joint limits**: with ``respect_limits`` each branch is replaced by every
   ``q + 2πk`` that lies inside the limits (so a joint allowed to turn more
   than once yields all its turns); branches with no such copy are dropped.
5. **Order**: branches sorted lexicographically by their wrapped angles
   (rounded to 1e-9 rad, so that rounding noise never swaps two branches that
   share a joint value), so the same target always lists its branches in the
   same order.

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

import itertools
import math
from dataclasses import dataclass, field

import numpy as np

from .flags import DOUBLE_ROOT, REFINED, WRIST_SINGULAR, flag_names, joint_free_flag  # noqa: F401 (re-exported)
from .model.chain import COMPONENT_FK_MIN_BATCH

MERGE_TOL = 1e-6
ORDER_RESOLUTION = 1e9  # branches are ordered by their angles rounded to 1e-9 rad, so rounding never reorders ties


def wrap_angle(q):
    """Angles wrapped to ``(-π, π]``."""
    q = np.asarray(q, dtype=float)
    w = q - (2.0 * np.pi) * np.floor((q + np.pi) / (2.0 * np.pi))  # [-π, π); 10× faster than np.mod with NaNs
    return np.where(w == -np.pi, np.pi, w)


def angle_distance(q1, q2):
    """Wrap-aware per-joint distance ``|wrap(q1 - q2)|`` in [0, π]."""
    return np.abs(wrap_angle(np.asarray(q1) - np.asarray(q2)))


def expand_into_limits(q, limits, eps=1e-9):
    """Every copy ``q + 2πk`` (per joint) inside ``limits``; shape (m, n), m ≥ 0.

    ``q`` is wrapped first.  A joint with infinite limits keeps its wrapped
    value only (a continuous joint: one representative per turn class).
    """
    q = wrap_angle(q)
    options = []
    for qi, (lo, hi) in zip(q, limits):
        if not (np.isfinite(lo) and np.isfinite(hi)):
            if (np.isfinite(lo) and qi < lo - eps) or (np.isfinite(hi) and qi > hi + eps):
                # half-infinite limits: shift into the allowed side
                k = np.ceil((lo - eps - qi) / (2 * np.pi)) if np.isfinite(lo) else np.floor((hi + eps - qi) / (2 * np.pi))
                options.append([qi + 2 * np.pi * k])
            else:
                options.append([qi])
            continue
        k_lo = np.ceil((lo - eps - qi) / (2.0 * np.pi))
        k_hi = np.floor((hi + eps - qi) / (2.0 * np.pi))
        vals = [min(max(qi + 2.0 * np.pi * k, lo), hi) for k in np.arange(k_lo, k_hi + 1)]
        if not vals:
            return np.empty((0, q.size))
        options.append(vals)
    grids = np.meshgrid(*options, indexing="ij")
    return np.stack([g.ravel() for g in grids], axis=1)


def joint_difference(a, b, limits):
    """Per-joint ``a - b`` as the robot moves.

    Wrapped to (-π, π] for a joint without finite limits (a continuous joint:
    its turns are equivalent), plain for a joint with finite limits (its
    angle is absolute: q and q + 2π are different motions).  ``a`` (..., n),
    ``b`` (n,).
    """
    diff = np.asarray(a, dtype=float) - np.asarray(b, dtype=float)
    return np.where(continuous_joints(limits), wrap_angle(diff), diff)


def continuous_joints(limits):
    """True for joints without finite limits on both sides."""
    return ~(np.isfinite(limits[:, 0]) & np.isfinite(limits[:, 1]))


def joint_distance(a, b, limits):
    """Distance between configurations for choosing a branch: ``‖joint_difference(a, b)‖₂``."""
    return np.linalg.norm(joint_difference(a, b, limits), axis=-1)


def closest_branch(branches, reference, limits):
    """Index of the branch (k, n) closest to ``reference`` by :func:`joint_distance`; None if k = 0."""
    if len(branches) == 0:
        return None
    return int(np.argmin(joint_distance(branches, reference, limits)))


@dataclass
class Candidates:
    """What a solver returns for a batch of N targets before validation.

    ``q``: (N, K, n) joint vectors, NaN rows for absent candidates.
    ``flags``: (N, K) int bit masks.  ``reasons``: one string per target,
    saying why it has no candidate ("" when it has some).
    """

    q: np.ndarray
    flags: np.ndarray
    reasons: list


@dataclass
class Solution:
    """Every branch for one target.

    ``q`` (k, n) radians; ``residual`` (k,) FK error (m for points; for
    poses the larger of the position error in m and the rotation error in
    rad); ``flags`` one frozenset of names per branch (see module doc);
    ``reason`` why there are no branches ("" otherwise); ``solver`` the
    solver that produced them.
    """

    q: np.ndarray
    residual: np.ndarray
    flags: list
    reason: str
    solver: str
    joint_names: list = field(default_factory=list)

    @property
    def count(self) -> int:
        return self.q.shape[0]

    def __len__(self):
        return self.count


@dataclass
class BatchSolution:
    """Branches for N targets: ``q`` (N, K, n) NaN-padded, ``count`` (N,), ``residual`` (N, K).

    ``flag_bits`` (N, K) holds the per-branch flags as bit masks; ``flags``
    gives them as names (built on demand: a large batch need not pay for it).
    """

    q: np.ndarray
    count: np.ndarray
    residual: np.ndarray
    flag_bits: np.ndarray
    reasons: list
    solver: str

    @property
    def flags(self):
        n = self.q.shape[2]
        return [[flag_names(int(b), n) for b in self.flag_bits[t, : self.count[t]]] for t in range(len(self.count))]

    def __getitem__(self, i) -> Solution:
        k = int(self.count[i])
        n = self.q.shape[2]
        return Solution(self.q[i, :k].copy(), self.residual[i, :k].copy(), [flag_names(int(b), n) for b in self.flag_bits[i, :k]],
                        self.reasons[i], self.solver)

    def __len__(self):
        return self.count.shape[0]


def rotation_angle(R):
    """Angle of rotation matrices (M, 3, 3), accurate near 0 (atan2, not arccos of the trace)."""
    cos = (np.trace(R, axis1=-2, axis2=-1) - 1.0) / 2.0
    v = np.stack([R[..., 2, 1] - R[..., 1, 2], R[..., 0, 2] - R[..., 2, 0], R[..., 1, 0] - R[..., 0, 1]], axis=-1)
    return np.arctan2(0.5 * np.linalg.norm(v, axis=-1), cos)


def target_residuals(chain, q, targets):
    """FK error of candidates ``q`` (N, K, n) against ``targets`` (N, 3) or (N, 4, 4).

    NaN rows give NaN residuals.  Poses: ``max(|Δp|, rotation angle)``.
    """
    N, K, n = q.shape
    flat = q.reshape(N * K, n)
    ok = np.all(np.isfinite(flat), axis=1)
    res = np.full(N * K, np.nan)
    if not np.any(ok):
        return res.reshape(N, K)
    tgt = np.repeat(targets, K, axis=0)[ok]
    if ok.sum() >= COMPONENT_FK_MIN_BATCH:
        fkc = chain.component_fk
        res[ok] = fkc.point_errors(flat[ok], tgt) if tgt.ndim == 2 else fkc.pose_errors(flat[ok], tgt)
        return res.reshape(N, K)
    T = chain.fk(flat[ok])
    if tgt.ndim == 2:
        res[ok] = np.linalg.norm(T[:, :3, 3] - tgt, axis=1)
    else:
        dp = np.linalg.norm(T[:, :3, 3] - tgt[:, :3, 3], axis=1)
        res[ok] = np.maximum(dp, rotation_angle(np.einsum("nji,njk->nik", tgt[:, :3, :3], T[:, :3, :3])))
    return res.reshape(N, K)


def pose_residuals_small(chain, q, pose):
    """FK error of a few candidates ``q`` (k, n), all finite, against one pose (4, 4): a list of k floats.

    The residual of :func:`target_residuals` (``max(|Δp|, rotation angle)``,
    the angle from ``‖R − R_d‖_F² = 8 sin²(θ/2)``) with the fewest numpy
    calls, for the single-target fast paths.
    """
    D = chain.fk_products(q)[:, :3, :] - pose[:3, :]
    out = []
    sqrt, asin = math.sqrt, math.asin
    for c0, c1, c2, c3 in np.einsum("kij,kij->kj", D, D).tolist():  # squared column errors: rotation 0–2, translation 3
        out.append(max(sqrt(c3), 2.0 * asin(min(sqrt(0.125 * (c0 + c1 + c2)), 1.0))))
    return out


def single_pose_solution(chain, candidates, pose, tolerance, plan, respect_limits, solver, names, distinct=False):
    """A 6R fast path's :class:`Solution` from its raw candidates (list of 6-tuples), or None.

    Every candidate is FK-checked against ``pose`` at once (one numpy call
    beats eight scalar 6-joint products), then :func:`single_solution`
    (``distinct`` as there).
    """
    if not candidates:
        return None
    res = pose_residuals_small(chain, np.array(candidates), pose)
    found = [(q, r) for q, r in zip(candidates, res) if r <= tolerance]
    return single_solution(found, plan, respect_limits, solver, names, distinct)


def finalize(chain, targets, cand: Candidates, solver: str, respect_limits=True, tolerance=1e-6) -> BatchSolution:
    """Validate, wrap, de-duplicate, apply limits and order (module doc, steps 1–5), vectorized over the batch.

    Joints whose limits span more than one turn (several copies of a branch)
    take the per-target path :func:`_finalize_per_target`.
    """
    lo, hi = chain.limits[:, 0], chain.limits[:, 1]
    multi_turn = np.isfinite(lo) & np.isfinite(hi) & (hi - lo > 2 * np.pi + 1e-9)
    if respect_limits and np.any(multi_turn):
        return _finalize_per_target(chain, targets, cand, solver, respect_limits, tolerance)
    N, K, n = cand.q.shape
    # the wrapped angles are what is returned, so they are what FK checks: wrapping an angle of 4e17 rad (a Newton
    # step on a closure that is flat) keeps none of its digits, and the unwrapped one had passed the check
    q = wrap_angle(cand.q)
    res = target_residuals(chain, q, targets)
    valid = np.isfinite(res) & (res <= tolerance)
    # 3. wrap (done); 4. de-duplicate, the lowest residual first
    order = np.argsort(np.where(valid, res, np.inf), axis=1, kind="stable")
    take = lambda a: np.take_along_axis(a, order.reshape(N, K, *([1] * (a.ndim - 2))), axis=1)  # noqa: E731
    q, res, valid, bits = take(q), take(res), take(valid), take(cand.flags.astype(np.int64))
    # pairs i < j only; q is wrapped to (-π, π], so the wrap-aware distance is min(|d|, 2π - |d|)
    pi_, pj_ = np.triu_indices(K, 1)
    # the last joint first (distinct branches nearly always differ there), the others only for the pairs it leaves
    d_last = np.abs(q[:, pi_, -1] - q[:, pj_, -1])
    pair_close = ((d_last < MERGE_TOL) | (np.abs(d_last - 2.0 * np.pi) < MERGE_TOL)) & valid[:, pi_] & valid[:, pj_]
    t_pair, p_pair = np.nonzero(pair_close)
    if t_pair.size and n > 1:
        d = np.abs(q[t_pair, pi_[p_pair], :-1] - q[t_pair, pj_[p_pair], :-1])
        pair_close[t_pair, p_pair] = np.all((d < MERGE_TOL) | (np.abs(d - 2.0 * np.pi) < MERGE_TOL), axis=-1)
    close = np.zeros((N, K, K), dtype=bool)
    close[:, pi_, pj_] = pair_close
    dup = np.any(close, axis=1)
    if np.any(dup):
        t_idx, j_idx = np.nonzero(dup)
        i_idx = np.argmax(close[t_idx, :, j_idx], axis=1)
        np.bitwise_or.at(bits, (t_idx, i_idx), bits[t_idx, j_idx] | DOUBLE_ROOT)
    kept = valid & ~dup
    # 5. joint limits: one copy per branch at most (no joint turns more than once)
    if respect_limits and not np.all((lo <= -np.pi) & (hi >= np.pi)):
        two_pi = 2.0 * np.pi
        k_lo = np.where(np.isfinite(lo), np.ceil((lo - 1e-9 - q) / two_pi), 0.0)
        k_hi = np.where(np.isfinite(hi), np.floor((hi + 1e-9 - q) / two_pi), 0.0)
        # both finite: the one copy at or above lo; half-infinite: move only if outside (as expand_into_limits)
        k = np.where(np.isfinite(lo) & np.isfinite(hi), k_lo,
                     np.where(np.isfinite(lo), np.maximum(k_lo, 0.0), np.where(np.isfinite(hi), np.minimum(k_hi, 0.0), 0.0)))
        shifted = q + two_pi * k
        inside = (shifted >= lo - 1e-9) & (shifted <= hi + 1e-9)
        inside = np.where(np.isnan(q), True, inside)
        limited = kept & np.all(inside, axis=-1)
        shifted = np.clip(shifted, lo, hi)
    else:  # no limits, or limits holding every wrapped angle (-π, π]: the wrapped branches as they are
        limited, shifted = kept, q
    # 6. order by the wrapped angles, kept branches first
    # rows not returned get +inf keys, so they sort after every returned one (their order among themselves is unused)
    keys = np.where(limited[:, :, None], np.round(q * ORDER_RESOLUTION), np.inf)
    order = np.lexsort([keys[:, :, j] for j in range(n - 1, -1, -1)], axis=-1)
    limited, shifted, res, bits = (np.take_along_axis(a, order.reshape(N, K, *([1] * (a.ndim - 2))), axis=1) for a in (limited, shifted, res, bits))
    count = limited.sum(axis=1)
    Kmax = int(count.max()) if N else 0
    q_out = np.where(limited[:, :Kmax, None], shifted[:, :Kmax], np.nan)
    r_out = np.where(limited[:, :Kmax], res[:, :Kmax], np.nan)
    b_out = np.where(limited[:, :Kmax], bits[:, :Kmax], 0)
    reasons = ["" if c else r for r, c in zip(cand.reasons, (count > 0).tolist())]
    for t in np.flatnonzero(count == 0).tolist():
        reasons[t] = _no_branch_reason(cand, res, valid, kept, t, tolerance)
    return BatchSolution(q_out, count, r_out, b_out, reasons, solver)


def _no_branch_reason(cand, res, valid, kept, t, tolerance):
    if np.any(kept[t]):
        return f"all {int(kept[t].sum())} branches lie outside the joint limits"
    if cand.reasons[t]:
        return cand.reasons[t]
    n_cand = int(np.sum(np.all(np.isfinite(cand.q[t]), axis=1)))
    best = np.nanmin(res[t]) if n_cand and np.any(np.isfinite(res[t])) else np.nan
    return f"no candidate passed the FK check ({n_cand} candidates, best residual {best:.3g} > tolerance {tolerance:g})"


def _finalize_per_target(chain, targets, cand: Candidates, solver: str, respect_limits=True, tolerance=1e-6) -> BatchSolution:
    """Steps 1–5 target by target: the general path, for joints whose limits allow more than one turn."""
    N, K, n = cand.q.shape
    wrapped = wrap_angle(cand.q)  # checked as returned (see finalize)
    res = target_residuals(chain, wrapped, targets)
    per_q, per_res, per_bits, reasons = [], [], [], []
    for t in range(N):
        good = np.flatnonzero(np.isfinite(res[t]) & (res[t] <= tolerance))
        kept_q, kept_r, kept_f = [], [], []
        for k in sorted(good, key=lambda k: res[t, k]):
            qk = wrapped[t, k]
            dup = next((j for j, qj in enumerate(kept_q) if np.all(angle_distance(qj, qk) < MERGE_TOL)), None)
            if dup is not None:
                kept_f[dup] |= DOUBLE_ROOT | int(cand.flags[t, k])
                continue
            kept_q.append(qk)
            kept_r.append(res[t, k])
            kept_f.append(int(cand.flags[t, k]))
        out_q, out_r, out_f = [], [], []
        for qk, rk, fk in zip(kept_q, kept_r, kept_f):
            copies = expand_into_limits(qk, chain.limits) if respect_limits else qk[None, :]
            for c in copies:
                out_q.append(c)
                out_r.append(rk)
                out_f.append(fk)
        if out_q:
            reason = ""
        elif kept_q:
            reason = f"all {len(kept_q)} branches lie outside the joint limits"
        else:
            valid = np.isfinite(res) & (res <= tolerance)
            reason = _no_branch_reason(cand, res, valid, valid, t, tolerance)
        if out_q:
            keys = np.round(wrap_angle(np.array(out_q)) * ORDER_RESOLUTION)
            order = np.lexsort(keys.T[::-1]).tolist()  # lexicographic by the wrapped angles, joint 1 first
        else:
            order = []
        per_q.append([out_q[i] for i in order])
        per_res.append([out_r[i] for i in order])
        per_bits.append([out_f[i] for i in order])
        reasons.append(reason)
    Kmax = max([len(x) for x in per_q] + [0])
    q_out = np.full((N, Kmax, n), np.nan)
    r_out = np.full((N, Kmax), np.nan)
    b_out = np.zeros((N, Kmax), dtype=np.int64)
    count = np.array([len(x) for x in per_q], dtype=int)
    for t in range(N):
        if count[t]:
            q_out[t, : count[t]] = per_q[t]
            r_out[t, : count[t]] = per_res[t]
            b_out[t, : count[t]] = per_bits[t]
    return BatchSolution(q_out, count, r_out, b_out, reasons, solver)


_TWO_PI = 2.0 * math.pi


def _wrap_scalar(a):
    """:func:`wrap_angle` for one float."""
    w = a - _TWO_PI * math.floor((a + math.pi) / _TWO_PI)
    return math.pi if w == -math.pi else w


class LimitPlan:
    """A chain's joint limits as plain floats, for the scalar fast paths (built once per chain).

    ``multi_turn``: some joint may turn more than once; then ``copies(v, j)``
    gives every 2π copy of a wrapped angle inside joint j's limits (as
    :func:`expand_into_limits`).  Otherwise ``shift(v, j)`` is step 4 of the
    module doc for one wrapped angle: the copy of ``v`` inside joint j's
    limits, or None.
    """

    def __init__(self, limits):
        self.lo = [float(v) for v in limits[:, 0]]
        self.hi = [float(v) for v in limits[:, 1]]
        self.multi_turn = any(math.isfinite(a) and math.isfinite(b) and b - a > _TWO_PI + 1e-9 for a, b in zip(self.lo, self.hi))
        self.unlimited = all(not math.isfinite(a) and not math.isfinite(b) for a, b in zip(self.lo, self.hi))
        # every wrapped angle (-π, π] lies inside every joint's limits: step 4 leaves wrapped branches as they are
        self.wrapped_inside = not self.multi_turn and all(a <= -math.pi and b >= math.pi for a, b in zip(self.lo, self.hi))

    def copies(self, v, j):
        """Every ``v + 2πk`` inside joint j's limits (both finite), else ``[shift(v, j)]``: :func:`expand_into_limits` for one joint."""
        a, b = self.lo[j], self.hi[j]
        if a > -math.inf and b < math.inf:
            k_lo, k_hi = math.ceil((a - 1e-9 - v) / _TWO_PI), math.floor((b + 1e-9 - v) / _TWO_PI)
            return [min(max(v + _TWO_PI * k, a), b) for k in range(k_lo, k_hi + 1)]
        w = self.shift(v, j)
        return [] if w is None else [w]

    def shift(self, v, j):
        a, b = self.lo[j], self.hi[j]
        if a <= v <= b:
            return v  # inside already: the copy every branch of the rule below picks
        fa, fb = a > -math.inf, b < math.inf
        if fa and fb:
            k = math.ceil((a - 1e-9 - v) / _TWO_PI)
        elif fa:
            k = max(math.ceil((a - 1e-9 - v) / _TWO_PI), 0)
        elif fb:
            k = min(math.floor((b + 1e-9 - v) / _TWO_PI), 0)
        else:
            return v
        w = v + _TWO_PI * k if k else v
        if w < a - 1e-9 or w > b + 1e-9:
            return None
        return a if w < a else (b if w > b else w)


def angles_distinct(vectors):
    """True when no two of ``vectors`` (tuples of angles, radians) are within ``MERGE_TOL`` in every coordinate (wrap-aware).

    The merge test of step 3 for a few vectors.  A fast path that proves its
    branches distinct on the subproblems' outputs (fewer, shorter vectors:
    the position triples, then each wrist pair) passes ``distinct=True`` to
    :func:`single_solution` and skips the test on the full branches.
    """
    two_pi = 2.0 * math.pi
    for i in range(1, len(vectors)):
        qi = vectors[i]
        for j in range(i):
            for a, b in zip(qi, vectors[j]):
                d = abs(a - b) % two_pi
                if MERGE_TOL <= d <= two_pi - MERGE_TOL:
                    break
            else:
                return False
    return True


def single_solution(found, plan, respect_limits, solver, names, distinct=False):
    """The :class:`Solution` of a scalar fast path from its FK-checked branches, or None.

    ``found``: ``[(q tuple, residual), ...]``; ``plan`` the chain's
    :class:`LimitPlan`.  Steps 2–5 of the module doc for one target; None
    (take the vectorized path) when there is no branch, when two branches
    merge (they get the ``double_root`` flag there) or when every branch is
    outside the limits (the reason is worded there).  ``distinct``: the caller
    has proved that no two candidates merge (:func:`angles_distinct` on its
    subproblems' outputs), so step 3 is skipped.  A joint whose limits span
    more than one turn gives every 2π copy of each branch, in the order of
    :func:`_finalize_per_target`.
    """
    if not found:
        return None
    pi, wrap = math.pi, _wrap_scalar
    wrapped = [[v if -pi < v <= pi else wrap(v) for v in q] for q, _ in found]
    if not distinct and not angles_distinct(wrapped):
        return None
    keyed = []
    limited = respect_limits and not plan.unlimited and not plan.wrapped_inside
    n = len(plan.lo)
    lo, hi, R = plan.lo, plan.hi, ORDER_RESOLUTION
    for q, (_, res) in zip(wrapped, found):
        key = [round(v * R) for v in q]
        if limited and plan.multi_turn:  # every 2π copy inside the limits, as expand_into_limits
            for copy in itertools.product(*[plan.copies(q[j], j) for j in range(n)]):
                keyed.append((key, copy, res))
            continue
        shifted = q
        if limited:
            shifted = [v if lo[j] <= v <= hi[j] else plan.shift(v, j) for j, v in enumerate(q)]
            if None in shifted:
                continue
        keyed.append((key, shifted, res))
    if not keyed:
        return None
    keyed.sort(key=_first)
    return Solution(np.array([o[1] for o in keyed]), np.array([o[2] for o in keyed]), [_NO_FLAGS] * len(keyed), "", solver, list(names))


def _first(item):
    return item[0]


_NO_FLAGS = frozenset()
