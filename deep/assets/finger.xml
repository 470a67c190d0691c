<!-- maxinfo's finger for the finger tasks, from dm_control's finger (docs/theory.md §5.8): Euler
     at 0.01 s, elliptic cones, 200 solver iterations, gravity off; contacts with solimp 0 .9 .01
     and solref .02 1. A two-link finger hinged at (-.2, .4) (proximal: range ±110°, ref −90°, motor
     gear 30; distal: range ±110°, gear 15; both damping 2.5) turns a free spinner hinged at
     (.2, .4) (two capsules r .04, half-length .09, at x ±.02; frictionloss .1, damping .5, which
     finger-spin lowers to .03). The tip site sits on the spinner at z .13 above its hinge; the
     target site (r .03, moved and resized by finger-turn each episode) starts at the hinge. All
     observations read the sensors below, as dm_control's. Hinge axes are 0 −1 0, angles in
     degrees. -->
<mujoco model="finger">
  <option timestep="0.01" cone="elliptic" iterations="200">
    <flag gravity="disable"/>
  </option>
  <default>
    <geom solimp="0 0.9 0.01" solref=".02 1"/>
    <joint type="hinge" axis="0 -1 0"/>
    <motor ctrllimited="true" ctrlrange="-1 1"/>
    <default class="finger">
      <joint damping="2.5" limited="true"/>
      <site type="ellipsoid" size=".025 .03 .025" rgba=".5 .5 .5 .3" group="3"/>
    </default>
  </default>
  <worldbody>
    <light name="light" directional="true" diffuse=".6 .6 .6" pos="0 0 2" specular=".3 .3 .3"/>
    <geom name="ground" type="plane" pos="0 0 0" size=".6 .2 10" rgba=".2 .3 .4 1"/>
    <!-- cameras as dm_control's (the first one is the video default) -->
    <camera name="cam0" pos="0 -1 .8" xyaxes="1 0 0 0 1 2"/>
    <camera name="cam1" pos="0 -1 .4" xyaxes="1 0 0 0 0 1"/>
    <body name="proximal" pos="-.2 0 .4" childclass="finger">
      <geom name="proximal_decoration" type="cylinder" fromto="0 -.033 0 0 .033 0" size=".034"
            rgba=".3 .5 .7 1"/>
      <joint name="proximal" range="-110 110" ref="-90"/>
      <geom name="proximal" type="capsule" size=".03" fromto="0 0 0 0 0 -.17" rgba=".7 .5 .3 1"/>
      <body name="distal" pos="0 0 -.18" childclass="finger">
        <joint name="distal" range="-110 110"/>
        <geom name="distal" type="capsule" size=".028" fromto="0 0 0 0 0 -.16" contype="0"
              conaffinity="0" rgba=".7 .5 .3 1"/>
        <geom name="fingertip" type="capsule" size=".03" fromto="0 0 -.13 0 0 -.161"
              rgba=".7 .4 .2 1"/>
        <site name="touchtop" pos=".01 0 -.17"/>
        <site name="touchbottom" pos="-.01 0 -.17"/>
      </body>
    </body>
    <body name="spinner" pos=".2 0 .4">
      <joint name="hinge" frictionloss=".1" damping=".5"/>
      <geom name="cap1" type="capsule" size=".04 .09" pos=".02 0 0" rgba=".7 .5 .3 1"/>
      <geom name="cap2" type="capsule" size=".04 .09" pos="-.02 0 0" rgba=".7 .5 .3 1"/>
      <site name="tip" type="sphere" size=".02" pos="0 0 .13" rgba=".6 .3 .3 1"/>
      <geom name="spinner_decoration" type="cylinder" fromto="0 -.045 0 0 .045 0" size=".02"
            rgba=".3 .5 .7 1"/>
    </body>
    <site name="target" type="sphere" size=".03" pos="0 0 .4" rgba=".6 .3 .3 1"/>
  </worldbody>
  <actuator>
    <motor name="proximal" joint="proximal" gear="30"/>
    <motor name="distal" joint="distal" gear="15"/>
  </actuator>
  <sensor>
    <jointpos name="proximal" joint="proximal"/>
    <jointpos name="distal" joint="distal"/>
    <jointvel name="proximal_velocity" joint="proximal"/>
    <jointvel name="distal_velocity" joint="distal"/>
    <jointvel name="hinge_velocity" joint="hinge"/>
    <framepos name="tip" objtype="site" objname="tip"/>
    <framepos name="target" objtype="site" objname="target"/>
    <framepos name="spinner" objtype="xbody" objname="spinner"/>
    <touch name="touchtop" site="touchtop"/>
    <touch name="touchbottom" site="touchbottom"/>
    <framepos name="touchtop_pos" objtype="site" objname="touchtop"/>
    <framepos name="touchbottom_pos" objtype="site" objname="touchbottom"/>
  </sensor>
</mujoco>
