"""
solve_batch equals solve target by target, on 10⁴ random targets per robot.

``solve`` of one target runs the compiled pipeline (the family kernel, then
``finalize_one``); ``solve_batch`` the same kernels over the batch (then
``finalize_batch``): this is also the test that the two agree, reasons included.
"""

from ik_core import load_urdf, solve, solve_batch
import numpy as np
import pytest

from .kinematics_data import URDF_DIR


@pytest.mark.parametrize(
    'robot, count, respect_limits',
    [
        ('custom_3R_new', 10_000, True),
        ('custom_3R_new_0', 10_000, True),
        ('puma560', 10_000, True),
        ('dq_6r', 10_000, True),
        ('ur5e', 10_000, False),
        ('ur5e', 300, True),  # ±2π limits: 512 branches per pose (every 2π copy), so fewer poses
    ],
)
def test_batch_equals_single_on_1e4_targets(robot, count, respect_limits):
    chain = load_urdf(URDF_DIR / f'{robot}.urdf')
    rng = np.random.default_rng(2026)
    q = rng.uniform(-np.pi, np.pi, (count, chain.n))
    T = chain.fk(q)
    targets = T if chain.n == 6 else T[:, :3, 3]
    targets = targets.copy()
    if chain.n == 6:
        targets[::997, :3, 3] *= 40.0  # a few unreachable ones
    else:
        targets[::997] *= 40.0
    bat = solve_batch(chain, targets, respect_limits=respect_limits)
    for i in range(len(targets)):
        one = solve(chain, targets[i], respect_limits=respect_limits)
        k = int(bat.count[i])
        assert one.count == k, i
        assert np.allclose(one.q, bat.q[i, :k], atol=1e-9), i
        assert one.flags == bat[i].flags, i
        assert one.reason == bat.reasons[i], i


def test_a_batch_of_three_targets_is_not_mistaken_for_one_vector():
    """
    Regression: the subproblems took a (3,) array of per-target distances for one 3-vector.

    Three targets make such an array; each must be solved as its own target.
    """
    chain = load_urdf(URDF_DIR / 'custom_3R_new_0.urdf')
    q = np.random.default_rng(3).uniform(-3, 3, (3, 3))
    bat = solve_batch(chain, chain.fk_position(q))
    for i in range(3):
        one = solve(chain, chain.fk_position(q[i]))
        assert bat.count[i] == one.count and np.allclose(bat.q[i, : one.count], one.q)
