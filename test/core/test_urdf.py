"""
URDF loading: the shipped custom 3R family, agreement with yourdfpy.

And every malformed-file error.
"""

from pathlib import Path

from ik_core import load_urdf
import numpy as np
import pytest
import yourdfpy

from .kinematics_data import CUSTOM_3R_A1, custom_3r_dh, URDF_DIR

RNG = np.random.default_rng(11)
BAD = Path(__file__).resolve().parents[1] / 'data' / 'bad_urdf'


def yourdfpy_fk(path_or_robot, chain, q):
    robot = (
        path_or_robot
        if isinstance(path_or_robot, yourdfpy.URDF)
        else yourdfpy.URDF.load(str(path_or_robot), load_meshes=False)
    )
    robot.update_cfg(dict(zip(chain.joint_names, q)))
    return robot.get_transform(frame_to=chain.tip_link, frame_from=chain.base_link)


@pytest.mark.parametrize('suffix,a1', sorted(CUSTOM_3R_A1.items()))
def test_custom_3r_urdf_equals_dh_and_yourdfpy(suffix, a1):
    path = URDF_DIR / f'custom_3R_new{suffix}.urdf'
    chain = load_urdf(path)
    assert chain.joint_names == ['joint1', 'joint2', 'joint3']
    assert (chain.base_link, chain.tip_link) == ('base_link', 'tool0')
    assert np.allclose(chain.limits, [[-np.pi, np.pi]] * 3)
    # the geometry of docs/reference_cases.md: axes and points
    assert np.allclose(chain.axes, [[0, 0, 1], [0, 1, 0], [0, 0, 1]])
    assert np.allclose(chain.points, [[0, 0, 0.5], [a1, 0, 1], [a1 + 2, 1.25, 1]])
    assert np.allclose(chain.home[:3, 3], [a1 + 3.5, 1.25, 1.75])
    dh = custom_3r_dh(a1)
    robot = yourdfpy.URDF.load(str(path), load_meshes=False)
    for q in RNG.uniform(-np.pi, np.pi, (50, 3)):
        T = chain.fk(q)
        assert np.allclose(T, dh.fk(q), atol=1e-12)
        assert np.allclose(T, yourdfpy_fk(robot, chain, q), atol=1e-12)


def test_urdf_from_xml_text_equals_from_file():
    path = URDF_DIR / 'custom_3R_new.urdf'
    a, b = load_urdf(path), load_urdf(path.read_text())
    assert (
        np.allclose(a.axes, b.axes)
        and np.allclose(a.points, b.points)
        and np.allclose(a.home, b.home)
    )


TWISTED = """<?xml version="1.0"?>
<robot name="twisted">
  <link name="world"/><link name="base_link"/><link name="l1"/><link name="l2"/><link name="l3"/>
  <link name="flange"/><link name="tool0"/>
  <joint name="mount" type="fixed"><parent link="world"/><child link="base_link"/>
    <origin xyz="0.1 -0.2 0.3" rpy="0.1 0.2 0.3"/></joint>
  <joint name="a" type="revolute"><parent link="base_link"/><child link="l1"/>
    <origin xyz="0 0 0.4" rpy="0.3 -0.5 1.0"/><axis xyz="0 0.6 0.8"/>
    <limit lower="-2" upper="2" effort="1" velocity="1"/></joint>
  <joint name="b" type="continuous"><parent link="l1"/><child link="l2"/>
    <origin xyz="0.5 0.1 0" rpy="1.2 0 -0.4"/><axis xyz="1 1 0"/></joint>
  <joint name="c" type="revolute"><parent link="l2"/><child link="l3"/>
    <origin xyz="0.3 0 0.2" rpy="0 0.7 0"/><axis xyz="0 0 -1"/>
    <limit lower="-6.5" upper="6.5" effort="1" velocity="1"/></joint>
  <joint name="flange_joint" type="fixed"><parent link="l3"/><child link="flange"/>
    <origin xyz="0.2 0 0" rpy="0 0 0.5"/></joint>
  <joint name="tool_joint" type="fixed"><parent link="flange"/><child link="tool0"/>
    <origin xyz="0 0 0.1" rpy="-0.3 0 0"/></joint>
</robot>
"""


def test_any_rpy_axis_direction_and_fixed_joints_match_yourdfpy():
    chain = load_urdf(TWISTED)
    assert chain.joint_names == ['a', 'b', 'c']
    assert (chain.base_link, chain.tip_link) == ('world', 'tool0')
    assert np.allclose(np.linalg.norm(chain.axes, axis=1), 1.0)
    assert np.allclose(chain.limits, [[-2, 2], [-np.inf, np.inf], [-6.5, 6.5]])
    robot = yourdfpy.URDF.load(__import__('io').StringIO(TWISTED), load_meshes=False)
    for q in RNG.uniform(-np.pi, np.pi, (50, 3)):
        assert np.allclose(chain.fk(q), yourdfpy_fk(robot, chain, q), atol=1e-12)


def test_base_and_tip_select_a_sub_chain():
    chain = load_urdf(TWISTED, base_link='base_link', tip_link='l2')
    assert chain.joint_names == ['a', 'b']
    robot = yourdfpy.URDF.load(__import__('io').StringIO(TWISTED), load_meshes=False)
    q = np.array([0.3, -1.2])
    cfg = {'a': 0.3, 'b': -1.2, 'c': 0.0}
    robot.update_cfg(cfg)
    assert np.allclose(
        chain.fk(q), robot.get_transform(frame_to='l2', frame_from='base_link'), atol=1e-12
    )


