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
#include <limits>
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
  /// Iterations of each IK attempt of the act's goal search that scores a candidate (GoalIkOptions::ik_iterations
  /// of that search; the stages' own searches keep theirs). A candidate with no goal placement on a straight drive
  /// runs every seed of that search, and most of its seeds do not converge: each then costs the whole budget, while
  /// an attempt that converges needs far fewer. 0 keeps the act's own (`options.ik.ik_iterations`).
  int act_ik_iterations = 25;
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
  if (options.act_ik_iterations < 0 || options.act_ik_iterations > 100000)
    return detail::cat("act_ik_iterations: expected a count in [0, 100000] (0: the act's own), got ",
                       options.act_ik_iterations);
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

// The act's start from a reach solution `q`: the robot's joints from q, the object's as `act` has them.
inline Eigen::VectorXd reachActStart(const PlanningProblem& reach, const PlanningProblem& act, const Eigen::VectorXd& q) {
  Eigen::VectorXd start = act.start;
  for (int i = 0; i < reach.model.nq(); ++i)
    if (act.model.hasJoint(reach.model.qNames()[i])) start[act.model.qIndex(reach.model.qNames()[i])] = q[i];
  return start;
}

// The link pairs of the act's model (`p`) that reachActDefect() counts: the object's fixed link (its root link, the
// door frame) against each robot link other than the base, and those robot links against each other; every pair as
// (lower index, higher index), not allowed by the scene's allowed-collision matrix, both links with collision
// geometry, in increasing order (the order of CollisionScene::contacts()).
struct ReachTermPairs {
  std::vector<std::pair<int, int>> pairs;  ///< link index pairs (a < b), sorted
  std::vector<char> with_frame;            ///< per pair: 1 if one link is the fixed link, else 0 (two robot links)
};

inline ReachTermPairs reachTermPairs(const TaskSetup& setup, const PlanningProblem& p, CollisionScene& act_scene) {
  const std::string& frame_name = setup.state.object(setup.object).root_link;
  const Model& m = p.model;
  const int frame = m.hasLink(frame_name) ? m.linkIndex(frame_name) : -1;
  auto arm = [&](int l) {  // a robot link other than the base, as reachWaypointTerms() counts them
    const std::string& name = act_scene.linkName(l);
    return name != setup.robot.base_link && m.hasLink(name) && setup.state.linkOwner(name) == nullptr;
  };
  ReachTermPairs out;
  const int n = act_scene.nlinks();
  for (int a = 0; a < n; ++a)
    for (int b = a + 1; b < n; ++b) {
      if (!act_scene.hasCollisionGeometry(a) || !act_scene.hasCollisionGeometry(b)) continue;
      if (act_scene.allowedCollisions().linksAllowed(a, b)) continue;
      const bool fa = a == frame, fb = b == frame;
      if ((fa && arm(b)) || (fb && arm(a))) {
        out.pairs.emplace_back(a, b);
        out.with_frame.push_back(1);
      } else if (!fa && !fb && arm(a) && arm(b)) {
        out.pairs.emplace_back(a, b);
        out.with_frame.push_back(0);
      }
    }
  return out;
}

