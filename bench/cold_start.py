"""
First use on an empty kernel cache: the times and memory a fresh install pays, in one table.

Each row runs fresh processes on a cache directory of its own (``NUMBA_CACHE_DIR`` in a new
temporary directory), so nothing compiled earlier is reused:

* the first solve of the default 3R robot (process start to answer);
* the first pose of the UR5e (a 6R family);
* the full ``python -m ik_core warmup`` (every family, on the machine's cores);
* a cold ik_node: seconds to its first log line, to the line that says it compiles, to the
  first ``/diagnostics`` status that says it, and to its robot line (serving), with its peak
  RSS; then the same node started again on the now warm cache (seconds to serving and RSS once
  serving);
* with ``--fresh-clone``: ``make run`` on a clone of this repository's HEAD in a temporary
  directory, install included.

The table goes into the ``cold_start`` section of bench/RESULTS.md (``--out``).  Run by
``make bench-cold``.  Every ROS process here uses SHM transport, localhost discovery and a domain
of its own.  Not a test.
"""

from __future__ import annotations

import argparse
import os
from pathlib import Path
import random
import subprocess
import sys
import tempfile
import threading
import time

from marked_sections import markers, write_section

REPO = Path(__file__).resolve().parents[1]
TARGETS = {
    'first 3R solve (s)': (20.0, 'custom_3R_new.urdf', '[1.7018, 0.0164, 1.8294]'),
    'first 6R pose, UR5e (s)': (40.0, 'ur5e.urdf', 'chain.fk(np.full(6, 0.3))'),
}
SOLVE = (
    'import numpy as np, ik_core\n'
    'chain = ik_core.load_urdf({path!r})\n'
    'sol = ik_core.solve(chain, {target})\n'
    'assert sol.count > 0, sol.reason\n'
)


def _env(cache):
    env = os.environ.copy()
    env.update(
        NUMBA_CACHE_DIR=str(cache),
        FASTDDS_BUILTIN_TRANSPORTS='SHM',
        ROS_AUTOMATIC_DISCOVERY_RANGE='LOCALHOST',
        ROS_DOMAIN_ID=env.get('ROS_DOMAIN_ID') or str(random.randint(1, 101)),
        PYTHONUNBUFFERED='1',
    )
    return env


def _timed(args, env, cwd=REPO, timeout=1800):
    t0 = time.perf_counter()
    r = subprocess.run(args, env=env, cwd=cwd, capture_output=True, text=True, timeout=timeout)
    took = time.perf_counter() - t0
    if r.returncode != 0:
        raise RuntimeError(f'{args[:3]} exited {r.returncode}: {r.stderr[-2000:]}')
    return took


def _rss_mb(pid):
    try:
        with open(f'/proc/{pid}/status') as f:
            for line in f:
                if line.startswith('VmHWM:'):
                    return int(line.split()[1]) / 1024
    except OSError:
        pass
    return float('nan')


def _listen_for_compiling(env, seen, ready, stop):
    """
    Subscribe to ``/diagnostics`` in ``env``'s ROS domain; note the first compile status.

    ``seen['diagnostics']``: seconds after ``seen['t0']`` (the node's start) of the first status
    that says it compiles.  Sets ``ready`` once subscribed; runs until ``stop`` is set.
    """
    for key in ('FASTDDS_BUILTIN_TRANSPORTS', 'ROS_AUTOMATIC_DISCOVERY_RANGE', 'ROS_DOMAIN_ID'):
        os.environ[key] = env[key]  # this process's DDS stays on this host too
    from diagnostic_msgs.msg import DiagnosticArray
    import rclpy
    from rclpy.executors import SingleThreadedExecutor

    context = rclpy.Context()
    rclpy.init(context=context)
    node = rclpy.create_node('cold_start_listener', context=context)

    def on_diagnostics(msg):
        if any(s.message.startswith('compiling the kernels') for s in msg.status):
            seen.setdefault('diagnostics', time.perf_counter() - seen['t0'])

    node.create_subscription(DiagnosticArray, '/diagnostics', on_diagnostics, 10)
    ready.set()
    executor = SingleThreadedExecutor(context=context)
    executor.add_node(node)
    while not stop.is_set():
        executor.spin_once(timeout_sec=0.1)
    executor.shutdown()
    node.destroy_node()
    rclpy.shutdown(context=context)


