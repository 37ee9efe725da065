<!-- benchmarks/rtf.cpp, scene arm_path_a: the nominal 11-DoF arm of include/partrace/robots/arm
     (arm_model.hpp, arm_params.hpp) picking the ball off the table along Path A.

     Bodies, joints and geoms carry partrace's names and come in partrace's order, so qpos is
     partrace's q (joint1 .. joint7, the left then right finger's proximal and distal joints, then
     the ball's centre and quaternion w x y z) and qvel its v but for the ball's twist, which MuJoCo
     writes linear (world) first and partrace angular (ball frame) first. Each body frame is
     partrace's joint frame; every joint angle is zero with the arm stretched along +x from the base
     cube welded at (0, 0, 0.4) m; rtf.cpp sets partrace's start pose. The inertials are partrace's,
     printed from the model to 17 digits: a 1 kg base cube, 0.1 kg links (0.1 x 0.02 x 0.02 m boxes),
     0.05 kg finger links (0.04 x 0.01 x 0.01 m boxes), a 0.1 kg ball of radius 0.035 m. Joints:
     damping 0.01 N m s/rad, armature 0.01 kg m^2 on the arm and 1e-4 kg m^2 on the fingers.
     Motors: gear 1, unlimited (the controller caps the finger torques itself).

     Contacts as in partrace: the base and the link boxes have no collision geom there and touch
     nothing here; the palm, finger links, fingertip spheres, ball, table and ground touch each other
     except a body and its parent and, as partrace excludes them, the palm and the distal finger
     links (palm contype = conaffinity = 1, distal links 2, every other colliding geom 3; the tip
     spheres and the flat pads, on the distal bodies, still touch the palm). Friction 1 on the palm and fingers, 0.5
     on the ball, table and ground, the larger of a pair counting in both engines; gravity
     9.80665 m/s^2, step 1 ms, MuJoCo's default solver and contact settings.

     Known difference: with the default impratio of 1, MuJoCo's soft friction lets the lifted ball
     creep and rock out of the two-fingertip grip during the hold (impratio="10" or
     noslip_iterations="10" keep it held); the check in rtf.cpp shows it rather than the scene
     departing from the default solver settings. -->
