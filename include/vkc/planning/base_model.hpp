/// @file
/// @brief The kinematic model of the mobile base under the virtual base joints (x, y, yaw): holonomic (the paper's
/// omnidirectional base) or differential drive (a skid-steered Husky: no sideways motion), its options, and the
/// per-step quantities of a differential-drive step (lateral slip, forward motion, yaw change).
///
/// A differential-drive base between two waypoint poses \f$(x_t, y_t, \theta_t)\f$ and
/// \f$(x_{t+1}, y_{t+1}, \theta_{t+1})\f$ drives the arc of constant forward speed and yaw rate that joins them;
/// such an arc exists exactly when the displacement points along the mid-step heading
/// \f$\bar\theta_t = (\theta_t + \theta_{t+1}) / 2\f$ (the chord of an arc turning by \f$\Delta\theta\f$ makes the
/// angle \f$\Delta\theta / 2\f$ with its first tangent). Hence the no-side-slip constraint per step (Sec. III-C of
/// the paper: "nonholonomic constraints for non-omnidirectional mobile bases ... could be formulated into the
/// optimization problem")
/// \f[ s_t = -\sin\bar\theta_t\,\Delta x_t + \cos\bar\theta_t\,\Delta y_t = 0, \f]
/// and the step's forward motion \f$v_t = \cos\bar\theta_t\,\Delta x_t + \sin\bar\theta_t\,\Delta y_t\f$ (the chord,
/// negative when driving backward). \f$|s_t|\f$ is the distance (m) from the waypoint to the nearest position an arc
/// from the previous pose with the two waypoints' headings reaches.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "vkc/core/exceptions.hpp"

