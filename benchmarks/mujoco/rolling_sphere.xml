<!-- benchmarks/rtf.cpp, scene rolling_sphere: the partrace scene of tests/fixtures/contact_scenes.hpp
     (rolling_sphere). A solid sphere of radius 0.05 m and density 1000 kg/m^3 (0.5236 kg) starts at
     rest touching a ramp tilted 0.2 rad about y (downhill toward +x); friction 0.8 on both geoms,
     gravity 9.80665 m/s^2, step 1 ms, MuJoCo's default solver and contact settings. -->
<mujoco model="rolling_sphere">
  <compiler angle="radian"/>
  <option timestep="0.001" gravity="0 0 -9.80665"/>
  <worldbody>
    <geom name="ramp" type="plane" size="100 100 0.1" euler="0 0.2 0" friction="0.8"/>
    <body name="ball" pos="0.009933466539753062 0 0.04900332889206208">
      <freejoint name="ball_root"/>
      <geom name="ball" type="sphere" size="0.05" density="1000" friction="0.8"/>
    </body>
  </worldbody>
</mujoco>
