"""
The three-parallel 6R family (axes 2 ∥ 3 ∥ 4, the UR arms).

Random chains of both variants round-tripped,.

the UR5e from its D–H, singular wrists and shoulders, the θ1 = ±π/2 and θ5 = 0 neighbourhoods,
refusals by the other solvers, and near-degenerate chains.
"""

from ik_core import Chain, choose_solver, solve, solve_batch, UnsupportedChain
from ik_core.geometry import homogeneous, rodrigues
from ik_core.model.families import classify_chain
import numpy as np
import pytest

from .kinematics_data import contains_config, same_branch_sets, UR5E_DH, ur5e_dh

RNG = np.random.default_rng(88)
ur5e = ur5e_dh


def _unit(rng):
    v = rng.normal(size=3)
    return v / np.linalg.norm(v)


def random_three_parallel(rng, variant, scale=None):
    """
    Random axes h1, h (axes 2-4, random signs), h5, h6 and points at a random scale.

    Axes 5 and 6 meet for ``56_intersecting``.
    """
    scale = 10 ** rng.uniform(-1, 1) if scale is None else scale
    h = _unit(rng)
    axes = [
        _unit(rng),
        h,
        h * rng.choice([-1, 1]),
        h * rng.choice([-1, 1]),
        _unit(rng),
        _unit(rng),
    ]
    points = [scale * rng.normal(size=3) for _ in range(6)]
    if variant == '56_intersecting':
        points[5] = points[4] + scale * rng.normal() * axes[4]
    home = homogeneous(
        rodrigues(_unit(rng), rng.uniform(-np.pi, np.pi)), scale * rng.normal(size=3)
    )
    return Chain(axes, points, home), scale


def random_ur_like_dh(rng):
    """
    UR-shaped standard D–H with random lengths and offsets.

    A = (0, a2, a3, 0, 0, 0), α = (±90, 0, 0, ±90, ±90, 0)°.
    """
    s = rng.choice([-1, 1], 3)
    return Chain.from_dh(
        d=[
            rng.uniform(0.05, 0.3),
            0,
            0,
            rng.uniform(-0.2, 0.2),
            rng.uniform(0.05, 0.15),
            rng.uniform(0.0, 0.15),
        ],
        a=[0, rng.uniform(-0.6, 0.6), rng.uniform(-0.6, 0.6), 0, 0, 0],
        alpha=np.radians([90 * s[0], 0, 0, 90 * s[1], 90 * s[2], 0]),
        theta_offset=rng.uniform(-np.pi, np.pi, 6),
    )


def round_trip(chain, q, tol=1e-9, scale=1.0):
    T = chain.fk(q)
    sol = solve(chain, T, solver='paden_kahan', respect_limits=False)
    assert sol.count >= 1, sol.reason
    assert np.all(sol.residual < tol * max(scale, 1.0)), sol.residual
    return sol


@pytest.mark.parametrize('variant', ['56_intersecting', '56_skew'])
def test_random_chains_of_both_variants(variant):
    counts = []
    for _ in range(250):
        chain, scale = random_three_parallel(RNG, variant)
        fam = classify_chain(chain)
        assert fam.name == '6r_three_parallel' and fam.position == variant
        q = RNG.uniform(-np.pi, np.pi, 6)
        sol = round_trip(chain, q, scale=scale)
        assert sol.count <= 8 and contains_config(sol.q, q), (q, sol.q)
        counts.append(sol.count)
    assert 8 in counts


def test_random_ur_shaped_dh_chains():
    counts = []
    for _ in range(250):
        chain = random_ur_like_dh(RNG)
        assert classify_chain(chain).position == '56_intersecting'
        q = RNG.uniform(-np.pi, np.pi, 6)
        sol = round_trip(chain, q)
        assert contains_config(sol.q, q), (q, sol.q)
        counts.append(sol.count)
    assert 8 in counts


