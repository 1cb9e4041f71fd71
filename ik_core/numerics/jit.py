"""
The one place where ik_core's kernels are compiled: numba settings, the cache, threads.

Every kernel is decorated with :func:`kernel` (one target, scalar arithmetic),
:func:`parallel_kernel` (a ``prange`` loop over a batch of targets) or :func:`inline_kernel` (a
small accessor inlined into its callers).  The first two are ``numba.njit`` with ik_core's own
cache (:class:`KernelCache`): the machine code is written to the cache on first use and loaded
from it by later processes (``python -m ik_core warmup`` fills it ahead of use).

The cache
---------
numba keys a cached kernel on its own source file only: a kernel that calls a kernel of
another file keeps its stale machine code when that other file changes.  So the cache
lives in a directory named after a hash of numba's version and of the *content* of every source
file that compiled code can depend on (:data:`CACHE_DIR`): the files that define kernels and
every ik_core module they import, transitively (:func:`kernel_sources`).  An edit to one of those
starts a fresh cache; an edit to a module no kernel imports (the API, the session, the command
line, the plots) keeps it.  Neither the hash nor the layout inside the directory depends on
where the package lies (:class:`KernelCacheLocator`), so a virtual environment, a colcon install
space, a second clone and CI of the same sources share one cache.
The base directory is ``$NUMBA_CACHE_DIR`` when set, else ``$XDG_CACHE_HOME/ik_core``
(default ``~/.cache/ik_core``).  numba writes cache files atomically (a temporary file, then a
rename), so processes that start at once and compile the same kernel do not corrupt it.

A cache that cannot serve is never fatal (:class:`KernelCache`): a directory that is not
writable makes the process compile into a fresh private directory, a cache file that cannot be
read (truncated, corrupt) is compiled again and rewritten, and a write that fails (a full disk)
leaves the kernel compiled in memory; each is said once, in one line, on the ``ik_core``
logger.  An index written by another numba version is ignored by numba itself.

Debugging
---------
With ``NUMBA_DISABLE_JIT=1`` every kernel runs as ordinary Python (slowly), so a
debugger or ``print`` works inside it.

Threads
-------
A batch of targets is split into chunks that run at once on a pool of threads
(:func:`run_in_chunks`); other batch kernels use numba's thread pool.  :func:`set_threads` sets
how many threads both use (``IK_CORE_THREADS`` in the environment sets the default).
"""

from __future__ import annotations

from concurrent.futures import ThreadPoolExecutor
import hashlib
import logging
import os
from pathlib import Path
import re
import tempfile
import types

import numba
from numba.core.caching import _CacheLocator, CompileResultCacheImpl, FunctionCache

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
    """Hash numba's version and the content of :func:`kernel_sources` (not their location)."""
    h = hashlib.sha1(numba.__version__.encode())
    for path in kernel_sources():
        h.update(path.relative_to(_PACKAGE).as_posix().encode())
        h.update(path.read_bytes())
    return h.hexdigest()[:16]


def _cache_base() -> Path:
    given = os.environ.get('NUMBA_CACHE_DIR')
    if given:
        return Path(given)
    xdg = os.environ.get('XDG_CACHE_HOME') or os.path.join(os.path.expanduser('~'), '.cache')
    return Path(xdg) / 'ik_core'


CACHE_DIR = _cache_base() / ('kernels-' + _source_hash())

_log = logging.getLogger('ik_core')
_said = set()


def say_once(key, text):
    """Log ``text`` once per process (per ``key``) as a warning of the ``ik_core`` logger."""
    if key not in _said:
        _said.add(key)
        _log.warning('ik_core: %s', text)


_checked = set()


def will_compile(dispatcher):
    """
    Return True if ``dispatcher`` compiles on its next call in this process.

    It does when this process has neither compiled nor loaded it and the cache holds no entry of
    it; plain Python (``NUMBA_DISABLE_JIT=1``) never compiles.
    """
    if not isinstance(dispatcher, numba.core.dispatcher.Dispatcher) or dispatcher.signatures:
        return False
    try:
        return not dispatcher._cache._cache_file._load_index()
    except Exception:  # noqa: B902 (an unreadable index: it compiles, KernelCache says why)
        return True


# the attribute of the log record of a compile announcement: ``(what, usual seconds or None)``,
# so that a listener (the node's /diagnostics) knows the record without reading its text
COMPILING = 'ik_core_compiling'


def say_compiling(dispatcher, what, seconds=None):
    """
    Say once, on the ``ik_core`` logger, that ``dispatcher`` compiles on its next call.

    ``what`` names it for people (a family's words; each ``what`` is said once), ``seconds`` the
    usual time.  The record carries both as its :data:`COMPILING` attribute.  Later calls for
    the same dispatcher cost a set lookup.  The compile itself runs in the caller's thread,
    right after this returns: what said it knows it is over when that call returns.
    """
    if id(dispatcher) in _checked or what in _checked:
        return
    _checked.add(id(dispatcher))
    if not will_compile(dispatcher):
        return
    about = f', about {seconds:.0f} s' if seconds else ''
    _checked.add(what)  # one announcement for all of a family's kernels
    _log.warning(
        'ik_core: compiling the kernels of %s (first use on this machine%s)',
        what,
        about,
        extra={COMPILING: (what, seconds)},
    )


def _writable(path):
    """Return None if ``path`` is (or can be made) a directory this process can write, else why."""
    try:
        os.makedirs(path, exist_ok=True)
        tempfile.TemporaryFile(dir=path).close()
    except OSError as e:
        return f'{type(e).__name__}: {e.strerror or e}'
    return None


