"""
Every reason a target gets carries its code (ik_core.reasons): the words as before, and the kind.

One case per kind, from ``solve``, ``solve_batch`` and the routes around the compiled plan
(short arms, held joints); test/node/test_rejection_reason.py: the node counts by the code.
"""

import pickle

from ik_core import Chain, load_urdf, ReasonCode, solve, solve_batch
from ik_core.reasons import family_reason, reason_code
from ik_core.solvers import general
import numpy as np

from .kinematics_data import URDF_DIR

SEED = [1.7018, 0.0164, 1.8294]  # the 3R robot's reachable seed point (REFERENCE_CASES.md)


def _3r():
    return load_urdf(URDF_DIR / 'custom_3R_new.urdf')


def test_an_unreachable_target_is_unreachable_near_or_far():
    chain = _3r()
    for point in ([100.0, 0.0, 0.0], [1e9, 0.0, 0.0]):
        sol = solve(chain, point)
        assert sol.count == 0 and sol.reason_code == ReasonCode.UNREACHABLE
        assert sol.reason.startswith('unreachable') and isinstance(sol.reason, str)
    assert solve(chain, SEED).reason_code == ReasonCode.NONE


def test_a_batch_gives_each_row_its_code():
    chain = _3r()
    bat = solve_batch(chain, [SEED, [np.nan, 0.0, 0.0], [100.0, 0.0, 0.0]])
    assert bat.reason_codes.tolist() == [
        ReasonCode.NONE, ReasonCode.NOT_FINITE, ReasonCode.UNREACHABLE
    ]
    ur = load_urdf(URDF_DIR / 'ur5e.urdf')
    T = ur.fk(np.full(6, 0.3))
    skewed = T.copy()
    skewed[:3, :3] *= 1.1
    assert solve_batch(ur, np.stack([T, skewed])).reason_codes.tolist() == [
        ReasonCode.NONE, ReasonCode.NOT_RIGID
    ]


def test_branches_outside_the_limits_and_a_failed_fk_check_have_their_codes():
    ur = load_urdf(URDF_DIR / 'ur5e.urdf')
    T = ur.fk(np.full(6, 0.3))
    narrow = ur.with_limits(np.tile([0.0, 0.01], (6, 1)))
    assert solve(narrow, T).reason_code == ReasonCode.OUTSIDE_LIMITS
    strict = solve(ur, T, position_tolerance=1e-300)
    assert strict.reason_code == ReasonCode.FK_CHECK and 'FK check' in strict.reason


def test_a_pose_a_short_arm_cannot_take_and_a_refused_held_value_have_their_codes():
    planar = Chain.from_dh(a=[0.4, 0.3], alpha=[0, 0], d=[0, 0])
    refused = solve(planar, np.array([0.5, 0.2, 0.05]), partial_pose='reject')
    assert refused.reason_code == ReasonCode.POSE_NOT_TAKEN
    iiwa = load_urdf(URDF_DIR / 'iiwa14.urdf')
    q = np.full(7, 0.3)
    lo, hi = iiwa.limits[2].tolist()
    bat = solve_batch(iiwa, iiwa.fk(np.stack([q, q])), fixed_joints={2: [0.3, hi + 1.0]})
    assert bat.reason_codes.tolist() == [ReasonCode.NONE, ReasonCode.REFUSED]
    assert 'outside its limits' in bat.reasons[1]


def test_a_degenerate_elimination_is_degenerate_and_other_family_codes_unreachable():
    assert general.reason_text(2, 1e-17, 0.0).code == ReasonCode.DEGENERATE
    assert general.reason_text(3, 1e-17, 0.0).code == ReasonCode.DEGENERATE
    assert general.reason_text(1, 0.0, 0.0).code == ReasonCode.UNREACHABLE
    assert general.reason_text(0, 0.0, 0.0) == ''
    assert family_reason({4: 'x = {0:.1f}'}, 4, 2.0) == 'x = 2.0'


def test_a_reason_keeps_its_code_through_pickling_and_a_solution_copy():
    sol = solve(_3r(), [100.0, 0.0, 0.0])
    again = pickle.loads(pickle.dumps(sol))
    assert again.reason == sol.reason and again.reason_code == ReasonCode.UNREACHABLE
    assert reason_code('') == ReasonCode.NONE and reason_code('words') is None
