"""The repository's ``tools/`` scripts, imported by path (they import their shared writer)."""

import importlib.util
from pathlib import Path
import sys

TOOLS = Path(__file__).resolve().parents[2] / 'tools'


def load_tool(name):
    """Return the module ``tools/<name>.py``."""
    if str(TOOLS) not in sys.path:
        sys.path.insert(0, str(TOOLS))  # as when the script runs: its directory comes first
    spec = importlib.util.spec_from_file_location(name, TOOLS / f'{name}.py')
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module
