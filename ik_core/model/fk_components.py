"""Forward kinematics of large batches on component arrays (structure of arrays).

``Chain.fk`` multiplies stacks of 4×4 matrices; numpy's batched ``matmul``
costs about 150 ns per small product, which dominates the FK check of 10⁴
targets × 8 branches.  This module computes the same product on one array
per matrix entry, so every step is an element-wise operation over the whole
batch.

The factorisation (POE, base frame, metres, radians): joint i turns about the
line through ``p_i`` with unit direction ``h_i``, so
``exp(ξ_i q) = G_i Rz(q) G_i⁻¹`` with ``G_i`` any rigid frame whose z axis is
``h_i`` and whose origin is ``p_i``.  Hence

    T(q) = exp(ξ_1 q_1) ⋯ exp(ξ_n q_n) M = C_0 Rz(q_1) C_1 Rz(q_2) ⋯ Rz(q_n) C_n

with the constants ``C_0 = G_1``, ``C_i = G_i⁻¹ G_{i+1}``, ``C_n = G_n⁻¹ M``.
A turn about z mixes two columns (or two rows) only, and the constant
factors have many exact zeros for ordinary robots, which are skipped.

The rotation error of a pose uses ``‖R − R_d‖_F² = 8 sin²(θ/2)``, exact for
rotation matrices and accurate near θ = 0 (the arccos of the trace is not).
"""

from __future__ import annotations


import numpy as np

from ..geometry import perpendicular_unit, transform_inverse


def _frame_on_axis(h, p):
    """A rigid frame (4, 4) with z axis ``h`` (unit) and origin ``p``."""
    x = perpendicular_unit(h)
    G = np.eye(4)
    G[:3, 0], G[:3, 1], G[:3, 2], G[:3, 3] = x, np.cross(h, x), h, p
    return G


def _snap(M, eps=1e-15):
    """Entries within ``eps`` of 0 or ±1 become exact, so products can skip them."""
    M = M.copy()
    M[np.abs(M) < eps] = 0.0
    M[np.abs(M - 1.0) < eps] = 1.0
    M[np.abs(M + 1.0) < eps] = -1.0
    return M


def _lincomb(terms, const=0.0):
    """``const + Σ c·v`` over ``(c, v)`` pairs, skipping zero coefficients (v array or float)."""
    acc = const
    for c, v in terms:
        if c == 0.0:
            continue
        term = v if c == 1.0 else (-v if c == -1.0 else c * v)
        acc = term if (isinstance(acc, float) and acc == 0.0) else acc + term
    return acc


def _turn(a, b, c, s):
    """``(a c + b s, b c − a s)``, skipping exact-zero float entries: a turn about z mixes two components."""
    if isinstance(a, float) and a == 0.0:
        return (b * s, b * c) if not (isinstance(b, float) and b == 0.0) else (0.0, 0.0)
    if isinstance(b, float) and b == 0.0:
        return a * c, -(a * s)
    return a * c + b * s, b * c - a * s


