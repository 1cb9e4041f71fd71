"""
6R arms with three parallel axes 2 ∥ 3 ∥ 4 (the UR family), by subproblems: every branch.

Conventions: the POE chain (:mod:`ik_core.model.chain`), joint angles
themselves, no D–H; ``h_i``, ``r_i`` axis i's unit direction and a point on
it (base frame, zero configuration); ``M = (R_M, t)`` the home tool pose;
the target ``T_d = (R_d, p_d)``; ``R_i = R(h_i, θ_i)``; ``e_i(x) = R_i (x - r_i) + r_i``
the motion of joint i; ``h = h2`` the common direction of axes 2, 3, 4
(``h3``, ``h4`` may be ``±h``).  Metres, radians.

Derivation (in the manner of the 3R lecture's geometric method)
--------------------------------------------------------
FK is ``p_d = e1 e2 e3 e4 e5 e6 (t)`` and ``R_d = R1 R2 R3 R4 R5 R6 R_M``.
Joints 2, 3, 4 turn about parallel lines, so ``R234 = R2 R3 R4`` is a rotation
about ``h`` and ``hᵀ R234 = hᵀ``: they cannot change anything measured
along ``h``.

1. **The offset along h** (position).  Undo joint 1 and project the position
   equation on h: every ``R2, R3, R4`` drops out, and by the orientation
   equation ``hᵀ R5 R6 = hᵀ R1ᵀ R_d R_Mᵀ``::

       hᵀ R1ᵀ (w - r1) = hᵀ (r5 - r1) + hᵀ R5 (r6 - r5),    w = T_d M⁻¹ r6

   (``w`` is where the target puts the point ``r6`` of axis 6.)
2. **The direction along h** (orientation).  Multiply
   ``hᵀ R5 R6 = hᵀ R1ᵀ R_d R_Mᵀ`` by ``h6`` (``R6 h6 = h6``)::

       hᵀ R1ᵀ v = hᵀ R5 h6,    v = R_d R_Mᵀ h6  (axis 6 in the target pose)

3. **θ1 and θ5.**  ``56_intersecting`` (the UR arms): take ``r5 = r6 = c``,
   the point where axes 5 and 6 meet; then (1) has no θ5 in it and is
   subproblem 4 about axis 1 — ``hᵀ R(h1, -θ1)(w - r1) = hᵀ(c - r1)``, up to
   two θ1 — and (2) is subproblem 4 about axis 5 for each θ1, up to two θ5.
   ``56_skew``: (1) and (2) together are subproblem 6 in (-θ1, θ5), up to four
   pairs.  Either way, up to four (θ1, θ5).
4. **θ6** (subproblem 1).  With ``R_w = R1ᵀ R_d R_Mᵀ = R234 R5 R6`` and
   ``R234ᵀ h = h``: ``R6 (R_wᵀ h) = R5ᵀ h``.  Then ``R234 = R_w R6ᵀ R5ᵀ``.
5. **The planar elbow** (subproblems 3 and 1).  With ``y = e5 e6 (t)`` and
   ``q1 = e1⁻¹(p_d)``: ``e2 e3 e4 (y) = e2 e3 (r4) + R234 (y - r4)``, so
   ``e2 e3 (r4) = q4 := q1 - R234 (y - r4)`` — a point moved by two parallel
   axes, as in the 3R parallel-elbow family: with ``c2`` the foot of ``q4`` on
   axis 2, ``|e3(r4) - c2| = |q4 - c2|`` is subproblem 3 about axis 3 (up to
   two θ3), and ``R2 (e3(r4) - r2) = q4 - r2`` subproblem 1 for θ2.
6. **θ4** (subproblem 1): ``R4 = R3ᵀ R2ᵀ R234``, read off on a vector ⟂ h4.

Up to 4 × 2 = 8 branches, each checked by FK in :mod:`ik_core.branches`.

Singular cases (flagged, never dropped)
---------------------------------------
* **Wrist singular**: ``R5 h6 ∥ h`` (θ5 = 0 or π on the UR arms: axis 6
  parallel to axes 2–4).  Step 4 is degenerate: axes 2, 3, 4 and 6 are
  parallel, a planar 4R with one degree of self-motion.  The tool fixes axis
  6, so ``e5(r6)`` is fixed at ``q1w = e1⁻¹(w)`` and the axis-4 point
  ``q4 = q1w - R(h, φ) u`` (``u = e5(r6) - r4``, ``φ`` the angle of ``R234``)
  runs on a circle as φ varies.  The representative is the φ that puts
  ``q4`` at the distance from axis 2 nearest the middle of the elbow's reach,
  ``ρ* = clamp(max(L23, L34), |D - L4|, D + L4)`` (L23, L34 the elbow's
  links, D the distance of q1w from axis 2, L4 = |u⊥|): subproblem 3 about
  h for φ, then θ6 by subproblem 1 from ``R6 = R5ᵀ R234ᵀ R_w``.  So the
  representative exists whenever the pose is reachable at all; flags
  ``joint6_free``, ``wrist_singular``.  It is added wherever axis 6 is within
  ``WRIST_SINGULAR_TOL`` (rad) of parallel to axes 2–4, next to the regular
  branches: near the singularity step 4's θ6 is set by rounding noise, and the
  elbow may not reach what it implies.  On the UR arms the singularity is also
  a tangency of step 3's θ5 (``double_root``).
* **Shoulder singular**: step 3's θ1 subproblem is tangent — ``w`` at the
  distance ``|hᵀ(c - r1)|`` from axis 1 (the shoulder offset, 0.1333 m on the
  UR5e): the two θ1 merge into one, flagged ``double_root``.  When that
  offset is 0 and ``w`` lies on axis 1, (1) holds for every θ1: **θ1 = 0** is
  returned as the representative, flagged ``joint1_free`` (the solutions form
  a curve over θ1; the representative is returned when θ1 = 0 is on it).
  With a nonzero offset, ``w`` on axis 1 is out of reach.  (``56_skew``:
  subproblem 6 reports no free angle; there a tangent or free θ1 is judged
  by the merging of near-equal roots in :mod:`ik_core.branches` only.)
* **Elbow**: a tangent subproblem 3 (the arm stretched or folded) gives one
  θ3, flagged ``double_root``; ``q4`` on axis 2 frees θ2 (``joint2_free``).

Least-squares subproblem answers are kept as candidates and judged by FK,
as in :mod:`.paden_kahan`.

Implementation
--------------
One compiled kernel per variant, :func:`tp_56_intersecting` and :func:`tp_56_skew`
(registered in :mod:`.registry`): step 3 by its subproblem, then
:func:`_branches` for steps 4–6, the rotations applied to vectors (``R_d R_Mᵀ``
as three rows, the others by Rodrigues).  Per (θ1, θ5): two elbow branches with θ6
from step 4 (unless step 4 is degenerate), and, where the wrist is within
``WRIST_SINGULAR_TOL`` of singular, two more with the representative of the
singular case — so a branch is not lost to a θ6 that rounding noise has made
arbitrary.  The candidates are written in that order, (θ1, θ5) slot first, without
gaps (up to 16 rows; the rest NaN).  The chain's constants are packed once
(:func:`three_parallel_constants`, layout in the ``_T_*`` indices).
"""