def _node(env, timeout=900):
    """
    Start ik_node on the default robot; return its times to each milestone and its RSS.

    ``(first line s, compiling line s, compiling on /diagnostics s, serving s, peak RSS MB)``:
    NaN for a milestone not seen.
    """
    ik_node = str(Path(sys.executable).parent / 'ik_node')
    seen = {}
    ready, stop = threading.Event(), threading.Event()
    listener = threading.Thread(
        target=_listen_for_compiling, args=(env, seen, ready, stop), daemon=True
    )
    listener.start()
    ready.wait(60)
    t0 = seen['t0'] = time.perf_counter()
    proc = subprocess.Popen(
        [ik_node, '--ros-args', '-r', '__node:=ik_cold_start'],
        env=env,
        stdout=subprocess.PIPE,
        stderr=subprocess.STDOUT,
        text=True,
    )

    def read():
        for line in proc.stdout:
            now = time.perf_counter() - t0
            seen.setdefault('first', now)
            if 'compiling' in line:
                seen.setdefault('compiling', now)
            if 'robot ' in line:
                seen.setdefault('serving', now)
                return

    reader = threading.Thread(target=read, daemon=True)
    reader.start()
    reader.join(timeout)
    time.sleep(1.0)  # serving: let it settle before reading its memory
    rss = _rss_mb(proc.pid)
    proc.send_signal(2)
    try:
        proc.wait(timeout=10)
    except subprocess.TimeoutExpired:
        proc.kill()
        proc.wait()
    stop.set()
    listener.join(10)
    nan = float('nan')
    return tuple(
        seen.get(k, nan) for k in ('first', 'compiling', 'diagnostics', 'serving')
    ) + (rss,)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument('--fresh-clone', action='store_true', help='also time make run on a clone')
    ap.add_argument('--out', default=str(REPO / 'bench' / 'RESULTS.md'))
    args = ap.parse_args()
    rows = []
    python = sys.executable
    with tempfile.TemporaryDirectory(prefix='ik_cold_') as tmp:
        tmp = Path(tmp)
        for k, (label, (goal, urdf, target)) in enumerate(TARGETS.items()):
            code = SOLVE.format(path=str(REPO / 'urdf' / urdf), target=target)
            took = _timed([python, '-c', code], _env(tmp / f'solve{k}'))
            rows.append((label, f'{took:.1f}', f'<= {goal:g}'))
            print(rows[-1], flush=True)
        took = _timed([python, '-m', 'ik_core', 'warmup'], _env(tmp / 'warmup'))
        rows.append(('full warmup (s)', f'{took:.1f}', '<= 90'))
        print(rows[-1], flush=True)
        first, compiling, diagnostics, serving, rss = _node(_env(tmp / 'node'))
        rows += [
            ('cold node: first log line (s)', f'{first:.1f}', '<= 5'),
            ('cold node: says it compiles (s)', f'{compiling:.1f}', '<= 5'),
            ('cold node: compiling on /diagnostics (s)', f'{diagnostics:.1f}', '<= 5'),
            ('cold node: serving (s)', f'{serving:.1f}', '-'),
            ('cold node: peak RSS (MB)', f'{rss:.0f}', '<= 400'),
        ]
        serving, rss = _node(_env(tmp / 'node'))[3:]
        rows += [
            ('warm node: serving (s)', f'{serving:.1f}', '-'),
            ('warm node: peak RSS (MB)', f'{rss:.0f}', '<= 250'),
        ]
        print(rows[-7:], flush=True)
        if args.fresh_clone:
            clone = tmp / 'clone'
            subprocess.run(['git', 'clone', '-q', str(REPO), str(clone)], check=True)
            env = _env(tmp / 'clone-cache')
            env.pop('VIRTUAL_ENV', None)
            took = _timed(['make', 'run'], env, cwd=clone, timeout=3600)
            rows.append(('make run on a fresh clone, with install (s)', f'{took:.1f}', '<= 150'))
            print(rows[-1], flush=True)
    load = os.getloadavg()[0]
    begin, end = markers('cold_start')
    lines = [
        begin,
        '## First use on an empty kernel cache (bench/cold_start.py)',
        '',
        f'{time.strftime("%Y-%m-%d")}, {os.cpu_count()} cores, load average {load:.1f} at the '
        'end.',
        '',
        '| what | measured | target |',
        '|---|---|---|',
        *(f'| {a} | {b} | {c} |' for a, b, c in rows),
        end,
        '',
    ]
    text = '\n'.join(lines)
    print(text)
    if args.out:
        write_section(Path(args.out), 'cold_start', text)


if __name__ == '__main__':
    main()
