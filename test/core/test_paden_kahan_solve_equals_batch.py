"""paden_kahan's family kernels give the same branches through solve and solve_batch."""

from ik_core import load_urdf, solve, solve_batch
import numpy as np
import pytest

from .kinematics_data import random_3r_chain, random_spherical_wrist_6r, URDF_DIR

RNG = np.random.default_rng(99)


def check_same(chain, target, respect_limits=True):
    """Both paths agree on the target; True when it is of the generic case (branches, no flags)."""
    target = np.asarray(target, dtype=float)
    one = solve(chain, target, solver='paden_kahan', respect_limits=respect_limits)
    general = solve_batch(
        chain, target[None], solver='paden_kahan', respect_limits=respect_limits
    )[0]
    assert one.count == general.count, (one.q, general.q)
    assert np.allclose(one.q, general.q, atol=1e-9)
    assert one.flags == general.flags and one.reason == general.reason
    if one.count == 0 or any(one.flags):
        return False  # free joints, double roots, singular wrists: the family tests' business
    assert np.all(one.residual <= 1e-9) and one.reason == ''
    return True


@pytest.mark.parametrize('family', ['3r_intersecting_12', '3r_intersecting_23', '3r_parallel_23'])
def test_solve_equals_solve_batch_3r(family):
    used = 0
    for _ in range(300):
        chain, _ = random_3r_chain(RNG, family, scale=1.0)
        p = chain.fk_position(RNG.uniform(-np.pi, np.pi, 3))
        used += check_same(chain, p, respect_limits=False)
    assert used > 250


@pytest.mark.parametrize(
    'family', ['3r_intersecting_12', '3r_intersecting_23', '3r_parallel_23', '3r_generic']
)
def test_solve_equals_solve_batch_6r(family):
    used = 0
    for _ in range(200):
        chain, _ = random_spherical_wrist_6r(RNG, family, scale=1.0)
        used += check_same(chain, chain.fk(RNG.uniform(-np.pi, np.pi, 6)), respect_limits=False)
    assert used > 170


@pytest.mark.parametrize('robot', ['puma560', 'dq_6r', 'custom_3R_new_0'])
def test_solve_equals_solve_batch_on_the_shipped_robots(robot):
    chain = load_urdf(URDF_DIR / f'{robot}.urdf')
    used = 0
    for q in RNG.uniform(-np.pi, np.pi, (200, chain.n)):
        T = chain.fk(q)
        used += check_same(chain, T if chain.n == 6 else T[:3, 3])
    assert used > 180


def test_singular_wrist_has_its_flags_through_both_paths():
    chain = load_urdf(URDF_DIR / 'puma560.urdf')
    T = chain.fk(np.array([0.3, -0.5, 0.9, 0.7, 0.0, -0.4]))
    assert not check_same(chain, T)
    assert any('wrist_singular' in f for f in solve(chain, T).flags)


@pytest.mark.parametrize('variant', ['56_intersecting', '56_skew'])
def test_solve_equals_solve_batch_three_parallel(variant):
    from .test_three_parallel import random_three_parallel, random_ur_like_dh

    used = 0
    rng = np.random.default_rng(17)
    for i in range(150):
        if variant == '56_intersecting':  # UR-shaped D–H chains and any members of the family
            chain = random_ur_like_dh(rng) if i % 2 else random_three_parallel(rng, variant)[0]
        else:
            chain = random_three_parallel(rng, variant)[0]
        used += check_same(chain, chain.fk(rng.uniform(-np.pi, np.pi, 6)), respect_limits=False)
    assert used > 130


def test_solve_equals_solve_batch_on_ur5e_with_every_turn():
    chain = load_urdf(URDF_DIR / 'ur5e.urdf')
    used = 0
    for q in RNG.uniform(-np.pi, np.pi, (40, 6)):
        used += check_same(chain, chain.fk(q))  # ±2π limits: 64 copies of each branch
    assert used > 35