namespace vkc {

/// @brief Which base the virtual base joints (x, y, yaw) stand for.
enum class BaseModel {
  Holonomic,          ///< omnidirectional: x, y and yaw move independently (the paper's assumption)
  DifferentialDrive   ///< no sideways motion: every step is an arc along the base's heading (x axis of its link)
};

/// @brief Name of a base model.
/// @param m the model.
/// @return "holonomic" or "differential_drive".
inline const char* toString(BaseModel m) {
  switch (m) {
    case BaseModel::Holonomic: return "holonomic";
    case BaseModel::DifferentialDrive: return "differential_drive";
  }
  return "unknown";
}

/// @brief The base model of the planner (PlannerOptions::base) and of the validation (ValidationOptions::base).
///
/// Limits are per step of the trajectory, like \f$\xi_{vel}\f$ of Eq. (5) (the planner has no time scale);
/// +infinity disables a limit. They apply only to a DifferentialDrive base.
struct BaseModelOptions {
  BaseModel model = BaseModel::Holonomic;  ///< Holonomic (no extra constraint) or DifferentialDrive
  /// Largest forward motion per step \f$v_t \le\f$ this (m).
  double max_forward_step = std::numeric_limits<double>::infinity();
  /// Largest backward motion per step \f$-v_t \le\f$ this (m; 0: the base never drives backward).
  double max_backward_step = std::numeric_limits<double>::infinity();
  /// Largest yaw change per step \f$|\Delta\theta_t| \le\f$ this (rad).
  double max_yaw_step = std::numeric_limits<double>::infinity();
  /// Smallest turning radius (m): \f$r_{min}|\Delta\theta_t| \le |v_t|\f$; 0 allows turning in place (a Husky).
  double min_turning_radius = 0.0;
  /// Initial \f$\ell_1\f$ penalty \f$\mu\f$ of the no-side-slip rows and of the limits above, like the closed
  /// chain's (PlannerOptions::closed_chain_penalty).
  double penalty = 10.0;
};

/// @brief The goal search of an act on a closed chain with a DifferentialDrive base (the base holds the object):
/// plan() raises GoalIkOptions::max_attempts to at least this many seeded IK solves.
///
/// Such an act's goal placement must lie on a straight drive from the start (GoalIkOptions::face_target), and the
/// placements that also keep the closed chain along the drive are a thin family: the door of tutorial 09 opens
/// with the base turned by about 0.35 rad and the shoulder pan at its +pi limit, about 1.1 m through the doorway,
/// which 60 random seeds often miss, while the unperturbed seed lands 2.5 m through it with the arm stretched, where
/// the closed chain cannot be kept along the drive. With more seeds the planner's ranking of the placements (the
/// initial trajectory toward each, initialTrajectoryDefect()) finds the family. Raise it if the acts of a new scene
/// still fail at their first attempt; each seed costs one IK solve (a fraction of a millisecond).
inline constexpr int kDriveActGoalAttempts = 600;
/// @brief The collision-free placements on a straight drive that the goal search of such an act collects before it
/// stops (plan() raises GoalIkOptions::keep_solutions to at least this), each ranked by its initial trajectory.
inline constexpr int kDriveActGoalSolutions = 12;

namespace detail {

// The waypoints 0 .. T - 1 coarse to fine (0, T - 1, then every 8th, 4th, 2nd, the rest): the order in which the
// rankings of a differential-drive base's initial trajectories (the act's goal placements in plan(), the reach
// chosen by the act in reach_choice.hpp) sum their waypoints' terms, so that a partial sum, a lower bound of the
// whole, grows fast where a trajectory passes an obstacle and a candidate that cannot win is dropped early.
inline std::vector<int> coarseToFineWaypoints(int T) {
  std::vector<int> order;
  std::vector<char> seen(static_cast<std::size_t>(std::max(T, 0)), 0);
  auto add = [&](int t) {
    if (t < 0 || t >= T || seen[static_cast<std::size_t>(t)]) return;
    seen[static_cast<std::size_t>(t)] = 1;
    order.push_back(t);
  };
  add(0);
  add(T - 1);
  for (int stride : {8, 4, 2, 1})
    for (int t = 0; t < T; t += stride) add(t);
  return order;
}

}  // namespace detail

/// @brief Check every field of BaseModelOptions.
///
/// Rules: model one of the BaseModel values; max_forward_step, max_backward_step and max_yaw_step >= 0 and not
/// NaN (+infinity: no limit), max_forward_step and max_yaw_step > 0 (else the base cannot drive or turn);
/// min_turning_radius finite and >= 0; penalty finite and > 0.
/// @param options the options.
/// @param prefix prepended to the field name in the message (e.g. "options.base.").
/// @return empty when valid, else `<prefix><field>: expected ..., got <value>` for the first invalid field.
inline std::string validateBaseModelOptions(const BaseModelOptions& options, const std::string& prefix = "base.") {
  auto bad = [&](const char* name, double v, const char* expected) {
    return detail::cat(prefix, name, ": expected ", expected, ", got ", v);
  };
  if (options.model != BaseModel::Holonomic && options.model != BaseModel::DifferentialDrive)
    return bad("model", static_cast<int>(options.model), "BaseModel::Holonomic (0) or DifferentialDrive (1)");
  if (!(options.max_forward_step > 0.0))
    return bad("max_forward_step", options.max_forward_step, "a value > 0 in m per step (+infinity: no limit)");
  if (!(options.max_backward_step >= 0.0))
    return bad("max_backward_step", options.max_backward_step, "a value >= 0 in m per step (+infinity: no limit)");
  if (!(options.max_yaw_step > 0.0))
    return bad("max_yaw_step", options.max_yaw_step, "a value > 0 in rad per step (+infinity: no limit)");
  if (!(options.min_turning_radius >= 0.0 && std::isfinite(options.min_turning_radius)))
    return bad("min_turning_radius", options.min_turning_radius, "a finite value >= 0 in m");
  if (!(options.penalty > 0.0 && std::isfinite(options.penalty)))
    return bad("penalty", options.penalty, "a finite value > 0");
  return {};
}

/// @brief One step of a planar base between two poses: lateral slip, forward motion, yaw change.
struct BaseStep {
  double slip = 0.0;     ///< \f$s_t = -\sin\bar\theta\,\Delta x + \cos\bar\theta\,\Delta y\f$ (m, signed; left +)
  double forward = 0.0;  ///< \f$v_t = \cos\bar\theta\,\Delta x + \sin\bar\theta\,\Delta y\f$ (m; backward < 0)
  double yaw = 0.0;      ///< \f$\Delta\theta_t\f$ (rad)
};

/// @brief The step between two base poses (x, y, yaw), with the mid-step heading \f$\bar\theta\f$.
/// @param from (x, y, yaw) at waypoint t.
/// @param to (x, y, yaw) at waypoint t + 1.
/// @return slip, forward motion and yaw change of the step.
inline BaseStep baseStep(const Eigen::Vector3d& from, const Eigen::Vector3d& to) {
  const double dx = to.x() - from.x(), dy = to.y() - from.y(), mid = 0.5 * (from.z() + to.z());
  const double c = std::cos(mid), s = std::sin(mid);
  return {-s * dx + c * dy, c * dx + s * dy, to.z() - from.z()};
}

/// @brief The lateral slip \f$s_t\f$ of every step of a trajectory's base columns.
/// @param trajectory T x n trajectory.
/// @param ix column of base x.
/// @param iy column of base y.
/// @param iyaw column of base yaw.
/// @return T - 1 signed slips (m); empty for T < 2.
/// @throws vkc::InvalidArgument for a column out of range.
inline Eigen::VectorXd lateralSlips(const Eigen::MatrixXd& trajectory, int ix, int iy, int iyaw) {
  const int n = static_cast<int>(trajectory.cols());
  check(ix >= 0 && ix < n && iy >= 0 && iy < n && iyaw >= 0 && iyaw < n, "lateralSlips: base columns ", ix, ", ",
        iy, ", ", iyaw, " out of range [0, ", n, ")");
  const int T = static_cast<int>(trajectory.rows());
  Eigen::VectorXd s(std::max(0, T - 1));
  for (int t = 0; t + 1 < T; ++t)
    s[t] = baseStep({trajectory(t, ix), trajectory(t, iy), trajectory(t, iyaw)},
                    {trajectory(t + 1, ix), trajectory(t + 1, iy), trajectory(t + 1, iyaw)})
               .slip;
  return s;
}

}  // namespace vkc
