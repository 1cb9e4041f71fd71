"""The kernel cache's key: the files compiled code can depend on, and only those."""

from pathlib import Path
import shutil

from ik_core.numerics import jit

PACKAGE = Path(jit.__file__).resolve().parents[1]


def _relative(paths):
    return {str(p.relative_to(PACKAGE)) for p in paths}


def test_every_module_that_defines_kernels_is_in_the_key():
    keyed = _relative(jit.kernel_sources())
    for path in PACKAGE.rglob('*.py'):
        text = path.read_text(encoding='utf-8')
        decorators = ('kernel', 'batch_kernel', 'parallel_kernel', 'inline_kernel')
        if any(f'@{d}' in text for d in decorators):
            assert str(path.relative_to(PACKAGE)) in keyed


def test_modules_kernels_import_are_in_the_key():
    keyed = _relative(jit.kernel_sources())
    # flags.py defines no kernel, but kernels compile its constants in; jit.py holds the options
    assert {'flags.py', 'numerics/jit.py', 'solvers/registry.py', 'pipeline.py'} <= keyed


def test_modules_no_kernel_imports_are_not_in_the_key():
    keyed = _relative(jit.kernel_sources())
    assert not keyed & {'api.py', 'session.py', 'cli.py', 'warmup.py', 'plot/commands.py'}


def test_a_parenthesised_import_list_over_several_lines_is_followed(tmp_path):
    package = tmp_path / 'pkg'
    package.mkdir()
    (package / 'consts.py').write_text('A = 1\n')
    (package / 'other.py').write_text('B = 2\n')
    kernels = package / 'kernels.py'
    text = 'from . import (\n    consts,\n    other as o,\n)\n'
    kernels.write_text(text)
    old = jit._PACKAGE
    try:
        jit._PACKAGE = tmp_path
        found = jit._imported_files(kernels, text)
    finally:
        jit._PACKAGE = old
    assert found == {package / 'consts.py', package / 'other.py'}


def test_two_checkouts_of_the_same_sources_have_one_key(tmp_path, monkeypatch):
    copy = tmp_path / 'ik_core'
    shutil.copytree(PACKAGE, copy, ignore=shutil.ignore_patterns('__pycache__'))
    here = jit._source_hash()
    monkeypatch.setattr(jit, '_PACKAGE', copy)
    assert jit._source_hash() == here
