"""
Test the paden_kahan solver.

The lecture's a1 = 0 example, random chains of every family, 6R arms with a spherical wrist,
agreement with pieper, singular wrists and near-degenerate chains.
"""

from ik_core import Chain, choose_solver, load_urdf, solve, solve_batch, SOLVERS, UnsupportedChain
from ik_core.geometry import rodrigues
from ik_core.model.families import classify_chain
from ik_core.subproblems import pk2_two_axes, pk3_circle_sphere
import numpy as np
import pytest

from .kinematics_data import (
    contains_config,
    puma560_modified,
    random_3r_chain,
    random_pose,
    random_spherical_wrist_6r,
    same_branch_sets,
    SEED_Q_DEG,
    URDF_DIR,
)

RNG = np.random.default_rng(31)
FAMILIES_3R = ['3r_intersecting_12', '3r_intersecting_23', '3r_parallel_23']
SEED_A1_0_BRANCHES = [
    (-144.280, -108.143, -125.989),
    (31.800, -4.172, -125.989),
    (-77.480, -59.757, -170.000),
    (-35.000, -10.000, -170.000),
]


@pytest.fixture(scope='module')
def chain0():
    return load_urdf(URDF_DIR / 'custom_3R_new_0.urdf')


def test_seed_a1_zero_four_branches(chain0):
    p = chain0.fk_position(np.radians(SEED_Q_DEG))
    assert np.allclose(p, [0.882624, 0.589970, 1.829387], atol=5e-7)
    sol = solve(chain0, p, solver='paden_kahan')
    assert sol.count == 4 and sol.solver == 'paden_kahan'
    assert np.all(sol.residual < 1e-12)
    for want in SEED_A1_0_BRANCHES:
        assert any(np.allclose(np.degrees(b), want, atol=1e-3) for b in sol.q), want
    assert solve(chain0, p).solver == 'paden_kahan'  # auto


def test_seed_a1_zero_intermediate_values_of_branch_a(chain0):
    """δ, the PK3 angles, and for θ3 = -125.989°: t, (η, ζ, γ) and x± of the slides."""
    p = chain0.fk_position(np.radians(SEED_Q_DEG))
    c = classify_chain(chain0).point
    assert np.allclose(c, [0, 0, 1.0])
    delta = np.linalg.norm(p - c)
    assert delta == pytest.approx(1.3472, abs=1e-4)
    w1, w2, w3 = chain0.axes
    r3, p0 = chain0.points[2], chain0.home[:3, 3]
    th3 = pk3_circle_sphere(w3, p0 - r3, c - r3, delta).theta[0]
    assert sorted(np.degrees(th3)) == pytest.approx([-170.0, -125.989], abs=1e-3)
    ta = np.radians(-125.989)
    t3 = th3[np.argmin(np.abs(th3 - ta))]
    t = rodrigues(w3, t3) @ (p0 - r3) + r3 - c
    assert t == pytest.approx([1.11855, 0.03631, 0.75], abs=1e-5)
    q = p - c
    eta, zeta = w2 @ t, w1 @ q
    gamma = np.sqrt(t @ t - eta**2 - zeta**2)
    assert (eta, zeta, gamma) == pytest.approx((0.03631, 0.82939, 1.06102), abs=1e-5)
    r2 = pk2_two_axes(w1, w2, t, q)
    assert r2.x[0, 0] == pytest.approx([-1.06102, 0.03631, 0.82939], abs=1e-5)
    assert r2.x[0, 1] == pytest.approx([1.06102, 0.03631, 0.82939], abs=1e-5)


def test_custom_3r_a1_one_is_not_paden_kahan(chain0):
    chain = load_urdf(URDF_DIR / 'custom_3R_new.urdf')
    with pytest.raises(UnsupportedChain) as e:
        solve(chain, [1.7018, 0.0164, 1.8294], solver='paden_kahan')
    msg = str(e.value)
    assert 'axes 1 and 2 are 1 m apart' in msg and 'paden_kahan needs' in msg
    assert solve(chain, [1.7018, 0.0164, 1.8294]).solver == 'pieper'


@pytest.mark.parametrize('family', FAMILIES_3R)
def test_random_3r_chains_of_each_family(family):
    counts = []
    for _ in range(300):
        chain, scale = random_3r_chain(RNG, family)
        assert classify_chain(chain).name == family
        q = RNG.uniform(-np.pi, np.pi, 3)
        p = chain.fk_position(q)
        sol = solve(chain, p, solver='paden_kahan')
        assert 1 <= sol.count <= 4, sol.reason
        assert np.all(np.linalg.norm(chain.fk_position(sol.q) - p, axis=1) < 1e-9 * scale)
        assert contains_config(sol.q, q), (family, q, sol.q)
        counts.append(sol.count)
    assert 4 in counts


