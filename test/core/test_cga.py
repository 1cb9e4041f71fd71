"""
Solver cga (the CGA preview of the 3R lecture).

Every step against clifford's G(4,1), the slides' numbers,.

the same branches as pieper, and the degenerate cases of its module docstring.

The oracle is clifford (``clifford.g3c``), not kingdon: its g3c module is the conformal model
itself (``up``, ``down``, ``einf`` with e∞·e0 = -1, the convention of the solver's docstring), its
multivectors are plain numpy arrays to compare, and it installs with h5py and sparse beside the
numba and scipy the package already has, where kingdon brings ipython and notebook widgets along.
"""

import math

from clifford.g3c import down, e1, e2, e3, einf, up
from ik_core import Chain, load_urdf, solve, solve_batch, UnsupportedChain
from ik_core.geometry import rodrigues, translation
from ik_core.solvers import SOLVERS
from ik_core.solvers.cga import cga_model, circle_at, meet_terms
import numpy as np
import pytest

from .fuzz_strategies import position_jacobian_det
from .kinematics_data import (
    contains_config,
    puma560_standard,
    random_3r_chain,
    random_spherical_wrist_6r,
    random_standard_3r,
    same_branch_sets,
    URDF_DIR,
)

RNG = np.random.default_rng(1717)
I3 = e1 ^ e2 ^ e3


def mv(x):
    """Return a Euclidean vector (3,) as a G(4,1) vector."""
    return float(x[0]) * e1 + float(x[1]) * e2 + float(x[2]) * e3


def euclid(v):
    """Return the e1, e2, e3 coefficients of a G(4,1) vector."""
    return np.array([float((v | b)) for b in (e1, e2, e3)])


def mag(m):
    return float(np.linalg.norm(m.value))


def rotor(w, r, theta):
    """
    Return the motor of the rotation by θ about the line (unit w through r).

    The motor is ``T exp(-½θ w I₃) T̃``.
    """
    R0 = math.cos(theta / 2) - math.sin(theta / 2) * (mv(w) * I3)
    T = 1 - 0.5 * (mv(r) * einf)
    return T * R0 * ~T


def sandwich(M, X):
    return M * X * ~M


def orbit_circle(w, r, p):
    """
    Return the OPNS circle (trivector) through p turned about the line (w, r).

    The circle passes through p turned by 0, 120° and 240°.
    """
    pts = [r + rodrigues(w, t) @ (p - r) for t in (0.0, 2 * np.pi / 3, 4 * np.pi / 3)]
    return up(mv(pts[0])) ^ up(mv(pts[1])) ^ up(mv(pts[2]))


def custom_3r():
    return load_urdf(URDF_DIR / 'custom_3R_new.urdf')


def raised_target(chain):
    p = chain.fk_position(np.radians([-35.0, -10.0, -170.0]))
    return p + [0.0, 0.0, 1.0]


# ------------------------------------------------------------------------------ the oracle, step
# by step
def test_rotor_sandwich_is_the_joint_rotation():
    chain = custom_3r()
    for _ in range(20):
        j = RNG.integers(3)
        th = RNG.uniform(-np.pi, np.pi)
        x = RNG.normal(size=3)
        w, r = chain.axes[j], chain.points[j]
        moved = down(sandwich(rotor(w, r, th), up(mv(x))))
        assert np.allclose(euclid(moved), r + rodrigues(w, th) @ (x - r), atol=1e-12)


def test_circles_match_the_oracle():
    """
    C_B = Orb_ω1(p_d) and C_A(θ2) = M2 C_A M̃2.

    The kernel's centre, radius and plane are the oracle's circles.
    """
    for _ in range(10):
        chain, _ = random_3r_chain(RNG, '3r_generic', scale=1.0)
        model = cga_model(chain)
        p_d = chain.fk_position(RNG.uniform(-np.pi, np.pi, 3))
        t = meet_terms(model, p_d)
        C_B = orbit_circle(chain.axes[0], chain.points[0], p_d)
        for phi in RNG.uniform(-np.pi, np.pi, 5):
            x = t.b + t.rho_b * (math.cos(phi) * t.e1 + math.sin(phi) * t.e2)
            assert mag(up(mv(x)) ^ C_B) <= 1e-10 * mag(C_B)
        C_A = orbit_circle(chain.axes[2], chain.points[2], chain.home[:3, 3])
        for th in RNG.uniform(-np.pi, np.pi, 5):
            C_At = sandwich(rotor(chain.axes[1], chain.points[1], th), C_A)
            centre, normal, rho = circle_at(model, chain, th)
            f1 = np.cross(normal, RNG.normal(size=3))
            f1 /= np.linalg.norm(f1)
            f2 = np.cross(normal, f1)
            for u in RNG.uniform(-np.pi, np.pi, 4):
                x = centre + rho * (math.cos(u) * f1 + math.sin(u) * f2)
                assert mag(up(mv(x)) ^ C_At) <= 1e-10 * mag(C_At)
            assert abs(np.linalg.norm(normal) - 1.0) < 1e-12


