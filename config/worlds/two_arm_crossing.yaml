# two_arm_crossing under physics: the two upright LWR 4 of the scenario simulated by MuJoCo, masses and servo as
# config/worlds/broom.yaml; nothing held. The arms' own state (and elbow frame) comes from the simulated joints.
#   duet_mujoco_world config/worlds/two_arm_crossing.yaml   (deployments/two_arm_crossing_mujoco.yaml runs it)
robot_name: crossing
scene: ../scenes/two_arm_crossing.xml
planner: ../planner/two_arm_crossing.yaml
subsystems:
  - {component: ../components/crossing_mujoco/arm_left.yaml, link_masses: [2.7, 2.7, 2.7, 2.7, 1.7, 1.6, 0.3], kp: 3000, kv: 60}
  - {component: ../components/crossing_mujoco/arm_right.yaml, link_masses: [2.7, 2.7, 2.7, 2.7, 1.7, 1.6, 0.3], kp: 3000, kv: 60}
