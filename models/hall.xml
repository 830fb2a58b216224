<!-- hall (30 m x 20 m x 8 m) with pillars and crates
A warehouse-like hall centred at the world origin, floor at z = 0.
Walls are thin boxes whose local z is the wall normal (MuJoCo projects 2-D textures along z);
furniture uses cube textures (the same image on every face).
Textures proc_<seed>[_<r>_<g>_<b>].png are generated procedurally by sim/procedural_texture.cpp
(deterministic), tinted in percent; no image files are needed. Lighting is fixed in the world
(no headlight), so shading does not depend on the viewing camera. -->
<mujoco model="hall">
  <compiler angle="degree"/>
  <visual>
    <headlight active="0"/>
    <quality shadowsize="0" offsamples="0"/>
  </visual>
  <asset>
    <texture name="t_floor" type="2d" file="proc_31_85_85_80.png"/>
    <material name="floor" texture="t_floor" texrepeat="0.25 0.25" texuniform="true"/>
    <texture name="t_wall" type="2d" file="proc_32_95_95_100.png"/>
    <material name="wall" texture="t_wall" texrepeat="0.25 0.25" texuniform="true"/>
    <texture name="t_ceil" type="2d" file="proc_33_90_90_90.png"/>
    <material name="ceil" texture="t_ceil" texrepeat="0.25 0.25" texuniform="true"/>
    <texture name="t_pillar" type="cube" file="proc_34_100_95_90.png"/>
    <material name="pillar" texture="t_pillar" texrepeat="1.0 1.0" texuniform="false"/>
    <texture name="t_crate" type="cube" file="proc_35_100_80_55.png"/>
    <material name="crate" texture="t_crate" texrepeat="1.0 1.0" texuniform="false"/>
  </asset>
  <worldbody>
    <light directional="true" dir="0.3 0.5 -1" diffuse="0.55 0.55 0.55" ambient="0.35 0.35 0.35" castshadow="false"/>
    <light directional="true" dir="-0.6 -0.2 -0.5" diffuse="0.25 0.25 0.25" castshadow="false"/>
    <geom name="floor" type="box" pos="0 0 -0.05" size="15 10 0.05" euler="0 0 0" material="floor"/>
    <geom name="ceiling" type="box" pos="0 0 8.05" size="15 10 0.05" euler="0 0 0" material="ceil"/>
    <geom name="wall_px" type="box" pos="15.05 0 4" size="4 10 0.05" euler="0 90 0" material="wall"/>
    <geom name="wall_nx" type="box" pos="-15.05 0 4" size="4 10 0.05" euler="0 90 0" material="wall"/>
    <geom name="wall_py" type="box" pos="0 10.05 4" size="15 4 0.05" euler="90 0 0" material="wall"/>
    <geom name="wall_ny" type="box" pos="0 -10.05 4" size="15 4 0.05" euler="90 0 0" material="wall"/>
    <geom name="pillar0" type="box" pos="-10 -6 4" size="0.4 0.4 4" euler="0 0 0" material="pillar"/>
    <geom name="pillar1" type="box" pos="-10 6 4" size="0.4 0.4 4" euler="0 0 0" material="pillar"/>
    <geom name="pillar2" type="box" pos="-5 -6 4" size="0.4 0.4 4" euler="0 0 0" material="pillar"/>
    <geom name="pillar3" type="box" pos="-5 6 4" size="0.4 0.4 4" euler="0 0 0" material="pillar"/>
    <geom name="pillar4" type="box" pos="5 -6 4" size="0.4 0.4 4" euler="0 0 0" material="pillar"/>
    <geom name="pillar5" type="box" pos="5 6 4" size="0.4 0.4 4" euler="0 0 0" material="pillar"/>
    <geom name="pillar6" type="box" pos="10 -6 4" size="0.4 0.4 4" euler="0 0 0" material="pillar"/>
    <geom name="pillar7" type="box" pos="10 6 4" size="0.4 0.4 4" euler="0 0 0" material="pillar"/>
    <geom name="crate0" type="box" pos="-12 -8 0.6" size="0.6 0.6 0.6" euler="0 0 0" material="crate"/>
    <geom name="crate1" type="box" pos="-12 -6.6 0.6" size="0.6 0.6 0.6" euler="0 0 7" material="crate"/>
    <geom name="crate2" type="box" pos="-12 -7.3 1.8" size="0.6 0.6 0.6" euler="0 0 14" material="crate"/>
    <geom name="crate3" type="box" pos="12 7.5 0.6" size="0.6 0.6 0.6" euler="0 0 21" material="crate"/>
    <geom name="crate4" type="box" pos="11 7.5 0.6" size="0.6 0.6 0.6" euler="0 0 28" material="crate"/>
    <geom name="crate5" type="box" pos="3 -8.5 0.6" size="0.6 0.6 0.6" euler="0 0 35" material="crate"/>
    <geom name="crate6" type="box" pos="-4 8.5 0.6" size="0.6 0.6 0.6" euler="0 0 42" material="crate"/>
  </worldbody>
</mujoco>
