<?xml version="1.0"?>
<!--
  door.urdf: a hinged door with a lever handle in its frame (Sec. IV-C of Jiao et al. IROS 2021, task "turn the
  knob and push the door open": two revolute joints).  Metres, radians.

  FRAMES. Root link `door_frame` (fix it to the world): origin on the floor at the centre of the opening, x = the
  door's normal pointing the way the door opens (the robot pushes from the -x side), y along the wall, z up.
  The frame fits a wall 0.10 m thick (x in [-0.05, 0.05]); walls meet it at |y| = 0.65.

  NUMBERS (sources: experiments.md "authors' values" - width 1.1-1.3, height 1.9-2.06, panel 0.05-0.1 thick,
  handle at 0.9-0.95 m; common interior-door practice for the rest):
  - clear opening between the jambs 1.10; panel 1.09 x 0.05 x 2.00 (0.005 gaps at the sides, 0.01 at the floor);
    jambs 0.10 x 0.10 x 2.12 at y = +-0.60; header 0.10 x 1.30 x 0.10 at z 2.02..2.12.
  - door_hinge: revolute about +z at (0.025, 0.545, 0) (the +x face of the panel's hinge edge), range [0, pi/2];
    0 = closed, positive = open (the free edge moves to +x). The panel clears the jamb for every angle.
  - door_handle_joint: revolute about -x (the door normal, pointing at the robot) at (-0.05, -1.01, 0.95) in the
    panel frame, i.e. 0.08 m from the free edge at 0.95 m height on the robot-side face; range [-pi/2, pi/2],
    positive = lever pressed down (unlatch). The lever points from the spindle toward the hinge (+y).
  - lever: neck cylinder r 0.012 x 0.06, lever bar 0.02 x 0.13 x 0.02 at 0.06..0.08 from the panel face.

  LATCH (URDF has no element for it; declared in vkc::doorInfo().latches, see include/vkc/planning/latch.hpp):
  "door_latch": door_hinge may leave its closed value 0 by at most 0.01 rad (play) only while door_handle_joint
  is pressed down past 0.5 rad (direction +1: open when the lever >= 0.5). Convention for vkc objects: a latch
  couples a "latched" joint and a "key" joint of one object, both named in the object's own joint names.

  GRASP. Graspable link `door_handle`. T_grasp_ee (pose of the robot's ee_link in door_handle):
      translation (-0.07, 0.07, 0): on the lever, 0.07 m from the spindle;
      rotation columns x_ee = +y, y_ee = +z, z_ee = +x  (matrix [[0 0 1] [1 0 0] [0 1 0]], rpy (pi/2, 0, pi/2)):
      the hand approaches along +x (toward the door), the fingers close vertically around the lever.
  Also in vkc::doorInfo() (include/vkc/models/catalogue.hpp).
-->
<robot name="door">
  <material name="wood"><color rgba="0.65 0.45 0.25 1"/></material>
  <material name="frame_white"><color rgba="0.9 0.9 0.88 1"/></material>
  <material name="metal"><color rgba="0.75 0.75 0.78 1"/></material>

  <link name="door_frame">
    <visual><origin xyz="0 0.60 1.06"/><geometry><box size="0.1 0.1 2.12"/></geometry><material name="frame_white"/></visual>
    <visual><origin xyz="0 -0.60 1.06"/><geometry><box size="0.1 0.1 2.12"/></geometry><material name="frame_white"/></visual>
    <visual><origin xyz="0 0 2.07"/><geometry><box size="0.1 1.3 0.1"/></geometry><material name="frame_white"/></visual>
    <collision name="left_jamb"><origin xyz="0 0.60 1.06"/><geometry><box size="0.1 0.1 2.12"/></geometry></collision>
    <collision name="right_jamb"><origin xyz="0 -0.60 1.06"/><geometry><box size="0.1 0.1 2.12"/></geometry></collision>
    <collision name="header"><origin xyz="0 0 2.07"/><geometry><box size="0.1 1.3 0.1"/></geometry></collision>
  </link>

  <joint name="door_hinge" type="revolute">
    <parent link="door_frame"/>
    <child link="door_panel"/>
    <origin xyz="0.025 0.545 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="0" upper="1.5707963267948966" velocity="1.0" effort="100"/>
  </joint>

  <link name="door_panel">
    <visual><origin xyz="-0.025 -0.545 1.01"/><geometry><box size="0.05 1.09 2.0"/></geometry><material name="wood"/></visual>
    <collision><origin xyz="-0.025 -0.545 1.01"/><geometry><box size="0.05 1.09 2.0"/></geometry></collision>
  </link>

  <joint name="door_handle_joint" type="revolute">
    <parent link="door_panel"/>
    <child link="door_handle"/>
    <origin xyz="-0.05 -1.01 0.95" rpy="0 0 0"/>
    <axis xyz="-1 0 0"/>
    <limit lower="-1.5707963267948966" upper="1.5707963267948966" velocity="1.0" effort="10"/>
  </joint>

  <link name="door_handle">
    <visual><origin xyz="-0.03 0 0" rpy="0 1.5707963267948966 0"/><geometry><cylinder radius="0.012" length="0.06"/></geometry><material name="metal"/></visual>
    <visual><origin xyz="-0.07 0.055 0"/><geometry><box size="0.02 0.13 0.02"/></geometry><material name="metal"/></visual>
    <collision name="neck"><origin xyz="-0.03 0 0" rpy="0 1.5707963267948966 0"/><geometry><cylinder radius="0.012" length="0.06"/></geometry></collision>
    <collision name="lever"><origin xyz="-0.07 0.055 0"/><geometry><box size="0.02 0.13 0.02"/></geometry></collision>
  </link>
</robot>
