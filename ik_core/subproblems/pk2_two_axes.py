"""Paden–Kahan subproblem 2: rotate p about k2, then about k1, onto q (seed 000, "PK2").

Find every (θ1, θ2) with ``R(k1, θ1) R(k2, θ2) p = q`` for unit axes
``k1``, ``k2`` that meet at the origin.  The intermediate point
``x = R(k2, θ2) p = R(k1, -θ1) q`` keeps ``k2ᵀx = k2ᵀp``, ``k1ᵀx = k1ᵀq`` and
``|x| = |p|``; writing ``x = α k1 + β k2 + γ (k1 × k2)`` with ``b = k1ᵀk2``::

    α = (k1ᵀq - b k2ᵀp) / (1 - b²),    β = (k2ᵀp - b k1ᵀq) / (1 - b²)
    γ² = (|p|² - α² - β² - 2 α β b) / |k1 × k2|²

and ``x± = α k1 + β k2 ± γ (k1 × k2)``.  For orthogonal axes (``b = 0``) this
is the seed's ``x± = ζ ω1 + η ω2 ± γ (ω1 × ω2)`` with ``η = ω2ᵀt``,
``ζ = ω1ᵀq``, ``γ = √(|t|² - η² - ζ²)``.  Then PK1 twice:
``R(k2, θ2) p = x±`` and ``R(k1, θ1) x± = q``.

Outcomes: two solutions (``γ² > 0``: above the rounding snap, even when
inside ``PK_TOL``); one (tangent, ``γ² = 0`` to rounding, or ``γ² < 0``
within ``PK_TOL``; the second slot is NaN); none exactly: for ``γ² < 0`` the
closest answer with ``γ = 0``, for ``|p| ≠ |q|`` the direction-aligning
angles — both with ``exact`` False.
Degenerate inputs: parallel axes (both through the origin, so coincident)
— only θ1 + θ2 matters: θ2 = 0 is returned with ``free2``; p on axis k2
or x on axis k1 — ``free2`` / ``free1``.
"""

from dataclasses import dataclass

import numpy as np

from ._common import PK_TOL, as_batch, dot, norm, sqrt_snapped
from .pk1_point_registration import pk1_rotate_onto


def pk2_plane_terms(u, v, b, s2):
    """PK2's in-plane coefficients ``(α, β, |α k1 + β k2|²)`` from ``u = k1ᵀq̂``, ``v = k2ᵀp̂``, ``b = k1ᵀk2``, ``s2 = |k1 × k2|²``.

    ``α = (u − b v)/s²`` and ``β = (v − b u)/s²`` as in the module docstring, but
    rearranged for nearly parallel axes: α and β grow like 1/s there, and
    ``α² + β² + 2αβb`` cancelled them in their squares (an error of ε/s⁴ in γ²:
    2e-4 at s = 1e-3, angles 1.4e-4 rad off); now ε/s³ in γ², ε/s in x.  With ``δ = u − v`` (b ≥ 0)::

        α = δ/s² + v/(1+b),  β = −δ/s² + u/(1+b),  |m|² = δ²/s² + 2uv/(1+b)

    and with ``σ = u + v`` for b < 0 (axes nearly opposite):
    ``α = σ/s² − v/(1−b)``, ``β = σ/s² − u/(1−b)``, ``|m|² = σ²/s² − 2uv/(1−b)``.
    Then ``γ² = (1 − |m|²)/s²``.  Arrays or floats.
    """
    if isinstance(b, float) and isinstance(u, float):
        if b >= 0.0:
            d, c = (u - v) / s2, 1.0 / (1.0 + b)
            return d + v * c, -d + u * c, (u - v) * d + 2.0 * u * v * c
        t, c = (u + v) / s2, 1.0 / (1.0 - b)
        return t - v * c, t - u * c, (u + v) * t - 2.0 * u * v * c
    pos = b >= 0.0
    w = np.where(pos, u - v, u + v)  # δ or σ
    c = 1.0 / np.where(pos, 1.0 + b, 1.0 - b)
    ws = w / s2
    sgn = np.where(pos, 1.0, -1.0)
    alpha = ws + sgn * v * c
    beta = np.where(pos, -ws + u * c, ws - u * c)
    m_sq = w * ws + sgn * 2.0 * u * v * c
    return alpha, beta, m_sq


