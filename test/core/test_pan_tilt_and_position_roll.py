"""
The pan–tilt and position–roll families of paden_kahan.

Pan–tilt: 2 joints whose axes are not parallel; position–roll: 4 joints, the tool point on axis
4.  Every branch exact and the generating configuration among them; no branch that random-start
Gauss–Newton on the arm finds is missing, and a position–roll arm has the branch set of the arm
with virtual joints solved by the general elimination (a complete method).
"""

from ik_core import Chain, choose_solver, load_urdf, solve
from ik_core.api import _run
from ik_core.augmented_route import solve_augmented
from ik_core.geometry import homogeneous, rodrigues
from ik_core.model.families import classify_chain, PAN_TILT, POSITION_ROLL_4
from ik_core.options import solve_options
from ik_core.refine import refine_branches
from ik_core.solvers import _augmented_choice
import numpy as np
import pytest

from .makers_data import angle_distance, contains, MAKERS_DIR, missing


def _unit(v):
    return v / np.linalg.norm(v)


def _random_pan_tilt(rng):
    """Return a 2-joint arm: axes that meet at a random point, or (every other one) skew."""
    c = rng.normal(size=3) * 0.2
    k1, k2 = _unit(rng.normal(size=3)), _unit(rng.normal(size=3))
    R = rodrigues(_unit(rng.normal(size=3)), rng.uniform(-np.pi, np.pi))
    home = homogeneous(R, c + rng.normal(size=3) * 0.3)
    miss = 0.05 * _unit(np.cross(k1, k2)) if rng.random() < 0.5 else np.zeros(3)
    return Chain([k1, k2], [c + 0.3 * k1, c + miss - 0.2 * k2], home)


def _random_position_roll(rng):
    """Return a yaw, two parallel pitch axes (or a meeting pair), a roll through the tool point."""
    yaw = _unit(rng.normal(size=3))
    pitch = _unit(np.cross(yaw, rng.normal(size=3)))
    base = rng.normal(size=3) * 0.1
    if rng.random() < 0.5:  # axes 2 ∥ 3
        axes = [yaw, pitch, pitch]
        ahead = _unit(np.cross(pitch, yaw))
        points = [base, base + 0.2 * yaw + 0.05 * pitch, base + 0.2 * yaw + 0.3 * ahead]
    else:  # axes 1 and 2 meet
        axes = [yaw, pitch, _unit(rng.normal(size=3))]
        points = [base, base + 0.2 * yaw, base + 0.2 * yaw + rng.normal(size=3) * 0.2]
    tool = points[2] + rng.normal(size=3) * 0.25
    roll = _unit(rng.normal(size=3))
    R = rodrigues(_unit(rng.normal(size=3)), rng.uniform(-np.pi, np.pi))
    return Chain([*axes, roll], [*points, tool - 0.1 * roll], homogeneous(R, tool))


def _virtual_joint_branches(chain, target):
    """Return the branches of the arm with virtual joints (the general elimination, or 3R)."""
    choice = _augmented_choice(chain, 1e-3, [])
    opts = solve_options('auto', False, 1e-6, 1e-3, 'closest', 1024)
    return solve_augmented(chain, np.asarray(target)[None], choice, opts, True, _run)[0]


def _gauss_newton_branches(chain, target, rng):
    """Return the configurations random-start Gauss–Newton on the arm finds for ``target``."""
    starts = rng.uniform(-np.pi, np.pi, (1, 150, chain.n))
    found = refine_branches(chain, starts, np.asarray(target)[None], iterations=60)[0]
    found = found[np.all(np.isfinite(found), axis=1)]
    reach = chain.fk_position(found) if chain.n == 2 else chain.fk(found)
    return found[np.abs(reach - target).reshape(len(found), -1).max(axis=1) < 1e-10]


@pytest.mark.parametrize(
    'make,family,kind',
    [
        (_random_pan_tilt, PAN_TILT, 'point'),
        (_random_position_roll, POSITION_ROLL_4, 'pose'),
    ],
)
def test_random_arms_of_the_family_get_every_branch(make, family, kind):
    rng = np.random.default_rng(11)
    for _ in range(12):
        chain = make(rng)
        assert classify_chain(chain).name == family, classify_chain(chain).reason
        assert choose_solver(chain).name == 'paden_kahan' and not choose_solver(chain).augmented
        for q in rng.uniform(-np.pi, np.pi, (5, chain.n)):
            target = chain.fk_position(q) if kind == 'point' else chain.fk(q)
            sol = solve(chain, target, respect_limits=False)
            assert contains(sol.q, q) and np.all(sol.residual <= 1e-9)
            probe = _gauss_newton_branches(chain, target, rng)
            assert len(missing(probe, sol.q)) == 0, 'a branch Gauss–Newton finds'
            if kind == 'pose':
                complete = _virtual_joint_branches(chain, target)
                assert len(missing(complete.q, sol.q)) == 0, 'a branch the complete method finds'
                assert len(missing(sol.q, complete.q)) == 0, 'a branch only the family finds'


@pytest.mark.parametrize(
    'file,family',
    [
        ('flir_ptu_d46.urdf', PAN_TILT),
        ('kinova_mico_m1n4s200.urdf', POSITION_ROLL_4),
        ('kinova_jaco_j2n4s300.urdf', POSITION_ROLL_4),
        ('quanser_qarm.urdf', POSITION_ROLL_4),
        ('rtb_al5d.urdf', POSITION_ROLL_4),
    ],
)
def test_the_makers_short_arms_are_solved_by_their_family(file, family):
    chain = load_urdf(MAKERS_DIR / file)
    assert classify_chain(chain).name == family
    rng = np.random.default_rng(12)
    lo, hi = chain.limits[:, 0], chain.limits[:, 1]
    lo, hi = np.where(np.isfinite(lo), lo, -np.pi), np.where(np.isfinite(hi), hi, np.pi)
    for q in rng.uniform(lo, hi, (20, chain.n)):
        target = chain.fk_position(q) if chain.n == 2 else chain.fk(q)
        sol = solve(chain, target)
        assert sol.count > 0 and angle_distance(sol.q, q).min() < 1e-7


def test_a_pose_a_position_roll_arm_cannot_take_is_refused_by_the_fk_check():
    chain = load_urdf(MAKERS_DIR / 'kinova_mico_m1n4s200.urdf')
    T = chain.fk(np.array([0.3, 2.5, 1.0, 0.4]))
    turned = T @ homogeneous(rodrigues(np.array([1.0, 0.0, 0.0]), 0.3), np.zeros(3))
    sol = solve(chain, turned)
    assert sol.count == 0 and sol.reason
