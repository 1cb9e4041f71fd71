"""
Driving a real ik_node process from the test process with rclpy (no mocks).

The environment (SHM transport, localhost discovery, this run's ROS_DOMAIN_ID)
is set by test/conftest.py before anything starts, and inherited by the node
subprocesses.
"""

from __future__ import annotations

import json
import os
from pathlib import Path
import signal
import subprocess
import sys
import time

from diagnostic_msgs.msg import DiagnosticArray
from geometry_msgs.msg import PointStamped, PoseStamped
from ik_core.geometry import quat_from_matrix
from nav_msgs.msg import Path as PathMsg
from rcl_interfaces.msg import Parameter as ParameterMsg
from rcl_interfaces.msg import ParameterType, ParameterValue
from rcl_interfaces.srv import SetParameters
import rclpy
from rclpy.executors import SingleThreadedExecutor
from rclpy.qos import QoSProfile, ReliabilityPolicy
from sensor_msgs.msg import JointState
from trajectory_msgs.msg import JointTrajectory

REPO = Path(__file__).resolve().parents[2]
IK_NODE = str(Path(sys.executable).parent / 'ik_node')


def spin_until(executor, predicate, timeout=10.0):
    """Spin until ``predicate()`` is true; False on timeout (no fixed sleeps anywhere)."""
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        if predicate():
            return True
        executor.spin_once(timeout_sec=0.02)
    return predicate()


class NodeProcess:
    """An ik_node subprocess (console script), discoverable before use, ended by its pid."""

    def __init__(self, name, params=(), extra_args=(), command=(IK_NODE,), env=None):
        self.name = name
        args = [*command, '--ros-args', '-r', f'__node:={name}']
        for k, v in params:
            args += ['-p', f'{k}:={v}']
        self.proc = subprocess.Popen(
            list(args) + list(extra_args),
            stdout=subprocess.PIPE,
            stderr=subprocess.STDOUT,
            text=True,
            env=os.environ.copy() if env is None else env,
        )

    def stop(self, sig=signal.SIGINT, timeout=None):
        """
        Signal the process; returns (exit code, seconds it took, output).

        A process still running ``timeout`` s (default :data:`EXIT_BOUND_S`) after the
        signal is killed (exit code -9).
        """
        timeout = EXIT_BOUND_S if timeout is None else timeout
        t0 = time.monotonic()
        if self.proc.poll() is None:
            self.proc.send_signal(sig)
        try:
            out, _ = self.proc.communicate(timeout=timeout)
        except subprocess.TimeoutExpired:
            self.proc.kill()
            out, _ = self.proc.communicate()
        return self.proc.returncode, time.monotonic() - t0, out


# how long a node may take to exit after SIGINT or SIGTERM before a test calls it hung: about
# 0.3 s on an idle machine, 2.5 s seen on a loaded 2-core one; the bound catches a hang, it
# does not time the exit (speed is the benchmarks' business)
EXIT_BOUND_S = 10.0


