<?xml version="1.0" encoding="utf-8"?>
<mechanism version="1" name="cable-2r" topology="serial">
  <description>Planar 2R multi-link cable-driven chain with four cables (Fig. 9a, c).</description>
  <source>STORM paper, Sec. III-D, Fig. 9a, c; Mustafa &amp; Agrawal 2012 (T-RO 28(1))</source>
  <leg name="chain">
    <joint type="R" name="shoulder" point="0.0 0.0 0.0" axis="0.0 0.0 1.0"/>
    <joint type="R" name="elbow" point="0.4 0.0 0.0" axis="0.0 0.0 1.0"/>
  </leg>
  <cable name="c1" link="1" anchor="-0.1 0.3 0.0" attachment="0.25 0.0 0.0"/>
  <cable name="c2" link="1" anchor="-0.1 -0.3 0.0" attachment="0.25 0.0 0.0"/>
  <cable name="c3" link="2" anchor="0.8 0.35 0.0" attachment="0.6 0.0 0.0"/>
  <cable name="c4" link="2" anchor="0.8 -0.35 0.0" attachment="0.6 0.0 0.0"/>
</mechanism>
