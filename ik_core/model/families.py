"""
Robot families from the chain's axes: what decides which solver applies.

Families (adjacent-axis relations, see :meth:`Chain.axis_relation`):

======================  ===================================================
``3r_intersecting_12``  3 joints, axes 1 and 2 meet at a point c (a1 = 0)
``3r_intersecting_23``  3 joints, axes 2 and 3 meet at a point c
``3r_parallel_23``      3 joints, axes 2 ∥ 3 (a planar elbow)
``3r_generic``          3 joints, none of the above (Pieper's quartic)
``6r_spherical_wrist``  6 joints, axes 4, 5, 6 meet in one point w; the first
                        three joints (tool point w) form one of the 3R families
``6r_three_parallel``   6 joints, no spherical wrist, axes 2 ∥ 3 ∥ 4 (the UR
                        family); ``position`` is the variant: ``56_intersecting``
                        (axes 5 and 6 meet at ``point``, as on the UR arms) or
                        ``56_skew``
``2r_planar``           2 joints, axes 1 ∥ 2 (distinct lines): a point in the plane
``3r_planar``           3 joints, axes 1 ∥ 2 ∥ 3: a point in the plane and the
                        tool angle about the common direction
``4r_yaw_pitch``        4 joints, axes 2 ∥ 3 ∥ 4 (the pitch axes), axis 1 (the
                        base yaw) perpendicular to them: a point and the
                        approach pitch
``5r_yaw_pitch_roll``   5 joints, the 4-joint family followed by a wrist roll
                        axis 5 perpendicular to the pitch axes: a point, pitch
                        and roll
``2r_pan_tilt``         2 joints, axes 1 and 2 not parallel (a pan–tilt unit;
                        ``point`` where they meet, if they do): a point it
                        reaches
``4r_position_roll``    4 joints (not ``4r_yaw_pitch``), the tool point on axis
                        4, the first three with it one of the first three 3R
                        families (``position``; ``point`` its c): a pose it
                        reaches (yaw–pitch–pitch–roll arms)
``unsupported``         anything else (the reason says what was measured)
======================  ===================================================

The arms with fewer than six joints (the four rows above the last three, :data:`SHORT_ARMS`)
take the components of a target they control (:mod:`ik_core.short_arms`); the pan–tilt and
position–roll arms take whole points and poses, which they reach exactly or not at all.  None
carries ``pairs``: their solvers take them as they are, and the FK check judges every branch.

The first matching row wins (1–2 before 2–3 before parallel; a spherical
wrist before three parallel axes).  Lengths are
compared with ``length_tol`` (default ``1e-9 · chain.scale``), directions
with ``angle_tol`` rad.  :func:`idealize` turns a chain that is *nearly*
of a family (a calibrated URDF whose axes miss by 1e-4 m) into one that is
exactly of it, for solving before refinement on the true chain.
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace

import numpy as np

from .chain import Chain, closest_points_of_lines
from ..geometry import translation

INTERSECTING_12 = '3r_intersecting_12'
INTERSECTING_23 = '3r_intersecting_23'
PARALLEL_23 = '3r_parallel_23'
GENERIC_3R = '3r_generic'
SPHERICAL_WRIST = '6r_spherical_wrist'
THREE_PARALLEL = '6r_three_parallel'
AXES_56_INTERSECTING = '56_intersecting'
AXES_56_SKEW = '56_skew'
PLANAR_2R = '2r_planar'
PLANAR_3R = '3r_planar'
YAW_PITCH_4 = '4r_yaw_pitch'
YAW_PITCH_5 = '5r_yaw_pitch_roll'
SHORT_ARMS = (PLANAR_2R, PLANAR_3R, YAW_PITCH_4, YAW_PITCH_5)
PAN_TILT = '2r_pan_tilt'
POSITION_ROLL_4 = '4r_position_roll'
UNSUPPORTED = 'unsupported'


@dataclass(frozen=True)
class Family:
    """
    A chain's family and the geometry that defines it.

    ``point``: the intersection point c of the defining pair (3R families
    that have one; axes 5 and 6 of a ``56_intersecting`` three-parallel arm);
    ``wrist_center``: w for 6R spherical wrists; ``position``: the family of
    the first three joints (6R spherical wrist), the variant (6R three
    parallel) or ``name`` itself (3R); ``deviation``: how far (m or rad) the chain is from the
    exact family (``relative_deviation``: with lengths relative to the chain's
    size); ``reason``: a sentence of what was measured.
    """

    name: str
    position: str | None
    reason: str
    point: np.ndarray | None = None
    wrist_center: np.ndarray | None = None
    deviation: float = 0.0
    # the (i, j, "intersecting"|"parallel") relations the family relies on
    pairs: tuple = field(default=())
    # the same, lengths divided by the chain's size: the scale-free test of exactness
    relative_deviation: float = 0.0


def _classify_3r(chain: Chain, axes_idx, length_tol, angle_tol):
    i, j, k = axes_idx
    r12 = chain.axis_relation(i, j, tol=length_tol, angle_tol=angle_tol)
    r23 = chain.axis_relation(j, k, tol=length_tol, angle_tol=angle_tol)
    if r12.kind == 'intersecting':
        c = 0.5 * (r12.point_i + r12.point_j)
        return Family(
            INTERSECTING_12,
            INTERSECTING_12,
            f'axes {i + 1} and {j + 1} intersect at {np.round(c, 6).tolist()}',
            point=c,
            deviation=r12.distance,
            pairs=((i, j, 'intersecting'),),
        )
    if r23.kind == 'intersecting':
        c = 0.5 * (r23.point_i + r23.point_j)
        return Family(
            INTERSECTING_23,
            INTERSECTING_23,
            f'axes {j + 1} and {k + 1} intersect at {np.round(c, 6).tolist()}',
            point=c,
            deviation=r23.distance,
            pairs=((j, k, 'intersecting'),),
        )
    if r23.kind == 'parallel':
        return Family(
            PARALLEL_23,
            PARALLEL_23,
            f'axes {j + 1} and {k + 1} are parallel ({r23.distance:.4g} m apart)',
            deviation=r23.angle,
            pairs=((j, k, 'parallel'),),
        )
    # axes 1 ∥ 2 stays generic (Pieper's reduced problem solves it); recorded so that a nearly
    # parallel pair is idealized
    pairs = ((i, j, 'parallel'),) if r12.kind == 'parallel' else ()
    return Family(
        GENERIC_3R,
        GENERIC_3R,
        f'axes {i + 1} and {j + 1} are {r12.distance:.4g} m apart ({r12.kind}), axes {j + 1} and '
        f'{k + 1} are {r23.kind} '
        f'({r23.distance:.4g} m, {np.degrees(r23.angle):.3g} deg)',
        deviation=r12.angle if pairs else 0.0,
        pairs=pairs,
    )


# axes 5, 6 of a three-parallel arm at most this far apart (relative to its size) are idealized as
# intersecting; farther ones are solved as skew
SNAP_56 = 1e-6


def _classify_three_parallel(chain: Chain, r56, length_tol, angle_tol, no_wrist: str) -> Family:
    """
    6R without a spherical wrist (``no_wrist`` says why).

    The three-parallel family, or unsupported.
    """
    r23 = chain.axis_relation(1, 2, tol=length_tol, angle_tol=angle_tol)
    r34 = chain.axis_relation(2, 3, tol=length_tol, angle_tol=angle_tol)
    if r23.kind != 'parallel' or r34.kind != 'parallel':
        return Family(
            UNSUPPORTED,
            None,
            f'6 joints but {no_wrist}, and axes 2, 3, 4 are not parallel with distinct lines '
            f'(axes 2-3 {r23.kind}, '
            f'{np.degrees(r23.angle):.3g} deg; axes 3-4 {r34.kind}, {np.degrees(r34.angle):.3g} '
            'deg)',
        )
    parallel = (
        f'axes 2, 3, 4 are parallel ({r23.distance:.4g} m and {r34.distance:.4g} m apart; no '
        'spherical wrist)'
    )
    pairs = ((1, 2, 'parallel'), (2, 3, 'parallel'))
    dev = max(r23.angle, r34.angle)
    # the skew variant solves axes 5, 6 as they are (subproblem 6): they are snapped to
    # intersecting only when they nearly are, not whenever a loose tolerance taken for axes 2-4
    # would allow it (a model that far off leaves refinement too far to go)
    if r56.kind == 'intersecting' and r56.distance <= max(
        min(length_tol, SNAP_56 * chain.scale), 1e-9 * chain.scale
    ):
        c = 0.5 * (r56.point_i + r56.point_j)
        return Family(
            THREE_PARALLEL,
            AXES_56_INTERSECTING,
            f'{parallel}; axes 5 and 6 intersect at {np.round(c, 6).tolist()}',
            point=c,
            deviation=max(dev, r56.distance),
            pairs=pairs + ((4, 5, 'intersecting'),),
        )
    return Family(
        THREE_PARALLEL,
        AXES_56_SKEW,
        f'{parallel}; axes 5 and 6 are {"skew" if r56.kind == "intersecting" else r56.kind} '
        f'({r56.distance:.4g} m apart)',
        deviation=dev,
        pairs=pairs,
    )


def classify_chain(chain: Chain, length_tol=None, angle_tol=1e-9) -> Family:
    """
    Return the chain's :class:`Family` (see the module table).

    At the default tolerances, once per chain.
    """
    if length_tol is None and angle_tol == 1e-9:
        return chain.cache.once('family', lambda: _classified(chain, None, 1e-9))
    return _classified(chain, length_tol, angle_tol)


def _classified(chain: Chain, length_tol, angle_tol) -> Family:
    fam = _classify(chain, length_tol, angle_tol)
    rel = [
        chain.axis_relation(i, j).distance / chain.scale
        if kind == 'intersecting'
        else chain.axis_relation(i, j).angle
        for i, j, kind in fam.pairs
    ]
    if fam.name == SPHERICAL_WRIST:
        rel.append(_wrist_miss(chain) / chain.scale)
    return replace(fam, relative_deviation=float(max(rel))) if rel else fam


def _wrist_miss(chain):
    """How far apart axis 4 meets axis 5 and axis 6 meets axis 5 (m)."""
    r45, r56 = chain.axis_relation(3, 4), chain.axis_relation(4, 5)
    return float(
        np.linalg.norm(0.5 * (r45.point_i + r45.point_j) - 0.5 * (r56.point_i + r56.point_j))
    )


def _parallel_run(chain, first, last, length_tol, angle_tol):
    """'' if axes ``first`` … ``last`` (0-based) are parallel lines, else what was measured."""
    for i in range(first, last):
        r = chain.axis_relation(i, i + 1, tol=length_tol, angle_tol=angle_tol)
        if r.kind != 'parallel':
            return (
                f'axes {i + 1} and {i + 2} are {r.kind} ({np.degrees(r.angle):.3g} deg, '
                f'{r.distance:.4g} m apart)'
            )
    return ''


# an arm with fewer than six joints this close (rad) to perpendicular axes is most likely a URDF
# whose rpy were rounded (the SO-101 maker's 1.5708 for π/2 is 3.7e-6 rad off)
ROUNDED_RPY = 1e-3


def _rounding_hint(dot):
    """Return a refusal's hint when ``|cos|`` of a nearly perpendicular pair is only rounding."""
    off = float(np.arcsin(min(dot, 1.0)))
    if off > ROUNDED_RPY:
        return ''
    return (
        f', {off:.2g} rad off.  An arm with fewer than six joints is solved only when its axes '
        'match the family to 1e-9 rad, and an off-by-rounding angle like this one usually comes '
        "from a URDF's rpy written with few digits (1.5708 for π/2): write them in full "
        'precision (1.5707963267948966, or π/2 in xacro)'
    )


