<!-- A 0.2 m kerb across the way, for examples/kerb.toml (MODEL.md section 13): a floor and a
     step up at x = 8 m onto a 0.2 m high pavement 6 m deep, then down again at x = 14 m. -->
<mujoco model="kerb 0.2 m">
  <worldbody>
    <geom name="floor" type="plane" size="0 0 0.05" rgba="0.3 0.32 0.3 1"/>
    <geom name="kerb" type="box" size="3 5 0.1" pos="11 0 0.1" rgba="0.55 0.55 0.52 1"/>
  </worldbody>
</mujoco>
