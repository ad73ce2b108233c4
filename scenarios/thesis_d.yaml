# Thesis 2.4 scenario (d), on the human-gazebo character's right arm: relocating a book already
# held in the right hand (an attached box 3 x 16 x 20 cm) to a random place on a table. The table
# (55 x 90 cm top at z = 0.95 on four legs) stands 22 cm in front of the pelvis, centred 15 cm to
# the right, with a hutch board (30 x 90 cm) 40 cm above the top (z = 1.36) on two side posts,
# over the part of the top within the arm's reach (7-37 cm from the front edge): the wrist works
# under it. On the table, three objects move at random between tasks: an upright screen (28 x 3 x
# 35 cm) between the right and the left half, under the board and 5 cm short of it, a box (15 x
# 12 x 18 cm) at the far right and a stack of books (18 x 14 x 14 cm) at the back left. Each task
# starts where the previous one ended (task 0: resting posture) and its goal is a wrist target
# 15-19 cm above the top on the right or the left half (the book's bottom 5-9 cm above the top,
# its top 11-15 cm under the board), with the book upright and the fingers pointing forward
# (within 1 rad), solved by IK; targets whose book would meet the box or the stack are redrawn.
# Going from one half to the other the book must pass in front of the screen, under the board's
# front edge. The table shifts by up to 3/5 cm and turns by up to 0.08 rad; the screen moves up
# to 8 cm and turns up to 0.3 rad, the box and the stack up to 15 cm and 0.5 rad (all redrawn
# until clear of the start).
#
# The board was over the back half (z = 1.38) and the targets 18-22 cm above the top until
# commit 43100f6: plain RRT-Connect then needed about a quarter of (c)'s checks per task on seed
# 1 (1613 against 6585; docs/scenarios.md), where the
# thesis's RRT spent 0.73 of (c)'s time on (d) (Table 2.1); over seeds 1-5 it now needs half of
# (c)'s mean and two thirds of its median checks per task (docs/scenarios.md: the rule and the
# variants measured).
#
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
  - {name: hutch,   frame: table, box: [0.30, 0.90, 0.02], pose: {position: [0.22,   0.0,  1.36]}}
  - {name: post_r,  frame: table, box: [0.30, 0.02, 0.40], pose: {position: [0.22,  -0.44, 1.15]}}
  - {name: post_l,  frame: table, box: [0.30, 0.02, 0.40], pose: {position: [0.22,   0.44, 1.15]}}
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
      - {kind: ee_target, frame: table, position: {min: [0.05, -0.30, 1.10], max: [0.25, -0.12, 1.14]},
         orientation: {rpy: [0, 0, 1.5708]}, orientation_tolerance: 1.0, max_attempts: 20000}
      - {kind: ee_target, frame: table, position: {min: [0.05,  0.04, 1.10], max: [0.25,  0.22, 1.14]},
         orientation: {rpy: [0, 0, 1.5708]}, orientation_tolerance: 1.0, max_attempts: 20000}
  obstacle_motion:
    - {frame: table, translation: {x: [-0.03, 0.03], y: [-0.05, 0.05]}, yaw: [-0.08, 0.08], keep_free: [start], max_attempts: 1000}
    - {obstacles: [screen], translation_frame: table, translation: {x: [-0.04, 0.08], y: [-0.04, 0.04]}, yaw: [-0.3, 0.3], keep_free: [start], max_attempts: 1000}
    - {obstacles: [box_r], translation_frame: table, translation: {x: [-0.05, 0.15], y: [-0.08, 0.08]}, yaw: [-0.5, 0.5], keep_free: [start], max_attempts: 1000}
    - {obstacles: [stack_l], translation_frame: table, translation: {x: [-0.05, 0.15], y: [-0.08, 0.08]}, yaw: [-0.5, 0.5], keep_free: [start], max_attempts: 1000}

# AGP settings tuned for this scene (the keys of agp bench --agp; docs/scenarios.md). At the
# library default (2) no example of this scene is ever close enough; docs/benchmarks.md's
# threshold block sweeps the threshold on every thesis scene and docs/agp.md reads the sweep.
# Guided tasks are stored from a quarter of the threshold on (default half), chosen on the
# former geometry (docs/agp.md) and measured again on this one: expected AGP / RRT-Connect
# checks over seeds 1-5 (task_replay --replays 10) 0.63 at a quarter, 0.65 at half.
# Six examples per query (default 3): with examples taken again (recycle_iterations), expected
# checks over seeds 1-5 0.53 -> 0.48 and on seeds 6-8, not used to choose, 0.67 -> 0.57.
agp:
  max_distance: 16
  guided_insert_fraction: 0.25
  max_examples: 6