@pytest.mark.parametrize('family', ['3r_intersecting_23', '3r_parallel_23'])
def test_pieper_and_paden_kahan_agree_on_shared_3r_chains(family):
    rng = np.random.default_rng(4100 + len(family))  # its own draws: not the module's, by order
    compared = 0
    for _ in range(200):
        chain, _ = random_3r_chain(rng, family)
        q = rng.uniform(-np.pi, np.pi, 3)
        if SOLVERS['pieper'].support(chain) is not None:
            continue  # not shared: pieper refuses axes 1 and 2 that nearly intersect
        p = chain.fk_position(q)
        a = solve(chain, p, solver='paden_kahan', respect_limits=False)
        b = solve(chain, p, solver='pieper', respect_limits=False)
        assert same_branch_sets(a.q, b.q), (a.q, b.q)
        compared += 1
    assert compared >= 150


@pytest.mark.parametrize('family', FAMILIES_3R + ['3r_generic'])
def test_random_6r_spherical_wrist_arms(family):
    rng = np.random.default_rng(6200 + len(family))  # its own draws: not the module's, by order
    for _ in range(150):
        chain, scale = random_spherical_wrist_6r(rng, family)
        fam = classify_chain(chain)
        assert fam.name == '6r_spherical_wrist' and fam.position == family
        q = rng.uniform(-np.pi, np.pi, 6)
        T = chain.fk(q)
        sol = solve(chain, T, solver='paden_kahan')
        assert 2 <= sol.count <= 8, sol.reason
        # relative: the arms reach 30 m
        assert np.all(sol.residual < 1e-9 * max(1.0, chain.scale)), sol.residual
        assert contains_config(sol.q, q), (family, q, sol.q)
        if family != '3r_intersecting_12':  # pieper needs a1 != 0
            other = solve(chain, T, solver='pieper')
            assert same_branch_sets(sol.q, other.q)


def test_puma560_urdf_and_eight_branches():
    chain = load_urdf(URDF_DIR / 'puma560.urdf')
    ref = puma560_modified()
    qs = RNG.uniform(-np.pi, np.pi, (200, 6))
    assert np.allclose(chain.fk(qs), ref.fk(qs), atol=1e-12)
    eights = 0
    for q in qs[:100]:
        T = chain.fk(q)
        sol = solve(chain, T)
        assert sol.solver == 'paden_kahan'
        assert contains_config(sol.q, q) and np.all(sol.residual < 1e-9)
        eights += sol.count == 8
    assert eights == 100  # the PUMA reaches every pose of its workspace 8 ways (limits ±π)
    with pytest.raises(UnsupportedChain, match='a1 = 0'):
        solve(chain, chain.fk(qs[0]), solver='pieper')


def test_dq_6r_urdf_matches_the_paper_and_both_solvers_agree():
    chain = load_urdf(URDF_DIR / 'dq_6r.urdf')
    assert np.allclose(
        chain.axes, [[0, 0, 1], [1, 0, 0], [0, 0, 1], [0, 1, 0], [1, 0, 0], [0, 1, 0]]
    )
    on_axis = [
        (0, 0, 0.5),
        (0, 0.4, 0.5),
        (0, 0.4, 0.66),
        (0, 0.85, 0.66),
        (0, 0.85, 0.66),
        (0, 0.85, 0.66),
    ]
    for h, r, want in zip(chain.axes, chain.points, on_axis):
        # the paper's point lies on the axis
        assert np.linalg.norm(np.cross(np.asarray(want) - r, h)) < 1e-12
    assert np.allclose(chain.home, [[1, 0, 0, 0], [0, 1, 0, 1.0], [0, 0, 1, 0.66], [0, 0, 0, 1]])
    fam = classify_chain(chain)
    assert (
        fam.position == '3r_intersecting_23'
        and np.allclose(fam.point, [0, 0.4, 0.5])
        and np.allclose(fam.wrist_center, [0, 0.85, 0.66])
    )
    eights = 0
    for q in RNG.uniform(-np.pi, np.pi, (100, 6)):
        T = chain.fk(q)
        a = solve(chain, T, solver='paden_kahan')
        b = solve(chain, T, solver='pieper')
        assert contains_config(a.q, q) and same_branch_sets(a.q, b.q)
        eights += a.count == 8
    assert eights == 100


def test_wrist_singular_pose_returns_the_documented_representative():
    chain = load_urdf(URDF_DIR / 'puma560.urdf')
    q = np.array([0.3, -0.5, 0.9, 0.7, 0.0, -0.4])  # q5 = 0: axes 4 and 6 aligned
    T = chain.fk(q)
    sol = solve(chain, T)
    assert sol.count >= 1 and np.all(sol.residual < 1e-9)
    singular = [k for k in range(sol.count) if 'wrist_singular' in sol.flags[k]]
    assert singular
    for k in singular:
        assert 'joint4_free' in sol.flags[k] and sol.q[k, 3] == 0.0
    # the generating configuration, with its q4 + q6 moved into q6, is among them
    want = q.copy()
    want[5] += want[3]
    want[3] = 0.0
    assert contains_config(sol.q, want)


