<?xml version="1.0"?>
<!-- Malformed: joint "j1" names child link "ghost", which no <link> defines. -->
<robot name="joint_missing_child_link">
  <link name="base"/>
  <joint name="j1" type="revolute">
    <parent link="base"/>
    <child link="ghost"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" effort="1" velocity="1"/>
  </joint>
</robot>
