group_name: panda_arm
planner_id: RRTConnect
allowed_planning_time: 5
num_planning_attempts: 1
workspace_parameters:
  header: {frame_id: world}
  min_corner: [-1, -1, -1]
  max_corner: [1, 1, 1]
start_state:
  joint_state:
    name: [panda_joint1, panda_joint2, panda_joint3, panda_joint4, panda_joint5, panda_joint6, panda_joint7]
    position: [0, -0.785, 0, -2.356, 0, 1.571, 0.785]
goal_constraints:
  - name: goal
    joint_constraints:
      - {joint_name: panda_joint1, position: 0.5, tolerance_above: 0.001, tolerance_below: 0.002, weight: 1}
      - {joint_name: panda_joint2, position: -0.3}
      - {joint_name: panda_joint3, position: 0.1}
      - {joint_name: panda_joint4, position: -2.0}
      - {joint_name: panda_joint5, position: 0.2}
      - {joint_name: panda_joint6, position: 1.8}
      - {joint_name: panda_joint7, position: 0.6}
path_constraints: {name: "", joint_constraints: []}
