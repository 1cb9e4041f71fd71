"""
Solver ``dual_quaternion``: the decomposition of Chen, Zielinska, Wang and Ge.

*Solution of an inverse kinematics problem using dual quaternions*.

Conventions: the POE chain (joint screws ``q̂_i`` by eq. (4), zero pitch);
dual quaternions as in :mod:`ik_core.geometry.dual_quaternions`; for pure
quaternions ``SR{a ∘ b} = -a·b`` and ``VR{a ∘ b} = a × b``.

Families: 3R position IK whose axes 2 and 3 meet at a point D while axis 1
is separate (the paper's "new sub-problem"), and 6R arms with a spherical
wrist whose first three joints are of that kind (the paper's arm, ``dq_6r``).

**Step 1 — wrist centre.**  The last three axes meet at w; the target pose
``q̂_d`` moves the home tool frame ``q̂_M``, so ``P_w = q̂_d q̂_M⁻¹ (w)``
(for the paper's arm ``P_w = P - l3·k6_d``, the paper's ``P - l3 x``).

**Step 2 — the new 3R sub-problem.**  With ``u = A - D`` (A: the home wrist
centre or tool point) and two points ``P_b1, P_b2`` on axis k1, joint 1
keeps the distances ``r1 = |B - P_b1|``, ``r2 = |B - P_b2|`` of the target
B: after joints 3 and 2 the point ``C = D + R2 R3 u`` lies on the circle
``C_y`` where the spheres of eq. (9) meet, and on the sphere ``|x - D| = |u|``
that contains the 2-DOF workspace U.  The three spheres give C (0, 1 or 2
points: trilateration).  Then ``v = C - D`` and the intermediate vector
``t = R3 u = R2⁻¹ v`` (eq. (10)) is, **corrected** from the printed eq. (11)::

    t  = e1 ω3 + e2 ω2 + e3 VR{ω3 ∘ ω2}
    e1 = (SR{ω3∘ω2} SR{ω2∘v} + SR{ω3∘u}) / (SR{ω3∘ω2}² - 1)
    e2 = (SR{ω3∘ω2} SR{ω3∘u} + SR{ω2∘v}) / (SR{ω3∘ω2}² - 1)
    e3 = ±√((|u|² - e1² - e2² + 2 e1 e2 SR{ω3∘ω2}) / |VR{ω3∘ω2}|²)

(the print has e1 twice, uses u where v belongs and v where u does, flips
the sign of the u/v terms, and writes α, β and ``-2αβ SR`` for ``e1, e2,
+2 e1 e2 SR``; derived from ``ω3·t = ω3·u``, ``ω2·t = ω2·v``, ``|t| = |u|``).
θ3 by **corrected** eq. (12), with the projections
``u' = u + SR{ω3∘u} ω3`` and ``t' = t + SR{ω3∘t} ω3`` (the print's minus
sign and its ``t'`` built from θ3 itself are errors)::

    θ3 = atan2(-SR{ω3 ∘ u' ∘ t'}, -SR{u' ∘ t'})

(the print omits both minus signs, which turns the angle by π).  θ2 and θ1
follow from the same formula (the first Paden–Kahan sub-problem in
quaternion form): t onto v about ω2, and C onto B about ω1.

**Step 3 — the wrist.**  The axis k6 must reach its target line:
the special case ``r3 = r4 = 0`` of the new sub-problem, i.e. the same
corrected eq. (11)–(12) about (ω5, ω4) with ``u = ω6`` and ``v`` the
direction of the home k6 line moved by ``q̂_123⁻¹ q̂_d q̂_M⁻¹`` (eq. (6)).
(The difference of the moved points ``w + ω6`` and ``w`` would carry the
position step's residual — how far the wrist centre is from ``P_w`` — into
the wrist angles, 1e-6 rad on a 1000 m arm whose axes 2 and 3 miss by
1e-6 m; a direction does not.)  θ6 from the tool's imaginary
axes (eq. (23)): the tool X line (or Y, whichever is further from k6) moved
by ``q̂_15`` is turned about the moved k6 onto the target's.  Where the wrist
is singular (the moved k6 on k4) θ4 = 0 is returned, flagged
``joint4_free`` and ``wrist_singular``.

Implementation: each family is one compiled kernel doing every step above for one
target — :func:`dq_3r_candidates` (3R, up to 4 rows) and
:func:`dq_spherical_wrist_candidates` (6R, up to 8 rows: position branch k gives
rows 2k, 2k + 1) — registered in :mod:`ik_core.solvers.registry`, which runs them
for one target or, in a ``prange`` loop, a batch.  ``SR{…}`` and ``VR{…}`` (:func:`sr`,
:func:`sr3`, :func:`vr`) are Hamilton products of pure quaternions and the motions of
points and lines products of dual quaternions, by the kernels of :mod:`ik_core.geometry`.
A chain's constants are packed once (:func:`dq_constants`, layout in the ``_C_*`` and
``_S_*`` indices).  :func:`rotation_onto` and :func:`intermediate_vectors` run the kernels
of eq. (12) and eq. (11) over arrays, for tests and pictures.
"""

