"""
Every IK branch of one target as a stick figure (the style of the 3R lecture's branch figures).

One large panel overlays all branches in distinct colours at the common
target (a red star); one small panel per branch shows that branch alone,
with the others as faint ghosts.  A pose target's frame is drawn as
x, y, z lines in red, green, blue.  Links are segments between the joint
positions (:mod:`ik_core.model.skeleton`), joints are dots, joint axes are
short arrows, the tool point is a ring.  The legend gives each branch's
joint angles in degrees.  Base frame, metres; all panels share one cube of
axis limits, so lengths compare across panels.

The figure has ``1 + k`` axes for ``k >= 2`` branches and one for a single
branch; with no branch, its one panel shows the target, the arm at its zero
configuration in grey and the reason in the title.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from .backend import pyplot, save_png
from .colors import branch_color, GHOST_COLOR, TARGET_COLOR

AXIS_ARROW = 0.12  # joint-axis arrow length, relative to the robot's size (chain.scale)


def _cube(points, margin=0.08):
    """Equal-aspect axis limits around ``points`` (K, 3): ``(lo (3,), hi (3,))``."""
    lo, hi = np.min(points, axis=0), np.max(points, axis=0)
    centre, half = 0.5 * (lo + hi), 0.5 * float(np.max(hi - lo)) * (1.0 + margin)
    half = half if half > 0 else 1.0
    return centre - half, centre + half


def draw_arm(ax, sk, color, arrow, alpha=1.0, lw=2.5, label=None):
    """
    One stick figure on a 3D axes.

    Links, joints, axis arrows and the tool point of a Skeleton of one configuration.
    """
    line = sk.polyline
    # base origin to joint 1: fixed
    ax.plot(*line[:2].T, '-', color='0.25', lw=lw, alpha=alpha, solid_capstyle='round')
    ax.plot(*line[1:].T, '-', color=color, lw=lw, alpha=alpha, label=label, solid_capstyle='round')
    ax.plot(*sk.joints.T, 'o', color=color, ms=4 if lw > 1.5 else 2, alpha=alpha)
    if arrow > 0:
        ax.quiver(
            *sk.joints.T,
            *(arrow * sk.axes).T,
            color=color,
            alpha=alpha,
            lw=1.0 if lw > 1.5 else 0.6,
            arrow_length_ratio=0.3,
        )
    ax.plot(*sk.tool, 'o', ms=7 if lw > 1.5 else 4, mfc='none', mec=color, alpha=alpha)


def _style(ax, lo, hi, title, small):
    ax.set_xlim(lo[0], hi[0])
    ax.set_ylim(lo[1], hi[1])
    ax.set_zlim(lo[2], hi[2])
    ax.set_box_aspect((1, 1, 1), zoom=1.2 if small else 1.05)
    ax.view_init(elev=22, azim=-58)
    ax.set_title(title, fontsize=9 if small else 11, pad=0 if small else 6)
    if small:  # the same cube as the large panel: its ticks are enough
        ax.set_xticklabels([])
        ax.set_yticklabels([])
        ax.set_zticklabels([])
    else:
        ax.tick_params(labelsize=7, pad=0)
        ax.set_xlabel('x [m]', fontsize=8, labelpad=-4)
        ax.set_ylabel('y [m]', fontsize=8, labelpad=-4)
        ax.set_zlabel('z [m]', fontsize=8, labelpad=-4)


def _angles(q):
    return '(' + ', '.join(f'{v:.1f}' for v in np.degrees(q)) + ')°'


def branches_figure(chain, target, q, reason='', chosen=None, title=None):
    """
    Return the matplotlib Figure of every branch ``q`` (k, n) (radians) of ``target``.

    A (3,) point or (4, 4) pose, base frame, m.

    ``chosen`` (a branch index) is drawn bolder and named in the legend;
    ``reason`` titles the picture when there is no branch.
    """
    plt = pyplot()
    q = np.asarray(q, dtype=float).reshape(-1, chain.n)
    k = q.shape[0]
    target = np.asarray(target, dtype=float)
    p = target[:3, 3] if target.shape == (4, 4) else target
    arms = [chain.skeleton(qi) for qi in q] or [chain.skeleton(np.zeros(chain.n))]
    arrow = AXIS_ARROW * chain.scale
    # a pose target's x, y, z tips
    frame = p + 1.5 * arrow * target[:3, :3].T if target.shape == (4, 4) else p[None]
    lo, hi = _cube(np.vstack([p[None], frame] + [a.polyline for a in arms]))
    cols = 0 if k <= 1 else int(np.ceil(k / 2))
    main_w = 5.2  # inches: the overlay panel; each column of small panels adds 2.4
    fig = plt.figure(figsize=(main_w + 2.4 * cols, 5.6))
    frac = main_w / (main_w + 2.4 * cols)
    main = fig.add_axes((0.0, 0.26, frac, 0.66), projection='3d')
    head = title or f'{chain.name or "robot"}: {k} IK branch{"es" if k != 1 else ""} of one target'
    if k == 0:
        draw_arm(main, arms[0], GHOST_COLOR, arrow, label='zero configuration')
        head += f'\n{reason}' if reason else ''
    for i, sk in enumerate(arms[:k]):
        mark = '  (chosen)' if chosen == i else ''
        draw_arm(
            main,
            sk,
            branch_color(i),
            arrow,
            alpha=0.9,
            lw=3.0 if chosen == i else 2.2,
            label=f'{i + 1}: {_angles(q[i])}{mark}',
        )
    main.plot(
        *p,
        '*',
        color=TARGET_COLOR,
        ms=14,
        mec='k',
        mew=0.5,
        label=f'target ({p[0]:.4g}, {p[1]:.4g}, {p[2]:.4g}) m',
        zorder=10,
    )
    if target.shape == (4, 4):  # a pose target: its frame, x y z in red green blue
        for tip, rgb in zip(frame, ('r', 'g', 'b')):
            main.plot(*np.stack([p, tip]).T, '-', color=rgb, lw=1.5)
    _style(main, lo, hi, '', small=False)
    fig.suptitle(head, x=0.02, ha='left', fontsize=11)
    names = ', '.join(chain.joint_names)
    handles, labels = main.get_legend_handles_labels()
    fig.legend(
        handles,
        labels,
        loc='lower left',
        bbox_to_anchor=(0.01, 0.0),
        fontsize=7.5,
        ncol=2 if k > 4 else 1,
        frameon=False,
        title=f'branch: ({names}), degrees',
        title_fontsize=7.5,
        alignment='left',
    )
    w = (1.0 - frac) / max(cols, 1)
    for i in range(k if k > 1 else 0):
        row, col = divmod(i, cols)
        ax = fig.add_axes((frac + col * w, 0.5 - 0.46 * row, w, 0.42), projection='3d')
        for j, other in enumerate(arms):
            if j != i:
                draw_arm(ax, other, GHOST_COLOR, 0.0, alpha=0.35, lw=1.0)
        draw_arm(ax, arms[i], branch_color(i), arrow, lw=2.2)
        ax.plot(*p, '*', color=TARGET_COLOR, ms=9, mec='k', mew=0.4, zorder=10)
        _style(ax, lo, hi, f'branch {i + 1}' + (' (chosen)' if chosen == i else ''), small=True)
    return fig


def write_branches_figure(path, chain, target, q, reason='', chosen=None, title=None, dpi=100):
    """
    Draw :func:`branches_figure` into the PNG file ``path`` (directories created).

    Returns the Path.
    """
    plt = pyplot()
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig = branches_figure(chain, target, q, reason, chosen, title)
    save_png(fig, path, dpi)
    plt.close(fig)
    return path
