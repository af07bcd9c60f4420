/// @file
/// @brief The shipped robot and object models: where they are on disk (modelsDirectory()), their frames,
/// graspable links and grasp transforms.
///
/// Every number here is also written, with its source, in the XML comment at the top of the URDF it describes
/// (`models/husky_ur5e.urdf`, `models/objects/*.urdf`); tests/models checks that both agree with the files.
///
/// Conventions shared by all object models:
/// - the root link of an object is a base fixed to the world when the object is placed in a scene (a door's
///   frame, a cabinet's body, a table); furniture roots sit on the floor (z = 0) at the centre of the front face
///   with x pointing out of the front (toward where the robot stands), z up;
/// - every movable joint reads 0 when the object is closed and opens toward positive values;
/// - link names are prefixed by the object (`door_panel`, `drawer_handle`, ...), so they are unique across all
///   shipped models; a scene never places the same URDF twice;
/// - a grasp is given as \f$T_{grasp,ee}\f$: the pose of the robot's `ee_link` expressed in the grasp link's
///   frame. Attaching the object to the hand therefore uses \f$T_{ee,grasp} = T_{grasp,ee}^{-1}\f$.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "vkc/core/exceptions.hpp"
#include "vkc/planning/latch.hpp"

namespace vkc {

namespace detail {

/// The file whose presence marks a valid models directory.
inline const char* modelsMarkerFile() { return "husky_ur5e.urdf"; }

/// Whether `dir` holds the shipped models (it contains the marker file).
inline bool isModelsDirectory(const std::filesystem::path& dir) {
  std::error_code ec;
  return !dir.empty() && std::filesystem::is_regular_file(dir / modelsMarkerFile(), ec);
}

/// The two places a header at `header_path` can find the models: the source tree
/// (`<root>/include/vkc/scenes/x.hpp` -> `<root>/models`) and an installed tree
/// (`<prefix>/include/vkc/scenes/x.hpp` -> `<prefix>/share/vkc/models`). Empty if the path is not absolute.
inline std::vector<std::filesystem::path> headerRelativeModelDirs(const std::filesystem::path& header_path) {
  if (!header_path.is_absolute()) return {};
  const std::filesystem::path root = header_path.parent_path().parent_path().parent_path().parent_path();
  return {root / "models", root / "share" / "vkc" / "models"};
}

/// A rotation matrix from its three columns (the new frame's axes expressed in the old frame).
inline Eigen::Matrix3d rotationFromColumns(const Eigen::Vector3d& x, const Eigen::Vector3d& y,
                                           const Eigen::Vector3d& z) {
  Eigen::Matrix3d R;
  R.col(0) = x;
  R.col(1) = y;
  R.col(2) = z;
  return R;
}

/// A rigid transform from a translation and the axes of the rotated frame.
inline Eigen::Isometry3d poseFromAxes(const Eigen::Vector3d& p, const Eigen::Vector3d& x, const Eigen::Vector3d& y,
                                      const Eigen::Vector3d& z) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = rotationFromColumns(x, y, z);
  T.translation() = p;
  return T;
}

}  // namespace detail

