"""
Each family kernel is compiled (and cached) for one argument type, whichever path calls it.

numba compiles a kernel once per distinct argument type: a read-only against a writeable
constants array, or a constant int where a variable was, is a second copy of everything below
it.  A cold warmup took 355 s with such duplicates and 232 s without.  The cache's index of a
kernel (numba's ``_cache_file._load_index()``) lists the types it was compiled for.
"""

from ik_core import solve, solve_batch
from ik_core.geometry.vec3 import vec_at
from ik_core.numerics.jit import PARALLEL_MIN_ROWS
from ik_core.pipeline import family_pipeline
from ik_core.solvers import registry
from ik_core.solvers.general import general_candidates
from ik_core.solvers.pieper import pieper_candidates
from ik_core.warmup import family_chains
from numba.core.caching import NullCache
import numpy as np


def _compiled_types(dispatcher):
    return [key[0] for key in dispatcher._cache._cache_file._load_index()]


def test_single_and_batch_paths_compile_each_family_kernel_once():
    rng = np.random.default_rng(3)
    chains = family_chains()
    for family in ('3r_generic', '6r_wrist_dq_paper'):
        chain = chains[family]
        q = rng.uniform(-np.pi, np.pi, (PARALLEL_MIN_ROWS, chain.n))
        T = chain.fk(q)
        targets = T[:, :3, 3] if chain.n == 3 else T
        for name in ('pieper', 'general') if chain.n == 6 else ('pieper',):
            solve(chain, targets[0], solver=name)
            solve_batch(chain, targets[:2], solver=name)
            solve_batch(chain, targets, solver=name)
    pipelines = [
        family_pipeline(code)
        for code in (registry.PIEPER_3R, registry.PIEPER_SPHERICAL_WRIST, registry.GENERAL_6R)
    ]
    entries = [p.run for p in pipelines]  # one target and a batch: one entry point
    for dispatcher in entries + [pieper_candidates, general_candidates]:
        assert len(_compiled_types(dispatcher)) == 1, (dispatcher, _compiled_types(dispatcher))


def test_each_family_has_a_pipeline_of_its_own_with_a_cache_entry_of_its_own():
    one = family_pipeline(registry.PIEPER_3R)
    other = family_pipeline(registry.CGA_3R)
    assert one is family_pipeline(registry.PIEPER_3R)
    assert one.run is not other.run
    names = {one.run._cache._cache_file._index_name, other.run._cache._cache_file._index_name}
    assert len(names) == 2


def test_the_constant_accessor_is_inlined_not_cached_per_offset():
    assert isinstance(vec_at._cache, NullCache)
