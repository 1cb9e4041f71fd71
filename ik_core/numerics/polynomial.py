"""
Real roots of low-degree polynomials, with polishing: a compiled kernel per polynomial.

Coefficients are in **descending** order, ``c[0] tⁿ + ... + c[n]``.

The method: scale each polynomial by its largest coefficient, drop leading
coefficients that vanish relative to it (a root has gone to infinity; the
caller decides what infinity means, e.g. ``θ = π`` for ``t = tan(θ/2)``),
take Ferrari's closed form where it passes its check
(:mod:`.quartic_closed_form`), else every root by the Aberth–Ehrlich iteration,
keep the roots whose imaginary part is small relative to ``1 + |t|`` — a
double root splits into a complex pair with an imaginary part of order √ε,
so near-real pairs are kept as candidates, not dropped — and polish each kept
root with Newton steps on the polynomial (a step is accepted only where it
lowers ``|p(t)|``).  Callers must still validate candidates (the IK solvers
do so by forward kinematics).

:func:`quartic_real_roots_one` is the implementation (kernels call it);
:func:`quartic_real_roots` runs it over a batch for Python callers.
"""

from __future__ import annotations

import cmath
import math

import numpy as np

from .jit import kernel, parallel_kernel, prange
from .quartic_closed_form import quartic_roots

LEADING_TOL = 1e-13
# rounding splits a real double root of a quartic with coefficients near 1 into a pair up
# to ~1.3e-6 (relative to 1 + |t|) off the real axis (3000 roots 1e-9 apart,
# test_near_double_real_roots_are_not_lost): kept as real with a margin, judged by the caller's FK
IMAG_TOL = 3e-6
AMBIGUOUS_IMAG = 1e-3  # closed-form roots this close to real are recomputed by the iteration


@kernel
def _polish(c, t, iterations):
    """
    Newton-polish the real root ``t`` of the polynomial ``c`` (descending).

    NaN passes through.
    """
    m = c.shape[0]
    for _ in range(iterations):
        p, dp = 0.0, 0.0
        for j in range(m):
            dp = dp * t + p
            p = p * t + c[j]
        t_new = t - p / dp if dp != 0.0 else t
        p_new = 0.0
        for j in range(m):
            p_new = p_new * t_new + c[j]
        if abs(p_new) < abs(p):
            t = t_new
    return t


@kernel
def _sort_nan_last(r):
    """Sort the small float array ``r`` in place, ascending, NaNs at the end."""
    for i in range(1, r.shape[0]):
        v = r[i]
        j = i - 1
        while j >= 0 and (r[j] != r[j] or (v == v and r[j] > v)):
            r[j + 1] = r[j]
            j -= 1
        r[j + 1] = v


# Aberth–Ehrlich iteration: steps at most; converged when every step is below STEP_TOL
# (relative to 1 + |z|); a multiple root's cluster stops shrinking at rounding, so below
# STALL_FROM three steps that do not shrink end it too
ABERTH_STEPS = 200
ABERTH_STEP_TOL = 1e-15
ABERTH_STALL_FROM = 1e-6


@kernel
def _all_roots(c, degree):
    """
    Return every complex root of ``c`` (descending, ``c[0] ≠ 0``, 1 ≤ degree ≤ 4).

    The Aberth–Ehrlich simultaneous iteration: each root ``z_k`` takes the Newton ratio
    ``w = p/p'`` corrected for the others, ``z_k -= w / (1 - w Σ_{j≠k} 1/(z_k - z_j))``
    (cubic convergence to simple roots, linear to multiple ones), from points on a circle of
    twice Fujiwara's bound on the roots' size, turned off the real axis.
    """
    out = np.empty(degree, dtype=np.complex128)
    if degree == 1:
        out[0] = -c[1] / c[0]
        return out
    radius = 0.0
    for k in range(1, degree + 1):
        radius = max(radius, abs(c[k] / c[0]) ** (1.0 / k))
    radius = 2.0 * radius if radius > 0.0 else 1.0
    for k in range(degree):
        out[k] = radius * cmath.exp(1j * (2.0 * math.pi * k / degree + 0.4))
    last, stalled = math.inf, 0
    for _ in range(ABERTH_STEPS):
        biggest = 0.0
        for k in range(degree):
            z = out[k]
            p, dp = c[0] + 0j, 0j
            for j in range(1, degree + 1):
                dp = dp * z + p
                p = p * z + c[j]
            if p == 0:
                continue
            ratio = p / dp if dp != 0 else p
            others = 0j
            for j in range(degree):
                if j != k:
                    others += 1.0 / (z - out[j])
            w = ratio / (1.0 - ratio * others)
            out[k] = z - w
            biggest = max(biggest, abs(w) / (1.0 + abs(z)))
        if biggest < ABERTH_STEP_TOL:
            break
        stalled = stalled + 1 if biggest < ABERTH_STALL_FROM and biggest >= last else 0
        if stalled >= 3:
            break
        last = biggest
    return out


