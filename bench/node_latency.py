"""
ik_node latency and throughput over SHM: PointStamped → ~/joint_states.

Starts the node (console script) on custom_3R_new, offers targets at 100 Hz and
1000 Hz for ``--seconds`` each, and prints per rate: answers received,
dropped, latency median and p99 (ms, send to receive, one clock), the node's
CPU use, and its resident memory at start and end, with the latency targets as
pass / falls-short lines; the same goes into a marked section of
bench/RESULTS.md (``--out``).  The same is measured first through bench/echo_node.py, which
answers without solving: the round trip's part that is rclpy and DDS, against the part that is
ik_node's callback.  Every ROS process here
uses SHM transport, localhost discovery and its own ROS_DOMAIN_ID.  Not a test.

    .venv/bin/python bench/node_latency.py [--seconds 30] [--rates 100 1000]
"""

from __future__ import annotations

import argparse
import os
from pathlib import Path
import random
import signal
import subprocess
import sys
import time

os.environ.setdefault('FASTDDS_BUILTIN_TRANSPORTS', 'SHM')
os.environ.setdefault('ROS_AUTOMATIC_DISCOVERY_RANGE', 'LOCALHOST')
os.environ.setdefault('ROS_DOMAIN_ID', str(random.randint(1, 101)))

from geometry_msgs.msg import PointStamped  # noqa: E402
from ik_core import load_urdf  # noqa: E402
from marked_sections import markers, write_section  # noqa: E402  (bench/, the script's directory)
import numpy as np  # noqa: E402
import rclpy  # noqa: E402
from rclpy.executors import SingleThreadedExecutor  # noqa: E402
from rclpy.qos import QoSProfile, ReliabilityPolicy  # noqa: E402
from sensor_msgs.msg import JointState  # noqa: E402

REPO = Path(__file__).resolve().parents[1]
BEGIN, END = markers('node_latency')


def proc_stats(pid):
    """(cpu seconds, resident MB) of a process from /proc."""
    with open(f'/proc/{pid}/stat') as f:
        fields = f.read().rsplit(')', 1)[1].split()
    ticks = os.sysconf('SC_CLK_TCK')
    cpu = (int(fields[11]) + int(fields[12])) / ticks
    with open(f'/proc/{pid}/status') as f:
        rss = next(int(line.split()[1]) for line in f if line.startswith('VmRSS:')) / 1024.0
    return cpu, rss


def start(command, name):
    """Start a node process named ``name``; returns the Popen."""
    return subprocess.Popen(
        [*command, '--ros-args', '-r', f'__node:={name}'],
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
    )


def measure(proc, name, chain, rates, seconds, rng):
    """
    Offer targets to node ``name`` (process ``proc``) at each rate; one result dict per rate.

    Keys: rate, sent, answered, median and p99 (ms), cpu (%), rss0 and rss1 (MB).
    """
    client = rclpy.create_node(f'{name}_client')
    ex = SingleThreadedExecutor()
    ex.add_node(client)
    sent, received = {}, {}
    qos = QoSProfile(depth=1000, reliability=ReliabilityPolicy.RELIABLE)
    sub = client.create_subscription(
        JointState,
        f'/{name}/joint_states',
        lambda m: received.setdefault(
            m.header.stamp.sec * 1_000_000_000 + m.header.stamp.nanosec, time.perf_counter()
        ),
        qos,
    )
    pub = client.create_publisher(PointStamped, f'/{name}/target', qos)
    end = time.monotonic() + 30
    while time.monotonic() < end and not (
        pub.get_subscription_count() and sub.get_publisher_count()
    ):
        ex.spin_once(timeout_sec=0.05)
    results, key = [], 0
    for rate in rates:
        cpu0, rss0 = proc_stats(proc.pid)
        t_start = time.perf_counter()
        period = 1.0 / rate
        n = int(seconds * rate)
        targets = chain.fk_position(rng.uniform(-np.pi, np.pi, (n, 3)))
        first = key
        for i in range(n):
            key += 1
            msg = PointStamped()
            msg.header.stamp.sec, msg.header.stamp.nanosec = divmod(key, 1_000_000_000)
            msg.point.x, msg.point.y, msg.point.z = (float(v) for v in targets[i])
            sent[key] = time.perf_counter()
            pub.publish(msg)
            deadline = t_start + (i + 1) * period
            while time.perf_counter() < deadline:
                ex.spin_once(timeout_sec=max(0.0, deadline - time.perf_counter()))
        drain = time.monotonic() + 2.0
        while time.monotonic() < drain and not all(
            k in received for k in range(first + 1, key + 1)
        ):
            ex.spin_once(timeout_sec=0.01)
        wall = time.perf_counter() - t_start
        cpu1, rss1 = proc_stats(proc.pid)
        lat = np.array(
            [(received[k] - sent[k]) * 1e3 for k in range(first + 1, key + 1) if k in received]
        )
        got = lat.size
        results.append(
            {
                'rate': rate,
                'sent': n,
                'answered': got,
                'median': float(np.median(lat)) if got else np.nan,
                'p99': float(np.percentile(lat, 99)) if got else np.nan,
                'cpu': 100 * (cpu1 - cpu0) / wall,
                'rss0': rss0,
                'rss1': rss1,
            }
        )
    ex.remove_node(client)
    client.destroy_node()
    return results


