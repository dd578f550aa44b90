<!--
  The bimanual drawing room: the drawing room (scenes/drawing_room.xml) with both of the iCub's
  arms free, a brush in each hand, facing a board and a sheet wide enough for two drawing areas,
  one per arm, mirrored about the robot's mid-plane x = 0 and both in the eyes' view (the eyes
  verge on the paper between them). World frame = the paper's egocentric frame: origin at the
  waist, x to the robot's right, y forward, z up. Metres, radians.
-->
<mujoco model="drawing_room_bimanual">
  <include file="../assets/icub_mjcf/icub_bimanual.xml"/>

  <statistic center="0 0.15 0.05" extent="0.8"/>

  <visual>
    <!-- fast software rendering: no shadows, no multisampling, no reflections -->
    <global offwidth="640" offheight="480" azimuth="-120" elevation="-15"/>
    <quality shadowsize="0" offsamples="0" numslices="8" numstacks="8"/>
    <headlight ambient="0.45 0.45 0.45" diffuse="0.45 0.45 0.45" specular="0.05 0.05 0.05"/>
    <map znear="0.02" zfar="5"/>
  </visual>

  <default>
    <default class="room">
      <!-- room geoms collide with the robot's geoms (contype 2) only -->
      <geom contype="0" conaffinity="2" group="0" density="0"/>
    </default>
    <default class="room_visual">
      <geom contype="0" conaffinity="0" group="0" density="0"/>
    </default>
    <default class="sponge">
      <!-- the sponge between board and paper: a spring along y (into the board) -->
      <joint type="slide" axis="0 1 0" range="-0.0005 0.02" stiffness="500" damping="6" armature="0.02" springref="0"/>
    </default>
  </default>

  <asset>
    <material name="paper_white" rgba="0.97 0.97 0.95 1" specular="0" shininess="0"/>
    <!-- the paper's face as the eyes see it: a 2-D texture the ink is painted into
         (shapeshaper.world.ink; 0.5 mm per texel over the 480 x 300 mm sheet) -->
    <texture name="paper_ink" type="2d" builtin="flat" rgb1="1 1 1" rgb2="1 1 1" width="960" height="600"/>
    <material name="paper_face" texture="paper_ink" rgba="0.97 0.97 0.95 1" specular="0" shininess="0"/>
    <material name="sponge_yellow" rgba="0.93 0.82 0.35 1" specular="0"/>
    <material name="board_grey" rgba="0.42 0.42 0.45 1" specular="0.1"/>
    <material name="floor_grey" rgba="0.72 0.72 0.70 1" specular="0"/>
    <material name="pen_body" rgba="0.15 0.15 0.18 1"/>
    <material name="pen_green" rgba="0.05 0.85 0.12 1" emission="1"/>
  </asset>

  <worldbody>
    <light name="key" pos="0.4 -0.6 1.2" dir="-0.3 0.6 -1" directional="true" castshadow="false"
           diffuse="0.5 0.5 0.5" specular="0.1 0.1 0.1"/>
    <geom name="floor" class="room_visual" type="plane" pos="0 0 -0.62" size="2 2 0.05" material="floor_grey"/>

    <!-- rigid board (2 cm) on a stand; its front face is the back of the sponge at y = 0.3505 -->
    <body name="board" pos="0 0.3605 -0.06">
      <geom name="board" class="room" type="box" size="0.29 0.01 0.19" material="board_grey"/>
      <geom name="board_stand" class="room_visual" type="box" pos="0 0.05 -0.38" size="0.03 0.03 0.19"
            material="board_grey"/>
      <!-- sponge + paper, sprung: a force F into the board compresses the sponge by F / 500 N/m -->
      <body name="sheet" pos="0 -0.01 0">
        <joint name="sponge" class="sponge"/>
        <inertial pos="0 -0.015 0" mass="0.05" diaginertia="1e-4 1e-4 1e-4"/>
        <geom name="sponge" class="room_visual" type="box" pos="0 -0.015 0" size="0.28 0.015 0.18"
              material="sponge_yellow"/>
        <!-- the paper: front surface at y = 0.32 m in the world at rest -->
        <geom name="paper" class="room" type="box" pos="0 -0.03025 0" size="0.24 0.00025 0.15"
              material="paper_white" friction="0.3 0.005 0.0001" solref="0.004 1" solimp="0.95 0.99 0.0005"/>
        <!-- its visible face: a 0.1 mm film on the collision box, facing -y (toward the robot);
             the texture runs along x (columns) and down z (rows): row 0 at the top edge -->
        <geom name="paper_face" class="room_visual" type="box" pos="0 -0.03055 0"
              size="0.24 0.00005 0.15" material="paper_face"/>
        <!-- one drawing area per arm, 160 x 120 mm, centres 90 mm either side of the mid-plane and
             40 mm below the paper's centre: both inside both eyes' images with a margin of 20 px -->
        <site name="drawing_area_left" type="box" pos="-0.09 -0.0305 -0.04" size="0.08 0.0002 0.06"
              rgba="0.2 0.4 1 0.15" group="5"/>
        <site name="drawing_area_right" type="box" pos="0.09 -0.0305 -0.04" size="0.08 0.0002 0.06"
              rgba="0.2 0.4 1 0.15" group="5"/>
      </body>
    </body>

    <!-- the teacher's pen: moved by the teacher (mocap), a green marker at its tip, no ink -->
    <body name="teacher_pen" mocap="true" pos="0.45 0.2 0.45">
      <geom name="teacher_pen_body" class="room_visual" type="capsule" fromto="0.006 -0.012 -0.005 0.08 -0.1 -0.07" size="0.006"
            material="pen_body"/>
      <geom name="teacher_pen_marker" class="room_visual" type="sphere" pos="0 -0.007 0" size="0.007"
            material="pen_green"/>
      <site name="teacher_pen_tip" pos="0 0 0" size="0.001"/>
    </body>

    <camera name="overview" pos="-0.85 -0.55 0.5" xyaxes="0.636 -0.772 0 0.345 0.284 0.895" fovy="45"/>
  </worldbody>
</mujoco>
