"""
Paths through the node.

Nav_msgs/Path → JointTrajectory, PointStamped streams, and their reports.
"""

from ik_core import load_urdf
from ik_core.experiments import dq_paper
from ik_core.presets import preset
import numpy as np

from .ros_helpers import REPO, spin_until

# the paper's line with 50 steps per segment moves no joint more than this per step
LINE_STEP_BOUND_DEG = 10.0


def test_paper_line_as_a_path_and_as_a_50hz_stream_give_the_same_joints(node_dq):
    chain = load_urdf(REPO / 'urdf' / 'dq_6r.urdf')
    line = preset('dq_paper_line')
    # home: the paper holds it
    assert node_dq.set_param('tool_orientation_rpy', [0.0, 0.0, 0.0])[0]
    q0 = np.array([0.0, -0.5, 0.9, 0.0, 0.5, 0.0])
    assert node_dq.wait_reference(q0, chain.joint_names)
    traj = node_dq.trajectory(node_dq.send_path(line.points, np.eye(3)))
    assert traj is not None, node_dq.latest_values()
    Q = np.array([p.positions for p in traj.points])
    assert Q.shape == (101, 6) and list(traj.joint_names) == chain.joint_names
    assert np.max(np.linalg.norm(chain.fk_position(Q) - line.points, axis=1)) < 1e-9
    assert np.degrees(np.max(np.abs(np.diff(Q, axis=0)))) < LINE_STEP_BOUND_DEG
    times = [p.time_from_start.sec + 1e-9 * p.time_from_start.nanosec for p in traj.points]
    # trajectory.rate_hz when the Path has no times
    assert np.allclose(times, np.arange(101) / 50.0)
    assert len(traj.points[3].velocities) == 6
    assert spin_until(
        node_dq.executor, lambda: node_dq.latest_values().get('path_steps_solved') == '101', 5.0
    )
    assert node_dq.latest_values()['path_jumps'] == ''
    # the same line as a 50 Hz PointStamped stream, from the same reference
    assert node_dq.wait_reference(q0, chain.joint_names)
    stamps = []
    for p in line.points:
        stamps.append(node_dq.send_point(p))
        spin_until(node_dq.executor, lambda: False, 0.02)  # 50 Hz
    assert spin_until(
        node_dq.executor,
        lambda: any(m.header.stamp.sec == stamps[-1] for m in node_dq.chosen),
        10.0,
    )
    by_stamp = {m.header.stamp.sec: np.array(m.position) for m in node_dq.chosen}
    S = np.array([by_stamp[s] for s in stamps])
    assert np.allclose(S, Q, atol=1e-9)


def test_paper_arc_reports_exactly_the_unreachable_steps(node_dq):
    arc = preset('dq_paper_arc')
    _, runs = dq_paper.run_experiment()
    expected = [i for i, _ in next(r for r in runs if r.name == 'paper_arc').report.unreachable]
    assert expected == list(
        range(6, 51)
    )  # the end is out of reach (docs/reference_cases.md); steps 0-5 are not
    n0 = len(node_dq.trajectories)
    node_dq.send_path(arc.points, arc.orientation)
    assert spin_until(
        node_dq.executor,
        lambda: any(
            kv.key == 'path_unreachable_steps' and kv.value == '6-50'
            for st in node_dq.diagnostics[-3:]
            for kv in st.values
        ),
        10.0,
    )
    vals = node_dq.latest_values()
    assert vals['path_steps_solved'] == '6' and 'unreachable' in vals['path_unreachable_reason']
    assert len(node_dq.trajectories) == n0  # no trajectory with holes


def test_custom_3r_arc_names_the_branch_merge(node_3r):
    arc = preset('custom_3r_arc')
    stamp = node_3r.send_path(arc.points)
    traj = node_3r.trajectory(stamp)
    assert traj is not None and len(traj.points) == 51
    assert spin_until(
        node_3r.executor,
        lambda: node_3r.latest_values().get('path_count_changes') == '4: 4->2',
        5.0,
    ), node_3r.latest_values()


