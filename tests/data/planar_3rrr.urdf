<?xml version="1.0"?>
<!-- Planar 3-RRR parallel manipulator: three R-R-R legs about z from base points A_i to platform points
     C_i. Leg 1 is the tree path base - a1 - b1 - platform; legs 2 and 3 end on the platform through
     storm loop closures at C_2 and C_3 (their origins are given in the frames of b2 and b3).
     A = (0,0), (4,0), (2,3.5); B = (1,1), (3,1), (2.8,2.8); C = (1.8,1.2), (2.2,1.2), (2,2.2). -->
<robot name="3-rrr" xmlns:storm="urn:storm-sim:1">
  <link name="base"/>
  <link name="a1"/> <link name="b1"/>
  <link name="a2"/> <link name="b2"/>
  <link name="a3"/> <link name="b3"/>
  <link name="platform"/>
  <joint name="leg1.A" type="continuous"><parent link="base"/><child link="a1"/>
    <origin xyz="0 0 0"/><axis xyz="0 0 1"/></joint>
  <joint name="leg1.B" type="continuous"><parent link="a1"/><child link="b1"/>
    <origin xyz="1 1 0"/><axis xyz="0 0 1"/></joint>
  <joint name="leg1.C" type="continuous"><parent link="b1"/><child link="platform"/>
    <origin xyz="0.8 0.2 0"/><axis xyz="0 0 1"/></joint>
  <joint name="leg2.A" type="continuous"><parent link="base"/><child link="a2"/>
    <origin xyz="4 0 0"/><axis xyz="0 0 1"/></joint>
  <joint name="leg2.B" type="continuous"><parent link="a2"/><child link="b2"/>
    <origin xyz="-1 1 0"/><axis xyz="0 0 1"/></joint>
  <joint name="leg3.A" type="continuous"><parent link="base"/><child link="a3"/>
    <origin xyz="2 3.5 0"/><axis xyz="0 0 1"/></joint>
  <joint name="leg3.B" type="continuous"><parent link="a3"/><child link="b3"/>
    <origin xyz="0.8 -0.7 0"/><axis xyz="0 0 1"/></joint>
  <storm:loop_closure name="leg2.C" type="continuous"><parent link="b2"/><child link="platform"/>
    <origin xyz="-0.8 0.2 0"/><axis xyz="0 0 1"/></storm:loop_closure>
  <storm:loop_closure name="leg3.C" type="continuous"><parent link="b3"/><child link="platform"/>
    <origin xyz="-0.8 -0.6 0"/><axis xyz="0 0 1"/></storm:loop_closure>
  <storm:actuated joint="leg1.A"/>
  <storm:actuated joint="leg2.A"/>
  <storm:actuated joint="leg3.A"/>
</robot>
