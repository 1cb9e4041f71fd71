"""
What a client relies on, on a real graph.

One answer and one status per target, parameters taken as a set, own answers never taken as the
robot's state, dropped targets counted, bounded text.
"""

import time

from diagnostic_msgs.msg import DiagnosticStatus
from ik_core import load_urdf, solve
import numpy as np
import pytest
from rclpy.qos import QoSProfile, ReliabilityPolicy
from trajectory_msgs.msg import JointTrajectory

from .ros_helpers import Client, EXIT_BOUND_S, NodeProcess, REPO, spin_until, start_ups

SEED = (1.7018, 0.0164, 1.8294)
URDF = REPO / 'urdf' / 'custom_3R_new.urdf'


@pytest.fixture(scope='module')
def echo_node(ros_context):
    """Return (process, client) of a node whose joint-state output is its input; small queues."""
    # its output and its input on one topic, as with -r ~/joint_states:=/joint_states, but away
    # from the /joint_states of the other tests' nodes
    remaps = ['-r', '~/joint_states:=/ik_echo_states', '-r', 'joint_states:=/ik_echo_states']
    proc = NodeProcess('ik_echo', [('qos.depth', '50')], extra_args=remaps)
    client = Client(ros_context, 'ik_echo', joint_states_topic='/ik_echo_states')
    if not client.wait_connected(SEED):
        pytest.fail(f'ik_echo did not answer:\n{proc.stop()[2]}')
    yield proc, client
    client.destroy()
    code, secs, out = proc.stop()
    assert code == 0 and secs < EXIT_BOUND_S, out


@pytest.fixture(scope='module')
def listener(echo_node):
    """Return the echo node's client, recording its ``~/answer`` and ``~/status`` too."""
    client = echo_node[1]
    qos = QoSProfile(depth=100, reliability=ReliabilityPolicy.RELIABLE)
    answers, statuses = [], []
    subs = [
        client.node.create_subscription(JointTrajectory, '/ik_echo/answer', answers.append, qos),
        client.node.create_subscription(
            DiagnosticStatus, '/ik_echo/status', statuses.append, qos
        ),
    ]
    assert spin_until(client.executor, lambda: all(s.get_publisher_count() for s in subs))
    client.answers, client.statuses = answers, statuses
    yield client


def _of(client, stamp, kind='answer'):
    """Return the ~/answer and the ~/status of the target with this stamp."""
    assert spin_until(
        client.executor,
        lambda: any(m.header.stamp.sec == stamp for m in client.answers)
        and any(_values(st).get('stamp') == f'{stamp}.000000000' for st in client.statuses),
    ), 'no answer or status'
    answer = next(m for m in client.answers if m.header.stamp.sec == stamp)
    status = next(st for st in client.statuses if _values(st).get('stamp') == f'{stamp}.000000000')
    return answer, status


def _values(status):
    return {kv.key: kv.value for kv in status.values}


def test_one_answer_and_one_status_per_target_the_chosen_branch_first(listener):
    chain = load_urdf(URDF)
    stamp = listener.send_point(SEED)
    answer, status = _of(listener, stamp)
    _, chosen = listener.answer(stamp)
    assert list(answer.joint_names) == chain.joint_names and len(answer.points) == 4
    assert np.allclose(answer.points[0].positions, chosen)
    want = solve(chain, np.array(SEED)).q
    for p in answer.points:
        assert np.min(np.max(np.abs(want - np.array(p.positions)), axis=1)) < 1e-9
    v = _values(status)
    assert status.level == b'\x00' and status.message == '4 branches'
    assert v['branches'] == '4' and v['solver'] == 'pieper' and v['frame_id'] == ''
    assert float(v['max_residual']) < 1e-6 and v['reason'] == ''
    far = listener.send_point((10.0, 10.0, 10.0))
    answer, status = _of(listener, far)
    assert len(answer.points) == 0 and status.level == b'\x02'
    assert 'unreachable' in status.message and _values(status)['branches'] == '0'
    assert _values(status)['reason'] == 'unreachable'  # from the reason's code


