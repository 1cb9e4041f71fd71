"""Solver ``paden_kahan``: geometric decompositions into subproblems (seed 000, Method 2).

Convention: the POE chain (no D–H); angles are the joint angles themselves.
A revolute joint moves a point on a circle; IK asks where that circle meets
another constraint.  ``r_i`` is a point of axis i, ``ω_i`` its direction,
``p0`` the home tool point, ``p_d`` the target.

3R position IK, by family (:mod:`ik_core.model.families`):

* **axes 1, 2 meet at c** (seed 000's ``custom_3R_new_0``): joints 1 and 2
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

6R with axes 2 ∥ 3 ∥ 4 (the UR family): :mod:`.three_parallel` — θ1 and θ5
by subproblem 4 (axes 5, 6 intersecting) or 6 (not), θ6 by PK1, the planar
elbow by PK3 + PK1: up to 8 branches.

Subproblem answers that are only least-squares are kept as candidates (a
target just on the workspace boundary is exact up to rounding) and are
judged, like every candidate, by the FK check in :mod:`ik_core.branches`.
"""

from __future__ import annotations

import numpy as np

from ..branches import DOUBLE_ROOT, Candidates, joint_free_flag
from ..geometry import rotate_about_axis
from ..model.families import GENERIC_3R, INTERSECTING_12, INTERSECTING_23, PARALLEL_23, SPHERICAL_WRIST, THREE_PARALLEL, classify_chain
from ..subproblems import pk1_rotate_onto, pk2_two_axes, pk3_circle_sphere, sp4_circle_plane
from . import three_parallel
from .spherical_wrist import position_subchain, wrist_candidates, wrist_center_targets


def _rotate_rows(axis, theta, v):
    """R(axis, θ_n) v_n for a fixed axis, θ (N,), v (N, 3)."""
    return rotate_about_axis(axis, theta, v)


def _merged(theta_pair, free):
    """Rows where a subproblem returned one solution where there are generically two (a tangent or a boundary): ``double_root``."""
    return np.where(np.isfinite(theta_pair[:, 0]) & ~np.isfinite(theta_pair[:, 1]) & ~free, DOUBLE_ROOT, 0)


def _reasons(first_ok, second_ok, first_msg, second_msg):
    """Per target: "" if both stages had an exact solution, else which stage failed (``first_msg(i)`` or ``second_msg``)."""
    return ["" if a and b else "unreachable: " + (first_msg(i) if not a else second_msg)
            for i, (a, b) in enumerate(zip(np.asarray(first_ok).tolist(), np.asarray(second_ok).tolist()))]


def solve_intersecting_12(axes, points, p0, c, targets):
    """Axes 1, 2 meet at c: PK3 (θ3) then PK2 (θ1, θ2).  Returns (θ (N,4,3), flags (N,4), reasons)."""
    N = targets.shape[0]
    theta = np.full((N, 4, 3), np.nan)
    flags = np.zeros((N, 4), dtype=np.int64)
    delta = np.linalg.norm(targets - c, axis=1)
    r3 = pk3_circle_sphere(axes[2], p0 - points[2], c - points[2], delta)
    exact = r3.exact.copy()
    pk2_exact = np.zeros(N, dtype=bool)
    for j in range(2):
        t3 = r3.theta[:, j]
        has = np.isfinite(t3)
        t = _rotate_rows(axes[2], np.nan_to_num(t3), np.broadcast_to(p0 - points[2], (N, 3))) + points[2]
        r2 = pk2_two_axes(axes[0], axes[1], t - c, targets - c)
        pk2_exact |= has & r2.exact
        for m in range(2):
            s = 2 * j + m
            use = has & np.isfinite(r2.theta1[:, m])
            theta[use, s] = np.stack([r2.theta1[use, m], r2.theta2[use, m], t3[use]], axis=1)
            flags[use, s] |= np.where(r2.free1[use, m], joint_free_flag(0), 0) | np.where(r2.free2[use, m], joint_free_flag(1), 0)
            flags[use, s] |= np.where(r3.free[use], joint_free_flag(2), 0)
            flags[use, s] |= _merged(r3.theta, r3.free)[use] | _merged(r2.theta1, r2.free1[:, 0] | r2.free2[:, 0])[use]
    reasons = _reasons(exact, pk2_exact, lambda i: f"no θ3 puts the tool at distance {delta[i]:.6g} m from the intersection of axes 1 and 2 (PK3 infeasible)",
                       "joints 1 and 2 cannot turn the tool point onto the target (PK2 infeasible)")
    return theta, flags, reasons