from __future__ import annotations

import math

import numpy as np

from ..flags import DOUBLE_ROOT, joint_free_flag, WRIST_SINGULAR
from ..geometry import perpendicular_unit
from ..geometry.vec3 import add, axpy, cross, dot, norm, rotate, scale, sub, vec_at
from ..model.families import AXES_56_INTERSECTING
from ..numerics.jit import inline_kernel, kernel
from ..reasons import family_reason
from ..subproblems import (
    pk1_rotate_onto_one,
    pk3_circle_sphere_one,
    PK_TOL,
    sp4_circle_plane_one,
    sp6_two_circles_one,
)

# |R_wᵀh × h6| (the sine of axis 6's angle to axes 2-4) below which the singular representative
# is added
WRIST_SINGULAR_TOL = 1e-7
CANDIDATE_ROWS = 16  # 4 (θ1, θ5) × (2 regular + 2 singular-wrist elbow branches)

# layout of three_parallel_constants: h1..h6, r1..r6 (r5 = r6 = c for 56_intersecting), h (axes
# 2-4), the offset hᵀ(r5 - r1), R_M (row-major), t, u4 ⟂ h4, u6 ⟂ h6, the elbow's middle
# max(L23, L34)
_T_AXES, _T_POINTS, _T_H, _T_OFFSET, _T_MR, _T_MT = 0, 18, 36, 39, 40, 49
_T_U4, _T_U6, _T_MID = 52, 55, 58
TP_CONSTS = 59

