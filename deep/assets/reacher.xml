<!-- maxinfo's two-link planar reacher for reacher-easy/hard, from dm_control's physical
     parameters (docs/theory.md §5.8): arm capsule 0.12 m, hand capsule 0.1 m, finger sphere
     r .01 at 0.12 from the hand, all r .01 at density 1000; hinges about z with damping .01,
     shoulder unlimited, wrist limited +-160 degrees; motors gear .05. The target geom is
     decoration: the tasks keep the target position and radius themselves. -->
<mujoco model="reacher">
  <compiler angle="degree"/>
  <option timestep="0.02">
    <flag contact="disable"/>
  </option>
  <default>
    <joint type="hinge" axis="0 0 1" damping="0.01"/>
    <motor gear="0.05" ctrllimited="true" ctrlrange="-1 1"/>
  </default>
  <worldbody>
    <light name="light" pos="0 0 1"/>
    <!-- cameras as dm_control's (the first one is the video default) -->
    <camera name="fixed" pos="0 0 .75" quat="1 0 0 0"/>
    <geom name="ground" type="plane" size="0.3 0.3 0.1"/>
    <body name="arm" pos="0 0 0.01">
      <geom name="arm" type="capsule" fromto="0 0 0 0.12 0 0" size="0.01"/>
      <joint name="shoulder" limited="false"/>
      <body name="hand" pos="0.12 0 0">
        <geom name="hand" type="capsule" fromto="0 0 0 0.1 0 0" size="0.01"/>
        <joint name="wrist" limited="true" range="-160 160"/>
        <body name="finger" pos="0.12 0 0">
          <camera name="hand" pos="0 0 .2" mode="track"/>
          <geom name="finger" type="sphere" size="0.01" contype="0" conaffinity="0"/>
        </body>
      </body>
    </body>
    <geom name="target" type="sphere" pos="0 0 0.01" size="0.05" contype="0" conaffinity="0"
          rgba="0.6 0.3 0.3 0.6"/>
  </worldbody>
  <actuator>
    <motor name="shoulder" joint="shoulder"/>
    <motor name="wrist" joint="wrist"/>
  </actuator>
</mujoco>
