"""
Every branch of a general 6R arm, exact: Raghavan–Roth's elimination, as Manocha–Canny solve it.

Sources: M. Raghavan and B. Roth, *Inverse kinematics of the general 6R manipulator and related
linkages*, ASME J. Mechanical Design 115 (1993) 502–508 (the 14 equations, their elimination to
a 12 × 12 matrix polynomial); D. Manocha and J. F. Canny, *Efficient inverse kinematics for
general 6R manipulators*, IEEE Trans. Robotics and Automation 10 (1994) 648–657 (the matrix
polynomial as an eigenproblem, a Möbius change of the variable when its leading matrix is
singular, the other angles from the eigenvector).

Conventions: the POE chain (:mod:`ik_core.model.chain`); ``h_i``, ``r_i`` axis i's unit direction
and a point on it (base frame, zero configuration); ``e_i`` the motion of joint i (rotation by
``θ_i`` about its line), ``R_i`` its rotation; ``M`` the home pose; the target ``T``.  Metres,
radians; ``x_i = tan(θ_i / 2)``.

The closure equation and its arrangement
----------------------------------------
FK is ``e1 e2 e3 e4 e5 e6 = G := T M⁻¹``.  A cyclic shift by ``s`` joints is the same equation
(Raghavan–Roth, sec. 2: the loop may be opened at any joint)::

    e_{s+1} … e6 e'_1 … e'_s = G,   e'_k = G⁻¹ e_k G  (joint k turned about the line G⁻¹(line k))

so the solver works on six lines ``L_1 … L_6`` (the shifted sequence, home ``I``, target ``G``)
and maps the angles back.  ``s`` is chosen once per chain (:meth:`GeneralSolver.arrangement`):
the elimination below degenerates (``det M(x) ≡ 0``) when the first two lines of the sequence
intersect or are parallel, so the shift puts a skew, non-parallel pair of adjacent axes first.

The 14 equations (Raghavan–Roth, eqs. 5–10)
-------------------------------------------
Undo the first two joints: ``e3 e4 e5 e6 = e2⁻¹ e1⁻¹ G``.  Joint 6 keeps its own line, so the
line ``L_6`` carried by the left side equals the target's line ``G(L_6)`` carried back by the
right side; with the origin at ``r_3`` (a point of line 3)::

    p = R3 (R4 (R5 (r6 - r5) + r5 - r4) + r4 - r3),   l = R3 R4 R5 h6           (θ3, θ4, θ5)
      = R2ᵀ (R1ᵀ (p_G - r1) + r1 - r2) + r2 - r3,     = R2ᵀ R1ᵀ l_G                (θ1, θ2)

``p_G = G(r6)``, ``l_G = R_G h6``.  With them the 14 quantities ``p, l, p·p, p·l, p × l,
(p·p) l - 2 (p·l) p`` are, on the left, of degree at most one in each of ``(c_i, s_i)``, i = 3, 4,
5, and on the right in each of ``(c_1, s_1), (c_2, s_2)`` (the vector identities of Raghavan–Roth,
sec. 3: a rotation commutes with dot and cross products).  So::

    A (θ3) m45 = B m12,   m45 = (1, c4, s4) ⊗ (1, c5, s5),   m12 = (1, c1, s1) ⊗ (1, c2, s2) - 1

A 14 × 9 (the right side's constant column moved to the left), B 14 × 8.

Building the coefficients numerically (exact for these degrees)
---------------------------------------------------------------
Instead of the papers' symbolic coefficients, both sides are evaluated at the angles
``0, 2π/3, 4π/3`` of each variable (27 left, 9 right samples per pose) and interpolated: a
function ``a + b cos θ + c sin θ`` is determined by its three values there,
``a = (f0 + f1 + f2)/3, b = (2 f0 - f1 - f2)/3, c = (f1 - f2)/√3``, so the interpolation is exact
up to rounding, for any chain given by its lines (no D–H frames needed).

Elimination (Raghavan–Roth, eqs. 15–18)
--------------------------------------
The left null space ``N`` (6 × 14) of B (the last rows of Qᵀ of B's Householder QR) removes θ1,
θ2: ``N A(θ3) m45 = 0``, six equations.  With half angles, multiplied by
``(1 + x3²)(1 + x4²)(1 + x5²)`` (``1 → 1 + x², c → 1 - x², s → 2x``) they are polynomials of
degree 2 in each of x3, x4, x5; with the six multiplied by x4 as well they read::

    M(x3) v = 0,   M(x3) = M2 x3² + M1 x3 + M0  (12 × 12),   v = (x4^j x5^k), j ≤ 3, k ≤ 2

``det M(x3)`` has degree 24: the (up to) 16 solutions, and 8 roots at ``x3 = ±i`` from the
factor ``(1 + x3²)`` (Manocha–Canny, sec. 4).  x3 is the half angle of ``θ3 - δ``: rotating
θ3's origin by δ is the Möbius change ``x ↦ (x + τ)/(1 - τ x)`` of Manocha–Canny (sec. 5),
which keeps real roots real and ``±i`` at ``±i``; the leading matrix ``M2`` is then ``M`` at
``θ3 = δ + π``, singular only when that is a solution.  Per pose the δ of three fixed ones whose
``M2`` is best conditioned (complete-pivoting LU) is taken.  The 24 × 24 companion
``[[0, I], [-M2⁻¹ M0, -M2⁻¹ M1]]`` (Manocha–Canny, eq. 12) has the eigenvectors ``[v; x v]``;
``M(i)`` has a four-dimensional null space, so the eight eigenvalues at ``±i`` are deflated by
their known invariant subspace (a Gaussian similarity, :mod:`ik_core.numerics.deflation`) and the
other 16 computed by Francis QR steps (:mod:`ik_core.numerics.hessenberg_qr`, 16 × 16).

Back substitution
-----------------
For each real eigenvalue (and each near-real conjugate pair, taken at its real angle and flagged
``double_root``: a double root splits into such a pair) ``θ3``: the null vector of ``M(x3)``
(complete pivoting; the vector's entries are ``x4^j x5^k``) gives
``θ4 = 2 atan2(v_{j+1,k}, v_{j,k})`` and ``θ5 = 2 atan2(v_{j,k+1}, v_{j,k})`` from the largest
pair of entries; ``m12`` from the 14 equations by least squares (B's QR) gives
``θ1 = atan2(s1, c1)``, ``θ2 = atan2(s2, c2)``; θ6 by subproblem 1 from
``R6 = (R1 … R5)ᵀ R_G``.  When the null space is (nearly) two-dimensional (two branches share
θ3; the eigenvector is any mix of theirs), or the vector's angles miss the six equations, θ4
comes from ``E(θ4) (1, c5, s5)ᵀ = 0`` (the six equations at that θ3, 6 × 3): a fixed 3 × 3
combination of its rows has ``det = 0`` as a polynomial of degree 6 in x4 (up to six roots,
each checked), θ5 from the null space of ``E`` (two θ5 when it is two-dimensional: a wrist flip
that shares θ4 too); those branches are flagged ``double_root``.

Every candidate is polished by up to four Newton steps on the FK equations of the true chain
(the spatial Jacobian; a step is kept only if it lowers the error) — rounding cleanup of the
eigenproblem's 1e-10-ish error; a branch that needed a step larger than ``POLISH_FLAG`` (rad) is
flagged ``polished`` — and then checked by FK in :mod:`ik_core.branches` like every family's.
"""

