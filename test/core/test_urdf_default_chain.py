"""
The default chain (no tip_link): the arm of a maker's file, in small URDFs of their shapes.

ROS-Industrial (``base`` fixed off ``base_link``, ``flange`` then ``tool0``), Universal Robots
(``base_link_inertia`` first, ``base``, ``flange``, ``tool0``), Franka (``panda_link8``,
``panda_hand`` with two prismatic fingers, one a mimic, and ``panda_hand_tcp``), Kinova Gen3
(``end_effector_link``, ``tool_frame``), and the trees the rule must tell from an arm.
"""

import io

from ik_core import load_urdf
from ik_core.errors import UrdfError
import numpy as np
import pytest
import yourdfpy

LIMIT = '<limit lower="-3" upper="3" effort="1" velocity="1"/>'


def urdf(name, joints):
    """
    URDF text of ``joints``: ``(name, type, parent, child)`` or with a 5th item, inner XML.

    Revolute joints turn about z or y in turn, 0.1 m apart along x and z.
    """
    links = []
    body = []
    for k, (jname, kind, parent, child, *inner) in enumerate(joints):
        for lk in (parent, child):
            if lk not in links:
                links.append(lk)
        axis = '0 0 1' if k % 2 else '0 1 0'
        extra = inner[0] if inner else ''
        if kind in ('revolute', 'prismatic'):
            extra += LIMIT
        body.append(
            f'<joint name="{jname}" type="{kind}"><parent link="{parent}"/><child link="{child}"/>'
            f'<origin xyz="0.1 0 0.1" rpy="0 0 0.3"/><axis xyz="{axis}"/>{extra}</joint>'
        )
    return (
        f'<robot name="{name}">' + ''.join(f'<link name="{lk}"/>' for lk in links)
        + ''.join(body) + '</robot>'
    )


def serial(prefix, parent, n, kind='revolute', first=1, child='link_{}'):
    """``n`` joints ``{prefix}{k}`` in a chain below ``parent``; returns (joints, last link)."""
    joints = []
    for k in range(first, first + n):
        link = child.format(k)
        joints.append((f'{prefix}{k}', kind, parent, link))
        parent = link
    return joints, parent


def ros_industrial():
    arm, last = serial('joint_', 'base_link', 6)
    return urdf('abb_irb', [
        ('base_link-base', 'fixed', 'base_link', 'base'),
        *arm,
        ('joint_6-flange', 'fixed', last, 'flange'),
        ('link_6-tool0', 'fixed', 'flange', 'tool0'),
    ])


def universal_robots():
    names = ['shoulder_pan', 'shoulder_lift', 'elbow', 'wrist_1', 'wrist_2', 'wrist_3']
    links = ['shoulder_link', 'upper_arm_link', 'forearm_link', 'wrist_1_link', 'wrist_2_link',
             'wrist_3_link']
    parent, arm = 'base_link_inertia', []
    for name, link in zip(names, links):
        arm.append((f'{name}_joint', 'revolute', parent, link))
        parent = link
    return urdf('ur5e', [
        ('base_link-base_link_inertia', 'fixed', 'base_link', 'base_link_inertia'),
        ('base_link-base_fixed_joint', 'fixed', 'base_link', 'base'),
        *arm,
        ('wrist_3-flange', 'fixed', 'wrist_3_link', 'flange'),
        ('flange-tool0', 'fixed', 'flange', 'tool0'),
    ])


def franka():
    arm, last = serial('panda_joint', 'panda_link0', 7, child='panda_link{}')
    return urdf('panda', [
        *arm,
        ('panda_joint8', 'fixed', last, 'panda_link8'),
        ('panda_hand_joint', 'fixed', 'panda_link8', 'panda_hand'),
        ('panda_finger_joint1', 'prismatic', 'panda_hand', 'panda_leftfinger'),
        ('panda_finger_joint2', 'prismatic', 'panda_hand', 'panda_rightfinger',
         '<mimic joint="panda_finger_joint1"/>'),
        ('panda_hand_tcp_joint', 'fixed', 'panda_hand', 'panda_hand_tcp'),
    ])


def kinova_gen3():
    links = ['shoulder_link', 'half_arm_1_link', 'half_arm_2_link', 'forearm_link',
             'spherical_wrist_1_link', 'spherical_wrist_2_link', 'bracelet_link']
    parent, arm = 'base_link', []
    for k, link in enumerate(links, 1):
        arm.append((f'joint_{k}', 'continuous' if k % 2 else 'revolute', parent, link))
        parent = link
    return urdf('gen3', [
        *arm,
        ('end_effector', 'fixed', 'bracelet_link', 'end_effector_link'),
        ('tool_frame_joint', 'fixed', 'end_effector_link', 'tool_frame'),
    ])


