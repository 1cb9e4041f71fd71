"""
The general 6R solver (Raghavan–Roth / Manocha–Canny elimination): every branch of random arms.

Random D–H arms with no special structure and with the structures the elimination must survive
(axes 1 and 2 meeting or parallel, a spherical wrist, the UR and PUMA arms); the generating
configuration among the branches, every branch checked by FK, ``solve`` equal to
``solve_batch``, completeness against a multi-start numerical search, and each degenerate case
of the elimination on its own.
"""

from ik_core import Chain, load_urdf, solve, solve_batch
from ik_core.errors import UnsupportedChain
from ik_core.refine import jacobian_and_pose
from ik_core.solvers import choose_solver, SOLVERS
from ik_core.solvers.general import (
    CANDIDATE_ROWS,
    DELTAS,
    general_candidates,
    general_constants,
    reason_text,
)
import numpy as np
import pytest
from scipy.optimize import brentq, least_squares

from .kinematics_data import contains_config, URDF_DIR, wrapped_close


def random_arm(rng, kind='generic', scale=1.0):
    """Return a random standard-D–H 6R arm of ``kind`` (its special structure), lengths × scale."""
    a = scale * rng.uniform(0.1, 1.0, 6) * rng.choice([-1, 1], 6)
    alpha = rng.uniform(0.2, np.pi - 0.2, 6) * rng.choice([-1, 1], 6)
    d = scale * rng.uniform(-1.0, 1.0, 6)
    if kind == 'intersecting_12':
        a[0] = 0.0
    elif kind == 'parallel_23':
        alpha[1] = 0.0
    elif kind == 'intersecting_45':
        a[3] = 0.0
    elif kind == 'spherical_wrist':
        a[3] = a[4] = d[4] = 0.0
    return Chain.from_dh(a=a, alpha=alpha, d=d, theta_offset=rng.uniform(-np.pi, np.pi, 6))


def check_branches(chain, sol, q, tol=1e-6):
    assert sol.count >= 1, sol.reason
    assert contains_config(sol.q, q, tol), (sol.q, q)
    assert np.all(sol.residual <= 1e-9 * chain.scale), sol.residual
    T = chain.fk(sol.q)
    assert np.allclose(T, chain.fk(q)[None], atol=1e-9 * chain.scale)


@pytest.mark.parametrize(
    'kind', ['generic', 'intersecting_12', 'parallel_23', 'intersecting_45', 'spherical_wrist']
)
def test_random_arms_generating_configuration_found(kind):
    rng = np.random.default_rng(
        {
            'generic': 1,
            'intersecting_12': 2,
            'parallel_23': 3,
            'intersecting_45': 4,
            'spherical_wrist': 5,
        }[kind]
    )
    for _ in range(8):
        scale = 10 ** rng.uniform(-1, 1)
        chain = random_arm(rng, kind, scale)
        for q in rng.uniform(-np.pi, np.pi, (5, 6)):
            sol = solve(chain, chain.fk(q), solver='general', respect_limits=False)
            check_branches(chain, sol, q)
            assert sol.count % 2 == 0 or any('double_root' in f for f in sol.flags), sol.count


def test_auto_uses_general_after_the_structured_families():
    rng = np.random.default_rng(7)
    for kind in ('generic', 'intersecting_12', 'parallel_23', 'intersecting_45'):
        chain = random_arm(rng, kind)
        choice = choose_solver(chain)
        assert choice.name == 'general' and not choice.refine, choice.why
        assert 'auto: general supports this chain' in choice.why and 'paden_kahan:' in choice.why
        q = rng.uniform(-np.pi, np.pi, 6)
        check_branches(chain, solve(chain, chain.fk(q), respect_limits=False), q)
    # a structured arm keeps its family's solver
    assert choose_solver(load_urdf(str(URDF_DIR / 'ur5e.urdf'))).name == 'paden_kahan'


