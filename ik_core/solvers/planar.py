"""
Planar arms: 2R (a point in the plane) and 3R (a point and the tool angle), by PK3 and PK1.

Convention: the POE chain (no D–H), angles are the joint angles; ``r_i`` a point of axis i,
``k_i`` its unit direction, ``n = k_1`` the common direction of the parallel axes, ``s_i =
k_iᵀ n = ±1``, ``p0`` the home tool point, ``R0`` the home tool orientation.  Every link moves
in a plane perpendicular to ``n``, and the last link's orientation is ``R(n, Φ) R0`` with
``Φ = Σ s_i θ_i`` (the lecture's planar elbow: two parallel axes, the 3R lecture "axes 2 ∥ 3").

**Two parallel joints** (:func:`parallel_pair`) take a point x0 to x: joint a fixes the foot
``c_a`` of x on axis a, so ``|R(k_b, θ_b)(x0 - r_b) + r_b - c_a| = |x - c_a|`` is PK3 about
axis b (the elbow: 0, 1 or 2 angles); PK1 about axis a then turns the elbow's point onto x.

* **2R**: the pair (axes 1, 2) takes ``p0`` to the target point: up to 2 branches (elbow up
  and down).  A target at the inner or outer rim of the annulus is one branch (PK3 tangent:
  ``double_root``); with equal links a target on axis 1 leaves θ1 free (``joint1_free``, the
  representative 0).
* **3R**: the tool angle Φ fixes the last link, so the wrist point ``w = p - R(n, Φ)(p0 - w0)``
  (``w0`` the point of axis 3 in the tool's plane) is a 2R problem for axes 1, 2; then
  ``θ3 = s_3 (Φ - s_1 θ1 - s_2 θ2)``: up to 2 branches.  The kernel reads Φ from the target
  pose as the rotation about n closest to ``R_target R0ᵀ`` (exact for the poses the arm can
  take, which is what :mod:`ik_core.short_arms` hands it).

Reason codes: ``PLANAR_PK3`` (the point lies outside the annulus the two links sweep).
"""

from __future__ import annotations

import math

import numpy as np

from ..flags import DOUBLE_ROOT, joint_free_flag
from ..geometry.vec3 import add, axpy, dot, norm, rotate, sub, vec_at
from ..numerics.jit import kernel
from ..reasons import family_reason
from ..subproblems import pk1_rotate_onto_one, pk3_circle_sphere_one, PK_TOL

# constants of the planar kernels: axes 1-3 (axis 3 = axis 2 for 2R), their points, the tool
# point p0, the wrist point w0 (3R: on axis 3 in the tool's plane), the home orientation R0
# (row-major)
_C_AXES, _C_POINTS, _C_TOOL, _C_WRIST, _C_R0 = 0, 9, 18, 21, 24
PLANAR_CONSTS = 33

PLANAR_PK3 = 1
REASONS = {
    PLANAR_PK3: 'unreachable: the point is {0:.6g} m from axis {1:.0f}, outside the annulus the '
    'two links sweep (PK3 infeasible)',
}


def reason_text(code, d0, d1):
    """Return the words of a reason code of the planar kernels ('' for 0)."""
    return family_reason(REASONS, code, d0, d1)


def planar_constants(chain):
    """Return the packed constants (``PLANAR_CONSTS`` floats) of a planar 2R or 3R chain."""
    n = chain.n
    axes = np.vstack([chain.axes, chain.axes[-1:]])[:3]
    points = np.vstack([chain.points, chain.points[-1:]])[:3]
    p0 = chain.home[:3, 3]
    k3, r3 = chain.axes[n - 1], chain.points[n - 1]
    w0 = r3 + k3 * float(k3 @ (p0 - r3))
    out = np.concatenate([axes.ravel(), points.ravel(), p0, w0, chain.home[:3, :3].ravel()])
    assert out.shape == (PLANAR_CONSTS,)
    return out


