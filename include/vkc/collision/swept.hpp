/// @file
/// @brief Swept (continuous) collision checks between two states and a dense trajectory validator.
#pragma once

#include <algorithm>
#include <chrono>
#include <cmath>
#include <exception>
#include <limits>
#include <map>
#include <optional>
#include <string>
#include <thread>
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

/// @brief Per-link and per-pair upper bounds on the motion of collision geometry along one joint-space segment,
///   tighter than motionBound(): the basis of conservative advancement (validateTrajectory(), the planner's
///   contact sampling).
///
/// For the segment \f$q(t) = (1-t)\,q_0 + t\,q_1\f$, \f$t \in [0, 1]\f$, and a link a with collision geometry, the
/// path from the root to a is walked: a movable joint j on it contributes \f$L_{j,a}\,|\Delta q_j|\f$ with
/// \f$L_{j,a} = 1\f$ (prismatic) or \f$L_{j,a}\f$ = the largest distance from the joint's axis point to a geometry
/// point of **link a only** (the offsets of the joints between j and a, their post-transforms, the largest
/// extension \f$\max(|q_{0,i}|, |q_{1,i}|)\f$ of the prismatic joints between them, and a's geometry reach). Summed
/// over the path this bounds the length of the path of every geometry point of a (linkBound()).
///
/// For a link–link pair (a, b) only the joints below their lowest common ancestor c count: the joints above c
/// move both links by the same rigid motion, which leaves their distance unchanged, so the change of the pair's
/// distance is at most the motion of a relative to c plus that of b relative to c (pairBound()). For a
/// link–obstacle pair it is linkBound(a). Every value is for the whole segment; on a sub-interval
/// \f$[t_1, t_2]\f$ the bound is \f$(t_2 - t_1)\f$ times it (each term is linear in \f$|\Delta q|\f$, and the lever
/// arms, taken over the whole segment, bound those of any sub-interval). Signed distances are 1-Lipschitz in the
/// motion of the geometry, so a pair at distance d at \f$q(t_1)\f$ keeps a distance \f$\ge d - (t_2 - t_1)\,
/// \text{pairBound}\f$ on \f$[t_1, t_2]\f$.
///
/// Build once per model and scene (the allowed-collision matrix is read at construction), then call setSegment()
/// per segment (O(links x depth)).
class PairMotionBounds {
 public:
  /// @brief Precompute the link tree (depths, lowest common ancestors) and the pairs the scene checks.
  /// @param model the model.
  /// @param scene its collision scene (geometry reach, allowed-collision matrix as of now).
  /// @throws vkc::InvalidArgument if the scene was built for a model with another number of links.
  PairMotionBounds(const Model& model, const CollisionScene& scene) {
    check(scene.nlinks() == model.nlinks(), "PairMotionBounds: scene has ", scene.nlinks(), " links, model '",
          model.name(), "' has ", model.nlinks());
    n_ = model.nlinks();
    depth_.assign(n_, 0);
    parent_.assign(n_, -1);
    reach_.assign(n_, 0.0);
    geom_.assign(n_, 0);
    for (int l = 0; l < n_; ++l) {
      parent_[l] = model.parentLink(l);
      depth_[l] = parent_[l] < 0 ? 0 : depth_[parent_[l]] + 1;  // topological order: parents first
      geom_[l] = scene.hasCollisionGeometry(l) ? 1 : 0;
      if (geom_[l]) reach_[l] = scene.linkReach(l);
    }
    const AllowedCollisionMatrix& acm = scene.allowedCollisions();
    obstacle_checked_.assign(n_, 0);
    for (int l = 0; l < n_; ++l) {
      if (!geom_[l]) continue;
      for (int o = 0; o < scene.nobstacles() && !obstacle_checked_[l]; ++o)
        if (!acm.linkObstacleAllowed(l, o)) obstacle_checked_[l] = 1;
      for (int b = l + 1; b < n_; ++b)
        if (geom_[b] && !acm.linksAllowed(l, b)) self_pairs_.emplace_back(l, b, lca(l, b));
    }
    prefix_.assign(n_, {});
    for (int l = 0; l < n_; ++l) prefix_[l].assign(depth_[l] + 1, 0.0);
  }

