<!-- The ASSIST-like robot (differential base, 1-DOF torso, two LWR 4; generated as duet_robot.xml from
     config/worlds/assist_broom.yaml) holding a 1 m, 0.5 kg broom in both hands: the scene of `duet bench mujoco`. -->
<mujoco model="assist_broom">
  <compiler angle="radian"/>
  <option timestep="0.001" gravity="0 0 -9.81" integrator="implicit"/>
  <include file="duet_robot.xml"/>
  <worldbody>
    <light pos="0 0 4" dir="0 0 -1"/>
    <geom name="floor" type="plane" size="10 10 0.1" rgba="0.8 0.8 0.8 1" contype="2" conaffinity="1"/>
    <body name="broom">
      <freejoint name="broom"/>
      <geom name="stick" type="capsule" fromto="-0.5 0 0 0.5 0 0" size="0.015" mass="0.5" rgba="0.6 0.4 0.2 1"
            contype="2" conaffinity="1"/>
    </body>
  </worldbody>
</mujoco>
