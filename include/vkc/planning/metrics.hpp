/// @file
/// @brief The paper's evaluation metrics (Sec. IV-C): success, base effort, arm effort, planning time.
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <vector>

#include "vkc/core/exceptions.hpp"
#include "vkc/graph/chain.hpp"
#include "vkc/planning/base_model.hpp"

namespace vkc {

/// @brief The metrics of one planned motion.
struct PlanMetrics {
  bool success = false;     ///< validated success
  double base_effort = 0.0; ///< total base travel \f$\sum_t \|\Delta(x, y)_t\|\f$ (m)
  double arm_effort = 0.0;  ///< \f$\sum_{j \in arm} \sum_t |\Delta q_{t,j}|\f$ (rad)
  double planning_time = 0.0;  ///< seconds
  /// Largest lateral slip of a base step \f$\max_t |s_t|\f$ (base_model.hpp; m): the sideways motion a
  /// differential-drive base cannot make (0 if there are fewer than three Base columns).
  double max_lateral_slip = 0.0;
  /// Total lateral slip \f$\sum_t |s_t|\f$ (m): how far the base moves sideways over the motion.
  double lateral_slip = 0.0;
};

/// @brief Base effort: the base's travel distance \f$\sum_t \|(x, y)_{t+1} - (x, y)_t\|\f$.
/// @param trajectory T x n trajectory.
/// @param x_column column of base x.
/// @param y_column column of base y.
/// @return the distance (m).
inline double baseEffort(const Eigen::MatrixXd& trajectory, int x_column, int y_column) {
  check(x_column >= 0 && x_column < trajectory.cols() && y_column >= 0 && y_column < trajectory.cols(),
        "baseEffort: base columns ", x_column, ", ", y_column, " out of range [0, ", trajectory.cols(), ")");
  double e = 0.0;
  for (int t = 0; t + 1 < trajectory.rows(); ++t)
    e += std::hypot(trajectory(t + 1, x_column) - trajectory(t, x_column),
                    trajectory(t + 1, y_column) - trajectory(t, y_column));
  return e;
}

/// @brief Arm effort: the accumulated joint displacement \f$\sum_{j} \sum_t |q_{t+1,j} - q_{t,j}|\f$ over the
/// columns whose role is JointRole::Arm.
/// @param trajectory T x n trajectory.
/// @param roles the role of each column (size n).
/// @return the effort (rad).
inline double armEffort(const Eigen::MatrixXd& trajectory, const std::vector<JointRole>& roles) {
  check(static_cast<int>(roles.size()) == trajectory.cols(), "armEffort: ", roles.size(), " roles for ",
        trajectory.cols(), " columns");
  double e = 0.0;
  for (int j = 0; j < trajectory.cols(); ++j)
    if (roles[j] == JointRole::Arm)
      for (int t = 0; t + 1 < trajectory.rows(); ++t) e += std::abs(trajectory(t + 1, j) - trajectory(t, j));
  return e;
}

/// @brief All metrics of a motion whose columns have roles (base x, y and yaw are the first three Base columns).
/// @param trajectory T x n trajectory.
/// @param roles the role of each column.
/// @param success validated success.
/// @param planning_time seconds.
/// @return the metrics (base effort 0 if there are fewer than two Base columns, lateral slip 0 if fewer than three;
///   every effort 0 for an empty trajectory, e.g. a failed try that produced none).
/// @throws vkc::InvalidArgument when a non-empty trajectory has another number of columns than `roles` has entries.
inline PlanMetrics computeMetrics(const Eigen::MatrixXd& trajectory, const std::vector<JointRole>& roles,
                                  bool success, double planning_time) {
  PlanMetrics m;
  m.success = success;
  m.planning_time = planning_time;
  if (trajectory.size() == 0) return m;
  check(static_cast<int>(roles.size()) == trajectory.cols(), "computeMetrics: ", roles.size(), " roles for ",
        trajectory.cols(), " columns");
  std::vector<int> base;
  for (int j = 0; j < static_cast<int>(roles.size()); ++j)
    if (roles[j] == JointRole::Base) base.push_back(j);
  if (base.size() >= 2) m.base_effort = baseEffort(trajectory, base[0], base[1]);
  if (base.size() >= 3 && trajectory.rows() >= 2) {
    const Eigen::VectorXd s = lateralSlips(trajectory, base[0], base[1], base[2]).cwiseAbs();
    m.max_lateral_slip = s.maxCoeff();
    m.lateral_slip = s.sum();
  }
  m.arm_effort = armEffort(trajectory, roles);
  return m;
}

}  // namespace vkc
