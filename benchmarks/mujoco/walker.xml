<!-- benchmarks/rtf.cpp, scene walker: the nominal passive walker of reference/robots.md and
     include/partrace/robots/walker (Coleman and Ruina's 3D toy), nondimensional (g = 1, leg length
     1, leg mass 1, time in sqrt(l / g)). The world is the ramp frame: x downhill, z normal to the
     ramp, gravity (sin 0.0702, 0, -cos 0.0702).

     Body left_leg (free joint) has its frame at the left foot-disk centre; right_leg hangs from it
     on the hinge "hip" about y at (0, -w, l) = (0, -0.3624, 1). Inertias are the published tensor
     with 5e-5 added to each diagonal entry, as partrace pads it; the right leg's is the mirror image
     (Ixy, Iyz negated), and both centres of mass are 0.6969 outboard and 0.1901 above the disk centre.

     Difference from partrace: MuJoCo has no disk-edge geom, so each foot is a cylinder of the foot
     radius 0.1236 and half-thickness 0.002 (1.6 % of the radius) in the leg's x-z plane. Friction is 1,
     not partrace's 100: with MuJoCo 2.2's default pyramidal friction cone a coefficient of 100 (or 5,
     or 10) lets the feet sink through the ramp within two time units, while 1 (and 2, 3) walks.
     MuJoCo's default soft contact stands in for partrace's plastic impact. -->
<mujoco model="walker">
  <option timestep="0.001" gravity="0.0701423561373964 0 -0.9975369917328853"/>
  <default>
    <geom friction="1"/>
  </default>
  <worldbody>
    <geom name="ramp" type="plane" size="1000 1000 0.1"/>
    <body name="left_leg">
      <freejoint name="left_leg_free"/>
      <inertial pos="0 0.6969 0.1901" mass="1" fullinertia="0.19825 0.01865 0.18025 0.0071 -0.0023 0.0573"/>
      <geom name="left_foot" type="cylinder" size="0.1236 0.002" quat="0.7071067811865476 -0.7071067811865476 0 0"/>
      <body name="right_leg" pos="0 -0.3624 1">
        <joint name="hip" type="hinge" axis="0 1 0"/>
        <inertial pos="0 -0.6969 -0.8099" mass="1" fullinertia="0.19825 0.01865 0.18025 -0.0071 -0.0023 -0.0573"/>
        <geom name="right_foot" type="cylinder" size="0.1236 0.002" pos="0 0 -1" quat="0.7071067811865476 -0.7071067811865476 0 0"/>
      </body>
    </body>
  </worldbody>
</mujoco>
