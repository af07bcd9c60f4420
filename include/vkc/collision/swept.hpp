/// @file
/// @brief Swept (continuous) collision checks between two states and a dense trajectory validator.
#pragma once

#include <cmath>
#include <map>
#include <optional>
#include <string>
#include <tuple>
#include <vector>

#include "vkc/collision/collision_scene.hpp"
#include "vkc/collision/distance_gradient.hpp"

namespace vkc {

/// @brief A contact found between two states, at the interpolated state \f$q(t) = (1-t)\,q_0 + t\,q_1\f$.
struct SweptContact {
  Contact contact;        ///< the contact at q(t) (witness points, normal, distance at that state)
  double fraction = 0.0;  ///< t in [0, 1]: 0 attributes it fully to q0, 1 fully to q1
};

/// @brief Upper bound on how far any collision-geometry point moves between q0 and q1 (m), without Jacobians.
///
/// Sum over movable joints of \f$L_j\,|\Delta q_j|\f$ with \f$L_j = 1\f$ for a prismatic joint and, for a
/// revolute joint, \f$L_j\f$ = the largest distance from a point on the joint axis (its frame origin) to any
/// collision geometry of the links it moves, bounded over every configuration: offsets of the downstream joint
/// origins and post-transforms plus each geometry's bounding radius, plus for downstream prismatic joints their
/// largest extension on the segment, \f$\max(|q_{0,j}|, |q_{1,j}|)\f$. Each point moves along a path no longer than
/// this bound, so ceil(bound / max_step) sub-steps keep every point within max_step per sub-step.
/// @param model the model.
/// @param scene its collision scene (supplies the geometry radii).
/// @param q0 first state (size nq).
/// @param q1 second state (size nq).
/// @return the bound (m).
/// @throws vkc::InvalidArgument for wrong sizes or non-finite entries.
template <typename D0, typename D1>
double motionBound(const Model& model, const CollisionScene& scene, const Eigen::MatrixBase<D0>& q0,
                   const Eigen::MatrixBase<D1>& q1) {
  model.checkConfiguration(q0, "motionBound q0");
  model.checkConfiguration(q1, "motionBound q1");
  check(scene.nlinks() == model.nlinks(), "motionBound: scene has ", scene.nlinks(), " links, model '", model.name(),
        "' has ", model.nlinks());
  const int n = model.nlinks();
  std::vector<double> reach(n, -1.0);  // < 0: no geometry in the subtree
  for (int k = n - 1; k >= 0; --k) {
    double r = scene.hasCollisionGeometry(k) ? scene.linkReach(k) : -1.0;
    for (int c : model.childLinks(k)) {
      if (reach[c] < 0.0) continue;
      const int j = c - 1;
      double off = model.jointOrigin(j).translation().norm() + model.jointPost(j).translation().norm() + reach[c];
      const int qi = model.jointQIndex(j);
      if (qi >= 0 && model.jointType(j) == JointType::Prismatic)
        off += std::max(std::abs(double(q0[qi])), std::abs(double(q1[qi])));
      r = std::max(r, off);
    }
    reach[k] = r;
  }
  double bound = 0.0;
  for (int j = 0; j < model.njoints(); ++j) {
    const int qi = model.jointQIndex(j);
    const int c = j + 1;
    if (qi < 0 || reach[c] < 0.0) continue;
    const double dq = std::abs(double(q1[qi]) - double(q0[qi]));
    const double lever =
        model.jointType(j) == JointType::Prismatic ? 1.0 : model.jointPost(j).translation().norm() + reach[c];
    bound += lever * dq;
  }
  return bound;
}

/// @brief Number of sub-steps so that no collision-geometry point moves more than max_step per sub-step.
/// @param model the model.
/// @param scene its collision scene.
/// @param q0 first state.
/// @param q1 second state.
/// @param max_step largest motion per sub-step (m, > 0).
/// @return ceil(motionBound() / max_step), at least 1.
/// @throws vkc::InvalidArgument for max_step <= 0 or bad states.
template <typename D0, typename D1>
int sweptSubsteps(const Model& model, const CollisionScene& scene, const Eigen::MatrixBase<D0>& q0,
                  const Eigen::MatrixBase<D1>& q1, double max_step = 0.01) {
  check(std::isfinite(max_step) && max_step > 0.0, "sweptSubsteps: max_step must be finite and > 0, got ", max_step);
  const double b = motionBound(model, scene, q0, q1);
  const double steps = std::ceil(b / max_step);
  check(steps < 1e7, "sweptSubsteps: motion bound ", b, " m needs more than 1e7 sub-steps of ", max_step, " m");
  return std::max(1, static_cast<int>(steps));
}

/// @brief Contacts between two states: every geometry pair closer than threshold somewhere on the straight
///   joint-space segment, reported once, at the sub-state where it is closest.
///
/// The segment is sampled at \f$t = s/N\f$, s = 0..N (end states included) with N = sweptSubsteps(); a thin obstacle
/// thicker than max_step cannot slip between two samples. Each contact carries its fraction t, so the planner can
/// linearize it at both waypoints with weights 1 - t and t (sweptDistanceGradients()).
/// @note Continuous version of Eqs. (6) and (7) of the paper (TrajOpt's swept collision, Sec. on continuous-time
///   safety).
/// @param model the model.
/// @param data workspace; left at q1.
/// @param scene the scene; left updated at q1.
/// @param q0 first state.
/// @param q1 second state.
/// @param threshold report pairs with signed distance below this (m).
/// @param out the contacts (overwritten), sorted by pair.
/// @param max_step largest motion of any geometry point per sub-step (m), default 1 cm.
/// @return the number of sub-steps N used.
template <typename D0, typename D1>
int sweptContacts(const Model& model, Data& data, CollisionScene& scene, const Eigen::MatrixBase<D0>& q0,
                  const Eigen::MatrixBase<D1>& q1, double threshold, std::vector<SweptContact>& out,
                  double max_step = 0.01) {
  const int N = sweptSubsteps(model, scene, q0, q1, max_step);
  std::map<std::tuple<int, int, int, int, int>, SweptContact> best;
  std::vector<Contact> cs;
  Eigen::VectorXd q(model.nq());
  for (int s = 0; s <= N; ++s) {
    const double t = static_cast<double>(s) / N;
    q = (1.0 - t) * q0.template cast<double>() + t * q1.template cast<double>();
    forwardKinematics(model, data, q);
    scene.update(model, data);
    scene.contacts(threshold, cs);
    for (Contact& c : cs) {
      const auto key = std::make_tuple(c.link_a, c.link_b, c.obstacle, c.geom_a, c.geom_b);
      auto it = best.find(key);
      if (it == best.end() || c.distance < it->second.contact.distance) best[key] = SweptContact{std::move(c), t};
    }
  }
  out.clear();
  for (auto& kv : best) out.push_back(std::move(kv.second));
  return N;
}

/// @brief Gradients of a swept contact's distance with respect to both end states.
///
/// The contact is evaluated at \f$q(t) = (1-t)q_0 + tq_1\f$, so
/// \f$\partial d/\partial q_0 = (1-t)\nabla_q d(q(t))\f$ and \f$\partial d/\partial q_1 = t\,\nabla_q d(q(t))\f$
/// (t fixed), with \f$\nabla_q d\f$ from distanceGradient().
/// @param model the model.
/// @param data workspace (forwardKinematics() is run at q(t); left there).
/// @param q0 first state.
/// @param q1 second state.
/// @param swept the swept contact.
/// @param g0 output gradient with respect to q0 (1 x nq).
/// @param g1 output gradient with respect to q1 (1 x nq).
template <typename D0, typename D1>
void sweptDistanceGradients(const Model& model, Data& data, const Eigen::MatrixBase<D0>& q0,
                            const Eigen::MatrixBase<D1>& q1, const SweptContact& swept,
                            Eigen::Ref<Eigen::RowVectorXd, 0, Eigen::InnerStride<>> g0,
                            Eigen::Ref<Eigen::RowVectorXd, 0, Eigen::InnerStride<>> g1) {
  const double t = swept.fraction;
  const Eigen::VectorXd q = (1.0 - t) * q0.template cast<double>() + t * q1.template cast<double>();
  forwardKinematics(model, data, q);
  check(g1.size() == model.nq(), "sweptDistanceGradients: g1 has ", g1.size(), " entries, expected nq = ", model.nq());
  distanceGradient(model, data, swept.contact, g0);
  g1 = t * g0;
  g0 *= (1.0 - t);
}

/// @brief Outcome of validateTrajectory().
struct TrajectoryCheck {
  bool collision_free = true;      ///< true if no checked state penetrates beyond the tolerance
  int step = -1;                   ///< first colliding segment [step, step + 1] (or waypoint step), -1 if none
  double fraction = 0.0;           ///< position t in that segment of the colliding state
  Eigen::VectorXd q;               ///< the first colliding state (empty if none)
  std::optional<Contact> contact;  ///< the deepest pair at that state, with names
  int states_checked = 0;          ///< number of states checked
  std::string reason;              ///< human-readable summary ("collision between 'a' and 'b' ..." or "collision free")
};

/// @brief Dense validation of a whole trajectory: every segment sampled so that no geometry point moves more
///   than max_step between checks; stops at the first state in collision.
///
/// Independent of any optimizer: use it to judge success of a planned trajectory.
/// @param model the model.
/// @param data workspace (left at the last checked state).
/// @param scene the scene (left at the last checked state).
/// @param trajectory T x nq, one waypoint per row (T >= 1).
/// @param max_step largest motion per check (m), default 1 cm.
/// @param tolerance penetration depth tolerated (m, >= 0).
/// @return where the first collision is, if any.
/// @throws vkc::InvalidArgument for a wrong number of columns, an empty or non-finite trajectory.
template <typename Derived>
TrajectoryCheck validateTrajectory(const Model& model, Data& data, CollisionScene& scene,
                                   const Eigen::MatrixBase<Derived>& trajectory, double max_step = 0.01,
                                   double tolerance = 0.0) {
  check(trajectory.cols() == model.nq(), "validateTrajectory: trajectory has ", trajectory.cols(),
        " columns, expected nq = ", model.nq());
  check(trajectory.rows() >= 1, "validateTrajectory: trajectory has no waypoints");
  check(tolerance >= 0.0, "validateTrajectory: tolerance must be >= 0, got ", tolerance);
  TrajectoryCheck r;
  const int T = static_cast<int>(trajectory.rows());
  Eigen::VectorXd q(model.nq());
  auto test = [&](int step, double t) {
    forwardKinematics(model, data, q);
    scene.update(model, data);
    ++r.states_checked;
    if (!scene.isColliding(tolerance)) return false;
    r.collision_free = false;
    r.step = step;
    r.fraction = t;
    r.q = q;
    std::vector<Contact> cs;
    scene.contacts(-tolerance, cs);
    for (const Contact& c : cs)
      if (!r.contact || c.distance < r.contact->distance) r.contact = c;
    if (r.contact)
      r.reason = detail::cat("collision between '", r.contact->name_a, "' and '", r.contact->name_b,
                             "' (distance ", r.contact->distance, " m) at step ", step, ", fraction ", t);
    else
      r.reason = detail::cat("collision at step ", step, ", fraction ", t);
    return true;
  };
  for (int k = 0; k < T; ++k)
    model.checkConfiguration(trajectory.row(k).transpose(), detail::cat("trajectory row ", k));
  for (int k = 0; k + 1 < T; ++k) {
    const Eigen::VectorXd a = trajectory.row(k).transpose(), b = trajectory.row(k + 1).transpose();
    const int N = sweptSubsteps(model, scene, a, b, max_step);
    for (int s = 0; s < N; ++s) {
      const double t = static_cast<double>(s) / N;
      q = (1.0 - t) * a + t * b;
      if (test(k, t)) return r;
    }
  }
  q = trajectory.row(T - 1).transpose();
  if (test(T - 1, 0.0)) return r;
  r.reason = "collision free";
  return r;
}

}  // namespace vkc
