<?xml version="1.0"?>
<!-- Planar 2R arm (STORM Fig. 9a): two revolute joints about z, at x = 0 and x = 1 m, and a fixed tool
     frame 0.8 m beyond the elbow (a fixed joint: merged into the second link). -->
<robot name="planar-2r">
  <link name="base"/>
  <link name="upper"/>
  <link name="fore"/>
  <link name="tool"/>
  <joint name="shoulder" type="revolute">
    <parent link="base"/>
    <child link="upper"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.0" upper="3.0" effort="1" velocity="1"/>
  </joint>
  <joint name="elbow" type="continuous">
    <parent link="upper"/>
    <child link="fore"/>
    <origin xyz="1 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
  </joint>
  <joint name="tool_mount" type="fixed">
    <parent link="fore"/>
    <child link="tool"/>
    <origin xyz="0.8 0 0" rpy="0 0 0"/>
  </joint>
  <transmission name="shoulder_drive">
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="shoulder"/>
    <actuator name="shoulder_motor"/>
  </transmission>
</robot>
