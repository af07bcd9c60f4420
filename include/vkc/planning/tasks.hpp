/// @file
/// @brief Object tasks of the paper's scenes (Sec. IV-C): put the Husky+UR5e and the scene's objects into one
/// VkcState, the problems of "reach the grasp" (a Cartesian goal, Eq. (3)) and "act on the object" (ONE joint goal
/// on the VKC with the closed chain of Eq. (2)), each one trajectory optimization, and planTask() (defined in
/// task_plan.hpp, which this header includes: the two actions grasp() + operate() of planSequence()).
#pragma once

#include <Eigen/Geometry>
#include <algorithm>
#include <map>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "vkc/graph/attach.hpp"
#include "vkc/graph/chain.hpp"
#include "vkc/graph/virtual_base.hpp"
#include "vkc/graph/vkc_state.hpp"
#include "vkc/io/urdf.hpp"
#include "vkc/scenes/scene.hpp"
#include "vkc/scenes/scene_file.hpp"
#include "vkc/scenes/catalogue.hpp"
#include "vkc/planning/planner.hpp"

namespace vkc {

/// @brief A scene turned into planning structures for one object task.
struct TaskSetup {
  bool ok = false;                 ///< false if the start is unusable (reason says why)
  std::string reason;              ///< why not
  VkcState state;                  ///< robot on its virtual base + every scene object, at the start
  RobotInfo robot;                 ///< the robot's description (ee link, gripper links, disabled pairs)
  std::string object;              ///< the manipulated object
  std::string grasp_link;          ///< the object's link the hand holds
  Eigen::Isometry3d T_grasp_ee = Eigen::Isometry3d::Identity();  ///< hand pose in the grasp link
  std::vector<JointGoalSpec> goals;                  ///< the task's ONE goal (object joint values)
  std::vector<StaticObstacle> obstacles;             ///< walls, tables
  std::vector<std::pair<std::string, std::string>> allowed_pairs;  ///< pairs never checked
  std::vector<JointLatch> latches;  ///< every scene object's joint latches, in the scene model's joint names
};

namespace detail {

// Step 1 of setupTask(): the robot on its virtual base (yaw within +-2 pi) at `base_start` (x, y, yaw), the arm
// at its home pose.
inline void placeRobotAtStart(TaskSetup& s, const Eigen::Vector3d& base_start) {
  const Model robot = loadUrdf(modelPath(s.robot.file));
  VirtualBaseOptions vb;
  vb.z_offset = s.robot.base_height;
  vb.yaw.lower = -2 * M_PI;
  vb.yaw.upper = 2 * M_PI;
  Eigen::VectorXd q_robot = robot.neutralConfiguration();
  for (std::size_t i = 0; i < s.robot.arm_joints.size(); ++i)
    q_robot[robot.qIndex(s.robot.arm_joints[i])] = s.robot.home[i];
  s.state = makeVkcState(robot, s.robot.base_link, vb, q_robot);
  s.state = s.state.withJointValue(vb.x_joint, base_start.x())
                .withJointValue(vb.y_joint, base_start.y())
                .withJointValue(vb.yaw_joint, base_start.z());
}

// Step 2: every scene object added (Free or Anchored) at its initial joint values, its latches checked and kept,
// and the manipulated object's grasp recorded.
inline void addSceneObjects(TaskSetup& s, const Scene& scene) {
  for (const auto& o : scene.objects) {
    auto [m, q] = loadSceneObjectModel(o);
    ObjectOptions opt;
    // a graspable object without joints (stick, cube) is Free: picked up, it leaves the world (no closed chain);
    // articulated furniture (door, drawer cabinet) stays Anchored at its root (the closed chain of Eq. (2))
    opt.mount = o.grasp.has_value() && m.nq() == 0 ? BaseMount::Free : BaseMount::Anchored;
    opt.q = std::move(q);
    s.state = addObject(s.state, o.name, m, o.pose, opt);
    for (std::size_t i = 0; i < o.latches.size(); ++i) {
      if (std::string e = validateJointLatch(o.latches[i], m, cat("latches[", i, "]")); !e.empty())
        throw InvalidArgument(cat("setupTask: scene object '", o.name, "': ", e));
      s.latches.push_back(prefixedLatch(o.latches[i], s.state.object(o.name).prefix));
    }
    if (o.name == s.object) {
      check(o.grasp.has_value(), "setupTask: object '", o.name, "' has no grasp");
      s.grasp_link = o.grasp->link;
      s.T_grasp_ee = o.grasp->T_grasp_ee;
    }
  }
}

// Step 3: the task's joint goals (tolerance 0.05), the static obstacles, and the allowed pairs known without a
// collision check (the robot's disabled pairs, the gripper links against the manipulated object's links).
inline void collectGoalsObstaclesAndPairs(TaskSetup& s, const Scene& scene, const SceneTask& task) {
  const vkc::VkcObject& obj = s.state.object(s.object);
  for (const auto& kv : task.joint_goals) s.goals.push_back({obj.jointName(kv.first), kv.second, 0.05});
  for (const auto& ob : scene.obstacles)
    s.obstacles.push_back(
        StaticObstacle{ob.name, ob.pose, {Geometry{ob.shape, Eigen::Isometry3d::Identity(), ob.name}}});
  s.allowed_pairs = s.robot.disabled_collision_pairs;
  for (const std::string& g : s.robot.gripper_links)
    for (const std::string& l : obj.links) s.allowed_pairs.push_back({g, l});
}

// Step 4: allow the object links already touching (within 1 mm) obstacles (frames in walls) or each other's
// furniture at the start; returns the contacts left at the start with every allowed pair allowed (empty: the start
// is collision-free).
inline std::vector<Contact> allowStartContacts(TaskSetup& s, const Scene& scene) {
  CollisionScene cs(s.state.model);
  for (const auto& o : s.obstacles) cs.addObstacle(o);
  // resting objects are all fixed to the world, one rigid body, so their pairs start out "adjacent"; a Free
  // object (a stick on a table) leaves that body when picked up, so its touching pairs must be found here
  for (const auto& o : scene.objects) {
    const vkc::VkcObject& vo = s.state.object(o.name);
    if (vo.mount != BaseMount::Free) continue;
    for (const std::string& a : vo.links)
      for (const auto& other : scene.objects)
        if (other.name != o.name)
          for (const std::string& b : s.state.object(other.name).links) cs.allowedCollisions().disallow(a, b);
  }
  Data d(s.state.model);
  forwardKinematics(s.state.model, d, s.state.q);
  cs.update(s.state.model, d);
  for (const Contact& c : cs.contacts(1e-3)) {
    const bool a_obj = s.state.linkOwner(c.name_a) != nullptr, b_obj = !c.isSelfCollision() ||
                                                                     s.state.linkOwner(c.name_b) != nullptr;
    if (a_obj && b_obj) {
      s.allowed_pairs.push_back({c.name_a, c.name_b});
      cs.allowedCollisions().allow(c.name_a, c.name_b);
    }
  }
  for (const auto& pr : s.allowed_pairs) cs.allowedCollisions().allow(pr.first, pr.second);
  return cs.contacts(0.0);
}

}  // namespace detail

/// @brief Build the task: load the robot and the objects, place the base at `base_start` (x, y, yaw) with the
/// arm at its home pose, and collect obstacles, goals and allowed pairs.
///
/// Objects with a grasp and no movable joints (a stick, a cube) are added as BaseMount::Free, every other object as
/// BaseMount::Anchored. Allowed pairs: the robot's disabled pairs, the gripper links against the held object's
/// links, and every object link that already touches a static obstacle or another object at the start (a door frame
/// set in its wall, a stick lying on a table).
/// @param scene the scene description (e.g. doorRoomScene()).
/// @param task_name the task (e.g. "open_door").
/// @param base_start base_link's (x, y, yaw).
/// Each object's joint latches (SceneObject::latches) are checked against its model and kept in `latches`.
/// @return the setup (ok = false when the start is in collision).
/// @throws vkc::InvalidArgument naming the scene object and `latches[i]` for a latch its model refuses.
inline TaskSetup setupTask(const Scene& scene, const std::string& task_name, const Eigen::Vector3d& base_start) {
  TaskSetup s;
  s.robot = huskyUr5eInfo();
  const SceneTask& task = sceneTask(scene, task_name);
  s.object = task.object;
  detail::placeRobotAtStart(s, base_start);
  detail::addSceneObjects(s, scene);
  detail::collectGoalsObstaclesAndPairs(s, scene, task);
  const std::vector<Contact> bad = detail::allowStartContacts(s, scene);
  if (!bad.empty()) {
    s.reason = detail::cat("start (", base_start.transpose(), "): '", bad.front().name_a, "' and '",
                           bad.front().name_b, "' collide");
    return s;
  }
  s.ok = true;
  return s;
}

/// @brief Seeded base starts (x, y, yaw) drawn uniformly from a task's start region, skipping starts in collision.
///
/// The same seed gives the same starts: experiments, benchmarks and tutorials compare methods on equal starts.
/// @param scene the scene.
/// @param task_name the task whose start region is sampled.
/// @param count how many starts (at most 1000 draws are made).
/// @param seed seed of the std::mt19937.
/// @return up to `count` starts for which setupTask() succeeds.
/// @throws vkc::InvalidArgument for an unknown task.
inline std::vector<Eigen::Vector3d> sampleStarts(const Scene& scene, const std::string& task_name, int count,
                                                 unsigned int seed) {
  const StartRegion& s = sceneTask(scene, task_name).start;
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> ux(s.min.x(), s.max.x()), uy(s.min.y(), s.max.y()),
      uyaw(s.yaw_min, s.yaw_max);
  std::vector<Eigen::Vector3d> out;
  for (int k = 0; k < 1000 && static_cast<int>(out.size()) < count; ++k) {
    const Eigen::Vector3d st(ux(rng), uy(rng), uyaw(rng));
    if (setupTask(scene, task_name, st).ok) out.push_back(st);
  }
  return out;
}

/// @brief The planning problem of one stage: the chain to `tip_link` of `state` with the task's obstacles,
/// allowed pairs (unknown link names in the allowed pairs are skipped) and the latches on the chain
/// (problemFromVkcState()).
/// @param setup the task.
/// @param state the scene at the stage's start.
/// @param tip_link the chain's tip.
/// @return the problem, without goals.
inline PlanningProblem stageProblem(const TaskSetup& setup, const VkcState& state, const std::string& tip_link) {
  PlanningProblem p = problemFromVkcState(state, tip_link, setup.latches);
  p.obstacles = setup.obstacles;
  std::vector<std::string> obstacle_names;
  for (const auto& o : setup.obstacles) obstacle_names.push_back(o.name);
  auto known = [&](const std::string& n) {
    return p.model.hasLink(n) || std::find(obstacle_names.begin(), obstacle_names.end(), n) != obstacle_names.end();
  };
  for (const auto& pr : setup.allowed_pairs)
    if (known(pr.first) && known(pr.second)) p.allowed_pairs.push_back(pr);
  return p;
}

/// @brief The reach stage's problem: the chain from the world to the end effector, ONE Cartesian goal (Eq. (3)):
/// the hand at the task's grasp on the object (tolerance 2 mm).
/// @param setup the task.
/// @return the problem.
inline PlanningProblem reachProblem(const TaskSetup& setup) {
  PlanningProblem reach = stageProblem(setup, setup.state, setup.robot.ee_link);
  PoseGoalSpec g;
  g.link = setup.robot.ee_link;
  g.pose = setup.state.linkPose(setup.grasp_link) * setup.T_grasp_ee;
  g.tolerance = 2e-3;
  reach.pose_goals.push_back(g);
  return reach;
}

/// @brief The scene at the end of a reach motion with the object attached to the hand (the VKC, Sec. III-A).
///
/// The attachment is taken from the actual hand pose at `q_model` (attach()), so a reach that met its goal within
/// tolerance still gives an exact closed chain.
/// @param setup the task.
/// @param q_model the scene model's configuration at the grasp (last row of a reach stage's model trajectory).
/// @return the VKC state, the act stage's start.
inline VkcState graspedState(const TaskSetup& setup, const Eigen::VectorXd& q_model) {
  return attach(setup.state.withConfiguration(q_model), setup.robot.ee_link, setup.object, setup.grasp_link);
}

/// @brief The act stage's problem on the VKC: the chain from the world through the robot and the inverted object
/// to the object's old root, whose pose stays fixed (the closed chain of Eq. (2)), and the task's ONE joint goal.
/// @param setup the task.
/// @param grasped the scene after graspedState().
/// @return the problem.
inline PlanningProblem actProblem(const TaskSetup& setup, const VkcState& grasped) {
  PlanningProblem act = stageProblem(setup, grasped, grasped.object(setup.object).root_link);
  act.joint_goals = setup.goals;
  return act;
}

/// @brief Result of planTask(): both stages and the whole motion in the scene's own joint names.
struct TaskPlanResult {
  PlanStatus status = PlanStatus::InvalidProblem;  ///< Success only if both stages validated
  std::string reason;                               ///< which stage failed and why
  PlanResult reach;                                 ///< stage 1: reach the grasp (Cartesian goal)
  PlanResult act;                                   ///< stage 2: act on the object (joint goal on the VKC)
  VkcState grasped;                                 ///< the VKC after attach (stage 2's start)
  Eigen::MatrixXd trajectory;                       ///< both stages, robot + object joints (2T - 1 rows)
  std::vector<std::string> joint_names;             ///< columns of `trajectory`
  std::vector<JointRole> roles;                     ///< role of each column
  double planning_time = 0.0;                       ///< seconds, both stages
  /// The last try's reach was chosen by the act that follows (a differential-drive task whose plain first try
  /// failed or was skipped: chooseReachByAct(), reach_choice.hpp).
  bool reach_chosen_by_act = false;
};

namespace detail {

// The columns of a task's combined trajectory: base, arm, then the object's movable joints.
inline void taskColumns(const TaskSetup& setup, std::vector<std::string>& names, std::vector<JointRole>& roles) {
  names.clear();
  roles.clear();
  for (const std::string& b : setup.state.base_joints) names.push_back(b), roles.push_back(JointRole::Base);
  for (const std::string& a : setup.robot.arm_joints) names.push_back(a), roles.push_back(JointRole::Arm);
  for (const std::string& j : setup.state.object(setup.object).joints)
    if (setup.state.model.hasJoint(j) && setup.state.model.jointQIndex(setup.state.model.jointIndex(j)) >= 0)
      names.push_back(j), roles.push_back(JointRole::Object);
}

// The named columns of a model trajectory (rows x names.size(); empty if the trajectory is empty).
inline Eigen::MatrixXd gatherColumns(const std::vector<std::string>& names, const Eigen::MatrixXd& model_trajectory,
                                     const std::vector<std::string>& model_names) {
  Eigen::MatrixXd out(model_trajectory.rows(), static_cast<Eigen::Index>(names.size()));
  if (model_trajectory.rows() == 0) return out;
  for (std::size_t c = 0; c < names.size(); ++c) {
    const auto it = std::find(model_names.begin(), model_names.end(), names[c]);
    check(it != model_names.end(), "task trajectory: joint '", names[c], "' is not in the stage's model");
    out.col(static_cast<Eigen::Index>(c)) = model_trajectory.col(it - model_names.begin());
  }
  return out;
}

// Two stages back to back, the shared waypoint once.
inline Eigen::MatrixXd joinStages(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  if (b.rows() == 0) return a;
  if (a.rows() == 0) return b;
  Eigen::MatrixXd out(a.rows() + b.rows() - 1, a.cols());
  out << a, b.bottomRows(b.rows() - 1);
  return out;
}

}  // namespace detail

}  // namespace vkc

// The reach chosen by the act (reach_choice.hpp, which then includes task_plan.hpp: planTask(), the two-action
// sequence grasp() + operate() of planSequence(), defined with the sequences, uses it for a differential-drive base).
#include "vkc/planning/reach_choice.hpp"
