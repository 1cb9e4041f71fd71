"""
Reachability maps: samples per second, a 10^6-sample UR5e map, and a numerical baseline.

The rates on 1 and 2 local Dask workers, and the baseline on the same grid.

* scaling: one UR5e capability map (``--scaling-step``, 16 orientations) on a LocalCluster of
  1 and then 2 worker processes (one thread each), the cluster warmed by a small map first, the
  best of ``--repeats`` runs on each (a run is a few seconds: one busy moment of another process
  would otherwise decide the ratio); target: >= 1.7x from 1 to 2 workers;
* the 10^6-sample map: the box (-1, -1, -0.6)-(1, 1, 1.2) m at 0.05 m (57600 voxels) times
  18 orientations (1.04 M samples) on 2 workers; target: <= 60 s;
* baseline: roboticstoolbox-python ``ik_LM`` (one call per sample, joint limits on, from the
  zero configuration) on ``--rtb-samples`` samples drawn from the same grid (seeded): its time
  per call, its time extrapolated to the whole map, and the samples the map reaches that it
  misses.  Skipped when roboticstoolbox is not installed (make bench's .venv-bench has it).

The table goes into the ``reach_map`` section of bench/RESULTS.md.  Not a test.

    .venv-bench/bin/python bench/reach_map.py [--rtb-samples 5000]
"""

from __future__ import annotations

import argparse
import datetime
import os
from pathlib import Path
import time

from ik_core import load_urdf
from ik_core.reach import connect, map_chunk, reachability_map
import numpy as np

ROOT = Path(__file__).resolve().parents[1]
BOX = (-1.0, -1.0, -0.6, 1.0, 1.0, 1.2)


def _cpu_ticks():
    """Return the machine's CPU time so far in ticks: ``(all, idle + iowait)``."""
    with open('/proc/stat') as f:
        v = [int(x) for x in f.readline().split()[1:]]
    return sum(v), v[3] + v[4]


def busy_cores(seconds=2.0):
    """Return how many cores other processes kept busy over ``seconds`` (this one sleeps)."""
    total0, idle0 = _cpu_ticks()
    time.sleep(seconds)
    total1, idle1 = _cpu_ticks()
    return os.cpu_count() * (1.0 - (idle1 - idle0) / max(total1 - total0, 1))


def timed_map(chain, step, orientations, client):
    t0 = time.perf_counter()
    m = reachability_map(chain, BOX, step, orientations, client=client)
    return m, time.perf_counter() - t0