# reason codes (the words are reason_text's)
_NO_THETA1, _NO_THETA5, _NO_SP6, _NO_ELBOW = 1, 2, 3, 4
REASONS = {
    _NO_THETA1: 'unreachable: joint 1 cannot bring the point w to the offset {0:.6g} m along axes '
    '2-4 (circle-plane infeasible)',
    _NO_THETA5: 'unreachable: no θ5 gives axis 6 its direction along axes 2-4 (circle-plane '
    'infeasible)',
    _NO_SP6: "unreachable: no (θ1, θ5) gives both the offset along axes 2-4 and axis 6's "
    'direction along them (subproblem 6 has no real root)',
    _NO_ELBOW: 'unreachable: the planar elbow (axes 2, 3) cannot reach the point q4 its wrist '
    'needs (PK3 infeasible)',
}


def reason_text(code, d0, d1):
    """Return the words of a reason code of the three-parallel kernels ('' for 0)."""
    return family_reason(REASONS, code, d0, d1)


def support(chain, family):
    """None if the decomposition applies to this three-parallel chain, else why not."""
    a = chain.axes
    if np.linalg.norm(np.cross(a[0], a[1])) < 1e-9:
        return (
            'axes 1 to 4 are parallel: joint 1 cannot change the offset along them (a planar arm)'
        )
    if np.linalg.norm(np.cross(a[4], a[1])) < 1e-9:
        return (
            'axes 2 to 5 are parallel: the orientation about them is fixed by one sum of '
            'angles (degenerate)'
        )
    if np.linalg.norm(np.cross(a[4], a[5])) < 1e-9:
        return 'axes 5 and 6 are parallel: the wrist is degenerate'
    return None


def three_parallel_constants(chain, family) -> np.ndarray:
    """Return the decomposition's constants for a three-parallel chain (``TP_CONSTS`` floats)."""
    points = chain.points.copy()
    if family.position == AXES_56_INTERSECTING:
        points[4] = points[5] = family.point
    h = chain.axes[1]

    def perp(v):
        return float(np.linalg.norm(v - (v @ h) * h))

    offset = float(h @ (points[4] - points[0]))
    out = np.concatenate(
        [
            chain.axes.ravel(),
            points.ravel(),
            h,
            [offset],
            chain.home[:3, :3].ravel(),
            chain.home[:3, 3],
            perpendicular_unit(chain.axes[3]),
            perpendicular_unit(chain.axes[5]),
            [max(perp(points[2] - points[1]), perp(points[3] - points[2]))],
        ]
    )
    assert out.shape == (TP_CONSTS,)
    return out


def kernel_plan(chain, family):
    """Return the :class:`~ik_core.solvers.registry.KernelPlan` of a three-parallel chain."""
    from .registry import KernelPlan, PK_THREE_PARALLEL_56_INTERSECTING, PK_THREE_PARALLEL_56_SKEW

    code = (
        PK_THREE_PARALLEL_56_INTERSECTING
        if family.position == AXES_56_INTERSECTING
        else PK_THREE_PARALLEL_56_SKEW
    )
    return KernelPlan(code, three_parallel_constants(chain, family), CANDIDATE_ROWS, reason_text)


