# The broom (examples 3.4-3.5) under physics, prioritized law: the two LWR 4 simulated by MuJoCo (config/worlds/broom.yaml)
# with a 1 m, 0.5 kg broom welded to both hands; the world publishes the wrench each hand exerts on the broom
# (duet/broom/world/broom/wrench), its internal part included.
#   duet launch deployments/broom_mujoco_prioritized.yaml --all-hosts --until-task-done
name: broom_mujoco_prioritized
dds: {domain: 81, backend: cyclonedds}
hosts:
  - name: robot
    components:
      - {kind: mujoco_world, config: ../config/worlds/broom.yaml}
      - {kind: arm, config: ../config/components/broom_mujoco/arm_left.yaml, after: [world]}
      - {kind: arm, config: ../config/components/broom_mujoco/arm_right.yaml, after: [world]}
      - {kind: planner, config: ../config/planner/broom_prioritized.yaml, after: [arm_left, arm_right], restart: "no"}
