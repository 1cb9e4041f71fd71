"""Subproblem 6 (beyond the seed; IK-Geo's subproblem 6): two angles, two circle–plane equations.

Find every (θ1, θ2) with, for unit axes ``k1``, ``k2`` through the origin::

    h1ᵀ R(k1, θ1) p1 + h2ᵀ R(k2, θ2) p2 = d1
    h3ᵀ R(k1, θ1) p3 + h4ᵀ R(k2, θ2) p4 = d2

Each term is linear in (cθ, sθ) (Rodrigues, seed 002, as in SP4)::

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
F(θ1) itself, then ``θ2 = atan2`` of ``x2``.  Up to four solutions.

No solution exactly (no real root): no candidate, ``exact`` False (no
least-squares answer is attempted).  Both blocks singular (the equations
do not determine the angles separately): no candidate, ``degenerate``
True.  Callers check every solution by FK anyway.
"""

from dataclasses import dataclass

import numpy as np

from ..numerics import quartic_real_roots
from ._common import PK_TOL, as_batch, dot, norm

DEGENERATE_DET = 1e-9  # |det| of a block relative to |p||p'| of its two terms: below this it is singular


@dataclass
class SP6Result:
    theta1: np.ndarray  # (N, 4), NaN where absent
    theta2: np.ndarray  # (N, 4)
    exact: np.ndarray  # (N,) at least one solution
    degenerate: np.ndarray  # (N,) both 2×2 blocks singular


def _term(h, k, p):
    """(a, b, e) of ``hᵀ R(k, θ) p = a cθ + b sθ + e`` (batched)."""
    kp = dot(k, p)
    return dot(h, p - kp[:, None] * k), dot(h, np.cross(k, p)), dot(h, k) * kp


def _relative_det(A, pa, pb):
    """|det A| / (|pa| |pb|) for (N, 2, 2) blocks whose rows come from ``pa``, ``pb``: 0 singular, at most 1."""
    det = A[:, 0, 0] * A[:, 1, 1] - A[:, 0, 1] * A[:, 1, 0]
    size = norm(pa) * norm(pb)
    with np.errstate(invalid="ignore", divide="ignore"):
        return np.where(size > 0, np.abs(det) / size, 0.0)


def _conic_on_unit_circle(B, g):
    """Every θ with ``|g - B (cθ, sθ)| = 1``: (N, 4) NaN-padded (see the module docstring)."""
    C = np.einsum("nji,njk->nik", B, B)
    u = np.einsum("nji,nj->ni", B, g)
    P, Q, S = C[:, 0, 0], C[:, 0, 1], C[:, 1, 1]
    U, V, W = -2.0 * u[:, 0], -2.0 * u[:, 1], dot(g, g) - 1.0
    coeffs = np.stack([P - U + W, 2 * V - 4 * Q, 4 * S - 2 * P + 2 * W, 4 * Q + 2 * V, P + U + W], axis=1)
    magnitude = np.abs(P) + np.abs(Q) + np.abs(S) + np.abs(U) + np.abs(V) + np.abs(W) + 1.0
    roots, degree = quartic_real_roots(coeffs, zero_scale=magnitude, polish=False)
    theta = 2.0 * np.arctan(roots)
    at_pi = (degree >= 0) & (degree < 4)
    theta[at_pi, 3] = np.pi  # the root at t = ∞ (the last slot is free when the degree dropped)

    def F(th):
        c, s = np.cos(th), np.sin(th)
        return (P[:, None] * c * c + 2 * Q[:, None] * c * s + S[:, None] * s * s + U[:, None] * c + V[:, None] * s + W[:, None],
                2 * (S - P)[:, None] * c * s + 2 * Q[:, None] * (c * c - s * s) - U[:, None] * s + V[:, None] * c)

    for _ in range(4):  # Newton on F(θ), a step kept only where it lowers |F|
        f, df = F(np.nan_to_num(theta))
        with np.errstate(invalid="ignore", divide="ignore"):
            step = np.where(df != 0.0, f / df, 0.0)
        cand = theta - step
        better = np.abs(F(np.nan_to_num(cand))[0]) < np.abs(f)
        theta = np.where(better & np.isfinite(theta), cand, theta)
    return theta


def sp6_two_circles(h1, h2, h3, h4, k1, k2, p1, p2, p3, p4, d1, d2, tol=PK_TOL) -> SP6Result:
    """Every (θ1, θ2) solving the two equations of the module docstring (batched)."""
    h1, h2, h3, h4, k1, k2, p1, p2, p3, p4, d1, d2 = as_batch(h1, h2, h3, h4, k1, k2, p1, p2, p3, p4, d1, d2, scalars=2)
    a1, b1, e1 = _term(h1, k1, p1)
    a2, b2, e2 = _term(h2, k2, p2)
    a3, b3, e3 = _term(h3, k1, p3)
    a4, b4, e4 = _term(h4, k2, p4)
    A1 = np.stack([np.stack([a1, b1], 1), np.stack([a3, b3], 1)], 1)
    A2 = np.stack([np.stack([a2, b2], 1), np.stack([a4, b4], 1)], 1)
    r = np.stack([d1 - e1 - e2, d2 - e3 - e4], axis=1)
    det1, det2 = _relative_det(A1, p1, p3), _relative_det(A2, p2, p4)
    degenerate = np.maximum(det1, det2) < DEGENERATE_DET
    solve_for_2 = det2 >= det1  # eliminate the angle whose block is better conditioned
    M = np.where(solve_for_2[:, None, None], A2, A1)
    G = np.where(solve_for_2[:, None, None], A1, A2)
    M = np.where(degenerate[:, None, None], np.eye(2), M)
    Minv = np.linalg.inv(M)
    B = Minv @ G
    g = np.einsum("nij,nj->ni", Minv, r)
    free_angle = _conic_on_unit_circle(B, g)
    x = np.stack([np.cos(free_angle), np.sin(free_angle)], axis=-1)  # (N, 4, 2)
    y = g[:, None, :] - np.einsum("nij,nkj->nki", B, x)
    other = np.arctan2(y[..., 1], y[..., 0])
    ok = np.isfinite(free_angle) & ~degenerate[:, None]
    ok &= np.abs(np.linalg.norm(y, axis=-1) - 1.0) <= np.sqrt(tol)  # a near-real pair kept by the root finder, not far off the circle
    free_angle, other = np.where(ok, free_angle, np.nan), np.where(ok, other, np.nan)
    theta1 = np.where(solve_for_2[:, None], free_angle, other)
    theta2 = np.where(solve_for_2[:, None], other, free_angle)
    wrap = lambda t: (t + np.pi) % (2 * np.pi) - np.pi  # noqa: E731
    return SP6Result(wrap(theta1), wrap(theta2), ok.any(axis=1), degenerate)
