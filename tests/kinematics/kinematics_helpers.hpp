// Helpers shared by the kinematics tests: random configurations within the limits, largest absolute entry.
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <random>

#include "vkc/model/model.hpp"

namespace vkc_test {

/// A configuration drawn uniformly within the joint limits (unlimited joints in [-pi, pi]); one draw per joint.
inline Eigen::VectorXd randomQ(const vkc::Model& m, std::mt19937& rng) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Eigen::VectorXd q(m.nq());
  for (int i = 0; i < m.nq(); ++i) {
    const double lo = std::isfinite(m.lowerLimits()[i]) ? m.lowerLimits()[i] : -M_PI;
    const double hi = std::isfinite(m.upperLimits()[i]) ? m.upperLimits()[i] : M_PI;
    q[i] = lo + (hi - lo) * u(rng);
  }
  return q;
}

/// Largest absolute entry; 0 for an empty matrix (Eigen's maxCoeff() is undefined on empty matrices).
template <typename D>
double maxAbs(const Eigen::MatrixBase<D>& m) {
  return m.size() == 0 ? 0.0 : m.cwiseAbs().maxCoeff();
}

}  // namespace vkc_test
