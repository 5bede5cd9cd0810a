<?xml version="1.0"?>
<!-- Prismatic joints (one along a non-unit oblique axis, one on a rotated origin) alternating
     with revolute joints. -->
<robot name="prismatic_mix">
  <link name="rail"/>
  <joint name="slide_x" type="prismatic">
    <parent link="rail"/>
    <child link="carriage"/>
    <origin xyz="0 0 0.5" rpy="0 0 0.3"/>
    <axis xyz="3 0 0"/>
    <limit lower="-0.8" upper="0.8" effort="100" velocity="2"/>
  </joint>
  <link name="carriage">
    <inertial>
      <origin xyz="0.02 0.01 -0.03" rpy="0.1 -0.1 0.5"/>
      <mass value="4.0"/>
      <inertia ixx="0.134493" ixy="0.0113685" ixz="-0.0267277" iyy="0.141978" iyz="-0.013345" izz="0.132894"/>
    </inertial>
  </link>
  <joint name="turn" type="revolute">
    <parent link="carriage"/>
    <child link="boom"/>
    <origin xyz="0.1 0 0.1" rpy="-0.4 0.2 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.1" upper="3.1" effort="100" velocity="2"/>
  </joint>
  <link name="boom">
    <inertial>
      <origin xyz="0.3 0 0" rpy="0 0.4 0.2"/>
      <mass value="1.5"/>
      <inertia ixx="0.137944" ixy="0.00360844" ixz="-0.0469841" iyy="0.10595" iyz="0.0021166" izz="0.116778"/>
    </inertial>
  </link>
  <joint name="extend" type="prismatic">
    <parent link="boom"/>
    <child link="rod"/>
    <origin xyz="0.5 0.05 0" rpy="0.7 -0.3 1.1"/>
    <axis xyz="1 1 -2"/>
    <limit lower="-0.2" upper="0.4" effort="100" velocity="2"/>
  </joint>
  <link name="rod">
    <inertial>
      <origin xyz="0.1 -0.02 0.03" rpy="1.0 0 -0.7"/>
      <mass value="0.9"/>
      <inertia ixx="0.0758711" ixy="0.00575514" ixz="0.0265773" iyy="0.074945" iyz="0.00857247" izz="0.0580222"/>
    </inertial>
  </link>
  <joint name="wrist" type="revolute">
    <parent link="rod"/>
    <child link="hand"/>
    <origin xyz="0.2 0 0" rpy="0 0 -0.5"/>
    <axis xyz="0.3 0.4 0"/>
    <limit lower="-1.5" upper="1.5" effort="10" velocity="2"/>
  </joint>
  <link name="hand">
    <inertial>
      <origin xyz="0.04 0.02 0" rpy="0.3 0.3 0"/>
      <mass value="0.4"/>
      <inertia ixx="0.127001" ixy="0.00372463" ixz="0.000696329" iyy="0.132349" iyz="0.00371904" izz="0.135355"/>
    </inertial>
  </link>
</robot>
