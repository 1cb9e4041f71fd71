"""
Arms with fewer than six joints: 2R and 3R planar, the 4- and 5-joint yaw-pitch arms.

Random chains of each family: the generating configuration is among the branches, every branch
reproduces the controlled components by FK, ``solve`` equals ``solve_batch``; each degenerate
case with its flag; the targets (ArmTarget, poses, points) and ``partial_pose``.
"""

from ik_core import ArmTarget, Chain, load_urdf, solve, solve_batch, UnsupportedChain
from ik_core.geometry import homogeneous, rodrigues
from ik_core.model.families import (
    classify_chain,
    PLANAR_2R,
    PLANAR_3R,
    UNSUPPORTED,
    YAW_PITCH_4,
    YAW_PITCH_5,
)
from ik_core.solvers import choose_solver
import numpy as np
import pytest

from .kinematics_data import contains_config, URDF_DIR

RNG = np.random.default_rng(20)


def _unit(v):
    return v / np.linalg.norm(v)


def _perpendicular(v):
    w = RNG.normal(size=3)
    return _unit(w - v * (v @ w))


def _rot(k, t):
    K = np.array([[0.0, -k[2], k[1]], [k[2], 0.0, -k[0]], [-k[1], k[0], 0.0]])
    return np.eye(3) + np.sin(t) * K + (1 - np.cos(t)) * K @ K


def _home():
    T = np.eye(4)
    T[:3, :3] = _rot(_unit(RNG.normal(size=3)), RNG.uniform(0, 3))
    T[:3, 3] = RNG.normal(size=3)
    return T


def random_chain(n):
    """
    Return a random chain of the family with n joints.

    Axes flipped at random, arbitrary offsets.
    """
    flip = lambda: RNG.choice([-1.0, 1.0])  # noqa: E731
    if n in (2, 3):
        k = _unit(RNG.normal(size=3))
        axes = [k] + [k * flip() for _ in range(n - 1)]
    else:
        k1 = _unit(RNG.normal(size=3))
        k = _perpendicular(k1)
        axes = [k1, k, k * flip(), k * flip()] + ([_perpendicular(k)] if n == 5 else [])
    return Chain(np.array(axes), RNG.normal(size=(n, 3)) * 0.5, _home())


FAMILY = {2: PLANAR_2R, 3: PLANAR_3R, 4: YAW_PITCH_4, 5: YAW_PITCH_5}


def _target(chain, q):
    T = chain.fk(q)
    return T[:3, 3] if chain.n == 2 else T


def _attitude(chain, T):
    """
    Return the controlled components.

    The point and Rᵀ k1 (2R: the point; 3R: the whole pose).
    """
    if chain.n == 2:
        return T[:3, 3]
    if chain.n == 3:
        return T[:3, :].ravel()
    return np.concatenate([T[:3, 3], T[:3, :3].T @ chain.axes[0]])


@pytest.mark.parametrize('n', [2, 3, 4, 5])
def test_random_chains_every_branch_reaches_the_target_and_the_generating_q_is_found(n):
    for _ in range(25):
        chain = random_chain(n)
        assert classify_chain(chain).name == FAMILY[n]
        assert choose_solver(chain).name == 'paden_kahan'
        q = RNG.uniform(-np.pi, np.pi, n)
        T = chain.fk(q)
        sol = solve(chain, _target(chain, q), respect_limits=False)
        assert contains_config(sol.q, q), (n, sol.q, q, sol.reason)
        assert sol.count <= {2: 2, 3: 2, 4: 4, 5: 8}[n]
        for b in sol.q:
            assert np.allclose(_attitude(chain, chain.fk(b)), _attitude(chain, T), atol=1e-8)
        # the given pose is the arm's own: the generating branch is not off it (the others may
        # face another yaw, or, with 4 joints, roll by pi)
        mine = [i for i, b in enumerate(sol.q) if contains_config(b[None], q)]
        assert np.max(sol.offset[mine]) < 1e-8


