"""
solve_batch equals solve target by target: every family, held and reversed chains, short arms.

One property: for random configurations of the chain, their FK targets (with an unreachable and a
NaN row among them), ``solve_batch`` gives each row what ``solve`` gives that target alone: the
same branches in the same order, the same flags, the same reason.  It holds for every compiled
family (each family's chain of :func:`ik_core.warmup.family_chains` with the solver that runs it),
for a chain near its family (idealized and refined), a chain solved reversed, a held end joint and
a held middle joint (one value, or one per target), and short arms (their families, and the
virtual-joint route); and at 10⁴ targets on the shipped robots.
"""

from hypothesis import given, HealthCheck, settings
from hypothesis import strategies as st
from ik_core import load_urdf, solve, solve_batch
from ik_core.warmup import families, family_chains
import numpy as np
import pytest

from .kinematics_data import URDF_DIR
from .makers_data import MAKERS_DIR

CHAINS = family_chains()
SEEDS = st.integers(0, 2**32 - 1)
FEW = settings(max_examples=3, deadline=None, suppress_health_check=[HealthCheck.too_slow])


def _targets(chain, q, kind):
    T = chain.fk(q)
    return T[:, :3, 3].copy() if kind == 'point' else T.copy()


def _with_bad_rows(targets):
    """Row 1 far beyond the reach, row 2 NaN (``solve`` raises for it: not compared)."""
    if targets.ndim == 2:
        targets[1] *= 1e3
        targets[2, 0] = np.nan
    else:
        targets[1, :3, 3] *= 1e3
        targets[2, 0, 3] = np.nan
    return targets


def assert_batch_equals_single(chain, targets, **options):
    """Check every row of ``solve_batch(chain, targets)`` against ``solve`` of that target."""
    held = options.pop('fixed_joints', None)
    bat = solve_batch(chain, targets, fixed_joints=held, **options)
    for i in range(len(targets)):
        if not np.all(np.isfinite(targets[i])):
            assert bat.count[i] == 0 and 'NaN' in bat.reasons[i]
            continue
        one_held = held
        if held is not None:
            one_held = {k: (float(v[i]) if np.ndim(v) else v) for k, v in held.items()}
        one = solve(chain, targets[i], fixed_joints=one_held, **options)
        k = int(bat.count[i])
        assert one.count == k, i
        assert np.allclose(one.q, bat.q[i, :k], atol=1e-9), i
        assert one.flags == bat[i].flags, i
        assert one.reason == bat.reasons[i] and one.reason_code == bat[i].reason_code, i


def _kind(family, chain):
    chain_name = families()[family][0]
    return 'point' if chain.n in (2, 3) and chain_name != '3r_planar' else 'pose'


@pytest.mark.parametrize('family', sorted(families()))
@given(seed=SEEDS)
@FEW
def test_every_family(family, seed):
    chain_name, solver = families()[family]
    chain = CHAINS[chain_name]
    q = np.random.default_rng(seed).uniform(-np.pi, np.pi, (6, chain.n))
    targets = _with_bad_rows(_targets(chain, q, _kind(family, chain)))
    assert_batch_equals_single(chain, targets, solver=solver, respect_limits=False)


def _random_chain(rng, kind):
    from .kinematics_data import random_3r_chain, random_spherical_wrist_6r, random_standard_3r
    from .test_three_parallel import random_three_parallel, random_ur_like_dh

    if kind == '3r_standard':
        return random_standard_3r(rng)[0], 'pieper', 'point'
    if kind.startswith('3r_'):
        return random_3r_chain(rng, kind, scale=1.0)[0], 'paden_kahan', 'point'
    if kind == 'ur_like':
        return random_ur_like_dh(rng), 'paden_kahan', 'pose'
    if kind.startswith('56_'):
        return random_three_parallel(rng, kind)[0], 'paden_kahan', 'pose'
    return random_spherical_wrist_6r(rng, kind[len('wrist_'):], scale=1.0)[0], 'auto', 'pose'


RANDOM_CHAINS = [
    '3r_standard', '3r_intersecting_12', '3r_intersecting_23', '3r_parallel_23', 'ur_like',
    '56_intersecting', '56_skew', 'wrist_3r_generic', 'wrist_3r_intersecting_12',
    'wrist_3r_intersecting_23', 'wrist_3r_parallel_23',
]


@pytest.mark.parametrize('kind', RANDOM_CHAINS)
@given(seed=SEEDS)
@FEW
def test_random_chains_of_the_structured_families(kind, seed):
    rng = np.random.default_rng(seed)
    chain, solver, target_kind = _random_chain(rng, kind)
    q = rng.uniform(-np.pi, np.pi, (6, chain.n))
    targets = _with_bad_rows(_targets(chain, q, target_kind))
    assert_batch_equals_single(chain, targets, solver=solver, respect_limits=False)


