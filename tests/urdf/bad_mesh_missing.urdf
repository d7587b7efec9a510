<?xml version="1.0"?>
<!-- A collision mesh that is not there (relative to this file). -->
<robot name="missing_mesh">
  <link name="base"/>
  <joint name="j1" type="revolute">
    <parent link="base"/><child link="wrist"/><axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" effort="10" velocity="1"/>
  </joint>
  <link name="wrist">
    <inertial><mass value="1"/><inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial>
    <collision><geometry><mesh filename="pkg/my_erector/meshes/collision/missing.stl"/></geometry></collision>
  </link>
</robot>
