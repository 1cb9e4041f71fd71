"""Solver ``dual_quaternion``: the decomposition of Chen, Zielinska, Wang and Ge (seed 001).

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
"""

from __future__ import annotations

import numpy as np

from ..branches import WRIST_SINGULAR, Candidates, joint_free_flag
from ..geometry import (
    dq_conjugate,
    dq_from_screw,
    dq_from_transform,
    dq_multiply,
    dq_transform_line,
    dq_transform_point,
    plucker_line,
    pure,
    quat_multiply,
)
from ..model.families import SPHERICAL_WRIST, classify_chain
from ..subproblems._common import sqrt_snapped
from ..subproblems.pk2_two_axes import pk2_plane_terms

TOL = 1e-9
# eq. (9) and eq. (11) infeasible by less than this (relative, on the squared z and e3) still give their closest
# point as a candidate, judged by the FK check: a target on the workspace boundary of a chain solved idealized
# (axes 2, 3 1e-12 m apart on a 2 cm arm) lies outside the idealized workspace by the deviation, and the
# trilateration near axis 1 magnifies that (z² = -2e-9 r1²): 27 of 300 tangent targets had no candidate
NEAR_INFEASIBLE = 1e-6
# the smallest sine of the angle between axes 2 and 3 (and wrist axes 4 and 5) that eq. (11) is used with
CONDITION_SIN = 1e-3


def SR(*vectors):
    """Scalar part of the product of pure quaternions ``v1 ∘ v2 ∘ …`` (vectors (…, 3))."""
    out = pure(vectors[0])
    for v in vectors[1:]:
        out = quat_multiply(out, pure(v))
    return out[..., 3]


def VR(a, b):
    """Vector part of ``a ∘ b`` for pure quaternions: ``a × b``."""
    return quat_multiply(pure(a), pure(b))[..., :3]


def rotation_onto(omega, a, b):
    """Corrected eq. (12): the angle about unit ω turning a onto b (PK1 in quaternion form).

    Returns ``(θ, free)``; ``free`` where a lies on the axis (θ = 0 then).
    """
    a_p = a + SR(omega, a)[..., None] * omega
    b_p = b + SR(omega, b)[..., None] * omega
    theta = np.arctan2(-SR(omega, a_p, b_p), -SR(a_p, b_p))
    scale = np.maximum(np.linalg.norm(a, axis=-1), 1e-300)
    free = np.linalg.norm(a_p, axis=-1) <= TOL * scale
    return np.where(free, 0.0, theta), free


def intermediate_vectors(w3, w2, u, v):
    """Corrected eq. (11): the two ``t`` with ``R(ω3,·) u = t = R(ω2,·)⁻¹ v``; (…, 2, 3) and feasibility.

    Both denominators, ``SR{ω3∘ω2}² - 1`` and ``|VR{ω3∘ω2}|²``, are ``-sin²`` and ``sin²`` of the angle
    between the axes: the solver refuses chains where it is below ``CONDITION_SIN`` (see ``_analyse``).
    Called with coincident axes anyway (``sin = 0``), t is not determined by eq. (11) and no candidate is
    returned (``feasible`` False), rather than inf/NaN arithmetic.
    """
    s = SR(w3, w2)
    denom = s * s - 1.0
    n = VR(w3, w2)
    nn = np.sum(n * n, axis=-1)
    determined = (denom != 0.0) & (nn > 0.0)
    # eq. (11) as corrected: e1 = (s SR{ω2∘v} + SR{ω3∘u})/(s² − 1), e2 = (s SR{ω3∘u} + SR{ω2∘v})/(s² − 1),
    # e3² = (|u|² − e1² − e2² + 2 e1 e2 s)/|VR{ω3∘ω2}|², s = SR{ω3∘ω2} = −ω3·ω2.  These are PK2's α, β, γ² (with
    # ω3·u and ω2·v for k1ᵀq, k2ᵀp), so they are evaluated in PK2's stable arrangement (pk2_plane_terms): for axes
    # 1.8e-3 rad from parallel the formula as written cancelled 1/sin² terms and left angles 2e-6 rad off
    uu = np.sum(u * u, axis=-1)
    r = np.sqrt(np.maximum(uu, 1e-300))
    with np.errstate(divide="ignore", invalid="ignore"):
        a_, b_, m_sq = pk2_plane_terms(-SR(w3, u) / r, -SR(w2, v) / r, -s, nn)
        e1, e2 = r * a_, r * b_
        e3_sq = uu * (1.0 - m_sq) / nn
    e1, e2, e3_sq = (np.where(determined, x, 0.0) for x in (e1, e2, e3_sq))
    scale = np.maximum(np.sum(u * u, axis=-1), 1e-300)
    feasible = (e3_sq >= -NEAR_INFEASIBLE * scale) & determined
    e3 = sqrt_snapped(e3_sq, scale)
    base = e1[..., None] * w3 + e2[..., None] * w2
    t = np.stack([base + e3[..., None] * n, base - e3[..., None] * n], axis=-2)
    tangent = np.abs(e3_sq) <= TOL * scale
    return t, feasible, tangent


