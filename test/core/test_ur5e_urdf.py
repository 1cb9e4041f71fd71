"""
urdf/ur5e.urdf: generated from the D–H table, FK equal to D–H and yourdfpy.

And its ±2π limits giving every turn of every branch.
"""

import itertools

from ik_core import load_urdf, solve, solve_batch
from ik_core.branches import wrap_angle
import numpy as np
import yourdfpy

from .kinematics_data import contains_config, ur5e_dh, URDF_DIR
from .test_urdf import yourdfpy_fk
from .tool_scripts import load_tool

PATH = URDF_DIR / 'ur5e.urdf'
RNG = np.random.default_rng(55)


def test_committed_file_is_the_generator_output():
    assert PATH.read_text() == load_tool('generate_ur5e_urdf').urdf_text()


def test_urdf_fk_equals_dh_and_yourdfpy_and_limits_are_two_turns():
    chain = load_urdf(PATH)
    assert chain.joint_names == [f'joint{i}' for i in range(1, 7)] and chain.tip_link == 'tool0'
    assert np.allclose(chain.limits, [[-2 * np.pi, 2 * np.pi]] * 6)
    qs = RNG.uniform(-2 * np.pi, 2 * np.pi, (200, 6))
    assert np.allclose(chain.fk(qs), ur5e_dh().fk(qs), atol=1e-12)
    robot = yourdfpy.URDF.load(str(PATH), load_meshes=False)
    for q in qs[:20]:
        assert np.allclose(chain.fk(q), yourdfpy_fk(robot, chain, q), atol=1e-12)
    assert len(robot.robot.links) == 8 and all(link.visuals for link in robot.robot.links)


def _copies(q):
    """
    Every q + 2πk inside ±2π, per joint (q wrapped to (-π, π]).

    The expected multi-turn expansion.
    """
    per_joint = [
        [
            v + 2 * np.pi * k
            for k in (-1, 0, 1)
            if -2 * np.pi - 1e-9 <= v + 2 * np.pi * k <= 2 * np.pi + 1e-9
        ]
        for v in q
    ]
    return [np.array(c) for c in itertools.product(*per_joint)]


def test_limits_of_two_turns_return_every_copy_of_every_branch_in_a_stable_order():
    chain = load_urdf(PATH)
    for q in RNG.uniform(-2 * np.pi, 2 * np.pi, (5, 6)):
        T = chain.fk(q)
        wrapped = solve(chain, T, respect_limits=False)
        assert np.all(np.abs(wrapped.q) <= np.pi) and contains_config(wrapped.q, q)
        full = solve(chain, T)
        expected = [c for b in wrapped.q for c in _copies(b)]
        assert full.count == len(expected)
        assert np.all(np.abs(full.q) <= 2 * np.pi + 1e-12) and np.all(full.residual < 1e-9)
        # the generating configuration itself, turns included
        assert any(np.allclose(b, q, atol=1e-9) for b in full.q)
        for c in expected:
            assert np.min(np.max(np.abs(full.q - c), axis=1)) < 1e-9
        # ordered by the wrapped branch, its turns together, the same every time
        keys = [tuple(np.round(wrap_angle(b) * 1e9)) for b in full.q]
        assert keys == sorted(keys)
        again = solve(chain, T)
        assert np.array_equal(again.q, full.q) and again.flags == full.flags
        # a branch's copies carry its flags
        for b, f in zip(full.q, full.flags):
            k = next(
                i for i, w in enumerate(wrapped.q) if np.allclose(wrap_angle(b), w, atol=1e-9)
            )
            assert f == wrapped.flags[k]


def test_batch_with_limits_equals_single():
    chain = load_urdf(PATH)
    T = chain.fk(RNG.uniform(-np.pi, np.pi, (4, 6)))
    bat = solve_batch(chain, T)
    for i in range(4):
        one = solve(chain, T[i])
        assert bat.count[i] == one.count and np.allclose(bat.q[i, : one.count], one.q)
