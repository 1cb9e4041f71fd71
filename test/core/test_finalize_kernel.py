"""
The compiled finalize (ik_core.branches) against a small reference from the module doc's rules.

Candidates are true branches (from a solver) moved by whole turns far outside (-π, π], copies of
them within MERGE_TOL (merged: double_root and the merged one's flags), exact repeats,
configurations that miss the target, NaN and infinite rows, in random order; limits of every kind.
"""

import itertools
import math

from ik_core import Chain, solve
from ik_core.branches import (
    Candidates,
    DOUBLE_ROOT,
    finalize,
    FINALIZE_NO_BRANCH,
    FINALIZE_OK,
    finalize_one,
    FINALIZE_OUTSIDE_LIMITS,
    FINALIZE_OVERFLOW,
    joint_free_flag,
    MERGE_TOL,
    rotation_angle,
    wrap_angle,
)
from ik_core.model.chain import LIMITS_COPIES, LIMITS_NONE, LIMITS_SHIFT
from ik_core.numerics.jit import PARALLEL_MIN_ROWS
import numpy as np
import pytest

from .kinematics_data import custom_3r_dh, ur5e_dh

RNG = np.random.default_rng(15)
TWO_PI = 2 * math.pi
EPS = 1e-9
INF = math.inf

LIMITS_6 = {
    'none': [[-INF, INF]] * 6,
    'two turns': [[-TWO_PI, TWO_PI]] * 6,
    'mixed turns': [
        [-1.0, 6.0],
        [-math.pi, math.pi],
        [0.0, INF],
        [-INF, INF],
        [0.0, 13.0],
        [-1.0, 1.0],
    ],
    'one turn or less': [
        [-0.5, INF],
        [-INF, 0.3],
        [-math.pi, math.pi],
        [-2.0, 2.0],
        [-INF, INF],
        [0.0, 3.0],
    ],
    'wrapped inside': [[-math.pi, math.pi]] * 6,
    'pi edge': [[-math.pi, math.pi]] * 5 + [[-3.0, 3.0]],
    'narrow': [[0.0, 0.01]] * 6,
}
LIMITS_3 = {
    'none': [[-INF, INF]] * 3,
    'three turns': [[-3 * math.pi, 3 * math.pi], [-INF, 1.0], [-1.0, 20.0]],
    'half infinite': [[-0.5, INF], [-INF, 0.3], [-math.pi, math.pi]],
    'narrow': [[0.0, 0.01]] * 3,
}


# ------------------------------------------------------------ the reference, from the module doc
def ref_residual(chain, q, target):
    T = chain.fk(q)
    if target.shape == (3,):
        return float(np.linalg.norm(T[:3, 3] - target))
    dp = float(np.linalg.norm(T[:3, 3] - target[:3, 3]))
    return max(dp, float(rotation_angle((target[:3, :3].T @ T[:3, :3])[None])[0]))


def ref_copies(v, limits, respect_limits):
    """Step 4 for one wrapped branch: the rows it becomes."""
    lo, hi = limits[:, 0], limits[:, 1]
    both = np.isfinite(lo) & np.isfinite(hi)
    multi = bool(np.any(both & (hi - lo > TWO_PI + EPS)))
    if not respect_limits or (not multi and np.all((lo <= -math.pi) & (hi >= math.pi))):
        return [v]
    per_joint = []
    for x, a, b in zip(v, lo, hi):
        if (
            multi
        ):  # every 2π copy on limits finite on both sides; else the copy on the allowed side
            if math.isfinite(a) and math.isfinite(b):
                ks = range(
                    math.ceil((a - EPS - x) / TWO_PI), math.floor((b + EPS - x) / TWO_PI) + 1
                )
                per_joint.append([min(max(x + TWO_PI * k, a), b) for k in ks])
            elif math.isfinite(a) and x < a - EPS:
                per_joint.append([x + TWO_PI * math.ceil((a - EPS - x) / TWO_PI)])
            elif math.isfinite(b) and x > b + EPS:
                per_joint.append([x + TWO_PI * math.floor((b + EPS - x) / TWO_PI)])
            else:
                per_joint.append([x])
            continue
        # one copy at most: the lowest at or above lo; with one finite limit, moved only if outside
        if math.isfinite(a) and math.isfinite(b):
            k = math.ceil((a - EPS - x) / TWO_PI)
        elif math.isfinite(a):
            k = max(math.ceil((a - EPS - x) / TWO_PI), 0)
        elif math.isfinite(b):
            k = min(math.floor((b + EPS - x) / TWO_PI), 0)
        else:
            k = 0
        w = x + TWO_PI * k
        if not a - EPS <= w <= b + EPS:
            return []
        per_joint.append([min(max(w, a), b)])
    return [np.array(c) for c in itertools.product(*per_joint)]


