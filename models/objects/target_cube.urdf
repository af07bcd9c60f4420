<?xml version="1.0"?>
<!--
  target_cube.urdf: the red target cube of Sec. IV-B of Jiao et al. IROS 2021 (touched with the stick's tip),
  also the object picked from the coffee table and placed on the dining table in Sec. IV-D task 1.
  A free rigid body: no joints. Metres, radians.

  FRAMES. Root link `target_cube`: origin at the cube's centre.
  NUMBERS (experiments.md: edge 0.1-0.2): edge 0.1, so that the 0.12 m gripper can hold it.

  GRASP. Graspable link `target_cube`. T_grasp_ee (pose of ee_link in target_cube): translation (0, 0, 0.02);
      rotation columns x_ee = +y, y_ee = +x, z_ee = -z (matrix [[0 1 0] [1 0 0] [0 0 -1]], rpy (pi, 0, pi/2)):
      a top grasp (approach along -z), the fingers close along x; the palm clears the top face by 0.01.
  Also in vkc::targetCubeInfo() (include/vkc/models/catalogue.hpp).
-->
<robot name="target_cube">
  <material name="red"><color rgba="0.9 0.1 0.1 1"/></material>
  <link name="target_cube">
    <visual><geometry><box size="0.1 0.1 0.1"/></geometry><material name="red"/></visual>
    <collision><geometry><box size="0.1 0.1 0.1"/></geometry></collision>
  </link>
</robot>
