<?xml version="1.0"?>
<!-- Issue 17: two_link.urdf with what CAD exports carry: an F/T frame of 0.1 kg with zero
     inertia (a point mass) on a fixed joint of link2, 0.2 m along its x, and a thin rod
     (0.5 kg, principal moments [0, 1.2e-4, 1.2e-4]: axis along x) on a fixed joint of link1
     at its COM. Each link alone is only positive semidefinite; merged into the bodies that
     move they are positive definite. The original comment follows.
     Planar two-link arm in the x-z plane, both joints about +y, for closed-form checks.
     l1 = 1.0, lc1 = 0.4, m1 = 3, I1 = 0.2 (about y at the COM);
     l2 = 0.8, lc2 = 0.3, m2 = 2, I2 = 0.1 (given in a frame turned by yaw pi/2, so the
     loader must rotate it: ixx there is iyy in the link frame). -->
<robot name="fixed_frames">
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
    <inertial><origin xyz="0.3 0 0" rpy="0 0 1.5707963267948966"/><mass value="2"/>
      <inertia ixx="0.1" ixy="0" ixz="0" iyy="0.005" iyz="0" izz="0.1"/></inertial>
  </link>
  <joint name="tip_joint" type="fixed">
    <parent link="link2"/><child link="tip"/><origin xyz="0.8 0 0"/>
  </joint>
  <link name="tip"/>
  <joint name="ft_joint" type="fixed">
    <parent link="link2"/><child link="ft_frame"/><origin xyz="0.2 0 0"/>
  </joint>
  <link name="ft_frame">
    <inertial><origin xyz="0 0 0"/><mass value="0.1"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/></inertial>
  </link>
  <joint name="rod_joint" type="fixed">
    <parent link="link1"/><child link="rod"/><origin xyz="0.4 0 0"/>
  </joint>
  <link name="rod">
    <inertial><origin xyz="0 0 0"/><mass value="0.5"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="1.2e-4" iyz="0" izz="1.2e-4"/></inertial>
  </link>
</robot>
