<!-- two_arm_crossing under physics: two upright LWR 4 (generated: duet_robot.xml, from config/worlds/two_arm_crossing.yaml). -->
<mujoco model="two_arm_crossing">
  <compiler angle="radian"/>
  <option timestep="0.001" gravity="0 0 -9.81" integrator="implicit"/>
  <include file="duet_robot.xml"/>
  <worldbody>
    <light pos="0 0 3" dir="0 0 -1"/>
    <geom name="floor" type="plane" size="3 3 0.1" pos="0 0 -0.05" rgba="0.8 0.8 0.8 1" contype="2" conaffinity="1"/>
  </worldbody>
</mujoco>
