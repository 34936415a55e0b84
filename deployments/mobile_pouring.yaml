# The mobile manipulator of chapter 4 pours water for a walking person (sections 4.3–4.4, table 4).
#   duet launch deployments/mobile_pouring.yaml --all-hosts --until-task-done
name: mobile_pouring
dds: {domain: 46, backend: cyclonedds}
hosts:
  - name: robot
    components:
      - {kind: base_odometry, config: ../config/components/mobile_pouring/base.yaml}
      - {kind: torso, config: ../config/components/mobile_pouring/torso.yaml, after: [base]}
      - {kind: arm, config: ../config/components/mobile_pouring/arm_left.yaml, after: [torso]}
      - {kind: arm, config: ../config/components/mobile_pouring/arm_right.yaml, after: [torso]}
      - {kind: human_perception, config: ../config/components/mobile_pouring/human.yaml}
      - {kind: planner, config: ../config/planner/mobile_pouring.yaml, after: [arm_left, arm_right, human], restart: "no"}
