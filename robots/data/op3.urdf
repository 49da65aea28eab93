<?xml version="1.0"?>
<!-- ROBOTIS OP3, built for upright from the published figures (MuJoCo Menagerie
     robotis_op3, Apache-2.0, derived from ROBOTIS' description): masses, centres of mass,
     principal inertias and joint frames as published; primitive collision shapes (boxes)
     sized to the links, in place of the published meshes. Units SI (m, kg, kg·m², rad,
     N·m, rad/s); frames x forward, y left, z up; every joint frame has rpy 0, so at zero
     angle the legs hang straight and the arms point sideways. 20 revolute joints, 3.147 kg.
     The inertias are the link-frame diagonals of the published principal moments turned
     by their published principal axes, off-diagonal terms dropped. Small servo-horn and
     servo-pair links (head pan, shoulder pitch, hip yaw, hip roll, ankle pitch) have no
     collision shape. The first collision shape of each foot is its sole. -->
<robot name="op3">
  <link name="body_link">
    <!-- trunk with electronics and battery; the IMU sits at this link's origin; box from the hips (z 0) to above the shoulders (z 0.13) -->
    <inertial>
      <origin xyz="-0.01501 0.00013 0.06582" rpy="0 0 0"/>
      <mass value="1.34928"/>
      <inertia ixx="0.0034" ixy="0" ixz="0" iyy="0.00297" iyz="0" izz="0.00317"/>
    </inertial>
    <collision>
      <origin xyz="-0.015 0 0.065" rpy="0 0 0"/>
      <geometry><box size="0.09 0.11 0.13"/></geometry>
    </collision>
  </link>
  <link name="head_pan_link">
    <!-- neck servo horn: no collision shape -->
    <inertial>
      <origin xyz="0.00233 0 0.00823" rpy="0 0 0"/>
      <mass value="0.01176"/>
      <inertia ixx="3.97e-06" ixy="0" ixz="0" iyy="1.65e-06" iyz="0" izz="3.87e-06"/>
    </inertial>
  </link>
  <link name="head_tilt_link">
    <!-- head: box around the centre of mass -->
    <inertial>
      <origin xyz="0.0023 -0.01863 0.0277" rpy="0 0 0"/>
      <mass value="0.13631"/>
      <inertia ixx="0.000106" ixy="0" ixz="0" iyy="8.72e-05" iyz="0" izz="4.53e-05"/>
    </inertial>
    <collision>
      <origin xyz="0.002 -0.019 0.035" rpy="0 0 0"/>
      <geometry><box size="0.08 0.08 0.07"/></geometry>
    </collision>
  </link>
  <joint name="head_pan" type="revolute">
    <parent link="body_link"/>
    <child link="head_pan_link"/>
    <origin xyz="-0.001 0 0.1365" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.8" upper="2.8" effort="5" velocity="6.5"/>
  </joint>
  <joint name="head_tilt" type="revolute">
    <parent link="head_pan_link"/>
    <child link="head_tilt_link"/>
    <origin xyz="0.01 0.019 0.0285" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-2.8" upper="2.8" effort="5" velocity="6.5"/>
  </joint>
  <link name="l_sho_pitch_link">
    <!-- shoulder servo horn: no collision shape -->
    <inertial>
      <origin xyz="0 0.00823 -0.00233" rpy="0 0 0"/>
      <mass value="0.01176"/>
      <inertia ixx="1.65e-06" ixy="0" ixz="0" iyy="3.87e-06" iyz="0" izz="3.97e-06"/>
    </inertial>
  </link>
  <link name="l_sho_roll_link">
    <!-- upper arm, along +y at zero angle (elbow at y 0.0904) -->
    <inertial>
      <origin xyz="-0.01844 0.04514 0.00028" rpy="0 0 0"/>
      <mass value="0.17758"/>
      <inertia ixx="0.000228" ixy="0" ixz="0" iyy="3.04e-05" iyz="0" izz="0.000235"/>
    </inertial>
    <collision>
      <origin xyz="-0.018 0.045 0" rpy="0 0 0"/>
      <geometry><box size="0.03 0.09 0.03"/></geometry>
    </collision>
  </link>
  <link name="l_el_link">
    <!-- forearm, along +y at zero angle -->
    <inertial>
      <origin xyz="-0.019 0.07033 0.0038" rpy="0 0 0"/>
      <mass value="0.04127"/>
      <inertia ixx="6.2e-05" ixy="0" ixz="0" iyy="1.23e-05" iyz="0" izz="6.85e-05"/>
    </inertial>
    <collision>
      <origin xyz="-0.019 0.065 0" rpy="0 0 0"/>
      <geometry><box size="0.03 0.12 0.03"/></geometry>
    </collision>
  </link>
  <joint name="l_sho_pitch" type="revolute">
    <parent link="body_link"/>
    <child link="l_sho_pitch_link"/>
    <origin xyz="-0.001 0.06 0.111" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.8" upper="2.8" effort="5" velocity="6.5"/>
  </joint>
  <joint name="l_sho_roll" type="revolute">
    <parent link="l_sho_pitch_link"/>
    <child link="l_sho_roll_link"/>
    <origin xyz="0.019 0.0285 -0.01" rpy="0 0 0"/>
    <axis xyz="-1 0 0"/>
    <limit lower="-2.8" upper="2.8" effort="5" velocity="6.5"/>
  </joint>
  <joint name="l_el" type="revolute">
    <parent link="l_sho_roll_link"/>
    <child link="l_el_link"/>
    <origin xyz="0 0.0904 -0.0001" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-2.8" upper="2.8" effort="5" velocity="6.5"/>
  </joint>
  <link name="r_sho_pitch_link">
    <!-- shoulder servo horn: no collision shape -->
    <inertial>
      <origin xyz="0 -0.00823 -0.00233" rpy="0 0 0"/>
      <mass value="0.01176"/>
      <inertia ixx="1.65e-06" ixy="0" ixz="0" iyy="3.87e-06" iyz="0" izz="3.97e-06"/>
    </inertial>
  </link>
  <link name="r_sho_roll_link">
    <!-- upper arm, along -y at zero angle (elbow at y 0.0904) -->
    <inertial>
      <origin xyz="-0.01844 -0.04514 0.00028" rpy="0 0 0"/>
      <mass value="0.17758"/>
      <inertia ixx="0.000228" ixy="0" ixz="0" iyy="3.04e-05" iyz="0" izz="0.000235"/>
    </inertial>
    <collision>
      <origin xyz="-0.018 -0.045 0" rpy="0 0 0"/>
      <geometry><box size="0.03 0.09 0.03"/></geometry>
    </collision>
  </link>
  <link name="r_el_link">
    <!-- forearm, along -y at zero angle -->
    <inertial>
      <origin xyz="-0.019 -0.07033 0.0038" rpy="0 0 0"/>
      <mass value="0.04127"/>
      <inertia ixx="6.2e-05" ixy="0" ixz="0" iyy="1.23e-05" iyz="0" izz="6.85e-05"/>
    </inertial>
    <collision>
      <origin xyz="-0.019 -0.065 0" rpy="0 0 0"/>
      <geometry><box size="0.03 0.12 0.03"/></geometry>
    </collision>
  </link>
  <joint name="r_sho_pitch" type="revolute">
    <parent link="body_link"/>
    <child link="r_sho_pitch_link"/>
    <origin xyz="-0.001 -0.06 0.111" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-2.8" upper="2.8" effort="5" velocity="6.5"/>
  </joint>
  <joint name="r_sho_roll" type="revolute">
    <parent link="r_sho_pitch_link"/>
    <child link="r_sho_roll_link"/>
    <origin xyz="0.019 -0.0285 -0.01" rpy="0 0 0"/>
    <axis xyz="-1 0 0"/>
    <limit lower="-2.8" upper="2.8" effort="5" velocity="6.5"/>
  </joint>
  <joint name="r_el" type="revolute">
    <parent link="r_sho_roll_link"/>
    <child link="r_el_link"/>
    <origin xyz="0 -0.0904 -0.0001" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-2.8" upper="2.8" effort="5" velocity="6.5"/>
  </joint>
  <link name="l_hip_yaw_link">
    <!-- hip yaw servo horn: no collision shape -->
    <inertial>
      <origin xyz="-0.00157 0 -0.00774" rpy="0 0 0"/>
      <mass value="0.01181"/>
      <inertia ixx="1.51e-06" ixy="0" ixz="0" iyy="4.3e-06" iyz="0" izz="4.12e-06"/>
    </inertial>
  </link>
  <link name="l_hip_roll_link">
    <!-- hip roll/pitch servo pair: no collision shape -->
    <inertial>
      <origin xyz="0.00388 0.00028 -0.01214" rpy="0 0 0"/>
      <mass value="0.17886"/>
      <inertia ixx="4.66e-05" ixy="0" ixz="0" iyy="0.000125" iyz="0" izz="0.000109"/>
    </inertial>
  </link>
  <link name="l_hip_pitch_link">
    <!-- thigh, hip pitch (z 0) to knee (z -0.11015), 15 mm clear of each end -->
    <inertial>
      <origin xyz="0.00059 -0.01901 -0.08408" rpy="0 0 0"/>
      <mass value="0.11543"/>
      <inertia ixx="0.000105" ixy="0" ixz="0" iyy="9.61e-05" iyz="0" izz="2.49e-05"/>
    </inertial>
    <collision>
      <origin xyz="0 -0.019 -0.055" rpy="0 0 0"/>
      <geometry><box size="0.04 0.035 0.08"/></geometry>
    </collision>
  </link>
  <link name="l_knee_link">
    <!-- shank, knee (z 0) to ankle pitch (z -0.11), 15 mm clear of each end -->
    <inertial>
      <origin xyz="0 -0.02151 -0.055" rpy="0 0 0"/>
      <mass value="0.04015"/>
      <inertia ixx="3.72e-05" ixy="0" ixz="0" iyy="2.75e-05" iyz="0" izz="1.51e-05"/>
    </inertial>
    <collision>
      <origin xyz="0 -0.019 -0.055" rpy="0 0 0"/>
      <geometry><box size="0.04 0.035 0.08"/></geometry>
    </collision>
  </link>
  <link name="l_ank_pitch_link">
    <!-- ankle pitch/roll servo pair: no collision shape -->
    <inertial>
      <origin xyz="-0.02022 -0.01872 0.01214" rpy="0 0 0"/>
      <mass value="0.17886"/>
      <inertia ixx="4.66e-05" ixy="0" ixz="0" iyy="0.000125" iyz="0" izz="0.000109"/>
    </inertial>
  </link>
  <link name="l_ank_roll_link">
    <!-- foot; first collision shape = sole: outline of the two published sole boxes, 0.127 x 0.078 x 0.008, bottom face 0.0305 below the ankle roll axis -->
    <inertial>
      <origin xyz="0.02373 0.01037 -0.0276" rpy="0 0 0"/>
      <mass value="0.06934"/>
      <inertia ixx="4.03e-05" ixy="0" ixz="0" iyy="7.87e-05" iyz="0" izz="0.000116"/>
    </inertial>
    <collision>
      <origin xyz="0.024 0.0125 -0.0265" rpy="0 0 0"/>
      <geometry><box size="0.127 0.078 0.008"/></geometry>
    </collision>
  </link>
  <joint name="l_hip_yaw" type="revolute">
    <parent link="body_link"/>
    <child link="l_hip_yaw_link"/>
    <origin xyz="0 0.035 0" rpy="0 0 0"/>
    <axis xyz="0 0 -1"/>
    <limit lower="-2.8" upper="2.8" effort="5" velocity="6.5"/>
  </joint>
  <joint name="l_hip_roll" type="revolute">
    <parent link="l_hip_yaw_link"/>
    <child link="l_hip_roll_link"/>
    <origin xyz="-0.024 0 -0.0285" rpy="0 0 0"/>
    <axis xyz="-1 0 0"/>
    <limit lower="-2.8" upper="2.8" effort="5" velocity="6.5"/>
  </joint>
  <joint name="l_hip_pitch" type="revolute">
    <parent link="l_hip_roll_link"/>
    <child link="l_hip_pitch_link"/>
    <origin xyz="0.0241 0.019 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.8" upper="2.8" effort="5" velocity="6.5"/>
  </joint>
  <joint name="l_knee" type="revolute">
    <parent link="l_hip_pitch_link"/>
    <child link="l_knee_link"/>
    <origin xyz="0 0 -0.11015" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.8" upper="2.8" effort="5" velocity="6.5"/>
  </joint>
  <joint name="l_ank_pitch" type="revolute">
    <parent link="l_knee_link"/>
    <child link="l_ank_pitch_link"/>
    <origin xyz="0 0 -0.11" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-2.8" upper="2.8" effort="5" velocity="6.5"/>
  </joint>
  <joint name="l_ank_roll" type="revolute">
    <parent link="l_ank_pitch_link"/>
    <child link="l_ank_roll_link"/>
    <origin xyz="-0.0241 -0.019 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-2.8" upper="2.8" effort="5" velocity="6.5"/>
  </joint>
  <link name="r_hip_yaw_link">
    <!-- hip yaw servo horn: no collision shape -->
    <inertial>
      <origin xyz="-0.00157 0 -0.00774" rpy="0 0 0"/>
      <mass value="0.01181"/>
      <inertia ixx="1.51e-06" ixy="0" ixz="0" iyy="4.3e-06" iyz="0" izz="4.12e-06"/>
    </inertial>
  </link>
  <link name="r_hip_roll_link">
    <!-- hip roll/pitch servo pair: no collision shape -->
    <inertial>
      <origin xyz="0.00388 -0.00028 -0.01214" rpy="0 0 0"/>
      <mass value="0.17886"/>
      <inertia ixx="4.66e-05" ixy="0" ixz="0" iyy="0.000125" iyz="0" izz="0.000109"/>
    </inertial>
  </link>
  <link name="r_hip_pitch_link">
    <!-- thigh, hip pitch (z 0) to knee (z -0.11015), 15 mm clear of each end -->
    <inertial>
      <origin xyz="0.00059 0.01901 -0.08408" rpy="0 0 0"/>
      <mass value="0.11543"/>
      <inertia ixx="0.000105" ixy="0" ixz="0" iyy="9.61e-05" iyz="0" izz="2.49e-05"/>
    </inertial>
    <collision>
      <origin xyz="0 0.019 -0.055" rpy="0 0 0"/>
      <geometry><box size="0.04 0.035 0.08"/></geometry>
    </collision>
  </link>
  <link name="r_knee_link">
    <!-- shank, knee (z 0) to ankle pitch (z -0.11), 15 mm clear of each end -->
    <inertial>
      <origin xyz="0 0.02151 -0.055" rpy="0 0 0"/>
      <mass value="0.04015"/>
      <inertia ixx="3.72e-05" ixy="0" ixz="0" iyy="2.75e-05" iyz="0" izz="1.51e-05"/>
    </inertial>
    <collision>
      <origin xyz="0 0.019 -0.055" rpy="0 0 0"/>
      <geometry><box size="0.04 0.035 0.08"/></geometry>
    </collision>
  </link>
  <link name="r_ank_pitch_link">
    <!-- ankle pitch/roll servo pair: no collision shape -->
    <inertial>
      <origin xyz="-0.02022 0.01872 0.01214" rpy="0 0 0"/>
      <mass value="0.17886"/>
      <inertia ixx="4.66e-05" ixy="0" ixz="0" iyy="0.000125" iyz="0" izz="0.000109"/>
    </inertial>
  </link>
  <link name="r_ank_roll_link">
    <!-- foot; first collision shape = sole: outline of the two published sole boxes, 0.127 x 0.078 x 0.008, bottom face 0.0305 below the ankle roll axis -->
    <inertial>
      <origin xyz="0.02373 -0.01037 -0.0276" rpy="0 0 0"/>
      <mass value="0.06934"/>
      <inertia ixx="4.03e-05" ixy="0" ixz="0" iyy="7.87e-05" iyz="0" izz="0.000116"/>
    </inertial>
    <collision>
      <origin xyz="0.024 -0.0125 -0.0265" rpy="0 0 0"/>
      <geometry><box size="0.127 0.078 0.008"/></geometry>
    </collision>
  </link>
  <joint name="r_hip_yaw" type="revolute">
    <parent link="body_link"/>
    <child link="r_hip_yaw_link"/>
    <origin xyz="0 -0.035 0" rpy="0 0 0"/>
    <axis xyz="0 0 -1"/>
    <limit lower="-2.8" upper="2.8" effort="5" velocity="6.5"/>
  </joint>
  <joint name="r_hip_roll" type="revolute">
    <parent link="r_hip_yaw_link"/>
    <child link="r_hip_roll_link"/>
    <origin xyz="-0.024 0 -0.0285" rpy="0 0 0"/>
    <axis xyz="-1 0 0"/>
    <limit lower="-2.8" upper="2.8" effort="5" velocity="6.5"/>
  </joint>
  <joint name="r_hip_pitch" type="revolute">
    <parent link="r_hip_roll_link"/>
    <child link="r_hip_pitch_link"/>
    <origin xyz="0.0241 -0.019 0" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-2.8" upper="2.8" effort="5" velocity="6.5"/>
  </joint>
  <joint name="r_knee" type="revolute">
    <parent link="r_hip_pitch_link"/>
    <child link="r_knee_link"/>
    <origin xyz="0 0 -0.11015" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-2.8" upper="2.8" effort="5" velocity="6.5"/>
  </joint>
  <joint name="r_ank_pitch" type="revolute">
    <parent link="r_knee_link"/>
    <child link="r_ank_pitch_link"/>
    <origin xyz="0 0 -0.11" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.8" upper="2.8" effort="5" velocity="6.5"/>
  </joint>
  <joint name="r_ank_roll" type="revolute">
    <parent link="r_ank_pitch_link"/>
    <child link="r_ank_roll_link"/>
    <origin xyz="-0.0241 0.019 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-2.8" upper="2.8" effort="5" velocity="6.5"/>
  </joint>
</robot>
