"""Subproblem 4 (beyond the seed; IK-Geo's subproblem 4): a circle meets a plane.

Find every θ with ``hᵀ R(k, θ) p = d`` for unit ``h``, unit ``k`` through the
origin.  With Rodrigues (seed 002), ``R p = (kᵀp) k + cθ p⊥ + sθ (k × p)``::

    A cθ + B sθ = e,   A = hᵀp⊥,  B = hᵀ(k × p),  e = d - (hᵀk)(kᵀp)
    θ = atan2(B, A) ± φ,   φ = atan2(√(A² + B² - e²), e)   (= arccos(e / √(A² + B²)))

Two solutions, one (tangent, clamped within ``PK_TOL``), or none exactly —
then the closest θ (``atan2(B, A)`` for ``e`` above the reach, ``+ π`` below)
with ``exact`` False.  If ``A = B = 0`` the height does not depend on θ
(``free``; exact iff ``e = 0``).  ``A² + B² - e²`` within rounding of 0
(``TANGENT_SQ`` relative to ``A² + B²``, i.e. φ below 4e-8 rad) is 0: a
tangency stays one exact solution instead of two √ε apart (as in PK3).  Used for 3R arms with parallel axes 2 ∥ 3
(the height along those axes fixes θ1) and for the three-parallel 6R
family (θ1 from the offset along the parallel axes, θ5 from orientation).
"""

from dataclasses import dataclass

import numpy as np

from ._common import PK_TOL, SNAP_SQ, angle_pair, as_batch, dot, norm, sqrt_snapped

TANGENT_SQ = 8 * np.finfo(float).eps  # the rounding of e² (a few ε): smaller than PK3's snap, so a true φ of 1e-7 is kept


@dataclass
class SP4Result:
    theta: np.ndarray  # (N, 2), NaN where absent
    exact: np.ndarray  # (N,)
    free: np.ndarray  # (N,)


def sp4_circle_plane(h, k, p, d, tol=PK_TOL) -> SP4Result:
    """Every θ with ``hᵀ R(k, θ) p = d`` (batched)."""
    h, k, p, d = as_batch(h, k, p, d, scalars=1)
    scale = np.maximum(np.maximum(norm(p), np.abs(d)), 1e-300)
    ltol = tol * scale
    kp = dot(k, p)
    p_perp = p - kp[:, None] * k
    A = dot(h, p_perp)
    B = dot(h, np.cross(k, p))
    e = d - dot(h, k) * kp
    rho = np.hypot(A, B)
    free = rho <= ltol
    base = np.arctan2(B, A)
    feasible = np.abs(e) <= rho + ltol
    phi = np.arctan2(sqrt_snapped(rho**2 - e**2, TANGENT_SQ / SNAP_SQ * rho**2), e)
    theta = angle_pair(base, phi, feasible & ~free)
    ls = ~feasible & ~free
    theta[ls, 0] = np.where(e[ls] > 0, base[ls], base[ls] + np.pi)
    theta[free, 0] = 0.0
    exact = np.where(free, np.abs(e) <= ltol, feasible)
    theta = (theta + np.pi) % (2 * np.pi) - np.pi
    return SP4Result(theta, exact, free)
