"""
A mixed-traffic soak of a running ik_node.

The driver shared by test_node_soak.py and bench/robustness.py.

Targets at ``rate`` Hz for ``seconds`` on ``/<node>/target``, in random order:
valid (FK of random configurations of custom_3R_new), NaN, inf, huge (1e300),
unreachable (30 m away), and a wrong ``frame_id``.  Every message has a unique
header stamp (``sec``), so each answer on ``~/joint_states`` and
``~/solutions`` is matched to the target that caused it.  Optionally the
``solver`` parameter is switched between ``auto`` and ``pieper`` during the
stream (both solve this robot).

With ``side_traffic``, the stream is interleaved with joint states on
``/joint_states`` (100 Hz: valid, and malformed in every way the node
refuses or ignores — :data:`JOINT_STATE_KINDS`) and paths on ``~/path`` (5 Hz:
valid, and refused for each reason — :data:`PATH_KINDS`); the result counts
what was sent of each, and the trajectories that came back.
"""

from __future__ import annotations

from dataclasses import dataclass, field
import os
import time

from diagnostic_msgs.msg import DiagnosticArray
from geometry_msgs.msg import PointStamped
from ik_core import load_urdf
import numpy as np
from rcl_interfaces.srv import SetParameters
from rclpy.qos import QoSProfile, ReliabilityPolicy
from sensor_msgs.msg import JointState

from .ros_helpers import REPO

KINDS = ('valid', 'nan', 'inf', 'huge', 'unreachable', 'wrong_frame')
WEIGHTS = (0.6, 0.08, 0.08, 0.08, 0.08, 0.08)
STAMP0 = 1_000_000
# side traffic: kind -> the node's counter that must count it
JOINT_STATE_KINDS = {
    'valid': 'joint_states_used',
    'short': 'joint_states rejected: length mismatch',
    'velocity mismatch': 'joint_states rejected: length mismatch',
    'duplicate': 'joint_states rejected: duplicate names',
    'nan': 'joint_states rejected: not finite',
    'huge': 'joint_states rejected: out of range',
    'effort only': 'joint_states ignored: no positions',
    'other robot': 'joint_states ignored: other joints',
}
PATH_KINDS = {
    'valid': None,  # a trajectory comes back
    'zero quaternion': 'paths rejected: zero quaternion',
    'nan': 'paths rejected: not finite',
    'stamps out of order': 'paths rejected: bad stamps',
    'too long': 'paths rejected: too long',
    'empty': 'paths rejected: empty',
}
PATH_STAMP0 = 5_000_000
SOAK_MAX_POSES = 300  # the node's trajectory.max_poses when side traffic runs


def side_messages(rng, chain):
    """``(joint state maker, path maker)``: each returns ``(kind, message)`` for a draw."""
    from ik_core.presets import preset
    from nav_msgs.msg import Path

    from .hostile_messages import joint_state, path

    names = list(chain.joint_names)
    arc = preset('custom_3r_arc', 20).points

    def state():
        kind = list(JOINT_STATE_KINDS)[rng.integers(len(JOINT_STATE_KINDS))]
        q = rng.uniform(-3.0, 3.0, len(names))
        m = {
            'valid': lambda: joint_state(names, q),
            'short': lambda: joint_state(names, q[:-1]),
            'velocity mismatch': lambda: JointState(name=names, position=list(q), velocity=[0.0]),
            'duplicate': lambda: joint_state(names + names[:1], list(q) + [0.0]),
            'nan': lambda: joint_state(names, [q[0], float('nan'), q[2]]),
            'huge': lambda: joint_state(names, [1e300, q[1], q[2]]),
            'effort only': lambda: JointState(name=names, effort=list(q)),
            'other robot': lambda: joint_state(['gripper'], [0.01]),
        }[kind]()
        return kind, m

    def a_path(j):
        kind = list(PATH_KINDS)[rng.integers(len(PATH_KINDS))]
        if kind == 'empty':
            m = Path()
        elif kind == 'too long':
            m = path(np.repeat(arc[:1], SOAK_MAX_POSES + 1, axis=0))
        elif kind == 'stamps out of order':
            m = path(arc, stamps=[(len(arc) - i) * 10**8 for i in range(len(arc))])
        else:
            m = path(arc)
            o, p = m.poses[3].pose.orientation, m.poses[3].pose.position
            if kind == 'zero quaternion':
                o.x = o.y = o.z = o.w = 0.0
            elif kind == 'nan':
                p.y = float('nan')
        m.header.stamp.sec = PATH_STAMP0 + j
        return kind, m

    return state, a_path


