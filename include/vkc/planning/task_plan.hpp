/// @file
/// @brief Multi-step tasks as action sequences on ONE VKC: plan a list of actions (actions.hpp) on one VkcState
/// that changes between them, join their motions into one trajectory in the robot's and the objects' own joint
/// names, and validate the whole sequence independently.
///
/// Every action is planned from the user's one goal (a grasp, a placement, ONE joint value, a tool target); no
/// intermediate base pose is given. An action is made of stages, each ONE trajectory optimization with ONE goal
/// (Eqs. (1)-(7)) on the chain of the current VkcState:
/// - Grasp: reach (the hand at the grasp, a Cartesian goal of Eq. (3)), then attach();
/// - Pick: reach (the object's support contact allowed), attach(), lift (the object `lift_height` straight up);
/// - Place: carry (the object above its placement), lower (onto its support, that contact allowed), detach(),
///   retreat (the hand backs off along its approach axis);
/// - Operate: reach (unless held), attach(), act (ONE joint value on the closed chain of Eq. (2)), detach(), retreat;
/// - Use: use (the held tool's tip at the target, contact tip–target allowed);
/// - Goto: turn (with BaseRegion::turn_first: the base faces the region), goto (the base in a region; with
///   BaseRegion::stow_arm the arm folds to its home pose on the way).
///
/// A retreat whose whole-chain plan fails is planned once more with the base held where the action left it (the
/// arm alone backs the hand off). An operate with Action::base_on_start_side seeds its act's goal search on the
/// side of the object where the act starts.
///
/// planTask() (the object task of Sec. IV-C, tasks.hpp) is the two actions grasp() + operate() of planSequence(),
/// with the task's time limit over both (planSequence()'s `time_limit`).
///
/// The lift, the lowering and the retreat (the hand backing off along its approach axis after a release) are the
/// only derived goals: short straight offsets of the object's or the hand's own pose, so that the contact between
/// a Free object and its support, and between the fingers and a released object, is allowed only next to the
/// grasp or release instant and checked again everywhere else.
/// @note The paper's claim (ii): multi-step tasks on a VKC without explicit intermediate goals (Sec. I, III, IV-B).
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <functional>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "vkc/graph/attach.hpp"
#include "vkc/io/urdf.hpp"
#include "vkc/kinematics/ur_ik.hpp"
#include "vkc/scenes/placement.hpp"
#include "vkc/scenes/scene.hpp"
#include "vkc/planning/actions.hpp"
#include "vkc/planning/metrics.hpp"
#include "vkc/planning/tasks.hpp"
#include "vkc/planning/reach_choice.hpp"

