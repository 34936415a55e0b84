# Thesis §5.5.2: teleoperation, x_task = 1 through algorithm C.1 (README, "Human–robot collaboration").
#   duet launch deployments/hrc_teleoperation.yaml --all-hosts --until-task-done
name: hrc_teleoperation
dds: {domain: 62, backend: cyclonedds}
hosts:
  - name: robot
    components:
      - {kind: arm, config: ../config/components/hrc/arm_right.yaml}
      - {kind: human_perception, config: ../config/components/hrc/teleoperation_person.yaml}
      - {kind: planner, config: ../config/planner/hrc_teleoperation.yaml, after: [arm_right, human], restart: "no"}