def test_ur5e_every_branch_and_auto_picks_paden_kahan():
    chain = ur5e()
    fam = classify_chain(chain)
    assert fam.name == '6r_three_parallel' and fam.position == '56_intersecting'
    counts = []
    for q in RNG.uniform(-np.pi, np.pi, (300, 6)):
        T = chain.fk(q)
        sol = solve(chain, T, respect_limits=False)
        assert (
            sol.solver == 'paden_kahan'
            and contains_config(sol.q, q)
            and np.all(sol.residual < 1e-12)
        )
        assert np.all([np.allclose(chain.fk(b), T, atol=1e-12) for b in sol.q])
        counts.append(sol.count)
    assert set(counts) <= {2, 4, 6, 8} and counts.count(8) > 50


def test_pieper_and_dual_quaternion_refuse_with_the_reason():
    chain = ur5e()
    T = chain.fk(np.zeros(6))
    for name in ('pieper', 'dual_quaternion'):
        with pytest.raises(UnsupportedChain, match='spherical wrist.*axes 2, 3, 4 are parallel'):
            solve(chain, T, solver=name)


@pytest.mark.parametrize('bad', ['four_parallel', 'parallel_56'])
def test_degenerate_members_are_refused(bad):
    chain, _ = random_three_parallel(RNG, '56_skew')
    axes = chain.axes.copy()
    if bad == 'four_parallel':
        axes[0] = axes[1]
    else:
        axes[5] = axes[4]
    chain = Chain(axes, chain.points, chain.home)
    with pytest.raises(UnsupportedChain, match='parallel'):
        solve(chain, chain.fk(np.zeros(6)), solver='paden_kahan')


def test_wrist_singular_pose_gives_the_documented_representative():
    chain = ur5e()
    for q in RNG.uniform(-np.pi, np.pi, (30, 6)):
        q[4] = RNG.choice([0.0, np.pi])
        T = chain.fk(q)
        sol = solve(chain, T, respect_limits=False)
        assert sol.count >= 1 and np.all(sol.residual < 1e-9)
        singular = [k for k in range(sol.count) if 'wrist_singular' in sol.flags[k]]
        assert singular, sol.flags
        for k in singular:
            assert 'joint6_free' in sol.flags[k]
        # the generating θ1 and θ5 are among the representatives
        assert any(
            np.allclose(np.cos(sol.q[k, [0, 4]] - q[[0, 4]]), 1.0, atol=1e-12) for k in singular
        )


def _bisect(f, lo, hi, n=200):
    flo = f(lo)
    for _ in range(n):
        mid = 0.5 * (lo + hi)
        if (f(mid) > 0) == (flo > 0):
            lo, flo = mid, f(mid)
        else:
            hi = mid
    return 0.5 * (lo + hi)


def _w(chain, q):
    """W = T M⁻¹ c (c: where axes 5 and 6 meet) relative to the axis-1 point."""
    c = classify_chain(chain).point
    return (chain.fk(q) @ np.linalg.inv(chain.home) @ np.append(c, 1.0))[:3] - chain.points[0]


def _w_radius(chain, q):
    """Distance of w from axis 1."""
    rel = _w(chain, q)
    return float(np.linalg.norm(rel - (rel @ chain.axes[0]) * chain.axes[0]))


def _shoulder_singular(chain, q):
    """
    Q with q2 moved so that w has no component along the arm's plane ⟂ axis 1.

    The radius is then |offset|.
    """

    def radial(t):
        qq = np.r_[q[0], t, q[2:]]
        e = np.cross(rodrigues(chain.axes[0], qq[0]) @ chain.axes[1], chain.axes[0])
        return float(_w(chain, qq) @ e)

    grid = np.linspace(-np.pi, np.pi, 73)
    vals = [radial(t) for t in grid]
    i = next(i for i in range(72) if vals[i] * vals[i + 1] < 0)
    return np.r_[q[0], _bisect(radial, grid[i], grid[i + 1]), q[2:]]