/// @brief The folder holding the shipped models (`husky_ur5e.urdf`, `objects/`), as an absolute path.
///
/// Looked up in this order; the first folder that contains `husky_ur5e.urdf` wins:
/// 1. the environment variable `VKC_MODELS_DIR`. If it is set (non-empty) but does not hold the models, that is
///    an error (a RuntimeError naming it): an explicit setting is never silently ignored;
/// 2. the compile definition `VKC_MODELS_DIR` (a string literal). vkc's own tests, tutorials and benchmarks get
///    it from CMake; a downstream project passes the installed location, which vkc's package config exports as
///    `vkc_MODELS_DIR`:
///    `target_compile_definitions(app PRIVATE VKC_MODELS_DIR="${vkc_MODELS_DIR}")`;
/// 3. next to this header, found through `__FILE__` (only when the compiler saw an absolute include path, as
///    CMake targets always do): `<root>/models` for a source tree, `<prefix>/share/vkc/models` for an
///    installed tree.
/// @return the models folder.
/// @throws vkc::RuntimeError naming every place tried if none holds the models.
inline std::string modelsDirectory() {
  namespace fs = std::filesystem;
  std::vector<std::string> tried;
  auto accept = [](const fs::path& p) { return fs::absolute(p).lexically_normal().string(); };
  if (const char* env = std::getenv("VKC_MODELS_DIR"); env != nullptr && env[0] != '\0') {
    if (detail::isModelsDirectory(env)) return accept(env);
    throw RuntimeError(detail::cat("vkc::modelsDirectory: the environment variable VKC_MODELS_DIR = '", env,
                                   "' does not name a folder containing ", detail::modelsMarkerFile(),
                                   " (unset it to use the built-in lookup)"));
  }
  tried.push_back("environment variable VKC_MODELS_DIR (not set)");
#ifdef VKC_MODELS_DIR
  if (detail::isModelsDirectory(VKC_MODELS_DIR)) return accept(VKC_MODELS_DIR);
  tried.push_back(detail::cat("compile definition VKC_MODELS_DIR = '", VKC_MODELS_DIR, "'"));
#else
  tried.push_back("compile definition VKC_MODELS_DIR (not defined)");
#endif
  const std::vector<fs::path> near_header = detail::headerRelativeModelDirs(fs::path(__FILE__));
  if (near_header.empty()) tried.push_back(detail::cat("next to the header (its path '", __FILE__, "' is relative)"));
  for (const fs::path& p : near_header) {
    if (detail::isModelsDirectory(p)) return accept(p);
    tried.push_back(detail::cat("next to the header: '", p.lexically_normal().string(), "'"));
  }
  std::string list;
  for (const std::string& t : tried) list += "\n  - " + t;
  throw RuntimeError(detail::cat("vkc::modelsDirectory: no folder containing ", detail::modelsMarkerFile(),
                                 " was found; tried:", list,
                                 "\nSet VKC_MODELS_DIR (environment) or compile with -DVKC_MODELS_DIR=\"...\""));
}

/// @brief The absolute path of a shipped model file.
/// @param relative the file's path inside the models folder, e.g. "objects/door.urdf".
/// @param models_dir the models folder; empty means modelsDirectory().
/// @return `models_dir/relative`.
/// @throws vkc::RuntimeError if the file does not exist (or if modelsDirectory() fails).
inline std::string modelPath(const std::string& relative, const std::string& models_dir = "") {
  const std::filesystem::path dir = models_dir.empty() ? std::filesystem::path(modelsDirectory())
                                                       : std::filesystem::path(models_dir);
  const std::filesystem::path p = dir / relative;
  std::error_code ec;
  if (!std::filesystem::is_regular_file(p, ec))
    throw RuntimeError(detail::cat("vkc::modelPath: model file '", p.string(), "' does not exist"));
  return p.string();
}

/// @brief How the hand holds an object: the grasp link and the pose of `ee_link` in it.
struct GraspSpec {
  std::string link;                                            ///< the object's link the hand holds
  Eigen::Isometry3d T_grasp_ee = Eigen::Isometry3d::Identity(); ///< pose of the robot's ee_link in `link`'s frame
  std::string description;                                     ///< in words: where and from which side
  /// Direction in which the open hand leaves the grasp after a release, in the ee_link frame (unit length; the
  /// retreat of task_plan.hpp backs the hand off along it). Default -z: back along the approach axis. Change it
  /// for a grasp whose approach axis points at something the hand must not touch on its way out (a lever held
  /// from its free end, along a door panel: the hand leaves it sideways, away from the panel).
  Eigen::Vector3d retreat_direction = -Eigen::Vector3d::UnitZ();

  /// @brief The inverse transform, what attaching the object to the hand takes (vkc::attach's T_ee_grasp).
  /// @return the pose of the grasp link in the ee_link frame, \f$T_{grasp,ee}^{-1}\f$.
  Eigen::Isometry3d T_ee_grasp() const { return T_grasp_ee.inverse(); }
};

