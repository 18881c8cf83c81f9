<mujoco model="6r-arm scene">
  <include file="6r-arm.xml" />
  <compiler angle="radian" />
  <visual>
    <global azimuth="-120" elevation="-25" />
    <headlight ambient="0.3 0.3 0.3" diffuse="0.6 0.6 0.6" specular="0 0 0" />
    <rgba haze="0.15 0.25 0.35 1" />
  </visual>
  <asset>
    <texture type="skybox" colorspace="auto" builtin="gradient" rgb1="0.3 0.5 0.7" rgb2="0 0 0" width="512" height="3072" />
    <texture type="2d" colorspace="auto" name="groundplane" builtin="checker" mark="edge" rgb1="0.2 0.3 0.4" rgb2="0.1 0.2 0.3" markrgb="0.8 0.8 0.8" width="300" height="300" />
    <material name="groundplane" texture="groundplane" texrepeat="5 5" texuniform="true" reflectance="0.2" />
  </asset>
  <worldbody>
    <geom name="floor" size="0 0 0.05" pos="0 0 -0.15861" type="plane" contype="0" conaffinity="0" material="groundplane" />
    <light pos="0.216 0 2.8947" type="directional" />
  </worldbody>
</mujoco>
