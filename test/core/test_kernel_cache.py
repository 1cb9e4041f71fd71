"""
The kernel cache: one per source state wherever the sources lie, per family, never fatal.

Each test runs fresh processes on a cache directory of its own, and compiles one small kernel
(``geometry.angles._wrap_all``) where a whole family would take many seconds.
"""

import json
from pathlib import Path
import shutil
import subprocess
import sys

import pytest

from .kinematics_data import URDF_DIR

PACKAGE = Path(__file__).resolve().parents[2] / 'ik_core'

# compiles (or loads) one small kernel, then prints how: its cache hits and misses, the cache
# directory and every warning the ik_core logger gave
HEAD = """
import json, logging, sys
import numpy as np
records = []
logging.getLogger('ik_core').addHandler(logging.Handler())
logging.getLogger('ik_core').handlers[-1].emit = lambda r: records.append(r.getMessage())
"""
PROBE = """
from ik_core.geometry import angles
from ik_core.numerics import jit
flat = np.array([4.0, -4.0])
out = np.empty(2)
angles._wrap_all(flat, out)
stats = angles._wrap_all.stats
print(json.dumps({'hits': sum(stats.cache_hits.values()),
                  'misses': sum(stats.cache_misses.values()),
                  'root': str(jit.cache_root()), 'dir': str(jit.CACHE_DIR),
                  'warnings': records, 'out': out.tolist()}))
"""


def _probe(cwd, cache, extra=''):
    env = {'NUMBA_CACHE_DIR': str(cache), 'PATH': '/usr/bin:/bin'}
    r = subprocess.run(
        [sys.executable, '-c', HEAD + extra + PROBE],
        cwd=cwd,
        env=env,
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert r.returncode == 0, r.stderr
    return json.loads(r.stdout.splitlines()[-1])


def _copy_package(where):
    where.mkdir()
    shutil.copytree(PACKAGE, where / 'ik_core', ignore=shutil.ignore_patterns('__pycache__'))
    return where


def test_two_copies_of_the_same_sources_share_one_cache(tmp_path):
    cache = tmp_path / 'cache'
    first = _probe(_copy_package(tmp_path / 'a'), cache)
    second = _probe(_copy_package(tmp_path / 'b'), cache)
    assert first['misses'] == 1 and first['hits'] == 0
    assert second['hits'] == 1 and second['misses'] == 0
    assert first['dir'] == second['dir'] and first['warnings'] == second['warnings'] == []


def test_an_edited_source_has_a_cache_of_its_own(tmp_path):
    cache = tmp_path / 'cache'
    first = _probe(_copy_package(tmp_path / 'a'), cache)
    other = _copy_package(tmp_path / 'b')
    angles = other / 'ik_core' / 'geometry' / 'angles.py'
    angles.write_text(angles.read_text() + '\n# an edit\n')
    second = _probe(other, cache)
    assert first['dir'] != second['dir'] and second['misses'] == 1


def test_a_cache_directory_that_cannot_be_made_compiles_into_a_fresh_one(tmp_path):
    blocker = tmp_path / 'a_file'
    blocker.write_text('')
    r = _probe(_copy_package(tmp_path / 'a'), blocker / 'cache')
    assert r['out'] == pytest.approx([4.0 - 2 * 3.141592653589793, -4.0 + 2 * 3.141592653589793])
    assert r['root'] != r['dir'] and len(r['warnings']) == 1
    assert 'is not writable' in r['warnings'][0] and '\n' not in r['warnings'][0]


@pytest.mark.parametrize('damage', ['truncate data', 'truncate index', 'garbage data'])
def test_a_damaged_cache_file_is_compiled_again_and_said_once(tmp_path, damage):
    cache = tmp_path / 'cache'
    where = _copy_package(tmp_path / 'a')
    _probe(where, cache)
    suffix = '.nbi' if 'index' in damage else '.nbc'
    files = list(cache.rglob(f'*_wrap_all*{suffix}'))
    assert files
    for f in files:
        f.write_bytes(b'\x80\x04garbage' if 'garbage' in damage else f.read_bytes()[:20])
    r = _probe(where, cache)
    assert r['misses'] == 1 and r['out'][0] == pytest.approx(4.0 - 2 * 3.141592653589793)
    assert len(r['warnings']) == 1 and 'could not be read' in r['warnings'][0]
    again = _probe(where, cache)  # rewritten
    assert again['hits'] == 1 and again['warnings'] == []


def test_an_index_of_another_numba_version_is_ignored(tmp_path):
    import pickle

    cache = tmp_path / 'cache'
    where = _copy_package(tmp_path / 'a')
    _probe(where, cache)
    for f in cache.rglob('*_wrap_all*.nbi'):
        rest = f.read_bytes()[len(pickle.dumps(pickle.loads(f.read_bytes()), protocol=-1)):]
        f.write_bytes(pickle.dumps('0.1.0', protocol=-1) + rest)
    r = _probe(where, cache)
    assert r['misses'] == 1 and r['warnings'] == []


def test_a_cache_write_that_fails_keeps_the_kernel_in_memory_and_says_so(tmp_path):
    full = (
        'import errno\n'
        'from numba.core import caching\n'
        'def _full(self, name, data):\n'
        '    raise OSError(errno.ENOSPC, "No space left on device")\n'
        'caching.IndexDataCacheFile._save_data = _full\n'
    )
    r = _probe(_copy_package(tmp_path / 'a'), tmp_path / 'cache', full)
    assert r['out'][1] == pytest.approx(-4.0 + 2 * 3.141592653589793)
    assert len(r['warnings']) == 1 and 'could not be written' in r['warnings'][0]


def test_a_3r_solve_compiles_or_loads_no_6r_family():
    code = (
        'import json\n'
        'import ik_core\n'
        'from ik_core import pipeline\n'
        'from ik_core.solvers import general, registry\n'
        f'chain = ik_core.load_urdf({str(URDF_DIR / "custom_3R_new.urdf")!r})\n'
        'sol = ik_core.solve(chain, [1.7018, 0.0164, 1.8294])\n'
        'print(json.dumps({"branches": sol.count,'
        ' "pipelines": sorted(p.family for p in pipeline._PIPELINES.values()),'
        ' "entry": len(pipeline.family_pipeline(registry.PIEPER_3R).run.signatures),'
        ' "general": len(general.general_candidates.signatures)}))\n'
    )
    r = subprocess.run([sys.executable, '-c', code], capture_output=True, text=True, timeout=600)
    assert r.returncode == 0, r.stderr
    out = json.loads(r.stdout.splitlines()[-1])
    assert out == {'branches': 4, 'pipelines': ['pieper_3r'], 'entry': 1, 'general': 0}


def test_a_kernel_that_will_compile_is_announced_once_and_a_cached_one_is_not(tmp_path):
    announce = (
        'from ik_core.geometry import angles as _a\n'
        'from ik_core.numerics import jit as _j\n'
        "_j.say_compiling(_a._wrap_all, 'the test kernel', 3)\n"
        "_j.say_compiling(_a._wrap_all, 'the test kernel', 3)\n"
    )
    cache = tmp_path / 'cache'
    where = _copy_package(tmp_path / 'a')
    cold = _probe(where, cache, announce)
    warm = _probe(where, cache, announce)
    assert cold['warnings'] == [
        'ik_core: compiling the kernels of the test kernel (first use on this machine, about 3 s)'
    ]
    assert warm['warnings'] == [] and warm['hits'] == 1