from __future__ import annotations

import functools
import math

import numpy as np

from .base import FamilySolver
from ..errors import UnsupportedChain
from ..flags import joint_free_flag, WRIST_SINGULAR
from ..geometry import dq_conjugate, dq_from_transform, plucker_line, pure, quat_multiply
from ..geometry.dual_quaternions import (
    dq_conj_one,
    dq_from_screw_one,
    dq_from_transform_one,
    dq_mul_one,
    dq_transform_point_one,
)
from ..geometry.plucker import dq_transform_line_one
from ..geometry.quaternions import pure_one, quat_mul_one
from ..geometry.vec3 import add, cross, div, dot, norm, scale, sub, vec_at
from ..model.families import classify_chain, SPHERICAL_WRIST
from ..numerics.jit import inline_kernel, kernel
from ..reasons import family_reason
from ..subproblems._common import as_batch, sqrt_snapped_one
from ..subproblems.pk2_two_axes import pk2_plane_terms_one

TOL = 1e-9
# eq. (9) and eq. (11) infeasible by less than this (relative, on the squared z and e3) still give
# their closest point as a candidate, judged by the FK check: a target on the workspace boundary of
# a chain solved idealized (axes 2, 3 1e-12 m apart on a 2 cm arm) lies outside the idealized
# workspace by the deviation, and the trilateration near axis 1 magnifies that (z² = -2e-9 r1²):
# 27 of 300 tangent targets had no candidate
NEAR_INFEASIBLE = 1e-6
# the smallest sine of the angle between axes 2 and 3 (and wrist axes 4 and 5) that eq. (11) is
# used with
CONDITION_SIN = 1e-3

# reasons (codes the kernels return; the words are reason_text's)
_C_Y_MISSES, _OUTSIDE_U = 1, 2
REASONS = {
    _C_Y_MISSES: (
        'unreachable: the circle C_y of the target about axis 1 (eq. (9)) misses the '
        'sphere |x - D| = |u| of the 2-DOF workspace: the target is {0:.4g}..{1:.4g} m '
        'from the points D can take, |u| = {2:.4g} m'
    ),
    _OUTSIDE_U: (
        'unreachable: the points of C_y at distance |u| from D lie outside the 2-DOF '
        'workspace U (e3² < 0 in eq. (11))'
    ),
}

# layout of dq_constants: the position step (3R; the first block of the 6R layout too) — axes 1–3,
# P_b1 (the point of axis 1), P_b2 = P_b1 + size·ω1, D, u = A − D, |u| —
_C_W1, _C_W2, _C_W3, _C_PB1, _C_PB2, _C_D, _C_U, _C_UNORM = 0, 3, 6, 9, 12, 15, 18, 21
_C_SIZE = 22
# then for 6R the wrist: the points of axes 2 and 3, axes 4–6, the wrist centre w (= A),
# q̂_M⁻¹ (8), the home k6 line and the home tool line (X or Y) (6 each), and which target
# column (0: X, 1: Y) that tool line is turned onto
_S_P2, _S_P3, _S_W4, _S_W5, _S_W6, _S_A, _S_QM_INV, _S_K6, _S_TOOL, _S_PICK = (
    22,
    25,
    28,
    31,
    34,
    37,
    40,
    48,
    54,
    60,
)
_S_SIZE = 61


