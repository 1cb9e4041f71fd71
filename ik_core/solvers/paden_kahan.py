"""
Solver ``paden_kahan``: geometric decompositions into subproblems.

The lecture *Inverse Kinematics of 3R Robots*, Method 2.

Convention: the POE chain (no D–H); angles are the joint angles themselves.
A revolute joint moves a point on a circle; IK asks where that circle meets
another constraint.  ``r_i`` is a point of axis i, ``ω_i`` its direction,
``p0`` the home tool point, ``p_d`` the target.

3R position IK, by family (:mod:`ik_core.model.families`):

* **axes 1, 2 meet at c** (the 3R lecture's ``custom_3R_new_0``): joints 1 and 2
  fix c, so ``|exp(ξ3θ3) p0 - c| = |p_d - c| = δ`` — PK3 about axis 3 gives
  θ3 (0–2); then ``R(ω1,θ1) R(ω2,θ2) (t - c) = p_d - c`` with
  ``t = exp(ξ3θ3) p0`` is PK2 — two (θ1, θ2) each: up to 4 branches.
* **axes 2, 3 meet at c** (mirrored): joints 2, 3 fix c, so
  ``|exp(-ξ1θ1) p_d - c| = |p0 - c|`` — PK3 about axis 1 on the target gives
  θ1; then PK2 about (ω2, ω3) takes ``p0 - c`` to ``exp(-ξ1θ1) p_d - c``.
* **axes 2 ∥ 3** (planar elbow, direction h): joints 2, 3 keep the height
  ``hᵀx``, so ``hᵀ exp(-ξ1θ1) p_d = hᵀ p0`` — subproblem 4 (circle–plane) gives
  θ1; joint 2 fixes the foot c2 of ``q1 = exp(-ξ1θ1) p_d`` on axis 2, so
  ``|exp(ξ3θ3) p0 - c2| = |q1 - c2|`` is PK3 for θ3, and PK1 about axis 2 takes
  ``exp(ξ3θ3) p0`` to q1 for θ2.

6R with a spherical wrist: :mod:`.spherical_wrist` — the wrist centre by the
3R decomposition above that fits the first three axes (Pieper's quartic
when none does), then PK2 + PK1 for the wrist: up to 8 branches.

Arms with fewer than six joints: :mod:`.planar` (2R and 3R planar: PK3 + PK1) and
:mod:`.yaw_pitch` (a base yaw, three pitch axes and a wrist roll: PK1 or PK2 for the
attitude, subproblem 4 for the yaw, PK3 + PK1 for the elbow); their targets are the
components the arm controls (:mod:`ik_core.short_arms`).  :mod:`.pan_tilt` (2 joints whose axes
are not parallel: subproblem 4, PK1) and :func:`pk_position_roll_4` (4 joints, the tool point on
axis 4: the 3R decomposition above, then PK1 for joint 4) take whole points and poses.

6R with axes 2 ∥ 3 ∥ 4 (the UR family): :mod:`.three_parallel` — θ1 and θ5
by subproblem 4 (axes 5, 6 intersecting) or 6 (not), θ6 by PK1, the planar
elbow by PK3 + PK1: up to 8 branches.

Candidates and flags
--------------------
Position branch ``2j + m`` is the m-th solution of the second subproblem under
the j-th of the first (NaN where absent).  A subproblem that returns one
solution where there are generically two (a tangent or a boundary), without a
free angle, flags the branches under it ``double_root``; a free angle (its
representative 0) flags ``joint{i}_free``.  Subproblem answers that are only
least-squares are kept as candidates (a target just on the workspace boundary
is exact up to rounding) and are judged, like every candidate, by the FK check
in :mod:`ik_core.branches`; the reason says which stage was not exact.

Implementation
--------------
One compiled kernel per family (:func:`intersecting_12_one`,
:func:`intersecting_23_one`, :func:`parallel_23_one` for a point; the
``pk_wrist_*`` kernels put :mod:`.spherical_wrist`'s compiled wrist after
them), each a short chain of subproblem kernels, registered in
:mod:`.registry`.  The chain's constants are packed once
(:func:`position_constants`, layout in the ``_P_*`` indices).
"""

from __future__ import annotations

import math

import numpy as np

