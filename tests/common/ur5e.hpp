/// @file
/// @brief Test helper: a UR5e arm built from Universal Robots' DH parameters, alone and on a 3-DoF planar base.
///
/// DH (standard): d1 = 0.1625, a2 = -0.425, a3 = -0.3922, d4 = 0.1333, d5 = 0.0997, d6 = 0.0996,
/// alpha = (pi/2, 0, 0, pi/2, -pi/2, 0). Joint i's URDF origin is \f$T_x(a_{i-1}) R_x(\alpha_{i-1}) T_z(d_i)\f$,
/// its axis z. No geometry: these models are for kinematics tests and benchmarks.
#pragma once

#include <string>

namespace vkc::testing {

/// @brief The UR5e joints and links as URDF elements, hanging below `parent` (no <robot> wrapper).
/// @param parent the link the arm's base_link is attached to by a fixed joint, or "" for none.
/// @param mount_xyz the fixed mount offset (used only if parent is not empty).
/// @return URDF elements: links base_link, shoulder_link, upper_arm_link, forearm_link, wrist_1_link,
///   wrist_2_link, wrist_3_link, tool0 and joints shoulder_pan_joint ... wrist_3_joint, tool0_joint.
inline std::string ur5eElements(const std::string& parent = "", const std::string& mount_xyz = "0 0 0") {
  std::string s;
  if (!parent.empty())
    s += "<joint name=\"arm_mount\" type=\"fixed\"><parent link=\"" + parent +
         "\"/><child link=\"base_link\"/><origin xyz=\"" + mount_xyz + "\" rpy=\"0 0 0\"/></joint>\n";
  const char* links[] = {"base_link",   "shoulder_link", "upper_arm_link", "forearm_link",
                         "wrist_1_link", "wrist_2_link", "wrist_3_link",   "tool0"};
  for (const char* l : links) s += std::string("<link name=\"") + l + "\"/>\n";
  struct J {
    const char* name;
    const char* xyz;
    const char* rpy;
    const char* limit;
  };
  const J joints[] = {
      {"shoulder_pan_joint", "0 0 0.1625", "0 0 0", "-6.283185307179586\" upper=\"6.283185307179586"},
      {"shoulder_lift_joint", "0 0 0", "1.5707963267948966 0 0", "-6.283185307179586\" upper=\"6.283185307179586"},
      {"elbow_joint", "-0.425 0 0", "0 0 0", "-3.141592653589793\" upper=\"3.141592653589793"},
      {"wrist_1_joint", "-0.3922 0 0.1333", "0 0 0", "-6.283185307179586\" upper=\"6.283185307179586"},
      {"wrist_2_joint", "0 -0.0997 6.1048e-18", "1.5707963267948966 0 0",
       "-6.283185307179586\" upper=\"6.283185307179586"},
      {"wrist_3_joint", "0 0.0996 6.0987e-18", "-1.5707963267948966 0 0",
       "-6.283185307179586\" upper=\"6.283185307179586"}};
  for (int i = 0; i < 6; ++i) {
    s += std::string("<joint name=\"") + joints[i].name + "\" type=\"revolute\"><parent link=\"" + links[i] +
         "\"/><child link=\"" + links[i + 1] + "\"/><origin xyz=\"" + joints[i].xyz + "\" rpy=\"" + joints[i].rpy +
         "\"/><axis xyz=\"0 0 1\"/><limit lower=\"" + joints[i].limit +
         "\" velocity=\"3.14159\" effort=\"150\"/></joint>\n";
  }
  s += "<joint name=\"tool0_joint\" type=\"fixed\"><parent link=\"wrist_3_link\"/><child link=\"tool0\"/>"
       "<origin xyz=\"0 0 0\" rpy=\"0 0 0\"/></joint>\n";
  return s;
}

/// @brief A UR5e alone (6 DoF, root base_link, tip tool0).
/// @return the URDF text.
inline std::string ur5eUrdf() { return "<robot name=\"ur5e\">\n" + ur5eElements() + "</robot>\n"; }

/// @brief A UR5e on a planar base: world -> base_x (prismatic x) -> base_y (prismatic y) -> base_yaw (revolute z)
/// -> base (fixed mount at z = 0.4) -> UR5e; 9 DoF, root world, tip tool0.
/// @return the URDF text.
inline std::string mobileUr5eUrdf() {
  return "<robot name=\"mobile_ur5e\">\n"
         "<link name=\"world\"/><link name=\"base_x_link\"/><link name=\"base_y_link\"/><link name=\"base\"/>\n"
         "<joint name=\"base_x\" type=\"prismatic\"><parent link=\"world\"/><child link=\"base_x_link\"/>"
         "<axis xyz=\"1 0 0\"/><limit lower=\"-10\" upper=\"10\" velocity=\"1\" effort=\"100\"/></joint>\n"
         "<joint name=\"base_y\" type=\"prismatic\"><parent link=\"base_x_link\"/><child link=\"base_y_link\"/>"
         "<axis xyz=\"0 1 0\"/><limit lower=\"-10\" upper=\"10\" velocity=\"1\" effort=\"100\"/></joint>\n"
         "<joint name=\"base_yaw\" type=\"revolute\"><parent link=\"base_y_link\"/><child link=\"base\"/>"
         "<axis xyz=\"0 0 1\"/><limit lower=\"-3.141592653589793\" upper=\"3.141592653589793\" velocity=\"1\" "
         "effort=\"100\"/></joint>\n" +
         ur5eElements("base", "0.2 0 0.4") + "</robot>\n";
}

}  // namespace vkc::testing
