"""
A Cartesian path followed by IK, in the style of the dual-quaternion paper's Figs. 5–8.

Three panels: (a) the path given to IK and the *verified* path, FK of the
chosen joint trajectory, in 3D, with arrows for the direction of motion;
(b) the joint trajectories over the control steps; (c) the number of
branches per step and the smallest singular value of the Jacobian at the
chosen configuration (log scale, on a twin axis).  Nothing
:func:`ik_core.paths.follow_branches` reports is hidden: unreachable steps
are red crosses in (a) and red bands in (b) and (c); joint jumps are black
diamonds in (a) and dotted lines in (b), where the joint lines break; near-singular steps are
purple triangles in (a) and purple ticks in (b); branch-count changes show in (c).

Base frame; lengths in metres unless ``unit="mm"`` (the paper's unit);
angles in degrees.  The figure has four matplotlib axes: the 3D panel, the
joint panel, the branch-count panel and its twin.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from .backend import pyplot, save_png
from .colors import branch_color, TARGET_COLOR

SINGULAR_COLOR = (0.45, 0.1, 0.65)
UNIT_SCALE = {'m': 1.0, 'mm': 1e3}


def draw_path_3d(ax, points, verified, report, unit='m', title=None):
    """
    Panel (a) on a 3D axes.

    ``points`` (M, 3) m, ``verified`` (M, 3) m (NaN where unreachable), marks from ``report``.
    """
    s = UNIT_SCALE[unit]
    pts, ver = np.asarray(points, dtype=float) * s, np.asarray(verified, dtype=float) * s
    ax.plot(*pts.T, '-', color='tab:blue', lw=1.5, label='path (IK input)')
    ax.plot(
        *ver.T,
        'o',
        color='tab:orange',
        ms=3.5,
        mfc='none',
        mew=0.8,
        label='verified path (FK of the joints)',
    )
    M = len(pts)
    for i in np.linspace(0, M - 1, 5).astype(int)[:-1]:  # the direction of motion
        j = min(i + max(M // 12, 1), M - 1)
        if j > i:
            ax.quiver(*pts[i], *(pts[j] - pts[i]), color='k', lw=1.0, arrow_length_ratio=0.35)
    ax.plot(*pts[0], 's', color='k', ms=5, label='start')
    bad = [i for i, _ in report.unreachable]
    if bad:
        ax.plot(
            *pts[bad].T, 'x', color=TARGET_COLOR, ms=5, label=f'unreachable ({len(bad)} steps)'
        )
    jumps = [i for i, _ in report.jumps]
    if jumps:
        ax.plot(
            *pts[jumps].T,
            'D',
            color='k',
            ms=5,
            mfc='none',
            label=f'joint jump > threshold ({len(jumps)})',
        )
    sing = [i for i, _ in report.singular]
    if sing:
        ax.plot(
            *pts[sing].T,
            '^',
            color=SINGULAR_COLOR,
            ms=5,
            label=f'near-singular ({len(sing)} steps)',
        )
    for set_label, name in ((ax.set_xlabel, 'x'), (ax.set_ylabel, 'y'), (ax.set_zlabel, 'z')):
        set_label(f'{name} [{unit}]', fontsize=8, labelpad=-2)
    ax.tick_params(labelsize=7, pad=0)
    _equal_3d(ax, pts)
    ax.set_title(title or 'end-effector path', fontsize=10)
    ax.legend(loc='upper left', fontsize=7, frameon=False)


def _equal_3d(ax, pts):
    ok = pts[np.all(np.isfinite(pts), axis=1)]
    lo, hi = ok.min(axis=0), ok.max(axis=0)
    c, h = 0.5 * (lo + hi), 0.55 * float(np.max(hi - lo)) or 1.0
    ax.set_xlim(c[0] - h, c[0] + h)
    ax.set_ylim(c[1] - h, c[1] + h)
    ax.set_zlim(c[2] - h, c[2] + h)
    ax.set_box_aspect((1, 1, 1))
    ax.view_init(*_face_on_view(ok))


def _face_on_view(pts):
    """
    Return ``(elevation, azimuth)`` in degrees along the normal of the path's best-fit plane.

    The elevation is kept in [20, 60].
    """
    if len(pts) < 3:
        return 22.0, -58.0
    centred = pts - pts.mean(axis=0)
    _, sv, vt = np.linalg.svd(centred, full_matrices=False)
    if sv[1] < 1e-9 * max(sv[0], 1e-300):  # a straight line: look at it from the side
        normal = (
            np.cross(vt[0], [0.0, 0.0, 1.0]) if abs(vt[0][2]) < 0.99 else np.array([0.0, 1.0, 0.0])
        )
    else:
        normal = vt[2]
    if normal[2] < 0:
        normal = -normal
    elev = float(
        np.clip(
            np.degrees(np.arcsin(np.clip(normal[2] / np.linalg.norm(normal), -1, 1))), 20.0, 60.0
        )
    )
    return elev, float(np.degrees(np.arctan2(normal[1], normal[0])))


def draw_joint_trajectories(ax, report, joint_names=None, rate_hz=None):
    """
    Panel (b): every joint of ``report.q`` in degrees over the steps.

    Time in s on the label when ``rate_hz``.
    """
    q = np.degrees(report.q)
    # no line across a jump: it is not a motion the arm can make in one step
    cuts = [i for i, _ in report.jumps]
    qd = np.insert(q, cuts, np.nan, axis=0)
    steps = np.insert(np.arange(q.shape[0], dtype=float), cuts, np.nan)
    names = joint_names or [f'θ{j + 1}' for j in range(q.shape[1])]
    for j in range(q.shape[1]):
        ax.plot(steps, qd[:, j], '.-', color=branch_color(j), ms=2.5, lw=1.2, label=names[j])
    _unreachable_bands(ax, report)
    for n, (i, rad) in enumerate(report.jumps):
        ax.axvline(i, color='k', ls=':', lw=1.0, label='jump' if n == 0 else None)
        ax.annotate(
            f'{np.degrees(rad):.0f}°',
            (i, 1.0),
            xycoords=('data', 'axes fraction'),
            fontsize=6,
            ha='center',
            va='bottom',
        )
    if report.singular:
        idx = [i for i, _ in report.singular]
        ax.plot(
            idx,
            np.full(len(idx), 0.02),
            '|',
            color=SINGULAR_COLOR,
            ms=8,
            mew=1.5,
            transform=ax.get_xaxis_transform(),
            label='near-singular',
        )
    ax.set_xlim(-0.5, q.shape[0] - 0.5)
    ax.set_ylabel('joint angle [deg]', fontsize=8)
    ax.tick_params(labelsize=7)
    ax.grid(alpha=0.3)
    ax.set_title(
        'joint trajectories (the branch followed)' + (f', {rate_hz:g} Hz' if rate_hz else ''),
        fontsize=10,
    )
    ax.legend(
        ncol=min(q.shape[1] + 3, 9),
        fontsize=7,
        loc='lower left',
        bbox_to_anchor=(0.0, 1.08),
        frameon=False,
        borderaxespad=0,
        handlelength=1.5,
        columnspacing=1.0,
    )


def _unreachable_bands(ax, report):
    for n, (i, _) in enumerate(report.unreachable):
        ax.axvspan(
            i - 0.5,
            i + 0.5,
            color=TARGET_COLOR,
            alpha=0.13,
            lw=0,
            label='unreachable' if n == 0 else None,
        )


def draw_branch_counts(ax, report, singular_threshold=None, rate_hz=None):
    """
    Panel (c): branches per step (steps) and σ_min of the Jacobian (twin axis, log).

    Returns the twin axes.
    """
    steps = np.arange(len(report.counts))
    ax.step(steps, report.counts, where='mid', color='k', lw=1.2, label='branches')
    _unreachable_bands(ax, report)
    for i, a, b in report.count_changes:
        ax.annotate(f'{a}→{b}', (i, b), xytext=(3, 3), textcoords='offset points', fontsize=6)
    ax.set_ylim(-0.3, max(int(np.max(report.counts)), 1) + 1.3)
    ax.set_ylabel('branches', fontsize=8)
    ax.set_xlabel('control step' + (f' (1/{rate_hz:g} s each)' if rate_hz else ''), fontsize=8)
    ax.tick_params(labelsize=7)
    ax.grid(alpha=0.3)
    twin = ax.twinx()
    sig = report.sigma_min if report.sigma_min is not None else np.full(len(steps), np.nan)
    if np.any(np.isfinite(sig) & (sig > 0)):
        twin.semilogy(
            steps,
            np.where(sig > 0, sig, np.nan),
            '-',
            color=SINGULAR_COLOR,
            lw=1.0,
            label='σ_min(J)',
        )
        if singular_threshold:
            twin.axhline(singular_threshold, color=SINGULAR_COLOR, ls='--', lw=0.8)
    twin.set_ylabel('σ_min of the Jacobian', fontsize=8, color=SINGULAR_COLOR)
    twin.tick_params(labelsize=7, colors=SINGULAR_COLOR)
    return twin


def path_figure(
    chain,
    points,
    report,
    verified=None,
    unit='m',
    title=None,
    rate_hz=None,
    singular_threshold=1e-3,
):
    """
    Return the matplotlib Figure of a followed path.

    ``points`` (M, 3) m, base frame; ``report`` a :class:`ik_core.paths.PathReport`;
    ``verified`` (M, 3) m, FK of ``report.q`` when not given;
    ``singular_threshold`` the relative threshold the report used (drawn
    times ``chain.scale``).
    """
    plt = pyplot()
    points = np.asarray(points, dtype=float)
    if verified is None:
        verified = np.full_like(points, np.nan)
        ok = np.all(np.isfinite(report.q), axis=1)
        if np.any(ok):
            verified[ok] = chain.fk_position(report.q[ok])
    fig = plt.figure(figsize=(12.0, 5.4))
    grid = fig.add_gridspec(
        2,
        2,
        width_ratios=[1.0, 1.25],
        height_ratios=[1.7, 1.0],
        left=0.02,
        right=0.93,
        top=0.86,
        bottom=0.1,
        wspace=0.12,
        hspace=0.12,
    )
    ax3 = fig.add_subplot(grid[:, 0], projection='3d')
    draw_path_3d(ax3, points, verified, report, unit)
    axq = fig.add_subplot(grid[0, 1])
    draw_joint_trajectories(axq, report, chain.joint_names, rate_hz)
    axc = fig.add_subplot(grid[1, 1], sharex=axq)
    axq.tick_params(labelbottom=False)
    draw_branch_counts(
        axc, report, singular_threshold * chain.scale if singular_threshold else None, rate_hz
    )
    err = np.linalg.norm(verified - points, axis=1)
    err_txt = (
        f'largest |FK(q) − path| = {np.nanmax(err):.1e} m'
        if np.any(np.isfinite(err))
        else 'no step solved'
    )
    i, s = report.largest_step
    step_txt = f'largest joint step {np.degrees(s):.1f}° (step {i})' if i is not None else ''
    solved = int(np.sum(report.counts > 0))
    head = title or f'{chain.name or "robot"}: a path of {len(points)} steps'
    fig.suptitle(
        f'{head}\n{solved}/{len(points)} steps solved; {err_txt}; {step_txt}',
        x=0.02,
        ha='left',
        fontsize=10,
    )
    return fig


def write_path_figure(
    path, chain, points, report, verified=None, unit='m', title=None, rate_hz=None, dpi=100
):
    """
    Draw :func:`path_figure` into the PNG file ``path`` (directories created).

    Returns the Path.
    """
    plt = pyplot()
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig = path_figure(chain, points, report, verified, unit, title, rate_hz)
    save_png(fig, path, dpi)
    plt.close(fig)
    return path
