"""The single-target fast path of ``pieper`` (3R): the same elimination in scalar float arithmetic.

numpy's cost per operation on one-element arrays dominates a single 3R solve,
so for one point target the generic case is done here with Python floats and
``math`` (the quartic by Ferrari's closed form, verified, else one 4×4
eigenvalue call).  It follows
:mod:`.pieper` step for step — invariants, conic, quartic in tan(θ3/2),
polish on the closure, θ2 and θ1 by oriented angles, FK check on the POE
chain, limits, ordering — and gives the same :class:`~ik_core.branches.Solution`.
Whenever a case is not the generic one (axes 1 ∥ 2, a vanishing t⁴
coefficient or closure, a root that does not polish to a simple one, a free
joint, merging branches, no branch, limits wider than one turn) it returns
None and the caller takes the vectorized path, which handles them all.
"""

from __future__ import annotations

import cmath
import dataclasses
import math

import numpy as np

from ..branches import LimitPlan, Solution, angles_distinct, single_solution
from ..numerics.polynomial import AMBIGUOUS_IMAG, IMAG_TOL
from ..numerics.quartic_closed_form import quartic_roots
from ..subproblems.scalar import poe_point

DOUBLE_ROOT_SPLIT = 4.0  # how many times √(coefficient error / size) a double root's imaginary part may reach (pieper's too)
# a root pair whose imaginary part (relative to 1 + |t|², i.e. in θ) is below this is kept as a candidate (its real
# part polished, FK judging it): a double root splits by √(target rounding / the fold's curvature), and a flat fold
# (axes 2, 3 1e-4 rad from antiparallel) split exact tangents into ±1.3e-6 — the default 1e-6 had dropped them
NEAR_REAL_PAIR = 1e-4
# a closure whose coefficients are all below this many times their own error is taken as identically zero (joint 3 free)
FLAT_CLOSURE = 100.0
NEAR_PI_LEAD = 1e-6  # below this relative t⁴ coefficient θ3 = π is also tried: the general path's business
NO_REAL_THETA3 = "unreachable: no real θ3 satisfies the closure E² + z_m² = F1² + F2² (seed 000)"
CLEARLY_COMPLEX = 1e-2  # every root's |imaginary part| above this (relative to 1 + |t|²): no real root, nearly double or not



