"""The single-target fast path of the three-parallel family (UR arms, axes 5 and 6 meeting), in scalar floats.

Steps 1–6 of :mod:`.three_parallel` for one pose, with the generic-case
subproblems of :mod:`ik_core.subproblems.scalar` (SP4 for θ1 and θ5, PK1
for θ6, PK3 and PK1 for the elbow, PK1 for θ4) and rotations applied to
vectors instead of built as matrices.  Every candidate is checked by FK on
the true chain.  Anything outside the generic case — the ``56_skew``
variant (subproblem 6), a tangent, free or barely infeasible subproblem,
a wrist within ``WRIST_SINGULAR_TOL`` of singular, merging branches, no
branch — returns None, and the caller takes the vectorized path, which
handles them all and words the reasons.
"""

from __future__ import annotations


from ..branches import LimitPlan, angles_distinct, single_pose_solution
from ..subproblems.scalar import cross, dot, norm, pk1, pk3, rotate, sp4
from .three_parallel import WRIST_SINGULAR_TOL


def _tup(v):
    return tuple(float(x) for x in v)


def _add(a, b):
    return (a[0] + b[0], a[1] + b[1], a[2] + b[2])


def _sub(a, b):
    return (a[0] - b[0], a[1] - b[1], a[2] - b[2])


class SingleTargetThreeParallel:
    """Per-chain constants (floats, tuples) of the fast path; ``g`` is :func:`.three_parallel.geometry`."""

    def __init__(self, chain, g):
        self.chain = chain
        self.supported = bool(g.intersecting)
        self.h = _tup(g.h)
        self.ax = [_tup(a) for a in g.axes]
        self.r = [_tup(p) for p in g.points]
        self.offset = float(g.offset)
        self.RM = [_tup(row) for row in g.home_R]  # rows of R_M
        self.t = _tup(g.home_t)
        self.u4 = _tup(g.u4)
        self.limits = LimitPlan(chain.limits)
        self.r6_minus_t = _sub(self.r[5], self.t)

    def solve(self, target, tolerance, respect_limits, names):
        if not self.supported:
            return None
        rows = target.tolist()
        Rd = [row[:3] for row in rows[:3]]
        pd = (rows[0][3], rows[1][3], rows[2][3])
        RM = self.RM
        # RdM = R_d R_Mᵀ (rows), its action and its transpose's
        RdM = [tuple(Rd[i][0] * RM[j][0] + Rd[i][1] * RM[j][1] + Rd[i][2] * RM[j][2] for j in range(3)) for i in range(3)]

        def rdm(x):
            return (dot(RdM[0], x), dot(RdM[1], x), dot(RdM[2], x))

        def rdm_t(x):
            return tuple(RdM[0][j] * x[0] + RdM[1][j] * x[1] + RdM[2][j] * x[2] for j in range(3))

        h, (h1, h2, h3, h4, h5, h6), (r1, r2, r3, r4, r5, r6) = self.h, self.ax, self.r
        w = _add(rdm(self.r6_minus_t), pd)  # step 1: where the target puts r6
        v = rdm(h6)  # step 2: axis 6 in the target pose
        taus = sp4(h, h1, _sub(w, r1), self.offset)  # hᵀ R(h1, τ)(w − r1) = offset, τ = −θ1
        if not taus:
            return None
        y_home = _sub(self.t, r6)
        candidates = []
        # siblings distinct at every level of the tree (θ1, then θ5, then θ3): no two branches merge
        distinct = angles_distinct([(v,) for v in taus])
        for tau in taus:
            th1 = -tau
            f = dot(h, rotate(h1, tau, v))
            th5s = sp4(h, h5, h6, f)  # hᵀ R(h5, θ5) h6 = hᵀ R1ᵀ v
            if th5s is None:
                return None
            if not th5s:
                continue  # this θ1 has no θ5; the other may
            q1 = _add(rotate(h1, tau, _sub(pd, r1)), r1)  # e1⁻¹(p_d)
            distinct = distinct and angles_distinct([(v,) for v in th5s])
            p6 = rdm_t(rotate(h1, th1, h))  # R_wᵀ h, R_w = R1ᵀ R_d R_Mᵀ
            if norm(cross(p6, h6)) <= WRIST_SINGULAR_TOL:
                return None  # (near) singular wrist: the vectorized path adds its representative
            for th5 in th5s:
                th6 = pk1(h6, p6, rotate(h5, -th5, h))  # step 4: R6 (R_wᵀ h) = R5ᵀ h
                if th6 is None:
                    return None

                def r234(x):  # R_w R6ᵀ R5ᵀ x
                    return rotate(h1, tau, rdm(rotate(h6, -th6, rotate(h5, -th5, x))))

                y = _add(rotate(h5, th5, _add(rotate(h6, th6, y_home), _sub(r6, r5))), r5)  # e5 e6 (t)
                a = r234(_sub(y, r4))
                q4 = (q1[0] - a[0], q1[1] - a[1], q1[2] - a[2])
                s = dot(_sub(q4, r2), h2)
                c2 = (r2[0] + s * h2[0], r2[1] + s * h2[1], r2[2] + s * h2[2])
                th3s = pk3(h3, _sub(r4, r3), _sub(c2, r3), norm(_sub(q4, c2)))
                if th3s is None:
                    return None
                R234_u4 = r234(self.u4)
                distinct = distinct and angles_distinct([(v,) for v in th3s])
                for th3 in th3s:
                    x = _add(rotate(h3, th3, _sub(r4, r3)), r3)
                    th2 = pk1(h2, _sub(x, r2), _sub(q4, r2))
                    if th2 is None:
                        return None
                    th4 = pk1(h4, self.u4, rotate(h3, -th3, rotate(h2, -th2, R234_u4)))  # R4 = R3ᵀ R2ᵀ R234
                    if th4 is None:
                        return None
                    candidates.append((th1, th2, th3, th4, th5, th6))
        return single_pose_solution(self.chain, candidates, target, tolerance, self.limits, respect_limits, "paden_kahan", names, distinct)
