"""
``colcon build`` of the package in a scratch workspace, and its node run from the install space.

This is how a machine with ROS 2 from apt builds the package.  The build (colcon from PyPI,
``colcon-common-extensions`` in the ``test`` extra) takes ~3 s; the checks of the layout are file
tests; the node started from ``<install>/lib/ik_node/ik_node`` with only the install space on
``PYTHONPATH`` and ``AMENT_PREFIX_PATH`` takes ~5 s to answer.  About 10 s in all.

The installed node runs with ``NUMBA_DISABLE_JIT=1``: numba keys its kernel cache on the source
file's absolute path, so the install space's copy of ik_core would compile every kernel it
uses again (minutes); as plain Python the same kernels answer one target in milliseconds.  The
compiled kernels themselves are what the rest of the suite tests.
"""

import os
from pathlib import Path
import subprocess
import sys

from ik_core import load_urdf, solve
import numpy as np
import pytest

from .ros_helpers import Client, NodeProcess, REPO

pytestmark = pytest.mark.install

COLCON = Path(sys.executable).parent / 'colcon'
PROBE = (1.7018, 0.0164, 1.8294)
SITE = f'lib/python{sys.version_info.major}.{sys.version_info.minor}/site-packages'


@pytest.fixture(scope='module')
def install(tmp_path_factory):
    """
    Return the install space of a ``colcon build`` of this repository.

    Its prefix ``install/ik_node``.
    """
    assert COLCON.is_file(), f'{COLCON} is missing: pip install colcon-common-extensions'
    ws = tmp_path_factory.mktemp('colcon_ws')
    env = {k: v for k, v in os.environ.items() if k != 'PYTHONPATH'}
    # setup.py runs on this python
    env['PATH'] = f'{COLCON.parent}{os.pathsep}{env.get("PATH", "")}'
    r = subprocess.run(
        [
            str(COLCON),
            '--log-base',
            str(ws / 'log'),
            'build',
            '--paths',
            str(REPO),
            '--build-base',
            str(ws / 'build'),
            '--install-base',
            str(ws / 'install'),
        ],
        cwd=ws,
        env=env,
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert r.returncode == 0, r.stdout + r.stderr
    assert 'Summary: 1 package finished' in r.stdout, r.stdout
    return ws / 'install' / 'ik_node'


def _install_env(prefix):
    env = dict(os.environ)
    env['PYTHONPATH'] = str(prefix / SITE)
    env['AMENT_PREFIX_PATH'] = str(prefix)
    env['NUMBA_DISABLE_JIT'] = '1'
    return env


def test_the_install_space_holds_the_scripts_the_share_files_and_both_packages(install):
    for script in ('ik_node', 'ik_stream'):
        path = install / 'lib' / 'ik_node' / script
        assert path.is_file() and os.access(path, os.X_OK), path
    share = install / 'share' / 'ik_node'
    assert (share / 'package.xml').read_bytes() == (REPO / 'package.xml').read_bytes()
    for folder, pattern in (
        ('urdf', '*.urdf'),
        ('urdf/makers', '*.urdf'),
        ('urdf/makers/licenses', '*'),
        ('config', '*.yaml'),
        ('launch', '*.py'),
    ):
        want = sorted(p.name for p in (REPO / folder).glob(pattern))
        assert want and sorted(p.name for p in (share / folder).glob(pattern)) == want, folder
    assert (
        install / 'share' / 'ament_index' / 'resource_index' / 'packages' / 'ik_node'
    ).is_file()
    for package in ('ik_core', 'ik_node'):
        assert (install / SITE / package / '__init__.py').is_file(), package


def test_the_installed_node_imports_from_the_install_space_and_answers(install, ros_context):
    env = _install_env(install)
    code = (
        'import ik_core, ik_node.node as n; '
        'print(ik_core.__file__); print(n.__file__); print(n.default_urdf_path())'
    )
    # run from the install space: python -c puts the working directory first on sys.path
    r = subprocess.run(
        [sys.executable, '-c', code],
        env=env,
        cwd=install,
        capture_output=True,
        text=True,
        timeout=60,
    )
    assert r.returncode == 0, r.stderr
    for line in r.stdout.split():
        assert Path(line).is_relative_to(install), r.stdout  # not this checkout's files
    name = 'ik_colcon'
    proc = NodeProcess(name, command=(str(install / 'lib' / 'ik_node' / 'ik_node'),), env=env)
    client = Client(ros_context, name)
    try:
        assert client.wait_connected(PROBE, timeout=30.0), proc.stop()[2]
        branches, chosen = client.answer(client.send_point(PROBE))
        chain = load_urdf(REPO / 'urdf' / 'custom_3R_new.urdf')
        want = solve(chain, np.array(PROBE))
        assert len(branches) == want.count >= 1
        assert all(np.min(np.max(np.abs(want.q - b), axis=1)) < 1e-9 for b in branches)
        assert np.allclose(chain.fk(np.array(chosen))[:3, 3], PROBE, atol=1e-6)
    finally:
        client.destroy()
        code, secs, out = proc.stop()
    assert code == 0 and secs < 2.0, f'SIGINT: exit {code} after {secs:.2f} s\n{out}'