def SR(*vectors):
    """Scalar part of the product of pure quaternions ``v1 ∘ v2 ∘ …`` (vectors (…, 3))."""
    out = pure(vectors[0])
    for v in vectors[1:]:
        out = quat_multiply(out, pure(v))
    return out[..., 3]


# ----------------------------------------------------------------------------------- kernels
@kernel
def sr(a, b):
    """``SR{a ∘ b}`` of two pure quaternions (3-tuples): ``-a·b``."""
    return quat_mul_one(pure_one(a), pure_one(b))[3]


@kernel
def sr3(a, b, c):
    """``SR{a ∘ b ∘ c}`` of three pure quaternions (3-tuples): ``-(a × b)·c``."""
    return quat_mul_one(quat_mul_one(pure_one(a), pure_one(b)), pure_one(c))[3]


@kernel
def vr(a, b):
    """``VR{a ∘ b}`` of two pure quaternions (3-tuples): ``a × b``."""
    p = quat_mul_one(pure_one(a), pure_one(b))
    return (p[0], p[1], p[2])


@kernel
def rotation_onto_one(omega, a, b):
    """
    Corrected eq. (12): the angle about unit ω turning a onto b (PK1 in quaternion form).

    3-tuples in; returns ``(θ, free)``, ``free`` where a lies on the axis (θ = 0 then).
    """
    a_p = add(a, scale(sr(omega, a), omega))
    b_p = add(b, scale(sr(omega, b), omega))
    free = norm(a_p) <= TOL * max(norm(a), 1e-300)
    if free:
        return 0.0, True
    return math.atan2(-sr3(omega, a_p, b_p), -sr(a_p, b_p)), False


@kernel
def intermediate_vectors_one(w3, w2, u, v):
    """
    Corrected eq. (11): the two ``t`` with ``R(ω3,·) u = t = R(ω2,·)⁻¹ v`` for one problem.

    3-tuples in; returns ``(t_a, t_b, feasible, tangent)`` (``t_a = t_b`` where e3 snaps to 0).
    Both denominators, ``SR{ω3∘ω2}² - 1`` and ``|VR{ω3∘ω2}|²``, are ``-sin²`` and ``sin²`` of the
    angle between the axes: the solver refuses chains where it is below ``CONDITION_SIN`` (see
    ``_analyse``).  Called with coincident axes anyway (``sin = 0``), t is not determined by
    eq. (11) and the problem is infeasible (t = 0, no division).

    Eq. (11) as corrected: ``e1 = (s SR{ω2∘v} + SR{ω3∘u})/(s² − 1)``,
    ``e2 = (s SR{ω3∘u} + SR{ω2∘v})/(s² − 1)``,
    ``e3² = (|u|² − e1² − e2² + 2 e1 e2 s)/|VR{ω3∘ω2}|²`` with ``s = SR{ω3∘ω2} = −ω3·ω2``.
    These are PK2's α, β, γ² (with ω3·u and ω2·v for k1ᵀq, k2ᵀp), so they are evaluated in PK2's
    stable arrangement (:func:`~ik_core.subproblems.pk2_two_axes.pk2_plane_terms_one`): for axes
    1.8e-3 rad from parallel the formula as written cancelled 1/sin² terms and left angles 2e-6
    rad off.
    """
    s = sr(w3, w2)
    n = vr(w3, w2)
    nn = dot(n, n)
    determined = s * s - 1.0 != 0.0 and nn > 0.0
    uu = dot(u, u)
    e1, e2, e3_sq = 0.0, 0.0, 0.0
    if determined:
        r = math.sqrt(max(uu, 1e-300))
        a_, b_, m_sq = pk2_plane_terms_one(-sr(w3, u) / r, -sr(w2, v) / r, -s, nn)
        e1, e2 = r * a_, r * b_
        e3_sq = uu * (1.0 - m_sq) / nn
    size = max(uu, 1e-300)
    feasible = determined and e3_sq >= -NEAR_INFEASIBLE * size
    e3 = sqrt_snapped_one(e3_sq, size)
    base = add(scale(e1, w3), scale(e2, w2))
    return (add(base, scale(e3, n)), sub(base, scale(e3, n)), feasible, abs(e3_sq) <= TOL * size)


