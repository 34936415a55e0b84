# The ASSIST-like robot hands an object over to a walking person with one arm and its whole body (example 4.2).
#   duet launch deployments/handover.yaml --all-hosts --until-task-done
name: handover
dds: {domain: 48, backend: cyclonedds}
hosts:
  - name: robot
    components:
      - {kind: base_odometry, config: ../config/components/assist/base.yaml}
      - {kind: torso, config: ../config/components/assist/torso.yaml, after: [base]}
      - {kind: arm, config: ../config/components/assist/arm_left.yaml, after: [torso]}
      - {kind: arm, config: ../config/components/assist/arm_right.yaml, after: [torso]}
      - {kind: human_perception, config: ../config/components/assist/human.yaml}
      - {kind: planner, config: ../config/planner/handover.yaml, after: [arm_left, arm_right, human], restart: "no"}
