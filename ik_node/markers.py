"""
``~/markers``: every branch of the latest target as a translucent arm in RViz.

The message is a ``visualization_msgs/MarkerArray``.

One MarkerArray per answered target, in the chain's base frame, with the
target's header stamp:

* a ``DELETEALL`` marker first, so the arms of an earlier target with more
  branches disappear;
* ``target`` (id 0): a red sphere at the target point (grey when the target
  was not answered, with a ``status`` text marker saying why);
* per branch ``k`` (0-based, the order of ``~/solutions``): ``links`` id k, a
  LINE_STRIP from the base origin through every joint to the tool point, and
  ``joints`` id k, a SPHERE_LIST at the joints; branch colours as in the
  PNG pictures (:mod:`ik_core.plot.colors`), translucent, the chosen branch
  nearly opaque.

Geometry comes from :func:`ik_core.model.skeleton.skeleton`; this module
only builds messages and decides when to publish them.

Parameters (declared here; both can be set at run time):

* ``markers.enabled`` (default true): publish at all;
* ``markers.max_rate_hz`` (default 10.0; 0: every target): at most this many
  MarkerArrays a second, so a 1 kHz target stream does not spend its time on
  markers.  A target that arrives sooner than ``1 / max_rate_hz`` after the
  last published one is held, and the newest held target is published by a
  timer at that rate: the picture lags a stream by at most one period and
  always ends at its last target.
"""

from __future__ import annotations

import time

from geometry_msgs.msg import Point
from ik_core.plot.colors import branch_color, GHOST_COLOR, TARGET_COLOR
import numpy as np
from rcl_interfaces.msg import ParameterDescriptor, ParameterType
from rclpy.event_handler import PublisherEventCallbacks
from rclpy.qos import QoSProfile, ReliabilityPolicy
from std_msgs.msg import ColorRGBA
from visualization_msgs.msg import Marker, MarkerArray

from .parameters import constraints

BRANCH_ALPHA = 0.45
CHOSEN_ALPHA = 0.9
LINK_WIDTH = 0.012  # relative to the robot's size (chain.scale), like the sizes below
JOINT_DIAMETER = 0.03
TARGET_DIAMETER = 0.04


def _color(rgb, alpha):
    return ColorRGBA(r=float(rgb[0]), g=float(rgb[1]), b=float(rgb[2]), a=float(alpha))


def _points(xyz):
    return [Point(x=float(p[0]), y=float(p[1]), z=float(p[2])) for p in xyz]


def _marker(frame_id, stamp, ns, id_, type_):
    m = Marker(ns=ns, id=id_, type=type_, action=Marker.ADD)
    m.header.frame_id = frame_id
    m.header.stamp = stamp
    m.pose.orientation.w = 1.0
    return m


def branch_markers(chain, frame_id, stamp, target, q, chosen=None, error=''):
    """
    Return the MarkerArray of one target.

    ``target`` a (3,) point or (4, 4) pose (base frame, m) or None; ``q`` (k, n) rad.
    """
    size = chain.scale
    out = MarkerArray()
    clear = Marker(action=Marker.DELETEALL)
    clear.header.frame_id = frame_id
    clear.header.stamp = stamp
    out.markers.append(clear)
    if target is not None:
        target = np.asarray(target, dtype=float)
        p = target[:3, 3] if target.shape == (4, 4) else target.reshape(3)
        if np.all(np.isfinite(p)):
            m = _marker(frame_id, stamp, 'target', 0, Marker.SPHERE)
            m.pose.position = Point(x=float(p[0]), y=float(p[1]), z=float(p[2]))
            m.scale.x = m.scale.y = m.scale.z = TARGET_DIAMETER * size
            m.color = _color(GHOST_COLOR if error else TARGET_COLOR, 1.0)
            out.markers.append(m)
            if error:
                t = _marker(frame_id, stamp, 'status', 0, Marker.TEXT_VIEW_FACING)
                t.pose.position = Point(
                    x=float(p[0]), y=float(p[1]), z=float(p[2] + 2 * TARGET_DIAMETER * size)
                )
                t.scale.z = TARGET_DIAMETER * size
                t.color = _color(GHOST_COLOR, 1.0)
                t.text = error if len(error) <= 80 else error[:77] + '...'
                out.markers.append(t)
    q = np.asarray(q, dtype=float).reshape(-1, chain.n)
    if q.shape[0] == 0:
        return out
    sk = chain.skeleton(q)
    for k in range(q.shape[0]):
        color = _color(branch_color(k), CHOSEN_ALPHA if k == chosen else BRANCH_ALPHA)
        links = _marker(frame_id, stamp, 'links', k, Marker.LINE_STRIP)
        links.points = _points(sk.polyline[k])
        links.scale.x = LINK_WIDTH * size
        links.color = color
        joints = _marker(frame_id, stamp, 'joints', k, Marker.SPHERE_LIST)
        joints.points = _points(sk.joints[k])
        joints.scale.x = joints.scale.y = joints.scale.z = JOINT_DIAMETER * size
        joints.color = color
        out.markers += [links, joints]
    return out


