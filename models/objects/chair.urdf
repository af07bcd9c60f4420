<?xml version="1.0"?>
<!--
  chair.urdf: a dining chair, the obstacle that blocks the robot in the household scene's cabinet task
  (Sec. IV-D task 6 of Jiao et al. IROS 2021). A static rigid body: no joints, nothing graspable. Metres.

  FRAMES. Root link `chair` (fix it to the world): origin on the floor under the centre of the seat, x = the
  direction a sitter faces (the backrest is on the -x side), z up.
  NUMBERS (experiments.md, authors' values: seat at 0.45, backrest, legs; footprint 0.5 x 0.5 chosen):
  seat 0.5 x 0.5 x 0.04 with its upper face at 0.45; four legs 0.04 x 0.04 x 0.41 at the seat's corners;
  backrest 0.04 x 0.5 x 0.5 on the -x edge, from the seat up to 0.95.
-->
<robot name="chair">
  <material name="chair_wood"><color rgba="0.45 0.3 0.2 1"/></material>
  <link name="chair">
    <visual><origin xyz="0 0 0.43"/><geometry><box size="0.5 0.5 0.04"/></geometry><material name="chair_wood"/></visual>
    <visual><origin xyz="-0.23 0 0.7"/><geometry><box size="0.04 0.5 0.5"/></geometry><material name="chair_wood"/></visual>
    <visual><origin xyz="0.23 0.23 0.205"/><geometry><box size="0.04 0.04 0.41"/></geometry><material name="chair_wood"/></visual>
    <visual><origin xyz="0.23 -0.23 0.205"/><geometry><box size="0.04 0.04 0.41"/></geometry><material name="chair_wood"/></visual>
    <visual><origin xyz="-0.23 0.23 0.205"/><geometry><box size="0.04 0.04 0.41"/></geometry><material name="chair_wood"/></visual>
    <visual><origin xyz="-0.23 -0.23 0.205"/><geometry><box size="0.04 0.04 0.41"/></geometry><material name="chair_wood"/></visual>
    <collision name="seat"><origin xyz="0 0 0.43"/><geometry><box size="0.5 0.5 0.04"/></geometry></collision>
    <collision name="backrest"><origin xyz="-0.23 0 0.7"/><geometry><box size="0.04 0.5 0.5"/></geometry></collision>
    <collision name="leg_front_left"><origin xyz="0.23 0.23 0.205"/><geometry><box size="0.04 0.04 0.41"/></geometry></collision>
    <collision name="leg_front_right"><origin xyz="0.23 -0.23 0.205"/><geometry><box size="0.04 0.04 0.41"/></geometry></collision>
    <collision name="leg_back_left"><origin xyz="-0.23 0.23 0.205"/><geometry><box size="0.04 0.04 0.41"/></geometry></collision>
    <collision name="leg_back_right"><origin xyz="-0.23 -0.23 0.205"/><geometry><box size="0.04 0.04 0.41"/></geometry></collision>
  </link>
</robot>