  /// @brief Compute the bounds of the segment from q0 to q1.
  /// @param model the model given to the constructor.
  /// @param q0 first state (size nq).
  /// @param q1 second state (size nq).
  /// @throws vkc::InvalidArgument for wrong sizes, non-finite entries or another model.
  template <typename D0, typename D1>
  void setSegment(const Model& model, const Eigen::MatrixBase<D0>& q0, const Eigen::MatrixBase<D1>& q1) {
    check(model.nlinks() == n_, "PairMotionBounds::setSegment: built for ", n_, " links, model '", model.name(),
          "' has ", model.nlinks());
    check(q0.size() == model.nq() && q1.size() == model.nq(), "PairMotionBounds::setSegment: states have sizes ",
          q0.size(), " and ", q1.size(), ", expected nq = ", model.nq());
    check(q0.allFinite() && q1.allFinite(), "PairMotionBounds::setSegment: states are not finite");
    max_link_ = 0.0;
    for (int a = 0; a < n_; ++a) {
      if (!geom_[a]) continue;
      std::vector<double>& pre = prefix_[a];
      // contributions of the joints into the path nodes, from a up to the root (pre[k]: joint into the node at
      // depth k), then prefix sums from the root down
      double r = reach_[a];
      for (int x = a; parent_[x] >= 0; x = parent_[x]) {
        const int j = x - 1;
        const int qi = model.jointQIndex(j);
        const bool prismatic = model.jointType(j) == JointType::Prismatic;
        const double post = model.jointPost(j).translation().norm();
        double c = 0.0;
        if (qi >= 0) {
          const double dq = std::abs(double(q1[qi]) - double(q0[qi]));
          c = (prismatic ? 1.0 : post + r) * dq;
        }
        pre[depth_[x]] = c;
        r += model.jointOrigin(j).translation().norm() + post;
        if (qi >= 0 && prismatic) r += std::max(std::abs(double(q0[qi])), std::abs(double(q1[qi])));
      }
      pre[0] = 0.0;
      for (size_t k = 1; k < pre.size(); ++k) pre[k] += pre[k - 1];
      if (obstacle_checked_[a]) max_link_ = std::max(max_link_, pre.back());
    }
    max_pair_ = max_link_;
    for (const auto& [a, b, c] : self_pairs_) max_pair_ = std::max(max_pair_, relative(a, c) + relative(b, c));
  }

  /// @brief Bound on the path length of any geometry point of a link over the segment (m).
  /// @param link link index (0 for a link without geometry).
  /// @return the bound.
  double linkBound(int link) const { return geom_.at(link) ? prefix_[link].back() : 0.0; }
  /// @brief Bound on the change of the signed distance of a pair over the segment (m).
  /// @param link_a first link.
  /// @param link_b second link, or -1 for a static obstacle.
  /// @return linkBound(link_a) for an obstacle, else the motions of both relative to their common ancestor.
  double pairBound(int link_a, int link_b) const {
    if (link_b < 0) return linkBound(link_a);
    if (!geom_.at(link_a) || !geom_.at(link_b)) return 0.0;
    const int c = lca(link_a, link_b);
    return relative(link_a, c) + relative(link_b, c);
  }
  /// @brief The largest pairBound() over every pair the scene checks (non-allowed link–link pairs and links with
  ///   a non-allowed obstacle), i.e. a bound for the pairs a query did not report.
  /// @return the bound (m).
  double maxPairBound() const { return max_pair_; }
  /// @brief The link–link pairs the scene checks (not allowed, both with geometry), as (a, b, lowest common
  ///   ancestor) with a < b.
  /// @return the pairs.
  const std::vector<std::tuple<int, int, int>>& selfPairs() const { return self_pairs_; }
  /// @brief Whether a link is checked against some obstacle (it has geometry and a non-allowed obstacle).
  /// @param link link index.
  /// @return true if so.
  bool obstacleChecked(int link) const { return obstacle_checked_.at(link) != 0; }

 private:
  int lca(int a, int b) const {
    while (depth_[a] > depth_[b]) a = parent_[a];
    while (depth_[b] > depth_[a]) b = parent_[b];
    while (a != b) {
      a = parent_[a];
      b = parent_[b];
    }
    return a;
  }
  // motion of link a relative to its ancestor c
  double relative(int a, int c) const { return prefix_[a].back() - prefix_[a][depth_[c]]; }

