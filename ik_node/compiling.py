"""
A kernel compile, reported on ``/diagnostics`` while it runs.

ik_core compiles a family's kernels on their first use on a machine (a fresh install, a new
version): tens of seconds in which the node's one executor thread is inside the compile and
publishes nothing.  ik_core says so first, in a log record that carries
:data:`ik_core.numerics.jit.COMPILING` (what compiles, its usual seconds).
:class:`CompileReport` takes that record and, from a thread of its own, publishes a WARN status
once a second ("compiling the kernels of …, N s so far") until the node says the call that
compiles has returned (:meth:`CompileReport.done`: at the end of start-up and of every
callback).  Then the node publishes its usual status, and one log line says how long it took.
"""

from __future__ import annotations

import threading
import time

# seconds between two /diagnostics messages while a compile runs
COMPILE_REPORT_PERIOD_S = 1.0


class CompileReport:
    """
    The compile in progress, if any, and the thread that reports it.

    ``publish(level, message, values)`` publishes one status on ``/diagnostics`` (any thread);
    ``log(text)`` logs one line.  Thread-safe: :meth:`started` runs in the thread that compiles
    (the log record's), the reports in their own.
    """

    def __init__(self, publish, log):
        self._publish = publish
        self._log = log
        self._lock = threading.Lock()
        self._what = []  # what compiles, in the order it was said, while a compile runs
        self._expected = 0.0  # the usual seconds of all of them (0: unknown)
        self._since = None  # monotonic start of the first, None when nothing compiles
        self._stop = threading.Event()
        self._thread = None

    @property
    def active(self) -> bool:
        """Whether a compile runs: from its announcement until :meth:`done`."""
        return self._since is not None

    def started(self, what, seconds):
        """Note that a compile of ``what`` starts now (``seconds``: its usual time, or None)."""
        with self._lock:
            self._what.append(str(what))
            self._expected += float(seconds or 0.0)
            if self._since is not None:
                return
            self._since = time.monotonic()
            self._stop.clear()
            self._thread = threading.Thread(
                target=self._run, name='ik_node compile report', daemon=True
            )
            self._thread.start()

    def status(self):
        """Return the ``(level, message, values)`` of the compile in progress (WARN)."""
        with self._lock:
            what, expected, since = list(self._what), self._expected, self._since
        took = 0.0 if since is None else time.monotonic() - since
        about = f', usually about {expected:.0f} s' if expected else ''
        message = (
            f'compiling the kernels of {", ".join(what)} (first use on this machine{about}): '
            f'{took:.0f} s so far; targets wait until it is done'
        )
        values = {'compiling': '; '.join(what), 'compiling_for_s': f'{took:.1f}'}
        if expected:
            values['compile_usual_s'] = f'{expected:.0f}'
        return 1, message, values

    def _run(self):
        while True:
            level, message, values = self.status()
            self._publish(level, message, values)
            if self._stop.wait(COMPILE_REPORT_PERIOD_S):
                return

    def done(self) -> bool:
        """
        End the compile in progress, if any: the call that compiled has returned.

        Returns True if one was in progress (then its time has been logged, and the caller
        publishes its usual status).  Costs an attribute read when nothing compiles.
        """
        if self._since is None:
            return False
        with self._lock:
            since, what, thread = self._since, self._what, self._thread
            self._since, self._what, self._expected, self._thread = None, [], 0.0, None
            self._stop.set()
        if since is None:
            return False
        if thread is not None and thread is not threading.current_thread():
            thread.join(COMPILE_REPORT_PERIOD_S)
        self._log(f'kernels of {", ".join(what)} compiled in {time.monotonic() - since:.1f} s')
        return True
