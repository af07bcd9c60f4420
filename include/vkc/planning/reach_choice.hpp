/// @file
/// @brief The reach of an object task chosen by the act that follows it (issue #19, a differential-drive base):
/// among the base placements and arm branches that put the hand at the grasp, the one whose act on the VKC starts
/// best.
///
/// A differential-drive base (BaseModel::DifferentialDrive) can only push or pull along its heading, so where the
/// reach leaves the base and which closed-form branch the arm is in decide whether the act (the door pushed open
/// while the base drives through the doorway) can be planned: the same hand pose with the shoulder turned the other
/// way sweeps the forearm through the door frame. The reach's own IK (goalConfiguration()) knows nothing of the act.
/// chooseReachByAct() sets the reach stage's goal-search hooks (GoalIkOptions::variants and GoalIkOptions::score) so that every
/// solution of the reach also brings the arm's other closed-form branches (solveUrIk()) at base placements shifted
/// along and across its heading, and the one returned is the one whose act starts best: the act's initial trajectory
/// from it (its goal placement on a straight drive, the drive in step with the object, the arm alone on the closed
/// chain) keeps the arm clear of the object's fixed link (the door frame) and of itself. planTask() does this for a
/// differential-drive base when its plain first try fails. Both hooks act only on configurations of the reach's
/// size: the act stage shares the options (and GoalIkOptions::seeds, which must have the stage's size, are not used).
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "vkc/kinematics/ur_ik.hpp"
#include "vkc/planning/initialization.hpp"
#include "vkc/planning/planner.hpp"
#include "vkc/planning/tasks.hpp"

