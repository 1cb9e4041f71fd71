"""
The cga picture: its circles are the solver's, its crossing points the branches'.

And the command writes it.
"""

import subprocess
import sys

from ik_core import load_urdf, solve
import numpy as np
import pytest

from .cli_in_process import run_in_process
from .kinematics_data import URDF_DIR

pytest.importorskip('matplotlib')

RAISED = [1.70177583, 0.01639405, 2.82938706]


def test_cga_figure_draws_both_circles_and_each_branch_s_meet_on_them():
    from ik_core.plot.cga_figure import cga_figure

    chain = load_urdf(URDF_DIR / 'custom_3R_new.urdf')
    sol = solve(chain, np.array(RAISED), solver='cga')
    fig = cga_figure(chain, RAISED, sol.q)
    ax = fig.axes[0]
    labels = [line.get_label() for line in ax.get_lines()]
    assert any(lb.startswith('C_B') for lb in labels) and any(
        lb.startswith('C_A = ') for lb in labels
    )
    carried = [line for line in ax.get_lines() if line.get_label().startswith('C_A(θ2), branch')]
    assert len(carried) == sol.count == 2
    texts = ' '.join(t.get_text() for t in ax.texts)
    assert 'θ2 = -46.888°' in texts and 'θ2 = -132.273°' in texts
    # every crossing point x = R2(θ2) R3(θ3) p lies on its carried circle and on C_B
    c_b = next(line for line in ax.get_lines() if line.get_label().startswith('C_B'))
    pts_b = np.array(c_b.get_data_3d()).T
    for q, line in zip(sol.q, carried):
        x = chain.fk_position(np.array([0.0, q[1], q[2]]))
        pts = np.array(line.get_data_3d()).T
        spacing = np.linalg.norm(pts[1] - pts[0])
        assert np.min(np.linalg.norm(pts - x, axis=1)) <= spacing
        assert np.min(np.linalg.norm(pts_b - x, axis=1)) <= np.linalg.norm(pts_b[1] - pts_b[0])


def test_cga_figure_refuses_a_6r_chain():
    from ik_core.plot.cga_figure import cga_figure

    chain = load_urdf(URDF_DIR / 'puma560.urdf')
    with pytest.raises(ValueError, match='3-joint'):
        cga_figure(chain, [0.3, 0.2, 0.1], np.empty((0, 3)))


def test_plot_cga_command_writes_the_png(tmp_path):
    out = tmp_path / 'cga.png'
    cmd = [
        sys.executable,
        '-m',
        'ik_core',
        'plot',
        'cga',
        '--urdf',
        str(URDF_DIR / 'custom_3R_new.urdf'),
        '--degrees',  # the slides' numbers are degrees
        '--point',
        *map(str, RAISED),
        '--out',
        str(out),
    ]
    run = subprocess.run(cmd, capture_output=True, text=True, timeout=600)
    assert run.returncode == 0, run.stderr
    assert out.stat().st_size > 10_000 and '-46.888' in run.stdout
    far = run_in_process(*cmd[3:-6], '--point', '9', '0', '0', '--out', tmp_path / 'far.png')
    assert far.returncode == 1 and 'never meets' in far.stdout
