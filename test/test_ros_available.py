"""
The ROS 2 wheels of the `ros` extra work here.

Rclpy with Fast DDS, on SHM, on this run's domain.
"""

import os


def test_rclpy_node_on_this_hosts_own_domain():
    assert os.environ['FASTDDS_BUILTIN_TRANSPORTS'] == 'SHM'
    assert os.environ['ROS_AUTOMATIC_DISCOVERY_RANGE'] == 'LOCALHOST'
    assert 0 <= int(os.environ['ROS_DOMAIN_ID']) <= 101
    from geometry_msgs.msg import PointStamped
    import rclpy

    ctx = rclpy.Context()
    rclpy.init(context=ctx)
    try:
        node = rclpy.create_node('ik_node_smoke', context=ctx)
        assert node.get_name() == 'ik_node_smoke'
        pub = node.create_publisher(PointStamped, '~/probe', 1)
        assert pub.topic_name == '/ik_node_smoke/probe'
        node.destroy_node()
    finally:
        rclpy.shutdown(context=ctx)
