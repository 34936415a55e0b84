# 2-DOF torso of the chapter-4 robot (geometry chosen by Duet, see torso_2dof.urdf).
name: torso_2dof
urdf:
  file: torso_2dof.urdf
  base_link: torso_base
  tip_link: chest
