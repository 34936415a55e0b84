# Example 4.2: a one-arm task treated as a particular case of the whole body. The ASSIST-like robot hands an
# object to a person who walks up to it: the left hand's position goes to 12 cm in front of the person's tracked
# hand (the hand frame ⊗ offset, following the person while they walk), with the base (wheel rates), the torso
# and the left arm; the right arm holds still.
name: handover
phases:
  - name: hand over
    levels:
      - primitives:
          - {variable: arm_left, kind: position, gain: 1.5, feedforward: true,
             from: {instance: human, part: hand, offset: [1, 0, 0, 0, 0, 0.06, 0, 0]}}
    move: [base, torso, arm_left]
    inverse: dls
    damping: 0.05
    tolerance: 0.01
    dwell_s: 1.0
    timeout_s: 60