def _classify_pan_tilt(chain: Chain, not_planar, length_tol, angle_tol) -> Family:
    """Return a 2-joint arm that is not planar (``not_planar`` says why): a pan–tilt unit."""
    r = chain.axis_relation(0, 1, tol=length_tol, angle_tol=angle_tol)
    c = 0.5 * (r.point_i + r.point_j) if r.kind == 'intersecting' else None
    where = (
        f'meet at {np.round(c, 6).tolist()}' if c is not None
        else f'are {r.kind} ({r.distance:.4g} m apart)'
    )
    return Family(PAN_TILT, PAN_TILT, f'axes 1 and 2 {where}: a pan–tilt unit', point=c)


def _classify_position_roll(chain: Chain, not_yaw_pitch, length_tol, angle_tol) -> Family:
    """
    Return the family of a 4-joint arm off the yaw-pitch family (``not_yaw_pitch`` says why).

    Its tool point on axis 4, and the first three joints with that tool point a 3R family of the
    Paden–Kahan decompositions.
    """
    p0 = chain.home[:3, 3]
    off = float(np.linalg.norm(np.cross(p0 - chain.points[3], chain.axes[3])))
    if off > length_tol:
        return Family(
            UNSUPPORTED,
            None,
            f'{not_yaw_pitch}; nor is the tool point on axis 4 ({off:.4g} m from it)',
        )
    sub = Chain(chain.axes[:3], chain.points[:3], translation(p0))
    pos = _classify_3r(sub, (0, 1, 2), length_tol, angle_tol)
    if pos.name == GENERIC_3R:
        return Family(
            UNSUPPORTED,
            None,
            f'{not_yaw_pitch}; the tool point is on axis 4, but the first three axes are no 3R '
            f'decomposition: {pos.reason}',
        )
    return Family(
        POSITION_ROLL_4,
        pos.name,
        f'the tool point is on axis 4; first three: {pos.reason}',
        point=pos.point,
        deviation=pos.deviation,
    )


