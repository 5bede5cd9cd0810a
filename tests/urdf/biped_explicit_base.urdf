<?xml version="1.0"?>
<!-- A gait-style planar-world biped, 18 DOF. The floating base is spelled the rea way, as
     explicit joints: three prismatic (x, y, z) then three revolute (yaw, pitch, roll) through
     massless virtual links; each leg has hip yaw/roll/pitch, knee, ankle pitch/roll. Lab
     convention: Y is up (gravity along -Y), so the legs hang along -Y. -->
<robot name="biped_explicit_base">
  <link name="world_anchor"/>
  <joint name="base_px" type="prismatic">
    <parent link="world_anchor"/><child link="v_px"/>
    <origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="1 0 0"/>
    <limit lower="-10" upper="10" effort="0" velocity="10"/>
  </joint>
  <link name="v_px"/>
  <joint name="base_py" type="prismatic">
    <parent link="v_px"/><child link="v_py"/>
    <origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="0 1 0"/>
    <limit lower="-10" upper="10" effort="0" velocity="10"/>
  </joint>
  <link name="v_py"/>
  <joint name="base_pz" type="prismatic">
    <parent link="v_py"/><child link="v_pz"/>
    <origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-10" upper="10" effort="0" velocity="10"/>
  </joint>
  <link name="v_pz"/>
  <joint name="base_yaw" type="revolute">
    <parent link="v_pz"/><child link="v_yaw"/>
    <origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="0 1 0"/>
    <limit lower="-3.14159" upper="3.14159" effort="0" velocity="10"/>
  </joint>
  <link name="v_yaw"/>
  <joint name="base_pitch" type="revolute">
    <parent link="v_yaw"/><child link="v_pitch"/>
    <origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-1.5" upper="1.5" effort="0" velocity="10"/>
  </joint>
  <link name="v_pitch"/>
  <joint name="base_roll" type="revolute">
    <parent link="v_pitch"/><child link="pelvis"/>
    <origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="1 0 0"/>
    <limit lower="-1.5" upper="1.5" effort="0" velocity="10"/>
  </joint>
  <link name="pelvis">
    <inertial>
      <origin xyz="0.02 0.05 0" rpy="0.05 0.1 -0.05"/>
      <mass value="12.0"/>
      <inertia ixx="0.152579" ixy="-0.0142839" ixz="-0.0183778" iyy="0.146744" iyz="-0.00410792" izz="0.167296"/>
    </inertial>
  </link>
  <joint name="l_hip_yaw" type="revolute">
    <parent link="pelvis"/><child link="l_hip1"/>
    <origin xyz="0 -0.05 0.1" rpy="0 0 0"/><axis xyz="0 1 0"/>
    <limit lower="-0.8" upper="0.8" effort="100" velocity="10"/>
  </joint>
  <link name="l_hip1">
    <inertial>
      <origin xyz="0 -0.02 0" rpy="0 0 0"/>
      <mass value="0.5"/>
      <inertia ixx="0.002" ixy="0" ixz="0" iyy="0.002" iyz="0" izz="0.002"/>
    </inertial>
  </link>
  <joint name="l_hip_roll" type="revolute">
    <parent link="l_hip1"/><child link="l_hip2"/>
    <origin xyz="0 -0.04 0" rpy="0 0 0"/><axis xyz="1 0 0"/>
    <limit lower="-0.6" upper="0.6" effort="100" velocity="10"/>
  </joint>
  <link name="l_hip2"/>
  <joint name="l_hip_pitch" type="revolute">
    <parent link="l_hip2"/><child link="l_thigh"/>
    <origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-1.5" upper="1.0" effort="200" velocity="10"/>
  </joint>
  <link name="l_thigh">
    <inertial>
      <origin xyz="0.01 -0.2 0.01" rpy="0.02 0.1 0.03"/>
      <mass value="7.0"/>
      <inertia ixx="0.112703" ixy="0.0404783" ixz="0.0253862" iyy="0.0842973" iyz="-0.00711064" izz="0.143333"/>
    </inertial>
  </link>
  <joint name="l_knee" type="revolute">
    <parent link="l_thigh"/><child link="l_shank"/>
    <origin xyz="0 -0.42 0" rpy="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="0" upper="2.4" effort="200" velocity="10"/>
  </joint>
  <link name="l_shank">
    <inertial>
      <origin xyz="-0.01 -0.18 0" rpy="0 0 0.05"/>
      <mass value="3.2"/>
      <inertia ixx="0.0758711" ixy="0.00575514" ixz="0.0265773" iyy="0.074945" iyz="0.00857247" izz="0.0580222"/>
    </inertial>
  </link>
  <joint name="l_ankle_pitch" type="revolute">
    <parent link="l_shank"/><child link="l_ankle"/>
    <origin xyz="0 -0.4 0" rpy="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-0.9" upper="0.6" effort="100" velocity="10"/>
  </joint>
  <link name="l_ankle">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.1"/>
      <inertia ixx="0.0001" ixy="0" ixz="0" iyy="0.0001" iyz="0" izz="0.0001"/>
    </inertial>
  </link>
  <joint name="l_ankle_roll" type="revolute">
    <parent link="l_ankle"/><child link="l_foot"/>
    <origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="1 0 0"/>
    <limit lower="-0.5" upper="0.5" effort="100" velocity="10"/>
  </joint>
  <link name="l_foot">
    <inertial>
      <origin xyz="0.05 -0.05 0" rpy="0 0.1 0"/>
      <mass value="1.1"/>
      <inertia ixx="0.0225265" ixy="-0.00346771" ixz="0.0213607" iyy="0.103525" iyz="-0.00384835" izz="0.097136"/>
    </inertial>
  </link>
  <joint name="l_sole_frame" type="fixed">
    <parent link="l_foot"/><child link="l_sole"/>
    <origin xyz="0.05 -0.08 0" rpy="0 0 0"/>
  </joint>
  <link name="l_sole"/>
  <joint name="r_hip_yaw" type="revolute">
    <parent link="pelvis"/><child link="r_hip1"/>
    <origin xyz="0 -0.05 -0.1" rpy="0 0 0"/><axis xyz="0 1 0"/>
    <limit lower="-0.8" upper="0.8" effort="100" velocity="10"/>
  </joint>
  <link name="r_hip1">
    <inertial>
      <origin xyz="0 -0.02 0" rpy="0 0 0"/>
      <mass value="0.5"/>
      <inertia ixx="0.002" ixy="0" ixz="0" iyy="0.002" iyz="0" izz="0.002"/>
    </inertial>
  </link>
  <joint name="r_hip_roll" type="revolute">
    <parent link="r_hip1"/><child link="r_hip2"/>
    <origin xyz="0 -0.04 0" rpy="0 0 0"/><axis xyz="1 0 0"/>
    <limit lower="-0.6" upper="0.6" effort="100" velocity="10"/>
  </joint>
  <link name="r_hip2"/>
  <joint name="r_hip_pitch" type="revolute">
    <parent link="r_hip2"/><child link="r_thigh"/>
    <origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-1.5" upper="1.0" effort="200" velocity="10"/>
  </joint>
  <link name="r_thigh">
    <inertial>
      <origin xyz="0.01 -0.2 -0.01" rpy="0.02 0.1 0.03"/>
      <mass value="7.0"/>
      <inertia ixx="0.112703" ixy="0.0404783" ixz="-0.0253862" iyy="0.0842973" iyz="0.00711064" izz="0.143333"/>
    </inertial>
  </link>
  <joint name="r_knee" type="revolute">
    <parent link="r_thigh"/><child link="r_shank"/>
    <origin xyz="0 -0.42 0" rpy="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="0" upper="2.4" effort="200" velocity="10"/>
  </joint>
  <link name="r_shank">
    <inertial>
      <origin xyz="-0.01 -0.18 0" rpy="0 0 0.05"/>
      <mass value="3.2"/>
      <inertia ixx="0.0758711" ixy="0.00575514" ixz="0.0265773" iyy="0.074945" iyz="0.00857247" izz="0.0580222"/>
    </inertial>
  </link>
  <joint name="r_ankle_pitch" type="revolute">
    <parent link="r_shank"/><child link="r_ankle"/>
    <origin xyz="0 -0.4 0" rpy="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-0.9" upper="0.6" effort="100" velocity="10"/>
  </joint>
  <link name="r_ankle">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.1"/>
      <inertia ixx="0.0001" ixy="0" ixz="0" iyy="0.0001" iyz="0" izz="0.0001"/>
    </inertial>
  </link>
  <joint name="r_ankle_roll" type="revolute">
    <parent link="r_ankle"/><child link="r_foot"/>
    <origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="1 0 0"/>
    <limit lower="-0.5" upper="0.5" effort="100" velocity="10"/>
  </joint>
  <link name="r_foot">
    <inertial>
      <origin xyz="0.05 -0.05 0" rpy="0 0.1 0"/>
      <mass value="1.1"/>
      <inertia ixx="0.0225265" ixy="-0.00346771" ixz="0.0213607" iyy="0.103525" iyz="-0.00384835" izz="0.097136"/>
    </inertial>
  </link>
  <joint name="r_sole_frame" type="fixed">
    <parent link="r_foot"/><child link="r_sole"/>
    <origin xyz="0.05 -0.08 0" rpy="0 0 0"/>
  </joint>
  <link name="r_sole"/>
</robot>
