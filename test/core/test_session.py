"""ik_core.session: what the node does per target, tested without ROS."""

from ik_core import load_urdf
from ik_core.branches import closest_branch, joint_distance
from ik_core.geometry import homogeneous, xyz_fixed_to_matrix
from ik_core.session import IkSession, OwnOutputs
import numpy as np
import pytest

from .kinematics_data import URDF_DIR
from .test_urdf import TWISTED

SEED = np.array([1.7018, 0.0164, 1.8294])


@pytest.fixture
def session():
    return IkSession(load_urdf(URDF_DIR / 'custom_3R_new.urdf'))


def test_choice_follows_reference_then_last_then_zero(session):
    r = session.solve_point(SEED)
    assert r.ok and len(r.q) == 4
    zero_pick = closest_branch(r.q, np.zeros(3), session.chain.limits)
    assert r.chosen == zero_pick
    far = r.q[(r.chosen + 1) % 4]
    # any order, extras ignored
    assert session.set_reference(
        ['joint3', 'joint1', 'joint2', 'gripper'], [far[2], far[0], far[1], 0.0]
    )
    assert np.allclose(session.solve_point(SEED).chosen_q, far)
    assert not session.set_reference(['joint1'], [0.0])  # incomplete: ignored
    # the answer is newer than the external state
    assert session.current_reference()[1] == 'last answer'
    session.set_reference(['joint1', 'joint2', 'joint3'], [0.0, 0.0, 0.0])
    assert session.current_reference()[1] == 'external joint_states'
    assert session.solve_point(SEED).chosen == zero_pick


def test_joint_distance_is_wrap_aware_only_for_continuous_joints():
    limits = np.array([[-np.inf, np.inf], [-2 * np.pi, 2 * np.pi]])
    a, b = np.array([np.pi - 0.1, np.pi - 0.1]), np.array([-np.pi + 0.1, -np.pi + 0.1])
    d = joint_distance(a, b, limits)
    assert np.isclose(d, np.hypot(0.2, 2 * np.pi - 0.2))


def test_frames_fixed_to_the_base_are_accepted():
    chain = load_urdf(TWISTED)  # base 'world', with base_link fixed to it
    s = IkSession.__new__(IkSession)
    s.chain = chain
    assert 'base_link' in chain.fixed_frames and np.allclose(
        chain.fixed_frames['world'], np.eye(4)
    )
    T = s._to_base('base_link')
    assert not np.allclose(T, np.eye(4))
    with pytest.raises(ValueError, match='no tf2'):
        s._to_base('l1')  # moves with joint a: not fixed to the base


def test_bad_targets_and_unreachable_are_errors(session):
    for bad in ([np.nan, 0, 0], [0, np.inf, 0], [1, 2]):
        r = session.solve_point(bad)
        assert not r.ok and 'finite' in r.error
    r = session.solve_point([40.0, 0, 0])
    assert not r.ok and 'unreachable' in r.error
    r = session.solve_point(SEED, 'map')
    assert not r.ok and "frame_id 'map'" in r.error
    r = session.solve_pose(np.eye(4))
    assert not r.ok and '6-joint' in r.error
    level, message, values = session.diagnostics()
    assert level == 2 and '6-joint' in message and values['errors'] == '6'
    assert session.solve_point(SEED).ok and session.diagnostics()[0] == 0


def test_singular_policy(session):
    chain = session.chain
    th3 = np.arcsin(-1.25 / 1.5)
    F1 = 2 + 1.5 * np.cos(th3)
    th2 = np.arctan2(0.75, F1) + np.arccos(-1.0 / np.hypot(F1, 0.75))
    p = chain.fk_position([0.0, th2, th3])
    r = session.solve_point(p)
    assert not r.ok and 'singular target' in r.error
    session.set_singular_policy('representative')
    r = session.solve_point(p)
    assert r.ok and 'representatives' in r.warning and session.diagnostics()[0] == 1
    with pytest.raises(ValueError):
        session.set_singular_policy('maybe')


def test_points_on_a_6r_arm_use_the_tool_orientation():
    chain = load_urdf(URDF_DIR / 'dq_6r.urdf')
    s = IkSession(chain)
    p = np.array([0.6, 0.5, 0.7])
    r = s.solve_point(p)
    assert r.ok and len(r.q) == 8 and np.allclose(chain.fk(r.q[0])[:3, :3], chain.home[:3, :3])
    s.set_tool_rpy([0.2, -0.3, 0.1])
    r = s.solve_point(p)
    assert np.allclose(chain.fk(r.q[0]), homogeneous(xyz_fixed_to_matrix(0.2, -0.3, 0.1), p))
    assert IkSession.check_tool_rpy([0.1, np.nan, 0]) is not None


def test_solver_checks(session):
    assert session.check_solver('pieper') is None
    assert 'axes 1 and 2 are 1 m apart' in session.check_solver('paden_kahan')
    assert 'unknown solver' in session.check_solver('newton')
    with pytest.raises(ValueError):
        session.set_solver('paden_kahan')
    session.set_solver('pieper')
    assert session.choice.name == 'pieper'


