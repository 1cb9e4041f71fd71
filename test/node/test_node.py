"""ik_node on a real ROS 2 graph: rclpy + Fast DDS (SHM) between this process and the node's."""

import selectors
import signal
import sys
import time

from ik_core import load_urdf, solve
from ik_core.geometry import homogeneous, xyz_fixed_to_matrix
import numpy as np
import pytest

from .ros_helpers import NodeProcess, REPO, spin_until, start_ups

SEED_TARGET = (1.7018, 0.0164, 1.8294)
SEED_BRANCHES_DEG = [
    (-69.098, -61.975, 166.677),
    (-35.004, -10.002, -170.005),
    (-14.652, -6.606, -147.603),
    (178.403, -147.533, -61.149),
]


def same_sets(a, b, tol=1e-6):
    a, b = np.asarray(a), np.asarray(b)
    return a.shape == b.shape and all(np.min(np.max(np.abs(b - x), axis=1)) < tol for x in a)


def test_seed_target_gives_the_four_branches_and_a_chosen_one(node_3r):
    stamp = node_3r.send_point(SEED_TARGET)
    ans = node_3r.answer(stamp)
    assert ans is not None, 'no answer'
    branches, chosen = ans
    assert len(branches) == 4
    for want in SEED_BRANCHES_DEG:
        assert any(np.allclose(np.degrees(b), want, atol=2e-3) for b in branches), want
    assert chosen in branches
    # chosen: the branch closest to the zero configuration for the connection probe (the same
    # target, no
    # external joint state yet), then closest to that previous answer: the same branch
    assert np.allclose(np.degrees(chosen), (-14.652, -6.606, -147.603), atol=2e-3)
    assert np.allclose(
        np.degrees(node_3r.chosen[0].position), (-14.652, -6.606, -147.603), atol=2e-3
    )
    msg = next(m for m in node_3r.solutions if m.header.stamp.sec == stamp)
    assert list(msg.name) == ['joint1', 'joint2', 'joint3']


def test_external_joint_state_seeds_the_choice(node_3r):
    from sensor_msgs.msg import JointState

    near = np.radians([178.0, -147.0, -61.0])
    js = JointState(name=['joint1', 'joint2', 'joint3'], position=[float(v) for v in near])
    assert spin_until(node_3r.executor, lambda: node_3r.pub_state.get_subscription_count() > 0)
    node_3r.pub_state.publish(js)
    # the node says in its diagnostics (1 Hz) when an external state is its reference
    assert spin_until(
        node_3r.executor,
        lambda: any(
            kv.key == 'reference' and kv.value == 'external joint_states'
            for st in node_3r.diagnostics[-3:]
            for kv in st.values
        ),
        5.0,
    )
    stamp = node_3r.send_point(SEED_TARGET)
    branches, chosen = node_3r.answer(stamp)
    assert np.allclose(np.degrees(chosen), (178.403, -147.533, -61.149), atol=2e-3)


def test_run_time_solver_switch_on_custom_3r(node_3r):
    stamp = node_3r.send_point(SEED_TARGET)
    auto, _ = node_3r.answer(stamp)
    ok, reason = node_3r.set_param('solver', 'pieper')
    assert ok, reason
    stamp = node_3r.send_point(SEED_TARGET)
    pieper, _ = node_3r.answer(stamp)
    assert same_sets(auto, pieper)
    ok, reason = node_3r.set_param('solver', 'cga')
    assert ok, reason
    stamp = node_3r.send_point(SEED_TARGET)
    cga, _ = node_3r.answer(stamp)
    assert same_sets(auto, cga)
    ok, reason = node_3r.set_param('solver', 'paden_kahan')
    assert not ok and 'axes 1 and 2 are 1 m apart' in reason
    ok, reason = node_3r.set_param('solver', 'newton_raphson')
    assert not ok and 'unknown solver' in reason
    ok, reason = node_3r.set_param('position_tolerance', -1.0)
    assert not ok and 'from 1e-12 to 0.01' in reason
    ok, reason = node_3r.set_param('urdf_path', '/tmp/other.urdf')
    assert not ok  # read-only
    stamp = node_3r.send_point(SEED_TARGET)  # still answering after every refusal
    again, _ = node_3r.answer(stamp)
    assert same_sets(again, auto)
    assert node_3r.set_param('solver', 'auto')[0]


@pytest.mark.parametrize(
    'bad,frame,why',
    [
        ((float('nan'), 0.0, 1.0), '', 'finite'),
        ((float('inf'), 0.0, 1.0), '', 'finite'),
        ((1e9, 0.0, 0.0), '', 'unreachable'),
        ((30.0, 0.0, 0.0), '', 'unreachable'),
        ((1.7018, 0.0164, 1.8294), 'camera_link', "frame_id 'camera_link'"),
    ],
)
def test_bad_inputs_publish_nothing_report_and_the_node_keeps_answering(node_3r, bad, frame, why):
    stamp = node_3r.send_point(bad, frame)
    message, answered = node_3r.error_after(stamp)
    assert message is not None and why in message, message
    assert not answered
    good = node_3r.send_point(SEED_TARGET)
    assert node_3r.answer(good) is not None


