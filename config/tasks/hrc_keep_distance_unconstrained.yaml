# hrc_keep_distance without its constraint: the hand comes as close to the tool as the tracker noise lets it.
name: hrc_keep_distance_unconstrained
phases:
  - name: hold the tool while the hand passes
    law: qp
    levels:
      - primitives:
          - {variable: arm, kind: position, hold: true, gain: 5}
    duration_s: 25
