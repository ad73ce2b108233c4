# Thesis 2.4 scenario (c): a book held in the right hand is relocated to a random place on a
# shelf that moves between tasks; each task starts where the previous one ended.
name: thesis_c
robot:
  urdf: ../../../data/human_gazebo/humanSubject01_48dof.urdf
  base_pose: {position: [0, 0, 0.94]}
  group: {name: right_arm, chain: {first_joint: jRightC7Shoulder_rotx, last_joint: jRightWrist_rotz}}
  fixed_posture: {jLeftShoulder_rotx: -1.35}
  attached:
    name: book
    link: RightHand
    box: [0.03, 0.16, 0.20]        # held between the fingers, along the hand
    pose: {position: [0.0, -0.10, 0.0]}
collision: {self_collision_samples: 2000}
frames:
  shelf: {position: [0.30, -0.20, 0.0]}
obstacles:
  - {name: board_low,  frame: shelf, box: [0.30, 0.80, 0.02], pose: {position: [0.15, 0, 0.95]}}
  - {name: board_high, frame: shelf, box: [0.30, 0.80, 0.02], pose: {position: [0.15, 0, 1.55]}}
  - {name: back,       frame: shelf, box: [0.02, 0.80, 1.00], pose: {position: [0.31, 0, 1.25]}}
tasks:
  count: 200
  start:
    kind: previous_goal
    first: {kind: config, values: {jRightShoulder_rotx: 1.35, jRightElbow_rotz: 0.6}}
  goal:
    kind: ee_target
    frame: shelf
    position: {min: [0.0, -0.25, 1.15], max: [0.10, 0.15, 1.35]}
  obstacle_motion:
    - {frame: shelf, translation: {x: [-0.03, 0.03], y: [-0.05, 0.05]}, yaw: [-0.08, 0.08], keep_free: [start]}