  int n_ = 0;
  std::vector<int> depth_, parent_;
  std::vector<char> geom_, obstacle_checked_;
  std::vector<double> reach_;
  std::vector<std::tuple<int, int, int>> self_pairs_;  // (a, b, lowest common ancestor)
  std::vector<std::vector<double>> prefix_;
  double max_link_ = 0.0, max_pair_ = 0.0;
};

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
  int states_checked = 0;          ///< number of states checked (a scene query or a re-evaluation of pairs there)
  int scene_queries = 0;           ///< of those, states where the whole scene was queried (validateTrajectory(): the first)
  int pair_queries = 0;            ///< single geometry pairs re-evaluated at the other states (validateTrajectory())
  int link_pair_queries = 0;       ///< link pairs re-queried at the other states (validateTrajectory(); see there)
  std::string reason;              ///< human-readable summary ("collision between 'a' and 'b' ..." or "collision free")
  /// The deadline of validateTrajectory() passed before the check finished: `collision_free` is then false
  /// (nothing was proven) and `step` is the segment reached.
  bool timed_out = false;
};

namespace detail {
/// Distance up to which validateTrajectory() asks the scene for pair distances (m): pairs farther than this are
/// culled by the broad phase and bounded by it. Only the speed depends on it (the result is the dense check's);
/// larger values mean fewer link-pair queries but more tracked pairs.
constexpr double kAdvancementQueryDistance = 0.2;
/// Subtracted from every computed distance before it is used as a lower bound (m): covers the convergence
/// tolerance of GJK (1e-9 m) with a wide margin.
constexpr double kAdvancementMargin = 1e-4;
/// Pairs whose separating-axis lower bound is at least this far apart (m) are tracked with that bound instead of
/// their narrow-phase distance (CollisionScene::contacts() / pairContact() with `exact_below`): a lower bound is
/// all the budgets need, and it costs a few support evaluations. Only the speed depends on it; 0 computes every
/// distance exactly.
constexpr double kAdvancementExactBelow = 0.03;
}  // namespace detail

namespace detail {

// TrajectoryCheck::reason of a collision at fraction t of segment k (or waypoint k), with its deepest pair if any.
inline std::string collisionReason(const std::optional<Contact>& contact, int k, double t) {
  if (contact)
    return cat("collision between '", contact->name_a, "' and '", contact->name_b, "' (distance ", contact->distance,
               " m) at step ", k, ", fraction ", t);
  return cat("collision at step ", k, ", fraction ", t);
}
// TrajectoryCheck::reason of a check stopped by its deadline at segment k of `segments`.
inline std::string timeOutReason(int k, int segments) {
  return cat("time limit reached at step ", k, " of ", segments, " before the collision check finished");
}

// validateTrajectory()'s walk over the dense grid of states (segment k, sub-step s; k == T - 1: the last waypoint)
// by conservative advancement: a scene query sets a distance budget per close geometry pair and one per link pair
// (link-link, or a link against all obstacles) for that link pair's other geometry pairs; each grid step charges
// every budget with its pair's motion bound, and only states where a budget runs out are evaluated: the geometry
// pairs whose budget ran out, and the link pairs whose budget ran out (CollisionScene::linkPairContacts(), which
// replaces their tracked geometry pairs). Per link pair, not one budget for all the unreported pairs: the
// largest bound (a door frame at the tip of a VKC, levered by every joint) would otherwise set the pace of the
// scene queries for every pair.
template <typename Derived>
class AdvancementWalk {
 public:
  AdvancementWalk(const Model& model, Data& data, CollisionScene& scene, const Eigen::MatrixBase<Derived>& trajectory,
                  double max_step, double tolerance)
      : model_(model),
        data_(data),
        scene_(scene),
        traj_(trajectory),
        T_(static_cast<int>(trajectory.rows())),
        N_(gridSteps(model, scene, trajectory, max_step)),
        tolerance_(tolerance),
        bounds_(model, scene),
        q_(model.nq()) {
    for (int l = 0; l < model.nlinks(); ++l)
      if (bounds_.obstacleChecked(l)) groups_.push_back(Budget{l, -1, -1, -1, -1, 0.0, 0.0, 0.0, 0});
    for (const auto& [a, b, c] : bounds_.selfPairs()) groups_.push_back(Budget{a, -1, b, -1, -1, 0.0, 0.0, 0.0, 0});
  }

