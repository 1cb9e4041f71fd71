"""
Subproblem 6 against problems built from known angles (IK-Geo style).

Exact, θ = π, infeasible, degenerate.
"""

from ik_core.subproblems import setups as S
from ik_core.subproblems import sp6_two_circles
import numpy as np

RNG = np.random.default_rng(61)


def wrapped(a, b):
    return np.abs(np.mod(a - b + np.pi, 2 * np.pi) - np.pi)


def run(prob):
    return sp6_two_circles(
        *(
            prob[k]
            for k in ('h1', 'h2', 'h3', 'h4', 'k1', 'k2', 'p1', 'p2', 'p3', 'p4', 'd1', 'd2')
        )
    )


def test_sp6_exact_every_solution_solves_and_the_generator_is_among_them():
    prob = S.sp6_setup(RNG, 3000)
    r = run(prob)
    assert np.all(r.exact) and not np.any(r.degenerate)
    found = np.zeros(3000, dtype=bool)
    for j in range(4):
        ok = np.isfinite(r.theta1[:, j])
        assert np.all(np.isfinite(r.theta2[ok, j]))
        sub = {k: v[ok] for k, v in prob.items()}
        assert np.all(S.sp6_error(sub, r.theta1[ok, j], r.theta2[ok, j]) < 1e-8)
        hit = np.zeros(3000, dtype=bool)
        hit[ok] = (wrapped(r.theta1[ok, j], prob['theta1'][ok]) < 1e-6) & (
            wrapped(r.theta2[ok, j], prob['theta2'][ok]) < 1e-6
        )
        found |= hit
    assert found.all(), np.flatnonzero(~found)[:10]
    counts = np.sum(np.isfinite(r.theta1), axis=1)
    assert set(np.unique(counts)) <= {1, 2, 3, 4} and 4 in counts


def test_sp6_theta1_equal_to_pi_is_found_although_t_is_infinite():
    prob = S.sp6_setup(RNG, 200)
    prob['theta1'][:] = np.pi
    prob['d1'], prob['d2'] = S.sp6_lhs(prob, prob['theta1'], prob['theta2'])
    r = run(prob)
    hit = (wrapped(r.theta1, np.pi) < 1e-7) & (wrapped(r.theta2, prob['theta2'][:, None]) < 1e-7)
    assert np.all(hit.any(axis=1))


def test_sp6_infeasible_has_no_solution_and_degenerate_blocks_are_reported():
    ls = S.sp6_setup_ls(RNG, 300)
    r = run(ls)
    assert not np.any(r.exact) and np.all(np.isnan(r.theta1))
    prob = S.sp6_setup(RNG, 5)
    for key in ('p1', 'p2', 'p3', 'p4'):  # every p on its axis: nothing depends on the angles
        k = prob['k1'] if key in ('p1', 'p3') else prob['k2']
        prob[key] = k * 0.7
    r = run(prob)
    assert np.all(r.degenerate) and not np.any(r.exact)
