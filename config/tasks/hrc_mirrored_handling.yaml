# Thesis §5.5.3, mirrored movements then handling together (table 6): x_task has r_task = r_x,π and
# p_task = k̂ [0.15 + 2 (x_H − x_H0)] (5.7), x_H the hand's x in the common frame: as the hand approaches, the robot
# approaches symmetrically. At the grasp (the hand at the object, the robot there too) x_task is frozen at the measured x_R* x_H and the
# pair moves together, the person leading. The Hoap-3 arm has 4 DOF: the relative translation is controlled, within
# 4 mm (the tracker's noise, 0.5 mm per axis, is in every measure of the relative pose).
name: hrc_mirrored_handling
poses:
  - {name: x_task, value: [6.12323399574e-17, 1, 0, 0, 0, 0, 0.075, 4.5924254968e-18], mirror: {of: human, from_axis: x, to_axis: z, gain: 2}, freeze_on: grasp}
phases:
  - name: mirror
    levels:
      - primitives:
          - {variable: relative, kind: position, pose: x_task, gain: 4}
    until: {measure: {variable: human, kind: position, target: [1, 0, 0, 0, 0, 0.150964695473, -0.0441530916413, 0.0770610481851]}, below: 0.004}
    timeout_s: 30
  - name: meet at the object
    levels:
      - primitives:
          - {variable: relative, kind: position, pose: x_task, gain: 4}
    tolerance: 4.0e-3
    dwell_s: 0.3
    on_done: [{event: grasp}]
    timeout_s: 10
  - name: carry together
    levels:
      - primitives:
          - {variable: relative, kind: position, pose: x_task, gain: 4}
    until: {measure: {variable: human, kind: position, target: [1, 0, 0, 0, 0, 0.150964695473, -0.0541530916413, 0.0870610481851]}, below: 0.004}
    timeout_s: 30
  - name: hold together
    levels:
      - primitives:
          - {variable: relative, kind: position, pose: x_task, gain: 4}
    tolerance: 4.0e-3
    dwell_s: 0.3
    timeout_s: 10