from . import pan_tilt, planar, three_parallel, yaw_pitch
from .base import FamilySolver
from .spherical_wrist import (
    spherical_wrist_constants,
    wrist_center_one,
    WRIST_CONSTS,
    wrist_rows,
    wrist_subchain,
)
from ..flags import CHECK_ATTITUDE, CHECK_POINT, CHECK_POSE, DOUBLE_ROOT, joint_free_flag
from ..geometry import perpendicular_unit
from ..geometry.vec3 import add, axpy, dot, mat_vec, norm, rotate, sub, vec_at
from ..model.families import (
    classify_chain,
    GENERIC_3R,
    INTERSECTING_12,
    INTERSECTING_23,
    PAN_TILT,
    PARALLEL_23,
    PLANAR_2R,
    PLANAR_3R,
    POSITION_ROLL_4,
    SHORT_ARMS,
    SPHERICAL_WRIST,
    THREE_PARALLEL,
    YAW_PITCH_4,
)
from ..numerics.jit import kernel
from ..reasons import family_reason
from ..subproblems import (
    pk1_rotate_onto_one,
    pk2_two_axes_one,
    pk3_circle_sphere_one,
    PK_TOL,
    sp4_circle_plane_one,
)

POSITION_FAMILIES = (INTERSECTING_12, INTERSECTING_23, PARALLEL_23)

# layout of position_constants: axes 1–3, their points, the tool point p0, the intersection
# point c (0 for parallel axes 2, 3), then the family's scalar: δ = |p0 - c| (axes 2, 3
# meeting), the height hᵀ(p0 - r1) along the parallel axes 2, 3, else 0
_P_AXES, _P_POINTS, _P_TOOL, _P_C, _P_SCALAR = 0, 9, 18, 21, 24
POSITION_CONSTS = 25

# reason codes of the position kernels (the words, with the detail, are reason_text's)
_PK3_12, _PK2_12, _PK3_23, _PK2_23, _SP4_PAR, _PK3_PAR = 1, 2, 3, 4, 5, 6
REASONS = {
    _PK3_12: 'unreachable: no θ3 puts the tool at distance {0:.6g} m from the intersection of '
    'axes 1 and 2 (PK3 infeasible)',
    _PK2_12: 'unreachable: joints 1 and 2 cannot turn the tool point onto the target (PK2 '
    'infeasible)',
    _PK3_23: 'unreachable: joint 1 cannot bring the target to distance {0:.6g} m from the '
    'intersection of axes 2 and 3 (PK3 infeasible)',
    _PK2_23: 'unreachable: joints 2 and 3 cannot turn the tool point onto the target (PK2 '
    'infeasible)',
    _SP4_PAR: 'unreachable: joint 1 cannot bring the target to the height {0:.6g} m along the '
    'parallel axes 2 and 3 (circle-plane infeasible)',
    _PK3_PAR: "unreachable: the elbow cannot reach the target's distance from axis 2 (PK3 "
    'infeasible)',
}


def reason_text(code, d0, d1):
    """Return the words of a reason code of the position kernels ('' for 0)."""
    return family_reason(REASONS, code, d0, d1)


def position_constants(axes, points, p0, family, c=None):
    """
    Return the packed constants of a 3R decomposition.

    ``POSITION_CONSTS`` floats, ``_P_*`` layout.

    ``axes``, ``points`` (3, 3) of the first three joints, ``p0`` the tool point (the wrist
    centre for a 6R arm), ``family`` one of :data:`POSITION_FAMILIES`, ``c`` its intersection
    point (the intersecting families).
    """
    axes, points, p0 = (np.asarray(a, dtype=float) for a in (axes, points, p0))
    c = np.zeros(3) if c is None else np.asarray(c, dtype=float)
    if family == INTERSECTING_23:
        scalar = float(np.linalg.norm(p0 - c))
    elif family == PARALLEL_23:
        scalar = float(axes[1] @ (p0 - points[0]))
    else:
        scalar = 0.0
    out = np.concatenate([axes[:3].ravel(), points[:3].ravel(), p0, c, [scalar]])
    assert out.shape == (POSITION_CONSTS,)
    return out


@kernel
def _merged(theta_a, theta_b, free):
    """One solution where there are generically two (a tangent or a boundary), no free angle."""
    return theta_a == theta_a and theta_b != theta_b and not free


@kernel
def _clear(out_q, out_flags):
    for k in range(out_q.shape[0]):
        out_flags[k] = 0
        for j in range(out_q.shape[1]):
            out_q[k, j] = np.nan


@kernel
def _put(out_q, out_flags, row, t1, t2, t3, flags):
    out_q[row, 0], out_q[row, 1], out_q[row, 2] = t1, t2, t3
    out_flags[row] = flags


