"""
Decoupling of 6R arms with a spherical wrist.

The robotics cheat sheet, "Pieper robot: axes 4, 5, 6 intersect".

Conventions: POE chain (see :mod:`ik_core.model.chain`); ``w`` is the point
where axes 4, 5, 6 meet; ``M`` the home tool pose; targets are tool poses
``T_d`` in the base frame.

1. Position.  ``exp(ξ4θ4) exp(ξ5θ5) exp(ξ6θ6)`` fix ``w``, so
   ``exp(ξ1θ1) exp(ξ2θ2) exp(ξ3θ3) w = T_d M⁻¹ w =: p_w`` — a 3R position
   problem with tool point ``w`` (the robotics cheat sheet: ``⁰₆P = ⁰₄P``), solved by the
   3R decomposition that fits the first three axes.
2. Orientation.  ``R4 R5 R6 = R_w := R123ᵀ R_d R_Mᵀ``.  ``R6`` leaves ω6
   alone, so ``R4 R5 ω6 = R_w ω6`` is PK2 about (ω4, ω5) — two (θ4, θ5) —
   and then ``R6 x = R5ᵀ R4ᵀ R_w x`` for an ``x ⟂ ω6`` is PK1 for θ6.
3. Wrist singularity: when ``R_w ω6`` lies on axis 4 (θ5 such that axes 4 and
   6 line up; θ5 = 0 on the usual wrists) only θ4 + θ6 is determined; the
   branch returns q4 = 0 as the representative, θ5 and θ6 to match, flagged
   ``joint4_free`` and ``wrist_singular``.

:func:`wrist_candidates_one` is the compiled wrist for one position branch; its
per-chain constants are :func:`wrist_constants` (``WRIST_CONSTS`` floats, layout in
the ``_W_*`` indices).
"""

from __future__ import annotations

import math

import numpy as np

from ..flags import DOUBLE_ROOT, joint_free_flag, WRIST_SINGULAR
from ..geometry import perpendicular_unit, translation
from ..geometry.vec3 import add, dot, mat_vec, rotate, rotate_cs, vec_at
from ..model.chain import Chain
from ..model.families import classify_chain, SPHERICAL_WRIST
from ..numerics.jit import inline_kernel, kernel
from ..subproblems._common import PK_TOL, sqrt_snapped_one
from ..subproblems.pk2_two_axes import pk2_plane_terms_one


def position_subchain(chain: Chain, w) -> Chain:
    """Return the first three joints with the wrist centre ``w`` as their tool point."""
    return Chain(
        chain.axes[:3],
        chain.points[:3],
        translation(w),
        joint_names=chain.joint_names[:3],
        limits=chain.limits[:3],
    )


def wrist_subchain(chain: Chain) -> Chain:
    """
    :func:`position_subchain` at the wrist centre of the chain's family, once per chain.

    The one subchain of a 6R with a spherical wrist that pieper, cga and paden_kahan solve
    its position on (``chain.cache.wrist_subchain``).
    """
    return chain.cache.once(
        'wrist_subchain', lambda: position_subchain(chain, classify_chain(chain).wrist_center)
    )


def wrist_center_targets(chain: Chain, w, poses):
    """``p_w = T_d M⁻¹ w`` for every pose (N, 4, 4) → (N, 3)."""
    Minv_w = chain.home[:3, :3].T @ (np.asarray(w) - chain.home[:3, 3])
    return np.einsum('nij,j->ni', poses[:, :3, :3], Minv_w) + poses[:, :3, 3]


class WristConstants:
    """Per-chain constants of the wrist's closed forms (see :func:`wrist_candidates_one`)."""

    def __init__(self, chain: Chain):
        w4, w5, w6 = chain.axes[3], chain.axes[4], chain.axes[5]
        self.b, self.e, self.w46 = float(w4 @ w5), float(w5 @ w6), float(w4 @ w6)
        self.n12 = np.cross(w4, w5)
        self.s2 = float(self.n12 @ self.n12)
        self.triple = float(w4 @ np.cross(w5, w6))  # w4·(w5 × w6) = w6·(w4 × w5) = (w5 × w6)·w4
        self.x6 = perpendicular_unit(w6)
        self.w6_x6 = np.cross(w6, self.x6)