class SingleTarget:
    """Per-chain constants of the fast path (plain floats and tuples)."""

    def __init__(self, chain, model):
        # the model's scalars as Python floats: arithmetic on numpy scalars costs several times more
        self.m = dataclasses.replace(model, **{f.name: float(getattr(model, f.name)) for f in dataclasses.fields(model)
                                               if isinstance(getattr(model, f.name), (float, np.floating))})
        self.B = [list(map(float, row)) for row in model.base_inv[:3, :3]]
        self.b = list(map(float, model.base_inv[:3, 3]))
        self.tool = tuple(map(float, chain.home[:3, 3]))
        # the joints' axes and axis points, last joint first (the FK check turns the tool point from the tip inwards)
        self.axes_rev = [tuple(map(float, a)) for a in chain.axes[::-1]]
        self.points_rev = [tuple(map(float, p)) for p in chain.points[::-1]]
        self.limits = LimitPlan(chain.limits)
        self.F1, self.F2, self.uz, self.F3, self.F4 = (tuple(map(float, v)) for v in (model.F1, model.F2, model.uz, model.F3, model.F4))
        self.off = tuple(map(float, model.theta_offset))
        s2 = self.m.s_alpha1**2 if not self.m.parallel_12 else 1.0  # parallel_12 never takes this path
        self.F3_sq = sum(v * v for v in self.F3)
        if not self.m.parallel_12:  # the target-independent parts of the conic (see solve)
            self.inv2a, self.inv_s = 1.0 / (2.0 * self.m.a1), 1.0 / self.m.s_alpha1
            E0, E1 = -self.F3[0] * self.inv2a, -self.F3[1] * self.inv2a
            Z0, Z1 = -self.F4[0] * self.inv_s, -self.F4[1] * self.inv_s
            (a0, a1, a2), (b0, b1, b2) = self.F1, self.F2
            self.EZ01 = (E0, E1, Z0, Z1)
            self.conic_const = (E0 * E0 + Z0 * Z0 - a0 * a0 - b0 * b0, E0 * E1 + Z0 * Z1 - a0 * a1 - b0 * b1,
                                E1 * E1 + Z1 * Z1 - a1 * a1 - b1 * b1)
            self.F12_02, self.F12_12, self.F12_22 = a0 * a2 + b0 * b2, a1 * a2 + b1 * b2, a2 * a2 + b2 * b2
        self.mag_const = 4.0 * (sum(v * v for v in self.F1) + sum(v * v for v in self.F2)) + sum(v * v for v in self.F4) / s2

    def fk_point(self, q):
        """The tool point at q by the POE chain (seed 002)."""
        return poe_point(self.axes_rev, self.points_rev, self.tool, (q[2], q[1], q[0]))

    def _coefficient_error(self, R, z, magnitude):
        """The closure coefficients' error: pieper's ``closure_rounding`` plus the model's miss, for one target."""
        m = self.m
        eps = 2.220446049250313e-16
        err = eps * magnitude + 2.0 * math.sqrt(magnitude) * eps * (
            (abs(R) + m.F3_gross) / (2.0 * abs(m.a1)) + (abs(z) + m.uz_gross) / abs(m.s_alpha1))
        return err + m.model_miss * magnitude

    def _double_root_split(self, R, z, magnitude, big):
        """How far a double root may split off the real axis here (the general path's tolerance, same formula)."""
        return DOUBLE_ROOT_SPLIT * math.sqrt(self._coefficient_error(R, z, magnitude) / big)

    def solve(self, p, tolerance, respect_limits, names):
        m = self.m
        if m.parallel_12:
            return None
        B, b = self.B, self.b
        x = B[0][0] * p[0] + B[0][1] * p[1] + B[0][2] * p[2] + b[0]
        y = B[1][0] * p[0] + B[1][1] * p[1] + B[1][2] * p[2] + b[1]
        z = B[2][0] * p[0] + B[2][1] * p[1] + B[2][2] * p[2] + b[2] - m.d1
        R = x * x + y * y + z * z
        inv2a, inv_s = self.inv2a, self.inv_s
        F3, F1, F2 = self.F3, self.F1, self.F2
        # the conic Q = E Eᵀ + Z Zᵀ - F1 F1ᵀ - F2 F2ᵀ (E, Z in the basis (c3, s3, 1)); only the constant
        # terms E2 = (R - F3₂)/(2 a1), Z2 = (z - F4₂)/sin α1 depend on the target, so A, B, C are the chain's
        E2, Z2 = (R - F3[2]) * inv2a, (z - self.F4[2]) * inv_s
        A, Bc, C = self.conic_const
        E0, E1, Z0, Z1 = self.EZ01
        D = E0 * E2 + Z0 * Z2 - self.F12_02
        Ec = E1 * E2 + Z1 * Z2 - self.F12_12
        F = E2 * E2 + Z2 * Z2 - self.F12_22
        coeffs = (A - 2 * D + F, -4 * Bc + 4 * Ec, -2 * A + 4 * C + 2 * F, 4 * Bc + 4 * Ec, A + 2 * D + F)
        big = max(abs(coeffs[0]), abs(coeffs[1]), abs(coeffs[2]), abs(coeffs[3]), abs(coeffs[4]))
        magnitude = self.mag_const + (R * R + self.F3_sq) * inv2a * inv2a * 4.0 + z * z * inv_s * inv_s
        if big <= 1e-13 * magnitude or abs(coeffs[0]) <= NEAR_PI_LEAD * big or big <= FLAT_CLOSURE * self._coefficient_error(R, z, magnitude):
            return None  # closure ≡ 0 (or within its error of 0) or a root at or near t = ∞ (θ3 ≈ π): the general path checks them
        ev = np.empty(4, dtype=complex)
        roots = [(t.real, t.imag) for t in ev.tolist()] if quartic_roots(np.array(coeffs), ev) else None
        if roots is None or any(0.0 < abs(ti) < AMBIGUOUS_IMAG * (1.0 + abs(tr)) for tr, ti in roots):
            # the closed form failed its check, or a pair is nearly real (a near-double root, where
            # the eigenvalues are more accurate): eigenvalues of the companion matrix
            lead = coeffs[0]
            comp = np.zeros((4, 4))
            comp[0] = [-c / lead for c in coeffs[1:]]
            comp[1, 0] = comp[2, 1] = comp[3, 2] = 1.0
            roots = [(t.real, t.imag) for t in np.linalg.eigvals(comp).tolist()]
        if all(abs(ti) >= CLEARLY_COMPLEX * (1.0 + tr * tr + ti * ti) for tr, ti in roots):  # in θ, as below
            # no root anywhere near the real axis: unreachable, in the general path's words (no fallback needed)
            return Solution(np.empty((0, 3)), np.empty(0), [], NO_REAL_THETA3, "pieper", list(names))
        conv = 1e-15 * magnitude
        tol = m.length_tol
        found = []
        for t, t_imag in roots:
            size = 1.0 + t * t + t_imag * t_imag  # t = tan(θ/2): dθ = 2 dt/(1 + t²), as quartic_real_roots(half_angle=True)
            if abs(t_imag) > IMAG_TOL * size:
                if abs(t_imag) <= NEAR_REAL_PAIR * size or (
                        abs(t_imag) <= CLEARLY_COMPLEX * size and abs(t_imag) <= self._double_root_split(R, z, magnitude, big) * size):
                    return None  # a tangent pair split by rounding: the general path keeps it
                continue
            th3 = 2.0 * math.atan(t) if t_imag == 0.0 else 2.0 * cmath.atan(complex(t, t_imag)).real  # a near-real pair: Re θ
            g = 0.0
            for _ in range(5):  # Newton on the closure g(θ3) (seed 000's conic on the unit circle)
                c, s = math.cos(th3), math.sin(th3)
                g = A * c * c + 2 * Bc * c * s + C * s * s + 2 * D * c + 2 * Ec * s + F
                if abs(g) <= conv:
                    break
                dg = 2 * ((C - A) * c * s + Bc * (c * c - s * s) - D * s + Ec * c)
                if dg == 0.0:
                    break
                th3 -= g / dg
            if abs(g) > conv:
                return None  # near a double root: the general path polishes on g' too and merges
            th3 = math.remainder(th3, 2.0 * math.pi)  # what is returned is what FK checks
            c3, s3 = math.cos(th3), math.sin(th3)
            f1 = F1[0] * c3 + F1[1] * s3 + F1[2]
            f2 = F2[0] * c3 + F2[1] * s3 + F2[2]
            uz = self.uz[0] * c3 + self.uz[1] * s3 + self.uz[2]
            e = (R - (F3[0] * c3 + F3[1] * s3 + F3[2])) * inv2a
            if f1 * f1 + f2 * f2 <= tol * tol or math.hypot(x, y) <= tol:
                return None  # a free joint: representatives are the general path's business
            zm = (z - m.c_alpha1 * uz) * inv_s
            th2 = math.atan2(zm, e) - math.atan2(-f2, f1)
            Cy = m.c_alpha1 * zm - m.s_alpha1 * uz
            th1 = math.atan2(y, x) - math.atan2(Cy, m.a1 + e)
            q = (th1 - self.off[0], th2 - self.off[1], th3 - self.off[2])
            fx = self.fk_point(q)
            res = math.sqrt((fx[0] - p[0]) ** 2 + (fx[1] - p[1]) ** 2 + (fx[2] - p[2]) ** 2)
            if res <= tolerance:
                found.append((q, res))
        # the branches differ where their θ3 differ (θ1, θ2 follow from θ3)
        return single_solution(found, self.limits, respect_limits, "pieper", names, angles_distinct([(q[2],) for q, _ in found]))
