<?xml version="1.0"?>
<!--
  low_drawer_cabinet.urdf: a nightstand-sized cabinet with one LOW drawer, for the household scene (Sec. IV-D
  task 3 of Jiao et al. IROS 2021: "open a drawer in the corner ... the low drawer height increases the
  difficulty for the mobile base to reach a feasible region"). Same conventions as drawer_cabinet.urdf.

  FRAMES. Root link `low_drawer_cabinet` (fix it to the world): origin on the floor at the centre of the front
  face, x = out of the front, z up. The cabinet occupies x in [-0.49, 0], y in [-0.28, 0.28], z in [0, 0.58].

  NUMBERS (chosen: a 0.58 m high nightstand; drawer centre at 0.45 m, below the Husky-mounted UR5e's shoulder at
  0.54 m):
  - low_drawer_joint: prismatic along +x, range [0, 0.35], 0 = closed, origin (0, 0, 0.45).
  - drawer 0.45 deep x 0.5 wide x 0.2 high (z 0.35..0.55), walls and bottom 0.02; cabinet block under it
    (z 0..0.34), side, top and back panels 0.02.
  - handle: bar 0.02 x 0.20 x 0.02, 0.05 m in front of the drawer front, on two standoffs.

  GRASP. Graspable link `low_drawer_handle` (frame at the bar centre). T_grasp_ee (pose of ee_link in
  low_drawer_handle): translation (0, 0, 0); rotation columns x_ee = -y, y_ee = +z, z_ee = -x
      (matrix [[0 0 -1] [-1 0 0] [0 1 0]], rpy (pi/2, 0, -pi/2)): approach along -x, fingers close vertically.
  Also in vkc::lowDrawerCabinetInfo() (include/vkc/models/catalogue.hpp).
-->
<robot name="low_drawer_cabinet">
  <material name="cabinet_wood"><color rgba="0.8 0.7 0.55 1"/></material>
  <material name="drawer_wood"><color rgba="0.7 0.55 0.4 1"/></material>
  <material name="metal"><color rgba="0.75 0.75 0.78 1"/></material>

  <link name="low_drawer_cabinet">
    <visual><origin xyz="-0.245 0 0.17"/><geometry><box size="0.49 0.56 0.34"/></geometry><material name="cabinet_wood"/></visual>
    <visual><origin xyz="-0.245 0.27 0.46"/><geometry><box size="0.49 0.02 0.24"/></geometry><material name="cabinet_wood"/></visual>
    <visual><origin xyz="-0.245 -0.27 0.46"/><geometry><box size="0.49 0.02 0.24"/></geometry><material name="cabinet_wood"/></visual>
    <visual><origin xyz="-0.245 0 0.57"/><geometry><box size="0.49 0.56 0.02"/></geometry><material name="cabinet_wood"/></visual>
    <visual><origin xyz="-0.48 0 0.45"/><geometry><box size="0.02 0.52 0.22"/></geometry><material name="cabinet_wood"/></visual>
    <collision name="base"><origin xyz="-0.245 0 0.17"/><geometry><box size="0.49 0.56 0.34"/></geometry></collision>
    <collision name="left_side"><origin xyz="-0.245 0.27 0.46"/><geometry><box size="0.49 0.02 0.24"/></geometry></collision>
    <collision name="right_side"><origin xyz="-0.245 -0.27 0.46"/><geometry><box size="0.49 0.02 0.24"/></geometry></collision>
    <collision name="top"><origin xyz="-0.245 0 0.57"/><geometry><box size="0.49 0.56 0.02"/></geometry></collision>
    <collision name="back"><origin xyz="-0.48 0 0.45"/><geometry><box size="0.02 0.52 0.22"/></geometry></collision>
  </link>

  <joint name="low_drawer_joint" type="prismatic">
    <parent link="low_drawer_cabinet"/>
    <child link="low_drawer"/>
    <origin xyz="0 0 0.45" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="0" upper="0.35" velocity="0.5" effort="100"/>
  </joint>

  <link name="low_drawer">
    <visual><origin xyz="-0.01 0 0"/><geometry><box size="0.02 0.5 0.2"/></geometry><material name="drawer_wood"/></visual>
    <visual><origin xyz="-0.44 0 0"/><geometry><box size="0.02 0.5 0.2"/></geometry><material name="drawer_wood"/></visual>
    <visual><origin xyz="-0.225 0.24 0"/><geometry><box size="0.41 0.02 0.2"/></geometry><material name="drawer_wood"/></visual>
    <visual><origin xyz="-0.225 -0.24 0"/><geometry><box size="0.41 0.02 0.2"/></geometry><material name="drawer_wood"/></visual>
    <visual><origin xyz="-0.225 0 -0.09"/><geometry><box size="0.41 0.46 0.02"/></geometry><material name="drawer_wood"/></visual>
    <collision name="front"><origin xyz="-0.01 0 0"/><geometry><box size="0.02 0.5 0.2"/></geometry></collision>
    <collision name="back"><origin xyz="-0.44 0 0"/><geometry><box size="0.02 0.5 0.2"/></geometry></collision>
    <collision name="left"><origin xyz="-0.225 0.24 0"/><geometry><box size="0.41 0.02 0.2"/></geometry></collision>
    <collision name="right"><origin xyz="-0.225 -0.24 0"/><geometry><box size="0.41 0.02 0.2"/></geometry></collision>
    <collision name="bottom"><origin xyz="-0.225 0 -0.09"/><geometry><box size="0.41 0.46 0.02"/></geometry></collision>
  </link>

  <joint name="low_drawer_handle_joint" type="fixed">
    <parent link="low_drawer"/>
    <child link="low_drawer_handle"/>
    <origin xyz="0.05 0 0" rpy="0 0 0"/>
  </joint>

  <link name="low_drawer_handle">
    <visual><geometry><box size="0.02 0.2 0.02"/></geometry><material name="metal"/></visual>
    <visual><origin xyz="-0.03 0.09 0"/><geometry><box size="0.04 0.02 0.02"/></geometry><material name="metal"/></visual>
    <visual><origin xyz="-0.03 -0.09 0"/><geometry><box size="0.04 0.02 0.02"/></geometry><material name="metal"/></visual>
    <collision name="bar"><geometry><box size="0.02 0.2 0.02"/></geometry></collision>
    <collision name="left_standoff"><origin xyz="-0.03 0.09 0"/><geometry><box size="0.04 0.02 0.02"/></geometry></collision>
    <collision name="right_standoff"><origin xyz="-0.03 -0.09 0"/><geometry><box size="0.04 0.02 0.02"/></geometry></collision>
  </link>
</robot>
