"""
Mimic joints on the chain: solved as the free chain, the branches with each coupling kept.

Every returned branch reproduces the target with its mimic joints exactly at their masters'
values, and the generating configuration is among them (IK-Geo's habit); yourdfpy's FK, which
applies the couplings itself, agrees with the chain's.
"""

from ik_core import load_urdf, solve, solve_batch
from ik_core.model.mimic import coupled, Mimic, resolve_masters
import numpy as np
import pytest
import yourdfpy

from .makers_data import MAKERS_DIR

UR5E = (MAKERS_DIR / 'ur5e.urdf').read_text()
CUSTOM_3R = (MAKERS_DIR.parent / 'custom_3R_new.urdf').read_text()


def _with_mimic(text, joint, master, multiplier, offset):
    """Return URDF text with ``<mimic>`` on ``joint`` (a test arm made from a shipped file)."""
    head, rest = text.split(f'<joint name="{joint}"', 1)
    body, tail = rest.split('</joint>', 1)
    mimic = f'<mimic joint="{master}" multiplier="{multiplier}" offset="{offset}"/>'
    return f'{head}<joint name="{joint}"{body}{mimic}</joint>{tail}'


def _coupled_ur5e():
    # wrist 3 geared to wrist 2: five actuated joints, a pose each reaches
    return _with_mimic(UR5E, 'wrist_3_joint', 'wrist_2_joint', 0.5, 0.1)


def _random_coupled(chain, rng, count):
    lo = np.where(np.isfinite(chain.limits[:, 0]), chain.limits[:, 0], -np.pi)
    hi = np.where(np.isfinite(chain.limits[:, 1]), chain.limits[:, 1], np.pi)
    q = coupled(chain.mimic, rng.uniform(lo, hi, (count * 4, chain.n)))
    inside = np.all((q >= chain.limits[:, 0]) & (q <= chain.limits[:, 1]), axis=1)
    return q[inside][:count]


def _check_branches(chain, sol, target, q):
    assert sol.count > 0, sol.reason
    for m in chain.mimic:  # exactly at the master's value
        assert np.array_equal(sol.q[:, m.joint], m.multiplier * sol.q[:, m.master] + m.offset)
    fk = chain.fk(sol.q)
    if target.shape == (3,):
        assert np.abs(fk[:, :3, 3] - target).max() < 1e-9
    else:
        assert np.abs(fk - target).max() < 1e-9
    assert np.abs(sol.q - q).max(axis=1).min() < 1e-7  # the generating configuration itself


def test_a_mimic_joint_on_the_chain_is_a_coupled_joint_of_it():
    chain = load_urdf(_coupled_ur5e())
    assert chain.n == 6 and chain.free.n == 6 and not chain.free.mimic
    assert chain.mimic == (Mimic(5, 4, 0.5, 0.1),)


def test_every_branch_of_a_geared_wrist_reproduces_its_pose_and_the_generating_one_is_found():
    chain = load_urdf(_coupled_ur5e())
    rng = np.random.default_rng(5)
    for q in _random_coupled(chain, rng, 40):
        T = chain.fk(q)
        _check_branches(chain, solve(chain, T), T, q)


def test_a_three_joint_arm_with_a_mimic_joint_solves_its_points():
    chain = load_urdf(_with_mimic(CUSTOM_3R, 'joint3', 'joint2', -1.0, 0.3))
    rng = np.random.default_rng(6)
    for q in _random_coupled(chain, rng, 40):
        p = chain.fk_position(q)
        _check_branches(chain, solve(chain, p), p, q)


def test_a_batch_of_a_coupled_chain_equals_its_targets_solved_one_by_one():
    chain = load_urdf(_coupled_ur5e())
    qs = _random_coupled(chain, np.random.default_rng(7), 12)
    poses = chain.fk(qs)
    poses[3, 0, 3] = 50.0  # unreachable
    bat = solve_batch(chain, poses)
    for i, T in enumerate(poses):
        one = solve(chain, T)
        assert bat.count[i] == one.count and bat.reasons[i] == one.reason
        assert np.array_equal(bat.q[i, : one.count], one.q)


