<?xml version="1.0"?>
<!--
  cabinet.urdf: a tall cabinet (wardrobe) with one large hinged door, for the household scene (Sec. IV-D task 6
  of Jiao et al. IROS 2021: "pull to open a cabinet ... since the cabinet has a larger door size, the chair in
  the environment will block the robot's movement"). Metres, radians.

  FRAMES. Root link `cabinet_body` (fix it to the world): origin on the floor at the centre of the front face,
  x = out of the front, z up. The body occupies x in [-0.6, 0], y in [-0.45, 0.45], z in [0, 1.9].

  NUMBERS (experiments.md, authors' values: height 1.9, door revolute about z over a quarter turn; width and
  depth chosen: 0.9 wide so that the door is large, 0.6 deep):
  - body: one solid box 0.6 x 0.9 x 1.9 (nothing is planned inside it).
  - cabinet_door_joint: revolute about -z at (0, -0.45, 0) (the front edge on the -y side), range [0, pi/2];
    0 = closed, positive = open (the free edge at y = +0.45 swings out to +x). The authors used [-pi/2, 0];
    vkc's objects all open in the positive direction.
  - door panel 0.03 x 0.90 x 1.88 (z 0.01..1.89) in front of the body; its sweep is a quarter disc of radius
    0.90 about the hinge.
  - handle: vertical bar 0.02 x 0.02 x 0.30 centred 0.08 m out from the hinge plane (0.05 m in front of the door
    face), 0.82 m from the hinge along +y (0.08 from the free edge), 1.0 m high, on two standoffs.

  GRASP. Graspable link `cabinet_handle` (frame at the bar centre). T_grasp_ee (pose of ee_link in
  cabinet_handle): translation (0, 0, 0); rotation columns x_ee = +z, y_ee = +y, z_ee = -x
      (matrix [[0 0 -1] [0 1 0] [1 0 0]], rpy (0, -pi/2, 0)): the hand approaches along -x (toward the door),
      the fingers close horizontally around the vertical bar.
  Also in vkc::cabinetInfo() (include/vkc/models/catalogue.hpp).
-->
<robot name="cabinet">
  <material name="cabinet_wood"><color rgba="0.55 0.4 0.3 1"/></material>
  <material name="door_wood"><color rgba="0.62 0.47 0.35 1"/></material>
  <material name="metal"><color rgba="0.75 0.75 0.78 1"/></material>

  <link name="cabinet_body">
    <visual><origin xyz="-0.3 0 0.95"/><geometry><box size="0.6 0.9 1.9"/></geometry><material name="cabinet_wood"/></visual>
    <collision><origin xyz="-0.3 0 0.95"/><geometry><box size="0.6 0.9 1.9"/></geometry></collision>
  </link>

  <joint name="cabinet_door_joint" type="revolute">
    <parent link="cabinet_body"/>
    <child link="cabinet_door"/>
    <origin xyz="0 -0.45 0" rpy="0 0 0"/>
    <axis xyz="0 0 -1"/>
    <limit lower="0" upper="1.5707963267948966" velocity="1.0" effort="100"/>
  </joint>

  <link name="cabinet_door">
    <visual><origin xyz="0.015 0.45 0.95"/><geometry><box size="0.03 0.9 1.88"/></geometry><material name="door_wood"/></visual>
    <collision><origin xyz="0.015 0.45 0.95"/><geometry><box size="0.03 0.9 1.88"/></geometry></collision>
  </link>

  <joint name="cabinet_handle_joint" type="fixed">
    <parent link="cabinet_door"/>
    <child link="cabinet_handle"/>
    <origin xyz="0.08 0.82 1.0" rpy="0 0 0"/>
  </joint>

  <link name="cabinet_handle">
    <visual><geometry><box size="0.02 0.02 0.3"/></geometry><material name="metal"/></visual>
    <visual><origin xyz="-0.03 0 0.13"/><geometry><box size="0.04 0.02 0.02"/></geometry><material name="metal"/></visual>
    <visual><origin xyz="-0.03 0 -0.13"/><geometry><box size="0.04 0.02 0.02"/></geometry><material name="metal"/></visual>
    <collision name="bar"><geometry><box size="0.02 0.02 0.3"/></geometry></collision>
    <collision name="upper_standoff"><origin xyz="-0.03 0 0.13"/><geometry><box size="0.04 0.02 0.02"/></geometry></collision>
    <collision name="lower_standoff"><origin xyz="-0.03 0 -0.13"/><geometry><box size="0.04 0.02 0.02"/></geometry></collision>
  </link>
</robot>
