"""
The node object in this process (rclpy, no subprocess).

A bug in a callback is reported, not fatal.
"""

from geometry_msgs.msg import PointStamped
from ik_node.node import IkNode
import numpy as np
import pytest
import rclpy


@pytest.fixture
def node(ros_context):
    n = IkNode(context=ros_context, cli_args=['--ros-args', '-r', '__node:=ik_inproc'])
    yield n
    n.destroy_node()


def test_an_internal_error_is_reported_and_the_node_keeps_answering(node, monkeypatch):
    published = []
    # the node reuses one JointState (publish serializes it at once): keep what each publish was
    # given
    monkeypatch.setattr(
        node.pub_joint_states, 'publish', lambda m: published.append(list(m.position))
    )
    monkeypatch.setattr(node.pub_solutions, 'publish', lambda m: None)
    real = node.session.solve_point

    def broken(*a, **k):
        raise RuntimeError('simulated bug')

    monkeypatch.setattr(node.session, 'solve_point', broken)
    msg = PointStamped()
    msg.point.x, msg.point.y, msg.point.z = 1.7018, 0.0164, 1.8294
    node.on_target(msg, None)  # must not raise
    level, message, values = node.session.diagnostics()
    assert level == 2 and 'internal error in ~/target: RuntimeError: simulated bug' in message
    assert not published
    monkeypatch.setattr(node.session, 'solve_point', real)
    node.on_target(msg, None)
    assert len(published) == 1 and np.allclose(
        np.degrees(published[0]), (-14.652, -6.606, -147.603), atol=2e-3
    )
    assert rclpy.ok(context=node.context)


def _answered_once(node, monkeypatch):
    monkeypatch.setattr(node.pub_joint_states, 'publish', lambda m: None)
    monkeypatch.setattr(node.pub_solutions, 'publish', lambda m: None)
    msg = PointStamped()
    msg.point.x, msg.point.y, msg.point.z = 1.7018, 0.0164, 1.8294
    node.on_target(msg, None)
    assert len(node.own_outputs) > 0


def test_joint_states_of_another_length_than_their_names_after_an_answer_are_refused_not_fatal(
    node, monkeypatch
):
    from sensor_msgs.msg import JointState

    _answered_once(node, monkeypatch)
    names = ['joint1', 'joint2', 'joint3']
    for positions in ([0.1, 0.2], [0.1, 0.2, 0.3, 0.4]):
        node.on_joint_states(JointState(name=names, position=positions))  # np.allclose raised here
    node.on_joint_states(JointState(name=names, effort=[1.0, 2.0, 3.0]))  # legal, and unused
    extra = node.session.stats.extra
    assert extra['joint_states rejected: length mismatch'] == '2'
    assert extra['joint_states ignored: no positions'] == '1'
    assert node.session.reference is None and node.session.stats.last_ok


def test_duplicated_joint_names_are_refused_not_resolved_to_the_last(node):
    from sensor_msgs.msg import JointState

    names = ['joint1', 'joint2', 'joint3', 'joint3']
    node.on_joint_states(JointState(name=names, position=[0.1, 0.2, 0.3, 2.0]))
    assert node.session.reference is None
    assert node.session.stats.extra['joint_states rejected: duplicate names'] == '1'


def _path_outcome(node, msg):
    """Return a Path through the path thread's code, here: (trajectories published, last error)."""
    from rclpy.serialization import serialize_message

    published = []
    node.pub_trajectory.publish = published.append
    max_poses = node.get_parameter('trajectory.max_poses').value
    node._solve_path((serialize_message(msg), max_poses, 50.0))
    node._publish_paths()
    return published, node.session.stats.last_error


def test_one_zero_quaternion_refuses_the_path_instead_of_dropping_every_orientation(node):
    from ik_core.presets import preset

    from .hostile_messages import path

    points = preset('custom_3r_arc', 10).points
    msg = path(points)
    published, _ = _path_outcome(node, msg)
    assert len(published) == 1  # the good path
    o = msg.poses[4].pose.orientation
    o.x = o.y = o.z = o.w = 0.0
    published, error = _path_outcome(node, msg)
    assert not published and 'pose 4 of 11: orientation: zero quaternion' in error
    assert node.session.stats.extra['paths rejected: zero quaternion'] == '1'