// One waypoint `row` of the act (`p`) for reachActDefect(), in the order CollisionScene::contacts() gives the
// contacts (one query at the larger margin): the robot's links other than the base within d_safe + buffer of the
// object's fixed link, and within d_safe of each other (m, each term >= 0). Only the link pairs of `pairs`
// (reachTermPairs()) are queried, each by CollisionScene::linkPairContacts(), which gives that pair's entries of
// contacts() bit for bit in the same order, without moving the scene (no update(), no obstacle): the other pairs
// (the base, the object's moving links, the obstacles) add no term. `data` and `contacts` are scratch.
inline void reachWaypointTerms(const ReachTermPairs& pairs, const PlanningProblem& p, CollisionScene& act_scene,
                               const PlannerOptions& o, Data& data, std::vector<Contact>& contacts,
                               const Eigen::VectorXd& row, std::vector<double>& frame_terms,
                               std::vector<double>& self_terms) {
  const double frame_margin = o.safety_distance + o.collision_buffer, self_margin = o.safety_distance;
  forwardKinematics(p.model, data, row);
  frame_terms.clear();
  self_terms.clear();
  for (std::size_t k = 0; k < pairs.pairs.size(); ++k) {
    act_scene.linkPairContacts(data, pairs.pairs[k].first, pairs.pairs[k].second, std::max(frame_margin, self_margin),
                               contacts);
    for (const Contact& c : contacts) {
      if (pairs.with_frame[k]) {
        if (c.distance < frame_margin) frame_terms.push_back(frame_margin - c.distance);
      } else if (c.distance < self_margin) {
        self_terms.push_back(self_margin - c.distance);
      }
    }
  }
}

// The sum of a waypoint's terms, in their order.
inline double sumOfTerms(const std::vector<double>& v) {
  double s = 0.0;
  for (double x : v) s += x;
  return s;
}

// The act's defect from a reach solution, the rank of chooseReachByAct(): over the act's initial trajectory from
// it (the first goal placement found on a straight drive, the drive in step with the object, the arm alone on the
// closed chain), how deep (m, summed over the waypoints) the robot's links other than the base pass the object's fixed
// link within d_safe + buffer (the clearance the optimizer cannot make by driving the base) and how far the arm
// comes within d_safe of itself; 10 when the act has no goal placement. `act` is the act's problem at any
// candidate (the grasp is the same at each; only the start differs).
//
// `limit` (> 0) bounds the work: once the defect is known to be at least `limit`, the search stops and returns a
// lower bound of it that is >= `limit` (the waypoint at the candidate itself, which needs no goal placement, is
// summed first, then the others coarse to fine; every term is >= 0); below `limit` the defect itself. Both kinds of
// contact come from one query per waypoint and link pair (reachTermPairs(): only the pairs that give terms) at d_safe +
// buffer (a pair closer than d_safe is also closer than that).
// The sums follow the waypoints' and contacts' order, so the defect is the same number for every `limit` above it.
inline double reachActDefect(const TaskSetup& setup, const PlanningProblem& reach, const PlanningProblem& act,
                             CollisionScene& act_scene, const PlannerOptions& o, const Eigen::VectorXd& q,
                             double limit = std::numeric_limits<double>::infinity()) {
  PlanningProblem p = act;  // the robot's joints from the candidate, the object's as they are
  p.start = reachActStart(reach, act, q);
  Data data(p.model);
  std::vector<Contact> contacts;
  const ReachTermPairs pairs = reachTermPairs(setup, p, act_scene);
  auto terms = [&](const Eigen::VectorXd& row, std::vector<double>& frame_terms, std::vector<double>& self_terms) {
    reachWaypointTerms(pairs, p, act_scene, o, data, contacts, row, frame_terms, self_terms);
  };
  const auto sum = sumOfTerms;
  std::vector<double> frame0, self0;
  terms(p.start, frame0, self0);  // the first waypoint of the act's initial trajectory is its start
  const double first = sum(frame0) + sum(self0);
  if (std::min(first, 10.0) >= limit) return std::min(first, 10.0);  // 10 if the act has no goal placement
  GoalIkOptions ik = o.ik;
  ik.face_target = true;
  ik.keep_solutions = 1;  // the first placement on a straight drive: a rank needs no more, and the search is cheaper
  const GoalConfigurationResult goal = goalConfiguration(p, act_scene, ik);
  if (!goal.found) return 10.0;
  Eigen::MatrixXd init = interpolatedInitialization(p.start, goal.q, o.steps);
  driveInitialization(p, {}, o.base, o.velocity_limit, init);
  closedChainDriveInitialization(p, init);
  const int T = static_cast<int>(init.rows());
  std::vector<std::vector<double>> frame_terms(static_cast<std::size_t>(T)), self_terms(static_cast<std::size_t>(T));
  double bound = 0.0;  // the terms summed so far: a lower bound of the defect
  for (int t : coarseToFineWaypoints(T)) {
    const std::size_t k = static_cast<std::size_t>(t);
    if (t == 0 && init.row(0).transpose() == p.start) {
      frame_terms[k] = frame0, self_terms[k] = self0;
    } else {
      terms(init.row(t).transpose(), frame_terms[k], self_terms[k]);
    }
    bound += sum(frame_terms[k]) + sum(self_terms[k]);
    if (bound >= limit) return bound;
  }
  // every waypoint known: the defect summed as the waypoints come, the frame's terms, then the arm's own
  double frame_sum = 0.0, self_sum = 0.0;
  for (const std::vector<double>& v : frame_terms)
    for (double x : v) frame_sum += x;
  for (const std::vector<double>& v : self_terms)
    for (double x : v) self_sum += x;
  return frame_sum + self_sum;
}