class BranchMarkers:
    """The ``~/markers`` publisher of a node, its two parameters and its rate cap."""

    def __init__(self, node, chain):
        self.node = node
        self.set_chain(chain)
        node.declare_parameter(
            'markers.enabled',
            True,
            ParameterDescriptor(
                description='publish ~/markers (every branch as an arm, for RViz)',
                type=ParameterType.PARAMETER_BOOL,
            ),
        )
        node.declare_parameter(
            'markers.max_rate_hz',
            10.0,
            ParameterDescriptor(
                description='at most this many ~/markers messages per second (0: one per target)',
                type=ParameterType.PARAMETER_DOUBLE,
                additional_constraints=constraints('markers.max_rate_hz'),
            ),
        )
        self.enabled = bool(node.get_parameter('markers.enabled').value)
        # see IkNode: no per-wake-up cost
        self.publisher = node.create_publisher(
            MarkerArray,
            '~/markers',
            QoSProfile(depth=10, reliability=ReliabilityPolicy.RELIABLE),
            event_callbacks=PublisherEventCallbacks(use_default_callbacks=False),
        )
        self._pending = None  # (stamp, result) held by the rate cap
        self._last = -np.inf  # time.monotonic() of the last publish
        self._timer = None
        self._set_rate(float(node.get_parameter('markers.max_rate_hz').value))
        node.add_post_set_parameters_callback(self._apply)  # the node's callback checks the range

    def set_chain(self, chain):
        """Draw ``chain`` (None: no robot yet, nothing is drawn) from now on, in its base frame."""
        self.chain = chain
        self.frame_id = '' if chain is None else chain.base_link
        self._pending = None

    def _set_rate(self, rate):
        if self._timer is not None:
            self.node.destroy_timer(self._timer)
            self._timer = None
        self.period = 1.0 / rate if rate > 0 else 0.0
        if self.period:
            self._timer = self.node.create_timer(
                self.period, lambda: self.node.guarded('the markers timer', self._flush)
            )

    def _apply(self, params):
        self.node.guarded('set_parameters', lambda: self._apply_markers(params))

    def _apply_markers(self, params):
        for p in params:
            if p.name == 'markers.enabled':
                self.enabled = bool(p.value)
                self._pending = None
            elif p.name == 'markers.max_rate_hz':
                self._set_rate(float(p.value))

    def update(self, stamp, result):
        """
        Show a target's :class:`ik_core.session.TargetResult`.

        Now, or held for the timer when the rate cap says so.
        """
        if not self.enabled or self.chain is None or not self.publisher.get_subscription_count():
            return  # nobody listens (volatile): no FK of every branch, no MarkerArray
        self._pending = (stamp, result)
        if time.monotonic() - self._last >= self.period:
            self._flush()

    def _flush(self):
        if self._pending is None:
            return
        stamp, r = self._pending
        self._pending = None
        self._last = time.monotonic()
        self.publisher.publish(
            branch_markers(
                self.chain, self.frame_id, stamp, r.target, r.q, r.chosen, '' if r.ok else r.error
            )
        )
