"""
Gaussian elimination with complete pivoting on small dense matrices: solves and null vectors.

Complete pivoting (Golub and Van Loan, *Matrix Computations*, 4th ed., algorithm 3.4.3) reorders
both rows and columns so that every pivot is the largest entry left.  The pivots then reveal the
rank in practice: ``|U[k, k]|`` decreases with k, and a matrix of rank ``n - 1`` ends on a pivot at
rounding level while the one before it stays away from it.  That is what the general 6R solver
needs of the 12 × 12 matrix ``M(x)`` at a root ``x`` (its null vector, and whether the null space
is one-dimensional) and of its leading matrix (a solve, and a condition estimate).

:func:`lu_complete` factors in place; :func:`lu_solve_complete` solves with the factors;
:func:`null_vector_complete` gives the vector of ``U``'s last column (``A v ≈ 0``, ``|v|∞ = 1``).
"""

from __future__ import annotations

import numpy as np

from .jit import kernel


@kernel
def lu_complete(a, row_perm, col_perm):
    """
    Factor ``a`` (m, n), m ≥ n, in place as ``P a Q = L U`` (unit L below the diagonal, U above).

    U is n × n.  ``row_perm`` (m,), ``col_perm`` (n,) int64 receive the permutations: row k of
    ``P a Q`` is row ``row_perm[k]`` of ``a``, its column k is column ``col_perm[k]``.  Returns the
    pivots' smallest-to-largest magnitude ratio ``|U[n-1, n-1]| / |U[0, 0]|`` (0 for a zero
    matrix), a cheap reciprocal-condition estimate (a rank indicator of a tall ``a``).
    """
    m, n = a.shape
    for k in range(m):
        row_perm[k] = k
    for k in range(n):
        col_perm[k] = k
    for k in range(n):
        # the largest |a[i, j]|², compared without a square root (a complex |z| is a hypot)
        best, bi, bj = -1.0, k, k
        for i in range(k, m):
            for j in range(k, n):
                x = a[i, j]
                v = x.real * x.real + x.imag * x.imag
                if v > best:
                    best, bi, bj = v, i, j
        if bi != k:
            for j in range(n):
                a[k, j], a[bi, j] = a[bi, j], a[k, j]
            row_perm[k], row_perm[bi] = row_perm[bi], row_perm[k]
        if bj != k:
            for i in range(m):
                a[i, k], a[i, bj] = a[i, bj], a[i, k]
            col_perm[k], col_perm[bj] = col_perm[bj], col_perm[k]
        pivot = a[k, k]
        if pivot == 0.0:
            continue
        # one division per column: a complex one costs about ten products
        inv = 1.0 / pivot
        for i in range(k + 1, m):
            f = a[i, k] * inv
            a[i, k] = f
            if f != 0.0:
                for j in range(k + 1, n):
                    a[i, j] -= f * a[k, j]
    top = abs(a[0, 0])
    return abs(a[n - 1, n - 1]) / top if top > 0.0 else 0.0


@kernel
def lu_solve_complete(lu, row_perm, col_perm, b, out):
    """
    Solve ``A X = b`` (b (n, m)) with :func:`lu_complete`'s factors of A into ``out`` (n, m).

    All m columns at once, row by row: each elimination step is one pass along a row of the
    right sides (contiguous, so the compiler vectorizes it).
    """
    n, m = b.shape
    y = np.empty((n, m))
    for i in range(n):
        src = row_perm[i]
        for c in range(m):
            y[i, c] = b[src, c]
        for j in range(i):
            f = lu[i, j]
            if f != 0.0:
                for c in range(m):
                    y[i, c] -= f * y[j, c]
    for i in range(n - 1, -1, -1):
        for j in range(i + 1, n):
            f = lu[i, j]
            if f != 0.0:
                for c in range(m):
                    y[i, c] -= f * y[j, c]
        d = lu[i, i]
        for c in range(m):
            y[i, c] /= d
    for i in range(n):
        dst = col_perm[i]
        for c in range(m):
            out[dst, c] = y[i, c]


@kernel
def null_vector_complete(a, out):
    """
    Return a null vector of ``a`` (n, n; overwritten) into ``out`` (n,), largest entry ±1.

    Factors with complete pivoting, sets the last unknown of ``U y = 0`` to 1 and
    back-substitutes the other n - 1 (the exact null vector when ``a`` has rank n - 1).
    Returns ``(|U[n-2, n-2]|, |U[n-1, n-1]|)`` relative to ``|U[0, 0]|``: the first small
    too means the null space is (nearly) two-dimensional and the vector is one of many.
    """
    n = a.shape[0]
    perm = np.empty(2 * n, dtype=np.int64)
    rp, cp = perm[:n], perm[n:]
    lu_complete(a, rp, cp)
    top = abs(a[0, 0])
    y = np.empty(n)
    y[n - 1] = 1.0
    for i in range(n - 2, -1, -1):
        s = 0.0
        for j in range(i + 1, n):
            s -= a[i, j] * y[j]
        y[i] = s / a[i, i] if a[i, i] != 0.0 else 0.0
    big = 0.0
    for i in range(n):
        big = max(big, abs(y[i]))
    for i in range(n):
        out[cp[i]] = y[i] / big
    if top == 0.0:
        return 0.0, 0.0
    return abs(a[n - 2, n - 2]) / top, abs(a[n - 1, n - 1]) / top


@kernel
def null_space_complete(lu, col_perm, rank, out):
    """
    Return a basis of the null space of a rank-``rank`` matrix from :func:`lu_complete`'s factors.

    ``out`` (n, n - rank): column j solves ``U y = 0`` with the free unknowns ``y[rank:]`` the
    j-th unit vector (real or complex, as ``lu``).
    """
    n = lu.shape[0]
    y = np.zeros_like(lu[0])
    for j in range(n - rank):
        for i in range(rank, n):
            y[i] = 0.0
        y[rank + j] = 1.0
        for i in range(rank - 1, -1, -1):
            s = y[i] * 0.0
            for k in range(i + 1, n):
                s -= lu[i, k] * y[k]
            y[i] = s / lu[i, i]
        for i in range(n):
            out[col_perm[i], j] = y[i]