  TrajectoryCheck run(std::chrono::steady_clock::time_point deadline) {
    int k = 0, s = 0;
    stateAt(k, s);
    if (sceneQuery(k, s)) return r_;
    const bool timed = deadline != std::chrono::steady_clock::time_point::max();
    while (k < T_ - 1) {
      if (timed && std::chrono::steady_clock::now() >= deadline) {
        reportTimeOut(k, s);
        return r_;
      }
      const long m = stepsWithinBudgets();
      const long left = N_[k] - s;  // grid steps to the next waypoint (k + 1, 0)
      if (m >= left) {              // every state up to and including the next waypoint is free
        charge(left);
        ++k;
        s = 0;
        setCosts(k);
        continue;  // at k == T - 1 the last waypoint is free too
      }
      // states s + 1 .. s + m are free; the next one is due for the budgets that end there
      charge(m + 1);
      const int seg = k;
      s += static_cast<int>(m) + 1;
      if (s == N_[k]) {
        ++k;
        s = 0;
      }
      stateAt(k, s);
      if (k != seg) setCosts(k);
      if (evaluateDue(k, s, m)) return r_;
    }
    r_.reason = "collision free";
    return r_;
  }

 private:
  // A distance budget: of one geometry pair (pairs_), or of the geometry pairs of a link pair that are not tracked
  // (groups_: geom_a, obstacle and geom_b are -1; link_b = -1: link_a against every obstacle).
  struct Budget {
    int link_a, geom_a, link_b, obstacle, geom_b;
    double budget, used, cost;  // distance budget (m), bound accumulated since evaluated, bound per grid step
    long steps;                 // grid steps left within the budget
  };

  // N_k = sweptSubsteps() of every segment.
  static std::vector<int> gridSteps(const Model& model, const CollisionScene& scene,
                                    const Eigen::MatrixBase<Derived>& trajectory, double max_step) {
    const int T = static_cast<int>(trajectory.rows());
    std::vector<int> N(std::max(0, T - 1));
    for (int k = 0; k + 1 < T; ++k)
      N[k] = sweptSubsteps(model, scene, trajectory.row(k).transpose(), trajectory.row(k + 1).transpose(), max_step);
    return N;
  }

  // q = the grid state (k, s), by the dense check's expression: bit-identical states.
  void stateAt(int k, int s) {
    if (k == T_ - 1) {
      q_ = traj_.row(T_ - 1).transpose();
      return;
    }
    const double t = static_cast<double>(s) / N_[k];
    const Eigen::VectorXd a = traj_.row(k).transpose(), b = traj_.row(k + 1).transpose();
    q_ = (1.0 - t) * a + t * b;
  }

  // q is colliding: report the deepest pair, as the dense check reports it.
  void reportCollision(int k, int s) {
    const double t = k == T_ - 1 ? 0.0 : static_cast<double>(s) / N_[k];
    scene_.update(model_, data_);
    scene_.contacts(-tolerance_, cs_);
    r_.collision_free = false;
    r_.step = k;
    r_.fraction = t;
    r_.q = q_;
    for (const Contact& c : cs_)
      if (!r_.contact || c.distance < r_.contact->distance) r_.contact = c;
    r_.reason = collisionReason(r_.contact, k, t);
  }

  void reportTimeOut(int k, int s) {
    r_.collision_free = false;
    r_.timed_out = true;
    r_.step = k;
    r_.fraction = static_cast<double>(s) / N_[k];
    r_.reason = timeOutReason(k, T_ - 1);
  }

  // Motion bound per grid step of a budget's pair on the segment of bounds_ (N grid steps; 0 at the last waypoint).
  double costOf(const Budget& p, int k) const {
    return k < T_ - 1 ? bounds_.pairBound(p.link_a, p.link_b) / N_[k] : 0.0;
  }

  // Motion bound per grid step of every budget on segment k.
  void setCosts(int k) {
    if (k >= T_ - 1) return;
    bounds_.setSegment(model_, traj_.row(k).transpose(), traj_.row(k + 1).transpose());
    for (Budget& p : pairs_) p.cost = costOf(p, k);
    for (Budget& g : groups_) g.cost = costOf(g, k);
  }