<mujoco model="arm">
  <option timestep="0.001" gravity="0 0 -9.80665"/>
  <default>
    <joint type="hinge" damping="0.01" armature="0.01"/>
    <geom contype="3" conaffinity="3"/>
    <motor gear="1" ctrllimited="false"/>
    <default class="link">
      <geom type="box" size="0.05 0.01 0.01" pos="0.05 0 0" contype="0" conaffinity="0"/>
    </default>
    <default class="finger">
      <joint armature="0.0001"/>
      <geom type="box" size="0.02 0.005 0.005" pos="0.02 0 0" friction="1"/>
    </default>
    <default class="tip">
      <geom type="sphere" size="0.01" pos="0.04 0 0" friction="1"/>
    </default>
  </default>
  <worldbody>
    <geom name="ground" type="plane" size="100 100 0.1" friction="0.5"/>
    <geom name="table" type="box" size="0.25 0.4 0.05" pos="0.35 0 0.05" friction="0.5"/>
    <body name="base" pos="0 0 0.4">
      <inertial pos="0 0 0" mass="1" diaginertia="0.00041666666666666675 0.00041666666666666675 0.00041666666666666675"/>
      <geom type="box" size="0.025 0.025 0.025" contype="0" conaffinity="0"/>
      <body name="link1" pos="0.025 0 0">
        <joint name="joint1" axis="1 0 0"/>
        <inertial pos="0.05 0 0" mass="0.10000000000000001" diaginertia="6.666666666666648e-06 8.6666666666666641e-05 8.6666666666666641e-05"/>
        <geom class="link"/>
        <body name="link2" pos="0.1 0 0">
          <joint name="joint2" axis="0 1 0"/>
          <inertial pos="0.05 0 0" mass="0.10000000000000001" diaginertia="6.666666666666648e-06 8.6666666666666641e-05 8.6666666666666641e-05"/>
          <geom class="link"/>
          <body name="link3" pos="0.1 0 0">
            <joint name="joint3" axis="0 0 1"/>
            <inertial pos="0.05 0 0" mass="0.10000000000000001" diaginertia="6.666666666666648e-06 8.6666666666666641e-05 8.6666666666666641e-05"/>
            <geom class="link"/>
            <body name="link4" pos="0.1 0 0">
              <joint name="joint4" axis="1 0 0"/>
              <inertial pos="0.05 0 0" mass="0.10000000000000001" diaginertia="6.666666666666648e-06 8.6666666666666641e-05 8.6666666666666641e-05"/>
              <geom class="link"/>
              <body name="link5" pos="0.1 0 0">
                <joint name="joint5" axis="0 1 0"/>
                <inertial pos="0.05 0 0" mass="0.10000000000000001" diaginertia="6.666666666666648e-06 8.6666666666666641e-05 8.6666666666666641e-05"/>
                <geom class="link"/>
                <body name="link6" pos="0.1 0 0">
                  <joint name="joint6" axis="0 0 1"/>
                  <inertial pos="0.05 0 0" mass="0.10000000000000001" diaginertia="6.666666666666648e-06 8.6666666666666641e-05 8.6666666666666641e-05"/>
                  <geom class="link"/>
                  <body name="link7" pos="0.1 0 0">
                    <joint name="joint7" axis="1 0 0"/>
                    <inertial pos="0.05 0 0" mass="0.10000000000000001" diaginertia="6.666666666666648e-06 8.6666666666666641e-05 8.6666666666666641e-05"/>
                    <geom class="link"/>
                    <geom name="palm" type="box" size="0.01 0.015 0.04" pos="0.09 0 0" friction="1" contype="1" conaffinity="1"/>
                    <body name="left_proximal" pos="0.1 0 0.035" childclass="finger">
                      <joint name="left_proximal_joint" axis="0 1 0"/>
                      <inertial pos="0.02 0 0" mass="0.050000000000000003" diaginertia="8.3333333333333439e-07 7.0833333333333338e-06 7.0833333333333338e-06"/>
                      <geom name="left_proximal"/>
                      <body name="left_distal" pos="0.04 0 0">
                        <joint name="left_distal_joint" axis="0 1 0"/>
                        <inertial pos="0.02 0 0" mass="0.050000000000000003" diaginertia="8.3333333333333439e-07 7.0833333333333338e-06 7.0833333333333338e-06"/>
                        <geom name="left_distal" contype="2" conaffinity="2"/>
                        <geom name="left_tip" class="tip"/>
                        <geom name="left_pad" type="box" size="0.015 0.015 0.0025" pos="0.025 0 -0.0075" friction="1"/>
                      </body>
                    </body>
                    <body name="right_proximal" pos="0.1 0 -0.035" childclass="finger">
                      <joint name="right_proximal_joint" axis="0 -1 0"/>
                      <inertial pos="0.02 0 0" mass="0.050000000000000003" diaginertia="8.3333333333333439e-07 7.0833333333333338e-06 7.0833333333333338e-06"/>
                      <geom name="right_proximal"/>
                      <body name="right_distal" pos="0.04 0 0">
                        <joint name="right_distal_joint" axis="0 -1 0"/>
                        <inertial pos="0.02 0 0" mass="0.050000000000000003" diaginertia="8.3333333333333439e-07 7.0833333333333338e-06 7.0833333333333338e-06"/>
                        <geom name="right_distal" contype="2" conaffinity="2"/>
                        <geom name="right_tip" class="tip"/>
                        <geom name="right_pad" type="box" size="0.015 0.015 0.0025" pos="0.025 0 0.0075" friction="1"/>
                      </body>
                    </body>
                  </body>
                </body>
              </body>
            </body>
          </body>
        </body>
      </body>
    </body>
    <body name="ball" pos="0.25 0 0.135">
      <freejoint name="ball_free"/>
      <inertial pos="0 0 0" mass="0.10000000000000001" diaginertia="4.9000000000000019e-05 4.9000000000000019e-05 4.9000000000000019e-05"/>
      <geom name="ball" type="sphere" size="0.035" friction="0.5"/>
    </body>
  </worldbody>
  <actuator>
    <motor name="joint1" joint="joint1"/>
    <motor name="joint2" joint="joint2"/>
    <motor name="joint3" joint="joint3"/>
    <motor name="joint4" joint="joint4"/>
    <motor name="joint5" joint="joint5"/>
    <motor name="joint6" joint="joint6"/>
    <motor name="joint7" joint="joint7"/>
    <motor name="left_proximal_joint" joint="left_proximal_joint"/>
    <motor name="left_distal_joint" joint="left_distal_joint"/>
    <motor name="right_proximal_joint" joint="right_proximal_joint"/>
    <motor name="right_distal_joint" joint="right_distal_joint"/>
  </actuator>
</mujoco>
