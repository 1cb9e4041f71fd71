"""
Section 5 of the dual-quaternion paper reproduced.

The line and arc experiment on the paper's 6-DOF arm.

* **Line path**: (863.42, 152.24, 420.74) → (688.51, 441.72, 791.31) →
  (483.21, 727.63, 444.00) mm, 50 control steps per segment, tool frame held
  at its home orientation.  Every step has 8 branches; the branch closest to
  the previous step's is followed; FK of the joint trajectory is the
  "verified path".
* **Paper arc**: from (835.16, -231.52, 660.95) to (298.85, 49.85, 1161.31)
  mm.  The paper gives neither the arc's centre nor the tool orientation;
  the arc is read here as the half circle with the two points as its
  diameter, in the vertical plane through them, bulging upward, and the
  tool is held turned -90° about z from home (k6 along +x, away from the
  shoulder; with the home orientation not even the start is reachable).
  With the published dimensions the end is out of reach whatever the
  orientation (``docs/reference_cases.md``): steps 0-5 are solved, and the
  report lists the unreachable steps and why.
* **Demo arc** (reachable, for demos): centre (0.5, 0.4, 0.7) m, axis +z,
  radius 0.2 m, half a turn from (0.7, 0.4, 0.7) to (0.3, 0.4, 0.7), home
  orientation: 8 branches at every step.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from .. import load_urdf, solve_batch
from ..paths import (
    follow_branches,
    PathReport,
    poses_with_orientation,
    sample_arc,
    sample_arc_center,
    sample_polyline,
)

MM = 1e-3
LINE_WAYPOINTS = (
    np.array([[863.42, 152.24, 420.74], [688.51, 441.72, 791.31], [483.21, 727.63, 444.00]]) * MM
)
ARC_START = np.array([835.16, -231.52, 660.95]) * MM
ARC_END = np.array([298.85, 49.85, 1161.31]) * MM
# Rz(-90°) · home (home = I)
ARC_TOOL_R = np.array([[0.0, 1.0, 0.0], [-1.0, 0.0, 0.0], [0.0, 0.0, 1.0]])
DEMO_ARC = {
    'center': np.array([0.5, 0.4, 0.7]),
    'axis': np.array([0.0, 0.0, 1.0]),
    'start': np.array([0.7, 0.4, 0.7]),
    'angle': np.pi,
}
URDF = Path(__file__).resolve().parents[2] / 'urdf' / 'dq_6r.urdf'


def paper_arc_points(steps=50):
    """
    Return the half circle on the chord ARC_START–ARC_END, in a vertical plane.

    The half circle bulges upward (see the module doc).
    """
    center = 0.5 * (ARC_START + ARC_END)
    chord = ARC_END - ARC_START
    up = np.array([0.0, 0.0, 1.0])
    perp = up - (up @ chord) / (chord @ chord) * chord
    via = center + 0.5 * np.linalg.norm(chord) * perp / np.linalg.norm(perp)
    return sample_arc(ARC_START, via, ARC_END, steps)


def demo_arc_points(steps=50):
    return sample_arc_center(
        DEMO_ARC['center'], DEMO_ARC['axis'], DEMO_ARC['start'], DEMO_ARC['angle'], steps
    )


@dataclass
class PathRun:
    name: str
    points: np.ndarray
    report: PathReport
    verified: np.ndarray  # FK of the chosen joint trajectory (NaN where unreachable)
    solver: str

    @property
    def verified_error(self):
        ok = np.all(np.isfinite(self.verified), axis=1)
        return (
            float(np.max(np.linalg.norm(self.verified[ok] - self.points[ok], axis=1)))
            if np.any(ok)
            else np.nan
        )


def run_path(
    chain,
    name,
    points,
    solver='dual_quaternion',
    R=None,
    jump_threshold=np.radians(10.0),
    fixed_joints=None,
):
    """
    Solve ``points`` (M, 3) m as one batch; follow the closest branch from the zero configuration.

    An arm of six joints or more gets poses with the tool orientation ``R`` (default its
    home orientation); a 3-joint arm gets the points.  ``fixed_joints`` ({name: rad}) is held
    at every step (a 7-joint arm holds one).  A joint step above ``jump_threshold`` (rad) is
    reported as a jump.
    """
    targets = (
        poses_with_orientation(points, chain.home[:3, :3] if R is None else R)
        if chain.n >= 6
        else points
    )
    batch = solve_batch(chain, targets, solver=solver, fixed_joints=fixed_joints)
    report = follow_branches(chain, batch, jump_threshold=jump_threshold)
    verified = np.full_like(points, np.nan)
    ok = np.all(np.isfinite(report.q), axis=1)
    if np.any(ok):
        verified[ok] = chain.fk_position(report.q[ok])
    return PathRun(name, points, report, verified, solver)


def run_experiment(steps=50, solver='dual_quaternion', urdf=URDF):
    chain = load_urdf(urdf)
    return chain, [
        run_path(chain, 'line', sample_polyline(LINE_WAYPOINTS, steps), solver),
        run_path(chain, 'paper_arc', paper_arc_points(steps), solver, ARC_TOOL_R),
        run_path(chain, 'demo_arc', demo_arc_points(steps), solver),
    ]


def orientation_free_reach(chain, points):
    """
    For the paper's arm: say whether each point is out of reach whatever the tool orientation.

    The tool point is ``|tool - w|`` (l3) from the wrist centre w, which is ``|w - D|``
    from the shoulder point D (axes 2 and 3 meet there), and D turns on a
    circle about axis 1.  A point farther than ``|w - D| + l3`` from every point
    of that circle is out of reach for any orientation.  Returns
    ``(nearest distance (M,), reach)``.
    """
    from ..model.families import classify_chain

    fam = classify_chain(chain)
    w, D = fam.wrist_center, fam.point
    reach = np.linalg.norm(w - D) + np.linalg.norm(chain.home[:3, 3] - w)
    k, p = chain.axes[0], chain.points[0]
    rel, reld = points - p, D - p
    h, hd = rel @ k, reld @ k
    rho = np.linalg.norm(rel - h[:, None] * k, axis=1)
    rhod = np.linalg.norm(reld - hd * k)
    return np.hypot(h - hd, rho - rhod), reach


def plot_run(run, out_dir):
    """
    Draw two PNGs per path, like the paper's Figs. 5–8.

    One of the path and the verified path in 3D (mm), one of the joint trajectories.
    """
    from ..plot.backend import pyplot, save_png
    from ..plot.path_figure import draw_joint_trajectories, draw_path_3d

    plt = pyplot()
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    fig = plt.figure(figsize=(6.4, 5.2))
    ax = fig.add_subplot(projection='3d')
    draw_path_3d(
        ax,
        run.points,
        run.verified,
        run.report,
        unit='mm',
        title=f'{run.name}: end-effector path ({run.solver})',
    )
    f1 = out_dir / f'{run.name}_path.png'
    fig.tight_layout()
    save_png(fig, f1, dpi=110)
    plt.close(fig)
    fig, ax = plt.subplots(figsize=(6.4, 4.0))
    draw_joint_trajectories(ax, run.report)
    ax.set_xlabel('control step', fontsize=8)
    ax.set_title(
        f'{run.name}: joint trajectories'
        + (' (red: unreachable)' if run.report.unreachable else ''),
        fontsize=10,
    )
    f2 = out_dir / f'{run.name}_joints.png'
    fig.tight_layout()
    save_png(fig, f2, dpi=110)
    plt.close(fig)
    return [f1, f2]


def main(out_dir, steps=50, solver='dual_quaternion'):
    chain, runs = run_experiment(steps, solver)
    files = []
    for run in runs:
        r = run.report
        print(f'== {run.name} ({len(run.points)} points, solver {run.solver})')
        print('   ' + r.summary().replace('\n', '\n   '))
        if np.isfinite(run.verified_error):
            print(f'   verified path: largest |FK(q) - path| = {run.verified_error:.2e} m')
        if run.report.unreachable:
            d, reach = orientation_free_reach(chain, run.points)
            out = np.flatnonzero(d > reach)
            print(
                f'   with any tool orientation: {out.size} of {len(d)} steps out of reach '
                '(nearest distance from the shoulder circle up to '
                f'{d.max() * 1e3:.1f} mm > reach {reach * 1e3:.1f} mm'
                + (f', steps {out[0]}..{out[-1]})' if out.size else ')')
            )
        files += plot_run(run, out_dir)
    print('wrote ' + ', '.join(str(f) for f in files))
    return runs
