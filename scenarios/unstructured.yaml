# Tasks that share no structure, on the human-gazebo character's right arm: four obstacles -- a
# horizontal plate (30 x 30 x 3 cm), an upright plate (25 x 3 x 40 cm), a cube (15 cm) and a
# ball (radius 9 cm) -- all nominally at (0.40, -0.25, 1.25) in front of the right shoulder, are
# thrown anew over the whole reachable workspace for every task (x in [0.35, 0.65], y in
# [-0.65, 0.10], z in [0.85, 1.70] for their centres, boxes at any yaw; they may overlap), and
# start and goal are random free postures with the wrist anywhere in x in [0, 0.65], y in
# [-0.75, 0.25], z in [0.80, 1.85]. Nothing carries over from one task to the next: the sequence
# shows what experience reuse costs when experience does not help.
#
# Units: metres and radians. World frame: x forward (the character faces +x), y to its left,
# z up; the feet stand on z = 0. Obstacle poses are centres in the world. Format:
# docs/scenarios.md.
name: unstructured
description: >-
  no shared structure: obstacles, start and goal drawn anew over the whole workspace every task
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

obstacles:
  - {name: plate_h, box: [0.30, 0.30, 0.03], pose: {position: [0.40, -0.25, 1.25]}}
  - {name: plate_v, box: [0.25, 0.03, 0.40], pose: {position: [0.40, -0.25, 1.25]}}
  - {name: cube,    box: [0.15, 0.15, 0.15], pose: {position: [0.40, -0.25, 1.25]}}
  - {name: ball,    sphere: {radius: 0.09},  pose: {position: [0.40, -0.25, 1.25]}}

tasks:
  count: 200
  start:
    kind: random_free
    ee_region: {min: [0.0, -0.75, 0.80], max: [0.65, 0.25, 1.85]}
    max_attempts: 100000
  goal:
    kind: random_free
    ee_region: {min: [0.0, -0.75, 0.80], max: [0.65, 0.25, 1.85]}
    max_attempts: 100000
  obstacle_motion:        # x >= 0.35 keeps them off the torso (a fixed link)
    - {obstacles: [plate_h], translation: {x: [-0.05, 0.25], y: [-0.40, 0.35], z: [-0.40, 0.45]}, yaw: [-3.1416, 3.1416]}
    - {obstacles: [plate_v], translation: {x: [-0.05, 0.25], y: [-0.40, 0.35], z: [-0.40, 0.45]}, yaw: [-3.1416, 3.1416]}
    - {obstacles: [cube],    translation: {x: [-0.05, 0.25], y: [-0.40, 0.35], z: [-0.40, 0.45]}, yaw: [-3.1416, 3.1416]}
    - {obstacles: [ball],    translation: {x: [-0.05, 0.25], y: [-0.40, 0.35], z: [-0.40, 0.45]}}
