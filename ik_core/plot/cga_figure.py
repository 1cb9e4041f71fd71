"""
The CGA "global solution picture" of one 3R position target (the 3R lecture, slides "CGA view").

Drawn in the base frame, metres: the target circle ``C_B = Orb_ω1(p_d)`` (red), the home circle
``C_A = Orb_ω3(p)`` (grey, dashed), the torus it sweeps as joint 2 turns (faint surface), and for
each branch the carried circle ``C_A(θ2)`` in the branch's colour with its crossing point
``x = R1(-θ1) p_d = R2(θ2) R3(θ3) p`` on C_B, labelled with the branch's angles.  The three joint
axes are dashed lines, the target a red star.  The geometry is the cga solver's own
(:func:`ik_core.solvers.cga.meet_terms`, :func:`~ik_core.solvers.cga.circle_at`).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from .backend import pyplot, save_png
from .branches_figure import _cube
from .colors import branch_color, GHOST_COLOR, TARGET_COLOR
from ..geometry import rodrigues

CIRCLE_SAMPLES = 181
TORUS_SAMPLES = 73


def circle_points(centre, normal, radius, samples=CIRCLE_SAMPLES):
    """
    Return ``samples`` points of the closed circle of ``centre``, ``normal`` and ``radius``.

    ``normal`` is a unit vector; the points are an array (samples, 3).
    """
    n = np.asarray(normal, dtype=float)
    f1 = np.cross(n, [1.0, 0.0, 0.0] if abs(n[0]) < 0.9 else [0.0, 1.0, 0.0])
    f1 /= np.linalg.norm(f1)
    f2 = np.cross(n, f1)
    u = np.linspace(0.0, 2 * np.pi, samples)
    return np.asarray(centre) + radius * (np.cos(u)[:, None] * f1 + np.sin(u)[:, None] * f2)


def crossing_points(chain, target, q):
    """Return the meet point ``x = R1(-θ1) p_d`` of each branch q (k, 3): (k, 3)."""
    w1, r1 = chain.axes[0], chain.points[0]
    return np.array(
        [r1 + rodrigues(w1, -qi[0]) @ (np.asarray(target) - r1) for qi in np.reshape(q, (-1, 3))]
    ).reshape(-1, 3)


def torus_surface(chain, model, samples=TORUS_SAMPLES):
    """
    Return the torus swept by C_A.

    ``(X, Y, Z)`` each (samples, CIRCLE_SAMPLES // 4) for ``plot_surface``.
    """
    from ..solvers.cga import circle_at

    home = circle_points(*circle_at(model, chain, 0.0), samples=CIRCLE_SAMPLES // 4)
    w2, r2 = chain.axes[1], chain.points[1]
    grid = np.array(
        [r2 + (home - r2) @ rodrigues(w2, t).T for t in np.linspace(-np.pi, np.pi, samples)]
    )
    return grid[..., 0], grid[..., 1], grid[..., 2]


def _angles(q):
    return '(' + ', '.join(f'{v:.3f}' for v in np.degrees(q)) + ')°'


def cga_figure(chain, target, q, reason=''):
    """
    Return the matplotlib Figure of the meet C_B ∩ C_A(θ2) for the 3R ``chain``.

    ``target`` is the point (3,), ``q`` its branches (k, 3).
    """
    from ..solvers import SOLVERS
    from ..solvers.cga import cga_model, circle_at, meet_terms

    if chain.n != 3:
        raise ValueError(
            f'plot cga draws 3-joint position chains; this chain has {chain.n} joints'
        )
    reason_unsupported = SOLVERS['cga'].support(chain)
    if reason_unsupported is not None:
        from ..errors import UnsupportedChain

        raise UnsupportedChain('cga', reason_unsupported)
    plt = pyplot()
    model = cga_model(chain)
    target = np.asarray(target, dtype=float)
    q = np.asarray(q, dtype=float).reshape(-1, 3)
    terms = meet_terms(model, target)
    c_b = circle_points(terms.b, chain.axes[0], terms.rho_b)
    c_a = circle_points(*circle_at(model, chain, 0.0))
    xs = crossing_points(chain, target, q)
    carried = [circle_points(*circle_at(model, chain, qi[1])) for qi in q]
    torus = torus_surface(chain, model)
    lo, hi = _cube(
        np.vstack([c_b, c_a, target[None], np.column_stack([t.ravel() for t in torus])] + carried)
    )
    fig = plt.figure(figsize=(8.0, 7.0))
    ax = fig.add_axes((0.0, 0.12, 1.0, 0.8), projection='3d')
    ax.plot_surface(
        *torus, color=GHOST_COLOR, alpha=0.12, linewidth=0.3, edgecolor=(0.5, 0.5, 0.5, 0.15)
    )
    ax.plot(*c_b.T, '-', color=TARGET_COLOR, lw=2.2, label='C_B = Orb_ω1(p_d), the target circle')
    ax.plot(*c_a.T, '--', color='0.35', lw=1.5, label='C_A = Orb_ω3(p), the home circle')
    size = chain.scale
    for j in range(3):  # the joint axes, through the drawn region
        w, r = chain.axes[j], chain.points[j]
        seg = np.stack([r - 0.6 * size * w, r + 0.6 * size * w])
        ax.plot(*seg.T, ':', color='0.2', lw=1.0)
        ax.text(*(r + 0.62 * size * w), f'axis {j + 1}', fontsize=7, color='0.2')
    for k, (qk, circ, x) in enumerate(zip(q, carried, xs)):
        col = branch_color(k)
        ax.plot(
            *circ.T, '-', color=col, lw=1.8, label=f'C_A(θ2), branch {k + 1}: θ = {_angles(qk)}'
        )
        ax.plot(*x, 'o', color=col, ms=9, mec='k', mew=0.6, zorder=10)
        ax.text(*x, f'  x{k + 1}: θ2 = {np.degrees(qk[1]):.3f}°', fontsize=8, color=col, zorder=11)
    ax.plot(
        *target,
        '*',
        color=TARGET_COLOR,
        ms=15,
        mec='k',
        mew=0.5,
        zorder=12,
        label=f'p_d = ({target[0]:.4g}, {target[1]:.4g}, {target[2]:.4g}) m',
    )
    ax.set_xlim(lo[0], hi[0])
    ax.set_ylim(lo[1], hi[1])
    ax.set_zlim(lo[2], hi[2])
    ax.set_box_aspect((1, 1, 1), zoom=1.05)
    ax.view_init(elev=30, azim=-105)
    ax.tick_params(labelsize=7, pad=0)
    ax.set_xlabel('x [m]', fontsize=8)
    ax.set_ylabel('y [m]', fontsize=8)
    ax.set_zlabel('z [m]', fontsize=8)
    k = q.shape[0]
    head = (
        f'{chain.name or "robot"}: C_B ∩ C_A(θ2) — {k} real meet{"s" if k != 1 else ""} '
        '(X(θ2) = C_A(θ2) ∨ C_B with X·X = 0), the torus swept by C_A'
    )
    fig.suptitle(
        head + (f'\n{reason}' if reason and not k else ''), x=0.02, ha='left', fontsize=10
    )
    handles, labels = ax.get_legend_handles_labels()
    fig.legend(
        handles,
        labels,
        loc='lower left',
        bbox_to_anchor=(0.01, 0.0),
        fontsize=7.5,
        frameon=False,
        title=f'branch angles ({", ".join(chain.joint_names)}), degrees',
        title_fontsize=7.5,
        alignment='left',
    )
    return fig


def write_cga_figure(path, chain, target, q, reason='', dpi=100):
    """
    Draw :func:`cga_figure` into the PNG file ``path`` (directories created).

    Returns the Path.
    """
    plt = pyplot()
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig = cga_figure(chain, target, q, reason)
    save_png(fig, path, dpi)
    plt.close(fig)
    return path
