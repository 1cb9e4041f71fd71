"""
6R chains near a structured family, from 1e-12 to 1e-3 of their size: ``auto`` is complete.

Each chain is an exact spherical-wrist or UR-family arm whose axis points (by ``near`` times its
size) and directions (by ``near`` rad) are moved at random.  On poses from its own FK at random
configurations, ``auto`` must return the generating configuration and every branch the general
elimination finds on the same pose (below 1e-8 it solves the idealized copy and refines; from
:data:`ik_core.solvers.GENERAL_FROM` it runs the general elimination on the true chain).
"""

from ik_core import choose_solver, solve, solve_batch
from ik_core.model.chain import Chain
from ik_core.solvers import GENERAL_FROM
import numpy as np
import pytest

from .fuzz_strategies import build_three_parallel_chain, build_wrist_6r_chain
from .kinematics_data import contains_config

DEVIATIONS = (1e-12, 1e-9, 1e-6, 1e-4, 1e-3)
SEEDS = range(4)
POSES = 3


def _exact(family, seed):
    if family == 'spherical_wrist':
        return build_wrist_6r_chain(seed, 1.0, 'intersecting_23', 0.0, 'random')
    return build_three_parallel_chain(seed, 1.0, '56_intersecting', 0.0, 'ur_like')


def _moved(chain, near, rng):
    """Return ``chain`` with every axis point moved by ``near`` of its size, its axes ``near``."""
    points = chain.points + near * chain.scale * rng.normal(size=chain.points.shape)
    axes = chain.axes + near * rng.normal(size=chain.axes.shape)
    return Chain(axes / np.linalg.norm(axes, axis=1)[:, None], points, chain.home)


@pytest.mark.parametrize('near', DEVIATIONS)
@pytest.mark.parametrize('family', ['spherical_wrist', 'three_parallel'])
def test_auto_on_a_near_family_chain_has_every_branch_the_general_elimination_finds(family, near):
    for seed in SEEDS:
        rng = np.random.default_rng(seed + 100)
        chain = _moved(_exact(family, seed), near, rng)
        choice = choose_solver(chain)
        assert (choice.name == 'general') == (near >= GENERAL_FROM), choice.why
        for _ in range(POSES):
            q = rng.uniform(-np.pi, np.pi, 6)
            target = chain.fk(q)
            auto, general = solve(chain, target), solve(chain, target, solver='general')
            assert contains_config(auto.q, q), (seed, choice.why)
            for branch in general.q:
                assert contains_config(auto.q, branch), (seed, choice.why)
            assert np.all(auto.residual <= 1e-9), auto.residual


def test_a_singular_target_of_a_near_family_chain_names_its_self_motion():
    """
    The wrist singular (axes 4 and 6 aligned at q5 = 0) on a chain 1e-6 from its family.

    The general elimination gives points of the self-motion as double roots; auto answers with
    the refined branch that names it (joint 4 free) and the two regular branches, nothing twice.
    """
    chain = build_wrist_6r_chain(0, 1.0, 'intersecting_12', 1e-6, 'aligned')
    assert choose_solver(chain).name == 'general'
    target = chain.fk(np.zeros(6))
    sol = solve(chain, target)
    batch = solve_batch(chain, target[None])
    assert sol.count == batch.count[0] == 3
    assert any('joint4_free' in f and 'wrist_singular' in f for f in sol.flags)
    assert contains_config(sol.q, np.zeros(6))
    assert not any('double_root' in f for f in sol.flags)
    assert np.all(sol.residual <= 1e-9)