@pytest.mark.parametrize('n', [2, 3, 4, 5])
def test_solve_equals_solve_batch_branch_for_branch(n):
    chain = random_chain(n)
    qs = RNG.uniform(-np.pi, np.pi, (30, n))
    targets = chain.fk(qs)
    targets = targets[:, :3, 3] if n == 2 else targets
    far = targets[:3].copy()
    if n == 2:
        far *= 10
    else:
        far[:, :3, 3] *= 10
    targets = np.concatenate([targets, far])  # some unreachable too
    bat = solve_batch(chain, targets, respect_limits=False)
    for i in range(len(targets)):
        one = solve(chain, targets[i], respect_limits=False)
        assert one.count == bat.count[i] and one.reason == bat.reasons[i]
        # the same kernels; the targets' conversion (numpy, one row or N) may round differently
        assert np.allclose(one.q, bat.q[i, : one.count], rtol=0, atol=1e-12)
        assert [set(f) for f in one.flags] == [set(f) for f in bat[i].flags]
        assert np.allclose(one.offset, bat.offset[i, : one.count], rtol=0, atol=1e-12)


def test_two_links_stretched_and_folded_are_one_branch_flagged_double_root():
    chain = Chain.from_dh(a=[0.4, 0.3], alpha=[0, 0], d=[0, 0])
    for x in (0.7, 0.1):
        sol = solve(chain, np.array([x, 0.0, 0.0]))
        assert sol.count == 1 and 'double_root' in sol.flags[0]
    assert solve(chain, np.array([0.71, 0.0, 0.0])).count == 0


def test_equal_links_target_on_axis_1_leaves_joint1_free():
    chain = Chain.from_dh(a=[0.4, 0.4], alpha=[0, 0], d=[0, 0])
    sol = solve(chain, np.array([0.0, 0.0, 0.0]))
    assert sol.count >= 1 and all('joint1_free' in f for f in sol.flags)
    assert np.allclose(sol.q[:, 0], 0.0)  # the representative


def test_unreachable_planar_point_says_so():
    chain = Chain.from_dh(a=[0.4, 0.3], alpha=[0, 0], d=[0, 0])
    sol = solve(chain, np.array([0.9, 0.0, 0.0]))
    assert sol.count == 0 and 'annulus' in sol.reason


def test_planar_point_off_the_plane_is_projected_and_its_offset_reported():
    chain = Chain.from_dh(a=[0.4, 0.3], alpha=[0, 0], d=[0, 0])
    sol = solve(chain, np.array([0.5, 0.2, 0.05]))
    assert sol.count == 2 and np.allclose(sol.offset[:, 0], 0.05)
    assert np.allclose(chain.fk(sol.q)[:, :3, 3], [0.5, 0.2, 0.0])
    refused = solve(chain, np.array([0.5, 0.2, 0.05]), partial_pose='reject')
    assert refused.count == 0 and 'reject' in refused.reason and '0.05 m' in refused.reason


PX100 = URDF_DIR / 'px100.urdf'
SO101 = URDF_DIR / 'so101.urdf'


def test_target_on_the_base_axis_leaves_joint1_free():
    chain = load_urdf(PX100)
    T = chain.fk(np.array([0.0, -1.2, 0.3, 0.2]))
    T[:2, 3] = 0.0  # onto the waist axis, the pitch kept
    sol = solve(chain, T, respect_limits=False)
    assert sol.count >= 1 and all('joint1_free' in f for f in sol.flags)
    assert np.allclose(sol.q[:, 0], 0.0)
    assert np.allclose(chain.fk(sol.q)[:, :3, 3], T[:3, 3], atol=1e-9)


def test_fully_stretched_arm_is_a_double_root():
    chain = load_urdf(PX100)
    # the elbow straight: the upper arm rises at atan2(0.1, 0.035) over the forearm's direction
    q = np.array([0.4, 0.2, -np.arctan2(0.1, 0.035), 0.1])
    sol = solve(chain, chain.fk(q), respect_limits=False)
    stretched = [f for b, f in zip(sol.q, sol.flags) if np.allclose(b, q, atol=1e-6)]
    assert stretched and 'double_root' in stretched[0]