// The score of chooseReachByAct() for a reach solution: 1000 times reachActDefect(), then the squared distance from
// the reach's start. `below` bounds the work: a candidate whose score is at least `below` gets a lower bound of it
// that is >= `below` instead (the defect's search stops early, see reachActDefect()); one below it, its score.
inline double reachCandidateScore(const TaskSetup& setup, const PlanningProblem& reach, const PlanningProblem& act,
                                  CollisionScene& act_scene, const PlannerOptions& o, const Eigen::VectorXd& q,
                                  double below = std::numeric_limits<double>::infinity()) {
  const double distance = (q - reach.start).squaredNorm();
  if (distance >= below) return distance;  // the defect is >= 0
  const double limit = (below - distance) / 1000.0;
  const double defect = reachActDefect(setup, reach, act, act_scene, o, q, limit);
  const double score = 1000.0 * defect + distance;
  return defect >= limit ? std::max(score, below) : score;  // a bound stays >= `below` despite the rounding
}

// Whether planTask()'s plain probe of a differential-drive task is worth planning: false when the act from the
// reach's own goal placement (goalConfiguration() of the reach with `face_target`, as plan()'s first attempt finds
// it) already passes the object's fixed link or itself (reachActDefect() > 0: the door's arm through its frame),
// since the probe's act then fails and the choice by the act (chooseReachByAct()) is needed anyway; true when the
// reach finds no goal placement (the probe says why). `plain` (if given; it may be `options`, read before) gets, when
// the probe is worth planning and found the reach's goal placement, a PlannerOptions::goal_hint that gives that
// placement to the reach problem of `setup` (the same start): the probe's reach then plans toward it without
// searching it again.
inline bool plainProbeWorthPlanning(const TaskSetup& setup, const PlannerOptions& options,
                                    PlannerOptions* plain = nullptr) {
  const PlanningProblem reach = reachProblem(setup);
  CollisionScene scene = makeCollisionScene(reach);
  GoalIkOptions ik = options.ik;
  ik.face_target = true;
  const GoalConfigurationResult goal =
      goalConfiguration(reach, scene, ik, deadlineAfter(std::chrono::steady_clock::now(), options.time_limit));
  if (!goal.found) return true;
  const PlanningProblem act = actProblem(setup, graspedState(setup, reach.chain.toModelQ(goal.q)));
  CollisionScene act_scene = makeCollisionScene(act);
  // any positive term ends the search: the probe only needs to know whether the defect is 0
  if (reachActDefect(setup, reach, act, act_scene, options, goal.q, std::numeric_limits<double>::min()) > 0.0)
    return false;
  if (plain)
    plain->goal_hint = [start = reach.start, q = goal.q](const PlanningProblem& p) {
      return p.start.size() == start.size() && p.start == start ? q : Eigen::VectorXd();
    };
  return true;
}

}  // namespace detail

