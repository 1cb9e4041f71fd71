"""
Launch ik_node on machines with ROS 2 launch (``ros2 launch ik_node ik_node.launch.py``).

    ros2 launch ik_node ik_node.launch.py urdf_path:=/path/to/robot.urdf tip_link:=tool0
    ros2 launch ik_node ik_node.launch.py robot_description_topic:=/robot_description
    ros2 launch ik_node ik_node.launch.py params_file:=/path/to/my_params.yaml solver:=pieper

Arguments: ``params_file`` (default the package's ``config/ik_node.yaml``; empty: none) and
``urdf_path``, ``tip_link``, ``robot_description_topic``, ``solver``.  Those four are empty by
default, and an empty one is not passed: the node then takes the params file's value, else its
own default (the package's ``urdf/custom_3R_new.urdf``, the end of the arm, no topic, ``auto``).
A value given overrides the params file's.  A robot description as URDF text goes in a params
file (``robot_description: |`` and the text below it) or comes on ``robot_description_topic``;
a ``-p robot_description:="$(cat robot.urdf)"`` argument dies inside rcl's argument parser.
"""

import os

from ament_index_python.packages import get_package_share_directory
from launch import LaunchDescription
from launch.actions import DeclareLaunchArgument, OpaqueFunction
from launch.substitutions import LaunchConfiguration
from launch_ros.actions import Node

# the node parameters a launch argument of the same name sets, when given
OVERRIDES = {
    'urdf_path': "robot file (URDF); empty: the params file's, else the package's default robot",
    'tip_link': "the chain's last link; empty: the params file's, else the end of the arm",
    'robot_description_topic': (
        'a std_msgs/String topic of URDF text (transient local) the robot comes from; '
        "empty: the params file's, else off"
    ),
    'solver': (
        'auto | pieper | paden_kahan | dual_quaternion | cga | general; '
        "empty: the params file's, else auto"
    ),
}


def node_parameters(params_file, arguments):
    """
    Return the ``parameters`` list of the node: the params file, then the arguments given.

    ``params_file``: a path, or empty for none.  ``arguments``: {name: value} of
    :data:`OVERRIDES`; the empty ones are left out, so that they do not mask the file's.
    """
    given = {name: value for name, value in arguments.items() if value}
    return ([params_file] if params_file else []) + ([given] if given else [])


def _node(context):
    arguments = {name: LaunchConfiguration(name).perform(context) for name in OVERRIDES}
    params_file = LaunchConfiguration('params_file').perform(context)
    return [
        Node(
            package='ik_node',
            executable='ik_node',
            name='ik_node',
            parameters=node_parameters(params_file, arguments),
            output='screen',
        )
    ]


def generate_launch_description():
    """Declare the launch arguments and the node built from them."""
    default_params = os.path.join(
        get_package_share_directory('ik_node'), 'config', 'ik_node.yaml'
    )
    return LaunchDescription(
        [
            DeclareLaunchArgument(
                'params_file',
                default_value=default_params,
                description='a ros2 params file for the node; empty: none',
            ),
            *(
                DeclareLaunchArgument(name, default_value='', description=text)
                for name, text in OVERRIDES.items()
            ),
            OpaqueFunction(function=_node),
        ]
    )
