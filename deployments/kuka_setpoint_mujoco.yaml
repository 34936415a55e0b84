# Example 3.2 under physics: the LWR 4 simulated by MuJoCo (config/worlds/kuka_setpoint.yaml: link masses, joint
# servo with gravity compensation) instead of the kinematic sim driver; the planner and its task unchanged.
#   duet launch deployments/kuka_setpoint_mujoco.yaml --all-hosts --until-task-done
name: kuka_setpoint_mujoco
dds: {domain: 82, backend: cyclonedds}
hosts:
  - name: robot
    components:
      - {kind: mujoco_world, config: ../config/worlds/kuka_setpoint.yaml}
      - {kind: arm, config: ../config/components/kuka_mujoco/arm.yaml, after: [world]}
      - {kind: planner, config: ../config/planner/kuka_setpoint.yaml, after: [arm], restart: "no"}