def solve_intersecting_23(axes, points, p0, c, targets):
    """Axes 2, 3 meet at c: PK3 on the target about axis 1 (θ1), then PK2 (θ2, θ3)."""
    N = targets.shape[0]
    theta = np.full((N, 4, 3), np.nan)
    flags = np.zeros((N, 4), dtype=np.int64)
    delta = np.linalg.norm(p0 - c)
    r1 = pk3_circle_sphere(axes[0], targets - points[0], c - points[0], delta)
    pk2_exact = np.zeros(N, dtype=bool)
    for j in range(2):
        t = r1.theta[:, j]  # R(ω1, t) p_d = q1, i.e. θ1 = -t
        has = np.isfinite(t)
        q1 = _rotate_rows(axes[0], np.nan_to_num(t), targets - points[0]) + points[0]
        r2 = pk2_two_axes(axes[1], axes[2], np.broadcast_to(p0 - c, (N, 3)), q1 - c)
        pk2_exact |= has & r2.exact
        for m in range(2):
            s = 2 * j + m
            use = has & np.isfinite(r2.theta1[:, m])
            theta[use, s] = np.stack([-t[use], r2.theta1[use, m], r2.theta2[use, m]], axis=1)
            flags[use, s] |= np.where(r1.free[use], joint_free_flag(0), 0)
            flags[use, s] |= np.where(r2.free1[use, m], joint_free_flag(1), 0) | np.where(r2.free2[use, m], joint_free_flag(2), 0)
            flags[use, s] |= _merged(r1.theta, r1.free)[use] | _merged(r2.theta1, r2.free1[:, 0] | r2.free2[:, 0])[use]
    reasons = _reasons(r1.exact, pk2_exact,
                       lambda i: f"joint 1 cannot bring the target to distance {delta:.6g} m from the intersection of axes 2 and 3 (PK3 infeasible)",
                       "joints 2 and 3 cannot turn the tool point onto the target (PK2 infeasible)")
    return theta, flags, reasons


def solve_parallel_23(axes, points, p0, targets):
    """Axes 2 ∥ 3: SP4 on the height (θ1), PK3 about axis 3 (θ3), PK1 about axis 2 (θ2)."""
    N = targets.shape[0]
    h = axes[1]
    theta = np.full((N, 4, 3), np.nan)
    flags = np.zeros((N, 4), dtype=np.int64)
    height = float(h @ (p0 - points[0]))
    r1 = sp4_circle_plane(h, axes[0], targets - points[0], height)
    ok3 = np.zeros(N, dtype=bool)
    for j in range(2):
        t = r1.theta[:, j]
        has = np.isfinite(t)
        q1 = _rotate_rows(axes[0], np.nan_to_num(t), targets - points[0]) + points[0]
        c2 = points[1] + ((q1 - points[1]) @ h)[:, None] * h
        delta = np.linalg.norm(q1 - c2, axis=1)
        r3 = pk3_circle_sphere(axes[2], p0 - points[2], c2 - points[2], delta)
        ok3 |= has & r3.exact
        for m in range(2):
            s = 2 * j + m
            t3 = r3.theta[:, m]
            use = has & np.isfinite(t3)
            x = _rotate_rows(axes[2], np.nan_to_num(t3), np.broadcast_to(p0 - points[2], (N, 3))) + points[2]
            r2 = pk1_rotate_onto(axes[1], x - points[1], q1 - points[1])
            theta[use, s] = np.stack([-t[use], r2.theta[use], t3[use]], axis=1)
            flags[use, s] |= np.where(r1.free[use], joint_free_flag(0), 0) | np.where(r2.free[use], joint_free_flag(1), 0)
            flags[use, s] |= np.where(r3.free[use], joint_free_flag(2), 0)
            flags[use, s] |= _merged(r1.theta, r1.free)[use] | _merged(r3.theta, r3.free)[use]
    reasons = _reasons(r1.exact, ok3,
                       lambda i: f"joint 1 cannot bring the target to the height {height:.6g} m along the parallel axes 2 and 3 (circle-plane infeasible)",
                       "the elbow cannot reach the target's distance from axis 2 (PK3 infeasible)")
    return theta, flags, reasons


POSITION_FAMILIES = (INTERSECTING_12, INTERSECTING_23, PARALLEL_23)


