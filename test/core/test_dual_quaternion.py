"""
Test the dual-quaternion paper's methods.

Chen, Zielinska, Wang and Ge, *Solution of an inverse kinematics problem using dual
quaternions*: dual-quaternion algebra, Plücker lines, DQ forward kinematics, the dual_quaternion
solver with its corrected equations, and the paper's line/arc experiment.
"""

import subprocess
import sys

from ik_core import Chain, load_urdf, solve, solve_batch, UnsupportedChain
from ik_core.experiments import dq_paper
from ik_core.geometry import (
    dq_combined_conjugate,
    dq_conjugate,
    dq_dual_conjugate,
    dq_from_screw,
    dq_from_transform,
    dq_multiply,
    dq_norm,
    dq_to_transform,
    dq_transform_line,
    dq_transform_point,
    line_distance,
    line_intersection,
    line_point,
    plucker_line,
    rodrigues,
    transform_point,
)
from ik_core.model.dq_kinematics import dq_fk
from ik_core.solvers.dual_quaternion import intermediate_vectors, rotation_onto, SR
import numpy as np
import pytest

from .kinematics_data import (
    contains_config,
    random_3r_chain,
    random_pose,
    random_spherical_wrist_6r,
    same_branch_sets,
    URDF_DIR,
)

RNG = np.random.default_rng(41)


def unit(v):
    return v / np.linalg.norm(v)


def test_product_composes_transforms_and_conjugates():
    A, B = random_pose(RNG), random_pose(RNG)
    qa, qb = dq_from_transform(A), dq_from_transform(B)
    assert np.allclose(dq_to_transform(dq_multiply(qa, qb)), A @ B, atol=1e-12)
    real, dual = dq_norm(qa)
    assert np.isclose(real, 1.0) and abs(dual) < 1e-12
    # q q* = 1 for a unit dual quaternion (the inverse); the other two conjugates
    assert np.allclose(dq_multiply(qa, dq_conjugate(qa)), [0, 0, 0, 1, 0, 0, 0, 0], atol=1e-12)
    assert np.allclose(dq_dual_conjugate(qa), np.concatenate([qa[:4], -qa[4:]]))
    assert np.allclose(dq_combined_conjugate(qa)[:4], dq_conjugate(qa)[:4]) and np.allclose(
        dq_combined_conjugate(qa)[4:], -dq_conjugate(qa)[4:]
    )
    x = RNG.normal(size=3)
    assert np.allclose(dq_transform_point(qa, x), transform_point(A, x))


def test_screw_of_eq_4_is_rotation_about_a_line_plus_translation_along_it():
    r, p, th, pitch = unit(RNG.normal(size=3)), RNG.normal(size=3), 1.3, 0.2
    T = dq_to_transform(dq_from_screw(r, p, th, pitch))
    R = rodrigues(r, th)
    assert np.allclose(T[:3, :3], R)
    assert np.allclose(T[:3, 3], p - R @ p + pitch * th * r)


def test_plucker_lines_moments_motion_intersection_distance():
    p, d = RNG.normal(size=3), unit(RNG.normal(size=3))
    line = plucker_line(p, d)
    assert np.allclose(line[3:], np.cross(p, d))  # eq. (16)
    assert np.isclose(line_point(line) @ d, 0.0)  # r × m is the foot from the origin
    A = random_pose(RNG)
    moved = dq_transform_line(dq_from_transform(A), line)  # eq. (6)
    assert np.allclose(moved, plucker_line(transform_point(A, p), A[:3, :3] @ d))
    # perpendicular lines: eq. (5) exactly; oblique lines: the general formula
    X = RNG.normal(size=3)
    e1 = unit(RNG.normal(size=3))
    e2 = unit(np.cross(e1, RNG.normal(size=3)))
    P, meets = line_intersection(plucker_line(X, e1), plucker_line(X + 0.7 * e2, e2))
    assert meets and np.allclose(P, X)
    l1, l2 = plucker_line(X, e1), plucker_line(X - 0.3 * e1 + 0.5 * (e1 + e2), unit(e1 + e2))
    P, meets = line_intersection(l1, l2)
    assert meets and np.allclose(P, X - 0.3 * e1)
    # skew lines: reported, with their distance
    n = unit(np.cross(e1, e2))
    skew = plucker_line(X + 0.4 * n, e2)
    _, meets = line_intersection(plucker_line(X, e1), skew)
    assert not meets and np.isclose(line_distance(plucker_line(X, e1), skew), 0.4)
    # parallel
    assert np.isclose(line_distance(plucker_line(X, e1), plucker_line(X + 0.25 * n, -e1)), 0.25)


