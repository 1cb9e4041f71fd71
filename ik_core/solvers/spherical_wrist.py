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
from ..geometry import perpendicular_unit, rodrigues, translation
from ..model.chain import Chain
from ..subproblems import pk1_rotate_onto, pk2_two_axes


def position_subchain(chain: Chain, w) -> Chain:
    """The first three joints with the wrist centre ``w`` as their tool point."""
    return Chain(chain.axes[:3], chain.points[:3], translation(w), joint_names=chain.joint_names[:3], limits=chain.limits[:3])


def wrist_center_targets(chain: Chain, w, poses):
    """``p_w = T_d M⁻¹ w`` for every pose (N, 4, 4) → (N, 3)."""
    Minv_w = chain.home[:3, :3].T @ (np.asarray(w) - chain.home[:3, 3])
    return np.einsum("nij,j->ni", poses[:, :3, :3], Minv_w) + poses[:, :3, 3]


def wrist_candidates(chain: Chain, q123, flags123, poses):
    """Append the wrist: (N, K, 3) position branches → (N, 2K, 6) candidates and flags.

    NaN rows in ``q123`` stay NaN.  See the module docstring for the method.
    """
    N, K, _ = q123.shape
    w4, w5, w6 = chain.axes[3], chain.axes[4], chain.axes[5]
    flat = q123.reshape(N * K, 3)
    ok = np.all(np.isfinite(flat), axis=1)
    out_q = np.full((N * K, 2, 6), np.nan)
    out_f = np.zeros((N * K, 2), dtype=np.int64)
    out_f[:] = flags123.reshape(N * K, 1)
    if np.any(ok):
        R123 = chain.component_fk.rotation_prefix(flat[ok], 3)
        Rd = np.repeat(poses[:, :3, :3], K, axis=0)[ok]
        Rw = np.einsum("nji,njk->nik", R123, Rd) @ chain.home[:3, :3].T
        r2 = pk2_two_axes(w4, w5, w6, Rw @ w6)
        x = perpendicular_unit(w6)
        idx = np.flatnonzero(ok)
        for j in range(2):
            t4, t5 = r2.theta1[:, j], r2.theta2[:, j]
            has = np.isfinite(t4)
            R4 = rodrigues(w4, np.nan_to_num(t4))
            R5 = rodrigues(w5, np.nan_to_num(t5))
            target_x = np.einsum("nji,nj->ni", R5, np.einsum("nji,nj->ni", R4, Rw @ x))
            t6 = pk1_rotate_onto(w6, x, target_x).theta
            rows = idx[has]
            out_q[rows, j, :3] = flat[rows]
            out_q[rows, j, 3] = t4[has]
            out_q[rows, j, 4] = t5[has]
            out_q[rows, j, 5] = t6[has]
            singular = r2.free1[has, j]
            out_f[rows, j] |= np.where(singular, joint_free_flag(3) | WRIST_SINGULAR, 0)
            if j == 0:  # PK2 tangent (one solution where two merge): the wrist is at a fold of θ5
                merged = ~np.isfinite(r2.theta1[has, 1]) & ~singular
                out_f[rows, 0] |= np.where(merged, DOUBLE_ROOT, 0)
    return out_q.reshape(N, 2 * K, 6), out_f.reshape(N, 2 * K)
