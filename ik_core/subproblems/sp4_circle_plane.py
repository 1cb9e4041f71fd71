"""
Subproblem 4 (beyond the 3R lecture; IK-Geo's subproblem 4): a circle meets a plane.

Find every θ with ``hᵀ R(k, θ) p = d`` for unit ``h``, unit ``k`` through the
origin.  With Rodrigues (the robotics cheat sheet), ``R p = (kᵀp) k + cθ p⊥ + sθ (k × p)``::

    A cθ + B sθ = e,   A = hᵀp⊥,  B = hᵀ(k × p),  e = d - (hᵀk)(kᵀp)
    θ = atan2(B, A) ± φ,   φ = atan2(√(A² + B² - e²), e)   (= arccos(e / √(A² + B²)))

Two solutions, one (tangent, clamped within ``PK_TOL``), or none exactly —
then the closest θ (``atan2(B, A)`` for ``e`` above the reach, ``+ π`` below)
with ``exact`` False.  If ``A = B = 0`` the height does not depend on θ
(``free``; exact iff ``e = 0``).  ``A² + B² - e²`` within rounding of 0
(``TANGENT_SQ`` relative to ``A² + B²``, i.e. φ below 4e-8 rad) is 0: a
tangency stays one exact solution instead of two √ε apart (as in PK3).  Used
for 3R arms with parallel axes 2 ∥ 3 (the height along those axes fixes θ1) and
for the three-parallel 6R family (θ1 from the offset along the parallel axes,
θ5 from orientation).

:func:`sp4_circle_plane_one` (a compiled scalar kernel) is the implementation;
:func:`sp4_circle_plane` runs it over a batch.  Conventions in :mod:`._common`.
"""

from __future__ import annotations

from dataclasses import dataclass
import math

import numpy as np

from ._common import angle_pair, as_batch, PK_TOL, SNAP_SQ, sqrt_snapped_one
from ..geometry.angles import wrap
from ..geometry.vec3 import cross, dot, norm, scale, sub, vec
from ..numerics.jit import batch_kernel, kernel, prange

# the rounding of e² (a few ε): smaller than PK3's snap, so a true φ of 1e-7 is kept
TANGENT_SQ = 8 * np.finfo(float).eps


@kernel
def sp4_circle_plane_one(h, k, p, d, tol=PK_TOL):
    """
    Every θ with ``hᵀ R(k, θ) p = d`` for one problem (see the module docstring).

    ``h``, ``k``, ``p``: 3-tuples of floats (``h``, ``k`` unit, ``k`` through
    the origin); ``d``: float; ``tol``: ``PK_TOL`` relative to ``max(|p|, |d|)``.

    Returns ``(count, theta_a, theta_b, exact, free)``: ``count`` (1 or 2)
    angles in ``(-π, π]``, ``theta_b`` NaN when count is 1 (a tangency, a
    least-squares answer or a free θ); ``free``: the height does not depend on θ.
    """
    ltol = tol * max(max(norm(p), abs(d)), 1e-300)
    kp = dot(k, p)
    A = dot(h, sub(p, scale(kp, k)))
    B = dot(h, cross(k, p))
    e = d - dot(h, k) * kp
    rho = math.hypot(A, B)
    if rho <= ltol:
        return 1, 0.0, math.nan, abs(e) <= ltol, True
    base = math.atan2(B, A)
    if abs(e) <= rho + ltol:
        s = sqrt_snapped_one(rho * rho - e * e, TANGENT_SQ / SNAP_SQ * (rho * rho))
        phi = math.atan2(s, e)
        count, a, b = angle_pair(base, phi)
        return count, wrap(a), wrap(b), True, False
    return 1, wrap(base if e > 0 else base + math.pi), math.nan, False, False


@dataclass
class SP4Result:
    theta: np.ndarray  # (N, 2), NaN where absent
    exact: np.ndarray  # (N,)
    free: np.ndarray  # (N,)


@batch_kernel
def _sp4_rows(h, k, p, d, tol):
    n = h.shape[0]
    theta = np.empty((n, 2))
    exact = np.empty(n, dtype=np.bool_)
    free = np.empty(n, dtype=np.bool_)
    for i in prange(n):
        _, theta[i, 0], theta[i, 1], exact[i], free[i] = sp4_circle_plane_one(
            vec(h[i]), vec(k[i]), vec(p[i]), d[i], tol
        )
    return theta, exact, free


def sp4_circle_plane(h, k, p, d, tol=PK_TOL) -> SP4Result:
    """Every θ with ``hᵀ R(k, θ) p = d``: :func:`sp4_circle_plane_one` on every row."""
    h, k, p, d = as_batch(h, k, p, d, scalars=1)
    return SP4Result(*_sp4_rows(h.shape[0], h, k, p, d, float(tol)))