def test_solve_batch_on_a_6r_arm_equals_solve():
    chain = load_urdf(URDF_DIR / 'dq_6r.urdf')
    qs = RNG.uniform(-np.pi, np.pi, (40, 6))
    T = chain.fk(qs)
    bat = solve_batch(chain, T)
    for i in range(40):
        one = solve(chain, T[i])
        assert bat.count[i] == one.count and np.allclose(bat.q[i, : one.count], one.q)


def test_point_targets_are_refused_on_6r_and_poses_on_3r():
    with pytest.raises(UnsupportedChain, match='pose targets'):
        solve(load_urdf(URDF_DIR / 'puma560.urdf'), [0.3, 0.1, 0.2])
    with pytest.raises(UnsupportedChain, match='point targets'):
        solve(load_urdf(URDF_DIR / 'custom_3R_new_0.urdf'), np.eye(4))


def perturb_axis(chain, j, offset):
    """Move axis j by ``offset`` (m) perpendicular to itself: a calibration error."""
    n = np.cross(chain.axes[j], [0.3, 0.5, 0.8])
    n /= np.linalg.norm(n)
    points = chain.points.copy()
    points[j] = points[j] + offset * n
    return Chain(
        chain.axes, points, chain.home, joint_names=chain.joint_names, limits=chain.limits
    )


def test_near_degenerate_wrist_is_solved_completely_on_the_true_chain():
    """
    Axis 5 of a PUMA misses the wrist point by 1e-4 m: no exact solver applies.

    ``auto`` runs the general elimination on the true arm: every generating configuration is
    found, to machine precision; ``paden_kahan`` asked for solves the idealized arm and polishes
    its branches on the true one.
    """
    true = perturb_axis(load_urdf(URDF_DIR / 'puma560.urdf'), 4, 1e-4)
    assert classify_chain(true).name == 'unsupported'
    assert choose_solver(true).name == 'general'
    found, residuals = 0, []
    qs = RNG.uniform(-np.pi, np.pi, (40, 6))
    # away from the wrist singularity
    qs[:, 4] = RNG.choice([-1, 1], 40) * RNG.uniform(0.4, np.pi - 0.4, 40)
    for q in qs:
        T = true.fk(q)
        sol = solve(true, T)
        # never a branch that misses by more than position_tolerance
        assert np.all(sol.residual <= 1e-6)
        assert np.all([np.allclose(true.fk(b), T, atol=1e-6) for b in sol.q])
        residuals.extend(sol.residual)
        found += contains_config(sol.q, q, tol=1e-6)
        refined = solve(true, T, solver='paden_kahan')
        assert refined.count >= 1 and all('refined' in f for f in refined.flags)
    assert found == len(qs)
    assert np.median(residuals) < 1e-14


def test_near_degenerate_3r_with_paden_kahan_requested():
    true = perturb_axis(load_urdf(URDF_DIR / 'custom_3R_new_0.urdf'), 1, 1e-4)
    q = np.radians(SEED_Q_DEG)
    p = true.fk_position(q)
    sol = solve(true, p, solver='paden_kahan')
    assert sol.count == 4 and np.all(sol.residual < 1e-10)
    assert contains_config(sol.q, q)


def test_deviation_beyond_the_structure_tolerance_is_unsupported():
    """
    Beyond the structure tolerance paden_kahan refuses.

    Auto then solves it exactly by general.
    """
    true = perturb_axis(load_urdf(URDF_DIR / 'puma560.urdf'), 4, 0.05)
    with pytest.raises(UnsupportedChain, match='do not meet in one point'):
        solve(true, true.fk(np.zeros(6)), solver='paden_kahan')
    q = np.array([0.3, -0.5, 0.7, 0.2, 0.9, -0.4])  # q = 0 has axes 4 and 6 in line: a continuum
    sol = solve(true, true.fk(q), respect_limits=False)
    assert sol.solver == 'general' and contains_config(sol.q, q)
    # a tighter structure tolerance refuses the 1e-4 m miss as well
    near = perturb_axis(load_urdf(URDF_DIR / 'puma560.urdf'), 4, 1e-4)
    with pytest.raises(UnsupportedChain):
        solve(near, near.fk(np.zeros(6)), solver='paden_kahan', structure_tolerance=1e-6)


def test_structure_classification_of_shipped_robots():
    names = {
        f: classify_chain(load_urdf(URDF_DIR / f'{f}.urdf'))
        for f in ['custom_3R_new', 'custom_3R_new_0', 'puma560', 'dq_6r']
    }
    assert names['custom_3R_new'].name == '3r_generic'
    assert names['custom_3R_new_0'].name == '3r_intersecting_12'
    assert (
        names['puma560'].name == '6r_spherical_wrist'
        and names['puma560'].position == '3r_intersecting_12'
    )
    assert names['dq_6r'].position == '3r_intersecting_23'
    assert random_pose(RNG).shape == (4, 4)
