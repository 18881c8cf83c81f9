<?xml version="1.0" encoding="utf-8"?>
<mechanism version="1" name="cable-3r" topology="serial">
  <description>Planar 3R multi-link cable-driven chain with five cables (Fig. 9b).</description>
  <source>STORM paper, Sec. III-D, Fig. 9b; Mustafa &amp; Agrawal 2012 (T-RO 28(1))</source>
  <leg name="chain">
    <joint type="R" name="shoulder" point="0.0 0.0 0.0" axis="0.0 0.0 1.0"/>
    <joint type="R" name="elbow" point="0.4 0.0 0.0" axis="0.0 0.0 1.0"/>
    <joint type="R" name="wrist" point="0.65 0.2 0.0" axis="0.0 0.0 1.0"/>
  </leg>
  <cable name="c1" link="1" anchor="0.1 0.35 0.0" attachment="0.25 0.0 0.0"/>
  <cable name="c2" link="1" anchor="0.1 -0.35 0.0" attachment="0.25 0.0 0.0"/>
  <cable name="c3" link="2" anchor="0.35 0.5 0.0" attachment="0.55 0.12 0.0"/>
  <cable name="c4" link="3" anchor="1.1 0.6 0.0" attachment="0.8 0.275 0.0"/>
  <cable name="c5" link="3" anchor="1.0 -0.2 0.0" attachment="0.8 0.275 0.0"/>
</mechanism>