def test_a_singular_wrist_keeps_its_flags_and_narrow_limits_their_rows():
    puma = load_urdf(URDF_DIR / 'puma560.urdf')
    T = puma.fk(np.array([[0.3, -0.5, 0.9, 0.7, 0.0, -0.4], [0.1, 0.2, 0.3, 0.4, 0.5, 0.6]]))
    assert any('wrist_singular' in f for f in solve(puma, T[0]).flags)
    assert_batch_equals_single(puma, T)
    base = load_urdf(URDF_DIR / 'custom_3R_new.urdf')
    narrow = base.with_limits([[-1.0, 2.0], [-np.inf, 0.5], [-3.0, np.inf]])
    q = np.random.default_rng(5).uniform(-np.pi, np.pi, (200, 3))
    assert_batch_equals_single(narrow, narrow.fk_position(q))


# chains off the compiled fast path: (file, held joint and how it is given, options)
ROUTES = {
    'near-family, refined (rtb puma560)': (MAKERS_DIR / 'rtb_puma560.urdf', None, {}),
    'near-family, general + refined singular rows (iiwa14 maker, joint 3 held)': (
        MAKERS_DIR / 'kuka_lbr_iiwa_14_r820.urdf', ('joint_a3', 'scalar'), {}
    ),
    'held middle joint, one value per target (Sawyer)': (
        MAKERS_DIR / 'rethink_sawyer.urdf', ('right_j2', 'column'), {}
    ),
    'held end joint, one value per target, reversed (Panda)': (
        URDF_DIR / 'panda.urdf', ('joint7', 'column'), {}
    ),
    'reversed, held end joint (Panda)': (URDF_DIR / 'panda.urdf', ('joint7', 'scalar'), {}),
    'short arm on virtual joints (SO-101 maker)': (
        MAKERS_DIR / 'so101_new_calib.urdf', None, {}
    ),
    'position-roll family (Kinova Mico)': (MAKERS_DIR / 'kinova_mico_m1n4s200.urdf', None, {}),
    'short arm family (PX100)': (URDF_DIR / 'px100.urdf', None, {}),
    'joints that turn more than once (UR5e, ±2π)': (
        URDF_DIR / 'ur5e.urdf', None, {'max_branches': 100}
    ),
}


@pytest.mark.parametrize('route', sorted(ROUTES))
@given(seed=SEEDS)
@FEW
def test_every_route_around_the_plan(route, seed):
    path, hold, options = ROUTES[route]
    chain = load_urdf(path)
    rng = np.random.default_rng(seed)
    lo = np.where(np.isfinite(chain.limits[:, 0]), chain.limits[:, 0], -np.pi)
    hi = np.where(np.isfinite(chain.limits[:, 1]), chain.limits[:, 1], np.pi)
    q = rng.uniform(lo, hi, (5, chain.n))
    targets = _with_bad_rows(_targets(chain, q, 'point' if chain.n == 2 else 'pose'))
    if hold is not None:
        name, how = hold
        j = chain.joint_names.index(name)
        value = q[:, j] if how == 'column' else float(q[0, j])
        options = dict(options, fixed_joints={name: value})
    assert_batch_equals_single(chain, targets, **options)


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
def test_the_shipped_robots_on_1e4_targets(robot, count, respect_limits):
    chain = load_urdf(URDF_DIR / f'{robot}.urdf')
    rng = np.random.default_rng(2026)
    q = rng.uniform(-np.pi, np.pi, (count, chain.n))
    targets = _targets(chain, q, 'pose' if chain.n == 6 else 'point')
    if chain.n == 6:
        targets[::997, :3, 3] *= 40.0  # a few unreachable ones
    else:
        targets[::997] *= 40.0
    assert_batch_equals_single(chain, targets, respect_limits=respect_limits)


def test_a_batch_of_three_targets_is_not_mistaken_for_one_vector():
    """Three targets make a (3,)-shaped array of per-target values: each is its own target."""
    chain = load_urdf(URDF_DIR / 'custom_3R_new_0.urdf')
    q = np.random.default_rng(3).uniform(-3, 3, (3, 3))
    bat = solve_batch(chain, chain.fk_position(q))
    for i in range(3):
        one = solve(chain, chain.fk_position(q[i]))
        assert bat.count[i] == one.count and np.allclose(bat.q[i, : one.count], one.q)
