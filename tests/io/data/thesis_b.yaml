# Thesis 2.4 scenario (b): start and goal drawn free on either side of a narrow passage (a
# window in a wall to the character's right), static environment.
name: thesis_b
robot:
  urdf: ../../../data/human_gazebo/humanSubject01_48dof.urdf
  base_pose: {position: [0, 0, 0.94]}
  group: {name: right_arm, chain: {first_joint: jRightC7Shoulder_rotx, last_joint: jRightWrist_rotz}}
  fixed_posture: {jLeftShoulder_rotx: -1.35}
collision: {self_collision_samples: 2000}
frames:
  wall: {position: [0.0, -0.42, 0.0]}   # a plate in the x-z plane, 2 cm thick
obstacles:   # around a window x in [0.25, 0.40], z in [1.25, 1.45]
  - {name: wall_back,  frame: wall, box: [0.15, 0.02, 1.0], pose: {position: [0.175, 0, 1.30]}}
  - {name: wall_front, frame: wall, box: [0.30, 0.02, 1.0], pose: {position: [0.55, 0, 1.30]}}
  - {name: wall_below, frame: wall, box: [0.15, 0.02, 0.45], pose: {position: [0.325, 0, 1.025]}}
  - {name: wall_above, frame: wall, box: [0.15, 0.02, 0.35], pose: {position: [0.325, 0, 1.625]}}
tasks:
  count: 200
  start: {kind: random_free, ee_region: {frame: wall, min: [0.1, -0.35, 0.9], max: [0.6, -0.05, 1.7]}}
  goal:  {kind: random_free, ee_region: {frame: wall, min: [0.1, 0.05, 0.9], max: [0.6, 0.35, 1.7]}}
