"""
The compiled POE FK equals the stacked 4×4 product.

Chain.fk, fk_position, the FK check's residual.
"""

from ik_core import load_urdf
from ik_core.branches import fk_residual, rotation_angle
import numpy as np
import pytest

from .kinematics_data import (
    puma560_modified,
    random_spherical_wrist_6r,
    random_standard_3r,
    URDF_DIR,
)


def _reference_fk(chain, q):
    """exp(ξ1 q1) … exp(ξn qn) home by stacked 4×4 products of the joint exponentials."""
    E = chain.joint_exponentials(q)
    T = E[:, 0]
    for i in range(1, chain.n):
        T = T @ E[:, i]
    return T @ chain.home


def _chains():
    rng = np.random.default_rng(5)
    yield load_urdf(URDF_DIR / 'custom_3R_new.urdf')
    yield load_urdf(URDF_DIR / 'dq_6r.urdf')
    yield puma560_modified()
    for _ in range(20):
        yield random_standard_3r(rng)[0]
    for fam in ('3r_intersecting_12', '3r_intersecting_23', '3r_parallel_23', '3r_generic'):
        yield random_spherical_wrist_6r(rng, fam)[0]


@pytest.mark.parametrize('chain', list(_chains()))
def test_compiled_fk_equals_stacked_products(chain):
    rng = np.random.default_rng(1)
    q = rng.uniform(-7, 7, (500, chain.n))
    T_ref = _reference_fk(chain, q)
    T = chain.fk(q)
    scale = max(chain.scale, 1.0)
    assert np.abs(T[:, :3, 3] - T_ref[:, :3, 3]).max() <= 1e-13 * scale
    assert np.abs(T[:, :3, :3] - T_ref[:, :3, :3]).max() <= 1e-14
    assert np.array_equal(T[:, 3], np.tile([0.0, 0.0, 0.0, 1.0], (500, 1)))
    assert np.abs(chain.fk_position(q) - T_ref[:, :3, 3]).max() <= 1e-13 * scale
    assert np.array_equal(chain.fk(q[7]), T[7]) and np.array_equal(
        chain.fk_position(q[7]), chain.fk_position(q)[7]
    )


def test_fk_residual_is_the_larger_of_position_and_rotation_error():
    chain = puma560_modified()
    a = chain.arrays
    rng = np.random.default_rng(2)
    q = rng.uniform(-np.pi, np.pi, (200, 6))
    poses = _reference_fk(chain, rng.uniform(-np.pi, np.pi, (200, 6)))
    T = _reference_fk(chain, q)
    dp = np.linalg.norm(T[:, :3, 3] - poses[:, :3, 3], axis=1)
    ang = rotation_angle(np.einsum('nji,njk->nik', poses[:, :3, :3], T[:, :3, :3]))
    res = [fk_residual(a.axes, a.points, a.home, q[i], poses[i], True) for i in range(200)]
    assert np.allclose(res, np.maximum(dp, ang), rtol=1e-9, atol=1e-14)
    # tiny rotation errors keep their precision (atan2 of the skew part, not the arccos of the
    # trace)
    eps = 1e-10
    Rz = np.array(
        [
            [np.cos(eps), -np.sin(eps), 0, 0],
            [np.sin(eps), np.cos(eps), 0, 0],
            [0, 0, 1, 0],
            [0, 0, 0, 1],
        ]
    )
    tilted = chain.fk(np.zeros(6)) @ Rz
    assert fk_residual(a.axes, a.points, a.home, np.zeros(6), tilted, True) == pytest.approx(
        eps, rel=1e-5
    )
