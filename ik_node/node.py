"""The ik_node ROS 2 node: a thin rclpy adapter over :class:`ik_core.session.IkSession`.

Topics (relative to the node; remap as usual):

* in  ``~/target`` (geometry_msgs/PointStamped), ``~/target_pose``
  (geometry_msgs/PoseStamped, 6-DOF arms), ``~/path`` (nav_msgs/Path: every
  pose solved, one continuous branch followed), ``joint_states``
  (sensor_msgs/JointState from other nodes: seeds the branch choice; a
  message equal to our own last output is ignored, so remapping our output
  onto it does not feed back);
* out ``~/solutions`` (one JointState per branch, the target's header
  stamp), ``~/joint_states`` (the chosen branch; after a path, the path's
  joint states streamed at ``trajectory.rate_hz``), ``~/trajectory``
  (trajectory_msgs/JointTrajectory of a fully solved path), ``/diagnostics``
  (DiagnosticArray at 1 Hz and after every error — a burst of errors
  coalesced to 10 Hz; counts of targets received, answered and
  ``rejected: <reason>``; the last path's report), ``~/markers``
  (visualization_msgs/MarkerArray: every branch as an arm, see
  :mod:`ik_node.markers`).

QoS: reliable, depth ``qos.depth`` (1000), for subscriptions and publishers; with
``qos.sensor_data`` the target subscriptions use the sensor-data profile
(best effort), which matches both reliable and best-effort publishers of
high-rate streams.  Publishers stay reliable (they match either kind of
subscriber).  Parameters: see ``config/ik_node.yaml`` and README.
"""

from __future__ import annotations

import sys
import time
import traceback
from pathlib import Path

import numpy as np
import rclpy
from geometry_msgs.msg import PointStamped, PoseStamped
from rcl_interfaces.msg import ParameterDescriptor, ParameterType, SetParametersResult
from rclpy.event_handler import PublisherEventCallbacks, SubscriptionEventCallbacks
from rclpy.exceptions import ParameterUninitializedException
from rclpy.executors import ExternalShutdownException
from rclpy.node import Node
from rclpy.parameter import Parameter
from rclpy.qos import QoSProfile, ReliabilityPolicy, qos_profile_sensor_data
from diagnostic_msgs.msg import DiagnosticArray
from nav_msgs.msg import Path as PathMsg
from sensor_msgs.msg import JointState
from trajectory_msgs.msg import JointTrajectory

from ik_core import UnsupportedChain, load_urdf
from ik_core.session import SINGULAR_POLICIES, IkSession
from ik_core.solvers import DEFAULT_STRUCTURE_TOLERANCE, SOLVERS

from . import conversions as conv
from .markers import BranchMarkers

NODE_NAME = "ik_node"
QOS_DEPTH = 1000  # history depth: at 1 kHz, a 1 s stall of a loaded machine is queued, not lost (newest-only streams: qos.sensor_data)
WARN_PERIOD_S = 1.0  # a repeated warning is logged at most once per second (per kind)
DIAGNOSTICS_MIN_PERIOD_S = 0.1  # an error is reported at once, a burst of them coalesced to 10 Hz
DIAGNOSTICS_PERIOD_S = 1.0
# a target callback also takes up to this many more queued targets of its topic: rclpy's executor builds a
# whole wait set for every message it hands out, 15-30 % of the node's CPU in the 1 kHz soak (measured);
# a batch costs one.  Bounded, so timers and services wait at most a batch (~10 ms).
TAKE_BATCH = 50
# /diagnostics counts unanswered targets by reason, "rejected: <reason>": the first of these that occurs in
# the session's error message (ik_core.session words them), else "other"
REJECTION_REASONS = (("not finite", ("must be three finite numbers", "must be finite")), ("unknown frame", ("frame_id",)),
                     ("unreachable", ("unreachable",)), ("singular", ("singular target",)),
                     ("outside joint limits", ("outside the joint limits",)), ("FK check failed", ("passed the FK check",)),
                     ("pose on a short arm", ("pose targets need",)))


class StartupError(RuntimeError):
    """The node cannot serve: the robot does not load, or no solver fits it."""


