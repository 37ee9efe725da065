<!-- benchmarks/rtf.cpp, scenes quadruped_standing and quadruped_walking: the nominal Links quadruped
     of include/partrace/robots/quadruped (links_model.hpp, links_params.hpp) on flat ground, no curb.

     Bodies, joints and geoms carry partrace's names and come in partrace's order, so qpos is
     partrace's q (base position, base quaternion w x y z, then per leg LF, RF, LH, RH: abduction,
     hip pitch, knee) and qvel its v but for the base twist, which MuJoCo writes linear (world) first
     and partrace angular (base frame) first. Each body frame is partrace's joint frame and every
     joint angle is zero with the legs hanging straight down; rtf.cpp sets partrace's start pose.
     The inertials are partrace's, printed from the model to 17 digits (each shin carries its foot):
     a 2.6 kg box base, 0.1 kg cylinder hip, thigh and shin links, 0.01 kg sphere feet, 3.8 kg in
     all. Joints: damping 0.01 N m s/rad, armature 2e-3 kg m^2. Motors: gear 1, torque clamped at
     7.3 N m here; rtf.cpp applies partrace's actuator model (the torque-speed limit) before it.

     Contacts as in partrace: the feet and the base touch the ground, nothing else touches anything
     (ground contype 1, feet and base conaffinity 1, all other geoms neither). Friction 0.5 on the
     ground and 0 on the robot, the larger of a pair counting in both engines; gravity 9.80665 m/s^2,
     step 1 ms, MuJoCo's default solver and contact settings. -->
