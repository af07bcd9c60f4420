<?xml version="1.0"?>
<!--
  narrow_door.urdf: the narrow door of the household scene (Sec. IV-D task 2 of Jiao et al. IROS 2021: "push to
  open a narrow door (1.1 times wider than the robot) and pass through"). Same structure and conventions as
  door.urdf; only the width and the panel thickness differ. Metres, radians.

  FRAMES. Root link `narrow_door_frame` (fix it to the world): origin on the floor at the centre of the opening,
  x = the door normal pointing the way the door opens (push from -x), y along the wall, z up. It fits a wall
  0.10 m thick (x in [-0.05, 0.05]); walls meet it at |y| = 0.477.

  NUMBERS
  - clear opening between the jambs 0.754 = 1.1 x 0.6851, the width of husky_ur5e.urdf over its wheels
    (husky_description: track 0.5708 + wheel width 0.1143). Panel 0.744 x 0.04 x 2.00 (0.005 side gaps,
    0.01 at the floor); jambs 0.10 x 0.10 x 2.12 at y = +-0.427; header 0.10 x 0.954 x 0.10 at z 2.02..2.12.
  - narrow_door_hinge: revolute about +z at (0.02, 0.372, 0), range [0, pi/2], 0 = closed, positive = open
    (free edge moves to +x).
  - narrow_door_handle_joint: revolute about -x at (-0.04, -0.674, 0.95) in the panel frame (0.07 m from the
    free edge, 0.95 m high, robot-side face), range [-pi/2, pi/2], positive = lever down. Lever toward +y.

  GRASP. Graspable link `narrow_door_handle`. T_grasp_ee (pose of ee_link in narrow_door_handle):
      translation (-0.07, 0.085, 0); rotation columns x_ee = +x, y_ee = +z, z_ee = -y: the hand holds the lever
      from its free end, along the lever (held from the robot's side, the wrist hits the south jamb's corner as the
      door turns), fingers close vertically; it backs off along -x of ee_link, sideways from the panel.
  Also in vkc::narrowDoorInfo() (include/vkc/scenes/catalogue.hpp).
-->
<robot name="narrow_door">
  <material name="wood"><color rgba="0.65 0.45 0.25 1"/></material>
  <material name="frame_white"><color rgba="0.9 0.9 0.88 1"/></material>
  <material name="metal"><color rgba="0.75 0.75 0.78 1"/></material>

  <link name="narrow_door_frame">
    <visual><origin xyz="0 0.427 1.06"/><geometry><box size="0.1 0.1 2.12"/></geometry><material name="frame_white"/></visual>
    <visual><origin xyz="0 -0.427 1.06"/><geometry><box size="0.1 0.1 2.12"/></geometry><material name="frame_white"/></visual>
    <visual><origin xyz="0 0 2.07"/><geometry><box size="0.1 0.954 0.1"/></geometry><material name="frame_white"/></visual>
    <collision name="left_jamb"><origin xyz="0 0.427 1.06"/><geometry><box size="0.1 0.1 2.12"/></geometry></collision>
    <collision name="right_jamb"><origin xyz="0 -0.427 1.06"/><geometry><box size="0.1 0.1 2.12"/></geometry></collision>
    <collision name="header"><origin xyz="0 0 2.07"/><geometry><box size="0.1 0.954 0.1"/></geometry></collision>
  </link>

  <joint name="narrow_door_hinge" type="revolute">
    <parent link="narrow_door_frame"/>
    <child link="narrow_door_panel"/>
    <origin xyz="0.02 0.372 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="0" upper="1.5707963267948966" velocity="1.0" effort="100"/>
  </joint>

  <link name="narrow_door_panel">
    <visual><origin xyz="-0.02 -0.372 1.01"/><geometry><box size="0.04 0.744 2.0"/></geometry><material name="wood"/></visual>
    <collision><origin xyz="-0.02 -0.372 1.01"/><geometry><box size="0.04 0.744 2.0"/></geometry></collision>
  </link>

  <joint name="narrow_door_handle_joint" type="revolute">
    <parent link="narrow_door_panel"/>
    <child link="narrow_door_handle"/>
    <origin xyz="-0.04 -0.674 0.95" rpy="0 0 0"/>
    <axis xyz="-1 0 0"/>
    <limit lower="-1.5707963267948966" upper="1.5707963267948966" velocity="1.0" effort="10"/>
  </joint>

  <link name="narrow_door_handle">
    <visual><origin xyz="-0.03 0 0" rpy="0 1.5707963267948966 0"/><geometry><cylinder radius="0.012" length="0.06"/></geometry><material name="metal"/></visual>
    <visual><origin xyz="-0.07 0.055 0"/><geometry><box size="0.02 0.13 0.02"/></geometry><material name="metal"/></visual>
    <collision name="neck"><origin xyz="-0.03 0 0" rpy="0 1.5707963267948966 0"/><geometry><cylinder radius="0.012" length="0.06"/></geometry></collision>
    <collision name="lever"><origin xyz="-0.07 0.055 0"/><geometry><box size="0.02 0.13 0.02"/></geometry></collision>
  </link>
</robot>
