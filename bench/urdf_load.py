"""
URDF loading: what yourdfpy's import costs a fresh process, and load time against tree size.

Prints three tables; not a test (timings on shared machines are noisy):

1. fresh processes (``--runs`` of each, median and range): ``import yourdfpy`` alone, and in a
   process that has imported ``ik_core``: ``import ik_core``, the first ``load_urdf`` (which
   imports yourdfpy), a second ``load_urdf``; then with yourdfpy imported by
   ``import_yourdfpy_without_meshes`` (as the node and the CLI do) and the first load after it;
2. ``load_urdf`` of every shipped robot, warm (median of 20);
3. ``load_urdf`` of a chain of one revolute joint and N fixed links, N up to 64,000 (16 MiB of
   text holds about 150,000): linear means a constant time per link.

    .venv/bin/python bench/urdf_load.py [--runs 5] [--results bench/RESULTS.md]

``--results``: also write the tables into that file's ``urdf_load`` section.
"""

from __future__ import annotations

import argparse
import datetime
import json
import os
from pathlib import Path
import subprocess
import sys
import time

from ik_core import load_urdf
import numpy as np

REPO = Path(__file__).resolve().parents[1]

_FRESH = """
import json, time
t0 = time.perf_counter()
import ik_core
t1 = time.perf_counter()
ik_core.load_urdf({path!r})
t2 = time.perf_counter()
ik_core.load_urdf({path!r})
t3 = time.perf_counter()
print(json.dumps([t1 - t0, t2 - t1, t3 - t2]))
"""
_FRESH_HIDDEN = """
import json, time
t0 = time.perf_counter()
import ik_core
from ik_core.model.urdf_model import import_yourdfpy_without_meshes
import_yourdfpy_without_meshes()
t1 = time.perf_counter()
ik_core.load_urdf({path!r})
print(json.dumps([t1 - t0, time.perf_counter() - t1]))
"""
_YOURDFPY_ALONE = """
import json, time
t0 = time.perf_counter()
import yourdfpy
print(json.dumps([time.perf_counter() - t0]))
"""


def _fresh(code, runs):
    """Run ``code`` in ``runs`` fresh interpreters; its printed list of seconds, per run."""
    out = []
    for _ in range(runs):
        r = subprocess.run([sys.executable, '-c', code], capture_output=True, text=True,
                           check=True, cwd=REPO)
        out.append(json.loads(r.stdout))
    return np.array(out)


def _row(label, seconds):
    ms = 1e3 * np.asarray(seconds)
    return f'{label:<44}{np.median(ms):>10.1f}{ms.min():>10.1f}{ms.max():>10.1f}'


def fixed_chain(n_fixed):
    """Return URDF text: one revolute joint, then ``n_fixed`` fixed links in a chain."""
    links = ''.join(f'<link name="f{i}"/>' for i in range(n_fixed))
    joints = ''.join(
        f'<joint name="fj{i}" type="fixed"><parent link="f{i - 1}"/><child link="f{i}"/>'
        '<origin xyz="0.0001 0 0"/></joint>'
        for i in range(1, n_fixed)
    )
    return (
        f'<robot name="long"><link name="base_link"/>{links}'
        '<joint name="j1" type="revolute"><parent link="base_link"/><child link="f0"/>'
        '<axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>'
        f'{joints}</robot>'
    )


def tables(runs):
    """Return the three tables' lines."""
    path = str(REPO / 'urdf' / 'ur5e.urdf')
    out = [
        f'fresh processes, {runs} runs each (ms)',
        f'{"":<44}{"median":>10}{"min":>10}{"max":>10}',
    ]
    out.append(_row('import yourdfpy (alone)', _fresh(_YOURDFPY_ALONE, runs)[:, 0]))
    fresh = _fresh(_FRESH.format(path=path), runs)
    out.append(_row('import ik_core', fresh[:, 0]))
    out.append(_row('first load_urdf(ur5e), yourdfpy imported', fresh[:, 1]))
    out.append(_row('second load_urdf(ur5e)', fresh[:, 2]))
    hidden = _fresh(_FRESH_HIDDEN.format(path=path), runs)
    out.append(_row('import ik_core, yourdfpy without meshes', hidden[:, 0]))
    out.append(_row('first load_urdf(ur5e), after that', hidden[:, 1]))

    out += ['', 'shipped robots, warm (ms, median of 20)']
    for urdf in sorted((REPO / 'urdf').glob('*.urdf')):
        times = []
        for _ in range(20):
            t0 = time.perf_counter()
            load_urdf(urdf)
            times.append(time.perf_counter() - t0)
        out.append(f'{urdf.name:<28}{1e3 * np.median(times):>8.2f}')

    out += ['', 'a revolute joint and N fixed links in a chain']
    out.append(f'{"N":>8}{"MB":>8}{"load s":>10}{"µs per link":>13}')
    for n in (1000, 4000, 16000, 64000):
        text = fixed_chain(n)
        t0 = time.perf_counter()
        chain = load_urdf(text)
        dt = time.perf_counter() - t0
        assert chain.tip_link == f'f{n - 1}'
        out.append(f'{n:>8}{len(text) / 1e6:>8.2f}{dt:>10.3f}{1e6 * dt / n:>13.1f}')
    return out


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument('--runs', type=int, default=5)
    ap.add_argument('--results', default=None, help='a RESULTS.md to write the tables into')
    args = ap.parse_args()
    load = os.getloadavg()[0]
    out = tables(args.runs)
    print('\n'.join(out))
    if args.results:
        from marked_sections import write_section

        text = '\n'.join([
            '<!-- urdf_load:begin -->',
            '## URDF loading (bench/urdf_load.py)',
            '',
            f'{datetime.date.today()}, load average {load:.1f} at the start (2 cores, shared): '
            "what yourdfpy's import adds to the first load_urdf of a fresh process, warm loads, "
            'and load time against tree size (linear: a constant time per link).',
            '',
            '```',
            *out,
            '```',
            '<!-- urdf_load:end -->',
            '',
        ])
        write_section(Path(args.results), 'urdf_load', text)


if __name__ == '__main__':
    main()
