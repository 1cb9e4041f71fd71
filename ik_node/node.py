"""
The ik_node ROS 2 node: a thin rclpy adapter over :class:`ik_core.session.IkSession`.

Topics (relative to the node; remap as usual):

* in  ``~/target`` (geometry_msgs/PointStamped), ``~/target_pose``
  (geometry_msgs/PoseStamped, 6-DOF arms), ``~/look_at`` (geometry_msgs/PointStamped:
  a pan–tilt unit points its tool axis, ``look_at_axis``, at the point), ``~/path``
  (nav_msgs/Path: every pose solved, one continuous branch followed), ``joint_states``
  (sensor_msgs/JointState from other nodes: seeds the branch choice; a
  message equal to our own last output is ignored, so remapping our output
  onto it does not feed back).  Every message is checked by
  :mod:`ik_node.validation` first; one that fails is logged (throttled),
  counted and reported on ``/diagnostics``, and the node goes on;
* out ``~/solutions`` (one JointState per branch, the target's header
  stamp), ``~/joint_states`` (the chosen branch; after a path, the path's
  joint states streamed at ``trajectory.rate_hz``), ``~/trajectory``
  (trajectory_msgs/JointTrajectory of a fully solved path), ``/diagnostics``
  (DiagnosticArray at 1 Hz and after every error — a burst of errors
  coalesced to 10 Hz; counts of targets received, answered and
  ``rejected: <reason>``; the last path's report), ``~/markers``
  (visualization_msgs/MarkerArray: every branch as an arm, see
  :mod:`ik_node.markers`).

The robot: from ``urdf_path`` or ``robot_description`` at start-up, or, with
``robot_description_topic`` set, from that topic (std_msgs/String, transient
local) and reloaded on every new description: see :mod:`ik_node.description`.

QoS: reliable, depth ``qos.depth`` (1000), for subscriptions and publishers
(``~/path``: ``PATH_QOS_DEPTH``); with ``qos.sensor_data`` the target
subscriptions use the sensor-data profile (best effort), which matches both
reliable and best-effort publishers of high-rate streams.  Publishers stay
reliable (they match either kind of subscriber).  Parameters: see
``config/ik_node.yaml``, docs/node.md, and :mod:`ik_node.parameters` for the
ranges of the numeric ones.

Threads: every callback runs on the executor's one thread, except the
solving of a path.  ``~/path`` is taken as bytes; its callback checks the
length and hands the bytes to the path thread (:class:`PathWorker`), which
reads them into arrays (:mod:`ik_node.cdr`), solves them (the session works
in chunks, outside its lock) and serializes the trajectory, then wakes the
executor through a guard condition to publish it.  So a long path never
delays point targets, and no conversion of thousands of poses holds the
interpreter.  A new robot replaces the session on the executor's thread; the path thread
takes the session once per path, and a path solved for a robot that was replaced meanwhile
is refused, not published.  Memory is bounded: a path of at most ``trajectory.max_poses``
poses (~2 KB each while it is solved), and at most ``PATH_QUEUE`` paths
waiting behind it (a further one is refused with that reason).
"""

from __future__ import annotations

import faulthandler
import logging
from pathlib import Path
import queue
import signal
import sys
import threading
import time
import traceback

from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus
from geometry_msgs.msg import PointStamped, PoseStamped
from ik_core import DEFAULT_POSITION_TOLERANCE, load_urdf, UnsupportedChain
from ik_core.answer_status import path_status, target_status
from ik_core.look_at import check_look_axis, DEFAULT_LOOK_AXIS
from ik_core.model.urdf_model import import_yourdfpy_without_meshes
from ik_core.model.urdf_source import path_label
from ik_core.numerics.jit import COMPILING
from ik_core.reasons import reason_code
from ik_core.session import (
    IkSession,
    OwnOutputs,
    PathResult,
    REFERENCE_REFUSED,
    SINGULAR_POLICIES,
    value_reason,
)
from ik_core.short_arms import DEFAULT_PARTIAL_POSE, PARTIAL_POSE_MODES
from ik_core.solvers import DEFAULT_STRUCTURE_TOLERANCE, SOLVERS, unknown_solver_words
from ik_core.text import REASON_LIMIT, shorten, shorten_all
from ik_core.turn_copies import MAX_BRANCHES
from nav_msgs.msg import Path as PathMsg
import numpy as np
from rcl_interfaces.msg import ParameterDescriptor, ParameterType, SetParametersResult
import rclpy
from rclpy.event_handler import PublisherEventCallbacks, SubscriptionEventCallbacks
from rclpy.exceptions import (
    InvalidParameterTypeException,
    InvalidParameterValueException,
    ParameterUninitializedException,
)
from rclpy.executors import ExternalShutdownException, SingleThreadedExecutor
from rclpy.impl.implementation_singleton import rclpy_implementation
from rclpy.node import Node
from rclpy.parameter import Parameter
from rclpy.qos import DurabilityPolicy, qos_profile_sensor_data, QoSProfile, ReliabilityPolicy
from sensor_msgs.msg import JointState
from std_msgs.msg import String
from trajectory_msgs.msg import JointTrajectory

from . import cdr
from . import conversions as conv
from . import validation as val
from .compiling import CompileReport
from .description import DescriptionStatus
from .drops import TargetDrops
from .markers import BranchMarkers
from .parameters import constraints, range_reason, RANGES

NODE_NAME = 'ik_node'
# history depth: at 1 kHz, a 1 s stall of a loaded machine is queued, not lost (newest-only
# streams: qos.sensor_data)
QOS_DEPTH = 1000
WARN_PERIOD_S = 1.0  # a repeated warning is logged at most once per second (per kind)
DIAGNOSTICS_MIN_PERIOD_S = 0.1  # an error is reported at once, a burst of them coalesced to 10 Hz
DIAGNOSTICS_PERIOD_S = 1.0
# a target callback also takes up to this many more queued targets of its topic: rclpy's executor
# builds a whole wait set for every message it hands out, 15-30 % of the node's CPU in the 1 kHz
# soak (measured); a batch costs one.  Bounded, so timers and services wait at most a batch
# (~10 ms).
TAKE_BATCH = 50
# /diagnostics counts unanswered targets by reason, "rejected: <reason>", and refused paths, "paths
# rejected: <reason>": an ik_core reason by its code (ik_core.reasons.ReasonCode.key); the node's
# and the session's own refusals by the first of these that occurs in the message, else "other"
REJECTION_REASONS = (
    ('zero quaternion', ('zero quaternion',)),
    ('not finite', ('must be three finite numbers', 'must be finite', 'not finite')),
    ('unknown frame', ('frame_id',)),
    ('too long', ('more than trajectory.max_poses',)),
    ('empty', ('has no poses',)),
    ('bad stamps', ('pose stamps', 'stamp nanosec')),
    ('malformed', ('is malformed',)),
    ('unreachable', ('unreachable',)),
    ('singular', ('singular target',)),
    ('outside joint limits', ('outside the joint limits',)),
    ('FK check failed', ('passed the FK check',)),
    ('pose on a short arm', ('pose targets need',)),
    ('no robot', ('no robot loaded yet',)),
    ('robot changed', ('the robot changed',)),
)
PATH_QOS_DEPTH = 4  # history of ~/path: paths not taken yet (each of trajectory.max_poses at most)
PATH_QUEUE = 4  # paths taken and waiting for the path thread; one more is refused
SWITCH_INTERVAL_S = 0.001  # main(): a waiting thread gets the interpreter in 1 ms (default 5 ms)
# the graph is looked at for another node of the same name every SAME_NAME_CHECK_S after
# start-up, SAME_NAME_CHECKS times or until one is found (discovery on one host usually takes
# well under a second, but several seconds on a loaded machine; the node serves meanwhile)
SAME_NAME_CHECK_S = 1.5
SAME_NAME_CHECKS = 6
JOINT_LIMITS = 'joint_limits.'  # the prefix of the per-joint limit parameters


