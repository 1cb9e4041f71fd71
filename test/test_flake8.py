"""ament_flake8 over the whole package, with ROS 2's default configuration: zero findings."""

from pathlib import Path

from ament_flake8.main import main_with_errors
import pytest

REPO = Path(__file__).resolve().parents[1]
# the package's Python, relative to the repository root (never .venv or a colcon build tree)
PATHS = ['ik_core', 'ik_node', 'test', 'bench', 'tools', 'launch', 'setup.py']


@pytest.mark.flake8
@pytest.mark.linter
def test_flake8(monkeypatch):
    monkeypatch.chdir(REPO)
    rc, errors = main_with_errors(argv=PATHS)
    assert rc == 0, f'Found {len(errors)} code style errors / warnings:\n' + '\n'.join(errors)