def rss_mb(pid):
    """Resident memory of a process (VmRSS from /proc), MB; NaN once it has exited."""
    try:
        with open(f'/proc/{pid}/status') as f:
            return next(int(line.split()[1]) for line in f if line.startswith('VmRSS:')) / 1024.0
    except (OSError, StopIteration):
        return float('nan')


def cpu_s(pid):
    """CPU time (user + system) a process has used, s; NaN once it has been reaped."""
    try:
        with open(f'/proc/{pid}/stat') as f:
            fields = f.read().rsplit(')', 1)[1].split()
    except OSError:
        return float('nan')
    return (int(fields[11]) + int(fields[12])) / os.sysconf('SC_CLK_TCK')


@dataclass
class SoakResult:
    """What was sent and what came back, by kind."""

    sent: dict = field(default_factory=dict)
    answered: dict = field(default_factory=dict)
    # (stamp, why) of answers that must not exist or do not reach their target
    wrong: list = field(default_factory=list)
    solutions_for_invalid: int = 0
    seconds: float = 0.0
    rate: float = 0.0
    param_switches: int = 0
    probes: int = 0  # handshake targets sent before the stream (the node counts those it received)
    rss_before: float = 0.0
    rss_after: float = 0.0
    # after the last target: until every valid one was answered, or the drain timeout
    drain_seconds: float = 0.0
    # after the last target: until the last answer arrived (how far behind the node was)
    lag_seconds: float = 0.0
    # how long publishing took (the client keeps the rate if this is ~seconds)
    send_seconds: float = 0.0
    node_cpu: float = 0.0  # CPU seconds the node used while the stream was sent and drained
    client_cpu: float = 0.0
    node_values: dict = field(default_factory=dict)  # the node's last /diagnostics key/values
    joint_states_sent: dict = field(default_factory=dict)  # side traffic: kind -> count
    paths_sent: dict = field(default_factory=dict)
    trajectories: set = field(default_factory=set)  # stamps (sec) of the trajectories back
    valid_path_stamps: set = field(default_factory=set)

    @property
    def valid_missing(self):
        return self.sent.get('valid', 0) - self.answered.get('valid', 0)

    @property
    def rejected(self):
        """Return the node's own count of unanswered targets by reason (its last /diagnostics)."""
        return {
            k.split(': ', 1)[1]: int(v)
            for k, v in self.node_values.items()
            if k.startswith('rejected: ')
        }


