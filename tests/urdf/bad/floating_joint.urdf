<?xml version="1.0"?>
<!-- Unsupported by rea: a "floating" joint. rea is fixed-base; a floating base must be spelled
     as explicit prismatic + revolute joints (see ../biped_explicit_base.urdf). -->
<robot name="floating_joint">
  <link name="world_link"/>
  <joint name="root" type="floating">
    <parent link="world_link"/>
    <child link="body"/>
  </joint>
  <link name="body">
    <inertial>
      <mass value="1"/>
      <inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/>
    </inertial>
  </link>
</robot>
