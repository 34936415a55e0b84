# The two Hoap-3 arms, example 3.9 (pouring water).
#   duet launch deployments/pouring_two_arm.yaml --all-hosts --until-task-done
name: pouring_two_arm
dds: {domain: 47, backend: cyclonedds}
hosts:
  - name: robot
    components:
      - {kind: arm, config: ../config/components/hoap3/arm_left.yaml}
      - {kind: arm, config: ../config/components/hoap3/arm_right.yaml}
      - {kind: planner, config: ../config/planner/pouring_two_arm.yaml, after: [arm_left, arm_right], restart: "no"}