def run_soak(
    context,
    node_name,
    pid,
    seconds,
    rate=1000.0,
    switch_solver=False,
    seed=9,
    drain=3.0,
    depth=1000,
    hooks=None,
    side_traffic=False,
):
    """
    Drive the node; returns a :class:`SoakResult` (no assertion here).

    ``depth``: the history of the client's publisher and subscriptions.  ``hooks``:
    ``{i: fn}``, ``fn()`` called right after target ``i`` is published (a fault
    injected mid-stream).  ``side_traffic``: joint states and paths too (see the
    module doc; the node must run with ``trajectory.max_poses`` = ``SOAK_MAX_POSES``).
    """
    import rclpy
    from rclpy.executors import SingleThreadedExecutor

    chain = load_urdf(REPO / 'urdf' / 'custom_3R_new.urdf')
    rng = np.random.default_rng(seed)
    node = rclpy.create_node(f'soak_client_{node_name}', context=context)
    ex = SingleThreadedExecutor(context=context)
    ex.add_node(node)
    qos = QoSProfile(depth=depth, reliability=ReliabilityPolicy.RELIABLE)
    chosen, solutions = {}, []
    last_arrival = [0.0]

    def on_chosen(m):
        chosen.setdefault(m.header.stamp.sec, list(m.position))
        last_arrival[0] = time.perf_counter()

    node.create_subscription(JointState, f'/{node_name}/joint_states', on_chosen, qos)
    node.create_subscription(
        JointState, f'/{node_name}/solutions', lambda m: solutions.append(m.header.stamp.sec), qos
    )
    diag, diag_stamp = {}, [0.0]

    def on_diag(msg):
        for st in msg.status:
            if st.name.startswith(f'{node_name}:'):
                diag.clear()
                diag.update((kv.key, kv.value) for kv in st.values)
                diag_stamp[0] = msg.header.stamp.sec + 1e-9 * msg.header.stamp.nanosec

    node.create_subscription(DiagnosticArray, '/diagnostics', on_diag, qos)
    pub = node.create_publisher(PointStamped, f'/{node_name}/target', qos)
    params = node.create_client(SetParameters, f'/{node_name}/set_parameters')
    side = []
    if side_traffic:
        from nav_msgs.msg import Path
        from trajectory_msgs.msg import JointTrajectory

        pub_state = node.create_publisher(JointState, '/joint_states', qos)
        paths_qos = QoSProfile(depth=10, reliability=ReliabilityPolicy.RELIABLE)
        pub_path = node.create_publisher(Path, f'/{node_name}/path', paths_qos)
        got_traj = set()
        node.create_subscription(
            JointTrajectory,
            f'/{node_name}/trajectory',
            lambda m: got_traj.add(m.header.stamp.sec),
            qos,
        )
        side = [pub_state, pub_path]
    deadline = time.monotonic() + 20.0

    def matched():
        return (
            pub.get_subscription_count()
            and node.count_publishers(f'/{node_name}/joint_states')
            and all(p.get_subscription_count() for p in side)
        )

    while time.monotonic() < deadline and not matched():
        ex.spin_once(timeout_sec=0.05)
    # probe handshake: offer a reachable target until it is answered, so no answer is lost to
    # matching
    probe = chain.fk_position(np.array([0.3, -0.4, 1.0]))
    stamp = 1
    while time.monotonic() < deadline:
        msg = PointStamped()
        msg.header.stamp.sec = stamp
        msg.point.x, msg.point.y, msg.point.z = (float(v) for v in probe)
        pub.publish(msg)
        t_end = time.monotonic() + 0.2
        while time.monotonic() < t_end and stamp not in chosen:
            ex.spin_once(timeout_sec=0.02)
        if stamp in chosen:
            break
        stamp += 1
    res = SoakResult(rate=rate, seconds=seconds, probes=stamp)
    if side_traffic:
        make_state, make_path = side_messages(np.random.default_rng(seed + 1), chain)
        every_state, every_path = max(1, int(rate / 100)), max(1, int(rate / 5))
    res.rss_before = rss_mb(pid)
    cpu0, ccpu0 = cpu_s(pid), time.process_time()
    n = int(seconds * rate)
    kinds = rng.choice(len(KINDS), size=n, p=WEIGHTS)
    kinds[-1] = (
        # the last target is valid: the node answers in order, so its answer means every target was
        # handled
        0
    )
    q = rng.uniform(-np.pi, np.pi, (n, 3))
    points = chain.fk_position(q)
    targets, kind_of = {}, {}
    period = 1.0 / rate
    t0 = time.perf_counter()
    from rcl_interfaces.msg import Parameter as ParameterMsg
    from rcl_interfaces.msg import ParameterType, ParameterValue

    for i in range(n):
        kind = KINDS[kinds[i]]
        p = {
            'valid': points[i],
            'nan': (float('nan'), 0.0, 1.0),
            'inf': (0.0, float('inf'), 1.0),
            'huge': (1e300, 0.0, 0.0),
            'unreachable': (30.0, 0.0, 0.0),
            'wrong_frame': points[i],
        }[kind]
        msg = PointStamped()
        msg.header.stamp.sec = STAMP0 + i
        msg.header.frame_id = 'camera_link' if kind == 'wrong_frame' else ''
        msg.point.x, msg.point.y, msg.point.z = (float(v) for v in p)
        targets[STAMP0 + i], kind_of[STAMP0 + i] = np.asarray(p, dtype=float), kind
        res.sent[kind] = res.sent.get(kind, 0) + 1
        pub.publish(msg)
        if side_traffic and i % every_state == every_state // 2:
            kind, m = make_state()
            res.joint_states_sent[kind] = res.joint_states_sent.get(kind, 0) + 1
            pub_state.publish(m)
        if side_traffic and i % every_path == every_path // 3:
            kind, m = make_path(sum(res.paths_sent.values()))
            res.paths_sent[kind] = res.paths_sent.get(kind, 0) + 1
            if kind == 'valid':
                res.valid_path_stamps.add(m.header.stamp.sec)
            pub_path.publish(m)
        if hooks and i in hooks:
            hooks[i]()
        if switch_solver and i % int(rate) == int(rate) // 2 and params.service_is_ready():
            value = ParameterValue(
                type=ParameterType.PARAMETER_STRING,
                string_value='pieper' if res.param_switches % 2 == 0 else 'auto',
            )
            params.call_async(
                SetParameters.Request(parameters=[ParameterMsg(name='solver', value=value)])
            )
            res.param_switches += 1
        due = t0 + (i + 1) * period
        while time.perf_counter() < due:
            ex.spin_once(timeout_sec=max(0.0, due - time.perf_counter()))
    res.send_seconds = time.perf_counter() - t0
    valid = [s for s, k in kind_of.items() if k == 'valid']
    t_end = time.monotonic() + drain

    def drained():
        return (
            STAMP0 + n - 1 in chosen
            and all(s in chosen for s in valid)
            and (not side_traffic or res.valid_path_stamps <= got_traj)
        )

    while time.monotonic() < t_end and not drained():
        ex.spin_once(timeout_sec=0.01)
    res.drain_seconds = time.perf_counter() - t0 - res.send_seconds
    res.lag_seconds = max(0.0, last_arrival[0] - t0 - res.send_seconds)
    res.node_cpu, res.client_cpu = cpu_s(pid) - cpu0, time.process_time() - ccpu0
    # the node's final counts: a /diagnostics (1 Hz at the latest) stamped after the drain (one
    # received after it may have been queued before, behind the others of a busy stream), and,
    # with side traffic, one that counts every malformed path: the path thread refuses them in
    # turn, and a loaded node's thread may still hold the last ones when the targets are drained
    refused_paths = sum(n for kind, n in res.paths_sent.items() if PATH_KINDS[kind])

    def counted():
        if diag_stamp[0] <= drained_at:
            return False
        return (
            not side_traffic
            or sum(int(v) for k, v in diag.items() if k.startswith('paths rejected: '))
            >= refused_paths
        )

    t_end, drained_at = time.monotonic() + max(5.0, drain / 4), time.time()
    while time.monotonic() < t_end and not counted():
        ex.spin_once(timeout_sec=0.05)
    res.node_values = dict(diag)
    res.rss_after = rss_mb(pid)
    if side_traffic:
        res.trajectories = set(got_traj)
    for s, pos in chosen.items():
        if s not in kind_of:
            continue  # the probe
        kind = kind_of[s]
        res.answered[kind] = res.answered.get(kind, 0) + 1
        if kind != 'valid':
            res.wrong.append((s, f'{kind} target answered'))
        elif np.linalg.norm(chain.fk_position(np.array(pos)) - targets[s]) > 1e-6:
            res.wrong.append((s, 'answer does not reach its target'))
    res.solutions_for_invalid = sum(1 for s in solutions if s in kind_of and kind_of[s] != 'valid')
    ex.remove_node(node)
    node.destroy_node()
    return res
