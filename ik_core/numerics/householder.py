"""
Householder QR of a small tall matrix: its full orthogonal factor, null spaces, least squares.

``A = Q R`` with Q (m, m) orthogonal (returned as Qᵀ) and R (m, n) upper triangular (Golub and
Van Loan, *Matrix Computations*, 4th ed., algorithm 5.2.1).  For A of full column rank the last
``m - n`` columns of Q span A's left null space (``Qᵀ A`` is zero below row n), and
``x = R₁⁻¹ Q₁ᵀ b`` (R₁ the top n × n block, Q₁ the first n columns) is the least-squares solution
of ``A x = b``.  Written out because LAPACK's SVD through numba costs tens of microseconds for a
14 × 8 matrix.
"""

from __future__ import annotations

import math

import numpy as np

from .jit import kernel


@kernel
def householder_qr(a, qt):
    """
    Factor ``a`` (m, n), m ≥ n, in place into R (upper triangle of ``a``) and ``qt`` = Qᵀ (m, m).

    Qᵀ rather than Q: each reflection updates it by rows, as it does ``a`` (contiguous passes that
    the compiler vectorizes), and its rows are what the callers read: row k of Qᵀ is column k of
    Q, so rows n.. of ``qt`` span ``a``'s left null space.  Returns
    ``min |R[k, k]| / max |R[k, k]|``, a rank indicator (0 for a rank-deficient ``a``).
    """
    m, n = a.shape
    for i in range(m):
        for j in range(m):
            qt[i, j] = 1.0 if i == j else 0.0
    v = np.empty(m)
    w = np.empty(max(m, n))
    for k in range(n):
        norm = 0.0
        for i in range(k, m):
            norm += a[i, k] * a[i, k]
        norm = math.sqrt(norm)
        if norm == 0.0:
            continue
        alpha = -norm if a[k, k] >= 0.0 else norm
        vv = 0.0
        for i in range(k, m):
            v[i] = a[i, k]
        v[k] -= alpha
        for i in range(k, m):
            vv += v[i] * v[i]
        if vv == 0.0:
            continue
        beta = 2.0 / vv
        # a ← (I - β v vᵀ) a on columns k.., and Qᵀ ← (I - β v vᵀ) Qᵀ: w = vᵀ X, X -= β v w
        for j in range(k, n):
            w[j] = 0.0
        for i in range(k, m):
            vi = v[i]
            for j in range(k, n):
                w[j] += vi * a[i, j]
        for i in range(k, m):
            f = beta * v[i]
            for j in range(k, n):
                a[i, j] -= f * w[j]
        for j in range(m):
            w[j] = 0.0
        for i in range(k, m):
            vi = v[i]
            for j in range(m):
                w[j] += vi * qt[i, j]
        for i in range(k, m):
            f = beta * v[i]
            for j in range(m):
                qt[i, j] -= f * w[j]
    small, big = math.inf, 0.0
    for k in range(n):
        d = abs(a[k, k])
        small = min(small, d)
        big = max(big, d)
    return small / big if big > 0.0 else 0.0


@kernel
def qr_least_squares(r, qt, b, out):
    """``out`` (n,) = R₁⁻¹ Q₁ᵀ ``b`` (m,) from :func:`householder_qr`'s ``r`` (m, n), ``qt``."""
    m, n = r.shape
    for k in range(n):
        s = 0.0
        for i in range(m):
            s += qt[k, i] * b[i]
        out[k] = s
    for k in range(n - 1, -1, -1):
        s = out[k]
        for j in range(k + 1, n):
            s -= r[k, j] * out[j]
        out[k] = s / r[k, k]
