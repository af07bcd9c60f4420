/// @file
/// @brief The actions of a multi-step task on one VKC (Pick, Place, Operate, Use, Goto): what each asks for, in
/// the user's terms (an object, a grasp, a placement, ONE joint value, a target), never an intermediate base pose.
///
/// An action only DESCRIBES; planSequence() (task_plan.hpp) plans a list of them on one VkcState that changes
/// between actions (attach() when an object is grasped, detach() when it is placed or released).
/// @note Sec. III-A (the VKC changes its structure between actions) and Sec. III-B (ONE goal per planning
/// problem, Eq. (3)) of the paper.
#pragma once

#include <Eigen/Geometry>
#include <optional>
#include <string>

#include "vkc/core/exceptions.hpp"
#include "vkc/core/se3.hpp"
#include "vkc/scenes/catalogue.hpp"

namespace vkc {

/// @brief What an action does.
enum class ActionKind {
  Grasp,    ///< approach the object's grasp and attach it (the first stage of Pick and Operate, on its own)
  Pick,     ///< approach and grasp a Free object, attach it, lift it off its support
  Place,    ///< carry a held Free object to a placement, lower it onto its support, detach it there
  Operate,  ///< grasp an articulated object's handle and move ONE of its joints to a value (Eq. (2) holds)
  Use,      ///< move a held tool so that its tip reaches (or pushes) a target
  Goto      ///< drive the base into a region (held objects are carried)
};

/// @brief Name of an action kind.
/// @param kind the kind.
/// @return "grasp", "pick", "place", "operate", "use" or "goto".
inline const char* toString(ActionKind kind) {
  switch (kind) {
    case ActionKind::Grasp: return "grasp";
    case ActionKind::Pick: return "pick";
    case ActionKind::Place: return "place";
    case ActionKind::Operate: return "operate";
    case ActionKind::Use: return "use";
    case ActionKind::Goto: return "goto";
  }
  return "unknown";
}

/// @brief Where a placed object's root link must end up: a pose, or a region on a surface with free yaw.
///
/// The goal of the carry is the object's root at `pose` raised by `approach_height` (Eq. (3)); the yaw is free
/// when `free_yaw` is set. With a region (`half_extent` not zero) the planner picks the pose in the region: poses
/// on a 0.1 m grid over it (at most 7 x 7), nearest to the object first, the first with a collision-free goal
/// configuration. The object is then lowered straight down by `approach_height` onto `support`, the only thing
/// it may touch while it is lowered.
struct Placement {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();  ///< world pose of the object's root, resting
  Eigen::Vector2d half_extent = Eigen::Vector2d::Zero();   ///< region half sizes in x, y of `pose` (0: exact)
  bool free_yaw = false;                                   ///< any rotation about the pose's z axis
  std::string support;         ///< object or obstacle the object rests on (empty: contact with nothing allowed)
  double approach_height = 0.05;  ///< the object is carried to this height above its rest pose, then lowered (m)
  double tolerance = 1e-2;        ///< largest weighted pose-error component at the goal (m, rad)
};

/// @brief Where a tool's tip must go, relative to the target object's root frame.
///
/// The goal is the tip link's world pose \f$T_{w,target}\,T_{target,tip}\f$, its error weighted per component
/// [x, y, z, rx, ry, rz] in the goal frame (0 frees a component, e.g. the tool's roll about its own axis).
struct ToolGoal {
  Eigen::Isometry3d T_target_tip = Eigen::Isometry3d::Identity();  ///< tip pose in the target's root frame
  Vector6<double> weights = Vector6<double>::Ones();               ///< per-component weights of Eq. (3)
  double tolerance = 1e-2;                                         ///< largest weighted error component
};

/// @brief A base region: the base link's (x, y) within `half_extent` of `center`, its yaw at `yaw` or free.
struct BaseRegion {
  Eigen::Vector2d center = Eigen::Vector2d::Zero();       ///< region centre (world x, y)
  Eigen::Vector2d half_extent = Eigen::Vector2d::Zero();  ///< half sizes along the region's axes (0: exact)
  double yaw = 0.0;                                       ///< heading of the region's axes and of the base
  bool free_yaw = true;                                   ///< any heading at the end
  /// The arm returns to the robot's home pose (RobotInfo::home, a joint goal per arm joint beside the base region)
  /// while the base drives: an arm left reaching through a doorway by the action before folds as the base moves.
  /// false: the goto's chain ends at the base link and the arm keeps the values the previous action left.
  bool stow_arm = false;
  /// Before it drives, the base turns to face the region (a stage of its own: the base yaw at the bearing of the
  /// region's centre, its x and y free, so that it backs off whatever its corners touch while it turns). A base
  /// left beside a doorway at an angle cannot turn inside it; facing the region, it drives straight through.
  bool turn_first = false;
  double tolerance = 1e-2;                                ///< largest weighted pose-error component at the goal
};

/// @brief One action of a task: a kind and the one thing the user asks for.
///
/// Build actions with grasp(), pick(), place(), operate(), use() and goTo(); fields a kind does not use are
/// ignored.
struct Action {
  ActionKind kind = ActionKind::Goto;  ///< what the action does
  std::string object;                  ///< Grasp/Pick/Place/Operate: the object; Use: the tool (held)
  std::optional<GraspSpec> grasp;      ///< Grasp/Pick/Operate: the grasp; empty: the scene's grasp of the object
  Placement placement;                 ///< Place: where the object goes
  std::string joint;                   ///< Operate: the object's joint, by its own name (e.g. "door_hinge")
  double value = 0.0;                  ///< Operate: the joint's goal value (rad or m)
  double joint_tolerance = 0.05;       ///< Operate: goal tolerance of Eq. (3) (the authors' 0.05)
  bool release = true;                 ///< Operate: let go of the handle at the end (the object rests again)
  /// Operate: the act's goal placement of the base stays on the side of the object's fixed root where the act
  /// starts (the half plane bounded by the vertical plane through the root perpendicular to the hand's horizontal
  /// motion): a door pushed open from its doorway, not from beyond it. The goal search is seeded with base
  /// placements on that side around the hand's goal and the arm in every branch of the closed-form UR IK, and
  /// prefers solutions on that side. false (the default): the ordinary goal search.
  bool base_on_start_side = false;
  double lift_height = 0.1;            ///< Pick: how far the object is lifted straight up off its support (m)
  /// Place, and Operate with `release`: after letting go, the hand backs off this far along its approach axis
  /// (-z of the end effector) with only the gripper–object contact allowed (m; 0: no retreat, the next action
  /// then starts with the fingers at the object).
  double retreat_distance = 0.1;
  std::string target;                  ///< Use: the target object
  ToolGoal tool_goal;                  ///< Use: where the tip goes relative to the target
  BaseRegion region;                   ///< Goto: where the base goes
};

/// @brief Approach an object's grasp and attach it to the hand (no lift; works for Anchored and Free objects).
/// @param object the object's name.
/// @param spec the grasp; std::nullopt: the scene's grasp of the object.
/// @return the action.
inline Action grasp(const std::string& object, const std::optional<GraspSpec>& spec = std::nullopt) {
  Action a;
  a.kind = ActionKind::Grasp;
  a.object = object;
  a.grasp = spec;
  return a;
}

/// @brief Pick a Free object (a stick, a cup): approach and grasp it, attach it, lift it off its support.
/// @param object the object's name.
/// @param spec the grasp; std::nullopt: the scene's grasp of the object.
/// @param lift_height how far it is lifted straight up (m, > 0).
/// @return the action.
inline Action pick(const std::string& object, const std::optional<GraspSpec>& spec = std::nullopt,
                   double lift_height = 0.1) {
  Action a;
  a.kind = ActionKind::Pick;
  a.object = object;
  a.grasp = spec;
  a.lift_height = lift_height;
  return a;
}

/// @brief Place a held object: carry it to the placement, lower it onto its support, detach it there.
/// @param object the object's name (held).
/// @param placement where it goes.
/// @return the action.
inline Action place(const std::string& object, const Placement& placement) {
  Action a;
  a.kind = ActionKind::Place;
  a.object = object;
  a.placement = placement;
  return a;
}

/// @brief Operate an articulated object: grasp its handle (unless held) and move ONE joint to a value on the
/// closed chain of Eq. (2); the handle is released at the end unless `release` is false.
/// @param object the object's name (Anchored).
/// @param joint the joint, by the object's own name.
/// @param value the goal value (rad or m).
/// @param spec the handle's grasp; std::nullopt: the scene's grasp.
/// @param release let go of the handle at the end.
/// @return the action.
inline Action operate(const std::string& object, const std::string& joint, double value,
                      const std::optional<GraspSpec>& spec = std::nullopt, bool release = true) {
  Action a;
  a.kind = ActionKind::Operate;
  a.object = object;
  a.joint = joint;
  a.value = value;
  a.grasp = spec;
  a.release = release;
  return a;
}

/// @brief Use a held tool: its tip goes to `goal` relative to `target`; only the tip may touch the target.
/// @param tool the held tool's name.
/// @param target the target object's name.
/// @param goal the tip's pose relative to the target and its weights.
/// @return the action.
inline Action use(const std::string& tool, const std::string& target, const ToolGoal& goal) {
  Action a;
  a.kind = ActionKind::Use;
  a.object = tool;
  a.target = target;
  a.tool_goal = goal;
  return a;
}

/// @brief Drive the base into a region, carrying whatever is held.
/// @param region the region.
/// @return the action.
inline Action goTo(const BaseRegion& region) {
  Action a;
  a.kind = ActionKind::Goto;
  a.region = region;
  return a;
}

/// @brief An action in words, for reasons and tables: "pick 'stick'", "operate 'door' (door_hinge = 1.5)".
/// @param action the action.
/// @return the description.
inline std::string describe(const Action& action) {
  switch (action.kind) {
    case ActionKind::Operate:
      return detail::cat("operate '", action.object, "' (", action.joint, " = ", action.value, ")");
    case ActionKind::Use: return detail::cat("use '", action.object, "' on '", action.target, "'");
    case ActionKind::Goto:
      return detail::cat("goto (", action.region.center.x(), ", ", action.region.center.y(), ")");
    default: return detail::cat(toString(action.kind), " '", action.object, "'");
  }
}

}  // namespace vkc