class ComponentFK:
    """FK of one chain on component arrays; built once per chain (``Chain.component_fk``)."""

    def __init__(self, chain):
        G = [_frame_on_axis(h, p) for h, p in zip(chain.axes, chain.points)]
        C = [G[0]] + [transform_inverse(G[i]) @ G[i + 1] for i in range(chain.n - 1)] + [transform_inverse(G[-1]) @ chain.home]
        self.C = [_snap(c)[:3].tolist() for c in C]  # 3×4 rows of floats
        self.G_inv = [_snap(transform_inverse(g))[:3, :3].tolist() for g in G]  # rotation parts of G_i⁻¹
        self.n = chain.n

    def rotation_prefix(self, q, k):
        """Rotation of ``exp(ξ_1 q_1) ⋯ exp(ξ_k q_k)`` for ``q`` (M, ≥ k): a (M, 3, 3) array.

        ``= C_0 Rz(q_1) C_1 ⋯ Rz(q_k) G_k⁻¹`` (rotation parts), element-wise.
        """
        qT = np.asarray(q, dtype=float)[:, :k].T
        cq, sq = np.cos(qT), np.sin(qT)
        C = self.C
        R = [row[:3] for row in C[0]]
        for i in range(k):
            R = [[*_turn(row[0], row[1], cq[i], sq[i]), row[2]] for row in R]
            B = C[i + 1] if i + 1 < k else self.G_inv[k - 1]
            R = [[_lincomb(((B[0][m], R[j][0]), (B[1][m], R[j][1]), (B[2][m], R[j][2]))) for m in range(3)] for j in range(3)]
        out = np.empty((qT.shape[1], 3, 3))
        for j in range(3):
            for m in range(3):
                out[:, j, m] = R[j][m]
        return out

    def points(self, q):
        """Tool points of configurations ``q`` (M, n): three arrays (M,), base frame.

        Evaluated from the tool backwards: ``x ← C_{i-1} Rz(q_i) x``.
        """
        qT = np.asarray(q, dtype=float).T
        cq, sq = np.cos(qT), np.sin(qT)
        C = self.C
        x = [C[-1][0][3], C[-1][1][3], C[-1][2][3]]
        for i in range(self.n - 1, -1, -1):
            b, a = _turn(x[1], x[0], cq[i], sq[i])  # Rz(q) x = (x0 c − x1 s, x1 c + x0 s)
            r = (a, b, x[2])
            Ci = C[i]
            x = [_lincomb(((Ci[j][0], r[0]), (Ci[j][1], r[1]), (Ci[j][2], r[2])), Ci[j][3]) for j in range(3)]
        return x

    def poses(self, q):
        """Tool rotations and points of ``q`` (M, n): ``(R, t)`` with ``R[j][k]`` and ``t[j]`` arrays (M,) or floats.

        Evaluated from the base forwards: ``A ← A Rz(q_i) C_i``.
        """
        qT = np.asarray(q, dtype=float).T
        cq, sq = np.cos(qT), np.sin(qT)
        C = self.C
        R = [row[:3] for row in C[0]]
        t = [row[3] for row in C[0]]
        for i in range(self.n):
            c, s = cq[i], sq[i]
            R = [[*_turn(row[0], row[1], c, s), row[2]] for row in R]  # A Rz(q): columns 0 and 1 mix
            Ci = C[i + 1]
            t = [_lincomb(((Ci[0][3], R[j][0]), (Ci[1][3], R[j][1]), (Ci[2][3], R[j][2])), t[j]) for j in range(3)]
            R = [[_lincomb(((Ci[0][k], R[j][0]), (Ci[1][k], R[j][1]), (Ci[2][k], R[j][2]))) for k in range(3)] for j in range(3)]
        return R, t

    def point_errors(self, q, targets):
        """``‖p(q) − target‖`` for ``q`` (M, n) and points ``targets`` (M, 3): (M,)."""
        x = self.points(q)
        d0, d1, d2 = x[0] - targets[:, 0], x[1] - targets[:, 1], x[2] - targets[:, 2]
        return np.sqrt(d0 * d0 + d1 * d1 + d2 * d2)

    def pose_errors(self, q, targets):
        """``max(‖Δp‖, rotation angle)`` for ``q`` (M, n) and poses ``targets`` (M, 4, 4): (M,)."""
        R, t = self.poses(q)
        d0, d1, d2 = t[0] - targets[:, 0, 3], t[1] - targets[:, 1, 3], t[2] - targets[:, 2, 3]
        dp = np.sqrt(d0 * d0 + d1 * d1 + d2 * d2)
        frob = 0.0
        for j in range(3):
            for k in range(3):
                e = R[j][k] - targets[:, j, k]
                frob = frob + e * e
        angle = 2.0 * np.arcsin(np.minimum(np.sqrt(frob * 0.125), 1.0))
        return np.maximum(dp, angle)