def test_joint_states_are_taken_or_refused_with_their_reason(session):
    names = ['joint1', 'joint2', 'joint3']
    cases = [
        ((names, [0.1, 0.2]), 'length mismatch', '3 names but 2 positions'),
        ((names + ['joint1'], [0.1, 0.2, 0.3, 0.4]), 'duplicate names', "'joint1' is named twice"),
        ((names, [0.1, np.nan, 0.3]), 'not finite', "'joint2' is nan"),
        ((names, [0.1, 0.2, 1e300]), 'out of range', "'joint3' is 1e+300 rad"),
        ((names, []), 'no positions', 'no positions'),
        ((['gripper'], [0.0]), 'other joints', "'joint1'"),
    ]
    for (n, p), label, words in cases:
        got, why = session.take_reference(n, p)
        assert got == label and words in why, (label, why)
    extra = session.stats.extra
    assert extra['joint_states rejected: duplicate names'] == '1'
    assert extra['joint_states ignored: no positions'] == '1'
    assert 'joint3' in extra['joint_states_last_rejected'] and session.reference is None
    assert session.take_reference(names, [0.1, 0.2, 0.3]) == ('', '')
    assert extra['joint_states_used'] == '1'
    own = OwnOutputs(size=2)
    for q in ([0.1, 0.2, 0.3], [0.4, 0.5, 0.6]):
        own.add(q)
    assert session.take_reference(names, [0.1, 0.2, 0.3], echo=own)[0] == 'own output'
    assert extra['joint_states ignored: own output'] == '1'
    own.add([0.7, 0.8, 0.9])  # the oldest one is forgotten
    assert session.take_reference(names, [0.1, 0.2, 0.3], echo=own) == ('', '')


def test_own_outputs_know_every_kept_vector_bit_for_bit_and_forget_the_oldest():
    own = OwnOutputs(size=3)
    for q in ([1.0, 2.0], [1.0, 2.0], [3.0, 4.0]):
        own.add(q)
    assert [1.0, 2.0] in own and [3.0, 4.0] in own
    assert [1.0, float(np.nextafter(2.0, 3.0))] not in own  # one ulp off: not an echo
    own.add([5.0, 6.0])  # forgets one copy of [1, 2]: the other is still kept
    assert [1.0, 2.0] in own and len(own) == 3
    own.add([7.0, 8.0])
    assert [1.0, 2.0] not in own


def test_a_long_path_is_solved_in_chunks_as_one_batch(session):
    from ik_core import solve_batch
    from ik_core.paths import follow_branches, sample_line
    from ik_core.session import PATH_CHUNK

    pts = sample_line(SEED, [1.8, 0.0, 1.9], 2 * PATH_CHUNK + 10)
    r = session.solve_path(pts)
    whole = follow_branches(
        session.chain,
        solve_batch(session.chain, pts),
        start_q=np.zeros(3),
        jump_threshold=session.jump_threshold,
    )
    assert r.ok and np.allclose(r.q, whole.q) and r.report.count_changes == whole.count_changes


def test_a_path_on_another_thread_leaves_the_counters_whole(session):
    import threading

    from ik_core.paths import sample_line

    pts = sample_line(SEED, [1.8, 0.0, 1.9], 3000)
    paths = threading.Thread(target=lambda: [session.solve_path(pts) for _ in range(3)])
    paths.start()
    n = 0
    while paths.is_alive() or n < 50:
        assert session.solve_point(SEED).ok
        n += 1
    paths.join()
    s = session.stats
    assert s.received == n + 3 and s.answered == n + 3 and s.errors == 0


def test_bad_tolerances_stop_a_session_at_once():
    chain = load_urdf(URDF_DIR / 'custom_3R_new.urdf')
    with pytest.raises(ValueError, match='position_tolerance'):
        IkSession(chain, position_tolerance=float('nan'))


def test_path_errors_name_the_pose(session):
    r = session.solve_path(np.array([SEED, SEED]), frames=['', 'map'])
    assert not r.ok and r.error.startswith("pose 1 of 2: frame_id 'map'")
    r = session.solve_path(np.array([SEED, SEED]), frames=['x' * 10_000, ''])
    assert '…(10000 chars)' in r.error and len(r.error) < 400


def test_a_new_session_has_loaded_every_kernel_a_path_needs():
    """In a fresh process: a node's first path must not load kernels (it would hold the GIL)."""
    import subprocess
    import sys

    code = (
        'from ik_core import load_urdf\n'
        'from ik_core.branch_following import follow_closest\n'
        'from ik_core.session import IkSession\n'
        f'IkSession(load_urdf({str(URDF_DIR / "custom_3R_new.urdf")!r}))\n'
        'print(len(follow_closest.signatures))\n'
    )
    out = subprocess.run(
        [sys.executable, '-c', code], capture_output=True, text=True, check=True, timeout=300
    )
    assert int(out.stdout.split()[-1]) >= 1
