"""urdf/so101.urdf, urdf/px100.urdf: written by tools/, FK as yourdfpy and the makers' numbers."""


from ik_core import choose_solver, load_urdf, solve, UnsupportedChain
from ik_core.geometry import xyz_fixed_to_matrix
from ik_core.model.families import classify_chain, YAW_PITCH_4, YAW_PITCH_5
import numpy as np
import pytest
import yourdfpy

from .kinematics_data import URDF_DIR
from .test_urdf import yourdfpy_fk
from .tool_scripts import load_tool

RNG = np.random.default_rng(101)


def _generator(name):
    return load_tool(name)


def _published_fk(joints, tool, q):
    """FK from the source's own joint origins (xyz, rpy as published, axis z of each joint)."""
    T = np.eye(4)
    for (xyz, rpy), angle in zip(joints, q):
        J = np.eye(4)
        J[:3, :3], J[:3, 3] = xyz_fixed_to_matrix(*rpy), xyz
        Rz = np.eye(4)
        Rz[:2, :2] = [[np.cos(angle), -np.sin(angle)], [np.sin(angle), np.cos(angle)]]
        T = T @ J @ Rz
    J = np.eye(4)
    J[:3, :3], J[:3, 3] = xyz_fixed_to_matrix(*tool[1]), tool[0]
    return T @ J


@pytest.mark.parametrize(
    'name,path', [('generate_so101_urdf', 'so101.urdf'), ('generate_px100_urdf', 'px100.urdf')]
)
def test_committed_file_is_the_generator_output(name, path):
    assert (URDF_DIR / path).read_text() == _generator(name).urdf_text()


def test_so101_fk_equals_yourdfpy_and_the_published_numbers():
    gen = _generator('generate_so101_urdf')
    chain = load_urdf(URDF_DIR / 'so101.urdf')
    assert chain.joint_names == [
        'shoulder_pan',
        'shoulder_lift',
        'elbow_flex',
        'wrist_flex',
        'wrist_roll',
    ]
    assert (chain.base_link, chain.tip_link) == ('base', 'gripperframe')
    assert np.allclose(chain.limits, [j[5:7] for j in gen.PUBLISHED])
    assert classify_chain(chain).name == YAW_PITCH_5
    robot = yourdfpy.URDF.load(str(URDF_DIR / 'so101.urdf'), load_meshes=False)
    published = [(j[3], j[4]) for j in gen.PUBLISHED]
    for q in RNG.uniform(chain.limits[:, 0], chain.limits[:, 1], (20, 5)):
        T = chain.fk(q)
        assert np.allclose(T, yourdfpy_fk(robot, chain, q), atol=1e-12)
        # the published rpy are pi/2 and pi to 5-6 digits: the arm's 0.45 m reach moves by < 3 um
        P = _published_fk(published, gen.TOOL[3:5], q)
        assert np.allclose(T[:3, 3], P[:3, 3], atol=3e-6) and np.allclose(
            T[:3, :3], P[:3, :3], atol=2e-5
        )


def test_px100_fk_equals_yourdfpy_and_the_xacro_numbers():
    gen = _generator('generate_px100_urdf')
    chain = load_urdf(URDF_DIR / 'px100.urdf')
    assert chain.joint_names == ['waist', 'shoulder', 'elbow', 'wrist_angle']
    assert (chain.base_link, chain.tip_link) == ('base_link', 'ee_gripper_link')
    assert classify_chain(chain).name == YAW_PITCH_4
    assert np.allclose(chain.limits[1:], np.radians([[-111, 107], [-121, 92], [-100, 123]]))
    robot = yourdfpy.URDF.load(str(URDF_DIR / 'px100.urdf'), load_meshes=False)
    for q in RNG.uniform(chain.limits[:, 0], chain.limits[:, 1], (20, 4)):
        T = chain.fk(q)
        assert np.allclose(T, yourdfpy_fk(robot, chain, q), atol=1e-12)
        # by hand: the pitch joints about y turn (x, z) to (x cos s + z sin s, z cos s - x sin s);
        # the upper arm (0.035, 0.1), the forearm 0.1 and the tool 0.113575 m along x; the waist
        s1, s2, s3 = q[1], q[1] + q[2], q[1] + q[2] + q[3]
        r = 0.035 * np.cos(s1) + 0.1 * np.sin(s1) + 0.1 * np.cos(s2) + 0.113575 * np.cos(s3)
        z = (
            0.05085
            + 0.04225
            + 0.1 * np.cos(s1)
            - 0.035 * np.sin(s1)
            - 0.1 * np.sin(s2)
            - 0.113575 * np.sin(s3)
        )
        assert np.allclose(T[:3, 3], [r * np.cos(q[0]), r * np.sin(q[0]), z], atol=1e-12)
    assert gen.JOINTS[0][5] == pytest.approx(-np.pi + 1e-5)


def _published_so101_urdf(gen):
    """
    Return the SO-101's joints with the maker's rpy as printed.

    1.5708 for pi/2: 3.7e-6 rad off.
    """
    num = lambda v: ' '.join(repr(float(x)) for x in v)  # noqa: E731
    links = ['base'] + [j[2] for j in gen.PUBLISHED] + [gen.TOOL[2]]
    parts = ['<robot name="so101_published">'] + [f'<link name="{n}"/>' for n in links]
    for name, parent, child, xyz, rpy, lo, hi in gen.PUBLISHED:
        parts.append(
            f'<joint name="{name}" type="revolute"><parent link="{parent}"/>'
            f'<child link="{child}"/><origin xyz="{num(xyz)}" rpy="{num(rpy)}"/>'
            f'<axis xyz="0 0 1"/><limit lower="{lo}" upper="{hi}" effort="10" '
            'velocity="10"/></joint>'
        )
    name, parent, child, xyz, rpy = gen.TOOL
    parts.append(
        f'<joint name="{name}" type="fixed"><parent link="{parent}"/>'
        f'<child link="{child}"/><origin xyz="{num(xyz)}" rpy="{num(rpy)}"/></joint>'
        '</robot>'
    )
    return ''.join(parts)


def test_so101_from_the_makers_rounded_numbers_is_solved_on_the_arm_with_a_virtual_joint():
    chain = load_urdf(_published_so101_urdf(_generator('generate_so101_urdf')))
    q = np.array([0.3, -0.4, 0.5, 0.6, -0.7])
    sol = solve(chain, chain.fk(q))
    assert any(np.allclose(b, q, atol=1e-6) for b in sol.q)


def test_the_makers_rounded_so101_says_why_its_family_does_not_take_it():
    chain = load_urdf(_published_so101_urdf(_generator('generate_so101_urdf')))
    choice = choose_solver(chain)
    assert choice.augmented == 1 and choice.name == 'general'
    why = choice.why
    assert 'axis 5 is not perpendicular' in why and '3.7e-06 rad off' in why
    assert '1.5708 for π/2' in why and 'full precision' in why
    with pytest.raises(UnsupportedChain, match='1.5708 for π/2'):
        solve(chain, chain.fk(np.array([0.3, -0.4, 0.5, 0.6, -0.7])), solver='paden_kahan')