def test_a_pose_only_the_free_wrist_reaches_is_unreachable_naming_the_mimic_joint():
    chain = load_urdf(_coupled_ur5e())
    q = coupled(chain.mimic, np.array([0.3, -1.2, 1.1, -0.4, 0.8, 0.0]))
    q[5] += 0.7  # wrist 3 off its geared value: a pose of the free chain
    sol = solve(chain, chain.fk(q))
    assert sol.count == 0 and 'wrist_3_joint' in sol.reason and 'unreachable' in sol.reason


def test_a_held_master_holds_its_mimic_joint_and_a_held_mimic_joint_is_refused():
    chain = load_urdf(_coupled_ur5e())
    q = coupled(chain.mimic, np.array([0.3, -1.2, 1.1, -0.4, 0.8, 0.0]))
    T = chain.fk(q)
    sol = solve(chain, T, fixed_joints={'wrist_2_joint': 0.8})
    _check_branches(chain, sol, T, q)
    assert np.all(sol.q[:, 4] == 0.8)
    with pytest.raises(ValueError, match="'wrist_3_joint' is a mimic joint of 'wrist_2_joint'"):
        solve(chain, T, fixed_joints={'wrist_3_joint': 0.5})


def test_without_limits_a_mimic_joint_is_compared_modulo_two_pi():
    chain = load_urdf(_coupled_ur5e())
    q = coupled(chain.mimic, np.array([0.3, -1.2, 1.1, -0.4, 3.0, 0.0]))  # wrist 3 at 1.6
    T = chain.fk(q)
    sol = solve(chain, T, respect_limits=False)
    _check_branches(chain, sol, T, q)


def test_yourdfpy_fk_of_the_actuated_joints_agrees_with_the_chain():
    text = _coupled_ur5e()
    chain = load_urdf(text)
    robot = yourdfpy.URDF(yourdfpy.URDF._parse_robot(xml_element=_element(text)),
                          build_scene_graph=True, load_meshes=False)
    for q in _random_coupled(chain, np.random.default_rng(8), 10):
        robot.update_cfg({n: float(v) for i, (n, v) in enumerate(zip(chain.joint_names, q))
                          if i not in {m.joint for m in chain.mimic}})
        want = robot.get_transform(frame_to=chain.tip_link, frame_from=chain.base_link)
        assert np.abs(chain.fk(q) - want).max() < 1e-12


def _element(text):
    from lxml import etree

    return etree.fromstring(text.encode())


def test_a_mimic_joint_with_multiplier_zero_is_fixed_at_its_offset():
    chain = load_urdf(_with_mimic(UR5E, 'wrist_3_joint', 'wrist_2_joint', 0, 0.4))
    full = load_urdf(UR5E)
    assert chain.n == 5 and not chain.mimic
    q = np.array([0.3, -1.2, 1.1, -0.4, 0.8])
    assert np.abs(chain.fk(q) - full.fk(np.append(q, 0.4))).max() < 1e-12


def test_a_mimic_of_a_mimic_follows_the_first_master():
    out = resolve_masters(['a', 'b', 'c'], {'b': ('a', 2.0, 0.1), 'c': ('b', -1.0, 0.5)})
    assert out == (Mimic(1, 0, 2.0, 0.1), Mimic(2, 0, -2.0, 0.4))
    with pytest.raises(ValueError, match='loop'):
        resolve_masters(['a', 'b', 'c'], {'b': ('c', 1.0, 0.0), 'c': ('b', 1.0, 0.0)})


def test_abb_irb5400_is_refused_naming_its_mimic_wrist_joint():
    # its wrist's joint5b follows joint5: seven moving joints, no supported reduction
    with pytest.raises(ValueError, match="joint 'joint5b' mimics joint 'joint5': the chain's 7"):
        load_urdf(MAKERS_DIR / 'abb_irb5400.urdf')


def test_a_session_answers_full_vectors_and_completes_a_joint_state_without_the_mimic_joint():
    from ik_core.session import IkSession

    chain = load_urdf(_coupled_ur5e())
    session = IkSession(chain)
    q = coupled(chain.mimic, np.array([0.3, -1.2, 1.1, -0.4, 0.8, 0.0]))
    names = chain.joint_names[:5]  # joint_state_publisher leaves the mimic joint out
    assert session.take_reference(names, q[:5].tolist()) == ('', '')
    assert np.array_equal(session.reference, q)
    r = session.solve_pose(chain.fk(q))
    assert r.ok and np.abs(r.chosen_q - q).max() < 1e-7
