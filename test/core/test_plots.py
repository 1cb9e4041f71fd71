"""
The pictures (ik_core.plot).

What each figure draws, and the PNG files the command line writes.
"""

import subprocess
import sys

from ik_core import load_urdf, solve
from ik_core.experiments.dq_paper import run_path
from ik_core.geometry import homogeneous
from ik_core.presets import preset
import numpy as np
import pytest

from .cli_in_process import run_in_process
from .kinematics_data import URDF_DIR

pytest.importorskip('matplotlib')
SEED = np.array([1.7018, 0.0164, 1.8294])


def run_subprocess(*args):
    return subprocess.run(
        [sys.executable, '-m', 'ik_core', *args], capture_output=True, text=True, timeout=120
    )


run = run_in_process  # every case but the first: see cli_in_process


def png_size(path):
    from PIL import Image

    with Image.open(path) as im:
        return im.format, im.size


def test_importing_ik_core_and_its_plot_package_does_not_import_matplotlib():
    code = (
        'import sys, ik_core, ik_core.plot, ik_core.plot.colors, ik_core.model; assert '
        "'matplotlib' not in sys.modules, 'imported'"
    )
    r = subprocess.run([sys.executable, '-c', code], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr


def _lines_xyz(ax):
    return [np.array(line.get_data_3d()).T for line in ax.get_lines()]


def test_branches_figure_draws_every_branch_at_its_fk_and_lists_its_angles():
    from ik_core.plot.branches_figure import branches_figure

    chain = load_urdf(URDF_DIR / 'custom_3R_new.urdf')
    sol = solve(chain, SEED)
    fig = branches_figure(chain, SEED, sol.q, chosen=1)
    assert len(fig.axes) == 1 + sol.count == 5  # the overlay and one panel per branch
    main = fig.axes[0]
    drawn = _lines_xyz(main)
    for q in sol.q:  # each branch's links, joint 1 to the tool, are a line of the overlay
        links = chain.skeleton(q).polyline[1:]
        assert any(d.shape == links.shape and np.allclose(d, links) for d in drawn)
        assert np.linalg.norm(links[-1] - SEED) < 1e-4  # and it ends at the target
    labels = [t.get_text() for t in fig.legends[0].get_texts()]
    assert len(labels) == sol.count + 1 and '(chosen)' in labels[1]
    for q, label in zip(sol.q, labels):
        assert all(f'{v:.1f}' in label for v in np.degrees(q))
    assert [ax.get_title() for ax in fig.axes[1:]] == [
        'branch 1',
        'branch 2 (chosen)',
        'branch 3',
        'branch 4',
    ]


def test_branches_figure_of_a_6r_pose_and_of_an_unreachable_target():
    from ik_core.plot.branches_figure import branches_figure

    chain = load_urdf(URDF_DIR / 'dq_6r.urdf')
    T = homogeneous(np.eye(3), [0.6, 0.5, 0.7])
    sol = solve(chain, T)
    assert len(branches_figure(chain, T, sol.q).axes) == 9
    chain3 = load_urdf(URDF_DIR / 'custom_3R_new.urdf')
    far = solve(chain3, [30.0, 0.0, 0.0])
    fig = branches_figure(chain3, [30.0, 0.0, 0.0], far.q, reason=far.reason)
    assert len(fig.axes) == 1 and far.reason in fig._suptitle.get_text()


def test_path_figure_marks_the_unreachable_steps_of_the_paper_arc():
    from ik_core.plot.path_figure import path_figure

    arc = preset('dq_paper_arc')
    chain = load_urdf(URDF_DIR / arc.robot)
    r = run_path(chain, 'arc', arc.points, 'auto', arc.orientation)
    assert [i for i, _ in r.report.unreachable] == list(range(6, 51))
    fig = path_figure(chain, arc.points, r.report, r.verified)
    assert len(fig.axes) == 4  # 3D path, joints, branch counts and its sigma twin
    ax3, axq = fig.axes[0], fig.axes[1]
    crosses = next(line for line in ax3.get_lines() if line.get_label().startswith('unreachable'))
    assert np.allclose(np.array(crosses.get_data_3d()).T, arc.points[6:])
    verified = next(line for line in ax3.get_lines() if line.get_label().startswith('verified'))
    v = np.array(verified.get_data_3d()).T
    assert np.allclose(v[:6], arc.points[:6], atol=1e-9) and np.all(np.isnan(v[6:]))
    assert len(list(axq.patches)) == 45  # one red band per unreachable step
    assert '6/51 steps solved' in fig._suptitle.get_text()


def test_path_figure_breaks_the_joint_lines_at_jumps():
    from ik_core.plot.path_figure import path_figure

    arc = preset('custom_3r_arc')
    chain = load_urdf(URDF_DIR / arc.robot)
    r = run_path(chain, 'arc', arc.points, 'auto')
    jumps = [i for i, _ in r.report.jumps]
    assert jumps == [4, 37, 44]
    axq = path_figure(chain, arc.points, r.report).axes[1]
    joint1 = axq.get_lines()[0]
    x, y = joint1.get_data()
    assert np.count_nonzero(np.isnan(y)) == len(jumps)  # one break per jump
    assert [t.get_text() for t in axq.texts] == [
        f'{np.degrees(rad):.0f}°' for _, rad in r.report.jumps
    ]


def test_plot_branches_command_writes_pngs_for_3r_and_6r(tmp_path):
    out = tmp_path / 'b3.png'
    r = run_subprocess(
        'plot',
        'branches',
        '--urdf',
        str(URDF_DIR / 'custom_3R_new.urdf'),
        '--point',
        *map(str, SEED),
        '--out',
        str(out),
    )
    assert r.returncode == 0, r.stderr
    assert f'wrote {out}' in r.stdout and '4 branches' in r.stdout
    assert out.stat().st_size > 20_000 and png_size(out)[0] == 'PNG'
    out6 = tmp_path / 'sub' / 'b6.png'
    r = run(
        'plot',
        'branches',
        '--urdf',
        str(URDF_DIR / 'dq_6r.urdf'),
        '--pose',
        '0.6',
        '0.5',
        '0.7',
        '0',
        '0',
        '0',
        '--out',
        str(out6),
    )
    assert r.returncode == 0, r.stderr
    fmt, (w, h) = png_size(out6)
    assert fmt == 'PNG' and w > 1.5 * h  # the overlay and four columns of branch panels
    r = run(
        'plot',
        'branches',
        '--urdf',
        str(URDF_DIR / 'custom_3R_new.urdf'),
        '--point',
        '30',
        '0',
        '0',
        '--out',
        str(tmp_path / 'far.png'),
    )
    assert r.returncode == 1 and (tmp_path / 'far.png').stat().st_size > 10_000
    r = run(
        'plot',
        'branches',
        '--urdf',
        str(URDF_DIR / 'custom_3R_new.urdf'),
        '--pose',
        '1',
        '0',
        '1',
        '0',
        '0',
        '0',
        '--out',
        str(tmp_path / 'x.png'),
    )
    assert r.returncode == 2 and not (tmp_path / 'x.png').exists()


def test_plot_path_command_presets_lines_and_arcs(tmp_path):
    r = run('plot', 'path', '--preset', 'dq_paper_arc', '--out', str(tmp_path / 'arc.png'))
    assert r.returncode == 1 and 'unreachable: 45 steps (6..50)' in r.stdout, r.stdout + r.stderr
    assert (tmp_path / 'arc.png').stat().st_size > 20_000
    r = run(
        'plot',
        'path',
        '--urdf',
        str(URDF_DIR / 'custom_3R_new.urdf'),
        '--line',
        *map(str, SEED),
        '1.8',
        '0.0',
        '1.9',
        '--steps',
        '10',
        '--out',
        str(tmp_path / 'line.png'),
    )
    assert r.returncode == 0 and '11 steps, 11 solved' in r.stdout, r.stdout + r.stderr
    r = run(
        'plot',
        'path',
        '--urdf',
        str(URDF_DIR / 'custom_3R_new.urdf'),
        '--arc',
        '1.7018',
        '0.0164',
        '1.8294',
        '1.533',
        '-0.384',
        '1.196',
        '1.311',
        '0.498',
        '1.591',
        '--jump',
        '200',
        '--degrees',
        '--out',
        str(tmp_path / 'arc3.png'),
    )
    # 195° < 200°
    assert (
        r.returncode == 0
        and 'joint jump at step 37' in r.stdout
        and 'jump at step 4:' not in r.stdout
    ), r.stdout
    r = run('plot', 'path', '--line', '1', '2', '3', '4', '5', '6')
    assert r.returncode == 2 and '--urdf' in r.stderr
