"""
``python -m ik_core``: once as a user runs it (a subprocess).

The other cases through ``main`` here.
"""

import math
import re
import subprocess
import sys

import pytest

from .cli_in_process import run_in_process
from .kinematics_data import URDF_DIR


def run(*args, timeout=60):
    return subprocess.run(
        [sys.executable, '-m', 'ik_core', *args], capture_output=True, text=True, timeout=timeout
    )


@pytest.fixture
def run_here():
    return run_in_process


SEED_BRANCHES_DEG = [(-69, -62, 167), (-35, -10, -170), (-15, -7, -148), (178, -148, -61)]
SEED_POINT = ('--point', '1.7018', '0.0164', '1.8294')


def _branch_rows(stdout):
    rows = [line.split() for line in stdout.splitlines() if re.match(r'^\s+\d+\s+-?\d', line)]
    return [tuple(float(v) for v in row[1:4]) for row in rows], [float(row[4]) for row in rows]


def test_solve_prints_the_four_seed_branches_in_radians():
    r = run('solve', '--urdf', str(URDF_DIR / 'custom_3R_new.urdf'), *SEED_POINT)
    assert r.returncode == 0, r.stderr
    assert 'solver pieper' in r.stdout and '4 branches (radians' in r.stdout
    angles, residuals = _branch_rows(r.stdout)
    assert len(angles) == 4
    got = sorted(tuple(round(math.degrees(v)) for v in row) for row in angles)
    assert got == sorted(SEED_BRANCHES_DEG)
    assert all(res < 1e-9 for res in residuals)


def test_solve_prints_degrees_when_asked(run_here):
    r = run_here(
        'solve', '--urdf', str(URDF_DIR / 'custom_3R_new.urdf'), *SEED_POINT, '--degrees'
    )
    assert r.returncode == 0, r.stderr
    assert '4 branches (degrees' in r.stdout
    angles, _ = _branch_rows(r.stdout)
    assert sorted(tuple(round(v) for v in row) for row in angles) == sorted(SEED_BRANCHES_DEG)


IIWA_POSE = ('--pose', '0.5', '0.1', '0.6', '0', '3.1416', '0')


def test_a_seven_joint_arm_is_solved_with_a_held_joint(run_here):
    urdf = str(URDF_DIR / 'iiwa14.urdf')
    r = run_here('solve', '--urdf', urdf, *IIWA_POSE, '--hold', 'joint3=0.3')
    assert r.returncode == 0, r.stderr
    assert 'held joint3 = 0.30000 rad' in r.stdout
    rows = [line.split() for line in r.stdout.splitlines() if re.match(r'^\s+\d+\s+-?\d', line)]
    assert rows and all(len(row) >= 9 and float(row[3]) == 0.3 for row in rows)  # 7 angles
    assert all(float(row[8]) < 1e-6 for row in rows)
    # --degrees reads the pose's angles and the held value in degrees too
    pose_deg = (*IIWA_POSE[:4], '0', str(math.degrees(3.1416)), '0')
    deg = run_here(
        'solve', '--urdf', urdf, *pose_deg, '--hold', f'joint3={math.degrees(0.3)}', '--degrees'
    )
    assert deg.returncode == 0 and len(_branch_rows(deg.stdout)[0]) == len(rows), deg.stderr
    assert 'held joint3 = 17.189 deg' in deg.stdout


@pytest.mark.parametrize(
    'hold, words',
    [
        ((), 'hold one with --hold NAME=VALUE; joints that leave a solvable 6R:'),
        (('--hold', 'joint3=9'), "--hold joint3=9.00000: outside the joint's limits"),
        (('--hold', 'elbow=0'), "the chain has no joint 'elbow'"),
        (('--hold', 'joint3'), '--hold takes NAME=VALUE'),
        (('--hold', 'joint3=0', '--hold', 'joint3=1'), 'given twice'),
    ],
)
def test_hold_errors_are_worded_for_the_command_line(run_here, hold, words):
    r = run_here('solve', '--urdf', str(URDF_DIR / 'iiwa14.urdf'), *IIWA_POSE, *hold)
    assert r.returncode == 2 and r.stderr.count('\n') == 1 and words in r.stderr, r.stderr
    assert 'fixed_joints' not in r.stderr and r.stdout == ''


def test_plot_branches_of_a_seven_joint_arm_with_a_held_joint(run_here, tmp_path):
    out = tmp_path / 'b.png'
    r = run_here(
        'plot', 'branches', '--urdf', str(URDF_DIR / 'iiwa14.urdf'), *IIWA_POSE,
        '--hold', 'joint3=0.3', '--out', out,
    )
    assert r.returncode == 0 and out.stat().st_size > 10_000, r.stderr
    r = run_here('plot', 'branches', '--urdf', str(URDF_DIR / 'iiwa14.urdf'), *IIWA_POSE)
    assert r.returncode == 2 and '--hold NAME=VALUE' in r.stderr, r.stderr


def test_unreachable_exits_1_with_reason(run_here):
    r = run_here(
        'solve', '--urdf', str(URDF_DIR / 'custom_3R_new.urdf'), '--point', '30', '0', '0'
    )
    assert r.returncode == 1 and '0 branches: unreachable' in r.stdout


