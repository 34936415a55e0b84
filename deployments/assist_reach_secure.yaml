# assist_reach with DDS-Security: every participant authenticated by its own certificate, allowed only what its
# role needs (permissions derived from this file), all traffic encrypted. One DDS vendor (README, "Security").
# At 250 Hz (config/components/assist_secure), and one participant joining at a time: each join costs every member a
# DH + signature handshake.
#   duet keys init out/keystore
#   duet keys issue out/keystore deployments/assist_reach_secure.yaml
#   duet launch deployments/assist_reach_secure.yaml --all-hosts --until-task-done
name: assist_reach_secure
dds: {domain: 45, backend: cyclonedds}
security: {keystore: ../out/keystore}
hosts:
  - name: robot
    components:
      - {kind: base_odometry, config: ../config/components/assist_secure/base.yaml}
      - {kind: torso, config: ../config/components/assist_secure/torso.yaml, after: [base]}
      - {kind: arm, config: ../config/components/assist_secure/arm_left.yaml, after: [torso]}
      - {kind: arm, config: ../config/components/assist_secure/arm_right.yaml, after: [arm_left]}
      - {kind: planner, config: ../config/planner/assist_reach_secure.yaml, after: [arm_left, arm_right], restart: "no"}