def test_five_joint_tool_pointing_along_the_base_axis_leaves_the_roll_free():
    chain = load_urdf(SO101)
    # the pitch axes are +x, the roll axis +y at home and the base axis -z: a pitch of pi/2 turns
    # the roll axis onto the base axis, where the roll does not change the attitude
    q = np.array([0.3, 0.2, 0.4, np.pi / 2 - 0.6, 0.5])
    assert abs(abs(chain.fk(q)[:3, :3] @ chain.axes[4] @ chain.axes[0]) - 1) < 1e-12
    sol = solve(chain, chain.fk(q), respect_limits=False)
    assert sol.count >= 1 and all('joint5_free' in f for f in sol.flags)
    assert np.allclose(sol.q[:, 4], 0.0)  # the representative
    assert np.allclose(chain.fk(sol.q)[:, :3, 3], chain.fk(q)[:3, 3], atol=1e-9)


@pytest.mark.parametrize('path', [PX100, SO101])
def test_shipped_robots_random_configurations_within_limits(path):
    chain = load_urdf(path)
    found = 0
    for _ in range(40):
        q = RNG.uniform(chain.limits[:, 0], chain.limits[:, 1])
        sol = solve(chain, chain.fk(q))
        found += contains_config(sol.q, q)
        assert np.all(sol.residual < 1e-9)
    assert found == 40


def test_px100_home_pose_reference_numbers():
    """
    The xacro's offsets put the tool at x = 0.035 + 0.1 + 0.063 + 0.023 + 0.027575.

    Its height is z = 0.05085 + 0.04225 + 0.1.
    """
    chain = load_urdf(PX100)
    assert np.allclose(chain.home[:3, 3], [0.248575, 0.0, 0.1931], atol=1e-12)
    sol = solve(chain, ArmTarget(position=(0.248575, 0.0, 0.1931), pitch=0.0))
    assert contains_config(sol.q, np.zeros(4))
    assert sol.count >= 1  # the limits keep q = 0; without them the elbow's other root too:
    wide = solve(
        chain, ArmTarget(position=(0.248575, 0.0, 0.1931), pitch=0.0), respect_limits=False
    )
    # the waist turned by pi would need the wrist 0.362 m behind the shoulder; links 2, 3 reach
    # 0.206
    assert wide.count == 2 and np.allclose(wide.q[:, 0], 0.0)
    # the tool's attitude turned over (pitch pi): the same point only with the waist turned back
    back = solve(
        chain, ArmTarget(position=(0.248575, 0.0, 0.1931), pitch=np.pi), respect_limits=False
    )
    assert back.count == 2 and np.allclose(np.abs(back.q[:, 0]), np.pi)


def test_arm_target_names_the_controlled_components():
    chain = load_urdf(SO101)
    q = np.array([0.3, -0.4, 0.5, 0.6, -0.7])
    T = chain.fk(q)
    pitch = q[1] + q[2] + q[3]  # pitch axes oriented alike (all +x)
    sol = solve(chain, ArmTarget(position=T[:3, 3], pitch=pitch, roll=q[4]), respect_limits=False)
    assert contains_config(sol.q, q) and sol.offset is None
    with pytest.raises(ValueError, match='roll'):
        solve(chain, ArmTarget(position=T[:3, 3], pitch=pitch))
    with pytest.raises(ValueError, match='tool_angle'):
        solve(chain, ArmTarget(position=T[:3, 3], pitch=pitch, roll=0.0, tool_angle=0.1))
    with pytest.raises(UnsupportedChain, match='not a point'):
        solve(chain, T[:3, 3])
    with pytest.raises(ValueError, match='position'):
        solve(chain, ArmTarget(position=(np.nan, 0, 0), pitch=0.0, roll=0.0))


def test_planar_3r_tool_angle():
    chain = Chain.from_dh(a=[0.4, 0.3, 0.2], alpha=[0, 0, 0], d=[0, 0, 0])
    q = np.array([0.3, 0.9, -0.5])
    sol = solve(chain, ArmTarget(position=chain.fk(q)[:3, 3], tool_angle=q.sum()))
    assert contains_config(sol.q, q) and sol.count == 2