def default_urdf_path():
    """``urdf/custom_3R_new.urdf`` from the installed share directory, else from the source tree."""
    try:
        from ament_index_python.packages import get_package_share_directory

        p = Path(get_package_share_directory("ik_node")) / "urdf" / "custom_3R_new.urdf"
        if p.is_file():
            return str(p)
    except Exception:  # not installed through colcon/ament: use the source tree
        pass
    return str(Path(__file__).resolve().parents[1] / "urdf" / "custom_3R_new.urdf")


def _descriptor(description, type_, read_only=False, constraints=""):
    return ParameterDescriptor(description=description, type=type_, read_only=read_only, additional_constraints=constraints)


class IkNode(Node):
    """Point and pose targets in, every IK branch and the chosen one out."""

    def __init__(self, **kwargs):
        super().__init__(NODE_NAME, **kwargs)
        P = ParameterType
        solvers = ["auto", *SOLVERS]
        self.declare_parameter("urdf_path", "", _descriptor("robot file; empty: the package's urdf/custom_3R_new.urdf", P.PARAMETER_STRING, True))
        self.declare_parameter("robot_description", "", _descriptor("URDF text; overrides urdf_path when set", P.PARAMETER_STRING, True))
        self.declare_parameter("base_link", "", _descriptor("first link of the chain; empty: the URDF root", P.PARAMETER_STRING, True))
        self.declare_parameter("tip_link", "", _descriptor("last link of the chain; empty: the single leaf", P.PARAMETER_STRING, True))
        self.declare_parameter("solver", "auto", _descriptor("IK solver, changeable at run time", P.PARAMETER_STRING, False, "one of: " + ", ".join(solvers)))
        self.declare_parameter("tool_orientation_rpy", Parameter.Type.DOUBLE_ARRAY, _descriptor(
            "URDF rpy (rad, X-Y-Z fixed angles) of the tool for point targets on 6-DOF arms; unset: the home orientation",
            P.PARAMETER_DOUBLE_ARRAY, False, "3 finite numbers"))
        self.declare_parameter("respect_joint_limits", True, _descriptor("drop branches outside the URDF limits", P.PARAMETER_BOOL))
        self.declare_parameter("position_tolerance", 1e-6, _descriptor("m (and rad for poses): FK check of every branch", P.PARAMETER_DOUBLE, False, "> 0"))
        self.declare_parameter("structure_tolerance", DEFAULT_STRUCTURE_TOLERANCE, _descriptor(
            "relative to the robot's size: how far axes may miss a solvable structure (then refined)", P.PARAMETER_DOUBLE, True, ">= 0"))
        self.declare_parameter("singular_policy", "reject", _descriptor(
            "targets with infinitely many solutions: reject (publish nothing) or representative", P.PARAMETER_STRING, False, "one of: reject, representative"))
        self.declare_parameter("trajectory.steps", 50, _descriptor("path sampling steps per segment", P.PARAMETER_INTEGER, False, ">= 1"))
        self.declare_parameter("trajectory.rate_hz", 50.0, _descriptor(
            "rate of the joint-state stream of a solved path, and its time_from_start when the Path carries no times", P.PARAMETER_DOUBLE, False, "> 0"))
        self.declare_parameter("trajectory.jump_threshold", 0.17453292519943295, _descriptor(
            "rad: a larger joint step between consecutive answers or path steps is reported", P.PARAMETER_DOUBLE, False, "> 0"))
        self.declare_parameter("qos.sensor_data", False, _descriptor("best-effort target subscriptions for high-rate streams", P.PARAMETER_BOOL, True))
        self.declare_parameter("qos.depth", QOS_DEPTH, _descriptor(
            "history depth of every subscription and publisher: a 1 kHz stream survives a stall of depth ms", P.PARAMETER_INTEGER, True, ">= 1"))

        self.session = self._load_session()
        self.session.jump_threshold = float(self.get_parameter("trajectory.jump_threshold").value)
        self._last_output = None
        self._stream = None  # (timer, joint path, next index) of the joint-state stream of the last path
        depth = max(1, int(self.get_parameter("qos.depth").value))
        reliable = QoSProfile(depth=depth, reliability=ReliabilityPolicy.RELIABLE)
        sensor = QoSProfile(depth=depth, reliability=qos_profile_sensor_data.reliability, durability=qos_profile_sensor_data.durability)
        targets_qos = sensor if self.get_parameter("qos.sensor_data").value else reliable
        # QoS event handlers are waitables that rclpy's executor adds to its wait set on every wake-up
        # (~20 µs each here); only the target subscriptions keep the default incompatible-QoS/type
        # warnings, where a mismatch is a user's usual mistake
        quiet = {"event_callbacks": PublisherEventCallbacks(use_default_callbacks=False)}
        self.pub_solutions = self.create_publisher(JointState, "~/solutions", reliable, **quiet)
        self.pub_joint_states = self.create_publisher(JointState, "~/joint_states", reliable, **quiet)
        self.pub_diagnostics = self.create_publisher(DiagnosticArray, "/diagnostics", reliable, **quiet)
        self.pub_trajectory = self.create_publisher(JointTrajectory, "~/trajectory", reliable, **quiet)
        self.sub_target = self.create_subscription(PointStamped, "~/target", self.on_target, targets_qos)
        self.sub_target_pose = self.create_subscription(PoseStamped, "~/target_pose", self.on_target_pose, targets_qos)
        quiet_sub = {"event_callbacks": SubscriptionEventCallbacks(use_default_callbacks=False)}
        self.create_subscription(PathMsg, "~/path", self.on_path, reliable, **quiet_sub)
        self.create_subscription(JointState, "joint_states", self.on_joint_states, reliable, **quiet_sub)
        self.add_on_set_parameters_callback(self.validate_parameters)
        self.add_post_set_parameters_callback(self.apply_parameters)
        self._writer = conv.JointStateWriter(self.session.chain.joint_names)
        self._warned_at = {}  # kind of warning -> monotonic time it was last logged
        self._shutdown_noted = False
        self._diag_at = 0.0  # monotonic time of the last /diagnostics message
        self._diag_pending = False
        self.create_timer(DIAGNOSTICS_MIN_PERIOD_S, self._diagnostics_tick)
        self.markers = BranchMarkers(self, self.session.chain)  # ~/markers for RViz; its markers.* parameters are declared there
        c = self.session.chain
        self.get_logger().info(f"robot '{c.name}': {c.n} joints {c.joint_names} ({c.base_link} -> {c.tip_link}); solver {self.session.choice.why}")

    # ------------------------------------------------------------ start-up
    def _load_session(self):
        gp = lambda name: self.get_parameter(name).value  # noqa: E731
        source = gp("robot_description") or gp("urdf_path") or default_urdf_path()
        label = "robot_description" if gp("robot_description") else source
        try:
            chain = load_urdf(source, base_link=gp("base_link") or None, tip_link=gp("tip_link") or None)
        except ValueError as e:
            raise StartupError(f"cannot load the robot ({label}): {e}") from None
        try:
            session = IkSession(chain, gp("solver"), gp("respect_joint_limits"), gp("position_tolerance"), None,
                                gp("structure_tolerance"), gp("singular_policy"))
        except (UnsupportedChain, ValueError) as e:
            raise StartupError(f"no solver for the robot ({label}): {e}") from None
        self._apply_tool_orientation(session)
        return session

    def _apply_tool_orientation(self, session):
        try:
            rpy = self.get_parameter("tool_orientation_rpy").value
        except ParameterUninitializedException:
            rpy = None  # unset: the home orientation
        try:
            session.set_tool_rpy(None if rpy is None else list(rpy))
        except ValueError as e:
            raise StartupError(str(e)) from None

    # ------------------------------------------------------------ parameters
    def validate_parameters(self, params):
        """Refuse invalid values with the reason; no side effects here."""
        for p in params:
            reason = None
            if p.name == "solver":
                reason = self.session.check_solver(p.value) if isinstance(p.value, str) else "solver must be a string"
            elif p.name == "position_tolerance":
                reason = None if isinstance(p.value, float) and np.isfinite(p.value) and p.value > 0 else "position_tolerance must be > 0"
            elif p.name == "tool_orientation_rpy":
                value = [] if p.value is None else list(p.value)
                reason = IkSession.check_tool_rpy(value) if len(value) in (0, 3) else f"tool_orientation_rpy needs 3 numbers, got {value}"
            elif p.name == "singular_policy":
                reason = None if p.value in SINGULAR_POLICIES else f"singular_policy must be one of {list(SINGULAR_POLICIES)}"
            elif p.name == "trajectory.steps":
                reason = None if p.value >= 1 else "trajectory.steps must be >= 1"
            elif p.name in ("trajectory.rate_hz", "trajectory.jump_threshold"):
                reason = None if p.value > 0 else f"{p.name} must be > 0"
            if reason is not None:
                self.get_logger().warn(f"refused {p.name} = {p.value!r}: {reason}")
                return SetParametersResult(successful=False, reason=reason)
        return SetParametersResult(successful=True)

    def apply_parameters(self, params):
        for p in params:
            if p.name == "solver":
                self.session.set_solver(p.value)
                self.get_logger().info(f"solver set to {p.value}: {self.session.choice.why}")
            elif p.name == "position_tolerance":
                self.session.position_tolerance = float(p.value)
            elif p.name == "respect_joint_limits":
                self.session.respect_limits = bool(p.value)
            elif p.name == "singular_policy":
                self.session.set_singular_policy(p.value)
            elif p.name == "tool_orientation_rpy":
                self.session.set_tool_rpy(None if p.value is None else list(p.value))
            elif p.name == "trajectory.jump_threshold":
                self.session.jump_threshold = float(p.value)
        self.publish_diagnostics()

    # ------------------------------------------------------------ callbacks
    def _guarded(self, what, fn):
        """Run a callback's work; an unexpected exception is logged and reported, and the node goes on.

        Once SIGINT/SIGTERM has shut the context down, a callback still running fails
        to publish: that is the end of the node, not a bug, and one line says so.
        """
        try:
            fn()
        except Exception as e:
            if not self.context.ok():
                if not self._shutdown_noted:
                    self._shutdown_noted = True
                    # not the node's logger: that one would also try /rosout and print why it cannot
                    rclpy.logging.get_logger(f"{self.get_name()}.shutdown").info(f"a message on {what} was not answered ({type(e).__name__})")
                return
            # a bug must not take the node down: report it, keep serving
            self.session.stats.errors += 1
            self.session.stats.last_ok = False
            self.session.stats.last_error = f"internal error in {what}: {type(e).__name__}: {e}"
            self.get_logger().error(self.session.stats.last_error + "\n" + traceback.format_exc())
            self.report()

    def _queued(self, sub, msg):
        """``msg``, then up to ``TAKE_BATCH`` more messages already queued on ``sub`` (see TAKE_BATCH)."""
        yield msg
        for _ in range(TAKE_BATCH):
            if not self.context.ok():
                return
            try:
                with sub.handle:
                    taken = sub.handle.take_message(sub.msg_type, sub.raw)
            except Exception:  # destroyed, or the context is shutting down: the executor takes it from here
                return
            if taken is None:
                return
            yield taken[0]

    def on_target(self, msg):
        for m in self._queued(self.sub_target, msg):
            self._guarded("~/target", lambda m=m: self._point(m))

    def on_target_pose(self, msg):
        for m in self._queued(self.sub_target_pose, msg):
            self._guarded("~/target_pose", lambda m=m: self._pose(m))

    def _point(self, msg):
        frame, p = conv.point_of(msg)
        self.answer(msg.header.stamp, self.session.solve_point(p, frame))

    def _pose(self, msg):
        frame, T = conv.pose_of(msg)
        self.answer(msg.header.stamp, self.session.solve_pose(T, frame))

    def on_path(self, msg):
        """A nav_msgs/Path → one JointTrajectory point per pose (not resampled) and a joint-state stream."""
        self._guarded("~/path", lambda: self._path(msg))

    def _path(self, msg):
        rate = float(self.get_parameter("trajectory.rate_hz").value)
        frames, targets, times = conv.path_content(msg, self.session.chain.n == 6)
        result = self.session.solve_path(targets, frames, times, rate)
        if not result.ok:
            self.warn_throttled("path", result.error)
            self.report()
            return
        if result.report.jumps:
            self.get_logger().warn(self.session.stats.last_warning)
        names = self.session.chain.joint_names
        self.pub_trajectory.publish(conv.joint_trajectory(msg.header.stamp, names, result.q, result.velocities, result.times))
        self._start_stream(result.q, rate)
        self.publish_diagnostics()

    def _start_stream(self, q, rate):
        if self._stream is not None:
            self.destroy_timer(self._stream[0])
        self._stream = [self.create_timer(1.0 / rate, self._stream_step), q, 0]

    def _stream_step(self):
        timer, q, i = self._stream
        names = self.session.chain.joint_names
        self._last_output = (list(names), [float(v) for v in q[i]])
        self.pub_joint_states.publish(conv.joint_state(self.get_clock().now().to_msg(), names, q[i]))
        self._stream[2] = i + 1
        if i + 1 >= len(q):
            self.destroy_timer(timer)
            self._stream = None

    def on_joint_states(self, msg):
        names, positions = conv.joint_state_content(msg)
        if self._last_output is not None and names == self._last_output[0] and np.allclose(positions, self._last_output[1]):
            return  # our own chosen branch coming back through a remap
        self.session.set_reference(names, positions)

    def answer(self, stamp, result):
        names = self.session.chain.joint_names
        if not result.ok:
            reason = next((r for r, words in REJECTION_REASONS if any(w in result.error for w in words)), "other")
            key = f"rejected: {reason}"
            self.session.stats.extra[key] = str(int(self.session.stats.extra.get(key, 0)) + 1)
            self.warn_throttled("target", f"target not answered: {result.error}")
            self.report()
            self.markers.update(stamp, result)
            return
        if result.warning:
            self.warn_throttled("answer", result.warning)
        writer = self._writer
        chosen = result.chosen_q
        # the chosen branch first: it is what a controller waits for, and each publish costs ~0.1 ms in rclpy
        self.pub_joint_states.publish(writer.fill(stamp, chosen))
        self._last_output = (list(names), [float(v) for v in chosen])
        for q in result.q:
            self.pub_solutions.publish(writer.fill(stamp, q))
        self.markers.update(stamp, result)

    def warn_throttled(self, kind, text):
        """Log a warning at most once per ``WARN_PERIOD_S`` per kind.

        (rclpy's own ``throttle_duration_sec`` inspects the caller's frame on
        every call, ~0.3 ms, even when it then logs nothing.)
        """
        now = time.monotonic()
        if now - self._warned_at.get(kind, -1e9) >= WARN_PERIOD_S:
            self._warned_at[kind] = now
            self.get_logger().warn(text)

    def report(self):
        """Report an error on /diagnostics now, or within 0.1 s if one was just published (bursts are coalesced)."""
        if time.monotonic() - self._diag_at >= DIAGNOSTICS_MIN_PERIOD_S:
            self.publish_diagnostics()
        else:
            self._diag_pending = True

    def _diagnostics_tick(self):
        if self._diag_pending or time.monotonic() - self._diag_at >= DIAGNOSTICS_PERIOD_S - 1e-3:
            self.publish_diagnostics()

    def publish_diagnostics(self):
        self._diag_at = time.monotonic()
        self._diag_pending = False
        level, message, values = self.session.diagnostics()
        self.pub_diagnostics.publish(conv.diagnostic_array(self.get_clock().now().to_msg(), f"{self.get_name()}: IK", self.session.chain.name,
                                                           level, message, values))


def main(args=None):
    """Console script ``ik_node``: run until SIGINT/SIGTERM (exit 0); exit 1 if the robot cannot be served."""
    rclpy.init(args=args)
    try:
        node = IkNode()
    except StartupError as e:
        rclpy.logging.get_logger(NODE_NAME).error(str(e))
        rclpy.try_shutdown()
        return 1
    try:
        rclpy.spin(node)
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    except Exception:  # a signal that shuts the context down while spin builds its wait set
        if rclpy.ok():
            raise
    finally:
        node.destroy_node()
        rclpy.try_shutdown()
    return 0


if __name__ == "__main__":
    sys.exit(main())