@kernel
def intersecting_12_one(c, p, out_q, out_flags):
    """
    Axes 1, 2 meet at c: PK3 about axis 3 (θ3), then PK2 about axes 1, 2 (θ1, θ2).

    Up to 4 rows of ``out_q`` (4, 3), ``out_flags`` (4,) for the point ``p``; returns
    ``(reason, detail0, detail1)``.
    """
    _clear(out_q, out_flags)
    k1, k2, k3 = vec_at(c, _P_AXES), vec_at(c, _P_AXES + 3), vec_at(c, _P_AXES + 6)
    r3, p0, cc = vec_at(c, _P_POINTS + 6), vec_at(c, _P_TOOL), vec_at(c, _P_C)
    delta = norm(sub(p, cc))
    _, t3a, t3b, exact3, free3 = pk3_circle_sphere_one(k3, sub(p0, r3), sub(cc, r3), delta, PK_TOL)
    base = joint_free_flag(2) if free3 else 0
    merged3 = _merged(t3a, t3b, free3)
    exact2 = False
    for j in range(2):
        t3 = t3a if j == 0 else t3b
        if t3 != t3:
            continue
        t = add(rotate(k3, t3, sub(p0, r3)), r3)
        r = pk2_two_axes_one(k1, k2, sub(t, cc), sub(p, cc), PK_TOL)
        exact2 = exact2 or r[5]
        flags = base | (DOUBLE_ROOT if merged3 or _merged(r[1], r[3], r[6] or r[7]) else 0)
        for m in range(2):
            t1, t2, f1, f2 = (r[1], r[2], r[6], r[7]) if m == 0 else (r[3], r[4], r[8], r[9])
            if t1 == t1:
                _put(
                    out_q,
                    out_flags,
                    2 * j + m,
                    t1,
                    t2,
                    t3,
                    flags | (joint_free_flag(0) if f1 else 0) | (joint_free_flag(1) if f2 else 0),
                )
    if not exact3:
        return _PK3_12, delta, 0.0
    return (0 if exact2 else _PK2_12), 0.0, 0.0


@kernel
def intersecting_23_one(c, p, out_q, out_flags):
    """
    Axes 2, 3 meet at c: PK3 about axis 1 on the target (θ1), then PK2 about axes 2, 3 (θ2, θ3).

    As :func:`intersecting_12_one`.  PK3 gives the turn t with ``R(ω1, t) p_d = q1``: θ1 = -t.
    """
    _clear(out_q, out_flags)
    k1, k2, k3 = vec_at(c, _P_AXES), vec_at(c, _P_AXES + 3), vec_at(c, _P_AXES + 6)
    r1, p0, cc, delta = vec_at(c, _P_POINTS), vec_at(c, _P_TOOL), vec_at(c, _P_C), c[_P_SCALAR]
    _, ta, tb, exact1, free1 = pk3_circle_sphere_one(k1, sub(p, r1), sub(cc, r1), delta, PK_TOL)
    base = joint_free_flag(0) if free1 else 0
    merged1 = _merged(ta, tb, free1)
    exact2 = False
    for j in range(2):
        t = ta if j == 0 else tb
        if t != t:
            continue
        q1 = add(rotate(k1, t, sub(p, r1)), r1)
        r = pk2_two_axes_one(k2, k3, sub(p0, cc), sub(q1, cc), PK_TOL)
        exact2 = exact2 or r[5]
        flags = base | (DOUBLE_ROOT if merged1 or _merged(r[1], r[3], r[6] or r[7]) else 0)
        for m in range(2):
            t2, t3, f2, f3 = (r[1], r[2], r[6], r[7]) if m == 0 else (r[3], r[4], r[8], r[9])
            if t2 == t2:
                _put(
                    out_q,
                    out_flags,
                    2 * j + m,
                    -t,
                    t2,
                    t3,
                    flags | (joint_free_flag(1) if f2 else 0) | (joint_free_flag(2) if f3 else 0),
                )
    if not exact1:
        return _PK3_23, delta, 0.0
    return (0 if exact2 else _PK2_23), 0.0, 0.0


