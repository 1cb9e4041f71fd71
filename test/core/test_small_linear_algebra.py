"""The general solver's dense kernels: deflation, complete-pivoting solves, Householder QR."""

from ik_core.numerics.complete_pivoting import lu_complete, lu_solve_complete
from ik_core.numerics.deflation import deflate_invariant_subspace
from ik_core.numerics.hessenberg_qr import real_eigenvalues
from ik_core.numerics.householder import householder_qr, qr_least_squares
import numpy as np
import pytest


def _matched(ours, ref):
    d = np.abs(ours[:, None] - ref[None, :])
    return max(d.min(axis=1).max(), d.min(axis=0).max())


@pytest.mark.parametrize('n, k', [(6, 2), (24, 8), (16, 5)])
def test_deflating_an_invariant_subspace_leaves_the_other_eigenvalues(n, k):
    rng = np.random.default_rng(n + k)
    for _ in range(20):
        x = rng.standard_normal((n, n))
        lam = rng.standard_normal(n)
        a = x @ np.diag(lam) @ np.linalg.inv(x)
        # any basis of the span of the first k eigenvectors
        z = x[:, :k] @ rng.standard_normal((k, k))
        out = np.empty((n - k, n - k))
        assert deflate_invariant_subspace(a, z, out) > 1e-6
        assert _matched(real_eigenvalues(out), lam[k:]) <= 1e-9 * np.abs(lam).max()


def test_a_complex_pairs_real_invariant_subspace_deflates_both_of_its_eigenvalues():
    # a block diag(rotation-scaling, D) in a random basis: the pair ±2i and four real ones
    rng = np.random.default_rng(4)
    x = rng.standard_normal((6, 6))
    d = np.zeros((6, 6))
    d[:2, :2] = [[0.0, 2.0], [-2.0, 0.0]]
    d[2:, 2:] = np.diag([1.0, -3.0, 0.5, 4.0])
    a = x @ d @ np.linalg.inv(x)
    out = np.empty((4, 4))
    assert deflate_invariant_subspace(a, x[:, :2].copy(), out) > 1e-6
    assert _matched(real_eigenvalues(out), np.array([1.0, -3.0, 0.5, 4.0])) <= 1e-10


def test_a_rank_deficient_subspace_is_reported_not_deflated():
    rng = np.random.default_rng(5)
    z = rng.standard_normal((8, 3))
    z[:, 2] = z[:, 0] - 2.0 * z[:, 1]
    out = np.full((5, 5), 7.0)
    assert deflate_invariant_subspace(rng.standard_normal((8, 8)), z, out) < 1e-12


def test_complete_pivoting_solves_many_right_sides_at_once():
    rng = np.random.default_rng(6)
    a = rng.standard_normal((12, 12))
    b = rng.standard_normal((12, 24))
    lu = a.copy()
    rp, cp = np.empty(12, dtype=np.int64), np.empty(12, dtype=np.int64)
    lu_complete(lu, rp, cp)
    x = np.empty((12, 24))
    lu_solve_complete(lu, rp, cp, b, x)
    np.testing.assert_allclose(a @ x, b, atol=1e-12 * np.abs(b).max() * np.linalg.cond(a))


def test_householder_returns_the_transposed_orthogonal_factor_and_the_null_space():
    rng = np.random.default_rng(7)
    a = rng.standard_normal((14, 8))
    r, qt = a.copy(), np.empty((14, 14))
    assert householder_qr(r, qt) > 1e-3
    np.testing.assert_allclose(qt @ qt.T, np.eye(14), atol=1e-14)
    np.testing.assert_allclose(qt.T @ np.triu(r), a, atol=1e-13)
    np.testing.assert_allclose(qt[8:] @ a, 0.0, atol=1e-13)
    b = rng.standard_normal(14)
    out = np.empty(8)
    qr_least_squares(r, qt, b, out)
    np.testing.assert_allclose(out, np.linalg.lstsq(a, b, rcond=None)[0], atol=1e-12)
