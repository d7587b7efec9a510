<?xml version="1.0"?>
<!-- A ROS-style package around the mesh fixtures: `package://my_erector/...` resolves to this
     directory when its parent, tests/urdf/pkg, is a package path. -->
<package format="3">
  <name>my_erector</name>
  <version>0.1.0</version>
  <description>Test fixture: a three-link arm with collision and visual meshes.</description>
  <maintainer email="nobody@example.com">erector tests</maintainer>
  <license>MIT</license>
</package>