def test_singular_target_is_rejected_by_default(node_3r):
    from test.core.test_pieper_degenerate import custom_3r_dh  # the same robot as the URDF

    s3 = -1.25 / 1.5
    th3 = np.arcsin(s3)
    F1, F2 = 2 + 1.5 * np.cos(th3), 0.75
    th2 = np.arctan2(F2, F1) + np.arccos(-1.0 / np.hypot(F1, F2))
    p = custom_3r_dh(1.0).fk_position([0.0, th2, th3])  # on the joint-1 axis: infinitely many θ1
    stamp = node_3r.send_point(p)
    message, answered = node_3r.error_after(stamp)
    assert message is not None and 'singular target' in message and 'joint1_free' in message
    assert not answered


def test_target_in_a_frame_fixed_to_the_base_is_transformed(node_3r):
    # custom_3R_new has no extra fixed frame at the base; the base frame by name is accepted
    stamp = node_3r.send_point(SEED_TARGET, 'base_link')
    assert len(node_3r.answer(stamp)[0]) == 4


def test_diagnostics_carry_solver_reason_and_timing(node_3r):
    stamp = node_3r.send_point(SEED_TARGET)
    node_3r.answer(stamp)
    n0 = len(node_3r.diagnostics)
    # the 1 Hz timer
    assert spin_until(node_3r.executor, lambda: len(node_3r.diagnostics) > n0, 3.0)
    values = {kv.key: kv.value for kv in node_3r.diagnostics[-1].values}
    assert (
        values['solver'] == 'pieper'
        and 'auto' in values['solver_reason']
        and values['branches'] == '4'
    )
    assert float(values['solve_time_us']) > 0 and 'point' in values['last_target']


def test_dq_6r_pose_targets_give_eight_branches_with_every_solver(node_dq):
    chain = load_urdf(REPO / 'urdf' / 'dq_6r.urdf')
    T = chain.fk(np.array([0.4, -0.3, 0.8, 0.5, 1.1, -0.7]))
    results = {}
    for solver in ('auto', 'pieper', 'paden_kahan', 'dual_quaternion', 'cga', 'general'):
        ok, reason = node_dq.set_param('solver', solver)
        assert ok, reason
        stamp = node_dq.send_pose(T)
        ans = node_dq.answer(stamp)
        assert ans is not None, solver
        results[solver] = ans[0]
        assert len(ans[0]) == 8
    for solver in ('pieper', 'paden_kahan', 'dual_quaternion', 'cga', 'general'):
        assert same_sets(results['auto'], results[solver])
    assert node_dq.set_param('solver', 'auto')[0]


def test_dq_6r_point_target_uses_tool_orientation_rpy(node_dq):
    chain = load_urdf(REPO / 'urdf' / 'dq_6r.urdf')
    p = np.array([0.6, 0.5, 0.7])
    stamp = node_dq.send_point(p)  # unset: the home orientation
    branches, _ = node_dq.answer(stamp)
    assert len(branches) == 8
    assert np.allclose(chain.fk(np.array(branches[0]))[:3, :3], chain.home[:3, :3], atol=1e-9)
    rpy = [0.2, -0.3, 0.1]
    assert node_dq.set_param('tool_orientation_rpy', rpy)[0]
    stamp = node_dq.send_point(p)
    branches, _ = node_dq.answer(stamp)
    want = solve(chain, homogeneous(xyz_fixed_to_matrix(*rpy), p))
    assert same_sets(branches, want.q)
    ok, reason = node_dq.set_param('tool_orientation_rpy', [0.1, 0.2])
    assert not ok and '3 numbers' in reason


def test_pose_target_on_a_3r_arm_is_an_error(node_3r):
    stamp = node_3r.send_pose(np.eye(4))
    message, answered = node_3r.error_after(stamp)
    assert message and '6-joint' in message and not answered


BAD_ROBOTS = [
    ('test/data/bad_urdf/not_xml.urdf', 'not well-formed XML'),
    ('test/data/bad_urdf/seven_dof.urdf', 'no solver for the robot'),
]
BAD_PARAMETERS = [
    ('trajectory.rate_hz', 'inf', 'trajectory.rate_hz must be from 0.1 to 1000 Hz, got inf'),
    ('trajectory.rate_hz', '1e-300', 'trajectory.rate_hz must be from 0.1 to 1000 Hz, got 1e-300'),
    ('position_tolerance', '.nan', 'position_tolerance must be from 1e-12 to 0.01'),
    ('trajectory.max_poses', '0', 'trajectory.max_poses must be from 1 to 1000000 poses, got 0'),
    ('markers.max_rate_hz', '0.001', 'markers.max_rate_hz must be 0 (every target) or from 0.1'),
    ('trajectory.rate_hz', '50', "expecting type 'DOUBLE'"),
]