namespace vkc {

/// @brief A scene prepared for action sequences: the robot and every object in one VkcState, the obstacles, the
/// pairs that are always allowed, and each object's grasp and tool tip from the scene description.
struct SequenceSetup {
  bool ok = false;     ///< false if the start is unusable (reason says why)
  std::string reason;  ///< why not
  /// The scene at the start (state, robot, obstacles). Its `allowed_pairs` are the pairs allowed in EVERY stage:
  /// the robot's disabled pairs and the contacts of resting Anchored objects (frames set in walls). Contacts of
  /// Free objects with their supports are not among them: each stage allows the contacts of the Free objects that
  /// rest at its start, and a picked object's contacts only until its lift ends.
  TaskSetup scene;
  std::map<std::string, GraspSpec> grasps;  ///< object name -> its grasp in the scene (objects that have one)
  std::map<std::string, std::string> tips;  ///< tool name -> its tip link (own name), for Use
  /// Show the resting objects (furniture, placed objects) to the A* initialization: every stage's problem gets a
  /// copy of each resting object link as an obstacle that only the occupancy grid sees (every pair with it is
  /// allowed, so collision checking is unchanged). astarInitialization() builds its grid from the problem's
  /// obstacles only, and objects are links of the scene model, not obstacles: without this the base path of the
  /// A* initialization runs straight through tables. false reproduces planTask()'s problems exactly.
  bool objects_in_grid = true;
  /// The planner of every stage (reach, lift, carry, lower, act, retreat, use, goto): empty, plan(), the VKC planner
  /// of Sec. III; baselineStagePlanner() (baselines.hpp) plans each stage as the baselines B1 / B2 of Sec. IV-C do,
  /// so that the baselines run the same action sequences, with the same problems and the same validation.
  std::function<PlanResult(const PlanningProblem&, const PlannerOptions&)> stage_planner;
};

/// @brief Prepare a scene for action sequences, the robot's base_link at `base_start` (x, y, yaw).
///
/// Loads the robot and objects as setupTask() does (Free: graspable objects without joints; Anchored: the rest),
/// then keeps only the always-allowed pairs (see SequenceSetup::scene).
/// @param scene the scene description (e.g. arenaScene(1)).
/// @param base_start base_link's (x, y, yaw).
/// @return the setup (ok = false when the start is in collision).
/// @throws vkc::InvalidArgument for a scene without tasks.
inline SequenceSetup setupSequence(const Scene& scene, const Eigen::Vector3d& base_start) {
  check(!scene.tasks.empty(), "setupSequence: scene '", scene.name, "' has no task to load it with");
  SequenceSetup s;
  s.scene = setupTask(scene, scene.tasks.front().name, base_start);
  s.ok = s.scene.ok;
  s.reason = s.scene.reason;
  const VkcState& st = s.scene.state;
  auto freeOwner = [&](const std::string& l) {
    const VkcObject* o = st.linkOwner(l);
    return o != nullptr && o->mount == BaseMount::Free;
  };
  auto gripper = [&](const std::string& l) {
    const auto& g = s.scene.robot.gripper_links;
    return std::find(g.begin(), g.end(), l) != g.end();
  };
  std::vector<std::pair<std::string, std::string>> kept;
  for (const auto& pr : s.scene.allowed_pairs) {
    const bool grip_object = (gripper(pr.first) && st.linkOwner(pr.second)) ||
                             (gripper(pr.second) && st.linkOwner(pr.first));
    if (!grip_object && !freeOwner(pr.first) && !freeOwner(pr.second)) kept.push_back(pr);
  }
  s.scene.allowed_pairs = kept;
  s.scene.goals.clear();
  for (const SceneObject& o : scene.objects) {
    if (o.grasp) s.grasps[o.name] = *o.grasp;
    if (!o.tip_link.empty()) s.tips[o.name] = o.tip_link;
  }
  return s;
}

/// @brief One planned stage of an action: ONE problem with ONE goal, its plan, and where it sits in the joined
/// trajectory.
struct StageResult {
  std::string name;         ///< "reach", "lift", "carry", "lower", "act", "retreat", "use", "turn" or "goto"
  PlanningProblem problem;  ///< the problem that was planned (chain, goal, closed chains, allowed pairs)
  PlanResult plan;          ///< the planner's result
  VkcState start;           ///< the scene at the stage's start
  int first_row = -1;       ///< first row of this stage in SequenceResult::trajectory (-1: not in it)
  int last_row = -1;        ///< last row (the next stage's first row: the shared waypoint)
};

/// @brief One planned action.
struct ActionResult {
  Action action;                                   ///< the action
  PlanStatus status = PlanStatus::InvalidProblem;  ///< Success only if every stage validated
  std::string reason;                              ///< which stage failed and why
  std::vector<StageResult> stages;                 ///< its stages, in order
  VkcState end_state;                              ///< the scene after the action (after attach / detach)
  PlanMetrics metrics;                             ///< Sec. IV-C metrics of its rows of the joined trajectory
  int attempts = 0;                                ///< tries made (see planSequence())
  /// Why each failed try failed, one line per try ("try k: ..."); empty when the first try succeeded. A grasp()
  /// (or pick()) retried with the action it serves (planSequence()) holds the tries of both.
  std::string failed_tries;
  double planning_time = 0.0;                      ///< seconds, every try
};

/// @brief What validateSequence() found.
struct SequenceValidation {
  bool valid = false;                    ///< every stage and every join holds
  std::string reason;                    ///< the failed checks, one per line
  std::vector<ValidationReport> stages;  ///< validatePlan() of each stage on its rows of the joined trajectory
  /// Per stage: true when its report is the stage's own validation (PlanResult::validation), reused because its
  /// rows of the joined trajectory are bit for bit the trajectory that validation checked, of the same problem with
  /// the same tolerances (a complete, valid report); false when validatePlan() ran on the rows here.
  std::vector<bool> reused;
  std::vector<double> join_steps;        ///< per join: max |dq| over the steps into and out of the shared row
  std::vector<double> join_accelerations;  ///< per join: max |q_{t-1} - 2 q_t + q_{t+1}| at the shared row
  double max_join_gap = 0.0;             ///< largest |end of a stage - start of the next| (0: continuous)
};

/// @brief Result of planSequence().
struct SequenceResult {
  PlanStatus status = PlanStatus::InvalidProblem;  ///< Success only if every action and the sequence validated
  std::string reason;            ///< names the failed action: "action 2 (place 'cup'): stage 'carry': ..."
  std::vector<ActionResult> actions;  ///< the actions planned (up to and including a failed one)
  Eigen::MatrixXd trajectory;    ///< every stage back to back (shared waypoints once), in `joint_names`
  std::vector<std::string> joint_names;  ///< base joints, arm joints, then every object's movable joints
  std::vector<JointRole> roles;  ///< role of each column
  std::vector<int> joins;        ///< rows shared by two consecutive stages
  SequenceValidation validation; ///< the independent check of the whole sequence
  PlanMetrics metrics;           ///< Sec. IV-C metrics of the whole task
  VkcState final_state;          ///< the scene after the last planned action
  double planning_time = 0.0;    ///< seconds, the whole sequence
};

namespace detail {

// The columns of a sequence: base, arm, then every object's movable joints (scene order).
inline void sequenceColumns(const SequenceSetup& setup, std::vector<std::string>& names,
                            std::vector<JointRole>& roles) {
  names.clear();
  roles.clear();
  const VkcState& st = setup.scene.state;
  for (const std::string& b : st.base_joints) names.push_back(b), roles.push_back(JointRole::Base);
  for (const std::string& a : setup.scene.robot.arm_joints) names.push_back(a), roles.push_back(JointRole::Arm);
  for (const VkcObject& o : st.objects)
    for (const ObjectJointValue& j : objectJointValues(st, o.name))
      names.push_back(j.combined_name), roles.push_back(JointRole::Object);
}

// The object links (or obstacle names) that touch `object`'s links within `threshold` at `state`, as pairs
// (object link, other); the robot's links are not counted. Resting objects are one rigid body with the world, so
// their pairs are disallowed first.
inline std::vector<std::pair<std::string, std::string>> objectContacts(const TaskSetup& scene, const VkcState& state,
                                                                       const std::string& object, double threshold) {
  CollisionScene cs(state.model);
  for (const auto& o : scene.obstacles) cs.addObstacle(o);
  const VkcObject& obj = state.object(object);
  for (const std::string& a : obj.links)
    for (const VkcObject& other : state.objects)
      if (other.name != object)
        for (const std::string& b : other.links) cs.allowedCollisions().disallow(a, b);
  Data d(state.model);
  forwardKinematics(state.model, d, state.q);
  cs.update(state.model, d);
  std::vector<std::pair<std::string, std::string>> out;
  for (const Contact& c : cs.contacts(threshold)) {
    const bool a_in = obj.ownsLink(c.name_a), b_in = c.isSelfCollision() && obj.ownsLink(c.name_b);
    if (a_in == b_in) continue;
    const std::string& other = a_in ? c.name_b : c.name_a;
    if (c.isSelfCollision() && state.linkOwner(other) == nullptr) continue;  // a robot link
    out.push_back({a_in ? c.name_a : c.name_b, other});
  }
  return out;
}

// Every link of an object or the obstacle of that name (for allowed pairs).
inline std::vector<std::string> thingLinks(const VkcState& state, const std::string& name) {
  if (state.hasObject(name)) return state.object(name).links;
  return {name};
}

// The TaskSetup the builders of tasks.hpp take, for one action on the current scene: the always-allowed pairs,
// the gripper against the links of `object` and of every held object, and the current contacts of every resting
// Free object (a cube on its pedestal: both static, the pair cannot change; a constant violation of the safety
// distance would only stall the optimizer). A held object's contacts are not among them: they are checked.
inline TaskSetup actionView(const SequenceSetup& setup, const VkcState& state, const std::string& object,
                            const std::optional<GraspSpec>& grasp) {
  TaskSetup v = setup.scene;
  v.state = state;
  v.object = object;
  v.goals.clear();
  if (grasp) {
    v.grasp_link = state.object(object).linkName(grasp->link);
    v.T_grasp_ee = grasp->T_grasp_ee;
  }
  for (const VkcObject& o : state.objects) {
    if (o.name == object || o.attached)
      for (const std::string& g : setup.scene.robot.gripper_links)
        for (const std::string& l : o.links) v.allowed_pairs.push_back({g, l});
    if (o.mount == BaseMount::Free && !o.attached)
      for (const auto& pr : objectContacts(setup.scene, state, o.name, 1e-3)) v.allowed_pairs.push_back(pr);
  }
  return v;
}

// The grasp an action uses: its own, else the scene's.
inline std::optional<GraspSpec> actionGrasp(const SequenceSetup& setup, const Action& a) {
  if (a.grasp) return a.grasp;
  const auto it = setup.grasps.find(a.object);
  if (it == setup.grasps.end()) return std::nullopt;
  return it->second;
}

// The last row of a stage's full-model trajectory.
inline Eigen::VectorXd lastModelQ(const PlanResult& p) {
  return p.model_trajectory.row(p.model_trajectory.rows() - 1).transpose();
}

// A pose goal on `link` with per-component weights (Eq. (3)).
inline PoseGoalSpec poseGoal(const std::string& link, const Eigen::Isometry3d& pose, const Vector6<double>& weights,
                             double tolerance) {
  PoseGoalSpec g;
  g.link = link;
  g.pose = pose;
  g.weights = weights;
  g.tolerance = tolerance;
  return g;
}

// Weight of a region's axis: the goal tolerance spread over the half extent (|w e| <= tol iff |e| <= half).
inline double regionWeight(double half_extent, double tolerance) {
  return half_extent > 0 ? tolerance / half_extent : 1.0;
}

// The same pose moved by dz along world z.
inline Eigen::Isometry3d raised(Eigen::Isometry3d T, double dz) {
  T.translation().z() += dz;
  return T;
}

}  // namespace detail

/// @brief Check a sequence's bookkeeping before anything is planned: the objects exist, what is placed or used
/// is held, what is picked is Free and what is operated Anchored, one object in the hand at a time, grasps and tips
/// exist, the joints exist.
/// @param setup the scene.
/// @param actions the sequence.
/// @return empty if the sequence is well formed, else the first problem, naming the action and the object, e.g.
///   "action 2 (place 'cup'): 'cup' is not held (pick it first)".
inline std::string checkSequence(const SequenceSetup& setup, const std::vector<Action>& actions) {
  const VkcState& st = setup.scene.state;
  std::string held;
  for (const VkcObject& o : st.objects)
    if (o.attached) held = o.name;
  for (std::size_t k = 0; k < actions.size(); ++k) {
    const Action& a = actions[k];
    const std::string at = detail::cat("action ", k + 1, " (", describe(a), "): ");
    if (a.kind == ActionKind::Goto) continue;
    if (!st.hasObject(a.object)) {
      std::string known;
      for (const auto& o : st.objects) known += (known.empty() ? "'" : ", '") + o.name + "'";
      return detail::cat(at, "no object named '", a.object, "' (objects: ", known, ")");
    }
    const VkcObject& o = st.object(a.object);
    if (a.kind == ActionKind::Pick && o.mount != BaseMount::Free)
      return detail::cat(at, "'", a.object, "' is anchored to the scene (articulated furniture): use operate()");
    const bool grasps = a.kind == ActionKind::Grasp || a.kind == ActionKind::Pick ||
                        (a.kind == ActionKind::Operate && held != a.object);
    if (grasps && !held.empty() && held != a.object)
      return detail::cat(at, "the hand already holds '", held, "' (place it first)");
    if (grasps && held == a.object) return detail::cat(at, "'", a.object, "' is already held");
    if (grasps && !detail::actionGrasp(setup, a)) return detail::cat(at, "object '", a.object, "' has no grasp");
    if (grasps && !o.original.hasLink(detail::actionGrasp(setup, a)->link))
      return detail::cat(at, "grasp link '", detail::actionGrasp(setup, a)->link, "' is not a link of '", a.object,
                         "'");
    switch (a.kind) {
      case ActionKind::Grasp: held = a.object; break;
      case ActionKind::Pick:
        if (!(a.lift_height > 0)) return detail::cat(at, "lift height must be > 0, got ", a.lift_height);
        held = a.object;
        break;
      case ActionKind::Place:
        if (held != a.object) return detail::cat(at, "'", a.object, "' is not held (pick it first)");
        if (o.mount != BaseMount::Free)
          return detail::cat(at, "'", a.object, "' is anchored to the scene: it cannot be placed elsewhere");
        if (!a.placement.support.empty() && !st.hasObject(a.placement.support) &&
            std::none_of(setup.scene.obstacles.begin(), setup.scene.obstacles.end(),
                         [&](const StaticObstacle& ob) { return ob.name == a.placement.support; }))
          return detail::cat(at, "unknown support '", a.placement.support, "' (not an object or obstacle)");
        held.clear();
        break;
      case ActionKind::Operate: {
        if (o.mount != BaseMount::Anchored)
          return detail::cat(at, "'", a.object, "' is a free object without joints to operate: use pick()");
        const auto js = objectJointValues(st, a.object);
        if (std::none_of(js.begin(), js.end(), [&](const ObjectJointValue& j) { return j.joint == a.joint; }))
          return detail::cat(at, "'", a.object, "' has no movable joint named '", a.joint, "'");
        held = a.release ? "" : a.object;
        break;
      }
      case ActionKind::Use:
        if (held != a.object) return detail::cat(at, "tool '", a.object, "' is not held (pick it first)");
        if (setup.tips.count(a.object) == 0) return detail::cat(at, "'", a.object, "' has no tip link");
        if (!st.hasObject(a.target)) return detail::cat(at, "no target object named '", a.target, "'");
        break;
      case ActionKind::Goto: break;
    }
  }
  return "";
}

namespace detail {

// Every resting object link with geometry, at its pose in `state`, as an obstacle only the A* grid sees: each
// pair of it with a model link is allowed (see SequenceSetup::objects_in_grid).
inline void addGridOnlyObstacles(PlanningProblem& p, const VkcState& state) {
  Data d(state.model);
  forwardKinematics(state.model, d, state.q);
  for (const VkcObject& o : state.objects) {
    if (o.attached) continue;
    for (const std::string& l : o.links) {
      const int li = state.model.linkIndex(l);
      if (state.model.link(li).collision.empty()) continue;
      const StaticObstacle ob{l + "@grid", d.link_poses[li], state.model.link(li).collision};
      for (const LinkSpec& ml : p.model.links()) p.allowed_pairs.push_back({ml.name, ob.name});
      p.obstacles.push_back(ob);
    }
  }
}

// Plan one stage, record it; false (status and reason set) when it did not validate. The stage's time limit is
// cut to what is left before `deadline` (the whole sequence's).
inline bool runStage(ActionResult& r, const std::string& name, PlanningProblem problem, const VkcState& start,
                     const PlannerOptions& options, const SequenceSetup& setup,
                     std::chrono::steady_clock::time_point deadline) {
  if (setup.objects_in_grid) addGridOnlyObstacles(problem, start);
  StageResult s;
  s.name = name;
  s.start = start;
  PlannerOptions timed = options;
  if (const double left = secondsUntil(deadline); left < timed.time_limit) timed.time_limit = std::max(left, 1e-6);
  s.plan = setup.stage_planner ? setup.stage_planner(problem, timed) : plan(problem, timed);
  s.problem = std::move(problem);
  const bool ok = s.plan.status == PlanStatus::Success;
  if (!ok) {
    r.status = s.plan.status;
    r.reason = cat("stage '", name, "': ", s.plan.reason);
  }
  r.stages.push_back(std::move(s));
  return ok;
}

// The reach stage (hand to the grasp, Eq. (3)) and the attach; `extra` pairs allowed during the reach.
inline bool reachAndAttach(ActionResult& r, const SequenceSetup& setup, VkcState& state, const Action& a,
                           const std::vector<std::pair<std::string, std::string>>& extra,
                           const PlannerOptions& options, std::chrono::steady_clock::time_point deadline) {
  TaskSetup view = actionView(setup, state, a.object, actionGrasp(setup, a));
  view.allowed_pairs.insert(view.allowed_pairs.end(), extra.begin(), extra.end());
  if (!runStage(r, "reach", reachProblem(view), state, options, setup, deadline)) return false;
  state = graspedState(view, lastModelQ(r.stages.back().plan));
  return true;
}

// Tolerance of the base joints' goals of a retreat planned with the base held (m, rad).
inline constexpr double kHeldBaseTolerance = 1e-3;

// Retreat after a release: the hand backs off `distance` along the grasp's retreat direction (GraspSpec::
// retreat_direction in the ee_link frame; -z, the approach axis, by default), the gripper allowed to touch only
// the released object; later stages check that pair again. The whole chain may move; if that plan fails, the
// retreat is planned once more with the base held where the action left it (a joint goal per base joint at its
// value, so the goal configuration is the arm's alone): whole-chain IK for a hand goal beside a doorway can put the
// base through the doorway (the narrow door's handle, pushed open, lies 0.6 m past the wall), where no short motion
// leads, while the arm alone backs the hand off 0.1 m. Only the successful try is kept among the stages.
inline bool retreatStage(ActionResult& r, const SequenceSetup& setup, VkcState& state, const std::string& object,
                         double distance, const PlannerOptions& options, std::chrono::steady_clock::time_point deadline,
                         const Eigen::Vector3d& direction = -Eigen::Vector3d::UnitZ()) {
  if (distance <= 0) return true;
  const std::string ee = setup.scene.robot.ee_link;
  TaskSetup view = actionView(setup, state, object, std::nullopt);  // the gripper against `object` is allowed
  PlanningProblem p = stageProblem(view, state, ee);
  const Eigen::Vector3d d = distance * direction.normalized();
  p.pose_goals.push_back(poseGoal(ee, state.linkPose(ee) * Eigen::Translation3d(d), Vector6<double>::Ones(), 1e-2));
  PlanningProblem held = p;
  if (!runStage(r, "retreat", std::move(p), state, options, setup, deadline)) {
    if (r.status == PlanStatus::InvalidProblem || r.status == PlanStatus::TimeLimit) return false;
    const std::string free_reason = r.reason;
    r.stages.pop_back();
    for (const std::string& b : state.base_joints)
      held.joint_goals.push_back({b, state.q[state.model.qIndex(b)], kHeldBaseTolerance});
    if (!runStage(r, "retreat", std::move(held), state, options, setup, deadline)) {
      r.reason = cat(free_reason, "; with the base held: ", r.reason);
      return false;
    }
  }
  state = state.withConfiguration(lastModelQ(r.stages.back().plan));
  return true;
}

// Pick: reach with the object's support contacts allowed, attach, lift the object straight up with them still
// allowed; afterwards no contact with the support may remain (later stages check the pair again).
inline bool pickStages(ActionResult& r, const SequenceSetup& setup, VkcState& state, const Action& a,
                       const PlannerOptions& first, const PlannerOptions& options,
                       std::chrono::steady_clock::time_point deadline) {
  const auto support = objectContacts(setup.scene, state, a.object, 1e-3);
  if (!reachAndAttach(r, setup, state, a, support, first, deadline)) return false;
  TaskSetup view = actionView(setup, state, a.object, std::nullopt);
  view.allowed_pairs.insert(view.allowed_pairs.end(), support.begin(), support.end());
  const std::string grasp_link = state.object(a.object).grasp_link;
  PlanningProblem lift = stageProblem(view, state, grasp_link);
  lift.pose_goals.push_back(poseGoal(grasp_link, raised(state.linkPose(grasp_link), a.lift_height),
                                     Vector6<double>::Ones(), 1e-2));
  if (!runStage(r, "lift", std::move(lift), state, options, setup, deadline)) return false;
  state = state.withConfiguration(lastModelQ(r.stages.back().plan));
  const auto still = objectContacts(setup.scene, state, a.object, 0.0);
  if (!still.empty()) {
    r.status = PlanStatus::NotConverged;
    r.reason = cat("after the lift '", still.front().first, "' still touches '", still.front().second, "'");
    return false;
  }
  return true;
}

// The carry goal of a Place: the placement raised by its approach height. For a region (half extents) the
// candidate poses on a 0.1 m grid over the region (at most 7 x 7) are tried nearest to the object first (at most
// 12), and the first with a collision-free goal configuration (goalConfiguration(), the IK the planner starts from)
// is taken: a weighted pose goal alone would pull the object to the region's centre, which may be out of reach
// (the middle of a dining table). std::nullopt if no candidate has one.
inline std::optional<Eigen::Isometry3d> carryGoal(const PlanningProblem& carry, const Action& a,
                                                  const Eigen::Vector3d& from, const PlannerOptions& options,
                                                  std::chrono::steady_clock::time_point deadline) {
  const Placement& p = a.placement;
  const int nx = std::min(3, static_cast<int>(p.half_extent.x() / 0.1)),
            ny = std::min(3, static_cast<int>(p.half_extent.y() / 0.1));
  std::vector<Eigen::Isometry3d> candidates;
  for (int i = -nx; i <= nx; ++i)
    for (int j = -ny; j <= ny; ++j)
      candidates.push_back(raised(p.pose * Eigen::Translation3d(i * p.half_extent.x() / std::max(nx, 1),
                                                                 j * p.half_extent.y() / std::max(ny, 1), 0.0),
                                  p.approach_height));
  if (candidates.size() == 1) return candidates.front();
  std::stable_sort(candidates.begin(), candidates.end(), [&](const Eigen::Isometry3d& x, const Eigen::Isometry3d& y) {
    return (x.translation() - from).head<2>().norm() < (y.translation() - from).head<2>().norm();
  });
  for (std::size_t k = 0; k < candidates.size() && k < 12; ++k) {
    PlanningProblem test = carry;
    test.pose_goals.front().pose = candidates[k];
    CollisionScene scene = makeCollisionScene(test);
    if (goalConfiguration(test, scene, options.ik, deadline).found) return candidates[k];
  }
  return std::nullopt;
}

// Place: carry the object's root above the placement (every pair checked), lower it onto the support (only the
// object-support contact allowed), detach it; it must not sink into the support by more than 1 mm.
inline bool placeStages(ActionResult& r, const SequenceSetup& setup, VkcState& state, const Action& a,
                        const PlannerOptions& first, const PlannerOptions& options,
                        std::chrono::steady_clock::time_point deadline) {
  const Placement& p = a.placement;
  const std::string root = state.object(a.object).root_link;
  Vector6<double> w = Vector6<double>::Ones();
  if (p.free_yaw) w[5] = 0.0;
  TaskSetup view = actionView(setup, state, a.object, std::nullopt);
  PlanningProblem carry = stageProblem(view, state, root);
  carry.pose_goals.push_back(poseGoal(root, raised(p.pose, p.approach_height), w, p.tolerance));
  const std::optional<Eigen::Isometry3d> goal =
      carryGoal(carry, a, state.linkPose(root).translation(), first, deadline);
  if (!goal) {
    const bool late = pastDeadline(deadline);
    r.status = late ? PlanStatus::TimeLimit : PlanStatus::GoalUnreachable;
    r.reason = late ? "stage 'carry': the time limit passed while a pose of the placement region was chosen"
                    : "stage 'carry': no pose of the placement region has a collision-free goal configuration";
    return false;
  }
  carry.pose_goals.front().pose = *goal;
  if (!runStage(r, "carry", std::move(carry), state, first, setup, deadline)) return false;
  state = state.withConfiguration(lastModelQ(r.stages.back().plan));
  view = actionView(setup, state, a.object, std::nullopt);
  if (!p.support.empty())
    for (const std::string& l : state.object(a.object).links)
      for (const std::string& s : thingLinks(state, p.support)) view.allowed_pairs.push_back({l, s});
  PlanningProblem lower = stageProblem(view, state, root);
  // aim 3 mm above the rest pose, 3 mm tolerance: the object ends resting within 0..6 mm of it, never below
  lower.pose_goals.push_back(
      poseGoal(root, raised(state.linkPose(root), 0.003 - p.approach_height), Vector6<double>::Ones(), 3e-3));
  if (!runStage(r, "lower", std::move(lower), state, options, setup, deadline)) return false;
  state = detach(state.withConfiguration(lastModelQ(r.stages.back().plan)), a.object);
  const auto sunk = objectContacts(setup.scene, state, a.object, -1e-3);
  if (!sunk.empty()) {
    r.status = PlanStatus::NotConverged;
    r.reason = cat("placed '", sunk.front().first, "' penetrates '", sunk.front().second, "' by more than 1 mm");
    return false;
  }
  return retreatStage(r, setup, state, a.object, a.retreat_distance, options, deadline);
}

// The grid of base placements around the act's hand goal (Action::base_on_start_side): distances from the hand
// (m; the UR5e's shoulder sits over the base link and reaches about 0.9 m at handle height, so a base beside a
// doorway stands near the edge of that reach, and the free placements there are small), the step of their bearing
// (rad), the headings tried about the bearing of the hand (rad, both ways), and the seeds kept.
inline constexpr double kActRingInner = 0.8, kActRingOuter = 1.05, kActRingRadialStep = 0.025;
inline constexpr double kActRingStep = M_PI / 60;
inline constexpr double kActRingTurn = 1.2, kActRingTurnStep = 0.2;
inline constexpr int kActSeedCount = 6;

// The start's side of an act on a closed chain (Action::base_on_start_side): the half plane, bounded by the vertical
// plane through the object's fixed root perpendicular to the hand's horizontal displacement over the act, that holds
// the base at the act's start. `side(p)` >= 0 on it (m).
struct ActStartSide {
  Eigen::Vector2d root = Eigen::Vector2d::Zero();     ///< the fixed root's (x, y)
  Eigen::Vector2d normal = Eigen::Vector2d::UnitX();  ///< unit, pointing into the start's side
  double side(const Eigen::Vector2d& p) const { return (p - root).dot(normal); }
};

// The act's goal of the hand: its world pose with the goal joints of `held` (the act with each opened latch's key
// held, withHeldLatchKeys()) at their values and the root where the closed chain holds it; that configuration
// (`q_goal`, the start's other joints); the start's side. False if there is no closed chain or planar base, or
// the hand does not move.
inline bool actGoalHand(const PlanningProblem& held, const std::string& ee, Eigen::VectorXd& q_goal,
                        Eigen::Isometry3d& T_world_ee, ActStartSide& side) {
  const Model& m = held.model;
  int ix = -1, iy = -1, iyaw = -1;
  planarBaseIndices(held, ix, iy, iyaw);
  if (held.closed_chains.empty() || !m.hasLink(ee) || ix < 0) return false;
  q_goal = held.start;
  for (const JointGoalSpec& g : held.joint_goals) q_goal[m.qIndex(g.joint)] = g.value;
  const int ie = m.linkIndex(ee), it = m.linkIndex(held.closed_chains.front().link);
  Data d(m);
  forwardKinematics(m, d, held.start);
  const Eigen::Vector3d hand_start = d.link_poses[ie].translation();
  forwardKinematics(m, d, q_goal);
  const Eigen::Isometry3d T_ee_tip(d.link_poses[ie].inverse() * d.link_poses[it]);
  T_world_ee = held.closed_chains.front().pose * T_ee_tip.inverse();
  const Eigen::Vector2d move = (T_world_ee.translation() - hand_start).head<2>();
  if (move.norm() < 1e-3) return false;
  side.root = held.closed_chains.front().pose.translation().head<2>();
  side.normal = move.normalized();
  if (side.side(Eigen::Vector2d(held.start[ix], held.start[iy])) < 0) side.normal = -side.normal;
  return true;
}

// Base placements (x, y, yaw) on the grid around `hand` (kActRing*) on the start's side, nearest the start first
// (distance plus 0.3 m per radian of turn).
inline std::vector<Eigen::Vector3d> actRingPlacements(const Eigen::Vector2d& hand, const ActStartSide& side,
                                                      const Eigen::Vector3d& from) {
  std::vector<std::pair<double, Eigen::Vector3d>> ranked;
  const int radii = static_cast<int>(std::lround((kActRingOuter - kActRingInner) / kActRingRadialStep));
  const int bearings = static_cast<int>(std::lround(2 * M_PI / kActRingStep));
  const int turns = static_cast<int>(std::lround(kActRingTurn / kActRingTurnStep));
  for (int i = 0; i <= radii; ++i)
    for (int k = 0; k < bearings; ++k) {
      const double r = kActRingInner + i * kActRingRadialStep, phi = k * kActRingStep;
      const Eigen::Vector2d p = hand + r * Eigen::Vector2d(std::cos(phi), std::sin(phi));
      if (side.side(p) < 0) continue;
      for (int t = -turns; t <= turns; ++t) {
        const double yaw = from.z() + std::remainder(phi + M_PI + t * kActRingTurnStep - from.z(), 2 * M_PI);
        ranked.push_back({(p - from.head<2>()).norm() + 0.3 * std::abs(yaw - from.z()), {p.x(), p.y(), yaw}});
      }
    }
  std::stable_sort(ranked.begin(), ranked.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  std::vector<Eigen::Vector3d> out;
  out.reserve(ranked.size());
  for (const auto& r : ranked) out.push_back(r.second);
  return out;
}

// Act goal seeds on the start's side (Action::base_on_start_side). Nothing changes when the planner's own first goal
// configuration (goalConfiguration() of the act with its latch keys held, as plan() runs it) already puts the base
// on the start's side. Otherwise: base placements on the grid around the hand's goal (actRingPlacements()), and at
// each the arm in every branch of the closed-form UR IK (solveUrIkForLink(): the hand exactly at its goal, so the
// closed chain holds); the first kActSeedCount collision-free ones become GoalIkOptions::seeds, and
// GoalIkOptions::score ranks solutions by their distance to the start in joint space plus 1e3 for a base off the
// start's side (the planner's retries, which draw their seeds, keep to that side too). A placement whose base link
// collides is left after its first branch. Options unchanged without a UR arm, a closed chain or a moving hand.
inline void actGoalSeeds(const PlanningProblem& act, const RobotInfo& robot, PlannerOptions& options) {
  const PlanningProblem held = withHeldLatchKeys(act, latchesOpenedByGoal(act, options));
  const Model& m = held.model;
  Eigen::VectorXd q_goal;
  Eigen::Isometry3d T_world_ee;
  ActStartSide side;
  if (!actGoalHand(held, robot.ee_link, q_goal, T_world_ee, side) || !m.hasLink(robot.base_link)) return;
  UrIkGeometry g;
  try {
    g = urIkGeometry(m);
  } catch (const InvalidArgument&) {
    return;  // not a UR arm: the drawn seeds only
  }
  int ix = -1, iy = -1, iyaw = -1;
  planarBaseIndices(held, ix, iy, iyaw);
  auto onSide = [side, ix, iy](const Eigen::VectorXd& q) { return side.side(Eigen::Vector2d(q[ix], q[iy])) >= 0; };
  CollisionScene scene = makeCollisionScene(held);
  const GoalConfigurationResult own = goalConfiguration(held, scene, options.ik);
  if (own.found && onSide(own.q)) return;  // the planner's own goal: plan() as without the option
  const Eigen::Isometry3d F = urFlangeToLink(m, g, robot.ee_link);
  Data d(m);
  Eigen::Matrix<double, 6, 1> ref;
  for (int i = 0; i < 6; ++i) ref[i] = held.start[g.q_index[i]];
  const std::string& base = robot.base_link;
  std::vector<Eigen::VectorXd> seeds;
  const Eigen::Vector3d from(held.start[ix], held.start[iy], held.start[iyaw]);
  for (const Eigen::Vector3d& b : actRingPlacements(T_world_ee.translation().head<2>(), side, from)) {
    if (static_cast<int>(seeds.size()) >= kActSeedCount) break;
    Eigen::VectorXd q = q_goal;
    q[ix] = b.x(), q[iy] = b.y(), q[iyaw] = b.z();
    forwardKinematics(m, d, q);
    const UrIkResult ik = solveUrIkForLink(g, d.link_poses[g.base_link].inverse() * T_world_ee, F, ref);
    for (const UrIkSolution& s : ik.solutions) {
      if (static_cast<int>(seeds.size()) >= kActSeedCount) break;
      Eigen::VectorXd c = q;
      for (int i = 0; i < 6; ++i) c[g.q_index[i]] = s.q[i];
      forwardKinematics(m, d, c);
      scene.update(m, d);
      if (!scene.isColliding(0.0)) {
        seeds.push_back(c);
        continue;
      }
      const std::vector<Contact> cs = scene.contacts(0.0);
      if (std::all_of(cs.begin(), cs.end(), [&](const Contact& x) { return x.name_a == base || x.name_b == base; }))
        break;  // the base link itself collides: no arm branch frees it
    }
  }
  options.ik.seeds = seeds;
  const Eigen::VectorXd start = held.start;
  options.ik.score = [start, onSide](const Eigen::VectorXd& q) {
    return (q - start).squaredNorm() + (onSide(q) ? 0.0 : 1e3);
  };
}

// An act's goal placements that turn the base far (GoalIkOptions::variants, actTurnVariants()): a goal solution whose
// base yaw is more than kActLongTurn from the start's gets variants with the base at the solution's position and its
// yaw within kActTurnCount steps of kActTurnStep of the start's (rad). The act's initialization (the base path,
// projected onto the closed chain of Eq. (2) waypoint by waypoint) cannot hold the chain while the base turns about
// 3 rad holding the handle (the cabinet's door swung toward the robot): that attempt's optimization fails, slowly,
// and a retry with other seeds is needed. A solution that turns less keeps the search as it was. Only a revolute act
// (a hinge: the handle's heading turns with it, so the goal search ranks placements that follow it around) gets the
// variants; a prismatic act (a drawer) keeps the search as it was: its handle keeps its heading, and a variant turned
// back toward the start's yaw can put the base beside the drawer into the furniture around it.
inline constexpr double kActLongTurn = 2.5, kActTurnStep = 0.5;
inline constexpr int kActTurnCount = 3;

// Add act goal variants for long base turns (see kActLongTurn) to `options.ik.variants` (the hook it had is kept and
// called first): for a solution of the act's size whose base turns more than kActLongTurn, every closed-form UR IK
// branch (solveUrIk()) that keeps the hand where the solution puts it (so the closed chain still holds), with the base
// at the solution's position and its yaw at the start's plus k kActTurnStep, |k| <= kActTurnCount. goalConfiguration()
// keeps the variants within the limits that are collision-free, and returns the nearest of all to the start, so a
// placement that turns back toward the start's heading wins. Options unchanged without a UR arm or a planar base, or
// when `act_joint` (the act's goal joint) is not a revolute joint of the act's model (see kActLongTurn).
inline void actTurnVariants(const PlanningProblem& act, const std::string& act_joint, PlannerOptions& options) {
  if (!act.model.hasJoint(act_joint) || act.model.joint(act.model.jointIndex(act_joint)).type != JointType::Revolute)
    return;
  int ix = -1, iy = -1, iyaw = -1;
  planarBaseIndices(act, ix, iy, iyaw);
  if (ix < 0 || act.closed_chains.empty()) return;
  std::shared_ptr<const UrIkGeometry> g;
  try {
    g = std::make_shared<const UrIkGeometry>(urIkGeometry(act.model));
  } catch (const InvalidArgument&) {
    return;  // not a UR arm
  }
  const auto model = std::make_shared<const Model>(act.model);
  const int nq = act.model.nq();
  const double start_yaw = act.start[iyaw];
  auto previous = options.ik.variants;
  options.ik.variants = [previous, model, g, nq, iyaw, start_yaw](const Eigen::VectorXd& q) {
    std::vector<Eigen::VectorXd> out = previous ? previous(q) : std::vector<Eigen::VectorXd>{};
    if (q.size() != nq || std::abs(q[iyaw] - start_yaw) <= kActLongTurn) return out;
    Data d(*model);
    forwardKinematics(*model, d, q);
    const Eigen::Isometry3d flange = d.link_poses[g->flange_link];  // the hand's pose, kept
    Eigen::Matrix<double, 6, 1> ref;
    for (int j = 0; j < 6; ++j) ref[j] = q[g->q_index[j]];
    for (int k = -kActTurnCount; k <= kActTurnCount; ++k) {
      Eigen::VectorXd b = q;
      b[iyaw] = start_yaw + k * kActTurnStep;
      forwardKinematics(*model, d, b);
      for (const UrIkSolution& s : solveUrIk(*g, d.link_poses[g->base_link].inverse() * flange, ref).solutions) {
        Eigen::VectorXd v = b;
        for (int j = 0; j < 6; ++j) v[g->q_index[j]] = s.q[j];
        out.push_back(v);
      }
    }
    return out;
  };
}

// Operate: reach and attach unless held, then ONE joint goal on the closed chain (actProblem(), Eq. (2));
// release the handle at the end if asked (the object rests at its new joint value).
inline bool operateStages(ActionResult& r, const SequenceSetup& setup, VkcState& state, const Action& a,
                          const PlannerOptions& first, const PlannerOptions& options,
                          std::chrono::steady_clock::time_point deadline) {
  const bool held = state.object(a.object).attached;
  if (!held && !reachAndAttach(r, setup, state, a, {}, first, deadline)) return false;
  TaskSetup view = actionView(setup, state, a.object, std::nullopt);
  view.goals = {{state.object(a.object).jointName(a.joint), a.value, a.joint_tolerance}};
  PlannerOptions act_options = held ? first : options;
  PlanningProblem act = actProblem(view, state);
  if (a.base_on_start_side) actGoalSeeds(act, setup.scene.robot, act_options);
  if (act_options.base.model == BaseModel::Holonomic) actTurnVariants(act, view.goals.front().joint, act_options);
  if (!runStage(r, "act", std::move(act), state, act_options, setup, deadline)) return false;
  state = state.withConfiguration(lastModelQ(r.stages.back().plan));
  if (!a.release) return true;
  state = detach(state, a.object);
  const std::optional<GraspSpec> g = actionGrasp(setup, a);
  return retreatStage(r, setup, state, a.object, a.retreat_distance, options, deadline,
                      g ? g->retreat_direction : Eigen::Vector3d(-Eigen::Vector3d::UnitZ()));
}

// Use: the held tool's tip to the target (Eq. (3)); the tip (or the link that carries it, if the tip frame has no
// geometry) may touch the target's links.
inline bool useStage(ActionResult& r, const SequenceSetup& setup, VkcState& state, const Action& a,
                     const PlannerOptions& first, std::chrono::steady_clock::time_point deadline) {
  const VkcObject& tool = state.object(a.object);
  const std::string tip = tool.linkName(setup.tips.at(a.object));
  int tip_body = state.model.linkIndex(tip);
  if (state.model.link(tip_body).collision.empty() && state.model.parentLink(tip_body) >= 0)
    tip_body = state.model.parentLink(tip_body);
  TaskSetup view = actionView(setup, state, a.object, std::nullopt);
  for (const std::string& l : state.object(a.target).links)
    view.allowed_pairs.push_back({state.model.link(tip_body).name, l});
  PlanningProblem p = stageProblem(view, state, tip);
  const Eigen::Isometry3d T_target = state.linkPose(state.object(a.target).root_link);
  p.pose_goals.push_back(
      poseGoal(tip, T_target * a.tool_goal.T_target_tip, a.tool_goal.weights, a.tool_goal.tolerance));
  if (!runStage(r, "use", std::move(p), state, first, setup, deadline)) return false;
  state = state.withConfiguration(lastModelQ(r.stages.back().plan));
  return true;
}

// Weight of the turn's goal search on the base's distance from the region's centre line (1/m^2; turnOnCentreLine()).
inline constexpr double kTurnLineWeight = 10.0;
// How far the turn's end may lie from the region's centre line when the region's yaw is held (m; gotoStage()): the
// goto that follows drives along the line, and beside the narrow door's panel a base 9 mm off it does not fit.
inline constexpr double kTurnLineTolerance = 0.002;

/// @brief The point of the line through `center` along heading `yaw` (rad) nearest `at` (m, world x, y): where a
/// goto's turn stage (gotoStage(), turnOnCentreLine()) puts the base on a region's centre line.
inline Eigen::Vector2d centreLinePoint(const Eigen::Vector2d& center, double yaw, const Eigen::Vector2d& at) {
  const Eigen::Vector2d dir(std::cos(yaw), std::sin(yaw));
  return center + dir * (at - center).dot(dir);
}

// The goal search of a goto's "turn" stage (BaseRegion::turn_first) with the region's yaw held: the base's x, y are
// free in that goal, and the search returns the solution nearest the start in joint space, which beside a doorway
// can be 0.5 m off the line through the region's centre along its heading (the narrow door: the doorway's centre
// line, where a base heading along it fits with millimetres to spare); the goto from there enters the doorway at an
// angle and scrapes a jamb or the panel. Here the solutions are ranked by that distance too (kTurnLineWeight per m^2,
// besides the squared joint distance), and the base's projection onto the line (centreLinePoint()), facing the
// region, is the first seed. `center`, `yaw`: the region's; `p`: the turn problem.
inline void turnOnCentreLine(const PlanningProblem& p, const Eigen::Vector2d& center, double yaw,
                             PlannerOptions& options) {
  int ix = -1, iy = -1, iyaw = -1;
  planarBaseIndices(p, ix, iy, iyaw);
  if (ix < 0) return;
  const Eigen::Vector2d dir(std::cos(yaw), std::sin(yaw));
  auto offLine = [center, dir](double x, double y) {
    const Eigen::Vector2d v = Eigen::Vector2d(x, y) - center;
    return v.x() * dir.y() - v.y() * dir.x();
  };
  Eigen::VectorXd seed = p.start;
  const Eigen::Vector2d on = centreLinePoint(center, yaw, Eigen::Vector2d(p.start[ix], p.start[iy]));
  seed[ix] = on.x(), seed[iy] = on.y();
  seed[iyaw] = p.start[iyaw] + std::remainder(std::atan2(center.y() - on.y(), center.x() - on.x()) - p.start[iyaw],
                                              2 * M_PI);
  options.ik.seeds.insert(options.ik.seeds.begin(), seed);
  const Eigen::VectorXd start = p.start;
  options.ik.score = [start, ix, iy, offLine](const Eigen::VectorXd& q) {
    const double off = offLine(q[ix], q[iy]);
    return (q - start).squaredNorm() + kTurnLineWeight * off * off;
  };
}

/// @brief The initial \f$\mu\f$ of a goto's region goal (Eq. (3) on the base link; gotoStage()): `penalty` (the
/// options' `pose_goal_penalty`) over the smaller of the region's x, y weights `w` (regionWeight(): tolerance / half
/// extent, so a weighted error at the tolerance is the base at the region's edge). The goal's rows are the weighted
/// errors, so with the plain penalty a metre of the base's distance from the region costs only
/// `penalty` x w (0.5 for the narrow door's doorway, w = 0.05), less than the base velocity's pull of Eq. (1): the
/// first penalty pass gives the goal up and the SCO needs a second (the narrow door's goto: 13-24 SQP iterations; with
/// this penalty 1 QP each over BM_Household/1's 10 starts at a6f0271). The base link's x, y rows are linear in the
/// planar base's joints, so a larger \f$\mu\f$ costs the trust region nothing there (planner.hpp's note on pose
/// goals concerns the arm's curved rows). A weight of 0 (a free axis) is left out; unchanged (`penalty`) when no
/// weight is in (0, 1).
inline double gotoGoalPenalty(double penalty, const Vector6<double>& w) {
  double smallest = 1.0;
  for (int i = 0; i < 2; ++i)
    if (w[i] > 0.0) smallest = std::min(smallest, w[i]);
  return penalty / smallest;
}

// Goto: the base link into the region (x, y within the half extents, yaw held or free). With `stow_arm` the chain
// ends at the end effector and every arm joint has its home value as a goal; with `turn_first` a "turn" stage comes
// first: the base yaw at the bearing of the region's centre, x and y free (weights 0), the arm stowed as above; with
// the region's yaw held, the turn ends on the region's centre line (within kTurnLineTolerance across it, free along
// it) facing along it, at the bearing of the centre from the base's projection onto the line (centreLinePoint()),
// and its goal search prefers the base on the line (turnOnCentreLine()). Facing the centre from where the base stands
// instead (beside the narrow door, 0.09 rad off the doorway's heading), the goal search can return a base 0.7 m off
// the line, whose turn sweeps a finger over the open panel; and from a turn's end 9 mm off the line the goto
// scrapes the panel.
inline bool gotoStage(ActionResult& r, const SequenceSetup& setup, VkcState& state, const Action& a,
                      const PlannerOptions& first, std::chrono::steady_clock::time_point deadline) {
  const BaseRegion& g = a.region;
  const std::string base = state.base_link;
  const RobotInfo& robot = setup.scene.robot;
  auto problem = [&](const Eigen::Isometry3d& T, const Vector6<double>& w) {
    const std::string tip = g.stow_arm ? robot.ee_link : base;
    PlanningProblem p = stageProblem(actionView(setup, state, "", std::nullopt), state, tip);
    p.pose_goals.push_back(poseGoal(base, T, w, g.tolerance));
    if (g.stow_arm)
      for (std::size_t i = 0; i < robot.arm_joints.size(); ++i)
        p.joint_goals.push_back({robot.arm_joints[i], robot.home[i], 0.05});
    return p;
  };
  const Eigen::Vector3d at = state.linkPose(base).translation();
  if (g.turn_first && (g.center - at.head<2>()).norm() > 1e-6) {  // (a base on the centre has no bearing)
    // the bearing of the centre, x and y free; with the region's yaw held, from the base's point on the centre line,
    // and the turn ends on that line (within kTurnLineTolerance across it, anywhere along it), facing along it
    Eigen::Vector2d from = at.head<2>();
    Vector6<double> w = Vector6<double>::Ones();
    w[0] = w[1] = 0.0;
    if (!g.free_yaw) {
      const Eigen::Vector2d on = centreLinePoint(g.center, g.yaw, from);
      if ((g.center - on).norm() > 1e-6) from = on, w[1] = regionWeight(kTurnLineTolerance, g.tolerance);
    }
    const double bearing = std::atan2(g.center.y() - from.y(), g.center.x() - from.x());
    const Eigen::Isometry3d facing = planarPose(from.x(), from.y(), at.z(), bearing);
    PlanningProblem turn = problem(facing, w);
    PlannerOptions turn_options = first;
    if (!g.free_yaw) turnOnCentreLine(turn, g.center, g.yaw, turn_options);
    if (!runStage(r, "turn", std::move(turn), state, turn_options, setup, deadline)) return false;
    state = state.withConfiguration(lastModelQ(r.stages.back().plan));
  }
  const Eigen::Isometry3d T = planarPose(g.center.x(), g.center.y(), at.z(), g.yaw);
  Vector6<double> w = Vector6<double>::Ones();
  w[0] = regionWeight(g.half_extent.x(), g.tolerance);
  w[1] = regionWeight(g.half_extent.y(), g.tolerance);
  if (g.free_yaw) w[5] = 0.0;
  PlannerOptions goto_options = first;
  goto_options.pose_goal_penalty = gotoGoalPenalty(first.pose_goal_penalty, w);
  if (!runStage(r, "goto", problem(T, w), state, goto_options, setup, deadline)) return false;
  state = state.withConfiguration(lastModelQ(r.stages.back().plan));
  return true;
}

// One try of an action from `state`; `first` are the options of its first stage (retries vary its IK seed).
inline ActionResult planActionOnce(const SequenceSetup& setup, const VkcState& start, const Action& a,
                                   const PlannerOptions& first, const PlannerOptions& options,
                                   std::chrono::steady_clock::time_point deadline) {
  ActionResult r;
  r.action = a;
  VkcState state = start;
  bool ok = false;
  try {
    switch (a.kind) {
      case ActionKind::Grasp: ok = reachAndAttach(r, setup, state, a, {}, first, deadline); break;
      case ActionKind::Pick: ok = pickStages(r, setup, state, a, first, options, deadline); break;
      case ActionKind::Place: ok = placeStages(r, setup, state, a, first, options, deadline); break;
      case ActionKind::Operate: ok = operateStages(r, setup, state, a, first, options, deadline); break;
      case ActionKind::Use: ok = useStage(r, setup, state, a, first, deadline); break;
      case ActionKind::Goto: ok = gotoStage(r, setup, state, a, first, deadline); break;
    }
  } catch (const std::exception& e) {
    r.status = PlanStatus::InvalidProblem;
    r.reason = e.what();
  }
  if (ok) r.status = PlanStatus::Success, r.reason.clear();
  r.end_state = state;
  return r;
}

}  // namespace detail

/// @brief Plan one action from a scene state, with retries.
///
/// Multiple initializations as in planTask(): when a try fails (any stage), the whole action is planned again
/// with its first stage's goal configuration drawn from other IK seeds (seed + 7919 k, the unperturbed seed
/// skipped), up to `attempts` tries, while less than `options.time_limit` has passed since the action started.
/// Bad input (InvalidProblem) is not retried. Every stage's time limit is cut to what is left before `deadline`,
/// and no retry starts after it.
/// @param setup the scene (obstacles, always-allowed pairs, grasps, tips).
/// @param state the scene at the action's start.
/// @param action the action (checked by checkSequence() beforehand).
/// @param options planner settings of every stage.
/// @param attempts largest number of tries (>= 1).
/// @param first_try index of the first try (its IK seed is seed + 7919 first_try; 0: the unperturbed seed too).
/// @param deadline the end of the whole task's time (steady clock; the default: none).
/// @return the stages of the last try, the scene after the action, the status.
inline ActionResult planAction(const SequenceSetup& setup, const VkcState& state, const Action& action,
                               const PlannerOptions& options = {}, int attempts = 2, int first_try = 0,
                               std::chrono::steady_clock::time_point deadline = detail::noDeadline()) {
  const auto t0 = std::chrono::steady_clock::now();
  ActionResult r;
  std::string earlier;
  PlannerOptions first = options;
  int k = first_try;
  for (; k < first_try + std::max(1, attempts); ++k) {
    // no retry after the time limit
    if (k > first_try && (detail::secondsSince(t0) >= options.time_limit || detail::pastDeadline(deadline))) break;
    if (k > 0) {
      first.ik.seed = options.ik.seed + 7919u * static_cast<unsigned>(k);
      first.ik.try_unperturbed_seed = false;
    }
    r = detail::planActionOnce(setup, state, action, first, options, deadline);
    if (r.status == PlanStatus::Success || r.status == PlanStatus::InvalidProblem) {
      ++k;
      break;
    }
    earlier += detail::cat("try ", k + 1, ": ", r.reason, "\n");
  }
  r.attempts = k - first_try;
  r.planning_time = detail::secondsSince(t0);
  if (r.status != PlanStatus::Success && r.attempts > 1) r.reason = earlier;  // every try's reason
  r.failed_tries = earlier;
  return r;
}

/// @brief Check a joined sequence independently of the optimizer: every stage's rows of the JOINED trajectory
/// (mapped back onto that stage's chain by joint name) against that stage's problem with validatePlan()
/// (collision, limits of Eqs. (4), (5), closed chains of Eq. (2), the goal of Eq. (3)), and continuity at every
/// join (the shared row is the end of one stage and the start of the next; the steps into and out of it respect
/// the velocity limit).
///
/// The acceleration at a join is reported (`join_accelerations`), not checked: each stage is its own optimization
/// and its end velocity is free, so at a grasp or release instant the motion may change its speed abruptly.
///
/// A stage whose rows, mapped back onto its chain, are bit for bit the trajectory of its own complete and valid
/// PlanResult::validation, made with the same tolerances (sameValidationOptions()), keeps that report instead of a
/// second identical validatePlan() (`reused`); the joins and the columns are checked in every case.
/// @param result a planned sequence.
/// @param options the planner settings it was planned with (velocity and acceleration limits, tolerances).
/// @return the report; valid only if every check holds.
inline SequenceValidation validateSequence(const SequenceResult& result, const PlannerOptions& options = {}) {
  SequenceValidation v;
  std::ostringstream why;
  ValidationOptions vopt = options.validation;
  vopt.velocity_limit = options.velocity_limit;
  vopt.acceleration_limit = options.acceleration_limit;
  vopt.base = options.base;  // a differential-drive base: the lateral slip is checked on the joined motion too
  const Eigen::MatrixXd& X = result.trajectory;
  std::vector<const StageResult*> stages;
  for (const ActionResult& a : result.actions)
    for (const StageResult& s : a.stages)
      if (s.first_row >= 0) stages.push_back(&s);
  for (std::size_t k = 0; k < stages.size(); ++k) {
    const StageResult& s = *stages[k];
    const Chain& chain = s.problem.chain;
    Eigen::MatrixXd traj(s.last_row - s.first_row + 1, chain.nq());
    for (int t = s.first_row; t <= s.last_row; ++t) {
      Eigen::VectorXd q = s.start.q;
      for (std::size_t c = 0; c < result.joint_names.size(); ++c)
        if (s.start.model.hasJoint(result.joint_names[c]) &&
            s.start.model.jointQIndex(s.start.model.jointIndex(result.joint_names[c])) >= 0)
          q[s.start.model.qIndex(result.joint_names[c])] = X(t, static_cast<Eigen::Index>(c));
      traj.row(t - s.first_row) = chain.fromModelQ(q).transpose();
    }
    for (const std::string& j : chain.joint_names)
      if (std::find(result.joint_names.begin(), result.joint_names.end(), j) == result.joint_names.end())
        why << "stage " << k + 1 << " ('" << s.name << "'): chain joint '" << j << "' is not a column\n";
    const ValidationReport& own = s.plan.validation;  // the stage's own check of this problem in plan()
    const bool reuse = own.valid && own.complete && sameValidationOptions(own.options, vopt) &&
                       s.plan.trajectory.rows() == traj.rows() && s.plan.trajectory.cols() == traj.cols() &&
                       (s.plan.trajectory.array() == traj.array()).all();
    v.reused.push_back(reuse);
    if (reuse) {
      v.stages.push_back(own);
    } else {
      CollisionScene scene = makeCollisionScene(s.problem);
      v.stages.push_back(validatePlan(s.problem, traj, scene, vopt));
    }
    if (!v.stages.back().valid) why << "stage " << k + 1 << " ('" << s.name << "'): " << v.stages.back().reason;
    if (k == 0) continue;
    // the join: the previous stage's own last waypoint is this stage's start, and the steps around it are bounded
    const StageResult& p = *stages[k - 1];
    const int j = s.first_row;
    const Eigen::MatrixXd prev_end = detail::gatherColumns(result.joint_names, p.plan.model_trajectory.bottomRows(1),
                                                           p.plan.model_joint_names);
    v.max_join_gap = std::max(v.max_join_gap, (prev_end.row(0) - X.row(j)).cwiseAbs().maxCoeff());
    double step = 0.0, acc = 0.0;
    if (j >= 1) step = std::max(step, (X.row(j) - X.row(j - 1)).cwiseAbs().maxCoeff());
    if (j + 1 < X.rows()) step = std::max(step, (X.row(j + 1) - X.row(j)).cwiseAbs().maxCoeff());
    if (j >= 1 && j + 1 < X.rows()) acc = (X.row(j - 1) - 2 * X.row(j) + X.row(j + 1)).cwiseAbs().maxCoeff();
    v.join_steps.push_back(step);
    v.join_accelerations.push_back(acc);
    if (step > options.velocity_limit + vopt.motion_tolerance)
      why << "join at row " << j << ": step " << step << " above the velocity limit " << options.velocity_limit << "\n";
  }
  if (v.max_join_gap > 1e-9) why << "the stages do not join: gap " << v.max_join_gap << "\n";
  if (stages.empty()) why << "no planned stage\n";
  v.reason = why.str();
  v.valid = v.reason.empty();
  return v;
}

namespace detail {

// Append an action's stages to the joined trajectory (shared waypoints once) and record their rows.
inline void appendStages(SequenceResult& res, ActionResult& a) {
  for (StageResult& s : a.stages) {
    if (s.plan.model_trajectory.rows() == 0) continue;
    const Eigen::MatrixXd seg = gatherColumns(res.joint_names, s.plan.model_trajectory, s.plan.model_joint_names);
    const bool first = res.trajectory.rows() == 0;
    if (!first) res.joins.push_back(static_cast<int>(res.trajectory.rows()) - 1);
    res.trajectory = joinStages(res.trajectory, seg);
    s.last_row = static_cast<int>(res.trajectory.rows()) - 1;
    s.first_row = s.last_row - static_cast<int>(seg.rows()) + 1;
  }
  int lo = -1, hi = -1;
  for (const StageResult& s : a.stages)
    if (s.first_row >= 0) hi = s.last_row, lo = lo < 0 ? s.first_row : lo;
  if (lo >= 0)
    a.metrics = computeMetrics(res.trajectory.middleRows(lo, hi - lo + 1), res.roles,
                               a.status == PlanStatus::Success, a.planning_time);
}

// A Grasp (or a Pick) and the action it serves (operate the grasped handle, place or use the object), retried
// together: try t plans the grasp with IK seed + 7919 t, then the next action once; no retry after the time limit
// (counted from the unit's start) or `deadline`. Returns the results of the last try (the second empty if the
// grasp failed); the grasp's `attempts` and `failed_tries` count the unit's tries.
inline std::pair<ActionResult, ActionResult> planGraspUnit(const SequenceSetup& setup, const VkcState& state,
                                                           const Action& grasp_action, const Action& next,
                                                           const PlannerOptions& options, int attempts,
                                                           std::chrono::steady_clock::time_point deadline) {
  const auto t0 = std::chrono::steady_clock::now();
  std::pair<ActionResult, ActionResult> r;
  std::string earlier;
  int tries = 0;
  for (int t = 0; t < std::max(1, attempts); ++t) {
    if (t > 0 && (secondsSince(t0) >= options.time_limit || pastDeadline(deadline))) break;
    ++tries;
    r.first = planAction(setup, state, grasp_action, options, 1, t, deadline);
    r.second = ActionResult{};
    if (r.first.status == PlanStatus::InvalidProblem) break;
    if (r.first.status == PlanStatus::Success) {
      r.second = planAction(setup, r.first.end_state, next, options, 1, 0, deadline);
      if (r.second.status == PlanStatus::Success || r.second.status == PlanStatus::InvalidProblem) break;
    }
    const bool grasp_failed = r.first.status != PlanStatus::Success;
    const ActionResult& failed = grasp_failed ? r.first : r.second;
    earlier += cat("try ", t + 1, ": ", describe(grasp_failed ? grasp_action : next), ": ", failed.reason, "\n");
  }
  r.first.attempts = tries;
  r.first.failed_tries = earlier;
  return r;
}

// Record a planned action in the sequence; false (status and reason of `res` set by the caller) if it failed.
inline bool recordAction(SequenceResult& res, ActionResult a, std::size_t index, std::string& why) {
  appendStages(res, a);
  const bool ok = a.status == PlanStatus::Success;
  why = cat("action ", index + 1, " (", describe(a.action), "): ", a.reason);
  if (ok) res.final_state = a.end_state;
  res.actions.push_back(std::move(a));
  return ok;
}

}  // namespace detail

/// @brief The actions of a scene task: its own list (SceneTask::actions, from a scene file) if it has one, else
/// the list derived as the paper states the task, with no intermediate goal: an articulated object's
/// task is operate() to its ONE joint goal (then goTo() its base goal, if it has one: the narrow door's "pass
/// through"); a task with a target on which a Free object goes is pick() then place() anywhere on the target
/// (placementOn()).
/// @param scene the scene.
/// @param task_name the task (e.g. "open_fridge", "pick_place").
/// @return the actions, for planSequence().
/// @throws vkc::InvalidArgument naming the task if it is neither shape.
inline std::vector<Action> sceneTaskActions(const Scene& scene, const std::string& task_name) {
  const SceneTask& t = sceneTask(scene, task_name);
  if (!t.actions.empty()) return t.actions;  // the scene file's own list
  std::vector<Action> acts;
  if (!t.joint_goals.empty()) {
    check(t.joint_goals.size() == 1, "sceneTaskActions: task '", task_name, "' has ", t.joint_goals.size(),
          " joint goals; an operate action takes ONE");
    acts.push_back(operate(t.object, t.joint_goals.begin()->first, t.joint_goals.begin()->second));
    if (t.base_goal) {
      BaseRegion g;
      g.center = t.base_goal->head<2>();
      g.half_extent = Eigen::Vector2d(0.2, 0.2);
      g.yaw = t.base_goal->z();
      acts.push_back(goTo(g));
    }
    return acts;
  }
  check(!t.target.empty(), "sceneTaskActions: task '", task_name, "' has neither a joint goal nor a target");
  return {pick(t.object), place(t.object, placementOn(scene, t.object, t.target))};
}

/// @brief Plan a multi-step task: the actions one after the other on one VKC that changes between them.
///
/// Steps: checkSequence() (a malformed sequence gives InvalidProblem naming the action, nothing is planned);
/// then every action with planAction() from the scene the previous one left (an object picked stays in the hand,
/// a grasp() and the action after it are retried together, as planTask() retries its reach and act stages, and so
/// are a pick() and the place() or use() after it: where the hand took the object decides whether the carry can
/// leave the support, e.g. a base parked with its bumper under a low table,
/// an object placed or a door released stays where it is, part of the scene, for every later action); the stages
/// are joined into one trajectory in the robot's and the objects' own joint names; validateSequence() checks the
/// whole. A failed action ends the sequence: its status, a reason naming it ("action 2 (place 'cup'): stage
/// 'carry': ..."), and the rows planned so far (never presented as success). Never throws.
///
/// Time: each stage's plan() gets `options.time_limit`, cut to what is left of `time_limit` counted from the call,
/// and no retry starts once either has passed since its action (or its grasp) started, so with a finite
/// `time_limit` the whole sequence ends within it (plus plan()'s bounded overshoot), with PlanStatus::TimeLimit.
/// @param setup the scene (from setupSequence()).
/// @param actions the task.
/// @param options planner settings of every stage.
/// @param action_attempts tries per action (see planAction()).
/// @param time_limit the whole sequence's time (s, > 0; the default: none beyond each stage's own).
/// @return per-action results, the joined trajectory, its validation and the Sec. IV-C metrics.
inline SequenceResult planSequence(const SequenceSetup& setup, const std::vector<Action>& actions,
                                   const PlannerOptions& options = {}, int action_attempts = 2,
                                   double time_limit = std::numeric_limits<double>::infinity()) {
  const auto t0 = std::chrono::steady_clock::now();
  const auto deadline = detail::deadlineAfter(t0, time_limit);
  SequenceResult res;
  res.final_state = setup.scene.state;
  auto done = [&](PlanStatus s, std::string why) {
    res.status = s;
    res.reason = std::move(why);
    res.planning_time = detail::secondsSince(t0);
    res.metrics = res.trajectory.rows() > 0
                      ? computeMetrics(res.trajectory, res.roles, s == PlanStatus::Success, res.planning_time)
                      : PlanMetrics{};
    return res;
  };
  if (!setup.ok) return done(PlanStatus::StartInCollision, setup.reason);
  if (actions.empty()) return done(PlanStatus::InvalidProblem, "the sequence has no action");
  if (!(time_limit > 0))
    return done(PlanStatus::InvalidProblem, detail::cat("time_limit: expected a time > 0 (s), got ", time_limit));
  const std::string bad = checkSequence(setup, actions);
  if (!bad.empty()) return done(PlanStatus::InvalidProblem, bad);
  try {
    detail::sequenceColumns(setup, res.joint_names, res.roles);
    std::string why;
    for (std::size_t k = 0; k < actions.size(); ++k) {
      const bool unit = k + 1 < actions.size() &&
                        (actions[k].kind == ActionKind::Grasp ||
                         (actions[k].kind == ActionKind::Pick &&
                          (actions[k + 1].kind == ActionKind::Place || actions[k + 1].kind == ActionKind::Use)));
      if (unit) {  // retried with the action it serves
        auto [g, next] = detail::planGraspUnit(setup, res.final_state, actions[k], actions[k + 1], options,
                                               action_attempts, deadline);
        const PlanStatus gs = g.status, ns = next.status;
        if (!detail::recordAction(res, std::move(g), k, why)) return done(gs, why);
        if (!detail::recordAction(res, std::move(next), ++k, why)) return done(ns, why);
        continue;
      }
      ActionResult a = planAction(setup, res.final_state, actions[k], options, action_attempts, 0, deadline);
      const PlanStatus status = a.status;
      if (!detail::recordAction(res, std::move(a), k, why)) return done(status, why);
    }
    res.validation = validateSequence(res, options);
  } catch (const std::exception& e) {
    return done(PlanStatus::InvalidProblem, detail::cat("sequence: ", e.what()));
  }
  if (!res.validation.valid) return done(PlanStatus::NotConverged, "sequence validation: " + res.validation.reason);
  return done(PlanStatus::Success, "");
}

/// @brief Plan an object task of Sec. IV-C: reach the grasp, attach (build the VKC), reach the ONE goal, as the
/// two-action sequence grasp() + operate() (the handle kept, no retreat) of planSequence().
///
/// Multiple initializations (TrajOpt's multi-init): when a try fails (either action), both are planned again with
/// the reach's goal configuration drawn from other IK seeds (a different base placement at the handle), up to
/// `task_attempts` tries (planSequence()'s grasp retried with the action it serves); a retry starts only while less
/// than `options.time_limit` has passed, and every stage's plan() gets at most the time left of `options.time_limit`
/// counted from the call (planSequence()'s `time_limit`), so the whole task ends within the time limit (plus
/// plan()'s bounded overshoot) with PlanStatus::TimeLimit. Only failed tries cost extra time; `planning_time`
/// counts every try. With a DifferentialDrive base (`options.base.model`) and `task_attempts` > 1, the tries after a
/// plain first one (a probe: one plan() attempt per stage, `options.attempts` = 1; skipped when the act's initial
/// trajectory from the reach's own goal placement already passes the object's fixed link, as the door's arm does its
/// frame, since its act then fails) that failed (not for bad input or the time limit) are up to `task_attempts`
/// more, with `options` as given and the reach chosen by
/// the act that follows (chooseReachByAct() with `reach_choice`; `reach_chosen_by_act`): a base that can only
/// drive along its heading must leave the reach where, and with the arm in the branch in which, the act can push the
/// object open (a door) or pull it (a drawer). Bad options end the task with PlanStatus::InvalidProblem (no retry). The sequence is
/// validated as a whole (validateSequence()) besides each stage. The A* grid of each stage holds the obstacles
/// only (SequenceSetup::objects_in_grid is false), as the task's own problems do.
/// @param setup the task (from setupTask(); its ONE joint goal).
/// @param options planner settings for both stages.
/// @param task_attempts largest number of tries (in [1, 1000]; else InvalidProblem naming `task_attempts`).
/// @param reach_choice the reach chosen by the act of a differential-drive base's later tries (checked here: a bad
///   one is InvalidProblem naming it).
/// @return both stages of the last try, the combined motion (the rows planned so far on a failure: the reach
///   alone if the act was not reached) and the status; the reason gives every failed try ("try k: ...").
inline TaskPlanResult planTask(const TaskSetup& setup, const PlannerOptions& options = {}, int task_attempts = 2,
                               const ReachChoiceOptions& reach_choice = {}) {
  const auto t0 = std::chrono::steady_clock::now();
  TaskPlanResult r;
  if (!setup.ok) {
    r.status = PlanStatus::StartInCollision;
    r.reason = setup.reason;
    return r;
  }
  if (task_attempts < 1 || task_attempts > 1000) {
    r.reason = detail::cat("task_attempts: expected a count in [1, 1000], got ", task_attempts);
    return r;  // status InvalidProblem
  }
  if (std::string e = validatePlannerOptions(options); !e.empty()) {
    r.reason = e;
    return r;
  }
  if (std::string e = validateReachChoiceOptions(reach_choice); !e.empty()) {
    r.reason = "reach_choice." + e;
    return r;
  }
  const VkcObject& obj = setup.state.object(setup.object);
  if (setup.goals.size() != 1 || setup.goals.front().joint.rfind(obj.prefix, 0) != 0) {
    r.reason = detail::cat("planTask: the task on '", setup.object, "' has ", setup.goals.size(),
                           " joint goals of its own; expected ONE (an operate() action)");
    return r;
  }
  SequenceSetup seq;
  seq.ok = true;
  seq.scene = setup;
  seq.objects_in_grid = false;
  GraspSpec spec;
  spec.link = setup.grasp_link;
  spec.T_grasp_ee = setup.T_grasp_ee;
  const JointGoalSpec& goal = setup.goals.front();
  Action act = operate(setup.object, goal.joint.substr(obj.prefix.size()), goal.value, spec, false);
  act.joint_tolerance = goal.tolerance;
  const std::vector<Action> actions{grasp(setup.object, spec), act};
  const bool choose = options.base.model == BaseModel::DifferentialDrive && task_attempts > 1;
  PlannerOptions plain = options;  // a differential-drive task's plain try: a probe, one attempt per stage
  if (choose) plain.attempts = 1;
  SequenceResult s;
  bool probe = true;  // skipped when the act from the plain reach's placement passes the object's fixed link
  try {
    probe = !choose || detail::plainProbeWorthPlanning(setup, plain, &plain);  // the probe's reach goal kept
  } catch (const std::exception& e) {
    r.reason = detail::cat("planTask: ", e.what());
    return r;  // status InvalidProblem
  }
  if (probe) {
    s = planSequence(seq, actions, plain, choose ? 1 : task_attempts, options.time_limit);
  } else {
    s.status = PlanStatus::NotConverged;
    s.reason = "try 1: the probe skipped: the act from the reach's own goal placement passes the object's fixed link";
  }
  std::string chosen;  // a differential-drive task's later tries: the reach chosen by the act
  if (choose && s.status != PlanStatus::Success && s.status != PlanStatus::InvalidProblem &&
      s.status != PlanStatus::TimeLimit && detail::secondsSince(t0) < options.time_limit) {
    const std::string first = s.actions.empty() ? s.reason + "\n" : s.actions.front().failed_tries;
    PlannerOptions o = options;
    chooseReachByAct(setup, o, reach_choice);
    s = planSequence(seq, actions, o, task_attempts, options.time_limit - detail::secondsSince(t0));
    r.reach_chosen_by_act = true;
    chosen = "(the reach chosen by the act from try 2)\n";
    if (!s.actions.empty()) s.actions.front().failed_tries = first + s.actions.front().failed_tries;
  }
  r.status = s.status;
  const std::string tries = s.actions.empty() ? "" : s.actions.front().failed_tries;
  if (s.status != PlanStatus::Success) r.reason = tries.empty() ? s.reason : tries;
  else if (!tries.empty()) r.reason = "succeeded after failed tries:\n" + tries + chosen;
  if (!s.actions.empty() && !s.actions[0].stages.empty()) r.reach = s.actions[0].stages.front().plan;
  if (!s.actions.empty() && s.actions[0].status == PlanStatus::Success) r.grasped = s.actions[0].end_state;
  if (s.actions.size() > 1 && !s.actions[1].stages.empty()) r.act = s.actions[1].stages.front().plan;
  detail::taskColumns(setup, r.joint_names, r.roles);
  if (s.trajectory.rows() > 0) r.trajectory = detail::gatherColumns(r.joint_names, s.trajectory, s.joint_names);
  r.planning_time = detail::secondsSince(t0);
  return r;
}

}  // namespace vkc
