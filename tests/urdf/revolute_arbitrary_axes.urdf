<?xml version="1.0"?>
<!-- Three-link serial arm. Revolute axes are arbitrary and NOT unit length (parsers must
     normalize them); joint origins have nonzero rpy; every inertial has an offset and rotated
     <origin> and a full (off-diagonal) inertia tensor. -->
<robot name="revolute_arbitrary_axes">
  <link name="base">
    <inertial>
      <origin xyz="0.01 -0.02 0.05" rpy="0.1 0.2 0.3"/>
      <mass value="3.0"/>
      <inertia ixx="0.152579" ixy="-0.0142839" ixz="-0.0183778" iyy="0.146744" iyz="-0.00410792" izz="0.167296"/>
    </inertial>
  </link>
  <joint name="j1" type="revolute">
    <parent link="base"/>
    <child link="l1"/>
    <origin xyz="0 0 0.1" rpy="0.3 -0.2 0.5"/>
    <axis xyz="1 2 2"/>
    <limit lower="-2.0" upper="1.5" effort="100" velocity="10"/>
  </joint>
  <link name="l1">
    <inertial>
      <origin xyz="0.05 0.1 -0.03" rpy="-0.4 0.7 1.1"/>
      <mass value="1.7"/>
      <inertia ixx="0.0572148" ixy="0.0493665" ixz="-0.0495179" iyy="0.138085" iyz="0.0238029" izz="0.143178"/>
    </inertial>
  </link>
  <joint name="j2" type="revolute">
    <parent link="l1"/>
    <child link="l2"/>
    <origin xyz="0.2 -0.05 0.3" rpy="1.2 0.4 -0.9"/>
    <axis xyz="0 -3 4"/>
    <limit lower="-1.0" upper="2.5" effort="100" velocity="10"/>
  </joint>
  <link name="l2">
    <inertial>
      <origin xyz="-0.02 0.15 0.04" rpy="0.9 -0.3 0.2"/>
      <mass value="1.2"/>
      <inertia ixx="0.0934238" ixy="-0.0018452" ixz="0.0184368" iyy="0.0928051" iyz="0.0114314" izz="0.072625"/>
    </inertial>
  </link>
  <joint name="j3" type="revolute">
    <parent link="l2"/>
    <child link="l3"/>
    <origin xyz="0 0.35 0" rpy="-0.6 0 2.0"/>
    <axis xyz="0.2 0.1 -0.7"/>
    <limit lower="-3.0" upper="3.0" effort="50" velocity="10"/>
  </joint>
  <link name="l3">
    <inertial>
      <origin xyz="0.1 0 0.02" rpy="0 1.3 -0.5"/>
      <mass value="0.8"/>
      <inertia ixx="0.112703" ixy="0.0404783" ixz="0.0253862" iyy="0.0842973" iyz="-0.00711064" izz="0.143333"/>
    </inertial>
  </link>
</robot>
