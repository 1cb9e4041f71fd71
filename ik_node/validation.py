"""
One validation per message kind, at the edge: what each subscribed message must hold.

Each function takes a message (or, for a Path, its :class:`~ik_node.cdr.PathArrays`)
and returns what :class:`ik_core.session.IkSession` takes, or raises
:class:`MessageError` whose text says what is wrong, where (the pose index
of a path) and with which value.  The rules:

* **Positions** (point targets, pose targets, every pose of a path) are
  three finite numbers.
* **Orientations** are quaternions normalised by
  :func:`ik_core.geometry.quat_unit` (any finite size other than zero); a
  zero or non-finite quaternion is refused in those words.  A Path whose
  quaternions are *all* zero carries positions only (``ik_stream`` sends
  such paths; a 6-DOF arm then takes ``tool_orientation_rpy``); one zero
  quaternion among others is refused.
* **A path** is refused as a whole when any pose is bad, when it is empty
  or longer than ``trajectory.max_poses``, or when its stamps are not a
  timing: all equal (usually all zero) means "no times" and the rate
  decides; otherwise they must increase strictly, by at least 0.1 ms, over
  at most a day (:func:`ik_core.paths.times_from_stamps`).  Stamps out of
  order are **refused, not replaced** by the rate: they are the sender's
  timing, and another one would execute a different motion; the node
  warns and reports the refusal on ``/diagnostics``.
* **Joint states** follow sensor_msgs/JointState's own rule here (velocity
  and effort empty or as long as the names); what the positions must be is
  :meth:`ik_core.session.IkSession.take_reference`'s.
* **A robot description** (std_msgs/String on ``robot_description_topic``) is URDF text, not
  empty, at most ``MAX_DESCRIPTION_BYTES`` (ik_core's cap on every URDF) and XML text (``<``
  first, after a byte order mark and white space), so the loader parses it from its characters
  and never reads it as a file path.  Whether it makes a robot is the loader's question.
* Frame ids are checked, and shortened where an error repeats them, by the session.
"""

from __future__ import annotations

from ik_core.geometry import homogeneous, quat_to_matrix, quat_unit
from ik_core.model.urdf_source import is_urdf_text, MAX_URDF_BYTES
from ik_core.paths import times_from_stamps
from ik_core.text import shorten
import numpy as np

from . import cdr

NANOSEC_PER_SEC = 1_000_000_000
# the largest robot_description taken: the loader's cap on every URDF, files included
MAX_DESCRIPTION_BYTES = MAX_URDF_BYTES


class MessageError(ValueError):
    """A message refused at the edge; ``str(e)`` says why, ``label`` names the kind of fault."""

    def __init__(self, text, label=''):
        super().__init__(text)
        self.label = label


def _position_problems(positions, what='position'):
    """One string per row of ``positions`` (M, 3): ``''``, or why it is not a position."""
    problems = [''] * positions.shape[0]
    for i in np.flatnonzero(~np.all(np.isfinite(positions), axis=1)).tolist():
        problems[i] = f'{what} must be three finite numbers, got {positions[i].tolist()}'
    return problems


def point_target(msg):
    """``(frame_id, (3,) point)`` of a geometry_msgs/PointStamped."""
    p = np.array([msg.point.x, msg.point.y, msg.point.z], dtype=float)
    problem = _position_problems(p[None], 'target point')[0]
    if problem:
        raise MessageError(problem)
    return msg.header.frame_id, p


def pose_target(msg):
    """``(frame_id, (4, 4) pose)`` of a geometry_msgs/PoseStamped, its quaternion normalised."""
    o, p = msg.pose.orientation, msg.pose.position
    T, problems = poses(np.array([[p.x, p.y, p.z]]), np.array([[o.x, o.y, o.z, o.w]]))
    if problems[0]:
        raise MessageError(f'target pose {problems[0]}')
    return msg.header.frame_id, T[0]


def poses(positions, quaternions):
    """
    ``(T (M, 4, 4), problems)``: poses of positions (M, 3) and quaternions (M, 4), x y z w.

    ``problems`` has one string per pose, ``''`` for a good one.
    """
    unit, why = quat_unit(quaternions)
    problems = [
        p or (f'orientation: {w}' if w else '') for p, w in zip(_position_problems(positions), why)
    ]
    T = np.tile(np.eye(4), (positions.shape[0], 1, 1))
    good = np.array([not w for w in problems], dtype=bool)
    T[good] = homogeneous(quat_to_matrix(unit[good]), positions[good])
    return T, problems


