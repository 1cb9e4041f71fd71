"""
The robot from a ``robot_description`` topic: what the node knows and reports about it.

With the parameter ``robot_description_topic`` set, the node starts without a
robot and takes it from that topic (std_msgs/String of URDF text, subscribed
reliable and transient local, so a description published before the node
started arrives too, as robot_state_publisher publishes it):

* **Before the first robot** every target, pose target and path is refused
  with the reason ``no robot loaded yet: waiting for a robot description on
  <topic>`` (counted as ``rejected: no robot`` and reported on ``/diagnostics``
  at once), and joint states are ignored (``joint_states ignored: no robot``).
  ``urdf_path`` and ``robot_description`` are not used.
* **Each new description** is loaded with the node's current parameters
  (``base_link``, ``tip_link``, ``solver``, ``redundancy.*``, ...): a new
  :class:`ik_core.session.IkSession`, its solver chosen again and logged with
  the reason; then it replaces the previous robot.  The text equal to the
  loaded one is not loaded again.  The counters of targets restart with each
  robot (``robot_descriptions_loaded`` counts the loads).
* **A bad description** (empty, malformed URDF, a chain no solver handles) is
  refused with the reason, logged, counted (``robot_descriptions_refused``) and
  reported on ``/diagnostics``; the previous robot, if any, stays and keeps
  answering.

:class:`DescriptionStatus` holds the counts and, while there is no robot, the
books that :class:`ik_core.session.IkSession` keeps once there is one (the same
``lock``, ``stats``, :meth:`reject`, :meth:`count` and :meth:`diagnostics`), so
the node reports through either in the same way.
"""

from __future__ import annotations

import threading

from ik_core.session import SessionStats
from ik_core.text import shorten


class DescriptionStatus:
    """The robot descriptions of one topic: loads, refusals, and the books kept before a robot."""

    def __init__(self, topic):
        self.topic = topic  # the resolved topic name
        self.lock = threading.RLock()
        self.stats = SessionStats()
        self.loaded = 0
        self.refused = 0
        self.last_refused = ''
        self.text = None  # the text of the loaded description

    @property
    def waiting_reason(self):
        """Why a target is refused while there is no robot."""
        return f'no robot loaded yet: waiting for a robot description on {self.topic}'

    def reject(self, error):
        """Count a target refused (there is no robot: ``error`` is why, or a malformed message)."""
        with self.lock:
            self.stats.received += 1
            self.stats.errors += 1
            self.stats.last_error = error
            self.stats.last_ok = False

    def count(self, key):
        """Add one to the diagnostics counter ``key``."""
        with self.lock:
            self.stats.extra[key] = str(int(self.stats.extra.get(key, 0)) + 1)

    def took(self, text):
        """Note that ``text`` is the robot now."""
        with self.lock:
            self.loaded += 1
            self.text = text

    def refuse(self, error):
        """Note a description refused; ``error`` says why."""
        with self.lock:
            self.refused += 1
            self.last_refused = error
            if self.text is None:
                self.stats.last_ok = False
                self.stats.last_error = error

    def values(self):
        """
        Return the description's ``/diagnostics`` values.

        Added to the robot's, when there is one.
        """
        with self.lock:
            return {
                'robot_description_topic': self.topic,
                'robot_descriptions_loaded': str(self.loaded),
                'robot_descriptions_refused': str(self.refused),
                'robot_description_last_refused': shorten(self.last_refused, 400),
            }

    def diagnostics(self):
        """``(level, message, values)`` before a robot: WARN waiting, ERROR after a refusal."""
        with self.lock:
            s = self.stats
            if s.last_ok:
                level, message = 1, self.waiting_reason
            else:
                level, message = 2, f'error: {s.last_error}'
            values = {
                'robot': '',
                'joints': '',
                'solver': '',
                'last_error': s.last_error,
                'targets_received': str(s.received),
                'targets_answered': '0',
                'errors': str(s.errors),
            }
            values.update(s.extra)
            values.update(self.values())
            return level, message, values
