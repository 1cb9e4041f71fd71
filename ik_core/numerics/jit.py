"""
The one place where ik_core's kernels are compiled: numba settings, the cache, threads.

Every kernel is decorated with :func:`kernel` (one target, scalar arithmetic),
:func:`parallel_kernel` (a ``prange`` loop over a batch of targets) or :func:`inline_kernel` (a
small accessor inlined into its callers).  The first two are
``numba.njit(cache=True)``: the machine code is written to a cache on first use and
loaded from it by later processes (``python -m ik_core warmup`` fills it at install).

The cache
---------
numba keys a cached kernel on its own source file only: a kernel that calls a kernel of
another file keeps its stale machine code when that other file changes.  So the cache
lives in a directory named after a hash of numba's version and of every source file that
compiled code can depend on (:data:`CACHE_DIR`): the files that define kernels and every
ik_core module they import, transitively (:func:`kernel_sources`).  An edit to one of those
starts a fresh cache; an edit to a module no kernel imports (the API, the session, the
command line, the plots) keeps it.  The package's own directory is part of the hash: numba
marks each cached kernel with its source file's time stamp, so two checkouts of the same
sources sharing one cache would each find the other's kernels stale and compile them again.
The base directory is ``$NUMBA_CACHE_DIR`` when set (a read-only install, for example a colcon
install space, sets it to a writable place), else ``$XDG_CACHE_HOME/ik_core`` (default
``~/.cache/ik_core``).  numba writes cache files atomically (a temporary file, then a rename), so
processes that start at once and compile the same kernel do not corrupt it.

Debugging
---------
With ``NUMBA_DISABLE_JIT=1`` every kernel runs as ordinary Python (slowly), so a
debugger or ``print`` works inside it.

Threads
-------
Batch kernels use numba's thread pool; :func:`set_threads` sets how many of its
threads they use (``IK_CORE_THREADS`` in the environment sets the default).
"""

from __future__ import annotations

import hashlib
import os
from pathlib import Path
import re
import types

import numba

_PACKAGE = Path(__file__).resolve().parents[1]


# a module defines compiled code when it decorates or wraps a function with one of this module's
# compilers, or uses numba itself
_DEFINES_KERNELS = re.compile(
    r'^[ \t]*@(kernel|parallel_kernel|batch_kernel|inline_kernel)\b'
    r'|[=(][ \t]*(kernel|parallel_kernel|batch_kernel|inline_kernel)\('
    r'|^[ \t]*(import numba|from numba)',
    re.M,
)
# ``from .a.b import c, d`` (parenthesised lists may span lines); ik_core imports its own modules
# relatively
_FROM_IMPORT = re.compile(
    r'^[ \t]*from[ \t]+(\.+)([\w.]*)[ \t]+import[ \t]+(\([^)]*\)|[^\n]*)', re.M
)


def _module_file(parts):
    """
    Return the file of the ik_core module or package whose dotted path is ``parts``.

    The path is below ik_core.
    """
    path = _PACKAGE.joinpath(*parts)
    for candidate in (path / '__init__.py', path.with_suffix('.py')):
        if candidate.is_file():
            return candidate
    return None


def _imported_files(path, text):
    """
    Return the ik_core files that ``path`` imports from.

    ``from .x import y``: x, and y if a module.
    """
    rel = path.relative_to(_PACKAGE).with_suffix('').parts
    package = list(rel[:-1])
    found = set()
    for dots, module, names in _FROM_IMPORT.findall(text):
        up = len(dots) - 1
        if up > len(package):
            continue
        base = package[: len(package) - up] + [m for m in module.split('.') if m]
        for name in [None] + [n.split(' as ')[0].strip() for n in names.strip('()').split(',')]:
            if name == '':
                continue
            target = _module_file(base + ([name] if name else []))
            if target is not None:
                found.add(target)
    return found


def kernel_sources():
    """
    Return the ik_core source files compiled code can depend on, sorted.

    These are the files that define kernels and, transitively, every ik_core module
    they import: a kernel compiles in the functions it calls and the constants it reads
    from those.
    """
    texts = {path: path.read_text(encoding='utf-8') for path in _PACKAGE.rglob('*.py')}
    todo = [path for path, text in texts.items() if _DEFINES_KERNELS.search(text)]
    seen = set(todo)
    while todo:
        path = todo.pop()
        for other in _imported_files(path, texts[path]):
            if other not in seen and other in texts:
                seen.add(other)
                todo.append(other)
    return sorted(seen)


