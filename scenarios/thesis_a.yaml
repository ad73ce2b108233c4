# Thesis 2.4 scenario (a), on the human-gazebo character's right arm (8 revolute joints, clavicle
# to wrist): a single query -- every task has the same start (resting: upper arm down, elbow
# bent, wrist beside the hip at about (0.13, -0.26, 0.93)) and the same goal (arm stretched
# forward at shoulder height, wrist at about (0.47, -0.27, 1.37)) -- in an environment cluttered
# by three obstacles that move at random between tasks: a floor plate (50 x 60 cm, 2 cm thick)
# at z = 1.15 under the goal and between it and the start, a roof plate of the same size at
# z = 1.52 above the goal, and an upright side plate (60 x 70 cm) at y = -0.55 closing the slot
# on the outside. The wrist reaches the goal only by passing round the near edge of the floor
# plate, close to the chest. The plates translate by up to 5-10 cm (the roof also turns by up to
# 0.3 rad) and are redrawn until clear of the start and the goal.
#
# Units: metres and radians. World frame: x forward (the character faces +x), y to its left,
# z up; the feet stand on z = 0. Obstacle poses are box centres in the world. Format:
# docs/scenarios.md.
name: thesis_a
description: >-
  thesis 2.4 (a): same start and goal for every task, three plates moving at random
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
  - {name: plate, box: [0.50, 0.60, 0.02], pose: {position: [0.40, -0.25, 1.15]}}
  - {name: side,  box: [0.60, 0.02, 0.70], pose: {position: [0.30, -0.55, 1.25]}}
  - {name: roof,  box: [0.50, 0.60, 0.02], pose: {position: [0.40, -0.25, 1.52]}}

tasks:
  count: 200              # thesis 2.4: 200 consecutive tasks
  start:
    kind: config          # resting: upper arm down, elbow bent, hand beside the hip
    values: {jRightShoulder_rotx: 1.35, jRightElbow_rotz: 0.6}
  goal:
    kind: config          # arm forward at shoulder height, between the plates
    values: {jRightShoulder_rotz: 1.2, jRightElbow_rotz: 0.3}
  obstacle_motion:
    - {obstacles: [plate], translation: {x: [-0.05, 0.05], y: [-0.08, 0.08], z: [-0.05, 0.05]}, keep_free: [start, goal]}
    - {obstacles: [side], translation: {x: [-0.10, 0.10], y: [-0.05, 0.05], z: [-0.10, 0.10]}, keep_free: [start, goal]}
    - {obstacles: [roof], translation: {x: [-0.05, 0.05], y: [-0.08, 0.08], z: [-0.04, 0.04]}, yaw: [-0.3, 0.3], keep_free: [start, goal]}
