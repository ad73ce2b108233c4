# The Franka Emika Panda (spherized model, data/panda) in MotionBenchMaker's bookshelf_tall
# family (Chamzas et al., RA-L 2022): ten problems shipped in data/mbm/bookshelf_tall (see its
# README for the source and license). Task i is problem i mod 10: the obstacles of
# sceneNNNN.yaml (a tall four-board bookshelf and nine cans, 15 primitives, placed and turned at
# random) and the start state and joint-space goal of requestNNNN.yaml. Format:
# docs/scenarios.md.
name: panda_bookshelf_tall
description: >-
  Panda reaching into a MotionBenchMaker bookshelf_tall scene (problems 0001-0010)
seed: 1

robot:
  urdf: ../data/panda/panda_spherized.urdf
  srdf: ../data/panda/panda.srdf     # group panda_arm, named states, disabled pairs
  group: {srdf_group: panda_arm}     # panda_joint1 .. panda_joint7
  end_effector: {link: panda_grasptarget, name: grasp}   # 10.5 cm beyond the hand flange

collision:
  max_sphere_excess: 0.01   # unused here: the spherized Panda has no box or cylinder links
  edge_resolution: 0.05
  self_collision: true
  self_collision_samples: 10000

tasks:
  count: 10
  problems: {directory: ../data/mbm/bookshelf_tall}
  start: {kind: moveit_request}
  goal: {kind: moveit_request}
