"""
Time ``solve`` per call by the type of its target, against a writeable float64 array.

A list, a tuple, a read-only, Fortran-ordered, big-endian or float32 array against the type the
kernels are compiled for.

Every type takes the compiled path (:func:`ik_core.api._kernel_target` copies it into that type);
the table gives the median µs per call and the ratio to the array.  The table goes into the
``target_types`` section of bench/RESULTS.md (``--out``).  Not a test.
"""

from __future__ import annotations

import argparse
from pathlib import Path
import time

from ik_core import load_urdf, solve
from marked_sections import markers, write_section
import numpy as np

REPO = Path(__file__).resolve().parents[1]


def _median_us(fn, repeats=2000, rounds=7):
    best = []
    for _ in range(rounds):
        t0 = time.perf_counter()
        for _ in range(repeats):
            fn()
        best.append((time.perf_counter() - t0) / repeats * 1e6)
    return float(np.median(best))


def _kinds(target):
    ro = target.copy()
    ro.setflags(write=False)
    return {
        'float64 array (writeable)': target,
        'list': target.tolist(),
        'tuple': tuple(map(tuple, target)) if target.ndim == 2 else tuple(target.tolist()),
        'read-only array': ro,
        'Fortran-ordered array': np.asfortranarray(target),
        'big-endian array': target.astype('>f8'),
        'float32 array': target.astype(np.float32),
    }


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument('--out', default=str(REPO / 'bench' / 'RESULTS.md'))
    args = ap.parse_args()
    rows = []
    for robot, make in (
        ('custom_3R_new', lambda c: np.array([1.7018, 0.0164, 1.8294])),
        ('ur5e', lambda c: c.fk(np.full(6, 0.3))),
    ):
        chain = load_urdf(REPO / 'urdf' / f'{robot}.urdf')
        target = make(chain)
        kinds = _kinds(target)
        for t in kinds.values():
            solve(chain, t)  # warm
        base = _median_us(lambda: solve(chain, target))
        for name, t in kinds.items():
            us = base if t is target else _median_us(lambda t=t: solve(chain, t))
            rows.append((robot, name, us, us / base))
    begin, end = markers('target_types')
    lines = [
        begin,
        '## solve() by target type (bench/target_types.py)',
        '',
        'Median µs per call of 7 rounds; target: every type ≤ 1.2× the float64 array.',
        '',
        '| robot | target | µs per call | × array |',
        '|---|---|---|---|',
        *(f'| {r} | {k} | {us:.2f} | {x:.2f} |' for r, k, us, x in rows),
        end,
        '',
    ]
    text = '\n'.join(lines)
    print(text)
    if args.out:
        write_section(Path(args.out), 'target_types', text)


if __name__ == '__main__':
    main()
