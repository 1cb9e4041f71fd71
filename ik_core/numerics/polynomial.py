"""Real roots of low-degree polynomials, vectorized, with polishing.

Coefficients are in **descending** order, ``c[0] tⁿ + ... + c[n]``.

The method: scale each polynomial by its largest coefficient, drop leading
coefficients that vanish relative to it (a root has gone to infinity; the
caller decides what infinity means, e.g. ``θ = π`` for ``t = tan(θ/2)``),
take Ferrari's closed form where it passes its check
(:mod:`.quartic_closed_form`), else the eigenvalues of the companion matrix
(``numpy.linalg.eigvals`` over the rest of the batch at once), keep the roots whose imaginary part is small
relative to ``1 + |t|`` — a double root splits into a complex pair with an
imaginary part of order √ε, so near-real pairs are kept as candidates, not
dropped — and polish each kept root with Newton steps on the polynomial
(a step is accepted only where it lowers ``|p(t)|``).  Callers must still
validate candidates (the IK solvers do so by forward kinematics).
"""

from __future__ import annotations

import numpy as np

from .quartic_closed_form import quartic_roots_batch

LEADING_TOL = 1e-13
IMAG_TOL = 1e-6
AMBIGUOUS_IMAG = 1e-3  # closed-form roots this close to real are recomputed by eigenvalues


def _horner(c, t):
    """p(t) and p'(t) for coefficient rows ``c`` (N, m) at points ``t`` (N, k)."""
    p = np.zeros_like(t)
    dp = np.zeros_like(t)
    for j in range(c.shape[1]):
        dp = dp * t + p
        p = p * t + c[:, j : j + 1]
    return p, dp


def polish_roots(c, t, iterations=3):
    """Newton-polish real roots ``t`` (N, k) of polynomials ``c`` (N, m); NaNs pass through."""
    for _ in range(iterations):
        p, dp = _horner(c, t)
        with np.errstate(divide="ignore", invalid="ignore"):
            step = np.where(dp != 0.0, p / dp, 0.0)
        t_new = t - step
        p_new, _ = _horner(c, t_new)
        better = np.abs(p_new) < np.abs(p)
        t = np.where(better, t_new, t)
    return t


def quartic_real_roots(coeffs, imag_tol=IMAG_TOL, leading_tol=LEADING_TOL, zero_scale=None, polish=True, half_angle=False):
    """Real roots of a batch of quartics.

    ``coeffs``: (N, 5) descending.  Returns ``(roots, degree)``: ``roots``
    (N, 4) sorted ascending with NaN padding for missing roots; ``degree``
    (N,) the effective degree after dropping vanishing leading coefficients
    (``4 - degree`` roots are at infinity).  A polynomial that is
    identically zero gets degree -1 and no roots (every t solves it; the
    caller must handle that case).  "Zero" is judged against ``zero_scale``
    (N,), the magnitude the coefficients would have without cancellation;
    without it only exact zeros count.  ``polish=False`` skips the Newton
    steps on the polynomial (for callers that polish on a better-conditioned
    form of their own equation).  A root counts as real when its imaginary
    part is at most ``imag_tol·(1 + |t|)``; with ``half_angle`` (a polynomial
    in t = tan(θ/2)) at most ``imag_tol·(1 + |t|²)``: dθ = 2 dt/(1 + t²), so
    that is the same split in θ wherever the root lies — a double root near
    θ = π (|t| ≈ 74) splits in t by 5e3 times its split in θ, not 75 times;
    and a kept pair's real root is then ``tan(Re atan t)``, the real part of
    its angle (a pair ±2e6 i lies at θ ≈ π, not at t = 0).
    """
    c = np.atleast_2d(np.asarray(coeffs, dtype=float))
    N = c.shape[0]
    scale = np.max(np.abs(c), axis=1, keepdims=True)
    if zero_scale is not None:
        scale = np.where(scale <= leading_tol * np.asarray(zero_scale, dtype=float).reshape(N, 1), 0.0, scale)
    with np.errstate(invalid="ignore", divide="ignore"):
        cs = np.where(scale > 0, c / scale, 0.0)
    roots = np.full((N, 4), np.nan)
    nonzero = np.abs(cs) > leading_tol
    degree = np.where(nonzero.any(axis=1), 4 - np.argmax(nonzero, axis=1), -1)
    full = degree == 4
    if np.any(full):
        cf = cs[full]
        ev, ok = quartic_roots_batch(cf)  # closed form, verified; the rest by eigenvalues
        # a near-real pair the closed form cannot resolve (a near-double root: Ferrari is less
        # accurate there than the eigenvalues) goes to the eigenvalues too, so no root is lost
        size = 1.0 + np.abs(ev) ** 2 if half_angle else 1.0 + np.abs(ev)
        ok &= ~np.any((np.abs(ev.imag) > imag_tol * size) & (np.abs(ev.imag) < AMBIGUOUS_IMAG * (1.0 + np.abs(ev))), axis=1)
        if not np.all(ok):
            bad = ~ok
            comp = np.zeros((int(bad.sum()), 4, 4))
            comp[:, 0, :] = -cf[bad, 1:] / cf[bad, :1]
            comp[:, 1, 0] = comp[:, 2, 1] = comp[:, 3, 2] = 1.0
            ev[bad] = np.linalg.eigvals(comp)
        size = 1.0 + np.abs(ev) ** 2 if half_angle else 1.0 + np.abs(ev)
        near_real = np.abs(ev.imag) <= imag_tol * size
        r = np.where(near_real, ev.real, np.nan)
        if half_angle:  # the real angle of a near-real pair: Re θ = 2 Re atan(t) (a pair ±2e6 i lies at θ ≈ π, not at t = 0)
            pair = near_real & (ev.imag != 0.0)
            if np.any(pair):
                with np.errstate(invalid="ignore", divide="ignore"):
                    r[pair] = np.tan(np.arctan(ev[pair]).real)
        roots[full] = polish_roots(cf, r) if polish else r
    for k in np.flatnonzero((degree >= 1) & (degree < 4)):
        roots[k, : degree[k]] = polynomial_real_roots(cs[k, 4 - degree[k] :], imag_tol)[: degree[k]]
    roots.sort(axis=1)
    return roots, degree


def polynomial_real_roots(coeffs, imag_tol=IMAG_TOL):
    """Real (and near-real) roots of one polynomial, polished; NaN-padded to its degree.

    Leading zeros are stripped first; a constant polynomial has no roots.
    """
    c = np.trim_zeros(np.asarray(coeffs, dtype=float), "f")
    deg = c.size - 1
    if deg < 1:
        return np.full(max(deg, 0), np.nan)
    c = c / np.max(np.abs(c))
    ev = np.roots(c)
    out = np.full(deg, np.nan)
    keep = np.abs(ev.imag) <= imag_tol * (1.0 + np.abs(ev))
    r = ev.real[keep]
    out[: r.size] = polish_roots(c[None, :], r[None, :])[0]
    return np.sort(out)