def _source_hash() -> str:
    h = hashlib.sha1(numba.__version__.encode())
    h.update(str(_PACKAGE).encode())
    for path in kernel_sources():
        h.update(str(path.relative_to(_PACKAGE)).encode())
        h.update(path.read_bytes())
    return h.hexdigest()[:16]


def _cache_base() -> Path:
    given = os.environ.get('NUMBA_CACHE_DIR')
    if given:
        return Path(given)
    xdg = os.environ.get('XDG_CACHE_HOME') or os.path.join(os.path.expanduser('~'), '.cache')
    return Path(xdg) / 'ik_core'


CACHE_DIR = _cache_base() / ('kernels-' + _source_hash())
# numba reads its cache directory when a cached function is first compiled or loaded, so setting it
# here, before any kernel module is imported, places every ik_core kernel (and only numba's default
# if the user set none) in CACHE_DIR
numba.config.CACHE_DIR = str(CACHE_DIR)

_OPTIONS = {'cache': True, 'nogil': True, 'error_model': 'numpy', 'boundscheck': False}


def kernel(fn):
    """Compile a function with ``numba.njit`` as a scalar kernel: cached, releasing the GIL."""
    return numba.njit(**_OPTIONS)(fn)


def inline_kernel(fn):
    """
    Compile a small helper that numba inlines into every kernel that calls it.

    For accessors such as "the 3-vector at offset i of a constants array": a kernel is compiled
    once per argument type, and numba types a constant int argument as that very number, so a
    helper called with twelve different constant offsets would be compiled (and cached) twelve
    times.  Inlined at numba's IR level, it is compiled as part of its callers, with its
    constants folded in.  It has no cache entry of its own.
    """
    return numba.njit(inline='always', nogil=True, error_model='numpy', boundscheck=False)(fn)


def parallel_kernel(fn):
    """Compile ``fn`` as a batch kernel whose ``prange`` loops run on numba's threads."""
    return numba.njit(parallel=True, **_OPTIONS)(fn)


prange = numba.prange

# below this many rows a batch kernel runs on the calling thread: waking numba's pool costs
# ~10 µs on a quiet machine and milliseconds on a loaded one, far more than a few targets' work
PARALLEL_MIN_ROWS = 32


class BatchKernel:
    """
    One batch loop compiled twice: serially (``prange`` as ``range``) and on numba's threads.

    Calling it with the row count first picks the serial one below :data:`PARALLEL_MIN_ROWS`.
    """

    def __init__(self, fn):
        # numba names a cache entry by the function's name and line, not by parallel=: compiled
        # from one function object the two copies would share an entry, and the serial one load the
        # threaded code; the serial copy is therefore compiled from a renamed twin of the function
        code = fn.__code__.replace(
            co_name=fn.__name__ + '_serial', co_qualname=fn.__qualname__ + '_serial'
        )
        twin = types.FunctionType(
            code, fn.__globals__, code.co_name, fn.__defaults__, fn.__closure__
        )
        twin.__module__ = fn.__module__
        self.serial = numba.njit(**_OPTIONS)(twin)
        self.parallel = numba.njit(parallel=True, **_OPTIONS)(fn)
        self.__doc__ = fn.__doc__
        self.__name__ = fn.__name__

    def __call__(self, rows, *args):
        return (self.serial if rows < PARALLEL_MIN_ROWS else self.parallel)(*args)


def batch_kernel(fn):
    """Compile the batch loop ``fn`` (a ``prange`` over rows) as a :class:`BatchKernel`."""
    return BatchKernel(fn)


def set_threads(count: int) -> None:
    """Use ``count`` threads (1 .. numba's pool size) in the batch kernels of this thread."""
    limit = numba.config.NUMBA_NUM_THREADS
    if not 1 <= int(count) <= limit:
        raise ValueError(f"threads must be between 1 and {limit} (numba's pool size), got {count}")
    numba.set_num_threads(int(count))


def threads() -> int:
    """How many threads the batch kernels use."""
    return numba.get_num_threads()


if os.environ.get('IK_CORE_THREADS'):
    set_threads(int(os.environ['IK_CORE_THREADS']))