def ref_finalize(chain, target, q, flags, reason, tol, respect_limits):
    """(rows [(q, residual, flags)], reason) of one target."""
    finite = np.all(np.isfinite(q), axis=1)
    with np.errstate(invalid='ignore'):  # an infinite angle wraps to NaN
        w = wrap_angle(q)
    res = [ref_residual(chain, w[k], target) if finite[k] else math.nan for k in range(len(q))]
    passed = sorted((k for k in range(len(q)) if res[k] <= tol), key=lambda k: res[k])
    kept = []
    for k in passed:
        into = next((b for b in kept if np.all(np.abs(wrap_angle(b[0] - w[k])) < MERGE_TOL)), None)
        if into is None:
            kept.append([w[k], res[k], int(flags[k])])
        else:
            into[2] |= DOUBLE_ROOT | int(flags[k])
    kept.sort(key=lambda b: tuple(np.round(b[0] * 1e9)))
    rows = [(c, r, f) for b, r, f in kept for c in ref_copies(b, chain.limits, respect_limits)]
    if rows:
        return rows, ''
    if kept:
        return rows, f'all {len(kept)} branches lie outside the joint limits'
    if reason:
        return rows, reason
    finite_res = [r for r in res if math.isfinite(r)]
    best = min(finite_res) if finite_res else math.nan
    return (
        rows,
        f'no candidate passed the FK check ({int(finite.sum())} candidates, '
        f'best residual {best:.3g} > tolerance {tol:g})',
    )


# ---------------------------------------------------------------- random candidates
def candidates_for(chain, branches, K):
    """K candidate rows and flags around the true ``branches`` (k, n), shuffled."""
    n = chain.n
    rows, flags = [], []

    def add(q):
        rows.append(q)
        flags.append(int(RNG.choice([0, joint_free_flag(int(RNG.integers(n))), 2, 4])))

    for b in branches:
        add(b + TWO_PI * RNG.integers(-40, 41, n))  # far outside (-π, π]
        if RNG.random() < 0.5:
            add(rows[-1].copy())  # an exact repeat: the same residual, the first one survives
        for _ in range(int(RNG.integers(0, 3))):  # within MERGE_TOL of the branch, or nearly
            add(b + RNG.uniform(-0.9, 0.9, n) * MERGE_TOL + TWO_PI * RNG.integers(-2, 3, n))
    while len(rows) < K:
        kind = RNG.random()
        if kind < 0.4:
            add(RNG.uniform(-50.0, 50.0, n))  # misses the target
        elif kind < 0.8:
            q = RNG.uniform(-3.0, 3.0, n)
            q[RNG.integers(n)] = np.nan
            add(q)
        else:
            add(np.full(n, np.inf) if RNG.random() < 0.5 else np.full(n, np.nan))
    order = RNG.permutation(len(rows))[:K]
    return np.array(rows)[order], np.array(flags, dtype=np.int64)[order]


def cases(chain, targets, K):
    q = np.full((len(targets), K, chain.n), np.nan)
    flags = np.zeros((len(targets), K), dtype=np.int64)
    reasons = []
    for t, target in enumerate(targets):
        branches = solve(chain, target, respect_limits=False).q
        if RNG.random() < 0.2:
            branches = branches[:0]  # only misses and absent rows
        q[t], flags[t] = candidates_for(chain, branches, K)
        reasons.append('' if RNG.random() < 0.5 else 'the solver says why')
    return Candidates(q, flags, reasons)


def limited(chain, limits):
    return Chain(chain.axes, chain.points, chain.home, limits=limits)


def assert_matches_reference(chain, targets, cand, tol, respect_limits, sol):
    for t in range(len(targets)):
        rows, reason = ref_finalize(
            chain, targets[t], cand.q[t], cand.flags[t], cand.reasons[t], tol, respect_limits
        )
        k = int(sol.count[t])
        assert k == len(rows), (t, reason, sol.reasons[t])
        assert sol.reasons[t] == reason
        if k:
            assert np.allclose(sol.q[t, :k], [r[0] for r in rows], rtol=0, atol=1e-12)
            assert np.allclose(sol.residual[t, :k], [r[1] for r in rows], rtol=0, atol=1e-12)
            assert sol.flag_bits[t, :k].tolist() == [r[2] for r in rows]
        assert np.all(np.isnan(sol.q[t, k:])) and np.all(np.isnan(sol.residual[t, k:]))
        assert np.all(sol.flag_bits[t, k:] == 0)


