# A PlanningScene in the newer MoveIt convention (object pose + primitive poses relative to it),
# with ROS-style map positions and orientations, a fixed frame and one multi-primitive object.
name: ros2_style
robot_model_name: panda
is_diff: false
fixed_frame_transforms:
  - header: {frame_id: world}
    child_frame_id: table
    transform:
      translation: {x: 0.5, y: 0.0, z: 0.4}
      rotation: {x: 0.0, y: 0.0, z: 0.7071067811865476, w: 0.7071067811865476}
robot_state:
  joint_state:
    header: {frame_id: ""}
    name: [panda_joint1, panda_joint2]
    position: [0.1, -0.2]
  multi_dof_joint_state:
    joint_names: [virtual_joint]
    transforms:
      - translation: [0.0, 0.0, 0.1]
        rotation: [0, 0, 0, 1]
allowed_collision_matrix:
  entry_names: [a, b, c]
  entry_values:
    - enabled: [false, true, false]
    - enabled: [true, false, true]
    - enabled: [false, true, false]
world:
  collision_objects:
    - header: {frame_id: table}
      id: tray
      pose:
        position: {x: 0.1, y: 0.2, z: 0.0}
        orientation: {x: 0.0, y: 0.0, z: 0.3826834323650898, w: 0.9238795325112867}
      primitives:
        - type: box
          dimensions: [0.4, 0.3, 0.02]
        - type: cylinder
          dimensions: [0.1, 0.02]
        - type: sphere
          dimensions: [0.05]
      primitive_poses:
        - position: {x: 0.0, y: 0.0, z: 0.01}
          orientation: {x: 0.0, y: 0.0, z: 0.0, w: 1.0}
        - position: {x: 0.1, y: -0.05, z: 0.07}
          orientation: {x: 0.0, y: 0.0, z: 0.0, w: 0.0}
        - position: {x: -0.1, y: 0.05, z: 0.07}
      operation: 0
    - id: post
      primitives:
        - type: 3
          dimensions: [1.0, 0.05]
      primitive_poses:
        - position: [-0.3, 0.4, 0.5]
          orientation: [0, 0, 0, 1]
