"""
urdf/panda, iiwa14, gen3, irb6640.

Generated from the makers' D–H tables, FK equal to them, solved within limits.
"""


from ik_core import Chain, choose_solver, load_urdf, solve, solve_batch, UnsupportedChain
from ik_core.model.held import held_chain
from ik_core.solvers.redundancy import holdable_joints
import numpy as np
import pytest
import yourdfpy

from .kinematics_data import (
    contains_config,
    gen3_dh,
    iiwa14_dh,
    irb6640_dh,
    irb6640_poe,
    panda_dh,
    URDF_DIR,
)
from .test_urdf import yourdfpy_fk
from .tool_scripts import load_tool

RNG = np.random.default_rng(6640)
DH = {'panda': panda_dh, 'iiwa14': iiwa14_dh, 'gen3': gen3_dh, 'irb6640': irb6640_dh}
DEG = np.pi / 180
LIMITS = {
    'panda': [
        (-2.8973, 2.8973),
        (-1.7628, 1.7628),
        (-2.8973, 2.8973),
        (-3.0718, -0.0698),
        (-2.8973, 2.8973),
        (-0.0175, 3.7525),
        (-2.8973, 2.8973),
    ],
    'iiwa14': [(-v * DEG, v * DEG) for v in (170, 120, 170, 120, 170, 120, 175)],
    'gen3': [
        (-np.inf, np.inf),
        (-2.24, 2.24),
        (-np.inf, np.inf),
        (-2.57, 2.57),
        (-np.inf, np.inf),
        (-2.09, 2.09),
        (-np.inf, np.inf),
    ],
    'irb6640': [
        (-170 * DEG, 170 * DEG),
        (-65 * DEG, 85 * DEG),
        (-180 * DEG, 70 * DEG),
        (-300 * DEG, 300 * DEG),
        (-120 * DEG, 120 * DEG),
        (-360 * DEG, 360 * DEG),
    ],
}
# the joints whose hold leaves a solvable 6R, with the 6R's structure: (joint, solved reversed)
# (joint held, solved reversed): the Panda's joints 1-3 and the Gen3's 5-7 leave a 6R that only
# `general` takes (not reversed); iiwa joint 4 leaves a degenerate 6R and is not offered
HOLDS = {
    'panda': [(0, False), (1, False), (2, False), (3, True), (4, True), (5, True), (6, True)],
    'iiwa14': [(0, False), (1, False), (2, False), (4, True), (5, True), (6, True)],
    'gen3': [(0, False), (1, False), (2, False), (3, False), (4, False), (5, False), (6, False)],
}


def _generator():
    return load_tool('generate_arm_urdfs')


def _within(limits, rng, count):
    lo = np.array([max(a, -np.pi) for a, _ in limits])
    hi = np.array([min(b, np.pi) for _, b in limits])
    return rng.uniform(lo, hi, (count, len(limits)))


@pytest.mark.parametrize('name', sorted(DH))
def test_committed_file_is_the_generator_output(name):
    assert (URDF_DIR / f'{name}.urdf').read_text() == _generator().urdf_text(name)


@pytest.mark.parametrize('name', sorted(DH))
def test_urdf_fk_equals_the_dh_table_and_yourdfpy_and_has_the_maker_limits(name):
    path = URDF_DIR / f'{name}.urdf'
    chain = load_urdf(path)
    dh = DH[name]()
    assert (
        chain.joint_names == [f'joint{i + 1}' for i in range(dh.n)] and chain.tip_link == 'tool0'
    )
    assert np.allclose(chain.limits, LIMITS[name], atol=1e-12)
    qs = RNG.uniform(-np.pi, np.pi, (200, dh.n))
    assert np.allclose(chain.fk(qs), dh.fk(qs), atol=1e-12)
    robot = yourdfpy.URDF.load(str(path), load_meshes=False)
    for q in qs[:10]:
        assert np.allclose(chain.fk(q), yourdfpy_fk(robot, chain, q), atol=1e-12)


def test_irb6640_equals_ik_geo_product_of_exponentials():
    axes, points, tool = irb6640_poe()
    chain = load_urdf(URDF_DIR / 'irb6640.urdf')
    home = chain.fk(np.zeros(6))
    assert np.allclose(home[:3, 3], tool) and np.allclose(home[:3, 2], [1, 0, 0])
    poe = Chain(axes, points, home)
    qs = RNG.uniform(-np.pi, np.pi, (100, 6))
    assert np.allclose(chain.fk(qs), poe.fk(qs), atol=1e-12)