@pytest.fixture(scope='module')
def refusals():
    """
    Return the start-ups of BAD_ROBOTS, then BAD_PARAMETERS, in one process.

    (exit code, log) each.
    """
    cases = [
        ['--ros-args', '-r', '__node:=ik_bad', '-p', f'urdf_path:={REPO / urdf}']
        for urdf, _ in BAD_ROBOTS
    ]
    cases += [
        ['--ros-args', '-r', '__node:=ik_badparam', '-p', f'{param}:={value}']
        for param, value, _ in BAD_PARAMETERS
    ]
    return start_ups(cases)


@pytest.mark.parametrize('index', range(len(BAD_ROBOTS)))
def test_start_up_fails_loudly_on_a_bad_robot(index, refusals):
    code, log = refusals[index]
    assert code == 1, log
    assert BAD_ROBOTS[index][1] in log, log


def test_params_file_and_python_dash_m():
    """
    `ik_node --ros-args --params-file config/ik_node.yaml -p solver:=pieper` starts.

    So does `python -m ik_node`.
    """
    proc = NodeProcess(
        'ik_params',
        extra_args=[
            '--params-file',
            str(REPO / 'config' / 'ik_node.yaml'),
            '-p',
            'solver:=pieper',
        ],
    )
    code, _, out = _wait_for_log(proc, 'requested: pieper')
    assert code == 0, out
    proc = NodeProcess('ik_dash_m', command=(sys.executable, '-m', 'ik_node'))
    code, _, out = _wait_for_log(proc, 'solver auto')
    assert code == 0, out


def _wait_for_log(proc, text, timeout=20.0):
    """
    Read the node's log until ``text`` appears, then stop it with SIGTERM.

    (exit code, secs, log).
    """
    sel = selectors.DefaultSelector()
    sel.register(proc.proc.stdout, selectors.EVENT_READ)
    seen, deadline = '', time.monotonic() + timeout
    while text not in seen and time.monotonic() < deadline and proc.proc.poll() is None:
        for _ in sel.select(timeout=0.1):
            seen += proc.proc.stdout.readline()
    code, secs, rest = proc.stop(signal.SIGTERM)
    assert text in seen, seen + rest
    return code, secs, seen + rest


def test_robot_description_and_a_frame_fixed_to_the_base(tmp_path, ros_context):
    """
    Check that robot_description (URDF text, via a params file) wins over urdf_path.

    A target in a link fixed to the base is moved into the base frame (the URDF here gets a
    'world' root in front of base_link).
    """
    from ik_core.geometry import homogeneous, rot_z, transform_point
    import yaml

    from .ros_helpers import Client

    text = (REPO / 'urdf' / 'custom_3R_new.urdf').read_text()
    mount = (
        '<link name="world"/><joint name="mount" type="fixed"><parent link="world"/><child '
        'link="base_link"/>'
        '<origin xyz="1.0 -0.5 0.2" rpy="0 0 0.3"/></joint>'
    )
    text = text.replace('<link name="base_link">', mount + '<link name="base_link">', 1)
    params = tmp_path / 'params.yaml'
    params.write_text(
        yaml.safe_dump(
            {
                'ik_rd': {
                    'ros__parameters': {
                        'robot_description': text,
                        'urdf_path': '/does/not/exist.urdf',
                    }
                }
            }
        )
    )
    proc = NodeProcess('ik_rd', extra_args=['--params-file', str(params)])
    client = Client(ros_context, 'ik_rd')
    try:
        assert client.wait_connected(), proc.stop()[2]
        in_base_link = client.answer(client.send_point(SEED_TARGET, 'base_link'))
        assert in_base_link is not None and len(in_base_link[0]) == 4
        for want in SEED_BRANCHES_DEG:
            assert any(np.allclose(np.degrees(b), want, atol=2e-3) for b in in_base_link[0])
        world_point = transform_point(
            homogeneous(rot_z(0.3), [1.0, -0.5, 0.2]), np.array(SEED_TARGET)
        )
        in_world = client.answer(client.send_point(world_point, 'world'))
        assert same_sets(in_world[0], in_base_link[0])
        # empty = the chain's base ('world')
        in_empty = client.answer(client.send_point(world_point, ''))
        assert same_sets(in_empty[0], in_base_link[0])
        # moves with joint 2
        message, answered = client.error_after(client.send_point(SEED_TARGET, 'link2'))
        assert message and "frame_id 'link2'" in message and not answered
    finally:
        client.destroy()
        code, _, out = proc.stop()
        assert code == 0, out


@pytest.mark.parametrize('index', range(len(BAD_PARAMETERS)))
def test_start_up_refuses_a_parameter_outside_its_range(index, refusals):
    code, log = refusals[len(BAD_ROBOTS) + index]
    words = BAD_PARAMETERS[index][2]
    assert code == 1 and words in log and 'Traceback' not in log, log
