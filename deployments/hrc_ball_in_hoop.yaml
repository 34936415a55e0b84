# Thesis §5.5.4, the ball in the hoop: the Hoap-3 holds the hoop, the person's FES-driven forearm the ball; the
# planner coordinates both (algorithm 5.1) and opens the hand. The person's component runs on the other DDS vendor.
#   duet calibrate ball_in_hoop config/calibration/ball_in_hoop_measures.yaml -o config/calibration/ball_in_hoop.yaml
#   duet launch deployments/hrc_ball_in_hoop.yaml --all-hosts --until-task-done
name: hrc_ball_in_hoop
dds: {domain: 61, backend: cyclonedds}
hosts:
  - name: robot
    components:
      - {kind: arm, config: ../config/components/hrc/arm_right_hoop.yaml}
      - {kind: human_perception, config: ../config/components/hrc/ball_in_hoop_person.yaml, backend: fastdds}
      - {kind: planner, config: ../config/planner/hrc_ball_in_hoop.yaml, after: [arm_right, human], restart: "no"}