def test_partial_pose_closest_reports_the_offset_and_reject_refuses():
    chain = load_urdf(PX100)
    q = np.array([0.5, -0.3, 0.4, 0.2])
    T = chain.fk(q)
    off = T.copy()
    # a yaw the point does not allow
    off[:3, :3] = _rot(np.array([0.0, 0.0, 1.0]), 0.2) @ T[:3, :3]
    closest = solve(chain, off, respect_limits=False)
    assert contains_config(closest.q, q)
    assert np.allclose(closest.offset[:, 0], 0.0, atol=1e-9) and np.all(
        closest.offset[:, 1] > 0.19
    )
    refused = solve(chain, off, respect_limits=False, partial_pose='reject')
    assert refused.count == 0 and "partial_pose is 'reject'" in refused.reason
    assert 'the point and the pitch' in refused.reason
    exact = solve(chain, T, respect_limits=False, partial_pose='reject')
    # only the branches that reproduce the whole pose
    assert contains_config(exact.q, q) and np.all(np.max(exact.offset, axis=1) < 1e-9)
    bat = solve_batch(chain, np.stack([off, T]), respect_limits=False, partial_pose='reject')
    assert bat.count.tolist() == [0, exact.count] and 'reject' in bat.reasons[0]
    assert np.array_equal(bat.q[1, : exact.count], exact.q)
    with pytest.raises(ValueError, match='partial_pose'):
        solve(chain, T, partial_pose='nearest')


def test_batch_bad_rows_keep_their_reasons():
    chain = load_urdf(PX100)
    T = chain.fk(np.zeros(4))
    bad = T.copy()
    bad[0, 0] = 2.0
    out = solve_batch(chain, np.stack([T, bad, np.full((4, 4), np.nan)]))
    assert out.count[0] >= 1 and out.count[1] == 0 and out.count[2] == 0
    assert 'rigid' in out.reasons[1] and 'NaN' in out.reasons[2]


def test_structures_outside_the_families_are_solved_on_the_arm_with_virtual_joints():
    tilted = Chain(
        np.array(
            [
                [0, 0, 1.0],
                _unit(np.array([1.0, 0, 0.3])),
                _unit(np.array([1.0, 0, 0.3])),
                _unit(np.array([1.0, 0, 0.3])),
            ]
        ),
        RNG.normal(size=(4, 3)),
        np.eye(4),
    )
    fam = classify_chain(tilted)
    assert fam.name == UNSUPPORTED and 'not perpendicular' in fam.reason
    choice = choose_solver(tilted)
    assert choice.augmented == 2 and 'not perpendicular' in choice.why
    for q in RNG.uniform(-np.pi, np.pi, (5, 4)):
        sol = solve(tilted, tilted.fk(q), respect_limits=False)
        assert contains_config(sol.q, q) and np.all(sol.residual <= 1e-9)
    turned = tilted.fk(q) @ homogeneous(rodrigues(np.array([0.0, 1.0, 0.0]), 0.3), np.zeros(3))
    sol = solve(tilted, turned, respect_limits=False)  # a pose this arm cannot take
    assert sol.count == 0 and 'unreachable' in sol.reason


def test_prismatic_joint_is_refused_naming_scara(tmp_path):
    f = tmp_path / 'scara.urdf'
    f.write_text(
        '<robot name="scara"><link name="a"/><link name="b"/><link name="c"/>'
        '<joint name="j1" type="revolute"><parent link="a"/><child link="b"/>'
        '<axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>'
        '<joint name="z" type="prismatic"><parent link="b"/><child link="c"/>'
        '<axis xyz="0 0 1"/><limit lower="0" upper="0.1" effort="1" velocity="1"/></joint>'
        '</robot>'
    )
    with pytest.raises(ValueError, match='SCARA'):
        load_urdf(f)


def test_a_pan_tilt_with_skew_axes_is_solved_by_its_family():
    # axes 1 cm apart, and its tool point
    skew = Chain(
        np.array([[0, 0, 1.0], [1.0, 0, 0]]),
        np.array([[0, 0, 0], [0, 0.01, 0.1]]),
        homogeneous(np.eye(3), np.array([0.05, 0.2, 0.15])),
    )
    assert choose_solver(skew).name == 'paden_kahan' and not choose_solver(skew).augmented
    for q in RNG.uniform(-np.pi, np.pi, (5, 2)):
        sol = solve(skew, skew.fk_position(q), respect_limits=False)
        assert contains_config(sol.q, q) and np.all(sol.residual <= 1e-9)
