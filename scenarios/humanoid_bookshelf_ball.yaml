# humanoid_bookshelf.yaml with the ball-joint model (thesis 2.3.1: 3-DoF joints as quaternion
# joints). The right arm is the clavicle (revolute), the shoulder (one ball joint with
# swing-twist limits), the elbow (2 revolute) and the wrist (2 revolute). Everything else is the
# same as in humanoid_bookshelf.yaml: the 22-box bookshelf in front of the character that moves
# between tasks, the resting start, goals inside two compartments (IK) or free in front.
#
# Units: metres and radians. World frame: x forward (the character faces +x), y to its left,
# z up; the feet stand on z = 0. Format: docs/scenarios.md.
name: humanoid_bookshelf_ball
description: >-
  human-gazebo right arm (ball shoulder) reaching into a 22-box bookshelf that moves between tasks
seed: 1

robot:
  urdf: ../data/human_gazebo/humanSubject01_48dof.urdf
  merge_ball_joints: true    # 3-DoF joints as quaternion (ball) joints, thesis 2.3.1
  base_pose: {position: [0.0, 0.0, 0.94]}   # pelvis height that puts the soles on z = 0
  group:
    name: right_arm
    chain: {first_joint: jRightC7Shoulder_rotx, last_joint: jRightWrist_rotz}
  end_effector: {link: RightHand, name: right_wrist}   # thesis 2.3.2: the right wrist
  fixed_posture:            # the rest of the body: standing, left arm down
    jLeftShoulder_rotx: -1.35
    jLeftElbow_rotz: -0.3

collision:
  max_sphere_excess: 0.01
  edge_resolution: 0.05
  self_collision: true
  self_collision_samples: 10000
  seed: 0

frames:
  # Front-bottom-centre of the shelf; x points into it, away from the character.
  bookshelf: {position: [0.26, -0.15, 0.0]}

obstacles:
  - {name: side_right, frame: bookshelf, box: [0.32, 0.02, 1.90], pose: {position: [0.16, -0.41, 0.95]}}
  - {name: side_left,  frame: bookshelf, box: [0.32, 0.02, 1.90], pose: {position: [0.16,  0.41, 0.95]}}
  - {name: back,       frame: bookshelf, box: [0.02, 0.84, 1.90], pose: {position: [0.33, 0.0, 0.95]}}
  - {name: top,        frame: bookshelf, box: [0.34, 0.84, 0.02], pose: {position: [0.16, 0.0, 1.91]}}
  - {name: board_0,    frame: bookshelf, box: [0.32, 0.80, 0.02], pose: {position: [0.16, 0.0, 0.40]}}
  - {name: board_1,    frame: bookshelf, box: [0.32, 0.80, 0.02], pose: {position: [0.16, 0.0, 0.75]}}
  - {name: board_2,    frame: bookshelf, box: [0.32, 0.80, 0.02], pose: {position: [0.16, 0.0, 1.05]}}
  - {name: board_3,    frame: bookshelf, box: [0.32, 0.80, 0.02], pose: {position: [0.16, 0.0, 1.35]}}
  - {name: board_4,    frame: bookshelf, box: [0.32, 0.80, 0.02], pose: {position: [0.16, 0.0, 1.65]}}
  - {name: divider,    frame: bookshelf, box: [0.30, 0.02, 0.28], pose: {position: [0.17, 0.0, 0.90]}}
  # Books standing upright (20 cm deep, 4 cm thick, 22 cm tall), set back 10 cm from the front.
  - {name: book_1a, frame: bookshelf, box: [0.20, 0.04, 0.22], pose: {position: [0.20, -0.35, 0.87]}}
  - {name: book_1b, frame: bookshelf, box: [0.20, 0.04, 0.22], pose: {position: [0.20,  0.35, 0.87]}}
  - {name: book_2a, frame: bookshelf, box: [0.20, 0.04, 0.22], pose: {position: [0.20, -0.37, 1.17]}}
  - {name: book_2b, frame: bookshelf, box: [0.20, 0.04, 0.22], pose: {position: [0.20, -0.32, 1.17]}}
  - {name: book_2c, frame: bookshelf, box: [0.20, 0.04, 0.22], pose: {position: [0.20, -0.27, 1.17]}}
  - {name: book_2d, frame: bookshelf, box: [0.20, 0.04, 0.22], pose: {position: [0.20,  0.27, 1.17]}}
  - {name: book_2e, frame: bookshelf, box: [0.20, 0.04, 0.22], pose: {position: [0.20,  0.32, 1.17]}}
  - {name: book_2f, frame: bookshelf, box: [0.20, 0.04, 0.22], pose: {position: [0.20,  0.37, 1.17]}}
  - {name: book_3a, frame: bookshelf, box: [0.20, 0.04, 0.22], pose: {position: [0.20, -0.37, 1.47]}}
  - {name: book_3b, frame: bookshelf, box: [0.20, 0.04, 0.22], pose: {position: [0.20, -0.32, 1.47]}}
  - {name: book_3c, frame: bookshelf, box: [0.20, 0.04, 0.22], pose: {position: [0.20,  0.32, 1.47]}}
  - {name: book_3d, frame: bookshelf, box: [0.20, 0.04, 0.22], pose: {position: [0.20,  0.37, 1.47]}}

tasks:
  count: 200              # thesis 2.4: 200 consecutive tasks
  start:
    kind: config          # resting: upper arm down, elbow bent, hand beside the hip
    values: {jRightShoulder_rotx: 1.35, jRightElbow_rotz: 0.6}
  goal:
    kind: choice
    weights: [2, 2, 1]
    options:
      - kind: ee_target   # wrist inside the compartment between board_2 and board_3
        frame: bookshelf
        position: {min: [0.03, -0.15, 1.15], max: [0.10, 0.15, 1.25]}
        max_attempts: 200
      - kind: ee_target   # wrist inside the compartment between board_3 and board_4
        frame: bookshelf
        position: {min: [0.03, -0.15, 1.45], max: [0.10, 0.15, 1.55]}
        max_attempts: 200
      - kind: random_free # anywhere free with the wrist in front of the shelf
        ee_region: {min: [0.05, -0.45, 0.85], max: [0.22, 0.05, 1.55]}
        max_attempts: 20000
  obstacle_motion:
    - frame: bookshelf    # the whole shelf (and every book on it)
      translation: {x: [-0.03, 0.03], y: [-0.05, 0.05]}
      yaw: [-0.08, 0.08]
      keep_free: [start]
    - obstacles: [book_2a, book_2b, book_2c]
      translation_frame: bookshelf
      translation: {y: [0.0, 0.06]}
      keep_free: [start]
    - obstacles: [book_3c, book_3d]
      translation_frame: bookshelf
      translation: {y: [-0.06, 0.0]}
      keep_free: [start]
