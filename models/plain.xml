<!-- plain: the room's geometry (6 m x 5 m x 3 m, centred at the world origin, floor at z = 0) with
little texture, the hazard of a front-end that needs corners everywhere: the four walls and the ceiling
are plain paint (uniform colours, no texture), so only the floor and the furniture carry texture. A
camera facing a wall sees nothing to track. Textures proc_<seed>[_<r>_<g>_<b>].png are generated
procedurally by sim/procedural_texture.cpp (deterministic); lighting is fixed in the world. -->
<mujoco model="plain">
  <compiler angle="degree"/>
  <visual>
    <headlight active="0"/>
    <quality shadowsize="0" offsamples="0"/>
  </visual>
  <asset>
    <texture name="t_floor" type="2d" file="proc_11_100_95_85.png"/>
    <material name="floor" texture="t_floor" texrepeat="0.5 0.5" texuniform="true"/>
    <material name="wall" rgba="0.82 0.80 0.74 1"/>
    <material name="wall2" rgba="0.70 0.74 0.78 1"/>
    <material name="ceil" rgba="0.90 0.90 0.88 1"/>
    <texture name="t_wood" type="cube" file="proc_15_100_75_55.png"/>
    <material name="wood" texture="t_wood" texrepeat="1.0 1.0" texuniform="false"/>
    <texture name="t_fabric" type="cube" file="proc_16_70_80_100.png"/>
    <material name="fabric" texture="t_fabric" texrepeat="1.0 1.0" texuniform="false"/>
    <texture name="t_metal" type="cube" file="proc_17_85_85_85.png"/>
    <material name="metal" texture="t_metal" texrepeat="1.5 1.5" texuniform="false"/>
  </asset>
  <worldbody>
    <light directional="true" dir="0.3 0.5 -1" diffuse="0.55 0.55 0.55" ambient="0.35 0.35 0.35" castshadow="false"/>
    <light directional="true" dir="-0.6 -0.2 -0.5" diffuse="0.25 0.25 0.25" castshadow="false"/>
    <geom name="floor" type="box" pos="0 0 -0.05" size="3 2.5 0.05" euler="0 0 0" material="floor"/>
    <geom name="ceiling" type="box" pos="0 0 3.05" size="3 2.5 0.05" euler="0 0 0" material="ceil"/>
    <geom name="wall_px" type="box" pos="3.05 0 1.5" size="1.5 2.5 0.05" euler="0 90 0" material="wall"/>
    <geom name="wall_nx" type="box" pos="-3.05 0 1.5" size="1.5 2.5 0.05" euler="0 90 0" material="wall2"/>
    <geom name="wall_py" type="box" pos="0 2.55 1.5" size="3 1.5 0.05" euler="90 0 0" material="wall2"/>
    <geom name="wall_ny" type="box" pos="0 -2.55 1.5" size="3 1.5 0.05" euler="90 0 0" material="wall"/>
    <geom name="table_top" type="box" pos="2.2 -1.7 0.74" size="0.6 0.4 0.03" euler="0 0 0" material="wood"/>
    <geom name="table_leg0" type="box" pos="1.7 -2.0 0.36" size="0.03 0.03 0.36" euler="0 0 0" material="metal"/>
    <geom name="table_leg1" type="box" pos="2.7 -2.0 0.36" size="0.03 0.03 0.36" euler="0 0 0" material="metal"/>
    <geom name="table_leg2" type="box" pos="1.7 -1.4 0.36" size="0.03 0.03 0.36" euler="0 0 0" material="metal"/>
    <geom name="table_leg3" type="box" pos="2.7 -1.4 0.36" size="0.03 0.03 0.36" euler="0 0 0" material="metal"/>
    <geom name="shelf" type="box" pos="-2.8 1.2 1.0" size="0.18 0.9 1.0" euler="0 0 0" material="wood"/>
    <geom name="shelf_box0" type="box" pos="-2.65 0.7 0.5700000000000001" size="0.12 0.14 0.12" euler="0 0 0" material="fabric"/>
    <geom name="shelf_box1" type="box" pos="-2.65 1.0499999999999998 1.0699999999999998" size="0.12 0.14 0.12" euler="0 0 10" material="fabric"/>
    <geom name="shelf_box2" type="box" pos="-2.65 1.4 1.5699999999999998" size="0.12 0.14 0.12" euler="0 0 20" material="fabric"/>
    <geom name="sofa" type="box" pos="-1.0 2.15 0.35" size="1.0 0.35 0.35" euler="0 0 0" material="fabric"/>
    <geom name="cabinet" type="box" pos="2.75 1.6 0.6" size="0.22 0.5 0.6" euler="0 0 0" material="wood"/>
    <geom name="bin" type="cylinder" pos="-2.6 -2.2 0.3" size="0.18 0.3" material="metal"/>
    <geom name="lamp" type="cylinder" pos="2.6 2.2 0.8" size="0.05 0.8" material="metal"/>
    <geom name="ball" type="sphere" pos="-0.5 -2.1 0.25" size="0.25" material="fabric"/>
  </worldbody>
</mujoco>