# layout of wrist_constants: axes 1–6, then b = ω4·ω5, e = ω5·ω6, ω4·ω6, s² = |ω4 × ω5|², ω4·(ω5 ×
# ω6), then ω4 × ω5, x6 ⟂ ω6, ω6 × x6, M_Rᵀ ω6, M_Rᵀ x6 and M⁻¹ w (the wrist centre in the home
# tool frame)
_W_AXES, _W_B, _W_E, _W_46, _W_S2, _W_TRIPLE = 0, 18, 19, 20, 21, 22
_W_N12, _W_X6, _W_W6X6, _W_MW6, _W_MX6, _W_MINV_W = 23, 26, 29, 32, 35, 38
WRIST_CONSTS = 41


def wrist_constants(chain: Chain, w) -> np.ndarray:
    """
    Return the wrist's per-chain constants for :func:`wrist_candidates_one`.

    They are a float array of ``WRIST_CONSTS`` values.
    """
    C = WristConstants(chain)
    MR, m = chain.home[:3, :3], chain.home[:3, 3]
    out = np.concatenate(
        [
            chain.axes[:6].ravel(),
            [C.b, C.e, C.w46, C.s2, C.triple],
            C.n12,
            C.x6,
            C.w6_x6,
            MR.T @ chain.axes[5],
            MR.T @ C.x6,
            MR.T @ (np.asarray(w, dtype=float) - m),
        ]
    )
    assert out.shape == (WRIST_CONSTS,)
    return out


def spherical_wrist_support(chain: Chain, name, position_support):
    """
    Why solver ``name`` cannot take a 6R chain as a spherical wrist on its 3R position IK, or None.

    ``position_support(subchain)``: the solver's reason for the first three joints
    (:func:`wrist_subchain`), None when it takes them.
    """
    fam = classify_chain(chain)
    if fam.name != SPHERICAL_WRIST:
        return f'{name} solves 3R position IK and 6R arms with a spherical wrist; {fam.reason}'
    reason = position_support(wrist_subchain(chain))
    return None if reason is None else f'spherical wrist, but for the first three joints: {reason}'


def spherical_wrist_constants(chain: Chain, position, w=None) -> np.ndarray:
    """
    Return a 6R chain's family constants: the wrist's (:func:`wrist_constants`), then ``position``.

    ``position``: the position family's constants for the first three joints (of
    :func:`wrist_subchain`); ``w`` the wrist centre, ``classify_chain(chain).wrist_center`` by
    default.
    """
    if w is None:
        w = classify_chain(chain).wrist_center
    return np.concatenate([wrist_constants(chain, w), np.asarray(position, dtype=float)])


@inline_kernel
def _axis(c, j):
    return vec_at(c, _W_AXES + 3 * j)


@kernel
def wrist_center_one(c, target):
    """``p_w = T_d M⁻¹ w`` for one pose ``target`` (4, 4)."""
    return add(mat_vec(target, vec_at(c, _W_MINV_W)), (target[0, 3], target[1, 3], target[2, 3]))


