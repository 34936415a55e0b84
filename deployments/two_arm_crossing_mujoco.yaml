# two_arm_crossing under physics: the arms simulated by MuJoCo (config/worlds/two_arm_crossing.yaml), the same
# planner and task as deployments/two_arm_crossing.yaml — the forearms kept 0.05 m apart while the hands swap sides.
#   duet launch deployments/two_arm_crossing_mujoco.yaml --all-hosts --until-task-done
name: two_arm_crossing_mujoco
dds: {domain: 69, backend: cyclonedds}
hosts:
  - name: robot
    components:
      - {kind: mujoco_world, config: ../config/worlds/two_arm_crossing.yaml}
      - {kind: arm, config: ../config/components/crossing_mujoco/arm_left.yaml, after: [world]}
      - {kind: arm, config: ../config/components/crossing_mujoco/arm_right.yaml, after: [world]}
      - {kind: planner, config: ../config/planner/two_arm_crossing.yaml, after: [arm_left, arm_right], restart: "no"}