@kernel
def trilaterate_one(c1, r1, c2, r2, c3, r3):
    """
    Return the points at distances r1, r2, r3 from c1, c2, c3 (eq. (9)'s spheres, the workspace's).

    Returns ``(x_a, x_b, feasible)``; the two points coincide when the spheres touch; an
    infeasible problem gives the closest point twice (``feasible`` also when the spheres miss
    by less than ``NEAR_INFEASIBLE``: the FK check judges the candidates).
    """
    d = norm(sub(c2, c1))
    ex = div(sub(c2, c1), d)
    a = sub(c3, c1)
    i = dot(ex, a)
    ey = sub(a, scale(i, ex))
    j = norm(ey)
    ey = div(ey, j)
    ez = cross(ex, ey)
    x = (r1 * r1 - r2 * r2 + d * d) / (2 * d)
    y = (r1 * r1 - r3 * r3 + i * i + j * j - 2 * i * x) / (2 * j)
    z_sq = r1 * r1 - x * x - y * y
    size = max(r1 * r1, 1e-300)
    z = sqrt_snapped_one(z_sq, size)
    base = add(add(c1, scale(x, ex)), scale(y, ey))
    return add(base, scale(z, ez)), sub(base, scale(z, ez)), z_sq >= -NEAR_INFEASIBLE * size


@kernel
def new_subproblem_3r_one(c, B, out_q, out_flags):
    """
    Step 2 (the paper's new 3R sub-problem) for one target point B: rows of ``out_q`` (4, 3).

    ``c``: the position block of :func:`dq_constants`.  Row ``2 jc + m`` is the m-th ``t`` of
    eq. (11) under the jc-th point C of the trilateration (NaN where absent; ``out_flags`` (4,)
    the free joints).  Returns ``(reason, detail0, detail1)``: 0 when there are candidates, else
    a key of :data:`REASONS` (for C_y missing the sphere: the target's nearest and farthest
    distance from the circle that D sweeps about axis 1).
    """
    w1, w2, w3 = vec_at(c, _C_W1), vec_at(c, _C_W2), vec_at(c, _C_W3)
    pb1, D, u = vec_at(c, _C_PB1), vec_at(c, _C_D), vec_at(c, _C_U)
    for s in range(4):
        out_q[s, 0] = out_q[s, 1] = out_q[s, 2] = np.nan
        out_flags[s] = 0
    r1, r2 = norm(sub(B, pb1)), norm(sub(B, vec_at(c, _C_PB2)))
    C_a, C_b, ok_c = trilaterate_one(pb1, r1, vec_at(c, _C_PB2), r2, D, c[_C_UNORM])
    any_t = False
    for jc in range(2):
        C = C_a if jc == 0 else C_b
        v = sub(C, D)
        t_a, t_b, ok_t, _ = intermediate_vectors_one(w3, w2, u, v)
        if not (ok_c and ok_t):
            continue
        any_t = True
        th1, f1 = rotation_onto_one(w1, sub(C, pb1), sub(B, pb1))
        for m in range(2):
            t = t_a if m == 0 else t_b
            th3, f3 = rotation_onto_one(w3, u, t)
            th2, f2 = rotation_onto_one(w2, t, v)
            s = 2 * jc + m
            out_q[s, 0], out_q[s, 1], out_q[s, 2] = th1, th2, th3
            out_flags[s] = (
                (joint_free_flag(0) if f1 else 0)
                | (joint_free_flag(1) if f2 else 0)
                | (joint_free_flag(2) if f3 else 0)
            )
    if any_t:
        return 0, 0.0, 0.0
    if ok_c:
        return _OUTSIDE_U, 0.0, 0.0
    # the target's and D's axial coordinates and distances from axis 1
    rel_b, rel_d = sub(B, pb1), sub(D, pb1)
    h_b, h_d = dot(rel_b, w1), dot(rel_d, w1)
    rho_b, rho_d = norm(sub(rel_b, scale(h_b, w1))), norm(sub(rel_d, scale(h_d, w1)))
    return _C_Y_MISSES, math.hypot(h_b - h_d, rho_b - rho_d), math.hypot(h_b - h_d, rho_b + rho_d)