/// @brief Make the reach stage's goal search choose the reach by the act that follows (see the file's comment).
///
/// Sets `options.ik.variants`, `options.ik.score` and `options.ik.score_below` (the hooks it had are kept for
/// configurations of another size,
/// the act stage's). For a reach solution (reachProblem()'s nq entries): the variants are, for a UR arm, every
/// closed-form branch at the base shifted by each pair of `choice.forward_shifts` x `choice.side_shifts`; the score
/// is 1000 times the depth (m, summed over the waypoints) to which the robot's links other than the base pass within
/// \f$d_{safe}\f$ + buffer of the object's fixed link and within \f$d_{safe}\f$ of each other over the act's
/// initial trajectory from the solution (10 if the act finds no goal placement: goalConfiguration() with
/// `face_target` and `choice.act_ik_iterations` IK iterations per attempt, its first placement on a straight drive,
/// then interpolatedInitialization(), driveInitialization() and closedChainDriveInitialization()),
/// plus the squared distance from the reach's start. The act's problem is built once, at the first solution scored
/// (actProblem() of graspedState()): the grasp is the same at every solution, only the start differs.
///
/// The goal search scores the solutions in turn through `score_below`, each bounded by the least score so far: one
/// that cannot beat it gets a lower bound of its score, at least that least one, instead of the score. The search
/// keeps the first solution of the least score, so the pick is the one the full scores give, for less work (the
/// bound is 1000 times the depth at the waypoints summed so far, the one at the solution itself first, then the
/// others coarse to fine, plus the squared distance). `score` gives the full score.
/// @param setup the task (from setupTask()); copied into the hooks.
/// @param options the planner settings of both stages, changed in place.
/// @param choice the base shifts and the IK budget of the rank's act goal searches.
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
  auto score_below = options.ik.score_below;
  options.ik.variants = [reach, g, choice, nq, variants](const Eigen::VectorXd& q) {
    if (q.size() != nq) return variants ? variants(q) : std::vector<Eigen::VectorXd>{};
    return g ? detail::reachVariants(*reach, *g, q, choice) : std::vector<Eigen::VectorXd>{};
  };
  PlannerOptions plain = options;  // the act's settings, without the hooks for the reach
  plain.ik.variants = variants;
  plain.ik.score = score;
  plain.ik.score_below = score_below;
  if (choice.act_ik_iterations > 0) plain.ik.ik_iterations = choice.act_ik_iterations;  // the rank's act searches
  // the act's problem and scene, built at the first solution scored or bounded
  struct Act {
    PlanningProblem problem;
    std::unique_ptr<CollisionScene> scene;
  };
  auto act = std::make_shared<Act>();
  auto actAt = [task, reach, act](const Eigen::VectorXd& q) -> Act& {
    if (!act->scene) {
      act->problem = actProblem(*task, graspedState(*task, reach->chain.toModelQ(q)));
      act->scene = std::make_unique<CollisionScene>(makeCollisionScene(act->problem));
    }
    return *act;
  };
  // another stage's configuration (the act's placements): the hooks the options had (0 without a score)
  auto other = [score, score_below](const Eigen::VectorXd& q, double below) {
    return score_below ? score_below(q, below) : score ? score(q) : 0.0;
  };
  options.ik.score = [task, reach, nq, plain, actAt, other](const Eigen::VectorXd& q) {
    if (q.size() != nq) return other(q, std::numeric_limits<double>::infinity());
    Act& a = actAt(q);
    return detail::reachCandidateScore(*task, *reach, a.problem, *a.scene, plain, q);
  };
  // below the least so far: the score; else a lower bound of it that is >= it, which does not change the pick
  options.ik.score_below = [task, reach, nq, plain, actAt, other](const Eigen::VectorXd& q, double below) {
    if (q.size() != nq) return other(q, below);
    Act& a = actAt(q);
    return detail::reachCandidateScore(*task, *reach, a.problem, *a.scene, plain, q, below);
  };
}

}  // namespace vkc

// planTask() (task_plan.hpp) uses chooseReachByAct(); included here so that either header alone gives both.
#include "vkc/planning/task_plan.hpp"
