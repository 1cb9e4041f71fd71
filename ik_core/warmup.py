"""
``python -m ik_core warmup``: compile the kernels into the cache ahead of use, family by family.

Kernels do not depend on a chain's numbers, only on the types of their arguments, so one chain
of each family — built here from D–H rows, no file needed — and one call of each entry point
compile a family: one target and a batch.  ``shared`` is what every family's users also run:
batch FK and the branch following of paths.

The families compile in worker processes, as many at once as the machine has cores (``--jobs``);
each worker says when its family is done and how long it took.  ``--family NAME`` (repeatable)
warms only those.  Nothing here is needed for correctness: a family compiles on its first use
anyway (:mod:`ik_core.pipeline`).  The cache directory is
:data:`ik_core.numerics.jit.CACHE_DIR`.
"""

from __future__ import annotations

from concurrent.futures import as_completed, ProcessPoolExecutor
import multiprocessing
import os
import shutil
import time

import numpy as np

from .api import solve, solve_batch
from .branches import BatchSolution
from .geometry import translation
from .model.chain import Chain
from .numerics.jit import CACHE_DIR, PARALLEL_MIN_ROWS
from .paths import follow_branches
from .pipeline import COMPILE_SECONDS
from .shared_stages import HELPER_SWITCH

_DEG = np.pi / 180.0
SHARED = 'shared'
SHARED_SECONDS = 6  # what SHARED takes to compile, for the order of a parallel warmup


def family_chains():
    """One chain per family the solvers handle: ``{name: Chain}``."""
    seed = {'a': [1.0, 2.0, 1.5], 'alpha': [-90 * _DEG, 90 * _DEG, 0.0], 'd': [1.0, 1.25, 0.75]}
    return {
        '3r_generic': Chain.from_dh(**seed),
        '3r_intersecting_12': Chain.from_dh(**{**seed, 'a': [0.0, 2.0, 1.5]}),
        '3r_intersecting_23': Chain.from_dh(**{**seed, 'a': [1.0, 0.0, 1.5]}),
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
        # ABB IRB 6640's dimensions: axes 2 ∥ 3 and a spherical wrist, axes 1 and 2 apart
        '6r_wrist_parallel_23': Chain.from_dh(
            a=[0.32, 1.075, 0.2, 0, 0, 0],
            alpha=[-90 * _DEG, 0, -90 * _DEG, 90 * _DEG, -90 * _DEG, 0],
            d=[0.78, 0, 0, 1.1425, 0, 0.2],
        ),
        '2r_planar': Chain.from_dh(a=[0.4, 0.3], alpha=[0.0, 0.0], d=[0.0, 0.0]),
        '3r_planar': Chain.from_dh(a=[0.4, 0.3, 0.2], alpha=[0.0] * 3, d=[0.0] * 3),
        '4r_yaw_pitch': Chain.from_dh(
            a=[0.0, 0.1, 0.1, 0.1], alpha=[90 * _DEG, 0, 0, 0], d=[0.1, 0, 0, 0]
        ),
        '5r_yaw_pitch_roll': Chain.from_dh(
            a=[0.0, 0.1, 0.1, 0, 0], alpha=[90 * _DEG, 0, 0, 90 * _DEG, 0], d=[0.1, 0, 0, 0, 0.05]
        ),
        # a pan–tilt: pan about z, tilt about y, meeting 0.1 m up, the tool 0.05 m ahead
        '2r_pan_tilt': Chain(
            [[0, 0, 1.0], [0, 1.0, 0]], [[0, 0, 0.1], [0, 0, 0.1]], translation([0.05, 0, 0.1])
        ),
        # Kinova's 4-DOF Mico: a yaw, two pitch axes, a roll about the forearm through the tool
        '4r_position_roll': Chain.from_dh(
            a=[0.0, 0.29, 0.0, 0.0], alpha=[90 * _DEG, 180 * _DEG, 90 * _DEG, 0.0],
            d=[0.2755, 0.0, -0.0070, 0.25],
        ),
        '6r_three_parallel': Chain.from_dh(
            a=[0, -0.425, -0.3922, 0, 0, 0],
            alpha=[90 * _DEG, 0, 0, 90 * _DEG, -90 * _DEG, 0],
            d=[0.1625, 0, 0, 0.1333, 0.0997, 0.0996],
        ),
        '6r_three_parallel_skew': Chain.from_dh(
            a=[0, -0.425, -0.3922, 0, 0.05, 0],
            alpha=[90 * _DEG, 0, 0, 90 * _DEG, -90 * _DEG, 0],
            d=[0.1625, 0, 0, 0.1333, 0.0997, 0.0996],
        ),
    }