def test_a_path_has_one_status_and_a_singular_step_follows_singular_policy(listener):
    from ik_core.presets import preset

    points = preset('custom_3r_arc', 10).points
    stamp = listener.send_path(points)
    assert listener.trajectory(stamp) is not None
    assert spin_until(
        listener.executor,
        lambda: any(
            st.name.endswith('path') and _values(st)['stamp'] == f'{stamp}.000000000'
            for st in listener.statuses
        ),
    )
    st = next(s for s in listener.statuses if _values(s).get('stamp') == f'{stamp}.000000000')
    assert st.level in (b'\x00', b'\x01') and _values(st)['steps'] == str(len(points))
    # a point on the joint-1 axis (test_node's singular target) in the middle
    from test.core.test_pieper_degenerate import custom_3r_dh

    s3 = -1.25 / 1.5
    th3 = np.arcsin(s3)
    F1, F2 = 2 + 1.5 * np.cos(th3), 0.75
    th2 = np.arctan2(F2, F1) + np.arccos(-1.0 / np.hypot(F1, F2))
    singular = custom_3r_dh(1.0).fk_position([0.0, th2, th3])
    path = np.array([points[0], singular, points[0]])
    stamp = listener.send_path(path)
    assert spin_until(
        listener.executor,
        lambda: any(_values(s).get('stamp') == f'{stamp}.000000000' for s in listener.statuses),
    )
    st = next(s for s in listener.statuses if _values(s).get('stamp') == f'{stamp}.000000000')
    assert st.level == b'\x02' and 'singular' in st.message and 'steps 1' in st.message
    assert not any(t.header.stamp.sec == stamp for t in listener.trajectories)


def test_limits_and_the_held_value_are_checked_as_one_set(listener):
    client = listener
    stamp = client.send_point(SEED)
    assert len(client.answer(stamp)[0]) == 4
    ok, reason = client.set_param('joint_limits.joint1', [-1.0, 1.0])
    assert ok, reason
    stamp = client.send_point(SEED)
    branches, _ = client.answer(stamp)
    assert len(branches) == 2 and all(-1.0 <= b[0] <= 1.0 for b in branches)
    lo, hi = load_urdf(URDF).limits[0].tolist()
    for bad in ([lo - 0.1, 0.0], [0.5, -0.5], [float('nan'), 1.0], [0.0] * 100_000, [1.0]):
        ok, reason = client.set_param('joint_limits.joint1', bad)
        assert not ok and len(reason) < 1100 and '\n' not in reason, reason
        assert 'internal' not in reason and 'Traceback' not in reason
    ok, reason = client.set_param('joint_limits.joint1', 'wide')
    assert not ok  # rclpy refuses the type
    assert client.set_param('joint_limits.joint1', [lo, hi]) == (True, '')
    stamp = client.send_point(SEED)
    assert len(client.answer(stamp)[0]) == 4


@pytest.mark.parametrize(
    'name, value, words',
    [
        ('tool_orientation_rpy', [0.1] * 100_000, 'needs 3 numbers, got 100000'),
        ('solver', 'x' * 100_000, 'unknown solver'),
        ('position_tolerance', float('nan'), 'position_tolerance'),
        ('redundancy.value', 'high', 'must be "current"'),
    ],
)
def test_hostile_parameter_values_are_refused_in_one_short_line(listener, name, value, words):
    client = listener
    ok, reason = client.set_param(name, value)
    assert not ok and words in reason and len(reason) < 1100 and '\n' not in reason, reason
    assert 'internal error' not in reason


def _taken(client):
    """Return how many targets the node received or counted as dropped."""
    v = client.latest_values()
    return int(v.get('targets_received', 0)) + int(v.get('targets_dropped', 0))


def _burst(client, points, pause):
    """Send ``points``; wait until every one is received or counted dropped."""
    spin_until(client.executor, lambda: False, 1.2)  # a diagnostics period: the count settles
    before = _taken(client)
    for p in points:
        client.send_point(p)
        if pause:
            time.sleep(pause)
    assert spin_until(client.executor, lambda: _taken(client) >= before + len(points), 30.0), {
        k: x for k, x in client.latest_values().items() if k.startswith('targets')
    }
    spin_until(client.executor, lambda: False, 1.2)
    return _taken(client) - before


def test_own_answers_coming_back_on_joint_states_are_never_the_robot_state(echo_node):
    from ik_core.paths import sample_line

    _, client = echo_node
    _burst(client, sample_line(SEED, [1.8, 0.3, 1.7], 600), 0.001)  # 1 kHz
    v = client.latest_values()
    assert int(v.get('joint_states ignored: own output', 0)) > 0, v
    assert 'joint_states_used' not in v, v
    assert v['reference'] != 'external joint_states'


