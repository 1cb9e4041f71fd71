"""
Paden–Kahan subproblem 1: rotate p onto q about one axis (the 3R lecture, "PK1").

Find θ with ``R(k, θ) p = q`` for a unit axis ``k`` through the origin.
Project both points perpendicular to the axis,
``p⊥ = (I - k kᵀ) p``, ``q⊥ = (I - k kᵀ) q``; then::

    θ = atan2(kᵀ(p⊥ × q⊥), p⊥ᵀ q⊥)

Exact when ``kᵀp = kᵀq`` and ``|p⊥| = |q⊥|`` (within ``PK_TOL``); otherwise
the same θ is the least-squares answer (it minimises ``|R p - q|``).
If ``|p⊥| = 0`` the point lies on the axis and does not move: θ is free
(0 is returned, ``free`` is True; exact iff p = q).  If ``|q⊥| = 0`` every θ
is equally close: 0 is returned (not exact unless p is on the axis too).

:func:`pk1_rotate_onto_one` (a compiled scalar kernel) is the implementation;
:func:`pk1_rotate_onto` runs it over a batch.  Conventions in :mod:`._common`.
"""

from __future__ import annotations

from dataclasses import dataclass
import math

import numpy as np

from ._common import as_batch, PK_TOL
from ..geometry.vec3 import cross, dot, norm, scale, sub, vec
from ..numerics.jit import batch_kernel, kernel, prange


@kernel
def pk1_rotate_onto_one(k, p, q, tol=PK_TOL):
    """
    θ with ``R(k, θ) p = q`` for one problem (see the module docstring).

    ``k``, ``p``, ``q``: 3-tuples of floats (``k`` a unit axis through the origin);
    ``tol``: ``PK_TOL`` relative to ``max(|p|, |q|)``.

    Returns ``(theta, exact, free)``: the angle in ``(-π, π]`` (0 when free, or
    when q is on the axis), whether ``R(k, θ) p = q`` holds within the tolerance,
    and whether p lies on the axis (θ does not matter).
    """
    kp, kq = dot(k, p), dot(k, q)
    p_perp = sub(p, scale(kp, k))
    q_perp = sub(q, scale(kq, k))
    rp, rq = norm(p_perp), norm(q_perp)
    ltol = tol * max(max(norm(p), norm(q)), 1e-300)
    free = rp <= ltol
    if free or rq <= ltol:
        theta = 0.0
    else:
        theta = math.atan2(dot(k, cross(p_perp, q_perp)), dot(p_perp, q_perp))
    exact = abs(kp - kq) <= ltol and abs(rp - rq) <= ltol
    return theta, exact, free


@dataclass
class PK1Result:
    theta: np.ndarray  # (N,)
    exact: np.ndarray  # (N,) bool
    free: np.ndarray  # (N,) bool: θ does not matter (point on the axis)


@batch_kernel
def _pk1_rows(k, p, q, tol):
    n = k.shape[0]
    theta = np.empty(n)
    exact = np.empty(n, dtype=np.bool_)
    free = np.empty(n, dtype=np.bool_)
    for i in prange(n):
        theta[i], exact[i], free[i] = pk1_rotate_onto_one(vec(k[i]), vec(p[i]), vec(q[i]), tol)
    return theta, exact, free


def pk1_rotate_onto(k, p, q, tol=PK_TOL) -> PK1Result:
    """θ with ``R(k, θ) p = q`` (batched: :func:`pk1_rotate_onto_one` on every row)."""
    k, p, q = as_batch(k, p, q)
    return PK1Result(*_pk1_rows(k.shape[0], k, p, q, float(tol)))