@kernel
def dq_3r_candidates(consts, target, out_q, out_flags):
    """Family kernel, 3R: Step 2 for the point of ``target`` (4, 4); up to 4 rows of ``out_q``."""
    B = (target[0, 3], target[1, 3], target[2, 3])
    return new_subproblem_3r_one(consts, B, out_q, out_flags)


@inline_kernel
def _line(c, i):
    return (c[i], c[i + 1], c[i + 2], c[i + 3], c[i + 4], c[i + 5])


@kernel
def wrist_one(c, target, q_dm, q123, flags123, out_q, out_flags):
    """
    Step 3 for one position branch ``q123`` (3,): rows of ``out_q`` (2, 6), ``out_flags`` (2,).

    ``q_dm = q̂_d q̂_M⁻¹`` (8-tuple).  A NaN branch, or an infeasible eq. (11) about (ω5, ω4),
    gives NaN rows.  θ4 free (the moved k6 on axis 4) flags ``joint4_free`` and ``wrist_singular``.
    """
    for j in range(2):
        out_flags[j] = 0
        for k in range(6):
            out_q[j, k] = np.nan
    if not (q123[0] == q123[0] and q123[1] == q123[1] and q123[2] == q123[2]):
        return
    w4, w5, w6, A = vec_at(c, _S_W4), vec_at(c, _S_W5), vec_at(c, _S_W6), vec_at(c, _S_A)
    k6_home = _line(c, _S_K6)
    q_123 = dq_mul_one(
        dq_mul_one(
            dq_from_screw_one(vec_at(c, _C_W1), vec_at(c, _C_PB1), q123[0], 0.0),
            dq_from_screw_one(vec_at(c, _C_W2), vec_at(c, _S_P2), q123[1], 0.0),
        ),
        dq_from_screw_one(vec_at(c, _C_W3), vec_at(c, _S_P3), q123[2], 0.0),
    )
    # the target's axis-6 line moved back by q̂_123 (eq. (6)); only its direction is used: a point
    # difference B6 - A would carry the position step's residual (w reached to 1e-6 m on a 1000 m
    # arm) into the wrist angles
    l6 = dq_transform_line_one(dq_mul_one(dq_conj_one(q_123), q_dm), k6_home)
    v6 = (l6[0], l6[1], l6[2])
    t_a, t_b, ok_t, _ = intermediate_vectors_one(w5, w4, w6, v6)
    if not ok_t:
        return
    pick = int(c[_S_PICK])
    target_dir = (target[0, pick], target[1, pick], target[2, pick])
    for m in range(2):
        t = t_a if m == 0 else t_b
        th5, _ = rotation_onto_one(w5, w6, t)
        th4, f4 = rotation_onto_one(w4, t, v6)
        q_15 = dq_mul_one(
            dq_mul_one(q_123, dq_from_screw_one(w4, A, th4, 0.0)),
            dq_from_screw_one(w5, A, th5, 0.0),
        )
        moved = dq_transform_line_one(q_15, _line(c, _S_TOOL))
        k6 = dq_transform_line_one(q_15, k6_home)
        th6, _ = rotation_onto_one(
            (k6[0], k6[1], k6[2]), (moved[0], moved[1], moved[2]), target_dir
        )
        out_q[m, 0], out_q[m, 1], out_q[m, 2] = q123[0], q123[1], q123[2]
        out_q[m, 3], out_q[m, 4], out_q[m, 5] = th4, th5, th6
        out_flags[m] = flags123 | (joint_free_flag(3) | WRIST_SINGULAR if f4 else 0)


