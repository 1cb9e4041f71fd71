"""
Short arms no family takes, solved with virtual joints appended (ik_core.model.augmented).

Random 4- and 5-joint arms (random axes and points): at zero virtual angles the augmented
arm's FK is the short arm's; ``auto`` returns, for the short arm's own FK targets, the generating
configuration and branches that reproduce the target, the same from ``solve_batch``, and no branch
that random-start Gauss–Newton on the short arm finds and it does not.
"""

from ik_core import Chain, choose_solver, solve, solve_batch
from ik_core.geometry import homogeneous, rodrigues
from ik_core.model.augmented import augmented_chain
from ik_core.refine import refine_branches
import numpy as np
import pytest

from .kinematics_data import contains_config

RNG = np.random.default_rng(29)
STARTS = 150  # random Gauss–Newton starts per target, the completeness probe


def _unit(v):
    return v / np.linalg.norm(v)


def random_arm(rng, n):
    """Return an n-joint arm with random axes through random points, its tool off the last axis."""
    axes = [_unit(rng.normal(size=3)) for _ in range(n)]
    points = rng.normal(size=(n, 3))
    home = homogeneous(rodrigues(_unit(rng.normal(size=3)), rng.uniform(-np.pi, np.pi)),
                       rng.normal(size=3))
    return Chain(axes, points, home)


def _target(chain, q):
    return chain.fk(q)


@pytest.mark.parametrize('n', [4, 5])
def test_the_augmented_arm_at_zero_virtual_angles_is_the_short_arm(n):
    chain = random_arm(RNG, n)
    longer = augmented_chain(chain, 6)
    for q in RNG.uniform(-np.pi, np.pi, (5, n)):
        full = np.concatenate([q, np.zeros(longer.n - n)])
        assert np.allclose(longer.fk(full), chain.fk(q), atol=1e-14)


@pytest.mark.parametrize('n', [4, 5])
def test_a_random_short_arm_gets_every_branch_of_its_own_fk_targets(n):
    for _ in range(3):
        chain = random_arm(RNG, n)
        choice = choose_solver(chain)
        assert choice.augmented == 6 - n, choice.why
        qs = RNG.uniform(-np.pi, np.pi, (3, n))
        targets = np.array([_target(chain, q) for q in qs])
        batch = solve_batch(chain, targets, respect_limits=False)
        for k, (q, target) in enumerate(zip(qs, targets)):
            sol = solve(chain, target, respect_limits=False)
            assert contains_config(sol.q, q), choice.why
            assert np.all(sol.residual <= 1e-10), sol.residual
            assert np.allclose(np.sort(batch[k].q, axis=0), np.sort(sol.q, axis=0), atol=1e-12)
            starts = RNG.uniform(-np.pi, np.pi, (1, STARTS, n))
            found = refine_branches(chain, starts, target[None], iterations=60)[0]
            for x in found[np.all(np.isfinite(found), axis=1)]:
                if np.abs(_target(chain, x) - target).max() < 1e-10:
                    assert contains_config(sol.q, x, 1e-6), (x, sol.q)


def test_a_pose_a_short_arm_cannot_take_has_no_branch_and_says_so():
    chain = random_arm(RNG, 4)
    q = RNG.uniform(-np.pi, np.pi, 4)
    turned = chain.fk(q) @ homogeneous(rodrigues(np.array([1.0, 0.0, 0.0]), 0.2), np.zeros(3))
    sol = solve(chain, turned, respect_limits=False)
    assert sol.count == 0 and sol.reason.startswith('unreachable')


def test_a_short_arm_on_its_virtual_joints_keeps_its_own_limits():
    arm = random_arm(RNG, 4)
    q = RNG.uniform(-1.0, 1.0, 4)
    limits = np.column_stack([q - 0.05, q + 0.05])
    chain = Chain(arm.axes, arm.points, arm.home, limits=limits)
    sol = solve(chain, chain.fk(q))
    assert contains_config(sol.q, q)
    assert np.all(sol.q >= limits[:, 0] - 1e-12) and np.all(sol.q <= limits[:, 1] + 1e-12)