from __future__ import annotations

import cmath
import math

import numpy as np

from ..flags import CHECK_POSE, DOUBLE_ROOT, POLISHED
from ..geometry.angles import wrap
from ..geometry.vec3 import add, cross, dot, norm, rotate_cs, scale, sub, vec_at
from ..numerics.complete_pivoting import (
    lu_complete,
    lu_solve_complete,
    null_space_complete,
    null_vector_complete,
)
from ..numerics.deflation import deflate_invariant_subspace
from ..numerics.hessenberg_qr import real_eigenvalues
from ..numerics.householder import householder_qr, qr_least_squares
from ..numerics.jit import inline_kernel, kernel
from ..reasons import family_reason
from ..subproblems import pk1_rotate_onto_one

CANDIDATE_ROWS = 32
# layout of general_constants: h1..h6, r1..r6, R_M (row-major), t_M, the shift s, three δ, scale
_C_AXES, _C_POINTS, _C_MR, _C_MT, _C_SHIFT, _C_DELTAS, _C_SCALE = 0, 18, 36, 45, 48, 49, 52
GENERAL_CONSTS = 53
DELTAS = (0.61803398875, 2.2360679775, -1.41421356237)  # θ3 origins tried (rad), fixed

# B's smallest to largest diagonal entry of R (QR) below which θ1, θ2 cannot be eliminated linearly
RANK_TOL = 1e-10
# M2's pivot ratio that is good enough to stop trying δ, and the least one that is used at all
GOOD_LEADING = 1e-4
LEAST_LEADING = 1e-13
# a conjugate pair is taken as a (split) real root when its angle's imaginary part is below this
NEAR_REAL = 1e-3
# the second-to-last pivot ratio of M(x3) below which its null space counts as two-dimensional
TWO_DIM_NULL = 1e-7
# the six equations' relative residual at a null vector's (θ4, θ5) above which it is not trusted
EQUATION_TOL = 1e-6
# θ3 this close (sine of half the difference) to one the fallback expanded is the same θ3
SAME_THETA3 = 1e-7
# E(θ4)'s singular values relative to its largest below which they count as zero
FALLBACK_NULL = 1e-4
# M(i)'s pivot ratios: the eighth above this and the ninth below the other for deflating x3 = ±i
SPURIOUS_RANK = 1e-8
SPURIOUS_NULL = 1e-10
POLISH_ITERATIONS = 4
# the pose error, relative to the arm's size, at which polishing stops: a few roundings of FK
POLISH_DONE = 4e-15
POLISH_FLAG = 1e-6

_NO_REAL_ROOT, _DEGENERATE_B, _SINGULAR_LEADING = 1, 2, 3
REASONS = {
    _NO_REAL_ROOT: 'unreachable: the 24 × 24 eigenproblem of the elimination has no real root',
    _DEGENERATE_B: 'the elimination of θ1, θ2 is degenerate for this target (B has rank < 8: '
    "R's diagonal ratio {0:.3g})",
    _SINGULAR_LEADING: 'the elimination is degenerate for this target: M(x3) is singular at every '
    'θ3 tried (pivot ratio {0:.3g})',
}
_SQRT3 = math.sqrt(3.0)
_SAMPLE_C = np.array([1.0, -0.5, -0.5])
_SAMPLE_S = np.array([0.0, 0.5 * _SQRT3, -0.5 * _SQRT3])
# (1, c, s) in half angles, times (1 + x²): row b holds the coefficients of x⁰, x¹, x² of
# 1 → 1 + x², c → 1 - x², s → 2x
_HALF_ANGLE = np.array([[1.0, 0.0, 1.0], [1.0, 0.0, -1.0], [0.0, 2.0, 0.0]])
# a fixed 3 × 6 combination of E(θ4)'s six rows for the two-dimensional null space fallback
_COMBINATION = np.array(
    [
        [0.71, -0.33, 0.52, 0.18, -0.61, 0.27],
        [-0.24, 0.66, 0.13, -0.58, 0.35, 0.47],
        [0.39, 0.21, -0.69, 0.44, 0.16, -0.53],
    ]
)


