"""
The stages every family shares, compiled on a second core while a family's first use compiles.

A family's first use on a machine compiles its entry point (:mod:`ik_core.pipeline`) in one
thread: numba types and compiles the family kernel, then finalize's FK check
(:func:`~ik_core.branches.finalize_check`) and :func:`~ik_core.branches.finalize_expand`, a few
seconds of the whole, which every family calls with the same argument types.  So when a process
is about to compile a family and those stages are not in the cache yet,
:func:`start_shared_stages_compile` starts one helper process that compiles them into the cache
(:func:`compile_shared_stages`), on another core; by the time the family's compile reaches them,
numba loads them from the cache instead of compiling them again (it looks in the cache when it
first needs a kernel).  A batch's expansion (``expand_rows``) is compiled too: a first batch
calls it after the family's entry point.  If the helper is slower, the process compiles them
itself, as without it: the helper only ever saves time.

It runs only on a machine with two cores or more and a writable shared cache (not a private
fallback directory, which the helper could not see); ``IK_CORE_COMPILE_HELPER=0`` turns it off
(the warmup's workers do, they compile everything anyway).  A helper still running when its
process exits is ended then.
"""

from __future__ import annotations

import atexit
import os
import subprocess
import sys
import threading

import numpy as np

from .branches import finalize_check, finalize_expand
from .flags import CHECK_POINT
from .numerics.jit import CACHE_DIR, cache_root, will_compile

# the environment variable that turns the helper off ('0')
HELPER_SWITCH = 'IK_CORE_COMPILE_HELPER'
_started = []


def _read_only(values):
    arr = np.array(values, dtype=np.float64)
    arr.setflags(write=False)
    return arr


def compile_shared_stages():
    """
    Compile (or load) the shared stages for the pipeline's argument types, in this process.

    The types are those of the pipeline's calls (:mod:`ik_core.pipeline`, ``_stage_into``): the
    chain's arrays as read-only views of the plan's array, the output as views of a writeable
    row.  One planar 2R chain's numbers, its home pose as the target: the values only make the
    calls valid.
    """
    n, rows = 2, 1
    axes = _read_only([[0.0, 0.0, 1.0], [0.0, 0.0, 1.0]])
    points = _read_only([[0.0, 0.0, 0.0], [0.4, 0.0, 0.0]])
    home = np.eye(4)
    home[0, 3] = 0.7
    home = _read_only(home)
    limits = _read_only([[-np.pi, np.pi]] * n)
    pose = np.zeros((4, 4))
    pose[:3, 3] = home[:3, 3]
    cand_q = np.zeros((rows, n))
    cand_flags = np.zeros(rows, dtype=np.int64)
    row = np.zeros((1, 1 + rows * (n + 2)))[0]  # a row of the pipeline's output
    q = row[1:1 + rows * n].reshape((rows, n))
    res = row[1 + rows * n:1 + rows * n + rows]
    flags = np.zeros(rows, dtype=np.int64)
    mode = 0
    kept = finalize_check(
        axes, points, home, limits, mode, pose, CHECK_POINT, cand_q, cand_flags, 1e-6, q, res,
        flags,
    )[0]
    finalize_expand(limits, mode, q, res, flags, kept, q, res, flags)
    from .pipeline import expand_rows  # the pipeline starts this helper: imported here, not above

    blob = _read_only(np.zeros(32))  # a plan's array: zero rows make no use of its numbers
    packed, res = np.zeros((0, 1)), np.zeros((0, 1))
    expand_rows(blob, packed, np.zeros((0, 0, n)), res, np.zeros((0, 1), dtype=np.int64), 0, 0)


def start_shared_stages_compile():
    """
    Start the helper process that compiles the shared stages, once per process, if it helps.

    It helps when they would compile here (not in the cache, no copy in this process), the
    machine has another core and the cache is the shared one (module doc).  Returns the helper
    (a :class:`subprocess.Popen`) or None.
    """
    if _started:
        return None
    _started.append(None)
    if (
        os.environ.get(HELPER_SWITCH, '1') == '0'
        or (os.cpu_count() or 1) < 2
        or not will_compile(finalize_check)
        or cache_root() != CACHE_DIR
    ):
        return None
    env = dict(os.environ)
    env[HELPER_SWITCH] = '0'
    try:
        helper = subprocess.Popen(
            [sys.executable, '-c',
             'from ik_core.shared_stages import compile_shared_stages; compile_shared_stages()'],
            env=env,
            stdin=subprocess.DEVNULL,
            stdout=subprocess.DEVNULL,
            stderr=subprocess.DEVNULL,
        )
    except OSError:  # no process can be started here: this process compiles them itself
        return None
    _started[0] = helper
    threading.Thread(target=helper.wait, name='ik_core compile helper', daemon=True).start()
    atexit.register(_end, helper)
    return helper


def _end(helper):
    if helper.poll() is None:
        helper.terminate()
        try:
            helper.wait(5)
        except subprocess.TimeoutExpired:
            helper.kill()