@dataclass
class PK2Result:
    theta1: np.ndarray  # (N, 2), NaN where absent
    theta2: np.ndarray  # (N, 2)
    exact: np.ndarray  # (N,) bool
    free1: np.ndarray  # (N, 2) bool
    free2: np.ndarray  # (N, 2) bool
    x: np.ndarray  # (N, 2, 3) the intermediate points x±


def pk2_two_axes(k1, k2, p, q, tol=PK_TOL) -> PK2Result:
    """Every (θ1, θ2) with ``R(k1, θ1) R(k2, θ2) p = q`` (batched; see the module docstring).

    Rotations only move directions, so the construction runs on ``p/|p|`` and
    ``q/|q|`` (as IK-Geo's subproblem 2 does); ``|p| ≠ |q|`` makes the answer
    least-squares (``exact`` False) but leaves the angles the best ones.
    """
    k1, k2, p, q = as_batch(k1, k2, p, q)
    N = p.shape[0]
    np_, nq = norm(p), norm(q)
    scale = np.maximum(np.maximum(np_, nq), 1e-300)
    pu = p / np.maximum(np_, 1e-300)[:, None]
    qu = q / np.maximum(nq, 1e-300)[:, None]
    n12 = np.cross(k1, k2)
    s2 = dot(n12, n12)
    b = dot(k1, k2)
    parallel = s2 <= tol * tol
    s2_safe = np.where(parallel, 1.0, s2)
    alpha, beta, m_sq = pk2_plane_terms(dot(k1, qu), dot(k2, pu), b, s2_safe)
    gamma_sq = (1.0 - m_sq) / s2_safe
    feasible = gamma_sq >= -tol
    gamma = sqrt_snapped(gamma_sq, 1.0)
    # two solutions wherever γ survives the snap (γ² > SNAP_SQ), also within the tolerance: x± are then distinct
    # solutions, however close (a wrist 1e-5 from singular had two 3e-4 rad apart; one tangent point in between
    # reached neither) — finalize merges them if they are within MERGE_TOL and FK-checks both
    two = gamma > 0.0
    base = alpha[:, None] * k1 + beta[:, None] * k2
    x = np.stack([base + gamma[:, None] * n12, base - gamma[:, None] * n12], axis=1) * np_[:, None, None]
    theta1 = np.full((N, 2), np.nan)
    theta2 = np.full((N, 2), np.nan)
    free1 = np.zeros((N, 2), dtype=bool)
    free2 = np.zeros((N, 2), dtype=bool)
    exact = feasible & (np.abs(np_ - nq) <= tol * scale)
    for j in range(2):
        use = (~parallel) & (two | (j == 0))
        r2 = pk1_rotate_onto(k2, p, x[:, j], tol)
        r1 = pk1_rotate_onto(k1, x[:, j], q * (np_ / np.maximum(nq, 1e-300))[:, None], tol)
        theta2[use, j] = r2.theta[use]
        theta1[use, j] = r1.theta[use]
        free2[use, j] = r2.free[use]
        free1[use, j] = r1.free[use]
        exact &= np.where(use & feasible, r2.exact & r1.exact, True)
    x[~two, 1] = np.nan
    if np.any(parallel):
        # coincident axes: R(k1, θ1 ± θ2); θ2 = 0 and θ1 by PK1
        r = pk1_rotate_onto(k1, p, q, tol)
        theta1[parallel, 0] = r.theta[parallel]
        theta2[parallel, 0] = 0.0
        free2[parallel, 0] = True
        free1[parallel, 0] = r.free[parallel]
        x[parallel, 0] = p[parallel]
        exact = np.where(parallel, r.exact, exact)
    return PK2Result(theta1, theta2, exact, free1, free2, x)