def test_gen3_dh_table_matches_ros_kortex_urdf_within_its_rounding():
    # joint origins (xyz m, rpy rad) of ros_kortex's GEN3-7DOF-NOVISION_FOR_URDF_ARM_V12.urdf; its
    # rpy are
    # rounded to 1.5708 and it carries 0.17505 mm offsets the D-H table leaves out
    kortex = [
        ((0, 0, 0.15643), (3.1416, 0, 0)),
        ((0, 0.005375, -0.12838), (1.5708, 0, 0)),
        ((0, -0.21038, -0.006375), (-1.5708, 0, 0)),
        ((0, 0.006375, -0.21038), (1.5708, 0, 0)),
        ((0, -0.20843, -0.006375), (-1.5708, 0, 0)),
        ((0, 0.00017505, -0.10593), (1.5708, 0, 0)),
        ((0, -0.10593, -0.00017505), (-1.5708, 0, 0)),
        ((0, 0, -0.061525), (np.pi, 0, 0)),
    ]
    from ik_core.geometry import homogeneous, xyz_fixed_to_matrix

    frames = [homogeneous(xyz_fixed_to_matrix(*rpy), xyz) for xyz, rpy in kortex]
    T = np.eye(4)
    axes, points = [], []
    for F in frames[:7]:
        T = T @ F
        axes.append(T[:3, 2])
        points.append(T[:3, 3])
    maker = Chain(axes, points, T @ frames[7])
    qs = RNG.uniform(-np.pi, np.pi, (100, 7))
    assert np.abs(maker.fk(qs) - gen3_dh().fk(qs)).max() < 1e-3


def test_holding_joint_4_of_the_iiwa_is_refused_as_degenerate():
    chain = load_urdf(URDF_DIR / 'iiwa14.urdf')
    q = np.array([0.3, 0.5, -0.4, 1.0, 0.6, -0.7, 0.2])
    with pytest.raises(
        UnsupportedChain,
        match=r'first three axes meet in one point and so do its last three.*'
        r"held instead: 'joint1', 'joint2', 'joint3', 'joint5'",
    ):
        solve(chain, chain.fk(q), fixed_joints={'joint4': 1.0})


def test_irb6640_every_branch_within_its_limits():
    chain = load_urdf(URDF_DIR / 'irb6640.urdf')
    choice = choose_solver(chain)
    assert (
        choice.name == 'paden_kahan'
        and not choice.reversed
        and 'axes 2 and 3 are parallel' in choice.why
    )
    for q in _within(LIMITS['irb6640'], RNG, 30):
        T = chain.fk(q)
        sol = solve(chain, T)
        assert any(np.allclose(b, q, atol=1e-7) for b in sol.q)
        assert np.abs(chain.fk(sol.q) - T).max() < 1e-9
        bat = solve_batch(chain, T[None])[0]
        assert bat.count == sol.count and np.allclose(bat.q, sol.q, atol=1e-12)


@pytest.mark.parametrize('name', ['panda', 'iiwa14', 'gen3'])
def test_7dof_arms_holdable_joints_and_every_hold_finds_the_generating_configuration(name):
    chain = load_urdf(URDF_DIR / f'{name}.urdf')
    assert holdable_joints(chain) == [j for j, _ in HOLDS[name]]
    for j, reverse in HOLDS[name]:
        assert choose_solver(held_chain(chain, {j: 0.25})).reversed == reverse
        found = 0
        for q in _within(LIMITS[name], RNG, 8):
            T = chain.fk(q)
            sol = solve(chain, T, fixed_joints={f'joint{j + 1}': q[j]})
            assert sol.count >= 1 and np.abs(chain.fk(sol.q) - T).max() < 1e-9
            assert np.all(sol.q >= chain.limits[:, 0] - 1e-9) and np.all(
                sol.q <= chain.limits[:, 1] + 1e-9
            )
            found += contains_config(sol.q, q, 1e-7)
            bat = solve_batch(chain, T[None], fixed_joints={j: q[j]})[0]
            assert bat.count == sol.count and np.allclose(bat.q, sol.q, atol=1e-12)
        assert found == 8
