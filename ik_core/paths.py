"""
Layer 5 of ik_core: Cartesian paths and branch continuity along them.

Sampling (metres, base frame):

* :func:`sample_line` / :func:`sample_polyline`: ``steps`` equal parts per
  segment (the dual-quaternion paper uses 50 "control steps"), i.e. ``steps + 1`` points per
  segment, shared corners counted once; or, with ``per_segment=False``,
  ``steps`` equal arc lengths over the whole polyline.
  :func:`sample_polyline_poses` adds orientations by SLERP (the robotics cheat sheet).
* :func:`sample_arc`: the circle through start, via and end, from start
  through via to end, in equal angles (equal arc length);
  :func:`sample_arc_center`: centre, axis (right-handed), start point, angle.

Continuity (:func:`follow_branches`): the path is solved as one batch; at
each step the branch closest to the previous step's is chosen, by the same
distance as single targets (:func:`ik_core.branches.joint_distance`: wrapped
for continuous joints, plain for joints with limits); a step's size is its
largest per-joint change; the first step's closest to ``start_q``
(default the zero configuration).  Nothing is hidden: the report lists the
unreachable steps with their reasons, steps where the branch count changes,
joint jumps above ``jump_threshold`` rad, and the steps whose chosen
configuration is near-singular (smallest singular value of the Jacobian —
position rows for point targets — below ``singular_threshold``).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from .branch_following import follow_closest
from .branches import continuous_joints


def sample_line(start, end, steps=50):
    """Return ``steps + 1`` points from start to end, equally spaced."""
    start, end = np.asarray(start, dtype=float), np.asarray(end, dtype=float)
    mu = np.linspace(0.0, 1.0, steps + 1)[:, None]
    return (1.0 - mu) * start + mu * end


def polyline_parameters(points, steps=50, per_segment=True):
    """
    Where the samples of a polyline fall: ``(segment index (M,), fraction along it (M,))``.

    ``per_segment``: ``steps`` equal parts on every segment (the dual-quaternion paper); else
    ``steps`` equal parts of the whole length (equal arc length throughout).
    """
    points = np.asarray(points, dtype=float)
    if points.ndim != 2 or points.shape[0] < 2 or points.shape[1] != 3:
        raise ValueError(f'a polyline needs at least two 3-D points, got shape {points.shape}')
    if not np.all(np.isfinite(points)):
        raise ValueError(f'polyline points must be finite, got {points.tolist()}')
    nseg = points.shape[0] - 1
    if per_segment:
        seg = np.concatenate([np.zeros(1, dtype=int)] + [np.full(steps, i) for i in range(nseg)])
        frac = np.concatenate(
            [np.zeros(1)] + [np.linspace(0, 1, steps + 1)[1:] for _ in range(nseg)]
        )
        return seg, frac
    lengths = np.linalg.norm(np.diff(points, axis=0), axis=1)
    cum = np.concatenate([[0.0], np.cumsum(lengths)])
    s = np.linspace(0.0, cum[-1], steps + 1)
    seg = np.clip(np.searchsorted(cum, s, side='right') - 1, 0, nseg - 1)
    with np.errstate(invalid='ignore', divide='ignore'):
        frac = np.where(lengths[seg] > 0, (s - cum[seg]) / lengths[seg], 0.0)
    return seg, np.clip(frac, 0.0, 1.0)


def sample_polyline(points, steps=50, per_segment=True):
    """Points along the polyline through ``points`` (K, 3); see :func:`polyline_parameters`."""
    points = np.asarray(points, dtype=float)
    seg, frac = polyline_parameters(points, steps, per_segment)
    return points[seg] + frac[:, None] * (points[seg + 1] - points[seg])


def sample_polyline_poses(waypoints, steps=50, per_segment=True):
    """
    Poses along a polyline of waypoint poses (K, 4, 4).

    Positions are interpolated linearly and orientations by SLERP between the
    waypoints' (the robotics cheat sheet: ``T_μ = {R_slerp, t_lerp}``); equal waypoint
    orientations give a held orientation.
    """
    from .geometry import quat_from_matrix, quat_slerp, quat_to_matrix

    waypoints = np.asarray(waypoints, dtype=float)
    seg, frac = polyline_parameters(waypoints[:, :3, 3], steps, per_segment)
    quats = quat_from_matrix(waypoints[:, :3, :3])
    out = np.tile(np.eye(4), (seg.size, 1, 1))
    out[:, :3, 3] = waypoints[seg, :3, 3] + frac[:, None] * (
        waypoints[seg + 1, :3, 3] - waypoints[seg, :3, 3]
    )
    for i, (k, mu) in enumerate(zip(seg, frac)):
        out[i, :3, :3] = quat_to_matrix(quat_slerp(quats[k], quats[k + 1], mu))
    return out


MIN_STAMP_STEP_S = 1e-4  # s from pose stamp to pose stamp: no controller runs faster than 10 kHz
MAX_PATH_DURATION_S = 86400.0  # s from a path's first pose stamp to its last: a day


def times_from_stamps(stamps_ns):
    """
    Return a path's times (s from its first pose) from its pose stamps (M,) in integer nanoseconds.

    Returns None when every stamp is the same (usually all zero: the poses
    carry no times, and the caller's rate decides).  Otherwise the stamps
    must increase strictly, by at least :data:`MIN_STAMP_STEP_S` from pose
    to pose, over at most :data:`MAX_PATH_DURATION_S`; else ``ValueError``
    names the first pose that breaks the rule.  Stamps out of order are
    refused, not replaced by the rate: they are the sender's timing, and
    guessing another one would execute a different motion (a 1.9 s path
    in 0.38 s).
    """
    ns = np.asarray(stamps_ns, dtype=np.int64)
    if ns.size < 2 or np.all(ns == ns[0]):
        return None
    step = np.diff(ns)
    bad = np.flatnonzero(step < int(MIN_STAMP_STEP_S * 1e9))
    if bad.size:
        i = int(bad[0]) + 1
        d = int(step[i - 1]) * 1e-9
        how = 'is not after' if d <= 0 else f'is only {d:.3g} s after'
        raise ValueError(
            f'pose stamps must increase by at least {MIN_STAMP_STEP_S:g} s (10 kHz) '
            f"from pose to pose: pose {i}'s stamp ({_seconds(ns[i])}) {how} "
            f"pose {i - 1}'s ({_seconds(ns[i - 1])})"
        )
    total = (ns[-1] - ns[0]) * 1e-9
    if total > MAX_PATH_DURATION_S:
        raise ValueError(
            f'pose stamps span {total:.6g} s, more than {MAX_PATH_DURATION_S:g} s (a day)'
        )
    return (ns - ns[0]) * 1e-9


def _seconds(ns):
    """Integer nanoseconds as exact seconds text: ``'12.000000250 s'``."""
    sec, nsec = divmod(int(ns), 1_000_000_000)
    return f'{sec}.{nsec:09d} s'


def timestamps(count, rate_hz):
    """``count`` times (s) at ``rate_hz``: 0, 1/rate, 2/rate and so on."""
    if not (rate_hz > 0 and np.isfinite(rate_hz)):
        raise ValueError(f'rate must be a positive number of Hz, got {rate_hz}')
    return np.arange(count) / float(rate_hz)


def continuous_trajectory(q, limits):
    """Joint path (M, n) made continuous in time: continuous joints unwrapped (no ±2π flips)."""
    q = np.array(q, dtype=float)
    cont = continuous_joints(limits)
    if np.any(cont):
        q[:, cont] = np.unwrap(q[:, cont], axis=0)
    return q


def finite_difference_velocities(q, t):
    """
    Joint velocities (M, n) of a joint path q (M, n) at times t (M,).

    Central inside, one-sided at the ends.
    """
    q, t = np.asarray(q, dtype=float), np.asarray(t, dtype=float)
    if q.shape[0] < 2:
        return np.zeros_like(q)
    return np.gradient(q, t, axis=0)


def sample_arc_center(center, axis, start, angle, steps=50):
    """
    Rotate ``start`` about a line from 0 to ``angle`` in equal steps.

    The line passes through ``center`` along the unit vector ``axis``.
    """
    from .geometry import rotate_about_axis, unit_vector

    center = np.asarray(center, dtype=float)
    k = unit_vector(axis, 'arc axis')
    thetas = np.linspace(0.0, angle, steps + 1)
    return (
        rotate_about_axis(
            k, thetas, np.broadcast_to(np.asarray(start, dtype=float) - center, (steps + 1, 3))
        )
        + center
    )


def arc_through(start, via, end):
    """``(center, axis, angle)`` of the circle arc from start through via to end."""
    a, b, c = (np.asarray(x, dtype=float) for x in (start, via, end))
    ab, ac = b - a, c - a
    n = np.cross(ab, ac)
    nn = float(n @ n)
    if nn < 1e-24 * max(ab @ ab, ac @ ac, 1e-300) ** 2:
        raise ValueError(
            f'arc points {a.tolist()}, {b.tolist()}, {c.tolist()} are collinear: no circle '
            'through them'
        )
    center = a + (np.cross(n, ab) * (ac @ ac) + np.cross(ac, n) * (ab @ ab)) / (2.0 * nn)
    axis = n / np.sqrt(nn)

    def ang(p):
        u, v = a - center, p - center
        return np.arctan2(np.cross(u, v) @ axis, u @ v) % (2 * np.pi)

    return center, axis, ang(c) if ang(b) <= ang(c) else ang(c) - 2 * np.pi


def sample_arc(start, via, end, steps=50):
    """
    Return the arc from start through via to end.

    ``steps + 1`` points equally spaced in angle.
    """
    center, axis, angle = arc_through(start, via, end)
    return sample_arc_center(center, axis, start, angle, steps)


def poses_with_orientation(points, R):
    """(M, 4, 4) poses at ``points`` (M, 3) with one held orientation ``R`` (3, 3)."""
    points = np.asarray(points, dtype=float)
    T = np.tile(np.eye(4), (points.shape[0], 1, 1))
    T[:, :3, :3] = R
    T[:, :3, 3] = points
    return T


@dataclass
class PathReport:
    """
    What happened along a path; angles in radians.

    ``q`` (M, n): the chosen branch per step, NaN rows where unreachable;
    ``counts`` (M,); ``unreachable`` [(step, reason)]; ``count_changes``
    [(step, before, after)]; ``jumps`` [(step, rad)] above the threshold;
    ``singular`` [(step, smallest singular value)]; ``steps`` max joint change per step (M,), NaN
    at the first step and around gaps.
    """

    q: np.ndarray
    counts: np.ndarray
    steps: np.ndarray
    chosen: np.ndarray | None = None  # index of the chosen branch per step (-1 where unreachable)
    unreachable: list = field(default_factory=list)
    count_changes: list = field(default_factory=list)
    jumps: list = field(default_factory=list)
    singular: list = field(default_factory=list)
    sigma_min: np.ndarray | None = None
    # rad: largest joint change from ``start_q`` to the first step (not a path jump)
    start_offset: float = float('nan')

    @property
    def largest_step(self):
        """``(step index, rad)`` of the largest joint change between consecutive solved steps."""
        if not np.any(np.isfinite(self.steps)):
            return None, 0.0
        i = int(np.nanargmax(self.steps))
        return i, float(self.steps[i])

    @property
    def continuous(self):
        return not self.unreachable and not self.jumps

    def as_dict(self):
        """Short key/values for diagnostics (angles in degrees)."""
        i, s = self.largest_step
        un = [k for k, _ in self.unreachable]
        return {
            'path_steps': str(len(self.counts)),
            'path_steps_solved': str(int(np.sum(self.counts > 0))),
            'path_unreachable_steps': index_ranges(un),
            'path_unreachable_reason': self.unreachable[0][1] if self.unreachable else '',
            'path_largest_joint_step_deg': f'{np.degrees(s):.4f}'
            + (f' at step {i}' if i is not None else ''),
            'path_jumps': ', '.join(f'{k} ({np.degrees(r):.2f} deg)' for k, r in self.jumps),
            'path_count_changes': ', '.join(f'{k}: {a}->{b}' for k, a, b in self.count_changes),
            'path_singular_steps': index_ranges([k for k, _ in self.singular]),
            'path_start_offset_deg': ''
            if np.isnan(self.start_offset)
            else f'{np.degrees(self.start_offset):.4f}',
        }

    def summary(self, degrees=False):
        """Return the report in lines of text, joint steps in radians (or in degrees)."""

        def angle(rad):
            return f'{np.degrees(rad):.3f} deg' if degrees else f'{rad:.5f} rad'

        i, s = self.largest_step
        lines = [
            f'{len(self.counts)} steps, {int(np.sum(self.counts > 0))} solved, branch counts '
            f'{sorted(set(self.counts.tolist()))}'
        ]
        lines.append(
            f'largest joint step {angle(s)} (at step {i})'
            if i is not None
            else 'no two consecutive steps solved'
        )
        if self.unreachable:
            first, last = self.unreachable[0][0], self.unreachable[-1][0]
            lines.append(
                f'unreachable: {len(self.unreachable)} steps ({first}..{last}); first reason: '
                f'{self.unreachable[0][1]}'
            )
        for step, a, b in self.count_changes:
            lines.append(f'branch count changes at step {step}: {a} -> {b}')
        for step, rad in self.jumps:
            lines.append(f'joint jump at step {step}: {angle(rad)}')
        for step, sv in self.singular:
            lines.append(f'near-singular at step {step}: smallest singular value {sv:.3g}')
        return '\n'.join(lines)


def index_ranges(indices):
    """``[1, 2, 3, 7]`` → ``"1-3, 7"``."""
    out, start, prev = [], None, None
    for k in list(indices) + [None]:
        if start is None:
            start = prev = k
        elif k is not None and k == prev + 1:
            prev = k
        else:
            out.append(f'{start}' if start == prev else f'{start}-{prev}')
            start = prev = k
    return ', '.join(x for x in out if x != 'None')


def follow_branches(
    chain, batch, start_q=None, jump_threshold=np.radians(10.0), singular_threshold=1e-3
):
    """Choose a continuous branch sequence through a solved path (a :class:`BatchSolution`)."""
    from .refine import jacobian_and_pose

    M = len(batch.count)
    n = chain.n
    q = np.empty((M, n))
    steps = np.empty(M)
    chosen = np.empty(M, dtype=np.int64)
    count = np.ascontiguousarray(batch.count, dtype=np.int64)
    start = np.zeros(n) if start_q is None else np.array(start_q, dtype=float).reshape(n)
    offset = follow_closest(
        np.ascontiguousarray(batch.q, dtype=float),
        count,
        start,
        continuous_joints(chain.limits),
        chosen,
        q,
        steps,
    )
    report = PathReport(q, count.copy(), steps, chosen)
    # the move from start_q to the first step is the start offset, not a step of the path
    if start_q is not None:
        report.start_offset = float(offset)
    changed = np.flatnonzero(count[1:] != count[:-1]) + 1
    report.count_changes = [(int(i), int(count[i - 1]), int(count[i])) for i in changed]
    report.unreachable = [(int(i), batch.reasons[i]) for i in np.flatnonzero(count == 0)]
    big = np.flatnonzero(np.nan_to_num(steps, nan=-np.inf) > jump_threshold)
    report.jumps = [(int(i), float(steps[i])) for i in big]
    ok = np.all(np.isfinite(q), axis=1)
    sig = np.full(M, np.nan)
    if np.any(ok):
        J, _ = jacobian_and_pose(chain, q[ok])
        if n < 6:
            J = J[:, :3]
        sig[ok] = np.linalg.svd(J, compute_uv=False)[:, -1]
    report.sigma_min = sig
    report.singular = [
        (int(i), float(sig[i]))
        for i in np.flatnonzero(ok & (sig < singular_threshold * max(chain.scale, 1e-300)))
    ]
    return report