@pytest.mark.parametrize('n', [1, 2, 3, 6, 7])
def test_dq_forward_kinematics_equals_poe(n):
    for _ in range(30):
        axes = np.array([unit(RNG.normal(size=3)) for _ in range(n)])
        chain = Chain(axes, RNG.normal(size=(n, 3)), random_pose(RNG))
        q = RNG.uniform(-np.pi, np.pi, (10, n))
        assert np.allclose(dq_fk(chain, q), chain.fk(q), atol=1e-12)
    chain = load_urdf(URDF_DIR / 'dq_6r.urdf')
    q = RNG.uniform(-np.pi, np.pi, 6)
    assert np.allclose(dq_fk(chain, q), chain.fk(q), atol=1e-12)


def printed_eq_11(w3, w2, u, v):
    """Eq. (11) exactly as printed (with its second "e1" read as e2, α, β as e1, e2)."""
    s = SR(w3, w2)
    e1 = (s * SR(w2, u) - SR(w3, v)) / (s * s - 1)
    e2 = (s * SR(w3, v) - SR(w2, u)) / (s * s - 1)
    e3 = np.sqrt(
        max((u @ u - e1**2 - e2**2 - 2 * e1 * e2 * s) / np.sum(np.cross(w3, w2) ** 2), 0.0)
    )
    return e1 * w3 + e2 * w2 + e3 * np.cross(w3, w2)


def test_corrected_eq_11_gives_the_intermediate_vector_and_the_print_does_not():
    misses_printed = 0
    for _ in range(200):
        w3, w2, u = unit(RNG.normal(size=3)), unit(RNG.normal(size=3)), RNG.normal(size=3)
        t_true = rodrigues(w3, RNG.uniform(-np.pi, np.pi)) @ u
        v = rodrigues(w2, RNG.uniform(-np.pi, np.pi)) @ t_true
        t, feasible, _ = intermediate_vectors(w3, w2, u[None], v[None])
        assert feasible[0]
        assert min(np.linalg.norm(t[0, 0] - t_true), np.linalg.norm(t[0, 1] - t_true)) < 1e-9
        for tt in t[0]:  # both satisfy the three conditions
            assert (
                np.isclose(w3 @ tt, w3 @ u)
                and np.isclose(w2 @ tt, w2 @ v)
                and np.isclose(tt @ tt, u @ u)
            )
        tp = printed_eq_11(w3, w2, u, v)
        misses_printed += not (np.isclose(w3 @ tp, w3 @ u) and np.isclose(w2 @ tp, w2 @ v))
    assert misses_printed > 190


def test_corrected_eq_12_is_pk1_and_the_print_is_off_by_pi():
    for _ in range(100):
        w, a, th = unit(RNG.normal(size=3)), RNG.normal(size=3), RNG.uniform(-np.pi, np.pi)
        b = rodrigues(w, th) @ a
        got, free = rotation_onto(w, a[None], b[None])
        assert not free[0] and abs(np.angle(np.exp(1j * (got[0] - th)))) < 1e-9
        a_p, b_p = a - (w @ a) * w, b - (w @ b) * w
        # eq. (12) as printed, with correct projections
        printed = np.arctan2(SR(w, a_p, b_p), SR(a_p, b_p))
        assert abs(abs(np.angle(np.exp(1j * (printed - th)))) - np.pi) < 1e-9