@kernel
def dq_spherical_wrist_candidates(consts, target, out_q, out_flags):
    """
    Family kernel, 6R with a spherical wrist: Steps 1–3 for the pose ``target``; up to 8 rows.

    Position branch k of Step 2 gives rows 2k, 2k + 1 (its two wrists).
    """
    # Step 1: the wrist centre P_w = q̂_d q̂_M⁻¹ (w)
    i = _S_QM_INV
    qm_inv = (
        consts[i],
        consts[i + 1],
        consts[i + 2],
        consts[i + 3],
        consts[i + 4],
        consts[i + 5],
        consts[i + 6],
        consts[i + 7],
    )
    q_dm = dq_mul_one(dq_from_transform_one(target), qm_inv)
    q3 = np.empty((4, 3))
    f3 = np.empty(4, dtype=np.int64)
    reason, d0, d1 = new_subproblem_3r_one(
        consts, dq_transform_point_one(q_dm, vec_at(consts, _S_A)), q3, f3
    )
    for k in range(4):
        wrist_one(
            consts,
            target,
            q_dm,
            q3[k],
            f3[k],
            out_q[2 * k:2 * k + 2],
            out_flags[2 * k:2 * k + 2],
        )
    return reason, d0, d1


@kernel
def _row(a, i):
    return (a[i, 0], a[i, 1], a[i, 2])


@kernel
def _rotation_onto_rows(omega, a, b, theta, free):
    for i in range(omega.shape[0]):
        theta[i], free[i] = rotation_onto_one(_row(omega, i), _row(a, i), _row(b, i))


@kernel
def _intermediate_rows(w3, w2, u, v, t, feasible, tangent):
    for i in range(w3.shape[0]):
        t_a, t_b, feasible[i], tangent[i] = intermediate_vectors_one(
            _row(w3, i), _row(w2, i), _row(u, i), _row(v, i)
        )
        for k in range(3):
            t[i, 0, k] = t_a[k]
            t[i, 1, k] = t_b[k]


def rotation_onto(omega, a, b):
    """:func:`rotation_onto_one` on every row of vectors (N, 3) or (3,): ``θ``, ``free`` (N,)."""
    omega, a, b = as_batch(omega, a, b)
    theta, free = np.empty(omega.shape[0]), np.empty(omega.shape[0], dtype=np.bool_)
    _rotation_onto_rows(omega, a, b, theta, free)
    return theta, free


def intermediate_vectors(w3, w2, u, v):
    """
    :func:`intermediate_vectors_one` on every row of vectors (N, 3) or (3,).

    Returns ``t`` (N, 2, 3), ``feasible`` (N,) and ``tangent`` (N,).
    """
    w3, w2, u, v = as_batch(w3, w2, u, v)
    N = w3.shape[0]
    t, feasible, tangent = np.empty((N, 2, 3)), np.empty(N, np.bool_), np.empty(N, np.bool_)
    _intermediate_rows(w3, w2, u, v, t, feasible, tangent)
    return t, feasible, tangent


def reason_text(reach, code, d0, d1):
    """
    Return the words of a reason code of the kernels ('' for 0).

    ``reach`` is the chain's ``|u|``, which some reasons quote.
    """
    return family_reason(REASONS, code, d0, d1, reach)


def dq_constants(chain, D, A):
    """
    Return the chain's constants for the kernels: a float array, layout in the ``_C_*``, ``_S_*``.

    ``D``: where axes 2 and 3 meet; ``A``: the home tool point (3R) or the wrist centre (6R).
    """
    u = A - D
    p_b2 = chain.points[0] + chain.scale * chain.axes[0]
    position = np.concatenate(
        [chain.axes[:3].ravel(), chain.points[0], p_b2, D, u, [np.linalg.norm(u)]]
    )
    assert position.shape == (_C_SIZE,)
    if chain.n == 3:
        return position
    w6 = chain.axes[5]
    home_axes = chain.home[:3, :3]
    # the tool's X (the paper's ω8) or Y (ω7) axis: the one further from k6
    pick = int(np.argmin(np.abs(home_axes.T @ w6)[:2]))
    q_m_inv = dq_conjugate(dq_from_transform(chain.home))  # a unit dual quaternion's inverse: q̂*
    tool_line = plucker_line(chain.home[:3, 3], home_axes[:, pick])
    out = np.concatenate(
        [
            position,
            chain.points[1],
            chain.points[2],
            chain.axes[3:6].ravel(),
            A,
            q_m_inv,
            plucker_line(A, w6),
            tool_line,
            [pick],
        ]
    )
    assert out.shape == (_S_SIZE,)
    return out


