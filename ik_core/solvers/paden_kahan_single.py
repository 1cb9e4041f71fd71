"""The single-target fast path of ``paden_kahan``: the same decompositions in scalar floats.

One target — a 3R point or a 6R pose — through :mod:`ik_core.subproblems.scalar`
(the generic case of PK1/PK2/PK3) instead of the vectorized subproblems:
3R with axes 1–2 or 2–3 intersecting, and 6R spherical wrists whose first
three joints are of those kinds.  The wrist, R4 R5 R6 = R_w, is solved as
:mod:`.spherical_wrist` does (PK2 for θ4, θ5 on axis 6, then PK1 for θ6)
but with θ5 in closed form: w4 · R5 w6 = w4 · R_w w6 (R4 keeps w4, R6 keeps
w6) is ``ρ cos(θ5 − φ) + C = d`` with ρ, φ, C per chain, so θ5 = φ ± acos κ,
then θ4 by the oriented angle about w4.  Every branch is checked by POE
forward kinematics.  Anything outside the generic case — the parallel-elbow and
generic position families, a subproblem that is tangent, infeasible or
degenerate (a free joint, a singular wrist), merging branches, no branch,
multi-turn limits — returns None, and the caller takes the vectorized path,
which handles them all.
"""

from __future__ import annotations

import math

from ..branches import LimitPlan, angles_distinct, single_pose_solution, single_solution
from ..geometry import perpendicular_unit
from ..model.families import INTERSECTING_12, INTERSECTING_23, SPHERICAL_WRIST
from ..subproblems._common import PK_TOL
from ..subproblems.pk2_two_axes import pk2_plane_terms
from ..subproblems.scalar import CLEARLY_INFEASIBLE, add, angle_about, cross, dot, norm, pk1, pk2, pk3, poe_point, rotate, sub


def _tup(v):
    return tuple(float(x) for x in v)