@inline_kernel
def _axis(c, j):
    return vec_at(c, _T_AXES + 3 * j)


@inline_kernel
def _point(c, j):
    return vec_at(c, _T_POINTS + 3 * j)


@kernel
def _target_rotation(c, target):
    """Return the rows of ``R_d R_Mᵀ`` (three vectors)."""
    m0, m1, m2 = vec_at(c, _T_MR), vec_at(c, _T_MR + 3), vec_at(c, _T_MR + 6)
    d0 = (target[0, 0], target[0, 1], target[0, 2])
    d1 = (target[1, 0], target[1, 1], target[1, 2])
    d2 = (target[2, 0], target[2, 1], target[2, 2])
    return (
        (dot(d0, m0), dot(d0, m1), dot(d0, m2)),
        (dot(d1, m0), dot(d1, m1), dot(d1, m2)),
        (dot(d2, m0), dot(d2, m1), dot(d2, m2)),
    )


@kernel
def _apply(a0, a1, a2, x):
    """Return a x for a matrix given by its rows."""
    return (dot(a0, x), dot(a1, x), dot(a2, x))


@kernel
def _apply_t(a0, a1, a2, x):
    """Aᵀ x for a matrix given by its rows."""
    return axpy(x[2], a2, axpy(x[1], a1, scale(x[0], a0)))


@kernel
def _tangent(theta_a, theta_b, exact, free):
    """
    Tell whether a subproblem with two slots gave one exact, non-free solution.

    Such a solution is two branches merged.
    """
    return theta_a == theta_a and theta_b != theta_b and exact and not free


@kernel
def _theta1_theta5_intersecting(c, w, v, t1, t5, f15):
    """Step 3 for ``56_intersecting``: SP4 about axis 1 (θ1 = -τ), then axis 5; a reason code."""
    h, h1, h5, h6 = vec_at(c, _T_H), _axis(c, 0), _axis(c, 4), _axis(c, 5)
    _, ta, tb, exact1, free1 = sp4_circle_plane_one(
        h, h1, sub(w, _point(c, 0)), c[_T_OFFSET], PK_TOL
    )
    tan1 = _tangent(ta, tb, exact1, free1)
    ok5 = False
    for j in range(2):
        tau = ta if j == 0 else tb
        if tau != tau:
            continue
        f = dot(rotate(h1, tau, v), h)  # hᵀ R1ᵀ v
        _, a5, b5, exact5, free5 = sp4_circle_plane_one(h, h5, h6, f, PK_TOL)
        ok5 = ok5 or exact5
        flags = joint_free_flag(0) if free1 else 0
        flags |= DOUBLE_ROOT if tan1 or _tangent(a5, b5, exact5, free5) else 0
        for m in range(2):
            th5 = a5 if m == 0 else b5
            if th5 == th5:
                t1[2 * j + m], t5[2 * j + m], f15[2 * j + m] = -tau, th5, flags
    if not exact1:
        return _NO_THETA1
    return 0 if ok5 else _NO_THETA5


@kernel
def _theta1_theta5_skew(c, w, v, t1, t5, f15):
    """Step 3 for ``56_skew``: SP6 in (-θ1, θ5), equations (1) and (2) together; a reason code."""
    h, h1, h5, h6 = vec_at(c, _T_H), _axis(c, 0), _axis(c, 4), _axis(c, 5)
    r = sp6_two_circles_one(
        h,
        h,
        h,
        h,
        h1,
        h5,
        sub(w, _point(c, 0)),
        scale(-1.0, sub(_point(c, 5), _point(c, 4))),
        v,
        scale(-1.0, h6),
        c[_T_OFFSET],
        0.0,
        PK_TOL,
    )
    t1[0], t5[0], t1[1], t5[1] = -r[1], r[2], -r[3], r[4]
    t1[2], t5[2], t1[3], t5[3] = -r[5], r[6], -r[7], r[8]
    return 0 if r[9] else _NO_SP6


