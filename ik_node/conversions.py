"""Messages ↔ numpy, at the edge: the only module of ik_node that builds or reads message fields.

Conventions: ``geometry_msgs/Quaternion`` is (x, y, z, w), as ik_core's
quaternions; every number published comes from ik_core.
"""

from __future__ import annotations

import numpy as np
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
from builtin_interfaces.msg import Duration
from sensor_msgs.msg import JointState
from trajectory_msgs.msg import JointTrajectory, JointTrajectoryPoint

from ik_core.geometry import homogeneous, quat_to_matrix


def point_of(msg):
    """``(frame_id, (3,) array)`` of a PointStamped."""
    p = msg.point
    return msg.header.frame_id, np.array([p.x, p.y, p.z], dtype=float)


def pose_of(msg):
    """``(frame_id, (4, 4) array)`` of a PoseStamped; a non-unit quaternion is normalised, a zero one is NaN."""
    o, p = msg.pose.orientation, msg.pose.position
    q = np.array([o.x, o.y, o.z, o.w], dtype=float)
    n = np.linalg.norm(q)
    q = q / n if n > 1e-12 else np.full(4, np.nan)
    return msg.header.frame_id, homogeneous(quat_to_matrix(q), [p.x, p.y, p.z])


def joint_state(stamp, names, q):
    """A JointState with ``name`` and ``position`` (radians) and the given header stamp."""
    msg = JointState()
    msg.header.stamp = stamp
    msg.name = list(names)
    msg.position = [float(v) for v in q]
    return msg


class JointStateWriter:
    """Builds JointStates for one fixed list of joint names, reusing one message.

    ``publish`` serializes a message at once, so the same object can be
    filled and published again: the names (validated element by element by
    the message class) are set once, and per message only the stamp and the
    positions change.  Use it only to publish right away.
    """

    def __init__(self, names):
        self.msg = JointState()
        self.msg.name = list(names)

    def fill(self, stamp, q):
        """The reused message with this stamp and positions ``q`` (radians)."""
        self.msg.header.stamp = stamp
        self.msg.position = q.tolist() if isinstance(q, np.ndarray) else [float(v) for v in q]
        return self.msg


def joint_state_content(msg):
    """``(names, positions)`` of a JointState."""
    return list(msg.name), list(msg.position)


def diagnostic_array(stamp, name, hardware_id, level, message, values):
    """One DiagnosticStatus in a DiagnosticArray; ``level`` 0 OK, 1 WARN, 2 ERROR."""
    status = DiagnosticStatus()
    status.level = bytes([int(level)])
    status.name = name
    status.hardware_id = hardware_id
    status.message = message
    status.values = [KeyValue(key=str(k), value=str(v)) for k, v in values.items()]
    out = DiagnosticArray()
    out.header.stamp = stamp
    out.status = [status]
    return out


def path_content(msg, want_poses):
    """``(frames, targets, times)`` of a nav_msgs/Path.

    ``targets`` are (M, 4, 4) poses when ``want_poses`` (6-DOF arms), else
    (M, 3) positions.  A pose whose quaternion is all zeros has no
    orientation: the whole path is then passed as positions (the session
    gives a 6-DOF arm its tool orientation).  A pose's empty ``frame_id``
    means the Path's.  ``times`` (s from the first pose) when the stamps
    increase strictly, else None (the rate decides).
    """
    frames = [p.header.frame_id or msg.header.frame_id for p in msg.poses]
    quats = np.array([[p.pose.orientation.x, p.pose.orientation.y, p.pose.orientation.z, p.pose.orientation.w] for p in msg.poses]).reshape(-1, 4)
    if want_poses and len(msg.poses) and np.all(np.linalg.norm(quats, axis=1) > 0):
        targets = np.stack([pose_of(p)[1] for p in msg.poses])
    else:
        targets = np.array([[p.pose.position.x, p.pose.position.y, p.pose.position.z] for p in msg.poses], dtype=float).reshape(-1, 3)
    stamps = np.array([p.header.stamp.sec + 1e-9 * p.header.stamp.nanosec for p in msg.poses])
    times = stamps - stamps[0] if len(stamps) > 1 and np.all(np.diff(stamps) > 0) else None
    return frames, targets, times


def joint_trajectory(stamp, names, q, velocities, times):
    """A JointTrajectory: one point per row of q (radians), velocities (rad/s), time_from_start from times (s)."""
    msg = JointTrajectory()
    msg.header.stamp = stamp
    msg.joint_names = list(names)
    for qi, vi, ti in zip(q, velocities, times):
        sec = int(np.floor(ti))
        msg.points.append(JointTrajectoryPoint(positions=[float(v) for v in qi], velocities=[float(v) for v in vi],
                                               time_from_start=Duration(sec=sec, nanosec=int(round((ti - sec) * 1e9)) % 1_000_000_000)))
    return msg
