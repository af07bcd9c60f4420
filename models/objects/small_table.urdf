<?xml version="1.0"?>
<!--
  small_table.urdf: the small table the stick lies on in the Sec. IV-B arena.
  A static rigid body: no joints, nothing graspable. Metres.

  FRAMES. Root link `small_table` (fix it to the world): origin on the floor under the centre of the top, z up.
  NUMBERS: top 0.9 (x) x 0.5 (y) x 0.04, its upper face at z = 0.6; four legs 0.05 x 0.05 x 0.56 flush
  with the corners of the top (experiments.md, authors' values: top 0.04 thick; height 0.6 chosen (a side table; the authors' tables are 0.72-0.8);
  the authors' 0.1 m legs are thinned to a more usual 0.05 m). Objects placed on it rest at z = 0.6.
-->
<robot name="small_table">
  <material name="table_wood"><color rgba="0.6 0.45 0.3 1"/></material>
  <link name="small_table">
    <visual><origin xyz="0 0 0.58"/><geometry><box size="0.9 0.5 0.04"/></geometry><material name="table_wood"/></visual>
    <visual><origin xyz="0.425 0.225 0.28"/><geometry><box size="0.05 0.05 0.56"/></geometry><material name="table_wood"/></visual>
    <visual><origin xyz="0.425 -0.225 0.28"/><geometry><box size="0.05 0.05 0.56"/></geometry><material name="table_wood"/></visual>
    <visual><origin xyz="-0.425 0.225 0.28"/><geometry><box size="0.05 0.05 0.56"/></geometry><material name="table_wood"/></visual>
    <visual><origin xyz="-0.425 -0.225 0.28"/><geometry><box size="0.05 0.05 0.56"/></geometry><material name="table_wood"/></visual>
    <collision name="top"><origin xyz="0 0 0.58"/><geometry><box size="0.9 0.5 0.04"/></geometry></collision>
    <collision name="leg_front_left"><origin xyz="0.425 0.225 0.28"/><geometry><box size="0.05 0.05 0.56"/></geometry></collision>
    <collision name="leg_front_right"><origin xyz="0.425 -0.225 0.28"/><geometry><box size="0.05 0.05 0.56"/></geometry></collision>
    <collision name="leg_back_left"><origin xyz="-0.425 0.225 0.28"/><geometry><box size="0.05 0.05 0.56"/></geometry></collision>
    <collision name="leg_back_right"><origin xyz="-0.425 -0.225 0.28"/><geometry><box size="0.05 0.05 0.56"/></geometry></collision>
  </link>
</robot>
