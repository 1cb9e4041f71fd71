"""pieper's one kernel gives the same branches through solve (one target) and solve_batch."""

from ik_core import Chain, load_urdf, solve, solve_batch
from ik_core.solvers import SOLVERS
import numpy as np

from .kinematics_data import random_standard_3r, URDF_DIR

RNG = np.random.default_rng(77)


def check_same(chain, p, respect_limits=True):
    if SOLVERS['pieper'].support(chain) is not None:
        # e.g. sin α1 below pieper's CONDITION_RATIO: solved on the idealized chain and refined
        return False
    fast = solve(chain, np.asarray(p, dtype=float), solver='pieper', respect_limits=respect_limits)
    general = solve_batch(
        chain, np.asarray(p)[None], solver='pieper', respect_limits=respect_limits
    )[0]
    if fast.count == 0 or any(fast.flags):
        # the generic case: free joints and double roots are the degenerate tests' business
        return False
    assert fast.count == general.count
    # the same branches, polished alike
    assert np.allclose(fast.q, general.q, atol=1e-9), (
        fast.q,
        general.q,
    )
    # as the round trips
    assert np.all(fast.residual <= 1e-10 * chain.scale) and np.all(
        general.residual <= 1e-10 * chain.scale
    )
    assert fast.flags == general.flags and fast.reason == general.reason == ''
    return True


def test_solve_equals_solve_batch_on_random_chains():
    used = 0
    for _ in range(1500):
        chain, scale = random_standard_3r(RNG)
        p = chain.fk_position(RNG.uniform(-np.pi, np.pi, 3))
        used += check_same(chain, p, respect_limits=False)
    assert used > 1400  # the generic case is the common one


def test_solve_equals_solve_batch_with_limits_and_on_the_shipped_robots():
    for suffix in ('', '_800', '_600', '_400'):
        chain = load_urdf(URDF_DIR / f'custom_3R_new{suffix}.urdf')
        for q in RNG.uniform(-np.pi, np.pi, (200, 3)):
            check_same(chain, chain.fk_position(q))
    base = load_urdf(URDF_DIR / 'custom_3R_new.urdf')
    narrow = Chain(
        base.axes, base.points, base.home, limits=[[-1.0, 2.0], [-np.inf, 0.5], [-3.0, np.inf]]
    )
    for q in RNG.uniform(-np.pi, np.pi, (200, 3)):
        check_same(narrow, narrow.fk_position(q))


def test_unreachable_and_multi_turn_targets_alike_through_solve_and_solve_batch():
    chain = load_urdf(URDF_DIR / 'custom_3R_new.urdf')
    assert solve(chain, np.array([1.7018, 0.0164, 1.8294])).count == 4
    # far out of reach: the quartic's roots are all clearly complex
    fast = solve(chain, np.array([30.0, 0.0, 0.0]))
    general = solve_batch(chain, np.array([[30.0, 0.0, 0.0]]))[0]
    assert (
        fast.count == general.count == 0
        and fast.reason == general.reason
        and 'unreachable' in fast.reason
    )
    sol = solve(chain, [30.0, 0.0, 0.0])
    assert sol.count == 0 and 'unreachable' in sol.reason
    wide = Chain(chain.axes, chain.points, chain.home, limits=[[-2 * np.pi, 2 * np.pi]] * 3)
    fast = solve(wide, np.array([1.7018, 0.0164, 1.8294]))  # several turns: every copy
    general = solve_batch(wide, np.array([[1.7018, 0.0164, 1.8294]]))[0]
    assert fast.count == general.count == 32 and np.allclose(fast.q, general.q, atol=1e-12)
