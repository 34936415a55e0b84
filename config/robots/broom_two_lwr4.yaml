# Two KUKA LWR 4 for the broom task (examples 3.1, 3.4-3.5): fixed torso, arms upright 0.3 m apart.
name: broom_two_lwr4
left_arm:
  file: kuka_lwr4.yaml
  mount: [1, 0, 0, 0, 0, 0, 0.15, 0]
right_arm:
  file: kuka_lwr4.yaml
  mount: [1, 0, 0, 0, 0, 0, -0.15, 0]
