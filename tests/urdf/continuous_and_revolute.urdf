<?xml version="1.0"?>
<!-- Continuous joints (one angle coordinate each, no limits) mixed with a revolute one, on
     rotated origins; the continuous axes are non-unit and off the coordinate axes. -->
<robot name="continuous_and_revolute">
  <link name="world_link"/>
  <joint name="wheel" type="continuous">
    <parent link="world_link"/>
    <child link="disc"/>
    <origin xyz="0.1 0.2 0.3" rpy="0.5 0.1 -0.2"/>
    <axis xyz="0 0 2"/>
  </joint>
  <link name="disc">
    <inertial>
      <origin xyz="0.03 0 0.01" rpy="0.2 0 0.4"/>
      <mass value="2.0"/>
      <inertia ixx="0.0225265" ixy="-0.00346771" ixz="0.0213607" iyy="0.103525" iyz="-0.00384835" izz="0.097136"/>
    </inertial>
  </link>
  <joint name="elbow" type="revolute">
    <parent link="disc"/>
    <child link="arm"/>
    <origin xyz="0.25 0 0.05" rpy="0 0.8 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.2" upper="1.2" effort="10" velocity="5"/>
  </joint>
  <link name="arm">
    <inertial>
      <origin xyz="0.2 0.01 0" rpy="-0.3 0.2 0.1"/>
      <mass value="1.1"/>
      <inertia ixx="0.0325351" ixy="0.0188589" ixz="0.0151777" iyy="0.0452889" iyz="-0.00754543" izz="0.0537865"/>
    </inertial>
  </link>
  <joint name="spin" type="continuous">
    <parent link="arm"/>
    <child link="tool"/>
    <origin xyz="0.4 0 0" rpy="1.0 -0.5 0.3"/>
    <axis xyz="1 -1 0.5"/>
  </joint>
  <link name="tool">
    <inertial>
      <origin xyz="0 0.05 0.02" rpy="0.6 0.6 0.6"/>
      <mass value="0.5"/>
      <inertia ixx="0.0518391" ixy="-0.0279842" ixz="-0.0209415" iyy="0.053897" iyz="-0.0189501" izz="0.0670146"/>
    </inertial>
  </link>
</robot>
