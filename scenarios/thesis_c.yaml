# Thesis 2.4 scenario (c), on the human-gazebo character's right arm: relocating a book already
# held in the right hand (an attached box 3 x 16 x 20 cm) to a random place on a bookshelf that
# moves between tasks. The shelf stands 28 cm in front of the pelvis, centred 28 cm to the
# right: 74 cm wide, 32 cm deep, two sides, a back and four boards at z = 0.90, 1.26, 1.62 and
# 1.98 (three compartments 34 cm tall), a divider splitting the middle compartment, and six
# books (20 x 4 x 22 cm) standing at the outer ends of the compartments. Each task starts where
# the previous one ended (task 0: resting posture) and its goal is a wrist target, drawn in one
# of the four (sub)compartments (in the left half of the middle compartment only 6-13 cm left of
# the divider: farther left the right hand cannot point straight in at shoulder height, and its
# 11 cm wide palm must clear the divider and the book slid in), with the book upright and the
# fingers pointing into the shelf (within 1 rad), solved by IK: the book must come out of one
# compartment and go into another.
# Between tasks the shelf shifts by up to 3/5 cm and turns by up to 0.08 rad, and the books
# slide up to 8 cm towards the middle (redrawn until clear of the start).
#
# Units: metres and radians. World frame: x forward (the character faces +x), y to its left,
# z up; the feet stand on z = 0. Frame 'shelf': front-bottom-centre of the shelf, x pointing into
# it. Format: docs/scenarios.md.
name: thesis_c
description: >-
  thesis 2.4 (c): relocating a held book between the compartments of a moving bookshelf
seed: 1

robot:
  urdf: ../data/human_gazebo/humanSubject01_48dof.urdf
  merge_ball_joints: false
  base_pose: {position: [0.0, 0.0, 0.94]}   # pelvis height that puts the soles on z = 0
  group:
    name: right_arm
    chain: {first_joint: jRightC7Shoulder_rotx, last_joint: jRightWrist_rotz}
  end_effector: {link: RightHand, name: right_wrist}   # thesis 2.3.2: the right wrist
  fixed_posture:            # the rest of the body: standing, left arm down
    jLeftShoulder_rotx: -1.35
    jLeftElbow_rotz: -0.3
  attached:                 # the book held in the right hand (thesis 2.4 (c), (d))
    name: book
    link: RightHand
    box: [0.03, 0.16, 0.20]   # 3 cm thick, 16 cm along the fingers, 20 cm tall
    pose: {position: [0.0, -0.10, 0.0]}

frames:
  shelf: {position: [0.28, -0.28, 0.0]}   # front-bottom-centre; x points into the shelf

obstacles:
  - {name: side_right, frame: shelf, box: [0.30, 0.02, 1.10], pose: {position: [0.15, -0.36, 1.44]}}
  - {name: side_left,  frame: shelf, box: [0.30, 0.02, 1.10], pose: {position: [0.15,  0.36, 1.44]}}
  - {name: back,       frame: shelf, box: [0.02, 0.74, 1.10], pose: {position: [0.31,  0.0,  1.44]}}
  - {name: board_0,    frame: shelf, box: [0.30, 0.70, 0.02], pose: {position: [0.15,  0.0,  0.90]}}
  - {name: board_1,    frame: shelf, box: [0.30, 0.70, 0.02], pose: {position: [0.15,  0.0,  1.26]}}
  - {name: board_2,    frame: shelf, box: [0.30, 0.70, 0.02], pose: {position: [0.15,  0.0,  1.62]}}
  - {name: board_3,    frame: shelf, box: [0.30, 0.70, 0.02], pose: {position: [0.15,  0.0,  1.98]}}
  - {name: divider,    frame: shelf, box: [0.30, 0.02, 0.34], pose: {position: [0.15,  0.0,  1.44]}}
  - {name: book_0a, frame: shelf, box: [0.20, 0.04, 0.22], pose: {position: [0.20, -0.30, 1.02]}}
  - {name: book_0b, frame: shelf, box: [0.20, 0.04, 0.22], pose: {position: [0.20,  0.30, 1.02]}}
  - {name: book_1a, frame: shelf, box: [0.20, 0.04, 0.22], pose: {position: [0.20, -0.30, 1.38]}}
  - {name: book_1b, frame: shelf, box: [0.20, 0.04, 0.22], pose: {position: [0.20,  0.30, 1.38]}}
  - {name: book_2a, frame: shelf, box: [0.20, 0.04, 0.22], pose: {position: [0.20, -0.30, 1.74]}}
  - {name: book_2b, frame: shelf, box: [0.20, 0.04, 0.22], pose: {position: [0.20,  0.30, 1.74]}}

tasks:
  count: 200              # thesis 2.4: 200 consecutive tasks
  start:
    kind: previous_goal   # the book is where the last task put it
    first: {kind: config, values: {jRightShoulder_rotx: 1.35, jRightElbow_rotz: 0.6}}
  goal:
    kind: choice          # one of the four (sub)compartments, then a wrist target in it
    options:
      - {kind: ee_target, frame: shelf, position: {min: [0.0, -0.20, 1.04], max: [0.08,  0.20, 1.12]},
         orientation: {rpy: [0, 0, 1.5708]}, orientation_tolerance: 1.0, max_attempts: 2000}
      - {kind: ee_target, frame: shelf, position: {min: [0.0, -0.25, 1.40], max: [0.08, -0.08, 1.48]},
         orientation: {rpy: [0, 0, 1.5708]}, orientation_tolerance: 1.0, max_attempts: 2000}
      - {kind: ee_target, frame: shelf, position: {min: [0.0,  0.06, 1.40], max: [0.08,  0.13, 1.48]},
         orientation: {rpy: [0, 0, 1.5708]}, orientation_tolerance: 1.0, max_attempts: 20000}
      - {kind: ee_target, frame: shelf, position: {min: [0.0, -0.20, 1.76], max: [0.08,  0.20, 1.84]},
         orientation: {rpy: [0, 0, 1.5708]}, orientation_tolerance: 1.0, max_attempts: 2000}
  obstacle_motion:
    - {frame: shelf, translation: {x: [-0.03, 0.03], y: [-0.05, 0.05]}, yaw: [-0.08, 0.08], keep_free: [start], max_attempts: 1000}
    - {obstacles: [book_0a, book_1a, book_2a], translation_frame: shelf, translation: {y: [0.0, 0.08]}, keep_free: [start], max_attempts: 100000}
    - {obstacles: [book_0b, book_1b, book_2b], translation_frame: shelf, translation: {y: [-0.08, 0.0]}, keep_free: [start], max_attempts: 100000}

# AGP settings tuned for this scene (the keys of agp bench --agp; docs/scenarios.md). The
# similarity threshold is the one setting worth tuning per scene: docs/benchmarks.md's
# threshold block sweeps it on every thesis scene and docs/agp.md reads the sweep. Here the
# obstacle term also weighs less (h2 1 per metre, default 4): the shelf's many boards and
# books all move a few centimetres between tasks, and at h2 4 their term outweighed the
# configuration distances, so that a task into one half of a compartment took examples that
# went into the other (over seeds 1-5, AGP / RRT-Connect total time 0.82 -> 0.63, docs/agp.md).
# Six examples instead of three: a tree that gives up one example's attractors has more left to
# try before it is plain RRT-Connect, which pays on this shelf's long tasks (docs/agp.md: lower
# expected checks on each of seeds 1-3; not on thesis_d).
agp:
  max_distance: 8
  h2: 1
  max_examples: 6