def _classify_short(chain: Chain, length_tol, angle_tol) -> Family:
    """Return the arms with 2, 4 or 5 joints, and the planar 3R arm (module table)."""
    n = chain.n
    if n in (2, 3):
        why = _parallel_run(chain, 0, n - 1, length_tol, angle_tol)
        if why and n == 2:
            return _classify_pan_tilt(chain, why, length_tol, angle_tol)
        if why:
            return Family(UNSUPPORTED, None, f'{n} joints but not planar: {why}')
        name = PLANAR_2R if n == 2 else PLANAR_3R
        return Family(name, name, f'axes 1 to {n} are parallel: a planar {n}R arm')
    why = _parallel_run(chain, 1, 3, length_tol, angle_tol)
    yaw_dot = abs(float(chain.axes[0] @ chain.axes[1]))
    if not why and yaw_dot > np.sin(angle_tol):
        why = (
            f'axis 1 is not perpendicular to the pitch axes 2, 3, 4 (angle '
            f'{np.degrees(np.arccos(min(yaw_dot, 1.0))):.6g} deg)' + _rounding_hint(yaw_dot)
        )
    if not why and n == 5:
        roll_dot = abs(float(chain.axes[4] @ chain.axes[1]))
        if roll_dot > np.sin(angle_tol):
            why = (
                f'axis 5 is not perpendicular to the pitch axes (angle '
                f'{np.degrees(np.arccos(min(roll_dot, 1.0))):.6g} deg)' + _rounding_hint(roll_dot)
            )
    if why:
        why = (
            f'{n} joints but not a base yaw with parallel pitch axes '
            f'2, 3, 4{" and a wrist roll" if n == 5 else ""}: {why}'
        )
        if n == 4:
            return _classify_position_roll(chain, why, length_tol, angle_tol)
        return Family(UNSUPPORTED, None, why)
    name = YAW_PITCH_4 if n == 4 else YAW_PITCH_5
    what = 'a base yaw and three parallel pitch axes' + (', then a wrist roll' if n == 5 else '')
    return Family(name, name, f'axis 1 is perpendicular to the parallel axes 2, 3, 4: {what}')


