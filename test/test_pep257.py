"""ament_pep257 over the whole package, with ROS 2's default configuration: zero findings."""

from pathlib import Path

from ament_pep257.main import main
import pytest

REPO = Path(__file__).resolve().parents[1]
# the package's Python, relative to the repository root (never .venv or a colcon build tree)
PATHS = ['ik_core', 'ik_node', 'test', 'bench', 'tools', 'launch', 'setup.py']


@pytest.mark.linter
@pytest.mark.pep257
def test_pep257(monkeypatch):
    monkeypatch.chdir(REPO)
    rc = main(argv=PATHS)
    assert rc == 0, 'Found code style errors / warnings'
