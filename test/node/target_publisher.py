"""
A separate client process that publishes reachable targets to an ik_node until it is killed.

    python -m test.node.target_publisher NODE_NAME FIRST_STAMP [RATE_HZ]

Target ``k`` (header stamp ``sec = FIRST_STAMP + k``) is :func:`target_of` of its
stamp, so whoever hears an answer can check it without talking to this process.
"""

from __future__ import annotations

import sys
import time

import numpy as np

from .ros_helpers import REPO


def target_of(chain, stamp):
    """
    Return the point this publisher sends with header stamp ``stamp``.

    It is the FK of a configuration drawn from the stamp.
    """
    q = np.random.default_rng(stamp).uniform(-np.pi, np.pi, 3)
    return chain.fk_position(q)


def main(argv):
    from geometry_msgs.msg import PointStamped
    from ik_core import load_urdf
    import rclpy
    from rclpy.qos import QoSProfile, ReliabilityPolicy

    node_name, stamp = argv[0], int(argv[1])
    period = 1.0 / float(argv[2]) if len(argv) > 2 else 0.002
    chain = load_urdf(REPO / 'urdf' / 'custom_3R_new.urdf')
    rclpy.init()
    node = rclpy.create_node(f'target_publisher_{stamp}')
    pub = node.create_publisher(
        PointStamped,
        f'/{node_name}/target',
        QoSProfile(depth=100, reliability=ReliabilityPolicy.RELIABLE),
    )
    while pub.get_subscription_count() == 0:
        time.sleep(0.01)
    print('publishing', flush=True)
    while True:
        msg = PointStamped()
        msg.header.stamp.sec = stamp
        msg.point.x, msg.point.y, msg.point.z = (float(v) for v in target_of(chain, stamp))
        pub.publish(msg)
        stamp += 1
        time.sleep(period)


if __name__ == '__main__':
    main(sys.argv[1:])
