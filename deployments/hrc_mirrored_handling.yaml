# Thesis §5.5.3: mirrored movements (5.7), then x_task frozen at the grasp and the object carried together.
#   duet launch deployments/hrc_mirrored_handling.yaml --all-hosts --until-task-done
name: hrc_mirrored_handling
dds: {domain: 63, backend: cyclonedds}
hosts:
  - name: robot
    components:
      - {kind: arm, config: ../config/components/hrc/arm_right.yaml}
      - {kind: human_perception, config: ../config/components/hrc/mirrored_person.yaml}
      - {kind: planner, config: ../config/planner/hrc_mirrored_handling.yaml, after: [arm_right, human], restart: "no"}
