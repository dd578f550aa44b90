<!--
  A 6-DoF arm with a pen, written for shapeshaper's tests: base yaw, shoulder and elbow pitch,
  forearm roll, wrist pitch, wrist roll (the usual industrial layout), URDF-like limits (degrees),
  explicit inertias, and its own motors and sensors (shapeshaper drops them and drives the chain
  with position actuators). Frame: z up, y forward (toward the paper when it is mounted).
  The pen's tip is site "pen_tip", its z out of the pen.
-->
<mujoco model="arm6">
  <compiler angle="degree"/>
  <default>
    <joint type="hinge" damping="0.5" armature="0.01" limited="true"/>
    <geom type="capsule" rgba="0.25 0.45 0.75 1"/>
  </default>
  <worldbody>
    <body name="base">
      <geom name="base" type="cylinder" fromto="0 0 -0.02 0 0 0.06" size="0.05" rgba="0.3 0.3 0.3 1"/>
      <body name="link1" pos="0 0 0.06">
        <joint name="base_yaw" axis="0 0 1" range="-170 170"/>
        <inertial pos="0 0 0.03" mass="1.2" diaginertia="0.002 0.002 0.0015"/>
        <geom name="link1" fromto="0 0 0 0 0 0.06" size="0.04"/>
        <body name="link2" pos="0 0 0.06">
          <joint name="shoulder_pitch" axis="-1 0 0" range="-90 120"/>
          <inertial pos="0 0 0.11" mass="1.0" diaginertia="0.005 0.005 0.0006"/>
          <geom name="upper_arm" fromto="0 0 0 0 0 0.22" size="0.022"/>
          <body name="link3" pos="0 0 0.22">
            <joint name="elbow_pitch" axis="-1 0 0" range="-150 150"/>
            <inertial pos="0 0 0.05" mass="0.6" diaginertia="0.0012 0.0012 0.0002"/>
            <geom name="forearm_a" fromto="0 0 0 0 0 0.10" size="0.02"/>
            <body name="link4" pos="0 0 0.10">
              <joint name="forearm_roll" axis="0 0 1" range="-175 175"/>
              <inertial pos="0 0 0.05" mass="0.4" diaginertia="0.0008 0.0008 0.0001"/>
              <geom name="forearm_b" fromto="0 0 0 0 0 0.10" size="0.018"/>
              <body name="link5" pos="0 0 0.10">
                <joint name="wrist_pitch" axis="-1 0 0" range="-120 120"/>
                <inertial pos="0 0 0.02" mass="0.25" diaginertia="0.0001 0.0001 0.00005"/>
                <geom name="wrist" fromto="0 0 0 0 0 0.04" size="0.016"/>
                <body name="link6" pos="0 0 0.04">
                  <joint name="wrist_roll" axis="0 0 1" range="-175 175"/>
                  <inertial pos="0 0 0.03" mass="0.08" diaginertia="3e-5 3e-5 5e-6"/>
                  <geom name="pen" fromto="0 0 0 0 0 0.07" size="0.006" rgba="0.15 0.15 0.18 1"/>
                  <site name="pen_tip" pos="0 0 0.08" size="0.003"/>
                  <site name="flange" pos="0 0 0" size="0.003"/>
                </body>
              </body>
            </body>
          </body>
        </body>
      </body>
    </body>
  </worldbody>
  <actuator>
    <motor name="base_yaw" joint="base_yaw" gear="50"/>
    <motor name="shoulder_pitch" joint="shoulder_pitch" gear="50"/>
    <motor name="elbow_pitch" joint="elbow_pitch" gear="30"/>
  </actuator>
  <sensor>
    <actuatorfrc name="shoulder_torque" actuator="shoulder_pitch"/>
    <jointpos name="elbow_angle" joint="elbow_pitch"/>
  </sensor>
  <keyframe>
    <key name="home" qpos="0 0.5 1.6 0 0.7 0"/>  <!-- keyframes are in radians -->
  </keyframe>
</mujoco>
