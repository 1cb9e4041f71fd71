"""
Test Pieper round trips: random configuration → FK → solve.

Every branch reproduces the target and the generating configuration is among the branches
(IK-Geo's habit).
"""

from collections import Counter

from ik_core import load_urdf, solve, solve_batch
import numpy as np
import pytest

from .kinematics_data import contains_config, random_standard_3r, URDF_DIR

RNG = np.random.default_rng(1234)


@pytest.mark.parametrize('suffix', ['', '_800', '_600', '_400'])
def test_custom_3r_family_round_trip(suffix):
    chain = load_urdf(URDF_DIR / f'custom_3R_new{suffix}.urdf')
    for q in RNG.uniform(-np.pi, np.pi, (300, 3)):
        p = chain.fk_position(q)
        sol = solve(chain, p, solver='pieper')
        assert sol.count >= 1, sol.reason
        assert np.all(sol.residual < 1e-9), sol.residual
        assert np.all(np.linalg.norm(chain.fk_position(sol.q) - p, axis=1) < 1e-9)
        assert contains_config(sol.q, q), (q, sol.q)


def test_solve_batch_equals_solve():
    chain = load_urdf(URDF_DIR / 'custom_3R_new.urdf')
    qs = RNG.uniform(-np.pi, np.pi, (100, 3))
    targets = chain.fk_position(qs)
    targets[5] = [50.0, 0, 0]  # one unreachable target in the batch
    bat = solve_batch(chain, targets, solver='pieper')
    assert bat.q.shape[0] == 100 and bat.count[5] == 0 and 'unreachable' in bat.reasons[5]
    for i in range(100):
        one = solve(chain, targets[i], solver='pieper')
        assert bat.count[i] == one.count
        assert np.allclose(bat.q[i, : one.count], one.q)
        assert np.all(np.isnan(bat.q[i, one.count:]))


def test_random_standard_dh_chains(capsys):
    """2000 random 3R chains (a, α, d at scales 1e-2..1e2 m) × a random configuration each."""
    counts = Counter()
    worst = 0.0
    for _ in range(2000):
        chain, scale = random_standard_3r(RNG)
        q = RNG.uniform(-np.pi, np.pi, 3)
        p = chain.fk_position(q)
        sol = solve(
            chain,
            p,
            solver='pieper',
            respect_limits=False,
            position_tolerance=1e-9 * max(scale, 1.0),
        )
        counts[sol.count] += 1
        assert sol.count >= 1, (sol.reason, q)
        rel = np.max(sol.residual) / scale
        worst = max(worst, rel)
        assert rel < 1e-10, (rel, scale)
        assert contains_config(sol.q, q, tol=1e-6), (q, sol.q, sol.flags)
    # random targets in a box around each robot: how often 0/2/4 branches
    box = Counter()
    for _ in range(2000):
        chain, scale = random_standard_3r(RNG)
        p = RNG.uniform(-2.5, 2.5, 3) * scale
        box[solve(chain, p, solver='pieper', respect_limits=False).count] += 1
    with capsys.disabled():
        print(
            f'\n[pieper random chains] FK targets: branch counts {dict(sorted(counts.items()))}, '
            f'worst residual/scale {worst:.2e}'
        )
        print(f'[pieper random chains] box targets: branch counts {dict(sorted(box.items()))}')
    assert set(counts) <= {1, 2, 3, 4}
    assert box[0] > 0 and (box[2] + box[4]) > 0
