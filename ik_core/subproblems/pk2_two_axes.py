"""
Paden–Kahan subproblem 2: rotate p about k2, then about k1, onto q (the 3R lecture, "PK2").

Find every (θ1, θ2) with ``R(k1, θ1) R(k2, θ2) p = q`` for unit axes
``k1``, ``k2`` that meet at the origin.  The intermediate point
``x = R(k2, θ2) p = R(k1, -θ1) q`` keeps ``k2ᵀx = k2ᵀp``, ``k1ᵀx = k1ᵀq`` and
``|x| = |p|``; writing ``x = α k1 + β k2 + γ (k1 × k2)`` with ``b = k1ᵀk2``::

    α = (k1ᵀq - b k2ᵀp) / (1 - b²),    β = (k2ᵀp - b k1ᵀq) / (1 - b²)
    γ² = (|p|² - α² - β² - 2 α β b) / |k1 × k2|²

and ``x± = α k1 + β k2 ± γ (k1 × k2)``.  For orthogonal axes (``b = 0``) this
is the 3R lecture's ``x± = ζ ω1 + η ω2 ± γ (ω1 × ω2)`` with ``η = ω2ᵀt``,
``ζ = ω1ᵀq``, ``γ = √(|t|² - η² - ζ²)``.  Then PK1 twice:
``R(k2, θ2) p = x±`` and ``R(k1, θ1) x± = q``.  Rotations only move
directions, so the construction runs on ``p/|p|`` and ``q/|q|`` (as IK-Geo's
subproblem 2 does), with α, β and γ² in the arrangement of
:func:`pk2_plane_terms_one` (stable for nearly parallel axes).

Outcomes: two solutions (``γ² > 0``: above the rounding snap, even when
inside ``PK_TOL``); one (tangent, ``γ² = 0`` to rounding, or ``γ² < 0``
within ``PK_TOL``; the second slot is NaN); none exactly: for ``γ² < 0`` the
closest answer with ``γ = 0``, for ``|p| ≠ |q|`` the direction-aligning
angles — both with ``exact`` False.
Degenerate inputs: parallel axes (both through the origin, so coincident)
— only θ1 + θ2 matters: θ2 = 0 is returned with ``free2``, x = p; p on axis k2
or x on axis k1 — ``free2`` / ``free1``.

:func:`pk2_two_axes_one` (a compiled scalar kernel) is the implementation;
:func:`pk2_two_axes` runs it over a batch.  Conventions in :mod:`._common`.
"""

from __future__ import annotations

from dataclasses import dataclass
import math

import numpy as np

from ._common import as_batch, PK_TOL, sqrt_snapped_one
from .pk1_point_registration import pk1_rotate_onto_one
from ..geometry.vec3 import add, cross, div, dot, norm, scale, sub, vec
from ..numerics.jit import batch_kernel, kernel, prange

_NAN3 = (math.nan, math.nan, math.nan)


@kernel
def pk2_plane_terms_one(u, v, b, s2):
    """
    PK2's in-plane coefficients ``(α, β, |α k1 + β k2|²)`` for one problem.

    From ``u = k1ᵀq̂``, ``v = k2ᵀp̂``, ``b = k1ᵀk2`` and ``s2 = |k1 × k2|²`` (floats).
    ``α = (u − b v)/s²`` and ``β = (v − b u)/s²`` as in the module docstring, but
    rearranged for nearly parallel axes: α and β grow like 1/s there, and
    ``α² + β² + 2αβb`` cancelled them in their squares (an error of ε/s⁴ in γ²:
    2e-4 at s = 1e-3, angles 1.4e-4 rad off); now ε/s³ in γ², ε/s in x.
    With ``δ = u − v`` (b ≥ 0)::

        α = δ/s² + v/(1+b),  β = −δ/s² + u/(1+b),  |m|² = δ²/s² + 2uv/(1+b)

    and with ``σ = u + v`` for b < 0 (axes nearly opposite)::

        α = σ/s² − v/(1−b),  β = σ/s² − u/(1−b),  |m|² = σ²/s² − 2uv/(1−b)

    Then ``γ² = (1 − |m|²)/s²``.  Returns the tuple ``(α, β, |m|²)``.
    """
    if b >= 0.0:
        d, c = (u - v) / s2, 1.0 / (1.0 + b)
        return d + v * c, -d + u * c, (u - v) * d + 2.0 * u * v * c
    t, c = (u + v) / s2, 1.0 / (1.0 - b)
    return t - v * c, t - u * c, (u + v) * t - 2.0 * u * v * c