def trilaterate(c1, r1, c2, r2, c3, r3):
    """Points at distances r1, r2, r3 from c1, c2, c3 (eq. (9)'s two spheres and the workspace sphere).

    Returns ``(points (N, 2, 3), feasible (N,))``; the two points coincide when the
    spheres touch; infeasible rows hold the closest point twice (``feasible`` also
    when they miss by less than ``NEAR_INFEASIBLE``: the FK check judges them).
    """
    ex = (c2 - c1) / np.linalg.norm(c2 - c1, axis=-1, keepdims=True)
    d = np.linalg.norm(c2 - c1, axis=-1)
    a = c3 - c1
    i = np.sum(ex * a, axis=-1)
    ey = a - i[..., None] * ex
    j = np.linalg.norm(ey, axis=-1)
    ey = ey / j[..., None]
    ez = np.cross(ex, ey)
    x = (r1**2 - r2**2 + d**2) / (2 * d)
    y = (r1**2 - r3**2 + i**2 + j**2 - 2 * i * x) / (2 * j)
    z_sq = r1**2 - x**2 - y**2
    scale = np.maximum(r1**2, 1e-300)
    feasible = z_sq >= -NEAR_INFEASIBLE * scale
    z = sqrt_snapped(z_sq, scale)
    base = c1 + x[..., None] * ex + y[..., None] * ey
    return np.stack([base + z[..., None] * ez, base - z[..., None] * ez], axis=-2), feasible


def new_subproblem_3r(axes, points, D, A, B, scale):
    """Step 2 for targets B (N, 3): θ (N, 4, 3), flags (N, 4), reasons."""
    w1, w2, w3 = axes
    N = B.shape[0]
    u = A - D
    Pb1, Pb2 = points[0], points[0] + scale * w1
    r1 = np.linalg.norm(B - Pb1, axis=1)
    r2 = np.linalg.norm(B - Pb2, axis=1)
    C, ok_c = trilaterate(np.broadcast_to(Pb1, (N, 3)), r1, np.broadcast_to(Pb2, (N, 3)), r2,
                          np.broadcast_to(D, (N, 3)), np.full(N, np.linalg.norm(u)))
    theta = np.full((N, 4, 3), np.nan)
    flags = np.zeros((N, 4), dtype=np.int64)
    any_t = np.zeros(N, dtype=bool)
    uN = np.broadcast_to(u, (N, 3))
    for jc in range(2):
        v = C[:, jc] - D
        t, ok_t, _ = intermediate_vectors(w3, w2, uN, v)
        any_t |= ok_c & ok_t
        th1, f1 = rotation_onto(w1, C[:, jc] - points[0], B - points[0])
        for m in range(2):
            s = 2 * jc + m
            th3, f3 = rotation_onto(w3, uN, t[:, m])
            th2, f2 = rotation_onto(w2, t[:, m], v)
            use = ok_c & ok_t
            theta[use, s] = np.stack([th1[use], th2[use], th3[use]], axis=1)
            flags[use, s] = (np.where(f1, joint_free_flag(0), 0) | np.where(f2, joint_free_flag(1), 0) | np.where(f3, joint_free_flag(2), 0))[use]
    # for the reasons: the target's distances to the circle that D sweeps about axis 1
    h_b, rho_b = _axial_radial(B, points[0], w1)
    h_d, rho_d = _axial_radial(D[None], points[0], w1)
    d_min = np.hypot(h_b - h_d, rho_b - rho_d)
    d_max = np.hypot(h_b - h_d, rho_b + rho_d)
    reach = np.linalg.norm(u)
    reasons = [
        ""
        if any_t[i]
        else (f"unreachable: the circle C_y of the target about axis 1 (eq. (9)) misses the sphere |x - D| = |u| of the 2-DOF workspace: "
              f"the target is {d_min[i]:.4g}..{d_max[i]:.4g} m from the points D can take, |u| = {reach:.4g} m"
              if not ok_c[i] else "unreachable: the points of C_y at distance |u| from D lie outside the 2-DOF workspace U (e3² < 0 in eq. (11))")
        for i in range(N)
    ]
    return theta, flags, reasons


