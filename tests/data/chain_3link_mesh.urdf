<?xml version="1.0"?>
<!-- A spatial 3-link chain R-R-P with turned frames and a mesh visual on the second link.
     The mesh file meshes/box.stl is written by the test (a trimesh box), next to a copy of this file. -->
<robot name="chain-3link">
  <link name="base"/>
  <link name="l1"/>
  <link name="l2">
    <visual>
      <origin xyz="0.2 0 0" rpy="0 0 0"/>
      <geometry>
        <mesh filename="meshes/box.stl" scale="0.5 0.5 0.5"/>
      </geometry>
    </visual>
  </link>
  <link name="l3"/>
  <joint name="J1" type="revolute">
    <parent link="base"/>
    <child link="l1"/>
    <origin xyz="0 0 0.5" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.5" upper="1.5" effort="1" velocity="1"/>
  </joint>
  <joint name="J2" type="revolute">
    <parent link="l1"/>
    <child link="l2"/>
    <origin xyz="0 0 0.3" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.0" upper="1.0" effort="1" velocity="1"/>
  </joint>
  <joint name="J3" type="prismatic">
    <parent link="l2"/>
    <child link="l3"/>
    <origin xyz="0.4 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="0.0" upper="0.2" effort="1" velocity="1"/>
  </joint>
</robot>
