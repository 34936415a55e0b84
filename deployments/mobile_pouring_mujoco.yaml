# The mobile manipulator of chapter 4 pours water for a walking person (sections 4.3-4.4) under physics: base, torso
# and both arms simulated by MuJoCo (config/worlds/mobile_pouring.yaml), a bottle and a glass in the hands; the
# person tracked as in mobile_pouring.yaml. The planner and its task are unchanged.
#   duet launch deployments/mobile_pouring_mujoco.yaml --all-hosts --until-task-done
name: mobile_pouring_mujoco
dds: {domain: 83, backend: cyclonedds}
hosts:
  - name: robot
    components:
      - {kind: mujoco_world, config: ../config/worlds/mobile_pouring.yaml}
      - {kind: base_odometry, config: ../config/components/mobile_pouring_mujoco/base.yaml, after: [world]}
      - {kind: torso, config: ../config/components/mobile_pouring_mujoco/torso.yaml, after: [world]}
      - {kind: arm, config: ../config/components/mobile_pouring_mujoco/arm_left.yaml, after: [world]}
      - {kind: arm, config: ../config/components/mobile_pouring_mujoco/arm_right.yaml, after: [world]}
      - {kind: human_perception, config: ../config/components/mobile_pouring/human.yaml}
      - {kind: planner, config: ../config/planner/mobile_pouring.yaml, after: [base, torso, arm_left, arm_right, human], restart: "no"}
