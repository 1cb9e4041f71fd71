"""
The stick-figure geometry that the branch pictures and the RViz markers draw.

It is :mod:`ik_core.model.skeleton`.
"""

from ik_core import load_urdf
from ik_core.geometry import rotate_about_axis
from ik_core.model import skeleton
import numpy as np
import pytest

from .kinematics_data import SEED_Q_DEG, URDF_DIR

ROBOTS = ['custom_3R_new', 'custom_3R_new_0', 'puma560', 'dq_6r']
RNG = np.random.default_rng(11)


@pytest.mark.parametrize('robot', ROBOTS)
def test_zero_configuration_is_the_chain_data_and_the_tool_is_fk(robot):
    chain = load_urdf(URDF_DIR / f'{robot}.urdf')
    sk = chain.skeleton(np.zeros(chain.n))
    assert np.allclose(sk.joints, chain.points) and np.allclose(sk.axes, chain.axes)
    assert np.allclose(sk.tool, chain.home[:3, 3])
    assert sk.polyline.shape == (chain.n + 2, 3) and np.all(sk.polyline[0] == 0.0)
    q = RNG.uniform(-np.pi, np.pi, (20, chain.n))
    batch = skeleton(chain, q)
    assert batch.joints.shape == (20, chain.n, 3) and batch.polyline.shape == (20, chain.n + 2, 3)
    assert np.allclose(batch.tool, chain.fk_position(q), atol=1e-12)
    assert np.allclose(np.linalg.norm(batch.axes, axis=-1), 1.0)
    one = chain.skeleton(q[3])
    assert np.allclose(one.joints, batch.joints[3]) and np.allclose(one.axes, batch.axes[3])


@pytest.mark.parametrize('robot', ROBOTS)
def test_turning_joint_i_rotates_the_tool_about_the_drawn_axis_i(robot):
    """
    The drawn axis is where joint i really turns.

    FK(q + δ e_i) is the tool point rotated by δ about it.
    """
    chain = load_urdf(URDF_DIR / f'{robot}.urdf')
    for q in RNG.uniform(-np.pi, np.pi, (10, chain.n)):
        sk = chain.skeleton(q)
        for i in range(chain.n):
            dq = np.zeros(chain.n)
            dq[i] = 0.7
            moved = chain.fk_position(q + dq)
            expected = sk.joints[i] + rotate_about_axis(sk.axes[i], 0.7, sk.tool - sk.joints[i])
            assert np.allclose(moved, expected, atol=1e-12)
            # joint i's own angle and the ones after it do not move joints 1..i
            later = q.copy()
            later[i:] += 0.9
            assert np.allclose(
                chain.skeleton(later).joints[: i + 1], sk.joints[: i + 1], atol=1e-12
            )


def test_seed_configuration_reaches_the_seed_target():
    chain = load_urdf(URDF_DIR / 'custom_3R_new.urdf')
    sk = chain.skeleton(np.radians(SEED_Q_DEG))
    assert np.allclose(sk.tool, [1.7018, 0.0164, 1.8294], atol=5e-5)
    assert np.allclose(sk.joints[0], [0.0, 0.0, 0.5])  # joint 1 never moves
