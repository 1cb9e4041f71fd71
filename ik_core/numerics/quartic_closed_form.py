"""
All four roots of a quartic in closed form (Ferrari), verified: a compiled kernel.

The companion-matrix eigenvalues (:mod:`.polynomial`) are backward stable
but cost a QR iteration; Ferrari's formulas cost a few dozen operations.  Closed forms can lose
accuracy (coefficients of very different sizes, clustered roots), so every result is *verified*:
the four roots are Newton-polished on the polynomial and must satisfy Vieta's relations for the sum
and the product of the roots.  A polynomial that fails the check is reported, and the callers take
the eigenvalue route for it — the closed form is a fast path, never a weaker one.

Method, for ``t⁴ + a t³ + b t² + c t + d`` (divided by the leading
coefficient): ``t = y − a/4`` gives the depressed ``y⁴ + p y² + q y + r``
with ``p = b − 3a²/8``, ``q = c − ab/2 + a³/8``,
``r = d − ac/4 + a²b/16 − 3a⁴/256``.  For ``u`` the largest real root of the
resolvent cubic ``u³ − p u² − 4 r u + (4 p r − q²) = 0`` (it is ≥ p, since
the cubic is −q² ≤ 0 at u = p), with ``s = √(u − p)`` and ``m = u/2``,

    y⁴ + p y² + q y + r = (y² − s y + m + q/(2s)) (y² + s y + m − q/(2s)),

two quadratics.  For ``s → 0`` (``q = 0``) the quartic is biquadratic and
``y² = (−p ± √(p² − 4r))/2`` is used instead.
"""

from __future__ import annotations

import math

import numpy as np

from .jit import kernel, parallel_kernel, prange

VIETA_TOL = 1e-9  # relative: sum and product of the polished roots against −a and d
_S_TINY = 1e-7  # s below this (relative) → the biquadratic form


@kernel
def _largest_cubic_root(A, B, C):
    """
    Return the largest real root of ``u³ + A u² + B u + C``.

    It is found by Cardano's formula or the trigonometric form, then polished by Newton steps.
    """
    P = B - A * A / 3.0
    Q = 2.0 * A * A * A / 27.0 - A * B / 3.0 + C
    disc = 0.25 * Q * Q + P * P * P / 27.0
    if disc > 0.0:
        sq = math.sqrt(disc)
        w = -0.5 * Q + (sq if Q <= 0 else -sq)  # the larger-magnitude term, no cancellation
        w1 = np.cbrt(w)
        z = w1 - P / (3.0 * w1) if w1 != 0.0 else 0.0
    elif P < 0.0:
        rho = math.sqrt(-P / 3.0)
        cos_phi = max(-1.0, min(1.0, -0.5 * Q / (rho * rho * rho)))
        z = 2.0 * rho * math.cos(math.acos(cos_phi) / 3.0)
    else:
        z = 0.0
    u = z - A / 3.0
    for _ in range(2):
        f = ((u + A) * u + B) * u + C
        df = (3.0 * u + 2.0 * A) * u + B
        if df == 0.0:
            break
        u -= f / df
    return u


@kernel
def quartic_roots(c, out):
    """
    Return the four complex roots of ``c[0] t⁴ + … + c[4]`` (``c[0] ≠ 0``) into ``out`` (4,).

    The return value is True when the roots pass their check.  False means the closed form
    failed it (Vieta's relations for the sum and the product of the Newton-polished roots, or a
    non-finite root) and the caller must take the eigenvalues.
    """
    inv = 1.0 / c[0]
    a, b, cc, d = c[1] * inv, c[2] * inv, c[3] * inv, c[4] * inv
    a2 = a * a
    p = b - 0.375 * a2
    q = cc - 0.5 * a * b + 0.125 * a2 * a
    r = d - 0.25 * a * cc + 0.0625 * a2 * b - 0.01171875 * a2 * a2
    u = _largest_cubic_root(-p, -4.0 * r, 4.0 * p * r - q * q)
    s2 = u - p
    size = 1.0 + abs(p) + math.sqrt(abs(r))
    if s2 > (_S_TINY * size) ** 2:
        s = math.sqrt(s2)
        m, h = 0.5 * u, 0.5 * q / s
        d1 = np.sqrt(complex(s2 - 4.0 * (m + h)))
        d2 = np.sqrt(complex(s2 - 4.0 * (m - h)))
        out[0], out[1] = 0.5 * (s + d1), 0.5 * (s - d1)
        out[2], out[3] = 0.5 * (-s + d2), 0.5 * (-s - d2)
    else:  # biquadratic: y² = w, w² + p w + r = 0
        e = np.sqrt(complex(p * p - 4.0 * r))
        v1, v2 = np.sqrt(0.5 * (-p + e)), np.sqrt(0.5 * (-p - e))
        out[0], out[1], out[2], out[3] = v1, -v1, v2, -v2
    total = 0.0j
    prod = 1.0 + 0.0j
    mags, mag_prod = 0.0, 1.0
    for k in range(4):
        t = out[k] - 0.25 * a
        for _ in range(2):
            f = (((t + a) * t + b) * t + cc) * t + d
            df = ((4.0 * t + 3.0 * a) * t + 2.0 * b) * t + cc
            if df != 0:
                t = t - f / df
        out[k] = t
        if not (math.isfinite(t.real) and math.isfinite(t.imag)):
            return False
        total += t
        prod *= t
        mags += abs(t)
        mag_prod *= abs(t)
    return abs(total + a) <= VIETA_TOL * (mags + abs(a) + 1e-300) and abs(
        prod - d
    ) <= VIETA_TOL * (mag_prod + abs(d) + 1e-300)


@parallel_kernel
def _quartic_roots_rows(c, out, ok):
    for i in prange(c.shape[0]):
        ok[i] = quartic_roots(c[i], out[i])


def quartic_roots_batch(coeffs):
    """
    :func:`quartic_roots` for every row of ``coeffs`` (N, 5).

    Complex roots (N, 4) and ``ok`` (N,).
    """
    c = np.ascontiguousarray(coeffs, dtype=float).reshape(-1, 5)
    out = np.empty((c.shape[0], 4), dtype=complex)
    ok = np.empty(c.shape[0], dtype=np.bool_)
    _quartic_roots_rows(c, out, ok)
    return out, ok
