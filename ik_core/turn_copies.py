"""
The 2π copies of branches on joints that turn more than once, bounded per target.

A joint whose limits are wider than one turn reaches an angle ``v`` also as ``v + 2πk`` for
every ``k`` that stays inside them: each such copy is a branch (the robot moves differently to
it).  The copies multiply over the joints: six joints of ±100 rad give about 10⁹ copies of each
branch.  The solve option ``max_branches`` (default :data:`MAX_BRANCHES`) bounds the rows of one
target.  The kernels lay out the copies themselves while their worst case
(``ChainArrays.max_copies`` times the family's rows) fits :data:`COPIES_BUFFER_ROWS`; beyond that
they return each branch once (its lowest copy inside the limits, ``LIMITS_SHIFT``).  Either way, a
target with more than ``max_branches`` rows gets them from :func:`bounded_copies`: every branch
first once, then twice, and so on, each branch's copies in ``itertools.product`` order of its
joints' turns (as the kernels' own copies).  The number left out is each Solution's
``copies_left_out``.

Angles in radians; limits ``(n, 2)`` as :class:`~ik_core.model.chain.Chain`'s.
"""

from __future__ import annotations

import numpy as np

from .geometry.angles import TWO_PI
from .model.chain import LIMIT_TOLERANCE, LIMITS_COPIES, LIMITS_SHIFT

# the most branches (2π copies included) one target gets by default (the solve option
# max_branches); the arms in urdf/ have at most 512 (the UR5e's ±2π joints: 2⁶ copies of each of
# 8 branches)
MAX_BRANCHES = 1024
# the most rows the kernels lay out for one target (a UR5e's worst case is 8 · 3⁶ = 5832)
COPIES_BUFFER_ROWS = 1 << 16


def copies_left_out_words(count, cap=MAX_BRANCHES):
    """Say that ``count`` 2π copies were left out, beyond ``cap`` (the CLI's line, the node's)."""
    return (
        f'{count} 2π copies left out: more than {cap} branches (joints that turn more '
        'than once); narrow the joint limits, or raise max_branches, for more'
    )


def kernel_limit_mode(arrays, respect_limits, rows):
    """
    Return ``(mode, bounded)``: the kernels' limit mode for a family of ``rows`` candidates.

    ``bounded``: the copies would pass :data:`COPIES_BUFFER_ROWS`, so the kernels give each branch
    once (``LIMITS_SHIFT``) and :func:`bounded_copies` makes the copies.
    """
    mode = arrays.limit_mode(respect_limits)
    if mode == LIMITS_COPIES and rows * arrays.max_copies > COPIES_BUFFER_ROWS:
        return LIMITS_SHIFT, True
    return mode, False


def within_bound(limits, q, residual, bits, count, lowest, cap=MAX_BRANCHES):
    """
    Return a finalized batch ``(q, residual, bits, count, left_out)`` within ``cap`` rows each.

    ``lowest``: the rows are each branch once at its lowest copy (``kernel_limit_mode``'s
    ``bounded``), laid out here; else the kernels' copies, and a target with more rows than the
    bound has them laid out again from its branches' lowest copies (the first row of each run of
    copies).  ``left_out`` None when nothing is left out.
    """
    if lowest:
        return bounded_copies(limits, q, residual, bits, count, cap)
    over = np.flatnonzero(np.asarray(count) > cap)
    if over.size == 0:
        return q, residual, bits, count, None
    n = q.shape[2]
    first = np.full((len(over), q.shape[1], n), np.nan)
    first_res = np.full((len(over), q.shape[1]), np.nan)
    first_bits = np.zeros((len(over), q.shape[1]), dtype=np.int64)
    first_count = np.zeros(len(over), dtype=np.int64)
    for j, t in enumerate(over.tolist()):
        rows = q[t, : int(count[t])]
        wrapped = np.angle(np.exp(1j * rows))
        starts = np.ones(len(rows), dtype=bool)
        starts[1:] = np.any(np.abs(np.angle(np.exp(1j * (wrapped[1:] - wrapped[:-1])))) > 1e-9,
                            axis=1)
        keep = np.flatnonzero(starts)
        first[j, : len(keep)] = rows[keep]
        first_res[j, : len(keep)] = residual[t, keep]
        first_bits[j, : len(keep)] = bits[t, keep]
        first_count[j] = len(keep)
    bq, bres, bbits, bcount, bleft = bounded_copies(limits, first, first_res, first_bits,
                                                    first_count, cap)
    width = max(q.shape[1] if np.any(np.asarray(count) > 0) else 0, bq.shape[1])
    q = q[:, :width].copy()
    residual, bits, count = residual[:, :width].copy(), bits[:, :width].copy(), count.copy()
    left_out = np.zeros(len(count), dtype=np.int64)
    for j, t in enumerate(over.tolist()):
        q[t], residual[t], bits[t] = np.nan, np.nan, 0
        m = int(bcount[j])
        q[t, :m], residual[t, :m], bits[t, :m] = bq[j, :m], bres[j, :m], bbits[j, :m]
        count[t] = m
        left_out[t] = bleft[j]
    width = int(count.max())
    return q[:, :width], residual[:, :width], bits[:, :width], count, left_out


