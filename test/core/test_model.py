"""Layer 2: the POE chain, both D–H conventions, standard D–H extraction, structure queries."""

from ik_core import Chain
from ik_core.geometry import homogeneous, rodrigues, translation
from ik_core.model import dh_modified_transform, dh_standard_transform, standard_dh_from_chain
import numpy as np
import pytest

from .kinematics_data import custom_3r_dh, puma560_modified, puma560_standard, SEED_Q_DEG

RNG = np.random.default_rng(7)


def dh_product_fk(rows, q, convention):
    """Direct D–H product (not through the POE chain), the reference for Chain.from_dh."""
    T = np.eye(4)
    for (a, alpha, d), qi in zip(rows, q):
        if convention == 'standard':
            T = T @ dh_standard_transform(qi, d, a, alpha)
        else:
            T = T @ dh_modified_transform(alpha, a, qi, d)
    return T


def test_seed_000_forward_kinematics_of_the_reference_configuration():
    p = custom_3r_dh(1.0).fk_position(np.radians(SEED_Q_DEG))
    assert np.allclose(p, [1.70177583, 0.01639405, 1.82938706], atol=5e-9)
    p0 = custom_3r_dh(0.0).fk_position(np.radians(SEED_Q_DEG))
    assert np.allclose(p0, [0.882624, 0.589970, 1.829387], atol=5e-7)


def test_dh_matrices_match_seed_002_closed_form():
    th, d, a, al = 0.4, 0.3, 0.7, -1.1
    ct, st, ca, sa = np.cos(th), np.sin(th), np.cos(al), np.sin(al)
    craig = np.array(
        [
            [ct, -st, 0, a],
            [ca * st, ca * ct, -sa, -d * sa],
            [sa * st, sa * ct, ca, d * ca],
            [0, 0, 0, 1],
        ]
    )
    assert np.allclose(dh_modified_transform(al, a, th, d), craig)
    std = np.array(
        [
            [ct, -st * ca, st * sa, a * ct],
            [st, ct * ca, -ct * sa, a * st],
            [0, sa, ca, d],
            [0, 0, 0, 1],
        ]
    )
    assert np.allclose(dh_standard_transform(th, d, a, al), std)


@pytest.mark.parametrize('convention', ['standard', 'modified'])
def test_from_dh_equals_direct_dh_product(convention):
    for _ in range(50):
        n = int(RNG.integers(1, 7))
        rows = list(zip(RNG.normal(size=n), RNG.uniform(-np.pi, np.pi, n), RNG.normal(size=n)))
        a, alpha, d = map(list, zip(*rows))
        chain = Chain.from_dh(a=a, alpha=alpha, d=d, convention=convention)
        q = RNG.uniform(-np.pi, np.pi, n)
        assert np.allclose(chain.fk(q), dh_product_fk(rows, q, convention), atol=1e-12)


def test_custom_3r_written_in_both_conventions_gives_the_same_fk():
    std = custom_3r_dh(1.0)
    mod = Chain.from_dh(
        a=[0, 1.0, 2.0],
        alpha=np.radians([0, -90, 90]),
        d=[1.0, 1.25, 0.75],
        convention='modified',
        tool=translation(1.5, 0, 0),
    )
    q = RNG.uniform(-np.pi, np.pi, (200, 3))
    assert np.allclose(std.fk(q), mod.fk(q), atol=1e-12)


def test_puma560_written_in_both_conventions_gives_the_same_fk():
    mod, std = puma560_modified(), puma560_standard()
    q = RNG.uniform(-np.pi, np.pi, (200, 6))
    assert np.allclose(mod.fk(q), std.fk(q), atol=1e-12)


def test_batched_fk_equals_single_fk():
    chain = puma560_modified()
    q = RNG.uniform(-np.pi, np.pi, (20, 6))
    batch = chain.fk(q)
    assert batch.shape == (20, 4, 4)
    for qi, Ti in zip(q, batch):
        assert np.allclose(chain.fk(qi), Ti, atol=1e-14)


def test_fk_rejects_bad_joint_vectors():
    chain = custom_3r_dh(1.0)
    with pytest.raises(ValueError, match='shape'):
        chain.fk([0.0, 1.0])
    with pytest.raises(ValueError, match='NaN'):
        chain.fk([0.0, np.nan, 1.0])


