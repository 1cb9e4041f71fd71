"""
A middle joint of a makers' 7-joint arm held at a new value each call.

:class:`ik_core.held_joints.MiddleHold`: the remaining chain at each value is computed in compiled
code and solved on a plan moved to it; its structure code decides when the chain's structure
differs (the iiwa's axes 2 and 4 are parallel only at q3 = 0).  Every branch reproduces its pose,
the generating configuration is among them, and a new value builds no chain.
"""

from ik_core import solve, solve_batch
from ik_core.options import solve_options
import numpy as np
import pytest

from .makers_data import (
    angle_distance,
    load,
    MAKERS,
    random_configurations,
    RESIDUAL_TOLERANCE,
    SAME_BRANCH,
)

BY_FILE = {m.file: m for m in MAKERS}
# (file, held joint index): each makers' 7-joint arm at its elbow-side joints
HOLDS = (
    ('kuka_lbr_iiwa_14_r820.urdf', 2),
    ('kinova_gen3_7dof.urdf', 2),
    ('kinova_gen3_7dof.urdf', 4),
    ('rethink_sawyer.urdf', 2),
    ('rethink_sawyer.urdf', 3),
    ('franka_fer.urdf', 2),
)


def _chain(file):
    return load(BY_FILE[file])


def _check(chain, q, sol):
    """Each branch reproduces FK(q), the held joint at its value; q is among the branches."""
    target = chain.fk(q)
    assert sol.count > 0
    for branch in sol.q:
        assert np.abs(chain.fk(branch) - target).max() <= RESIDUAL_TOLERANCE
    assert np.min(angle_distance(sol.q, q[None])) <= SAME_BRANCH


@pytest.mark.parametrize('file, joint', HOLDS)
def test_each_new_held_value_gives_every_branch_and_builds_no_chain(file, joint):
    chain = _chain(file)
    rng = np.random.default_rng(joint * 31 + len(file))
    qs = random_configurations(chain, rng, 30)
    for q in qs:
        _check(chain, q, solve(chain, chain.fk(q), fixed_joints={joint: float(q[joint])}))
    mid = chain.cache.middle_holds[(joint, solve_options())]
    # a remaining chain is built once per structure code (to choose its solver), not per value
    assert 1 <= len(mid.templates) <= 4
    assert len(chain.cache.held) <= len(mid.templates)
    assert all(t is not None for t in mid.templates.values())


def test_the_value_that_makes_two_axes_parallel_is_a_structure_of_its_own():
    chain = _chain('kuka_lbr_iiwa_14_r820.urdf')
    rng = np.random.default_rng(12)
    q = random_configurations(chain, rng, 1)[0]
    q[2] = 0.7
    _check(chain, q, solve(chain, chain.fk(q), fixed_joints={2: 0.7}))
    mid = chain.cache.middle_holds[(2, solve_options())]
    generic = set(mid.templates)
    q[2] = 0.0  # joint_a2's and joint_a4's axes parallel
    _check(chain, q, solve(chain, chain.fk(q), fixed_joints={2: 0.0}))
    assert set(mid.templates) - generic


@pytest.mark.parametrize('file, joint', HOLDS[::2])
def test_a_batch_with_a_held_value_per_target_equals_its_targets_solved_one_by_one(file, joint):
    chain = _chain(file)
    rng = np.random.default_rng(99 + joint)
    qs = random_configurations(chain, rng, 12)
    poses = chain.fk(qs)
    poses[3, 0, 3] = np.nan
    batch = solve_batch(chain, poses, fixed_joints={joint: qs[:, joint]})
    assert batch.count[3] == 0 and 'NaN' in batch.reasons[3]
    for i in np.delete(np.arange(len(qs)), 3):
        one = solve(chain, poses[i], fixed_joints={joint: float(qs[i, joint])})
        assert batch.count[i] == one.count
        got = batch.q[i, :batch.count[i]]
        assert np.max(np.min(angle_distance(got[:, None], one.q[None]), axis=1)) <= SAME_BRANCH
        _check(chain, qs[i], one)


def test_bad_input_with_a_middle_joint_held_is_refused_as_before():
    chain = _chain('rethink_sawyer.urdf')
    q = random_configurations(chain, np.random.default_rng(3), 1)[0]
    pose = chain.fk(q)
    pose[1, 3] = np.inf
    with pytest.raises(ValueError, match='NaN or infinite'):
        solve(chain, pose, fixed_joints={2: float(q[2])})
    lo, hi = chain.limits[2].tolist()
    with pytest.raises(ValueError, match='outside its limits'):
        solve(chain, chain.fk(q), fixed_joints={2: hi + 0.5})
    # without limits that value is solved: a redundant arm reaches the pose with joint 3 elsewhere
    out = solve(chain, chain.fk(q), fixed_joints={2: hi + 0.5}, respect_limits=False)
    assert out.count > 0 and np.all(out.q[:, 2] == hi + 0.5)
    for branch in out.q:
        assert np.abs(chain.fk(branch) - chain.fk(q)).max() <= RESIDUAL_TOLERANCE
