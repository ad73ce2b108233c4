# Thesis 2.4 scenario (a) as a scenario file: the same start and goal for every task, three
# obstacles moving at random between tasks (kept clear of the start and goal).
name: thesis_a
robot:
  urdf: ../../../data/human_gazebo/humanSubject01_48dof.urdf
  base_pose: {position: [0, 0, 0.94]}
  group: {name: right_arm, chain: {first_joint: jRightC7Shoulder_rotx, last_joint: jRightWrist_rotz}}
  fixed_posture: {jLeftShoulder_rotx: -1.35}
collision: {self_collision_samples: 2000}
obstacles:
  - {name: ball_1, sphere: {radius: 0.08}, pose: {position: [0.35, -0.30, 1.20]}}
  - {name: ball_2, sphere: {radius: 0.08}, pose: {position: [0.35, -0.10, 1.40]}}
  - {name: box_1,  box: [0.1, 0.1, 0.1],   pose: {position: [0.30, -0.40, 1.00]}}
tasks:
  count: 200
  start: {kind: config, values: {jRightShoulder_rotx: 1.35, jRightElbow_rotz: 0.6}}
  goal:  {kind: config, values: {jRightShoulder_rotz: 1.2, jRightElbow_rotz: 0.3}}
  obstacle_motion:
    - {obstacles: [ball_1], translation: {x: [-0.1, 0.1], y: [-0.1, 0.1], z: [-0.1, 0.1]}, keep_free: [start, goal]}
    - {obstacles: [ball_2], translation: {x: [-0.1, 0.1], y: [-0.1, 0.1], z: [-0.1, 0.1]}, keep_free: [start, goal]}
    - {obstacles: [box_1],  translation: {x: [-0.1, 0.1], y: [-0.1, 0.1], z: [-0.1, 0.1]}, yaw: [-3.14, 3.14], keep_free: [start, goal]}