def _w_basis(t):
    """w1, w2, w3 of the module docstring: X(x(φ)) = cos φ w1 + sin φ w2 + w3."""
    w1 = t.rho_b * (mv(t.e1) + float(t.b @ t.e1) * einf)
    w2 = t.rho_b * (mv(t.e2) + float(t.b @ t.e2) * einf)
    w3 = up(mv(t.b)) + 0.5 * t.rho_b**2 * einf
    return w1, w2, w3


def test_meet_and_its_square_match_the_oracle():
    """
    X(θ2) = (C_A(θ2)* ∧ C_B*)* is the kernel's N^k w_k up to a factor.

    And X·X = κ F(θ2) with one κ > 0.
    """
    for _ in range(4):
        chain, _ = random_3r_chain(RNG, '3r_generic', scale=1.0)
        model = cga_model(chain)
        p_d = chain.fk_position(RNG.uniform(-np.pi, np.pi, 3))
        t = meet_terms(model, p_d)
        w = _w_basis(t)
        for k in range(3):  # the points of C_B span W with metric diag(ρB², ρB², -ρB²)
            assert abs(float(w[k] | w[k]) - (t.rho_b**2 if k < 2 else -(t.rho_b**2))) < 1e-10
        C_A = orbit_circle(chain.axes[2], chain.points[2], chain.home[:3, 3])
        C_B = orbit_circle(chain.axes[0], chain.points[0], p_d)
        kappas = []
        for th in np.linspace(-3.0, 3.0, 6):
            C_At = sandwich(rotor(chain.axes[1], chain.points[1], th), C_A)
            X = (C_At.dual() ^ C_B.dual()).dual()
            assert mag(X - X(1)) <= 1e-12 * mag(X)  # a vector, to rounding
            X = X(1)
            N = t.N(th)
            Y = N[0] * w[0] + N[1] * w[1] + N[2] * w[2]
            assert mag(X ^ Y) <= 1e-9 * mag(X) * mag(Y)
            kappas.append(float(X | X) / t.F(th))
        kappas = np.array(kappas)
        assert kappas[0] > 0.0
        assert np.all(np.abs(kappas / kappas[0] - 1.0) < 1e-7), kappas


def test_second_harmonics_cancel_and_the_quartic_is_the_conic():
    """N is affine in (c2, s2) (derivation) and the quartic is (1 + t²)² F(θ2)."""
    for _ in range(10):
        chain, _ = random_standard_3r(RNG)
        model = cga_model(chain)
        t = meet_terms(model, chain.fk_position(RNG.uniform(-np.pi, np.pi, 3)))
        L = t.restrictions
        for th in RNG.uniform(-np.pi, np.pi, 5):
            m = np.array([math.cos(th), math.sin(th), 1.0])
            direct = np.cross(L[:3] @ m, L[3:] @ m)
            assert np.allclose(direct, t.N(th), atol=1e-11 * np.abs(t.meet).max())
            tt = math.tan(th / 2)
            assert np.isclose(
                np.polyval(t.quartic, tt),
                (1 + tt * tt) ** 2 * t.F(th),
                atol=1e-10 * np.abs(t.quartic).max() * (1 + tt * tt) ** 2,
            )