def solve_position_3r(family, axes, points, p0, targets):
    """Dispatch a 3R position problem to its decomposition."""
    if family.position == INTERSECTING_12:
        return solve_intersecting_12(axes, points, p0, family.point, targets)
    if family.position == INTERSECTING_23:
        return solve_intersecting_23(axes, points, p0, family.point, targets)
    return solve_parallel_23(axes, points, p0, targets)


class PadenKahanSolver:
    """Paden–Kahan decompositions for 3R position IK and 6R pose IK (spherical wrist, three parallel axes)."""

    name = "paden_kahan"

    def target_kind(self, chain):
        return "pose" if chain.n == 6 else "point"

    def family(self, chain):
        cache = chain.solver_cache
        if "family" not in cache:
            cache["family"] = classify_chain(chain)
        return cache["family"]

    def support(self, chain):
        fam = self.family(chain)
        if chain.n == 3:
            if fam.name in POSITION_FAMILIES:
                if fam.name == PARALLEL_23 and np.linalg.norm(np.cross(chain.axes[0], chain.axes[1])) < 1e-9:
                    return "all three axes are parallel: the position workspace is planar"
                return None
            return f"{fam.reason}; paden_kahan needs axes 1 and 2 or axes 2 and 3 to intersect, or axes 2 and 3 to be parallel"
        if fam.name == THREE_PARALLEL:
            return three_parallel.support(chain, fam)
        if fam.name != SPHERICAL_WRIST:
            return fam.reason
        if any(np.linalg.norm(np.cross(chain.axes[i], chain.axes[i + 1])) < 1e-9 for i in (3, 4)):
            return "two adjacent wrist axes coincide: the wrist is degenerate"
        if fam.position == GENERIC_3R:
            from .pieper import PieperSolver

            reason = PieperSolver().support(self._subchain(chain))
            if reason is not None:
                return f"the first three axes fit no subproblem decomposition ({fam.reason}) and Pieper's quartic does not apply: {reason}"
        return None

    def model_deviation(self, chain):
        """0 for the subproblem decompositions (they run on the chain itself); pieper's for a generic first three."""
        fam = self.family(chain)
        if chain.n == 6 and fam.name == SPHERICAL_WRIST and fam.position == GENERIC_3R:
            from .pieper import PieperSolver

            return PieperSolver().model_deviation(self._subchain(chain))
        return 0.0

    def solve_single(self, chain, target, tolerance, respect_limits):
        """One target (3R point, 6R pose) by the scalar fast path, or None to take the general path."""
        cache = chain.solver_cache
        if self.family(chain).name == THREE_PARALLEL:
            if "tp_single" not in cache:
                from .three_parallel_single import SingleTargetThreeParallel

                if "three_parallel" not in cache:
                    cache["three_parallel"] = three_parallel.geometry(chain, self.family(chain))
                cache["tp_single"] = SingleTargetThreeParallel(chain, cache["three_parallel"])
            return cache["tp_single"].solve(target, tolerance, respect_limits, chain.joint_names)
        if "pk_single" not in cache:
            from .paden_kahan_single import SingleTargetPK

            cache["pk_single"] = SingleTargetPK(chain, self.family(chain))
        return cache["pk_single"].solve(target, tolerance, respect_limits, chain.joint_names)

    def _subchain(self, chain):
        cache = chain.solver_cache
        if "wrist_subchain" not in cache:
            cache["wrist_subchain"] = position_subchain(chain, self.family(chain).wrist_center)
        return cache["wrist_subchain"]

    def candidates(self, chain, targets):
        fam = self.family(chain)
        if chain.n == 3:
            theta, flags, reasons = solve_position_3r(fam, chain.axes, chain.points, chain.home[:3, 3], targets)
            return Candidates(theta, flags, reasons)
        if fam.name == THREE_PARALLEL:
            if "three_parallel" not in chain.solver_cache:
                chain.solver_cache["three_parallel"] = three_parallel.geometry(chain, fam)
            return three_parallel.candidates(chain, chain.solver_cache["three_parallel"], targets)
        pw = wrist_center_targets(chain, fam.wrist_center, targets)
        sub = self._subchain(chain)
        if fam.position == GENERIC_3R:
            from .pieper import PieperSolver

            c3 = PieperSolver().candidates(sub, pw)
            q123, f123, reasons = c3.q, c3.flags, c3.reasons
        else:
            q123, f123, reasons = solve_position_3r(fam, sub.axes, sub.points, sub.home[:3, 3], pw)
        q, flags = wrist_candidates(chain, q123, f123, targets)
        return Candidates(q, flags, reasons)
