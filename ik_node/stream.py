"""
``ik_stream``: publish a sampled line or arc to a running ik_node and print what comes back.

    ik_stream line --from X Y Z --to X Y Z [--via X Y Z ...] --steps 50 --rate 50
    ik_stream arc --start X Y Z --via X Y Z --end X Y Z
    ik_stream --preset dq_paper_line | dq_paper_arc | dq_demo_arc | custom_3r_arc
    ... --as-path   (one nav_msgs/Path to ~/path instead of a PointStamped stream)

Points stream to ``/<node>/target`` at ``--rate`` Hz; each step's answer is
matched by its header stamp.  Per step it prints which of the step's branches
was chosen ("branch 2/4", in the node's order), its angles and flags (``JUMP`` above
``--jump``, ``UNREACHABLE`` when nothing came back); then a summary.  Angles are radians, as the
node publishes them, or degrees with ``--degrees`` (``--jump`` then too; the convention of
``python -m ik_core``, :mod:`ik_core.cli_angles`).  Exit 0 when every step
was answered without a jump, 1 otherwise (a step unanswered, or a jump), 2 when no node answers or
on a user error: a missing or impossible argument (``--steps`` outside 1 to 10000, ``--rate``
outside the node's 0.1 to 1000 Hz, a NaN coordinate, three points that make no arc), told in one
line without a traceback. For a preset with a tool orientation (6-DOF arms) the client first sets
the node's ``tool_orientation_rpy`` so that streamed points carry it.
"""

from __future__ import annotations

import math
import os
import random
import sys
import time


def _parser():
    from ik_core.cli import OneLineParser
    from ik_core.cli_angles import add_degrees_argument
    from ik_core.presets import PRESETS

    p = OneLineParser(prog='ik_stream', description='Stream a Cartesian line or arc to ik_node.')
    p.add_argument(
        'shape', nargs='?', choices=['line', 'arc'], help='what to sample (or use --preset)'
    )
    p.add_argument('--from', dest='start', nargs=3, type=float, metavar=('X', 'Y', 'Z'))
    p.add_argument('--to', dest='end', nargs=3, type=float, metavar=('X', 'Y', 'Z'))
    p.add_argument('--start', dest='start', nargs=3, type=float, metavar=('X', 'Y', 'Z'))
    p.add_argument('--end', dest='end', nargs=3, type=float, metavar=('X', 'Y', 'Z'))
    p.add_argument(
        '--via',
        nargs=3,
        type=float,
        action='append',
        default=[],
        metavar=('X', 'Y', 'Z'),
        help='line: corners (repeatable); arc: the point it passes through',
    )
    p.add_argument('--preset', choices=PRESETS)
    p.add_argument('--steps', type=int, default=50, help='equal parts per segment (default 50)')
    p.add_argument('--rate', type=float, default=50.0, help='Hz (default 50)')
    p.add_argument(
        '--as-path',
        action='store_true',
        help='send one nav_msgs/Path and print the JointTrajectory',
    )
    p.add_argument('--node', default='ik_node', help="the ik_node's name (default ik_node)")
    p.add_argument(
        '--frame', default='', help="frame_id of the points (default: the robot's base)"
    )
    p.add_argument(
        '--jump',
        type=float,
        default=None,
        metavar='ANGLE',
        help='flag steps whose largest joint change exceeds this, rad (deg with --degrees; '
        'default 10 deg)',
    )
    add_degrees_argument(p)
    p.add_argument(
        '--timeout', type=float, default=10.0, help='s to wait for the node and for answers'
    )
    p.add_argument('--quiet', action='store_true', help='summary only')
    return p


def build_points(args):
    """``(points (M, 3), orientation or None, label)`` from the arguments."""
    from ik_core.paths import sample_arc, sample_polyline
    from ik_core.presets import preset
    import numpy as np

    if args.preset:
        pr = preset(args.preset, args.steps)
        return pr.points, pr.orientation, f'preset {pr.name} (for {pr.robot})'
    if args.shape == 'line':
        if args.start is None or args.end is None:
            raise ValueError('ik_stream line needs --from and --to')
        return (
            sample_polyline(np.array([args.start, *args.via, args.end]), args.steps),
            None,
            'line',
        )
    if args.shape == 'arc':
        if args.start is None or args.end is None or len(args.via) != 1:
            raise ValueError('ik_stream arc needs --start, one --via and --end')
        return sample_arc(args.start, args.via[0], args.end, args.steps), None, 'arc'
    raise ValueError('give a shape (line, arc) or --preset')


