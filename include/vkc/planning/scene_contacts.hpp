/// @file
/// @brief Contacts of a whole trajectory from a CollisionScene: discrete at the waypoints and swept along every
/// segment by dense interpolation, each attributed to its segment by interpolation fraction.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <memory>
#include <tuple>
#include <vector>

#include "vkc/collision/collision_scene.hpp"
#include "vkc/kinematics/forward_kinematics.hpp"
#include "vkc/planning/detail/timing.hpp"
#include "vkc/planning/trajectory_terms.hpp"

namespace vkc {

/// @brief Wall time spent in the planner's kinematics and collision queries (seconds), accumulated.
struct PlanningClock {
  double kinematics = 0.0;  ///< forward kinematics and Jacobians
  double collision = 0.0;   ///< collision-scene updates and distance queries
};

/// @brief A ContactSource over a CollisionScene (for CollisionTerm).
///
/// For every segment \f$[q_t, q_{t+1}]\f$ the states at fractions \f$k/K\f$, \f$k = 0..K-1\f$, are checked, with
/// K chosen so that no joint moves more than `resolution` between checks (at most `max_substeps`); the last
/// waypoint is checked too. Per segment and geometry pair only the closest sample is kept, so a pair contributes
/// one hinge per segment, linearized at its interpolation fraction (a continuous check in the sense of
/// TrajOpt: a contact between waypoints pulls on both neighbours).
class SceneContactSource {
 public:
  /// @brief Build over a scene (copied).
  /// @param scene the collision scene of the chain model.
  /// @param resolution largest joint change between checked states (rad or m, > 0).
  /// @param max_substeps largest number of checks per segment (>= 1).
  /// @param clock optional timing accumulator (may be null).
  SceneContactSource(const CollisionScene& scene, double resolution = 0.05, int max_substeps = 6,
                     std::shared_ptr<PlanningClock> clock = nullptr)
      : scene_(std::make_shared<CollisionScene>(scene)), resolution_(resolution), max_substeps_(max_substeps),
        clock_(std::move(clock)) {
    check(resolution > 0.0 && max_substeps >= 1, "SceneContactSource: expected resolution > 0 and max_substeps >= 1");
  }

  /// @brief The contacts of a trajectory closer than `threshold`.
  /// @param model the chain model the scene was built for.
  /// @param trajectory T x n trajectory.
  /// @param threshold distance of interest (m).
  /// @return the contacts, one per (segment, pair).
  std::vector<TrajectoryContact> operator()(const Model& model, const Eigen::MatrixXd& trajectory,
                                            double threshold) const {
    if (!data_ || static_cast<int>(data_->link_poses.size()) != model.nlinks()) data_ = std::make_shared<Data>(model);
    std::vector<TrajectoryContact> out;
    const int T = static_cast<int>(trajectory.rows());
    using Key = std::tuple<int, int, int, int, int>;
    for (int t = 0; t < T; ++t) {
      std::map<Key, TrajectoryContact> best;
      int K = 1;
      if (t + 1 < T) {
        const double span = (trajectory.row(t + 1) - trajectory.row(t)).cwiseAbs().maxCoeff();
        K = std::clamp(static_cast<int>(std::ceil(span / resolution_)), 1, max_substeps_);
      }
      for (int k = 0; k < K; ++k) {
        const double a = static_cast<double>(k) / K;
        Eigen::VectorXd q = trajectory.row(t).transpose();
        if (a > 0.0) q = (1.0 - a) * q + a * trajectory.row(t + 1).transpose();
        auto t0 = std::chrono::steady_clock::now();
        forwardKinematics(model, *data_, q);
        if (clock_) clock_->kinematics += detail::secondsSince(t0);
        t0 = std::chrono::steady_clock::now();
        scene_->update(model, *data_);
        scene_->contacts(threshold, buffer_);
        if (clock_) clock_->collision += detail::secondsSince(t0);
        for (const Contact& c : buffer_) {
          const Key key{c.link_a, c.link_b, c.obstacle, c.geom_a, c.geom_b};
          auto it = best.find(key);
          if (it != best.end() && it->second.distance <= c.distance) continue;
          TrajectoryContact tc;
          tc.step = t;
          tc.fraction = a;
          tc.link_a = c.link_a;
          tc.link_b = c.link_b;
          tc.point_a = c.point_a;
          tc.point_b = c.point_b;
          tc.normal = c.normal;
          tc.distance = c.distance;
          best[key] = tc;
        }
      }
      for (auto& kv : best) out.push_back(kv.second);
    }
    return out;
  }

 private:
  std::shared_ptr<CollisionScene> scene_;
  double resolution_;
  int max_substeps_;
  std::shared_ptr<PlanningClock> clock_;
  mutable std::shared_ptr<Data> data_;
  mutable std::vector<Contact> buffer_;
};

}  // namespace vkc