def test_at_every_branch_the_meet_is_a_real_point_on_both_circles():
    """
    X·X = 0 at each branch's θ2.

    And down(X) is the branch's point x = R2(θ2) R3(θ3) p = R1(-θ1) p_d.
    """
    chain = custom_3r()
    p_d = raised_target(chain)
    C_A = orbit_circle(chain.axes[2], chain.points[2], chain.home[:3, 3])
    C_B = orbit_circle(chain.axes[0], chain.points[0], p_d)
    sol = solve(chain, p_d, solver='cga', respect_limits=False)
    assert sol.count == 2
    for q in sol.q:
        X = (
            sandwich(rotor(chain.axes[1], chain.points[1], q[1]), C_A).dual() ^ C_B.dual()
        ).dual()(1)
        assert abs(float(X | X)) <= 1e-9 * mag(X) ** 2
        x = euclid(down(X))
        r1 = chain.points[0]
        assert np.allclose(x, r1 + rodrigues(chain.axes[0], -q[0]) @ (p_d - r1), atol=1e-9)


# -------------------------------------------------------------------------------------- reference
# numbers
def test_the_slides_raised_target():
    """
    'CGA view · choose a branch'.

    Two branches, θ2 = −46.888°, −132.273°, θ3 = −97.515°, −39.698°, θ1 = 8.561°.
    """
    chain = custom_3r()
    sol = solve(chain, raised_target(chain), solver='cga', respect_limits=False)
    assert sol.count == 2 and sol.reason == ''
    deg = np.degrees(sol.q)
    by_theta2 = {round(float(q[1]), 3): q for q in deg}
    assert set(by_theta2) == {-46.888, -132.273}
    assert round(float(by_theta2[-46.888][2]), 3) == -97.515
    assert round(float(by_theta2[-132.273][2]), 3) == -39.698
    assert round(float(by_theta2[-46.888][0]), 3) == 8.561
    assert np.all(sol.residual < 1e-12)


def test_the_seed_target_has_pieper_s_four_branches():
    chain = custom_3r()
    p = chain.fk_position(np.radians([-35.0, -10.0, -170.0]))
    sol = solve(chain, p, solver='cga', respect_limits=False)
    expected = np.radians(
        [
            [-35, -10, -170],
            [-14.656, -6.606, -147.608],
            [178.402, -147.533, -61.150],
            [-69.098, -61.976, 166.678],
        ]
    )
    assert sol.count == 4
    assert all(contains_config(sol.q, q, 1e-4) for q in expected)


# ------------------------------------------------------------------------------------ against the
# others
def test_same_branch_set_as_pieper_on_random_generic_chains():
    compared = 0
    for _ in range(400):
        chain, _ = random_standard_3r(RNG)
        if SOLVERS['pieper'].support(chain) is not None:
            continue
        q = RNG.uniform(-np.pi, np.pi, 3)
        p = chain.fk_position(q)
        a = solve(chain, p, solver='cga', respect_limits=False)
        b = solve(chain, p, solver='pieper', respect_limits=False)
        if any(a.flags) or any(b.flags):
            continue  # tangents and free joints are the degenerate tests' business
        assert contains_config(a.q, q, 1e-6)
        assert np.all(a.residual <= 1e-9 * chain.scale)
        assert same_branch_sets(a.q, b.q, 1e-6), (a.q, b.q)
        compared += 1
    assert compared > 350


def test_same_branch_set_as_paden_kahan_where_pieper_does_not_apply():
    """a1 = 0 (axes 1 and 2 intersect): pieper refuses, cga does not."""
    chain = load_urdf(URDF_DIR / 'custom_3R_new_0.urdf')
    assert SOLVERS['pieper'].support(chain) is not None and SOLVERS['cga'].support(chain) is None
    for q in RNG.uniform(-np.pi, np.pi, (50, 3)):
        p = chain.fk_position(q)
        a = solve(chain, p, solver='cga', respect_limits=False)
        b = solve(chain, p, solver='paden_kahan', respect_limits=False)
        assert contains_config(a.q, q, 1e-6)
        assert same_branch_sets(a.q, b.q, 1e-6)


def test_arm_whose_axes_1_and_3_stay_coplanar_every_meet_a_point_pair():
    """
    dq_6r's first three joints.

    The circles are mirror images in the plane of axes 1 and 3, so every real.

    meet is a cospherical point pair at a double root of F; the branches are pieper's, to rounding,
    unflagged.
    """
    chain = load_urdf(URDF_DIR / 'dq_6r.urdf')
    sub = Chain(chain.axes[:3], chain.points[:3], translation(chain.points[3]))
    for q in RNG.uniform(-np.pi, np.pi, (200, 3)):
        p = sub.fk_position(q)
        a = solve(sub, p, solver='cga', respect_limits=False)
        b = solve(sub, p, solver='pieper', respect_limits=False)
        assert same_branch_sets(a.q, b.q, 1e-9), (a.q, b.q)
        assert not any(a.flags) and np.all(a.residual <= 1e-12)


