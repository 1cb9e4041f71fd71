"""
ik_node robustness figures: the 1 kHz mixed-traffic soak, written into bench/RESULTS.md.

Runs the driver of the soak test (test/node/soak.py) against a fresh ik_node
process on custom_3R_new for ``--seconds`` (default 60) at ``--rate`` Hz, once
per node history depth in ``--depths`` (default: the node's default, 1000, and
10000 as in the soak test), with ``solver`` switched twice a second.  Then
SIGTERM.  Writes a "## Robustness" section between
``<!-- robustness:begin -->`` and ``<!-- robustness:end -->`` in
bench/RESULTS.md (replaced if there, else appended; bench/compare.py keeps it
when it rewrites the speed tables).  Every ROS process here uses SHM
transport, localhost discovery and its own ROS_DOMAIN_ID.  Not a test.

    .venv/bin/python bench/robustness.py [--seconds 60] [--depths 1000 10000] [--out
    bench/RESULTS.md]
"""

from __future__ import annotations

import argparse
import os
from pathlib import Path
import random
import signal
import sys
import time

os.environ.setdefault('FASTDDS_BUILTIN_TRANSPORTS', 'SHM')
os.environ.setdefault('ROS_AUTOMATIC_DISCOVERY_RANGE', 'LOCALHOST')
os.environ.setdefault('ROS_DOMAIN_ID', str(random.randint(1, 101)))

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO))

from test.node.ros_helpers import NodeProcess  # noqa: E402, I100  (the repository, on sys.path)
from test.node.soak import KINDS, run_soak  # noqa: E402

from marked_sections import markers, write_section  # noqa: E402  (bench/, the script's directory)
import rclpy  # noqa: E402

BEGIN, END = markers('robustness')


def run(context, seconds, rate, depth):
    """
    One soak against a fresh node with history ``depth``.

    SoakResult, exit code, seconds to exit, internal errors logged.
    """
    name = f'ik_robust_{depth}'
    proc = NodeProcess(name, [('qos.depth', str(depth))])
    try:
        res = run_soak(
            context,
            name,
            proc.proc.pid,
            seconds,
            rate,
            switch_solver=True,
            depth=max(1000, depth),
            drain=30.0,
        )
    finally:
        code, secs, out = proc.stop(signal.SIGTERM, timeout=10.0)
    return res, code, secs, out.count('internal error')


def notes(runs):
    """Say what the figures say, per run, from the figures."""
    out = []
    for depth, r, code, _, internal in runs:
        sent = sum(r.sent.values())
        before = sent - (int(r.node_values.get('targets_received', 0)) - r.probes)
        invalid = sent - r.sent['valid']
        text = f'qos.depth {depth}: '
        if r.valid_missing:
            text += (
                f'{r.valid_missing} valid targets not answered; {before} targets never reached '
                "the node's callback "
                f'(its reader history holds {depth} targets, {1000.0 * depth / r.rate:g} ms at '
                f'{r.rate:g} Hz)'
            )
        else:
            text += 'every valid target answered'
        text += (
            f'; {sum(r.rejected.values())} of {invalid} invalid targets refused by the node, '
            f'{len(r.wrong)} answered'
        )
        text += f'; exit {code} on SIGTERM, {internal} internal errors.'
        out += [text, '']
    return out[:-1]


