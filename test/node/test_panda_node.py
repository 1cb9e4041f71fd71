"""
ik_node on urdf/panda.urdf (7 joints).

Redundancy.joint holds one, ~/solutions are the branches for its value.
"""

from ik_core import load_urdf, solve
import numpy as np
import pytest

from .conftest import _node_and_client
from .ros_helpers import EXIT_BOUND_S, NodeProcess, REPO, spin_until

URDF = REPO / 'urdf' / 'panda.urdf'
Q = np.array([0.3, -0.5, 0.2, -2.0, 0.4, 1.8, 0.6])  # inside the Panda's limits


def _same(a, b, tol=1e-6):
    return a.shape == b.shape and all(np.min(np.max(np.abs(b - x), axis=1)) < tol for x in a)


def test_a_7_joint_arm_without_a_held_joint_does_not_start_and_says_what_to_hold():
    proc = NodeProcess('ik_panda_unheld', [('urdf_path', str(URDF))])
    proc.proc.wait(timeout=120.0)
    code, _, out = proc.stop()
    assert (
        code == 1
        and 'redundancy.joint' in out
        and "'joint1', 'joint2', 'joint3', 'joint4', 'joint5'" in out
    )


@pytest.fixture(scope='module')
def node_panda(ros_context):
    T = load_urdf(URDF).fk(Q)
    rpy = '[' + ','.join(repr(float(v)) for v in _rpy(T[:3, :3])) + ']'
    proc, client = _node_and_client(
        ros_context,
        'ik_panda',
        [
            ('urdf_path', str(URDF)),
            ('redundancy.joint', 'joint7'),
            ('redundancy.value', '0.6'),
            ('tool_orientation_rpy', rpy),
        ],
        tuple(T[:3, 3]),
    )
    yield client
    client.destroy()
    code, secs, out = proc.stop()
    # the exit's speed is test_node's business (2 s); a 7-joint node's exit is only checked to be
    # clean
    assert code == 0 and secs < EXIT_BOUND_S, f'SIGINT: exit {code} after {secs:.2f} s\n{out}'


def _rpy(R):
    from ik_core.geometry import matrix_to_xyz_fixed

    return matrix_to_xyz_fixed(R)


def _answer(client, stamp, expected):
    assert spin_until(
        client.executor,
        lambda: (
            sum(m.header.stamp.sec == stamp for m in client.solutions) >= expected
            and any(m.header.stamp.sec == stamp for m in client.chosen)
        ),
        15.0,
    )
    spin_until(client.executor, lambda: False, 0.1)
    return np.array([list(m.position) for m in client.solutions if m.header.stamp.sec == stamp])


def test_a_held_value_in_radians_gives_the_branches_for_it(node_panda):
    chain = load_urdf(URDF)
    T = chain.fk(Q)
    want = solve(chain, T, fixed_joints={'joint7': 0.6})
    stamp = node_panda.send_pose(T)
    got = _answer(node_panda, stamp, want.count)
    assert (
        got.shape[1] == 7
        and np.all(got[:, 6] == 0.6)
        and _same(got, want.q)
        and _same(want.q, got)
    )
    assert any(np.allclose(b, Q, atol=1e-6) for b in got)
    assert spin_until(
        node_panda.executor,
        lambda: node_panda.latest_values().get('redundancy') == 'joint7 at 0.6 rad (set)',
        3.0,
    )


def test_current_takes_the_held_joint_from_joint_states(node_panda):
    assert node_panda.set_param('redundancy.value', 'current') == (True, '')
    chain = load_urdf(URDF)
    q = Q.copy()
    q[6] = -0.9
    assert node_panda.wait_reference(q, chain.joint_names)
    T = chain.fk(q)
    want = solve(chain, T, fixed_joints={'joint7': -0.9})
    stamp = node_panda.send_pose(T)
    got = _answer(node_panda, stamp, want.count)
    assert (
        np.all(got[:, 6] == -0.9)
        and _same(got, want.q)
        and any(np.allclose(b, q, atol=1e-6) for b in got)
    )


def test_a_joint_that_cannot_be_held_is_refused_with_the_reason(node_panda):
    ok, reason = node_panda.set_param('redundancy.joint', 'joint9')
    assert not ok and 'is not a joint of the chain' in reason
    ok, reason = node_panda.set_param('redundancy.value', 'high')
    assert not ok and 'must be "current" or a finite number' in reason
    assert node_panda.set_param('redundancy.joint', 'joint5') == (True, '')
    assert node_panda.set_param('redundancy.joint', 'joint7') == (True, '')


def test_a_held_value_outside_its_joints_limits_is_refused_also_when_the_joint_changes(
    node_panda,
):
    ok, reason = node_panda.set_param('redundancy.value', 5.0)  # joint7: ±2.8973
    assert not ok and 'outside the limits' in reason and "'joint7'" in reason
    assert node_panda.set_params([('redundancy.value', -1.0)]) == (True, '')
    ok, reason = node_panda.set_param('redundancy.joint', 'joint6')  # [-0.0175, 3.7525]
    assert not ok and 'outside the limits' in reason and "'joint6'" in reason
    both = [('redundancy.joint', 'joint6'), ('redundancy.value', -1.0)]
    ok, reason = node_panda.set_params(both)
    assert not ok and 'outside the limits' in reason
    both = [('redundancy.joint', 'joint5'), ('redundancy.value', -1.0)]
    assert node_panda.set_params(both) == (True, '')
    ok, reason = node_panda.set_params([('joint_limits.joint5', [0.0, 1.0])])
    assert not ok and 'outside the limits' in reason  # the held -1.0 would leave the new limits
    both = [('joint_limits.joint5', [-1.5, 1.0]), ('redundancy.value', 0.5)]
    assert node_panda.set_params(both) == (True, '')
    assert spin_until(
        node_panda.executor,
        lambda: node_panda.latest_values().get('redundancy') == 'joint5 at 0.5 rad (set)',
        3.0,
    )
    lo, hi = load_urdf(URDF).limits[4].tolist()
    restore = [
        ('joint_limits.joint5', [lo, hi]),
        ('redundancy.joint', 'joint7'),
        ('redundancy.value', 0.6),
    ]
    assert node_panda.set_params(restore) == (True, '')


def test_a_held_middle_joint_follows_the_current_value_of_each_joint_state(node_panda):
    """joint3 held at the robot's current value: a new value every target (MiddleHold)."""
    chain = load_urdf(URDF)
    held = [('redundancy.joint', 'joint3'), ('redundancy.value', 'current')]
    assert node_panda.set_params(held) == (True, '')
    for k, v in enumerate((0.2, -0.7, 1.1)):
        q = Q.copy()
        q[2] = v
        assert node_panda.wait_reference(q, chain.joint_names)
        T = chain.fk(q)
        want = solve(chain, T, fixed_joints={'joint3': v})
        stamp = node_panda.send_pose(T)
        got = _answer(node_panda, stamp, want.count)
        assert np.all(got[:, 2] == v) and _same(got, want.q), k
        assert any(np.allclose(b, q, atol=1e-6) for b in got), k
    restore = [('redundancy.joint', 'joint7'), ('redundancy.value', 0.6)]
    assert node_panda.set_params(restore) == (True, '')