# what each numeric option may be: (low, high, unit); beyond it the stream cannot be sent
OPTION_RANGES = {
    'steps': (1, 10_000, 'parts per segment'),
    'rate': (0.1, 1000.0, 'Hz'),
    'timeout': (0.01, 3600.0, 's'),
}
JUMP_RANGE_RAD = (1e-6, math.tau)  # the node's trajectory.jump_threshold's


def check_arguments(args):
    """
    Raise ``ValueError`` naming the first impossible option value (ranges, finite points).

    Sets ``args.jump_rad``, the jump threshold in radians.
    """
    from ik_core.cli_angles import AngleUnit, JUMP_DEFAULT_RAD

    for name, (low, high, unit) in OPTION_RANGES.items():
        v = getattr(args, name)
        if not (math.isfinite(v) and low <= v <= high):
            flag = '--' + name.replace('_', '-')
            raise ValueError(f'{flag} must be from {low:g} to {high:g} {unit}, got {v:g}')
    angles = AngleUnit(args.degrees)
    args.jump_rad = JUMP_DEFAULT_RAD if args.jump is None else angles.read(args.jump)
    low, high = JUMP_RANGE_RAD
    if not (math.isfinite(args.jump_rad) and low <= args.jump_rad <= high):
        raise ValueError(
            f'--jump must be from {angles.show(low):g} to {angles.show(high):g} '
            f'{angles.symbol}, got {args.jump:g}'
        )
    for flag, value in (('--from/--start', args.start), ('--to/--end', args.end)):
        if value is not None and not all(math.isfinite(v) for v in value):
            raise ValueError(f'{flag} must be three finite numbers, got {value}')
    for value in args.via:
        if not all(math.isfinite(v) for v in value):
            raise ValueError(f'--via must be three finite numbers, got {value}')


def main(argv=None):
    parser = _parser()
    args = parser.parse_args(argv)
    try:
        check_arguments(args)
        points, orientation, label = build_points(args)
    except ValueError as e:  # a user error: one line, exit 2 (exit 1 means unanswered steps)
        parser.error(str(e))
    os.environ.setdefault('FASTDDS_BUILTIN_TRANSPORTS', 'SHM')
    os.environ.setdefault('ROS_AUTOMATIC_DISCOVERY_RANGE', 'LOCALHOST')
    os.environ.setdefault('ROS_DOMAIN_ID', str(random.randint(1, 101)))
    return StreamClient(args).run(points, orientation, label)


