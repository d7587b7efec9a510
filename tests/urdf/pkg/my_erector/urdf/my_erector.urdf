<?xml version="1.0"?>
<!-- A third-party-style URDF, laid out as ROS packages ship them: collision meshes by
     package:// URI (binary and ASCII STL, scaled), one by a path relative to this file (OBJ),
     a primitive among them, COLLADA and OBJ visuals (upper_arm's visual is wider than its
     collision, 0.25 against 0.2 m, so that a test tells which one the replay drew).
     Masses and inertias are those of solid boxes of the collision sizes (m (b^2 + c^2) / 12). -->
<robot name="my_erector">
  <link name="base_link">
    <inertial><mass value="10"/>
      <inertia ixx="1.6667" ixy="0" ixz="0" iyy="1.6667" iyz="0" izz="1.6667"/></inertial>
    <visual><geometry><mesh filename="package://my_erector/meshes/visual/cube.dae"/></geometry></visual>
    <collision><geometry><mesh filename="package://my_erector/meshes/collision/cube_binary.stl"/></geometry></collision>
  </link>
  <joint name="shoulder" type="revolute">
    <parent link="base_link"/><child link="upper_arm"/>
    <origin xyz="0 0 0.5"/><axis xyz="0 0 1"/>
    <limit lower="-3" upper="3" effort="100" velocity="2"/>
  </joint>
  <link name="upper_arm">
    <inertial><origin xyz="0 0 0.5"/><mass value="4"/>
      <inertia ixx="0.3467" ixy="0" ixz="0" iyy="0.3467" iyz="0" izz="0.0267"/></inertial>
    <visual><origin xyz="0 0 0.5"/>
      <geometry><mesh filename="package://my_erector/meshes/visual/cube.obj" scale="0.25 0.25 1"/></geometry></visual>
    <collision><origin xyz="0 0 0.5"/>
      <geometry><mesh filename="package://my_erector/meshes/collision/cube.stl" scale="0.2 0.2 1"/></geometry></collision>
  </link>
  <joint name="elbow" type="revolute">
    <parent link="upper_arm"/><child link="forearm"/>
    <origin xyz="0 0 1"/><axis xyz="0 1 0"/>
    <limit lower="-2" upper="2" effort="50" velocity="2"/>
  </joint>
  <link name="forearm">
    <inertial><origin xyz="0 0 0.4"/><mass value="2"/>
      <inertia ixx="0.1083" ixy="0" ixz="0" iyy="0.1083" iyz="0" izz="0.0033"/></inertial>
    <collision><origin xyz="0 0 0.4"/>
      <geometry><mesh filename="../meshes/collision/cube.obj" scale="0.1 0.1 0.8"/></geometry></collision>
    <collision><origin xyz="0 0 0.85"/>
      <geometry><sphere radius="0.06"/></geometry></collision>
  </link>
  <joint name="tool_joint" type="fixed">
    <parent link="forearm"/><child link="tool0"/><origin xyz="0 0 0.9"/>
  </joint>
  <link name="tool0"/>
</robot>