@kernel
def wrist_candidates_one(c, target, q123, flags123, out_q, out_flags):
    """
    Return the wrist for one position branch ``q123`` (3,).

    Two candidate rows of ``out_q`` (2, 6), ``out_flags`` (2,).

    Step 2 of the module docstring, with PK2 and the PK1s written out for the fixed wrist: with
    ``v6 = R_w ω6``, ``d, f, g = ω4·v6, ω5·v6, (ω4 × ω5)·v6`` and ``b = ω4·ω5``, PK2's
    intermediate point is ``x = α ω4 + β ω5 ± γ (ω4 × ω5)`` with ``α = (d − b e)/s²``,
    ``β = (e − b d)/s²`` (``e = ω5·ω6``, ``s² = 1 − b²``; in the stable arrangement of
    :func:`~ik_core.subproblems.pk2_plane_terms_one`) and γ² as in
    :func:`~ik_core.subproblems.pk2_two_axes_one`; θ5 turns ω6 onto x about ω5 and θ4 turns x
    onto v6 about ω4, each ``atan2`` of a triple and a dot product that are linear in (α, β, γ)
    with per-chain constants; θ6 turns x6 ⟂ ω6 onto ``R5ᵀ R4ᵀ R_w x6``.  ``R_w = R123ᵀ R_d M_Rᵀ``
    is only applied to two vectors, so ``R_w ω6 = R123ᵀ R_d (M_Rᵀ ω6)`` and ``R_w x6`` are three
    turns each.  A NaN branch gives NaN rows; two rows wherever γ survives the rounding snap, the
    second NaN where PK2 has one solution (a tangent: ``double_root`` on the first).
    """
    for j in range(2):
        out_flags[j] = flags123
        for k in range(6):
            out_q[j, k] = np.nan
    if not (q123[0] == q123[0] and q123[1] == q123[1] and q123[2] == q123[2]):
        return
    v6 = mat_vec(target, vec_at(c, _W_MW6))
    vx = mat_vec(target, vec_at(c, _W_MX6))
    for j in range(3):  # R123ᵀ = R3ᵀ R2ᵀ R1ᵀ: joint 1's turn undone first
        v6 = rotate(_axis(c, j), -q123[j], v6)
        vx = rotate(_axis(c, j), -q123[j], vx)
    w4, w5 = _axis(c, 3), _axis(c, 4)
    b, e, s2, w46, triple = c[_W_B], c[_W_E], c[_W_S2], c[_W_46], c[_W_TRIPLE]
    d, f, g = dot(v6, w4), dot(v6, w5), dot(v6, vec_at(c, _W_N12))
    alpha, beta, m_sq = pk2_plane_terms_one(d, e, b, s2)
    gamma = sqrt_snapped_one((1.0 - m_sq) / s2, 1.0)
    two = gamma > 0.0
    rq = math.sqrt(max(1.0 - d * d, 0.0))  # |v6 ⟂ ω4|
    x6, w6_x6 = vec_at(c, _W_X6), vec_at(c, _W_W6X6)
    for j in range(2 if two else 1):
        G = gamma if j == 0 else -gamma
        th5 = math.atan2(
            alpha * triple + G * (b * e - w46),
            alpha * w46 + beta * e + G * triple - e * (alpha * b + beta),
        )
        # x (or v6) on axis 4: θ4 free
        singular = math.sqrt(s2 * (beta * beta + G * G)) <= PK_TOL or rq <= PK_TOL
        th4 = (
            0.0
            if singular
            else math.atan2(
                beta * g + G * (b * d - f), alpha * d + beta * f + G * g - (alpha + beta * b) * d
            )
        )
        # R5ᵀ R4ᵀ R_w x6
        t = rotate_cs(
            w5, math.cos(th5), -math.sin(th5), rotate_cs(w4, math.cos(th4), -math.sin(th4), vx)
        )
        out_q[j, 0], out_q[j, 1], out_q[j, 2] = q123[0], q123[1], q123[2]
        out_q[j, 3], out_q[j, 4], out_q[j, 5] = th4, th5, math.atan2(dot(t, w6_x6), dot(t, x6))
        if singular:
            out_flags[j] |= joint_free_flag(3) | WRIST_SINGULAR
        elif not two:  # one solution where two merge (a tangent: the wrist at a fold of θ5)
            out_flags[j] |= DOUBLE_ROOT


@kernel
def wrist_rows(c, target, q3, f3, out_q, out_flags):
    """
    :func:`wrist_candidates_one` under each of the K position branches ``q3`` (K, 3).

    Position branch k gives rows 2k and 2k + 1 of ``out_q`` (2K, 6) and ``out_flags`` (2K,).
    """
    for k in range(q3.shape[0]):
        wrist_candidates_one(
            c, target, q3[k], f3[k], out_q[2 * k:2 * k + 2], out_flags[2 * k:2 * k + 2]
        )
