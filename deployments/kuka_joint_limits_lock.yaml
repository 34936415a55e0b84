# A task that drives joint a3 of the KUKA past its limit: the prioritized law's lock at the horizon, for comparison (docs/constraints.md).
#   duet sim deployments/kuka_joint_limits_lock.yaml --until-task-done --record out/limits_lock.mcap
name: kuka_joint_limits_lock
dds: {domain: 67, backend: cyclonedds}
hosts:
  - name: robot
    components:
      - {kind: arm, config: ../config/components/kuka_limits/arm.yaml}
      - {kind: planner, config: ../config/planner/kuka_joint_limits_lock.yaml, after: [arm], restart: "no"}
