<?xml version="1.0"?>
<!-- Issue 17: third-party joint layouts: a continuous joint about a tilted axis, a prismatic
     axis given not as a unit vector ((1, 1, 0): the loader normalizes it), and a revolute
     joint about (0, 0, 2). Generic inertias (off-diagonal terms), for finite-difference
     checks of the Jacobian and the engine's acceleration. -->
<robot name="skew_axes">
  <link name="base"/>
  <joint name="spin" type="continuous">
    <parent link="base"/><child link="a"/>
    <origin xyz="0 0 0.2" rpy="0.1 0 0"/><axis xyz="0 0.6 0.8"/>
  </joint>
  <link name="a">
    <inertial><origin xyz="0.1 0.05 0"/><mass value="4"/>
      <inertia ixx="0.05" ixy="0.004" ixz="0" iyy="0.06" iyz="0.002" izz="0.07"/></inertial>
  </link>
  <joint name="slide" type="prismatic">
    <parent link="a"/><child link="b"/>
    <origin xyz="0.3 0 0"/><axis xyz="1 1 0"/>
    <limit lower="-0.5" upper="0.5" effort="200" velocity="1"/>
  </joint>
  <link name="b">
    <inertial><origin xyz="0 0.1 0.05"/><mass value="2"/>
      <inertia ixx="0.02" ixy="0" ixz="0.001" iyy="0.03" iyz="0" izz="0.025"/></inertial>
  </link>
  <joint name="turn" type="revolute">
    <parent link="b"/><child link="c"/>
    <origin xyz="0 0.2 0" rpy="0 0.3 0"/><axis xyz="0 0 2"/>
    <limit lower="-2" upper="2" effort="100" velocity="2"/>
  </joint>
  <link name="c">
    <inertial><origin xyz="0.15 0 0"/><mass value="1.5"/>
      <inertia ixx="0.01" ixy="0.001" ixz="0" iyy="0.02" iyz="0" izz="0.02"/></inertial>
  </link>
  <joint name="tool" type="fixed">
    <parent link="c"/><child link="tcp"/><origin xyz="0.3 0 0"/>
  </joint>
  <link name="tcp"/>
</robot>
