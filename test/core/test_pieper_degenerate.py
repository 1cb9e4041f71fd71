"""Every degenerate case of the Pieper elimination has its own code path; each is tested here."""

from ik_core import Chain, load_urdf, solve, UnsupportedChain
from ik_core.geometry.angles import wrap_angle
from ik_core.numerics import quartic_real_roots
from ik_core.solvers.pieper import closure_conic, closure_quartic, pieper_model, target_invariants
import numpy as np
import pytest

from .kinematics_data import contains_config, custom_3r_dh, URDF_DIR, wrapped_close

RNG = np.random.default_rng(5)
DEG = np.radians


def expand_into_limits(q, limits, eps=1e-9):
    """
    Every copy ``q + 2πk`` (per joint) inside ``limits``; shape (m, n), m ≥ 0.

    ``q`` is wrapped first.  A joint with infinite limits keeps its wrapped
    value only (a continuous joint: one representative per turn class).
    """
    q = wrap_angle(q)
    options = []
    for qi, (lo, hi) in zip(q, limits):
        if not (np.isfinite(lo) and np.isfinite(hi)):
            if (np.isfinite(lo) and qi < lo - eps) or (np.isfinite(hi) and qi > hi + eps):
                # half-infinite limits: shift into the allowed side
                k = (
                    np.ceil((lo - eps - qi) / (2 * np.pi))
                    if np.isfinite(lo)
                    else np.floor((hi + eps - qi) / (2 * np.pi))
                )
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
    grids = np.meshgrid(*options, indexing='ij')
    return np.stack([g.ravel() for g in grids], axis=1)


def assert_all_reach(chain, sol, p, tol=1e-9):
    assert sol.count >= 1, sol.reason
    assert np.all(np.linalg.norm(chain.fk_position(sol.q) - p, axis=1) < tol)


def test_a1_zero_is_unsupported_and_points_to_paden_kahan():
    chain = load_urdf(URDF_DIR / 'custom_3R_new_0.urdf')
    with pytest.raises(UnsupportedChain) as e:
        solve(chain, [0.882624, 0.589970, 1.829387], solver='pieper')
    assert 'axes 1 and 2 intersect' in str(e.value) and 'paden_kahan' in str(e.value)
    assert e.value.solver == 'pieper'


@pytest.mark.parametrize('alpha1', [0.0, np.pi])
def test_parallel_axes_1_2_solved_by_the_reduced_problem(alpha1):
    """s_α1 = 0: the height equation loses θ2; θ3 from z, θ2 from E (no quartic)."""
    for _ in range(200):
        a = RNG.uniform(0.3, 1.5, 3)
        chain = Chain.from_dh(
            a=a, alpha=[alpha1, RNG.uniform(0.3, 2.8), RNG.uniform(-3, 3)], d=RNG.uniform(-1, 1, 3)
        )
        q = RNG.uniform(-np.pi, np.pi, 3)
        p = chain.fk_position(q)
        sol = solve(chain, p, solver='pieper')
        assert_all_reach(chain, sol, p)
        assert contains_config(sol.q, q), (q, sol.q)
        assert sol.count <= 4
    model, _ = pieper_model(chain)
    assert model.parallel_12


def test_parallel_axes_1_2_unreachable_height():
    chain = Chain.from_dh(a=[1.0, 1.0, 0.5], alpha=[0.0, np.pi / 2, 0.0], d=[0.0, 0.0, 0.0])
    sol = solve(chain, [1.0, 0.0, 5.0], solver='pieper')
    assert sol.count == 0 and 'height' in sol.reason


def test_planar_position_workspace_is_unsupported():
    chain = Chain.from_dh(a=[1.0, 1.0, 0.5], alpha=[0.0, 0.0, 0.0], d=[0.0, 0.1, 0.0])
    with pytest.raises(UnsupportedChain, match='planar'):
        solve(chain, [1.0, 0.5, 0.1], solver='pieper')


def test_tool_point_on_axis_3_is_unsupported():
    chain = Chain.from_dh(a=[1.0, 1.0, 0.0], alpha=[-np.pi / 2, np.pi / 2, 0.0], d=[0.5, 0.2, 0.3])
    with pytest.raises(UnsupportedChain, match='tool point lies on axis 3'):
        solve(chain, [1.0, 0.5, 0.1], solver='pieper')