def test_ik_stream_client_against_the_node(node_3r):
    from pathlib import Path
    import re
    import subprocess
    import sys

    exe = str(Path(sys.executable).parent / 'ik_stream')
    r = subprocess.run(
        [exe, '--preset', 'custom_3r_arc', '--rate', '200', '--quiet'],
        capture_output=True,
        text=True,
        timeout=60,
    )
    assert '51/51 steps answered' in r.stdout, r.stdout + r.stderr
    # the merge at step 4 forces a branch change
    assert 'jumps at [4' in r.stdout and r.returncode == 1
    # radians, as the node publishes them, unless --degrees
    assert re.search(r'largest joint step \d+\.\d{5} rad,', r.stdout), r.stdout
    r = subprocess.run(
        [
            exe,
            'line',
            '--from',
            '1.7018',
            '0.0164',
            '1.8294',
            '--to',
            '1.8',
            '0.0',
            '1.9',
            '--steps',
            '10',
            '--jump',
            '90',
            '--degrees',
            '--quiet',
        ],
        capture_output=True,
        text=True,
        timeout=60,
    )
    assert r.returncode == 0 and '11/11 steps answered' in r.stdout, r.stdout + r.stderr
    assert re.search(r'largest joint step \d+\.\d{3} deg,', r.stdout), r.stdout
    r = subprocess.run(
        [
            exe,
            'line',
            '--from',
            '1.7018',
            '0.0164',
            '1.8294',
            '--to',
            '30',
            '0',
            '0',
            '--steps',
            '5',
            '--as-path',
            '--quiet',
        ],
        capture_output=True,
        text=True,
        timeout=60,
    )
    assert r.returncode == 1 and 'no trajectory: error: path not followable' in r.stdout, (
        r.stdout + r.stderr
    )
    r = subprocess.run(
        [exe, '--node', 'nobody', '--preset', 'custom_3r_arc', '--timeout', '1'],
        capture_output=True,
        text=True,
        timeout=60,
    )
    assert r.returncode == 2 and "no ik_node named 'nobody'" in r.stderr


def test_path_times_come_from_the_pose_stamps(node_3r):
    arc = preset('custom_3r_arc', 10)
    times = np.cumsum(np.r_[0.0, np.full(10, 0.25)])  # 4 Hz, not trajectory.rate_hz
    traj = node_3r.trajectory(node_3r.send_path(arc.points, times=times))
    assert traj is not None
    got = [p.time_from_start.sec + 1e-9 * p.time_from_start.nanosec for p in traj.points]
    assert np.allclose(got, times, atol=1e-6)
    Q = np.array([p.positions for p in traj.points])
    V = np.array([p.velocities for p in traj.points])
    assert np.allclose(V[1:-1], (Q[2:] - Q[:-2]) / 0.5, atol=1e-9)  # central differences


def test_sensor_data_qos_takes_best_effort_streams(ros_context):
    from rclpy.qos import qos_profile_sensor_data

    from .ros_helpers import Client, NodeProcess

    proc = NodeProcess('ik_qos', params=[('qos.sensor_data', 'true')])
    client = Client(ros_context, 'ik_qos', target_qos=qos_profile_sensor_data)
    try:
        # the probe is offered until answered: best effort may drop one
        assert client.wait_connected(), proc.stop()[2]
        ans = client.answer(client.send_point((1.7018, 0.0164, 1.8294)), timeout=5.0)
        if ans is None:  # best effort: a sample may be lost; one retry
            ans = client.answer(client.send_point((1.7018, 0.0164, 1.8294)), timeout=5.0)
        assert ans is not None and len(ans[0]) == 4
    finally:
        client.destroy()
        code, _, out = proc.stop()
        assert code == 0, out


ANSWER_SLACK_S = 0.5


