<?xml version="1.0"?>
<!-- The chapter-4 robot's 2-DOF torso (the thesis gives no geometry; this is Duet's documented choice):
     waist yaw about the base z axis at 0.30 m, waist pitch about y, and a chest frame 0.25 m above the pitch
     axis, aligned with the base frame at q = 0. -->
<robot name="torso_2dof">
  <link name="torso_base"/><link name="waist"/><link name="trunk"/><link name="chest"/>
  <joint name="waist_yaw" type="revolute"><parent link="torso_base"/><child link="waist"/>
    <origin xyz="0 0 0.30" rpy="0 0 0"/><axis xyz="0 0 1"/><limit lower="-1.57" upper="1.57" effort="50" velocity="1.0"/></joint>
  <joint name="waist_pitch" type="revolute"><parent link="waist"/><child link="trunk"/>
    <origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="0 1 0"/><limit lower="-0.5" upper="1.0" effort="50" velocity="1.0"/></joint>
  <joint name="chest_fixed" type="fixed"><parent link="trunk"/><child link="chest"/>
    <origin xyz="0 0 0.25" rpy="0 0 0"/></joint>
</robot>
