# The broom (examples 3.4-3.5) with the prioritized law, wrists held.
#   duet launch deployments/broom_prioritized.yaml --all-hosts --until-task-done
name: broom_prioritized
dds: {domain: 49, backend: cyclonedds}
hosts:
  - name: robot
    components:
      - {kind: arm, config: ../config/components/broom/arm_left.yaml}
      - {kind: arm, config: ../config/components/broom/arm_right.yaml}
      - {kind: planner, config: ../config/planner/broom_prioritized.yaml, after: [arm_left, arm_right], restart: "no"}