<mujoco model="quadruped">
  <option timestep="0.001" gravity="0 0 -9.80665"/>
  <default>
    <joint type="hinge" damping="0.01" armature="0.002"/>
    <geom friction="0" contype="0" conaffinity="0"/>
    <motor gear="1" ctrllimited="true" ctrlrange="-7.3 7.3"/>
    <default class="link">
      <geom type="cylinder"/>
    </default>
    <default class="foot">
      <geom type="sphere" size="0.01" conaffinity="1"/>
    </default>
  </default>
  <worldbody>
    <geom name="ground" type="plane" size="100 100 0.1" friction="0.5" contype="1"/>
    <body name="base" pos="0 0 0.15781390285736854">
      <freejoint name="base_free"/>
      <inertial pos="0 0 0" mass="2.6000000000000001" diaginertia="0.0019283333333333338 0.0054166666666666669 0.0062616666666666662"/>
      <geom name="base" type="box" size="0.075 0.04 0.025" conaffinity="1"/>
      <body name="LF_hip" pos="0.0775 0.0625 0">
        <joint name="LF_abduction" axis="-1 0 0"/>
        <inertial pos="0 0.0125 0" mass="0.099999999999999992" diaginertia="7.7083333333333355e-06 4.9999999999999996e-06 7.7083333333333355e-06"/>
        <geom class="link" size="0.01 0.0125" pos="0 0.0125 0" zaxis="0 1 0"/>
        <body name="LF_thigh" pos="0 0.025 0">
          <joint name="LF_hip_pitch" axis="0 1 0"/>
          <inertial pos="0 0 -0.0385" mass="0.099999999999999992" diaginertia="5.1908333333333326e-05 5.1908333333333326e-05 5.0000000000000131e-06"/>
          <geom class="link" size="0.01 0.0385" pos="0 0 -0.0385"/>
          <body name="LF_shin" pos="0 0 -0.077">
            <joint name="LF_knee" axis="0 -1 0"/>
            <inertial pos="0 0 -0.05454545454545455" mass="0.10999999999999999" diaginertia="0.00010896060606060607 0.00010896060606060607 5.4000000000000228e-06"/>
            <geom name="LF_shin" class="link" size="0.01 0.045" pos="0 0 -0.045"/>
            <geom name="LF" class="foot" pos="0 0 -0.1"/>
          </body>
        </body>
      </body>
      <body name="RF_hip" pos="0.0775 -0.0625 0">
        <joint name="RF_abduction" axis="-1 0 0"/>
        <inertial pos="0 -0.0125 0" mass="0.099999999999999992" diaginertia="7.7083333333333355e-06 4.9999999999999996e-06 7.7083333333333355e-06"/>
        <geom class="link" size="0.01 0.0125" pos="0 -0.0125 0" zaxis="0 1 0"/>
        <body name="RF_thigh" pos="0 -0.025 0">
          <joint name="RF_hip_pitch" axis="0 -1 0"/>
          <inertial pos="0 0 -0.0385" mass="0.099999999999999992" diaginertia="5.1908333333333326e-05 5.1908333333333326e-05 5.0000000000000131e-06"/>
          <geom class="link" size="0.01 0.0385" pos="0 0 -0.0385"/>
          <body name="RF_shin" pos="0 0 -0.077">
            <joint name="RF_knee" axis="0 1 0"/>
            <inertial pos="0 0 -0.05454545454545455" mass="0.10999999999999999" diaginertia="0.00010896060606060607 0.00010896060606060607 5.4000000000000228e-06"/>
            <geom name="RF_shin" class="link" size="0.01 0.045" pos="0 0 -0.045"/>
            <geom name="RF" class="foot" pos="0 0 -0.1"/>
          </body>
        </body>
      </body>
      <body name="LH_hip" pos="-0.0775 0.0625 0">
        <joint name="LH_abduction" axis="1 0 0"/>
        <inertial pos="0 0.0125 0" mass="0.099999999999999992" diaginertia="7.7083333333333355e-06 4.9999999999999996e-06 7.7083333333333355e-06"/>
        <geom class="link" size="0.01 0.0125" pos="0 0.0125 0" zaxis="0 1 0"/>
        <body name="LH_thigh" pos="0 0.025 0">
          <joint name="LH_hip_pitch" axis="0 1 0"/>
          <inertial pos="0 0 -0.0385" mass="0.099999999999999992" diaginertia="5.1908333333333326e-05 5.1908333333333326e-05 5.0000000000000131e-06"/>
          <geom class="link" size="0.01 0.0385" pos="0 0 -0.0385"/>
          <body name="LH_shin" pos="0 0 -0.077">
            <joint name="LH_knee" axis="0 -1 0"/>
            <inertial pos="0 0 -0.05454545454545455" mass="0.10999999999999999" diaginertia="0.00010896060606060607 0.00010896060606060607 5.4000000000000228e-06"/>
            <geom name="LH_shin" class="link" size="0.01 0.045" pos="0 0 -0.045"/>
            <geom name="LH" class="foot" pos="0 0 -0.1"/>
          </body>
        </body>
      </body>
      <body name="RH_hip" pos="-0.0775 -0.0625 0">
        <joint name="RH_abduction" axis="1 0 0"/>
        <inertial pos="0 -0.0125 0" mass="0.099999999999999992" diaginertia="7.7083333333333355e-06 4.9999999999999996e-06 7.7083333333333355e-06"/>
        <geom class="link" size="0.01 0.0125" pos="0 -0.0125 0" zaxis="0 1 0"/>
        <body name="RH_thigh" pos="0 -0.025 0">
          <joint name="RH_hip_pitch" axis="0 -1 0"/>
          <inertial pos="0 0 -0.0385" mass="0.099999999999999992" diaginertia="5.1908333333333326e-05 5.1908333333333326e-05 5.0000000000000131e-06"/>
          <geom class="link" size="0.01 0.0385" pos="0 0 -0.0385"/>
          <body name="RH_shin" pos="0 0 -0.077">
            <joint name="RH_knee" axis="0 1 0"/>
            <inertial pos="0 0 -0.05454545454545455" mass="0.10999999999999999" diaginertia="0.00010896060606060607 0.00010896060606060607 5.4000000000000228e-06"/>
            <geom name="RH_shin" class="link" size="0.01 0.045" pos="0 0 -0.045"/>
            <geom name="RH" class="foot" pos="0 0 -0.1"/>
          </body>
        </body>
      </body>
    </body>
  </worldbody>
  <actuator>
    <motor name="LF_abduction" joint="LF_abduction"/>
    <motor name="LF_hip_pitch" joint="LF_hip_pitch"/>
    <motor name="LF_knee" joint="LF_knee"/>
    <motor name="RF_abduction" joint="RF_abduction"/>
    <motor name="RF_hip_pitch" joint="RF_hip_pitch"/>
    <motor name="RF_knee" joint="RF_knee"/>
    <motor name="LH_abduction" joint="LH_abduction"/>
    <motor name="LH_hip_pitch" joint="LH_hip_pitch"/>
    <motor name="LH_knee" joint="LH_knee"/>
    <motor name="RH_abduction" joint="RH_abduction"/>
    <motor name="RH_hip_pitch" joint="RH_hip_pitch"/>
    <motor name="RH_knee" joint="RH_knee"/>
  </actuator>
</mujoco>
