"""Decoupling of 6R arms with a spherical wrist (seed 002, "Pieper robot: axes 4, 5, 6 intersect").

Conventions: POE chain (see :mod:`ik_core.model.chain`); ``w`` is the point
where axes 4, 5, 6 meet; ``M`` the home tool pose; targets are tool poses
``T_d`` in the base frame.

1. Position.  ``exp(ξ4θ4) exp(ξ5θ5) exp(ξ6θ6)`` fix ``w``, so
   ``exp(ξ1θ1) exp(ξ2θ2) exp(ξ3θ3) w = T_d M⁻¹ w =: p_w`` — a 3R position
   problem with tool point ``w`` (seed 002: ``⁰₆P = ⁰₄P``), solved by the
   3R decomposition that fits the first three axes.
2. Orientation.  ``R4 R5 R6 = R_w := R123ᵀ R_d R_Mᵀ``.  ``R6`` leaves ω6
   alone, so ``R4 R5 ω6 = R_w ω6`` is PK2 about (ω4, ω5) — two (θ4, θ5) —
   and then ``R6 x = R5ᵀ R4ᵀ R_w x`` for an ``x ⟂ ω6`` is PK1 for θ6.
3. Wrist singularity: when ``R_w ω6`` lies on axis 4 (θ5 such that axes 4 and
   6 line up; θ5 = 0 on the usual wrists) only θ4 + θ6 is determined; the
   branch returns q4 = 0 as the representative, θ5 and θ6 to match, flagged
   ``joint4_free`` and ``wrist_singular``.
"""

from __future__ import annotations

import numpy as np

from ..branches import DOUBLE_ROOT, WRIST_SINGULAR, joint_free_flag
from ..geometry import perpendicular_unit, translation
from ..model.chain import Chain
from ..subproblems._common import PK_TOL, sqrt_snapped
from ..subproblems.pk2_two_axes import pk2_plane_terms


def position_subchain(chain: Chain, w) -> Chain:
    """The first three joints with the wrist centre ``w`` as their tool point."""
    return Chain(chain.axes[:3], chain.points[:3], translation(w), joint_names=chain.joint_names[:3], limits=chain.limits[:3])


def wrist_center_targets(chain: Chain, w, poses):
    """``p_w = T_d M⁻¹ w`` for every pose (N, 4, 4) → (N, 3)."""
    Minv_w = chain.home[:3, :3].T @ (np.asarray(w) - chain.home[:3, 3])
    return np.einsum("nij,j->ni", poses[:, :3, :3], Minv_w) + poses[:, :3, 3]


class WristConstants:
    """Per-chain constants of the wrist's closed forms (see :func:`wrist_candidates`)."""

    def __init__(self, chain: Chain):
        w4, w5, w6 = chain.axes[3], chain.axes[4], chain.axes[5]
        self.b, self.e, self.w46 = float(w4 @ w5), float(w5 @ w6), float(w4 @ w6)
        self.n12 = np.cross(w4, w5)
        self.s2 = float(self.n12 @ self.n12)
        self.triple = float(w4 @ np.cross(w5, w6))  # w4·(w5 × w6) = w6·(w4 × w5) = (w5 × w6)·w4
        self.x6 = perpendicular_unit(w6)
        self.w6_x6 = np.cross(w6, self.x6)


def _turn_rows(k, c, s, v):
    """R(k, θ) v row-wise for a fixed unit axis k, cos/sin (M,), v (M, 3) (Rodrigues, seed 002)."""
    kv = v @ k
    return v * c[:, None] + np.cross(k, v) * s[:, None] + np.outer(kv * (1.0 - c), k)


