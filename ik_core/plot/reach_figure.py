"""
A reachability or capability map (:class:`ik_core.reach.ReachMap`) as a picture.

Left, a 3D view: every voxel with a reachable sample as a dot coloured by its reachable
fraction (at most ``MAX_DOTS`` of them, every k-th), and the arm at its zero configuration
drawn as in the branch pictures (:func:`ik_core.plot.branches_figure.draw_arm`).  Right,
three axis-aligned slices through the voxel layer nearest ``through`` (joint 1's axis point
by default): the reachable fraction (top row, 0 to 1) and the branch count (bottom row, the
mean over orientations) as heat maps, unreached voxels blank.  Base frame, metres.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from .backend import pyplot, save_png
from .branches_figure import draw_arm

MAX_DOTS = 20_000
_SLICES = (
    (2, 'z', 0, 1),
    (1, 'y', 0, 2),
    (0, 'x', 1, 2),
)  # (normal axis, its name, the two in-plane axes)


def _layer(m, axis, value):
    """Return the index of the voxel layer along ``axis`` nearest ``value``."""
    lo, n = m.box[axis], m.shape[axis]
    return int(np.clip(np.round((value - lo) / m.step - 0.5), 0, n - 1))


def reach_figure(m, chain=None, through=None):
    """
    Return the matplotlib Figure of the map ``m``.

    ``chain`` draws the arm, ``through`` (3,) m picks the slices.
    """
    plt = pyplot()
    grid_c = m.centers.reshape(*m.shape, 3)
    fields = {'reachable': m.reachable.reshape(m.shape), 'branches': m.branches.reshape(m.shape)}
    if through is None:
        through = chain.points[0] if chain is not None else 0.5 * (m.box[:3] + m.box[3:])
    fig = plt.figure(figsize=(15.0, 6.6))
    grid = fig.add_gridspec(
        2,
        4,
        width_ratios=[1.5, 1, 1, 1],
        left=0.02,
        right=0.97,
        top=0.86,
        bottom=0.08,
        wspace=0.3,
        hspace=0.3,
    )
    ax3 = fig.add_subplot(grid[:, 0], projection='3d')
    hit = np.flatnonzero(m.reachable > 0)
    every = max(1, int(np.ceil(hit.size / MAX_DOTS)))
    dots = hit[::every]
    if dots.size:
        sc = ax3.scatter(
            *m.centers[dots].T,
            c=m.reachable[dots],
            cmap='viridis',
            vmin=0.0,
            vmax=1.0,
            s=4,
            alpha=0.35,
            linewidths=0,
        )
        fig.colorbar(sc, ax=ax3, shrink=0.5, pad=0.02, label='reachable fraction')
    if chain is not None:
        from ..model.skeleton import skeleton

        draw_arm(ax3, skeleton(chain, np.zeros(chain.n)), 'k', 0.0, lw=2.0)
    lo, hi = m.box[:3], m.box[3:]
    c, h = 0.5 * (lo + hi), 0.5 * float(np.max(hi - lo))
    for setter, k in ((ax3.set_xlim, 0), (ax3.set_ylim, 1), (ax3.set_zlim, 2)):
        setter(c[k] - h, c[k] + h)
    ax3.set_box_aspect((1, 1, 1))
    ax3.view_init(elev=22, azim=-58)
    for set_label, name in ((ax3.set_xlabel, 'x'), (ax3.set_ylabel, 'y'), (ax3.set_zlabel, 'z')):
        set_label(f'{name} [m]', fontsize=8, labelpad=-2)
    ax3.tick_params(labelsize=7, pad=0)
    shown = f'1 in {every} of ' if every > 1 else ''
    ax3.set_title(f'voxels reached ({shown}{hit.size})', fontsize=10)
    top = max(float(np.nanmax(m.branches)), 1.0)
    for col, (axis, name, a, b) in enumerate(_SLICES):
        i = _layer(m, axis, through[axis])
        index = [slice(None)] * 3
        index[axis] = i
        cen = grid_c[tuple(index)]
        extent = (
            cen[0, 0, a] - m.step / 2,
            cen[-1, 0, a] + m.step / 2,
            cen[0, 0, b] - m.step / 2,
            cen[0, -1, b] + m.step / 2,
        )
        for row, (key, vmax, cmap, label) in enumerate(
            (
                ('reachable', 1.0, 'viridis', 'reachable fraction'),
                ('branches', top, 'magma', 'branches'),
            )
        ):
            ax = fig.add_subplot(grid[row, col + 1])
            val = fields[key][tuple(index)]
            shown_val = np.where(fields['reachable'][tuple(index)] > 0, val, np.nan)
            im = ax.imshow(
                shown_val.T,
                origin='lower',
                extent=extent,
                cmap=cmap,
                vmin=0.0,
                vmax=vmax,
                interpolation='nearest',
                aspect='equal',
            )
            fig.colorbar(im, ax=ax, shrink=0.8, pad=0.02).ax.tick_params(labelsize=7)
            ax.set_xlabel(f'{"xyz"[a]} [m]', fontsize=8)
            ax.set_ylabel(f'{"xyz"[b]} [m]', fontsize=8)
            ax.tick_params(labelsize=7)
            ax.set_title(f'{label}, {name} = {cen[0, 0, axis]:.3g} m', fontsize=9)
    R = m.rotations.shape[0]
    what = (
        'point targets'
        if R == 0
        else f'{R} orientation{"s" if R > 1 else ""} ({m.orientation_method}) per voxel'
    )
    held = ', '.join(f'{k} = {v:g} rad' for k, v in m.fixed_joints.items())
    fig.suptitle(
        f'{m.robot or "robot"}: reachability over '
        f'{m.shape[0]} x {m.shape[1]} x {m.shape[2]} voxels '
        f'of {m.step:g} m, {what}'
        + (f', {held} held' if held else '')
        + f'\n{100.0 * float(np.mean(m.reachable > 0)):.1f} % of the voxels reached, '
        f'mean reachable fraction {float(np.mean(m.reachable)):.3f}, '
        f'at most {float(np.nanmax(m.branches)):.3g} branches',
        x=0.02,
        ha='left',
        fontsize=10,
    )
    return fig


def write_reach_figure(path, m, chain=None, through=None, dpi=100):
    """Draw :func:`reach_figure` into the PNG file ``path`` (directories made); return the Path."""
    plt = pyplot()
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig = reach_figure(m, chain, through)
    save_png(fig, path, dpi)
    plt.close(fig)
    return path