@kernel
def pk2_two_axes_one(k1, k2, p, q, tol=PK_TOL):
    """
    Every (θ1, θ2) with ``R(k1, θ1) R(k2, θ2) p = q``, one problem (see the module docstring).

    ``k1``, ``k2``, ``p``, ``q``: 3-tuples of floats (unit axes meeting at the
    origin); ``tol``: ``PK_TOL``.

    Returns ``(count, theta1_a, theta2_a, theta1_b, theta2_b, exact,
    free1_a, free2_a, free1_b, free2_b, x_a, x_b)``: ``count`` (1 or 2)
    solutions a and b, the angles of an absent b NaN and its flags False;
    ``exact`` for the whole problem; ``free1``/``free2``: that angle does not
    matter (x on axis k1 / p on axis k2, or coincident axes: ``free2_a``);
    ``x_a``, ``x_b`` the intermediate points x± as 3-tuples (NaN when absent;
    ``x_a = p`` for coincident axes).
    """
    np_, nq = norm(p), norm(q)
    ltol = tol * max(max(np_, nq), 1e-300)
    nq_safe = max(nq, 1e-300)
    pu = div(p, max(np_, 1e-300))
    qu = div(q, nq_safe)
    n12 = cross(k1, k2)
    s2 = dot(n12, n12)
    b = dot(k1, k2)
    if s2 <= tol * tol:
        # coincident axes: R(k1, θ1 + θ2); θ2 = 0 and θ1 by PK1
        t1, ex, f1 = pk1_rotate_onto_one(k1, p, q, tol)
        return 1, t1, 0.0, math.nan, math.nan, ex, f1, True, False, False, p, _NAN3
    alpha, beta, m_sq = pk2_plane_terms_one(dot(k1, qu), dot(k2, pu), b, s2)
    gamma_sq = (1.0 - m_sq) / s2
    feasible = gamma_sq >= -tol
    gamma = sqrt_snapped_one(gamma_sq, 1.0)
    base = add(scale(alpha, k1), scale(beta, k2))
    x_a = scale(np_, add(base, scale(gamma, n12)))
    q_s = scale(np_ / nq_safe, q)
    exact = feasible and abs(np_ - nq) <= ltol
    t2a, e2, f2a = pk1_rotate_onto_one(k2, p, x_a, tol)
    t1a, e1, f1a = pk1_rotate_onto_one(k1, x_a, q_s, tol)
    if feasible:
        exact = exact and e2 and e1
    # two solutions wherever γ survives the snap (γ² > SNAP_SQ), also within the tolerance: x±
    # are then distinct solutions, however close (a wrist 1e-5 from singular had two 3e-4 rad
    # apart; one tangent point in between reached neither) — finalize merges them if they are
    # within MERGE_TOL and FK-checks both
    if gamma > 0.0:
        x_b = scale(np_, sub(base, scale(gamma, n12)))
        t2b, e2, f2b = pk1_rotate_onto_one(k2, p, x_b, tol)
        t1b, e1, f1b = pk1_rotate_onto_one(k1, x_b, q_s, tol)
        if feasible:
            exact = exact and e2 and e1
        return 2, t1a, t2a, t1b, t2b, exact, f1a, f2a, f1b, f2b, x_a, x_b
    return 1, t1a, t2a, math.nan, math.nan, exact, f1a, f2a, False, False, x_a, _NAN3


@dataclass
class PK2Result:
    theta1: np.ndarray  # (N, 2), NaN where absent
    theta2: np.ndarray  # (N, 2)
    exact: np.ndarray  # (N,) bool
    free1: np.ndarray  # (N, 2) bool
    free2: np.ndarray  # (N, 2) bool
    x: np.ndarray  # (N, 2, 3) the intermediate points x±


@batch_kernel
def _pk2_rows(k1, k2, p, q, tol):
    n = k1.shape[0]
    theta1, theta2 = np.empty((n, 2)), np.empty((n, 2))
    exact = np.empty(n, dtype=np.bool_)
    free1, free2 = np.empty((n, 2), dtype=np.bool_), np.empty((n, 2), dtype=np.bool_)
    x = np.empty((n, 2, 3))
    for i in prange(n):
        r = pk2_two_axes_one(vec(k1[i]), vec(k2[i]), vec(p[i]), vec(q[i]), tol)
        theta1[i, 0], theta2[i, 0], theta1[i, 1], theta2[i, 1] = r[1], r[2], r[3], r[4]
        exact[i] = r[5]
        free1[i, 0], free2[i, 0], free1[i, 1], free2[i, 1] = r[6], r[7], r[8], r[9]
        for j in range(3):
            x[i, 0, j] = r[10][j]
            x[i, 1, j] = r[11][j]
    return theta1, theta2, exact, free1, free2, x


def pk2_two_axes(k1, k2, p, q, tol=PK_TOL) -> PK2Result:
    """
    Every (θ1, θ2) with ``R(k1, θ1) R(k2, θ2) p = q``: :func:`pk2_two_axes_one` on every row.

    ``|p| ≠ |q|`` makes the answer least-squares (``exact`` False) but leaves the angles the
    best ones.
    """
    k1, k2, p, q = as_batch(k1, k2, p, q)
    return PK2Result(*_pk2_rows(k1.shape[0], k1, k2, p, q, float(tol)))
