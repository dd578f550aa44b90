<!--
  iCub upper body with both arms for shapeshaper, derived from the official iCubGazeboV2_5 URDF of the
  icub-models package by scripts/import_icub.py (see README.md beside this file).
  Licence: CC BY-SA 4.0, as the official model (see LICENSE). Do not edit by hand: re-run the script.
-->
<mujoco model="icub_bimanual">
  <compiler angle="radian" meshdir="meshes" autolimits="true" />
  <option timestep="0.002" integrator="implicitfast" />
  <default>
    <default class="icub">
      <joint damping="1" />
      <default class="visual">
        <geom type="mesh" contype="0" conaffinity="0" group="2" density="0" />
      </default>
      <default class="collision">
        <geom contype="2" conaffinity="0" group="4" density="0" rgba="0.3 0.6 0.9 0.4" />
      </default>
      <default class="tip">
        <geom contype="2" conaffinity="0" group="2" density="0" friction="0.25 0.005 0.0001" solref="0.004 1" solimp="0.95 0.99 0.0005" condim="3" />
      </default>
      <default class="bristle">
        <joint type="slide" axis="0 0 1" range="-0.005 0.0005" stiffness="300" damping="1.5" armature="0.001" springref="0" />
      </default>
      <default class="torso">
        <joint armature="0.2" actuatorgravcomp="true" />
        <position kp="400" kv="40" forcerange="-60 60" inheritrange="1" />
      </default>
      <default class="shoulder">
        <joint armature="0.05" actuatorgravcomp="true" />
        <position kp="200" kv="12" forcerange="-40 40" inheritrange="1" />
      </default>
      <default class="elbow">
        <joint armature="0.03" actuatorgravcomp="true" />
        <position kp="120" kv="6" forcerange="-20 20" inheritrange="1" />
      </default>
      <default class="wrist">
        <joint armature="0.02" actuatorgravcomp="true" />
        <position kp="60" kv="2.5" forcerange="-10 10" inheritrange="1" />
      </default>
    </default>
  </default>
  <asset>
    <material name="icub_2" rgba="1 1 1 1" specular="0.2" shininess="0.3" />
    <material name="icub_3" rgba="1 1 1 1" specular="0.2" shininess="0.3" />
    <material name="icub_red" rgba="0.635 0.137 0.114 1" specular="0.2" shininess="0.3" />
    <material name="icub_white" rgba="0.9 0.9 0.9 1" specular="0.2" shininess="0.3" />
    <material name="brush_wood" rgba="0.55 0.32 0.12 1" />
    <material name="brush_metal" rgba="0.7 0.7 0.72 1" specular="0.6" />
    <material name="brush_ink" rgba="0.08 0.08 0.35 1" />
    <material name="marker_magenta" rgba="0.92 0.08 0.82 1" emission="1" />
    <mesh name="chest_bb" file="sim_sea_2-5_chest_bb_prt-binary.stl" scale="0.001 0.001 0.001" />
    <mesh name="head" file="sim_sea_2-5_head_prt-binary.stl" scale="0.001 0.001 0.001" />
    <mesh name="l_elbow" file="sim_sea_2-5_l_elbow_prt-binary.stl" scale="0.001 0.001 0.001" />
    <mesh name="l_elbow_prosup" file="sim_sea_2-5_l_elbow_prosup_prt-binary.stl" scale="0.001 0.001 0.001" />
    <mesh name="l_forearm" file="sim_sea_2-5_l_forearm_prt-binary.stl" scale="0.001 0.001 0.001" />
    <mesh name="l_hand" file="sim_sea_2-5_l_hand_prt-binary.stl" scale="0.001 0.001 0.001" />
    <mesh name="l_shoulder_1" file="sim_sea_2-5_l_shoulder_1_prt-binary.stl" scale="0.001 0.001 0.001" />
    <mesh name="l_shoulder_2" file="sim_sea_2-5_l_shoulder_2_prt-binary.stl" scale="0.001 0.001 0.001" />
    <mesh name="l_upper_arm" file="sim_sea_2-5_l_upper_arm_prt-binary.stl" scale="0.001 0.001 0.001" />
    <mesh name="l_wrist_pitch" file="sim_sea_2-5_l_wrist_pitch_prt-binary.stl" scale="0.001 0.001 0.001" />
    <mesh name="lap_belt_1" file="sim_sea_2-5_lap_belt_1_prt-binary.stl" scale="0.001 0.001 0.001" />
    <mesh name="lap_belt_2" file="sim_sea_2-5_lap_belt_2_prt-binary.stl" scale="0.001 0.001 0.001" />
    <mesh name="neck_1" file="sim_sea_2-5_neck_1_prt-binary.stl" scale="0.001 0.001 0.001" />
    <mesh name="neck_2" file="sim_sea_2-5_neck_2_prt-binary.stl" scale="0.001 0.001 0.001" />
    <mesh name="r_elbow" file="sim_sea_2-5_r_elbow_prt-binary.stl" scale="0.001 0.001 0.001" />
    <mesh name="r_elbow_prosup" file="sim_sea_2-5_r_elbow_prosup_prt-binary.stl" scale="0.001 0.001 0.001" />
    <mesh name="r_forearm" file="sim_sea_2-5_r_forearm_prt-binary.stl" scale="0.001 0.001 0.001" />
    <mesh name="r_hand" file="sim_sea_2-5_r_hand_prt-binary.stl" scale="0.001 0.001 0.001" />
    <mesh name="r_shoulder_1" file="sim_sea_2-5_r_shoulder_1_prt-binary.stl" scale="0.001 0.001 0.001" />
    <mesh name="r_shoulder_2" file="sim_sea_2-5_r_shoulder_2_prt-binary.stl" scale="0.001 0.001 0.001" />
    <mesh name="r_upper_arm" file="sim_sea_2-5_r_upper_arm_prt-binary.stl" scale="0.001 0.001 0.001" />
    <mesh name="r_wrist_pitch" file="sim_sea_2-5_r_wrist_pitch_prt-binary.stl" scale="0.001 0.001 0.001" />
    <mesh name="root_link" file="sim_sea_2-5_root_link_prt-binary.stl" scale="0.001 0.001 0.001" />
  </asset>
  <worldbody>
    <body name="root_link" gravcomp="1" quat="0.707107 0 0 -0.707107" childclass="icub">
      <inertial pos="0.0248821 0.000103947 -0.0440806" quat="0.698966 0.697807 -0.1112 0.110211" mass="5.09143" diaginertia="0.0254684 0.0196552 0.0139679" />
      <geom class="visual" mesh="root_link" pos="-0.0364 0 0.032" quat="0.5 0.5 -0.5 -0.5" material="icub_white" />
      <geom class="collision" name="root_link_collision" type="capsule" fromto="0.0413988 0.0244487 -0.0509916 0.0415608 -0.0242895 -0.0511873" size="0.08168" />
      <body name="torso_1" pos="0 0.0270463 0" quat="0.5 0.5 -0.5 -0.5" gravcomp="1">
        <inertial pos="0.0270921 0.029148 -0.0004398" quat="0.99901 0.0379433 0.00514218 -0.0226347" mass="0.67144" diaginertia="0.000409169 0.000384587 0.00029894" />
        <joint name="torso_pitch" range="-0.349066 1.22173" damping="1" axis="1 0 0" class="torso" />
        <geom class="visual" mesh="lap_belt_1" pos="0.0270463 0.032 0.0364" quat="1 0 0 0" material="icub_white" group="3" />
        <geom class="collision" name="torso_1_collision" type="capsule" fromto="0.0267314 0.0298958 -0.0224064 0.0263439 0.0261877 0.00450781" size="0.03038" />
        <body name="torso_2" pos="0.0270463 0.032 -0.0573446" gravcomp="1">
          <inertial pos="-0.000113508 0.0361525 0.0570963" quat="0.706739 0.707474 -0.000124378 0.000167074" mass="0.425685" diaginertia="0.000829234 0.000604802 0.000436517" />
          <joint name="torso_roll" range="-0.523599 0.523599" damping="1" axis="0 0 -1" class="torso" />
          <geom class="visual" mesh="lap_belt_2" pos="0 0.1433 0.0386531" quat="1 0 0 0" material="icub_white" group="3" />
          <geom class="collision" name="torso_2_collision" type="capsule" fromto="-0.000578095 0.0134106 0.0535728 -0.00129311 0.0636814 0.0459924" size="0.04754" />
          <body name="chest" pos="0 0.05 0.0628421" gravcomp="1">
            <inertial pos="0.000188619 0.073091 -0.0472381" quat="0.715214 -0.0122676 0.00447094 0.698784" mass="7.638" diaginertia="0.0440944 0.0430339 0.0260442" />
            <joint name="torso_yaw" range="-0.872665 0.872665" damping="1" axis="0 -1 0" class="torso" />
            <geom class="visual" mesh="chest_bb" pos="0 0.0928 -0.024189" quat="1 0 0 0" material="icub_red" group="3" />
            <geom class="collision" name="chest_collision" type="capsule" fromto="0.00103613 0.0695667 -0.0243145 4.30575e-07 0.0744919 -0.0911709" size="0.1018" />
            <body name="neck_1" pos="-0.0143 0.172797 0.0053118" quat="0.96639 0.257081 0 0" gravcomp="1">
              <inertial pos="0.0143706 0.006567 -0.0063842" quat="0.653136 0.273947 -0.267243 0.653412" mass="0.125793" diaginertia="0.0100094 0.01 0.0099906" />
              <geom class="visual" mesh="neck_1" pos="0.0143 -0.079997 -0.0295008" quat="1 0 0 0" material="icub_white" group="3" />
              <geom class="collision" name="neck_1_collision" type="capsule" fromto="0.0103344 0.00504887 -0.0041083 0.0171804 0.00551528 -0.00447641" size="0.02373" />
              <body name="neck_2" pos="0.0143 0.0095 0.0208" quat="1 0 0 0" gravcomp="1">
                <inertial pos="-8.8573e-05 0.035225 -0.0195453" quat="0.661136 0.246639 -0.294213 0.644599" mass="0.177087" diaginertia="0.0100098 0.01 0.00999014" />
                <geom class="visual" mesh="neck_2" pos="0 -0.089497 -0.0503008" quat="1 0 0 0" material="icub_white" group="3" />
                <geom class="collision" name="neck_2_collision" type="capsule" fromto="-8.71598e-05 0.0100085 -0.0151791 -4.49731e-05 0.0528472 -0.0228998" size="0.02241" />
                <body name="head" pos="0 -0.022344 -0.0208" quat="1 0 0 0" gravcomp="1">
                  <inertial pos="-0.000574158 0.113511 -0.0075392" quat="0.995846 0.0892117 -0.0175278 -0.005068" mass="1.50691" diaginertia="0.00680747 0.00640004 0.00472579" />
                  <geom class="visual" mesh="head" pos="0 -0.067153 -0.0295008" quat="1 0 0 0" material="icub_3" group="3" />
                  <geom class="collision" name="head_collision" type="capsule" fromto="-0.00267711 0.118191 -0.0235782 -0.0019224 0.112378 -0.0025631" size="0.09268" />
                  <camera name="left_eye" pos="0.034 0.105047 0.0451907" quat="0.034777 0.00986631 0.961405 0.272752" fovy="38.5527" resolution="320 240" />
                  <camera name="right_eye" pos="-0.034 0.105047 0.0451907" quat="-0.034777 -0.00986631 0.961405 0.272752" fovy="38.5527" resolution="320 240" />
                </body>
              </body>
            </body>
            <body name="r_shoulder_1" pos="-0.120016 0.0928 0.0079693" quat="0 0.258819 0 0.965926" gravcomp="1">
              <inertial pos="-0.0122656 3.2e-05 -0.00321064" quat="0.923843 -0.00544345 0.382668 0.00707757" mass="0.114862" diaginertia="0.0100036 0.01 0.00999644" />
              <joint name="r_shoulder_pitch" range="-1.66679 0.174533" damping="1" axis="-0.965926 0 0.258819" class="shoulder" />
              <geom class="visual" mesh="r_shoulder_1" pos="0.0990079 0 -0.0265292" quat="1 0 0 0" material="icub_white" group="3" />
              <geom class="collision" name="r_shoulder_1_collision" type="capsule" fromto="-0.0143827 -3.14282e-05 -0.0109815 -0.00912039 0.000116441 0.00722837" size="0.01727" />
              <body name="r_shoulder_2" pos="-0.00758047 0 0.0142102" quat="0.707107 -0.183013 1.00849e-07 -0.683013" gravcomp="1">
                <inertial pos="-0.0214142 0.000271725 -0.0194402" quat="-0.0271128 0.922305 0.0516326 0.382037" mass="0.238162" diaginertia="0.0100103 0.01 0.00998966" />
                <joint name="r_shoulder_roll" range="0 2.80649" damping="1" axis="-0.258819 0 -0.965926" class="shoulder" />
                <geom class="visual" mesh="r_shoulder_2" pos="0.106588 2.31915e-07 -0.0407392" quat="1 0 0 0" material="icub_white" group="3" />
                <geom class="collision" name="r_shoulder_2_collision" type="capsule" fromto="-0.0201264 0.000812367 -0.0138166 -0.0177117 0.00154988 -0.0251748" size="0.03006" />
                <body name="r_shoulder_3" pos="-0.0253461 2.3275e-07 -0.00538765" quat="0.991445 -0.126079 -9.78946e-09 0.0337826" gravcomp="1">
                  <inertial pos="-0.0267621 -7e-06 0.0146999" quat="0.00233749 0.92387 0.00387844 0.38268" mass="0.35913" diaginertia="0.0100494 0.01 0.00995056" />
                  <joint name="r_shoulder_yaw" range="-0.645772 1.39626" damping="1" axis="0.965926 0 -0.258819" class="shoulder" />
                  <geom class="visual" mesh="r_upper_arm" pos="0.131934 0 -0.0353516" quat="1 0 0 0" material="icub_white" group="3" />
                  <geom class="collision" name="r_shoulder_3_collision" type="capsule" fromto="-0.033002 -0.000128481 0.0210891 -0.0187996 -4.23311e-05 0.0033123" size="0.02635" />
                  <body name="r_upper_arm" pos="-0.0508973 0 0.029167" quat="0.793353 0 -0.608761 0" gravcomp="1">
                    <inertial pos="-0.006087 0.000126 0.0293121" quat="0.699228 -0.138877 -0.135102 0.688143" mass="0.745104" diaginertia="0.000668512 0.000600751 0.000508005" />
                    <geom class="visual" mesh="r_elbow" pos="-0.015 0 -0.1933" quat="0.793353 0 0.608761 0" material="icub_red" group="3" />
                    <geom class="collision" name="r_upper_arm_collision" type="capsule" fromto="-0.0235033 3.96556e-05 0.047951 -0.0147536 -0.000305654 0.00952263" size="0.04791" />
                    <body name="r_elbow_1" pos="0 -0.0224999 0.07926" quat="0.793353 0 0.608761 0" gravcomp="1">
                      <inertial pos="-0.00673913 0.0188019 -0.00465769" quat="0.889627 0.287374 0.352074 0.0449803" mass="0.267903" diaginertia="0.0100112 0.0100037 0.00998517" />
                      <joint name="r_elbow" range="0.261799 1.85005" damping="1" axis="0 1 0" class="elbow" />
                      <geom class="visual" mesh="r_elbow_prosup" pos="0.25939 0.0224999 -0.0850326" quat="1 0 0 0" material="icub_red" group="3" />
                      <geom class="collision" name="r_elbow_1_collision" type="capsule" fromto="-0.0214821 0.022662 -0.00628048 -0.00240392 0.0133044 -0.00181302" size="0.02537" />
                      <body name="r_forearm" pos="-0.0384624 0.0224999 -0.00522317" gravcomp="1">
                        <inertial pos="-0.0404391 -0.000328 0.00532733" quat="0.380022 0.595027 0.594184 0.385319" mass="0.6347" diaginertia="0.000672292 0.000601594 0.000322074" />
                        <joint name="r_wrist_prosup" range="-1.0472 1.0472" damping="1" axis="0.965926 0 -0.258819" class="wrist" />
                        <geom class="visual" mesh="r_forearm" pos="0.296887 0 -0.0795506" quat="1 0 0 0" material="icub_red" />
                        <geom class="collision" name="r_forearm_collision" type="capsule" fromto="-0.0695967 -0.000449628 0.0153672 -0.0143061 -0.000418841 -0.00322263" size="0.0413" />
                        <body name="r_wrist_1" pos="-0.103505 7e-06 0.0251977" gravcomp="1">
                          <inertial pos="0.000986102 -0.001176 0.00410133" quat="0.920531 -0.046124 0.381345 0.0712175" mass="0.0362615" diaginertia="0.010001 0.01 0.00999904" />
                          <joint name="r_wrist_pitch" range="-1.39626 0.436332" damping="1" axis="0.258819 0 0.965926" class="wrist" />
                          <geom class="visual" mesh="r_wrist_pitch" pos="0.400392 -7e-06 -0.104748" quat="1 0 0 0" material="icub_white" />
                          <geom class="collision" name="r_wrist_1_collision" type="capsule" fromto="-0.0016223 -0.00132757 -0.00698536 0.00321926 -0.000781092 0.0115897" size="0.01139" />
                          <body name="r_hand" pos="0.000634106 -0.0194999 0.00236652" gravcomp="1">
                            <inertial pos="-0.0646682 0.0056002 0.0226813" quat="-0.112385 0.892031 0.231018 0.37186" mass="0.248289" diaginertia="0.0100407 0.010002 0.00995729" />
                            <joint name="r_wrist_yaw" range="-0.349066 0.436332" damping="1" axis="0 -1 0" class="wrist" />
                            <geom class="visual" mesh="r_hand" pos="0.399758 0.0194929 -0.107115" quat="1 0 0 0" material="icub_white" />
                            <geom class="collision" name="r_hand_collision" type="capsule" fromto="-0.102603 0.00389117 0.038944 -0.0319176 0.00582811 0.0135845" size="0.04305" />
                            <body name="r_brush" pos="-0.06 0 0.03" quat="0.92388 0 -0.382683 0" gravcomp="1">
                              <inertial pos="0 0 0.048" mass="0.012" diaginertia="1.6e-5 1.6e-5 2e-7" />
                              <geom class="collision" name="r_brush_handle" type="capsule" fromto="0 0 -0.03 0 0 0.102" size="0.0045" material="brush_wood" />
                              <geom class="visual" name="r_brush_handle_visual" type="capsule" fromto="0 0 -0.03 0 0 0.102" size="0.0045" material="brush_wood" />
                              <geom class="visual" name="r_brush_ferrule" type="cylinder" pos="0 0 0.096" size="0.005 0.006" material="brush_metal" />
                              <geom class="visual" name="r_brush_marker" type="sphere" pos="0 0 0.084" size="0.0065" material="marker_magenta" />
                              <site name="r_brush_marker" pos="0 0 0.084" size="0.001" group="5" />
                              <body name="r_brush_bristles" pos="0 0 0.102">
                                <inertial pos="0 0 0.009" mass="0.002" diaginertia="1e-7 1e-7 1e-8" />
                                <joint class="bristle" name="r_brush_bristle_slide" />
                                <geom class="visual" name="r_brush_bristles_visual" type="capsule" fromto="0 0 0 0 0 0.015" size="0.003" material="brush_ink" />
                                <geom class="tip" name="r_brush_tip_geom" type="sphere" pos="0 0 0.015" size="0.003" material="brush_ink" />
                                <site name="r_brush_tip" pos="0 0 0.018" size="0.002" rgba="1 0 1 1" />
                              </body>
                            </body>
                          </body>
                        </body>
                      </body>
                    </body>
                  </body>
                </body>
              </body>
            </body>
            <body name="l_shoulder_1" pos="0.120016 0.0928 0.0079693" gravcomp="1">
              <inertial pos="-0.008985 -3.3e-05 -0.0088998" quat="-0.00583024 0.923837 0.00758142 0.382666" mass="0.114882" diaginertia="0.0100036 0.01 0.00999644" />
              <joint name="l_shoulder_pitch" range="-1.66679 0.174533" damping="1" axis="0.965926 0 0.258819" class="shoulder" />
              <geom class="visual" mesh="l_shoulder_1" pos="-0.120257 0 -0.032223" quat="1 0 0 0" material="icub_white" group="3" />
              <geom class="collision" name="l_shoulder_1_collision" type="capsule" fromto="-0.0125908 -0.00020897 0.00301653 -0.00674845 -6.83841e-05 -0.0182991" size="0.01575" />
              <body name="l_shoulder_2" pos="-0.013671 0 0.0085204" quat="0.707107 0.183013 0 -0.683013" gravcomp="1">
                <inertial pos="0.0214746 0.000268958 -0.0194107" quat="0.922885 0.0218391 0.382274 -0.0409077" mass="0.238162" diaginertia="0.010013 0.01 0.00998696" />
                <joint name="l_shoulder_roll" range="0 2.80649" damping="1" axis="-0.258819 0 0.965926" class="shoulder" />
                <geom class="visual" mesh="l_shoulder_2" pos="-0.106587 1.10801e-07 -0.0407434" quat="1 0 0 0" material="icub_white" group="3" />
                <geom class="collision" name="l_shoulder_2_collision" type="capsule" fromto="0.0152464 -6.49564e-05 -0.0260449 0.019703 -0.000155748 -0.0117918" size="0.03025" />
                <body name="l_shoulder_3" pos="0.0253143 1.11636e-07 -0.00540062" quat="0.991445 -0.126079 9.78946e-09 -0.0337826" gravcomp="1">
                  <inertial pos="0.0267984 -1.6e-05 0.0146957" quat="0.923877 -0.00165731 0.382682 -0.00186016" mass="0.35913" diaginertia="0.0100496 0.01 0.00995042" />
                  <joint name="l_shoulder_yaw" range="-0.645772 1.39626" damping="1" axis="0.965926 0 0.258819" class="shoulder" />
                  <geom class="visual" mesh="l_upper_arm" pos="-0.131901 0 -0.0353428" quat="1 0 0 0" material="icub_white" group="3" />
                  <geom class="collision" name="l_shoulder_3_collision" type="capsule" fromto="0.0149621 0.000211641 0.00266293 0.0328829 0.00183434 0.0178587" size="0.02333" />
                  <body name="l_upper_arm" pos="0.0509301 0 0.0291758" quat="0 0.608761 0 0.793353" gravcomp="1">
                    <inertial pos="-0.006121 -0.000189 0.0293684" quat="0.677786 -0.137858 -0.136451 0.709212" mass="0.746799" diaginertia="0.000670999 0.000602619 0.000508174" />
                    <geom class="visual" mesh="l_elbow" pos="-0.015 0 -0.1933" quat="0 -0.608761 0 -0.793353" material="icub_red" group="3" />
                    <geom class="collision" name="l_upper_arm_collision" type="capsule" fromto="-0.0147487 0.000392243 0.0095477 -0.0235851 6.8992e-05 0.0480648" size="0.04786" />
                    <body name="l_elbow_1" pos="0 0.0339999 0.07926" quat="0 -0.608761 0 -0.793353" gravcomp="1">
                      <inertial pos="0.00673913 0.0303019 -0.00465769" quat="-0.287465 0.889618 -0.0449192 0.35203" mass="0.267903" diaginertia="0.0100112 0.0100037 0.00998517" />
                      <joint name="l_elbow" range="0.261799 1.85005" damping="1" axis="0 -1 0" class="elbow" />
                      <geom class="visual" mesh="l_elbow_prosup" pos="-0.25939 0.0339999 -0.0850326" quat="1 0 0 0" material="icub_red" group="3" />
                      <geom class="collision" name="l_elbow_1_collision" type="capsule" fromto="0.0037382 0.027026 -0.00206955 0.0209552 0.033457 -0.00537529" size="0.02697" />
                      <body name="l_forearm" pos="0.0384624 0.0339999 -0.00522317" gravcomp="1">
                        <inertial pos="0.0404512 -0.000686 0.00532363" quat="0.589221 0.393032 0.373008 0.599341" mass="0.636185" diaginertia="0.000674371 0.000605037 0.000323383" />
                        <joint name="l_wrist_prosup" range="-1.0472 1.0472" damping="1" axis="0.965926 0 0.258819" class="wrist" />
                        <geom class="visual" mesh="l_forearm" pos="-0.296887 0 -0.0795506" quat="1 0 0 0" material="icub_red" />
                        <geom class="collision" name="l_forearm_collision" type="capsule" fromto="0.0143997 -0.00185715 -0.00339703 0.0695558 -0.00155732 0.0151905" size="0.04126" />
                        <body name="l_wrist_1" pos="0.103428 7e-06 0.0254875" gravcomp="1">
                          <inertial pos="-0.000981314 -0.001178 0.00408346" quat="0.0459991 0.920546 -0.0710737 0.381351" mass="0.0362152" diaginertia="0.010001 0.01 0.00999904" />
                          <joint name="l_wrist_pitch" range="-1.39626 0.436332" damping="1" axis="0.258819 0 -0.965926" class="wrist" />
                          <geom class="visual" mesh="l_wrist_pitch" pos="-0.400315 -7e-06 -0.105038" quat="1 0 0 0" material="icub_white" />
                          <geom class="collision" name="l_wrist_1_collision" type="capsule" fromto="0.00156318 -0.00100839 -0.00688127 -0.00359945 -0.000936058 0.0113014" size="0.01158" />
                          <body name="l_hand" pos="-0.000634106 -0.0194999 0.00236652" gravcomp="1">
                            <inertial pos="0.064768 0.0056304 0.0226602" quat="0.893006 0.114436 0.372673 -0.224856" mass="0.247806" diaginertia="0.0100411 0.0100025 0.00995639" />
                            <joint name="l_wrist_yaw" range="-0.349066 0.436332" damping="1" axis="0 1 0" class="wrist" />
                            <geom class="visual" mesh="l_hand" pos="-0.39968 0.0194929 -0.107405" quat="1 0 0 0" material="icub_white" />
                            <geom class="collision" name="l_hand_collision" type="capsule" fromto="0.0340397 0.00513421 0.0180751 0.0993129 0.0032423 0.041057" size="0.04705" />
                            <body name="l_brush" pos="0.06 0 0.03" quat="0.92388 0 0.382683 0" gravcomp="1">
                              <inertial pos="0 0 0.048" mass="0.012" diaginertia="1.6e-5 1.6e-5 2e-7" />
                              <geom class="collision" name="l_brush_handle" type="capsule" fromto="0 0 -0.03 0 0 0.102" size="0.0045" material="brush_wood" />
                              <geom class="visual" name="l_brush_handle_visual" type="capsule" fromto="0 0 -0.03 0 0 0.102" size="0.0045" material="brush_wood" />
                              <geom class="visual" name="l_brush_ferrule" type="cylinder" pos="0 0 0.096" size="0.005 0.006" material="brush_metal" />
                              <geom class="visual" name="l_brush_marker" type="sphere" pos="0 0 0.084" size="0.0065" material="marker_magenta" />
                              <site name="l_brush_marker" pos="0 0 0.084" size="0.001" group="5" />
                              <body name="l_brush_bristles" pos="0 0 0.102">
                                <inertial pos="0 0 0.009" mass="0.002" diaginertia="1e-7 1e-7 1e-8" />
                                <joint class="bristle" name="l_brush_bristle_slide" />
                                <geom class="visual" name="l_brush_bristles_visual" type="capsule" fromto="0 0 0 0 0 0.015" size="0.003" material="brush_ink" />
                                <geom class="tip" name="l_brush_tip_geom" type="sphere" pos="0 0 0.015" size="0.003" material="brush_ink" />
                                <site name="l_brush_tip" pos="0 0 0.018" size="0.002" rgba="1 0 1 1" />
                              </body>
                            </body>
                          </body>
                        </body>
                      </body>
                    </body>
                  </body>
                </body>
              </body>
            </body>
          </body>
        </body>
      </body>
    </body>
  </worldbody>
  <actuator>
    <position class="torso" name="torso_pitch" joint="torso_pitch" />
    <position class="torso" name="torso_roll" joint="torso_roll" />
    <position class="torso" name="torso_yaw" joint="torso_yaw" />
    <position class="shoulder" name="l_shoulder_pitch" joint="l_shoulder_pitch" />
    <position class="shoulder" name="l_shoulder_roll" joint="l_shoulder_roll" />
    <position class="shoulder" name="l_shoulder_yaw" joint="l_shoulder_yaw" />
    <position class="elbow" name="l_elbow" joint="l_elbow" />
    <position class="wrist" name="l_wrist_prosup" joint="l_wrist_prosup" />
    <position class="wrist" name="l_wrist_pitch" joint="l_wrist_pitch" />
    <position class="wrist" name="l_wrist_yaw" joint="l_wrist_yaw" />
    <position class="shoulder" name="r_shoulder_pitch" joint="r_shoulder_pitch" />
    <position class="shoulder" name="r_shoulder_roll" joint="r_shoulder_roll" />
    <position class="shoulder" name="r_shoulder_yaw" joint="r_shoulder_yaw" />
    <position class="elbow" name="r_elbow" joint="r_elbow" />
    <position class="wrist" name="r_wrist_prosup" joint="r_wrist_prosup" />
    <position class="wrist" name="r_wrist_pitch" joint="r_wrist_pitch" />
    <position class="wrist" name="r_wrist_yaw" joint="r_wrist_yaw" />
  </actuator>
  <keyframe>
    <key name="home" qpos="0 0 0 0.1227 0.579 0.8332 1.2248 -0.1537 -0.617 0.0743 0 0.1229 0.5794 0.8334 1.2242 -0.1527 -0.6175 0.075 0" ctrl="0 0 0 0.1229 0.5794 0.8334 1.2242 -0.1527 -0.6175 0.075 0.1227 0.579 0.8332 1.2248 -0.1537 -0.617 0.0743" />
    <key name="home_left" qpos="0 0 0 0.1 0.8 0 0.3 0 0 0 0 0.1229 0.5794 0.8334 1.2242 -0.1527 -0.6175 0.075 0" ctrl="0 0 0 0.1229 0.5794 0.8334 1.2242 -0.1527 -0.6175 0.075 0.1 0.8 0 0.3 0 0 0" />
    <key name="home_right" qpos="0 0 0 0.1227 0.579 0.8332 1.2248 -0.1537 -0.617 0.0743 0 0.1 0.8 0 0.3 0 0 0 0" ctrl="0 0 0 0.1 0.8 0 0.3 0 0 0 0.1227 0.579 0.8332 1.2248 -0.1537 -0.617 0.0743" />
  </keyframe>
</mujoco>