def test_solve_equals_solve_batch():
    for _ in range(40):
        chain, _ = random_standard_3r(RNG)
        P = chain.fk_position(RNG.uniform(-np.pi, np.pi, (40, 3)))
        bat = solve_batch(chain, P, solver='cga', respect_limits=False)
        for i, p in enumerate(P):
            one = solve(chain, p, solver='cga', respect_limits=False)
            assert one.count == bat.count[i]
            assert np.allclose(one.q, bat[i].q, atol=1e-12)
            assert one.flags == bat[i].flags


def test_spherical_wrist_arms_the_same_branches_as_pieper():
    chains = [puma560_standard()] + [
        random_spherical_wrist_6r(RNG, '3r_generic', 1.0)[0] for _ in range(5)
    ]
    for chain in chains:
        assert SOLVERS['cga'].support(chain) is None
        Q = RNG.uniform(-np.pi, np.pi, (20, 6))
        T = chain.fk(Q)
        bat = solve_batch(chain, T, solver='cga', respect_limits=False)
        for i, (q, pose) in enumerate(zip(Q, T)):
            a = solve(chain, pose, solver='cga', respect_limits=False)
            b = (
                solve(chain, pose, solver='pieper', respect_limits=False)
                if SOLVERS['pieper'].support(chain) is None
                else None
            )
            assert contains_config(a.q, q, 1e-6)
            assert a.count == bat.count[i] and np.allclose(a.q, bat[i].q, atol=1e-12)
            if b is not None and not any(a.flags) and not any(b.flags):
                assert same_branch_sets(a.q, b.q, 1e-6)


# -------------------------------------------------------------------------------------------
# degenerate
def _assert_reaches(chain, sol, p, tol=1e-9):
    assert sol.count > 0, sol.reason
    assert np.all(np.linalg.norm(chain.fk_position(sol.q) - p, axis=1) <= tol)


def test_tangent_meet_gives_one_branch_flagged_double_root():
    chain = custom_3r()
    grid = np.linspace(-np.pi, np.pi, 721)
    Q = np.column_stack([np.full_like(grid, 0.4), np.full_like(grid, -0.7), grid])
    det = position_jacobian_det(chain, Q)
    k = int(np.flatnonzero(np.sign(det[:-1]) != np.sign(det[1:]))[0])
    lo, hi = grid[k], grid[k + 1]
    for _ in range(100):
        mid = 0.5 * (lo + hi)
        if np.sign(position_jacobian_det(chain, np.array([[0.4, -0.7, mid]]))[0]) == np.sign(
            det[k]
        ):
            lo = mid
        else:
            hi = mid
    q = np.array([0.4, -0.7, 0.5 * (lo + hi)])
    p = chain.fk_position(q)
    sol = solve(chain, p, solver='cga', respect_limits=False)
    _assert_reaches(chain, sol, p, 1e-8)
    near = [i for i, b in enumerate(sol.q) if contains_config([b], q, 1e-4)]
    assert len(near) == 1 and 'double_root' in sol.flags[near[0]]


def _axis3_meets_axis1(chain):
    """
    Return the θ2 where axis 3, carried by joint 2.

    Meets axis 1 (a chain whose axes 1 and 2 intersect).
    """
    w1, r1, w2, r2, w3, r3 = (
        chain.axes[0],
        chain.points[0],
        chain.axes[1],
        chain.points[1],
        chain.axes[2],
        chain.points[2],
    )

    def f(th):
        R = rodrigues(w2, th)
        return float((r2 + R @ (r3 - r2) - r1) @ np.cross(w1, R @ w3))

    grid = np.linspace(-np.pi, np.pi, 721)
    vals = np.array([f(t) for t in grid])
    k = int(np.flatnonzero(np.sign(vals[:-1]) != np.sign(vals[1:]))[0])
    lo, hi = grid[k], grid[k + 1]
    for _ in range(100):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if np.sign(f(mid)) == np.sign(vals[k]) else (lo, mid)
    return 0.5 * (lo + hi)