def test_targets_lost_in_a_full_queue_are_counted(echo_node):
    _, client = echo_node
    gaps = int(client.latest_values().get('targets_dropped_sequence_gaps', 0))
    # far faster than answered: the node's 50-deep queue overflows; each one is taken or counted
    assert _burst(client, [SEED] * 3000, 0.0) == 3000
    assert int(client.latest_values()['targets_dropped_sequence_gaps']) > gaps


def test_targets_lost_from_several_publishers_are_counted(echo_node):
    from geometry_msgs.msg import PointStamped

    _, client = echo_node
    pubs = [client.node.create_publisher(PointStamped, '/ik_echo/target', 10) for _ in range(3)]
    try:
        assert spin_until(client.executor, lambda: all(p.get_subscription_count() for p in pubs))

        def send(pub):
            msg = PointStamped()
            msg.header.stamp.sec = client._next_stamp()
            msg.point.x, msg.point.y, msg.point.z = SEED
            pub.publish(msg)

        before = _taken(client)
        for pub in pubs:  # each publisher's first target taken: its count starts at 1
            send(pub)
        assert spin_until(client.executor, lambda: _taken(client) >= before + 3, 10.0)
        before = _taken(client)
        # three publishers in turn, far faster than answered: the 50-deep queue overflows
        for _ in range(1000):
            for pub in pubs:
                send(pub)
        spin_until(client.executor, lambda: _taken(client) >= before + 3000, 30.0)
        spin_until(client.executor, lambda: False, 1.2)
        v = client.latest_values()
        assert abs(_taken(client) - before - 3000) <= 30, v
        assert int(v['targets_dropped']) > 0 and 'publishers' in v['targets_dropped_estimated']
    finally:
        for pub in pubs:
            client.node.destroy_publisher(pub)


def test_a_second_node_of_the_same_name_warns_at_start_up(echo_node):
    import selectors

    twin = NodeProcess('ik_echo', [('qos.depth', '50')])
    sel = selectors.DefaultSelector()
    sel.register(twin.proc.stdout, selectors.EVENT_READ)
    seen, deadline = '', time.monotonic() + 30.0
    while 'on the graph' not in seen and time.monotonic() < deadline:
        if sel.select(timeout=0.5):
            line = twin.proc.stdout.readline()
            if not line:
                break
            seen += line
    code, _, out = twin.stop()
    assert code == 0 and 'other node(s) named /ik_echo on the graph' in seen + out, (seen, out)


def _many_links_urdf(path, links):
    joint = (
        '<joint name="j1" type="revolute"><parent link="base"/><child link="l1"/>'
        '<axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>'
    )
    extra = ''.join(f'<link name="loose_{i}"/>' for i in range(links))
    path.write_text(f'<robot name="r"><link name="base"/><link name="l1"/>{extra}{joint}</robot>')
    return str(path)


def test_every_echoed_list_and_name_stays_short_in_the_log(tmp_path):
    roots = _many_links_urdf(tmp_path / 'roots.urdf', 100_000)
    leaves = tmp_path / 'leaves.urdf'
    kids = ''.join(
        f'<link name="leaf_{i}"/><joint name="f{i}" type="fixed"><parent link="base"/>'
        f'<child link="leaf_{i}"/></joint>'
        for i in range(20_000)
    )
    leaves.write_text(f'<robot name="r"><link name="base"/>{kids}</robot>')
    params = tmp_path / 'params.yaml'
    params.write_text(
        'ik_node:\n  ros__parameters:\n    tool_orientation_rpy: ['
        + ', '.join(['0.1'] * 100_000)
        + ']\n'
    )
    solver = tmp_path / 'solver.yaml'
    solver.write_text('ik_node:\n  ros__parameters:\n    solver: ' + 'x' * 100_000 + '\n')
    cases = [
        ['--ros-args', '-p', f'urdf_path:={roots}'],
        ['--ros-args', '-p', f'urdf_path:={leaves}'],
        ['--ros-args', '-p', f'urdf_path:={roots}', '-p', 'base_link:=' + 'b' * 5000],
        ['--ros-args', '--params-file', str(params)],
        ['--ros-args', '--params-file', str(solver)],
    ]
    for (code, log), args in zip(start_ups(cases), cases):
        assert code == 1, log
        assert max(len(line) for line in log.splitlines()) < 1500, (args[:3], len(log))