def rejection_reason(error):
    """Return the ``rejected: <reason>`` key word of an error (see REJECTION_REASONS)."""
    code = reason_code(error)
    if code:  # an ik_core Reason (not NONE, not words)
        return code.key
    return next((r for r, words in REJECTION_REASONS if any(w in error for w in words)), 'other')


class StartupError(RuntimeError):
    """The node cannot serve: the robot does not load, or no solver fits it."""


class PathWorker:
    """
    One daemon thread that runs ``work(job)`` for each submitted job, in order.

    At most ``PATH_QUEUE`` jobs wait; :meth:`submit` raises ``queue.Full``
    beyond that.  ``work`` must not raise (the node passes a guarded one).
    """

    def __init__(self, work):
        self._jobs = queue.Queue(maxsize=PATH_QUEUE)
        self._work = work
        self._thread = threading.Thread(target=self._run, name='ik_node paths', daemon=True)
        self._thread.start()

    def submit(self, job):
        self._jobs.put_nowait(job)

    def _run(self):
        while True:
            job = self._jobs.get()
            if job is None:
                return
            self._work(job)

    def stop(self, timeout=1.0):
        """Ask the thread to end after its current job; wait at most ``timeout`` s for it."""
        try:
            while True:  # jobs not started are dropped
                self._jobs.get_nowait()
        except queue.Empty:
            pass
        self._jobs.put(None)
        self._thread.join(timeout)


def default_urdf_path():
    """
    ``urdf/custom_3R_new.urdf`` from the installed share directory.

    Else from the source tree.
    """
    try:
        from ament_index_python.packages import get_package_share_directory

        p = Path(get_package_share_directory('ik_node')) / 'urdf' / 'custom_3R_new.urdf'
        if p.is_file():
            return str(p)
    except Exception:  # not installed through colcon/ament: use the source tree
        pass
    return str(Path(__file__).resolve().parents[1] / 'urdf' / 'custom_3R_new.urdf')


def _descriptor(description, type_, read_only=False, constraints=''):
    return ParameterDescriptor(
        description=description,
        type=type_,
        read_only=read_only,
        additional_constraints=constraints,
    )


def _ranged(name, description, type_, read_only=False):
    """Return a descriptor whose constraints state the range in ``parameters.RANGES``."""
    return _descriptor(description, type_, read_only, constraints(name))


def queued_messages(context, sub, msg, info=None):
    """
    ``(msg, info)``, then up to ``TAKE_BATCH`` more ``(message, message info)`` queued on ``sub``.

    See TAKE_BATCH.  (bench/echo_node.py answers the same way, so that its round trip is the
    node's floor.)
    """
    yield msg, info
    for _ in range(TAKE_BATCH):
        if not context.ok():
            return
        try:
            with sub.handle:
                taken = sub.handle.take_message(sub.msg_type, sub.raw)
        except (
            Exception
        ):  # destroyed, or the context is shutting down: the executor takes it from here
            return
        if taken is None:
            return
        yield taken


class _CoreLogForward(logging.Handler):
    """
    Records of the ``ik_core`` logger (a kernel compile said aloud) as the node's log lines.

    A compile's announcement (its :data:`~ik_core.numerics.jit.COMPILING` attribute) also goes
    to ``on_compile(what, seconds)``.
    """

    def __init__(self, logger, on_compile=None):
        super().__init__(logging.INFO)
        self.logger = logger
        self.on_compile = on_compile

    def emit(self, record):
        text = shorten(record.getMessage(), REASON_LIMIT)
        (self.logger.warning if record.levelno >= logging.WARNING else self.logger.info)(text)
        compiling = getattr(record, COMPILING, None)
        if compiling is not None and self.on_compile is not None:
            self.on_compile(*compiling)


def forward_core_log(logger, on_compile=None):
    """
    Send the ``ik_core`` logger's records to ``logger`` (rclpy's), instead of bare stderr.

    ``on_compile(what, seconds)``: called with each compile's announcement.
    """
    core = logging.getLogger('ik_core')
    for old in [h for h in core.handlers if isinstance(h, _CoreLogForward)]:
        core.removeHandler(old)
    core.addHandler(_CoreLogForward(logger, on_compile))
    core.propagate = False


