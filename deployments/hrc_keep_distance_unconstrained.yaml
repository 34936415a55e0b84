# hrc_keep_distance without its constraint: the comparison (the hand comes within tracker noise of the tool).
#   duet launch deployments/hrc_keep_distance_unconstrained.yaml --all-hosts --until-task-done
#   duet sim deployments/hrc_keep_distance_unconstrained.yaml --until-task-done
name: hrc_keep_distance_unconstrained
dds: {domain: 65, backend: cyclonedds}
hosts:
  - name: robot
    components:
      - {kind: arm, config: ../config/components/keep_distance/arm.yaml}
      - {kind: human_perception, config: ../config/components/keep_distance/person.yaml}
      - {kind: planner, config: ../config/planner/hrc_keep_distance_unconstrained.yaml, after: [arm, human], restart: "no"}
