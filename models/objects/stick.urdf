<?xml version="1.0"?>
<!--
  stick.urdf: the rigid stick (a tool) of Sec. IV-B of Jiao et al. IROS 2021: "pick up the rigid stick and use
  it to reach a target indicated by the red cube". A free rigid body: no joints. Metres, radians.

  FRAMES. Root link `stick` (fix it to the world where it lies; the planner detaches it from the world and
  attaches it to the hand): origin at the stick's centre, the long axis along y.
  `stick_tip`: fixed frame at the +y end face centre, (0, 0.4, 0), axes as `stick`: the point that must touch
  the target.

  NUMBERS (experiments.md, authors' values: box 0.1 x L x 0.1 with L 0.5-1.0): box 0.1 x 0.8 x 0.1.

  GRASP. Graspable link `stick`, held 0.1 m from its -y end (0.7 m behind the tip).
  T_grasp_ee (pose of ee_link in stick): translation (0, -0.3, 0.02);
      rotation columns x_ee = +y, y_ee = +x, z_ee = -z (matrix [[0 1 0] [1 0 0] [0 0 -1]], rpy (pi, 0, pi/2)):
      a top grasp when the stick lies flat (approach along -z), the fingers close across its 0.1 m width (the
      gripper opens 0.12 m); ee_link is 0.02 above the centre so that the palm clears the top face by 0.01.
  Also in vkc::stickInfo() (include/vkc/models/catalogue.hpp).
-->
<robot name="stick">
  <material name="stick_blue"><color rgba="0.2 0.35 0.8 1"/></material>
  <link name="stick">
    <visual><geometry><box size="0.1 0.8 0.1"/></geometry><material name="stick_blue"/></visual>
    <collision><geometry><box size="0.1 0.8 0.1"/></geometry></collision>
  </link>
  <joint name="stick_tip_joint" type="fixed">
    <parent link="stick"/>
    <child link="stick_tip"/>
    <origin xyz="0 0.4 0" rpy="0 0 0"/>
  </joint>
  <link name="stick_tip"/>
</robot>
