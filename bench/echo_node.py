"""
A node that answers without solving: bench/node_latency.py's baseline for rclpy and DDS.

Each PointStamped on ``~/target`` comes back at once as a JointState on ``~/joint_states`` with
the target's stamp, three zero positions and ik_node's joint names, over the QoS ik_node uses
(reliable, depth 1000), taking the messages already queued in the same callback as ik_node does
(``ik_node.node.queued_messages``).  What a round trip through it costs is what ik_node's costs
before its callback does any work.  Not a test; node_latency.py starts it with its DDS settings.

    .venv/bin/python bench/echo_node.py --ros-args -r __node:=NAME
"""

from __future__ import annotations

from geometry_msgs.msg import PointStamped
from ik_node.node import queued_messages
import rclpy
from rclpy.executors import ExternalShutdownException
from rclpy.qos import QoSProfile, ReliabilityPolicy
from sensor_msgs.msg import JointState

NAMES = ['joint1', 'joint2', 'joint3']


def main():
    rclpy.init()
    node = rclpy.create_node('echo_node')
    qos = QoSProfile(depth=1000, reliability=ReliabilityPolicy.RELIABLE)
    pub = node.create_publisher(JointState, '~/joint_states', qos)

    def echo(msg):
        for m, _ in queued_messages(node.context, sub, msg):
            out = JointState()
            out.header = m.header
            out.name = NAMES
            out.position = [0.0, 0.0, 0.0]
            pub.publish(out)

    sub = node.create_subscription(PointStamped, '~/target', echo, qos)
    try:
        rclpy.spin(node)
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    finally:
        node.destroy_node()
        rclpy.try_shutdown()


if __name__ == '__main__':
    main()