@kernel
def _elbow(c, pd, th1, th5, th6, a, b, flags, out_q, out_flags, row):
    """
    Run steps 5–6 for one (θ1, θ5, θ6), given ``a = R234 (y - r4)`` and ``b = R234 u4``.

    Writes the elbow's branches (0–2) from ``row`` on; returns ``(next row, PK3 exact)``.
    """
    h1, h2, h3, h4 = _axis(c, 0), _axis(c, 1), _axis(c, 2), _axis(c, 3)
    r1, r2, r3, r4 = _point(c, 0), _point(c, 1), _point(c, 2), _point(c, 3)
    q4 = sub(add(rotate(h1, -th1, sub(pd, r1)), r1), a)  # e1⁻¹(p_d) - R234 (y - r4)
    c2 = axpy(dot(sub(q4, r2), h2), h2, r2)  # the foot of q4 on axis 2
    _, t3a, t3b, exact3, free3 = pk3_circle_sphere_one(
        h3, sub(r4, r3), sub(c2, r3), norm(sub(q4, c2)), PK_TOL
    )
    flags |= joint_free_flag(2) if free3 else 0
    flags |= DOUBLE_ROOT if _tangent(t3a, t3b, exact3, free3) else 0
    u4 = vec_at(c, _T_U4)
    for m in range(2):
        th3 = t3a if m == 0 else t3b
        if th3 != th3:
            continue
        x = add(rotate(h3, th3, sub(r4, r3)), r3)
        th2, _, free2 = pk1_rotate_onto_one(h2, sub(x, r2), sub(q4, r2), PK_TOL)
        r4u4 = rotate(h3, -th3, rotate(h2, -th2, b))  # R4 u4, R4 = R3ᵀ R2ᵀ R234
        th4 = pk1_rotate_onto_one(h4, u4, r4u4, PK_TOL)[0]
        out_q[row, 0], out_q[row, 1], out_q[row, 2] = th1, th2, th3
        out_q[row, 3], out_q[row, 4], out_q[row, 5] = th4, th5, th6
        out_flags[row] = flags | (joint_free_flag(1) if free2 else 0)
        row += 1
    return row, exact3