class IkNode(Node):
    """Point and pose targets in, every IK branch and the chosen one out."""

    def __init__(self, **kwargs):
        super().__init__(NODE_NAME, **kwargs)
        # a kernel compile (first use on this machine) is reported on /diagnostics while it runs
        self.compiling = CompileReport(self._publish_compiling, self.get_logger().info)
        forward_core_log(self.get_logger(), self.compiling.started)
        try:
            self._declare_parameters()
            self.check_ranges()
            self._setup()
        except (InvalidParameterTypeException, InvalidParameterValueException) as e:
            raise StartupError(f'a parameter cannot be used: {e}') from None

    def _declare_parameters(self):
        P = ParameterType
        solvers = ['auto', *SOLVERS]
        self.declare_parameter(
            'urdf_path',
            '',
            _descriptor(
                "robot file; empty: the package's urdf/custom_3R_new.urdf",
                P.PARAMETER_STRING,
                True,
            ),
        )
        self.declare_parameter(
            'robot_description',
            '',
            _descriptor('URDF text; overrides urdf_path when set', P.PARAMETER_STRING, True),
        )
        self.declare_parameter(
            'robot_description_topic',
            '',
            _descriptor(
                'std_msgs/String topic of URDF text (reliable, transient local): the robot is '
                'loaded '
                'from its first message and reloaded on every new one, targets are refused until '
                'then; empty: the robot of urdf_path or robot_description',
                P.PARAMETER_STRING,
                True,
            ),
        )
        self.declare_parameter(
            'base_link',
            '',
            _descriptor('first link of the chain; empty: the URDF root', P.PARAMETER_STRING, True),
        )
        self.declare_parameter(
            'tip_link',
            '',
            _descriptor(
                "last link of the chain; empty: the arm's end (its tool0, end_effector or flange)",
                P.PARAMETER_STRING,
                True,
            ),
        )
        self.declare_parameter(
            'solver',
            'auto',
            _descriptor(
                'IK solver, changeable at run time',
                P.PARAMETER_STRING,
                False,
                'one of: ' + ', '.join(solvers),
            ),
        )
        self.declare_parameter(
            'look_at_axis',
            list(DEFAULT_LOOK_AXIS),
            _descriptor(
                'the tool-frame direction that ~/look_at targets point at their point (a '
                "pan–tilt unit); default the tool frame's x axis",
                P.PARAMETER_DOUBLE_ARRAY,
                False,
                '3 finite numbers, not all zero',
            ),
        )
        self.declare_parameter(
            'tool_orientation_rpy',
            Parameter.Type.DOUBLE_ARRAY,
            _descriptor(
                'URDF rpy (rad, X-Y-Z fixed angles) of the tool for point targets on 6-DOF arms; '
                'unset: the home orientation',
                P.PARAMETER_DOUBLE_ARRAY,
                False,
                '3 finite numbers',
            ),
        )
        self.declare_parameter(
            'respect_joint_limits',
            True,
            _descriptor('drop branches outside the URDF limits', P.PARAMETER_BOOL),
        )
        self.declare_parameter(
            'position_tolerance',
            DEFAULT_POSITION_TOLERANCE,
            _ranged(
                'position_tolerance',
                'm (and rad for poses): FK check of every branch',
                P.PARAMETER_DOUBLE,
            ),
        )
        self.declare_parameter(
            'structure_tolerance',
            DEFAULT_STRUCTURE_TOLERANCE,
            _ranged(
                'structure_tolerance',
                "relative to the robot's size: how far axes may miss a "
                'solvable structure (then refined)',
                P.PARAMETER_DOUBLE,
                True,
            ),
        )
        self.declare_parameter(
            'singular_policy',
            'reject',
            _descriptor(
                'targets with infinitely many solutions: reject (publish nothing) or '
                'representative',
                P.PARAMETER_STRING,
                False,
                'one of: reject, representative',
            ),
        )
        self.declare_parameter(
            'partial_pose',
            DEFAULT_PARTIAL_POSE,
            _descriptor(
                'arms with fewer than six joints, poses they cannot take: closest (every branch '
                'of '
                'the controlled components, each with its offset from the pose) or reject (only '
                'branches that reproduce the whole pose)',
                P.PARAMETER_STRING,
                False,
                'one of: ' + ', '.join(PARTIAL_POSE_MODES),
            ),
        )
        self.declare_parameter(
            'max_branches',
            MAX_BRANCHES,
            _ranged(
                'max_branches',
                'the most branches one answer carries, 2π copies of joints that turn more than '
                'once included (the rest are counted on ~/status and /diagnostics)',
                P.PARAMETER_INTEGER,
            ),
        )
        self.declare_parameter(
            'trajectory.steps',
            50,
            _ranged('trajectory.steps', 'path sampling steps per segment', P.PARAMETER_INTEGER),
        )
        self.declare_parameter(
            'trajectory.rate_hz',
            50.0,
            _ranged(
                'trajectory.rate_hz',
                'rate of the joint-state stream of a solved path, and its '
                'time_from_start when the Path carries no times',
                P.PARAMETER_DOUBLE,
            ),
        )
        self.declare_parameter(
            'trajectory.jump_threshold',
            0.17453292519943295,
            _ranged(
                'trajectory.jump_threshold',
                'rad: a larger joint step between consecutive answers or path steps is reported',
                P.PARAMETER_DOUBLE,
            ),
        )
        self.declare_parameter(
            'trajectory.max_poses',
            20_000,
            _ranged(
                'trajectory.max_poses',
                'longest Path solved (~2 KB of memory per pose while it is '
                'solved); a longer one is refused',
                P.PARAMETER_INTEGER,
            ),
        )
        self.declare_parameter(
            'redundancy.joint',
            '',
            _descriptor(
                '7-DOF arms: the joint held while the other six are solved (a joint name; empty: '
                'none)',
                P.PARAMETER_STRING,
            ),
        )
        self.declare_parameter(
            'redundancy.value',
            'current',
            ParameterDescriptor(
                description='the held joint\'s value: "current" (its latest joint_states '
                'position) or radians',
                dynamic_typing=True,
                additional_constraints='"current" or a finite number of radians',
            ),
        )
        self.declare_parameter(
            'reachability.map',
            '',
            _descriptor(
                'a map file of python -m ik_core reach (.npz), published as a PointCloud2 on '
                '~/reachability (transient local); empty: none',
                P.PARAMETER_STRING,
                True,
            ),
        )
        self.declare_parameter(
            'qos.sensor_data',
            False,
            _descriptor(
                'best-effort target subscriptions for high-rate streams', P.PARAMETER_BOOL, True
            ),
        )
        self.declare_parameter(
            'qos.depth',
            QOS_DEPTH,
            _ranged(
                'qos.depth',
                'history depth of every subscription and publisher: a 1 kHz stream '
                'survives a stall of depth ms',
                P.PARAMETER_INTEGER,
                True,
            ),
        )

    def _setup(self):
        topic = self.get_parameter('robot_description_topic').value
        # the topic's descriptions, when there is one (before any callback: parameters report)
        self.description = DescriptionStatus(self._resolved(topic)) if topic else None
        depth = int(self.get_parameter('qos.depth').value)
        reliable = QoSProfile(depth=depth, reliability=ReliabilityPolicy.RELIABLE)
        # QoS event handlers are waitables that rclpy's executor adds to its wait set on every
        # wake-up (~20 µs each here); only the target subscriptions keep the default
        # incompatible-QoS/type warnings, where a mismatch is a user's usual mistake
        quiet = {'event_callbacks': PublisherEventCallbacks(use_default_callbacks=False)}
        # before the robot: loading it may compile its family's kernels, reported here
        self.pub_diagnostics = self.create_publisher(
            DiagnosticArray, '/diagnostics', reliable, **quiet
        )
        # None until a robot description arrives on the topic (see ik_node.description); None
        # also while it loads (the compile report reads it)
        self.session = None
        try:
            if not topic:
                self.session = self._load_session()
        finally:  # loaded or refused: its compile, if any, is over
            self.compiling.done()
        # the joint positions we published (chain order): known when they come back as input
        self.own_outputs = OwnOutputs()
        self.drops = TargetDrops()
        # (timer, joint path, next index) of the joint-state stream of the last path
        self._stream = None
        self._diag_lock = threading.Lock()  # the path thread reports too
        sensor = QoSProfile(
            depth=depth,
            reliability=qos_profile_sensor_data.reliability,
            durability=qos_profile_sensor_data.durability,
        )
        targets_qos = sensor if self.get_parameter('qos.sensor_data').value else reliable
        self.pub_solutions = self.create_publisher(JointState, '~/solutions', reliable, **quiet)
        self.pub_joint_states = self.create_publisher(
            JointState, '~/joint_states', reliable, **quiet
        )
        self.pub_trajectory = self.create_publisher(
            JointTrajectory, '~/trajectory', reliable, **quiet
        )
        self.pub_answer = self.create_publisher(JointTrajectory, '~/answer', reliable, **quiet)
        self.pub_status = self.create_publisher(DiagnosticStatus, '~/status', reliable, **quiet)

        def counted(topic):
            """Keep rclpy's default warnings and count the middleware's lost-message events."""
            return {
                'event_callbacks': SubscriptionEventCallbacks(
                    message_lost=lambda e: self.drops.lost(topic, e.total_count_change)
                )
            }

        self.sub_target = self.create_subscription(
            PointStamped, '~/target', self.on_target, targets_qos, **counted('~/target')
        )
        self.sub_target_pose = self.create_subscription(
            PoseStamped, '~/target_pose', self.on_target_pose, targets_qos,
            **counted('~/target_pose'),
        )
        quiet_sub = {'event_callbacks': SubscriptionEventCallbacks(use_default_callbacks=False)}
        self.sub_look_at = self.create_subscription(
            PointStamped, '~/look_at', self.on_look_at, targets_qos, **quiet_sub
        )
        paths_qos = QoSProfile(depth=PATH_QOS_DEPTH, reliability=ReliabilityPolicy.RELIABLE)
        self.create_subscription(PathMsg, '~/path', self.on_path, paths_qos, raw=True, **quiet_sub)
        self.create_subscription(
            JointState, 'joint_states', self.on_joint_states, reliable, **quiet_sub
        )
        self.add_on_set_parameters_callback(self.validate_parameters)
        self.add_post_set_parameters_callback(self.apply_parameters)
        self._writer = (
            None if self.session is None else conv.JointStateWriter(self.session.chain.joint_names)
        )
        self._warned_at = {}  # kind of warning -> monotonic time it was last logged
        self._shutdown_noted = False
        self._diag_at = 0.0  # monotonic time of the last /diagnostics message
        self._diag_pending = False
        self.create_timer(
            DIAGNOSTICS_MIN_PERIOD_S,
            lambda: self.guarded('the diagnostics timer', self._diagnostics_tick),
        )
        # ~/markers for RViz; its markers.* parameters are declared there
        self.markers = BranchMarkers(self, None if self.session is None else self.session.chain)
        self._reachability_note = None  # what ~/reachability published, for /diagnostics
        self._publish_reachability()
        self._solved_paths = queue.SimpleQueue()  # the path thread's results, published here
        self._path_done = self.create_guard_condition(
            lambda: self.guarded('~/path', self._publish_paths)
        )
        self.paths = PathWorker(lambda job: self.guarded('~/path', lambda: self._solve_path(job)))
        if topic:
            self._subscribe_description(topic)
        else:
            self._declare_joint_limits(self.session)
            self.get_logger().info(f'robot {self._robot_text(self.session)}')
        self._same_name_checks = SAME_NAME_CHECKS
        self._same_name_timer = self.create_timer(
            SAME_NAME_CHECK_S, lambda: self.guarded('the start-up check', self._check_same_name)
        )

    def _check_same_name(self):
        """Warn once if another node of this name and namespace is on the graph."""
        self._same_name_checks -= 1
        me = (self.get_name(), self.get_namespace())
        count = sum(1 for n in self.get_node_names_and_namespaces() if n == me)
        if count > 1 or self._same_name_checks <= 0:
            self.destroy_timer(self._same_name_timer)
        if count > 1:
            name = self.get_fully_qualified_name()
            self.get_logger().warn(
                f'{count - 1} other node(s) named {shorten(name)} on the graph: each target '
                'is answered by every one of them (give this one another name: -r __node:=NAME)'
            )
            self._books().stats.extra['same_name_nodes'] = str(count)
            self.report()

    @staticmethod
    def _robot_text(session):
        c = session.chain
        return (
            f"'{shorten(c.name)}': {c.n} joints {shorten_all(c.joint_names)} "
            f'({shorten(c.base_link)} -> {shorten(c.tip_link)}); solver {session.choice.why}'
        )

    def _books(self):
        """Where targets are counted: the session, or the description's books before a robot."""
        return self.description if self.session is None else self.session

    # ------------------------------------------------------------ start-up
    def _publish_reachability(self):
        """
        Publish ``~/reachability`` once, from the file of ``reachability.map``.

        A bad file is logged and reported on /diagnostics; the node serves on.
        """
        path = self.get_parameter('reachability.map').value
        if not path:
            return
        from ik_core.reach import ReachMap
        from sensor_msgs.msg import PointCloud2

        from . import reachability

        self.pub_reachability = self.create_publisher(
            PointCloud2, '~/reachability', reachability.QOS
        )
        try:
            m = ReachMap.load(path)
            msg = reachability.map_cloud(m, self.get_clock().now().to_msg())
        except Exception as e:  # any fault of the file: the node serves without the map
            why = str(e) if isinstance(e, ValueError) else f'{type(e).__name__}: {e}'
            self._note_reachability(f'error: {shorten(why, 200)}')
            self.get_logger().error(
                f'reachability.map: {shorten(why, REASON_LIMIT)}; ~/reachability not published'
            )
            return
        self.pub_reachability.publish(msg)
        what = (f'{msg.width} of {len(m.reachable)} voxels reached, '
                f'frame {shorten(msg.header.frame_id)!r}')
        # before a robot description arrives (robot_description_topic) there is no robot to compare
        if (
            self.session is not None
            and m.joint_names
            and m.joint_names != list(self.session.chain.joint_names)
        ):
            what += f'; the map is of another robot ({shorten(m.robot)!r})'
            self.get_logger().warn(f'reachability.map {shorten(path)}: {what}')
        self._note_reachability(what)
        self.get_logger().info(f'~/reachability: {what} ({shorten(path)})')

    def _note_reachability(self, what):
        """Keep ``what`` for /diagnostics (key ``reachability``), also across robot reloads."""
        self._reachability_note = what
        self._books().stats.extra['reachability'] = what

    def check_ranges(self):
        """Raise :class:`StartupError` if a declared numeric parameter is outside its range."""
        for name in RANGES:
            if self.has_parameter(name):
                reason = range_reason(name, self.get_parameter(name).value)
                if reason is not None:
                    raise StartupError(f'parameter refused: {reason}')

    def _load_session(self):
        gp = lambda name: self.get_parameter(name).value  # noqa: E731
        if gp('robot_description'):  # text, never a path
            try:
                source = val.description_text(gp('robot_description'))
            except val.MessageError as e:
                raise StartupError(f'cannot load the robot (robot_description): {e}') from None
            return self._session_for(source, 'robot_description')
        source = Path(gp('urdf_path') or default_urdf_path())
        return self._session_for(source, path_label(source))

    def _session_for(self, source, label):
        """
        Return an IkSession of the robot in ``source`` (a path, or URDF text).

        The parameters as they are.

        Raises :class:`StartupError` naming ``label`` when the robot does not load or no
        solver serves it.
        """
        gp = lambda name: self.get_parameter(name).value  # noqa: E731
        try:
            chain = load_urdf(
                source, base_link=gp('base_link') or None, tip_link=gp('tip_link') or None
            )
        except ValueError as e:
            raise StartupError(f'cannot load the robot ({label}): {e}') from None
        try:
            session = IkSession(
                chain,
                gp('solver'),
                gp('respect_joint_limits'),
                gp('position_tolerance'),
                None,
                gp('structure_tolerance'),
                gp('singular_policy'),
                gp('partial_pose'),
                gp('redundancy.joint'),
                gp('redundancy.value'),
            )
        except (UnsupportedChain, ValueError) as e:
            hint = (
                '; set the parameter redundancy.joint'
                if chain.n == 7 and not gp('redundancy.joint')
                else ''
            )
            raise StartupError(f'no solver for the robot ({label}): {e}{hint}') from None
        self._apply_tool_orientation(session)
        session.jump_threshold = float(gp('trajectory.jump_threshold'))
        session.max_branches = int(gp('max_branches'))
        return session

    def _declare_joint_limits(self, session):
        """
        Declare ``joint_limits.<joint>`` for every joint of ``session``'s chain.

        The default is the robot file's pair; a value given at start-up (``-p``, a params file)
        is validated and applied as a set of it would be at run time.  Limits of joints the
        chain no longer has (another robot) are undeclared.  Call with ``self.session`` set.
        """
        names = session.chain.joint_names
        for joint in list(self.get_parameters_by_prefix(JOINT_LIMITS[:-1])):
            if joint not in names:
                self.undeclare_parameter(JOINT_LIMITS + joint)
        todo = []
        for joint, (lo, hi) in zip(names, session.loaded_limits.tolist()):
            if self.has_parameter(JOINT_LIMITS + joint):
                continue
            descriptor = _descriptor(
                f'[lower, upper] rad: the limits {joint!r} is solved within, inside the robot '
                f"file's [{lo:.6g}, {hi:.6g}]; settable at run time",
                ParameterType.PARAMETER_DOUBLE_ARRAY,
                False,
                f'2 numbers, {lo:.6g} <= lower <= upper <= {hi:.6g}',
            )
            todo.append((JOINT_LIMITS + joint, [lo, hi], descriptor))
        if not todo:
            return
        try:
            self.declare_parameters('', todo)
        except (InvalidParameterValueException, InvalidParameterTypeException) as e:
            raise StartupError(f'joint_limits refused: {shorten(e, REASON_LIMIT)}') from None
        except Exception as e:  # a joint name that is no parameter name (rclpy's checks)
            self.get_logger().warn(
                f'joint_limits.* not declared: {type(e).__name__}: {shorten(e, REASON_LIMIT)}'
            )

    def _apply_tool_orientation(self, session):
        try:
            rpy = self.get_parameter('tool_orientation_rpy').value
        except ParameterUninitializedException:
            rpy = None  # unset: the home orientation
        try:
            session.set_tool_rpy(None if rpy is None else list(rpy))
            session.set_look_axis(list(self.get_parameter('look_at_axis').value))
        except ValueError as e:
            raise StartupError(str(e)) from None

    # ------------------------------------------------------------ robot description topic
    def _resolved(self, topic):
        """Return the full name of ``topic``; :class:`StartupError` if it is not a topic name."""
        try:
            return self.resolve_topic_name(topic)
        except RuntimeError as e:  # rcl's words, without the C source location
            why = str(e).split(', at ')[0].removeprefix('failed to resolve name: ')
            raise StartupError(
                f'robot_description_topic {shorten(repr(topic))} cannot be used: {why}'
            ) from None

    def _subscribe_description(self, topic):
        """Take the robot from ``topic`` (see :mod:`ik_node.description`)."""
        # as robot_state_publisher publishes it: the latest description reaches late subscribers
        latched = QoSProfile(
            depth=1,
            reliability=ReliabilityPolicy.RELIABLE,
            durability=DurabilityPolicy.TRANSIENT_LOCAL,
        )
        self.sub_description = self.create_subscription(
            String, topic, self.on_robot_description, latched
        )
        unused = [n for n in ('urdf_path', 'robot_description') if self.get_parameter(n).value]
        if unused:
            self.get_logger().warn(
                f'{" and ".join(unused)} not used: the robot comes from {self.description.topic}'
            )
        self.get_logger().info(
            f'{self.description.waiting_reason}; targets are refused until then'
        )

    def on_robot_description(self, msg):
        self.guarded('robot_description', lambda: self._robot_description(msg))

    def _robot_description(self, msg):
        where = f'robot description on {self.description.topic}'
        try:
            text = val.robot_description(msg)
            if text == self.description.text:
                self.get_logger().info(f'{where}: the loaded one again, nothing to reload')
                return
            session = self._session_for(text, 'URDF text')
        except (val.MessageError, StartupError) as e:
            return self._description_refused(f'{where} refused: {e}')
        self._take_session(session, text)

    def _take_session(self, session, text):
        """Serve ``session``'s robot from now on; what depends on the chain is rebuilt first."""
        old = self.session
        if self._stream is not None:  # the joint states of the old robot's last path stop
            self.destroy_timer(self._stream[0])
            self._stream = None
        self._writer = conv.JointStateWriter(session.chain.joint_names)
        self.markers.set_chain(session.chain)
        self.own_outputs.clear()
        self.description.took(text)
        if self._reachability_note is not None:  # a new robot's counters start empty
            session.stats.extra['reachability'] = self._reachability_note
        # one assignment: the path thread reads self.session once per path (see the module doc)
        self.session = session
        try:
            self._declare_joint_limits(session)
        except StartupError as e:  # the new robot serves within its file's limits
            self.get_logger().error(str(e))
        if old is None:
            self.get_logger().info(
                f'robot from {self.description.topic}: {self._robot_text(session)}'
            )
        else:
            self.get_logger().info(
                f"robot reloaded from {self.description.topic}, '{shorten(old.chain.name)}' "
                f'replaced by {self._robot_text(session)}'
            )
        self.publish_diagnostics()

    def _description_refused(self, error):
        """Log, count and report a refused description; the robot, if any, stays."""
        error = shorten(error, REASON_LIMIT)
        self.description.refuse(error)
        session = self.session
        if session is None:
            self.get_logger().error(f'{error}; still no robot')
        else:
            with session.lock:
                session.stats.errors += 1
                session.stats.last_ok = False
                session.stats.last_error = error
            self.get_logger().error(f"{error}; the robot stays '{shorten(session.chain.name)}'")
        self.report()

    def _no_robot(self, what, header=None):
        """Refuse a target (or a path: ``what``) that came before any robot."""
        reason = self.description.waiting_reason
        self.description.reject(f'{what} refused: {reason}')
        self.description.count(f'{"paths " if what == "path" else ""}rejected: no robot')
        self.warn_throttled('no robot', f'{what} not answered: {reason}')
        self.report()
        if header is not None and self.pub_status.get_subscription_count():
            values = {
                'stamp': f'{header.stamp.sec}.{header.stamp.nanosec:09d}',
                'frame_id': shorten(header.frame_id),
                'branches': '0',
            }
            self.pub_status.publish(
                conv.diagnostic_status(f'{self.get_name()}: answer', '', 2, reason, values)
            )

    # ------------------------------------------------------------ parameters
    def validate_parameters(self, params):
        """
        Refuse an invalid set of values with the reason; no side effects here.

        The set is checked as one: the held joint's value against the joint and the limits as
        they are after the whole set (``redundancy.joint``, ``redundancy.value`` and
        ``joint_limits.*`` together).  The reason is one line; no exception reaches the
        parameter service.
        """
        try:
            reason = self._parameters_reason(params)
        except Exception as e:  # a bug must not break the parameter service, nor show in it
            names = shorten(', '.join(p.name for p in params))
            self.get_logger().error(
                f'checking parameters {names}: {type(e).__name__}: {shorten(e, REASON_LIMIT)}'
            )
            reason = f'{names}: the value cannot be checked, so it is refused'
        if reason is None:
            return SetParametersResult(successful=True)
        reason = shorten(reason, REASON_LIMIT)
        names = shorten(', '.join(p.name for p in params))
        self.get_logger().warn(f'parameters refused ({names}): {reason}')
        return SetParametersResult(successful=False, reason=reason)

    def _parameters_reason(self, params):
        """None if the set ``params`` may be taken, else why not (the first fault)."""
        for p in params:
            reason = self._parameter_reason(p)
            if reason is not None:
                return reason
        names = {p.name for p in params}
        if not any(n.startswith(('redundancy.', JOINT_LIMITS)) for n in names):
            return None
        joint, value = self._redundancy_after(params)
        if not isinstance(joint, str):
            return 'redundancy.joint must be a string'
        if self.session is None:  # the robot to come is checked when it is loaded
            return value_reason(value)
        try:
            limits = self.session.limits_with(self._joint_limits_after(params))
        except ValueError as e:
            return str(e)
        return self.session.check_redundancy(joint, value, limits=limits)

    def _parameter_reason(self, p):
        """None if parameter ``p`` alone may take its value, else why not."""
        if p.name == 'solver':
            return 'solver must be a string' if not isinstance(p.value, str) else (
                self._solver_reason(p.value)
            )
        if p.name in RANGES:
            return range_reason(p.name, p.value)
        if p.name == 'look_at_axis':
            return check_look_axis([] if p.value is None else list(p.value))
        if p.name == 'tool_orientation_rpy':
            value = [] if p.value is None else list(p.value)
            if len(value) not in (0, 3):
                return f'tool_orientation_rpy needs 3 numbers, got {len(value)}'
            return IkSession.check_tool_rpy(value)
        if p.name == 'singular_policy' and p.value not in SINGULAR_POLICIES:
            return f'singular_policy must be one of {list(SINGULAR_POLICIES)}'
        if p.name == 'partial_pose' and p.value not in PARTIAL_POSE_MODES:
            return f'partial_pose must be one of {list(PARTIAL_POSE_MODES)}'
        if p.name.startswith(JOINT_LIMITS):
            value = [] if p.value is None else list(p.value)
            if len(value) != 2:
                return f'a joint_limits pair is [lower, upper] rad, got {len(value)} numbers'
        return None

    def _solver_reason(self, name):
        """None if solver ``name`` may be set (before a robot: if it exists), else why not."""
        if self.session is not None:
            return self.session.check_solver(name)
        if name != 'auto' and name not in SOLVERS:
            return unknown_solver_words(name)
        return None

    def apply_parameters(self, params):
        self.guarded('set_parameters', lambda: self._apply_parameters(params))

    def _apply_parameters(self, params):
        # the robot to come is loaded with the parameters as they are then
        if self.session is None:
            self.publish_diagnostics()
            return
        for p in params:
            if p.name == 'solver':
                self.session.set_solver(p.value)
                self.get_logger().info(f'solver set to {p.value}: {self.session.choice.why}')
            elif p.name == 'position_tolerance':
                self.session.position_tolerance = float(p.value)
            elif p.name == 'respect_joint_limits':
                self.session.respect_limits = bool(p.value)
            elif p.name == 'singular_policy':
                self.session.set_singular_policy(p.value)
            elif p.name == 'tool_orientation_rpy':
                self.session.set_tool_rpy(None if p.value is None else list(p.value))
            elif p.name == 'look_at_axis':
                self.session.set_look_axis(list(p.value))
            elif p.name == 'partial_pose':
                self.session.set_partial_pose(p.value)
            elif p.name == 'trajectory.jump_threshold':
                self.session.jump_threshold = float(p.value)
            elif p.name == 'max_branches':
                self.session.max_branches = int(p.value)
        held = any(p.name.startswith('redundancy.') for p in params)
        limits = None
        if any(p.name.startswith(JOINT_LIMITS) for p in params):
            limits = self.session.limits_with(self._joint_limits_after(params))
            if np.array_equal(limits, self.session.chain.limits):
                limits = None  # the same limits (a declaration at start-up): nothing to rebuild
        if limits is not None:
            self.session.set_limits(limits, self._redundancy_after(params) if held else None)
            self.get_logger().info(
                f'joint limits {self._limits_text()}; solver {self.session.choice.why}'
            )
        elif held:
            self.session.set_redundancy(*self._redundancy_after(params))
        if held:
            self.get_logger().info(
                f'redundancy: {self.session.redundancy_text() or "none"}; '
                f'solver {self.session.choice.why}'
            )
        self.publish_diagnostics()

    def _limits_text(self):
        """Return the narrowed joints' limits, ``"joint1 [-1, 1]"``, for the log."""
        c, s = self.session.chain, self.session
        narrowed = [
            f'{shorten(n)} [{lo:.6g}, {hi:.6g}]'
            for n, (lo, hi), loaded in zip(c.joint_names, c.limits.tolist(), s.loaded_limits)
            if [lo, hi] != loaded.tolist()
        ]
        return ', '.join(narrowed[:8]) or 'as in the robot file'

    def _joint_limits_after(self, params):
        """``{joint: [lower, upper]}`` of every ``joint_limits.*`` with ``params`` applied."""
        # get_parameters_by_prefix's keys are the joint names (the prefix and its dot dropped)
        out = {
            joint: list(p.value)
            for joint, p in self.get_parameters_by_prefix(JOINT_LIMITS[:-1]).items()
            if p.value is not None
        }
        for p in params:
            if p.name.startswith(JOINT_LIMITS) and p.value is not None:
                out[p.name[len(JOINT_LIMITS):]] = list(p.value)
        return out

    def _redundancy_after(self, params):
        """``(redundancy.joint, redundancy.value)`` as they are with ``params`` applied."""
        values = {p.name: p.value for p in params}
        joint = values.get('redundancy.joint', self.get_parameter('redundancy.joint').value)
        value = values.get('redundancy.value', self.get_parameter('redundancy.value').value)
        return joint, value

    # ------------------------------------------------------------ callbacks
    def guarded(self, what, fn):
        """
        Run a callback's work.

        An unexpected exception is logged and reported, and the node goes on.

        Once SIGINT/SIGTERM has shut the context down, a callback still running fails
        to publish: that is the end of the node, not a bug, and one line says so.
        """
        try:
            fn()
            if self.compiling.done():  # fn compiled kernels: the usual status follows at once
                self.publish_diagnostics()
        except Exception as e:
            self.compiling.done()
            if not self.context.ok():
                if not self._shutdown_noted:
                    self._shutdown_noted = True
                    # not the node's logger: that one would also try /rosout and print why it
                    # cannot
                    rclpy.logging.get_logger(f'{self.get_name()}.shutdown').info(
                        f'a message on {what} was not answered ({type(e).__name__})'
                    )
                return
            # a bug must not take the node down: report it, keep serving
            error = f'internal error in {what}: {type(e).__name__}: {shorten(e, 400)}'
            books = self._books()
            with books.lock:
                books.stats.errors += 1
                books.stats.last_ok = False
                books.stats.last_error = error
            self.get_logger().error(error + '\n' + shorten(traceback.format_exc(), 4000))
            self.report()

    # (message, message info): rclpy passes the info to a callback that takes two arguments
    def on_target(self, msg, info):
        self._take_targets(self.sub_target, msg, info, '~/target', self._point)

    def on_look_at(self, msg, info):
        self._take_targets(self.sub_look_at, msg, info, '~/look_at', self._look_at)

    def on_target_pose(self, msg, info):
        self._take_targets(self.sub_target_pose, msg, info, '~/target_pose', self._pose)

    def _take_targets(self, sub, msg, info, what, solve):
        """Answer ``msg`` and the targets queued behind it; count the ones lost before."""
        publishers = sub.get_publisher_count()
        for m, i in queued_messages(self.context, sub, msg, info):
            seq = None if i is None else i.get('publication_sequence_number')
            self.drops.taken(what, seq, publishers)
            self.guarded(what, lambda m=m: solve(m))

    def _point(self, msg, what='target', look_at=False):
        """Answer a PointStamped: a point target, or (``look_at``) a look-at target."""
        if self.session is None:
            return self._no_robot(what, msg.header)
        try:
            frame, p = val.point_target(msg)
        except val.MessageError as e:
            return self.answer(msg.header, self.session.reject(str(e)))
        solve = self.session.solve_look_at if look_at else self.session.solve_point
        self.answer(msg.header, solve(p, frame))

    def _look_at(self, msg):
        self._point(msg, 'look-at target', look_at=True)

    def _pose(self, msg):
        if self.session is None:
            return self._no_robot('pose target', msg.header)
        try:
            frame, T = val.pose_target(msg)
        except val.MessageError as e:
            return self.answer(msg.header, self.session.reject(str(e)))
        self.answer(msg.header, self.session.solve_pose(T, frame))

    def on_path(self, raw):
        """
        Return a serialized nav_msgs/Path.

        Refused at once if too long, else to the path thread.
        """
        self.guarded('~/path', lambda: self._take_path(raw))

    def _take_path(self, raw):
        if self.session is None:
            return self._no_robot('path')
        max_poses = int(self.get_parameter('trajectory.max_poses').value)
        try:
            val.path_arrays(raw, max_poses, header_only=True)
            rate = float(self.get_parameter('trajectory.rate_hz').value)
            self.paths.submit((raw, max_poses, rate))
        except val.MessageError as e:
            self._path_refused(str(e), by_session=False, raw=raw)
        except queue.Full:
            busy = f'{PATH_QUEUE} paths already wait to be solved; send it again later'
            self._path_refused(busy, by_session=False, raw=raw)

    def _solve_path(self, job):
        """On the path thread: bytes → arrays → solved → bytes (see :meth:`_publish_paths`)."""
        raw, max_poses, rate = job
        session = self.session  # once: a new robot may replace it meanwhile
        try:
            path = val.path_arrays(raw, max_poses)
            want_poses = session.target_kind() == 'pose'
            frames, targets, times = val.path_targets(path, want_poses, max_poses)
        except val.MessageError as e:
            self._solved_paths.put((None, str(e), None, rate, session, raw))
        else:
            result = session.solve_path(targets, frames, times, rate)
            data = None
            if result.ok:
                data = cdr.write_joint_trajectory(
                    path.stamp,
                    '',
                    session.chain.joint_names,
                    result.q,
                    result.velocities,
                    result.times,
                )
            self._solved_paths.put((result, result.error, data, rate, session, raw))
        self._path_done.trigger()

    def _publish_paths(self):
        """On the executor's thread: publish what the path thread solved (or report why not)."""
        while True:
            try:
                result, error, data, rate, session, raw = self._solved_paths.get_nowait()
            except queue.Empty:
                return
            if session is not self.session:
                changed = 'the robot changed while the path was solved; send it again'
                self._path_refused(changed, by_session=False, raw=raw)
            elif result is None or not result.ok:
                self._path_refused(error, by_session=result is not None, raw=raw, result=result)
            else:
                if result.warning:
                    self.get_logger().warn(f'path: {shorten(result.warning, REASON_LIMIT)}')
                if result.report.jumps:
                    jumps = result.report.as_dict()['path_jumps']
                    self.get_logger().warn(f'path joint jumps at steps {shorten(jumps, 400)}')
                self.pub_trajectory.publish(data)
                self._publish_path_status(raw, result)
                self._start_stream(result.q, rate)
                self.report()

    def _path_refused(self, error, by_session, raw=None, result=None):
        """Count, log and report an unsolved path (``by_session``: the session counted it)."""
        books = self._books()
        if not by_session:
            books.reject(f'path refused: {error}')
        books.count(f'paths rejected: {rejection_reason(error)}')
        self.warn_throttled('path', f'path not solved: {shorten(error, REASON_LIMIT)}')
        self.report()
        if raw is not None:
            if result is None:
                n = 0 if self.session is None else self.session.chain.n
                result = PathResult(False, None, np.empty((0, n)), np.empty(0), None, error)
            self._publish_path_status(raw, result)

    def _publish_path_status(self, raw, result):
        """One ``~/status`` per path (see ik_core.answer_status), while someone listens."""
        if self.session is None or not self.pub_status.get_subscription_count():
            return
        stamp, frame = cdr.path_header(raw)
        steps = 0 if result.report is None else len(result.report.counts)
        level, message, values = path_status(
            result, self.session.choice.name, stamp, frame, steps
        )
        self.pub_status.publish(
            conv.diagnostic_status(f'{self.get_name()}: path', '', level, message, values)
        )

    def _start_stream(self, q, rate):
        if self._stream is not None:
            self.destroy_timer(self._stream[0])
        timer = self.create_timer(
            1.0 / rate, lambda: self.guarded('the path stream', self._stream_step)
        )
        self._stream = [timer, q, 0]

    def _stream_step(self):
        timer, q, i = self._stream
        names = self.session.chain.joint_names
        msg = conv.joint_state(self.get_clock().now().to_msg(), names, q[i])
        self.pub_joint_states.publish(msg)
        self.own_outputs.add(list(msg.position))
        self._stream[2] = i + 1
        if i + 1 >= len(q):
            self.destroy_timer(timer)
            self._stream = None

    def on_joint_states(self, msg):
        self.guarded('joint_states', lambda: self._joint_state(msg))

    def _joint_state(self, msg):
        if self.session is None:
            self.description.count('joint_states ignored: no robot')
            return
        try:
            names, positions = val.joint_state(msg)
            label, why = self.session.take_reference(names, positions, echo=self.own_outputs)
        except val.MessageError as e:
            label, why = e.label, str(e)
            self.session.refuse_reference(label, why)
        if label in REFERENCE_REFUSED:
            self.warn_throttled('joint_states', f'joint_states refused ({label}): {why}')
            self.report()

    def answer(self, header, result):
        """Publish one target's answer: joint states, ~/answer, ~/status, markers."""
        stamp = header.stamp
        if not result.ok:
            self.session.count(f'rejected: {rejection_reason(result.error)}')
            self.warn_throttled(
                'target', f'target not answered: {shorten(result.error, REASON_LIMIT)}'
            )
            self.report()
            self._publish_answer(header, result)
            self.markers.update(stamp, result)
            return
        if result.warning:
            self.warn_throttled('answer', shorten(result.warning, REASON_LIMIT))
        writer = self._writer
        chosen = result.chosen_q
        # the chosen branch first: it is what a controller waits for, and each publish costs ~0.1
        # ms in rclpy
        self.pub_joint_states.publish(writer.fill(stamp, chosen))
        self.own_outputs.add(writer.msg.position.tolist())
        # every branch only while someone listens (a volatile topic: nobody misses one); writing
        # and publishing a message per branch is most of a 3R target's callback
        if self.pub_solutions.get_subscription_count():
            for q in result.q:
                self.pub_solutions.publish(writer.fill(stamp, q))
        self._publish_answer(header, result)
        self.markers.update(stamp, result)

    def _publish_answer(self, header, result):
        """
        ``~/answer`` and ``~/status`` of one target, each only while someone listens.

        ~/answer: the target's stamp and frame, the chain's joint names, one point per branch,
        the chosen one first (none when there is none).  ~/status: see ik_core.answer_status.
        """
        frame = shorten(header.frame_id)
        stamp = (header.stamp.sec, header.stamp.nanosec)
        if self.pub_answer.get_subscription_count():
            q = result.q
            if result.chosen is not None and result.chosen != 0:
                order = [result.chosen, *(i for i in range(len(q)) if i != result.chosen)]
                q = q[order]
            self.pub_answer.publish(
                cdr.write_joint_positions(stamp, frame, self.session.chain.joint_names, q)
            )
        if self.pub_status.get_subscription_count():
            level, message, values = target_status(
                result,
                self.session.choice.name,
                stamp,
                header.frame_id,
                None if result.ok else rejection_reason(result.error),
            )
            self.pub_status.publish(
                conv.diagnostic_status(f'{self.get_name()}: answer', '', level, message, values)
            )

    def warn_throttled(self, kind, text):
        """
        Log a warning at most once per ``WARN_PERIOD_S`` per kind.

        (rclpy's own ``throttle_duration_sec`` inspects the caller's frame on
        every call, ~0.3 ms, even when it then logs nothing.)
        """
        now = time.monotonic()
        if now - self._warned_at.get(kind, -1e9) >= WARN_PERIOD_S:
            self._warned_at[kind] = now
            self.get_logger().warn(text)

    def report(self):
        """
        Report an error on /diagnostics now.

        Or within 0.1 s if one was just published (bursts are coalesced).
        """
        with self._diag_lock:
            if time.monotonic() - self._diag_at < DIAGNOSTICS_MIN_PERIOD_S:
                self._diag_pending = True
                return
        self.publish_diagnostics()

    def _diagnostics_tick(self):
        if self._diag_pending or time.monotonic() - self._diag_at >= DIAGNOSTICS_PERIOD_S - 1e-3:
            self.publish_diagnostics()

    def destroy_node(self):
        """Stop the path thread (paths still waiting are dropped), then the node."""
        if hasattr(self, 'paths'):
            self.paths.stop()
        super().destroy_node()

    def _publish_compiling(self, level, message, values):
        """Publish the status of a compile in progress (:class:`CompileReport`'s thread)."""
        self._publish_status(self.session, level, shorten(message, REASON_LIMIT), values)

    def publish_diagnostics(self):
        if self.compiling.active:  # its own thread reports it until it is done
            return
        with self._diag_lock:
            self._diag_at = time.monotonic()
            self._diag_pending = False
        session = self.session
        if session is None:
            level, message, values = self.description.diagnostics()
        else:
            level, message, values = session.diagnostics()
            if self.description is not None:
                values.update(self.description.values())
        values.update(self.drops.values())
        self._publish_status(session, level, message, values)

    def _publish_status(self, session, level, message, values):
        """Publish one ``<node>: IK`` status on /diagnostics, its hardware id the robot's name."""
        self.pub_diagnostics.publish(
            conv.diagnostic_array(
                self.get_clock().now().to_msg(),
                f'{self.get_name()}: IK',
                '' if session is None else shorten(session.chain.name),
                level,
                message,
                values,
            )
        )


