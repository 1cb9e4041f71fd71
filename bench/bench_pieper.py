"""
Pieper solver: per-call latency, batch throughput and branch-count statistics.

Prints tables; not a test (timings on shared machines are noisy).

    .venv/bin/python bench/bench_pieper.py [--n 2000]
"""

from __future__ import annotations

import argparse
from collections import Counter
from pathlib import Path
import time

from ik_core import Chain, load_urdf, solve, solve_batch
import numpy as np

REPO = Path(__file__).resolve().parents[1]


def time_calls(chain, targets):
    us = []
    for p in targets:
        t0 = time.perf_counter()
        solve(chain, p, solver='pieper')
        us.append((time.perf_counter() - t0) * 1e6)
    return np.median(us), np.percentile(us, 99)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument('--n', type=int, default=2000)
    args = ap.parse_args()
    rng = np.random.default_rng(0)
    print(
        f'{"robot":<22}{"median µs/call":>16}{"p99 µs/call":>14}{"batch µs/target":>17}'
        f'{"branches found":>16}'
    )
    for name in ['custom_3R_new', 'custom_3R_new_800', 'custom_3R_new_400']:
        chain = load_urdf(REPO / 'urdf' / f'{name}.urdf')
        q = rng.uniform(-np.pi, np.pi, (args.n, 3))
        targets = chain.fk_position(q)
        med, p99 = time_calls(chain, targets[:500])
        t0 = time.perf_counter()
        bat = solve_batch(chain, targets, solver='pieper')
        batch_us = (time.perf_counter() - t0) * 1e6 / args.n
        hist = dict(sorted(Counter(bat.count.tolist()).items()))
        print(f'{name:<22}{med:16.1f}{p99:14.1f}{batch_us:17.1f}  {hist}')
    counts = Counter()
    for _ in range(args.n):
        scale = 10 ** rng.uniform(-2, 2)
        chain = Chain.from_dh(
            a=scale * rng.uniform(0.1, 1, 3),
            alpha=rng.uniform(-np.pi, np.pi, 3),
            d=scale * rng.uniform(-1, 1, 3),
        )
        counts[solve(chain, rng.uniform(-2.5, 2.5, 3) * scale, respect_limits=False).count] += 1
    print(
        '\nrandom 3R chains, random targets in a box of ±2.5 scale: branch counts '
        f'{dict(sorted(counts.items()))}'
    )


if __name__ == '__main__':
    main()
