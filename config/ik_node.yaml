# Default parameters of ik_node (ros2 --params-file format). Every value here is
# also the node's built-in default; copy this file to change them.
ik_node:
  ros__parameters:
    # The robot: unset here, so the node's defaults apply (the package's default robot, its
    # root link, the end of the arm below it). Set one of urdf_path, robot_description or
    # robot_description_topic. URDF text goes here (or on a topic), not in a
    # -p robot_description:="$(cat robot.urdf)" argument, which rcl's argument parser rejects.
    # urdf_path: /path/to/robot.urdf
    # robot_description: |            # URDF text; overrides urdf_path
    #   <robot name="my_arm"> ... </robot>
    # robot_description_topic: /robot_description  # std_msgs/String of URDF text, reloaded
    # base_link: base_link            # unset: the URDF's root link
    # tip_link: tool0                 # unset: the end of the arm below base_link (docs/robots.md)
    solver: auto             # auto | pieper | paden_kahan | dual_quaternion | cga | general (run time)
    # tool_orientation_rpy: [0.0, 0.0, 0.0]   # 6-DOF arms fed points; unset: the home orientation
    look_at_axis: [1.0, 0.0, 0.0]  # pan-tilt units: the tool axis ~/look_at points (tool frame)
    respect_joint_limits: true
    # numeric parameters outside their range are refused (at start-up the node exits 1)
    position_tolerance: 1.0e-6    # m (rad for orientations); 1e-12 to 0.01
    structure_tolerance: 1.0e-3   # relative to the robot's size; 0 to 0.1; read-only
    singular_policy: reject       # reject | representative
    partial_pose: closest         # closest | reject: poses an arm with < 6 joints cannot take
    redundancy:
      joint: ""                   # 7-DOF arms: the joint held while six are solved; empty: none
      value: current              # "current" (its latest joint_states position) or radians
    qos:
      sensor_data: false          # best-effort target subscriptions; read-only
      depth: 1000                 # history depth of subscriptions and publishers; 1 to 100000; read-only
    trajectory:
      steps: 50                   # 1 to 10000
      rate_hz: 50.0               # Hz; 0.1 to 1000
      jump_threshold: 0.17453292519943295  # rad (10 deg); 1e-6 to 2 pi
      max_poses: 20000            # longest Path solved (~2 KB per pose while solved); 1 to 1000000
    markers:
      enabled: true               # publish ~/markers (every branch as an arm, for RViz)
      max_rate_hz: 10.0           # at most this many MarkerArrays a second; 0: one per target; else 0.1 to 1000