@kernel
def parallel_pair(ka, ra, kb, rb, x0, x, ja, jb):
    """
    Joints a, b (parallel axes, 0-based indices ``ja``, ``jb``) taking x0 to x: PK3, then PK1.

    Returns ``(ta0, tb0, flags0, ta1, tb1, flags1, exact, distance)``: two (θa, θb) with their
    flag bits (the second NaN when PK3 has one answer), whether PK3 was exact, and the
    distance of x from axis a (for the reason).
    """
    ca = axpy(dot(sub(x, ra), ka), ka, ra)  # the foot of x on axis a
    dist = norm(sub(x, ca))
    _, tba, tbb, exact, free_b = pk3_circle_sphere_one(kb, sub(x0, rb), sub(ca, rb), dist, PK_TOL)
    base = joint_free_flag(jb) if free_b else 0
    if tba == tba and tbb != tbb and not free_b:
        base |= DOUBLE_ROOT  # one elbow angle where there are generically two: stretched or folded
    out = np.full(4, np.nan)
    fl = np.zeros(2, dtype=np.int64)
    # PK1 about axis a from a point of the axis a link length off the plane: its tolerance is
    # relative to the points' distance, so a point on the axis reads as free (θa does not matter)
    ref = axpy(norm(sub(x0, rb)) + norm(sub(rb, ra)), ka, ca)
    for m in range(2):
        tb = tba if m == 0 else tbb
        if tb != tb:
            continue
        y = add(rotate(kb, tb, sub(x0, rb)), rb)
        ta, _, free_a = pk1_rotate_onto_one(ka, sub(y, ref), sub(x, ref), PK_TOL)
        out[2 * m], out[2 * m + 1] = ta, tb
        fl[m] = base | (joint_free_flag(ja) if free_a else 0)
    return out[0], out[1], fl[0], out[2], out[3], fl[1], exact, dist


@kernel
def clear_rows(out_q, out_flags):
    """Every candidate row NaN, every flag 0."""
    for k in range(out_q.shape[0]):
        out_flags[k] = 0
        for j in range(out_q.shape[1]):
            out_q[k, j] = np.nan


@kernel
def planar_2r(consts, target, out_q, out_flags):
    """Family kernel (registry signature): 2R planar, the target's translation; 2 rows (n = 2)."""
    clear_rows(out_q, out_flags)
    k1, k2 = vec_at(consts, _C_AXES), vec_at(consts, _C_AXES + 3)
    r1, r2 = vec_at(consts, _C_POINTS), vec_at(consts, _C_POINTS + 3)
    p = (target[0, 3], target[1, 3], target[2, 3])
    t1a, t2a, fa, t1b, t2b, fb, exact, dist = parallel_pair(
        k1, r1, k2, r2, vec_at(consts, _C_TOOL), p, 0, 1
    )
    out_q[0, 0], out_q[0, 1], out_flags[0] = t1a, t2a, fa
    out_q[1, 0], out_q[1, 1], out_flags[1] = t1b, t2b, fb
    return (0 if exact else PLANAR_PK3), dist, 1.0


@kernel
def tool_angle(consts, target):
    """
    Φ: the rotation about n = k1 closest to ``R_target R0ᵀ`` (atan2 of its sine and cosine).

    For ``M = R_target R0ᵀ``, ``trace(R(n, Φ)ᵀ M) = cos Φ (tr M - nᵀMn) + sin Φ nᵀv + nᵀMn``
    with ``v = (M32 - M23, M13 - M31, M21 - M12)``: largest at ``Φ = atan2(nᵀv, tr M - nᵀMn)``.
    """
    n = vec_at(consts, _C_AXES)
    M = np.zeros((3, 3))
    for i in range(3):
        for j in range(3):
            s = 0.0
            for m in range(3):
                s += target[i, m] * consts[_C_R0 + 3 * j + m]
            M[i, j] = s
    nMn = 0.0
    for i in range(3):
        for j in range(3):
            nMn += n[i] * M[i, j] * n[j]
    v = (M[2, 1] - M[1, 2], M[0, 2] - M[2, 0], M[1, 0] - M[0, 1])
    return math.atan2(dot(n, v), M[0, 0] + M[1, 1] + M[2, 2] - nMn)


@kernel
def planar_3r(consts, target, out_q, out_flags):
    """Family kernel: 3R planar, the target's translation and tool angle; 2 rows (n = 3)."""
    clear_rows(out_q, out_flags)
    n = vec_at(consts, _C_AXES)
    k2, k3 = vec_at(consts, _C_AXES + 3), vec_at(consts, _C_AXES + 6)
    r1, r2 = vec_at(consts, _C_POINTS), vec_at(consts, _C_POINTS + 3)
    p0, w0 = vec_at(consts, _C_TOOL), vec_at(consts, _C_WRIST)
    phi = tool_angle(consts, target)
    p = (target[0, 3], target[1, 3], target[2, 3])
    w = sub(p, rotate(n, phi, sub(p0, w0)))
    t1a, t2a, fa, t1b, t2b, fb, exact, dist = parallel_pair(n, r1, k2, r2, w0, w, 0, 1)
    s2, s3 = dot(k2, n), dot(k3, n)
    for row in range(2):
        t1, t2, f = (t1a, t2a, fa) if row == 0 else (t1b, t2b, fb)
        if t1 == t1:
            out_q[row, 0], out_q[row, 1] = t1, t2
            out_q[row, 2] = s3 * (phi - t1 - s2 * t2)
            out_flags[row] = f
    return (0 if exact else PLANAR_PK3), dist, 1.0
