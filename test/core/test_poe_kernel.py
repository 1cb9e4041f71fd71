"""The compiled POE forward kinematics (ik_core.model.poe_kernel) against Chain.fk."""

import math

from ik_core import Chain, load_urdf
from ik_core.geometry import homogeneous, rodrigues
from ik_core.model.chain import ChainArrays
from ik_core.model.poe_kernel import poe_frame, poe_point, poe_pose
import numpy as np

from .kinematics_data import puma560_standard, URDF_DIR

RNG = np.random.default_rng(20)


def random_chain(n):
    axes = RNG.normal(size=(n, 3))
    points = RNG.uniform(-2.0, 2.0, (n, 3))
    axis = RNG.normal(size=3)
    home = homogeneous(
        rodrigues(axis / np.linalg.norm(axis), RNG.uniform(-3, 3)), RNG.uniform(-2, 2, 3)
    )
    return Chain(axes, points, home)


def test_pose_point_and_frame_equal_chain_fk_on_random_chains():
    out = np.empty((4, 4))
    for n in (1, 2, 3, 5, 6, 7):
        for _ in range(20):
            chain = random_chain(n)
            a = chain.arrays
            q = RNG.uniform(-10.0, 10.0, n)
            T = chain.fk(q)
            poe_pose(a.axes, a.points, a.home, q, out)
            assert np.allclose(out, T, rtol=0, atol=1e-12)
            x, y, z, p = poe_frame(a.axes, a.points, a.home, q)
            assert np.allclose(np.column_stack([x, y, z, p]), T[:3], rtol=0, atol=1e-12)
            assert np.allclose(
                poe_point(a.axes, a.points, a.home, q), T[:3, 3], rtol=0, atol=1e-12
            )


def test_robots_of_the_package():
    out = np.empty((4, 4))
    for chain in (puma560_standard(), load_urdf(URDF_DIR / 'ur5e.urdf')):
        a = chain.arrays
        for q in RNG.uniform(-math.pi, math.pi, (50, chain.n)):
            poe_pose(a.axes, a.points, a.home, q, out)
            assert np.allclose(out, chain.fk(q), rtol=0, atol=1e-12)


def test_chain_arrays_are_contiguous_read_only_copies_and_count_copies():
    chain = load_urdf(URDF_DIR / 'ur5e.urdf')  # ±2π on every joint: up to 3 turns of an angle each
    a = chain.arrays
    assert chain.arrays is a
    for arr, ref in (
        (a.axes, chain.axes),
        (a.points, chain.points),
        (a.home, chain.home),
        (a.limits, chain.limits),
    ):
        assert arr.dtype == np.float64 and arr.flags.c_contiguous and not arr.flags.writeable
        assert np.array_equal(arr, ref)
    assert a.multi_turn and a.max_copies == 3**6
    one_turn = ChainArrays.of(chain.axes, chain.points, chain.home, [[-math.pi, math.pi]] * 6)
    assert not one_turn.multi_turn and one_turn.wrapped_inside and one_turn.max_copies == 1
    mixed = ChainArrays.of(
        chain.axes,
        chain.points,
        chain.home,
        [[-1.0, 6.0], [-math.pi, math.pi], [0.0, np.inf], [-np.inf, np.inf], [0, 13.0], [-1, 1]],
    )
    assert mixed.multi_turn and mixed.max_copies == 2 * 2 * 3 * 1
