"""
The makers' URDF files (urdf/makers/, docs/robots.md): they load, FK as yourdfpy's, poses solved.

For every file: it loads with its tip given, its chain's FK equal to yourdfpy's, and with no tip
the default chain is the same arm, ending on the maker's tool frame.  For the 6R arms and the 7R
arms with one joint held, poses from the arm's own FK at random configurations over its whole
joint range are solved by ``solver='auto'``: every branch reproduces the pose, the generating
configuration is among them, and the set equals the general elimination's on the same pose.  The
short arms (2–5 joints) are solved on their own FK poses too (a 2-joint arm on its tool point):
the yaw–pitch–pitch–roll arms, the pan–tilt unit and the arms a few microradians off their family
on the arm with virtual joints appended (:mod:`ik_core.model.augmented`).
"""

from functools import cache

from ik_core import load_urdf
import numpy as np
import pytest
import yourdfpy

from .makers_data import (
    BY_FILE,
    contains,
    EXACT,
    load,
    MAKERS,
    missing,
    random_configurations,
    RESIDUAL_TOLERANCE,
    SHORT,
    solve_pose,
    SOLVED,
)

POSES = 30  # per arm
FK_CONFIGURATIONS = 25


@pytest.mark.parametrize('maker', MAKERS, ids=[m.file for m in MAKERS])
def test_makers_file_loads_with_its_tip_and_fk_equals_yourdfpy(maker):
    chain = load(maker)
    assert tuple(chain.joint_names) == maker.joints
    assert chain.tip_link == maker.tip
    robot = yourdfpy.URDF.load(str(maker.path), load_meshes=False, build_scene_graph=True)
    rest = dict.fromkeys(robot.actuated_joint_names, 0.0)  # fingers, a head: off the chain
    for q in random_configurations(chain, np.random.default_rng(3), FK_CONFIGURATIONS):
        robot.update_cfg({**rest, **dict(zip(chain.joint_names, q))})
        expected = robot.get_transform(frame_to=chain.tip_link, frame_from=chain.base_link)
        assert np.allclose(chain.fk(q), expected, atol=1e-12)


@pytest.mark.parametrize('maker', MAKERS, ids=[m.file for m in MAKERS])
def test_makers_file_loads_without_tip_link_as_the_arm_to_its_tool_frame(maker):
    chain = load_urdf(maker.path)
    assert tuple(chain.joint_names) == maker.joints
    assert chain.tip_link == maker.tip
    given = load(maker)
    assert chain.base_link == given.base_link
    q = random_configurations(chain, np.random.default_rng(5), 1)[0]
    assert np.array_equal(chain.fk(q), given.fk(q))


@cache
def _solutions(file):
    """Return the configurations and (auto, general) Solutions of one arm's FK poses."""
    maker = BY_FILE[file]
    chain = load(maker)
    qs = random_configurations(chain, np.random.default_rng(0), POSES)
    return qs, [
        (solve_pose(maker, chain, q, 'auto'), solve_pose(maker, chain, q, 'general')) for q in qs
    ]


@pytest.mark.parametrize('maker', SOLVED, ids=[m.file for m in SOLVED])
def test_makers_arm_auto_returns_the_generating_configuration_and_exact_branches(maker):
    qs, sols = _solutions(maker.file)
    for q, (auto, _) in zip(qs, sols):
        assert auto.q.shape[0] > 0, f'no branch for the pose of {q.tolist()}: {auto.reason}'
        assert auto.residual.max() <= RESIDUAL_TOLERANCE
        assert contains(auto.q, q), f'the generating configuration {q.tolist()} is missing'


@pytest.mark.parametrize('maker', SOLVED, ids=[m.file for m in SOLVED])
def test_makers_arm_auto_branch_set_equals_the_general_elimination(maker):
    qs, sols = _solutions(maker.file)
    for q, (auto, general) in zip(qs, sols):
        exact = general.q[general.residual <= EXACT]
        lost = missing(exact, auto.q)
        assert len(lost) == 0, f'pose of {q.tolist()}: auto misses {lost.tolist()}'
        extra = missing(auto.q, general.q)
        assert len(extra) == 0, f'pose of {q.tolist()}: only auto finds {extra.tolist()}'


@pytest.mark.parametrize('maker', SHORT, ids=[m.file for m in SHORT])
def test_makers_short_arm_solves_its_own_fk_poses(maker):
    chain = load(maker)
    for q in random_configurations(chain, np.random.default_rng(5), 10):
        sol = solve_pose(maker, chain, q, 'auto')
        assert sol.q.shape[0] > 0 and sol.residual.max() <= RESIDUAL_TOLERANCE
        assert contains(sol.q, q), f'the generating configuration {q.tolist()} is missing'
