# The robot holds its task where it can and yields where it must: the tool's position is held (level 1) while hard
# constraints keep it and the elbow at least d_safe = 0.10 m from the tracked hand (a vector-field inequality with the hand's
# own velocity as its residual). config/tasks/hrc_keep_distance_unconstrained.yaml is the same without it.
name: hrc_keep_distance
constraints:
  # reaction_s: her position is predicted 50 ms past the present — the time this robot may take to answer on a busy
  # host (a late cycle, a command in transit), so that it yields that much earlier (docs/constraints.md).
  - {name: tool_off_hand, robot: {subsystem: arm}, other: {person: human, part: hand}, side: keep_out, d_safe: 0.10, eta: 20, reaction_s: 0.05}
  # The elbow: a frame the arm publishes in its state (config/components/keep_distance/arm.yaml, frames:).
  - {name: elbow_off_hand, robot: {subsystem: arm, frame: elbow}, other: {person: human, part: hand}, side: keep_out, d_safe: 0.10, eta: 20,
     reaction_s: 0.05}
phases:
  - name: hold the tool while the hand passes
    law: qp
    levels:
      - primitives:
          - {variable: arm, kind: position, hold: true, gain: 5}
    duration_s: 25