def test_solve_equals_solve_batch_branch_for_branch():
    rng = np.random.default_rng(11)
    for _ in range(4):
        chain = random_arm(rng)
        Q = rng.uniform(-np.pi, np.pi, (40, 6))  # above the batch's parallel threshold
        targets = chain.fk(Q)
        bat = solve_batch(chain, targets, solver='general', respect_limits=False)
        for i in range(0, 40, 5):
            one = solve(chain, targets[i], solver='general', respect_limits=False)
            assert one.count == bat.count[i]
            assert np.allclose(one.q, bat[i].q, atol=1e-12)
            assert one.flags == bat[i].flags and one.reason == bat[i].reason
            assert contains_config(one.q, Q[i])


def _multistart_solutions(chain, target, starts, rng):
    """Every distinct configuration scipy's least squares reaches from ``starts`` random starts."""

    def err(q):
        T = chain.fk(q)
        return np.concatenate([T[:3, 3] - target[:3, 3], (T[:3, :3] - target[:3, :3]).ravel()])

    found = []
    for q0 in rng.uniform(-np.pi, np.pi, (starts, 6)):
        r = least_squares(err, q0, xtol=1e-15, ftol=1e-15, gtol=1e-15)
        new = not any(wrapped_close(f, r.x, 1e-6) for f in found)
        if np.max(np.abs(err(r.x))) < 1e-10 and new:
            found.append(r.x)
    return found


def test_complete_against_a_multistart_numerical_search():
    """Every solution a 60-start least-squares search finds is among the elimination's branches."""
    rng = np.random.default_rng(21)
    searched = 0
    for arm in range(10):
        chain = random_arm(rng, ('generic', 'intersecting_12', 'parallel_23')[arm % 3])
        q = rng.uniform(-np.pi, np.pi, 6)
        target = chain.fk(q)
        sol = solve(chain, target, solver='general', respect_limits=False)
        for x in _multistart_solutions(chain, target, 60, rng):
            searched += 1
            assert contains_config(sol.q, x, 1e-5), (arm, x, sol.q)
    assert searched >= 30  # the search found something to compare on most arms


@pytest.mark.parametrize('urdf', ['ur5e', 'puma560', 'dq_6r'])
def test_structured_arms_same_branches_as_their_family(urdf):
    """A UR, PUMA or spherical-wrist arm degenerates in most arrangements: the probes find one."""
    chain = load_urdf(str(URDF_DIR / f'{urdf}.urdf'))
    assert SOLVERS['general'].arrangement(chain) is not None
    rng = np.random.default_rng(31)
    for q in rng.uniform(-np.pi, np.pi, (6, 6)):
        target = chain.fk(q)
        ours = solve(chain, target, solver='general', respect_limits=False)
        ref = solve(chain, target, respect_limits=False)
        check_branches(chain, ours, q)
        assert ours.count == ref.count
        assert all(contains_config(ours.q, b, 1e-6) for b in ref.q)


def test_degenerate_theta3_shared_by_two_branches_by_the_fallback():
    """
    dq_6r opens its loop after joint 5: θ3 of the sequence is joint 2, shared by wrist flips.

    Each such θ3 is a double eigenvalue whose null space is two-dimensional (or split into a
    near-real pair): both branches come from the six equations at that θ3, flagged double_root.
    """
    chain = load_urdf(str(URDF_DIR / 'dq_6r.urdf'))
    assert SOLVERS['general'].arrangement(chain) == 5
    q = np.array([0.3, -0.7, 1.1, 0.4, -0.9, 2.0])
    sol = solve(chain, chain.fk(q), solver='general', respect_limits=False)
    check_branches(chain, sol, q)
    assert sol.count == 8 and all('double_root' in f for f in sol.flags)


def _kernel(chain, consts, target):
    out_q = np.empty((CANDIDATE_ROWS, 6))
    out_flags = np.empty(CANDIDATE_ROWS, dtype=np.int64)
    consts = consts.view()
    consts.setflags(write=False)  # as the pipeline passes them: the cached compiled copy
    reason = general_candidates(consts, target, out_q, out_flags)
    return reason, out_q[~np.isnan(out_q[:, 0])]


