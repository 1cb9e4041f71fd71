"""
Run ``ik_node``'s ``main`` once per argument list in one process; print each exit and its log.

Usage: ``python -m test.node.startup_driver ARGS_JSON`` where ``ARGS_JSON`` is a JSON list of
argument lists (what follows ``ik_node`` on a command line).  Start-up refusals are many and each
subprocess pays ~2.5 s of imports; here they pay them once.  Between cases the driver writes
``=== case I`` and ``=== exit CODE`` lines with ``os.write`` on file descriptor 2, where rcutils'
logging writes too, so the markers and the log keep their order.
"""

import json
import os
import sys

from ik_node.node import main


def run(cases):
    """Call ``main`` for each argument list; the exit codes, in order."""
    codes = []
    for i, args in enumerate(cases):
        os.write(2, f'=== case {i}\n'.encode())
        try:
            code = main(['ik_node', *args])
        except SystemExit as e:
            code = e.code
        codes.append(code)
        os.write(2, f'=== exit {code}\n'.encode())
    return codes


if __name__ == '__main__':
    run(json.loads(sys.argv[1]))