def test_cospherical_circles_meet_in_a_point_pair():
    """
    Check a1 = 0: where axis 3 (carried by joint 2) meets axis 1 the circles lie on one sphere.

    Both points of their point pair are branches with the same θ2.
    """
    chain = load_urdf(URDF_DIR / 'custom_3R_new_0.urdf')
    th2 = _axis3_meets_axis1(chain)
    q = np.array([0.3, th2, 1.1])
    p = chain.fk_position(q)
    sol = solve(chain, p, solver='cga', respect_limits=False)
    _assert_reaches(chain, sol, p, 1e-8)
    same = [b for b in sol.q if abs(math.remainder(b[1] - th2, 2 * np.pi)) < 1e-6]
    assert len(same) == 2 and contains_config(same, q, 1e-6)
    assert same_branch_sets(
        sol.q, solve(chain, p, solver='paden_kahan', respect_limits=False).q, 1e-6
    )


def test_coinciding_circles_give_a_free_joint_1():
    """
    Axis 3 on axis 1 at θ2 = 0 and the target on C_A.

    Every point of C_B is common (θ1 + θ3 fixed).
    """
    axes = np.array([[0.0, 0.0, 1.0], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]])
    points = np.array([[0.0, 0.0, 0.0], [0.0, 0.0, 1.0], [0.0, 0.0, 0.0]])
    chain = Chain(axes, points, translation([0.5, 0.0, 0.3]))
    assert SOLVERS['cga'].support(chain) is None
    p = chain.fk_position(np.array([0.7, 0.0, 0.0]))
    sol = solve(chain, p, solver='cga', respect_limits=False)
    _assert_reaches(chain, sol, p, 1e-7)
    free = [i for i, f in enumerate(sol.flags) if 'joint1_free' in f]
    assert free and all(
        abs(math.remainder(sol.q[i][0] + sol.q[i][2] - 0.7, 2 * np.pi)) < 1e-6 for i in free
    )


def test_target_on_axis_1_gives_a_free_joint_1():
    """C_B of zero radius: the target point must lie on C_A(θ2); θ1 = 0 represents every θ1."""
    base, _ = random_3r_chain(RNG, '3r_generic', scale=1.0)
    q = RNG.uniform(-np.pi, np.pi, 3)
    q[0] = 0.0
    x = base.fk_position(q)  # joint 1 does not move x once axis 1 passes through it
    w1 = base.axes[0]
    points = base.points.copy()
    points[0] = x - 0.4 * w1
    chain = Chain(base.axes, points, base.home)
    x = chain.fk_position(q)
    sol = solve(chain, x, solver='cga', respect_limits=False)
    _assert_reaches(chain, sol, x, 1e-8)
    assert all('joint1_free' in f for f in sol.flags)
    assert contains_config(sol.q, q, 1e-6)


def test_tool_on_axis_3_is_unsupported():
    base = custom_3r()
    home = translation(base.points[2] + 0.3 * base.axes[2])
    with pytest.raises(UnsupportedChain, match='axis 3'):
        solve(Chain(base.axes, base.points, home), np.array([1.0, 0.5, 1.0]), solver='cga')


def test_coinciding_axes_are_unsupported():
    axes = np.array([[0.0, 0.0, 1.0], [0.0, 0.0, 1.0], [1.0, 0.0, 0.0]])
    points = np.array([[0.0, 0.0, 0.0], [0.0, 0.0, 0.5], [0.0, 0.0, 1.0]])
    chain = Chain(axes, points, translation([0.5, 0.2, 1.3]))
    with pytest.raises(UnsupportedChain, match='axes 1 and 2 coincide'):
        solve(chain, np.array([1.0, 0.5, 1.0]), solver='cga')


def test_unreachable_target_gives_zero_branches_and_the_reason():
    chain = custom_3r()
    for p in ([9.0, 0.0, 0.0], [0.2, 0.0, 9.0]):
        one = solve(chain, np.array(p), solver='cga')
        bat = solve_batch(chain, np.array([p]), solver='cga')
        assert one.count == 0 == bat.count[0]
        assert 'never meets' in one.reason and one.reason == bat.reasons[0]
