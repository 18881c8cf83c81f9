<?xml version="1.0" encoding="utf-8"?>
<mechanism version="1" name="6r-arm" topology="serial">
  <description>Anthropomorphic 6R arm with a spherical wrist (PUMA-like), non-singular pose (3T3R).</description>
  <source>Siciliano, Sciavicco, Villani &amp; Oriolo 2009, Robotics, Sec. 2.9.7</source>
  <leg name="chain">
    <joint type="R" name="waist" point="0.0 0.0 0.0" axis="0.0 0.0 1.0" actuated="true"/>
    <joint type="R" name="shoulder" point="0.0 0.0 0.66" axis="0.0 1.0 0.0" actuated="true"/>
    <joint type="R" name="elbow" point="0.0 0.0 1.092" axis="0.0 1.0 0.0" actuated="true"/>
    <joint type="R" name="wrist_roll" point="0.432 0.0 1.092" axis="1.0 0.0 0.0" actuated="true"/>
    <joint type="R" name="wrist_pitch" point="0.432 0.0 1.092" axis="0.0 1.0 0.0" actuated="true"/>
    <joint type="R" name="flange" point="0.432 0.0 1.092" axis="-0.0 -0.0 -1.0" actuated="true"/>
  </leg>
</mechanism>