def stop(proc):
    """SIGINT the node process and wait for it; returns its exit code."""
    proc.send_signal(signal.SIGINT)
    try:
        return proc.wait(timeout=5)
    except subprocess.TimeoutExpired:
        proc.kill()
        return proc.wait()


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument('--seconds', type=float, default=30.0)
    ap.add_argument('--rates', type=float, nargs='*', default=[100.0, 1000.0])
    ap.add_argument(
        '--out',
        default=str(REPO / 'bench' / 'RESULTS.md'),
        help="markdown file to put the section in ('' for none)",
    )
    args = ap.parse_args()
    chain = load_urdf(REPO / 'urdf' / 'custom_3R_new.urdf')
    rng = np.random.default_rng(0)
    rclpy.init()
    runs = {}
    # first the baseline: the same round trip through a node that does no IK (rclpy and DDS)
    for label, command, name in (
        ('echo', [sys.executable, str(REPO / 'bench' / 'echo_node.py')], 'ik_latency_echo'),
        ('ik_node', [str(Path(sys.executable).parent / 'ik_node')], 'ik_latency'),
    ):
        proc = start(command, name)
        runs[label] = (measure(proc, name, chain, args.rates, args.seconds, rng), proc)
        print(f'{label} exit code {stop(proc)}', flush=True)
    rclpy.shutdown()
    table = [
        f'{"node":>8}{"rate Hz":>8}{"sent":>8}{"answered":>10}{"dropped":>9}{"median ms":>11}'
        f'{"p99 ms":>9}{"node CPU %":>12}{"RSS start MB":>14}{"RSS end MB":>12}'
    ]
    for label, (results, _) in runs.items():
        for r in results:
            table.append(
                f'{label:>8}{r["rate"]:8.0f}{r["sent"]:8d}{r["answered"]:10d}'
                f'{r["sent"] - r["answered"]:9d}{r["median"]:11.3f}{r["p99"]:9.3f}'
                f'{r["cpu"]:12.1f}{r["rss0"]:14.1f}{r["rss1"]:12.1f}'
            )
    print('\n'.join(table))
    ours, echo = runs['ik_node'][0], runs['echo'][0]
    lines = [
        'Latency targets: median ≤ 1 ms, p99 ≤ 5 ms, no drops at 1000 Hz, memory growth ≤ 5 MB'
    ]
    rss_first = ours[0]['rss0']
    for r in ours:
        checks = [
            ('median', r['median'] <= 1.0, f'{r["median"]:.3f} ms'),
            ('p99', r['p99'] <= 5.0, f'{r["p99"]:.3f} ms'),
            ('drops', r['sent'] == r['answered'], str(r['sent'] - r['answered'])),
            ('memory growth', r['rss1'] - rss_first <= 5.0, f'{r["rss1"] - rss_first:+.1f} MB'),
        ]
        lines.append(
            f'- {r["rate"]:.0f} Hz: '
            + '; '.join(
                f'{"PASS" if ok else "FALLS SHORT"} {name} {value}' for name, ok, value in checks
            )
        )
    lines += [
        '',
        'Where the median round trip goes (ms): rclpy and DDS = the echo node, which answers '
        'without solving;',
        "ik_node's callback = the rest (validating the target, the IK, choosing and writing the "
        'answer):',
        '',
        "| rate Hz | round trip | rclpy and DDS | ik_node's callback |",
        '|---|---|---|---|',
    ]
    for r, e in zip(ours, echo):
        lines.append(
            f'| {r["rate"]:.0f} | {r["median"]:.3f} | {e["median"]:.3f} | '
            f'{r["median"] - e["median"]:.3f} |'
        )
    print('\n' + '\n'.join(lines))
    if args.out:
        body = (
            f"{BEGIN}\n## The node's latency "
            f'(bench/node_latency.py)\n\n{time.strftime("%Y-%m-%d")}: PointStamped → '
            '~/joint_states over SHM, '
            f'custom_3R_new, {args.seconds:g} s per rate, send and receive on one clock; first '
            'through bench/echo_node.py (no IK), then ik_node.\n\n```\n'
            + '\n'.join(table)
            + '\n```\n\n'
            + '\n'.join(lines)
            + f'\n{END}\n'
        )
        write_section(Path(args.out), 'node_latency', body)
        print(f'wrote {args.out}')


if __name__ == '__main__':
    main()
