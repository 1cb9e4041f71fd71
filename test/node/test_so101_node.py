"""
ik_node on urdf/so101.urdf (5 joints: base yaw, three pitch axes, wrist roll).

PoseStamped targets are answered with every branch of the components the arm controls (the
point, pitch and roll); ``partial_pose`` decides what a pose it cannot take gets, and is
changeable at run time.
"""

from ik_core import load_urdf, solve
import numpy as np
import pytest

from .conftest import _node_and_client
from .ros_helpers import EXIT_BOUND_S, REPO

URDF = REPO / 'urdf' / 'so101.urdf'


@pytest.fixture(scope='module')
def node_so101(ros_context):
    chain = load_urdf(URDF)
    # a point target takes the home attitude: the home point itself is the probe
    proc, client = _node_and_client(
        ros_context, 'ik_so101', [('urdf_path', str(URDF))], tuple(chain.home[:3, 3])
    )
    yield client
    client.destroy()
    code, secs, out = proc.stop()
    assert code == 0 and secs < EXIT_BOUND_S, f'SIGINT: exit {code} after {secs:.2f} s\n{out}'


def _yawed(T, angle):
    out = T.copy()
    c, s = np.cos(angle), np.sin(angle)
    out[:3, :3] = np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]]) @ T[:3, :3]
    return out


@pytest.mark.parametrize('q', [(0.3, -0.4, 0.5, 0.6, -0.7), (-1.2, 0.8, -1.0, 0.4, 2.0)])
def test_pose_targets_give_every_branch(node_so101, q):
    chain = load_urdf(URDF)
    T = chain.fk(np.array(q))
    want = solve(chain, T)
    assert want.count >= 1
    stamp = node_so101.send_pose(T)
    got = node_so101.answer(stamp)
    assert got is not None
    branches, chosen = np.array(got[0]), np.array(got[1])
    assert len(branches) == want.count
    assert all(np.min(np.max(np.abs(want.q - b), axis=1)) < 1e-9 for b in branches)
    assert any(np.allclose(b, q, atol=1e-6) for b in branches)
    assert np.allclose(chain.fk(chosen)[:3, 3], T[:3, 3], atol=1e-6)


def test_partial_pose_reject_refuses_a_pose_the_arm_cannot_take_and_closest_answers_it(node_so101):
    chain = load_urdf(URDF)
    q = np.array([0.3, -0.4, 0.5, 0.6, -0.7])
    off = _yawed(chain.fk(q), 0.3)  # the yaw is the point's to choose, not the pose's
    assert node_so101.set_param('partial_pose', 'nearest')[0] is False
    assert node_so101.set_param('partial_pose', 'reject') == (True, '')
    try:
        stamp = node_so101.send_pose(off)
        msg, answered = node_so101.error_after(stamp)
        assert not answered and msg is not None and "partial_pose is 'reject'" in msg
    finally:
        assert node_so101.set_param('partial_pose', 'closest') == (True, '')
    stamp = node_so101.send_pose(off)
    got = node_so101.answer(stamp)
    assert got is not None and any(np.allclose(b, q, atol=1e-6) for b in got[0])