class DualQuaternionSolver(FamilySolver):
    """The paper's dual-quaternion decomposition (the dual-quaternion paper)."""

    name = 'dual_quaternion'

    def model_deviation(self, chain):
        """0: the decomposition runs on the chain's own axes and points."""
        return 0.0

    def target_kind(self, chain):
        return 'pose' if chain.n == 6 else 'point'

    def _structure(self, chain):
        return chain.cache.get('models', self.name, lambda: self._analyse(chain))

    def _analyse(self, chain):
        """(reason or None, D, A) for the chain."""
        if chain.n == 6:
            fam = classify_chain(chain)
            if fam.name != SPHERICAL_WRIST:
                return (
                    'dual_quaternion solves 3R arms whose axes 2 and 3 meet, and 6R arms with a '
                    f'spherical wrist; {fam.reason}',
                    None,
                    None,
                )
            A = fam.wrist_center
        elif chain.n == 3:
            A = chain.home[:3, 3]
        else:
            return (
                'dual_quaternion solves 3-joint position IK and 6R arms with a spherical wrist; '
                f'this chain has {chain.n} joints',
                None,
                None,
            )
        tol = 1e-9 * chain.scale
        r23 = chain.axis_relation(1, 2)
        if r23.kind != 'intersecting':
            return (
                f'axes 2 and 3 are {r23.distance:.4g} m apart ({r23.kind}); the new sub-problem '
                'needs them to intersect',
                None,
                None,
            )
        D = 0.5 * (r23.point_i + r23.point_j)
        off = D - chain.points[0]
        if np.linalg.norm(off - (off @ chain.axes[0]) * chain.axes[0]) < tol:
            return (
                'axes 1, 2 and 3 meet in one point: the spheres of eq. (9) and about D are '
                'coaxial (use paden_kahan)',
                None,
                None,
            )
        # eq. (11) divides by 1 - SR{ω3∘ω2}² = sin² and |VR{ω3∘ω2}|² = sin² of the angle between
        # axes 2 and 3: the branches' FK error grows like ε·size/sin (measured: 1e-15 of the size
        # at sin = 0.1, 1e-12 at 1e-3, 3e-10 at 1e-5, where a fifth of the generating
        # configurations are lost); below CONDITION_SIN the chain is refused
        sin23 = float(np.linalg.norm(np.cross(chain.axes[1], chain.axes[2])))
        if sin23 < CONDITION_SIN:
            return (
                f'axes 2 and 3 meet at {np.degrees(np.arcsin(min(sin23, 1.0))):.3g} deg (sin '
                f'{sin23:.3g}, below {CONDITION_SIN:g}): eq. (11) '
                'divides by sin² of that angle and is ill-conditioned (use paden_kahan)',
                None,
                None,
            )
        if np.linalg.norm(A - D) < tol:
            return (
                'the tool point is the intersection of axes 2 and 3: '
                'joints 2 and 3 do not move it',
                None,
                None,
            )
        if chain.n == 6 and any(
            np.linalg.norm(np.cross(chain.axes[i], chain.axes[i + 1])) < 1e-9 for i in (3, 4)
        ):
            return ('two adjacent wrist axes coincide: the wrist is degenerate', None, None)
        if chain.n == 6 and np.linalg.norm(np.cross(chain.axes[3], chain.axes[4])) < CONDITION_SIN:
            return (
                f'wrist axes 4 and 5 are nearly parallel (sin below {CONDITION_SIN:g}): eq. (11) '
                'for the wrist is ill-conditioned '
                '(use paden_kahan)',
                None,
                None,
            )
        return (None, D, A)

    def support(self, chain):
        return self._structure(chain)[0]

    def _plan(self, chain):
        from .registry import DQ_3R, DQ_SPHERICAL_WRIST, KernelPlan

        reason, D, A = self._structure(chain)
        if reason is not None:
            raise UnsupportedChain(self.name, reason)
        consts = dq_constants(chain, D, A)
        words = functools.partial(reason_text, float(np.linalg.norm(A - D)))
        if chain.n == 3:
            return KernelPlan(DQ_3R, consts, 4, words)
        return KernelPlan(DQ_SPHERICAL_WRIST, consts, 8, words)