# ---------------------------------------------------------------- tests
def poses_of(chain, count):
    return chain.fk(RNG.uniform(-math.pi, math.pi, (count, chain.n)))


@pytest.mark.parametrize('name', list(LIMITS_6))
@pytest.mark.parametrize('respect_limits', [True, False])
def test_poses_batch_and_single_equal_the_reference(name, respect_limits):
    base = ur5e_dh()
    chain = limited(base, LIMITS_6[name])
    N = PARALLEL_MIN_ROWS + 8  # the batch loop on numba's threads
    targets = poses_of(base, N)
    cand = cases(base, targets, 24)
    tol = 1e-5
    bat = finalize(chain, targets, cand, 'test', respect_limits, tol)
    assert bat.q.shape == (N, int(bat.count.max()), 6) and bat.count.dtype == np.int64
    assert_matches_reference(chain, targets, cand, tol, respect_limits, bat)
    small = finalize(
        chain,
        targets[:5],
        Candidates(cand.q[:5], cand.flags[:5], cand.reasons[:5]),
        'test',
        respect_limits,
        tol,
    )  # a few targets: the serial twin of the batch loop
    a = chain.arrays
    mode = a.limit_mode(respect_limits)
    rows = 24 * a.max_copies
    out = np.empty((rows, 6)), np.empty(rows), np.empty(rows, dtype=np.int64)
    for t in range(5):
        k = int(bat.count[t])
        assert small.count[t] == k and small.reasons[t] == bat.reasons[t]
        assert np.array_equal(small.q[t, :k], bat.q[t, :k])
        assert np.array_equal(small.flag_bits[t, :k], bat.flag_bits[t, :k])
        u, n_out, status, _, _ = finalize_one(
            a.axes,
            a.points,
            a.home,
            a.limits,
            mode,
            targets[t],
            True,
            cand.q[t],
            cand.flags[t],
            tol,
            *out,
        )
        assert n_out == k and (status == FINALIZE_OK) == (k > 0)
        assert np.array_equal(out[0][:k], bat.q[t, :k]) and np.array_equal(
            out[1][:k], bat.residual[t, :k]
        )
        assert np.array_equal(out[2][:k], bat.flag_bits[t, :k])


@pytest.mark.parametrize('name', list(LIMITS_3))
def test_points_equal_the_reference(name):
    base = custom_3r_dh(1.0)
    chain = limited(base, LIMITS_3[name])
    targets = base.fk_position(RNG.uniform(-math.pi, math.pi, (15, 3)))
    targets[-1] = [50.0, 0.0, 0.0]  # unreachable: every candidate misses
    cand = cases(base, targets[:-1], 16)
    q, flags = candidates_for(base, np.empty((0, 3)), 16)
    cand = Candidates(
        np.concatenate([cand.q, q[None]]),
        np.concatenate([cand.flags, flags[None]]),
        cand.reasons + [''],
    )
    bat = finalize(chain, targets, cand, 'test', True, 1e-6)
    assert_matches_reference(chain, targets, cand, 1e-6, True, bat)
    assert bat.reasons[-1].startswith('no candidate passed the FK check (')


def test_merges_into_the_first_kept_branch_with_the_lowest_residual_first():
    chain = custom_3r_dh(1.0)
    b = solve(chain, chain.fk_position([0.3, -0.4, 1.1]), respect_limits=False).q[0]
    step = np.array([0.0, 0.0, 0.6 * MERGE_TOL])
    # b + step is close to b and to b + 2 step; b + 2 step is not close to b: it stays a branch
    q = np.array([b + 2 * step, b + step, b, [np.nan] * 3])
    flags = np.array([1 << 9, 4, 1 << 8, 0])
    sol = finalize(
        chain,
        chain.fk_position(b)[None],
        Candidates(q[None], flags[None], ['']),
        'test',
        False,
        1e-5,
    )
    assert sol.count[0] == 2
    kept = {tuple(np.round(v, 12)): f for v, f in zip(sol.q[0], sol.flag_bits[0])}
    assert kept[tuple(np.round(b, 12))] == (1 << 8) | 4 | DOUBLE_ROOT
    assert kept[tuple(np.round(b + 2 * step, 12))] == 1 << 9


