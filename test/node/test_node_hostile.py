"""
Send every field of every subscribed message type at its extremes.

The node refuses what it must, counts it, keeps its logs and diagnostics short, and still
answers a valid target afterwards.
"""

from geometry_msgs.msg import PointStamped, PoseStamped
from ik_core.presets import preset
from nav_msgs.msg import Path
import numpy as np
import pytest
from rclpy.qos import QoSProfile, ReliabilityPolicy
from rclpy.serialization import serialize_message
from sensor_msgs.msg import JointState

from .hostile_messages import (
    joint_state,
    path,
    point_target,
    pose_target,
    variants,
    whole_message_cases,
)
from .ros_helpers import Client, NodeProcess, spin_until

SEED = (1.7018, 0.0164, 1.8294)
NAMES = ['joint1', 'joint2', 'joint3']
MAX_POSES = 1000
LONGEST_LINE = 5000  # characters: 1 MB frame ids and names are sent, none may be echoed whole


@pytest.fixture(scope='module')
def hostile(ros_context):
    proc = NodeProcess('ik_hostile', [('trajectory.max_poses', str(MAX_POSES))])
    client = Client(ros_context, 'ik_hostile')
    if not client.wait_connected():
        pytest.fail(proc.stop()[2])
    qos = QoSProfile(depth=1000, reliability=ReliabilityPolicy.RELIABLE)
    client.pubs = {
        kind: client.node.create_publisher(kind, topic, qos)
        for kind, topic in (
            (PointStamped, '/ik_hostile/target'),
            (PoseStamped, '/ik_hostile/target_pose'),
            (Path, '/ik_hostile/path'),
            (JointState, '/joint_states'),
        )
    }
    assert spin_until(
        client.executor, lambda: all(p.get_subscription_count() for p in client.pubs.values())
    )
    yield proc, client
    client.destroy()
    proc.stop()


def counters(client, fresh=False):
    """Return the node's counters in its last /diagnostics; ``fresh``: in the next one (1 Hz)."""
    if fresh:
        n0 = len(client.diagnostics)
        assert spin_until(client.executor, lambda: len(client.diagnostics) > n0, 5.0)
    return {k: int(v) for k, v in client.latest_values().items() if v.isdigit()}


def wait_counts(client, keys, at_least, timeout=30.0):
    """Spin until the node's counters whose key passes ``keys`` add up to ``at_least``."""

    def total():
        return sum(v for k, v in counters(client).items() if keys(k))

    spin_until(client.executor, lambda: total() >= at_least, timeout)
    return total()


def answered_after(client):
    ans = client.answer(client.send_point(SEED), timeout=10.0)
    return ans is not None and len(ans[0]) == 4


def test_extreme_targets_are_refused_or_answered_and_the_node_goes_on(hostile):
    proc, client = hostile
    cases = list(variants(point_target(SEED))) + list(variants(pose_target(SEED)))
    before = counters(client, fresh=True).get('targets_received', 0)
    for kind in (PointStamped, PoseStamped):  # undecodable bytes: the middleware drops them
        client.pubs[kind].publish(b'\x00\x01\x00\x00\xff\xff\xff\xff')
    for _, msg in cases:
        client.pubs[type(msg)].publish(msg)
    got = wait_counts(client, lambda k: k == 'targets_received', before + len(cases))
    assert got == before + len(cases), (got, before, len(cases))
    c = counters(client)
    for reason in ('not finite', 'zero quaternion', 'unknown frame', 'pose on a short arm'):
        assert c.get(f'rejected: {reason}', 0) > 0, (reason, c)
    assert answered_after(client) and proc.proc.poll() is None


def test_extreme_paths_are_refused_whole_with_a_reason(hostile):
    proc, client = hostile
    points = preset('custom_3r_arc', 4).points
    cases = list(variants(path(points))) + [
        (w, m) for w, m in whole_message_cases(NAMES, points) if isinstance(m, Path)
    ]
    good = serialize_message(path(points))
    garbage = [
        good[: len(good) // 2],
        good[:16] + b'\xff\xff\xff\xff' + good[20:],
        b'\x00\x01\x00\x00' + b'\x07' * 9,
    ]
    counters(client, fresh=True)
    outcomes = 0
    for what, msg in cases + [(f'garbage {i}', g) for i, g in enumerate(garbage)]:
        n_traj = len(client.trajectories)
        base = sum(v for k, v in counters(client).items() if k.startswith('paths rejected: '))

        def answered(n_traj=n_traj, base=base):
            rejected = counters(client).items()
            return len(client.trajectories) > n_traj or (
                sum(v for k, v in rejected if k.startswith('paths rejected: ')) > base
            )

        # a message may be lost on its way: sent again after 5 s without an answer
        for _ in range(4):
            client.pubs[Path].publish(msg)
            done = spin_until(client.executor, answered, 5.0)
            if done:
                break
        assert done, what
        outcomes += 1
    c = counters(client)
    for reason in (
        'bad stamps',
        'zero quaternion',
        'not finite',
        'too long',
        'empty',
        'malformed',
        'unknown frame',
    ):
        assert c.get(f'paths rejected: {reason}', 0) > 0, (reason, c)
    assert outcomes == len(cases) + len(garbage)
    assert answered_after(client) and proc.proc.poll() is None


def test_extreme_joint_states_are_counted_and_never_become_the_reference(hostile):
    proc, client = hostile
    base = joint_state(NAMES, [0.1, 0.2, 0.3])
    cases = list(variants(base, {'name': 'joint1'})) + [
        (w, m) for w, m in whole_message_cases(NAMES, [SEED]) if isinstance(m, JointState)
    ]

    def seen(k):
        return k == 'joint_states_used' or k.startswith(
            ('joint_states rejected: ', 'joint_states ignored: ')
        )

    before = sum(v for k, v in counters(client, fresh=True).items() if seen(k))
    for _, msg in cases:
        client.pubs[JointState].publish(msg)
    assert wait_counts(client, seen, before + len(cases)) == before + len(cases)
    c = counters(client)
    for key in (
        'rejected: duplicate names',
        'rejected: length mismatch',
        'rejected: not finite',
        'rejected: out of range',
        'ignored: no positions',
        'ignored: other joints',
    ):
        assert c.get(f'joint_states {key}', 0) > 0, (key, c)
    # a valid joint state far from the lecture target's default choice: the next answer follows
    # it, so the refused ones before it did not stick
    far = np.radians([178.0, -147.0, -61.0])
    assert client.wait_reference(far, NAMES)
    _, chosen = client.answer(client.send_point(SEED))
    assert np.allclose(np.degrees(chosen), (178.403, -147.533, -61.149), atol=2e-3)
    assert proc.proc.poll() is None


def test_the_log_and_the_diagnostics_stay_short(hostile):
    proc, client = hostile
    assert spin_until(client.executor, lambda: False, 1.5) or True  # one more 1 Hz status
    status = client.diagnostics[-1]
    assert len(status.message) + sum(len(kv.key) + len(kv.value) for kv in status.values) < 20_000
    code, _, out = proc.stop()
    assert code == 0, out[-3000:]
    assert 'Traceback' not in out and 'internal error' not in out, out[-3000:]
    longest = max(out.splitlines(), key=len)
    assert len(longest) < LONGEST_LINE, longest[:300]
    assert 'refused' in out and 'not answered' in out and 'path not solved' in out
