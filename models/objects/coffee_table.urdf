<?xml version="1.0"?>
<!--
  coffee_table.urdf: the coffee table of the household scene (Sec. IV-D task 1: pick an object from it).
  A static rigid body: no joints, nothing graspable. Metres.

  FRAMES. Root link `coffee_table` (fix it to the world): origin on the floor under the centre of the top, z up.
  NUMBERS: top 1 (x) x 0.5 (y) x 0.04, its upper face at z = 0.45; four legs 0.05 x 0.05 x 0.41 flush
  with the corners of the top (experiments.md, authors' values: top 0.04 thick; height 0.45 chosen (a usual coffee table; the authors' 0.72-0.8 is a dining-table height);
  the authors' 0.1 m legs are thinned to a more usual 0.05 m). Objects placed on it rest at z = 0.45.
-->
<robot name="coffee_table">
  <material name="table_wood"><color rgba="0.6 0.45 0.3 1"/></material>
  <link name="coffee_table">
    <visual><origin xyz="0 0 0.43"/><geometry><box size="1 0.5 0.04"/></geometry><material name="table_wood"/></visual>
    <visual><origin xyz="0.475 0.225 0.205"/><geometry><box size="0.05 0.05 0.41"/></geometry><material name="table_wood"/></visual>
    <visual><origin xyz="0.475 -0.225 0.205"/><geometry><box size="0.05 0.05 0.41"/></geometry><material name="table_wood"/></visual>
    <visual><origin xyz="-0.475 0.225 0.205"/><geometry><box size="0.05 0.05 0.41"/></geometry><material name="table_wood"/></visual>
    <visual><origin xyz="-0.475 -0.225 0.205"/><geometry><box size="0.05 0.05 0.41"/></geometry><material name="table_wood"/></visual>
    <collision name="top"><origin xyz="0 0 0.43"/><geometry><box size="1 0.5 0.04"/></geometry></collision>
    <collision name="leg_front_left"><origin xyz="0.475 0.225 0.205"/><geometry><box size="0.05 0.05 0.41"/></geometry></collision>
    <collision name="leg_front_right"><origin xyz="0.475 -0.225 0.205"/><geometry><box size="0.05 0.05 0.41"/></geometry></collision>
    <collision name="leg_back_left"><origin xyz="-0.475 0.225 0.205"/><geometry><box size="0.05 0.05 0.41"/></geometry></collision>
    <collision name="leg_back_right"><origin xyz="-0.475 -0.225 0.205"/><geometry><box size="0.05 0.05 0.41"/></geometry></collision>
  </link>
</robot>
