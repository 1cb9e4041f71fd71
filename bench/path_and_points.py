"""
Point targets while ik_node solves a long Path: how long a point waits, what a path costs.

Starts the node (console script) on custom_3R_new and, per path length (default 20000 poses;
the target: a point sent during the path is answered within 50 ms), ``--runs`` times:
publishes one nav_msgs/Path along a reachable line, then offers a point target every 10 ms
until the path's JointTrajectory arrives, and measures each point's latency (send to its
``~/joint_states``, one clock).  Also, with no path, the same points at the same rate.  It
prints per case: points answered during the path, their latency median / p99 / max, the path
time (send to trajectory), and the node's resident memory before the path and at its peak
(sampled from /proc every 5 ms); the same table goes into a marked section of
bench/RESULTS.md (``--out``).  Every ROS process here uses SHM transport, localhost
discovery and its own ROS_DOMAIN_ID.  Not a test.

    .venv/bin/python bench/path_and_points.py [--poses 20000] [--runs 3]
"""

from __future__ import annotations

import argparse
import os
from pathlib import Path
import random
import signal
import struct
import subprocess
import sys
import threading
import time

os.environ.setdefault('FASTDDS_BUILTIN_TRANSPORTS', 'SHM')
os.environ.setdefault('ROS_AUTOMATIC_DISCOVERY_RANGE', 'LOCALHOST')
os.environ.setdefault('ROS_DOMAIN_ID', str(random.randint(1, 101)))

from geometry_msgs.msg import PointStamped, PoseStamped  # noqa: E402
from ik_core.paths import sample_line  # noqa: E402
from marked_sections import markers, write_section  # noqa: E402  (bench/, the script's directory)
from nav_msgs.msg import Path as PathMsg  # noqa: E402
import numpy as np  # noqa: E402
import rclpy  # noqa: E402
from rclpy.executors import SingleThreadedExecutor  # noqa: E402
from rclpy.qos import QoSProfile, ReliabilityPolicy  # noqa: E402
from sensor_msgs.msg import JointState  # noqa: E402
from trajectory_msgs.msg import JointTrajectory  # noqa: E402

REPO = Path(__file__).resolve().parents[1]
BEGIN, END = markers('path_and_points')
TARGET_MS = 50.0
START, STOP = (1.7018, 0.0164, 1.8294), (1.8, 0.0, 1.9)
PERIOD_S = 0.01


def rss_mb(pid):
    with open(f'/proc/{pid}/status') as f:
        return next(int(line.split()[1]) for line in f if line.startswith('VmRSS:')) / 1024.0


class RssPeak:
    """The peak of a process's resident memory, sampled every 5 ms on a thread."""

    def __init__(self, pid):
        self.pid, self.peak, self._on = pid, rss_mb(pid), True
        self._t = threading.Thread(target=self._run, daemon=True)
        self._t.start()

    def _run(self):
        while self._on:
            self.peak = max(self.peak, rss_mb(self.pid))
            time.sleep(0.005)

    def stop(self):
        self._on = False
        self._t.join()
        return self.peak