def _shut_down(executor):
    """Shut ``executor`` and rclpy down; a signal's handler may have shut the context already."""
    executor.shutdown()
    try:
        rclpy.try_shutdown()
    except rclpy_implementation.RCLError:  # "rcl_shutdown already called": the handler was first
        pass


# s a failure inside spin waits for rclpy's signal thread to shut the context down (SIGINT is
# raised in the main thread as soon as it arrives, inside whatever call the executor is in, while
# that thread shuts the context down a moment later)
SIGNAL_SHUTDOWN_WAIT_S = 1.0


def _shutting_down():
    """Return True if the context is shut down, or is within SIGNAL_SHUTDOWN_WAIT_S."""
    deadline = time.monotonic() + SIGNAL_SHUTDOWN_WAIT_S
    while rclpy.ok():
        if time.monotonic() > deadline:
            return False
        time.sleep(0.01)
    return True


# the node while it spins: SIGINT then only lets rclpy shut the context down (_on_sigint)
_spinning = []


def _on_sigint(signum, frame):
    """
    Python's handler of SIGINT, which rclpy's own handler calls after its own work.

    rclpy's handler wakes its signal thread, which shuts the context down; its executor's spin
    then ends (ExternalShutdownException) and the node is destroyed after that shutdown.  So
    while the node spins this raises nothing: a KeyboardInterrupt there would end spin at once,
    inside whatever rclpy call it is in, and the node would be destroyed while the signal thread
    still shuts the context down (which can crash in native code).  During start-up and during
    a kernel compile, which can take tens of seconds, it raises KeyboardInterrupt, as Python's
    default handler does, so that the node stops at once.
    """
    if not _spinning or _spinning[0].compiling.active:
        raise KeyboardInterrupt


