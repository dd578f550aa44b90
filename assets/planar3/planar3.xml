<!--
  A 3-DoF planar arm with a pen (Mohan et al. 2011, Fig. 17G: the paper's own simulations draw
  "iCub" with such an arm), as a plotter mounted facing the paper. shapeshaper.world.foreign
  attaches this file's world frame at the arm's mount, in front of and below the drawing area,
  in the board's frame: x along the paper's rows (the robot's right), y the paper's normal into
  the board, z up along the paper. Metres, radians.

  Three hinges about y (the paper's normal) move the pen in the plane of the paper; a slide along
  y (the pen lift) carries the pen to and off the paper. At qpos0 the links stand straight up and
  the pen's tip, site "pen_tip" (its z out of the pen, toward the paper), is 20 mm off the paper.
  The builder adds the inking ball there (a 3 mm sphere behind the site, as the iCub's bristle
  ball); only that ball touches anything (the paper): the links are visual geoms. The builder
  attaches this file with the prefix "planar3_" (joint "shoulder" becomes "planar3_shoulder").
-->
<mujoco model="planar3">
  <compiler angle="radian" autolimits="true"/>
  <default>
    <default class="arm">
      <joint type="hinge" axis="0 1 0" damping="0.1"/>
      <geom contype="0" conaffinity="0" group="2" density="0"/>
      <default class="proximal">
        <joint armature="0.02" range="-2.7 2.7"/>
        <position kp="80" kv="4" forcerange="-12 12" inheritrange="1"/>
      </default>
      <default class="distal">
        <joint armature="0.01" range="-2.8 2.8"/>
        <position kp="40" kv="2" forcerange="-6 6" inheritrange="1"/>
      </default>
      <default class="lift">
        <!-- positive toward the paper: 0 = 20 mm off it, 0.02 = on it, 0.035 = 15 mm past it -->
        <joint type="slide" axis="0 1 0" armature="0.05" damping="1" range="-0.01 0.035"/>
        <position kp="500" kv="10" forcerange="-5 5" inheritrange="1"/>
      </default>
    </default>
  </default>
  <asset>
    <material name="grey" rgba="0.35 0.37 0.40 1" specular="0.2"/>
    <material name="orange" rgba="0.95 0.55 0.15 1" specular="0.2"/>
  </asset>
  <worldbody>
    <body name="base" childclass="arm" gravcomp="1">
      <geom name="base" type="cylinder" fromto="0 -0.03 0 0 0.04 0" size="0.025" material="grey"/>
      <body name="link1" gravcomp="1">
        <joint name="shoulder" class="proximal"/>
        <inertial pos="0 0 0.085" mass="0.15" diaginertia="3.7e-4 3.7e-4 1e-5"/>
        <geom name="link1" type="capsule" fromto="0 0 0 0 0 0.17" size="0.012" material="orange"/>
        <body name="link2" pos="0 0 0.17" gravcomp="1">
          <joint name="elbow" class="proximal"/>
          <inertial pos="0 0 0.075" mass="0.10" diaginertia="1.9e-4 1.9e-4 5e-6"/>
          <geom name="link2" type="capsule" fromto="0 0 0 0 0 0.15" size="0.010" material="orange"/>
          <body name="link3" pos="0 0 0.15" gravcomp="1">
            <joint name="wrist" class="distal"/>
            <inertial pos="0 0 0.035" mass="0.04" diaginertia="1.7e-5 1.7e-5 1e-6"/>
            <geom name="link3" type="capsule" fromto="0 0 0 0 0 0.07" size="0.008" material="orange"/>
            <body name="pen" pos="0 0 0.07" gravcomp="1">
              <joint name="pen_lift" class="lift"/>
              <inertial pos="0 0.02 0" mass="0.02" diaginertia="3e-6 3e-6 2e-7"/>
              <geom name="pen" type="capsule" fromto="0 -0.012 0 0 0.034 0" size="0.005" material="grey"/>
              <site name="pen_tip" pos="0 0.040 0" zaxis="0 1 0" size="0.002" rgba="1 0 1 1"/>
            </body>
          </body>
        </body>
      </body>
    </body>
  </worldbody>
  <actuator>
    <position name="shoulder" joint="shoulder" class="proximal"/>
    <position name="elbow" joint="elbow" class="proximal"/>
    <position name="wrist" joint="wrist" class="distal"/>
    <position name="pen_lift" joint="pen_lift" class="lift"/>
  </actuator>
</mujoco>
