<?xml version="1.0" encoding="utf-8"?>
<!-- The 3-RPS of the library (Hunt 1983) with its three dimensions as design parameters. -->
<mechanism version="2" name="3-rps-parametric" topology="parallel">
  <description>3-RPS in-parallel platform, parametric: base and platform radii, height.</description>
  <parameter name="base_radius" default="0.30" min="0.15" max="0.50"/>
  <parameter name="platform_radius" default="0.15" min="0.05" max="0.30"/>
  <parameter name="height" default="0.40" min="0.20" max="0.80"/>
  <leg name="leg1">
    <joint type="R" name="leg1.R" point="{base_radius} 0 0" axis="0 1 0"/>
    <joint type="P" name="leg1.P" point="{base_radius} 0 0" axis="{platform_radius - base_radius} 0 {height}"
           actuated="true"/>
    <joint type="S" name="leg1.S" point="{platform_radius} 0 {height}"/>
  </leg>
  <leg name="leg2">
    <joint type="R" name="leg2.R" point="{-base_radius / 2} {base_radius * sqrt(3) / 2} 0"
           axis="{-sqrt(3) / 2} -0.5 0"/>
    <joint type="P" name="leg2.P" point="{-base_radius / 2} {base_radius * sqrt(3) / 2} 0"
           axis="{(base_radius - platform_radius) / 2} {(platform_radius - base_radius) * sqrt(3) / 2} {height}"
           actuated="true"/>
    <joint type="S" name="leg2.S" point="{-platform_radius / 2} {platform_radius * sqrt(3) / 2} {height}"/>
  </leg>
  <leg name="leg3">
    <joint type="R" name="leg3.R" point="{-base_radius / 2} {-base_radius * sqrt(3) / 2} 0"
           axis="{sqrt(3) / 2} -0.5 0"/>
    <joint type="P" name="leg3.P" point="{-base_radius / 2} {-base_radius * sqrt(3) / 2} 0"
           axis="{(base_radius - platform_radius) / 2} {(base_radius - platform_radius) * sqrt(3) / 2} {height}"
           actuated="true"/>
    <joint type="S" name="leg3.S" point="{-platform_radius / 2} {-platform_radius * sqrt(3) / 2} {height}"/>
  </leg>
</mechanism>
