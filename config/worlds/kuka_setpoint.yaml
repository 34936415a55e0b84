# Example 3.2 under physics (issue #14): one LWR 4, masses and servo as config/worlds/broom.yaml.
robot_name: kuka
scene: ../scenes/kuka_setpoint.xml
planner: ../planner/kuka_setpoint.yaml
subsystems:
  - {component: ../components/kuka_mujoco/arm.yaml, link_masses: [2.7, 2.7, 2.7, 2.7, 1.7, 1.6, 0.3], kp: 3000, kv: 60}
