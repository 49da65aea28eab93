<?xml version="1.0"?>
<!-- Jupp's URDF whose left foot's first collision shape (the sole) is a sphere, not a box: refused naming l_foot. -->
<!-- Jupp, a KidSize humanoid after the NimbRo robot of the IROS 2006 paper: 0.60 m tall,
     2.3 kg, 19 revolute joints. Primitive shapes only. Frames: x forward, y left, z up;
     every joint axis points along +x, +y or +z of its parent frame at zero angle, so a
     positive hip/knee/ankle pitch swings the foot backward and a positive roll moves it left.
     Generated once by hand-written tables; edit freely (the simulator reads only this file
     and jupp.ron). -->
<robot name="jupp">
  <link name="trunk">
    <!-- upper body with electronics, battery and head; the IMU sits at this link's origin -->
    <inertial>
      <origin xyz="0 0 0.0165" rpy="0 0 0"/>
      <mass value="0.85"/>
      <inertia ixx="0.00430525" ixy="0" ixz="0" iyy="0.00355525" iyz="0" izz="0.0014225"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.07 0.13 0.15"/></geometry>
    </collision>
    <collision>
      <origin xyz="0 0 0.14" rpy="0 0 0"/>
      <geometry><box size="0.06 0.06 0.1"/></geometry>
    </collision>
  </link>
  <link name="pelvis">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.15"/>
      <inertia ixx="0.00013625" ixy="0" ixz="0" iyy="5.625e-05" iyz="0" izz="0.00017"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.06 0.1 0.03"/></geometry>
    </collision>
  </link>
  <joint name="trunk_pitch" type="revolute">
    <parent link="trunk"/>
    <child link="pelvis"/>
    <origin xyz="0 0 -0.09" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.5" upper="0.8" effort="4" velocity="6"/>
  </joint>
  <link name="l_hip_yaw_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.03"/>
      <inertia ixx="4.5e-06" ixy="0" ixz="0" iyy="4.5e-06" iyz="0" izz="4.5e-06"/>
    </inertial>
  </link>
  <link name="l_hip_roll_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.03"/>
      <inertia ixx="4.5e-06" ixy="0" ixz="0" iyy="4.5e-06" iyz="0" izz="4.5e-06"/>
    </inertial>
  </link>
  <link name="l_thigh">
    <inertial>
      <origin xyz="0 0 -0.065" rpy="0 0 0"/>
      <mass value="0.17"/>
      <inertia ixx="0.000268104" ixy="0" ixz="0" iyy="0.000262083" iyz="0" izz="5.13542e-05"/>
    </inertial>
    <collision>
      <origin xyz="0 0 -0.065" rpy="0 0 0"/>
      <geometry><box size="0.04 0.045 0.12"/></geometry>
    </collision>
  </link>
  <link name="l_shank">
    <inertial>
      <origin xyz="0 0 -0.065" rpy="0 0 0"/>
      <mass value="0.13"/>
      <inertia ixx="0.000200417" ixy="0" ixz="0" iyy="0.000200417" iyz="0" izz="3.46667e-05"/>
    </inertial>
    <collision>
      <origin xyz="0 0 -0.065" rpy="0 0 0"/>
      <geometry><box size="0.04 0.04 0.12"/></geometry>
    </collision>
  </link>
  <link name="l_ankle_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.03"/>
      <inertia ixx="4.5e-06" ixy="0" ixz="0" iyy="4.5e-06" iyz="0" izz="4.5e-06"/>
    </inertial>
  </link>
  <link name="l_foot">
    <!-- sole: 10 cm x 6 cm, bottom face 3 cm below the ankle axes, centre 5 mm ahead of them -->
    <inertial>
      <origin xyz="0.005 0 -0.02" rpy="0 0 0"/>
      <mass value="0.12"/>
      <inertia ixx="3.744e-05" ixy="0" ixz="0" iyy="0.00010144" iyz="0" izz="0.000136"/>
    </inertial>
    <collision>
      <origin xyz="0.005 0 -0.024" rpy="0 0 0"/>
      <geometry><sphere radius="0.03"/></geometry>
    </collision>
  </link>
  <joint name="l_hip_yaw" type="revolute">
    <parent link="pelvis"/>
    <child link="l_hip_yaw_link"/>
    <origin xyz="0 0.037 -0.025" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.8" upper="0.8" effort="4" velocity="6"/>
  </joint>
  <joint name="l_hip_roll" type="revolute">
    <parent link="l_hip_yaw_link"/>
    <child link="l_hip_roll_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.6" upper="0.6" effort="4" velocity="6"/>
  </joint>
  <joint name="l_hip_pitch" type="revolute">
    <parent link="l_hip_roll_link"/>
    <child link="l_thigh"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.6" upper="0.8" effort="4" velocity="6"/>
  </joint>
  <joint name="l_knee" type="revolute">
    <parent link="l_thigh"/>
    <child link="l_shank"/>
    <origin xyz="0 0 -0.13" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="2.3" effort="4" velocity="6"/>
  </joint>
  <joint name="l_ankle_pitch" type="revolute">
    <parent link="l_shank"/>
    <child link="l_ankle_link"/>
    <origin xyz="0 0 -0.13" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.2" upper="1" effort="4" velocity="6"/>
  </joint>
  <joint name="l_ankle_roll" type="revolute">
    <parent link="l_ankle_link"/>
    <child link="l_foot"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.6" upper="0.6" effort="4" velocity="6"/>
  </joint>
  <link name="r_hip_yaw_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.03"/>
      <inertia ixx="4.5e-06" ixy="0" ixz="0" iyy="4.5e-06" iyz="0" izz="4.5e-06"/>
    </inertial>
  </link>
  <link name="r_hip_roll_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.03"/>
      <inertia ixx="4.5e-06" ixy="0" ixz="0" iyy="4.5e-06" iyz="0" izz="4.5e-06"/>
    </inertial>
  </link>
  <link name="r_thigh">
    <inertial>
      <origin xyz="0 0 -0.065" rpy="0 0 0"/>
      <mass value="0.17"/>
      <inertia ixx="0.000268104" ixy="0" ixz="0" iyy="0.000262083" iyz="0" izz="5.13542e-05"/>
    </inertial>
    <collision>
      <origin xyz="0 0 -0.065" rpy="0 0 0"/>
      <geometry><box size="0.04 0.045 0.12"/></geometry>
    </collision>
  </link>
  <link name="r_shank">
    <inertial>
      <origin xyz="0 0 -0.065" rpy="0 0 0"/>
      <mass value="0.13"/>
      <inertia ixx="0.000200417" ixy="0" ixz="0" iyy="0.000200417" iyz="0" izz="3.46667e-05"/>
    </inertial>
    <collision>
      <origin xyz="0 0 -0.065" rpy="0 0 0"/>
      <geometry><box size="0.04 0.04 0.12"/></geometry>
    </collision>
  </link>
  <link name="r_ankle_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.03"/>
      <inertia ixx="4.5e-06" ixy="0" ixz="0" iyy="4.5e-06" iyz="0" izz="4.5e-06"/>
    </inertial>
  </link>
  <link name="r_foot">
    <!-- sole: 10 cm x 6 cm, bottom face 3 cm below the ankle axes, centre 5 mm ahead of them -->
    <inertial>
      <origin xyz="0.005 0 -0.02" rpy="0 0 0"/>
      <mass value="0.12"/>
      <inertia ixx="3.744e-05" ixy="0" ixz="0" iyy="0.00010144" iyz="0" izz="0.000136"/>
    </inertial>
    <collision>
      <origin xyz="0.005 0 -0.024" rpy="0 0 0"/>
      <geometry><box size="0.1 0.06 0.012"/></geometry>
    </collision>
  </link>
  <joint name="r_hip_yaw" type="revolute">
    <parent link="pelvis"/>
    <child link="r_hip_yaw_link"/>
    <origin xyz="0 -0.037 -0.025" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.8" upper="0.8" effort="4" velocity="6"/>
  </joint>
  <joint name="r_hip_roll" type="revolute">
    <parent link="r_hip_yaw_link"/>
    <child link="r_hip_roll_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.6" upper="0.6" effort="4" velocity="6"/>
  </joint>
  <joint name="r_hip_pitch" type="revolute">
    <parent link="r_hip_roll_link"/>
    <child link="r_thigh"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.6" upper="0.8" effort="4" velocity="6"/>
  </joint>
  <joint name="r_knee" type="revolute">
    <parent link="r_thigh"/>
    <child link="r_shank"/>
    <origin xyz="0 0 -0.13" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="2.3" effort="4" velocity="6"/>
  </joint>
  <joint name="r_ankle_pitch" type="revolute">
    <parent link="r_shank"/>
    <child link="r_ankle_link"/>
    <origin xyz="0 0 -0.13" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.2" upper="1" effort="4" velocity="6"/>
  </joint>
  <joint name="r_ankle_roll" type="revolute">
    <parent link="r_ankle_link"/>
    <child link="r_foot"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.6" upper="0.6" effort="4" velocity="6"/>
  </joint>
  <link name="l_shoulder_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.02"/>
      <inertia ixx="3e-06" ixy="0" ixz="0" iyy="3e-06" iyz="0" izz="3e-06"/>
    </inertial>
  </link>
  <link name="l_upper_arm">
    <inertial>
      <origin xyz="0 0 -0.055" rpy="0 0 0"/>
      <mass value="0.07"/>
      <inertia ixx="5.292e-05" ixy="0" ixz="0" iyy="5.292e-05" iyz="0" izz="1.134e-05"/>
    </inertial>
    <collision>
      <origin xyz="0 0 -0.055" rpy="0 0 0"/>
      <geometry><capsule radius="0.018" length="0.07"/></geometry>
    </collision>
  </link>
  <link name="l_lower_arm">
    <inertial>
      <origin xyz="0 0 -0.05" rpy="0 0 0"/>
      <mass value="0.05"/>
      <inertia ixx="3.695e-05" ixy="0" ixz="0" iyy="3.695e-05" iyz="0" izz="6.4e-06"/>
    </inertial>
    <collision>
      <origin xyz="0 0 -0.05" rpy="0 0 0"/>
      <geometry><capsule radius="0.016" length="0.07"/></geometry>
    </collision>
  </link>
  <joint name="l_shoulder_pitch" type="revolute">
    <parent link="trunk"/>
    <child link="l_shoulder_link"/>
    <origin xyz="0 0.085 0.055" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-3" upper="3" effort="2" velocity="6"/>
  </joint>
  <joint name="l_shoulder_roll" type="revolute">
    <parent link="l_shoulder_link"/>
    <child link="l_upper_arm"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-1.6" upper="0.3" effort="2" velocity="6"/>
  </joint>
  <joint name="l_elbow" type="revolute">
    <parent link="l_upper_arm"/>
    <child link="l_lower_arm"/>
    <origin xyz="0 0 -0.11" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.2" upper="0" effort="2" velocity="6"/>
  </joint>
  <link name="r_shoulder_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.02"/>
      <inertia ixx="3e-06" ixy="0" ixz="0" iyy="3e-06" iyz="0" izz="3e-06"/>
    </inertial>
  </link>
  <link name="r_upper_arm">
    <inertial>
      <origin xyz="0 0 -0.055" rpy="0 0 0"/>
      <mass value="0.07"/>
      <inertia ixx="5.292e-05" ixy="0" ixz="0" iyy="5.292e-05" iyz="0" izz="1.134e-05"/>
    </inertial>
    <collision>
      <origin xyz="0 0 -0.055" rpy="0 0 0"/>
      <geometry><capsule radius="0.018" length="0.07"/></geometry>
    </collision>
  </link>
  <link name="r_lower_arm">
    <inertial>
      <origin xyz="0 0 -0.05" rpy="0 0 0"/>
      <mass value="0.05"/>
      <inertia ixx="3.695e-05" ixy="0" ixz="0" iyy="3.695e-05" iyz="0" izz="6.4e-06"/>
    </inertial>
    <collision>
      <origin xyz="0 0 -0.05" rpy="0 0 0"/>
      <geometry><capsule radius="0.016" length="0.07"/></geometry>
    </collision>
  </link>
  <joint name="r_shoulder_pitch" type="revolute">
    <parent link="trunk"/>
    <child link="r_shoulder_link"/>
    <origin xyz="0 -0.085 0.055" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-3" upper="3" effort="2" velocity="6"/>
  </joint>
  <joint name="r_shoulder_roll" type="revolute">
    <parent link="r_shoulder_link"/>
    <child link="r_upper_arm"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.3" upper="1.6" effort="2" velocity="6"/>
  </joint>
  <joint name="r_elbow" type="revolute">
    <parent link="r_upper_arm"/>
    <child link="r_lower_arm"/>
    <origin xyz="0 0 -0.11" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.2" upper="0" effort="2" velocity="6"/>
  </joint>
</robot>