@kernel
def parallel_23_one(c, p, out_q, out_flags):
    """
    Axes 2 ∥ 3: SP4 on the height (θ1), PK3 about axis 3 (θ3), PK1 about axis 2 (θ2).

    As :func:`intersecting_12_one`.  SP4 gives the turn t with ``R(ω1, t) p_d = q1``: θ1 = -t.
    """
    _clear(out_q, out_flags)
    k1, h, k3 = vec_at(c, _P_AXES), vec_at(c, _P_AXES + 3), vec_at(c, _P_AXES + 6)
    r1, r2, r3 = vec_at(c, _P_POINTS), vec_at(c, _P_POINTS + 3), vec_at(c, _P_POINTS + 6)
    p0, height = vec_at(c, _P_TOOL), c[_P_SCALAR]
    _, ta, tb, exact1, free1 = sp4_circle_plane_one(h, k1, sub(p, r1), height, PK_TOL)
    base = joint_free_flag(0) if free1 else 0
    merged1 = _merged(ta, tb, free1)
    exact3 = False
    for j in range(2):
        t = ta if j == 0 else tb
        if t != t:
            continue
        q1 = add(rotate(k1, t, sub(p, r1)), r1)
        c2 = axpy(dot(sub(q1, r2), h), h, r2)  # the foot of q1 on axis 2
        _, t3a, t3b, ex3, free3 = pk3_circle_sphere_one(
            k3, sub(p0, r3), sub(c2, r3), norm(sub(q1, c2)), PK_TOL
        )
        exact3 = exact3 or ex3
        flags = base | (joint_free_flag(2) if free3 else 0)
        flags |= DOUBLE_ROOT if merged1 or _merged(t3a, t3b, free3) else 0
        for m in range(2):
            t3 = t3a if m == 0 else t3b
            if t3 == t3:
                x = add(rotate(k3, t3, sub(p0, r3)), r3)
                t2, _, free2 = pk1_rotate_onto_one(h, sub(x, r2), sub(q1, r2), PK_TOL)
                _put(
                    out_q,
                    out_flags,
                    2 * j + m,
                    -t,
                    t2,
                    t3,
                    flags | (joint_free_flag(1) if free2 else 0),
                )
    if not exact1:
        return _SP4_PAR, height, 0.0
    return (0 if exact3 else _PK3_PAR), 0.0, 0.0


# ------------------------------------------------------------ the registry's family kernels
@kernel
def pk_3r_intersecting_12(consts, target, out_q, out_flags):
    """Family kernel (registry signature): 3R, axes 1 and 2 meeting; the target's translation."""
    p = (target[0, 3], target[1, 3], target[2, 3])
    return intersecting_12_one(consts, p, out_q, out_flags)


@kernel
def pk_3r_intersecting_23(consts, target, out_q, out_flags):
    """Family kernel: 3R, axes 2 and 3 meeting."""
    p = (target[0, 3], target[1, 3], target[2, 3])
    return intersecting_23_one(consts, p, out_q, out_flags)


@kernel
def pk_3r_parallel_23(consts, target, out_q, out_flags):
    """Family kernel: 3R, axes 2 ∥ 3."""
    p = (target[0, 3], target[1, 3], target[2, 3])
    return parallel_23_one(consts, p, out_q, out_flags)


@kernel
def pk_wrist_intersecting_12(consts, target, out_q, out_flags):
    """
    Family kernel: 6R spherical wrist, axes 1 and 2 meeting.

    ``consts``: the wrist's constants, then :func:`position_constants` with the wrist centre as
    the tool point.  Up to 8 rows.
    """
    q3, f3 = np.empty((4, 3)), np.empty(4, dtype=np.int64)
    reason, d0, d1 = intersecting_12_one(
        consts[WRIST_CONSTS:], wrist_center_one(consts, target), q3, f3
    )
    wrist_rows(consts, target, q3, f3, out_q, out_flags)
    return reason, d0, d1


@kernel
def pk_wrist_intersecting_23(consts, target, out_q, out_flags):
    """Family kernel: 6R spherical wrist, axes 2 and 3 meeting (as the 1-2 one)."""
    q3, f3 = np.empty((4, 3)), np.empty(4, dtype=np.int64)
    reason, d0, d1 = intersecting_23_one(
        consts[WRIST_CONSTS:], wrist_center_one(consts, target), q3, f3
    )
    wrist_rows(consts, target, q3, f3, out_q, out_flags)
    return reason, d0, d1


