<?xml version="1.0"?>
<!--
  biped12: a 12-DOF variant of the thesis biped (Sharma 2021, ch. 3.1 / 5.1) that GOES BEYOND
  THE THESIS: Table 3.2 has no ankle roll. Added: ankle roll -30..30 deg (eversion +), hip roll
  -45..45 deg (the thesis: 0..45), and a stance wide enough to turn in (hips at y = +-0.11 m,
  soles centred under the ankles, 130 mm apart). Everything else is the thesis robot below.
  SI units (m, kg, rad). Frames: x forward, y left, z up. Generated once from the numbers
  below; urdf/README.md explains every choice at more length.

  Interpretations of Table 3.1 (mm):
  * foot 240 long x 90 wide x 100 high -> foot box 0.24 x 0.09 x 0.10; the ankle axis sits on
    the top face, 30 mm behind the box centre (heel shorter than forefoot); biped12: the sole
    is centred under the ankle sideways (the thesis robot's sits 32.5 mm medially).
  * lower leg 380 high, "diameter" 370; upper leg 380 high, "diameter" 480: a 370/480 mm
    diameter is impossible on a 380 mm segment, so they are read as circumferences
    (thesis digest section 2): shank cylinder diameter 0.370/pi = 0.118 m, thigh 0.480/pi = 0.153 m.
  * torso "length" 330 is read as the hip-to-hip (lateral) extent and "width" 150 as its depth
    (front-back), so that both 153 mm thighs fit under it; the torso height (0.20 m) is not in
    the thesis (our choice). Hip joint centres at y = +-0.11 on the torso's bottom face (biped12).
  * Standing hip height = 0.38 + 0.38 + 0.10 = 0.86 m.
  Masses: de Leva (1996) segment mass fractions of a 50 kg reference body:
    torso = trunk 43.46 % (it carries the camera, battery and computer of the missing upper
    body) minus the four 0.2 kg hip-motor links and the 0.1 kg camera; thigh 14.16 %,
    shank 4.33 % (biped12: less the 0.1 kg ankle-roll link), foot 1.37 %. Inertias are those of the uniform solids (box / cylinder).
  Collision: torso box, thigh cylinder starting 80 mm below the hip axis (so a 45 deg hip
    swing does not dig into the torso), shank cylinder, foot box; the hip-motor links and
    the camera have none. Load with URDF_USE_SELF_COLLISION_EXCLUDE_PARENT; the shank-foot
    pair (joined through the shapeless ankle link) is excluded by the simulator.
  Joints (Table 3.2 "proposed humanoid leg" ranges; effort/velocity are our choice):
    hip yaw   -45..45  (as table)             60 N m, 6 rad/s
    hip roll  -45..45  (table 0..45; biped12 rolls both ways)               150 N m
    hip pitch -45..100 (table -15..100; widened to admit the -45..45 learning grid) 150 N m
    knee       0..100  (as table; admits the 0..90 grid)                     150 N m
    ankle     -30..30  (table -20..30; widened to admit the -30..30 grid)    100 N m
    ankle roll -30..30 (not in the thesis; biped12)                          100 N m
  Sign convention (both legs, mirrored): + hip pitch = flexion (thigh forward),
    + knee = flexion (shank backward), + ankle = dorsiflexion (toes up),
    + hip roll = abduction (leg outward), + hip yaw = toe-out,
    + ankle roll = eversion (sole turns outward).
  Joint damping 1 N m s/rad: Appendix D bipedalparameters.m.
  camera_link: fixed on the torso front face, looking forward (+x), pitched 35 deg down (biped12:
  at its walking height it sees the ground from 0.5 m to beyond 4 m ahead).
-->
<robot name="biped12">
  <material name="torso_grey"><color rgba="0.55 0.57 0.6 1"/></material>
  <material name="leg_blue"><color rgba="0.1 0.3 0.7 1"/></material>
  <material name="foot_dark"><color rgba="0.15 0.15 0.15 1"/></material>
  <material name="camera_black"><color rgba="0 0 0 1"/></material>
  <link name="torso">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="20.83"/>
      <inertia ixx="0.258466" ixy="0" ixz="0" iyy="0.10849" iyz="0" izz="0.228089"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.15 0.33 0.2"/></geometry>
      <material name="torso_grey"/>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.15 0.33 0.2"/></geometry>
    </collision>
  </link>
  <link name="camera_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.1"/>
      <inertia ixx="4.33333e-05" ixy="0" ixz="0" iyy="2.08333e-05" iyz="0" izz="3.75e-05"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.03 0.06 0.04"/></geometry>
      <material name="camera_black"/>
    </visual>
  </link>
  <joint name="camera_mount" type="fixed">
    <parent link="torso"/>
    <child link="camera_link"/>
    <origin xyz="0.09 0 0.05" rpy="0 0.610865 0"/>
  </joint>
  <link name="left_hip_yaw_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.2"/>
      <inertia ixx="8.33333e-05" ixy="0" ixz="0" iyy="8.33333e-05" iyz="0" izz="8.33333e-05"/>
    </inertial>
  </link>
  <link name="left_hip_roll_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.2"/>
      <inertia ixx="8.33333e-05" ixy="0" ixz="0" iyy="8.33333e-05" iyz="0" izz="8.33333e-05"/>
    </inertial>
  </link>
  <link name="left_thigh">
    <inertial>
      <origin xyz="0 0 -0.19" rpy="0 0 0"/>
      <mass value="7.08"/>
      <inertia ixx="0.0955259" ixy="0" ixz="0" iyy="0.0955259" iyz="0" izz="0.0206598"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.19" rpy="0 0 0"/>
      <geometry><cylinder radius="0.0763944" length="0.38"/></geometry>
      <material name="leg_blue"/>
    </visual>
    <collision>
      <origin xyz="0 0 -0.23" rpy="0 0 0"/>
      <geometry><cylinder radius="0.0763944" length="0.3"/></geometry>
    </collision>
  </link>
  <link name="left_shank">
    <inertial>
      <origin xyz="0 0 -0.19" rpy="0 0 0"/>
      <mass value="2.065"/>
      <inertia ixx="0.026639" ixy="0" ixz="0" iyy="0.026639" iyz="0" izz="0.00358042"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.19" rpy="0 0 0"/>
      <geometry><cylinder radius="0.0588873" length="0.38"/></geometry>
      <material name="leg_blue"/>
    </visual>
    <collision>
      <origin xyz="0 0 -0.19" rpy="0 0 0"/>
      <geometry><cylinder radius="0.0588873" length="0.38"/></geometry>
    </collision>
  </link>
  <link name="left_ankle_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.1"/>
      <inertia ixx="2.66667e-05" ixy="0" ixz="0" iyy="2.66667e-05" iyz="0" izz="2.66667e-05"/>
    </inertial>
  </link>
  <link name="left_foot">
    <inertial>
      <origin xyz="0.03 -0 -0.05" rpy="0 0 0"/>
      <mass value="0.685"/>
      <inertia ixx="0.00103321" ixy="0" ixz="0" iyy="0.00385883" iyz="0" izz="0.00375038"/>
    </inertial>
    <visual>
      <origin xyz="0.03 -0 -0.05" rpy="0 0 0"/>
      <geometry><box size="0.24 0.09 0.1"/></geometry>
      <material name="foot_dark"/>
    </visual>
    <collision>
      <origin xyz="0.03 -0 -0.05" rpy="0 0 0"/>
      <geometry><box size="0.24 0.09 0.1"/></geometry>
    </collision>
  </link>
  <joint name="left_hip_yaw" type="revolute">
    <parent link="torso"/>
    <child link="left_hip_yaw_link"/>
    <origin xyz="0 0.11 -0.1" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.785398163" upper="0.785398163" effort="60" velocity="6"/>
    <dynamics damping="1" friction="0"/>
  </joint>
  <joint name="left_hip_roll" type="revolute">
    <parent link="left_hip_yaw_link"/>
    <child link="left_hip_roll_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.785398163" upper="0.785398163" effort="150" velocity="6"/>
    <dynamics damping="1" friction="0"/>
  </joint>
  <joint name="left_hip_pitch" type="revolute">
    <parent link="left_hip_roll_link"/>
    <child link="left_thigh"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-0.785398163" upper="1.745329252" effort="150" velocity="6"/>
    <dynamics damping="1" friction="0"/>
  </joint>
  <joint name="left_knee_pitch" type="revolute">
    <parent link="left_thigh"/>
    <child link="left_shank"/>
    <origin xyz="0 0 -0.38" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="0.000000000" upper="1.745329252" effort="150" velocity="6"/>
    <dynamics damping="1" friction="0"/>
  </joint>
  <joint name="left_ankle_pitch" type="revolute">
    <parent link="left_shank"/>
    <child link="left_ankle_link"/>
    <origin xyz="0 0 -0.38" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-0.523598776" upper="0.523598776" effort="100" velocity="6"/>
    <dynamics damping="1" friction="0"/>
  </joint>
  <joint name="left_ankle_roll" type="revolute">
    <parent link="left_ankle_link"/>
    <child link="left_foot"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.523598776" upper="0.523598776" effort="100" velocity="6"/>
    <dynamics damping="1" friction="0"/>
  </joint>
  <link name="right_hip_yaw_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.2"/>
      <inertia ixx="8.33333e-05" ixy="0" ixz="0" iyy="8.33333e-05" iyz="0" izz="8.33333e-05"/>
    </inertial>
  </link>
  <link name="right_hip_roll_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.2"/>
      <inertia ixx="8.33333e-05" ixy="0" ixz="0" iyy="8.33333e-05" iyz="0" izz="8.33333e-05"/>
    </inertial>
  </link>
  <link name="right_thigh">
    <inertial>
      <origin xyz="0 0 -0.19" rpy="0 0 0"/>
      <mass value="7.08"/>
      <inertia ixx="0.0955259" ixy="0" ixz="0" iyy="0.0955259" iyz="0" izz="0.0206598"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.19" rpy="0 0 0"/>
      <geometry><cylinder radius="0.0763944" length="0.38"/></geometry>
      <material name="leg_blue"/>
    </visual>
    <collision>
      <origin xyz="0 0 -0.23" rpy="0 0 0"/>
      <geometry><cylinder radius="0.0763944" length="0.3"/></geometry>
    </collision>
  </link>
  <link name="right_shank">
    <inertial>
      <origin xyz="0 0 -0.19" rpy="0 0 0"/>
      <mass value="2.065"/>
      <inertia ixx="0.026639" ixy="0" ixz="0" iyy="0.026639" iyz="0" izz="0.00358042"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.19" rpy="0 0 0"/>
      <geometry><cylinder radius="0.0588873" length="0.38"/></geometry>
      <material name="leg_blue"/>
    </visual>
    <collision>
      <origin xyz="0 0 -0.19" rpy="0 0 0"/>
      <geometry><cylinder radius="0.0588873" length="0.38"/></geometry>
    </collision>
  </link>
  <link name="right_ankle_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.1"/>
      <inertia ixx="2.66667e-05" ixy="0" ixz="0" iyy="2.66667e-05" iyz="0" izz="2.66667e-05"/>
    </inertial>
  </link>
  <link name="right_foot">
    <inertial>
      <origin xyz="0.03 0 -0.05" rpy="0 0 0"/>
      <mass value="0.685"/>
      <inertia ixx="0.00103321" ixy="0" ixz="0" iyy="0.00385883" iyz="0" izz="0.00375038"/>
    </inertial>
    <visual>
      <origin xyz="0.03 0 -0.05" rpy="0 0 0"/>
      <geometry><box size="0.24 0.09 0.1"/></geometry>
      <material name="foot_dark"/>
    </visual>
    <collision>
      <origin xyz="0.03 0 -0.05" rpy="0 0 0"/>
      <geometry><box size="0.24 0.09 0.1"/></geometry>
    </collision>
  </link>
  <joint name="right_hip_yaw" type="revolute">
    <parent link="torso"/>
    <child link="right_hip_yaw_link"/>
    <origin xyz="0 -0.11 -0.1" rpy="0 0 0"/>
    <axis xyz="0 0 -1"/>
    <limit lower="-0.785398163" upper="0.785398163" effort="60" velocity="6"/>
    <dynamics damping="1" friction="0"/>
  </joint>
  <joint name="right_hip_roll" type="revolute">
    <parent link="right_hip_yaw_link"/>
    <child link="right_hip_roll_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="-1 0 0"/>
    <limit lower="-0.785398163" upper="0.785398163" effort="150" velocity="6"/>
    <dynamics damping="1" friction="0"/>
  </joint>
  <joint name="right_hip_pitch" type="revolute">
    <parent link="right_hip_roll_link"/>
    <child link="right_thigh"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-0.785398163" upper="1.745329252" effort="150" velocity="6"/>
    <dynamics damping="1" friction="0"/>
  </joint>
  <joint name="right_knee_pitch" type="revolute">
    <parent link="right_thigh"/>
    <child link="right_shank"/>
    <origin xyz="0 0 -0.38" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="0.000000000" upper="1.745329252" effort="150" velocity="6"/>
    <dynamics damping="1" friction="0"/>
  </joint>
  <joint name="right_ankle_pitch" type="revolute">
    <parent link="right_shank"/>
    <child link="right_ankle_link"/>
    <origin xyz="0 0 -0.38" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-0.523598776" upper="0.523598776" effort="100" velocity="6"/>
    <dynamics damping="1" friction="0"/>
  </joint>
  <joint name="right_ankle_roll" type="revolute">
    <parent link="right_ankle_link"/>
    <child link="right_foot"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="-1 0 0"/>
    <limit lower="-0.523598776" upper="0.523598776" effort="100" velocity="6"/>
    <dynamics damping="1" friction="0"/>
  </joint>
</robot>