  // Track the contacts of a query (new budgets d - eps, not due at this state); true if one is a collision.
  bool track(const std::vector<Contact>& cs, int k) {
    for (const Contact& c : cs)
      if (c.distance < -tolerance_) return true;
    for (const Contact& c : cs) {
      pairs_.push_back(Budget{c.link_a, c.geom_a, c.link_b, c.obstacle, c.geom_b, c.distance - kAdvancementMargin,
                              0.0, 0.0, -1});
      pairs_.back().cost = costOf(pairs_.back(), k);
    }
    return false;
  }

  // A scene query at the grid state (k, s) (q): new budgets for the pairs closer than D and one per link pair for
  // its others; true on a collision.
  bool sceneQuery(int k, int s) {
    forwardKinematics(model_, data_, q_);
    scene_.update(model_, data_);
    ++r_.states_checked;
    ++r_.scene_queries;
    scene_.contacts(kAdvancementQueryDistance, cs_, kAdvancementExactBelow);
    pairs_.clear();
    for (Budget& g : groups_) g.budget = kAdvancementQueryDistance - kAdvancementMargin, g.used = 0.0;
    setCosts(k);
    if (track(cs_, k)) {
      reportCollision(k, s);
      return true;
    }
    return false;
  }

  // Largest number m of grid steps from the current state within every budget (each budget's own count in `steps`).
  long stepsWithinBudgets() {
    long m = std::numeric_limits<long>::max();
    auto within = [&](Budget& p) {
      p.steps = std::numeric_limits<long>::max();
      if (p.cost > 0.0) {
        const double room = p.budget - p.used;
        long mi = room < p.cost ? 0 : static_cast<long>(std::min(std::floor(room / p.cost), 1e15));
        while (mi > 0 && p.used + static_cast<double>(mi) * p.cost > p.budget) --mi;
        p.steps = mi;
      }
      m = std::min(m, p.steps);
    };
    for (Budget& p : pairs_) within(p);
    for (Budget& g : groups_) within(g);
    return m;
  }

  // Charge every budget with `steps` grid steps of motion.
  void charge(long steps) {
    for (Budget& p : pairs_) p.used += static_cast<double>(steps) * p.cost;
    for (Budget& g : groups_) g.used += static_cast<double>(steps) * g.cost;
  }

  // At the grid state (k, s) (q), re-query the link pairs whose budget ran out after m free steps (their tracked
  // pairs replaced) and re-evaluate the geometry pairs whose budget ran out, restarting their budgets; true on a
  // collision.
  bool evaluateDue(int k, int s, long m) {
    forwardKinematics(model_, data_, q_);
    ++r_.states_checked;
    for (Budget& g : groups_) {
      if (g.steps != m) continue;
      scene_.linkPairContacts(data_, g.link_a, g.link_b, kAdvancementQueryDistance, cs_, kAdvancementExactBelow);
      ++r_.link_pair_queries;
      pairs_.erase(std::remove_if(pairs_.begin(), pairs_.end(),
                                  [&](const Budget& p) { return p.link_a == g.link_a && p.link_b == g.link_b; }),
                   pairs_.end());
      if (track(cs_, k)) {
        reportCollision(k, s);
        return true;
      }
      g.budget = kAdvancementQueryDistance - kAdvancementMargin;
      g.used = 0.0;
    }
    for (Budget& p : pairs_) {
      if (p.steps != m) continue;
      const Contact c =
          scene_.pairContact(data_, p.link_a, p.geom_a, p.link_b, p.obstacle, p.geom_b, kAdvancementExactBelow,
                             false);
      ++r_.pair_queries;
      if (c.distance < -tolerance_) {
        reportCollision(k, s);
        return true;
      }
      p.budget = c.distance - kAdvancementMargin;
      p.used = 0.0;
    }
    return false;
  }

  const Model& model_;
  Data& data_;
  CollisionScene& scene_;
  const Eigen::MatrixBase<Derived>& traj_;
  int T_;
  std::vector<int> N_;
  double tolerance_;
  PairMotionBounds bounds_;
  std::vector<Budget> pairs_;   // the geometry pairs closer than D at their link pair's last query
  std::vector<Budget> groups_;  // per checked link pair: its geometry pairs not in pairs_
  std::vector<Contact> cs_;
  Eigen::VectorXd q_;
  TrajectoryCheck r_;
};

}  // namespace detail

