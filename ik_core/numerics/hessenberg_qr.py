"""
Eigenvalues of a small real square matrix: balancing, Hessenberg reduction, Francis QR steps.

The three stages of the nonsymmetric eigenvalue problem (Golub and Van Loan, *Matrix
Computations*, 4th ed., ch. 7):

* balancing (sec. 7.5.7; Parlett and Reinsch, *Balancing a matrix for calculation of
  eigenvalues and eigenvectors*, Numer. Math. 13 (1969)): a diagonal similarity by powers of 2
  that makes each row and its column about equally large (their 2-norms, as LAPACK's dgebal),
  so that the rounding errors of the later stages are small relative to the eigenvalues;
* reduction to upper Hessenberg form by stabilized elementary similarities (Wilkinson's
  elimination with interchanges, EISPACK's ``elmhes``: half the work of Householder
  reflections, algorithm 7.4.2, and as accurate for the eigenvalues in practice);
* the implicit double-shift QR iteration (Francis; algorithm 7.5.1 and 7.5.2), with deflation
  where a subdiagonal entry is negligible next to its two diagonal neighbours, the search for
  two consecutive small subdiagonal entries that starts the step lower down, and exceptional
  shifts every 10 steps without a deflation, as in the Handbook procedure ``hqr`` (Martin,
  Peters and Wilkinson, *The QR algorithm for real Hessenberg matrices*, Numer. Math. 14
  (1970)); LAPACK's two refinements of it: the deflation test of Ahues and Tisseur, and a real
  pair of shifts replaced by twice the one nearer the last diagonal entry.

Eigenvalues only: the QR steps update only the active block.  A real matrix's complex
eigenvalues come out as exact conjugate pairs (each 2 × 2 block's pair is computed once), and a
real double root splits at most into a pair about √ε off the real axis, which callers test for.
The algorithm of LAPACK's ``dgeev`` without vectors (``dgebal``, ``dlahqr``; the reduction as
EISPACK's ``elmhes`` rather than ``dgehrd``), written out because calling LAPACK from compiled
code costs more than the work for the 4 × 4 to 24 × 24 matrices of the solvers.
"""

from __future__ import annotations

import math

import numpy as np

from .jit import kernel

# steps without a deflation after which the iteration gives up (NaN eigenvalues)
MAX_STEPS = 60
# the steps at which an exceptional shift breaks a cycle
EXCEPTIONAL_EVERY = 10
_RADIX = 2.0
_ULP = 2.0 ** -52  # the spacing of doubles at 1
_TINY = 2.0 ** -1022 / _ULP  # below this a subdiagonal entry is zero outright


@kernel
def balance(a):
    """Scale ``a`` (n, n) in place by a diagonal similarity of powers of 2 (module doc)."""
    n = a.shape[0]
    converged = False
    while not converged:
        converged = True
        for i in range(n):
            col, row = 0.0, 0.0
            for j in range(n):
                if j != i:
                    col += a[j, i] * a[j, i]
                    row += a[i, j] * a[i, j]
            col, row = math.sqrt(col), math.sqrt(row)
            if col == 0.0 or row == 0.0:
                continue
            total = col + row
            f = 1.0
            low = row / _RADIX
            while col < low:
                f *= _RADIX
                col *= _RADIX * _RADIX
            high = row * _RADIX
            while col > high:
                f /= _RADIX
                col /= _RADIX * _RADIX
            if (col + row) / f < 0.95 * total:
                converged = False
                g = 1.0 / f
                for j in range(n):
                    a[i, j] *= g
                for j in range(n):
                    a[j, i] *= f