/// @brief A shipped object model: its file, root, movable joints and (if any) its grasp.
struct ObjectInfo {
  std::string name;                 ///< catalogue key, e.g. "door"
  std::string file;                 ///< URDF path inside the models folder, e.g. "objects/door.urdf"
  std::string root_link;            ///< the link fixed to the world when placed
  std::vector<std::string> joints;  ///< movable joints (0 = closed, positive = open)
  std::optional<GraspSpec> grasp;   ///< how to hold it; empty for furniture that is never held
  std::string tip_link;             ///< a tool's functional point (the stick's tip), empty if none
  /// Joint values the object is used at when a scene does not say otherwise (joints not listed: 0 = closed);
  /// e.g. the dishwasher's door is open, so that its rack can come out.
  std::map<std::string, double> initial_joint_values;
  /// Couplings between two of its joints, in its own joint names (latch.hpp): the door's hinge is held until
  /// its lever is turned.
  std::vector<JointLatch> latches;
  std::string description;          ///< one sentence: what it is and where it comes from
};

/// @brief The robot model: its file, frames, arm joints, a home configuration and its footprint.
struct RobotInfo {
  std::string name = "husky_ur5e";     ///< the URDF robot name
  std::string file = "husky_ur5e.urdf"; ///< URDF path inside the models folder
  std::string base_link = "base_link"; ///< root link, where the planner attaches the virtual x/y/yaw base
  std::string ee_link = "ee_link";     ///< grasp point between the finger pads (grasps are given for it)
  std::string tool_link = "tool0";     ///< the UR5e flange (DH frame 6)
  std::string arm_base_link = "ur_base_link"; ///< the UR5e base frame (DH frame 0)
  std::vector<std::string> arm_joints;        ///< the six UR5e joints, base to wrist
  /// Links allowed to touch a held object (the gripper).
  std::vector<std::string> gripper_links;
  /// A tucked arm configuration (rad, arm_joints order): the hand in front of the robot above the top plate,
  /// inside the 0.99 m length of the base, free of self-collision.
  Eigen::VectorXd home;
  double base_height = 0.13228; ///< height of base_link above the floor (m)
  double width = 0.6851;        ///< width over the wheels (m): track 0.5708 + wheel width 0.1143
  double length = 0.99;         ///< length over the bumpers (m)
  /// Radius of the disc circumscribing the base footprint, \f$\sqrt{(l/2)^2 + (w/2)^2}\f$ (m).
  double footprint_radius = 0.6020;
  /// Link pairs never to check against each other: every parent/child pair (they touch by construction),
  /// pairs rigidly fixed to each other, and pairs that cannot meet in any configuration.
  std::vector<std::pair<std::string, std::string>> disabled_collision_pairs;
};

/// @brief The UR5e on a Clearpath Husky A200 with a two-finger gripper (`husky_ur5e.urdf`, Sec. IV-A).
/// @return its description.
inline RobotInfo huskyUr5eInfo() {
  RobotInfo r;
  r.arm_joints = {"shoulder_pan_joint", "shoulder_lift_joint", "elbow_joint",
                  "wrist_1_joint",      "wrist_2_joint",       "wrist_3_joint"};
  r.gripper_links = {"gripper_link", "left_finger_link", "right_finger_link"};
  r.home.resize(6);
  // Shoulder up and back, elbow folded, wrist_1 chosen so that theta2 + theta3 + theta4 = -pi/2: tool z
  // points straight down; ee_link at (0.240, 0.133, 0.492) in base_link, the arm inside x in [-0.32, 0.32].
  r.home << 0.0, -2.2, 2.3, -1.6707963267948966, -1.5707963267948966, 0.0;
  r.disabled_collision_pairs = {
      {"base_link", "ur_base_link"},           {"ur_base_link", "shoulder_link"},
      {"shoulder_link", "upper_arm_link"},     {"upper_arm_link", "forearm_link"},
      {"forearm_link", "wrist_1_link"},        {"wrist_1_link", "wrist_2_link"},
      {"wrist_2_link", "wrist_3_link"},        {"wrist_3_link", "gripper_link"},
      {"gripper_link", "left_finger_link"},    {"gripper_link", "right_finger_link"},
      {"wrist_3_link", "left_finger_link"},    {"wrist_3_link", "right_finger_link"},
      {"left_finger_link", "right_finger_link"}, {"base_link", "shoulder_link"},
      {"ur_base_link", "upper_arm_link"}};
  return r;
}