def main(args=None):
    """
    Console script ``ik_node``: run until SIGINT/SIGTERM (exit 0); exit 1 if it cannot serve.

    The interpreter's switch interval is set to ``SWITCH_INTERVAL_S``, so
    that the executor's thread waits at most that long for the interpreter
    while the path thread solves a path.
    """
    # a crash in native code (numba's threads, the middleware) leaves every thread's Python stack
    # in the log instead of a bare exit status
    faulthandler.enable()
    import_yourdfpy_without_meshes()  # the node reads URDF as kinematics only
    signal.signal(signal.SIGINT, _on_sigint)  # before rclpy.init, whose handler calls it
    rclpy.init(args=args)
    # made first: a signal during the node's start-up (loading the robot) shuts the context down,
    # and an executor could no longer be made
    executor = SingleThreadedExecutor()
    try:
        node = IkNode()
    except StartupError as e:
        rclpy.logging.get_logger(NODE_NAME).error(shorten(e, REASON_LIMIT))
        _shut_down(executor)
        return 1
    except (KeyboardInterrupt, Exception) as e:
        # a signal during the start-up: SIGINT raises KeyboardInterrupt (rclpy's handler chains to
        # Python's), and either signal shuts the context down under the node being built, whose
        # next publisher or subscription then fails to be created (rclpy's RCLError, "context is
        # invalid").  That is a stop, not a fault.
        if not isinstance(e, KeyboardInterrupt) and rclpy.ok():
            raise
        _shut_down(executor)
        return 0
    sys.setswitchinterval(SWITCH_INTERVAL_S)
    _spinning.append(node)
    try:
        executor.add_node(node)
        executor.spin()
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    except Exception:  # a signal that shuts the context down while spin builds its wait set
        if not _shutting_down():
            raise
    finally:
        executor.shutdown(timeout_sec=1.0)
        node.destroy_node()
        rclpy.try_shutdown()
    return 0


if __name__ == '__main__':
    sys.exit(main())