@kernel
def pk_wrist_parallel_23(consts, target, out_q, out_flags):
    """Family kernel: 6R spherical wrist, axes 2 ∥ 3 (as :func:`pk_wrist_intersecting_12`)."""
    q3, f3 = np.empty((4, 3)), np.empty(4, dtype=np.int64)
    reason, d0, d1 = parallel_23_one(
        consts[WRIST_CONSTS:], wrist_center_one(consts, target), q3, f3
    )
    wrist_rows(consts, target, q3, f3, out_q, out_flags)
    return reason, d0, d1


# the position–roll arms (4 joints, the tool point on axis 4): joint 4 leaves the tool point
# where it is, so the first three joints take it to the target's point by the 3R decomposition
# that fits them (above), and then, with R4 = R123ᵀ R_d M_Rᵀ and a unit x4 ⟂ ω4,
# R4 x4 = cos θ4 x4 + sin θ4 (ω4 × x4): θ4 = atan2((ω4 × x4)ᵀ v, x4ᵀ v), v = R123ᵀ R_d M_Rᵀ x4
# (PK1 written out).  A pose the arm cannot take gets candidates the FK check of the whole pose
# refuses.  Constants: the position variant (ROLL_VARIANTS), axes 1-4, x4, ω4 × x4, M_Rᵀ x4,
# then position_constants with the tool point
_R_VARIANT, _R_AXES, _R_X4, _R_W4X4, _R_MX4 = 0, 1, 13, 16, 19
ROLL_CONSTS = 22
ROLL_VARIANTS = {INTERSECTING_12: 0, INTERSECTING_23: 1, PARALLEL_23: 2}


def roll_constants(chain, position_family):
    """Return the roll's constants (``ROLL_CONSTS`` floats) for a position family's variant."""
    w4 = chain.axes[3]
    x4 = perpendicular_unit(w4)
    out = np.concatenate([
        [float(ROLL_VARIANTS[position_family])],
        chain.axes[:4].ravel(),
        x4,
        np.cross(w4, x4),
        chain.home[:3, :3].T @ x4,
    ])
    assert out.shape == (ROLL_CONSTS,)
    return out


@kernel
def pk_position_roll_4(consts, target, out_q, out_flags):
    """
    Family kernel: 4 joints, the tool point on axis 4 (the comment above); up to 4 rows.

    ``consts``: :func:`roll_constants`, then :func:`position_constants` of the first three joints
    with the tool point; the position's reason codes.  The three variants are one kernel.
    """
    q3, f3 = np.empty((4, 3)), np.empty(4, dtype=np.int64)
    pc = consts[ROLL_CONSTS:]
    p = (target[0, 3], target[1, 3], target[2, 3])
    variant = consts[_R_VARIANT]
    if variant == 0.0:
        reason, d0, d1 = intersecting_12_one(pc, p, q3, f3)
    elif variant == 1.0:
        reason, d0, d1 = intersecting_23_one(pc, p, q3, f3)
    else:
        reason, d0, d1 = parallel_23_one(pc, p, q3, f3)
    x4, w4x4 = vec_at(consts, _R_X4), vec_at(consts, _R_W4X4)
    for k in range(4):
        out_flags[k] = f3[k]
        for j in range(3):
            out_q[k, j] = q3[k, j]
        if q3[k, 0] != q3[k, 0]:
            out_q[k, 3] = np.nan
            continue
        v = mat_vec(target, vec_at(consts, _R_MX4))  # R_d M_Rᵀ x4, then R123ᵀ: joint 1 first
        for j in range(3):
            v = rotate(vec_at(consts, _R_AXES + 3 * j), -q3[k, j], v)
        out_q[k, 3] = math.atan2(dot(v, w4x4), dot(v, x4))
    return reason, d0, d1


