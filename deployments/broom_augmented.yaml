# The broom (examples 3.4-3.5) with the augmented law, wrists held.
#   duet launch deployments/broom_augmented.yaml --all-hosts --until-task-done
name: broom_augmented
dds: {domain: 49, backend: cyclonedds}
hosts:
  - name: robot
    components:
      - {kind: arm, config: ../config/components/broom/arm_left.yaml}
      - {kind: arm, config: ../config/components/broom/arm_right.yaml}
      - {kind: planner, config: ../config/planner/broom_augmented.yaml, after: [arm_left, arm_right], restart: "no"}