@kernel
def hessenberg(a):
    """
    Reduce ``a`` (n, n) in place to upper Hessenberg form by stabilized elementary similarities.

    Column by column, the largest entry below the diagonal is swapped into the subdiagonal (a
    row and the same column interchanged) and the entries under it are eliminated, each
    elimination undone on the columns from the right (Wilkinson, *The Algebraic Eigenvalue
    Problem*, ch. 6, sec. 8; EISPACK's ``elmhes``).  The multipliers are at most 1, and it costs
    half the multiplications of Householder reflections, with every update a pass along a row or
    a column of ``a``.
    """
    n = a.shape[0]
    for m in range(1, n - 1):
        x, pivot = 0.0, m
        for i in range(m, n):
            if abs(a[i, m - 1]) > abs(x):
                x, pivot = a[i, m - 1], i
        if pivot != m:
            for j in range(m - 1, n):
                a[pivot, j], a[m, j] = a[m, j], a[pivot, j]
            for i in range(n):
                a[i, pivot], a[i, m] = a[i, m], a[i, pivot]
        if x == 0.0:
            continue
        f = 1.0 / x
        for i in range(m + 1, n):
            y = a[i, m - 1]
            if y == 0.0:
                continue
            y *= f
            a[i, m - 1] = 0.0
            for j in range(m, n):
                a[i, j] -= y * a[m, j]
            for r in range(n):
                a[r, m] += y * a[r, i]


@kernel
def _negligible_from(h, last, norm):
    """
    Return the lowest ``l ≤ last`` with no negligible subdiagonal entry in rows l+1..last.

    The entry found negligible (row l) is set to 0.  Negligible: at most the rounding of its
    diagonal neighbours and, the test of Ahues and Tisseur (as LAPACK's dlahqr), of the 2 × 2
    block's product of off-diagonal entries against its diagonal ones, so that a close pair
    (a near-double root) is left as one block and solved as one.
    """
    k = last
    while k >= 1:
        sub = abs(h[k, k - 1])
        if sub <= _TINY:
            h[k, k - 1] = 0.0
            return k
        s = abs(h[k - 1, k - 1]) + abs(h[k, k])
        if s == 0.0:
            s = norm
        if sub <= _ULP * s:
            ab = max(sub, abs(h[k - 1, k]))
            ba = min(sub, abs(h[k - 1, k]))
            diff = abs(h[k - 1, k - 1] - h[k, k])
            aa = max(abs(h[k, k]), diff)
            bb = min(abs(h[k, k]), diff)
            s = aa + ab
            if ba * (ab / s) <= max(_TINY, _ULP * (bb * (aa / s))):
                h[k, k - 1] = 0.0
                return k
        k -= 1
    return 0


@kernel
def francis_eigenvalues(h, wr, wi):
    """
    Eigenvalues of the upper Hessenberg ``h`` (n, n; destroyed) into ``wr`` + i ``wi`` (n,).

    Returns False when a block does not deflate within ``MAX_STEPS`` steps (module doc).
    """
    n = h.shape[0]
    norm = 0.0
    for i in range(n):
        for j in range(max(i - 1, 0), n):
            norm += abs(h[i, j])
    last = n - 1
    shift = 0.0  # the exceptional shifts taken so far, subtracted from the diagonal
    while last >= 0:
        steps = 0
        while True:
            low = _negligible_from(h, last, norm)
            x = h[last, last]
            if low == last:  # a 1 × 1 block: a real eigenvalue
                wr[last], wi[last] = x + shift, 0.0
                last -= 1
                break
            y = h[last - 1, last - 1]
            w = h[last, last - 1] * h[last - 1, last]
            if low == last - 1:  # a 2 × 2 block: a real pair or a conjugate pair
                p = 0.5 * (y - x)
                q = p * p + w
                z = math.sqrt(abs(q))
                x += shift
                if q >= 0.0:
                    z = p + math.copysign(z, p)
                    wr[last - 1] = wr[last] = x + z
                    if z != 0.0:
                        wr[last] = x - w / z
                    wi[last - 1] = wi[last] = 0.0
                else:
                    wr[last - 1] = wr[last] = x + p
                    wi[last - 1], wi[last] = z, -z
                last -= 2
                break
            if steps == MAX_STEPS:
                return False
            if steps > 0 and steps % EXCEPTIONAL_EVERY == 0:
                shift += x
                for i in range(last + 1):
                    h[i, i] -= x
                s = abs(h[last, last - 1]) + abs(h[last - 1, last - 2])
                x = y = 0.75 * s
                w = -0.4375 * s * s
            else:
                # the trailing 2 × 2 block's eigenvalues as the shifts; when both are real, twice
                # the one nearer its last diagonal entry (as LAPACK's dlahqr)
                p = 0.5 * (y - x)
                q = p * p + w
                if q >= 0.0:
                    z = x - w / (p + math.copysign(math.sqrt(q), p)) if p != 0.0 or q != 0.0 else x
                    x = y = z
                    w = 0.0
            steps += 1
            # the step starts at the lowest row m where two consecutive subdiagonal entries are
            # small enough that the bulge it creates is negligible above it
            m = last - 2
            while m >= low:
                z = h[m, m]
                r = x - z
                s = y - z
                p = (r * s - w) / h[m + 1, m] + h[m, m + 1]
                q = h[m + 1, m + 1] - z - r - s
                r = h[m + 2, m + 1]
                s = abs(p) + abs(q) + abs(r)
                if s != 0.0:
                    p, q, r = p / s, q / s, r / s
                if m == low:
                    break
                u = abs(h[m, m - 1]) * (abs(q) + abs(r))
                v = abs(p) * (abs(h[m - 1, m - 1]) + abs(z) + abs(h[m + 1, m + 1]))
                if u + v == v:
                    break
                m -= 1
            for i in range(m + 2, last + 1):
                h[i, i - 2] = 0.0
                if i != m + 2:
                    h[i, i - 3] = 0.0
            _double_shift_step(h, low, m, last, p, q, r)
    return True


