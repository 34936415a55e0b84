# mobile_pouring (sections 4.3–4.4) with the base on the Kobuki protocol and the person seen over OptiTrack NatNet,
# against their emulators (host `emulators`); the torso and arms stay simulated.
#   duet launch deployments/mobile_pouring_real_drivers.yaml --all-hosts --until-task-done
name: mobile_pouring_real_drivers
dds: {domain: 89, backend: cyclonedds}
hosts:
  - name: emulators
    components:
      - {kind: kobuki_emulator, config: ../config/emulators/kobuki.yaml}
      - {kind: natnet_emulator, config: ../config/emulators/motive_person.yaml}
  - name: robot
    components:
      - {kind: base_odometry, config: ../config/components/mobile_pouring_real/base_kobuki.yaml, after: [kobuki]}
      - {kind: torso, config: ../config/components/mobile_pouring/torso.yaml, after: [base]}
      - {kind: arm, config: ../config/components/mobile_pouring/arm_left.yaml, after: [torso]}
      - {kind: arm, config: ../config/components/mobile_pouring/arm_right.yaml, after: [torso]}
      - {kind: human_perception, config: ../config/components/mobile_pouring_real/human_natnet.yaml, after: [motive]}
      - {kind: planner, config: ../config/planner/mobile_pouring.yaml, after: [arm_left, arm_right, human], restart: "no"}