def test_chain_rejects_zero_axis_and_nan():
    with pytest.raises(ValueError, match='zero axis'):
        Chain([[0, 0, 0]], [[0, 0, 0]], np.eye(4))
    with pytest.raises(ValueError, match='NaN'):
        Chain([[0, 0, 1]], [[0, np.nan, 0]], np.eye(4))


@pytest.mark.parametrize(
    'home',
    [
        np.diag([1.0, 1.0, 1.0, 2.0]),
        np.diag([1.0, 1.0, -1.0, 1.0]),
        np.diag([1.0, 1.001, 1.0, 1.0]),
    ],
    ids=['last_row', 'left_handed', 'scaled'],
)
def test_chain_rejects_a_home_pose_that_is_not_rigid(home):
    """FK takes the home rotation's third column as the cross product of the first two."""
    with pytest.raises(ValueError, match='rigid transform'):
        Chain([[0, 0, 1]], [[0, 0, 0]], home)


def random_poe_chain(n, kind):
    """Random POE chains with deliberately special axis pairs."""
    axes, points = [], []
    for i in range(n):
        h = RNG.normal(size=3)
        p = RNG.normal(size=3)
        if i > 0 and kind == 'parallel':
            h = axes[-1] * (1 if RNG.random() < 0.5 else -1)
        if i > 0 and kind == 'intersecting':
            p = points[-1]
        axes.append(h / np.linalg.norm(h))
        points.append(p)
    home = homogeneous(rodrigues(axes[0], RNG.uniform(-3, 3)), RNG.normal(size=3))
    return Chain(axes, points, home)


@pytest.mark.parametrize('kind', ['generic', 'parallel', 'intersecting'])
def test_standard_dh_extraction_reproduces_fk(kind):
    for _ in range(100):
        n = int(RNG.integers(1, 7))
        chain = random_poe_chain(n, kind)
        dh = standard_dh_from_chain(chain)
        for q in RNG.uniform(-np.pi, np.pi, (5, n)):
            assert np.allclose(dh.fk(q), chain.fk(q), atol=1e-11)
        # the last D-H frame's origin is the tool point (what 3R position IK solves for)
        assert np.allclose(dh.tool[:3, 3], 0.0, atol=1e-12)


def test_standard_dh_extraction_recovers_the_seed_table():
    dh = standard_dh_from_chain(custom_3r_dh(1.0))
    assert np.allclose(dh.a, [1.0, 2.0, 1.5])
    assert np.allclose(np.degrees(dh.alpha), [-90, 90, 0])
    assert np.allclose(dh.d, [1.0, 1.25, 0.75])
    assert np.allclose(dh.theta_offset, 0.0)
    assert np.allclose(dh.base, np.eye(4))


def test_structure_of_custom_3r_and_its_a1_zero_limit():
    s1 = custom_3r_dh(1.0).structure()
    assert s1[(0, 1)].kind == 'skew' and np.isclose(s1[(0, 1)].distance, 1.0)
    assert s1[(0, 2)].kind == 'parallel' and np.isclose(s1[(0, 2)].distance, np.hypot(3.0, 1.25))
    s0 = custom_3r_dh(0.0).structure()
    assert s0[(0, 1)].kind == 'intersecting'
    assert np.allclose(s0[(0, 1)].point_i, [0, 0, 1.0]) and np.allclose(
        s0[(0, 1)].point_j, [0, 0, 1.0]
    )


def test_structure_of_puma560():
    s = puma560_modified().structure()
    assert s[(1, 2)].kind == 'parallel' and np.isclose(s[(1, 2)].distance, 0.4318)
    assert s[(0, 1)].kind == 'intersecting'
    # spherical wrist: adjacent wrist axes meet at one point
    assert s[(3, 4)].kind == 'intersecting' and s[(4, 5)].kind == 'intersecting'
    wrist = s[(3, 4)].point_i
    assert np.allclose(s[(4, 5)].point_i, wrist)
    # axes 4 and 6 (not adjacent) coincide at q5 = 0, the home configuration
    assert s[(3, 5)].kind == 'coincident'


def test_coincident_axes_are_reported():
    chain = Chain([[0, 0, 1], [0, 0, -1]], [[0, 0, 0], [0, 0, 3]], translation(1, 0, 0))
    r = chain.axis_relation(0, 1)
    assert r.kind == 'coincident' and r.distance < 1e-12