@kernel
def _double_shift_step(h, low, m, last, p, q, r):
    """Chase the bulge of the first column ``(p, q, r)`` from row m down to ``last``."""
    x = 0.0
    for k in range(m, last):
        if k != m:
            p, q = h[k, k - 1], h[k + 1, k - 1]
            r = h[k + 2, k - 1] if k != last - 1 else 0.0
            x = abs(p) + abs(q) + abs(r)
            if x != 0.0:
                f = 1.0 / x  # one division where three are written (a division costs ~4 products)
                p, q, r = p * f, q * f, r * f
        s = math.copysign(math.sqrt(p * p + q * q + r * r), p)
        if s == 0.0:
            continue
        if k == m:
            if low != m:
                h[k, k - 1] = -h[k, k - 1]
        else:
            h[k, k - 1] = -s * x
        p += s
        f = 1.0 / s
        x, y, z = p * f, q * f, r * f
        f = 1.0 / p
        q, r = q * f, r * f
        if k != last - 1:
            for j in range(k, last + 1):  # rows k, k+1, k+2
                t = h[k, j] + q * h[k + 1, j] + r * h[k + 2, j]
                h[k + 2, j] -= t * z
                h[k + 1, j] -= t * y
                h[k, j] -= t * x
            for i in range(low, min(last, k + 3) + 1):  # columns k, k+1, k+2
                t = x * h[i, k] + y * h[i, k + 1] + z * h[i, k + 2]
                h[i, k + 2] -= t * r
                h[i, k + 1] -= t * q
                h[i, k] -= t
        else:  # the last reflection acts on two rows and columns
            for j in range(k, last + 1):
                t = h[k, j] + q * h[k + 1, j]
                h[k + 1, j] -= t * y
                h[k, j] -= t * x
            for i in range(low, last + 1):
                t = x * h[i, k] + y * h[i, k + 1]
                h[i, k + 1] -= t * q
                h[i, k] -= t


@kernel
def real_eigenvalues(a):
    """
    Return the eigenvalues of the real square matrix ``a`` (any memory order; not changed).

    Complex (n,); all NaN when an entry is not finite or the iteration does not converge
    (module doc).
    """
    n = a.shape[0]
    h = np.empty((n, n))
    finite = True
    for i in range(n):
        for j in range(n):
            h[i, j] = a[i, j]
            finite = finite and math.isfinite(h[i, j])
    ev = np.empty(n, dtype=np.complex128)
    wr, wi = np.empty(n), np.empty(n)
    converged = False
    if finite:
        balance(h)
        hessenberg(h)
        converged = francis_eigenvalues(h, wr, wi)
    for k in range(n):
        ev[k] = complex(wr[k], wi[k]) if converged else complex(np.nan, np.nan)
    return ev