def test_unsupported_chain_and_bad_input_exit_2(run_here):
    r = run_here(
        'solve',
        '--urdf',
        str(URDF_DIR / 'custom_3R_new_0.urdf'),
        '--point',
        '1',
        '0',
        '1',
        '--solver',
        'pieper',
    )
    assert r.returncode == 2 and 'axes 1 and 2 intersect' in r.stderr
    r = run_here(
        'solve', '--urdf', str(URDF_DIR / 'custom_3R_new.urdf'), '--point', 'nan', '0', '1'
    )
    assert r.returncode == 2 and 'NaN' in r.stderr
    r = run_here('solve', '--urdf', '/no/such.urdf', '--point', '1', '0', '1')
    assert r.returncode == 2 and 'does not exist' in r.stderr


def test_pose_target_on_a_6r_arm(run_here):
    r = run_here(
        'solve',
        '--urdf',
        str(URDF_DIR / 'puma560.urdf'),
        '--pose',
        '0.4',
        '0.2',
        '0.1',
        '0',
        '1.57',
        '0',
    )
    assert r.returncode == 0, r.stderr
    assert 'solver paden_kahan' in r.stdout and '8 branches' in r.stdout


def test_warmup_compiles_every_family_and_reports_each():
    # a cold cache compiles every kernel (minutes on a loaded 2-core machine)
    r = run('warmup', timeout=900)
    assert r.returncode == 0, r.stderr
    lines = r.stdout.splitlines()
    from ik_core.warmup import families, SHARED

    names = [*families(), SHARED]
    for family in ('pieper_3r', 'pk_3r_intersecting_12', 'dq_spherical_wrist', 'general_6r'):
        assert family in names
    for family in names:
        assert sum(family in line.split() for line in lines) == 1, (family, r.stdout)
    assert 'kernels compiled or loaded in' in lines[-1]


def test_warmup_of_an_unknown_family_exits_2_naming_the_families():
    r = run('warmup', '--family', 'pieper_9r', timeout=120)
    assert r.returncode == 2 and "unknown family 'pieper_9r'" in r.stderr, r.stderr
    assert 'pieper_3r' in r.stderr and r.stderr.count('\n') == 1


def test_warmup_prunes_only_stale_caches_of_other_source_states(tmp_path, monkeypatch):
    import os
    import time

    from ik_core import warmup

    current = tmp_path / 'kernels-current'
    fresh, stale = tmp_path / 'kernels-fresh', tmp_path / 'kernels-stale'
    for d in (current, fresh, stale):
        d.mkdir()
        (d / 'k.nbi').write_text('x')
    old = time.time() - 30 * 86400
    for path in (stale / 'k.nbi', stale, current / 'k.nbi', current):
        os.utime(path, (old, old))
    monkeypatch.setattr(warmup, 'CACHE_DIR', current)
    assert warmup.prune_stale_caches() == [stale]
    assert current.exists() and fresh.exists() and not stale.exists()


def test_user_errors_exit_2_with_one_line_and_no_traceback(tmp_path, run_here):
    urdf = str(URDF_DIR / 'custom_3R_new.urdf')
    cases = [
        (('--urdf', urdf, '--point', '1', '0', '1', '--tolerance', 'nan'), 'position_tolerance'),
        (('--urdf', urdf, '--point', '1', '0', '1', '--tolerance', '-1'), 'position_tolerance'),
        (('--urdf', urdf, '--point', '1', '0', '1', '--tolerance', '0'), 'position_tolerance'),
        (('--urdf', str(tmp_path), '--point', '1', '0', '1'), 'is a directory'),
        (('--urdf', urdf, '--point', '1', '0'), 'expected 3 arguments'),
        (('--urdf', urdf, '--point', '1', '0', 'x'), "invalid float value: 'x'"),
        (('--point', '1', '0', '1'), 'the following arguments are required: --urdf'),
        (('--urdf', urdf, '--point', '1', '0', '1', '--solver', 'newton'), 'invalid choice'),
    ]
    for args, words in cases:
        r = run_here('solve', *args)
        assert r.returncode == 2, (args, r.stdout, r.stderr)
        assert r.stderr.count('\n') == 1 and words in r.stderr, (args, r.stderr)
        assert 'Traceback' not in r.stderr and r.stdout == '', (args, r.stdout)


def test_the_parameter_file_holds_the_defaults_of_ik_core():
    """
    config/ik_node.yaml repeats the tolerances (a YAML file cannot import them).

    They must be ik_core's.
    """
    from ik_core import DEFAULT_POSITION_TOLERANCE
    from ik_core.solvers import DEFAULT_STRUCTURE_TOLERANCE
    import yaml

    params = yaml.safe_load((URDF_DIR.parent / 'config' / 'ik_node.yaml').read_text())['ik_node'][
        'ros__parameters'
    ]
    assert params['position_tolerance'] == DEFAULT_POSITION_TOLERANCE
    assert params['structure_tolerance'] == DEFAULT_STRUCTURE_TOLERANCE
