"""6R arms with three parallel axes 2 ∥ 3 ∥ 4 (the UR family), by subproblems: every branch.

Conventions: the POE chain (:mod:`ik_core.model.chain`), joint angles
themselves, no D–H; ``h_i``, ``r_i`` axis i's unit direction and a point on
it (base frame, zero configuration); ``M = (R_M, t)`` the home tool pose;
the target ``T_d = (R_d, p_d)``; ``R_i = R(h_i, θ_i)``; ``e_i(x) = R_i (x - r_i) + r_i``
the motion of joint i; ``h = h2`` the common direction of axes 2, 3, 4
(``h3``, ``h4`` may be ``±h``).  Metres, radians.

Derivation (in the manner of seed 000's geometric method)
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
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..branches import DOUBLE_ROOT, WRIST_SINGULAR, Candidates, joint_free_flag
from ..geometry import perpendicular_unit, rodrigues, rotate_about_axis
from ..model.families import AXES_56_INTERSECTING
from ..subproblems import pk1_rotate_onto, pk3_circle_sphere, sp4_circle_plane, sp6_two_circles


@dataclass(frozen=True)
class ThreeParallelGeometry:
    """The per-chain constants of the decomposition (module docstring's symbols)."""

    axes: np.ndarray  # (6, 3) h1..h6
    points: np.ndarray  # (6, 3) r1..r6 (r5 = r6 = c for 56_intersecting)
    h: np.ndarray  # common direction of axes 2-4
    intersecting: bool
    offset: float  # hᵀ(r5 - r1): the right side of (1) without the θ5 term
    home_R: np.ndarray
    home_t: np.ndarray
    u4: np.ndarray  # a unit vector ⟂ h4, to read θ4 off
    u6: np.ndarray  # a unit vector ⟂ h6, to read θ6 off at the wrist singularity
    elbow_mid: float  # max(L23, L34): the middle of the elbow's reach (distance of the axis-4 point from axis 2)


WRIST_SINGULAR_TOL = 1e-7  # |R_wᵀh × h6| (the sine of axis 6's angle to axes 2-4) below which the singular representative is added


def geometry(chain, family) -> ThreeParallelGeometry:
    """The decomposition's constants for a chain of the three-parallel family."""
    points = chain.points.copy()
    intersecting = family.position == AXES_56_INTERSECTING
    if intersecting:
        points[4] = points[5] = family.point
    h = chain.axes[1]
    perp = lambda v: float(np.linalg.norm(v - (v @ h) * h))  # noqa: E731
    return ThreeParallelGeometry(chain.axes, points, h, intersecting, float(h @ (points[4] - points[0])), chain.home[:3, :3], chain.home[:3, 3],
                                 perpendicular_unit(chain.axes[3]), perpendicular_unit(chain.axes[5]),
                                 max(perp(points[2] - points[1]), perp(points[3] - points[2])))


def support(chain, family):
    """None if the decomposition applies to this three-parallel chain, else why not."""
    a = chain.axes
    if np.linalg.norm(np.cross(a[0], a[1])) < 1e-9:
        return "axes 1 to 4 are parallel: joint 1 cannot change the offset along them (a planar arm)"
    if np.linalg.norm(np.cross(a[4], a[1])) < 1e-9:
        return "axes 2 to 5 are parallel: the orientation about them is fixed by one sum of angles (degenerate)"
    if np.linalg.norm(np.cross(a[4], a[5])) < 1e-9:
        return "axes 5 and 6 are parallel: the wrist is degenerate"
    return None


def _rot_rows(axis, theta, v):
    return rotate_about_axis(axis, theta, v)


def _tangent(theta2slots, exact, free):
    """A subproblem with two slots gave one exact, non-free solution: two branches merged."""
    return np.isfinite(theta2slots[:, 0]) & np.isnan(theta2slots[:, 1]) & exact & ~free


def theta1_theta5(g: ThreeParallelGeometry, w, v):
    """Step 3: up to four (θ1, θ5) per target: (N, 4) each, flags (N, 4) and stage reasons."""
    N = w.shape[0]
    h, h1, h5, h6 = g.h, g.axes[0], g.axes[4], g.axes[5]
    r1 = g.points[0]
    t1 = np.full((N, 4), np.nan)
    t5 = np.full((N, 4), np.nan)
    flags = np.zeros((N, 4), dtype=np.int64)
    if g.intersecting:
        s1 = sp4_circle_plane(h, h1, w - r1, g.offset)  # R(h1, τ) with τ = -θ1
        tan1 = _tangent(s1.theta, s1.exact, s1.free)
        ok5 = np.zeros(N, dtype=bool)
        for j in range(2):
            tau = s1.theta[:, j]
            has = np.isfinite(tau)
            f = _rot_rows(h1, np.nan_to_num(tau), v) @ h
            s5 = sp4_circle_plane(h, h5, h6, f)
            ok5 |= has & s5.exact
            tan5 = _tangent(s5.theta, s5.exact, s5.free)
            for m in range(2):
                k = 2 * j + m
                use = has & np.isfinite(s5.theta[:, m])
                t1[use, k] = -tau[use]
                t5[use, k] = s5.theta[use, m]
                flags[use, k] |= np.where(s1.free[use], joint_free_flag(0), 0) | np.where(tan1[use] | tan5[use], DOUBLE_ROOT, 0)
        no1 = f"joint 1 cannot bring the point w to the offset {g.offset:.6g} m along axes 2-4 (circle-plane infeasible)"
        no5 = "no θ5 gives axis 6 its direction along axes 2-4 (circle-plane infeasible)"
        reasons = ["" if a and b else (no1 if not a else no5) for a, b in zip(s1.exact.tolist(), ok5.tolist())]
        return t1, t5, flags, reasons
    r5, r6 = g.points[4], g.points[5]
    s = sp6_two_circles(h, h, h, h, h1, h5, w - r1, -(r6 - r5), v, -h6, g.offset, 0.0)
    t1[:] = -s.theta1
    t5[:] = s.theta2
    reasons = ["" if ok else "no (θ1, θ5) gives both the offset along axes 2-4 and axis 6's direction along them (subproblem 6 has no real root)"
               for ok in s.exact.tolist()]
    return t1, t5, flags, reasons


def singular_wrist_rotation(g: ThreeParallelGeometry, q1w, R5, Rw):
    """The representative ``(R234, θ6)`` at a singular wrist (module docstring): φ by PK3 about h, θ6 by PK1."""
    h, r2, r4 = g.h, g.points[1], g.points[3]
    u = np.einsum("nij,j->ni", R5, g.points[5] - g.points[4]) + g.points[4] - r4  # e5(r6) - r4
    c2 = r2 + ((q1w - r2) @ h)[:, None] * h
    hu = u @ h
    L4 = np.linalg.norm(u - hu[:, None] * h, axis=1)
    D = np.linalg.norm(q1w - c2, axis=1)
    rho = np.clip(g.elbow_mid, np.abs(D - L4), D + L4)
    phi = pk3_circle_sphere(h, u, q1w - c2, np.sqrt(rho**2 + hu**2)).theta[:, 0]  # |R(h, φ) u - (q1w - c2)| = δ
    R234 = rodrigues(h, phi)
    R6 = np.einsum("nji,nkj->nik", R5, R234) @ Rw  # R5ᵀ R234ᵀ R_w
    return R234, pk1_rotate_onto(g.axes[5], g.u6, R6 @ g.u6).theta


def _elbow(g: ThreeParallelGeometry, th1, th5, th6, R1, R5, R234, pd):
    """Steps 5–6 for rows with known θ1, θ5, θ6 and R234: (q (n, 2, 6), flags (n, 2), exact (n,))."""
    h1, h2, h3, h4, h5, h6 = g.axes
    r1, r2, r3, r4, r5, r6 = g.points
    n = th1.shape[0]
    R6 = rodrigues(h6, th6)
    y = np.einsum("nij,nj->ni", R5, np.einsum("nij,j->ni", R6, g.home_t - r6) + r6 - r5) + r5  # e5 e6 (t)
    q1 = np.einsum("nji,nj->ni", R1, pd - r1) + r1  # e1⁻¹(p_d)
    q4 = q1 - np.einsum("nij,nj->ni", R234, y - r4)
    c2 = r2 + ((q4 - r2) @ h2)[:, None] * h2
    s3 = pk3_circle_sphere(h3, r4 - r3, c2 - r3, np.linalg.norm(q4 - c2, axis=1))
    tan3 = _tangent(s3.theta, s3.exact, s3.free)
    th3 = s3.theta.T.ravel()  # both elbow slots as one batch of 2n rows: slot m of row i at m·n + i
    use = np.isfinite(th3)
    th3z = np.nan_to_num(th3)
    q4_2, R234_2 = np.tile(q4, (2, 1)), np.tile(R234, (2, 1, 1))
    x = _rot_rows(h3, th3z, r4 - r3) + r3
    s2 = pk1_rotate_onto(h2, x - r2, q4_2 - r2)
    R4 = np.swapaxes(rodrigues(h2, s2.theta) @ rodrigues(h3, th3z), 1, 2) @ R234_2  # R3ᵀ R2ᵀ R234
    th4 = pk1_rotate_onto(h4, g.u4, R4 @ g.u4).theta
    q = np.stack([np.tile(th1, 2), s2.theta, th3, th4, np.tile(th5, 2), np.tile(th6, 2)], axis=1)
    q[~use] = np.nan
    flags = np.where(use, np.tile(np.where(s3.free, joint_free_flag(2), 0) | np.where(tan3, DOUBLE_ROOT, 0), 2)
                     | np.where(s2.free, joint_free_flag(1), 0), 0)
    return q.reshape(2, n, 6).transpose(1, 0, 2), flags.reshape(2, n).T, s3.exact


def candidates(chain, g: ThreeParallelGeometry, targets) -> Candidates:
    """Raw candidates (N, K ≤ 16, 6) for pose targets (N, 4, 4): steps 1–6 of the module docstring.

    Per (θ1, θ5): two elbow branches with θ6 from step 4 (unless step 4 is
    degenerate), and, where the wrist is within ``WRIST_SINGULAR_TOL`` of
    singular, two more with the representative of the singular case — so a
    branch is not lost to a θ6 that rounding noise has made arbitrary.
    All (target, θ1, θ5) rows are solved as one batch.
    """
    N = targets.shape[0]
    h1, h5, h6 = g.axes[0], g.axes[4], g.axes[5]
    r1 = g.points[0]
    Rd, pd = targets[:, :3, :3], targets[:, :3, 3]
    RdM = Rd @ g.home_R.T
    w = np.einsum("nij,j->ni", RdM, g.points[5] - g.home_t) + pd
    v = np.einsum("nij,j->ni", RdM, h6)
    t1, t5, f15, reasons = theta1_theta5(g, w, v)
    q = np.full((N * 4, 4, 6), np.nan)
    flags = np.zeros((N * 4, 4), dtype=np.int64)
    elbow_ok = np.zeros(N * 4, dtype=bool)
    idx = np.flatnonzero(np.isfinite(t1.ravel()) & np.isfinite(t5.ravel()))  # rows (target, slot) = target·4 + slot
    tgt = idx // 4
    if idx.size:
        th1, th5 = t1.ravel()[idx], t5.ravel()[idx]
        R1, R5 = rodrigues(h1, th1), rodrigues(h5, th5)
        Rw = np.einsum("nji,njk->nik", R1, RdM[tgt])  # R1ᵀ R_d R_Mᵀ
        p6 = np.einsum("nji,j->ni", Rw, g.h)  # R_wᵀ h
        s6 = pk1_rotate_onto(h6, p6, np.einsum("nji,j->ni", R5, g.h))  # step 4: R6 (R_wᵀ h) = R5ᵀ h
        generic = ~s6.free
        near = np.linalg.norm(np.cross(p6, h6), axis=1) <= WRIST_SINGULAR_TOL
        for rows, slot, extra in ((generic, 0, 0), (near, 2, joint_free_flag(5) | WRIST_SINGULAR)):
            if not np.any(rows):
                continue
            sel = idx[rows]
            if slot == 0:
                th6 = s6.theta[rows]
                R234 = Rw[rows] @ np.swapaxes(rodrigues(h6, th6), 1, 2) @ np.swapaxes(R5[rows], 1, 2)
            else:
                q1w = np.einsum("nji,nj->ni", R1[rows], w[tgt[rows]] - r1) + r1  # e1⁻¹(w)
                R234, th6 = singular_wrist_rotation(g, q1w, R5[rows], Rw[rows])
            qe, fe, ok = _elbow(g, th1[rows], th5[rows], th6, R1[rows], R5[rows], R234, pd[tgt[rows]])
            q[sel, slot:slot + 2] = qe
            flags[sel, slot:slot + 2] = fe | (f15.ravel()[sel] | extra)[:, None]
            elbow_ok[sel] |= ok
    elbow_ok = elbow_ok.reshape(N, 4).any(axis=1)
    for i in np.flatnonzero(~elbow_ok):
        if not reasons[i]:
            reasons[i] = "the planar elbow (axes 2, 3) cannot reach the point q4 its wrist needs (PK3 infeasible)"
    q, flags = q.reshape(N, 16, 6), flags.reshape(N, 16)
    used = np.any(np.isfinite(q[:, :, 0]), axis=0)  # the singular slots are mostly empty: do not make finalize pay for them
    return Candidates(q[:, used], flags[:, used], ["unreachable: " + r if r else "" for r in reasons])
