/// @file
/// @brief Internals of the QP solver: the state its methods share (settings, unscaled and scaled data, scaling,
/// iterate, counters) and the residuals of ADMM's iterate.
///
/// Uses the public types of vkc/optim/qp_types.hpp (QpSettings, QpResult, ...). Included by the solver's other
/// internals; include vkc/optim/qp.hpp, not this header.
#pragma once

#include "vkc/optim/detail/qp_impl.hpp"
#include "vkc/optim/qp_types.hpp"

#include <Eigen/Core>
#include <Eigen/SparseCore>

#include <chrono>
#include <cmath>
#include <limits>
#include <vector>

// GCC 12 reports false -Wmaybe-uninitialized warnings inside Eigen's AVX-512 packet reductions (-march=native).
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif

namespace vkc::detail {

/// The shared state of QpSolver's methods (the base of QpAdmm, which QpIpm and QpSolver extend).
class QpCore {
 protected:
  using SpMat = QpSpMat;

  struct Residuals {
    double prim = std::numeric_limits<double>::infinity();
    double dual = std::numeric_limits<double>::infinity();
    double eps_prim = 0.0, eps_dual = 0.0;
    double prim_norm = 0.0, dual_norm = 0.0;  // normalizers (unscaled)
  };

  static double secondsSince(std::chrono::steady_clock::time_point t0) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }

  double gapAbs() const { return settings_.eps_gap_abs < 0 ? settings_.eps_abs : settings_.eps_gap_abs; }

  double gapRel() const { return settings_.eps_gap_rel < 0 ? settings_.eps_rel : settings_.eps_gap_rel; }

  void setIterate(const Eigen::VectorXd& xu, const Eigen::VectorXd& yu) {
    x_ = D_.cwiseInverse().cwiseProduct(xu);
    y_ = c_ * E_.cwiseInverse().cwiseProduct(yu);
    z_ = (A_ * x_).cwiseMax(l_).cwiseMin(u_);
    have_iterate_ = true;
  }

  Residuals residuals(const Eigen::VectorXd& x, const Eigen::VectorXd& z, const Eigen::VectorXd& y) const {
    Residuals r;
    const Eigen::VectorXd Einv = E_.cwiseInverse(), Dinv = D_.cwiseInverse();
    if (m_ > 0) {
      const Eigen::VectorXd Ax = A_ * x;
      r.prim = Einv.cwiseProduct(Ax - z).lpNorm<Eigen::Infinity>();
      r.prim_norm = std::max(Einv.cwiseProduct(Ax).lpNorm<Eigen::Infinity>(), Einv.cwiseProduct(z).lpNorm<Eigen::Infinity>());
    } else {
      r.prim = 0.0;
    }
    const Eigen::VectorXd Px = Pu_.selfadjointView<Eigen::Upper>() * x;
    Eigen::VectorXd Aty = Eigen::VectorXd::Zero(n_);
    if (m_ > 0) Aty = A_.transpose() * y;
    const double cinv = 1.0 / c_;
    r.dual = cinv * Dinv.cwiseProduct(Px + q_ + Aty).lpNorm<Eigen::Infinity>();
    r.dual_norm = cinv * std::max({Dinv.cwiseProduct(Px).lpNorm<Eigen::Infinity>(),
                                   Dinv.cwiseProduct(Aty).lpNorm<Eigen::Infinity>(),
                                   Dinv.cwiseProduct(q_).lpNorm<Eigen::Infinity>()});
    r.eps_prim = settings_.eps_abs + settings_.eps_rel * r.prim_norm;
    r.eps_dual = settings_.eps_abs + settings_.eps_rel * r.dual_norm;
    return r;
  }

  QpSettings settings_;
  Eigen::Index n_ = 0, m_ = 0;
  SpMat P_in_, A_in_;                          // unscaled data (P upper triangle)
  Eigen::VectorXd q_in_, l_in_, u_in_;
  SpMat Pu_, A_;                               // scaled data
  Eigen::VectorXd q_, l_, u_;
  Eigen::VectorXd D_, E_;                      // Ruiz scaling: P_s = c D P D, A_s = E A D
  double c_ = 1.0;
  std::vector<QpRowType> type_;
  double rho_ = 0.1;                           // ADMM's penalty (reported by every method)
  Eigen::VectorXd x_, z_, y_;                  // the solver's iterate (scaled), kept for warm starts
  bool have_iterate_ = false, warm_pending_ = false;
  int symbolic_count_ = 0, numeric_count_ = 0, factorizations_in_solve_ = 0;
};

}  // namespace vkc::detail

#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic pop
#endif