_root = []


def cache_root() -> Path:
    """
    Return the directory this process caches kernels in: :data:`CACHE_DIR` if writable.

    Else a fresh private directory (said once): a read-only or missing cache costs compile time,
    never a failure.
    """
    if not _root:
        why = _writable(CACHE_DIR)
        if why is None:
            _root.append(CACHE_DIR)
        else:
            fresh = Path(tempfile.mkdtemp(prefix='ik_core-kernels-'))
            say_once(
                'cache-dir',
                f'the kernel cache {CACHE_DIR} is not writable ({why}); compiling into {fresh} '
                'for this process',
            )
            _root.append(fresh)
    return _root[0]


class KernelCacheLocator(_CacheLocator):
    """
    Where an ik_core kernel's cache files live: ``cache_root() / <its module's package path>``.

    The path inside the cache is the module's place in the package (``solvers``, ``numerics``),
    not a hash of its absolute path as numba's own locators use, so every copy of the same sources
    finds the same files; numba's source stamp is the file's content hash.
    """

    def __init__(self, py_func, py_file):
        self._py_file = py_file
        self._lineno = py_func.__code__.co_firstlineno
        rel = Path(py_file).resolve().parent.relative_to(_PACKAGE)
        self._cache_path = os.path.join(cache_root(), *(rel.parts or ('ik_core',)))

    def ensure_cache_path(self):
        os.makedirs(self._cache_path, exist_ok=True)

    def get_cache_path(self):
        return self._cache_path

    def get_source_stamp(self):
        with open(self._py_file, 'rb') as f:
            return hashlib.sha256(f.read()).digest()

    def get_disambiguator(self):
        return str(self._lineno)

    @classmethod
    def from_function(cls, py_func, py_file):
        try:
            Path(py_file).resolve().relative_to(_PACKAGE)
        except ValueError:
            return None
        return cls(py_func, py_file)


class _KernelCacheImpl(CompileResultCacheImpl):
    _locator_classes = [KernelCacheLocator]


class KernelCache(FunctionCache):
    """
    numba's function cache with :class:`KernelCacheLocator`; a cache that fails is bypassed.

    A cache entry that cannot be read is compiled again (and rewritten), one that cannot be
    written stays compiled in memory; each kind of failure is said once.
    """

    _impl_class = _KernelCacheImpl

    def load_overload(self, sig, target_context):
        try:
            return super().load_overload(sig, target_context)
        except Exception as e:  # a truncated or corrupt file: any unpickling error
            say_once(
                'cache-read',
                f'a cached kernel in {self._cache_path} could not be read '
                f'({type(e).__name__}: {str(e)[:120]}); compiling it again',
            )
            try:
                self._cache_file.flush()  # a fresh index: the kernel's entry is written anew
            except OSError:
                pass
            return None

    def save_overload(self, sig, data):
        try:
            super().save_overload(sig, data)
        except Exception as e:  # a full disk, a directory made read-only meanwhile
            say_once(
                'cache-write',
                f'a compiled kernel could not be written to {self._cache_path} '
                f'({type(e).__name__}: {str(e)[:120]}); it stays compiled in this process only',
            )


def _cached(dispatcher):
    """
    Give a dispatcher compiled without numba's own cache the :class:`KernelCache`.

    With ``NUMBA_DISABLE_JIT=1`` numba returns the plain function, which is returned as it is.
    """
    if isinstance(dispatcher, numba.core.dispatcher.Dispatcher):
        dispatcher._cache = KernelCache(dispatcher.py_func)
    return dispatcher


_OPTIONS = {'nogil': True, 'error_model': 'numpy', 'boundscheck': False}


def kernel(fn):
    """Compile a function with ``numba.njit`` as a scalar kernel: cached, releasing the GIL."""
    return _cached(numba.njit(**_OPTIONS)(fn))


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
    return _cached(numba.njit(parallel=True, **_OPTIONS)(fn))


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
        self.serial = _cached(numba.njit(**_OPTIONS)(twin))
        self.parallel = _cached(numba.njit(parallel=True, **_OPTIONS)(fn))
        self.__doc__ = fn.__doc__
        self.__name__ = fn.__name__

    def __call__(self, rows, *args):
        return (self.serial if rows < PARALLEL_MIN_ROWS else self.parallel)(*args)


def batch_kernel(fn):
    """Compile the batch loop ``fn`` (a ``prange`` over rows) as a :class:`BatchKernel`."""
    return BatchKernel(fn)


_pool = []


def run_in_chunks(rows, fn, *args):
    """
    Call the kernel ``fn(*args, lo, hi)`` on chunks of ``range(rows)``, at once on the threads.

    As many chunks as :func:`threads` (at least :data:`PARALLEL_MIN_ROWS` rows each; fewer rows
    run on the calling thread).  ``fn`` releases the interpreter (every kernel is ``nogil``), so
    the chunks run in parallel; each writes only its rows of the arrays in ``args``.
    """
    count = min(threads(), rows // PARALLEL_MIN_ROWS)
    if count <= 1:
        fn(*args, 0, rows)
        return
    if not _pool or _pool[0]._max_workers < count:
        if _pool:
            _pool.pop().shutdown(wait=False)
        _pool.append(ThreadPoolExecutor(count, thread_name_prefix='ik_core'))
    bounds = [rows * k // count for k in range(count + 1)]
    jobs = [_pool[0].submit(fn, *args, lo, hi) for lo, hi in zip(bounds[1:-1], bounds[2:])]
    fn(*args, bounds[0], bounds[1])
    for job in jobs:
        job.result()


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
