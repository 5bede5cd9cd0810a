<?xml version="1.0"?>
<!-- Malformed: two links ("base_a" and "base_b") have no parent joint, so the tree has two roots. -->
<robot name="two_roots">
  <link name="base_a"/>
  <link name="base_b"/>
  <joint name="j1" type="revolute">
    <parent link="base_a"/>
    <child link="arm"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" effort="1" velocity="1"/>
  </joint>
  <link name="arm">
    <inertial>
      <mass value="1"/>
      <inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/>
    </inertial>
  </link>
</robot>
