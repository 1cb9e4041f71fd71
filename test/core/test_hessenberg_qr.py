"""The compiled eigenvalue routine against numpy's LAPACK, and its edge cases."""

from ik_core.numerics.hessenberg_qr import real_eigenvalues
import numpy as np
import pytest


def _matched(ours, ref):
    """Return the largest distance from an eigenvalue of either set to the other set."""
    d = np.abs(ours[:, None] - ref[None, :])
    return max(d.min(axis=1).max(), d.min(axis=0).max())


@pytest.mark.parametrize('n', [1, 2, 3, 4, 5, 6, 8, 12, 16, 24])
def test_random_matrices_have_lapacks_eigenvalues(n):
    rng = np.random.default_rng(n)
    for _ in range(40):
        a = rng.standard_normal((n, n))
        ref = np.linalg.eigvals(a)
        assert _matched(real_eigenvalues(a), ref) <= 1e-12 * max(1.0, np.abs(ref).max())


def test_complex_eigenvalues_come_in_exact_conjugate_pairs():
    rng = np.random.default_rng(3)
    for _ in range(50):
        ev = real_eigenvalues(rng.standard_normal((9, 9)))
        for z in ev[ev.imag != 0]:
            assert np.conj(z) in ev


def test_companion_matrix_gives_the_polynomials_roots():
    roots = np.array([-3.0, -0.5, 0.25, 2.0, 7.0, 1.0 + 2.0j, 1.0 - 2.0j])
    c = np.poly(roots).real
    comp = np.zeros((7, 7))
    comp[0] = -c[1:] / c[0]
    comp[1:, :-1] = np.eye(6)
    assert _matched(real_eigenvalues(comp), roots) <= 1e-12


def test_a_real_double_root_splits_by_at_most_the_square_root_of_rounding():
    c = np.poly([1.0, 1.0, -2.0]).real
    comp = np.array([-c[1:] / c[0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]])
    ev = real_eigenvalues(comp)
    assert np.sum(np.abs(ev - 1.0) <= 1e-7) == 2
    assert np.min(np.abs(ev + 2.0)) <= 1e-14


def test_badly_scaled_matrix_is_balanced():
    rng = np.random.default_rng(5)
    d = np.logspace(-6, 6, 8)
    a = (d[:, None] * rng.standard_normal((8, 8))) / d[None, :]
    ref = np.linalg.eigvals(a)
    assert _matched(real_eigenvalues(a), ref) <= 1e-10 * np.abs(ref).max()


def test_zero_triangular_and_diagonal_matrices():
    assert np.all(real_eigenvalues(np.zeros((4, 4))) == 0.0)
    upper = np.triu(np.arange(1.0, 26.0).reshape(5, 5))
    assert sorted(real_eigenvalues(upper).real) == pytest.approx([1.0, 7.0, 13.0, 19.0, 25.0])
    assert np.all(real_eigenvalues(np.diag([3.0, -1.0, 2.0])).imag == 0.0)


def test_input_is_left_unchanged_in_either_memory_order():
    rng = np.random.default_rng(7)
    a = rng.standard_normal((6, 6))
    for m in (a.copy(), np.asfortranarray(a)):
        before = m.copy()
        ev = real_eigenvalues(m)
        assert np.array_equal(m, before)
        assert _matched(ev, np.linalg.eigvals(a)) <= 1e-12 * np.abs(ev).max()


def test_non_finite_entries_give_nan_eigenvalues():
    a = np.eye(3)
    a[1, 2] = np.nan
    assert np.all(np.isnan(real_eigenvalues(a)))
    a[1, 2] = np.inf
    assert np.all(np.isnan(real_eigenvalues(a)))
