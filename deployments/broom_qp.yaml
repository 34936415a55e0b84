# The broom (examples 3.4-3.5) with `law: qp` — the prioritized levels as QPs with hard joint bounds — wrists held.
#   duet launch deployments/broom_qp.yaml --all-hosts --until-task-done
name: broom_qp
dds: {domain: 49, backend: cyclonedds}
hosts:
  - name: robot
    components:
      - {kind: arm, config: ../config/components/broom/arm_left.yaml}
      - {kind: arm, config: ../config/components/broom/arm_right.yaml}
      - {kind: planner, config: ../config/planner/broom_qp.yaml, after: [arm_left, arm_right], restart: "no"}
