<?xml version="1.0"?>
<!--
  dishwasher.urdf: a built-in dishwasher with a drop-down door and a pull-out rack, for the household scene
  (Sec. IV-D task 4 of Jiao et al. IROS 2021: "pull out a dishwasher rack ... in a confined space; the robot has
  to manipulate to its side"). Metres, radians.

  FRAMES. Root link `dishwasher_body` (fix it to the world): origin on the floor at the centre of the front
  face, x = out of the front, z up. The tub occupies x in [-0.6, 0], y in [-0.3, 0.3], z in [0, 0.85].

  NUMBERS (a standard 60 cm built-in dishwasher: 0.6 wide, 0.6 deep, 0.85 high):
  - tub: plinth block z 0..0.12, two side walls, a top and a back wall 0.02 thick (open front).
  - dishwasher_door_joint: revolute about +y along the bottom front edge (0, 0, 0.12), range [0, pi/2];
    0 = closed (vertical), pi/2 = open, lying flat at z 0.07..0.12 over x in [0, 0.72] in front of the tub.
    Scenes start it OPEN (initial value pi/2, vkc::dishwasherInfo().initial_joint_values): the rack can only
    come out over the open door, and the open door keeps the robot from standing in front of the dishwasher.
  - dishwasher_rack_joint: prismatic along +x, range [0, 0.45], 0 = pushed in; origin (-0.04, 0, 0.45):
    the upper rack, 0.5 x 0.5 with 0.12 high walls, bottom at 0.45 m.
  - rack handle: bar 0.02 x 0.20 x 0.02 at 0.04 m in front of the rack's front wall, 0.08 m above the rack bottom.

  GRASP. Graspable link `dishwasher_rack_handle` (frame at the bar centre). T_grasp_ee (pose of ee_link in
  dishwasher_rack_handle): translation (0, 0, 0); rotation columns x_ee = -y, y_ee = +z, z_ee = -x
      (matrix [[0 0 -1] [-1 0 0] [0 1 0]], rpy (pi/2, 0, -pi/2)): approach along -x, fingers close vertically.
  Also in vkc::dishwasherInfo() (include/vkc/models/catalogue.hpp).
-->
<robot name="dishwasher">
  <material name="steel"><color rgba="0.7 0.72 0.75 1"/></material>
  <material name="rack_grey"><color rgba="0.5 0.5 0.55 1"/></material>

  <link name="dishwasher_body">
    <visual><origin xyz="-0.3 0 0.06"/><geometry><box size="0.6 0.6 0.12"/></geometry><material name="steel"/></visual>
    <visual><origin xyz="-0.3 0.29 0.475"/><geometry><box size="0.6 0.02 0.71"/></geometry><material name="steel"/></visual>
    <visual><origin xyz="-0.3 -0.29 0.475"/><geometry><box size="0.6 0.02 0.71"/></geometry><material name="steel"/></visual>
    <visual><origin xyz="-0.3 0 0.84"/><geometry><box size="0.6 0.6 0.02"/></geometry><material name="steel"/></visual>
    <visual><origin xyz="-0.59 0 0.475"/><geometry><box size="0.02 0.56 0.71"/></geometry><material name="steel"/></visual>
    <collision name="plinth"><origin xyz="-0.3 0 0.06"/><geometry><box size="0.6 0.6 0.12"/></geometry></collision>
    <collision name="left_wall"><origin xyz="-0.3 0.29 0.475"/><geometry><box size="0.6 0.02 0.71"/></geometry></collision>
    <collision name="right_wall"><origin xyz="-0.3 -0.29 0.475"/><geometry><box size="0.6 0.02 0.71"/></geometry></collision>
    <collision name="top"><origin xyz="-0.3 0 0.84"/><geometry><box size="0.6 0.6 0.02"/></geometry></collision>
    <collision name="back"><origin xyz="-0.59 0 0.475"/><geometry><box size="0.02 0.56 0.71"/></geometry></collision>
  </link>

  <joint name="dishwasher_door_joint" type="revolute">
    <parent link="dishwasher_body"/>
    <child link="dishwasher_door"/>
    <origin xyz="0 0 0.12" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="1.5707963267948966" velocity="1.0" effort="100"/>
  </joint>

  <link name="dishwasher_door">
    <visual><origin xyz="0.025 0 0.36"/><geometry><box size="0.05 0.6 0.72"/></geometry><material name="steel"/></visual>
    <collision><origin xyz="0.025 0 0.36"/><geometry><box size="0.05 0.6 0.72"/></geometry></collision>
  </link>

  <joint name="dishwasher_rack_joint" type="prismatic">
    <parent link="dishwasher_body"/>
    <child link="dishwasher_rack"/>
    <origin xyz="-0.04 0 0.45" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="0" upper="0.45" velocity="0.5" effort="50"/>
  </joint>

  <link name="dishwasher_rack">
    <visual><origin xyz="-0.25 0 0.01"/><geometry><box size="0.5 0.5 0.02"/></geometry><material name="rack_grey"/></visual>
    <visual><origin xyz="-0.01 0 0.06"/><geometry><box size="0.02 0.5 0.12"/></geometry><material name="rack_grey"/></visual>
    <visual><origin xyz="-0.49 0 0.06"/><geometry><box size="0.02 0.5 0.12"/></geometry><material name="rack_grey"/></visual>
    <visual><origin xyz="-0.25 0.24 0.06"/><geometry><box size="0.46 0.02 0.12"/></geometry><material name="rack_grey"/></visual>
    <visual><origin xyz="-0.25 -0.24 0.06"/><geometry><box size="0.46 0.02 0.12"/></geometry><material name="rack_grey"/></visual>
    <collision name="bottom"><origin xyz="-0.25 0 0.01"/><geometry><box size="0.5 0.5 0.02"/></geometry></collision>
    <collision name="front"><origin xyz="-0.01 0 0.06"/><geometry><box size="0.02 0.5 0.12"/></geometry></collision>
    <collision name="back"><origin xyz="-0.49 0 0.06"/><geometry><box size="0.02 0.5 0.12"/></geometry></collision>
    <collision name="left"><origin xyz="-0.25 0.24 0.06"/><geometry><box size="0.46 0.02 0.12"/></geometry></collision>
    <collision name="right"><origin xyz="-0.25 -0.24 0.06"/><geometry><box size="0.46 0.02 0.12"/></geometry></collision>
  </link>

  <joint name="dishwasher_rack_handle_joint" type="fixed">
    <parent link="dishwasher_rack"/>
    <child link="dishwasher_rack_handle"/>
    <origin xyz="0.04 0 0.08" rpy="0 0 0"/>
  </joint>

  <link name="dishwasher_rack_handle">
    <visual><geometry><box size="0.02 0.2 0.02"/></geometry><material name="rack_grey"/></visual>
    <visual><origin xyz="-0.025 0.09 0"/><geometry><box size="0.03 0.02 0.02"/></geometry><material name="rack_grey"/></visual>
    <visual><origin xyz="-0.025 -0.09 0"/><geometry><box size="0.03 0.02 0.02"/></geometry><material name="rack_grey"/></visual>
    <collision name="bar"><geometry><box size="0.02 0.2 0.02"/></geometry></collision>
    <collision name="left_standoff"><origin xyz="-0.025 0.09 0"/><geometry><box size="0.03 0.02 0.02"/></geometry></collision>
    <collision name="right_standoff"><origin xyz="-0.025 -0.09 0"/><geometry><box size="0.03 0.02 0.02"/></geometry></collision>
  </link>
</robot>
