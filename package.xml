<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>ik_node</name>
  <version>0.1.0</version>
  <description>Analytic inverse kinematics of serial revolute arms (every solution branch, no initial guess, no iteration) and a ROS 2 node that serves it.</description>
  <maintainer email="ik_node@example.com">ik_node developers</maintainer>
  <license>Apache-2.0</license>

  <exec_depend>rclpy</exec_depend>
  <exec_depend>geometry_msgs</exec_depend>
  <exec_depend>sensor_msgs</exec_depend>
  <exec_depend>trajectory_msgs</exec_depend>
  <exec_depend>nav_msgs</exec_depend>
  <exec_depend>diagnostic_msgs</exec_depend>
  <exec_depend>visualization_msgs</exec_depend>
  <exec_depend>std_msgs</exec_depend>
  <!-- launch/ik_node.launch.py (ros2 launch ik_node ik_node.launch.py) -->
  <exec_depend>ament_index_python</exec_depend>
  <exec_depend>launch</exec_depend>
  <exec_depend>launch_ros</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
  <!-- the compiled kernels of ik_core; scipy provides the LAPACK that numba's np.linalg calls -->
  <exec_depend>python3-numba</exec_depend>
  <exec_depend>python3-scipy</exec_depend>
  <!-- the PNG pictures (python -m ik_core plot ..., the make-run demo) -->
  <exec_depend>python3-matplotlib</exec_depend>
  <!-- reachability maps (python -m ik_core reach): dask.distributed -->
  <exec_depend>python3-distributed</exec_depend>
  <!-- URDF reading (ik_core.model.urdf_model: yourdfpy's model; lxml parses the XML); yourdfpy
       is on PyPI only: rosdep's pip key -->
  <exec_depend>python3-lxml</exec_depend>
  <exec_depend>python3-yourdfpy-pip</exec_depend>

  <test_depend>python3-pytest</test_depend>
  <test_depend>python3-pytest-xdist</test_depend>
  <test_depend>python3-hypothesis</test_depend>
  <!-- the test that builds this package with colcon build in a scratch workspace -->
  <test_depend>python3-colcon-common-extensions</test_depend>
  <!-- test_flake8.py and test_pep257.py: ROS's own linters with their default configuration -->
  <test_depend>ament_flake8</test_depend>
  <test_depend>ament_pep257</test_depend>

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
