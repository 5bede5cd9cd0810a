<?xml version="1.0"?>
<!-- Malformed: link "arm" has an inertia tensor that is not positive definite (eigenvalues of
     [[0.1,0.2,0],[0.2,0.1,0],[0,0,0.1]] are 0.3, 0.1 and -0.1); every diagonal entry is positive,
     so only an eigenvalue / Sylvester check catches it. -->
<robot name="inertia_not_positive_definite">
  <link name="base"/>
  <joint name="j1" type="revolute">
    <parent link="base"/>
    <child link="arm"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" effort="1" velocity="1"/>
  </joint>
  <link name="arm">
    <inertial>
      <origin xyz="0.1 0 0"/>
      <mass value="1.0"/>
      <inertia ixx="0.1" ixy="0.2" ixz="0" iyy="0.1" iyz="0" izz="0.1"/>
    </inertial>
  </link>
</robot>