namespace detail {

// validateTrajectory() with `runs` threads (see there): run c walks segments [bound(c), bound(c + 1)], the first
// over the caller's scene and data, the others over copies made before any thread starts.
inline TrajectoryCheck validateTrajectoryRuns(const Model& model, Data& data, CollisionScene& scene,
                                              const Eigen::MatrixXd& trajectory, double max_step, double tolerance,
                                              std::chrono::steady_clock::time_point deadline, int runs) {
  const int segments = static_cast<int>(trajectory.rows()) - 1;
  auto bound = [&](int c) { return static_cast<int>((static_cast<long>(segments) * c) / runs); };
  std::vector<CollisionScene> scenes;
  scenes.reserve(static_cast<std::size_t>(runs - 1));
  for (int c = 1; c < runs; ++c) scenes.emplace_back(scene);
  std::vector<TrajectoryCheck> parts(static_cast<std::size_t>(runs));
  std::vector<std::exception_ptr> errors(static_cast<std::size_t>(runs));
  auto walkRun = [&](int c) {
    try {
      const Eigen::MatrixXd rows = trajectory.middleRows(bound(c), bound(c + 1) - bound(c) + 1);
      Data own(model);
      AdvancementWalk<Eigen::MatrixXd> walk(model, c == 0 ? data : own,
                                            c == 0 ? scene : scenes[static_cast<std::size_t>(c - 1)], rows, max_step,
                                            tolerance);
      parts[static_cast<std::size_t>(c)] = walk.run(deadline);
    } catch (...) {
      errors[static_cast<std::size_t>(c)] = std::current_exception();
    }
  };
  std::vector<std::thread> pool;
  for (int c = 1; c < runs; ++c) pool.emplace_back(walkRun, c);
  walkRun(0);
  for (std::thread& th : pool) th.join();
  for (const std::exception_ptr& e : errors)
    if (e) std::rethrow_exception(e);
  TrajectoryCheck r;
  r.reason = "collision free";
  for (const TrajectoryCheck& p : parts) {
    r.states_checked += p.states_checked;
    r.scene_queries += p.scene_queries;
    r.pair_queries += p.pair_queries;
    r.link_pair_queries += p.link_pair_queries;
  }
  for (int c = 0; c < runs; ++c) {
    const TrajectoryCheck& p = parts[static_cast<std::size_t>(c)];
    if (p.collision_free) continue;
    r.collision_free = false;
    r.timed_out = p.timed_out;
    r.step = p.step + bound(c);
    r.fraction = p.fraction;
    r.q = p.q;
    r.contact = p.contact;
    r.reason = p.timed_out ? timeOutReason(r.step, segments) : collisionReason(r.contact, r.step, r.fraction);
    break;
  }
  return r;
}

}  // namespace detail