def wrist_candidates(chain: Chain, q123, flags123, poses):
    """Append the wrist: (N, K, 3) position branches → (N, 2K, 6) candidates and flags.

    NaN rows in ``q123`` stay NaN.  Step 2 of the module docstring, with PK2
    and the PK1s written out for this fixed geometry: with ``v6 = R_w ω6``,
    ``d, f, g = ω4·v6, ω5·v6, (ω4 × ω5)·v6`` and ``b = ω4·ω5``, PK2's
    intermediate point is ``x = α ω4 + β ω5 ± γ (ω4 × ω5)`` with
    ``α = (d − b e)/s², β = (e − b d)/s²`` (``e = ω5·ω6``, ``s² = 1 − b²``)
    and γ² as in :func:`~ik_core.subproblems.pk2_two_axes`; θ5 turns ω6 onto
    x about ω5 and θ4 turns x onto v6 about ω4, each ``atan2`` of a triple
    and a dot product that are linear in (α, β, γ) with per-chain constants;
    θ6 turns x6 ⟂ ω6 onto ``R5ᵀ R4ᵀ R_w x6``.  Two branches wherever γ
    survives the rounding snap; one (flagged ``double_root``) at a tangent.
    """
    N, K, _ = q123.shape
    w4, w5, w6 = chain.axes[3], chain.axes[4], chain.axes[5]
    cache = chain.solver_cache
    if "wrist_constants" not in cache:
        cache["wrist_constants"] = WristConstants(chain)
    C = cache["wrist_constants"]
    flat = q123.reshape(N * K, 3)
    ok = np.all(np.isfinite(flat), axis=1)
    out_q = np.full((N * K, 2, 6), np.nan)
    out_f = np.zeros((N * K, 2), dtype=np.int64)
    out_f[:] = flags123.reshape(N * K, 1)
    if np.any(ok):
        R123 = chain.component_fk.rotation_prefix(flat[ok], 3)
        Rd = np.repeat(poses[:, :3, :3], K, axis=0)[ok]
        Rw = np.einsum("nji,njk->nik", R123, Rd) @ chain.home[:3, :3].T
        v6 = Rw @ w6
        vx = Rw @ C.x6
        d, f, g = v6 @ w4, v6 @ w5, v6 @ C.n12
        b, e, s2 = C.b, C.e, C.s2
        alpha, beta, m_sq = pk2_plane_terms(d, np.full_like(d, e), b, s2)
        gamma = sqrt_snapped((1.0 - m_sq) / s2, 1.0)
        two = gamma > 0.0
        rq = np.sqrt(np.maximum(1.0 - d * d, 0.0))  # |v6 ⟂ ω4|
        idx = np.flatnonzero(ok)
        for j, sign in ((0, 1.0), (1, -1.0)):
            G = sign * gamma
            th5 = np.arctan2(alpha * C.triple + G * (b * e - C.w46), alpha * C.w46 + beta * e + G * C.triple - e * (alpha * b + beta))
            singular = (np.sqrt(s2 * (beta * beta + G * G)) <= PK_TOL) | (rq <= PK_TOL)  # x (or v6) on axis 4: θ4 free
            th4 = np.where(singular, 0.0, np.arctan2(beta * g + G * (b * d - f), alpha * d + beta * f + G * g - (alpha + beta * b) * d))
            t = _turn_rows(w5, np.cos(th5), -np.sin(th5), _turn_rows(w4, np.cos(th4), -np.sin(th4), vx))  # R5ᵀ R4ᵀ R_w x6
            th6 = np.arctan2(t @ C.w6_x6, t @ C.x6)
            has = two | (j == 0)
            rows = idx[has]
            out_q[rows, j, :3] = flat[rows]
            out_q[rows, j, 3] = th4[has]
            out_q[rows, j, 4] = th5[has]
            out_q[rows, j, 5] = th6[has]
            out_f[rows, j] |= np.where(singular[has], joint_free_flag(3) | WRIST_SINGULAR, 0)
            if j == 0:  # one solution where two merge (a tangent: the wrist at a fold of θ5)
                out_f[rows, 0] |= np.where(~two[has] & ~singular[has], DOUBLE_ROOT, 0)
    return out_q.reshape(N, 2 * K, 6), out_f.reshape(N, 2 * K)
