<!-- maxinfo's pendulum for pendulum-swingup, written from dm_control's physical parameters
     (docs/theory.md §5.8): pole body at z 0.6, hinge about y with damping 0.1, a 1 kg sphere
     (r 0.05) 0.5 m from the hinge, massless pole and base, so I_hinge = 0.001 + 0.25 = 0.251.
     qpos = 0 is upright. Motor torque gear 1, ctrl in [-1, 1]. -->
<mujoco model="pendulum">
  <compiler angle="radian"/>
  <option timestep="0.02" integrator="Euler">
    <flag contact="disable" energy="enable"/>
  </option>
  <worldbody>
    <light name="light" pos="0 0 2"/>
    <!-- cameras as dm_control's (the first one is the video default) -->
    <camera name="fixed" pos="0 -1.5 2" xyaxes="1 0 0 0 1 1"/>
    <camera name="lookat" mode="targetbodycom" target="pole" pos="0 -2 1"/>
    <geom name="floor" type="plane" size="2 2 0.2"/>
    <body name="pole" pos="0 0 0.6">
      <joint name="hinge" type="hinge" axis="0 1 0" damping="0.1" limited="false"/>
      <geom name="base" type="cylinder" fromto="0 -0.03 0 0 0.03 0" size="0.021" mass="0"/>
      <geom name="pole" type="capsule" fromto="0 0 0 0 0 0.5" size="0.02" mass="0"/>
      <geom name="mass" type="sphere" pos="0 0 0.5" size="0.05" mass="1"/>
    </body>
  </worldbody>
  <actuator>
    <motor name="torque" joint="hinge" gear="1" ctrllimited="true" ctrlrange="-1 1"/>
  </actuator>
</mujoco>
