"""7-joint arms with a held joint (fixed_joints) and their self-motion."""

from ik_core import Chain, choose_solver, self_motion, solve, solve_batch, UnsupportedChain
from ik_core.geometry import homogeneous, rodrigues
from ik_core.model.held import held_chain
import numpy as np
import pytest

from .kinematics_data import contains_config, iiwa14_dh, panda_dh

RNG = np.random.default_rng(716)


def _unit(rng):
    v = rng.normal(size=3)
    return v / np.linalg.norm(v)


def random_7r(rng, kind):
    """
    Return a random 7R arm.

    ``'wrist'`` axes 1, 2 meet and 5, 6, 7 meet (an iiwa-like arm, held joint 3 or 4);.

    ``'shoulder'`` axes 1, 2, 3 meet (a Panda-like arm, held joint 7, solved reversed).
    """
    axes = [_unit(rng) for _ in range(7)]
    points = [rng.normal(size=3) for _ in range(7)]
    if kind == 'wrist':
        points[1] = points[0] + rng.normal() * axes[0]
        points[5] = points[6] = points[4] + rng.normal() * axes[4]
    else:
        points[1] = points[2] = points[0] + rng.normal() * axes[0]
    home = homogeneous(rodrigues(_unit(rng), rng.uniform(-np.pi, np.pi)), rng.normal(size=3))
    return Chain(axes, points, home)


def check_held(chain, q, held, respect_limits=False, tol=1e-9):
    """
    Return the generating q is found with joint ``held`` at q[held]; full vectors, FK-checked.

    Solve == solve_batch.
    """
    T = chain.fk(q)
    name = chain.joint_names[held]
    sol = solve(chain, T, fixed_joints={name: q[held]}, respect_limits=respect_limits)
    assert sol.count >= 1, sol.reason
    assert sol.q.shape[1] == 7 and np.all(sol.q[:, held] == q[held])
    assert contains_config(sol.q, q, 1e-6)
    assert np.abs(chain.fk(sol.q) - T).max() < tol
    assert sol.joint_names == chain.joint_names
    bat = solve_batch(chain, T[None], fixed_joints={held: q[held]}, respect_limits=respect_limits)
    assert bat.q.shape[2] == 7 and bat.count[0] == sol.count
    assert np.allclose(bat.q[0, : sol.count], sol.q, atol=1e-12) and bat.flags[0] == sol.flags
    return sol


@pytest.mark.parametrize('held', [2, 3])
def test_random_7r_with_a_spherical_wrist_and_a_held_elbow_joint(held):
    for _ in range(15):
        chain = random_7r(RNG, 'wrist')
        assert not choose_solver(held_chain(chain, {held: 0.3})).reversed
        for q in RNG.uniform(-np.pi, np.pi, (3, 7)):
            check_held(chain, q, held)


def test_random_7r_with_a_spherical_shoulder_and_joint_7_held_is_solved_reversed():
    for _ in range(15):
        chain = random_7r(RNG, 'shoulder')
        choice = choose_solver(held_chain(chain, {6: -0.8}))
        # from the tool the held chain is a spherical wrist; where its other three axes are near
        # (not at) a structured pair, auto runs the general elimination on it instead
        assert choice.reversed or choice.name == 'general', choice.why
        for q in RNG.uniform(-np.pi, np.pi, (3, 7)):
            check_held(chain, q, 6)


def test_panda_with_joint_7_held_and_iiwa_with_joint_3_held_within_their_limits():
    for chain, held in ((panda_dh(), 6), (iiwa14_dh(), 2)):
        limits = np.array(
            [
                [-2.8, 2.8],
                [-1.7, 1.7],
                [-2.8, 2.8],
                [-3.0, -0.1],
                [-2.8, 2.8],
                [0.0, 3.7],
                [-2.8, 2.8],
            ]
        )
        chain = Chain(chain.axes, chain.points, chain.home, limits=limits)
        for _ in range(20):
            q = RNG.uniform(limits[:, 0], limits[:, 1])
            sol = check_held(chain, q, held, respect_limits=True)
            assert np.all(sol.q >= limits[:, 0] - 1e-9) and np.all(sol.q <= limits[:, 1] + 1e-9)


