"""
Subproblem 6 (beyond the 3R lecture; IK-Geo's subproblem 6): two angles.

Two angles in two circle–plane equations.

Find every (θ1, θ2) with, for unit axes ``k1``, ``k2`` through the origin::

    h1ᵀ R(k1, θ1) p1 + h2ᵀ R(k2, θ2) p2 = d1
    h3ᵀ R(k1, θ1) p3 + h4ᵀ R(k2, θ2) p4 = d2

Each term is linear in (cθ, sθ) (Rodrigues, the robotics cheat sheet, as in SP4)::

    hᵀ R(k, θ) p = a cθ + b sθ + e,   a = hᵀp⊥,  b = hᵀ(k × p),  e = (hᵀk)(kᵀp)

so with ``x1 = (cθ1, sθ1)``, ``x2 = (cθ2, sθ2)`` the system is
``A1 x1 + A2 x2 = r`` (2×2 blocks, ``r = d - e``).  When a block is
invertible — the better conditioned one is taken, say ``A2`` — the other
unit vector follows linearly, ``x2 = g - B x1`` with ``B = A2⁻¹A1``,
``g = A2⁻¹r``, and ``|x2|² = 1`` is a conic in ``x1`` met with the unit circle::

    F(θ1) = x1ᵀ (BᵀB) x1 - 2 (Bᵀg)ᵀ x1 + gᵀg - 1 = 0
          = P c² + 2Q cs + S s² + U c + V s + W

With ``t = tan(θ1/2)`` that is the quartic (descending)
``(P - U + W) t⁴ + (2V - 4Q) t³ + (4S - 2P + 2W) t² + (4Q + 2V) t + (P + U + W)``;
its t⁴ coefficient is F(π), so a vanishing leading coefficient means θ1 = π
is a root (checked separately).  Real roots are polished by Newton steps on
F(θ1) itself, then ``θ2 = atan2`` of ``x2``.  Up to four solutions, in four
slots: the quartic's roots ascending, θ1 = π last; a slot whose candidate
failed stays NaN (absent solutions are not moved to the end).

No solution exactly (no real root): no candidate, ``exact`` False (no
least-squares answer is attempted).  Both blocks singular (the equations
do not determine the angles separately): no candidate, ``degenerate``
True.  Callers check every solution by FK anyway.

:func:`sp6_two_circles_one` (a compiled scalar kernel) is the implementation;
:func:`sp6_two_circles` runs it over a batch.  Conventions in :mod:`._common`.
"""

from __future__ import annotations

from dataclasses import dataclass
import math

import numpy as np

from ._common import as_batch, PK_TOL
from ..geometry.angles import wrap
from ..geometry.vec3 import cross, dot, norm, scale, sub, vec
from ..numerics.jit import batch_kernel, kernel, prange
from ..numerics.polynomial import IMAG_TOL, LEADING_TOL, quartic_real_roots_one

# |det| of a block relative to |p||p'| of its two terms: below this it is singular
DEGENERATE_DET = 1e-9


@kernel
def _term(h, k, p):
    """Return (a, b, e) of ``hᵀ R(k, θ) p = a cθ + b sθ + e``."""
    kp = dot(k, p)
    return dot(h, sub(p, scale(kp, k))), dot(h, cross(k, p)), dot(h, k) * kp


@kernel
def _relative_det(a00, a01, a10, a11, pa, pb):
    """|det A| / (|pa| |pb|) for a block A whose rows come from ``pa``, ``pb``: 0 singular, ≤ 1."""
    size = norm(pa) * norm(pb)
    return abs(a00 * a11 - a01 * a10) / size if size > 0 else 0.0


@kernel
def _conic_f(P, Q, S, U, V, W, th):
    """F(θ) of the module docstring and its derivative."""
    c, s = math.cos(th), math.sin(th)
    return (
        P * c * c + 2.0 * Q * c * s + S * s * s + U * c + V * s + W,
        2.0 * (S - P) * c * s + 2.0 * Q * (c * c - s * s) - U * s + V * c,
    )


@kernel
def _conic_on_unit_circle(b00, b01, b10, b11, g0, g1, theta):
    """Every θ with ``|g - B (cθ, sθ)| = 1`` into ``theta`` (4,), NaN-padded (module docstring)."""
    P, Q, S = b00 * b00 + b10 * b10, b00 * b01 + b10 * b11, b01 * b01 + b11 * b11  # BᵀB
    U, V = -2.0 * (b00 * g0 + b10 * g1), -2.0 * (b01 * g0 + b11 * g1)  # -2 Bᵀg
    W = g0 * g0 + g1 * g1 - 1.0
    coeffs = np.empty(5)
    coeffs[0], coeffs[1], coeffs[2] = P - U + W, 2.0 * V - 4.0 * Q, 4.0 * S - 2.0 * P + 2.0 * W
    coeffs[3], coeffs[4] = 4.0 * Q + 2.0 * V, P + U + W
    magnitude = abs(P) + abs(Q) + abs(S) + abs(U) + abs(V) + abs(W) + 1.0
    degree = quartic_real_roots_one(coeffs, IMAG_TOL, LEADING_TOL, magnitude, False, False, theta)
    for j in range(4):
        theta[j] = 2.0 * math.atan(theta[j])
    if 0 <= degree < 4:
        theta[3] = math.pi  # the root at t = ∞ (the last slot is free when the degree dropped)
    for j in range(4):
        th = theta[j]
        if th != th:
            continue
        for _ in range(4):  # Newton on F(θ), a step kept only where it lowers |F|
            f, df = _conic_f(P, Q, S, U, V, W, th)
            cand = th - (f / df if df != 0.0 else 0.0)
            if abs(_conic_f(P, Q, S, U, V, W, cand)[0]) < abs(f):
                th = cand
        theta[j] = th


