"""Ferrari's closed form: every root, or an honest failure that sends the caller to eigenvalues."""

from ik_core.numerics.polynomial import quartic_real_roots
from ik_core.numerics.quartic_closed_form import quartic_roots_batch
import numpy as np
import pytest


def _max_matched_error(found, ref):
    ref = list(ref)
    worst = 0.0
    for z in found:
        j = int(np.argmin([abs(z - w) for w in ref]))
        worst = max(worst, abs(z - ref[j]) / (1.0 + abs(ref[j])))
        ref.pop(j)
    return worst


def _quartics(kind, rng, n):
    if kind == 'random':
        return rng.normal(size=(n, 5))
    roots = rng.normal(size=(n, 4))
    if kind == 'spread':
        roots *= 10.0 ** rng.uniform(-3, 6, (n, 4))
    elif kind == 'near_double':
        roots[:, 1] = roots[:, 0] + 1e-9 * rng.normal(size=n)
    elif kind == 'biquadratic':
        roots[:, 2:] = -roots[:, :2]
    return np.array([np.poly(r) for r in roots]) * rng.uniform(0.1, 10.0, (n, 1))


@pytest.mark.parametrize('kind', ['random', 'real', 'spread', 'near_double', 'biquadratic'])
def test_batch_roots_are_right_or_flagged(kind):
    rng = np.random.default_rng(3)
    C = _quartics(kind, rng, 600)
    t, ok = quartic_roots_batch(C)
    # a double root is ill-conditioned (quartic_real_roots takes eigenvalues there)
    tol = 1e-4 if kind == 'near_double' else 1e-9
    for i in np.flatnonzero(ok):
        assert _max_matched_error(t[i], np.roots(C[i])) < tol
    if kind in ('random', 'real', 'biquadratic'):
        assert ok.mean() > 0.99  # well-conditioned quartics take the fast path


def test_quartic_real_roots_keeps_every_real_root():
    rng = np.random.default_rng(5)
    roots = np.sort(rng.uniform(-5, 5, (2000, 4)), axis=1)
    C = np.array([np.poly(r) for r in roots])
    found, degree = quartic_real_roots(C)
    assert np.all(degree == 4)
    assert np.allclose(found, roots, atol=1e-7)


def test_near_double_real_roots_are_not_lost():
    """
    Two real roots 1e-9 apart: the closed form may split them into a complex pair.

    The eigenvalues then decide.
    """
    rng = np.random.default_rng(6)
    roots = rng.uniform(-3, 3, (3000, 4))
    roots[:, 1] = roots[:, 0] + 1e-9 * rng.uniform(0.1, 1.0, 3000)
    C = np.array([np.poly(r) for r in roots]) * rng.uniform(0.1, 10.0, (3000, 1))
    found, _ = quartic_real_roots(C)
    assert np.all(np.isfinite(found))  # four real roots every time
    assert np.allclose(found, np.sort(roots, axis=1), atol=1e-6)