def test_a_batch_with_one_held_value_for_every_target():
    chain = random_7r(RNG, 'wrist')
    qs = RNG.uniform(-np.pi, np.pi, (30, 7))
    qs[:, 3] = 0.7
    bat = solve_batch(chain, chain.fk(qs), fixed_joints={'joint4': 0.7}, respect_limits=False)
    for i, q in enumerate(qs):
        k = bat.count[i]
        assert contains_config(bat.q[i, :k], q) and np.all(np.isnan(bat.q[i, k:]))
        one = solve(chain, chain.fk(q), fixed_joints={3: 0.7}, respect_limits=False)
        assert np.allclose(one.q, bat.q[i, :k], atol=1e-12)


def test_flags_of_the_remaining_chain_are_in_the_arm_joint_numbers():
    # iiwa, joint 3 held: the 6R is joints 1, 2, 4, 5, 6, 7; with q6 = 0 axes 5 and 7 align (a
    # singular
    # wrist) and the 6R's joint4_free is the arm's joint5_free
    chain = iiwa14_dh()
    q = np.array([0.3, 0.6, 0.2, -1.1, 0.4, 0.0, 0.5])
    sol = solve(chain, chain.fk(q), fixed_joints={'joint3': 0.2}, respect_limits=False)
    singular = [f for f in sol.flags if 'wrist_singular' in f]
    assert singular and all(f == {'wrist_singular', 'joint5_free'} for f in singular)
    assert not any('joint4_free' in f for f in sol.flags)
    bat = solve_batch(chain, chain.fk(q)[None], fixed_joints={'joint3': 0.2}, respect_limits=False)
    assert bat.flags[0] == sol.flags


def test_a_7_joint_arm_without_fixed_joints_names_the_joints_to_hold():
    # 1-3 by general
    every = "'joint1', 'joint2', 'joint3', 'joint4', 'joint5', 'joint6', 'joint7'"
    with pytest.raises(UnsupportedChain, match=f'joints that leave a solvable 6R: {every}'):
        solve(panda_dh(), panda_dh().fk(np.zeros(7)))
    with pytest.raises(UnsupportedChain, match='fixed_joints'):
        solve_batch(iiwa14_dh(), iiwa14_dh().fk(np.zeros((2, 7))))


def test_a_hold_that_leaves_no_solvable_6r_says_why_and_what_to_hold_instead():
    chain = panda_dh()  # without general (auto takes it), holding joint 1 or 2 leaves no family
    with pytest.raises(
        UnsupportedChain,
        match=r'with joint1 = 0.2 rad held, the 6 joints that remain: .*'
        r"joints that may be held instead: 'joint4', 'joint5', 'joint6', 'joint7'",
    ):
        solve(chain, chain.fk(np.full(7, 0.2)), solver='paden_kahan', fixed_joints={'joint1': 0.2})
    with pytest.raises(UnsupportedChain, match="holding 'joint2'"):
        self_motion(chain, chain.fk(np.full(7, 0.2)), 'joint2', solver='paden_kahan')


@pytest.mark.parametrize(
    'bad, match',
    [
        ({'elbow': 0.1}, "no joint named 'elbow'"),
        ({7: 0.1}, 'outside 0'),
        ({'joint3': float('nan')}, 'must be finite'),
        ({'joint3': 'x'}, 'must be a number'),
        ({'joint3': 0.1, 2: 0.2}, 'given twice'),
        ({1.5: 0.1}, 'a joint name or a 0-based index'),
        ([('joint3', 0.1)], 'must be a mapping'),
    ],
)
def test_bad_fixed_joints_are_value_errors(bad, match):
    chain = iiwa14_dh()
    with pytest.raises(ValueError, match=match):
        solve(chain, chain.fk(np.zeros(7)), fixed_joints=bad)


def test_a_held_value_outside_its_limits_is_refused_when_limits_apply():
    limits = np.tile([-1.0, 1.0], (7, 1))
    chain = Chain(iiwa14_dh().axes, iiwa14_dh().points, iiwa14_dh().home, limits=limits)
    with pytest.raises(ValueError, match=r"'joint3' = 1.5 rad is outside its limits"):
        solve(chain, chain.fk(np.zeros(7)), fixed_joints={'joint3': 1.5})
    assert (
        solve(
            chain, chain.fk(np.zeros(7)), fixed_joints={'joint3': 1.5}, respect_limits=False
        ).q.shape[1]
        == 7
    )