@kernel
def sp6_two_circles_one(h1, h2, h3, h4, k1, k2, p1, p2, p3, p4, d1, d2, tol=PK_TOL):
    """
    Every (θ1, θ2) solving the two equations of the module docstring, for one problem.

    ``h1`` … ``h4``, ``k1``, ``k2``, ``p1`` … ``p4``: 3-tuples of floats (unit
    ``h``, unit axes ``k`` through the origin); ``d1``, ``d2``: floats;
    ``tol``: ``PK_TOL`` (a candidate's ``x2`` must be within √tol of the unit circle).

    Returns ``(count, theta1_0, theta2_0, theta1_1, theta2_1, theta1_2,
    theta2_2, theta1_3, theta2_3, exact, degenerate)``: four solution slots,
    angles in ``(-π, π]``, NaN in a slot without a solution (anywhere among the
    four); ``count`` how many are set; ``exact`` ``count > 0``; ``degenerate``
    both blocks singular (then no slot is set).
    """
    a1, b1, e1 = _term(h1, k1, p1)
    a2, b2, e2 = _term(h2, k2, p2)
    a3, b3, e3 = _term(h3, k1, p3)
    a4, b4, e4 = _term(h4, k2, p4)
    r0, r1 = d1 - e1 - e2, d2 - e3 - e4
    det1 = _relative_det(a1, b1, a3, b3, p1, p3)
    det2 = _relative_det(a2, b2, a4, b4, p2, p4)
    nan = math.nan
    if det1 < DEGENERATE_DET and det2 < DEGENERATE_DET:
        return 0, nan, nan, nan, nan, nan, nan, nan, nan, False, True
    solve_for_2 = det2 >= det1  # eliminate the angle whose block is better conditioned
    if solve_for_2:
        m00, m01, m10, m11, n00, n01, n10, n11 = a2, b2, a4, b4, a1, b1, a3, b3
    else:
        m00, m01, m10, m11, n00, n01, n10, n11 = a1, b1, a3, b3, a2, b2, a4, b4
    det = m00 * m11 - m01 * m10
    i00, i01, i10, i11 = m11 / det, -m01 / det, -m10 / det, m00 / det
    b00, b01 = i00 * n00 + i01 * n10, i00 * n01 + i01 * n11  # B = M⁻¹ N
    b10, b11 = i10 * n00 + i11 * n10, i10 * n01 + i11 * n11
    g0, g1 = i00 * r0 + i01 * r1, i10 * r0 + i11 * r1  # g = M⁻¹ r
    free_angle = np.empty(4)
    _conic_on_unit_circle(b00, b01, b10, b11, g0, g1, free_angle)
    t1, t2 = np.full(4, nan), np.full(4, nan)
    count = 0
    near = math.sqrt(tol)
    for j in range(4):
        th = free_angle[j]
        if th != th:
            continue
        c, s = math.cos(th), math.sin(th)
        y0, y1 = g0 - (b00 * c + b01 * s), g1 - (b10 * c + b11 * s)
        # a near-real pair the root finder kept lands x2 near the unit circle, not far off it
        if abs(math.sqrt(y0 * y0 + y1 * y1) - 1.0) <= near:
            other = math.atan2(y1, y0)
            t1[j], t2[j] = (wrap(th), wrap(other)) if solve_for_2 else (wrap(other), wrap(th))
            count += 1
    return count, t1[0], t2[0], t1[1], t2[1], t1[2], t2[2], t1[3], t2[3], count > 0, False


@dataclass
class SP6Result:
    theta1: np.ndarray  # (N, 4), NaN where absent
    theta2: np.ndarray  # (N, 4)
    exact: np.ndarray  # (N,) at least one solution
    degenerate: np.ndarray  # (N,) both 2×2 blocks singular


@batch_kernel
def _sp6_rows(h1, h2, h3, h4, k1, k2, p1, p2, p3, p4, d1, d2, tol):
    n = h1.shape[0]
    theta1, theta2 = np.empty((n, 4)), np.empty((n, 4))
    exact, degenerate = np.empty(n, dtype=np.bool_), np.empty(n, dtype=np.bool_)
    for i in prange(n):
        r = sp6_two_circles_one(
            vec(h1[i]),
            vec(h2[i]),
            vec(h3[i]),
            vec(h4[i]),
            vec(k1[i]),
            vec(k2[i]),
            vec(p1[i]),
            vec(p2[i]),
            vec(p3[i]),
            vec(p4[i]),
            d1[i],
            d2[i],
            tol,
        )
        theta1[i, 0], theta2[i, 0], theta1[i, 1], theta2[i, 1] = r[1], r[2], r[3], r[4]
        theta1[i, 2], theta2[i, 2], theta1[i, 3], theta2[i, 3] = r[5], r[6], r[7], r[8]
        exact[i], degenerate[i] = r[9], r[10]
    return theta1, theta2, exact, degenerate


def sp6_two_circles(h1, h2, h3, h4, k1, k2, p1, p2, p3, p4, d1, d2, tol=PK_TOL) -> SP6Result:
    """
    Every (θ1, θ2) solving the module docstring's equations: the kernel on every row.

    :func:`sp6_two_circles_one` on each row of the broadcast inputs.
    """
    args = as_batch(h1, h2, h3, h4, k1, k2, p1, p2, p3, p4, d1, d2, scalars=2)
    return SP6Result(*_sp6_rows(args[0].shape[0], *args, float(tol)))
