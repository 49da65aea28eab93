<?xml version="1.0"?>
<!-- the file ends in the middle of a link -->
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
    