class Client:
    """A test-side node: publishes targets to one ik_node, records its answers."""

    def __init__(self, context, target_node, target_qos=10, joint_states_topic=None):
        self.node = rclpy.create_node(f'test_client_{target_node}', context=context)
        self.executor = SingleThreadedExecutor(context=context)
        self.executor.add_node(self.node)
        ns = f'/{target_node}'
        self.target_node = target_node
        qos = QoSProfile(depth=100, reliability=ReliabilityPolicy.RELIABLE)
        self.pub_point = self.node.create_publisher(PointStamped, f'{ns}/target', target_qos)
        self.pub_pose = self.node.create_publisher(PoseStamped, f'{ns}/target_pose', 10)
        self.pub_state = self.node.create_publisher(JointState, '/joint_states', 10)
        self.solutions, self.chosen, self.diagnostics = [], [], []
        self.subs = [
            self.node.create_subscription(
                JointState, f'{ns}/solutions', self.solutions.append, qos
            ),
            self.node.create_subscription(
                JointState, joint_states_topic or f'{ns}/joint_states', self.chosen.append, qos
            ),
        ]
        self.node.create_subscription(DiagnosticArray, '/diagnostics', self._diag, qos)
        self.param_client = self.node.create_client(SetParameters, f'{ns}/set_parameters')
        self.pub_path = self.node.create_publisher(PathMsg, f'{ns}/path', 10)
        self.trajectories = []
        self.node.create_subscription(
            JointTrajectory, f'{ns}/trajectory', self.trajectories.append, qos
        )
        self.stamp = 0

    def _diag(self, msg):
        self.diagnostics.extend(
            st for st in msg.status if st.name.startswith(f'{self.target_node}:')
        )

    def wait_connected(self, probe=(1.7018, 0.0164, 1.8294), timeout=20.0):
        """
        Wait until the node is discoverable both ways, then until a probe target is answered.

        Matching is not atomic: our reader may know the node's writer before the
        writer knows our reader, and an answer sent in between is lost.  So after
        the graph looks connected, a reachable ``probe`` point is offered (after 0.2 s,
        then 0.4 s, ... at most 1 s apart) until the answer to one of them arrives on both
        ~/solutions and ~/joint_states.  Any probe's answer counts: a loaded node may take
        longer than 0.2 s to answer (a UR5e with two-turn limits sends 512 branches).
        """
        if not self._matched(timeout):
            return False
        deadline = time.monotonic() + timeout
        sent = set()
        wait = 0.2
        while time.monotonic() < deadline:
            sent.add(self.send_point(probe))
            if spin_until(
                self.executor,
                lambda: (
                    any(m.header.stamp.sec in sent for m in self.chosen)
                    and any(m.header.stamp.sec in sent for m in self.solutions)
                ),
                wait,
            ):
                return True
            wait = min(2 * wait, 1.0)
        return False

    def _matched(self, timeout):
        ok = spin_until(
            self.executor,
            lambda: (
                self.pub_point.get_subscription_count() > 0
                and self.pub_pose.get_subscription_count() > 0
                and self.node.count_publishers(f'/{self.target_node}/solutions') > 0
                and self.param_client.service_is_ready()
            ),
            timeout,
        )
        # our own subscriptions must be matched too before the first answer is sent
        return ok and spin_until(
            self.executor, lambda: all(s.get_publisher_count() > 0 for s in self.subs), timeout
        )

    def _next_stamp(self):
        self.stamp += 1
        return self.stamp

    def send_point(self, p, frame=''):
        msg = PointStamped()
        msg.header.frame_id = frame
        msg.header.stamp.sec = self._next_stamp()
        msg.point.x, msg.point.y, msg.point.z = (float(v) for v in p)
        self.pub_point.publish(msg)
        return msg.header.stamp.sec

    def send_pose(self, T, frame=''):
        msg = PoseStamped()
        msg.header.frame_id = frame
        msg.header.stamp.sec = self._next_stamp()
        msg.pose.position.x, msg.pose.position.y, msg.pose.position.z = (
            float(v) for v in T[:3, 3]
        )
        q = quat_from_matrix(T[:3, :3])
        (
            msg.pose.orientation.x,
            msg.pose.orientation.y,
            msg.pose.orientation.z,
            msg.pose.orientation.w,
        ) = (float(v) for v in q)
        self.pub_pose.publish(msg)
        return msg.header.stamp.sec

    def answer(self, stamp, timeout=10.0):
        """
        (branches [positions], chosen positions) for the target with this stamp.

        Or None on timeout.
        """
        if not spin_until(
            self.executor, lambda: any(m.header.stamp.sec == stamp for m in self.chosen), timeout
        ):
            return None
        spin_until(self.executor, lambda: False, 0.05)  # drain anything queued with it
        branches = [list(m.position) for m in self.solutions if m.header.stamp.sec == stamp]
        chosen = next(list(m.position) for m in self.chosen if m.header.stamp.sec == stamp)
        return branches, chosen

    def error_after(self, stamp, timeout=10.0):
        """
        Return the diagnostics error message that follows a bad target.

        And check nothing was answered.
        """
        n0 = len(self.diagnostics)
        ok = spin_until(
            self.executor,
            lambda: any(st.level == b'\x02' for st in self.diagnostics[n0:]),
            timeout,
        )
        msgs = [st.message for st in self.diagnostics[n0:] if st.level == b'\x02']
        answered = any(m.header.stamp.sec == stamp for m in self.solutions + self.chosen)
        return (msgs[-1] if ok else None), answered

    def set_param(self, name, value, timeout=10.0):
        """Set a parameter through the node's standard service: (successful, reason)."""
        req = SetParameters.Request(
            parameters=[ParameterMsg(name=name, value=_parameter_value(value))]
        )
        fut = self.param_client.call_async(req)
        assert spin_until(self.executor, fut.done, timeout), 'parameter service did not answer'
        r = fut.result().results[0]
        return r.successful, r.reason

    def set_params(self, pairs, timeout=10.0):
        """Set ``[(name, value), ...]`` as one set (set_parameters_atomically)."""
        from rcl_interfaces.srv import SetParametersAtomically

        if not hasattr(self, 'atomic_client'):
            self.atomic_client = self.node.create_client(
                SetParametersAtomically, f'/{self.target_node}/set_parameters_atomically'
            )
        assert spin_until(self.executor, self.atomic_client.service_is_ready, timeout)
        req = SetParametersAtomically.Request(
            parameters=[ParameterMsg(name=n, value=_parameter_value(v)) for n, v in pairs]
        )
        fut = self.atomic_client.call_async(req)
        assert spin_until(self.executor, fut.done, timeout), 'parameter service did not answer'
        r = fut.result().result
        return r.successful, r.reason

    def send_path(self, points, R=None, times=None):
        """
        Publish a nav_msgs/Path; returns its stamp.

        Orientation R, or all-zero quaternions: none; pose stamps from times.
        """
        import numpy as np

        msg = PathMsg()
        msg.header.stamp.sec = self._next_stamp()
        q = quat_from_matrix(R) if R is not None else np.zeros(4)
        for i, p in enumerate(points):
            ps = PoseStamped()
            if times is not None:
                ps.header.stamp.sec, ns = divmod(
                    int(round((100.0 + times[i]) * 1e9)), 1_000_000_000
                )
                ps.header.stamp.nanosec = ns
            ps.pose.position.x, ps.pose.position.y, ps.pose.position.z = (float(v) for v in p)
            (
                ps.pose.orientation.x,
                ps.pose.orientation.y,
                ps.pose.orientation.z,
                ps.pose.orientation.w,
            ) = (float(v) for v in q)
            msg.poses.append(ps)
        self.pub_path.publish(msg)
        return msg.header.stamp.sec

    def trajectory(self, stamp, timeout=15.0):
        ok = spin_until(
            self.executor,
            lambda: any(t.header.stamp.sec == stamp for t in self.trajectories),
            timeout,
        )
        return next(t for t in self.trajectories if t.header.stamp.sec == stamp) if ok else None

    def latest_values(self):
        return {kv.key: kv.value for kv in self.diagnostics[-1].values} if self.diagnostics else {}

    def wait_reference(self, positions, names, timeout=5.0):
        """Publish an external joint state; wait until the diagnostics name it the reference."""
        assert spin_until(self.executor, lambda: self.pub_state.get_subscription_count() > 0)
        n0 = len(self.diagnostics)
        self.pub_state.publish(
            JointState(name=list(names), position=[float(v) for v in positions])
        )
        return spin_until(
            self.executor,
            lambda: any(
                kv.key == 'reference' and kv.value == 'external joint_states'
                for st in self.diagnostics[n0:]
                for kv in st.values
            ),
            timeout,
        )

    def destroy(self):
        self.executor.remove_node(self.node)
        self.node.destroy_node()


