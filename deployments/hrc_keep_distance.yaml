# Constrained control beside a person (docs/constraints.md): the KUKA holds its tool while a tracked hand passes
# through that spot; a distance constraint keeps the tool 0.10 m from the hand at every sample.
#   duet launch deployments/hrc_keep_distance.yaml --all-hosts --until-task-done
#   duet sim deployments/hrc_keep_distance.yaml --until-task-done
name: hrc_keep_distance
dds: {domain: 64, backend: cyclonedds}
hosts:
  - name: robot
    components:
      - {kind: arm, config: ../config/components/keep_distance/arm.yaml}
      - {kind: human_perception, config: ../config/components/keep_distance/person.yaml}
      - {kind: planner, config: ../config/planner/hrc_keep_distance.yaml, after: [arm, human], restart: "no"}
