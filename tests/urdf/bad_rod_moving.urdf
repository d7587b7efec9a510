<?xml version="1.0"?>
<!-- Planar two-link arm in the x-z plane, both joints about +y, for closed-form checks.
     l1 = 1.0, lc1 = 0.4, m1 = 3, I1 = 0.2 (about y at the COM);
     l2 = 0.8, lc2 = 0.3, m2 = 2, I2 = 0.1 (given in a frame turned by yaw pi/2, so the
     loader must rotate it: ixx there is iyy in the link frame). -->
<robot name="bad_rod_moving">
  <link name="base"/>
  <joint name="j1" type="revolute">
    <parent link="base"/><child link="link1"/>
    <origin xyz="0 0 0"/><axis xyz="0 1 0"/>
    <limit lower="-3" upper="3" effort="100" velocity="5"/>
  </joint>
  <link name="link1">
    <inertial><origin xyz="0.4 0 0"/><mass value="3"/>
      <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.2" iyz="0" izz="0.2"/></inertial>
  </link>
  <joint name="j2" type="revolute">
    <parent link="link1"/><child link="link2"/>
    <origin xyz="1.0 0 0"/><axis xyz="0 1 0"/>
    <limit lower="-3" upper="3" effort="100" velocity="5"/>
  </joint>
  <link name="link2">
    <inertial><origin xyz="0.3 0 0"/><mass value="2"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial>
  </link>
  <joint name="tip_joint" type="fixed">
    <parent link="link2"/><child link="tip"/><origin xyz="0.8 0 0"/>
  </joint>
  <link name="tip"/>
</robot>
