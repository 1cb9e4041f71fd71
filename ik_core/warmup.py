"""
``python -m ik_core warmup``: compile every kernel into the cache once.

So later processes start compiled.

``make`` runs it at install.  Kernels do not depend on a chain's numbers, only on the
types of their arguments, so one chain of each family — built here from D–H rows, no
file needed — and calls of each solver on it compile them all: one target (the
single-target kernels), a batch of one row fewer than
:data:`~ik_core.numerics.jit.PARALLEL_MIN_ROWS` (the batch kernels' serial copies, which
a path's chunks use) and a batch of that many (their threaded copies), each with and
without joint limits, including limits wider than one turn.
The cache directory is :data:`ik_core.numerics.jit.CACHE_DIR`.
"""

from __future__ import annotations

import shutil
import time

import numpy as np

from .api import solve, solve_batch
from .errors import UnsupportedChain
from .model.chain import Chain
from .numerics.jit import CACHE_DIR, PARALLEL_MIN_ROWS
from .solvers import SOLVERS

_DEG = np.pi / 180.0


def family_chains():
    """One chain per family the solvers handle: ``{name: Chain}``."""
    seed = {'a': [1.0, 2.0, 1.5], 'alpha': [-90 * _DEG, 90 * _DEG, 0.0], 'd': [1.0, 1.25, 0.75]}
    return {
        '3r_generic': Chain.from_dh(**seed),
        '3r_intersecting_12': Chain.from_dh(**{**seed, 'a': [0.0, 2.0, 1.5]}),
        '3r_parallel_23': Chain.from_dh(
            a=[0.5, 2.0, 1.5], alpha=[-90 * _DEG, 0.0, 0.0], d=[1.0, 0.2, 0.0]
        ),
        '6r_spherical_wrist': Chain.from_dh(
            a=[0, 0.4318, 0.0203, 0, 0, 0],
            alpha=[-90 * _DEG, 0, -90 * _DEG, 90 * _DEG, -90 * _DEG, 0],
            d=[0, 0, 0.15005, 0.4318, 0, 0],
            joint_limits=[[-2 * np.pi, 2 * np.pi]] * 6,
        ),
        # the dual-quaternion paper's arm: a1 ≠ 0 (pieper's wrist centre), axes 2 and 3 meet
        # (dual_quaternion)
        '6r_wrist_dq_paper': Chain.from_dh(
            a=[0.4, 0, 0, 0, 0, 0], alpha=[90 * _DEG] * 5 + [0.0], d=[0.5, 0, 0.16, 0.45, 0, 0.15]
        ),
        '2r_planar': Chain.from_dh(a=[0.4, 0.3], alpha=[0.0, 0.0], d=[0.0, 0.0]),
        '3r_planar': Chain.from_dh(a=[0.4, 0.3, 0.2], alpha=[0.0] * 3, d=[0.0] * 3),
        '4r_yaw_pitch': Chain.from_dh(
            a=[0.0, 0.1, 0.1, 0.1], alpha=[90 * _DEG, 0, 0, 0], d=[0.1, 0, 0, 0]
        ),
        '5r_yaw_pitch_roll': Chain.from_dh(
            a=[0.0, 0.1, 0.1, 0, 0], alpha=[90 * _DEG, 0, 0, 90 * _DEG, 0], d=[0.1, 0, 0, 0, 0.05]
        ),
        '6r_three_parallel': Chain.from_dh(
            a=[0, -0.425, -0.3922, 0, 0, 0],
            alpha=[90 * _DEG, 0, 0, 90 * _DEG, -90 * _DEG, 0],
            d=[0.1625, 0, 0, 0.1333, 0.0997, 0.0996],
        ),
    }


# caches of other source states (an edit makes a new one) untouched this long are removed by warmup
STALE_CACHE_DAYS = 7


def prune_stale_caches(now=None):
    """
    Remove the kernel caches of other source states unwritten for :data:`STALE_CACHE_DAYS`.

    Another checkout may still use its own (its directory is written whenever it compiles), so
    only old ones go.  Returns the removed directories.
    """
    now = time.time() if now is None else now
    removed = []
    for other in CACHE_DIR.parent.glob('kernels-*'):
        if other == CACHE_DIR or not other.is_dir():
            continue
        newest = max([f.stat().st_mtime for f in other.iterdir()] + [other.stat().st_mtime])
        if now - newest > STALE_CACHE_DAYS * 86400:
            shutil.rmtree(other, ignore_errors=True)
            removed.append(other)
    return removed


def warmup(echo=print):
    """
    Solve on every family chain with every solver that supports it.

    Returns the seconds it took.
    """
    for old in prune_stale_caches():
        echo(f'  removed the stale kernel cache {old}')
    start = time.perf_counter()
    rng = np.random.default_rng(0)
    for family, chain in family_chains().items():
        q = rng.uniform(-np.pi, np.pi, (PARALLEL_MIN_ROWS, chain.n))
        T = chain.fk(q)
        targets = T[:, :3, 3] if chain.n in (2, 3) and family != '3r_planar' else T
        for name in SOLVERS:
            try:
                for limits in (True, False):
                    solve(chain, targets[0], solver=name, respect_limits=limits)
                    solve_batch(chain, targets[1:], solver=name, respect_limits=limits)
                    solve_batch(chain, targets, solver=name, respect_limits=limits)
            except UnsupportedChain:
                continue
            echo(f'  {family:20s} {name}')
    took = time.perf_counter() - start
    echo(f'kernels compiled or loaded in {took:.1f} s (cache: {CACHE_DIR})')
    return took
