"""Paden–Kahan subproblem 3: rotate p about k to a distance δ from q (seed 000, "PK3").

Find every θ with ``|R(k, θ) p - q| = δ`` (unit ``k`` through the origin).
The orbit of p is a circle; the distance constraint is a sphere; slicing the
sphere by the orbit plane gives a second circle (seed 000, "Planar reduction")::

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
"""

from dataclasses import dataclass

import numpy as np

from ._common import PK_TOL, angle_pair, as_batch, dot, norm, sqrt_snapped


@dataclass
class PK3Result:
    theta: np.ndarray  # (N, 2), NaN where absent
    exact: np.ndarray  # (N,) bool
    free: np.ndarray  # (N,) bool: distance independent of θ


def pk3_circle_sphere(k, p, q, delta, tol=PK_TOL) -> PK3Result:
    """Every θ with ``|R(k, θ) p - q| = δ`` (batched; see the module docstring)."""
    k, p, q, delta = as_batch(k, p, q, delta, scalars=1)
    scale = np.maximum(np.maximum(np.maximum(norm(p), norm(q)), np.abs(delta)), 1e-300)
    ltol = tol * scale
    c = dot(k, p)[:, None] * k
    p_perp = p - c
    r = norm(p_perp)
    qc = q - c
    h = dot(k, qc)
    q_perp = qc - h[:, None] * k
    d = norm(q_perp)
    dperp_sq = delta**2 - h**2
    dperp = sqrt_snapped(dperp_sq, scale**2)
    gamma = np.arctan2(dot(k, np.cross(p_perp, q_perp)), dot(p_perp, q_perp))
    degenerate = (r <= ltol) | (d <= ltol)
    with np.errstate(invalid="ignore", divide="ignore"):
        cos_phi = (r**2 + d**2 - dperp**2) / (2.0 * r * d)
    feasible = (dperp_sq >= -2.0 * ltol * scale) & (np.abs(r - dperp) <= d + ltol) & (d <= r + dperp + ltol)
    phi = np.arccos(np.clip(cos_phi, -1.0, 1.0))
    theta = angle_pair(gamma, phi, feasible & ~degenerate)
    # least squares: the closest reachable distance
    ls = ~feasible & ~degenerate
    too_far = dperp > r + d  # δ above the largest distance: turn p away from q
    theta[ls, 0] = np.where(too_far[ls], gamma[ls] + np.pi, gamma[ls])
    free = degenerate
    dist0 = np.sqrt(r**2 + d**2 + h**2)  # |R p - q| when r·d = 0: independent of θ
    theta[free, 0] = 0.0
    exact = np.where(degenerate, np.abs(dist0 - delta) <= ltol, feasible)
    theta = (theta + np.pi) % (2 * np.pi) - np.pi
    return PK3Result(theta, exact, free)