def test_theta2_not_identifiable_when_u_lies_on_axis_2():
    """F1² + F2² = 0 at θ3 = π (a2 = a3, d3 = 0): the tool point sits on axis 2."""
    chain = Chain.from_dh(a=[1.0, 1.0, 1.0], alpha=[-np.pi / 2, DEG(30), 0.0], d=[0.5, 0.3, 0.0])
    q = np.array([0.7, -1.1, np.pi])
    p = chain.fk_position(q)
    sol = solve(chain, p, solver='pieper', respect_limits=False)
    assert_all_reach(chain, sol, p)
    free = [k for k in range(sol.count) if 'joint2_free' in sol.flags[k]]
    assert free, sol.flags
    for k in free:
        assert sol.q[k, 1] == 0.0  # the documented representative
        assert wrapped_close(sol.q[k, 2], np.pi, 1e-6)
        # any θ2 reaches the target on this branch
        for q2 in (-2.0, 0.5, 3.0):
            assert np.linalg.norm(chain.fk_position([sol.q[k, 0], q2, sol.q[k, 2]]) - p) < 1e-9


def test_target_on_the_joint_1_axis():
    """ρ = 0: every θ1 works; q1 = 0 is the representative, flagged joint1_free."""
    chain = custom_3r_dh(1.0)
    s3 = -1.25 / 1.5  # C = 1.25 + 1.5 s3 = 0
    th3 = np.arcsin(s3)
    F1, F2 = 2 + 1.5 * np.cos(th3), 0.75
    th2 = np.arctan2(F2, F1) + np.arccos(-1.0 / np.hypot(F1, F2))  # E = F1 c2 + F2 s2 = -a1
    q = np.array([0.0, th2, th3])
    p = chain.fk_position(q)
    assert np.hypot(p[0], p[1]) < 1e-12
    sol = solve(chain, p, solver='pieper')
    assert_all_reach(chain, sol, p)
    assert all('joint1_free' in f for f in sol.flags)
    assert np.all(sol.q[:, 0] == 0.0)
    assert contains_config(sol.q, q)
    for k in range(sol.count):
        assert np.linalg.norm(chain.fk_position([1.234, *sol.q[k, 1:]]) - p) < 1e-9


def test_theta3_equal_pi_root_at_infinity():
    """θ3 = π is t = ∞: the quartic's t⁴ coefficient vanishes and π is checked separately."""
    chain = custom_3r_dh(1.0)
    q = np.array([0.4, -0.8, np.pi])
    p = chain.fk_position(q)
    model, _ = pieper_model(chain)
    _, _, z, R = target_invariants(model, p[None])
    b = closure_quartic(closure_conic(model, R, z))
    assert abs(b[0, 0]) < 1e-12 * np.abs(b).max()
    assert quartic_real_roots(b)[1][0] < 4
    sol = solve(chain, p, solver='pieper')
    assert_all_reach(chain, sol, p)
    assert contains_config(sol.q, q, tol=1e-9)


def test_vanishing_leading_coefficient_in_the_root_finder():
    roots, degree = quartic_real_roots(
        [[0.0, 1.0, -6.0, 11.0, -6.0], [1e-17, 1.0, -3.0, 2.0, 0.0]]
    )
    assert list(degree) == [3, 3]
    assert np.allclose(roots[0, :3], [1, 2, 3]) and np.allclose(roots[1, :3], [0, 1, 2])


def test_double_root_root_finder():
    # (t - 1)² (t + 2)(t - 3): the double root may come back as a near-real complex pair
    c = np.polymul(np.polymul([1, -1], [1, -1]), np.polymul([1, 2], [1, -3]))
    roots, _ = quartic_real_roots(c)
    r = roots[0][np.isfinite(roots[0])]
    assert (
        np.any(np.abs(r - 1) < 1e-7)
        and np.any(np.abs(r + 2) < 1e-12)
        and np.any(np.abs(r - 3) < 1e-12)
    )


def singular_configuration(chain, q12, lo=-np.pi, hi=np.pi):
    """
    Return a configuration with a singular position Jacobian (two branches merge).

    Det J = 0 in θ3.
    """

    def det_j(t3):
        q = np.array([*q12, t3])
        J = np.empty((3, 3))
        for i in range(3):
            dq = np.zeros(3)
            dq[i] = 1e-6
            J[:, i] = (chain.fk_position(q + dq) - chain.fk_position(q - dq)) / 2e-6
        return np.linalg.det(J)

    grid = np.linspace(lo, hi, 721)
    vals = [det_j(t) for t in grid]
    for a, b, fa, fb in zip(grid, grid[1:], vals, vals[1:]):
        if fa * fb < 0:
            for _ in range(60):
                m = 0.5 * (a + b)
                if det_j(m) * fa < 0:
                    b = m
                else:
                    a, fa = m, det_j(m)
            return np.array([*q12, 0.5 * (a + b)])
    raise AssertionError('no singular configuration found')