def test_degenerate_singular_leading_matrix_switches_the_variable():
    """A branch at θ3 = δ + π makes M2 singular (x3 = ∞ a root): the next δ is used."""
    rng = np.random.default_rng(41)
    chain = random_arm(rng)
    shift = SOLVERS['general'].arrangement(chain)
    q = rng.uniform(-np.pi, np.pi, 6)
    q[(shift + 2) % 6] = DELTAS[0] + np.pi  # the sequence's θ3
    target = chain.fk(q)
    only_first = general_constants(chain, shift).copy()
    only_first[49:52] = DELTAS[0]
    (code, ratio, _), _ = _kernel(chain, only_first, target)
    assert code == 3 and ratio < 1e-13, (code, ratio)
    assert 'singular at every θ3 tried' in reason_text(code, ratio, 0.0)
    (code, _, _), cands = _kernel(chain, general_constants(chain, shift), target)
    assert code == 0 and contains_config(cands, q)
    check_branches(chain, solve(chain, target, solver='general', respect_limits=False), q)


def test_degenerate_near_double_root_at_a_singular_configuration():
    """A configuration where the Jacobian is singular is a double root: still found."""
    rng = np.random.default_rng(51)
    chain = random_arm(rng)
    grid = np.linspace(-np.pi, np.pi, 73)

    def det(q, j, t):
        x = q.copy()
        x[j] = t
        return np.linalg.det(jacobian_and_pose(chain, x[None])[0][0])

    for q, j in ((rng.uniform(-np.pi, np.pi, 6), j) for _ in range(20) for j in range(1, 6)):
        vals = [det(q, j, t) for t in grid]
        k = next((i for i in range(72) if vals[i] * vals[i + 1] < 0), None)
        if k is not None:
            q[j] = brentq(lambda t: det(q, j, t), grid[k], grid[k + 1], xtol=1e-15)
            break
    assert abs(det(q, 0, q[0])) < 1e-9
    sol = solve(chain, chain.fk(q), solver='general', respect_limits=False)
    assert sol.count >= 1 and np.all(sol.residual <= 1e-9 * chain.scale)
    assert contains_config(sol.q, q, 1e-5), (sol.q, q)


def test_unreachable_pose_has_no_branch_and_a_reason():
    rng = np.random.default_rng(61)
    chain = random_arm(rng)
    target = np.eye(4)
    target[:3, 3] = [50.0, 0.0, 0.0]  # far outside the reach, inside FAR_FACTOR
    sol = solve(chain, target, solver='general')
    assert sol.count == 0 and sol.reason


def test_unsupported_chains_are_refused_with_the_reason():
    with pytest.raises(UnsupportedChain, match='6-joint chains'):
        three = Chain.from_dh(a=[1, 1, 1], alpha=[0.5, 0.5, 0.5], d=[0, 0, 0])
        solve(three, np.zeros(3), solver='general')
    planar = Chain.from_dh(a=[1.0, 0.8, 0.6, 0.5, 0.4, 0.3], alpha=[0.0] * 6, d=[0.1] * 6)
    with pytest.raises(UnsupportedChain, match='degenerate in every arrangement'):
        solve(planar, planar.fk(np.full(6, 0.2)), solver='general')


def test_degenerate_arrangement_with_det_m_identically_zero_is_not_used():
    """
    A spherical wrist opened at joint 1 makes M(x3) singular for every x3.

    Refused, another shift used.

    The kernel names it (reason 3, not a silent empty answer); the probes skip that arrangement.
    """
    rng = np.random.default_rng(71)
    chain = random_arm(rng, 'spherical_wrist')
    target = chain.fk(rng.uniform(-np.pi, np.pi, 6))
    (code, ratio, _), cands = _kernel(chain, general_constants(chain, 0), target)
    assert code == 3 and len(cands) == 0
    shift = SOLVERS['general'].arrangement(chain)
    assert shift not in (None, 0)
    (code, _, _), cands = _kernel(chain, general_constants(chain, shift), target)
    assert code == 0 and len(cands) >= 2
