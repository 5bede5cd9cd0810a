<?xml version="1.0"?>
<!-- A branching tree: the torso carries three branches (two arms and a neck); one arm forks
     again into two fingers. Mixes revolute, continuous, prismatic and fixed joints; the joints
     are listed out of tree order on purpose. -->
<robot name="branching_tree">
  <joint name="finger_a" type="revolute">
    <parent link="palm"/>
    <child link="finger_a_link"/>
    <origin xyz="0.05 0.02 0" rpy="0 0 0.4"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" effort="1" velocity="1"/>
  </joint>
  <link name="torso">
    <inertial>
      <origin xyz="0 0 0.2" rpy="0.1 0.1 0.1"/>
      <mass value="8.0"/>
      <inertia ixx="0.152579" ixy="-0.0142839" ixz="-0.0183778" iyy="0.146744" iyz="-0.00410792" izz="0.167296"/>
    </inertial>
  </link>
  <joint name="waist" type="revolute">
    <parent link="torso"/>
    <child link="chest"/>
    <origin xyz="0 0 0.3" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.5" upper="1.5" effort="100" velocity="5"/>
  </joint>
  <link name="chest">
    <inertial>
      <origin xyz="0.01 0 0.1" rpy="0 0.2 0"/>
      <mass value="4.0"/>
      <inertia ixx="0.0572148" ixy="0.0493665" ixz="-0.0495179" iyy="0.138085" iyz="0.0238029" izz="0.143178"/>
    </inertial>
  </link>
  <joint name="neck" type="continuous">
    <parent link="chest"/>
    <child link="head"/>
    <origin xyz="0 0 0.25" rpy="0 -0.1 0"/>
    <axis xyz="0 0 1"/>
  </joint>
  <link name="head">
    <inertial>
      <origin xyz="0.02 0 0.08" rpy="0.3 0 0"/>
      <mass value="1.5"/>
      <inertia ixx="0.0934238" ixy="-0.0018452" ixz="0.0184368" iyy="0.0928051" iyz="0.0114314" izz="0.072625"/>
    </inertial>
  </link>
  <joint name="l_shoulder" type="revolute">
    <parent link="chest"/>
    <child link="l_arm"/>
    <origin xyz="0 0.2 0.2" rpy="-1.57 0 0"/>
    <axis xyz="1 0 1"/>
    <limit lower="-2" upper="2" effort="10" velocity="5"/>
  </joint>
  <link name="l_arm">
    <inertial>
      <origin xyz="0 0 0.15" rpy="0 0 0.3"/>
      <mass value="1.2"/>
      <inertia ixx="0.112703" ixy="0.0404783" ixz="0.0253862" iyy="0.0842973" iyz="-0.00711064" izz="0.143333"/>
    </inertial>
  </link>
  <joint name="r_shoulder" type="revolute">
    <parent link="chest"/>
    <child link="r_arm"/>
    <origin xyz="0 -0.2 0.2" rpy="1.57 0 0"/>
    <axis xyz="-1 0 1"/>
    <limit lower="-2" upper="2" effort="10" velocity="5"/>
  </joint>
  <link name="r_arm">
    <inertial>
      <origin xyz="0 0 0.15" rpy="0 0 -0.3"/>
      <mass value="1.2"/>
      <inertia ixx="0.0225265" ixy="-0.00346771" ixz="0.0213607" iyy="0.103525" iyz="-0.00384835" izz="0.097136"/>
    </inertial>
  </link>
  <joint name="r_reach" type="prismatic">
    <parent link="r_arm"/>
    <child link="r_hand"/>
    <origin xyz="0 0 0.3" rpy="0.2 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.1" upper="0.1" effort="10" velocity="1"/>
  </joint>
  <link name="r_hand">
    <inertial>
      <origin xyz="0 0.01 0.03" rpy="0 0 0"/>
      <mass value="0.4"/>
      <inertia ixx="0.0325351" ixy="0.0188589" ixz="0.0151777" iyy="0.0452889" iyz="-0.00754543" izz="0.0537865"/>
    </inertial>
  </link>
  <joint name="l_wrist_mount" type="fixed">
    <parent link="l_arm"/>
    <child link="palm"/>
    <origin xyz="0 0 0.3" rpy="0.3 -0.2 0.1"/>
  </joint>
  <link name="palm">
    <inertial>
      <origin xyz="0.02 0 0" rpy="0.5 0 0"/>
      <mass value="0.3"/>
      <inertia ixx="0.0518391" ixy="-0.0279842" ixz="-0.0209415" iyy="0.053897" iyz="-0.0189501" izz="0.0670146"/>
    </inertial>
  </link>
  <link name="finger_a_link">
    <inertial>
      <origin xyz="0.03 0 0" rpy="0 0 0.2"/>
      <mass value="0.05"/>
      <inertia ixx="0.0134493" ixy="0.00113685" ixz="-0.00267277" iyy="0.0141978" iyz="-0.0013345" izz="0.0132894"/>
    </inertial>
  </link>
  <joint name="finger_b" type="revolute">
    <parent link="palm"/>
    <child link="finger_b_link"/>
    <origin xyz="0.05 -0.02 0" rpy="0 0 -0.4"/>
    <axis xyz="0 1 1"/>
    <limit lower="-1" upper="1" effort="1" velocity="1"/>
  </joint>
  <link name="finger_b_link">
    <inertial>
      <origin xyz="0.03 0 0" rpy="0 0 -0.2"/>
      <mass value="0.05"/>
      <inertia ixx="0.0137944" ixy="0.000360844" ixz="-0.00469841" iyy="0.010595" iyz="0.00021166" izz="0.0116778"/>
    </inertial>
  </link>
</robot>