class SingleTargetPK:
    """Per-chain constants (floats and tuples) of the fast path."""

    def __init__(self, chain, family):
        self.n = chain.n
        self.chain = chain
        self.fam = family
        self.axes = [_tup(a) for a in chain.axes]
        self.points = [_tup(p) for p in chain.points]
        self.home_p = _tup(chain.home[:3, 3])
        self.axes_rev, self.points_rev = self.axes[::-1], self.points[::-1]
        self.home_R = [_tup(chain.home[:3, j]) for j in range(3)]  # columns
        self.limits = LimitPlan(chain.limits)
        self.c = _tup(family.point) if family.point is not None else None
        if self.n == 6:
            self.w = _tup(family.wrist_center)
            self.x6 = _tup(perpendicular_unit(chain.axes[5]))  # a unit vector ⟂ axis 6, as spherical_wrist's
            self.minv_w = tuple(dot(col, sub(self.w, self.home_p)) for col in self.home_R)  # M⁻¹ w
        if self.n == 6:
            # w4 · R(w5, θ) w6 = A cos θ + B sin θ + C (Rodrigues): C = (w4·w5)(w5·w6), A = w4·w6 - C, B = w4·(w5 × w6);
            # as ρ cos(θ - φ) + C with ρ = |w4 ⟂ w5| |w6 ⟂ w5| (0 only for a degenerate wrist, which is unsupported)
            w4, w5, w6 = self.axes[3:6]
            C = dot(w4, w5) * dot(w5, w6)
            A, B = dot(w4, w6) - C, dot(w4, cross(w5, w6))
            self.wrist_C, self.wrist_rho, self.wrist_phi = C, math.hypot(A, B), math.atan2(B, A)
            self.wrist_b, self.wrist_e = dot(w4, w5), dot(w5, w6)
            self.wrist_s2 = max(dot(cross(w4, w5), cross(w4, w5)), 1e-300)  # |w4 × w5|², as PK2
        self.supported = family.position in (INTERSECTING_12, INTERSECTING_23) and (
            self.n == 3 or (family.name == SPHERICAL_WRIST and self.wrist_rho > 1e-6))

    # ---------------------------------------------------------------- pieces
    def position(self, p0, pd):
        """(θ1, θ2, θ3) branches taking the point p0 to pd, or None."""
        a, r, c = self.axes, self.points, self.c
        out = []
        if self.fam.position == INTERSECTING_12:
            th3s = pk3(a[2], sub(p0, r[2]), sub(c, r[2]), norm(sub(pd, c)))
            if th3s is None:
                return None
            for t3 in th3s:
                t = add(rotate(a[2], t3, sub(p0, r[2])), r[2])
                pairs = pk2(a[0], a[1], sub(t, c), sub(pd, c))
                if pairs is None:
                    return None
                out += [(t1, t2, t3) for t1, t2 in pairs]
        else:
            ths = pk3(a[0], sub(pd, r[0]), sub(c, r[0]), norm(sub(p0, c)))
            if ths is None:
                return None
            for t in ths:
                q1 = add(rotate(a[0], t, sub(pd, r[0])), r[0])
                pairs = pk2(a[1], a[2], sub(p0, c), sub(q1, c))
                if pairs is None:
                    return None
                out += [(-t, t2, t3) for t2, t3 in pairs]
        return out

    def fk_point(self, q):
        """Tool point only at q: ``exp(ξ1 q1) … exp(ξn qn)`` applied to the home point."""
        return poe_point(self.axes_rev, self.points_rev, self.home_p, q[::-1])

    # ---------------------------------------------------------------- solve
    def solve(self, target, tolerance, respect_limits, names):
        if not self.supported:
            return None
        if self.n == 3:
            pd = tuple(target.tolist())
            branches = self.position(self.home_p, pd)
            if not branches:
                return None
            found = []
            for q in branches:
                res = norm(sub(self.fk_point(q), pd))
                if res <= tolerance:
                    found.append((q, res))
            return single_solution(found, self.limits, respect_limits, "paden_kahan", names)
        r0, r1, r2, _ = target.tolist()
        Rd = [(r0[0], r1[0], r2[0]), (r0[1], r1[1], r2[1]), (r0[2], r1[2], r2[2])]  # columns
        pd = (r0[3], r1[3], r2[3])
        pw = add(add(add(tuple(Rd[0][i] * self.minv_w[0] for i in range(3)), tuple(Rd[1][i] * self.minv_w[1] for i in range(3))),
                     tuple(Rd[2][i] * self.minv_w[2] for i in range(3))), pd)  # p_w = T_d M⁻¹ w
        position = self.position(self.w, pw)
        if not position:
            return None
        a = self.axes
        w4, w5, w6 = a[3], a[4], a[5]

        def Rd_RMt(v):  # R_d R_Mᵀ v
            y = tuple(dot(col, v) for col in self.home_R)
            return tuple(Rd[0][i] * y[0] + Rd[1][i] * y[1] + Rd[2][i] * y[2] for i in range(3))

        u6, ux = Rd_RMt(w6), Rd_RMt(self.x6)
        candidates = []
        # distinct position triples and, under each, two θ5 = φ ± acos κ with 1 - κ² > PK_TOL: no two branches merge
        distinct = angles_distinct(position)
        for t1, t2, t3 in position:
            def undo123(v):  # R123ᵀ v
                return rotate(a[2], -t3, rotate(a[1], -t2, rotate(a[0], -t1, v)))

            v6 = undo123(u6)  # R_w w6, R_w = R123ᵀ R_d R_Mᵀ = R4 R5 R6
            # θ5 from w4·(R5 w6) = w4·(R_w w6) (R4 keeps w4, R6 keeps w6): A cos θ5 + B sin θ5 + C = d
            d = w4[0] * v6[0] + w4[1] * v6[1] + w4[2] * v6[2]
            # PK2's γ² for (w4, w5, w6 → R_w w6), a quadratic in d: the same tests as the scalar and vectorized PK2
            s2 = self.wrist_s2
            g2 = (1.0 - pk2_plane_terms(d, self.wrist_e, self.wrist_b, s2)[2]) / s2
            if g2 <= PK_TOL:
                if g2 < -CLEARLY_INFEASIBLE:
                    continue  # this elbow has no wrist answer; the other branches may
                return None  # tangent: θ5 at its extremum, the wrist singular (axes 4, 6 aligned), or barely infeasible
            kappa = (d - self.wrist_C) / self.wrist_rho
            if abs(kappa) >= 1.0:
                return None
            spread = math.acos(kappa)
            vx = undo123(ux)
            for t5 in (self.wrist_phi + spread, self.wrist_phi - spread):
                y = rotate(w5, t5, w6)  # R5 w6, turned onto R_w w6 by θ4 (its component along w4 matches by θ5)
                t4 = angle_about(w4, y, v6)
                t6 = pk1(w6, self.x6, rotate(w5, -t5, rotate(w4, -t4, vx)))
                if t6 is None:
                    return None
                candidates.append((t1, t2, t3, t4, t5, t6))
        return single_pose_solution(self.chain, candidates, target, tolerance, self.limits, respect_limits, "paden_kahan", names, distinct)