def test_shoulder_singular_ur5e_merges_the_two_theta1_and_flags_it():
    chain = ur5e()
    q = _shoulder_singular(chain, np.array([0.4, 0.0, 1.1, -0.7, 0.9, 0.3]))
    assert _w_radius(chain, q) == pytest.approx(0.1333, abs=1e-12)
    sol = solve(chain, chain.fk(q), respect_limits=False)
    assert contains_config(sol.q, q, tol=1e-6) and np.all(sol.residual < 1e-9)
    assert all('double_root' in f for f in sol.flags) and np.allclose(sol.q[:, 0], q[0], atol=1e-6)


def test_shoulder_singular_without_offset_gives_the_theta1_zero_representative():
    """
    d4 = 0: the arm's plane holds axis 1.

    And w on axis 1 frees θ1 (θ1 = 0 returned, flagged).
    """
    chain = Chain.from_dh(**{**UR5E_DH, 'd': [0.1625, 0, 0, 0.0, 0.0997, 0.0996]})
    q = _shoulder_singular(chain, np.array([0.0, 0.0, 1.3, -0.4, 0.8, -0.6]))
    assert _w_radius(chain, q) < 1e-12
    sol = solve(chain, chain.fk(q), respect_limits=False)
    assert sol.count >= 1 and np.all(sol.residual < 1e-9)
    assert all('joint1_free' in f for f in sol.flags) and np.all(sol.q[:, 0] == 0.0)
    assert contains_config(sol.q, q)


@pytest.mark.parametrize('q1', [np.pi / 2, -np.pi / 2])
def test_sweep_near_theta1_half_pi_and_theta5_zero_loses_no_branch(q1):
    """
    A grid around θ1 = ±π/2 and θ5 = 0 (the textbook UR solutions' atan2/acos trouble spots).

    The generating configuration is always found (or, within rounding of θ5 = 0, the singular
    representative with its θ1), and every branch reproduces the target.
    """
    chain = ur5e()
    base = RNG.uniform(-np.pi, np.pi, (6, 6))
    for d1 in (0.0, 1e-12, -1e-9, 1e-6, -1e-3, 2e-2):
        for q5 in (0.0, 1e-12, -1e-9, 1e-7, -1e-5, 1e-3, -3e-2, np.pi, np.pi - 1e-8):
            for b in base:
                q = b.copy()
                q[0], q[4] = q1 + d1, q5
                T = chain.fk(q)
                sol = solve(chain, T, respect_limits=False)
                singular = [k for k in range(sol.count) if 'wrist_singular' in sol.flags[k]]
                regular = [k for k in range(sol.count) if k not in singular]
                # within ~4e-8 rad of θ5 = 0 or π, θ5 is snapped onto the singularity (cos θ5
                # cannot resolve it better)
                near = abs(np.sin(q5)) < 1e-6
                assert sol.count >= 1 and np.all(
                    sol.residual[regular] < (1e-7 if near else 1e-9)
                ), (d1, q5, sol.reason, sol.residual)
                # the representative is exact at the singularity, within 1e-7 rad of it
                assert np.all(sol.residual[singular] < 1e-6)
                if singular:
                    assert any(abs(np.cos(sol.q[k, 0] - q[0]) - 1) < 1e-12 for k in singular), (
                        d1,
                        q5,
                    )
                else:
                    assert contains_config(sol.q, q, tol=1e-5), (d1, q5, q, sol.q)


def test_solve_batch_equals_solve_on_ur5e():
    chain = ur5e()
    T = chain.fk(RNG.uniform(-np.pi, np.pi, (30, 6)))
    bat = solve_batch(chain, T, respect_limits=False)
    for i in range(30):
        one = solve(chain, T[i], respect_limits=False)
        assert bat.count[i] == one.count and np.allclose(bat.q[i, : one.count], one.q)


def test_unreachable_pose_has_zero_branches_and_a_reason():
    chain = ur5e()
    T = np.eye(4)
    T[:3, 3] = [2.0, 0.0, 0.3]
    sol = solve(chain, T)
    assert sol.count == 0 and 'unreachable' in sol.reason


