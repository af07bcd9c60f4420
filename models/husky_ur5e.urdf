<?xml version="1.0"?>
<!--
  husky_ur5e.urdf: a Universal Robots UR5e arm on a Clearpath Husky A200, with a simple two-finger gripper.
  The robot of Sec. IV-A of Jiao et al., "Consolidating Kinematic Models to Promote Coordinated Mobile
  Manipulations", IROS 2021. Metres and radians throughout.

  ROOT AND FRAMES
  - Root link `base_link`: the Husky's base_link of husky_description, at wheel-axle height, 0.13228 m above the
    floor (= wheel radius 0.1651 - wheel_vertical_offset 0.03282 of husky_description), x forward, z up.
    The planner adds the virtual base (world -> x prismatic -> y prismatic -> yaw revolute -> base_link) and must
    put base_link at z = 0.13228 above the floor.
  - `ur_base_link`: the UR5e base frame (UR's DH frame 0, z up along the shoulder-pan axis), mounted at
    (0, 0, 0.245) in base_link on the top plate, yawed by pi (as in the authors' model) so that the arm at q = 0
    reaches along +x of base_link (forward).
  - `tool0`: the UR5e tool flange (UR's DH frame 6, z out of the flange), the ROS-Industrial convention.
  - `ee_link`: the grasp point of the gripper (the centre between the finger pads), 0.12 m along tool0's z,
    same orientation as tool0: z = approach direction, y = finger closing direction. All grasp transforms in
    vkc's catalogue (include/vkc/models/catalogue.hpp) give the pose of ee_link in the object's grasp link.

  UR5e KINEMATICS (UR's published DH parameters, "DH parameters for calculations of kinematics and dynamics",
  universal-robots.com support article for the e-Series)
      d1 = 0.1625, a2 = -0.425, a3 = -0.3922, d4 = 0.1333, d5 = 0.0997, d6 = 0.0996,
      alpha = (pi/2, 0, 0, pi/2, -pi/2, 0), all other a_i, d_i zero.
  Standard DH: T_{i-1,i}(theta_i) = Rz(theta_i) Tz(d_i) Tx(a_i) Rx(alpha_i). Since Rz and Tz commute, the
  chain equals  Tz(d1) Rz(th1) [Tx(a1) Rx(al1) Tz(d2)] Rz(th2) ... [Tx(a5) Rx(al5) Tz(d6)] Rz(th6) [Tx(a6) Rx(al6)],
  so joint i (axis z) has the URDF origin  Tx(a_{i-1}) Rx(alpha_{i-1}) Tz(d_i)
      = xyz (a_{i-1}, -d_i sin(alpha_{i-1}), d_i cos(alpha_{i-1})), rpy (alpha_{i-1}, 0, 0)
  (with a_0 = alpha_0 = 0), the link frame of joint i sits ON joint i's axis, and tool0 = DH frame 6 is the
  wrist_3 link frame itself (a6 = alpha6 = 0). Every joint angle equals UR's DH theta_i (no offsets).
  tests/models/test_husky_ur5e.cpp checks FK against the DH product at several configurations.

  UR5e LIMITS
  - Position: the hardware allows +-2 pi on every joint. Following the authors' planning setup we use +-pi on
    shoulder_pan, shoulder_lift, elbow, wrist_1, wrist_2 and +-2 pi on wrist_3 only (it spins freely for tools).
  - Velocity: 3.14 rad/s for shoulder_pan/shoulder_lift/elbow, 6.28 rad/s for wrist_1/2/3 (the authors' values,
    from ROS-Industrial ur_description's UR5 limits; the UR5e datasheet lists 180 deg/s for all joints).
  - Effort: 150 N m (size-3 joints), 28 N m (wrists), from ur_description's UR5e config (kept for reference).

  UR5e COLLISION PRIMITIVES (hand-sized from the UR5e technical drawing: base/shoulder/elbow housings about
  0.15 m in diameter, wrist housings about 0.09 m, upper-arm tube laterally offset 0.138 m from the base axis
  plane and the forearm tube 0.007 m (ur_description's shoulder_offset 0.138 / elbow_offset 0.131), upper arm
  0.425 m and forearm 0.3922 m between joint axes). Each housing is a cylinder about its own joint axis and sits
  on the link that turns about it, so it is exact under that joint's rotation.

  HUSKY A200 (husky_description, Clearpath's public ROS package; Husky A200 datasheet)
  - Wheelbase 0.512, track 0.5708 (wheel centres at y = +-0.2854), wheel radius 0.1651, wheel width 0.1143,
    axle 0.03282 above base_link. Datasheet: 0.990 x 0.670 x 0.390 m outside, ground clearance 0.13 m.
  - Collision: a chassis box 0.99 x 0.43 x 0.245 from base_link z = 0 (0.132 m above the floor, the ground
    clearance) to z = 0.245 (the top plate the arm stands on), bumpers included in its length; and one box per
    side enclosing both wheels: 0.842 (= wheelbase + 2 r) x 0.1143 x 0.3302 centred on the axle, so the robot is
    0.6851 m wide over the wheels (datasheet 0.67) and the wheel boxes touch the floor (do not add a floor
    obstacle, or allow base_link against it).

  GRIPPER (a generic parallel gripper of the size of a Robotiq 2F-140, fingers fixed open)
  - palm box 0.07 x 0.16 x 0.08 on the flange; two finger boxes 0.03 x 0.02 x 0.07 from z = 0.08 to 0.15,
    inner faces at y = +-0.06 (0.12 m opening: wider than the 0.1 m stick); ee_link at z = 0.12.

  COLLISION BUDGET: 15 primitives (3 Husky, 9 arm, 3 gripper). Link pairs that touch by construction (every
  parent/child pair) are listed in vkc::huskyUr5eInfo().disabled_collision_pairs.
-->
<robot name="husky_ur5e">

  <material name="husky_yellow"><color rgba="0.95 0.75 0.05 1"/></material>
  <material name="dark_grey"><color rgba="0.2 0.2 0.2 1"/></material>
  <material name="ur_blue"><color rgba="0.45 0.6 0.8 1"/></material>
  <material name="ur_grey"><color rgba="0.7 0.7 0.7 1"/></material>

  <!-- ===================================================================== Husky A200 -->
  <link name="base_link">
    <visual name="chassis">
      <origin xyz="0 0 0.1225" rpy="0 0 0"/>
      <geometry><box size="0.99 0.43 0.245"/></geometry>
      <material name="husky_yellow"/>
    </visual>
    <visual name="left_wheels">
      <origin xyz="0 0.2854 0.03282" rpy="0 0 0"/>
      <geometry><box size="0.8422 0.1143 0.3302"/></geometry>
      <material name="dark_grey"/>
    </visual>
    <visual name="right_wheels">
      <origin xyz="0 -0.2854 0.03282" rpy="0 0 0"/>
      <geometry><box size="0.8422 0.1143 0.3302"/></geometry>
      <material name="dark_grey"/>
    </visual>
    <collision name="chassis">
      <origin xyz="0 0 0.1225" rpy="0 0 0"/>
      <geometry><box size="0.99 0.43 0.245"/></geometry>
    </collision>
    <collision name="left_wheels">
      <origin xyz="0 0.2854 0.03282" rpy="0 0 0"/>
      <geometry><box size="0.8422 0.1143 0.3302"/></geometry>
    </collision>
    <collision name="right_wheels">
      <origin xyz="0 -0.2854 0.03282" rpy="0 0 0"/>
      <geometry><box size="0.8422 0.1143 0.3302"/></geometry>
    </collision>
  </link>

  <!-- ===================================================================== UR5e -->
  <joint name="arm_mount_joint" type="fixed">
    <parent link="base_link"/>
    <child link="ur_base_link"/>
    <origin xyz="0 0 0.245" rpy="0 0 3.141592653589793"/>
  </joint>

  <!-- UR5e base: cylinder r 0.075 from the plate up to 0.08 (the shoulder housing starts above it). -->
  <link name="ur_base_link">
    <visual>
      <origin xyz="0 0 0.04" rpy="0 0 0"/>
      <geometry><cylinder radius="0.075" length="0.08"/></geometry>
      <material name="ur_grey"/>
    </visual>
    <collision>
      <origin xyz="0 0 0.04" rpy="0 0 0"/>
      <geometry><cylinder radius="0.075" length="0.08"/></geometry>
    </collision>
  </link>

  <!-- joint 1: Tz(d1) -->
  <joint name="shoulder_pan_joint" type="revolute">
    <parent link="ur_base_link"/>
    <child link="shoulder_link"/>
    <origin xyz="0 0 0.1625" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.141592653589793" upper="3.141592653589793" velocity="3.14" effort="150"/>
  </joint>

  <!-- shoulder: housing about the pan axis (frame on the shoulder-lift axis, 0.1625 above the base) -->
  <link name="shoulder_link">
    <visual>
      <origin xyz="0 0 -0.00625" rpy="0 0 0"/>
      <geometry><cylinder radius="0.075" length="0.1625"/></geometry>
      <material name="ur_blue"/>
    </visual>
    <collision>
      <origin xyz="0 0 -0.00625" rpy="0 0 0"/>
      <geometry><cylinder radius="0.075" length="0.1625"/></geometry>
    </collision>
  </link>

  <!-- joint 2: Tx(a1) Rx(alpha1) Tz(d2) = Rx(pi/2) -->
  <joint name="shoulder_lift_joint" type="revolute">
    <parent link="shoulder_link"/>
    <child link="upper_arm_link"/>
    <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.141592653589793" upper="3.141592653589793" velocity="3.14" effort="150"/>
  </joint>

  <!-- upper arm: shoulder-lift housing about z (lateral 0.08..0.20) and the tube along -x at lateral 0.138 -->
  <link name="upper_arm_link">
    <visual>
      <origin xyz="0 0 0.14" rpy="0 0 0"/>
      <geometry><cylinder radius="0.075" length="0.12"/></geometry>
      <material name="ur_grey"/>
    </visual>
    <visual>
      <origin xyz="-0.2125 0 0.138" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.06" length="0.425"/></geometry>
      <material name="ur_blue"/>
    </visual>
    <collision name="shoulder_housing">
      <origin xyz="0 0 0.14" rpy="0 0 0"/>
      <geometry><cylinder radius="0.075" length="0.12"/></geometry>
    </collision>
    <collision name="upper_arm_tube">
      <origin xyz="-0.2125 0 0.138" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.06" length="0.425"/></geometry>
    </collision>
  </link>

  <!-- joint 3: Tx(a2) -->
  <joint name="elbow_joint" type="revolute">
    <parent link="upper_arm_link"/>
    <child link="forearm_link"/>
    <origin xyz="-0.425 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.141592653589793" upper="3.141592653589793" velocity="3.14" effort="150"/>
  </joint>

  <!-- forearm: elbow housing about z (lateral -0.045..0.20) and the tube along -x at lateral 0.007 -->
  <link name="forearm_link">
    <visual>
      <origin xyz="0 0 0.0775" rpy="0 0 0"/>
      <geometry><cylinder radius="0.065" length="0.245"/></geometry>
      <material name="ur_grey"/>
    </visual>
    <visual>
      <origin xyz="-0.1961 0 0.007" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.05" length="0.3922"/></geometry>
      <material name="ur_blue"/>
    </visual>
    <collision name="elbow_housing">
      <origin xyz="0 0 0.0775" rpy="0 0 0"/>
      <geometry><cylinder radius="0.065" length="0.245"/></geometry>
    </collision>
    <collision name="forearm_tube">
      <origin xyz="-0.1961 0 0.007" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.05" length="0.3922"/></geometry>
    </collision>
  </link>

  <!-- joint 4: Tx(a3) Tz(d4) -->
  <joint name="wrist_1_joint" type="revolute">
    <parent link="forearm_link"/>
    <child link="wrist_1_link"/>
    <origin xyz="-0.3922 0 0.1333" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.141592653589793" upper="3.141592653589793" velocity="6.28" effort="28"/>
  </joint>

  <!-- wrist 1: housing about its axis, from the forearm tube (z = -0.17) to 0.045 beyond the wrist-2 axis -->
  <link name="wrist_1_link">
    <visual>
      <origin xyz="0 0 -0.0625" rpy="0 0 0"/>
      <geometry><cylinder radius="0.045" length="0.215"/></geometry>
      <material name="ur_grey"/>
    </visual>
    <collision>
      <origin xyz="0 0 -0.0625" rpy="0 0 0"/>
      <geometry><cylinder radius="0.045" length="0.215"/></geometry>
    </collision>
  </link>

  <!-- joint 5: Rx(alpha4 = pi/2) Tz(d5) -->
  <joint name="wrist_2_joint" type="revolute">
    <parent link="wrist_1_link"/>
    <child link="wrist_2_link"/>
    <origin xyz="0 -0.0997 0" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.141592653589793" upper="3.141592653589793" velocity="6.28" effort="28"/>
  </joint>

  <!-- wrist 2: housing about its axis (z = -0.06 .. 0.045; the wrist-1 housing covers the rest) -->
  <link name="wrist_2_link">
    <visual>
      <origin xyz="0 0 -0.0075" rpy="0 0 0"/>
      <geometry><cylinder radius="0.045" length="0.105"/></geometry>
      <material name="ur_blue"/>
    </visual>
    <collision>
      <origin xyz="0 0 -0.0075" rpy="0 0 0"/>
      <geometry><cylinder radius="0.045" length="0.105"/></geometry>
    </collision>
  </link>

  <!-- joint 6: Rx(alpha5 = -pi/2) Tz(d6) -->
  <joint name="wrist_3_joint" type="revolute">
    <parent link="wrist_2_link"/>
    <child link="wrist_3_link"/>
    <origin xyz="0 0.0996 0" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" velocity="6.28" effort="28"/>
  </joint>

  <!-- wrist 3: the flange housing, 0.055 long, ending at the flange face (frame origin) -->
  <link name="wrist_3_link">
    <visual>
      <origin xyz="0 0 -0.0275" rpy="0 0 0"/>
      <geometry><cylinder radius="0.045" length="0.055"/></geometry>
      <material name="ur_grey"/>
    </visual>
    <collision>
      <origin xyz="0 0 -0.0275" rpy="0 0 0"/>
      <geometry><cylinder radius="0.045" length="0.055"/></geometry>
    </collision>
  </link>

  <!-- tool0 = DH frame 6 (a6 = alpha6 = 0): identity on wrist_3_link -->
  <joint name="tool0_joint" type="fixed">
    <parent link="wrist_3_link"/>
    <child link="tool0"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <link name="tool0"/>

  <!-- ===================================================================== gripper -->
  <joint name="gripper_mount_joint" type="fixed">
    <parent link="wrist_3_link"/>
    <child link="gripper_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <link name="gripper_link">
    <visual>
      <origin xyz="0 0 0.04" rpy="0 0 0"/>
      <geometry><box size="0.07 0.16 0.08"/></geometry>
      <material name="dark_grey"/>
    </visual>
    <collision name="palm">
      <origin xyz="0 0 0.04" rpy="0 0 0"/>
      <geometry><box size="0.07 0.16 0.08"/></geometry>
    </collision>
  </link>

  <joint name="left_finger_joint" type="fixed">
    <parent link="gripper_link"/>
    <child link="left_finger_link"/>
    <origin xyz="0 0.07 0.08" rpy="0 0 0"/>
  </joint>
  <link name="left_finger_link">
    <visual>
      <origin xyz="0 0 0.035" rpy="0 0 0"/>
      <geometry><box size="0.03 0.02 0.07"/></geometry>
      <material name="ur_grey"/>
    </visual>
    <collision>
      <origin xyz="0 0 0.035" rpy="0 0 0"/>
      <geometry><box size="0.03 0.02 0.07"/></geometry>
    </collision>
  </link>

  <joint name="right_finger_joint" type="fixed">
    <parent link="gripper_link"/>
    <child link="right_finger_link"/>
    <origin xyz="0 -0.07 0.08" rpy="0 0 0"/>
  </joint>
  <link name="right_finger_link">
    <visual>
      <origin xyz="0 0 0.035" rpy="0 0 0"/>
      <geometry><box size="0.03 0.02 0.07"/></geometry>
      <material name="ur_grey"/>
    </visual>
    <collision>
      <origin xyz="0 0 0.035" rpy="0 0 0"/>
      <geometry><box size="0.03 0.02 0.07"/></geometry>
    </collision>
  </link>

  <!-- the grasp point between the finger pads, 0.12 m beyond the flange -->
  <joint name="ee_joint" type="fixed">
    <parent link="gripper_link"/>
    <child link="ee_link"/>
    <origin xyz="0 0 0.12" rpy="0 0 0"/>
  </joint>
  <link name="ee_link"/>

</robot>