def test_finalize_one_on_its_own_and_its_status_codes():
    chain = limited(ur5e_dh(), LIMITS_6['two turns'])
    a = chain.arrays
    T = chain.fk(np.array([0.1, -1.0, 1.2, 0.3, -0.7, 2.0]))
    branches = solve(chain, T, respect_limits=False).q
    cand = np.ascontiguousarray(branches + TWO_PI * 7)
    flags = np.zeros(len(cand), dtype=np.int64)
    rows = len(cand) * a.max_copies
    out = np.empty((rows, 6)), np.empty(rows), np.empty(rows, dtype=np.int64)
    mode = a.limit_mode(True)
    assert mode == LIMITS_COPIES and a.limit_mode(False) == LIMITS_NONE
    u, n_out, status, n_finite, best = finalize_one(
        a.axes, a.points, a.home, a.limits, mode, T, True, cand, flags, 1e-6, *out
    )
    assert (u, status, n_finite) == (8, FINALIZE_OK, 8) and best < 1e-12
    ref = [c for b in branches for c in ref_copies(b, a.limits, True)]
    assert n_out == len(ref) >= 8 * 64 and np.allclose(out[0][:n_out], ref, rtol=0, atol=1e-12)
    small = np.empty((20, 6)), np.empty(20), np.empty(20, dtype=np.int64)
    assert (
        finalize_one(a.axes, a.points, a.home, a.limits, mode, T, True, cand, flags, 1e-6, *small)[
            2
        ]
        == FINALIZE_OVERFLOW
    )
    narrow = limited(chain, LIMITS_6['narrow']).arrays
    assert narrow.limit_mode(True) == LIMITS_SHIFT
    r = finalize_one(
        narrow.axes,
        narrow.points,
        narrow.home,
        narrow.limits,
        LIMITS_SHIFT,
        T,
        True,
        cand,
        flags,
        1e-6,
        *out,
    )
    assert r[:3] == (8, 0, FINALIZE_OUTSIDE_LIMITS)
    r = finalize_one(
        a.axes, a.points, a.home, a.limits, mode, T, True, cand + 0.1, flags, 1e-6, *out
    )
    assert r[:4] == (0, 0, FINALIZE_NO_BRANCH, 8) and r[4] > 1e-3


def test_angles_on_the_edges_of_a_turn():
    """π stays π when every joint holds (-π, π]; one copy: the lowest at or above lo (here -π)."""
    base = ur5e_dh()
    q = np.array([math.pi, 0.0, -math.pi, math.pi / 2, 0.0, 2.0])  # -π wraps to π
    T = base.fk(q)
    expect = {
        'wrapped inside': [[math.pi, 0.0, math.pi, math.pi / 2, 0.0, 2.0]],
        'pi edge': [[-math.pi, 0.0, -math.pi, math.pi / 2, 0.0, 2.0]],
        'two turns': None,  # 2 · 3 · 2 · 2 · 3 · 2 copies (0 has three: -2π, 0, 2π)
    }
    for name, rows in expect.items():
        chain = limited(base, LIMITS_6[name])
        cand = Candidates(q[None, None] + TWO_PI * 3, np.zeros((1, 1), dtype=np.int64), [''])
        sol = finalize(chain, T[None], cand, 'test', True, 1e-6)
        ref, _ = ref_finalize(chain, T, cand.q[0], cand.flags[0], '', 1e-6, True)
        assert sol.count[0] == len(ref) and np.allclose(
            sol.q[0], [r[0] for r in ref], rtol=0, atol=1e-12
        )
        if rows is None:
            assert sol.count[0] == 2 * 3 * 2 * 2 * 3 * 2
            assert np.allclose(
                sol.q[0, :3, 4:],
                [[-TWO_PI, 2.0 - TWO_PI], [-TWO_PI, 2.0], [0.0, 2.0 - TWO_PI]],
                atol=1e-12,
            )
        else:
            assert np.allclose(sol.q[0], rows, rtol=0, atol=1e-12)


def test_an_unreachable_targets_reason_is_worded_when_read_and_survives_copies():
    """The single-target path words the reason on first read; batch, pickle and copy agree."""
    import copy
    import pickle

    from ik_core import solve_batch

    chain = custom_3r_dh(0.0)
    far = np.array([50.0, 0.0, 0.0])
    sol = solve(chain, far)
    assert sol.count == 0
    expected = solve_batch(chain, far[None])[0].reason
    assert expected.startswith('unreachable')
    for s in (pickle.loads(pickle.dumps(solve(chain, far))), copy.copy(solve(chain, far)), sol):
        assert s.reason == expected
    sol.reason = 'set by hand'
    assert sol.reason == 'set by hand'