/// @brief The Sec. IV-C door (`objects/door.urdf`): 1.1 m opening, hinge [0, pi/2], lever handle [-pi/2, pi/2],
/// and the latch of the paper's "rotating the doorknob and pushing to open a door (two revolute joints)":
/// `door_hinge` stays within 0.01 rad of closed until `door_handle_joint` is pressed down past 0.5 rad.
/// @return its description.
inline ObjectInfo doorInfo() {
  ObjectInfo o;
  o.name = "door";
  o.file = "objects/door.urdf";
  o.root_link = "door_frame";
  o.joints = {"door_hinge", "door_handle_joint"};
  o.grasp = GraspSpec{"door_handle",
                      detail::poseFromAxes({-0.07, 0.07, 0.0}, Eigen::Vector3d::UnitY(), Eigen::Vector3d::UnitZ(),
                                           Eigen::Vector3d::UnitX()),
                      "on the lever 0.07 m from the spindle, approaching the door along +x, fingers closing "
                      "vertically"};
  // the latch: the bolt holds the hinge within 0.01 rad (about 5 mm of play at the free edge) until the lever is
  // pressed 0.5 rad (29 deg, within the 30-45 deg throw of common lever handles)
  o.latches = {JointLatch{"door_latch", "door_hinge", "door_handle_joint", 0.0, 0.01, 0.5, +1}};
  o.description = "hinged door 1.09 x 0.05 x 2.0 in a frame with a 1.1 m clear opening; lever handle at 0.95 m";
  return o;
}

/// @brief The Sec. IV-D narrow door (`objects/narrow_door.urdf`): opening 0.754 m = 1.1 x the robot's width.
/// @return its description.
inline ObjectInfo narrowDoorInfo() {
  ObjectInfo o;
  o.name = "narrow_door";
  o.file = "objects/narrow_door.urdf";
  o.root_link = "narrow_door_frame";
  o.joints = {"narrow_door_hinge", "narrow_door_handle_joint"};
  // The lever is held from its free end, the hand along the lever (approach -y of the handle frame, toward the
  // spindle), not from the robot's side (approach +x, as the IV-C door): that hand pushes the panel from beside the
  // south jamb (the handle is 0.075 m from it) and its wrist meets the jamb's corner while the door turns through
  // 0.4-0.8 rad; held along the lever, the wrist stays by the panel, and at 1.5 rad the base can stand west of the
  // wall. The open hand leaves the lever sideways, away from the panel face (-x of the handle frame, -x of ee_link):
  // backing off along the lever would brush the panel.
  o.grasp = GraspSpec{"narrow_door_handle",
                      detail::poseFromAxes({-0.07, 0.085, 0.0}, Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitZ(),
                                           -Eigen::Vector3d::UnitY()),
                      "on the lever 0.085 m from the spindle, approaching along the lever from its free end, fingers "
                      "closing vertically"};
  o.grasp->retreat_direction = -Eigen::Vector3d::UnitX();
  o.description = "hinged door 0.744 x 0.04 x 2.0 in a frame with a 0.754 m clear opening; lever at 0.95 m";
  return o;
}

/// @brief The Sec. IV-C drawer (`objects/drawer_cabinet.urdf`): drawer 1.0 x 0.6 x 0.3 at 0.9 m, prismatic [0, 0.8].
/// @return its description.
inline ObjectInfo drawerCabinetInfo() {
  ObjectInfo o;
  o.name = "drawer_cabinet";
  o.file = "objects/drawer_cabinet.urdf";
  o.root_link = "drawer_cabinet";
  o.joints = {"drawer_joint"};
  o.grasp = GraspSpec{"drawer_handle",
                      detail::poseFromAxes(Eigen::Vector3d::Zero(), -Eigen::Vector3d::UnitY(),
                                           Eigen::Vector3d::UnitZ(), -Eigen::Vector3d::UnitX()),
                      "on the bar's centre, approaching the drawer front along -x, fingers closing vertically"};
  o.description = "cabinet 1.04 x 0.66 x 1.08 with a drawer 1.0 x 0.6 x 0.3 centred at 0.9 m, pull-out 0.8 m";
  return o;
}