class PadenKahanSolver(FamilySolver):
    """Paden–Kahan decompositions: 3R position IK; 6R pose IK (spherical wrist, three parallel)."""

    name = 'paden_kahan'

    def target_kind(self, chain):
        if chain.n in (4, 5) or (chain.n == 3 and self.family(chain).name == PLANAR_3R):
            return 'pose'  # the controlled components are read from a pose (ik_core.short_arms)
        return 'pose' if chain.n == 6 else 'point'

    def family(self, chain):
        return classify_chain(chain)

    def support(self, chain):
        fam = self.family(chain)
        if fam.name in SHORT_ARMS or fam.name == PAN_TILT:
            return None
        if fam.name == POSITION_ROLL_4:
            if np.linalg.norm(np.cross(chain.axes[0], chain.axes[1])) < 1e-9 and (
                fam.position == PARALLEL_23
            ):
                return 'axes 1, 2 and 3 are parallel: the tool point moves in a plane'
            return None
        if chain.n == 3:
            if fam.name in POSITION_FAMILIES:
                planar = np.linalg.norm(np.cross(chain.axes[0], chain.axes[1])) < 1e-9
                if fam.name == PARALLEL_23 and planar:
                    return 'all three axes are parallel: the position workspace is planar'
                return None
            return (
                f'{fam.reason}; paden_kahan needs axes 1 and 2 or axes 2 and 3 to intersect, '
                'or axes 2 and 3 to be parallel'
            )
        if fam.name == THREE_PARALLEL:
            return three_parallel.support(chain, fam)
        if fam.name != SPHERICAL_WRIST:
            return fam.reason
        if any(np.linalg.norm(np.cross(chain.axes[i], chain.axes[i + 1])) < 1e-9 for i in (3, 4)):
            return 'two adjacent wrist axes coincide: the wrist is degenerate'
        if fam.position == GENERIC_3R:
            from .pieper import PieperSolver

            reason = PieperSolver().support(wrist_subchain(chain))
            if reason is not None:
                return (
                    f'the first three axes fit no subproblem decomposition ({fam.reason}) and '
                    f"Pieper's quartic does not apply: {reason}"
                )
        return None

    def model_deviation(self, chain):
        """0 for the decompositions (they run on the chain itself); pieper's for a generic 3R."""
        fam = self.family(chain)
        if chain.n == 6 and fam.name == SPHERICAL_WRIST and fam.position == GENERIC_3R:
            from .pieper import PieperSolver

            return PieperSolver().model_deviation(wrist_subchain(chain))
        return 0.0

    def _plan(self, chain):
        from . import registry as reg
        from .pieper import PieperSolver

        fam = self.family(chain)
        if fam.name in (PLANAR_2R, PLANAR_3R):
            two = fam.name == PLANAR_2R
            return reg.KernelPlan(
                reg.PLANAR_2R if two else reg.PLANAR_3R,
                planar.planar_constants(chain),
                2,
                planar.reason_text,
                CHECK_POINT if two else CHECK_POSE,
            )
        if fam.name == PAN_TILT:
            return reg.KernelPlan(
                reg.PAN_TILT_2R,
                pan_tilt.pan_tilt_constants(chain),
                2,
                pan_tilt.reason_text,
                CHECK_POINT,
            )
        if fam.name == POSITION_ROLL_4:
            consts = np.concatenate([
                roll_constants(chain, fam.position),
                position_constants(
                    chain.axes[:3], chain.points[:3], chain.home[:3, 3], fam.position, fam.point
                ),
            ])
            return reg.KernelPlan(reg.POSITION_ROLL_4, consts, 4, reason_text, CHECK_POSE)
        if fam.name in SHORT_ARMS:  # the yaw-pitch arms
            four = fam.name == YAW_PITCH_4
            return reg.KernelPlan(
                reg.YAW_PITCH_4 if four else reg.YAW_PITCH_5,
                yaw_pitch.yaw_pitch_constants(chain),
                4 if four else 8,
                yaw_pitch.reason_text,
                CHECK_ATTITUDE,
            )
        if chain.n == 3:
            code = {
                INTERSECTING_12: reg.PK_3R_INTERSECTING_12,
                INTERSECTING_23: reg.PK_3R_INTERSECTING_23,
                PARALLEL_23: reg.PK_3R_PARALLEL_23,
            }[fam.position]
            consts = position_constants(
                chain.axes, chain.points, chain.home[:3, 3], fam.position, fam.point
            )
            return reg.KernelPlan(code, consts, 4, reason_text)
        if fam.name == THREE_PARALLEL:
            return three_parallel.kernel_plan(chain, fam)
        if fam.position == GENERIC_3R:
            return PieperSolver().kernel_plan(chain)  # pieper's wrist centre, then the same wrist
        code = {
            INTERSECTING_12: reg.PK_WRIST_INTERSECTING_12,
            INTERSECTING_23: reg.PK_WRIST_INTERSECTING_23,
            PARALLEL_23: reg.PK_WRIST_PARALLEL_23,
        }[fam.position]
        sub = wrist_subchain(chain)
        position = position_constants(
            sub.axes, sub.points, sub.home[:3, 3], fam.position, fam.point
        )
        consts = spherical_wrist_constants(chain, position, fam.wrist_center)
        return reg.KernelPlan(code, consts, 8, reason_text)
