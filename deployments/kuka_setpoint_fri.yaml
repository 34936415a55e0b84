# Scenario kuka_setpoint (example 3.2) with the arm on its real driver, KUKA FRI 1.0, against the KRC emulator —
# here on loopback; on the robot, drop the emulator host and point fri.bind at the KRC's network.
#   duet launch deployments/kuka_setpoint_fri.yaml --all-hosts --until-task-done
name: kuka_setpoint_fri
dds: {domain: 88, backend: cyclonedds}
hosts:
  - name: emulators
    components:
      - {kind: fri_emulator, config: ../config/emulators/krc_lwr4.yaml}
  - name: robot
    components:
      - {kind: arm, config: ../config/components/kuka_arm_fri.yaml, after: [krc]}
      - {kind: planner, config: ../config/planner/kuka_setpoint.yaml, backend: fastdds, after: [arm], restart: "no"}