/// @brief The Sec. IV-D low drawer (`objects/low_drawer_cabinet.urdf`): drawer at 0.45 m, prismatic [0, 0.35].
/// @return its description.
inline ObjectInfo lowDrawerCabinetInfo() {
  ObjectInfo o;
  o.name = "low_drawer_cabinet";
  o.file = "objects/low_drawer_cabinet.urdf";
  o.root_link = "low_drawer_cabinet";
  o.joints = {"low_drawer_joint"};
  o.grasp = GraspSpec{"low_drawer_handle",
                      detail::poseFromAxes(Eigen::Vector3d::Zero(), -Eigen::Vector3d::UnitY(),
                                           Eigen::Vector3d::UnitZ(), -Eigen::Vector3d::UnitX()),
                      "on the bar's centre, approaching the drawer front along -x, fingers closing vertically"};
  o.description = "nightstand 0.49 x 0.56 x 0.58 with a drawer 0.45 x 0.5 x 0.2 centred at 0.45 m, pull-out 0.35 m";
  return o;
}

/// @brief The Sec. IV-D cabinet (`objects/cabinet.urdf`): 0.9 m wide door, hinge [0, pi/2].
/// @return its description.
inline ObjectInfo cabinetInfo() {
  ObjectInfo o;
  o.name = "cabinet";
  o.file = "objects/cabinet.urdf";
  o.root_link = "cabinet_body";
  o.joints = {"cabinet_door_joint"};
  o.grasp = GraspSpec{"cabinet_handle",
                      detail::poseFromAxes(Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitZ(),
                                           Eigen::Vector3d::UnitY(), -Eigen::Vector3d::UnitX()),
                      "on the vertical bar's centre, approaching the door along -x, fingers closing horizontally"};
  o.description = "tall cabinet 0.6 x 0.9 x 1.9 with one 0.9 x 1.88 door hinged on its -y edge; handle at 1.0 m";
  return o;
}

/// @brief The Sec. IV-D refrigerator (`objects/fridge.urdf`): door [0, pi].
/// @return its description.
inline ObjectInfo fridgeInfo() {
  ObjectInfo o;
  o.name = "fridge";
  o.file = "objects/fridge.urdf";
  o.root_link = "fridge_body";
  o.joints = {"fridge_door_joint"};
  o.grasp = GraspSpec{"fridge_handle",
                      detail::poseFromAxes(Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitZ(),
                                           Eigen::Vector3d::UnitY(), -Eigen::Vector3d::UnitX()),
                      "on the vertical bar's centre, approaching the door along -x, fingers closing horizontally"};
  o.description = "under-counter fridge 0.8 x 0.6 x 1.0 with one door hinged on its -y edge; handle at 0.75 m";
  return o;
}

/// @brief The Sec. IV-D dishwasher (`objects/dishwasher.urdf`): drop-down door [0, pi/2], rack prismatic [0, 0.45].
/// @return its description.
inline ObjectInfo dishwasherInfo() {
  ObjectInfo o;
  o.name = "dishwasher";
  o.file = "objects/dishwasher.urdf";
  o.root_link = "dishwasher_body";
  o.joints = {"dishwasher_door_joint", "dishwasher_rack_joint"};
  o.grasp = GraspSpec{"dishwasher_rack_handle",
                      detail::poseFromAxes(Eigen::Vector3d::Zero(), -Eigen::Vector3d::UnitY(),
                                           Eigen::Vector3d::UnitZ(), -Eigen::Vector3d::UnitX()),
                      "on the rack bar's centre, approaching the rack along -x, fingers closing vertically"};
  o.initial_joint_values = {{"dishwasher_door_joint", 1.5707963267948966}};  // door open: the rack can come out
  o.description = "60 cm built-in dishwasher (0.6 x 0.6 x 0.85), drop-down door, upper rack at 0.45 m";
  return o;
}

/// @brief The Sec. IV-B stick (`objects/stick.urdf`): box 0.1 x 0.8 x 0.1 with a tip frame.
/// @return its description.
inline ObjectInfo stickInfo() {
  ObjectInfo o;
  o.name = "stick";
  o.file = "objects/stick.urdf";
  o.root_link = "stick";
  o.grasp = GraspSpec{"stick",
                      detail::poseFromAxes({0.0, -0.3, 0.02}, Eigen::Vector3d::UnitY(), Eigen::Vector3d::UnitX(),
                                           -Eigen::Vector3d::UnitZ()),
                      "top grasp 0.1 m from the -y end (0.7 m behind the tip), fingers closing across x"};
  o.tip_link = "stick_tip";
  o.description = "rigid stick 0.1 x 0.8 x 0.1 (long axis y), tip frame at the +y end";
  return o;
}

