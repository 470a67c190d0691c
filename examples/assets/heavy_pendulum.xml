<!-- A user's model for pendulum-swingup: maxinfo's pendulum with a 1.5 kg bob on a 0.6 m pole
     (the task needs a hinge joint named "hinge" and a motor named "torque"). -->
<mujoco model="heavy_pendulum">
  <compiler angle="radian"/>
  <option timestep="0.02" integrator="Euler">
    <flag contact="disable" energy="enable"/>
  </option>
  <worldbody>
    <light name="light" pos="0 0 2"/>
    <geom name="floor" type="plane" size="2 2 0.2"/>
    <body name="pole" pos="0 0 0.7">
      <joint name="hinge" type="hinge" axis="0 1 0" damping="0.1" limited="false"/>
      <geom name="base" type="cylinder" fromto="0 -0.03 0 0 0.03 0" size="0.021" mass="0"/>
      <geom name="pole" type="capsule" fromto="0 0 0 0 0 0.6" size="0.02" mass="0"/>
      <geom name="mass" type="sphere" pos="0 0 0.6" size="0.06" mass="1.5"/>
    </body>
  </worldbody>
  <actuator>
    <motor name="torque" joint="hinge" gear="1" ctrllimited="true" ctrlrange="-1 1"/>
  </actuator>
</mujoco>
