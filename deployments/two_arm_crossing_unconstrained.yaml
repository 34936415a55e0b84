# Constrained control between two arms (docs/constraints.md): the ASSIST-like robot's hands swap sides in front of
# its torso; a segment-segment constraint between the forearms (elbow frame to wrist, published by each arm) keeps
# them 0.05 m apart. deployments/two_arm_crossing_unconstrained.yaml is the same task without it.
#   duet sim deployments/two_arm_crossing.yaml --until-task-done
#   duet launch deployments/two_arm_crossing.yaml --all-hosts --until-task-done
name: two_arm_crossing_unconstrained
dds: {domain: 69, backend: cyclonedds}
hosts:
  - name: robot
    components:
      - {kind: arm, config: ../config/components/crossing/arm_left.yaml}
      - {kind: arm, config: ../config/components/crossing/arm_right.yaml}
      - {kind: planner, config: ../config/planner/two_arm_crossing_unconstrained.yaml, after: [arm_left, arm_right], restart: "no"}
