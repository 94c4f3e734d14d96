<!--
  MuJoCo's own answer to a tracked vehicle: the paper's vehicle (Ozdemir, Kilic and Unlusoy,
  ISTVS 2016, Table 1; mjcf/paper/paper.xml) as a free hull on two box "tracks" whose geom
  surfacevel is the track speed (MuJoCo 3.11 / 4.0: a conveyor belt seen by the contacts),
  with Coulomb friction mu = 0.9. trackforce's benchmark and README run it beside trackforce.

  Frames: the hull's origin is the vehicle's CoG, 1.028 m above the ground (H), x forward,
  y left, z up. Track 1 is the right track (y = -1.12 m), track 2 the left (y = +1.12 m).

  * Mass properties: 13 200 kg, diaginertia Ixx 9000, Iyy 20 000, Izz 22 325 kg m^2 about the CoG
    (paper.xml's); the boxes have no mass (density 0).
  * Each track is a box as long as its contact span, from the leading edge of the first shoe to
    the trailing edge of the last (MODEL.md section 5: x_lead = xw_1 + pl/2, x_trail = xw_n - pl/2):
    right 1.562 ... -1.520 m (3.082 m, centred at x = 0.021), left 1.632 ... -1.450 m (centred at
    x = 0.091); 0.4 m wide (the shoe's real width, MODEL.md section 3); 0.3 m tall, its bottom face
    on the ground. Tread 2.24 m.
  * Contact: condim 3 (Coulomb friction, MuJoCo's default pyramidal cone and soft contact),
    friction 0.9 on the boxes and on the floor. A box on a plane touches at its four corners.
  * Drive: peer.set_speeds writes geom_surfacevel = (-Vt, 0, 0, 0, 0, 0) in the box's frame: the
    belt runs backwards under the hull at the track speed Vt, so friction drives the hull forward
    at Vt. MuJoCo applies surface velocities only when model.flg_surfacevel is set, which the
    compiler sets only if some geom has a non-zero surfacevel; the boxes are compiled at rest, so
    peer.load sets the flag (as MuJoCo's documentation says to when going from all-zero to
    non-zero at run time).
-->
<mujoco model="surfacevel tank">
  <compiler angle="radian"/>
  <option timestep="0.001" integrator="Euler"/>

  <visual>
    <global offwidth="1280" offheight="720"/>
  </visual>

  <worldbody>
    <light pos="0 0 10" dir="0 0 -1" directional="true"/>
    <geom name="floor" type="plane" size="0 0 0.05" friction="0.9" rgba="0.25 0.26 0.25 1"/>
    <body name="hull" pos="0 0 1.028">
      <freejoint name="free"/>
      <inertial pos="0 0 0" mass="13200" diaginertia="9000 20000 22325"/>
      <geom name="hull_visual" type="box" pos="0 0 0.197" size="2.6 1.35 0.775" contype="0" conaffinity="0"
            group="1" density="0" rgba="0.42 0.45 0.33 1"/>
      <geom name="track_right" type="box" pos="0.021 -1.12 -0.878" size="1.541 0.2 0.15" friction="0.9"
            density="0" rgba="0.15 0.15 0.15 1"/>
      <geom name="track_left" type="box" pos="0.091 1.12 -0.878" size="1.541 0.2 0.15" friction="0.9"
            density="0" rgba="0.15 0.15 0.15 1"/>
    </body>
  </worldbody>
</mujoco>
