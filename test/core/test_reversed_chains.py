"""
Chains solved from tool to base.

Every family reversed, the branches in the chain's own joint order.
"""

from ik_core import Chain, choose_solver, solve, solve_batch, SOLVERS, UnsupportedChain
from ik_core.model.reversal import inverse_poses, reversed_chain
import numpy as np
import pytest

from .kinematics_data import contains_config, puma560_modified, random_spherical_wrist_6r
from .test_three_parallel import random_three_parallel

RNG = np.random.default_rng(1616)
# the structured solvers (a general 6R solver would take these chains as they are, not reversed)
STRUCTURED = ('pieper', 'paden_kahan', 'dual_quaternion')


def described_backwards(chain, limits=None):
    """
    ``chain`` described from its tool to its base.

    As a plain chain (nothing says it is reversed).
    """
    r = reversed_chain(chain)
    return Chain(
        r.axes, r.points, r.home, joint_names=[f'j{i + 1}' for i in range(6)], limits=limits
    )


def check_round_trip(chain, q, solver='auto', respect_limits=False, tol=1e-9):
    """
    Return the generating configuration is among the branches, each FK-checked.

    Solve == solve_batch.
    """
    T = chain.fk(q)
    one = solve(chain, T, solver=solver, respect_limits=respect_limits)
    bat = solve_batch(chain, T[None], solver=solver, respect_limits=respect_limits)[0]
    assert one.count >= 1, one.reason
    assert contains_config(one.q, q, 1e-6), (one.q, q)
    for b in one.q:
        assert np.abs(chain.fk(b) - T).max() < tol * max(chain.scale, 1.0)
    assert one.count == bat.count and np.allclose(one.q, bat.q, atol=1e-12)
    assert one.flags == bat.flags and np.allclose(one.residual, bat.residual)
    return one


def test_the_reversed_chain_is_the_inverse_motion():
    chain = puma560_modified()
    rev = reversed_chain(chain)
    q = RNG.uniform(-np.pi, np.pi, (20, 6))
    assert np.allclose(rev.fk(q[:, ::-1]), inverse_poses(chain.fk(q)), atol=1e-14)
    assert rev.joint_names == chain.joint_names[::-1] and rev is reversed_chain(chain)
    assert np.allclose(reversed_chain(rev).fk(q), chain.fk(q), atol=1e-14)


@pytest.mark.parametrize(
    'family', ['3r_intersecting_12', '3r_intersecting_23', '3r_parallel_23', '3r_generic']
)
def test_every_spherical_wrist_family_reversed(family):
    for _ in range(15):
        fwd, _ = random_spherical_wrist_6r(RNG, family, scale=1.0)
        chain = described_backwards(fwd)
        choice = choose_solver(chain)
        assert choice.reversed and 'reversed (from tool to base' in choice.why
        for q in RNG.uniform(-np.pi, np.pi, (4, 6)):
            check_round_trip(chain, q)


@pytest.mark.parametrize('variant', ['56_intersecting', '56_skew'])
def test_three_parallel_families_reversed(variant):
    for _ in range(10):
        fwd, _ = random_three_parallel(RNG, variant, scale=1.0)
        chain = described_backwards(fwd)
        assert choose_solver(chain).reversed
        for q in RNG.uniform(-np.pi, np.pi, (4, 6)):
            check_round_trip(chain, q, tol=1e-8)


def test_every_solver_that_supports_the_forward_chain_solves_it_reversed():
    used = set()
    for family in ('3r_intersecting_12', '3r_intersecting_23', '3r_generic'):
        for _ in range(5):
            fwd, _ = random_spherical_wrist_6r(RNG, family, scale=1.0)
            chain = described_backwards(fwd)
            for name in STRUCTURED:
                if SOLVERS[name].support(fwd) is not None:
                    with pytest.raises(UnsupportedChain):
                        choose_solver(chain, name)
                    continue
                assert choose_solver(chain, name).reversed
                used.add(name)
                check_round_trip(chain, RNG.uniform(-np.pi, np.pi, 6), solver=name, tol=1e-8)
    assert used == {'pieper', 'paden_kahan', 'dual_quaternion'}


def test_a_puma_described_from_tool_to_base_is_solved_reversed():
    chain = described_backwards(puma560_modified())
    choice = choose_solver(chain)
    assert choice.name == 'paden_kahan' and choice.reversed
    for q in RNG.uniform(-np.pi, np.pi, (20, 6)):
        check_round_trip(chain, q)


def test_flags_are_renamed_to_the_chain_joint_numbers():
    # the PUMA's wrist (joints 4-6) is joints 3-1 of the chain described backwards; with the PUMA's
    # q5 = 0 (joint 2 here) its wrist is singular: the PUMA's joint4_free is joint3_free here
    puma = puma560_modified()
    chain = described_backwards(puma)
    q = np.array([0.4, 0.0, -0.7, 0.3, -0.5, 0.2])
    sol = solve(chain, chain.fk(q), respect_limits=False)
    fwd = solve(puma, puma.fk(q[::-1]), respect_limits=False)
    assert sol.count == fwd.count and {'wrist_singular', 'joint3_free'} in sol.flags
    renamed = {
        frozenset('joint3_free' if f == 'joint4_free' else f for f in flags) for flags in fwd.flags
    }
    assert set(sol.flags) == renamed
    for b, flags in zip(sol.q, sol.flags):
        i = int(np.argmin(np.abs(np.angle(np.exp(1j * (fwd.q - b[::-1])))).max(axis=1)))
        assert (
            np.allclose(np.exp(1j * fwd.q[i]), np.exp(1j * b[::-1]), atol=1e-9)
            or 'joint3_free' in flags
        )
    bat = solve_batch(chain, chain.fk(q)[None], respect_limits=False)
    assert bat.flags[0] == sol.flags


def test_the_chain_joint_limits_apply():
    limits = np.array(
        [[-1.0, 1.0], [-2.0, 0.5], [-3.0, 3.0], [0.0, 2.5], [-1.5, 1.5], [-3.0, 3.0]]
    )
    chain = described_backwards(puma560_modified(), limits=limits)
    found = 0
    for _ in range(40):
        q = RNG.uniform(limits[:, 0], limits[:, 1])
        sol = check_round_trip(chain, q, respect_limits=True)
        assert np.all(sol.q >= limits[:, 0] - 1e-9) and np.all(sol.q <= limits[:, 1] + 1e-9)
        free = solve(chain, chain.fk(q), respect_limits=False)
        found += free.count > sol.count
    assert found > 0  # the limits removed branches somewhere


def test_a_chain_of_no_family_either_way_is_refused_with_both_reasons():
    chain = Chain(RNG.normal(size=(6, 3)), RNG.normal(size=(6, 3)), np.eye(4))
    for name in STRUCTURED:
        with pytest.raises(UnsupportedChain, match='reversed: '):
            choose_solver(chain, name)
