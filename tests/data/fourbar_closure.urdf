<?xml version="1.0"?>
<!-- Planar four-bar (STORM Sec. III-A, Fig. 4): joints at (0,0), (1,2), (4,2.5), (3.5,0), all about z.
     URDF is a tree, so the chain base - crank - coupler - rocker is the tree and the joint from the
     rocker back to the base is declared as a storm loop closure (docs/mechanism-xml.md). -->
<robot name="four-bar" xmlns:storm="urn:storm-sim:1">
  <link name="base"/>
  <link name="crank"/>
  <link name="coupler"/>
  <link name="rocker"/>
  <joint name="J1" type="continuous">
    <parent link="base"/>
    <child link="crank"/>
    <origin xyz="0 0 0"/>
    <axis xyz="0 0 1"/>
  </joint>
  <joint name="J2" type="continuous">
    <parent link="crank"/>
    <child link="coupler"/>
    <origin xyz="1 2 0"/>
    <axis xyz="0 0 1"/>
  </joint>
  <joint name="J3" type="continuous">
    <parent link="coupler"/>
    <child link="rocker"/>
    <origin xyz="3 0.5 0"/>
    <axis xyz="0 0 1"/>
  </joint>
  <storm:loop_closure name="J4" type="continuous">
    <parent link="rocker"/>
    <child link="base"/>
    <origin xyz="-0.5 -2.5 0"/>
    <axis xyz="0 0 1"/>
  </storm:loop_closure>
  <storm:platform link="coupler"/>
  <storm:actuated joint="J1"/>
</robot>