def test_pose_stamps_out_of_order_refuse_the_path_instead_of_taking_the_rate(node):
    from ik_core.presets import preset

    from .hostile_messages import path

    points = preset('custom_3r_arc', 10).points
    stamps = [i * 10**8 for i in range(11)]
    stamps[5], stamps[6] = stamps[6], stamps[5]
    published, error = _path_outcome(node, path(points, stamps=stamps))
    assert not published and "pose 6's stamp (0.500000000 s) is not after pose 5's" in error
    assert node.session.stats.extra['paths rejected: bad stamps'] == '1'


@pytest.mark.parametrize('value', [float('inf'), 1e300, 1e-9, 1e-300, float('nan'), -50.0, 0.0])
def test_impossible_trajectory_rates_are_refused_with_the_range(node, value):
    from rclpy.parameter import Parameter

    result = node.set_parameters([Parameter('trajectory.rate_hz', value=value)])[0]
    assert not result.successful
    assert 'trajectory.rate_hz must be from 0.1 to 1000 Hz' in result.reason
    assert node.get_parameter('trajectory.rate_hz').value == 50.0


def test_max_branches_is_a_parameter_set_at_run_time_within_its_range(node):
    from rclpy.parameter import Parameter

    assert node.session.max_branches == 1024
    for bad in (0, 65537):
        result = node.set_parameters([Parameter('max_branches', value=bad)])[0]
        assert not result.successful
        assert 'max_branches must be from 1 to 65536 branches per target' in result.reason
    assert node.set_parameters([Parameter('max_branches', value=3)])[0].successful
    assert node.session.max_branches == 3
    assert len(node.session.solve_point(np.array([1.7018, 0.0164, 1.8294])).q) <= 3


def test_branches_and_markers_are_built_only_while_someone_subscribes(node, monkeypatch):
    """~/solutions and ~/markers are volatile: with no subscriber nothing is written for them."""
    solutions, markers, listeners = [], [], {'solutions': 0, 'markers': 0}
    monkeypatch.setattr(node.pub_joint_states, 'publish', lambda m: None)
    monkeypatch.setattr(node.pub_solutions, 'publish', lambda m: solutions.append(m))
    monkeypatch.setattr(
        node.pub_solutions, 'get_subscription_count', lambda: listeners['solutions']
    )
    monkeypatch.setattr(node.markers.publisher, 'publish', lambda m: markers.append(m))
    monkeypatch.setattr(
        node.markers.publisher, 'get_subscription_count', lambda: listeners['markers']
    )
    node.markers.period = 0.0  # every answered target drawn at once
    msg = PointStamped()
    msg.point.x, msg.point.y, msg.point.z = 1.7018, 0.0164, 1.8294
    node.on_target(msg, None)
    assert len(node.own_outputs) > 0 and not solutions and not markers
    listeners.update(solutions=1, markers=1)
    node.on_target(msg, None)
    assert len(solutions) >= 2 and len(markers) == 1  # the seed target has several branches


def test_what_ik_core_says_aloud_goes_to_the_nodes_log(node, monkeypatch):
    import logging

    said = []
    monkeypatch.setattr(
        node.get_logger(), 'warning', lambda text, **kw: said.append(text), raising=False
    )
    from ik_node.node import forward_core_log

    forward_core_log(node.get_logger())
    logging.getLogger('ik_core').warning(
        'ik_core: compiling the kernels of %s (first use on this machine)', 'the family x'
    )
    assert said == ['ik_core: compiling the kernels of the family x (first use on this machine)']


def test_sigint_interrupts_start_up_and_compiles_but_not_a_spinning_node(node, monkeypatch):
    import signal

    from ik_node import node as node_module

    monkeypatch.setattr(node_module, '_spinning', [])
    with pytest.raises(KeyboardInterrupt):  # start-up: stop at once
        node_module._on_sigint(signal.SIGINT, None)
    node_module._spinning.append(node)
    # spinning: rclpy's signal thread shuts the context down, spin ends, then the node goes
    assert node_module._on_sigint(signal.SIGINT, None) is None
    node.compiling.started('the family under test', None)
    try:
        with pytest.raises(KeyboardInterrupt):  # a compile of tens of seconds: stop at once
            node_module._on_sigint(signal.SIGINT, None)
    finally:
        node.compiling.done()