def path_arrays(raw, max_poses, header_only=False):
    """
    :class:`~ik_node.cdr.PathArrays` of a serialized nav_msgs/Path of at most ``max_poses``.

    The length is read from the header before anything else, so a longer
    path costs no memory beyond its bytes.  ``header_only``: check the
    length (where the encoding shows it without decoding) and return None.
    """
    try:
        try:
            M = cdr.path_length(raw)
            _check_length(M, max_poses)
            return None if header_only else cdr.read_path(raw)
        except cdr.OtherEncoding:
            if header_only:
                return None
            from nav_msgs.msg import Path
            from rclpy.serialization import deserialize_message

            try:
                msg = deserialize_message(raw, Path)
            except RuntimeError as e:  # rmw's deserializer refused the bytes
                raise cdr.MalformedMessage(str(e)) from None
            arrays = cdr.path_arrays(msg)
            _check_length(len(arrays.frames), max_poses)
            return arrays
    except cdr.MalformedMessage as e:
        raise MessageError(f'the Path message is malformed: {e}', 'malformed') from None


def _check_length(M, max_poses):
    if M > max_poses:
        raise MessageError(
            f'the path has {M} poses, more than trajectory.max_poses ({max_poses})', 'too long'
        )


def path_targets(path, want_poses, max_poses):
    """
    ``(frames, targets, times)`` of a path's :class:`~ik_node.cdr.PathArrays`.

    ``targets`` are (M, 4, 4) poses when ``want_poses`` (6-DOF arms) and
    the poses have orientations, else (M, 3) positions; a pose's empty
    ``frame_id`` means the Path's; ``times`` (s from the first pose) or None
    (see the module doc).  Any bad pose refuses the whole path, naming the
    first one.
    """
    M = len(path.frames)
    if M == 0:
        raise MessageError('the path has no poses', 'empty')
    _check_length(M, max_poses)
    has_orientation = bool(np.any(path.quaternions != 0.0))
    if has_orientation:
        T, problems = poses(path.positions, path.quaternions)
    else:
        T, problems = None, _position_problems(path.positions)
    bad = next((i for i, w in enumerate(problems) if w), None)
    if bad is not None:
        count = sum(1 for w in problems if w)
        raise MessageError(
            f'pose {bad} of {M}: {problems[bad]}'
            + (f' ({count} bad poses in all)' if count > 1 else '')
        )
    late = np.flatnonzero(path.stamps_nanosec >= NANOSEC_PER_SEC)
    if late.size:
        raise MessageError(
            f'pose {late[0]} of {M}: stamp nanosec {path.stamps_nanosec[late[0]]} '
            'is not below 1e9',
            'bad stamps',
        )
    try:
        times = times_from_stamps(path.stamps_sec * NANOSEC_PER_SEC + path.stamps_nanosec)
    except ValueError as e:
        raise MessageError(str(e), 'bad stamps') from None
    frames = [f or path.frame_id for f in path.frames]
    targets = T if (want_poses and has_orientation) else np.array(path.positions, dtype=float)
    return frames, targets, times


def joint_state(msg):
    """``(names, positions)`` of a sensor_msgs/JointState whose arrays agree with its names."""
    n = len(msg.name)
    for field in ('velocity', 'effort'):
        k = len(getattr(msg, field))
        if k not in (0, n):
            raise MessageError(
                f'{n} names but {k} {field} values (sensor_msgs/JointState: '
                'each array empty or one value per name)',
                'length mismatch',
            )
    return list(msg.name), list(msg.position)


def robot_description(msg):
    """Return the URDF text of a std_msgs/String robot description (a ``str`` of XML text)."""
    text = msg.data
    if not text.strip():
        raise MessageError('the robot description is empty', 'empty')
    size = len(text.encode('utf-8'))
    if size > MAX_DESCRIPTION_BYTES:
        raise MessageError(
            f'the robot description has {size} bytes, more than {MAX_DESCRIPTION_BYTES}',
            'too long',
        )
    return description_text(text)


def description_text(text):
    """Return ``text`` if it is URDF XML text (``<`` first); :class:`MessageError` if not."""
    if not is_urdf_text(text):
        raise MessageError(
            f'the robot description is not URDF XML text: it starts with '
            f'{shorten(text.lstrip()[:24])!r}, not "<"',
            'not xml',
        )
    return text
