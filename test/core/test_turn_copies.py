"""
2π copies on joints that turn more than once: at most max_branches rows a target, the rest counted.

A UR5e with wide limits on every joint: each branch of the wrapped solution reaches the pose at
every ``v + 2πk`` inside the limits, a product over the joints.  Up to the bound every copy is
returned (the UR5e's own ±2π: 2⁶ of each branch); past it, every branch at least once, the rows
inside the limits and reproducing the pose, ``copies_left_out`` the exact remainder, the same
from ``solve`` and ``solve_batch``, in the CLI's output and the node session's warning.
"""

import math

from ik_core import Chain, load_urdf, solve, solve_batch
from ik_core.session import IkSession
from ik_core.turn_copies import MAX_BRANCHES
import numpy as np
import pytest

from .cli_in_process import run_in_process
from .kinematics_data import URDF_DIR

Q = np.array([0.3, -1.1, 0.9, 0.4, -0.7, 1.2])


def _ur5e(limit):
    arm = load_urdf(URDF_DIR / 'ur5e.urdf')
    if limit is None:
        return arm
    return Chain(arm.axes, arm.points, arm.home, limits=np.tile([-limit, limit], (6, 1)))


def _every_copy(chain, target):
    """Return the number of 2π copies inside the limits of every wrapped branch."""
    wrapped = solve(chain, target, respect_limits=False)
    lo, hi = chain.limits[:, 0], chain.limits[:, 1]
    total = 0
    for q in wrapped.q:
        k_lo = np.ceil((lo - 1e-9 - q) / (2 * math.pi))
        k_hi = np.floor((hi + 1e-9 - q) / (2 * math.pi))
        total += int(np.prod(k_hi - k_lo + 1))
    return total, wrapped


@pytest.mark.parametrize('limit', [10.0, 100.0, 1000.0])
def test_wide_limits_give_at_most_max_branches_rows_and_count_the_rest(limit):
    chain = _ur5e(limit)
    target = chain.fk(Q)
    total, wrapped = _every_copy(chain, target)
    sol = solve(chain, target)
    assert total > MAX_BRANCHES
    assert sol.count == MAX_BRANCHES and sol.copies_left_out == total - MAX_BRANCHES
    lo, hi = chain.limits[:, 0], chain.limits[:, 1]
    assert np.all(sol.q >= lo - 1e-9) and np.all(sol.q <= hi + 1e-9)
    assert np.all(sol.residual <= 1e-9)
    assert np.allclose(chain.fk(sol.q[::97]), target, atol=1e-9)
    kept = {tuple(np.round(np.angle(np.exp(1j * q)), 6)) for q in sol.q}
    assert kept == {tuple(np.round(q, 6)) for q in wrapped.q}  # every branch at least once
    batch = solve_batch(chain, np.stack([target, target]))
    assert batch.count.tolist() == [MAX_BRANCHES] * 2
    assert batch.copies_left_out.tolist() == [total - MAX_BRANCHES] * 2
    assert np.array_equal(batch[1].q, sol.q)


def test_the_ur5e_two_turn_joints_keep_every_copy():
    chain = _ur5e(None)
    target = chain.fk(Q)
    total, _ = _every_copy(chain, target)
    sol = solve(chain, target)
    assert total <= MAX_BRANCHES and sol.count == total and sol.copies_left_out == 0


def test_copies_left_out_are_said_by_the_cli_and_the_node_session(tmp_path):
    chain = _ur5e(100.0)
    T = chain.fk(Q)
    result = IkSession(chain).solve_pose(T)
    assert result.ok and len(result.q) == MAX_BRANCHES
    assert '2π copies left out' in result.warning
    urdf = tmp_path / 'ur5e_wide.urdf'
    urdf.write_text(
        (URDF_DIR / 'ur5e.urdf')
        .read_text()
        .replace('lower="-6.283185307179586"', 'lower="-100"')
        .replace('upper="6.283185307179586"', 'upper="100"')
    )
    assert load_urdf(urdf).limits.max() == 100.0
    R = T[:3, :3]  # URDF rpy: R = Rz(yaw) Ry(pitch) Rx(roll)
    rpy = (math.atan2(R[2, 1], R[2, 2]), -math.asin(R[2, 0]), math.atan2(R[1, 0], R[0, 0]))
    out = run_in_process('solve', '--urdf', urdf, '--pose', *T[:3, 3], *rpy)
    assert out.returncode == 0, out.stderr
    assert f'{MAX_BRANCHES} branches' in out.stdout and '2π copies left out' in out.stdout


@pytest.mark.parametrize('cap', [1, 37, 4096])
def test_max_branches_bounds_the_rows_of_solve_solve_batch_and_the_session(cap):
    chain = _ur5e(100.0)
    target = chain.fk(Q)
    total, wrapped = _every_copy(chain, target)
    sol = solve(chain, target, max_branches=cap)
    assert sol.count == min(cap, total) and sol.copies_left_out == total - sol.count
    if cap >= len(wrapped.q):  # every branch at least once
        kept = {tuple(np.round(np.angle(np.exp(1j * q)), 6)) for q in sol.q}
        assert kept == {tuple(np.round(q, 6)) for q in wrapped.q}
    batch = solve_batch(chain, np.stack([target, target]), max_branches=cap)
    assert batch.count.tolist() == [sol.count] * 2
    assert np.array_equal(batch[0].q, sol.q)
    session = IkSession(chain, max_branches=cap)
    result = session.solve_pose(target)
    assert len(result.q) == sol.count and f'more than {cap} branches' in result.warning


@pytest.mark.parametrize('bad', [0, -3, 65537, 2.5, float('nan'), True, '12', None])
def test_a_bad_max_branches_is_refused_naming_it(bad):
    chain = _ur5e(None)
    with pytest.raises(ValueError, match='max_branches must be an integer from 1 to 65536'):
        solve(chain, chain.fk(Q), max_branches=bad)
    with pytest.raises(ValueError, match='max_branches must be'):
        solve_batch(chain, chain.fk(Q)[None], max_branches=bad)
    with pytest.raises(ValueError, match='max_branches must be'):
        IkSession(chain, max_branches=bad)


def test_the_cli_takes_max_branches(tmp_path):
    chain = _ur5e(None)
    T = chain.fk(Q)
    R = T[:3, :3]
    rpy = (math.atan2(R[2, 1], R[2, 2]), -math.asin(R[2, 0]), math.atan2(R[1, 0], R[0, 0]))
    out = run_in_process('solve', '--urdf', URDF_DIR / 'ur5e.urdf', '--pose', *T[:3, 3], *rpy,
                         '--max-branches', '5')
    assert out.returncode == 0, out.stderr
    assert '5 branches' in out.stdout and 'more than 5 branches' in out.stdout
    out = run_in_process('solve', '--urdf', URDF_DIR / 'ur5e.urdf', '--pose', *T[:3, 3], *rpy,
                         '--max-branches', '0')
    assert out.returncode == 2 and 'max_branches must be' in out.stderr
