# The ASSIST-like robot's components on three machines (issue #6): the trunk computer runs the base and the
# torso, the arm computer both arms (on the other DDS vendor), the perception computer the human tracker.
# `duet launch deployments/assist_components.yaml --all-hosts` runs everything on one machine.
name: assist
dds: {domain: 42, backend: cyclonedds}
hosts:
  - name: trunk
    address: 10.231.1.1
    components:
      - {kind: base_odometry, instance: base, config: ../config/components/assist/base.yaml}
      - {kind: torso, instance: torso, config: ../config/components/assist/torso.yaml, after: [base]}
  - name: arms
    address: 10.231.1.2
    components:
      - {kind: arm, instance: arm_left, config: ../config/components/assist/arm_left.yaml, backend: fastdds, after: [torso]}
      - {kind: arm, instance: arm_right, config: ../config/components/assist/arm_right.yaml, backend: fastdds, after: [torso]}
  - name: perception
    address: 10.231.1.3
    components:
      - {kind: human_perception, instance: human, config: ../config/components/assist/human.yaml, restart: always}
