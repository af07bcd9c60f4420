<?xml version="1.0"?>
<!--
  dining_table.urdf: the dining table of the household scene (Sec. IV-D task 1: place the object on it).
  A static rigid body: no joints, nothing graspable. Metres.

  FRAMES. Root link `dining_table` (fix it to the world): origin on the floor under the centre of the top, z up.
  NUMBERS: top 1.4 (x) x 0.9 (y) x 0.04, its upper face at z = 0.75; four legs 0.06 x 0.06 x 0.71 flush
  with the corners of the top (experiments.md, authors' values: top 0.04 thick; height 0.75 within the authors' 0.72-0.8;
  the authors' 0.1 m legs are thinned to a more usual 0.06 m). Objects placed on it rest at z = 0.75.
-->
<robot name="dining_table">
  <material name="table_wood"><color rgba="0.6 0.45 0.3 1"/></material>
  <link name="dining_table">
    <visual><origin xyz="0 0 0.73"/><geometry><box size="1.4 0.9 0.04"/></geometry><material name="table_wood"/></visual>
    <visual><origin xyz="0.67 0.42 0.355"/><geometry><box size="0.06 0.06 0.71"/></geometry><material name="table_wood"/></visual>
    <visual><origin xyz="0.67 -0.42 0.355"/><geometry><box size="0.06 0.06 0.71"/></geometry><material name="table_wood"/></visual>
    <visual><origin xyz="-0.67 0.42 0.355"/><geometry><box size="0.06 0.06 0.71"/></geometry><material name="table_wood"/></visual>
    <visual><origin xyz="-0.67 -0.42 0.355"/><geometry><box size="0.06 0.06 0.71"/></geometry><material name="table_wood"/></visual>
    <collision name="top"><origin xyz="0 0 0.73"/><geometry><box size="1.4 0.9 0.04"/></geometry></collision>
    <collision name="leg_front_left"><origin xyz="0.67 0.42 0.355"/><geometry><box size="0.06 0.06 0.71"/></geometry></collision>
    <collision name="leg_front_right"><origin xyz="0.67 -0.42 0.355"/><geometry><box size="0.06 0.06 0.71"/></geometry></collision>
    <collision name="leg_back_left"><origin xyz="-0.67 0.42 0.355"/><geometry><box size="0.06 0.06 0.71"/></geometry></collision>
    <collision name="leg_back_right"><origin xyz="-0.67 -0.42 0.355"/><geometry><box size="0.06 0.06 0.71"/></geometry></collision>
  </link>
</robot>