@pytest.mark.parametrize(
    'make,base,tip,n',
    [
        (ros_industrial, 'base_link', 'tool0', 6),
        (universal_robots, 'base_link', 'tool0', 6),
        (franka, 'panda_link0', 'panda_hand_tcp', 7),
        (kinova_gen3, 'base_link', 'end_effector_link', 7),
    ],
)
def test_a_makers_shape_loads_without_tip_link_to_its_tool_frame(make, base, tip, n):
    text = make()
    chain = load_urdf(text)
    assert (chain.base_link, chain.tip_link, chain.n) == (base, tip, n)
    robot = yourdfpy.URDF.load(io.StringIO(text), load_meshes=False)
    q = np.random.default_rng(3).uniform(-2, 2, n)
    robot.update_cfg(dict(zip(chain.joint_names, q)))
    assert np.allclose(chain.fk(q), robot.get_transform(tip, base), atol=1e-12)


def test_franka_keeps_its_finger_joints_mimic_in_the_model():
    """The mimic joint is off the chain: ignored, and the chain is the arm's seven joints."""
    chain = load_urdf(franka())
    assert chain.joint_names == [f'panda_joint{k}' for k in range(1, 8)]


def test_flange_is_the_tip_when_there_is_no_tool0():
    arm, last = serial('j', 'base_link', 3)
    text = urdf('r', [*arm, ('f', 'fixed', last, 'flange'), ('c', 'fixed', last, 'camera')])
    assert load_urdf(text).tip_link == 'flange'


def test_a_fixed_tail_that_branches_ends_where_it_branches():
    arm, last = serial('j', 'base_link', 3)
    text = urdf('r', [*arm, ('m', 'fixed', last, 'mount'), ('c', 'fixed', 'mount', 'camera'),
                      ('l', 'fixed', 'mount', 'light')])
    assert load_urdf(text).tip_link == 'mount'


def test_equal_unnamed_finger_branches_off_the_tool_link_are_a_hand():
    arm, last = serial('j', 'base_link', 6)
    text = urdf('r', [
        *arm,
        ('tool', 'fixed', last, 'tool_link'),
        ('left_knuckle', 'revolute', 'tool_link', 'left_tip'),
        ('right_knuckle', 'revolute', 'tool_link', 'right_tip'),
    ])
    chain = load_urdf(text)
    assert chain.n == 6 and chain.tip_link == 'tool_link'


def test_a_gripper_named_joint_is_not_the_arms():
    arm, last = serial('j', 'base_link', 5)
    text = urdf('so101', [*arm, ('gripper', 'revolute', last, 'jaw'),
                          ('gripper_frame_joint', 'fixed', last, 'gripper_frame_link')])
    chain = load_urdf(text)
    assert chain.n == 5 and chain.tip_link == 'gripper_frame_link'


def test_a_short_side_branch_on_the_arm_does_not_cut_it():
    arm, last = serial('j', 'base_link', 6)
    text = urdf('r', [*arm[:4], ('camera_pan', 'revolute', 'link_4', 'camera'), *arm[4:],
                      ('t', 'fixed', last, 'tool0')])
    chain = load_urdf(text)
    assert chain.joint_names == [f'j{k}' for k in range(1, 7)] and chain.tip_link == 'tool0'


def test_two_arms_of_equal_length_are_ambiguous_naming_both():
    left, left_last = serial('l', 'torso', 6, child='left_{}')
    right, right_last = serial('r', 'torso', 6, child='right_{}')
    text = urdf('dual', [('t', 'fixed', 'base_link', 'torso'), *left, *right,
                         ('lt', 'fixed', left_last, 'left_tool0'),
                         ('rt', 'fixed', right_last, 'right_tool0')])
    with pytest.raises(UrdfError) as e:
        load_urdf(text)
    message = str(e.value)
    assert '2 moving chains of 6 joints' in message and "branching at 'torso'" in message
    assert "['left_tool0', 'right_tool0']" in message and 'set tip_link' in message
    assert load_urdf(text, tip_link='right_tool0').joint_names == [f'r{k}' for k in range(1, 7)]


def test_the_longer_of_two_arms_is_the_chain():
    left, _ = serial('l', 'base_link', 6, child='left_{}')
    right, _ = serial('r', 'base_link', 2, child='right_{}')
    assert load_urdf(urdf('r', [*left, *right])).tip_link == 'left_6'


def test_a_tree_with_only_hand_joints_has_no_arm():
    text = urdf('hand', [('finger_1', 'revolute', 'base_link', 'a')])
    with pytest.raises(UrdfError, match="no moving joint below 'base_link'"):
        load_urdf(text)


def test_the_model_keeps_yourdfpys_mimic_of_a_joint_off_the_chain():
    from ik_core.model.urdf_model import read_model
    from ik_core.model.urdf_source import read_urdf_xml

    text = franka().replace(
        '<mimic joint="panda_finger_joint1"/>',
        '<mimic joint="panda_finger_joint1" multiplier="-1" offset="0.01"/>',
    )
    model = read_model(read_urdf_xml(text)[0])
    mimic = next(j for j in model.joints if j.name == 'panda_finger_joint2').mimic
    assert (mimic.joint, mimic.multiplier, mimic.offset) == ('panda_finger_joint1', -1.0, 0.01)
    assert load_urdf(text).n == 7
