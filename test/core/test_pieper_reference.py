"""The 3R lecture's numbers for custom_3R_new (a1 = 1), exactly (docs/reference_cases.md)."""

from ik_core import load_urdf, solve
from ik_core.numerics import quartic_real_roots
from ik_core.solvers.pieper import (
    back_substitute,
    closure_conic,
    closure_quartic,
    conic_coefficients,
    pieper_model,
    scaled_quartic,
    target_invariants,
)
import numpy as np
import pytest

from .kinematics_data import SEED_Q_DEG, URDF_DIR

SEED_BRANCHES_DEG = [
    (-35, -10, -170),
    (-14.656, -6.606, -147.608),
    (178.402, -147.533, -61.150),
    (-69.098, -61.976, 166.678),
]


@pytest.fixture(scope='module')
def chain():
    return load_urdf(URDF_DIR / 'custom_3R_new.urdf')


@pytest.fixture(scope='module')
def target(chain):
    return chain.fk_position(np.radians(SEED_Q_DEG))


@pytest.fixture(scope='module')
def model(chain):
    return pieper_model(chain)[0]


def test_target_is_the_seed_point(target):
    assert np.allclose(target, [1.70177583, 0.01639405, 1.82938706], atol=5e-9)


def test_invariants(model, target):
    x, y, z, R = target_invariants(model, target[None])
    assert R[0] == pytest.approx(3.584193, abs=1e-6)
    assert z[0] == pytest.approx(0.829387, abs=1e-6)
    assert (x[0] ** 2 + y[0] ** 2) == pytest.approx(2.896310, abs=1e-6)
    terms = back_substitute(model, x, y, z, R, np.radians([[-170.0]]))
    assert terms.z_m[0, 0] == pytest.approx(-0.829387, abs=1e-6)


def test_conic_coefficients(model, target):
    _, _, z, R = target_invariants(model, target[None])
    coeffs = conic_coefficients(closure_conic(model, R, z))[0]
    assert coeffs == pytest.approx(
        [6.75, 11.25, 3.515625, 11.372422, 10.857764, 4.508745], abs=1e-6
    )


def test_scaled_quartic_and_its_roots(model, target):
    _, _, z, R = target_invariants(model, target[None])
    b = scaled_quartic(closure_quartic(closure_conic(model, R, z)))[0]
    assert b == pytest.approx([0.113677, 0.784472, -9.579991, -44.215528, -22.631168], abs=1e-6)
    roots, degree = quartic_real_roots(b)
    assert degree[0] == 4
    assert roots[0] == pytest.approx([-11.430052, -3.442869, -0.590812, 8.562827], abs=1e-6)
    assert np.degrees(2 * np.arctan(roots[0])) == pytest.approx(
        [-170.000, -147.608, -61.150, 166.678], abs=1e-3
    )


def test_back_substitution_of_the_first_branch(model, target):
    x, y, z, R = target_invariants(model, target[None])
    t = back_substitute(model, x, y, z, R, np.radians([[-170.0]]))
    assert t.F1[0, 0] == pytest.approx(0.522788, abs=1e-6)
    assert t.F2[0, 0] == pytest.approx(0.75, abs=1e-12)
    assert t.F3[0, 0] == pytest.approx(2.814973, abs=1e-6)
    assert t.E[0, 0] == pytest.approx(0.384610, abs=1e-6)
    deg = lambda v: np.degrees(v[0, 0])  # noqa: E731
    assert deg(t.angle_target2) == pytest.approx(-65.122, abs=1e-3)
    assert deg(t.angle_coeff2) == pytest.approx(-55.122, abs=1e-3)
    assert deg(t.theta2) == pytest.approx(-10.0, abs=1e-9)
    assert deg(t.angle_target1) == pytest.approx(0.552, abs=1e-3)
    assert deg(t.angle_coeff1) == pytest.approx(35.552, abs=1e-3)
    assert deg(t.theta1) == pytest.approx(-35.0, abs=1e-9)


def test_four_branches(chain, target):
    sol = solve(chain, target, solver='pieper')
    assert sol.count == 4 and sol.reason == ''
    assert np.all(sol.residual < 1e-12)
    got = sorted(map(tuple, np.round(np.degrees(sol.q), 3)))
    for want in SEED_BRANCHES_DEG:
        assert any(np.allclose(g, want, atol=1e-3) for g in got), (want, got)
    assert all(f == frozenset() for f in sol.flags)


def test_auto_picks_pieper_for_custom_3r(chain, target):
    assert solve(chain, target).solver == 'pieper'