def _calibrated_ur5e():
    """Return the UR5e with axis 3 tilted by 1e-5 rad and axis 6 moved 1e-4 m off axis 5."""
    true = ur5e()
    axes, points = true.axes.copy(), true.points.copy()
    axes[2] = rodrigues(np.array([0.6, 0.0, 0.8]), 1e-5) @ axes[2]
    points[5] = points[5] + 1e-4 * np.cross(axes[5], axes[4]) / np.linalg.norm(
        np.cross(axes[5], axes[4])
    )
    return Chain(axes, points, true.home)


def test_near_degenerate_ur_is_solved_completely_on_the_true_chain():
    """
    A calibrated UR5e: axis 3 tilted by 1e-5 rad and axis 6 moved 1e-4 m off axis 5.

    ``auto`` runs the general elimination on the true arm: every generating configuration is
    found; ``paden_kahan`` asked for solves the idealized arm and refines.
    """
    true = _calibrated_ur5e()
    assert classify_chain(true).name == 'unsupported'
    assert choose_solver(true).name == 'general'
    found = 0
    rng = np.random.default_rng(5306)  # its own draws: the module's RNG depends on test order
    qs = rng.uniform(-np.pi, np.pi, (40, 6))
    qs[:, 4] = rng.choice([-1, 1], 40) * rng.uniform(0.4, np.pi - 0.4, 40)
    for q in qs:
        T = true.fk(q)
        sol = solve(true, T, respect_limits=False)
        assert sol.count >= 1 and np.all(sol.residual <= 1e-6)
        found += contains_config(sol.q, q, tol=1e-6)
        refined = solve(true, T, respect_limits=False, solver='paden_kahan')
        assert refined.count >= 1 and all('refined' in f for f in refined.flags)
    assert found == len(qs)


# configurations of the calibrated UR5e above (test_near_degenerate_ur_…) whose pose auto does not
# solve completely: the elbow 0.1 rad from folded (the elimination finds no real root, the refined
# route no branch), and folded to 7e-5 rad (the refined route's branches miss it by 1.8e-3 rad)
NEAR_FOLDED = (
    [1.3892176341115405, 2.735272369658367, 3.036283312054156, -0.002374690783698341,
     -0.7005273164178756, 1.9876126282101767],
    [2.611189500176791, 2.478495195030855, -3.1415214075057163, 1.2369948202316294,
     -2.137668553843914, 1.9127164377493822],
)


@pytest.mark.xfail(strict=True, reason='auto misses these near-folded configurations of a '
                   'calibrated UR5e: no complete method for them yet')
@pytest.mark.parametrize('q', NEAR_FOLDED)
def test_near_degenerate_ur_keeps_a_near_folded_elbow_configuration(q):
    true = _calibrated_ur5e()
    q = np.array(q)
    sol = solve(true, true.fk(q), respect_limits=False)
    assert contains_config(sol.q, q, tol=1e-6)


def test_skew_and_intersecting_solve_the_same_ur5e_when_axis_6_is_moved_along_its_normal():
    """
    Moving the axis-6 point along axis 6 changes nothing.

    The skew path (SP6) on a chain whose axes 5 and 6 miss.

    by 1 mm agrees with a Newton-free check: every branch reproduces the target.
    """
    chain = ur5e()
    axes, points = chain.axes, chain.points.copy()
    n = np.cross(axes[4], axes[5])
    points[5] = points[5] + 1e-3 * n / np.linalg.norm(n)
    skew = Chain(axes, points, chain.home)
    assert classify_chain(skew).position == '56_skew'
    for q in RNG.uniform(-np.pi, np.pi, (50, 6)):
        sol = round_trip(skew, q)
        assert contains_config(sol.q, q)
    a = solve(chain, chain.fk(np.full(6, 0.3)), respect_limits=False)
    b = solve(
        Chain(axes, chain.points + np.outer([0, 0, 0, 0, 0, 0.05], axes[5]), chain.home),
        chain.fk(np.full(6, 0.3)),
        respect_limits=False,
    )
    assert same_branch_sets(a.q, b.q)
