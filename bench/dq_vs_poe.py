"""
Measure FK by dual quaternions against the product of exponentials, as Fig. 9 does.

The figure is of Chen, Zielinska, Wang and Ge, *Solution of an inverse kinematics problem using
dual quaternions*; here also IK by dual_quaternion against paden_kahan, on the paper's arm
(urdf/dq_6r.urdf).

FK is computed 1 to 50 times in a row ("repetitions"), the time divided by the
repetitions, for single configurations (the paper's setting) and for one
batch of 1000 configurations.  Prints tables; not a test.

    .venv/bin/python bench/dq_vs_poe.py
"""

from __future__ import annotations

from pathlib import Path
import time

from ik_core import load_urdf, solve, solve_batch
from ik_core.model.dq_kinematics import dq_fk
import numpy as np

REPO = Path(__file__).resolve().parents[1]


def per_rep(fn, reps, trials=7):
    best = np.inf
    for _ in range(trials):
        t0 = time.perf_counter()
        for _ in range(reps):
            fn()
        best = min(best, (time.perf_counter() - t0) / reps)
    return best * 1e6


def main():
    chain = load_urdf(REPO / 'urdf' / 'dq_6r.urdf')
    rng = np.random.default_rng(0)
    q1 = rng.uniform(-np.pi, np.pi, 6)
    qN = rng.uniform(-np.pi, np.pi, (1000, 6))
    print('FK time per repetition (µs), best of 7 trials')
    print(
        f'{"repetitions":>12}{"DQ single":>12}{"POE single":>12}{"DQ ×1000":>12}{"POE ×1000":>12}'
    )
    for reps in (1, 5, 10, 20, 30, 40, 50):
        print(
            f'{reps:>12}{per_rep(lambda: dq_fk(chain, q1), reps):12.1f}'
            f'{per_rep(lambda: chain.fk(q1), reps):12.1f}'
            f'{per_rep(lambda: dq_fk(chain, qN), reps):12.0f}'
            f'{per_rep(lambda: chain.fk(qN), reps):12.0f}'
        )
    T = chain.fk(qN)
    print('\nIK time (µs per target), 200 single calls and one batch of 1000 poses')
    print(f'{"solver":>16}{"median single":>15}{"batch/target":>14}{"branches":>10}')
    for solver in ('dual_quaternion', 'paden_kahan', 'pieper'):
        # compiled (or loaded from the cache) before timing
        solve_batch(chain, T[:64], solver=solver)
        us = []
        for Ti in T[:200]:
            t0 = time.perf_counter()
            solve(chain, Ti, solver=solver)
            us.append((time.perf_counter() - t0) * 1e6)
        t0 = time.perf_counter()
        bat = solve_batch(chain, T, solver=solver)
        per = (time.perf_counter() - t0) * 1e6 / len(T)
        print(f'{solver:>16}{np.median(us):15.0f}{per:14.1f}{np.mean(bat.count):10.2f}')
    print(
        '\nWhy: Chain.fk is one compiled POE kernel per configuration; dq_fk composes the compiled'
        '\ndual-quaternion kernels from Python (a screw and a product per joint, two line '
        'motions and'
        '\nthe intersection, eqs. 17-18), one array call each, so its single column is mostly the'
        '\nPython overhead of those calls and its batch column their row loops. IK: every solver '
        'is'
        '\ncompiled, so the single column is one call into compiled code plus building the '
        'Solution.'
    )


if __name__ == '__main__':
    main()
