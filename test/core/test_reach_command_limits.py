"""
``python -m ik_core reach`` refuses grids and sample counts it cannot hold, and reports writes.

The command runs in this process (:mod:`test.core.cli_in_process`); every refusal here comes
before any solve, and the maps written are a few voxels of the 3R arm.
"""

import os

from ik_core.reach import check_samples, MAX_SAMPLES, voxel_grid
import pytest

from .cli_in_process import run_in_process

BOX = ['0', '0', '0', '1', '1', '1']


def _reach(urdf_dir, *args):
    return run_in_process('reach', '--urdf', urdf_dir / 'custom_3R_new.urdf', *args)


def _one_line(result):
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1, result.stderr
    return lines[0]


@pytest.mark.parametrize('step', [1e-15, 1e-10, 1e-7])  # 1e45 voxels (int64: 9.2e18), ...
def test_a_tiny_step_is_refused_before_its_voxel_count_overflows(step):
    with pytest.raises(ValueError, match='more than the limit of 1000000 '):
        voxel_grid((0, 0, 0, 1, 1, 1), step)
    with pytest.raises(ValueError, match='more than the limit'):
        voxel_grid((0, 0, 0, 1, 1, 1), step, max_voxels=2**62)


@pytest.mark.parametrize('step', [1e-300, 5e-324, 1e-16])
def test_a_step_below_the_resolution_of_a_metre_box_is_refused_with_a_reason(step):
    with pytest.raises(ValueError, match='below the resolution'):
        voxel_grid((0, 0, 0, 1, 1, 1), step)


def test_a_step_below_the_resolution_of_the_box_is_refused():
    with pytest.raises(ValueError, match='resolution'):
        voxel_grid((1e6, 0, 0, 1e6 + 1e-9, 1e-9, 1e-9), 1e-12, max_voxels=10**15)


def test_cli_tiny_step_exits_2_with_one_line_and_writes_nothing(urdf_dir, tmp_path):
    out = tmp_path / 'm.npz'
    r = _reach(urdf_dir, '--box', *BOX, '--step', '1e-300', '--workers', '0', '--out', out)
    line = _one_line(r)
    assert r.returncode == 2 and 'below the resolution' in line and 'nan' not in line
    assert not out.exists() and r.stdout == ''


def test_orientations_times_voxels_are_capped(urdf_dir):
    from ik_core import load_urdf

    ur5e = load_urdf(str(urdf_dir / 'ur5e.urdf'))
    assert check_samples(ur5e, 1000, 16) == 16000
    with pytest.raises(ValueError, match='1000 voxels x 100000000 orientations'):
        check_samples(ur5e, 1000, 100_000_000)
    with pytest.raises(ValueError, match=f'more than the limit of {MAX_SAMPLES}'):
        check_samples(ur5e, 100_000, 101)
    with pytest.raises(ValueError, match='one chunk of 8192'):
        check_samples(ur5e, 1, 8193, chunk_samples=8192)
    # a point arm has one sample per voxel
    assert check_samples(load_urdf(str(urdf_dir / 'custom_3R_new.urdf')), 1000, None) == 1000


def test_cli_huge_orientation_count_is_refused_at_once(urdf_dir, tmp_path):
    out = tmp_path / 'm.npz'
    r = run_in_process(
        'reach', '--urdf', urdf_dir / 'ur5e.urdf', '--box', *BOX, '--step', '0.5',
        '--orientations', '100000000', '--workers', '0', '--out', out,
    )
    assert r.returncode == 2 and '--max-samples' in _one_line(r) and not out.exists()
    r = run_in_process(
        'reach', '--urdf', urdf_dir / 'ur5e.urdf', '--box', *BOX, '--step', '0.5',
        '--orientations', '16', '--max-samples', '100', '--workers', '0', '--out', out,
    )
    assert r.returncode == 2 and '8 voxels x 16 orientations = 128 samples' in _one_line(r)


def test_the_help_states_the_sample_limit(capsys):
    r = run_in_process('reach', '--help')
    assert r.returncode == 0 and '--max-samples' in r.stdout
    assert 'voxels x orientations' in r.stdout


def test_the_name_written_is_the_name_printed(urdf_dir, tmp_path):
    stem = tmp_path / 'map'
    r = _reach(urdf_dir, '--box', *BOX, '--step', '0.5', '--workers', '0', '--out', stem)
    assert r.returncode == 0, r.stderr
    assert (tmp_path / 'map.npz').exists() and not stem.exists()
    assert r.stdout.startswith(f'wrote {stem}.npz: 8 voxels')


@pytest.mark.parametrize(
    'where, words',
    [
        ('missing/m.npz', 'No such file or directory'),
        ('.', 'it is a directory'),
    ],
)
def test_an_output_that_cannot_be_created_is_refused_before_any_work(
    urdf_dir, tmp_path, where, words
):
    out = tmp_path / where
    r = _reach(urdf_dir, '--box', *BOX, '--step', '0.5', '--workers', '0', '--out', out)
    line = _one_line(r)
    assert r.returncode == 2 and 'cannot write the map' in line and words in line, line
    assert r.stdout == ''


def test_a_read_only_place_is_refused(urdf_dir, tmp_path):
    ro = tmp_path / 'ro'
    ro.mkdir()
    ro.chmod(0o555)
    try:
        if os.access(ro, os.W_OK):  # root writes anyway: take a place nobody may create in
            out = '/proc/ik_core_map.npz'
        else:
            out = ro / 'm.npz'
        r = _reach(urdf_dir, '--box', *BOX, '--step', '0.5', '--workers', '0', '--out', out)
    finally:
        ro.chmod(0o755)
    assert r.returncode == 2 and 'cannot write the map' in _one_line(r) and r.stdout == ''


@pytest.mark.skipif(not os.access('/dev/full', os.W_OK), reason='no writable /dev/full')
def test_a_full_disk_is_a_write_error_not_success(urdf_dir):
    r = _reach(urdf_dir, '--box', *BOX, '--step', '0.5', '--workers', '0', '--out', '/dev/full')
    line = _one_line(r)
    assert r.returncode == 1 and line.startswith('error: cannot write the map to /dev/full: ')
    assert 'No space left' in line and 'wrote' not in r.stdout


def test_reach_reads_and_prints_degrees_when_asked(urdf_dir, tmp_path):
    import math

    from ik_core.reach import ReachMap

    out = tmp_path / 'm.npz'
    r = run_in_process(
        'reach', '--urdf', urdf_dir / 'iiwa14.urdf',
        '--box', '0.3', '0', '0.3', '0.6', '0.3', '0.6', '--step', '0.3',
        '--rpy', '0', '180', '0', '--hold', 'joint3=30', '--degrees',
        '--workers', '0', '--out', out,
    )
    assert r.returncode == 0, r.stderr
    assert 'held joint3 = 30.000 deg' in r.stdout
    m = ReachMap.load(out)
    assert math.isclose(m.fixed_joints['joint3'], math.radians(30.0))
    assert abs(m.rotations[0][2, 2] + 1.0) < 1e-12  # 180 deg about y: the tool points down