def test_points_sent_during_a_20000_pose_path_are_answered_before_its_trajectory(ros_context):
    """A path is solved off the thread that answers points; one over max_poses is refused."""
    import time

    from ik_core.paths import sample_line

    from .ros_helpers import Client, NodeProcess

    chain = load_urdf(REPO / 'urdf' / 'custom_3R_new.urdf')
    proc = NodeProcess('ik_longpath')
    client = Client(ros_context, 'ik_longpath')
    try:
        assert client.wait_connected(), proc.stop()[2]
        points = sample_line((1.7018, 0.0164, 1.8294), (1.8, 0.0, 1.9), 19_999)
        path_stamp = client.send_path(points)
        path_sent = time.monotonic()
        sent = {}
        arrived = {}
        traj_at = []
        while not traj_at and len(sent) < 2000:
            s = client.send_point(points[len(sent) * 7 % len(points)])
            sent[s] = time.monotonic()
            deadline = time.monotonic() + 0.02
            while time.monotonic() < deadline:
                client.executor.spin_once(timeout_sec=0.005)
                for m in client.chosen:
                    arrived.setdefault(m.header.stamp.sec, time.monotonic())
                if not traj_at and any(
                    t.header.stamp.sec == path_stamp for t in client.trajectories
                ):
                    traj_at.append(time.monotonic())
        assert traj_at, 'no trajectory'
        assert spin_until(
            client.executor, lambda: set(sent) <= {m.header.stamp.sec for m in client.chosen}, 10.0
        )
        for m in client.chosen:
            arrived.setdefault(m.header.stamp.sec, time.monotonic())
        first = min(sent)
        assert arrived[first] < traj_at[0], 'the first point waited for the path'
        # points sent at least ANSWER_SLACK_S before the trajectory: a point's answer takes
        # ~1 ms on a quiet machine, but up to a few 100 ms while the other test worker loads it
        during = [s for s in sent if sent[s] < traj_at[0] - ANSWER_SLACK_S]
        if traj_at[0] - path_sent > 2 * ANSWER_SLACK_S:  # a path that took a while: points were
            assert len(during) >= 3  # sent all along
        # a quiet machine solves and sends the path in ~0.1 s: then only the first point is
        # sure to have been sent while the path was on its thread
        during = during or [first]
        # a node that queued points behind the path would answer none of them before its
        # trajectory; under the other test worker's load a single answer may still be late
        late = sorted(
            (round(arrived[s] - traj_at[0], 3), round(traj_at[0] - sent[s], 3))
            for s in during
            if arrived[s] >= traj_at[0]
        )
        assert len(late) <= len(during) // 4, (
            f'answered after the trajectory, sent before it (s): {late[:5]}; the path took '
            f'{traj_at[0] - path_sent:.2f} s, {len(during)} points sent during it'
        )
        worst = max(arrived[s] - sent[s] for s in during)
        assert worst < 5.0  # a generous bound; bench/path_and_points.py measures the figure
        print(
            f'\n{len(during)} points sent during the path, the slowest answered in '
            f'{worst * 1e3:.1f} ms'
        )
        traj = client.trajectory(path_stamp)
        Q = np.array([p.positions for p in traj.points])
        assert Q.shape == (20_000, 3)
        assert np.max(np.linalg.norm(chain.fk_position(Q[::997]) - points[::997], axis=1)) < 1e-6
        n0 = len(client.diagnostics)
        client.send_path(np.vstack([points, points[-1:]]))  # 20001 poses
        too_long = 'more than trajectory.max_poses (20000)'
        assert spin_until(
            client.executor,
            lambda: any(too_long in st.message for st in client.diagnostics[n0:]),
            15.0,
        )
        assert client.answer(client.send_point(points[0])) is not None
    finally:
        client.destroy()
        code, _, out = proc.stop()
    assert code == 0, out
    assert 'Traceback' not in out and 'internal error' not in out, out
