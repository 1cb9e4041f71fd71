"""
Deflation of a known invariant subspace by a Gaussian similarity: the other eigenvalues' matrix.

Let ``A Z = Z Λ`` with ``Z`` (n, k) of full column rank: its columns span an invariant subspace
of A (n, n).  Gaussian elimination with complete pivoting factors ``P Z Π = [L₁; L₂] U`` (P a
row permutation, Π a column one, L₁ k × k unit lower triangular, U k × k upper triangular).  In
the coordinates reordered by P (the k pivot rows first) the basis is ``[L₁; L₂] U``, and the
similarity ``X = [[L₁, 0], [L₂, I]]`` has ``X⁻¹ = [[L₁⁻¹, 0], [-W, I]]`` with ``W = L₂ L₁⁻¹``.
Since X's first k columns span the invariant subspace, ``X⁻¹ (P A Pᵀ) X`` is block upper
triangular, and its trailing block::

    A₂₂ - W A₁₂   ((n - k) × (n - k); A₁₂, A₂₂ the blocks of P A Pᵀ)

has the eigenvalues of A other than Λ's (Golub and Van Loan, *Matrix Computations*, 4th ed.,
sec. 7.2.3, deflation by an invariant subspace; here with a stabilized elementary
transformation instead of an orthogonal one, as Wilkinson's elimination methods, *The
Algebraic Eigenvalue Problem*, ch. 6).  Complete pivoting keeps ``|L| ≤ 1``, and so W's growth
small, like Gaussian elimination's; it costs ``k² (n - k) + k (n - k)²`` multiplications against
an orthogonal deflation's ``n² k + 2 n² (n - k)`` (forming Q and both products).
"""

from __future__ import annotations

import numpy as np

from .complete_pivoting import lu_complete
from .jit import kernel


@kernel
def deflate_invariant_subspace(a, z, out):
    """
    Write the deflated matrix of ``a`` (n, n) by the invariant subspace ``z`` (n, k) into ``out``.

    ``out`` (n - k, n - k); ``z`` is overwritten by its factors (:func:`lu_complete`).  Returns
    U's last to first pivot magnitude, a rank indicator of ``z`` (0 when it is rank-deficient;
    ``out`` is then not written).
    """
    n, k = z.shape
    perm = np.empty(n + k, dtype=np.int64)
    rows = perm[:n]
    ratio = lu_complete(z, rows, perm[n:])  # the column order only changes the basis
    if not ratio > 0.0:
        return 0.0
    # W = L₂ L₁⁻¹, row by row from W L₁ = L₂ (L₁ unit lower triangular): into z[k:, :k]
    for r in range(k, n):
        for j in range(k - 1, -1, -1):
            s = z[r, j]
            for i in range(j + 1, k):
                s -= z[r, i] * z[i, j]
            z[r, j] = s
    m = n - k
    for r in range(m):
        ar = rows[k + r]
        for c in range(m):
            out[r, c] = a[ar, rows[k + c]]
        for i in range(k):
            w = z[k + r, i]
            if w != 0.0:
                ai = rows[i]
                for c in range(m):
                    out[r, c] -= w * a[ai, rows[k + c]]
    return ratio