class Bench:
    """One ik_node process, its topics and what it answered."""

    def __init__(self, node_name, max_poses):
        self.name = node_name
        exe = str(Path(sys.executable).parent / 'ik_node')
        self.proc = subprocess.Popen(
            [
                exe,
                '--ros-args',
                '-r',
                f'__node:={node_name}',
                '-p',
                f'trajectory.max_poses:={max_poses}',
            ],
            stdout=subprocess.DEVNULL,
            stderr=subprocess.DEVNULL,
        )
        self.client = rclpy.create_node('path_and_points_client')
        self.ex = SingleThreadedExecutor()
        self.ex.add_node(self.client)
        qos = QoSProfile(depth=1000, reliability=ReliabilityPolicy.RELIABLE)
        self.arrived, self.trajectories = {}, {}
        self.client.create_subscription(
            JointState, f'/{node_name}/joint_states', self._chosen, qos
        )
        # raw: decoding 20000 trajectory points here would hold this process for ~0.3 s, and the
        # point answers arriving meanwhile would be timed late
        self.client.create_subscription(
            JointTrajectory, f'/{node_name}/trajectory', self._traj, qos, raw=True
        )
        self.pub_point = self.client.create_publisher(PointStamped, f'/{node_name}/target', qos)
        self.pub_path = self.client.create_publisher(PathMsg, f'/{node_name}/path', 10)
        self.key = 0

    def _chosen(self, m):
        self.arrived.setdefault(m.header.stamp.sec, time.perf_counter())

    def _traj(self, raw):
        sec = struct.unpack_from('<i', raw, 4)[
            0
        ]  # the header stamp, first field after the CDR header
        self.trajectories.setdefault(sec, time.perf_counter())

    def spin_for(self, seconds):
        end = time.perf_counter() + seconds
        while time.perf_counter() < end:
            self.ex.spin_once(timeout_sec=max(0.0, end - time.perf_counter()))

    def connect(self):
        end = time.monotonic() + 30
        while time.monotonic() < end and not (
            self.pub_point.get_subscription_count() and self.pub_path.get_subscription_count()
        ):
            self.ex.spin_once(timeout_sec=0.05)
        while time.monotonic() < end:  # a probe answered: both directions matched
            s = self.send_point(START)
            self.spin_for(0.2)
            if s in self.arrived:
                return True
        return False

    def send_point(self, p):
        self.key += 1
        msg = PointStamped()
        msg.header.stamp.sec = self.key
        msg.point.x, msg.point.y, msg.point.z = (float(v) for v in p)
        self.sent_at = time.perf_counter()
        self.pub_point.publish(msg)
        return self.key

    def path_message(self, points, stamp):
        msg = PathMsg()
        msg.header.stamp.sec = stamp
        for p in points:
            ps = PoseStamped()
            ps.pose.position.x, ps.pose.position.y, ps.pose.position.z = (float(v) for v in p)
            msg.poses.append(ps)  # zero quaternions: positions only
        return msg

    def points_while(self, points, until, limit_s):
        """Offer a point every PERIOD_S until ``until()`` or ``limit_s``: {stamp: send time}."""
        sent = {}
        end = time.perf_counter() + limit_s
        i = 0
        while not until() and time.perf_counter() < end:
            s = self.send_point(points[i * 13 % len(points)])
            sent[s] = self.sent_at
            i += 1
            self.spin_for(PERIOD_S)
        return sent

    def run_path(self, points, stamp):
        msg = self.path_message(points, stamp)
        peak = RssPeak(self.proc.pid)
        rss0 = peak.peak
        t0 = time.perf_counter()
        self.pub_path.publish(msg)
        sent = self.points_while(points, lambda: stamp in self.trajectories, 120.0)
        t_traj = self.trajectories.get(stamp, np.nan)
        self.spin_for(0.5)  # the last points' answers
        rss_peak = peak.stop()
        during = [s for s, t in sent.items() if t < t_traj]
        lat = np.array([(self.arrived[s] - sent[s]) * 1e3 for s in during if s in self.arrived])
        return {
            'points': len(during),
            'answered': lat.size,
            'lat': lat,
            'path_s': t_traj - t0,
            'rss0': rss0,
            'rss_peak': rss_peak,
        }

    def run_idle(self, points, seconds):
        sent = self.points_while(points, lambda: False, seconds)
        self.spin_for(0.5)
        lat = np.array([(self.arrived[s] - t) * 1e3 for s, t in sent.items() if s in self.arrived])
        return {
            'points': len(sent),
            'answered': lat.size,
            'lat': lat,
            'path_s': np.nan,
            'rss0': rss_mb(self.proc.pid),
            'rss_peak': np.nan,
        }

    def close(self):
        self.ex.remove_node(self.client)
        self.client.destroy_node()
        self.proc.send_signal(signal.SIGINT)
        self.proc.wait(timeout=10)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument('--poses', type=int, nargs='*', default=[20_000])
    ap.add_argument('--runs', type=int, default=3)
    ap.add_argument(
        '--out',
        default=str(REPO / 'bench' / 'RESULTS.md'),
        help="markdown file to put the section in ('' for none)",
    )
    args = ap.parse_args()
    rclpy.init()
    bench = Bench('ik_path_bench', max(args.poses))
    try:
        if not bench.connect():
            sys.exit('the node did not answer')
        head = (
            f'{"case":<24}{"points":>8}{"answered":>10}{"median ms":>11}{"p99 ms":>9}{"max ms":>9}'
            f'{"path s":>9}{"RSS MB":>9}{"peak MB":>9}'
        )
        rows, verdicts = [head], []
        print(head, flush=True)
        cases = [('no path', None)] + [
            (f'{m} poses, run {r + 1}', m) for m in args.poses for r in range(args.runs)
        ]
        for label, m in cases:
            if m is None:
                res = bench.run_idle(sample_line(START, STOP, 99), 3.0)
            else:
                res = bench.run_path(sample_line(START, STOP, m - 1), 1_000_000 + len(rows))
            lat = res['lat']
            med, p99, worst = (
                (np.median(lat), np.percentile(lat, 99), lat.max()) if lat.size else (np.nan,) * 3
            )
            rows.append(
                f'{label:<24}{res["points"]:>8}{res["answered"]:>10}{med:>11.2f}{p99:>9.2f}'
                f'{worst:>9.2f}{res["path_s"]:>9.2f}{res["rss0"]:>9.1f}{res["rss_peak"]:>9.1f}'
            )
            print(rows[-1], flush=True)
            if m is not None:
                verdicts.append((label, worst, res['points'] == res['answered']))
        lines = [
            f'Target: a point sent during a 20000-pose path answered within '
            f'{TARGET_MS:g} ms'
        ]
        for label, worst, all_answered in verdicts:
            ok = worst <= TARGET_MS and all_answered
            lines.append(
                f'- {label}: {"PASS" if ok else "FALLS SHORT"} slowest {worst:.1f} ms'
                + ('' if all_answered else ', some points unanswered')
            )
        print('\n' + '\n'.join(lines))
        if args.out:
            body = (
                f'{BEGIN}\n## Points during a long path (bench/path_and_points.py)\n\n'
                f'{time.strftime("%Y-%m-%d")}: custom_3R_new, a point every {PERIOD_S * 1e3:g} ms '
                'while the path is solved (send to ~/joint_states, one clock); path s: send to '
                'the JointTrajectory; RSS before the path and its peak.\n\n```\n'
                + '\n'.join(rows)
                + '\n```\n\n'
                + '\n'.join(lines)
                + f'\n{END}\n'
            )
            write_section(Path(args.out), 'path_and_points', body)
            print(f'wrote {args.out}')
    finally:
        bench.close()
        rclpy.shutdown()


if __name__ == '__main__':
    main()
