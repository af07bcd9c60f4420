<?xml version="1.0"?>
<!--
  fridge.urdf: an under-counter refrigerator with one door that opens a half turn, for the household scene
  (Sec. IV-D task 5 of Jiao et al. IROS 2021: "pull to open a refrigerator"). Metres, radians.

  FRAMES. Root link `fridge_body` (fix it to the world): origin on the floor at the centre of the body's front
  face, x = out of the front, z up. Body x in [-0.74, 0], y in [-0.3, 0.3], z in [0, 1.0]; the closed door adds
  x in [0, 0.06] (total depth 0.8).

  NUMBERS (experiments.md, authors' values: height 1.0, width 0.6, depth 0.8, door [0, pi]):
  - body: solid box 0.74 x 0.6 x 1.0.
  - fridge_door_joint: revolute about -z at (0, -0.3, 0) (the front edge on the -y side), range [0, pi];
    0 = closed, positive = open (the free edge at y = +0.3 swings out to +x; at pi the door lies flat beside the
    body's -y side, on y in [-0.9, -0.3]).
  - door panel 0.06 x 0.6 x 0.98 (z 0.01..0.99).
  - handle: vertical bar 0.02 x 0.02 x 0.25, 0.05 m in front of the door face, 0.54 m from the hinge, at 0.75 m.

  GRASP. Graspable link `fridge_handle` (frame at the bar centre). T_grasp_ee (pose of ee_link in fridge_handle):
      translation (0, 0, 0); rotation columns x_ee = +z, y_ee = +y, z_ee = -x
      (matrix [[0 0 -1] [0 1 0] [1 0 0]], rpy (0, -pi/2, 0)): approach along -x, fingers close horizontally.
  Also in vkc::fridgeInfo() (include/vkc/models/catalogue.hpp).
-->
<robot name="fridge">
  <material name="fridge_white"><color rgba="0.93 0.93 0.95 1"/></material>
  <material name="metal"><color rgba="0.6 0.6 0.62 1"/></material>

  <link name="fridge_body">
    <visual><origin xyz="-0.37 0 0.5"/><geometry><box size="0.74 0.6 1.0"/></geometry><material name="fridge_white"/></visual>
    <collision><origin xyz="-0.37 0 0.5"/><geometry><box size="0.74 0.6 1.0"/></geometry></collision>
  </link>

  <joint name="fridge_door_joint" type="revolute">
    <parent link="fridge_body"/>
    <child link="fridge_door"/>
    <origin xyz="0 -0.3 0" rpy="0 0 0"/>
    <axis xyz="0 0 -1"/>
    <limit lower="0" upper="3.141592653589793" velocity="1.0" effort="100"/>
  </joint>

  <link name="fridge_door">
    <visual><origin xyz="0.03 0.3 0.5"/><geometry><box size="0.06 0.6 0.98"/></geometry><material name="fridge_white"/></visual>
    <collision><origin xyz="0.03 0.3 0.5"/><geometry><box size="0.06 0.6 0.98"/></geometry></collision>
  </link>

  <joint name="fridge_handle_joint" type="fixed">
    <parent link="fridge_door"/>
    <child link="fridge_handle"/>
    <origin xyz="0.11 0.54 0.75" rpy="0 0 0"/>
  </joint>

  <link name="fridge_handle">
    <visual><geometry><box size="0.02 0.02 0.25"/></geometry><material name="metal"/></visual>
    <visual><origin xyz="-0.03 0 0.1"/><geometry><box size="0.04 0.02 0.02"/></geometry><material name="metal"/></visual>
    <visual><origin xyz="-0.03 0 -0.1"/><geometry><box size="0.04 0.02 0.02"/></geometry><material name="metal"/></visual>
    <collision name="bar"><geometry><box size="0.02 0.02 0.25"/></geometry></collision>
    <collision name="upper_standoff"><origin xyz="-0.03 0 0.1"/><geometry><box size="0.04 0.02 0.02"/></geometry></collision>
    <collision name="lower_standoff"><origin xyz="-0.03 0 -0.1"/><geometry><box size="0.04 0.02 0.02"/></geometry></collision>
  </link>
</robot>