def _quotas(copies, cap):
    """
    Return how many copies of each branch to keep: every branch once, then twice, … up to ``cap``.

    ``copies`` (k,) floats (a product of turns can pass int64).
    """
    if copies.sum() <= cap:
        return copies.astype(np.int64)
    levels = np.sort(copies)
    # the largest level L with sum(min(copies, L)) <= cap, then one more to the first branches
    low, high = 0, int(min(levels[-1], cap))
    while low < high:
        mid = (low + high + 1) // 2
        if np.minimum(copies, mid).sum() <= cap:
            low = mid
        else:
            high = mid - 1
    quota = np.minimum(copies, low).astype(np.int64)
    spare = cap - int(quota.sum())
    for b in np.flatnonzero(copies > low)[:spare].tolist():
        quota[b] += 1
    return quota


def bounded_copies(limits, q, residual, bits, count, cap=MAX_BRANCHES):
    """
    Return the 2π copies of branches ``q`` (N, K, n), at most ``cap`` rows per target.

    ``q`` holds each branch once, at its lowest copy inside the limits (NaN-padded after
    ``count[t]`` rows); ``residual`` (N, K) and ``bits`` (N, K) go with each copy.  Returns
    ``(q, residual, bits, count, left_out)``, the copies NaN-padded, ``left_out`` (N,) the copies
    not returned.
    """
    N, K, n = q.shape
    lo, hi = limits[:, 0], limits[:, 1]
    both = np.isfinite(lo) & np.isfinite(hi)
    rows = []
    left_out = np.zeros(N, dtype=np.int64)
    for t in range(N):
        k = int(count[t])
        branches = q[t, :k]
        turns = np.where(
            both, np.floor((hi + LIMIT_TOLERANCE - branches) / TWO_PI) + 1.0, 1.0
        ).clip(min=1.0)
        copies = np.prod(turns, axis=1)
        quota = _quotas(copies, cap)
        left = copies.sum() - quota.sum()
        left_out[t] = int(min(left, np.iinfo(np.int64).max))
        parts = []
        for b in range(k):
            shape = tuple(int(m) for m in turns[b])
            offsets = np.stack(
                np.unravel_index(np.arange(quota[b]), shape), axis=1
            ) if quota[b] else np.empty((0, n), dtype=np.int64)
            w = np.minimum(np.maximum(branches[b] + TWO_PI * offsets, lo), hi)
            parts.append((w, np.full(len(w), residual[t, b]), np.full(len(w), bits[t, b])))
        rows.append(parts)
    width = max([sum(len(w) for w, _, _ in parts) for parts in rows], default=0)
    out_q = np.full((N, width, n), np.nan)
    out_res = np.full((N, width), np.nan)
    out_bits = np.zeros((N, width), dtype=np.int64)
    out_count = np.zeros(N, dtype=np.int64)
    for t, parts in enumerate(rows):
        if parts:
            w = np.concatenate([p[0] for p in parts])
            m = len(w)
            out_q[t, :m] = w
            out_res[t, :m] = np.concatenate([p[1] for p in parts])
            out_bits[t, :m] = np.concatenate([p[2] for p in parts])
            out_count[t] = m
    return out_q, out_res, out_bits, out_count, left_out
