"""
~/markers on a real ROS graph.

One target marker, one arm per branch at its FK, stale arms cleared, rate cap, off switch.
"""

from ik_core import load_urdf
from ik_core.presets import preset
import numpy as np
import pytest
from rclpy.qos import QoSProfile, ReliabilityPolicy
from visualization_msgs.msg import Marker, MarkerArray

from .conftest import _node_and_client
from .ros_helpers import EXIT_BOUND_S, REPO, spin_until

SEED = (1.7018, 0.0164, 1.8294)
NODE = 'ik_markers'


@pytest.fixture(scope='module')
def markers_node(ros_context):
    """ik_node on the default robot under its own name, with a client that records ~/markers."""
    proc, client = _node_and_client(ros_context, NODE, [], SEED)
    client.markers = []
    sub = client.node.create_subscription(
        MarkerArray,
        f'/{NODE}/markers',
        client.markers.append,
        QoSProfile(depth=100, reliability=ReliabilityPolicy.RELIABLE),
    )
    assert spin_until(client.executor, lambda: sub.get_publisher_count() > 0)
    for _ in range(50):  # matching is not atomic: offer the probe until its markers arrive
        stamp = client.send_point(SEED)
        if spin_until(
            client.executor, lambda: any(_stamp(a) == stamp for a in client.markers), 0.3
        ):
            break
    else:
        pytest.fail('no MarkerArray on ~/markers')
    yield client
    client.destroy()
    code, secs, out = proc.stop()
    assert code == 0 and secs < EXIT_BOUND_S, f'SIGINT: exit {code} after {secs:.2f} s\n{out}'


def _stamp(array):
    return array.markers[0].header.stamp.sec if array.markers else None


def markers_for(client, stamp, timeout=5.0):
    """
    Return the MarkerArray of the target with this stamp.

    The rate cap may hold it up to one period.
    """
    assert spin_until(
        client.executor, lambda: any(_stamp(a) == stamp for a in client.markers), timeout
    ), f'no markers for stamp {stamp}'
    return next(a for a in client.markers if _stamp(a) == stamp)


def by_ns(array, ns):
    return sorted(
        (m for m in array.markers if m.ns == ns and m.action == Marker.ADD), key=lambda m: m.id
    )


def xyz(points):
    return np.array([[p.x, p.y, p.z] for p in points])


def test_every_branch_is_an_arm_whose_points_are_the_fk_skeleton(markers_node):
    chain = load_urdf(REPO / 'urdf' / 'custom_3R_new.urdf')
    stamp = markers_node.send_point(SEED)
    branches, chosen = markers_node.answer(stamp)
    array = markers_for(markers_node, stamp)
    assert array.markers[0].action == Marker.DELETEALL  # stale arms go first
    assert all(m.header.frame_id == 'base_link' for m in array.markers)
    (target,) = by_ns(array, 'target')
    assert target.type == Marker.SPHERE and np.allclose(
        [target.pose.position.x, target.pose.position.y, target.pose.position.z], SEED
    )
    links, joints = by_ns(array, 'links'), by_ns(array, 'joints')
    assert len(branches) == 4 and len(links) == len(joints) == 4
    for k, q in enumerate(branches):  # the order of ~/solutions
        sk = chain.skeleton(np.array(q))
        assert links[k].type == Marker.LINE_STRIP and np.allclose(
            xyz(links[k].points), sk.polyline, atol=1e-12
        )
        assert np.allclose(xyz(links[k].points)[-1], chain.fk_position(np.array(q)), atol=1e-12)
        assert np.linalg.norm(xyz(links[k].points)[-1] - SEED) < 1e-4
        assert joints[k].type == Marker.SPHERE_LIST and np.allclose(
            xyz(joints[k].points), sk.joints, atol=1e-12
        )
        assert 0.0 < links[k].color.a < 1.0  # translucent
    k_chosen = next(k for k, q in enumerate(branches) if q == chosen)
    # the chosen arm is the most opaque
    assert links[k_chosen].color.a == max(m.color.a for m in links)
    assert len({(m.color.r, m.color.g, m.color.b) for m in links}) == 4  # distinct colours


def test_fewer_branches_and_unreachable_targets_clear_the_old_arms(markers_node):
    merge = preset('custom_3r_arc').points[10]  # past the branch merge: 2 branches
    stamp = markers_node.send_point(merge)
    branches, _ = markers_node.answer(stamp)
    array = markers_for(markers_node, stamp)
    assert len(branches) == 2 and array.markers[0].action == Marker.DELETEALL
    assert len(by_ns(array, 'links')) == 2 and len(by_ns(array, 'target')) == 1
    stamp = markers_node.send_point((30.0, 0.0, 0.0))
    array = markers_for(markers_node, stamp)
    assert array.markers[0].action == Marker.DELETEALL and not by_ns(array, 'links')
    (status,) = by_ns(array, 'status')
    assert 'unreachable' in status.text and len(by_ns(array, 'target')) == 1


def test_a_fast_stream_is_capped_and_ends_at_its_last_target(markers_node):
    n0 = len(markers_node.markers)
    stamps = []
    for i in range(40):  # a 200 Hz stream for 0.2 s
        stamps.append(markers_node.send_point(np.array(SEED) + [0.0, 0.0, 0.002 * i]))
        spin_until(markers_node.executor, lambda: False, 0.005)

    def answered():
        return {m.header.stamp.sec for m in markers_node.chosen} & set(stamps)

    assert spin_until(markers_node.executor, lambda: len(answered()) == 40, 10.0), (
        f'{len(answered())} of 40 answered'
    )
    # the held newest target is published by the timer
    last = markers_for(markers_node, stamps[-1], 2.0)
    branches, _ = markers_node.answer(stamps[-1])
    assert len(by_ns(last, 'links')) == len(branches) > 0
    published = len(markers_node.markers) - n0
    # markers.max_rate_hz = 10 by default: a few, not one per target
    assert 1 <= published <= 10, published


def test_markers_parameters_switch_off_and_refuse_bad_rates(markers_node):
    for bad in (-1.0, 1e-300, 0.05, float('inf'), float('nan'), 1e300):
        ok, reason = markers_node.set_param('markers.max_rate_hz', bad)
        assert not ok and reason.startswith(
            'markers.max_rate_hz must be 0 (every target) or from 0.1 to 1000 Hz, got '
        )
    assert markers_node.set_param('markers.enabled', False)[0]
    stamp = markers_node.send_point(SEED)
    assert markers_node.answer(stamp) is not None
    assert not spin_until(
        markers_node.executor, lambda: any(_stamp(a) == stamp for a in markers_node.markers), 0.5
    )
    assert (
        markers_node.set_param('markers.enabled', True)[0]
        and markers_node.set_param('markers.max_rate_hz', 0.0)[0]
    )
    stamps = [markers_node.send_point(SEED) for _ in range(5)]
    for s in stamps:  # no cap: every target has its MarkerArray
        markers_for(markers_node, s)
