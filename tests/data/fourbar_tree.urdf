<?xml version="1.0"?>
<!-- The same four-bar as fourbar_closure.urdf written as a tree with two branches from the base
     (base - crank - coupler and base - rocker) closed by a loop closure from the coupler to the rocker. -->
<robot name="four-bar-tree" xmlns:storm="urn:storm-sim:1">
  <link name="base"/>
  <link name="crank"/>
  <link name="coupler"/>
  <link name="rocker"/>
  <joint name="J1" type="continuous">
    <parent link="base"/>
    <child link="crank"/>
    <axis xyz="0 0 1"/>
  </joint>
  <joint name="J2" type="continuous">
    <parent link="crank"/>
    <child link="coupler"/>
    <origin xyz="1 2 0"/>
    <axis xyz="0 0 1"/>
  </joint>
  <joint name="J4" type="continuous">
    <parent link="base"/>
    <child link="rocker"/>
    <origin xyz="3.5 0 0"/>
    <axis xyz="0 0 1"/>
  </joint>
  <storm:loop_closure name="J3" type="continuous">
    <parent link="coupler"/>
    <child link="rocker"/>
    <origin xyz="3 0.5 0"/>
    <axis xyz="0 0 1"/>
  </storm:loop_closure>
  <storm:platform link="coupler"/>
</robot>