@pytest.mark.parametrize(
    'name,kwargs,pattern',
    [
        ('not_xml.urdf', {}, 'not well-formed XML'),
        ('no_joints.urdf', {}, 'no joints'),
        ('loop.urdf', {}, 'loop|two parent|root'),
        ('prismatic_in_chain.urdf', {}, "joint 'slider' is prismatic"),
        ('mimic_master_off_chain.urdf', {}, "joint 'j2' mimics joint 'side', which is not"),
        ('zero_axis.urdf', {}, "joint 'j1' has a zero axis"),
        ('nan_axis.urdf', {}, "joint 'j1': <axis xyz=\"0 nan 1\"> must be 3 numbers"),
        ('missing_parent_link.urdf', {}, "parent link 'ghost_link', which does not exist"),
        ('two_leaves.urdf', {}, 'tip is ambiguous; set tip_link'),
        ('two_leaves.urdf', {'tip_link': 'nowhere'}, "tip_link 'nowhere' is not a link"),
        ('two_leaves.urdf', {'base_link': 'left', 'tip_link': 'right'}, 'not below base_link'),
    ],
)
def test_malformed_urdf_gives_one_clear_error(name, kwargs, pattern):
    with pytest.raises(ValueError, match=pattern) as e:
        load_urdf(BAD / name, **kwargs)
    assert name in str(e.value)  # the message names the file


def test_missing_file_and_wrong_type():
    with pytest.raises(ValueError, match='does not exist'):
        load_urdf('/no/such/robot.urdf')
    with pytest.raises(ValueError, match='path or URDF XML'):
        load_urdf(42)


def test_two_leaves_with_tip_link_loads():
    chain = load_urdf(BAD / 'two_leaves.urdf', tip_link='right')
    assert chain.joint_names == ['j_right']


def test_seven_dof_chain_loads_and_pieper_refuses_it():
    from ik_core import solve, UnsupportedChain

    chain = load_urdf(BAD / 'seven_dof.urdf')
    assert chain.n == 7
    with pytest.raises(UnsupportedChain, match='7 joints'):
        solve(chain, [0.1, 0.2, 1.0], solver='pieper')


def _one_joint(joint_body):
    return (
        '<robot name="r"><link name="a"/><link name="b"/>'
        f'<joint name="j1" type="revolute">{joint_body}</joint></robot>'
    )


@pytest.mark.parametrize(
    'body,pattern',
    [
        (
            '<parent link="a"/><child link="b"/><origin xyz="1 2"/>',
            r"joint 'j1': <origin xyz=\"1 2\"> must be 3 numbers",
        ),
        (
            '<parent link="a"/><child link="b"/><origin rpy="0 x 0"/>',
            r"joint 'j1': <origin rpy=\"0 x 0\"> must be 3 numbers",
        ),
        (
            '<parent link="a"/><child link="b"/><axis xyz="0 0 1 0"/>',
            r"joint 'j1': <axis xyz=\"0 0 1 0\"> must be 3 numbers",
        ),
        (
            '<parent link="a"/><child link="b"/><limit lower="low" upper="1"/>',
            r"joint 'j1': <limit lower=\"low\"> is not a number",
        ),
        ('<child link="b"/>', r"joint 'j1' has no <parent link=\"...\">"),
        ('<parent link="a"/><child/>', r"joint 'j1' has no <child link=\"...\">"),
    ],
)
def test_malformed_joint_elements_name_the_joint_and_the_element(body, pattern):
    with pytest.raises(ValueError, match=pattern) as e:
        load_urdf(_one_joint(body))
    assert str(e.value).startswith('<xml string>: ')


def test_a_missing_origin_axis_or_limit_takes_the_urdf_defaults():
    """No <origin>: identity; no <axis>: x; no <limit> bounds: unbounded (as yourdfpy reads it)."""
    chain = load_urdf(_one_joint('<parent link="a"/><child link="b"/>'))
    assert np.allclose(chain.axes, [[1, 0, 0]]) and np.allclose(chain.points, [[0, 0, 0]])
    assert np.allclose(chain.home, np.eye(4))
    assert chain.limits.tolist() == [[-np.inf, np.inf]]


def test_yourdfpy_imported_without_meshes_reads_urdf_and_leaves_the_hidden_packages_importable():
    import subprocess
    import sys

    code = (
        'import sys\n'
        'from ik_core.model.urdf_model import import_yourdfpy_without_meshes, TRIMESH_OPTIONAL\n'
        'import_yourdfpy_without_meshes()\n'
        "assert sys.modules.get('networkx') is None and sys.modules.get('shapely') is None\n"
        'assert all(sys.modules.get(name, 0) is not None for name in TRIMESH_OPTIONAL)\n'
        'import ik_core\n'
        f'chain = ik_core.load_urdf({str(URDF_DIR / "makers" / "ur5e.urdf")!r})\n'
        'assert chain.n == 6\n'
        'import networkx, scipy.spatial\n'
        'scipy.spatial.cKDTree([[0.0, 0.0]])\n'
    )
    r = subprocess.run([sys.executable, '-c', code], capture_output=True, text=True, timeout=120)
    assert r.returncode == 0, r.stderr