# a chain of family_chains() and a solver that run each family (the family is its name in
# registry.FAMILIES, as ``--family`` takes it); a test checks each against the solvers' choice
FAMILIES = {
    'pieper_3r': ('3r_generic', 'pieper'),
    'cga_3r': ('3r_generic', 'cga'),
    'pk_3r_intersecting_12': ('3r_intersecting_12', 'paden_kahan'),
    'pk_3r_intersecting_23': ('3r_intersecting_23', 'paden_kahan'),
    'dq_3r': ('3r_intersecting_23', 'dual_quaternion'),
    'pk_3r_parallel_23': ('3r_parallel_23', 'paden_kahan'),
    'pk_wrist_intersecting_12': ('6r_spherical_wrist', 'paden_kahan'),
    'cga_spherical_wrist': ('6r_spherical_wrist', 'cga'),
    'general_6r': ('6r_spherical_wrist', 'general'),
    'pieper_spherical_wrist': ('6r_wrist_dq_paper', 'pieper'),
    'pk_wrist_intersecting_23': ('6r_wrist_dq_paper', 'paden_kahan'),
    'dq_spherical_wrist': ('6r_wrist_dq_paper', 'dual_quaternion'),
    'pk_wrist_parallel_23': ('6r_wrist_parallel_23', 'paden_kahan'),
    'pk_three_parallel_56_intersecting': ('6r_three_parallel', 'paden_kahan'),
    'pk_three_parallel_56_skew': ('6r_three_parallel_skew', 'paden_kahan'),
    'planar_2r': ('2r_planar', 'paden_kahan'),
    'planar_3r': ('3r_planar', 'paden_kahan'),
    'yaw_pitch_4': ('4r_yaw_pitch', 'paden_kahan'),
    'yaw_pitch_5': ('5r_yaw_pitch_roll', 'paden_kahan'),
    'pan_tilt_2r': ('2r_pan_tilt', 'paden_kahan'),
    'position_roll_4': ('4r_position_roll', 'paden_kahan'),
}


def families():
    """Return :data:`FAMILIES`: ``{family: (chain name, solver name)}``."""
    return dict(FAMILIES)


def _targets(chain_name, chain):
    rng = np.random.default_rng(0)
    q = rng.uniform(-np.pi, np.pi, (PARALLEL_MIN_ROWS, chain.n))
    T = chain.fk(q)
    return T[:, :3, 3] if chain.n in (2, 3) and chain_name != '3r_planar' else T


def warm_family(family):
    """
    Compile (or load) one family's kernels in this process; returns the seconds it took.

    ``family`` a name of :func:`families`, or :data:`SHARED`.
    """
    start = time.perf_counter()
    chains = family_chains()
    if family == SHARED:  # batch FK and the branch following of a solved path, on any family
        chain = chains['6r_spherical_wrist']
        steps = PARALLEL_MIN_ROWS
        q = np.zeros((steps, 1, chain.n))
        chain.fk(q[:, 0])
        ones, zeros = np.ones(steps, dtype=np.int64), np.zeros((steps, 1))
        path = BatchSolution(q, ones, zeros, zeros.astype(np.int64), [''] * steps, 'warmup')
        follow_branches(chain, path)
        return time.perf_counter() - start
    chain_name, solver = families()[family]
    chain = chains[chain_name]
    targets = _targets(chain_name, chain)
    solve(chain, targets[0], solver=solver)
    solve_batch(chain, targets, solver=solver)
    return time.perf_counter() - start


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
        newest = max([f.stat().st_mtime for f in other.rglob('*')] + [other.stat().st_mtime])
        if now - newest > STALE_CACHE_DAYS * 86400:
            shutil.rmtree(other, ignore_errors=True)
            removed.append(other)
    return removed


def warmup(names=None, jobs=None, echo=print):
    """
    Compile the families ``names`` (default: every one, and :data:`SHARED`) into the cache.

    In ``jobs`` worker processes (default: the machine's cores; 1: in this process).  Echoes one
    line per family as it finishes, with its time, and returns the seconds it all took.
    ``ValueError`` for an unknown family name.
    """
    known = families()
    names = list(names) if names else [*known, SHARED]
    unknown = [n for n in names if n not in known and n != SHARED]
    if unknown:
        raise ValueError(
            f'unknown family {unknown[0]!r}; the families: {", ".join([*known, SHARED])}'
        )
    for old in prune_stale_caches():
        echo(f'  removed the stale kernel cache {old}')
    jobs = max(1, min(jobs or os.cpu_count() or 1, len(names)))
    # every worker compiles the shared stages with its first family: no helper process for them
    # (the spawned workers inherit this; it is restored when they are done)
    switch = os.environ.get(HELPER_SWITCH)
    os.environ[HELPER_SWITCH] = '0'
    try:
        return _warm(names, jobs, echo)
    finally:
        if switch is None:
            del os.environ[HELPER_SWITCH]
        else:
            os.environ[HELPER_SWITCH] = switch


def _warm(names, jobs, echo):
    """:func:`warmup` of checked ``names`` on ``jobs`` workers; returns the seconds it took."""
    start = time.perf_counter()
    width = len(str(len(names)))
    done = 0

    def report(name, took):
        nonlocal done
        done += 1
        echo(f'  [{done:{width}d}/{len(names)}] {name:28s} {took:6.1f} s')

    if jobs == 1:
        for name in names:
            report(name, warm_family(name))
    else:
        # spawned workers: a forked child of a process that has used numba's threads can hang
        context = multiprocessing.get_context('spawn')
        # the longest first, so that no long one starts last while the other workers idle
        longest = sorted(names, key=lambda name: -COMPILE_SECONDS.get(name, SHARED_SECONDS))
        with ProcessPoolExecutor(jobs, mp_context=context) as pool:
            futures = {pool.submit(warm_family, name): name for name in longest}
            for future in as_completed(futures):
                report(futures[future], future.result())
    took = time.perf_counter() - start
    echo(f'kernels compiled or loaded in {took:.1f} s (cache: {CACHE_DIR})')
    return took
