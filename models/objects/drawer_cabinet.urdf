<?xml version="1.0"?>
<!--
  drawer_cabinet.urdf: a cabinet with one large drawer at 0.9 m (Sec. IV-C of Jiao et al. IROS 2021, task "pull
  a drawer open": one prismatic joint). Metres, radians.

  FRAMES. Root link `drawer_cabinet` (fix it to the world): origin on the floor at the centre of the cabinet's
  front face, x = out of the front (the way the drawer pulls out), z up. The cabinet occupies
  x in [-1.04, 0], y in [-0.33, 0.33], z in [0, 1.08].

  NUMBERS (experiments.md, authors' values: drawer box 1.0 x 0.6 x 0.3 with 0.02 walls, prismatic [0, 0.8],
  drawer at height 0.9; the cabinet is sized around it with 0.01 m clearances):
  - drawer_joint: prismatic along +x, range [0, 0.8], 0 = closed (front flush with the cabinet front),
    origin (0, 0, 0.9): the drawer frame is the centre of its front face.
  - drawer: 1.0 deep x 0.6 wide x 0.3 high (z 0.75..1.05 when placed), walls and bottom 0.02 (5 boxes).
  - cabinet: solid block under the drawer (z 0..0.74), two side panels, top and back panels 0.02 (5 boxes).
  - handle: bar 0.02 x 0.20 x 0.02 standing 0.05 m in front of the drawer front (centre), on two standoffs.

  GRASP. Graspable link `drawer_handle` (frame at the bar's centre, 0.05 m in front of the drawer front, at
  0.9 m). T_grasp_ee (pose of ee_link in drawer_handle): translation (0, 0, 0);
      rotation columns x_ee = -y, y_ee = +z, z_ee = -x (matrix [[0 0 -1] [-1 0 0] [0 1 0]], rpy (pi/2, 0, -pi/2)):
      the hand approaches along -x (toward the drawer), the fingers close vertically around the bar.
  Also in vkc::drawerCabinetInfo() (include/vkc/models/catalogue.hpp).
-->
<robot name="drawer_cabinet">
  <material name="cabinet_wood"><color rgba="0.8 0.7 0.55 1"/></material>
  <material name="drawer_wood"><color rgba="0.7 0.55 0.4 1"/></material>
  <material name="metal"><color rgba="0.75 0.75 0.78 1"/></material>

  <link name="drawer_cabinet">
    <visual><origin xyz="-0.52 0 0.37"/><geometry><box size="1.04 0.66 0.74"/></geometry><material name="cabinet_wood"/></visual>
    <visual><origin xyz="-0.52 0.32 0.91"/><geometry><box size="1.04 0.02 0.34"/></geometry><material name="cabinet_wood"/></visual>
    <visual><origin xyz="-0.52 -0.32 0.91"/><geometry><box size="1.04 0.02 0.34"/></geometry><material name="cabinet_wood"/></visual>
    <visual><origin xyz="-0.52 0 1.07"/><geometry><box size="1.04 0.66 0.02"/></geometry><material name="cabinet_wood"/></visual>
    <visual><origin xyz="-1.03 0 0.9"/><geometry><box size="0.02 0.62 0.32"/></geometry><material name="cabinet_wood"/></visual>
    <collision name="base"><origin xyz="-0.52 0 0.37"/><geometry><box size="1.04 0.66 0.74"/></geometry></collision>
    <collision name="left_side"><origin xyz="-0.52 0.32 0.91"/><geometry><box size="1.04 0.02 0.34"/></geometry></collision>
    <collision name="right_side"><origin xyz="-0.52 -0.32 0.91"/><geometry><box size="1.04 0.02 0.34"/></geometry></collision>
    <collision name="top"><origin xyz="-0.52 0 1.07"/><geometry><box size="1.04 0.66 0.02"/></geometry></collision>
    <collision name="back"><origin xyz="-1.03 0 0.9"/><geometry><box size="0.02 0.62 0.32"/></geometry></collision>
  </link>

  <joint name="drawer_joint" type="prismatic">
    <parent link="drawer_cabinet"/>
    <child link="drawer"/>
    <origin xyz="0 0 0.9" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="0" upper="0.8" velocity="0.5" effort="100"/>
  </joint>

  <link name="drawer">
    <visual><origin xyz="-0.01 0 0"/><geometry><box size="0.02 0.6 0.3"/></geometry><material name="drawer_wood"/></visual>
    <visual><origin xyz="-0.99 0 0"/><geometry><box size="0.02 0.6 0.3"/></geometry><material name="drawer_wood"/></visual>
    <visual><origin xyz="-0.5 0.29 0"/><geometry><box size="0.96 0.02 0.3"/></geometry><material name="drawer_wood"/></visual>
    <visual><origin xyz="-0.5 -0.29 0"/><geometry><box size="0.96 0.02 0.3"/></geometry><material name="drawer_wood"/></visual>
    <visual><origin xyz="-0.5 0 -0.14"/><geometry><box size="0.96 0.56 0.02"/></geometry><material name="drawer_wood"/></visual>
    <collision name="front"><origin xyz="-0.01 0 0"/><geometry><box size="0.02 0.6 0.3"/></geometry></collision>
    <collision name="back"><origin xyz="-0.99 0 0"/><geometry><box size="0.02 0.6 0.3"/></geometry></collision>
    <collision name="left"><origin xyz="-0.5 0.29 0"/><geometry><box size="0.96 0.02 0.3"/></geometry></collision>
    <collision name="right"><origin xyz="-0.5 -0.29 0"/><geometry><box size="0.96 0.02 0.3"/></geometry></collision>
    <collision name="bottom"><origin xyz="-0.5 0 -0.14"/><geometry><box size="0.96 0.56 0.02"/></geometry></collision>
  </link>

  <joint name="drawer_handle_joint" type="fixed">
    <parent link="drawer"/>
    <child link="drawer_handle"/>
    <origin xyz="0.05 0 0" rpy="0 0 0"/>
  </joint>

  <link name="drawer_handle">
    <visual><geometry><box size="0.02 0.2 0.02"/></geometry><material name="metal"/></visual>
    <visual><origin xyz="-0.03 0.09 0"/><geometry><box size="0.04 0.02 0.02"/></geometry><material name="metal"/></visual>
    <visual><origin xyz="-0.03 -0.09 0"/><geometry><box size="0.04 0.02 0.02"/></geometry><material name="metal"/></visual>
    <collision name="bar"><geometry><box size="0.02 0.2 0.02"/></geometry></collision>
    <collision name="left_standoff"><origin xyz="-0.03 0.09 0"/><geometry><box size="0.04 0.02 0.02"/></geometry></collision>
    <collision name="right_standoff"><origin xyz="-0.03 -0.09 0"/><geometry><box size="0.04 0.02 0.02"/></geometry></collision>
  </link>
</robot>