class StreamClient:
    """The rclpy side of ik_stream."""

    def __init__(self, args):
        from diagnostic_msgs.msg import DiagnosticArray
        from geometry_msgs.msg import PointStamped
        from nav_msgs.msg import Path
        from rcl_interfaces.srv import SetParameters
        import rclpy
        from rclpy.executors import SingleThreadedExecutor
        from sensor_msgs.msg import JointState
        from trajectory_msgs.msg import JointTrajectory

        self.args = args
        rclpy.init()
        self.rclpy = rclpy
        self.node = rclpy.create_node('ik_stream')
        self.ex = SingleThreadedExecutor()
        self.ex.add_node(self.node)
        ns = f'/{args.node}'
        self.solutions, self.chosen, self.trajectories, self.diagnostics = [], [], [], []
        self.subs = [
            self.node.create_subscription(
                JointState, f'{ns}/solutions', self.solutions.append, 1000
            ),
            self.node.create_subscription(
                JointState, f'{ns}/joint_states', self.chosen.append, 1000
            ),
            self.node.create_subscription(
                JointTrajectory, f'{ns}/trajectory', self.trajectories.append, 10
            ),
        ]
        self.node.create_subscription(DiagnosticArray, '/diagnostics', self._diag, 100)
        self.pub_point = self.node.create_publisher(PointStamped, f'{ns}/target', 1000)
        self.pub_path = self.node.create_publisher(Path, f'{ns}/path', 10)
        self.params = self.node.create_client(SetParameters, f'{ns}/set_parameters')
        self.msgs = {'PointStamped': PointStamped, 'Path': Path}

    def _diag(self, msg):
        self.diagnostics.extend(
            st for st in msg.status if st.name.startswith(f'{self.args.node}:')
        )

    def spin_until(self, pred, timeout):
        end = time.monotonic() + timeout
        while time.monotonic() < end and not pred():
            self.ex.spin_once(timeout_sec=0.005)
        return pred()

    def set_orientation(self, R):
        from ik_core.geometry import matrix_to_xyz_fixed
        from rcl_interfaces.msg import Parameter, ParameterType, ParameterValue
        from rcl_interfaces.srv import SetParameters

        rpy = list(matrix_to_xyz_fixed(R))
        req = SetParameters.Request(
            parameters=[
                Parameter(
                    name='tool_orientation_rpy',
                    value=ParameterValue(
                        type=ParameterType.PARAMETER_DOUBLE_ARRAY, double_array_value=rpy
                    ),
                )
            ]
        )
        fut = self.params.call_async(req)
        self.spin_until(fut.done, self.args.timeout)
        ok = fut.done() and fut.result().results[0].successful
        print(
            f'set {self.args.node} tool_orientation_rpy = {[round(v, 6) for v in rpy]}: '
            f'{"ok" if ok else "refused"}'
        )

    def run(self, points, orientation, label):
        a = self.args
        # both directions matched: the node hears us, and we hear each of its outputs (not just
        # someone)
        connected = self.spin_until(
            lambda: (
                self.pub_point.get_subscription_count() > 0
                and self.pub_path.get_subscription_count() > 0
                and all(s.get_publisher_count() > 0 for s in self.subs)
            ),
            a.timeout,
        )
        if connected:
            connected = self._handshake(points[0], a.timeout)
        if not connected:
            print(
                f"no ik_node named '{a.node}' answers on this ROS domain "
                f'({os.environ.get("ROS_DOMAIN_ID")})',
                file=sys.stderr,
            )
            return 2
        print(
            f'{label}: {len(points)} points -> /{a.node}/{"path" if a.as_path else "target"}'
            + ('' if a.as_path else f' at {a.rate:g} Hz')
        )
        try:
            if a.as_path:
                return self._run_path(points, orientation)
            if orientation is not None and self.params.wait_for_service(timeout_sec=a.timeout):
                self.set_orientation(orientation)
            return self._run_stream(points)
        finally:
            self.node.destroy_node()
            self.rclpy.try_shutdown()

    def _handshake(self, point, timeout):
        """
        Offer the first point (stamp 0) until the node answers it, or reports an error for it.

        Graph matching is not atomic (our reader can know the node's writer before
        the writer knows our reader), so the first answers of a stream could be
        lost without this round trip.
        """
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            n_diag = len(self.diagnostics)
            msg = self.msgs['PointStamped']()
            msg.header.frame_id = self.args.frame
            msg.point.x, msg.point.y, msg.point.z = (float(v) for v in point)
            self.pub_point.publish(msg)
            if self.spin_until(
                lambda: (
                    any(
                        m.header.stamp.sec == 0 and m.header.stamp.nanosec == 0
                        for m in self.chosen
                    )
                    or any(st.level == b'\x02' for st in self.diagnostics[n_diag:])
                ),
                0.2,
            ):
                return True
        return False

    def _run_stream(self, points):
        from ik_core.cli_angles import AngleUnit
        import numpy as np

        a = self.args
        unit = AngleUnit(a.degrees)
        base = int(time.time()) % 100000 * 1000
        period = 1.0 / a.rate
        t_next = time.monotonic()
        for i, p in enumerate(points):
            msg = self.msgs['PointStamped']()
            msg.header.frame_id = a.frame
            msg.header.stamp.sec = base + i
            msg.point.x, msg.point.y, msg.point.z = (float(v) for v in p)
            self.pub_point.publish(msg)
            t_next += period
            self.spin_until(
                lambda: time.monotonic() >= t_next, max(0.0, t_next - time.monotonic()) + 0.001
            )
        last = base + len(points) - 1
        self.spin_until(lambda: any(m.header.stamp.sec == last for m in self.chosen), a.timeout)
        self.spin_until(lambda: False, 0.2)  # late answers and error diagnostics
        chosen = {
            m.header.stamp.sec - base: np.array(m.position)
            for m in self.chosen
            if 0 <= m.header.stamp.sec - base < len(points)
        }
        branches = {}
        for m in self.solutions:
            branches.setdefault(m.header.stamp.sec - base, []).append(np.array(m.position))
        prev, jumps, missing, largest = None, [], [], 0.0
        for i in range(len(points)):
            q = chosen.get(i)
            flags = []
            if q is None:
                missing.append(i)
                flags.append('UNREACHABLE')
                prev = None
            else:
                if prev is not None:
                    step = float(np.max(np.abs(q - prev)))
                    largest = max(largest, step)
                    if step > a.jump_rad:
                        jumps.append(i)
                        flags.append(f'JUMP {unit.text(step)}')
                prev = q
            if not a.quiet:
                mine = branches.get(i, [])
                which = next(
                    (k + 1 for k, b in enumerate(mine) if q is not None and np.allclose(b, q)), 0
                )
                angles = (
                    '  '.join(f'{v:9.{unit.decimals}f}' for v in unit.show(q))
                    if q is not None
                    else '-'
                )
                print(
                    f'  step {i:3d}  branch {which}/{len(mine)}  [{angles}] {unit.symbol}  '
                    f'{" ".join(flags)}'
                )
        errors = [st.message for st in self.diagnostics if st.level == b'\x02']
        print(
            f'summary: {len(points) - len(missing)}/{len(points)} steps answered, largest joint '
            f'step {unit.text(largest)}, '
            f'jumps at {jumps or "none"}, unanswered {missing or "none"}'
        )
        if missing and errors:
            print(f'  node says: {errors[-1]}')
        return 0 if not missing and not jumps else 1

    def _run_path(self, points, orientation):
        from geometry_msgs.msg import PoseStamped
        from ik_core.cli_angles import AngleUnit
        from ik_core.geometry import quat_from_matrix
        import numpy as np

        a = self.args
        unit = AngleUnit(a.degrees)
        msg = self.msgs['Path']()
        msg.header.frame_id = a.frame
        msg.header.stamp.sec = int(time.time())
        q = quat_from_matrix(orientation) if orientation is not None else np.zeros(4)
        for p in points:
            ps = PoseStamped()
            ps.pose.position.x, ps.pose.position.y, ps.pose.position.z = (float(v) for v in p)
            (
                ps.pose.orientation.x,
                ps.pose.orientation.y,
                ps.pose.orientation.z,
                ps.pose.orientation.w,
            ) = (float(v) for v in q)
            msg.poses.append(ps)
        n_diag = len(self.diagnostics)
        self.pub_path.publish(msg)
        got = self.spin_until(
            lambda: (
                self.trajectories or any(st.level == b'\x02' for st in self.diagnostics[n_diag:])
            ),
            a.timeout,
        )
        if not got or not self.trajectories:
            errors = [st.message for st in self.diagnostics[n_diag:] if st.level == b'\x02']
            print(f'no trajectory: {errors[-1] if errors else "no answer"}')
            return 1
        traj = self.trajectories[-1]
        Q = np.array([pt.positions for pt in traj.points])
        steps = np.max(np.abs(np.diff(Q, axis=0)), axis=1) if len(Q) > 1 else np.zeros(0)
        if not a.quiet:
            for i, pt in enumerate(traj.points):
                t = pt.time_from_start.sec + 1e-9 * pt.time_from_start.nanosec
                print(
                    f'  point {i:3d}  t={t:7.3f} s  '
                    f'[{"  ".join(f"{v:9.{unit.decimals}f}" for v in unit.show(pt.positions))}] '
                    f'{unit.symbol}'
                )
        jumps = [int(i) + 1 for i in np.flatnonzero(steps > a.jump_rad)]
        print(
            f'summary: trajectory of {len(traj.points)} points for {traj.joint_names}, largest '
            f'joint step {unit.text(steps.max() if steps.size else 0.0)}, '
            f'jumps at {jumps or "none"}'
        )
        return 0 if not jumps else 1


if __name__ == '__main__':
    sys.exit(main())
