<!-- benchmarks/rtf.cpp, scene box_stack: the partrace scene of tests/fixtures/contact_scenes.hpp
     (box_stack). Four 0.1 m cubes of density 500 kg/m^3 (0.5 kg each) stacked on the ground, level i
     offset by (0.002 i, -0.001 i) m and lifted 1e-4 i m; friction 0.6 on every geom, gravity
     9.80665 m/s^2, step 1 ms, MuJoCo's default solver and contact settings. -->
<mujoco model="box_stack">
  <option timestep="0.001" gravity="0 0 -9.80665"/>
  <default>
    <geom type="box" size="0.05 0.05 0.05" density="500" friction="0.6"/>
  </default>
  <worldbody>
    <geom name="ground" type="plane" size="100 100 0.1"/>
    <body name="box0" pos="0 0 0.05"><freejoint/><geom/></body>
    <body name="box1" pos="0.002 -0.001 0.1501"><freejoint/><geom/></body>
    <body name="box2" pos="0.004 -0.002 0.2502"><freejoint/><geom/></body>
    <body name="box3" pos="0.006 -0.003 0.3503"><freejoint/><geom/></body>
  </worldbody>
</mujoco>