def reason_text(code, d0, d1):
    """Return the words of a reason code of the general kernel ('' for 0)."""
    return family_reason(REASONS, code, d0, d1, degenerate=(_DEGENERATE_B, _SINGULAR_LEADING))


@inline_kernel
def _row_vec(a, i):
    return (a[i, 0], a[i, 1], a[i, 2])


@kernel
def _quantities(p, u, out, row):
    """Return the 14 quantities of (p, l) (module doc; ``u`` is l) into ``out[row, :14]``."""
    pp, pl = dot(p, p), dot(p, u)
    pxl = cross(p, u)
    for k in range(3):
        out[row, k] = p[k]
        out[row, 3 + k] = u[k]
        out[row, 8 + k] = pxl[k]
        out[row, 11 + k] = pp * u[k] - 2.0 * pl * p[k]
    out[row, 6] = pp
    out[row, 7] = pl


@kernel
def _interpolate(y, stride, count):
    """
    In place, along one index of stride ``stride``: values at 0, 2π/3, 4π/3 → (1, c, s).

    ``y`` (rows, 14): rows ``base + stride·k`` (k = 0, 1, 2) for every base not touched by the
    index, ``count`` rows in all.
    """
    for base in range(count):
        if (base // stride) % 3 != 0:
            continue
        i0, i1, i2 = base, base + stride, base + 2 * stride
        for q in range(y.shape[1]):
            f0, f1, f2 = y[i0, q], y[i1, q], y[i2, q]
            y[i0, q] = (f0 + f1 + f2) / 3.0
            y[i1, q] = (2.0 * f0 - f1 - f2) / 3.0
            y[i2, q] = (f1 - f2) / _SQRT3


@kernel
def _sequence(c, target, hh, rr):
    """
    Return the arrangement's six lines (rows of ``hh``, ``rr``) and ``G = T M⁻¹``.

    ``G`` comes as its rotation and translation, ``(R_G, t_G)``.
    """
    g = np.empty((3, 3))
    for i in range(3):
        for j in range(3):
            g[i, j] = (
                target[i, 0] * c[_C_MR + 3 * j]
                + target[i, 1] * c[_C_MR + 3 * j + 1]
                + target[i, 2] * c[_C_MR + 3 * j + 2]
            )
    tm = vec_at(c, _C_MT)
    tg = (
        target[0, 3] - dot(_row_vec(g, 0), tm),
        target[1, 3] - dot(_row_vec(g, 1), tm),
        target[2, 3] - dot(_row_vec(g, 2), tm),
    )
    s = int(c[_C_SHIFT])
    for i in range(6):
        k = (s + i) % 6
        h, r = vec_at(c, _C_AXES + 3 * k), vec_at(c, _C_POINTS + 3 * k)
        if k < s:  # the line G⁻¹(line k): R_Gᵀ h, R_Gᵀ (r - t_G)
            d = sub(r, tg)
            h = (
                g[0, 0] * h[0] + g[1, 0] * h[1] + g[2, 0] * h[2],
                g[0, 1] * h[0] + g[1, 1] * h[1] + g[2, 1] * h[2],
                g[0, 2] * h[0] + g[1, 2] * h[1] + g[2, 2] * h[2],
            )
            r = (
                g[0, 0] * d[0] + g[1, 0] * d[1] + g[2, 0] * d[2],
                g[0, 1] * d[0] + g[1, 1] * d[1] + g[2, 1] * d[2],
                g[0, 2] * d[0] + g[1, 2] * d[1] + g[2, 2] * d[2],
            )
        for j in range(3):
            hh[i, j] = h[j]
            rr[i, j] = r[j]
    return g, tg


@kernel
def _left_line(hh, rr, c3, s3, c4, s4, c5, s5):
    """``(p, l)`` of the left side at (θ3, θ4, θ5) given by cosines and sines."""
    h3, h4, h5, h6 = _row_vec(hh, 2), _row_vec(hh, 3), _row_vec(hh, 4), _row_vec(hh, 5)
    r3, r4, r5, r6 = _row_vec(rr, 2), _row_vec(rr, 3), _row_vec(rr, 4), _row_vec(rr, 5)
    v = add(rotate_cs(h5, c5, s5, sub(r6, r5)), sub(r5, r4))
    v = add(rotate_cs(h4, c4, s4, v), sub(r4, r3))
    u = rotate_cs(h3, c3, s3, rotate_cs(h4, c4, s4, rotate_cs(h5, c5, s5, h6)))
    return rotate_cs(h3, c3, s3, v), u


@kernel
def _coefficients(hh, rr, g, tg, left, right):
    """
    Both sides of the 14 equations as coefficients: ``left`` (27, 14), ``right`` (9, 14).

    Row ``9a + 3b + c`` of ``left`` multiplies ``(1, c3, s3)[a] (1, c4, s4)[b] (1, c5, s5)[c]``;
    row ``3a + b`` of ``right`` multiplies ``(1, c1, s1)[a] (1, c2, s2)[b]``.
    """
    h1, h2, h6 = _row_vec(hh, 0), _row_vec(hh, 1), _row_vec(hh, 5)
    r1, r2, r3, r6 = _row_vec(rr, 0), _row_vec(rr, 1), _row_vec(rr, 2), _row_vec(rr, 5)
    h3, h4, h5 = _row_vec(hh, 2), _row_vec(hh, 3), _row_vec(hh, 4)
    r4, r5 = _row_vec(rr, 3), _row_vec(rr, 4)
    lg = (dot(_row_vec(g, 0), h6), dot(_row_vec(g, 1), h6), dot(_row_vec(g, 2), h6))
    pg = add((dot(_row_vec(g, 0), r6), dot(_row_vec(g, 1), r6), dot(_row_vec(g, 2), r6)), tg)
    for a in range(3):
        ca, sa = _SAMPLE_C[a], _SAMPLE_S[a]
        p1 = add(rotate_cs(h1, ca, -sa, sub(pg, r1)), sub(r1, r2))
        l1 = rotate_cs(h1, ca, -sa, lg)
        for b in range(3):
            cb, sb = _SAMPLE_C[b], _SAMPLE_S[b]
            p = add(rotate_cs(h2, cb, -sb, p1), sub(r2, r3))
            _quantities(p, rotate_cs(h2, cb, -sb, l1), right, 3 * a + b)
    # the left side as _left_line computes it, its inner rotations shared between the samples:
    # θ5's three, θ4's nine, θ3's 27
    for k in range(3):
        ck, sk = _SAMPLE_C[k], _SAMPLE_S[k]
        v5 = add(rotate_cs(h5, ck, sk, sub(r6, r5)), sub(r5, r4))
        u5 = rotate_cs(h5, ck, sk, h6)
        for b in range(3):
            cb, sb = _SAMPLE_C[b], _SAMPLE_S[b]
            v4 = add(rotate_cs(h4, cb, sb, v5), sub(r4, r3))
            u4 = rotate_cs(h4, cb, sb, u5)
            for a in range(3):
                ca, sa = _SAMPLE_C[a], _SAMPLE_S[a]
                p, u = rotate_cs(h3, ca, sa, v4), rotate_cs(h3, ca, sa, u4)
                _quantities(p, u, left, 9 * a + 3 * b + k)
    _interpolate(right, 3, 9)
    _interpolate(right, 1, 9)
    for stride in (9, 3, 1):
        _interpolate(left, stride, 27)


@kernel
def _matrix_polynomial(K, delta, m):
    """``M0, M1, M2`` into ``m`` (3, 12, 12) from ``K`` (6, 27), θ3's origin moved by ``delta``."""
    cd, sd = math.cos(delta), math.sin(delta)
    for i in range(3):
        for r in range(12):
            for q in range(12):
                m[i, r, q] = 0.0
    big = 0.0
    for e in range(6):
        for b in range(3):
            for cc in range(3):
                k1, kc, ks = K[e, 3 * b + cc], K[e, 9 + 3 * b + cc], K[e, 18 + 3 * b + cc]
                kc, ks = kc * cd + ks * sd, ks * cd - kc * sd  # coefficients of cos, sin of θ3 - δ
                # x3 powers 0, 1, 2 of 1 → 1 + x², c → 1 - x², s → 2x
                px = (k1 + kc, 2.0 * ks, k1 - kc)
                for j in range(3):
                    w4 = _HALF_ANGLE[b, j]
                    if w4 == 0.0:
                        continue
                    for k in range(3):
                        w5 = w4 * _HALF_ANGLE[cc, k]
                        if w5 == 0.0:
                            continue
                        for i in range(3):
                            v = px[i] * w5
                            m[i, e, 3 * j + k] += v
                            m[i, 6 + e, 3 * (j + 1) + k] += v
    for i in range(3):
        for r in range(12):
            for q in range(12):
                big = max(big, abs(m[i, r, q]))
    if big > 0.0:
        f = 1.0 / big
        for i in range(3):
            for r in range(12):
                for q in range(12):
                    m[i, r, q] *= f
    return big


@kernel
def _deflated_eigenvalues(m, comp):
    """
    Return the companion's eigenvalues without the eight at ``x3 = ±i`` (module doc).

    That is 16 eigenvalues, or all 24 when the eight cannot be deflated.

    ``M(i)`` has a four-dimensional null space V (the factor ``(1 + x3²)``); the companion's
    eigenvectors there are ``[v; i v]``, whose real and imaginary parts span a real invariant
    subspace of dimension 8, deflated by a Gaussian similarity
    (:mod:`ik_core.numerics.deflation`) to the 16 × 16 matrix of the other eigenvalues.  When
    ``M(i)``'s pivots do not show rank 8 (a chain where the structure differs) all 24 are
    computed.
    """
    mi = np.empty((12, 12), dtype=np.complex128)
    for r in range(12):
        for q in range(12):
            mi[r, q] = complex(m[0, r, q] - m[2, r, q], m[1, r, q])
    rp, cp = np.empty(12, dtype=np.int64), np.empty(12, dtype=np.int64)
    lu_complete(mi, rp, cp)
    top = abs(mi[0, 0])
    if not (
        top > 0.0 and abs(mi[7, 7]) > SPURIOUS_RANK * top and abs(mi[8, 8]) <= SPURIOUS_NULL * top
    ):
        return real_eigenvalues(comp)
    vc = np.empty((12, 4), dtype=np.complex128)
    null_space_complete(mi, cp, 8, vc)
    z = np.empty((24, 8))
    for j in range(4):
        for r in range(12):
            a, b = vc[r, j].real, vc[r, j].imag
            z[r, 2 * j], z[12 + r, 2 * j] = a, -b
            z[r, 2 * j + 1], z[12 + r, 2 * j + 1] = b, a
    a22 = np.empty((16, 16))
    if deflate_invariant_subspace(comp, z, a22) < SPURIOUS_RANK:
        return real_eigenvalues(comp)
    return real_eigenvalues(a22)


@kernel
def _half_angle_pair(v, first, step, count, other_step, other_count):
    """``2 atan2(v[i + step], v[i])`` of the index pair with the largest ``v[i]² + v[i+step]²``."""
    best, angle = -1.0, 0.0
    for o in range(other_count):
        for j in range(count - 1):
            i = first + o * other_step + j * step
            w = v[i] * v[i] + v[i + step] * v[i + step]
            if w > best:
                best, angle = w, 2.0 * math.atan2(v[i + step], v[i])
    return angle


@kernel
def _m_at(m, x, out):
    """``M(x)`` into ``out`` (12, 12), over ``max(1, x²)`` (same null vectors)."""
    if abs(x) <= 1.0:
        a2, a1, a0 = x * x, x, 1.0
    else:
        a2, a1, a0 = 1.0, 1.0 / x, 1.0 / (x * x)
    for r in range(12):
        for q in range(12):
            out[r, q] = a2 * m[2, r, q] + a1 * m[1, r, q] + a0 * m[0, r, q]


@kernel
def _e_theta4(K, theta3, c4, s4, out):
    """``E(θ4)`` (6, 3): the six equations at (θ3, θ4) as rows acting on (1, c5, s5)."""
    m3 = (1.0, math.cos(theta3), math.sin(theta3))
    m4 = (1.0, c4, s4)
    for e in range(6):
        for cc in range(3):
            v = 0.0
            for a in range(3):
                for b in range(3):
                    v += K[e, 9 * a + 3 * b + cc] * m3[a] * m4[b]
            out[e, cc] = v


@kernel
def _equations_residual(K, theta3, theta4, theta5, e):
    """
    Return the six equations at (θ3, θ4, θ5), largest magnitude.

    Relative to K's largest entry.
    """
    _e_theta4(K, theta3, math.cos(theta4), math.sin(theta4), e)
    c5, s5 = math.cos(theta5), math.sin(theta5)
    worst, big = 0.0, 0.0
    for r in range(6):
        worst = max(worst, abs(e[r, 0] + e[r, 1] * c5 + e[r, 2] * s5))
        for t in range(27):
            big = max(big, abs(K[r, t]))
    return worst / big if big > 0.0 else 0.0


@kernel
def _theta45_fallback(K, theta3, out45):
    """θ4, θ5 at a θ3 shared by two branches (module doc): pairs into ``out45``; how many."""
    # det(S E(θ4)) for S the fixed 3 × 6 combination, a trig polynomial of degree 3 in θ4: sampled
    # at 7 angles and interpolated as a polynomial of degree 6 in x4 times (1 + x4²)³
    e = np.empty((6, 3))
    samples = np.empty(7)
    xs = np.empty(7)
    for k in range(7):
        t = -math.pi + (k + 0.5) * 2.0 * math.pi / 7.0
        xs[k] = math.tan(0.5 * t)
        _e_theta4(K, theta3, math.cos(t), math.sin(t), e)
        s3 = _COMBINATION @ e
        det = (
            s3[0, 0] * (s3[1, 1] * s3[2, 2] - s3[1, 2] * s3[2, 1])
            - s3[0, 1] * (s3[1, 0] * s3[2, 2] - s3[1, 2] * s3[2, 0])
            + s3[0, 2] * (s3[1, 0] * s3[2, 1] - s3[1, 1] * s3[2, 0])
        )
        samples[k] = det * (1.0 + xs[k] * xs[k]) ** 3
    vander = np.empty((7, 7))
    for k in range(7):
        for j in range(7):
            vander[k, j] = xs[k] ** (6 - j)
    coeffs = np.linalg.solve(vander, samples)  # descending powers of x4
    degree, lead = 6, 0
    big = 0.0
    for j in range(7):
        big = max(big, abs(coeffs[j]))
    while lead < 6 and abs(coeffs[lead]) <= 1e-12 * big:
        lead += 1
    degree = 6 - lead
    found = 0
    roots = np.empty(6)
    n_roots = 0
    if lead > 0:  # roots at x4 = ∞: θ4 = π
        roots[n_roots] = math.pi
        n_roots += 1
    if degree >= 1:
        comp = np.zeros((degree, degree))
        for j in range(degree):
            comp[0, j] = -coeffs[lead + j + 1] / coeffs[lead]
        for j in range(1, degree):
            comp[j, j - 1] = 1.0
        ev = real_eigenvalues(comp)
        for j in range(degree):
            z = ev[j]
            if n_roots < 6 and abs(z.imag) <= NEAR_REAL * (1.0 + abs(z) ** 2):
                roots[n_roots] = 2.0 * cmath.atan(z).real
                n_roots += 1
    for j in range(n_roots):
        t4 = roots[j]
        _e_theta4(K, theta3, math.cos(t4), math.sin(t4), e)
        # (1, c5, s5) is in E's null space: its smallest right singular vector, or, when two
        # branches share θ4 too (a two-dimensional null space), where the circle (1, c5, s5) meets
        # the plane ⟂ the largest one
        _, sv, vt = np.linalg.svd(e)
        top = max(sv[0], 1e-300)
        if sv[1] <= FALLBACK_NULL * top:
            n0, n1, n2 = vt[0, 0], vt[0, 1], vt[0, 2]
            rho = math.hypot(n1, n2)
            if rho < abs(n0) * (1.0 - 1e-9) or rho == 0.0:
                continue
            base, half = math.atan2(n2, n1), math.acos(min(1.0, max(-1.0, -n0 / rho)))
            for sign in (1.0, -1.0):
                if found < out45.shape[0]:
                    out45[found, 0] = t4
                    out45[found, 1] = base + sign * half
                    found += 1
            continue
        z0, z1, z2 = vt[2, 0], vt[2, 1], vt[2, 2]
        if sv[2] > FALLBACK_NULL * top or abs(z0) < 1e-12 or found >= out45.shape[0]:
            continue
        out45[found, 0] = t4
        out45[found, 1] = math.atan2(z2 / z0, z1 / z0)
        found += 1
    return found


@kernel
def _pose_error(c, q, target, jac, err):
    """FK of the true chain at ``q``: the error ``err`` (6,) and the Jacobian ``jac``."""
    # running product T_acc = e1 … e_i as rows of R and t; joint i's line in the base frame is
    # (w_i, o_i): w_i goes to jac[3:, i], o_i waits in jac[:3, i] until the tool point is known
    r0, r1, r2 = (1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.0, 0.0, 1.0)
    t = (0.0, 0.0, 0.0)
    for i in range(6):
        h, r = vec_at(c, _C_AXES + 3 * i), vec_at(c, _C_POINTS + 3 * i)
        o = add((dot(r0, r), dot(r1, r), dot(r2, r)), t)
        jac[0, i], jac[1, i], jac[2, i] = o
        jac[3, i], jac[4, i], jac[5, i] = dot(r0, h), dot(r1, h), dot(r2, h)
        ci, si = math.cos(q[i]), math.sin(q[i])
        # T_acc exp(ξ_i θ_i): t += R_acc (r - R_i r), and R_acc's rows become R_iᵀ applied to them
        d = sub(r, rotate_cs(h, ci, si, r))
        t = add(t, (dot(r0, d), dot(r1, d), dot(r2, d)))
        r0 = rotate_cs(h, ci, -si, r0)
        r1 = rotate_cs(h, ci, -si, r1)
        r2 = rotate_cs(h, ci, -si, r2)
    tm = vec_at(c, _C_MT)
    p = add((dot(r0, tm), dot(r1, tm), dot(r2, tm)), t)
    err[0], err[1], err[2] = target[0, 3] - p[0], target[1, 3] - p[1], target[2, 3] - p[2]
    # R = R_acc R_M: column j of R is R_acc (column j of R_M); the rotation error ω with
    # R_T ≈ exp(ω) R is ½ Σ_j R_j × T_j over the columns
    om = (0.0, 0.0, 0.0)
    for j in range(3):
        mj = (c[_C_MR + j], c[_C_MR + 3 + j], c[_C_MR + 6 + j])
        col = (dot(r0, mj), dot(r1, mj), dot(r2, mj))
        om = add(om, cross(col, (target[0, j], target[1, j], target[2, j])))
    err[3], err[4], err[5] = 0.5 * om[0], 0.5 * om[1], 0.5 * om[2]
    for i in range(6):
        w = (jac[3, i], jac[4, i], jac[5, i])
        v = cross(w, sub(p, (jac[0, i], jac[1, i], jac[2, i])))
        jac[0, i], jac[1, i], jac[2, i] = v


@kernel
def _error_size(c, err):
    """One number for a pose error: ``|Δp|`` and ``scale · |ω|`` combined."""
    s = c[_C_SCALE]
    return math.sqrt(
        err[0] ** 2 + err[1] ** 2 + err[2] ** 2 + s * s * (err[3] ** 2 + err[4] ** 2 + err[5] ** 2)
    )


@kernel
def _polish(c, target, q):
    """Newton steps on the true chain's FK (module doc) on ``q`` (6,) in place; the total step."""
    work = np.empty(60)  # one block for the scratch arrays (an allocation each costs more)
    jac = work[:36].reshape((6, 6))
    err = work[36:42]
    rhs = work[42:48].reshape((6, 1))
    step = work[48:54].reshape((6, 1))
    trial = work[54:60]
    perm = np.empty(12, dtype=np.int64)
    rp, cp = perm[:6], perm[6:]
    moved = 0.0
    _pose_error(c, q, target, jac, err)
    size = _error_size(c, err)
    for _ in range(POLISH_ITERATIONS):
        if size <= POLISH_DONE * c[_C_SCALE]:
            break
        if lu_complete(jac, rp, cp) < 1e-14:
            break  # a singular configuration: no Newton step
        for k in range(6):
            rhs[k, 0] = err[k]
        lu_solve_complete(jac, rp, cp, rhs, step)
        length = 0.0
        for k in range(6):
            trial[k] = q[k] + step[k, 0]
            length = max(length, abs(step[k, 0]))
        _pose_error(c, trial, target, jac, err)
        new = _error_size(c, err)
        if not new < size:
            break
        size = new
        moved += length
        for k in range(6):
            q[k] = trial[k]
    return moved


@kernel
def _branch(
    c, target, hh, rr, g, B, QT, right, theta3, theta4, theta5, flags, out_q, out_flags, row
):
    """θ1, θ2, θ6 for one (θ3, θ4, θ5) mapped back and polished, into ``out_q[row]``."""
    c3, s3, c4, s4 = math.cos(theta3), math.sin(theta3), math.cos(theta4), math.sin(theta4)
    c5, s5 = math.cos(theta5), math.sin(theta5)
    p, u = _left_line(hh, rr, c3, s3, c4, s4, c5, s5)
    work = np.empty(48)  # one block for the scratch arrays (an allocation each costs more)
    q14 = work[:14].reshape((1, 14))
    rhs, m12, phi, q = work[14:28], work[28:36], work[36:42], work[42:48]
    _quantities(p, u, q14, 0)
    for k in range(14):
        rhs[k] = q14[0, k] - right[0, k]
    qr_least_squares(B, QT, rhs, m12)  # B holds its R
    phi[0] = math.atan2(m12[5], m12[2])
    phi[1] = math.atan2(m12[1], m12[0])
    phi[2], phi[3], phi[4] = theta3, theta4, theta5
    # θ6: R6 u = (R1 … R5)ᵀ R_G u for a u ⟂ h6
    h6 = _row_vec(hh, 5)
    a = (1.0, 0.0, 0.0) if abs(h6[0]) < 0.6 else (0.0, 1.0, 0.0)
    u = cross(h6, a)
    u = scale(1.0 / norm(u), u)
    v = (dot(_row_vec(g, 0), u), dot(_row_vec(g, 1), u), dot(_row_vec(g, 2), u))
    for i in range(5):
        v = rotate_cs(_row_vec(hh, i), math.cos(phi[i]), -math.sin(phi[i]), v)
    phi[5] = pk1_rotate_onto_one(h6, u, v, 1e-9)[0]
    s = int(c[_C_SHIFT])
    for i in range(6):
        q[(s + i) % 6] = phi[i]
    moved = _polish(c, target, q)
    if moved > POLISH_FLAG:
        flags |= POLISHED
    for k in range(6):
        out_q[row, k] = wrap(q[k])
    out_flags[row] = flags
    return row + 1


@kernel
def general_candidates(consts, target, out_q, out_flags):
    """Family kernel (registry signature): every branch of a general 6R arm."""
    for r in range(out_q.shape[0]):
        out_flags[r] = 0
        for k in range(6):
            out_q[r, k] = np.nan
    hh, rr = np.empty((6, 3)), np.empty((6, 3))
    g, tg = _sequence(consts, target, hh, rr)
    left, right = np.empty((27, 14)), np.empty((9, 14))
    _coefficients(hh, rr, g, tg, left, right)
    B = np.empty((14, 8))
    for qi in range(14):
        for m in range(8):
            B[qi, m] = right[1 + m, qi]
    QT = np.empty((14, 14))
    ratio = householder_qr(B, QT)  # B's R in its upper triangle; Qᵀ's last six rows: N
    if not ratio > RANK_TOL:
        return _DEGENERATE_B, ratio, 0.0
    K = np.zeros((6, 27))  # N A: the six equations' coefficients
    for e in range(6):
        for t in range(27):
            v = 0.0
            for qi in range(14):
                v += QT[8 + e, qi] * (left[t, qi] - (right[0, qi] if t == 0 else 0.0))
            K[e, t] = v
    m = np.empty((3, 12, 12))
    lead = np.empty((12, 12))
    rp, cp = np.empty(12, dtype=np.int64), np.empty(12, dtype=np.int64)
    best_ratio, best, tried = -1.0, 0, 0
    for di in range(3):
        _matrix_polynomial(K, consts[_C_DELTAS + di], m)
        lead[:, :] = m[2]
        ratio = lu_complete(lead, rp, cp)
        tried = di
        if ratio > best_ratio:
            best_ratio, best = ratio, di
        if ratio >= GOOD_LEADING:
            break
    if best_ratio < LEAST_LEADING:
        return _SINGULAR_LEADING, best_ratio, 0.0
    best_delta = consts[_C_DELTAS + best]
    if best != tried:
        _matrix_polynomial(K, best_delta, m)
        lead[:, :] = m[2]
        lu_complete(lead, rp, cp)
    rhs = np.empty((12, 24))
    for r in range(12):
        for q in range(12):
            rhs[r, q] = m[0, r, q]
            rhs[r, 12 + q] = m[1, r, q]
    x = np.empty((12, 24))
    lu_solve_complete(lead, rp, cp, rhs, x)
    comp = np.zeros((24, 24))
    for r in range(12):
        comp[r, 12 + r] = 1.0
        for q in range(24):
            comp[12 + r, q] = -x[r, q]
    ev = _deflated_eigenvalues(m, comp)
    mx = np.empty((12, 12))
    v = np.empty(12)
    pairs = np.empty((12, 2))
    e6 = np.empty((6, 3))
    thetas = np.empty(24)
    n_theta = 0
    row = 0
    for k in range(ev.shape[0]):
        z = ev[k]
        if not (z.imag >= 0.0 and math.isfinite(z.real)):
            continue
        if 2.0 * z.imag > NEAR_REAL * (1.0 + abs(z) ** 2):
            continue
        phi = 2.0 * cmath.atan(z).real if z.imag != 0.0 else 2.0 * math.atan(z.real)
        flags = DOUBLE_ROOT if z.imag != 0.0 else 0
        theta3 = phi + best_delta
        if z.imag == 0.0:
            _m_at(m, math.tan(0.5 * phi), mx)
            gap, _ = null_vector_complete(mx, v)
            if gap > TWO_DIM_NULL:
                t4 = _half_angle_pair(v, 0, 3, 4, 1, 3)
                t5 = _half_angle_pair(v, 0, 1, 3, 3, 4)
                if _equations_residual(K, theta3, t4, t5, e6) <= EQUATION_TOL:
                    if row < out_q.shape[0]:
                        row = _branch(
                            consts,
                            target,
                            hh,
                            rr,
                            g,
                            B,
                            QT,
                            right,
                            theta3,
                            t4,
                            t5,
                            flags,
                            out_q,
                            out_flags,
                            row,
                        )
                    continue
        # a split double root, a θ3 of two branches, or a null vector that misses the equations:
        # every (θ4, θ5) at this θ3 from the six equations themselves, once per θ3
        seen = False
        for j in range(n_theta):
            if abs(math.sin(0.5 * (thetas[j] - theta3))) < SAME_THETA3:
                seen = True
        if seen:
            continue
        thetas[n_theta] = theta3
        n_theta += 1
        found = _theta45_fallback(K, theta3, pairs)
        for j in range(found):
            if row < out_q.shape[0]:
                row = _branch(
                    consts,
                    target,
                    hh,
                    rr,
                    g,
                    B,
                    QT,
                    right,
                    theta3,
                    pairs[j, 0],
                    pairs[j, 1],
                    flags | DOUBLE_ROOT,
                    out_q,
                    out_flags,
                    row,
                )
    return (0 if row else _NO_REAL_ROOT), 0.0, 0.0


def general_constants(chain, shift) -> np.ndarray:
    """
    Return the kernel's constants for a 6R chain and arrangement ``shift``.

    GENERAL_CONSTS floats, read-only: the kernels are compiled for the read-only constants the
    pipeline passes (one compiled copy).
    """
    return general_constants_of(chain.axes, chain.points, chain.home, chain.scale, shift)


def general_constants_of(axes, points, home, scale, shift) -> np.ndarray:
    """
    :func:`general_constants` of a 6R chain given by its POE arrays and scale (m).

    ``axes``, ``points`` (6, 3), ``home`` (4, 4): a chain that exists only as arrays (a held
    middle joint's remaining chain, :class:`ik_core.held_joints.MiddleHold`).
    """
    out = np.concatenate(
        [
            axes.ravel(),
            points.ravel(),
            home[:3, :3].ravel(),
            home[:3, 3],
            [float(shift)],
            DELTAS,
            [scale],
        ]
    )
    assert out.shape == (GENERAL_CONSTS,)
    out.setflags(write=False)
    return out


def _pair_generality(chain, k):
    """How far adjacent axes k, k + 1 are from meeting or parallel (relative distance, sine)."""
    rel = chain.axis_relation(k, k + 1)
    return min(rel.distance / chain.scale, math.sin(rel.angle))


# adjacent axes nearer than this (relative distance, or sine of the angle) to meeting or parallel
# make the elimination degenerate when they open the sequence
PAIR_TOL = 1e-6
# the probes of an arrangement: random configurations (a fixed seed: the choice is reproducible)
PROBES = 4
PROBE_SEED = 16


def probe_arrangement(chain, shift, probes=PROBES):
    """How many of ``probes`` random poses give their configuration back by ``shift``."""
    from ..model.poe_kernel import fk_residual

    consts = general_constants(chain, shift)
    rng = np.random.default_rng(PROBE_SEED)
    out_q = np.empty((CANDIDATE_ROWS, 6))
    out_flags = np.empty(CANDIDATE_ROWS, dtype=np.int64)
    a = chain.arrays
    found = 0
    for q in rng.uniform(-math.pi, math.pi, (probes, 6)):
        target = chain.fk(q)
        general_candidates(consts, target, out_q, out_flags)
        for row in out_q:
            if (
                row[0] == row[0]
                and np.max(np.abs(np.angle(np.exp(1j * (row - q))))) < 1e-6
                and fk_residual(a.axes, a.points, a.home, row, target, CHECK_POSE)
                < 1e-9 * chain.scale
            ):
                found += 1
                break
    return found


def choose_arrangement(chain):
    """
    Return the shift (module doc) whose probes all come back, or None.

    The shifts 0-4 open at the fixed adjacent pair (s + 1, s + 2); shift 5 at the pair (6, 1'),
    whose geometry depends on the target (last: a target may happen to make it degenerate).
    Which arrangements degenerate is not only a matter of the opening pair (a spherical wrist
    makes ``det M ≡ 0`` in some of them), so each is tried on random poses before it is used.
    """
    order = sorted(range(5), key=lambda k: -_pair_generality(chain, k)) + [5]
    for shift in order:
        if shift < 5 and _pair_generality(chain, shift) <= PAIR_TOL:
            continue
        if probe_arrangement(chain, shift) == PROBES:
            return shift
    return None


class GeneralSolver:
    """Raghavan–Roth / Manocha–Canny elimination: every branch of any 6R arm (module doc)."""

    name = 'general'

    def target_kind(self, chain):
        return 'pose'

    def support(self, chain):
        if chain.n != 6:
            return f'the general elimination solves 6-joint chains; this one has {chain.n}'
        if self.arrangement(chain) is None:
            return (
                'the elimination is degenerate in every arrangement of the loop: no cyclic '
                'shift of the joints gave back its random probe configurations'
            )
        return None

    def model_deviation(self, chain):
        """0: the elimination runs on the chain's own lines."""
        return 0.0

    def arrangement(self, chain):
        """Return the shift s (module doc) of :func:`choose_arrangement`, once per chain."""
        return chain.cache.get('models', self.name, lambda: choose_arrangement(chain))

    def kernel_plan(self, chain):
        """
        Return the compiled family for ``chain``.

        A :class:`~ik_core.solvers.registry.KernelPlan`.
        """
        from .registry import GENERAL_6R, KernelPlan

        return chain.cache.get(
            'plans',
            self.name,
            lambda: KernelPlan(
                GENERAL_6R,
                general_constants(chain, self.arrangement(chain)),
                CANDIDATE_ROWS,
                reason_text,
            ),
        )
