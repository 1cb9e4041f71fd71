"""Layer 3: PK1, PK2, PK3 and SP4 against problems built from known angles (IK-Geo style)."""

from ik_core.subproblems import pk1_rotate_onto, pk2_two_axes, pk3_circle_sphere, sp4_circle_plane
from ik_core.subproblems import setups as S
import numpy as np
import pytest

RNG = np.random.default_rng(3)
N = 2000


def wrapped(a, b):
    return np.abs(np.mod(a - b + np.pi, 2 * np.pi) - np.pi)


def test_pk1_exact():
    prob = S.pk1_setup(RNG, N)
    r = pk1_rotate_onto(prob['k'], prob['p'], prob['q'])
    assert np.all(r.exact) and not np.any(r.free)
    assert np.all(wrapped(r.theta, prob['theta']) < 1e-9)
    assert np.all(S.pk1_error(prob, r.theta) < 1e-12)


def test_pk1_least_squares_is_a_local_minimum():
    prob = S.pk1_setup(RNG, N)
    prob['q'] = prob['q'] * 1.7 + 0.3 * S.random_unit(RNG, N)
    r = pk1_rotate_onto(prob['k'], prob['p'], prob['q'])
    assert not np.any(r.exact)
    assert np.all(S.is_at_local_min(lambda t: S.pk1_error(prob, t), r.theta))


def test_pk1_point_on_axis_is_free_not_nan():
    r = pk1_rotate_onto([0, 0, 1.0], [0, 0, 2.0], [0, 0, 2.0])
    assert r.free[0] and r.exact[0] and r.theta[0] == 0.0
    r = pk1_rotate_onto([0, 0, 1.0], [0, 0, 2.0], [1.0, 0, 2.0])
    assert r.free[0] and not r.exact[0] and np.isfinite(r.theta[0])


def test_pk2_exact_both_solutions_and_the_generator_among_them():
    prob = S.pk2_setup(RNG, N)
    r = pk2_two_axes(prob['k1'], prob['k2'], prob['p'], prob['q'])
    assert np.all(r.exact)
    for j in range(2):
        ok = np.isfinite(r.theta1[:, j])
        assert np.all(
            S.pk2_error({k: v[ok] for k, v in prob.items()}, r.theta1[ok, j], r.theta2[ok, j])
            < 1e-9
        )
    hit = (wrapped(r.theta1, prob['theta1'][:, None]) < 1e-7) & (
        wrapped(r.theta2, prob['theta2'][:, None]) < 1e-7
    )
    assert np.all(hit.any(axis=1))


def test_pk2_seed_branch_a_intermediate_points():
    """
    custom_3R_new_0, θ3 = -125.989°.

    X± = (∓1.06102, .03631, .82939), (θ1, θ2) from the slide.
    """
    t = np.array([1.11855, 0.03631, 0.75])
    q = np.array([0.882624, 0.589970, 0.829387])
    # the slide's numbers carry 5-6 digits
    r = pk2_two_axes([0, 0, 1.0], [0, 1.0, 0], t, q, tol=1e-4)
    assert np.allclose(r.x[0, 0], [-1.06102, 0.03631, 0.82939], atol=2e-5)
    assert np.allclose(r.x[0, 1], [1.06102, 0.03631, 0.82939], atol=2e-5)
    deg = np.degrees
    assert np.allclose(deg([r.theta1[0, 0], r.theta2[0, 0]]), [-144.280, -108.143], atol=2e-3)
    assert np.allclose(deg([r.theta1[0, 1], r.theta2[0, 1]]), [31.800, -4.172], atol=2e-3)