/// @brief Validation of a whole trajectory, exactly as dense as sampling every segment so that no geometry point
///   moves more than max_step between checks, but evaluating only what conservative advancement cannot prove
///   free; stops at the first state in collision.
///
/// The dense reference: segment k is sampled at \f$t = s/N_k\f$, \f$s = 0..N_k-1\f$, with
/// \f$N_k\f$ = sweptSubsteps(), then the last waypoint; a state is in collision if some pair's signed distance is
/// below -tolerance. This function walks the same grid of states in the same order. A scene query
/// `contacts(D)` (D = detail::kAdvancementQueryDistance) gives the distance \f$d_p\f$ of every pair closer than D;
/// the others are at least D away. From then on each reported pair p has the budget \f$d_p - \epsilon\f$
/// (\f$\epsilon\f$ = detail::kAdvancementMargin), and each checked link pair (two links, or a link and the obstacles)
/// the budget \f$D - \epsilon\f$ for its geometry pairs that were not reported; walking the grid, a budget is
/// charged with its link pair's PairMotionBounds::pairBound() per grid step. A grid state is skipped while no
/// budget is exceeded; at the first state where some are, only those are evaluated there: a geometry pair by
/// CollisionScene::pairContact(), a link pair by CollisionScene::linkPairContacts() (its pairs closer than D
/// replace its tracked ones), each restarting its budget. So a link far out on a long lever (the door frame at
/// the tip of a door's VKC) costs queries of its own pairs, not of the whole scene. Far from everything a handful
/// of queries covers a whole trajectory; near contact the close pairs are re-evaluated at every grid state, and
/// nothing else.
///
/// Why the result is the dense one (collision_free, step, fraction, q, contact; only the counts differ):
/// (1) every evaluated state is a grid state, computed by the same expression, and a pair's distance there is
/// computed by the same narrow phase as in isColliding() (a penetrating pair has overlapping bounding boxes and is
/// always reported by contacts(D)); the reported contact is the deepest of contacts(-tolerance) there, as before;
/// (2) at a grid state, a pair that is not evaluated is free: its true distance is at least its true distance
/// where it was last evaluated minus the bound accumulated since, i.e. \f$\ge (d_p - \delta) - (d_p - \epsilon) =
/// \epsilon - \delta > 0\f$ where \f$\delta \ll \epsilon\f$ is the narrow phase's error on a separated pair (GJK
/// tolerance 1e-9 m; closed forms are exact; a pair settled by its separating-axis bound, which is at least
/// detail::kAdvancementExactBelow > 0, has \f$d_p\f$ = that bound <= its true distance, \f$\delta = 0\f$, and is
/// separated at the state where it was bounded); a pair the last query of its link pair did not report was at
/// least \f$D - \delta\f$ away (its bounding boxes are at least D apart, or its computed distance is) and moved at
/// most \f$D - \epsilon\f$; a pair at a positive distance is reported separated (GJK finds a positive distance), hence
/// not colliding for any tolerance >= 0. Allowed pairs are skipped by both. So a grid state is found colliding iff
/// the dense check finds it colliding, the first one is the same, and if the dense check finds none, neither does
/// this (tests/collision/test_advancement.cpp keeps the dense check as the oracle).
/// @param model the model.
/// @param data workspace (left at the last checked state).
/// @param scene the scene (left at the last checked state).
/// @param trajectory T x nq, one waypoint per row (T >= 1).
/// @param max_step largest motion per grid step (m), default 1 cm.
/// @param tolerance penetration depth tolerated (m, >= 0).
/// @param deadline once the steady clock passes it the check stops, not collision free, with `timed_out` set
///   (read at every evaluated state; the default, the latest time point, means none).
/// @param threads with more than 1 (and at least 2 segments), the segments are cut into that many consecutive runs
///   of (almost) equal length, each walked as above by its own thread over its own copy of the scene (the calling
///   thread walks the first over `scene` and `data`; a run's end waypoint is the next run's start), and the first
///   run in order that is not collision free gives the result, its step counted from the trajectory's start: the
///   same collision_free, step, fraction, q and contact as one thread (each run's result is the dense check's of
///   its rows), only the counts (summed over the runs) differ. The copies cost about one scene construction each.
/// @return where the first collision is, if any, and the numbers of states, scene queries and pair re-evaluations.
/// @throws vkc::InvalidArgument for a wrong number of columns, an empty or non-finite trajectory, or threads < 1.
template <typename Derived>
TrajectoryCheck validateTrajectory(
    const Model& model, Data& data, CollisionScene& scene, const Eigen::MatrixBase<Derived>& trajectory,
    double max_step = 0.01, double tolerance = 0.0,
    std::chrono::steady_clock::time_point deadline = std::chrono::steady_clock::time_point::max(), int threads = 1) {
  check(trajectory.cols() == model.nq(), "validateTrajectory: trajectory has ", trajectory.cols(),
        " columns, expected nq = ", model.nq());
  check(trajectory.rows() >= 1, "validateTrajectory: trajectory has no waypoints");
  check(tolerance >= 0.0, "validateTrajectory: tolerance must be >= 0, got ", tolerance);
  check(threads >= 1, "validateTrajectory: threads must be >= 1, got ", threads);
  for (int k = 0; k < static_cast<int>(trajectory.rows()); ++k)
    model.checkConfiguration(trajectory.row(k).transpose(), detail::cat("trajectory row ", k));
  const int segments = static_cast<int>(trajectory.rows()) - 1;
  if (threads == 1 || segments < 2) {
    detail::AdvancementWalk<Derived> walk(model, data, scene, trajectory, max_step, tolerance);
    return walk.run(deadline);
  }
  return detail::validateTrajectoryRuns(model, data, scene, Eigen::MatrixXd(trajectory), max_step, tolerance,
                                        deadline, std::min(threads, segments));
}

}  // namespace vkc
