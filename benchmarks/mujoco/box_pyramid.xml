<!-- benchmarks/rtf.cpp, scene box_pyramid: 21 0.1 m cubes of density 500 kg/m^3 (0.5 kg each) in
     a pyramid in the x-z plane, rows of 6, 5, 4, 3, 2 and 1 boxes from the ground up (box<level>_<i>).
     Boxes in a row are 0.104 m apart, centre to centre: a 4 mm gap, twice partrace's 2 mm contact
     margin, so that neighbours in a row never touch nor enter the contact problem sideways. Each
     level is offset by half that pitch (0.052 m) along x, so every box above the ground rests on the
     two below it, and level k is lifted 1e-4 k m so that it starts just apart. Friction 0.6 on every
     geom, gravity 9.80665 m/s^2, step 1 ms, MuJoCo's default solver and contact settings. The size
     element is for MuJoCo 2.2.2, whose default buffers (100 contacts) the settled pyramid's ~176
     contacts overflow, and partrace ignores it. -->
<mujoco model="box_pyramid">
  <option timestep="0.001" gravity="0 0 -9.80665"/>
  <size nconmax="400" njmax="2000"/>
  <default>
    <geom type="box" size="0.05 0.05 0.05" density="500" friction="0.6"/>
  </default>
  <worldbody>
    <geom name="ground" type="plane" size="100 100 0.1"/>
    <body name="box0_0" pos="-0.26 0 0.05"><freejoint/><geom/></body>
    <body name="box0_1" pos="-0.156 0 0.05"><freejoint/><geom/></body>
    <body name="box0_2" pos="-0.052 0 0.05"><freejoint/><geom/></body>
    <body name="box0_3" pos="0.052 0 0.05"><freejoint/><geom/></body>
    <body name="box0_4" pos="0.156 0 0.05"><freejoint/><geom/></body>
    <body name="box0_5" pos="0.26 0 0.05"><freejoint/><geom/></body>
    <body name="box1_0" pos="-0.208 0 0.1501"><freejoint/><geom/></body>
    <body name="box1_1" pos="-0.104 0 0.1501"><freejoint/><geom/></body>
    <body name="box1_2" pos="0 0 0.1501"><freejoint/><geom/></body>
    <body name="box1_3" pos="0.104 0 0.1501"><freejoint/><geom/></body>
    <body name="box1_4" pos="0.208 0 0.1501"><freejoint/><geom/></body>
    <body name="box2_0" pos="-0.156 0 0.2502"><freejoint/><geom/></body>
    <body name="box2_1" pos="-0.052 0 0.2502"><freejoint/><geom/></body>
    <body name="box2_2" pos="0.052 0 0.2502"><freejoint/><geom/></body>
    <body name="box2_3" pos="0.156 0 0.2502"><freejoint/><geom/></body>
    <body name="box3_0" pos="-0.104 0 0.3503"><freejoint/><geom/></body>
    <body name="box3_1" pos="0 0 0.3503"><freejoint/><geom/></body>
    <body name="box3_2" pos="0.104 0 0.3503"><freejoint/><geom/></body>
    <body name="box4_0" pos="-0.052 0 0.4504"><freejoint/><geom/></body>
    <body name="box4_1" pos="0.052 0 0.4504"><freejoint/><geom/></body>
    <body name="box5_0" pos="0 0 0.5505"><freejoint/><geom/></body>
  </worldbody>
</mujoco>
