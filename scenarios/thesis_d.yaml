# Thesis 2.4 scenario (d), on the human-gazebo character's right arm: relocating a book already
# held in the right hand (an attached box 3 x 16 x 20 cm) to a random place on a table. The table
# (55 x 90 cm top at z = 0.95 on four legs) stands 22 cm in front of the pelvis, centred 15 cm to
# the right, with a hutch board (30 x 90 cm) at z = 1.38 over its back half on two side posts.
# On the table, three objects move at random between tasks: an upright screen (28 x 3 x 35 cm)
# between the right and the left half, a box (15 x 12 x 18 cm) at the far right and a stack of
# books (18 x 14 x 14 cm) at the back left. Each task starts where the previous one ended (task
# 0: resting posture) and its goal is a wrist target 18-22 cm above the top on the right or the
# left half (the hand passes over the box and the stack; the book's bottom 8-12 cm above the
# top), with the book upright and the fingers pointing forward (within 1 rad), solved by
# IK: going from one half to the other the book must pass over or in front of the screen, under
# the hutch. The table shifts by up to 3/5 cm and turns by up to 0.08 rad; the screen moves up to
# 8 cm and turns up to 0.3 rad, the box and the stack up to 15 cm and 0.5 rad (all redrawn until
# clear of the start).
#
# Units: metres and radians. World frame: x forward (the character faces +x), y to its left,
# z up; the feet stand on z = 0. Frame 'table': front-bottom-centre of the table, x pointing
# away from the character. The three objects on the table are placed in the world (so that a
# table motion checked against the start does not carry them); their translations are along the
# table's axes. Format: docs/scenarios.md.
name: thesis_d
description: >-
  thesis 2.4 (d): relocating a held book on a cluttered table that moves between tasks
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
  table: {position: [0.22, -0.15, 0.0]}   # front-bottom-centre; x points away from the character

obstacles:
  - {name: top,     frame: table, box: [0.55, 0.90, 0.03], pose: {position: [0.275,  0.0,  0.935]}}
  - {name: leg_fr,  frame: table, box: [0.04, 0.04, 0.92], pose: {position: [0.03,  -0.42, 0.46]}}
  - {name: leg_fl,  frame: table, box: [0.04, 0.04, 0.92], pose: {position: [0.03,   0.42, 0.46]}}
  - {name: leg_br,  frame: table, box: [0.04, 0.04, 0.92], pose: {position: [0.52,  -0.42, 0.46]}}
  - {name: leg_bl,  frame: table, box: [0.04, 0.04, 0.92], pose: {position: [0.52,   0.42, 0.46]}}
  - {name: hutch,   frame: table, box: [0.30, 0.90, 0.02], pose: {position: [0.40,   0.0,  1.38]}}
  - {name: post_r,  frame: table, box: [0.30, 0.02, 0.42], pose: {position: [0.40,  -0.44, 1.165]}}
  - {name: post_l,  frame: table, box: [0.30, 0.02, 0.42], pose: {position: [0.40,   0.44, 1.165]}}
  # On the table (world poses: the table's origin is at (0.22, -0.15, 0)).
  - {name: screen,  box: [0.28, 0.03, 0.35], pose: {position: [0.44, -0.20, 1.125]}}
  - {name: box_r,   box: [0.15, 0.12, 0.18], pose: {position: [0.52, -0.51, 1.04]}}
  - {name: stack_l, box: [0.18, 0.14, 0.14], pose: {position: [0.52,  0.13, 1.02]}}

tasks:
  count: 200              # thesis 2.4: 200 consecutive tasks
  start:
    kind: previous_goal   # the book is where the last task put it
    first: {kind: config, values: {jRightShoulder_rotx: 1.35, jRightElbow_rotz: 0.6}}
  goal:
    kind: choice          # the right or the left half of the table, then a wrist target there
    options:
      - {kind: ee_target, frame: table, position: {min: [0.05, -0.30, 1.13], max: [0.25, -0.12, 1.17]},
         orientation: {rpy: [0, 0, 1.5708]}, orientation_tolerance: 1.0, max_attempts: 2000}
      - {kind: ee_target, frame: table, position: {min: [0.05,  0.04, 1.13], max: [0.25,  0.22, 1.17]},
         orientation: {rpy: [0, 0, 1.5708]}, orientation_tolerance: 1.0, max_attempts: 2000}
  obstacle_motion:
    - {frame: table, translation: {x: [-0.03, 0.03], y: [-0.05, 0.05]}, yaw: [-0.08, 0.08], keep_free: [start], max_attempts: 1000}
    - {obstacles: [screen], translation_frame: table, translation: {x: [-0.04, 0.08], y: [-0.04, 0.04]}, yaw: [-0.3, 0.3], keep_free: [start], max_attempts: 1000}
    - {obstacles: [box_r], translation_frame: table, translation: {x: [-0.05, 0.15], y: [-0.08, 0.08]}, yaw: [-0.5, 0.5], keep_free: [start], max_attempts: 1000}
    - {obstacles: [stack_l], translation_frame: table, translation: {x: [-0.05, 0.15], y: [-0.08, 0.08]}, yaw: [-0.5, 0.5], keep_free: [start], max_attempts: 1000}

# AGP settings tuned for this scene (the keys of agp bench --agp; docs/scenarios.md). At the
# library default (2) no example of this scene is ever close enough; docs/benchmarks.md's
# threshold block sweeps the threshold on every thesis scene and docs/agp.md reads the sweep.
# Guided tasks are stored from a quarter of the threshold on (default half): at half, the
# database held about ten tasks after 200 and most queries took examples 5-8 away (over seeds
# 1-8, AGP's checks per task over RRT-Connect's 0.86 -> 0.78, docs/agp.md).
agp:
  max_distance: 16
  guided_insert_fraction: 0.25