def test_double_root_tangent_target_keeps_the_branch_and_flags_it():
    chain = custom_3r_dh(1.0)
    q = singular_configuration(chain, (0.3, -0.6))
    p = chain.fk_position(q)
    sol = solve(chain, p, solver='pieper', position_tolerance=1e-9)
    assert_all_reach(chain, sol, p)
    assert contains_config(sol.q, q, tol=1e-6), (q, sol.q)
    k = int(np.argmin([np.max(np.abs(np.mod(b - q + np.pi, 2 * np.pi) - np.pi)) for b in sol.q]))
    assert 'double_root' in sol.flags[k]


def test_coincident_axes_2_3_closure_identically_zero():
    """
    a2 = 0, α2 = 0: axes 2 and 3 coincide, every θ3 solves the closure.

    Q3 = 0 representative.
    """
    chain = Chain.from_dh(a=[1.0, 0.0, 0.8], alpha=[-np.pi / 2, 0.0, 0.0], d=[0.5, 0.3, 0.0])
    q = np.array([0.3, 0.5, 0.9])
    p = chain.fk_position(q)
    sol = solve(chain, p, solver='pieper')
    assert_all_reach(chain, sol, p)
    assert any('joint3_free' in f for f in sol.flags)
    k = next(k for k in range(sol.count) if 'joint3_free' in sol.flags[k])
    assert sol.q[k, 2] == 0.0


def test_unreachable_target_gives_zero_branches_and_a_reason():
    chain = custom_3r_dh(1.0)
    sol = solve(chain, [20.0, 0.0, 0.0])
    assert sol.count == 0 and sol.q.shape == (0, 3)
    assert 'unreachable' in sol.reason


@pytest.mark.parametrize('bad', [[np.nan, 0, 0], [0, np.inf, 0], [1.0, 2.0], [[1, 2, 3]], 'abc'])
def test_bad_targets_raise_value_error(bad):
    with pytest.raises(ValueError):
        solve(custom_3r_dh(1.0), bad)


def test_pose_target_is_refused_by_a_point_solver():
    with pytest.raises(UnsupportedChain, match='point'):
        solve(custom_3r_dh(1.0), np.eye(4), solver='pieper')


def test_unknown_solver_name():
    with pytest.raises(ValueError, match='unknown solver'):
        solve(custom_3r_dh(1.0), [1, 1, 1], solver='newton')


def test_joint_limits_drop_and_expand_branches():
    base = custom_3r_dh(1.0)
    q = DEG(np.array([-35.0, -10.0, -170.0]))
    p = base.fk_position(q)
    narrow = Chain(
        base.axes, base.points, base.home, limits=[[-1.0, 1.0], [-1.0, 1.0], [-np.pi, np.pi]]
    )
    sol = solve(narrow, p)
    assert sol.count == 2 and np.all(np.abs(sol.q[:, :2]) <= 1.0)
    wide = Chain(base.axes, base.points, base.home, limits=[[-2 * np.pi, 2 * np.pi]] * 3)
    solw = solve(wide, p)
    assert solw.count == 4 * 8  # every branch, each joint in both turns
    assert np.all(np.abs(solw.q) <= 2 * np.pi)
    assert_all_reach(wide, solw, p)
    tiny = Chain(base.axes, base.points, base.home, limits=[[0.0, 0.01]] * 3)
    solt = solve(tiny, p)
    assert solt.count == 0 and 'outside the joint limits' in solt.reason
    unl = solve(wide, p, respect_limits=False)
    assert unl.count == 4 and np.all(np.abs(unl.q) <= np.pi)


def test_vectorized_and_per_target_limits_agree():
    """
    Half-infinite and one-turn limits take the vectorized path.

    It must match expand_into_limits.
    """
    base = custom_3r_dh(1.0)
    limits = [[-0.5, np.inf], [-np.inf, 0.3], [-np.pi, np.pi]]
    chain = Chain(base.axes, base.points, base.home, limits=limits)
    for q in RNG.uniform(-np.pi, np.pi, (100, 3)):
        p = chain.fk_position(q)
        sol = solve(chain, p)
        ref = solve(chain, p, respect_limits=False)
        expected = [c for b in ref.q for c in expand_into_limits(b, chain.limits)]
        assert len(expected) == sol.count
        for c in expected:
            assert any(np.allclose(c, s) for s in sol.q)