def _axial_radial(x, p, w):
    """Axial coordinate and distance from the axis (p, unit w) of points x (N, 3)."""
    rel = x - p
    h = rel @ w
    return h, np.linalg.norm(rel - h[:, None] * w, axis=1)


class DualQuaternionSolver:
    """The paper's dual-quaternion decomposition (seed 001)."""

    name = "dual_quaternion"

    def model_deviation(self, chain):
        """0: the decomposition runs on the chain's own axes and points."""
        return 0.0

    def target_kind(self, chain):
        return "pose" if chain.n == 6 else "point"

    def _structure(self, chain):
        cache = chain.solver_cache
        if "dq_structure" not in cache:
            cache["dq_structure"] = self._analyse(chain)
        return cache["dq_structure"]

    def _analyse(self, chain):
        """(reason or None, D, A) for the chain."""
        if chain.n == 6:
            fam = classify_chain(chain)
            if fam.name != SPHERICAL_WRIST:
                return (f"dual_quaternion solves 3R arms whose axes 2 and 3 meet, and 6R arms with a spherical wrist; {fam.reason}", None, None)
            A = fam.wrist_center
        elif chain.n == 3:
            A = chain.home[:3, 3]
        else:
            return (f"dual_quaternion solves 3-joint position IK and 6R arms with a spherical wrist; this chain has {chain.n} joints", None, None)
        tol = 1e-9 * chain.scale
        r23 = chain.axis_relation(1, 2)
        if r23.kind != "intersecting":
            return (f"axes 2 and 3 are {r23.distance:.4g} m apart ({r23.kind}); the new sub-problem needs them to intersect", None, None)
        D = 0.5 * (r23.point_i + r23.point_j)
        off = D - chain.points[0]
        if np.linalg.norm(off - (off @ chain.axes[0]) * chain.axes[0]) < tol:
            return ("axes 1, 2 and 3 meet in one point: the spheres of eq. (9) and about D are coaxial (use paden_kahan)", None, None)
        # eq. (11) divides by 1 - SR{ω3∘ω2}² = sin² and |VR{ω3∘ω2}|² = sin² of the angle between axes 2 and 3: the
        # branches' FK error grows like ε·size/sin (measured: 1e-15 of the size at sin = 0.1, 1e-12 at 1e-3, 3e-10 at
        # 1e-5, where a fifth of the generating configurations are lost); below CONDITION_SIN the chain is refused
        sin23 = float(np.linalg.norm(np.cross(chain.axes[1], chain.axes[2])))
        if sin23 < CONDITION_SIN:
            return (f"axes 2 and 3 meet at {np.degrees(np.arcsin(min(sin23, 1.0))):.3g} deg (sin {sin23:.3g}, below {CONDITION_SIN:g}): eq. (11) "
                    "divides by sin² of that angle and is ill-conditioned (use paden_kahan)", None, None)
        if np.linalg.norm(A - D) < tol:
            return ("the tool point is the intersection of axes 2 and 3: joints 2 and 3 do not move it", None, None)
        if chain.n == 6 and any(np.linalg.norm(np.cross(chain.axes[i], chain.axes[i + 1])) < 1e-9 for i in (3, 4)):
            return ("two adjacent wrist axes coincide: the wrist is degenerate", None, None)
        if chain.n == 6 and np.linalg.norm(np.cross(chain.axes[3], chain.axes[4])) < CONDITION_SIN:
            return (f"wrist axes 4 and 5 are nearly parallel (sin below {CONDITION_SIN:g}): eq. (11) for the wrist is ill-conditioned "
                    "(use paden_kahan)", None, None)
        return (None, D, A)

    def support(self, chain):
        return self._structure(chain)[0]

    def candidates(self, chain, targets):
        _, D, A = self._structure(chain)
        if chain.n == 3:
            theta, flags, reasons = new_subproblem_3r(chain.axes, chain.points, D, A, targets, chain.scale)
            return Candidates(theta, flags, reasons)
        # Step 1: the wrist centre P_w = q̂_d q̂_M⁻¹ (w)
        N = targets.shape[0]
        qd = dq_from_transform(targets)
        qM_inv = dq_conjugate(dq_from_transform(chain.home))  # a unit dual quaternion's inverse is q̂*
        q_dm = dq_multiply(qd, qM_inv)
        Pw = dq_transform_point(q_dm, A)
        q123, f123, reasons = new_subproblem_3r(chain.axes[:3], chain.points[:3], D, A, Pw, chain.scale)
        # Step 3: the wrist, per position branch
        K = q123.shape[1]
        w4, w5, w6 = chain.axes[3], chain.axes[4], chain.axes[5]
        q = np.full((N, 2 * K, 6), np.nan)
        flags = np.zeros((N, 2 * K), dtype=np.int64)
        k6_home = plucker_line(A, w6)
        home_axes = chain.home[:3, :3]
        pick = int(np.argmin(np.abs(home_axes.T @ w6)[:2]))  # X (paper's ω8) or Y (ω7): the one further from k6
        tool_line = plucker_line(chain.home[:3, 3], home_axes[:, pick])
        target_dir = targets[:, :3, pick]
        for k in range(K):
            has = np.all(np.isfinite(q123[:, k]), axis=1)
            if not np.any(has):
                continue
            th = np.nan_to_num(q123[:, k])
            q_123 = dq_multiply(dq_multiply(dq_from_screw(chain.axes[0], chain.points[0], th[:, 0]),
                                            dq_from_screw(chain.axes[1], chain.points[1], th[:, 1])),
                                dq_from_screw(chain.axes[2], chain.points[2], th[:, 2]))
            # the target's axis-6 line moved back by q̂_123 (eq. (6)); only its direction is used: a point difference
            # B6 - A would carry the position step's residual (w reached to 1e-6 m on a 1000 m arm) into the wrist angles
            v6 = dq_transform_line(dq_multiply(dq_conjugate(q_123), q_dm), k6_home)[:, :3]
            t, ok_t, _ = intermediate_vectors(w5, w4, np.broadcast_to(w6, (N, 3)), v6)
            for m in range(2):
                th5, _ = rotation_onto(w5, np.broadcast_to(w6, (N, 3)), t[:, m])
                th4, f4 = rotation_onto(w4, t[:, m], v6)
                q_15 = dq_multiply(dq_multiply(q_123, dq_from_screw(w4, A, th4)), dq_from_screw(w5, A, th5))
                moved = dq_transform_line(q_15, tool_line)[:, :3]
                k6 = dq_transform_line(q_15, k6_home)[:, :3]
                th6, _ = rotation_onto(k6, moved, target_dir)
                use = has & ok_t
                s = 2 * k + m
                q[use, s] = np.stack([th[use, 0], th[use, 1], th[use, 2], th4[use], th5[use], th6[use]], axis=1)
                flags[use, s] = f123[use, k] | np.where(f4[use], joint_free_flag(3) | WRIST_SINGULAR, 0)
        return Candidates(q, flags, reasons)