@kernel
def quartic_real_roots_one(coeffs, imag_tol, leading_tol, zero_scale, polish, half_angle, out):
    """
    Return the real roots of one quartic ``coeffs`` (5,) into ``out`` (4,), ascending, NaN-padded.

    Returns the degree.

    The degree is the effective one after dropping vanishing leading coefficients
    (``4 - degree`` roots are at infinity); -1 for a polynomial that is identically
    zero (every t solves it: the caller's case).  "Zero" is judged against
    ``zero_scale``, the magnitude the coefficients would have without cancellation
    (0: only exact zeros count).  ``polish=False`` skips the Newton steps (for
    callers that polish on a better-conditioned form of their own equation).  A root
    counts as real when its imaginary part is at most ``imag_tol·(1 + |t|)``; with
    ``half_angle`` (a polynomial in t = tan(θ/2)) at most ``imag_tol·(1 + |t|²)``:
    dθ = 2 dt/(1 + t²), so that is the same split in θ wherever the root lies — a
    double root near θ = π (|t| ≈ 74) splits in t by 5e3 times its split in θ, not
    75 times; and a kept pair's real root is then ``tan(Re atan t)``, the real part
    of its angle (a pair ±2e6 i lies at θ ≈ π, not at t = 0).
    """
    for k in range(4):
        out[k] = np.nan
    scale = 0.0
    for k in range(5):
        scale = max(scale, abs(coeffs[k]))
    if scale <= leading_tol * zero_scale:
        scale = 0.0
    cs = np.zeros(5)
    if scale > 0.0:
        for k in range(5):
            cs[k] = coeffs[k] / scale
    degree = -1
    for k in range(5):
        if abs(cs[k]) > leading_tol:
            degree = 4 - k
            break
    if degree == 4:
        ev = np.empty(4, dtype=np.complex128)
        ok = quartic_roots(cs, ev)
        if ok:
            # a near-real pair the closed form cannot resolve (a near-double root: Ferrari is less
            # accurate there than the iteration) goes to the iteration too, so no root is lost
            for k in range(4):
                im = abs(ev[k].imag)
                size = 1.0 + abs(ev[k]) ** 2 if half_angle else 1.0 + abs(ev[k])
                if im > imag_tol * size and im < AMBIGUOUS_IMAG * (1.0 + abs(ev[k])):
                    ok = False
        if not ok:
            ev = _all_roots(cs, degree)
        for k in range(4):
            t = ev[k]
            size = 1.0 + abs(t) ** 2 if half_angle else 1.0 + abs(t)
            if abs(t.imag) <= imag_tol * size:
                if half_angle and t.imag != 0.0:
                    r = math.tan(cmath.atan(t).real)  # the real angle of a near-real pair
                else:
                    r = t.real
                out[k] = _polish(cs, r, 3) if polish else r
    elif degree >= 1:
        c = cs[4 - degree:]
        big = 0.0
        for k in range(c.shape[0]):
            big = max(big, abs(c[k]))
        c = c / big
        ev = _all_roots(c, degree)
        m = 0
        for k in range(degree):
            if abs(ev[k].imag) <= imag_tol * (1.0 + abs(ev[k])):
                out[m] = _polish(c, ev[k].real, 3)
                m += 1
    _sort_nan_last(out)
    return degree


@parallel_kernel
def _quartic_real_roots_rows(
    c, imag_tol, leading_tol, zero_scale, polish, half_angle, roots, degree
):
    for i in prange(c.shape[0]):
        degree[i] = quartic_real_roots_one(
            c[i], imag_tol, leading_tol, zero_scale[i], polish, half_angle, roots[i]
        )


def quartic_real_roots(
    coeffs,
    imag_tol=IMAG_TOL,
    leading_tol=LEADING_TOL,
    zero_scale=None,
    polish=True,
    half_angle=False,
):
    """
    :func:`quartic_real_roots_one` for a batch ``coeffs`` (N, 5): ``(roots (N, 4), degree (N,))``.

    ``zero_scale`` (N,) or None (only exact zeros count as zero).
    """
    c = np.ascontiguousarray(np.atleast_2d(np.asarray(coeffs, dtype=float)))
    N = c.shape[0]
    zs = (
        np.zeros(N)
        if zero_scale is None
        else np.broadcast_to(np.asarray(zero_scale, dtype=float), (N,)).copy()
    )
    roots = np.empty((N, 4))
    degree = np.empty(N, dtype=np.int64)
    _quartic_real_roots_rows(
        c, float(imag_tol), float(leading_tol), zs, bool(polish), bool(half_angle), roots, degree
    )
    return roots, degree
