"""
``python -m ik_core ARGS`` run through ``ik_core.cli.main`` in the test process.

A subprocess pays ~2–3 s of imports per call; the command-line tests keep one real
subprocess each for the exit code a shell sees and run their other cases here.
"""

import contextlib
import io
from types import SimpleNamespace

from ik_core import cli


def run_in_process(*args):
    """``main(args)`` with stdout and stderr captured: ``returncode``, ``stdout``, ``stderr``."""
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        try:
            code = cli.main([str(a) for a in args])
        except SystemExit as e:
            code = e.code
    return SimpleNamespace(returncode=code, stdout=out.getvalue(), stderr=err.getvalue())
