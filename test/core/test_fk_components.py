"""FK on component arrays (ik_core.model.fk_components) equals the stacked 4×4 product."""

import numpy as np
import pytest

from ik_core import load_urdf
from ik_core.branches import rotation_angle, target_residuals
from ik_core.model.chain import COMPONENT_FK_MIN_BATCH

from .kinematics_data import URDF_DIR, puma560_modified, random_spherical_wrist_6r, random_standard_3r


def _reference_fk(chain, q):
    """The stacked-product FK that Chain.fk uses below COMPONENT_FK_MIN_BATCH."""
    E = chain.joint_exponentials(q)
    T = E[:, 0]
    for i in range(1, chain.n):
        T = T @ E[:, i]
    return T @ chain.home


def _chains():
    rng = np.random.default_rng(5)
    yield load_urdf(URDF_DIR / "custom_3R_new.urdf")
    yield load_urdf(URDF_DIR / "dq_6r.urdf")
    yield puma560_modified()
    for _ in range(20):
        yield random_standard_3r(rng)[0]
    for fam in ("3r_intersecting_12", "3r_intersecting_23", "3r_parallel_23", "3r_generic"):
        yield random_spherical_wrist_6r(rng, fam)[0]


@pytest.mark.parametrize("chain", list(_chains()))
def test_component_fk_equals_stacked_products(chain):
    rng = np.random.default_rng(1)
    q = rng.uniform(-7, 7, (500, chain.n))
    T_ref = _reference_fk(chain, q)
    T = chain.fk(q)  # 500 ≥ COMPONENT_FK_MIN_BATCH: the component path
    assert q.shape[0] >= COMPONENT_FK_MIN_BATCH
    scale = max(chain.scale, 1.0)
    assert np.abs(T[:, :3, 3] - T_ref[:, :3, 3]).max() <= 1e-13 * scale
    assert np.abs(T[:, :3, :3] - T_ref[:, :3, :3]).max() <= 1e-14
    assert np.array_equal(T[:, 3], np.tile([0.0, 0.0, 0.0, 1.0], (500, 1)))
    pts = np.stack(chain.component_fk.points(q), axis=1)
    assert np.abs(pts - T_ref[:, :3, 3]).max() <= 1e-13 * scale


def test_component_residuals_match_the_small_batch_path():
    chain = puma560_modified()
    rng = np.random.default_rng(2)
    q = rng.uniform(-np.pi, np.pi, (200, 6))
    poses = _reference_fk(chain, rng.uniform(-np.pi, np.pi, (200, 6)))
    big = target_residuals(chain, q[:, None, :], poses)[:, 0]  # 200 candidates: component path
    T = _reference_fk(chain, q)
    dp = np.linalg.norm(T[:, :3, 3] - poses[:, :3, 3], axis=1)
    ang = rotation_angle(np.einsum("nji,njk->nik", poses[:, :3, :3], T[:, :3, :3]))
    assert np.allclose(big, np.maximum(dp, ang), rtol=1e-9, atol=1e-14)
    # tiny rotation errors keep their precision (the Frobenius form, not the arccos of the trace)
    eps = 1e-10
    Rz = np.array([[np.cos(eps), -np.sin(eps), 0, 0], [np.sin(eps), np.cos(eps), 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]])
    q0 = np.zeros((64, 6))
    tilted = np.repeat((chain.fk(np.zeros(6)) @ Rz)[None], 64, axis=0)
    r = target_residuals(chain, q0[:, None, :], tilted)[:, 0]
    assert np.allclose(r, eps, rtol=1e-5)


@pytest.mark.parametrize("chain", list(_chains())[:8])
def test_rotation_prefix_is_the_product_of_the_first_joint_rotations(chain):
    rng = np.random.default_rng(8)
    q = rng.uniform(-4, 4, (50, chain.n))
    E = chain.joint_exponentials(q)
    for k in range(1, chain.n + 1):
        R = np.broadcast_to(np.eye(3), (50, 3, 3))
        for i in range(k):
            R = R @ E[:, i, :3, :3]
        assert np.abs(chain.component_fk.rotation_prefix(q, k) - R).max() < 1e-14