def test_pk2_least_squares_and_degenerate_inputs():
    prob = S.pk2_setup_ls(RNG, 200)
    r = pk2_two_axes(prob['k1'], prob['k2'], prob['p'], prob['q'])
    assert not np.any(r.exact)
    assert np.all(np.isfinite(r.theta1[:, 0])) and np.all(np.isnan(r.theta1[:, 1]))
    # the closest answer: a local minimum of the error in both angles
    for t1_eps, t2_eps in ((1e-5, 0), (-1e-5, 0), (0, 1e-5), (0, -1e-5)):
        e0 = S.pk2_error(prob, r.theta1[:, 0], r.theta2[:, 0])
        e1 = S.pk2_error(prob, r.theta1[:, 0] + t1_eps, r.theta2[:, 0] + t2_eps)
        assert np.all(e0 <= e1 + 1e-12)
    # |p| != |q| but directions reachable: the direction-aligning angles, not exact
    ok = S.pk2_setup(RNG, 50)
    r = pk2_two_axes(ok['k1'], ok['k2'], ok['p'], ok['q'] * 2.0)
    assert not np.any(r.exact)
    hit = (wrapped(r.theta1, ok['theta1'][:, None]) < 1e-7) & (
        wrapped(r.theta2, ok['theta2'][:, None]) < 1e-7
    )
    assert np.all(hit.any(axis=1))
    # parallel (coincident) axes: θ2 free, θ1 carries the whole rotation
    r = pk2_two_axes([0, 0, 1.0], [0, 0, -1.0], [1.0, 0, 0.5], [0, 1.0, 0.5])
    assert r.free2[0, 0] and r.exact[0] and np.isclose(r.theta1[0, 0], np.pi / 2)
    # p on axis 2: θ2 free
    r = pk2_two_axes([0, 0, 1.0], [1.0, 0, 0], [2.0, 0, 0], [0, 2.0, 0])
    assert r.exact[0] and r.free2[0, 0]
    assert not np.any(np.isnan(r.theta1[0, : 1 + int(np.isfinite(r.theta1[0, 1]))]))


def test_pk2_tangent_single_solution():
    k1, k2 = np.array([0, 0, 1.0]), np.array([1.0, 0, 0])
    # generic: α = k1ᵀq = 0, β = k2ᵀp = 0, γ² = 1 → x = ±y, two solutions
    r = pk2_two_axes(k1, k2, [0, 0, 1.0], [0, 1.0, 0])
    assert np.isfinite(r.theta1[0]).sum() == 2 and r.exact[0]
    # tangent: p = x̂ on axis 2 and q = ŷ: β = 1, α = 0, γ² = 0 → the single x = p
    r = pk2_two_axes(k1, k2, [1.0, 0, 0], [0, 1.0, 0])
    assert np.isfinite(r.theta1[0]).sum() == 1 and r.exact[0]
    assert np.isclose(r.theta1[0, 0], np.pi / 2)


def test_pk3_exact_and_the_generator_among_the_solutions():
    prob = S.pk3_setup(RNG, N)
    r = pk3_circle_sphere(prob['k'], prob['p'], prob['q'], prob['delta'])
    assert np.all(r.exact)
    for j in range(2):
        ok = np.isfinite(r.theta[:, j])
        assert np.all(S.pk3_error({k: v[ok] for k, v in prob.items()}, r.theta[ok, j]) < 1e-9)
    assert np.all((wrapped(r.theta, prob['theta'][:, None]) < 1e-6).any(axis=1))


def test_pk3_tangent_gives_one_solution():
    prob = S.pk3_setup_tangent(RNG, 500)
    r = pk3_circle_sphere(prob['k'], prob['p'], prob['q'], prob['delta'])
    assert np.all(r.exact)
    assert np.all(np.isfinite(r.theta[:, 0]))
    assert np.all(S.pk3_error(prob, r.theta[:, 0]) < 1e-7)
    # the second slot is either absent or (numerically) the same point
    both = np.isfinite(r.theta[:, 1])
    assert np.all(wrapped(r.theta[both, 0], r.theta[both, 1]) < 1e-6)


def test_pk3_infeasible_gives_the_closest_angle():
    prob = S.pk3_setup_ls(RNG, 500)
    r = pk3_circle_sphere(prob['k'], prob['p'], prob['q'], prob['delta'])
    assert not np.any(r.exact) and np.all(np.isnan(r.theta[:, 1]))
    assert np.all(S.is_at_local_min(lambda t: S.pk3_error(prob, t), r.theta[:, 0]))


