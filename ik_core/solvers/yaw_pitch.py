"""
4- and 5-joint arms: a base yaw, three parallel pitch axes and (5 joints) a wrist roll.

Convention: the POE chain (no D–H), angles are the joint angles; ``k_i``, ``r_i`` axis i's unit
direction and a point on it, ``n = k_2`` the direction of the pitch axes (``s_i = k_iᵀ n =
±1``), ``k_1 ⟂ n`` the base axis, ``k_5 ⟂ n`` the roll axis, ``p0``, ``R0`` the home tool point
and orientation.  The tool's orientation is

    R = R(k1, θ1) R(n, φ) [R(k5, θ5)] R0,    φ = θ2 + s3 θ3 + s4 θ4

(rotations about parallel axes add).  What the arm controls besides the point is the tool's
*attitude*: the base axis seen from the tool, ``a = Rᵀ k1`` (an aircraft's roll and pitch are
the gravity direction in its body frame).  A 4-joint arm sets one angle of it (the pitch φ; a
stays in the plane perpendicular to ``R0ᵀ n``), a 5-joint arm both (pitch and roll); the yaw
about k1 is what the point leaves.  Every branch is a composition of subproblems (the 3R lecture's
PK1-PK3 and subproblem 4):

1. **Attitude.**  ``R(n, φ) [R(k5, θ5)] R0 a = k1``.  4 joints: PK1 about n gives φ.  5 joints:
   PK2 about (n, k5) gives two (φ, θ5); with the roll axis along ``R0 a`` (the tool's roll axis
   vertical) θ5 is free (``joint5_free``, the representative 0).
2. **Base yaw.**  The last link is fixed up to the yaw: the wrist point (axis 4's ``r4``) is
   ``w = p - R(k1, θ1) u`` with ``u = R(n, φ)(x - r4)``, ``x = p0`` (4 joints) or the home tool
   point turned by θ5 about axis 5.  Joints 2-4 keep the height along n, so
   ``nᵀ R(k1, -θ1)(p - r1) = nᵀ(r4 - r1) + nᵀu`` — subproblem 4 gives θ1: two (the arm facing
   the target and reaching back over the base), one tangent (a lateral offset equal to the
   target's distance from the base axis: ``double_root``), or, for a target on the base axis,
   a free θ1 (``joint1_free``, the representative 0).
3. **Elbow.**  ``R(k1, -θ1)(w - r1) + r1`` is where joints 2, 3 must take ``r4``: PK3 about axis
   3 then PK1 about axis 2 (:func:`~ik_core.solvers.planar.parallel_pair`; a stretched or
   folded elbow is one root, ``double_root``), and ``θ4 = s4 (φ - θ2 - s3 θ3)``.

Up to 4 branches (4 joints: row ``2j + m``, base root j, elbow root m) or 8 (5 joints: row
``4i + 2j + m``, attitude root i).
"""

from __future__ import annotations

import numpy as np

from .planar import clear_rows, parallel_pair
from ..flags import DOUBLE_ROOT, joint_free_flag
from ..geometry.vec3 import add, dot, rotate, sub, vec_at
from ..numerics.jit import kernel
from ..reasons import family_reason
from ..subproblems import pk1_rotate_onto_one, pk2_two_axes_one, PK_TOL, sp4_circle_plane_one

# constants: axes 1-5 (axis 5 = axis 4 for 4 joints), their points, p0, R0 (row-major)
_Y_AXES, _Y_POINTS, _Y_TOOL, _Y_R0 = 0, 15, 30, 33
YAW_PITCH_CONSTS = 42

YP_ATTITUDE, YP_BASE, YP_ELBOW = 1, 2, 3
REASONS = {
    YP_ATTITUDE: 'unreachable: the arm cannot take the tool attitude asked (its pitch axes '
    'cannot turn the base axis onto it: PK{0:.0f} infeasible)',
    YP_BASE: "unreachable: no base yaw puts the target in the arm's plane (the target is "
    "nearer the base axis than the arm's {0:.6g} m offset along the pitch axes: "
    'subproblem 4 infeasible)',
    YP_ELBOW: 'unreachable: the elbow cannot reach the wrist point for this pitch ({0:.6g} m '
    'from axis 2, outside the annulus links 2 and 3 sweep: PK3 infeasible)',
}


def reason_text(code, d0, d1):
    """Return the words of a reason code of the yaw-pitch kernels ('' for 0)."""
    return family_reason(REASONS, code, d0, d1)


def yaw_pitch_constants(chain):
    """
    Return the packed constants of a 4- or 5-joint yaw-pitch chain.

    They are a float array of ``YAW_PITCH_CONSTS`` values.
    """
    axes = np.vstack([chain.axes, chain.axes[-1:]])[:5]
    points = np.vstack([chain.points, chain.points[-1:]])[:5]
    out = np.concatenate(
        [axes.ravel(), points.ravel(), chain.home[:3, 3], chain.home[:3, :3].ravel()]
    )
    assert out.shape == (YAW_PITCH_CONSTS,)
    return out


