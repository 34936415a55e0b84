# Scenario kuka_setpoint (example 3.2): one LWR 4 (sim) and the planner, the planner on the other vendor.
#   duet launch deployments/kuka_setpoint.yaml --all-hosts --until-task-done
name: kuka_setpoint
dds: {domain: 43, backend: cyclonedds}
hosts:
  - name: robot
    components:
      - {kind: arm, config: ../config/components/kuka_arm.yaml}
      - {kind: planner, config: ../config/planner/kuka_setpoint.yaml, backend: fastdds, after: [arm], restart: "no"}
