"""
Paden–Kahan subproblem 3: rotate p about k to a distance δ from q (the 3R lecture, "PK3").

Find every θ with ``|R(k, θ) p - q| = δ`` (unit ``k`` through the origin).
The orbit of p is a circle; the distance constraint is a sphere; slicing the
sphere by the orbit plane gives a second circle (the 3R lecture, "Planar reduction")::

    c = (kᵀp) k,  p⊥ = p - c,  r = |p⊥|
    h = kᵀ(q - c),  q⊥ = (I - k kᵀ)(q - c),  d = |q⊥|
    δ⊥ = √(δ² - h²)                                      first check: δ² - h² ≥ 0
    |r - δ⊥| ≤ d ≤ r + δ⊥                                second check
    γ = atan2(kᵀ(p⊥ × q⊥), p⊥ᵀ q⊥),  φ = arccos((r² + d² - δ⊥²) / (2 r d))
    θ = γ ± φ

Two solutions for 0 < φ < π; one when the circles touch (``φ = 0`` or π,
reached by clamping within ``PK_TOL``); none exactly otherwise — then the
closest θ (γ when δ is below the smallest reachable distance, γ + π when it
is above the largest) with ``exact`` False.  Degenerate: ``r = 0`` (p on the
axis) or ``d = 0`` (q on the axis): the distance does not depend on θ;
θ = 0 with ``free`` (exact iff that distance equals δ).

:func:`pk3_circle_sphere_one` (a compiled scalar kernel) is the implementation;
:func:`pk3_circle_sphere` runs it over a batch.  Conventions in :mod:`._common`.
"""

from __future__ import annotations

from dataclasses import dataclass
import math

import numpy as np

from ._common import angle_pair, as_batch, PK_TOL, sqrt_snapped_one
from ..geometry.angles import wrap
from ..geometry.vec3 import cross, dot, norm, scale, sub, vec
from ..numerics.jit import batch_kernel, kernel, prange


@kernel
def pk3_circle_sphere_one(k, p, q, delta, tol=PK_TOL):
    """
    Every θ with ``|R(k, θ) p - q| = δ`` for one problem (see the module docstring).

    ``k``, ``p``, ``q``: 3-tuples of floats (``k`` a unit axis through the
    origin); ``delta``: float; ``tol``: ``PK_TOL`` relative to
    ``max(|p|, |q|, |δ|)``.

    Returns ``(count, theta_a, theta_b, exact, free)``: ``count`` (1 or 2)
    angles in ``(-π, π]``, ``theta_b`` NaN when count is 1 (a tangency, a
    least-squares answer or a free θ); ``free``: the distance does not depend on θ.
    """
    sc = max(max(max(norm(p), norm(q)), abs(delta)), 1e-300)
    ltol = tol * sc
    c = scale(dot(k, p), k)
    p_perp = sub(p, c)
    r = norm(p_perp)
    qc = sub(q, c)
    h = dot(k, qc)
    q_perp = sub(qc, scale(h, k))
    d = norm(q_perp)
    if r <= ltol or d <= ltol:
        dist0 = math.sqrt(r * r + d * d + h * h)  # |R p - q| when r·d = 0: independent of θ
        return 1, 0.0, math.nan, abs(dist0 - delta) <= ltol, True
    dperp_sq = delta * delta - h * h
    dperp = sqrt_snapped_one(dperp_sq, sc * sc)
    gamma = math.atan2(dot(k, cross(p_perp, q_perp)), dot(p_perp, q_perp))
    feasible = (
        dperp_sq >= -2.0 * ltol * sc and abs(r - dperp) <= d + ltol and d <= r + dperp + ltol
    )
    if feasible:
        cos_phi = (r * r + d * d - dperp * dperp) / (2.0 * r * d)
        count, a, b = angle_pair(gamma, math.acos(min(max(cos_phi, -1.0), 1.0)))
        return count, wrap(a), wrap(b), True, False
    # least squares: the closest reachable distance; δ above the largest one: turn p away from q
    return 1, wrap(gamma + math.pi if dperp > r + d else gamma), math.nan, False, False


@dataclass
class PK3Result:
    theta: np.ndarray  # (N, 2), NaN where absent
    exact: np.ndarray  # (N,) bool
    free: np.ndarray  # (N,) bool: distance independent of θ


@batch_kernel
def _pk3_rows(k, p, q, delta, tol):
    n = k.shape[0]
    theta = np.empty((n, 2))
    exact = np.empty(n, dtype=np.bool_)
    free = np.empty(n, dtype=np.bool_)
    for i in prange(n):
        _, theta[i, 0], theta[i, 1], exact[i], free[i] = pk3_circle_sphere_one(
            vec(k[i]), vec(p[i]), vec(q[i]), delta[i], tol
        )
    return theta, exact, free


def pk3_circle_sphere(k, p, q, delta, tol=PK_TOL) -> PK3Result:
    """Every θ with ``|R(k, θ) p - q| = δ``: :func:`pk3_circle_sphere_one` on every row."""
    k, p, q, delta = as_batch(k, p, q, delta, scalars=1)
    return PK3Result(*_pk3_rows(k.shape[0], k, p, q, delta, float(tol)))