def test_self_motion_sweeps_the_range_continuously_and_finds_the_generating_configuration():
    for kind, joint in (('wrist', 2), ('shoulder', 6)):
        chain = random_7r(RNG, kind)
        limits = np.tile([-np.inf, np.inf], (7, 1))
        limits[joint] = [-2.0, 2.0]
        chain = Chain(chain.axes, chain.points, chain.home, limits=limits)
        motion = self_motion(
            chain, chain.fk(np.zeros(7)), joint, samples=101, respect_limits=False
        )
        assert np.allclose(motion.values, np.linspace(-2.0, 2.0, 101))
        q = RNG.uniform(-np.pi, np.pi, 7)
        q[joint] = motion.values[37]
        T = chain.fk(q)
        motion = self_motion(chain, T, chain.joint_names[joint], samples=101, respect_limits=False)
        assert motion.joint == joint and motion.count[37] >= 1
        assert contains_config(motion.q[37][np.isfinite(motion.q[37, :, 0])], q)
        for s in range(101):
            on = np.isfinite(motion.q[s, :, 0])
            assert on.sum() == motion.count[s]
            if on.any():
                assert np.all(motion.q[s, on, joint] == motion.values[s])
                assert np.abs(chain.fk(motion.q[s, on]) - T).max() < 1e-9
        for t in range(motion.tracks):
            for a, b in motion.track_spans(t):
                steps = np.abs(np.angle(np.exp(1j * np.diff(motion.q[a:b + 1, t], axis=0))))
                assert steps.size == 0 or steps.max() <= np.radians(20.0)
        assert [s for g in motion.gaps for s in range(g[0], g[1] + 1)] == np.flatnonzero(
            motion.count == 0
        ).tolist()


def test_self_motion_of_the_panda_has_gaps_where_its_limits_leave_no_branch():
    chain = Chain(
        panda_dh().axes,
        panda_dh().points,
        panda_dh().home,
        limits=[
            (-2.8973, 2.8973),
            (-1.7628, 1.7628),
            (-2.8973, 2.8973),
            (-3.0718, -0.0698),
            (-2.8973, 2.8973),
            (-0.0175, 3.7525),
            (-2.8973, 2.8973),
        ],
    )
    q = np.array([0.3, -0.5, 0.2, -2.0, 0.4, 1.8, 0.6])
    motion = self_motion(chain, chain.fk(q), 'joint7', samples=181)
    assert motion.solver == 'paden_kahan' and motion.gaps and motion.count.max() >= 1
    assert all(motion.reasons[s] for s in np.flatnonzero(motion.count == 0))
    assert motion.values[0] == -2.8973 and motion.values[-1] == 2.8973
    with pytest.raises(ValueError, match='samples'):
        self_motion(chain, chain.fk(q), 'joint7', samples=1)


def test_a_checked_hold_is_kept_and_a_refused_one_is_refused_every_time():
    """A stream at one held value checks the hold once; the cache never turns an error into one."""
    from ik_core.held_joints import hold
    from ik_core.options import solve_options

    on, off = solve_options(), solve_options(respect_limits=False)
    limits = np.tile([-1.0, 1.0], (7, 1))
    chain = Chain(iiwa14_dh().axes, iiwa14_dh().points, iiwa14_dh().home, limits=limits)
    first = hold(chain, {'joint3': 0.5}, on)
    assert hold(chain, {'joint3': 0.5}, on) is first
    assert hold(chain, {2: 0.5}, on)[0] == first[0] == {2: 0.5}
    for _ in range(2):
        with pytest.raises(ValueError, match='outside its limits'):
            hold(chain, {'joint3': 1.5}, on)
    assert hold(chain, {'joint3': 1.5}, off)[0] == {2: 1.5}
    for _ in range(2):
        with pytest.raises(ValueError, match='must be finite'):
            hold(chain, {'joint3': float('nan')}, on)


def test_full_vectors_put_every_held_value_between_the_free_joints():
    from ik_core.branches import Solution
    from ik_core.held_joints import full_solution

    chain = iiwa14_dh()
    free_q = np.arange(10.0).reshape(2, 5)
    sol = Solution(free_q, np.zeros(2), np.zeros(2, dtype=np.int64), '', 'x')
    out = full_solution(chain, {1: -0.2, 4: 0.3}, sol)
    assert out.q.tolist() == [
        [0.0, -0.2, 1.0, 2.0, 0.3, 3.0, 4.0],
        [5.0, -0.2, 6.0, 7.0, 0.3, 8.0, 9.0],
    ]
    assert out.joint_names == chain.joint_names


