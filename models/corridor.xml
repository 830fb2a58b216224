<!-- corridor (20 m x 2 m x 2.5 m) along x
Centred at the world origin, floor at z = 0: the paper's hard case for forward stereo.
Walls are thin boxes whose local z is the wall normal (MuJoCo projects 2-D textures along z);
furniture uses cube textures (the same image on every face).
Textures proc_<seed>[_<r>_<g>_<b>].png are generated procedurally by sim/procedural_texture.cpp
(deterministic), tinted in percent; no image files are needed. Lighting is fixed in the world
(no headlight), so shading does not depend on the viewing camera. -->
<mujoco model="corridor">
  <compiler angle="degree"/>
  <visual>
    <headlight active="0"/>
    <quality shadowsize="0" offsamples="0"/>
  </visual>
  <asset>
    <texture name="t_floor" type="2d" file="proc_21_90_90_90.png"/>
    <material name="floor" texture="t_floor" texrepeat="0.5 0.5" texuniform="true"/>
    <texture name="t_wall" type="2d" file="proc_22_100_98_92.png"/>
    <material name="wall" texture="t_wall" texrepeat="0.5 0.5" texuniform="true"/>
    <texture name="t_wall2" type="2d" file="proc_23_92_98_100.png"/>
    <material name="wall2" texture="t_wall2" texrepeat="0.5 0.5" texuniform="true"/>
    <texture name="t_ceil" type="2d" file="proc_24_95_95_95.png"/>
    <material name="ceil" texture="t_ceil" texrepeat="0.5 0.5" texuniform="true"/>
    <texture name="t_door" type="cube" file="proc_25_90_70_50.png"/>
    <material name="door" texture="t_door" texrepeat="1.0 1.0" texuniform="false"/>
  </asset>
  <worldbody>
    <light directional="true" dir="0.3 0.5 -1" diffuse="0.55 0.55 0.55" ambient="0.35 0.35 0.35" castshadow="false"/>
    <light directional="true" dir="-0.6 -0.2 -0.5" diffuse="0.25 0.25 0.25" castshadow="false"/>
    <geom name="floor" type="box" pos="0 0 -0.05" size="10 1 0.05" euler="0 0 0" material="floor"/>
    <geom name="ceiling" type="box" pos="0 0 2.55" size="10 1 0.05" euler="0 0 0" material="ceil"/>
    <geom name="wall_py" type="box" pos="0 1.05 1.25" size="10 1.25 0.05" euler="90 0 0" material="wall"/>
    <geom name="wall_ny" type="box" pos="0 -1.05 1.25" size="10 1.25 0.05" euler="90 0 0" material="wall2"/>
    <geom name="end_px" type="box" pos="10.05 0 1.25" size="1.25 1 0.05" euler="0 90 0" material="wall2"/>
    <geom name="end_nx" type="box" pos="-10.05 0 1.25" size="1.25 1 0.05" euler="0 90 0" material="wall"/>
    <geom name="door0" type="box" pos="-7 0.99 1.0" size="0.45 0.02 1.0" euler="0 0 0" material="door"/>
    <geom name="door1" type="box" pos="-3 -0.99 1.0" size="0.45 0.02 1.0" euler="0 0 0" material="door"/>
    <geom name="door2" type="box" pos="1 0.99 1.0" size="0.45 0.02 1.0" euler="0 0 0" material="door"/>
    <geom name="door3" type="box" pos="5 -0.99 1.0" size="0.45 0.02 1.0" euler="0 0 0" material="door"/>
    <geom name="door4" type="box" pos="8.5 0.99 1.0" size="0.45 0.02 1.0" euler="0 0 0" material="door"/>
  </worldbody>
</mujoco>
