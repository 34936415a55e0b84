# Sections 4.3-4.4 under physics (issue #14): the chapter-4 robot in MuJoCo. Masses are assumptions (documented): a
# 20 kg base, a 3 kg torso, Hoap-3 arms of 0.6 kg (the Hoap-3 weighs 8.8 kg in all); the light arms get softer
# servos than the LWR 4 (kp 300, kv 10: stable at 1 ms with their small inertia).
robot_name: chapter4
scene: ../scenes/mobile_pouring.xml
planner: ../planner/mobile_pouring.yaml
subsystems:
  - {component: ../components/mobile_pouring_mujoco/base.yaml, kind: planar_base, total_mass: 20}
  - {component: ../components/mobile_pouring_mujoco/torso.yaml, total_mass: 3, kp: 2000, kv: 100}
  - {component: ../components/mobile_pouring_mujoco/arm_left.yaml, total_mass: 0.6, kp: 300, kv: 10}
  - {component: ../components/mobile_pouring_mujoco/arm_right.yaml, total_mass: 0.6, kp: 300, kv: 10}
held_objects:
  - {body: bottle, grasps: [arm_left]}
  - {body: glass, grasps: [arm_right]}
