# The two Hoap-3 arms, example 3.8 (grabbing a balloon).
#   duet launch deployments/balloon.yaml --all-hosts --until-task-done
name: balloon
dds: {domain: 47, backend: cyclonedds}
hosts:
  - name: robot
    components:
      - {kind: arm, config: ../config/components/hoap3/arm_left.yaml}
      - {kind: arm, config: ../config/components/hoap3/arm_right.yaml}
      - {kind: planner, config: ../config/planner/balloon.yaml, after: [arm_left, arm_right], restart: "no"}