def test_dq_6r_wrist_centre_is_P_minus_l3_along_k6():
    chain = load_urdf(URDF_DIR / 'dq_6r.urdf')
    T = chain.fk(RNG.uniform(-np.pi, np.pi, 6))
    from ik_core.geometry import dq_conjugate as conj

    q_dm = dq_multiply(dq_from_transform(T), conj(dq_from_transform(chain.home)))
    Pw = dq_transform_point(q_dm, np.array([0, 0.85, 0.66]))
    assert np.allclose(Pw, T[:3, 3] - 0.15 * T[:3, 1])  # k6 = the tool's y axis for this URDF


def test_dual_quaternion_on_random_3r_chains_with_axes_2_3_intersecting():
    for _ in range(300):
        chain, scale = random_3r_chain(RNG, '3r_intersecting_23')
        q = RNG.uniform(-np.pi, np.pi, 3)
        p = chain.fk_position(q)
        sol = solve(chain, p, solver='dual_quaternion')
        assert 1 <= sol.count <= 4
        assert np.all(np.linalg.norm(chain.fk_position(sol.q) - p, axis=1) < 1e-9 * scale)
        assert contains_config(sol.q, q)
        assert same_branch_sets(sol.q, solve(chain, p, solver='paden_kahan').q)


def test_dual_quaternion_on_random_6r_arms_and_on_dq_6r():
    for _ in range(150):
        chain, _ = random_spherical_wrist_6r(RNG, '3r_intersecting_23')
        q = RNG.uniform(-np.pi, np.pi, 6)
        T = chain.fk(q)
        sol = solve(chain, T, solver='dual_quaternion')
        assert np.all(sol.residual < 1e-9) and contains_config(sol.q, q)
        assert same_branch_sets(sol.q, solve(chain, T, solver='paden_kahan').q)
    chain = load_urdf(URDF_DIR / 'dq_6r.urdf')
    for q in RNG.uniform(-np.pi, np.pi, (50, 6)):
        sol = solve(chain, chain.fk(q), solver='dual_quaternion')
        assert sol.count == 8 and contains_config(sol.q, q)


def test_dual_quaternion_wrist_singularity_is_flagged():
    chain = load_urdf(URDF_DIR / 'dq_6r.urdf')
    q = np.array([0.3, -0.4, 0.8, 0.5, 0.0, -0.2])  # axes 4 and 6 aligned (θ5 = 0)
    sol = solve(chain, chain.fk(q), solver='dual_quaternion')
    assert np.all(sol.residual < 1e-9)
    assert any('wrist_singular' in f and 'joint4_free' in f for f in sol.flags)


def _assert_solve_equals_batch(chain, targets):
    bat = solve_batch(chain, targets, solver='dual_quaternion')
    for i, target in enumerate(targets):
        one = solve(chain, target, solver='dual_quaternion')
        k = int(bat.count[i])
        assert one.count == k, i
        assert np.allclose(one.q, bat.q[i, :k], atol=1e-12, rtol=0.0), i
        assert one.flags == bat[i].flags, i
        assert one.reason == bat.reasons[i], i
    return bat


def test_dual_quaternion_solve_equals_solve_batch_on_dq_6r():
    """
    One kernel: solve and solve_batch (the batch loop) agree branch for branch.

    One compiled call.
    """
    chain = load_urdf(URDF_DIR / 'dq_6r.urdf')
    rng = np.random.default_rng(15)
    q = rng.uniform(-np.pi, np.pi, (400, 6))
    q[:10, 4] = 0.0  # wrist singular
    T = chain.fk(q)
    T[200:, :3, 3] = rng.uniform(-1.3, 1.3, (200, 3))  # many unreachable, for both reasons
    bat = _assert_solve_equals_batch(chain, T)
    assert np.all(bat.count[10:200] == 8)
    assert any('wrist_singular' in f for i in range(10) for f in bat[i].flags)
    reasons = {r.split(':')[1] for r in bat.reasons[200:] if r}
    assert reasons == {
        ' the circle C_y of the target about axis 1 (eq. (9)) misses the sphere |x - D| = |u| of '
        'the 2-DOF workspace',
        ' the points of C_y at distance |u| from D lie outside the 2-DOF workspace U (e3² < 0 in '
        'eq. (11))',
    }, reasons


