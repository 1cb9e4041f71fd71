"""
Message-level fuzz of the node's edge (ik_node.validation, ik_node.cdr), without a ROS graph.

Hypothesis draws messages of every subscribed kind with extreme values
(hostile_messages' strategies) and checks, for each: only ``MessageError``
(or the session's reasons) comes out, never another exception; what is
accepted is what the message says (finite positions, unit quaternions made
rotations, stamps made times); the serialized path read by ik_node.cdr is
the message rclpy decodes; any byte string given as a Path either reads or is
refused as malformed.  Derandomized (~10 s); ``IK_FUZZ_LONG=1`` for 5000
random examples a test.
"""

import os

from hypothesis import assume, given, HealthCheck, settings
from hypothesis import strategies as st
from ik_core import load_urdf
from ik_core.geometry import quat_to_matrix
from ik_core.session import IkSession, REFERENCE_IGNORED, REFERENCE_REFUSED
from ik_node import cdr
from ik_node import validation as val
from nav_msgs.msg import Path
import numpy as np
import pytest
from rclpy.serialization import deserialize_message, serialize_message
from trajectory_msgs.msg import JointTrajectory

from .hostile_messages import joint_state_message, path_message, point_stamped, pose_stamped
from .ros_helpers import REPO

settings.register_profile(
    'msg_default',
    max_examples=150,
    derandomize=True,
    deadline=None,
    database=None,
    suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large],
)
settings.register_profile(
    'msg_long', max_examples=5000, deadline=None, suppress_health_check=list(HealthCheck)
)
PROFILE = settings.get_profile(
    'msg_long' if os.environ.get('IK_FUZZ_LONG') == '1' else 'msg_default'
)
NAMES = ['joint1', 'joint2', 'joint3']


@pytest.fixture(scope='module')
def session():
    return IkSession(load_urdf(REPO / 'urdf' / 'custom_3R_new.urdf'))


def is_rotation(R):
    return np.allclose(R.T @ R, np.eye(3), atol=1e-12) and np.isclose(
        np.linalg.det(R), 1.0, atol=1e-12
    )


@settings(PROFILE)
@given(point_stamped())
def test_point_targets_are_finite_or_refused(msg):
    p = np.array([msg.point.x, msg.point.y, msg.point.z])
    try:
        frame, got = val.point_target(msg)
    except val.MessageError as e:
        assert not np.all(np.isfinite(p)) and 'must be three finite numbers' in str(e)
        return
    assert np.array_equal(got, p) and frame == msg.header.frame_id


@settings(PROFILE)
@given(pose_stamped())
def test_pose_targets_are_rigid_or_refused_in_their_own_words(msg):
    o, p = msg.pose.orientation, msg.pose.position
    q = np.array([o.x, o.y, o.z, o.w])
    pos = np.array([p.x, p.y, p.z])
    try:
        frame, T = val.pose_target(msg)
    except val.MessageError as e:
        text = str(e)
        if not np.all(np.isfinite(pos)):
            assert 'position must be three finite numbers' in text
        elif not np.all(np.isfinite(q)):
            assert 'quaternion not finite' in text and 'zero' not in text
        else:
            assert np.all(q == 0) and 'zero quaternion' in text and 'NaN' not in text
        return
    assert np.all(np.isfinite(q)) and np.any(q != 0) and np.all(np.isfinite(pos))
    assert is_rotation(T[:3, :3]) and np.array_equal(T[:3, 3], pos)
    big = q / np.max(np.abs(q))  # the same rotation, computed the plain way on a safe scale
    assert np.allclose(T[:3, :3], quat_to_matrix(big / np.linalg.norm(big)), atol=1e-12)


