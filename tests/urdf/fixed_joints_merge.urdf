<?xml version="1.0"?>
<!-- Fixed joints: a fixed chain at the root (all of it welded to the world), a chain of three
     fixed joints hanging off a moving link (bracket and plate carry mass, the sensor frame has
     no <inertial>), a massless link between two revolute joints, and a massive fixed tip. The
     merged bodies must give the same dynamics as one rigid body. -->
<robot name="fixed_joints_merge">
  <link name="ground">
    <inertial>
      <origin xyz="0 0 0.1" rpy="0 0 0"/>
      <mass value="10.0"/>
      <inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/>
    </inertial>
  </link>
  <joint name="ground_to_pedestal" type="fixed">
    <parent link="ground"/>
    <child link="pedestal"/>
    <origin xyz="0 0 0.2" rpy="0 0 0.7"/>
  </joint>
  <link name="pedestal">
    <inertial>
      <origin xyz="0 0 0.05" rpy="0.1 0 0"/>
      <mass value="5.0"/>
      <inertia ixx="0.0464918" ixy="0.0215237" ixz="0.023283" iyy="0.0812238" iyz="-0.0019799" izz="0.0904965"/>
    </inertial>
  </link>
  <joint name="shoulder" type="revolute">
    <parent link="pedestal"/>
    <child link="upper"/>
    <origin xyz="0 0 0.15" rpy="0.2 -0.1 0"/>
    <axis xyz="0 1 1"/>
    <limit lower="-2" upper="2" effort="10" velocity="5"/>
  </joint>
  <link name="upper">
    <inertial>
      <origin xyz="0 0 0.2" rpy="0.5 0.1 -0.2"/>
      <mass value="2.0"/>
      <inertia ixx="0.130442" ixy="-0.020062" ixz="0.0416833" iyy="0.114951" iyz="0.035581" izz="0.0791793"/>
    </inertial>
  </link>
  <joint name="upper_to_bracket" type="fixed">
    <parent link="upper"/>
    <child link="bracket"/>
    <origin xyz="0.05 0.02 0.1" rpy="0.4 0.3 -0.6"/>
  </joint>
  <link name="bracket">
    <inertial>
      <origin xyz="0.02 0 0.01" rpy="-0.7 0.2 0.9"/>
      <mass value="0.6"/>
      <inertia ixx="0.0454412" ixy="0.0117008" ixz="-0.00678558" iyy="0.0556576" iyz="-0.0128786" izz="0.0588915"/>
    </inertial>
  </link>
  <joint name="bracket_to_plate" type="fixed">
    <parent link="bracket"/>
    <child link="plate"/>
    <origin xyz="0 0.1 0" rpy="1.1 0 0.2"/>
  </joint>
  <link name="plate">
    <inertial>
      <origin xyz="0.01 0.03 -0.02" rpy="0 0.5 0"/>
      <mass value="0.3"/>
      <inertia ixx="0.0225265" ixy="-0.00346771" ixz="0.0213607" iyy="0.103525" iyz="-0.00384835" izz="0.097136"/>
    </inertial>
  </link>
  <joint name="plate_to_sensor" type="fixed">
    <parent link="plate"/>
    <child link="sensor_frame"/>
    <origin xyz="0 0 0.02" rpy="0 0 1.5"/>
  </joint>
  <link name="sensor_frame"/>
  <joint name="elbow" type="revolute">
    <parent link="upper"/>
    <child link="gimbal"/>
    <origin xyz="0 0 0.4" rpy="0 0.3 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-2" upper="2" effort="10" velocity="5"/>
  </joint>
  <!-- massless intermediate link: no <inertial> at all -->
  <link name="gimbal"/>
  <joint name="wrist" type="revolute">
    <parent link="gimbal"/>
    <child link="forearm"/>
    <origin xyz="0.02 0 0.03" rpy="-0.5 0 0.4"/>
    <axis xyz="0 0.5 -0.5"/>
    <limit lower="-2" upper="2" effort="10" velocity="5"/>
  </joint>
  <link name="forearm">
    <inertial>
      <origin xyz="0 0.01 0.15" rpy="0.2 0.2 0.2"/>
      <mass value="1.0"/>
      <inertia ixx="0.0325351" ixy="0.0188589" ixz="0.0151777" iyy="0.0452889" iyz="-0.00754543" izz="0.0537865"/>
    </inertial>
  </link>
  <joint name="forearm_to_tip" type="fixed">
    <parent link="forearm"/>
    <child link="tip"/>
    <origin xyz="0.01 0 0.3" rpy="0.9 -0.4 0.1"/>
  </joint>
  <link name="tip">
    <inertial>
      <origin xyz="0.03 -0.01 0.02" rpy="-1.0 0.5 0.3"/>
      <mass value="0.7"/>
      <inertia ixx="0.0518391" ixy="-0.0279842" ixz="-0.0209415" iyy="0.053897" iyz="-0.0189501" izz="0.0670146"/>
    </inertial>
  </link>
</robot>
