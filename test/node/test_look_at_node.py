"""
ik_node on the FLIR PTU-D46 maker's file: ``~/look_at`` points the tool axis at a point.

Every branch the node sends points ``look_at_axis`` at the point; the axis is a parameter,
checked (three finite numbers, not all zero) and changeable at run time; a 3R arm refuses a
look-at target with the reason and keeps serving.
"""

from geometry_msgs.msg import PointStamped
from ik_core import load_urdf
from ik_core.look_at import look_at
import numpy as np
import pytest

from .conftest import _node_and_client
from .ros_helpers import EXIT_BOUND_S, REPO, spin_until

URDF = REPO / 'urdf' / 'makers' / 'flir_ptu_d46.urdf'


@pytest.fixture(scope='module')
def node_ptu(ros_context):
    chain = load_urdf(URDF)
    proc, client = _node_and_client(
        ros_context, 'ik_ptu', [('urdf_path', str(URDF))], tuple(chain.home[:3, 3])
    )
    client.pub_look_at = client.node.create_publisher(PointStamped, '/ik_ptu/look_at', 10)
    assert spin_until(client.executor, lambda: client.pub_look_at.get_subscription_count() > 0)
    yield client
    client.destroy()
    code, secs, out = proc.stop()
    assert code == 0 and secs < EXIT_BOUND_S, f'SIGINT: exit {code} after {secs:.2f} s\n{out}'


def _send(client, p):
    msg = PointStamped()
    msg.header.stamp.sec = client._next_stamp()
    msg.point.x, msg.point.y, msg.point.z = (float(v) for v in p)
    client.pub_look_at.publish(msg)
    return msg.header.stamp.sec


def _points_at(chain, q, p, axis):
    T = chain.fk(np.asarray(q))
    d = T[:3, :3] @ (np.asarray(axis, dtype=float) / np.linalg.norm(axis))
    s = (p - T[:3, 3]) @ d
    return s > 0 and np.linalg.norm(p - T[:3, 3] - s * d) < 1e-6


def test_look_at_targets_get_every_branch_pointing_the_tool_axis_at_them(node_ptu):
    chain = load_urdf(URDF)
    p = np.array([1.2, -0.8, 0.9])
    want = look_at(chain, p)
    got = node_ptu.answer(_send(node_ptu, p))
    assert got is not None and len(got[0]) == want.count > 0
    assert all(_points_at(chain, q, p, (1, 0, 0)) for q in got[0])
    assert _points_at(chain, got[1], p, (1, 0, 0))


def test_the_look_at_axis_is_a_checked_run_time_parameter(node_ptu):
    chain = load_urdf(URDF)
    ok, reason = node_ptu.set_param('look_at_axis', [0.0, 0.0, 0.0])
    assert not ok and 'not all zero' in reason
    assert node_ptu.set_param('look_at_axis', [0.0, 0.0, 1.0]) == (True, '')
    try:
        p = np.array([0.9, 0.4, 1.5])
        got = node_ptu.answer(_send(node_ptu, p))
        assert got is not None and got[0]
        assert all(_points_at(chain, q, p, (0, 0, 1)) for q in got[0])
    finally:
        assert node_ptu.set_param('look_at_axis', [1.0, 0.0, 0.0]) == (True, '')


def test_a_three_joint_arm_refuses_a_look_at_target_with_the_reason(node_3r):
    pub = node_3r.node.create_publisher(PointStamped, '/ik_node/look_at', 10)
    try:
        assert spin_until(node_3r.executor, lambda: pub.get_subscription_count() > 0)
        node_3r.pub_look_at = pub
        message, answered = node_3r.error_after(_send(node_3r, [1.0, 0.5, 1.0]))
        assert not answered and '2-joint pan–tilt' in (message or ''), message
    finally:
        node_3r.node.destroy_publisher(pub)
