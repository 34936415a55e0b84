# The ASSIST-like robot of assist_reach (base, torso, two LWR 4: 17 DOF) under physics with a broom in both hands —
# the scene `duet bench mujoco` times. Masses: a 60 kg base, a 15 kg torso, the LWR 4 as config/worlds/broom.yaml.
robot_name: assist
scene: ../scenes/assist_broom.xml
planner: ../planner/assist_reach.yaml
subsystems:
  - {component: ../components/assist/base.yaml, kind: planar_base, total_mass: 60}
  - {component: ../components/assist/torso.yaml, total_mass: 15}
  - {component: ../components/assist/arm_left.yaml, link_masses: [2.7, 2.7, 2.7, 2.7, 1.7, 1.6, 0.3]}
  - {component: ../components/assist/arm_right.yaml, link_masses: [2.7, 2.7, 2.7, 2.7, 1.7, 1.6, 0.3]}
held_objects:
  - {body: broom, grasps: [arm_left, arm_right]}