def section(runs, seconds, rate, load):
    """Return the markdown section: one column per node history depth."""
    cols = [f'qos.depth {depth}' for depth, *_ in runs]
    rows = []

    def row(label, values):
        rows.append(f'| {label} | ' + ' | '.join(str(v) for v in values) + ' |')

    results = [r for _, r, *_ in runs]
    row('targets sent', [sum(r.sent.values()) for r in results])
    for kind in KINDS:
        row(f'&nbsp;&nbsp;{kind}', [r.sent.get(kind, 0) for r in results])
    row(
        'valid answered (on ~/joint_states)',
        [
            f'{r.answered.get("valid", 0)} '
            f'({100.0 * r.answered.get("valid", 0) / r.sent["valid"]:.2f} %)'
            for r in results
        ],
    )
    row('valid not answered', [r.valid_missing for r in results])
    row(
        'received by the node (its /diagnostics, handshake probes excluded)',
        [int(r.node_values.get('targets_received', 0)) - r.probes for r in results],
    )
    row(
        'answered by the node',
        [int(r.node_values.get('targets_answered', 0)) - r.probes for r in results],
    )
    reasons = sorted({k for r in results for k in r.rejected})
    for reason in reasons:
        row(f'rejected by the node: {reason}', [r.rejected.get(reason, 0) for r in results])
    row('**invalid targets answered, answers off their target**', [len(r.wrong) for r in results])
    row('**~/solutions messages for invalid targets**', [r.solutions_for_invalid for r in results])
    row('solver switches during the stream', [r.param_switches for r in results])
    row(
        'last answer after the last target, s (how far behind the node was)',
        [f'{r.lag_seconds:.2f}' for r in results],
    )
    row(
        'node CPU, s (per target received)',
        [
            f'{r.node_cpu:.1f} '
            f'({1e3 * r.node_cpu / max(1, int(r.node_values.get("targets_received", 1))):.2f} ms)'
            for r in results
        ],
    )
    row(
        'node resident memory before → after, MB',
        [f'{r.rss_before:.1f} → {r.rss_after:.1f}' for r in results],
    )
    row(
        'SIGTERM after the stream: exit code (s to exit)',
        [f'{code} ({secs:.2f})' for _, _, code, secs, _ in runs],
    )
    row('internal errors logged', [n for *_, n in runs])
    lines = [
        BEGIN,
        '## Robustness',
        '',
        f'{time.strftime("%Y-%m-%d")}, `bench/robustness.py --seconds {seconds:g}`: {seconds:g} '
        f's of {rate:g} Hz PointStamped on '
        '~/target of a fresh ik_node (custom_3R_new), kinds in random order (60 % valid: FK of '
        'random configurations; NaN, inf, '
        '1e300, 30 m away, frame_id camera_link), `solver` switched auto ↔ pieper twice a '
        'second, then SIGTERM.  Every message '
        'has its own stamp, so every answer is matched to its target and checked by FK (1e-6 m).  '
        f'Load average at the start: {load:.1f} on {os.cpu_count()} cores (a shared machine: '
        'other processes count).',
        '',
        '| | ' + ' | '.join(cols) + ' |',
        '|---|' + '---|' * len(cols),
        *rows,
        '',
        *notes(runs),
        END,
    ]
    return '\n'.join(lines) + '\n'


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument('--seconds', type=float, default=60.0)
    ap.add_argument('--rate', type=float, default=1000.0)
    ap.add_argument('--depths', type=int, nargs='*', default=[1000, 10_000])
    ap.add_argument('--out', default=str(REPO / 'bench' / 'RESULTS.md'))
    args = ap.parse_args()
    load = os.getloadavg()[0]
    context = rclpy.Context()
    rclpy.init(context=context)
    runs = []
    try:
        for depth in args.depths:
            res, code, secs, internal = run(context, args.seconds, args.rate, depth)
            print(
                f'qos.depth {depth}: sent {res.sent}, answered {res.answered}, rejected '
                f'{res.rejected}, wrong {len(res.wrong)}, '
                f'RSS {res.rss_before:.1f} -> {res.rss_after:.1f} MB, exit {code}',
                flush=True,
            )
            runs.append((depth, res, code, secs, internal))
    finally:
        rclpy.shutdown(context=context)
    text = section(runs, args.seconds, args.rate, load)
    write_section(Path(args.out), 'robustness', text)
    print(text)
    print(f'wrote {args.out}')
    ok = all(
        code == 0 and not res.wrong and res.solutions_for_invalid == 0 and not internal
        for _, res, code, _, internal in runs
    )
    return 0 if ok else 1


if __name__ == '__main__':
    sys.exit(main())
