"""
Static checks: ik_core never imports ROS, and ruff check is clean.

Ruff (ruff.toml: pyflakes, pycodestyle at 99 columns, quotes, import order, comprehensions and
pep257 docstrings, configured as ament_flake8 and ament_pep257 are) runs in a second, where
test_flake8.py and test_pep257.py take about 25 s: the quick check while editing.
"""

import ast
from pathlib import Path
import shutil
import subprocess
import sys

import pytest

REPO = Path(__file__).resolve().parents[1]
ROS_MODULES = (
    'rclpy',
    'geometry_msgs',
    'sensor_msgs',
    'trajectory_msgs',
    'nav_msgs',
    'std_msgs',
    'diagnostic_msgs',
    'visualization_msgs',
    'builtin_interfaces',
)


def test_ik_core_never_imports_ros():
    offenders = []
    for path in (REPO / 'ik_core').rglob('*.py'):
        for node in ast.walk(ast.parse(path.read_text(), filename=str(path))):
            names = []
            if isinstance(node, ast.Import):
                names = [a.name for a in node.names]
            elif isinstance(node, ast.ImportFrom) and node.module:
                names = [node.module]
            offenders += [
                f'{path.relative_to(REPO)}: {n}' for n in names if n.split('.')[0] in ROS_MODULES
            ]
    assert not offenders, offenders


def test_ruff_clean():
    ruff = shutil.which('ruff') or str(Path(sys.executable).parent / 'ruff')
    if not Path(ruff).exists():
        pytest.skip('ruff is not installed (it is in the test extra)')
    r = subprocess.run(
        [ruff, 'check', 'ik_core', 'ik_node', 'test', 'bench', 'tools', 'launch', 'setup.py'],
        cwd=REPO,
        capture_output=True,
        text=True,
    )
    assert r.returncode == 0, r.stdout + r.stderr
