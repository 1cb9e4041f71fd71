"""
``reachability.map``: the node publishes the map as a PointCloud2 on ~/reachability.

The cloud is transient local, so a subscriber that comes later still gets it.

Cost: two node start-ups (~3-5 s each), one node in this process and a 3R map of 512 voxels.
"""

from ik_core import load_urdf
from ik_core.reach import reachability_map, ReachMap
from ik_node.reachability import cloud_array, FIELDS, QOS
import numpy as np
import pytest
from sensor_msgs.msg import PointCloud2, PointField

from .ros_helpers import Client, NodeProcess, REPO, spin_until


@pytest.fixture(scope='module')
def map_file(tmp_path_factory):
    chain = load_urdf(str(REPO / 'urdf' / 'custom_3R_new.urdf'))
    m = reachability_map(chain, (-4.0, -4.0, -3.0, 4.0, 4.0, 5.0), 1.0)
    path = tmp_path_factory.mktemp('maps') / 'custom_3r.npz'
    m.save(path)
    return path, ReachMap.load(path)


def _late_subscriber(ros_context, node_name, topic, msg_type, qos, timeout=20.0):
    """Collect the messages on ``topic``, subscribed after the node has published them."""
    import rclpy
    from rclpy.executors import SingleThreadedExecutor

    node = rclpy.create_node(f'test_reach_{node_name}', context=ros_context)
    executor = SingleThreadedExecutor(context=ros_context)
    executor.add_node(node)
    got = []
    node.create_subscription(msg_type, topic, got.append, qos)
    spin_until(executor, lambda: bool(got), timeout)
    return node, executor, got


def test_the_map_is_published_as_a_pointcloud2_with_its_fields(ros_context, map_file):
    path, m = map_file
    proc = NodeProcess('ik_reach', [('reachability.map', str(path))])
    client = Client(ros_context, 'ik_reach')
    try:
        assert client.wait_connected(), proc.stop()[2]  # serving: started, then subscribed late
        node, executor, got = _late_subscriber(
            ros_context, 'ok', '/ik_reach/reachability', PointCloud2, QOS
        )
        assert got, f'no PointCloud2 on /ik_reach/reachability:\n{proc.stop()[2]}'
        msg = got[0]
        assert [f.name for f in msg.fields] == list(FIELDS)
        assert all(f.datatype == PointField.FLOAT32 and f.count == 1 for f in msg.fields)
        assert msg.header.frame_id == m.base_link and msg.point_step == 24 and msg.height == 1
        keep = m.reachable > 0
        assert 0 < keep.sum() < len(keep) and msg.width == keep.sum()
        pts = cloud_array(msg)
        np.testing.assert_array_equal(pts[:, :3], m.centers[keep].astype(np.float32))
        np.testing.assert_array_equal(pts[:, 3], m.reachable[keep].astype(np.float32))
        np.testing.assert_array_equal(pts[:, 4], m.branches[keep].astype(np.float32))
        np.testing.assert_array_equal(pts[:, 5], m.sigma_min[keep].astype(np.float32))
        assert np.all(np.isfinite(pts))
        node.destroy_node()
        executor.shutdown()
    finally:
        client.destroy()
        code, _, out = proc.stop()
    assert code == 0, out


def test_a_bad_map_file_is_reported_and_the_node_keeps_serving(ros_context, tmp_path):
    bad = tmp_path / 'not_a_map.npz'
    np.savez(bad, centers=np.zeros((2, 3)))
    proc = NodeProcess('ik_reach_bad', [('reachability.map', str(bad))])
    client = Client(ros_context, 'ik_reach_bad')
    try:
        assert client.wait_connected(), proc.stop()[2]  # it serves targets without the map

        def reported():
            return any(
                kv.key == 'reachability' and 'not a reachability map' in kv.value
                for st in client.diagnostics
                for kv in st.values
            )

        assert spin_until(client.executor, reported, 20.0), proc.stop()[2]
        assert proc.proc.poll() is None  # still running
    finally:
        client.destroy()
        code, _, out = proc.stop()
    assert code == 0 and 'reachability.map' in out, out


def test_the_map_s_status_stays_on_the_diagnostics_of_every_robot_loaded_later(
    ros_context, map_file
):
    """In this process: a node on robot_description_topic, the map, then two robots in turn."""
    from ik_node.node import IkNode
    from std_msgs.msg import String

    path, m = map_file
    node = IkNode(
        context=ros_context,
        cli_args=[
            '--ros-args',
            '-r',
            '__node:=ik_reach_reload',
            '-p',
            'robot_description_topic:=rd_reach_reload',
            '-p',
            f'reachability.map:={path}',
        ],
    )
    try:
        before = node.description.stats.extra['reachability']
        assert f'of {len(m.reachable)} voxels reached' in before
        for name in ('custom_3R_new.urdf', 'dq_6r.urdf'):
            node.on_robot_description(String(data=(REPO / 'urdf' / name).read_text()))
            assert node.session.chain.name == load_urdf(str(REPO / 'urdf' / name)).name
            assert node.session.stats.extra['reachability'] == before
    finally:
        node.destroy_node()


def _broken(path, tmp_path, **change):
    """Return a copy of the map at ``path`` with fields replaced."""
    with np.load(path) as f:
        d = {k: f[k] for k in f.files}
    d.update(change)
    out = tmp_path / f'broken_{len(list(tmp_path.iterdir()))}.npz'
    np.savez(out, **d)
    return out


def test_maps_with_fields_of_the_wrong_shape_or_garbage_are_refused_with_a_reason(
    map_file, tmp_path
):
    path, _ = map_file
    garbage = tmp_path / 'garbage.npz'
    garbage.write_bytes(b'PK\x03\x04' + bytes(range(256)) * 4)
    for bad in (
        _broken(path, tmp_path, shape=np.array(5)),
        _broken(path, tmp_path, step=np.array([1.0, 2.0])),
        garbage,
    ):
        with pytest.raises(ValueError, match='map'):
            ReachMap.load(bad)


def test_a_map_with_a_0d_shape_is_reported_and_the_node_serves(ros_context, map_file, tmp_path):
    bad = _broken(map_file[0], tmp_path, shape=np.array(5))
    proc = NodeProcess('ik_reach_0d', [('reachability.map', str(bad))])
    client = Client(ros_context, 'ik_reach_0d')
    try:
        assert client.wait_connected(), proc.stop()[2]
        assert spin_until(
            client.executor,
            lambda: 'error: ' in client.latest_values().get('reachability', ''),
            20.0,
        ), proc.stop()[2]
    finally:
        client.destroy()
        code, _, out = proc.stop()
    assert code == 0 and 'not a readable map' in out, out