def rtb_baseline(chain, m, samples, seed=5):
    """Run ik_LM: ``(s per call, misses, reached by the map, n, successes the map lacks)``."""
    import roboticstoolbox as rtb

    robot = rtb.Robot.URDF(str(ROOT / 'urdf' / 'ur5e.urdf'))
    rng = np.random.default_rng(seed)
    V, R = m.centers.shape[0], m.rotations.shape[0]
    pick = rng.choice(V * R, size=min(samples, V * R), replace=False)
    v, r = pick // R, pick % R
    reached = np.zeros(len(pick), dtype=bool)
    for k in range(len(pick)):
        reached[k] = map_chunk(chain, m.centers[v[k]][None], m.rotations[r[k]][None])[0][0] > 0
    T = np.broadcast_to(np.eye(4), (len(pick), 4, 4)).copy()
    T[:, :3, :3], T[:, :3, 3] = m.rotations[r], m.centers[v]
    ok = np.zeros(len(pick), dtype=bool)
    q0 = np.zeros(chain.n)
    t0 = time.perf_counter()
    for k in range(len(pick)):
        sol = robot.ik_LM(T[k], q0=q0, joint_limits=True)
        ok[k] = bool(sol.success if hasattr(sol, 'success') else sol[1])
    per = (time.perf_counter() - t0) / len(pick)
    # ik_LM's success is its own tolerance on its error measure: a success the map has not is a
    # true branch only if its FK on the chain meets the map's tolerance (1e-6 m and rad)
    for k in np.flatnonzero(ok & ~reached).tolist():
        sol = robot.ik_LM(T[k], q0=q0, joint_limits=True)
        Tq = chain.fk(np.asarray(sol.q if hasattr(sol, 'q') else sol[0], dtype=float))
        err = max(np.linalg.norm(Tq[:3, 3] - T[k, :3, 3]),
                  np.linalg.norm(Tq[:3, :3] - T[k, :3, :3]))
        ok[k] = err <= 1e-6
    return (
        per,
        int(np.sum(reached & ~ok)),
        int(np.sum(reached)),
        len(pick),
        int(np.sum(ok & ~reached)),
    )


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument('--scaling-step', type=float, default=0.1)
    ap.add_argument('--rtb-samples', type=int, default=5000)
    ap.add_argument('--repeats', type=int, default=3)
    ap.add_argument('--out', default=str(ROOT / 'bench' / 'RESULTS.md'))
    args = ap.parse_args()
    busy_before = busy_cores()
    chain = load_urdf(str(ROOT / 'urdf' / 'ur5e.urdf'))
    rows = []
    rate = {}
    for workers in (1, 2):
        client = connect(workers=workers)
        try:
            reachability_map(chain, BOX, 0.4, 4, client=client)  # workers load the kernels
            runs = [timed_map(chain, args.scaling_step, 16, client) for _ in range(args.repeats)]
            m, secs = min(runs, key=lambda run: run[1])
            rate[workers] = m.samples / secs
            rows.append(
                f'scaling map, {workers} worker{"s" if workers > 1 else ""}'.ljust(34)
                + f'{m.samples:>9} {secs:>8.1f} {rate[workers]:>10.0f}'
            )
            if workers == 2:
                big, big_s = timed_map(chain, 0.05, 18, client)
                rows.append(
                    '10^6-sample map, 2 workers'.ljust(34)
                    + f'{big.samples:>9} {big_s:>8.1f} {big.samples / big_s:>10.0f}'
                )
        finally:
            client.close()
            client.cluster.close()
    speedup = rate[2] / rate[1]
    lines = [f'{"case":<34}{"samples":>9} {"s":>8} {"samples/s":>10}', *rows]
    scaled = 'PASS' if speedup >= 1.7 else 'FAIL'
    fast = 'PASS' if big_s <= 60 else 'FAIL'
    verdict = [
        f'- 1 -> 2 workers: {speedup:.2f}x ({scaled}, target >= 1.7x)',
        f'- 10^6-sample UR5e map: {big_s:.1f} s ({fast}, target <= 60 s)',
        f'- reached: {100 * np.mean(big.reachable > 0):.1f} % of the voxels, '
        f'mean reachable fraction {np.mean(big.reachable):.3f}',
    ]
    try:
        per, missed, reached, n, extra = rtb_baseline(chain, big, args.rtb_samples)
        verdict.append(
            f'- baseline RTB ik_LM (one call per sample, joint limits, q0 = 0) on {n} samples '
            f'of the same grid: {per * 1e6:.0f} us per call, {per * big.samples:.0f} s for the '
            f'whole map; it misses {missed} of the {reached} samples the map reaches '
            f'({100 * missed / max(reached, 1):.1f} %), '
            f'and finds a configuration within 1e-6 of {extra} samples the map does not reach'
        )
    except ImportError:
        verdict.append(
            '- baseline RTB ik_LM: skipped (roboticstoolbox not installed: run in .venv-bench)'
        )
    shared = (
        ' (the machine was shared: the numbers are low and noisy)' if busy_before >= 0.3 else ''
    )
    text = '\n'.join(
        [
            '<!-- reach_map:begin -->',
            '## Reachability maps (bench/reach_map.py)',
            '',
            f'{datetime.date.today()}: ur5e, box {BOX} m, local Dask workers of one thread each; '
            f'{busy_before:.2f} of {os.cpu_count()} cores busy with other work just before the '
            f'run{shared}; scaling: the best of {args.repeats} runs on each cluster.',
            '',
            '```',
            *lines,
            '```',
            '',
            *verdict,
            '<!-- reach_map:end -->',
            '',
        ]
    )
    print(text)
    from marked_sections import write_section

    write_section(Path(args.out), 'reach_map', text)


if __name__ == '__main__':
    main()
