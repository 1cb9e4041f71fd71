"""
The shared stages a helper process compiles are the ones the pipeline then loads.

Each test runs fresh processes on an empty cache directory of its own.
"""

import json
import os
import subprocess
import sys

from .kinematics_data import URDF_DIR

STAGES = (
    'from ik_core.branches import finalize_check, finalize_expand\n'
    'from ik_core.pipeline import expand_rows\n'
    'STAGES = {"finalize_check": finalize_check, "finalize_expand": finalize_expand,'
    ' "expand_rows": expand_rows}\n'
)


def _run(code, cache, helper):
    env = dict(os.environ, NUMBA_CACHE_DIR=str(cache), IK_CORE_COMPILE_HELPER=helper)
    r = subprocess.run(
        [sys.executable, '-c', code], env=env, capture_output=True, text=True, timeout=600
    )
    assert r.returncode == 0, r.stderr
    return json.loads(r.stdout.splitlines()[-1])


def test_a_solve_and_a_batch_load_the_stages_the_helper_compiled(tmp_path):
    helper = STAGES + (
        'import json\n'
        'from ik_core.shared_stages import compile_shared_stages\n'
        'compile_shared_stages()\n'
        'print(json.dumps({k: sum(d.stats.cache_misses.values()) for k, d in STAGES.items()}))\n'
    )
    compiled = _run(helper, tmp_path, '0')
    assert compiled == {'finalize_check': 1, 'finalize_expand': 1, 'expand_rows': 1}
    solve = STAGES + (
        'import json\n'
        'import numpy as np\n'
        'import ik_core\n'
        f'chain = ik_core.load_urdf({str(URDF_DIR / "custom_3R_new.urdf")!r})\n'
        'one = ik_core.solve(chain, [1.7018, 0.0164, 1.8294])\n'
        'many = ik_core.solve_batch(chain, np.tile([1.7018, 0.0164, 1.8294], (40, 1)))\n'
        'assert one.count == 4 and list(many.count) == [4] * 40\n'
        'print(json.dumps({k: [sum(d.stats.cache_hits.values()),'
        ' sum(d.stats.cache_misses.values()), len(d._cache._cache_file._load_index())]'
        ' for k, d in STAGES.items()}))\n'
    )
    # loaded from the cache, not compiled, and the cache holds one type of each: the helper's
    # types are the pipeline's
    assert _run(solve, tmp_path, '0') == {
        'finalize_check': [1, 0, 1], 'finalize_expand': [1, 0, 1], 'expand_rows': [1, 0, 1]
    }


def test_the_helper_starts_once_on_a_cold_cache_and_not_when_switched_off(tmp_path):
    start = (
        'import json\n'
        'from ik_core.shared_stages import start_shared_stages_compile\n'
        'helper = start_shared_stages_compile()\n'
        'code = None if helper is None else helper.wait(600)\n'
        'again = start_shared_stages_compile()\n'
        'print(json.dumps({"started": helper is not None, "exit": code,'
        ' "again": again is not None}))\n'
    )
    assert _run(start, tmp_path / 'off', '0') == {'started': False, 'exit': None, 'again': False}
    cores = (os.cpu_count() or 1) >= 2  # on one core the helper would only compete
    assert _run(start, tmp_path / 'on', '1') == {
        'started': cores, 'exit': 0 if cores else None, 'again': False
    }
    # the stages are cached now: a new process starts no helper
    assert _run(start, tmp_path / 'on', '1') == {'started': False, 'exit': None, 'again': False}