@settings(PROFILE)
@given(path_message(), st.integers(1, 60), st.booleans())
def test_paths_read_from_bytes_are_the_message_and_are_taken_whole_or_refused(
    msg, max_poses, want_poses
):
    raw = serialize_message(msg)
    ref = cdr.path_arrays(deserialize_message(raw, Path))  # what rclpy reads (a NUL ends a string)
    M = len(msg.poses)
    try:
        arrays = val.path_arrays(raw, max_poses)
    except val.MessageError as e:
        assert M > max_poses and e.label == 'too long'
        return
    assert (
        arrays.frames == ref.frames
        and arrays.frame_id == ref.frame_id
        and arrays.stamp == ref.stamp
    )
    for name in ('stamps_sec', 'stamps_nanosec', 'positions', 'quaternions'):
        assert np.array_equal(getattr(arrays, name), getattr(ref, name), equal_nan=True), name
    try:
        frames, targets, times = val.path_targets(arrays, want_poses, max_poses)
    except val.MessageError as e:
        text = str(e)
        if M == 0:
            assert 'no poses' in text
        elif text.startswith('pose stamps'):
            ns = ref.stamps_sec * 10**9 + ref.stamps_nanosec
            assert np.any(np.diff(ns) < 10**5) or ns[-1] - ns[0] > 86400 * 10**9, text
        elif text.startswith('pose '):
            i = int(text.split()[1])
            row = np.r_[ref.positions[i], ref.quaternions[i]]
            bad_stamp = 'stamp' in text
            assert bad_stamp or not np.all(np.isfinite(row)) or np.all(ref.quaternions[i] == 0), (
                text,
                row,
            )
            # every pose before it is good
            before = np.r_['1', ref.positions[:i], ref.quaternions[:i]]
            assert bad_stamp or np.all(np.isfinite(before))
        else:
            raise AssertionError(text)
        return
    assert len(frames) == M and all(f == (g or ref.frame_id) for f, g in zip(frames, ref.frames))
    assert np.all(np.isfinite(targets))
    if targets.ndim == 3:
        assert want_poses and all(is_rotation(T[:3, :3]) for T in targets)
    else:
        assert targets.shape == (M, 3)
    if times is not None:
        assert times[0] == 0.0 and np.all(np.diff(times) >= 1e-4 - 1e-12)


@settings(PROFILE)
@given(joint_state_message(NAMES))
def test_joint_states_are_taken_or_refused_with_a_counted_reason(session, msg):
    before = dict(session.stats.extra)
    try:
        names, positions = val.joint_state(msg)
        label, why = session.take_reference(names, positions)
    except val.MessageError as e:
        assert e.label == 'length mismatch'
        return
    if not label:
        assert np.all(np.isfinite(session.reference)) and len(set(msg.name)) == len(msg.name)
        assert session.stats.extra['joint_states_used'] != before.get('joint_states_used')
        return
    assert label in REFERENCE_REFUSED + REFERENCE_IGNORED and why
    key = f'joint_states {"rejected" if label in REFERENCE_REFUSED else "ignored"}: {label}'
    assert int(session.stats.extra[key]) == int(before.get(key, 0)) + 1
    if label == 'duplicate names':
        assert len(set(msg.name)) < len(msg.name)


# URDF (XML) names hold no NUL and no lone surrogate
NAME_TEXT = st.text(
    st.characters(blacklist_characters='\x00', blacklist_categories=('Cs',)), max_size=12
)