/// @brief The Sec. IV-B target cube (`objects/target_cube.urdf`), edge 0.1; also the object of Sec. IV-D task 1.
/// @return its description.
inline ObjectInfo targetCubeInfo() {
  ObjectInfo o;
  o.name = "target_cube";
  o.file = "objects/target_cube.urdf";
  o.root_link = "target_cube";
  o.grasp = GraspSpec{"target_cube",
                      detail::poseFromAxes({0.0, 0.0, 0.02}, Eigen::Vector3d::UnitY(), Eigen::Vector3d::UnitX(),
                                           -Eigen::Vector3d::UnitZ()),
                      "top grasp at the centre, fingers closing across x"};
  o.description = "red cube, edge 0.1";
  return o;
}

/// @brief The Sec. IV-D coffee table (`objects/coffee_table.urdf`): top 1.0 x 0.5 at 0.45 m.
/// @return its description.
inline ObjectInfo coffeeTableInfo() {
  ObjectInfo o;
  o.name = "coffee_table";
  o.file = "objects/coffee_table.urdf";
  o.root_link = "coffee_table";
  o.description = "coffee table, top 1.0 x 0.5, upper face at 0.45 m";
  return o;
}

/// @brief The Sec. IV-D dining table (`objects/dining_table.urdf`): top 1.4 x 0.9 at 0.75 m.
/// @return its description.
inline ObjectInfo diningTableInfo() {
  ObjectInfo o;
  o.name = "dining_table";
  o.file = "objects/dining_table.urdf";
  o.root_link = "dining_table";
  o.description = "dining table, top 1.4 x 0.9, upper face at 0.75 m";
  return o;
}

/// @brief The Sec. IV-B stick's table (`objects/small_table.urdf`): top 0.9 x 0.5 at 0.6 m.
/// @return its description.
inline ObjectInfo smallTableInfo() {
  ObjectInfo o;
  o.name = "small_table";
  o.file = "objects/small_table.urdf";
  o.root_link = "small_table";
  o.description = "side table, top 0.9 x 0.5, upper face at 0.6 m";
  return o;
}

/// @brief The Sec. IV-D chair (`objects/chair.urdf`): seat 0.5 x 0.5 at 0.45 m, backrest to 0.95 m.
/// @return its description.
inline ObjectInfo chairInfo() {
  ObjectInfo o;
  o.name = "chair";
  o.file = "objects/chair.urdf";
  o.root_link = "chair";
  o.description = "dining chair, seat 0.5 x 0.5 at 0.45 m, backrest on the -x side up to 0.95 m";
  return o;
}

/// @brief Every shipped object model.
/// @return door, narrow_door, drawer_cabinet, low_drawer_cabinet, cabinet, fridge, dishwasher, stick,
///   target_cube, coffee_table, dining_table, small_table, chair.
inline std::vector<ObjectInfo> objectCatalogue() {
  return {doorInfo(),    narrowDoorInfo(),   drawerCabinetInfo(), lowDrawerCabinetInfo(), cabinetInfo(),
          fridgeInfo(),  dishwasherInfo(),   stickInfo(),         targetCubeInfo(),       coffeeTableInfo(),
          diningTableInfo(), smallTableInfo(), chairInfo()};
}

/// @brief A shipped object model by its catalogue name.
/// @param name e.g. "door", "fridge".
/// @return its description.
/// @throws vkc::InvalidArgument naming the unknown name and listing the known ones.
inline ObjectInfo objectInfo(const std::string& name) {
  std::string known;
  for (ObjectInfo& o : objectCatalogue()) {
    if (o.name == name) return o;
    known += (known.empty() ? "" : ", ") + o.name;
  }
  throw InvalidArgument(detail::cat("vkc::objectInfo: no object model named '", name, "' (known: ", known, ")"));
}

}  // namespace vkc
