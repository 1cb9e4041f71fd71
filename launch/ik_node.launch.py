"""Launch ik_node with the package's default parameters (on machines with ROS launch)."""

import os

from ament_index_python.packages import get_package_share_directory
from launch import LaunchDescription
from launch_ros.actions import Node


def generate_launch_description():
    params = os.path.join(get_package_share_directory('ik_node'), 'config', 'ik_node.yaml')
    return LaunchDescription([
        Node(package='ik_node', executable='ik_node', name='ik_node', parameters=[params],
             output='screen'),
    ])