@settings(PROFILE, max_examples=max(PROFILE.max_examples // 3, 1))
@given(
    st.integers(0, 30),
    st.integers(1, 7),
    st.lists(NAME_TEXT, min_size=7, max_size=7),
    NAME_TEXT,
    st.integers(0, 2**31 - 1),
    st.integers(0, 10**9 - 1),
)
def test_trajectories_serialized_from_arrays_are_what_rclpy_reads(
    M, n, names, frame, sec, nanosec
):
    rng = np.random.default_rng(M * 7 + n)
    q, v = rng.normal(size=(M, n)), rng.normal(size=(M, n))
    times = np.cumsum(rng.uniform(0.0, 3.0, M))
    data = cdr.write_joint_trajectory((sec, nanosec), frame, names[:n], q, v, times)
    msg = deserialize_message(data, JointTrajectory)
    assert (msg.header.stamp.sec, msg.header.stamp.nanosec, msg.header.frame_id) == (
        sec,
        nanosec,
        frame,
    )
    assert list(msg.joint_names) == names[:n] and len(msg.points) == M
    for i, pt in enumerate(msg.points):
        assert list(pt.positions) == q[i].tolist() and list(pt.velocities) == v[i].tolist()
        assert not pt.accelerations and not pt.effort
        t = pt.time_from_start.sec + 1e-9 * pt.time_from_start.nanosec
        assert abs(t - times[i]) <= 1e-9 and pt.time_from_start.nanosec < 10**9


@settings(PROFILE)
@given(path_message(max_len=6), st.data())
def test_any_bytes_as_a_path_are_read_or_refused_as_malformed(msg, data):
    raw = bytearray(serialize_message(msg))
    how = data.draw(st.sampled_from(['truncate', 'flip', 'garbage', 'count']))
    if how == 'truncate':
        raw = raw[: data.draw(st.integers(0, len(raw)))]
    elif how == 'flip' and len(raw) > 4:
        for _ in range(data.draw(st.integers(1, 8))):
            raw[data.draw(st.integers(4, len(raw) - 1))] = data.draw(st.integers(0, 255))
    elif how == 'garbage':
        raw = b'\x00\x01\x00\x00' + data.draw(st.binary(max_size=400))
    elif len(raw) > 24:  # the pose count made huge
        start = 12 + 4 * ((len(msg.header.frame_id.encode()) + 1 + 3) // 4)
        raw[start:start + 4] = (2**32 - 1).to_bytes(4, 'little')
    try:
        arrays = val.path_arrays(bytes(raw), 10**6)
    except val.MessageError as e:
        assert e.label in ('malformed', 'too long'), e
        return
    assume(arrays is not None)
    M = len(arrays.frames)
    assert arrays.positions.shape == (M, 3) and arrays.quaternions.shape == (M, 4)


def test_big_endian_paths_are_read():
    import struct

    body = (
        struct.pack('>iI', 1, 2)
        + struct.pack('>I', 1)
        + b'\x00'
        + b'\x00' * 3
        + struct.pack('>I', 2)
    )
    for k in range(2):
        body += (
            b'\x00' * (-len(body) % 4)
            + struct.pack('>iI', 10 + k, 5)
            + struct.pack('>I', 1)
            + b'\x00'
        )
        body += b'\x00' * (-len(body) % 8) + struct.pack(
            '>7d', 1.0, 2.0, 3.0 + k, 0.0, 0.0, 0.0, 1.0
        )
    arrays = cdr.read_path(b'\x00\x00\x00\x00' + body)
    assert arrays.stamps_sec.tolist() == [10, 11] and arrays.stamps_nanosec.tolist() == [5, 5]
    assert arrays.positions.tolist() == [[1.0, 2.0, 3.0], [1.0, 2.0, 4.0]]
    assert arrays.quaternions.tolist() == [[0.0, 0.0, 0.0, 1.0]] * 2


@pytest.mark.parametrize('frame_len', [2**31 + 1, 2**32 - 1, 1000])
def test_a_second_pose_whose_frame_id_is_longer_than_the_message_is_malformed(frame_len):
    """Found by the long fuzz: numpy could not describe a record of 2³¹ bytes (ValueError)."""
    import struct

    body = struct.pack('<iI', 1, 2) + struct.pack('<I', 1) + b'\x00' * 4 + struct.pack('<I', 2)
    for length in (1, frame_len):
        body += b'\x00' * (-len(body) % 4) + struct.pack('<iI', 0, 0) + struct.pack('<I', length)
        body += b'\x00' + b'\x00' * (-(len(body) + 1) % 8) + struct.pack('<7d', *[0.0] * 7)
    with pytest.raises(val.MessageError) as e:
        val.path_arrays(b'\x00\x01\x00\x00' + body, 10**6)
    assert e.value.label == 'malformed'


def test_a_path_in_another_encoding_goes_to_rmw_and_is_read_or_refused():
    from .hostile_messages import path

    raw = bytearray(serialize_message(path([[1.0, 2.0, 3.0], [1.0, 2.0, 3.5]])))
    raw[:2] = (
        b'\x00\x07'  # XCDR2 (4-byte alignment): ik_node.cdr hands it back, rmw decodes it as that
    )
    with pytest.raises(cdr.OtherEncoding):
        cdr.read_path(bytes(raw))
    assert len(val.path_arrays(bytes(raw), 10).frames) == 2
    with pytest.raises(val.MessageError, match='more than trajectory.max_poses'):
        val.path_arrays(bytes(raw), 1)
    with pytest.raises(val.MessageError, match='malformed'):
        val.path_arrays(b'\x00\x07\x00\x00' + b'\xff' * 20, 10)
