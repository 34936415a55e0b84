# Thesis §5.5.1: the Hoap-3 pours water into a glass a person holds and moves (README, "Human–robot collaboration").
#   duet launch deployments/hrc_water_pouring.yaml --all-hosts --until-task-done
name: hrc_water_pouring
dds: {domain: 60, backend: cyclonedds}
hosts:
  - name: robot
    components:
      - {kind: arm, config: ../config/components/hrc/arm_right.yaml}
      - {kind: human_perception, config: ../config/components/hrc/water_pouring_person.yaml}
      - {kind: planner, config: ../config/planner/hrc_water_pouring.yaml, after: [arm_right, human], restart: "no"}