def test_pk3_lecture_values_for_custom_3r_new_0():
    """
    θ3 ∈ {-125.989°, -170°}.

    The tool point's orbit about axis 3 at δ = 1.3472 from c = (0, 0, 1).
    """
    c, r3, p = np.array([0, 0, 1.0]), np.array([2.0, 1.25, 1.0]), np.array([3.5, 1.25, 1.75])
    pd = np.array([0.882624, 0.589970, 1.829387])
    r = pk3_circle_sphere([0, 0, 1.0], p - r3, c - r3, np.linalg.norm(pd - c), tol=1e-6)
    assert np.linalg.norm(pd - c) == pytest.approx(1.3472, abs=1e-4)
    assert sorted(np.degrees(r.theta[0])) == pytest.approx([-170.0, -125.989], abs=2e-3)


def test_pk3_degenerate_point_on_axis():
    r = pk3_circle_sphere([0, 0, 1.0], [0, 0, 1.0], [1.0, 0, 1.0], 1.0)
    assert r.free[0] and r.exact[0] and r.theta[0, 0] == 0.0
    r = pk3_circle_sphere([0, 0, 1.0], [0, 0, 1.0], [1.0, 0, 1.0], 3.0)
    assert r.free[0] and not r.exact[0] and np.isfinite(r.theta[0, 0])


def test_sp4_exact_tangent_and_infeasible():
    prob = S.sp4_setup(RNG, N)
    r = sp4_circle_plane(prob['h'], prob['k'], prob['p'], prob['d'])
    assert np.all(r.exact)
    assert np.all((wrapped(r.theta, prob['theta'][:, None]) < 1e-6).any(axis=1))
    for j in range(2):
        ok = np.isfinite(r.theta[:, j])
        assert np.all(S.sp4_error({k: v[ok] for k, v in prob.items()}, r.theta[ok, j]) < 1e-9)
    ls = S.sp4_setup_ls(RNG, 300)
    r = sp4_circle_plane(ls['h'], ls['k'], ls['p'], ls['d'])
    assert not np.any(r.exact)
    assert np.all(S.is_at_local_min(lambda t: S.sp4_error(ls, t), r.theta[:, 0]))
    # height independent of θ: k ∥ h
    r = sp4_circle_plane([0, 0, 1.0], [0, 0, 1.0], [1.0, 0, 0.5], 0.5)
    assert r.free[0] and r.exact[0]


def test_chained_pk3_then_pk2_solves_a_position_problem():
    """
    Feed one subproblem into the next.

    PK3 gives θ3, PK2 gives (θ1, θ2) — the 3R decomposition.
    """
    k1, k2, k3 = S.random_unit(RNG, 300), S.random_unit(RNG, 300), S.random_unit(RNG, 300)
    r3 = RNG.normal(size=(300, 3))
    p = RNG.normal(size=(300, 3))
    t = RNG.uniform(-np.pi, np.pi, (300, 3))
    x3 = S.rotate(k3, t[:, 2], p - r3) + r3
    pd = S.rotate(k1, t[:, 0], S.rotate(k2, t[:, 1], x3))
    r = pk3_circle_sphere(k3, p - r3, -r3, np.linalg.norm(pd, axis=1))
    found = np.zeros(300, dtype=bool)
    for j in range(2):
        ok = np.isfinite(r.theta[:, j])
        xj = S.rotate(k3[ok], r.theta[ok, j], (p - r3)[ok]) + r3[ok]
        r2 = pk2_two_axes(k1[ok], k2[ok], xj, pd[ok])
        for m in range(2):
            hit = (
                (wrapped(r.theta[ok, j], t[ok, 2]) < 1e-6)
                & (wrapped(r2.theta1[:, m], t[ok, 0]) < 1e-6)
                & (wrapped(r2.theta2[:, m], t[ok, 1]) < 1e-6)
            )
            found[np.flatnonzero(ok)[hit]] = True
    assert found.mean() == 1.0
