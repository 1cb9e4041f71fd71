"""
ik_node on urdf/ur5e.urdf (three parallel axes).

PoseStamped targets answered with every branch, with and.

without the ±2π joint limits (every turn of every branch, or the wrapped set).
"""

from ik_core import load_urdf, solve
from ik_core.geometry import matrix_to_xyz_fixed, xyz_fixed_to_matrix
import numpy as np
import pytest
from rclpy.qos import QoSProfile, ReliabilityPolicy
from sensor_msgs.msg import JointState

from .conftest import _node_and_client
from .ros_helpers import EXIT_BOUND_S, REPO, spin_until

URDF = REPO / 'urdf' / 'ur5e.urdf'


def _deep(client, depth=2000):
    """Let the client keep every branch message of a 512-branch answer (the helper keeps 100)."""
    client.node.destroy_subscription(client.subs[0])
    client.subs[0] = client.node.create_subscription(
        JointState,
        f'/{client.target_node}/solutions',
        client.solutions.append,
        QoSProfile(depth=depth, reliability=ReliabilityPolicy.RELIABLE),
    )
    assert spin_until(client.executor, lambda: client.subs[0].get_publisher_count() > 0)
    return client


# away from the wrist singularity (the home pose, q5 = 0, is singular)
PROBE_Q = np.array([0.2, -1.0, 1.2, -0.6, 0.9, 0.3])


def _start(ros_context, name, params):
    """
    Return a node on the UR5e whose point targets take the probe pose's orientation.

    So the connection probe is a regular pose.
    """
    T = load_urdf(URDF).fk(PROBE_Q)
    rpy = '[' + ','.join(repr(float(v)) for v in matrix_to_xyz_fixed(T[:3, :3])) + ']'
    proc, client = _node_and_client(
        ros_context,
        name,
        [('urdf_path', str(URDF)), ('tool_orientation_rpy', rpy), *params],
        tuple(T[:3, 3]),
    )
    return proc, _deep(client)


@pytest.fixture(scope='module')
def node_ur5e(ros_context):
    proc, client = _start(ros_context, 'ik_ur5e', [])
    yield client
    client.destroy()
    code, secs, out = proc.stop()
    assert code == 0 and secs < EXIT_BOUND_S, f'SIGINT: exit {code} after {secs:.2f} s\n{out}'


@pytest.fixture(scope='module')
def node_ur5e_wrapped(ros_context):
    proc, client = _start(ros_context, 'ik_ur5e_wrapped', [('respect_joint_limits', False)])
    yield client
    client.destroy()
    code, secs, out = proc.stop()
    assert code == 0 and secs < EXIT_BOUND_S, f'SIGINT: exit {code} after {secs:.2f} s\n{out}'


def _branches(client, stamp, expected, timeout=15.0):
    assert spin_until(
        client.executor,
        lambda: (
            sum(m.header.stamp.sec == stamp for m in client.solutions) >= expected
            and any(m.header.stamp.sec == stamp for m in client.chosen)
        ),
        timeout,
    )
    spin_until(client.executor, lambda: False, 0.1)
    got = [list(m.position) for m in client.solutions if m.header.stamp.sec == stamp]
    chosen = next(list(m.position) for m in client.chosen if m.header.stamp.sec == stamp)
    return np.array(got), np.array(chosen)


def _same(a, b, tol=1e-6):
    return (
        a.shape == b.shape
        and all(np.min(np.max(np.abs(b - x), axis=1)) < tol for x in a)
        and all(np.min(np.max(np.abs(a - x), axis=1)) < tol for x in b)
    )


POSES_Q = [
    (0.3, -1.2, 1.5, -0.8, 1.1, 0.4),
    (-2.0, -0.5, -1.9, 2.2, -0.7, 2.9),
    (1.5708, -1.0, 0.6, -1.2, 0.9, -0.3),
]


@pytest.mark.parametrize('q', POSES_Q)
def test_pose_targets_give_every_branch_wrapped(node_ur5e_wrapped, q):
    chain = load_urdf(URDF)
    T = chain.fk(np.array(q))
    want = solve(chain, T, respect_limits=False)
    stamp = node_ur5e_wrapped.send_pose(T)
    got, chosen = _branches(node_ur5e_wrapped, stamp, want.count)
    assert len(got) == want.count and want.count >= 4 and _same(got, want.q)
    assert any(np.allclose(b, q, atol=1e-6) for b in got)
    assert any(np.allclose(chosen, b) for b in got)
    assert list(node_ur5e_wrapped.solutions[-1].name) == [f'joint{i}' for i in range(1, 7)]


def test_pose_target_with_two_turn_limits_gives_every_turn_of_every_branch(node_ur5e):
    chain = load_urdf(URDF)
    q = np.array(POSES_Q[0])
    T = chain.fk(q)
    want = solve(chain, T)
    # 2 turns on each of 6 joints
    assert want.count == 64 * solve(chain, T, respect_limits=False).count
    stamp = node_ur5e.send_pose(T)
    got, chosen = _branches(node_ur5e, stamp, want.count)
    assert len(got) == want.count and _same(got, want.q)
    # published in ik_core's order
    assert np.allclose(got, want.q, atol=1e-9)
    assert any(np.allclose(chosen, b) for b in got)


def test_the_probe_orientation_round_trips():
    R = load_urdf(URDF).fk(PROBE_Q)[:3, :3]
    assert np.allclose(xyz_fixed_to_matrix(*matrix_to_xyz_fixed(R)), R, atol=1e-12)


def test_paden_kahan_is_chosen_and_pieper_is_refused_with_the_reason(node_ur5e_wrapped):
    ok, reason = node_ur5e_wrapped.set_param('solver', 'pieper')
    assert not ok and 'axes 2, 3, 4 are parallel' in reason
    ok, reason = node_ur5e_wrapped.set_param('solver', 'paden_kahan')
    assert ok, reason
    assert node_ur5e_wrapped.set_param('solver', 'auto')[0]
