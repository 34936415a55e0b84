# A task that drives joint a3 of the KUKA past its limit: law: qp with the limits as vector-field inequalities (docs/constraints.md).
#   duet sim deployments/kuka_joint_limits.yaml --until-task-done --record out/limits.mcap
name: kuka_joint_limits
dds: {domain: 66, backend: cyclonedds}
hosts:
  - name: robot
    components:
      - {kind: arm, config: ../config/components/kuka_limits/arm.yaml}
      - {kind: planner, config: ../config/planner/kuka_joint_limits.yaml, after: [arm], restart: "no"}
