# mobile_pouring with law: qp and constraints (docs/constraints.md): both hands and elbows above a table top, the base
# off a wall.
#   duet launch deployments/mobile_pouring_constrained.yaml --all-hosts --until-task-done
#   duet sim deployments/mobile_pouring_constrained.yaml --until-task-done
name: mobile_pouring_constrained
dds: {domain: 68, backend: cyclonedds}
hosts:
  - name: robot
    components:
      - {kind: base_odometry, config: ../config/components/mobile_pouring/base.yaml}
      - {kind: torso, config: ../config/components/mobile_pouring/torso.yaml, after: [base]}
      - {kind: arm, config: ../config/components/mobile_pouring/arm_left.yaml, after: [torso]}
      - {kind: arm, config: ../config/components/mobile_pouring/arm_right.yaml, after: [torso]}
      - {kind: human_perception, config: ../config/components/mobile_pouring/human.yaml}
      - {kind: planner, config: ../config/planner/mobile_pouring_constrained.yaml, after: [arm_left, arm_right, human], restart: "no"}