namespace vkc {

/// @brief Settings of chooseReachByAct().
struct ReachChoiceOptions {
  /// Shifts of the base along its heading from the reach's goal placement (m; 0 keeps it), each combined with every
  /// entry of `side_shifts`.
  std::vector<double> forward_shifts{0.0, 0.25};
  /// Shifts of the base across its heading, left positive (m).
  std::vector<double> side_shifts{-0.4, -0.2, 0.0, 0.2, 0.4};
};

/// @brief Check every field of ReachChoiceOptions.
/// @param options the options.
/// @return empty when valid, else `<field>: expected ..., got <value>` for the first invalid field.
inline std::string validateReachChoiceOptions(const ReachChoiceOptions& options) {
  for (const std::vector<double>* v : {&options.forward_shifts, &options.side_shifts}) {
    const char* name = v == &options.forward_shifts ? "forward_shifts" : "side_shifts";
    if (v->empty()) return detail::cat(name, ": expected at least one shift (0: none), got an empty list");
    for (double s : *v)
      if (!std::isfinite(s)) return detail::cat(name, ": expected finite shifts in m, got ", s);
  }
  return {};
}

namespace detail {

// The variants of a reach solution `q` (nq entries): for a UR arm, every closed-form branch of the arm that keeps the
// hand where q puts it, with the base at q shifted along / across its heading (goalConfiguration() keeps those within
// the joint limits and collision-free); none for another arm or base.
inline std::vector<Eigen::VectorXd> reachVariants(const PlanningProblem& reach, const UrIkGeometry& g,
                                                  const Eigen::VectorXd& q, const ReachChoiceOptions& o) {
  std::vector<Eigen::VectorXd> out;
  const Model& m = reach.model;
  if (q.size() != m.nq() || reach.base_joints.size() != 3) return out;
  const int ix = m.qIndex(reach.base_joints[0]), iy = m.qIndex(reach.base_joints[1]),
            iyaw = m.qIndex(reach.base_joints[2]);
  Data d(m);
  forwardKinematics(m, d, q);
  const Eigen::Isometry3d flange = d.link_poses[g.flange_link];  // the hand's pose, kept
  Eigen::Matrix<double, 6, 1> ref;
  for (int j = 0; j < 6; ++j) ref[j] = q[g.q_index[j]];
  const Eigen::Vector2d ahead(std::cos(q[iyaw]), std::sin(q[iyaw])), left(-ahead.y(), ahead.x());
  for (double forward : o.forward_shifts)
    for (double side : o.side_shifts) {
      Eigen::VectorXd b = q;
      b[ix] += forward * ahead.x() + side * left.x();
      b[iy] += forward * ahead.y() + side * left.y();
      forwardKinematics(m, d, b);
      for (const UrIkSolution& s : solveUrIk(g, d.link_poses[g.base_link].inverse() * flange, ref).solutions) {
        Eigen::VectorXd v = b;
        for (int j = 0; j < 6; ++j) v[g.q_index[j]] = s.q[j];
        if ((v - q).norm() > 1e-6) out.push_back(v);
      }
    }
  return out;
}

// The act's defect from a reach solution, the rank of chooseReachByAct(): over the act's initial trajectory from
// it (the first goal placement found on a straight drive, the drive in step with the object, the arm alone on the
// closed chain), how deep (m, summed over the waypoints) the robot's links other than the base pass the object's fixed
// link within d_safe + buffer (the clearance the optimizer cannot make by driving the base) and how far the arm
// comes within d_safe of itself; 10 when the act has no goal placement. `act` is the act's problem at any
// candidate (the grasp is the same at each; only the start differs).
inline double reachActDefect(const TaskSetup& setup, const PlanningProblem& reach, const PlanningProblem& act,
                             CollisionScene& act_scene, const PlannerOptions& o, const Eigen::VectorXd& q) {
  PlanningProblem p = act;  // the robot's joints from the candidate, the object's as they are
  for (int i = 0; i < reach.model.nq(); ++i)
    if (p.model.hasJoint(reach.model.qNames()[i])) p.start[p.model.qIndex(reach.model.qNames()[i])] = q[i];
  GoalIkOptions ik = o.ik;
  ik.face_target = true;
  ik.keep_solutions = 1;  // the first placement on a straight drive: a rank needs no more, and the search is cheaper
  const GoalConfigurationResult goal = goalConfiguration(p, act_scene, ik);
  double defect = 10.0;
  if (goal.found) {
    Eigen::MatrixXd init = interpolatedInitialization(p.start, goal.q, o.steps);
    driveInitialization(p, {}, o.base, o.velocity_limit, init);
    closedChainDriveInitialization(p, init);
    const std::string& frame = setup.state.object(setup.object).root_link;
    auto arm = [&](const std::string& l) {  // a robot link other than the base
      return l != setup.robot.base_link && p.model.hasLink(l) && setup.state.linkOwner(l) == nullptr;
    };
    defect = initialTrajectoryDefect(p, act_scene, init, o.safety_distance + o.collision_buffer,
                                     [&](const Contact& c) {
                                       if ((c.name_a == frame) == (c.name_b == frame)) return false;
                                       return arm(c.name_a == frame ? c.name_b : c.name_a);
                                     }) +
             initialTrajectoryDefect(p, act_scene, init, o.safety_distance,
                                     [&](const Contact& c) { return arm(c.name_a) && arm(c.name_b); });
  }
  return defect;
}

// The score of chooseReachByAct() for a reach solution: 1000 times reachActDefect(), then the squared distance from
// the reach's start.
inline double reachCandidateScore(const TaskSetup& setup, const PlanningProblem& reach, const PlanningProblem& act,
                                  CollisionScene& act_scene, const PlannerOptions& o, const Eigen::VectorXd& q) {
  return 1000.0 * reachActDefect(setup, reach, act, act_scene, o, q) + (q - reach.start).squaredNorm();
}

// Whether planTask()'s plain probe of a differential-drive task is worth planning: false when the act from the
// reach's own goal placement (goalConfiguration() of the reach with `face_target`, as plan()'s first attempt finds
// it) already passes the object's fixed link or itself (reachActDefect() > 0: the door's arm through its frame),
// since the probe's act then fails and the choice by the act (chooseReachByAct()) is needed anyway; true when the
// reach finds no goal placement (the probe says why).
inline bool plainProbeWorthPlanning(const TaskSetup& setup, const PlannerOptions& options) {
  const PlanningProblem reach = reachProblem(setup);
  CollisionScene scene = makeCollisionScene(reach);
  GoalIkOptions ik = options.ik;
  ik.face_target = true;
  const GoalConfigurationResult goal =
      goalConfiguration(reach, scene, ik, deadlineAfter(std::chrono::steady_clock::now(), options.time_limit));
  if (!goal.found) return true;
  const PlanningProblem act = actProblem(setup, graspedState(setup, reach.chain.toModelQ(goal.q)));
  CollisionScene act_scene = makeCollisionScene(act);
  return !(reachActDefect(setup, reach, act, act_scene, options, goal.q) > 0.0);
}

}  // namespace detail

/// @brief Make the reach stage's goal search choose the reach by the act that follows (see the file's comment).
///
/// Sets `options.ik.variants` and `options.ik.score` (the hooks it had are kept for configurations of another size,
/// the act stage's). For a reach solution (reachProblem()'s nq entries): the variants are, for a UR arm, every
/// closed-form branch at the base shifted by each pair of `choice.forward_shifts` x `choice.side_shifts`; the score
/// is 1000 times the depth (m, summed over the waypoints) to which the robot's links other than the base pass within
/// \f$d_{safe}\f$ + buffer of the object's fixed link and within \f$d_{safe}\f$ of each other over the act's
/// initial trajectory from the solution (10 if the act finds no goal placement: goalConfiguration() with
/// `face_target`, its first placement on a straight drive, then interpolatedInitialization(), driveInitialization() and closedChainDriveInitialization()),
/// plus the squared distance from the reach's start. The act's problem is built once, at the first solution scored
/// (actProblem() of graspedState()): the grasp is the same at every solution, only the start differs.
/// @param setup the task (from setupTask()); copied into the hooks.
/// @param options the planner settings of both stages, changed in place.
/// @param choice the base shifts.
/// @throws vkc::InvalidArgument for a bad `choice` (validateReachChoiceOptions()) or an unusable setup.
inline void chooseReachByAct(const TaskSetup& setup, PlannerOptions& options, const ReachChoiceOptions& choice = {}) {
  check(setup.ok, "chooseReachByAct: the task's start is unusable: ", setup.reason);
  if (std::string e = validateReachChoiceOptions(choice); !e.empty()) check(false, "chooseReachByAct: choice.", e);
  const auto task = std::make_shared<const TaskSetup>(setup);
  const auto reach = std::make_shared<const PlanningProblem>(reachProblem(setup));
  const int nq = reach->model.nq();
  std::shared_ptr<const UrIkGeometry> g;
  try {
    g = std::make_shared<const UrIkGeometry>(urIkGeometry(reach->model));
  } catch (const InvalidArgument&) {
    // not a UR arm: no variants, the score alone ranks the reach's own solutions
  }
  auto variants = options.ik.variants;
  auto score = options.ik.score;
  options.ik.variants = [reach, g, choice, nq, variants](const Eigen::VectorXd& q) {
    if (q.size() != nq) return variants ? variants(q) : std::vector<Eigen::VectorXd>{};
    return g ? detail::reachVariants(*reach, *g, q, choice) : std::vector<Eigen::VectorXd>{};
  };
  PlannerOptions plain = options;  // the act's settings, without the hooks for the reach
  plain.ik.variants = variants;
  plain.ik.score = score;
  auto act = std::make_shared<PlanningProblem>();  // built at the first solution scored
  auto scene = std::make_shared<std::unique_ptr<CollisionScene>>();
  options.ik.score = [task, reach, act, scene, nq, plain, score](const Eigen::VectorXd& q) {
    if (q.size() != nq) return score ? score(q) : 0.0;  // an act stage's placement: the planner's own ranking
    if (!*scene) {
      *act = actProblem(*task, graspedState(*task, reach->chain.toModelQ(q)));
      *scene = std::make_unique<CollisionScene>(makeCollisionScene(*act));
    }
    return detail::reachCandidateScore(*task, *reach, *act, **scene, plain, q);
  };
}

}  // namespace vkc

// planTask() (task_plan.hpp) uses chooseReachByAct(); included here so that either header alone gives both.
#include "vkc/planning/task_plan.hpp"
