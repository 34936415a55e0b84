# Examples 3.4-3.5 under physics (issue #14): the two LWR 4 of the broom scenario welded to a 1 m, 0.5 kg broom.
#   duet_mujoco_world config/worlds/broom.yaml   (deployments/broom_mujoco_*.yaml run it)
# Link masses: the LWR 4's ≈ 14 kg shared as below (documented assumption: KUKA publishes the total, 16 kg with the
# flange and motors; these round figures follow the published identification of Jubien et al. 2014 in order of
# magnitude, not to the gram). Gains: a stiff joint servo with velocity feed-forward and gravity compensation.
robot_name: broom
scene: ../scenes/broom.xml
planner: ../planner/broom_prioritized.yaml
subsystems:
  - {component: ../components/broom_mujoco/arm_left.yaml, link_masses: [2.7, 2.7, 2.7, 2.7, 1.7, 1.6, 0.3], kp: 3000, kv: 60}
  - {component: ../components/broom_mujoco/arm_right.yaml, link_masses: [2.7, 2.7, 2.7, 2.7, 1.7, 1.6, 0.3], kp: 3000, kv: 60}
held_objects:
  - {body: broom, grasps: [arm_left, arm_right]}