@pytest.mark.parametrize('joint', [0, 6])
def test_the_first_or_last_joint_held_at_a_new_value_each_call_needs_no_new_chain(joint):
    chain = panda_dh()
    name = chain.joint_names[joint]
    rng = np.random.default_rng(40 + joint)
    lo, hi = np.clip(chain.limits[:, 0], -np.pi, np.pi), np.clip(chain.limits[:, 1], -np.pi, np.pi)
    q = rng.uniform(lo, hi, (25, 7))
    T = chain.fk(q)
    for i in range(len(q)):
        sol = solve(chain, T[i], fixed_joints={name: q[i, joint]})
        assert sol.count and np.all(sol.residual < 1e-9), (i, sol.reason)
        assert np.allclose(sol.q[:, joint], q[i, joint])
        assert contains_config(sol.q, q[i]), i
        assert np.allclose(chain.fk(sol.q), T[i], atol=1e-9)
    # one remaining chain and one plan served every value
    assert len(chain.cache.held) <= 1 and len(chain.cache.end_holds) == 1
    bat = solve_batch(chain, T, fixed_joints={name: 0.25})
    for i in range(len(q)):
        one = solve(chain, T[i], fixed_joints={name: 0.25})
        k = int(bat.count[i])
        assert k == one.count and np.allclose(bat.q[i, :k], one.q)
        assert bat.reasons[i] == one.reason


def test_a_bad_target_with_an_end_joint_held_is_refused_naming_its_own_values():
    chain = panda_dh()
    T = chain.fk(np.zeros(7))
    T[0, 3] = np.nan
    with pytest.raises(ValueError, match='NaN'):
        solve(chain, T, fixed_joints={chain.joint_names[6]: 0.1})
    bat = solve_batch(chain, np.stack([T, chain.fk(np.zeros(7))]), fixed_joints={6: 0.0})
    assert bat.count[0] == 0 and 'nan' in bat.reasons[0] and bat.count[1] > 0


@pytest.mark.parametrize('joint', [0, 6, 2])
def test_solve_batch_takes_a_held_value_per_target(joint):
    """Joints 1 and 7 move each pose by its own value; joint 3 is solved in groups of values."""
    chain = panda_dh()
    qs = RNG.uniform(-2.5, 2.5, (12, 7))
    qs[4, joint] = qs[3, joint]  # two targets share a value
    poses = np.stack([chain.fk(q) for q in qs])
    name = chain.joint_names[joint]
    batch = solve_batch(chain, poses, respect_limits=False, fixed_joints={name: qs[:, joint]})
    for k, q in enumerate(qs):
        one = solve(chain, poses[k], respect_limits=False, fixed_joints={name: q[joint]})
        assert contains_config(batch[k].q, q, 1e-6)
        assert batch[k].count == one.count and np.all(batch[k].q[:, joint] == q[joint])
        assert np.allclose(np.sort(batch[k].q, axis=0), np.sort(one.q, axis=0), atol=1e-9)


def test_held_values_per_target_are_checked_and_a_value_outside_the_limits_refuses_its_row():
    chain = Chain(
        panda_dh().axes, panda_dh().points, panda_dh().home, limits=np.tile([-2.8, 2.8], (7, 1))
    )
    qs = RNG.uniform(-2.0, 2.0, (4, 7))
    poses = np.stack([chain.fk(q) for q in qs])
    values = qs[:, 6].copy()
    with pytest.raises(ValueError, match='one number or one per target'):
        solve_batch(chain, poses, fixed_joints={'joint7': values[:3]})
    with pytest.raises(ValueError, match='finite'):
        solve_batch(chain, poses, fixed_joints={'joint7': np.array([0.1, np.nan, 0.2, 0.3])})
    values[2] = 3.5
    batch = solve_batch(chain, poses, fixed_joints={'joint7': values})
    assert batch.count[2] == 0 and 'outside its limits' in batch.reasons[2]
    for k in (0, 1, 3):
        assert contains_config(batch[k].q, qs[k], 1e-6)
    with pytest.raises(ValueError, match='outside its limits'):
        solve_batch(chain, poses, fixed_joints={'joint7': values}, strict=True)
