# Thesis 2.4 scenario (b), on the human-gazebo character's right arm: dynamic queries in a
# static environment on both sides of a narrow passage. An upright wall 2 cm thick in the plane
# y = -0.42 (the character's right, 26 cm beside the shoulder), from x = -0.60 (behind the back)
# to x = 0.80 and from z = 0.50 to z = 2.10, so the arm cannot go round it; the only opening is
# a window 20 cm wide (x in [0.20, 0.40]) and 24 cm tall (z in [1.23, 1.47]). Every task draws
# a random free start with the wrist beyond the wall (y < -0.47: the forearm threaded through
# the window) and a random free goal with the wrist on the character's side (y > -0.37, in front
# of the body): the path must pass the window, a region uniform sampling rarely lands in.
#
# Units: metres and radians. World frame: x forward (the character faces +x), y to its left,
# z up; the feet stand on z = 0. Frame 'wall': the wall's mid-plane, axes parallel to the world.
# Format: docs/scenarios.md.
name: thesis_b
description: >-
  thesis 2.4 (b): random start and goal on both sides of a window in a wall, static environment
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

frames:
  wall: {position: [0.0, -0.42, 0.0]}   # mid-plane of the wall
obstacles:   # four plates around the window x in [0.20, 0.40], z in [1.23, 1.47]
  - {name: wall_back,  frame: wall, box: [0.80, 0.02, 1.60], pose: {position: [-0.20, 0.0, 1.300]}}
  - {name: wall_front, frame: wall, box: [0.40, 0.02, 1.60], pose: {position: [0.60, 0.0, 1.300]}}
  - {name: wall_below, frame: wall, box: [0.20, 0.02, 0.73], pose: {position: [0.30, 0.0, 0.865]}}
  - {name: wall_above, frame: wall, box: [0.20, 0.02, 0.63], pose: {position: [0.30, 0.0, 1.785]}}

tasks:
  count: 200              # thesis 2.4: 200 consecutive tasks
  start:                  # wrist beyond the wall (forearm through the window)
    kind: random_free
    ee_region: {frame: wall, min: [-0.30, -0.40, 0.80], max: [0.70, -0.05, 1.90]}
    max_attempts: 1000000
  goal:                   # wrist on the character's side of the wall, in front of the body
    kind: random_free
    ee_region: {frame: wall, min: [0.00, 0.05, 0.80], max: [0.60, 0.40, 1.80]}
    max_attempts: 1000000

# AGP settings tuned for this scene (the keys of agp bench --agp; docs/scenarios.md). The
# similarity threshold is the one setting worth tuning per scene: docs/benchmarks.md's
# threshold block sweeps it on every thesis scene and docs/agp.md reads the sweep.
agp:
  max_distance: 16