def _classify(chain: Chain, length_tol, angle_tol) -> Family:
    length_tol = 1e-9 * chain.scale if length_tol is None else length_tol
    if chain.n in (2, 4, 5):
        return _classify_short(chain, length_tol, angle_tol)
    if chain.n == 3:
        if not _parallel_run(chain, 0, 2, length_tol, angle_tol):
            return _classify_short(chain, length_tol, angle_tol)
        return _classify_3r(chain, (0, 1, 2), length_tol, angle_tol)
    if chain.n == 6:
        r45 = chain.axis_relation(3, 4, tol=length_tol, angle_tol=angle_tol)
        r56 = chain.axis_relation(4, 5, tol=length_tol, angle_tol=angle_tol)
        if r45.kind != 'intersecting' or r56.kind != 'intersecting':
            why = (
                f'axes 4, 5, 6 do not meet in one point (axes 4-5 {r45.kind}, {r45.distance:.4g} '
                'm apart; '
                f'axes 5-6 {r56.kind}, {r56.distance:.4g} m apart)'
            )
            return _classify_three_parallel(chain, r56, length_tol, angle_tol, why)
        w45, w56 = 0.5 * (r45.point_i + r45.point_j), 0.5 * (r56.point_i + r56.point_j)
        miss = float(np.linalg.norm(w45 - w56))
        if miss > length_tol:
            why = (
                f'axes 4, 5, 6 do not meet in one point (axis 4 meets 5 and 6 meets 5 {miss:.4g} '
                'm apart)'
            )
            return _classify_three_parallel(chain, r56, length_tol, angle_tol, why)
        w = 0.5 * (w45 + w56)
        sub = Chain(chain.axes[:3], chain.points[:3], translation(w))
        pos = _classify_3r(sub, (0, 1, 2), length_tol, angle_tol)
        dev = max(r45.distance, r56.distance, miss, pos.deviation)
        return Family(
            SPHERICAL_WRIST,
            pos.name,
            f'axes 4, 5, 6 meet at w = {np.round(w, 6).tolist()} (spherical wrist); first three: '
            f'{pos.reason}',
            point=pos.point,
            wrist_center=w,
            deviation=dev,
            pairs=pos.pairs + ((3, 4, 'intersecting'), (4, 5, 'intersecting')),
        )
    return Family(
        UNSUPPORTED,
        None,
        f'{chain.n} joints: the analytic families are 2R and 3R '
        'planar, 3R position, the 4- and 5-joint yaw-pitch arms and 6R with a spherical '
        'wrist or three parallel axes',
    )


def idealize(chain: Chain, family: Family) -> Chain:
    """
    Return a copy of ``chain`` made exactly of ``family`` (found with a loose tolerance).

    Intersecting pairs: the second axis is moved along the common normal onto
    the first (for a spherical wrist, axes 4–6 are moved to pass through w;
    for a three-parallel arm, axis 6 onto axis 5).
    Parallel pairs: the second axis direction is set to ±the first.  Home pose,
    names and limits are kept.
    """
    axes = chain.axes.copy()
    points = chain.points.copy()
    for i, j, kind in family.pairs:
        if i >= 3 and family.wrist_center is not None:
            continue  # spherical-wrist axes: below
        if kind == 'parallel':
            axes[j] = axes[i] * np.sign(axes[i] @ axes[j])
        else:
            ci, cj, _ = closest_points_of_lines(points[i], axes[i], points[j], axes[j])
            points[j] = points[j] + (ci - cj)
    if family.wrist_center is not None:
        points[3:6] = family.wrist_center
    return Chain(
        axes,
        points,
        chain.home,
        joint_names=chain.joint_names,
        limits=chain.limits,
        base_link=chain.base_link,
        tip_link=chain.tip_link,
        name=chain.name,
    )
