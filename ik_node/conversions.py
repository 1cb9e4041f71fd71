"""
Messages ↔ numpy at the edge: the messages the node builds.

What the node reads is checked and converted by :mod:`ik_node.validation`;
the two large messages (nav_msgs/Path in, trajectory_msgs/JointTrajectory
out) travel as bytes through :mod:`ik_node.cdr`.  Those three modules are
the only ones of ik_node that touch message fields.  Conventions:
``geometry_msgs/Quaternion`` is (x, y, z, w), as ik_core's quaternions;
every number published comes from ik_core.
"""

from __future__ import annotations

from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
import numpy as np
from sensor_msgs.msg import JointState


def joint_state(stamp, names, q):
    """Return a JointState with ``name`` and ``position`` (radians) and the given header stamp."""
    msg = JointState()
    msg.header.stamp = stamp
    msg.name = list(names)
    msg.position = [float(v) for v in q]
    return msg


class JointStateWriter:
    """
    Builds JointStates for one fixed list of joint names, reusing one message.

    ``publish`` serializes a message at once, so the same object can be
    filled and published again: the names (validated element by element by
    the message class) are set once, and per message only the stamp and the
    positions change.  Use it only to publish right away.
    """

    def __init__(self, names):
        self.msg = JointState()
        self.msg.name = list(names)

    def fill(self, stamp, q):
        """Return the reused message with this stamp and positions ``q`` (radians)."""
        self.msg.header.stamp = stamp
        self.msg.position = q.tolist() if isinstance(q, np.ndarray) else [float(v) for v in q]
        return self.msg


def diagnostic_status(name, hardware_id, level, message, values):
    """Return a DiagnosticStatus; ``level`` 0 OK, 1 WARN, 2 ERROR; ``values`` {key: text}."""
    status = DiagnosticStatus()
    status.level = bytes([int(level)])
    status.name = name
    status.hardware_id = hardware_id
    status.message = message
    status.values = [KeyValue(key=str(k), value=str(v)) for k, v in values.items()]
    return status


def diagnostic_array(stamp, name, hardware_id, level, message, values):
    """One DiagnosticStatus in a DiagnosticArray; ``level`` 0 OK, 1 WARN, 2 ERROR."""
    out = DiagnosticArray()
    out.header.stamp = stamp
    out.status = [diagnostic_status(name, hardware_id, level, message, values)]
    return out