def test_dual_quaternion_solve_equals_solve_batch_on_random_3r_chains():
    rng = np.random.default_rng(16)
    for _ in range(20):
        chain, _ = random_3r_chain(rng, '3r_intersecting_23')
        P = chain.fk_position(rng.uniform(-np.pi, np.pi, (30, 3)))
        P[::7] = chain.points[0] + 3.0 * (P[::7] - chain.points[0])
        P[3::7] = chain.points[0] + 1e-3 * (P[3::7] - chain.points[0])
        bat = _assert_solve_equals_batch(chain, P)
        kept = ~np.isin(np.arange(30) % 7, (0, 3))  # the targets as FK gave them
        assert np.all(bat.count[kept] >= 1)


@pytest.mark.parametrize(
    'urdf,pattern',
    [
        ('custom_3R_new.urdf', 'axes 2 and 3 are'),
        ('custom_3R_new_0.urdf', 'axes 2 and 3 are'),
        ('puma560.urdf', 'axes 2 and 3 are 0.4318 m apart'),
    ],
)
def test_unsupported_structures_name_the_reason(urdf, pattern):
    chain = load_urdf(URDF_DIR / urdf)
    target = chain.fk(np.zeros(chain.n)) if chain.n == 6 else chain.fk_position(np.zeros(3))
    with pytest.raises(UnsupportedChain, match=pattern):
        solve(chain, target, solver='dual_quaternion')


@pytest.fixture(scope='module')
def experiment():
    return dq_paper.run_experiment()


def test_paper_line_path_eight_branches_continuous_and_verified(experiment):
    chain, runs = experiment
    line = next(r for r in runs if r.name == 'line')
    assert len(line.points) == 101
    assert np.allclose(line.points[0], [0.86342, 0.15224, 0.42074]) and np.allclose(
        line.points[50], [0.68851, 0.44172, 0.79131]
    )
    assert np.all(line.report.counts == 8)
    assert not line.report.unreachable and not line.report.jumps
    step, rad = line.report.largest_step
    assert 0 < rad < np.radians(10)
    assert line.verified_error < 1e-9


def test_paper_arc_reports_its_unreachable_steps(experiment):
    chain, runs = experiment
    arc = next(r for r in runs if r.name == 'paper_arc')
    assert arc.report.unreachable and arc.report.unreachable[-1][0] == len(arc.points) - 1
    assert all('unreachable' in why for _, why in arc.report.unreachable)
    d, reach = dq_paper.orientation_free_reach(chain, dq_paper.ARC_END[None])
    assert d[0] == pytest.approx(0.668, abs=1e-3) and reach == pytest.approx(
        0.6276, abs=1e-4
    )  # docs/reference_cases.md


def test_demo_arc_is_reachable_everywhere(experiment):
    _, runs = experiment
    demo = next(r for r in runs if r.name == 'demo_arc')
    assert np.all(demo.report.counts == 8) and not demo.report.jumps and demo.verified_error < 1e-9
    assert np.allclose(np.linalg.norm(demo.points - dq_paper.DEMO_ARC['center'], axis=1), 0.2)


def test_experiment_command_writes_the_plots(tmp_path):
    r = subprocess.run(
        [sys.executable, '-m', 'ik_core', 'experiment', 'dq_paper', '--out', str(tmp_path)],
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert r.returncode == 0, r.stderr
    pngs = sorted(p.name for p in tmp_path.glob('*.png'))
    assert pngs == sorted(
        f'{n}_{k}.png' for n in ('line', 'paper_arc', 'demo_arc') for k in ('path', 'joints')
    )
    assert all((tmp_path / p).stat().st_size > 10_000 for p in pngs)
    assert '8]' in r.stdout and 'unreachable' in r.stdout