@kernel
def _home_attitude(consts, target):
    """``R0 a``, ``a = R_targetᵀ k1``: the attitude asked, turned back to the home tool frame."""
    k1 = vec_at(consts, _Y_AXES)
    a = (
        target[0, 0] * k1[0] + target[1, 0] * k1[1] + target[2, 0] * k1[2],
        target[0, 1] * k1[0] + target[1, 1] * k1[1] + target[2, 1] * k1[2],
        target[0, 2] * k1[0] + target[1, 2] * k1[1] + target[2, 2] * k1[2],
    )
    r = _Y_R0
    return (
        consts[r] * a[0] + consts[r + 1] * a[1] + consts[r + 2] * a[2],
        consts[r + 3] * a[0] + consts[r + 4] * a[1] + consts[r + 5] * a[2],
        consts[r + 6] * a[0] + consts[r + 7] * a[1] + consts[r + 8] * a[2],
    )


@kernel
def _base_and_elbow(consts, p, phi, x, flags, out_q, out_flags, row0, n_joints, theta5):
    """
    Run steps 2 and 3 for one attitude (φ, and θ5 when ``n_joints`` is 5): rows row0 … row0 + 3.

    Returns ``(base_exact, elbow_exact, offset, distance)``.
    """
    k1, n = vec_at(consts, _Y_AXES), vec_at(consts, _Y_AXES + 3)
    k3, k4 = vec_at(consts, _Y_AXES + 6), vec_at(consts, _Y_AXES + 9)
    r1, r2 = vec_at(consts, _Y_POINTS), vec_at(consts, _Y_POINTS + 3)
    r3, r4 = vec_at(consts, _Y_POINTS + 6), vec_at(consts, _Y_POINTS + 9)
    u = rotate(n, phi, sub(x, r4))
    height = dot(n, sub(r4, r1)) + dot(n, u)
    _, ta, tb, exact1, free1 = sp4_circle_plane_one(n, k1, sub(p, r1), height, PK_TOL)
    base = flags | (joint_free_flag(0) if free1 else 0)
    if ta == ta and tb != tb and not free1:
        base |= DOUBLE_ROOT
    s3, s4 = dot(k3, n), dot(k4, n)
    exact_elbow = False
    dist = 0.0
    for j in range(2):
        t = ta if j == 0 else tb
        if t != t:
            continue
        w = sub(add(rotate(k1, t, sub(p, r1)), r1), u)
        t2a, t3a, fa, t2b, t3b, fb, ex, dist = parallel_pair(n, r2, k3, r3, r4, w, 1, 2)
        exact_elbow = exact_elbow or ex
        for m in range(2):
            t2, t3, f = (t2a, t3a, fa) if m == 0 else (t2b, t3b, fb)
            if t2 != t2:
                continue
            row = row0 + 2 * j + m
            out_q[row, 0], out_q[row, 1], out_q[row, 2] = -t, t2, t3
            out_q[row, 3] = s4 * (phi - t2 - s3 * t3)
            if n_joints == 5:
                out_q[row, 4] = theta5
            out_flags[row] = base | f
    return exact1, exact_elbow, height, dist


@kernel
def yaw_pitch_4(consts, target, out_q, out_flags):
    """Family kernel (registry signature): the 4-joint arm, point and pitch; 4 rows."""
    clear_rows(out_q, out_flags)
    k1, n = vec_at(consts, _Y_AXES), vec_at(consts, _Y_AXES + 3)
    phi, exact_a, _ = pk1_rotate_onto_one(n, _home_attitude(consts, target), k1, PK_TOL)
    p = (target[0, 3], target[1, 3], target[2, 3])
    ex1, ex2, height, dist = _base_and_elbow(
        consts, p, phi, vec_at(consts, _Y_TOOL), 0, out_q, out_flags, 0, 4, 0.0
    )
    if not exact_a:
        return YP_ATTITUDE, 1.0, 0.0
    if not ex1:
        return YP_BASE, height, 0.0
    return (0 if ex2 else YP_ELBOW), dist, 0.0


@kernel
def yaw_pitch_5(consts, target, out_q, out_flags):
    """Family kernel: the 5-joint arm, point, pitch and roll; 8 rows."""
    clear_rows(out_q, out_flags)
    k1, n = vec_at(consts, _Y_AXES), vec_at(consts, _Y_AXES + 3)
    k5, r5 = vec_at(consts, _Y_AXES + 12), vec_at(consts, _Y_POINTS + 12)
    p0 = vec_at(consts, _Y_TOOL)
    r = pk2_two_axes_one(n, k5, _home_attitude(consts, target), k1, PK_TOL)
    p = (target[0, 3], target[1, 3], target[2, 3])
    any1, any2 = False, False
    height, dist = 0.0, 0.0
    for i in range(2):
        phi, t5, f1, f5 = (r[1], r[2], r[6], r[7]) if i == 0 else (r[3], r[4], r[8], r[9])
        if phi != phi:
            continue
        flags = (joint_free_flag(4) if f5 else 0) | (joint_free_flag(1) if f1 else 0)
        if r[0] == 1 and not (f1 or f5):
            flags |= DOUBLE_ROOT
        x = add(rotate(k5, t5, sub(p0, r5)), r5)
        ex1, ex2, height, dist = _base_and_elbow(
            consts, p, phi, x, flags, out_q, out_flags, 4 * i, 5, t5
        )
        any1 = any1 or ex1
        any2 = any2 or (ex1 and ex2)
    if not r[5]:
        return YP_ATTITUDE, 2.0, 0.0
    if not any1:
        return YP_BASE, height, 0.0
    return (0 if any2 else YP_ELBOW), dist, 0.0
