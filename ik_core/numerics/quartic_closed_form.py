"""All four roots of quartics in closed form (Ferrari), verified, for one or many polynomials.

The companion-matrix eigenvalues (:mod:`.polynomial`) are backward stable
but cost ~3 µs per polynomial in a batch and ~15 µs for one; Ferrari's
formulas cost a few element-wise operations.  Closed forms can lose accuracy
(coefficients of very different sizes, clustered roots), so every result
is *verified*: the four roots are Newton-polished on the polynomial and must
satisfy Vieta's relations for the sum and the product of the roots.  A
polynomial that fails the check is reported, and the callers take the
eigenvalue route for it — the closed form is a fast path, never a weaker one.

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

VIETA_TOL = 1e-9  # relative: sum and product of the polished roots against −a and d
_S_TINY = 1e-7  # s below this (relative) → the biquadratic form


def _largest_cubic_root(A, B, C):
    """Largest real root of ``u³ + A u² + B u + C`` (float), by Cardano / the trigonometric form, Newton-polished."""
    P = B - A * A / 3.0
    Q = 2.0 * A * A * A / 27.0 - A * B / 3.0 + C
    disc = 0.25 * Q * Q + P * P * P / 27.0
    if disc > 0.0:
        sq = math.sqrt(disc)
        w = -0.5 * Q + (sq if Q <= 0 else -sq)  # the larger-magnitude term, no cancellation
        w1 = math.copysign(abs(w) ** (1.0 / 3.0), w)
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


def _quadratic_roots(B, C):
    """Roots of ``y² + B y + C`` as (re, im) pairs in real arithmetic (no cancellation)."""
    disc = B * B - 4.0 * C
    if disc >= 0.0:
        sq = math.sqrt(disc)
        y1 = -0.5 * (B + (sq if B >= 0 else -sq))
        y2 = C / y1 if y1 != 0.0 else 0.0
        return (y1, 0.0), (y2, 0.0)
    im = 0.5 * math.sqrt(-disc)
    return (-0.5 * B, im), (-0.5 * B, -im)


def quartic_roots_scalar(c4, c3, c2, c1, c0):
    """The four roots of ``c4 t⁴ + … + c0`` (c4 ≠ 0) as (re, im) pairs, or None if the closed form fails its check.

    Real arithmetic only (one target's fast path: complex Python numbers
    cost more than the eigenvalue call they replace).  The check is Vieta's
    for the sum and the product of the roots.
    """
    a, b, c, d = c3 / c4, c2 / c4, c1 / c4, c0 / c4
    a2 = a * a
    p = b - 0.375 * a2
    q = c - 0.5 * a * b + 0.125 * a2 * a
    r = d - 0.25 * a * c + 0.0625 * a2 * b - 0.01171875 * a2 * a2
    size = 1.0 + abs(p) + math.sqrt(abs(r))
    u = _largest_cubic_root(-p, -4.0 * r, 4.0 * p * r - q * q)
    s2 = u - p
    if s2 > (_S_TINY * size) ** 2:
        s = math.sqrt(s2)
        m, h = 0.5 * u, 0.5 * q / s
        ys = _quadratic_roots(-s, m + h) + _quadratic_roots(s, m - h)
    else:  # biquadratic: y² = w, w² + p w + r = 0
        ys = []
        for w, wi in _quadratic_roots(p, r):
            if wi == 0.0 and w >= 0.0:
                sw = math.sqrt(w)
                ys += [(sw, 0.0), (-sw, 0.0)]
            else:  # √(w + i wi)
                mod = math.hypot(w, wi)
                re = math.sqrt(max(0.5 * (mod + w), 0.0))
                im = math.copysign(math.sqrt(max(0.5 * (mod - w), 0.0)), wi) if wi != 0.0 else math.sqrt(max(-w, 0.0))
                ys += [(re, im), (-re, -im)]
    shift = -0.25 * a
    roots = [(y + shift, yi) for y, yi in ys]
    # Vieta: Σ t = −a, Π t = d (products of complex numbers as (re, im) pairs)
    total = roots[0][0] + roots[1][0] + roots[2][0] + roots[3][0]
    mags = [math.hypot(x, y) for x, y in roots]
    pr, pi = 1.0, 0.0
    for x, y in roots:
        pr, pi = pr * x - pi * y, pr * y + pi * x
    if abs(total + a) > VIETA_TOL * (sum(mags) + abs(a) + 1e-300) or \
            abs(pr - d) + abs(pi) > VIETA_TOL * (mags[0] * mags[1] * mags[2] * mags[3] + abs(d) + 1e-300):
        return None
    return roots


def quartic_roots_batch(coeffs):
    """Complex roots (N, 4) of quartics ``coeffs`` (N, 5) descending with nonzero leading terms, and ``ok`` (N,).

    Rows with ``ok`` False failed the Vieta check and must be solved another way.
    """
    c = np.asarray(coeffs, dtype=float)
    inv = 1.0 / c[:, 0]
    a, b, cc, d = c[:, 1] * inv, c[:, 2] * inv, c[:, 3] * inv, c[:, 4] * inv
    a2 = a * a
    p = b - 0.375 * a2
    q = cc - 0.5 * a * b + 0.125 * a2 * a
    r = d - 0.25 * a * cc + 0.0625 * a2 * b - 0.01171875 * a2 * a2
    # largest real root of the resolvent u³ + A u² + B u + C
    A, B, C = -p, -4.0 * r, 4.0 * p * r - q * q
    P = B - A * A / 3.0
    Q = 2.0 * A * A * A / 27.0 - A * B / 3.0 + C
    disc = 0.25 * Q * Q + P * P * P / 27.0
    with np.errstate(invalid="ignore", divide="ignore"):
        sq = np.sqrt(np.maximum(disc, 0.0))
        w = -0.5 * Q + np.where(Q <= 0, sq, -sq)
        w1 = np.cbrt(w)
        z_one = np.where(w1 != 0.0, w1 - P / (3.0 * w1), 0.0)
        rho = np.sqrt(np.maximum(-P / 3.0, 0.0))
        cos_phi = np.clip(-0.5 * Q / (rho * rho * rho), -1.0, 1.0)
        z_three = 2.0 * rho * np.cos(np.arccos(cos_phi) / 3.0)
    z = np.where(disc > 0.0, z_one, np.where(P < 0.0, z_three, 0.0))
    u = z - A / 3.0
    for _ in range(2):
        f = ((u + A) * u + B) * u + C
        df = (3.0 * u + 2.0 * A) * u + B
        u = np.where(df != 0.0, u - f / np.where(df != 0.0, df, 1.0), u)
    s2 = u - p
    size = 1.0 + np.abs(p) + np.sqrt(np.abs(r))
    general = s2 > (_S_TINY * size) ** 2
    s = np.sqrt(np.where(general, s2, 1.0))
    m, h = 0.5 * u, 0.5 * q / s
    d1 = np.sqrt((s2 - 4.0 * (m + h)).astype(complex))
    d2 = np.sqrt((s2 - 4.0 * (m - h)).astype(complex))
    e = np.sqrt((p * p - 4.0 * r).astype(complex))
    v1, v2 = np.sqrt(0.5 * (-p + e)), np.sqrt(0.5 * (-p - e))
    y = np.where(general[:, None],
                 np.stack([0.5 * (s + d1), 0.5 * (s - d1), 0.5 * (-s + d2), 0.5 * (-s - d2)], axis=1),
                 np.stack([v1, -v1, v2, -v2], axis=1))
    t = y - 0.25 * a[:, None]
    A1, B1, C1, D1 = a[:, None], b[:, None], cc[:, None], d[:, None]
    for _ in range(2):
        f = (((t + A1) * t + B1) * t + C1) * t + D1
        df = ((4.0 * t + 3.0 * A1) * t + 2.0 * B1) * t + C1
        t = np.where(df != 0, t - f / np.where(df != 0, df, 1.0), t)
    mags = np.abs(t)
    ok = (np.abs(t.sum(axis=1) + a) <= VIETA_TOL * (mags.sum(axis=1) + np.abs(a) + 1e-300)) & \
         (np.abs(t.prod(axis=1) - d) <= VIETA_TOL * (mags.prod(axis=1) + np.abs(d) + 1e-300))
    return t, ok & np.all(np.isfinite(t), axis=1)
