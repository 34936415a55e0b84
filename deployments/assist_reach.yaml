# The ASSIST-like robot's components and the planner running assist_reach (whole body, 17 DOF).
#   duet launch deployments/assist_reach.yaml --all-hosts --until-task-done
name: assist_reach
dds: {domain: 44, backend: cyclonedds}
hosts:
  - name: robot
    components:
      - {kind: base_odometry, config: ../config/components/assist/base.yaml}
      - {kind: torso, config: ../config/components/assist/torso.yaml, after: [base]}
      - {kind: arm, config: ../config/components/assist/arm_left.yaml, after: [torso]}
      - {kind: arm, config: ../config/components/assist/arm_right.yaml, after: [torso]}
      - {kind: planner, config: ../config/planner/assist_reach.yaml, backend: fastdds, after: [arm_left, arm_right], restart: "no"}