@kernel
def _branches(c, target, w, t1, t5, f15, out_q, out_flags):
    """
    Run steps 4–6 for every (θ1, θ5) slot.

    Returns the candidate rows and whether some elbow PK3 was exact.
    """
    h, h1, h5, h6 = vec_at(c, _T_H), _axis(c, 0), _axis(c, 4), _axis(c, 5)
    r1, r2, r4, r5, r6 = _point(c, 0), _point(c, 1), _point(c, 3), _point(c, 4), _point(c, 5)
    t_home, u4, u6 = vec_at(c, _T_MT), vec_at(c, _T_U4), vec_at(c, _T_U6)
    a0, a1, a2 = _target_rotation(c, target)
    pd = (target[0, 3], target[1, 3], target[2, 3])
    row = 0
    elbow_ok = False
    for k in range(4):
        th1, th5 = t1[k], t5[k]
        if th1 != th1 or th5 != th5:
            continue
        p6 = _apply_t(a0, a1, a2, rotate(h1, th1, h))  # R_wᵀ h, R_w = R1ᵀ R_d R_Mᵀ
        # step 4: R6 (R_wᵀ h) = R5ᵀ h
        th6, _, free6 = pk1_rotate_onto_one(h6, p6, rotate(h5, -th5, h), PK_TOL)
        if not free6:
            # y = e5 e6 (t), and R234 = R_w R6ᵀ R5ᵀ on y - r4 and u4
            y = add(rotate(h5, th5, add(rotate(h6, th6, sub(t_home, r6)), sub(r6, r5))), r5)
            a = rotate(h5, -th5, sub(y, r4))
            a = rotate(h1, -th1, _apply(a0, a1, a2, rotate(h6, -th6, a)))
            b = rotate(h1, -th1, _apply(a0, a1, a2, rotate(h6, -th6, rotate(h5, -th5, u4))))
            row, ok = _elbow(c, pd, th1, th5, th6, a, b, f15[k], out_q, out_flags, row)
            elbow_ok = elbow_ok or ok
        if norm(cross(p6, h6)) <= WRIST_SINGULAR_TOL:
            # the representative: φ (R234 = R(h, φ)) puts the axis-4 point at ρ* from axis 2
            q1w = add(rotate(h1, -th1, sub(w, r1)), r1)  # e1⁻¹(w)
            u = sub(add(rotate(h5, th5, sub(r6, r5)), r5), r4)  # e5(r6) - r4
            c2 = axpy(dot(sub(q1w, r2), h), h, r2)
            hu = dot(u, h)
            L4, D = norm(axpy(-hu, h, u)), norm(sub(q1w, c2))
            rho = min(max(c[_T_MID], abs(D - L4)), D + L4)
            delta = math.sqrt(rho * rho + hu * hu)
            phi = pk3_circle_sphere_one(h, u, sub(q1w, c2), delta, PK_TOL)[1]
            turned = rotate(h5, -th5, rotate(h, -phi, rotate(h1, -th1, _apply(a0, a1, a2, u6))))
            th6s = pk1_rotate_onto_one(h6, u6, turned, PK_TOL)[0]  # R6 = R5ᵀ R234ᵀ R_w on u6
            y = add(rotate(h5, th5, add(rotate(h6, th6s, sub(t_home, r6)), sub(r6, r5))), r5)
            row, ok = _elbow(
                c,
                pd,
                th1,
                th5,
                th6s,
                rotate(h, phi, sub(y, r4)),
                rotate(h, phi, u4),
                f15[k] | joint_free_flag(5) | WRIST_SINGULAR,
                out_q,
                out_flags,
                row,
            )
            elbow_ok = elbow_ok or ok
    for k in range(row, out_q.shape[0]):
        out_flags[k] = 0
        for j in range(6):
            out_q[k, j] = np.nan
    return elbow_ok


@kernel
def _start(c, target):
    """``w = T_d M⁻¹ r6`` (step 1) and ``v = R_d R_Mᵀ h6`` (step 2), and empty (θ1, θ5) slots."""
    a0, a1, a2 = _target_rotation(c, target)
    pd = (target[0, 3], target[1, 3], target[2, 3])
    w = add(_apply(a0, a1, a2, sub(_point(c, 5), vec_at(c, _T_MT))), pd)
    v = _apply(a0, a1, a2, _axis(c, 5))
    return w, v, np.full(4, np.nan), np.full(4, np.nan), np.zeros(4, dtype=np.int64)


@kernel
def _finish(c, reason, elbow_ok):
    if reason == 0 and not elbow_ok:
        reason = _NO_ELBOW
    return reason, (c[_T_OFFSET] if reason == _NO_THETA1 else 0.0), 0.0


@kernel
def tp_56_intersecting(consts, target, out_q, out_flags):
    """Family kernel (registry signature): axes 2-4 parallel, axes 5 and 6 meeting; 16 rows."""
    w, v, t1, t5, f15 = _start(consts, target)
    reason = _theta1_theta5_intersecting(consts, w, v, t1, t5, f15)
    return _finish(consts, reason, _branches(consts, target, w, t1, t5, f15, out_q, out_flags))


@kernel
def tp_56_skew(consts, target, out_q, out_flags):
    """Family kernel: axes 2-4 parallel, axes 5 and 6 skew (subproblem 6); 16 rows."""
    w, v, t1, t5, f15 = _start(consts, target)
    reason = _theta1_theta5_skew(consts, w, v, t1, t5, f15)
    return _finish(consts, reason, _branches(consts, target, w, t1, t5, f15, out_q, out_flags))