def _parameter_value(value):
    """Return a ParameterValue of a bool, str, float or sequence of floats."""
    pv = ParameterValue()
    if isinstance(value, bool):
        pv.type, pv.bool_value = ParameterType.PARAMETER_BOOL, value
    elif isinstance(value, str):
        pv.type, pv.string_value = ParameterType.PARAMETER_STRING, value
    elif isinstance(value, float):
        pv.type, pv.double_value = ParameterType.PARAMETER_DOUBLE, value
    else:
        pv.type, pv.double_array_value = (
            ParameterType.PARAMETER_DOUBLE_ARRAY,
            [float(v) for v in value],
        )
    return pv


def start_ups(cases, timeout=120):
    """
    Start ``ik_node`` with each argument list of ``cases`` in one process (startup_driver.py).

    Returns one ``(exit code, log)`` pair per case; the log is what that start-up wrote
    on stdout and stderr.  For start-ups that end by themselves (refusals): a node that
    starts serving would block the rest.
    """
    r = subprocess.run(
        [sys.executable, '-m', 'test.node.startup_driver', json.dumps(cases)],
        capture_output=True,
        text=True,
        timeout=timeout,
        cwd=REPO,
    )
    results = []
    for block in r.stderr.split('=== case ')[1:]:
        body, _, tail = block.partition('=== exit ')
        code = tail.split('\n', 1)[0].strip()
        log = body.split('\n', 1)[1] if '\n' in body else ''
        results.append((int(code) if code.lstrip('-').isdigit() else None, log))
    assert len(results) == len(cases), r.stdout + r.stderr
    return results
