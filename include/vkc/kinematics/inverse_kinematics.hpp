/// @file
/// @brief Numerical inverse kinematics of one link pose: damped least squares (Levenberg-Marquardt) with joint
/// limits, a joint mask, per-component weights, per-joint damping weights and seeded random restarts.
#pragma once

#include <Eigen/Cholesky>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "vkc/core/se3.hpp"
#include "vkc/kinematics/forward_kinematics.hpp"
#include "vkc/kinematics/jacobian.hpp"

namespace vkc {

/// @brief How an IK solve ended.
enum class IkStatus {
  Converged,      ///< the weighted pose error is below IkOptions::tolerance
  MaxIterations,  ///< every attempt used up its iterations; the best attempt was still improving
  NotReached,     ///< every attempt stalled in a local minimum above the tolerance (target likely unreachable)
  InvalidInput,   ///< the inputs are unusable (wrong sizes, non-finite values, nothing can move); see the reason
  TimeLimit       ///< IkOptions::deadline passed before an attempt converged (q: the best configuration so far)
};

/// @brief Name of an IK status, for messages.
/// @param status the status.
/// @return "Converged", "MaxIterations", "NotReached", "InvalidInput" or "TimeLimit".
inline const char* toString(IkStatus status) {
  switch (status) {
    case IkStatus::Converged: return "Converged";
    case IkStatus::MaxIterations: return "MaxIterations";
    case IkStatus::NotReached: return "NotReached";
    case IkStatus::InvalidInput: return "InvalidInput";
    case IkStatus::TimeLimit: return "TimeLimit";
  }
  return "unknown";
}

/// @brief Options of solveIk().
struct IkOptions {
  /// Weights of the pose error components \f$[x, y, z, r_x, r_y, r_z]\f$ (target frame, see poseError());
  /// all >= 0, not all zero. Position-only IK: `(1, 1, 1, 0, 0, 0)`.
  Vector6<double> weights = Vector6<double>::Ones();
  /// Tool frame on the link: the pose that must reach the target is `linkPose * tool`.
  Eigen::Isometry3d tool = Eigen::Isometry3d::Identity();
  /// Which entries of q may move (size nq); empty means all. Entries that may not move keep the seed's value
  /// (e.g. "arm only" IK on a whole-body chain).
  std::vector<bool> mask;
  /// Success when the weighted error norm \f$\|W e\|\f$ is at most this (m and rad).
  double tolerance = 1e-6;
  /// Iterations (FK + Jacobian evaluations) per attempt.
  int max_iterations = 100;
  /// Random restarts after the first attempt (which starts at the seed).
  int max_restarts = 20;
  /// Seed of the std::mt19937 that draws restart configurations (same seed, same result).
  unsigned int seed = 42;
  /// Initial Levenberg-Marquardt damping \f$\lambda\f$ (adapted during the solve).
  double initial_damping = 1e-3;
  /// Largest change of a single joint per iteration (rad or m); larger steps are scaled down.
  double max_step = 0.5;
  /// Restarts draw joints with finite limits uniformly within them, and unbounded joints uniformly in
  /// [seed - random_range, seed + random_range].
  double random_range = M_PI;
  /// Wall-clock deadline (steady clock): once it has passed, the solve stops after the current iteration with
  /// IkStatus::TimeLimit. The default (the latest time point) means none, and the clock is then never read.
  std::chrono::steady_clock::time_point deadline = std::chrono::steady_clock::time_point::max();
  /// Per-joint weights of the damping (size nq, each finite and > 0; empty means all 1): the Levenberg-Marquardt
  /// damping of joint i is \f$\lambda\,w_i\,(1 + (J^\top J)_{ii})\f$. On a redundant chain every step then lies
  /// in the span of \f$D^{-1} J^\top\f$ (D the damping's diagonal), so a joint of weight w moves about 1/w as far
  /// along the null space (for a linear error exactly the solution of least \f$\sum_i D_{ii}\,\Delta q_i^2\f$):
  /// e.g. keep a mobile base where it is and let the arm take up the error.
  std::vector<double> joint_weights;
};

/// @brief Outcome of solveIk().
struct IkResult {
  IkStatus status = IkStatus::InvalidInput;  ///< how the solve ended
  std::string reason;                         ///< a human-readable explanation (empty when Converged)
  Eigen::VectorXd q;                          ///< the best configuration found (within limits; the seed if invalid)
  double residual = std::numeric_limits<double>::infinity();  ///< weighted error norm \f$\|W e\|\f$ at q
  int iterations = 0;                         ///< iterations used over all attempts
  int restarts = 0;                           ///< random restarts used (0: the seed's attempt sufficed)
};

namespace detail {

struct IkProblem {
  const Model& model;
  Data& data;
  int link;
  const Eigen::Isometry3d& target;
  const IkOptions& options;
  std::vector<int> free;  // q indices that may move
  Eigen::Matrix<double, 6, Eigen::Dynamic> J_link;
  Eigen::Matrix<double, 6, Eigen::Dynamic> J_err;  // weighted d e / d q over the free joints
  Vector6<double> e_w;

  /// FK at q, weighted error; if `jacobian`, also its Jacobian over the free joints. Returns the error norm.
  double evaluate(const Eigen::VectorXd& q, bool jacobian) {
    const double r = evaluateError(q);
    if (jacobian) evaluateJacobian();
    return r;
  }
  /// FK at q into `data` (the joints from the root to the link: all that the error and the Jacobian read) and the
  /// weighted error e_w (J_err unchanged). Returns the error norm.
  double evaluateError(const Eigen::VectorXd& q) {
    forwardKinematicsPath(model, data, q, path);
    T_tool = data.link_poses[link] * options.tool;
    e_w = options.weights.cwiseProduct(poseError(target, T_tool));
    return e_w.norm();
  }
  /// J_err at the configuration of the last evaluateError() (its kinematics are still in `data`).
  void evaluateJacobian() {
    linkJacobian(model, data, link, options.tool.translation(), J_link);
    const Eigen::Matrix<double, 6, 6> W_E = options.weights.asDiagonal() * poseErrorJacobian(target, T_tool);
    for (int k = 0; k < static_cast<int>(free.size()); ++k) J_err.col(k) = W_E * J_link.col(free[k]);
  }
  Eigen::Isometry3d T_tool = Eigen::Isometry3d::Identity();  // tool pose of the last evaluateError()
  std::vector<int> path;  // jointPath() of the link
};

enum class IkAttemptEnd { Converged, Stalled, OutOfIterations, TimedOut };

inline bool ikPastDeadline(const IkOptions& o) {
  return o.deadline != std::chrono::steady_clock::time_point::max() && std::chrono::steady_clock::now() >= o.deadline;
}

/// One Levenberg-Marquardt descent with an active set for the joint limits.
inline IkAttemptEnd ikAttempt(IkProblem& P, Eigen::VectorXd& q, double& residual, int& iterations) {
  const IkOptions& o = P.options;
  const Eigen::VectorXd& lo = P.model.lowerLimits();
  const Eigen::VectorXd& hi = P.model.upperLimits();
  const int n = static_cast<int>(P.free.size());
  double lambda = o.initial_damping;
  residual = P.evaluate(q, true);
  ++iterations;
  Eigen::VectorXd q_try(q.size());
  Eigen::MatrixXd H(n, n), A(n, n);
  Eigen::VectorXd g(n), dq(n), b(n);
  Eigen::LDLT<Eigen::MatrixXd> ldlt(n);
  std::vector<char> blocked(n);
  Vector6<double> e_saved;
  int used = 1, slow = 0;
  while (true) {
    if (residual <= o.tolerance) return IkAttemptEnd::Converged;
    if (used >= o.max_iterations) return IkAttemptEnd::OutOfIterations;
    if (ikPastDeadline(o)) return IkAttemptEnd::TimedOut;
    g.noalias() = P.J_err.transpose() * P.e_w;  // gradient of 0.5 |W e|^2
    H.noalias() = P.J_err.transpose() * P.J_err;
    for (int k = 0; k < n; ++k) {
      const int i = P.free[k];
      const double span = 1e-12 * std::max(1.0, std::abs(q[i]));
      blocked[k] = (q[i] <= lo[i] + span && g[k] > 0.0) || (q[i] >= hi[i] - span && g[k] < 0.0);
    }
    bool improved = false;
    while (!improved) {
      A = H;
      b = -g;
      for (int k = 0; k < n; ++k) {
        if (blocked[k]) {
          A.row(k).setZero();
          A.col(k).setZero();
          A(k, k) = 1.0;
          b[k] = 0.0;
        } else {
          A(k, k) += lambda * (1.0 + H(k, k)) * (o.joint_weights.empty() ? 1.0 : o.joint_weights[P.free[k]]);
        }
      }
      dq = ldlt.compute(A).solve(b);
      const double biggest = dq.cwiseAbs().maxCoeff();
      if (!(biggest < std::numeric_limits<double>::infinity())) return IkAttemptEnd::Stalled;
      if (biggest > o.max_step) dq *= o.max_step / biggest;
      q_try = q;
      for (int k = 0; k < n; ++k) {
        const int i = P.free[k];
        q_try[i] = std::min(hi[i], std::max(lo[i], q[i] + dq[k]));
      }
      if (biggest < 1e-15) return IkAttemptEnd::Stalled;
      // the Jacobian only at an accepted step (a rejected one restores e_w and keeps J_err as it is)
      e_saved = P.e_w;
      const Eigen::Isometry3d T_saved = P.T_tool;
      const double r_try = P.evaluateError(q_try);
      ++iterations;
      ++used;
      if (r_try < residual) {
        P.evaluateJacobian();
        improved = true;
        slow = (residual - r_try < 1e-9 * residual) ? slow + 1 : 0;
        q = q_try;
        residual = r_try;
        lambda = std::max(lambda / 3.0, 1e-12);
        if (residual > o.tolerance && slow >= 3) return IkAttemptEnd::Stalled;
      } else {
        P.e_w = e_saved;
        P.T_tool = T_saved;
        lambda *= 4.0;
        if (lambda > 1e10) return IkAttemptEnd::Stalled;
        if (ikPastDeadline(o)) return IkAttemptEnd::TimedOut;
      }
      if (used >= o.max_iterations)
        return residual <= o.tolerance ? IkAttemptEnd::Converged : IkAttemptEnd::OutOfIterations;
    }
  }
}

/// The first problem with solveIk()'s input, or "" (see solveIk() for the rules).
inline std::string ikInputError(const Model& model, const Data& data, int link_index, const Eigen::Isometry3d& target,
                                const Eigen::Ref<const Eigen::VectorXd>& q_seed, const IkOptions& options) {
  const int nq = model.nq();
  if (link_index < 0 || link_index >= model.nlinks())
    return detail::cat("link index ", link_index, " out of range [0, ", model.nlinks(), ")");
  if (q_seed.size() != nq) return detail::cat("seed has size ", q_seed.size(), ", expected nq = ", nq);
  if (!q_seed.allFinite()) return "seed has non-finite entries";
  if (!target.matrix().allFinite()) return "target pose is not finite";
  if (static_cast<int>(data.link_poses.size()) != model.nlinks() || data.q.size() != nq)
    return detail::cat("data was made for another model (", data.link_poses.size(), " links, model '", model.name(),
                       "' has ", model.nlinks(), ")");
  if (!options.tool.matrix().allFinite()) return "tool frame is not finite";
  if (!options.weights.allFinite() || (options.weights.array() < 0.0).any() || options.weights.maxCoeff() <= 0.0)
    return detail::cat("weights must be finite, >= 0 and not all zero, got [", options.weights.transpose(), "]");
  if (!(options.tolerance > 0.0)) return detail::cat("tolerance must be > 0, got ", options.tolerance);
  if (options.max_iterations < 1 || options.max_restarts < 0)
    return detail::cat("max_iterations must be >= 1 and max_restarts >= 0, got ", options.max_iterations, " and ",
                       options.max_restarts);
  if (!options.mask.empty() && static_cast<int>(options.mask.size()) != nq)
    return detail::cat("mask has size ", options.mask.size(), ", expected nq = ", nq, " (or empty)");
  if (!options.joint_weights.empty() && static_cast<int>(options.joint_weights.size()) != nq)
    return detail::cat("joint_weights has size ", options.joint_weights.size(), ", expected nq = ", nq, " (or empty)");
  for (std::size_t i = 0; i < options.joint_weights.size(); ++i)
    if (!(options.joint_weights[i] > 0.0 && std::isfinite(options.joint_weights[i])))
      return detail::cat("joint_weights[", i, "] (joint '", model.joint(model.qJoint(static_cast<int>(i))).name,
                         "') must be finite and > 0, got ", options.joint_weights[i]);
  if (!(options.max_step > 0.0) || !(options.random_range > 0.0) || !(options.initial_damping > 0.0))
    return "max_step, random_range and initial_damping must be > 0";
  return {};
}

/// Configuration indices of the joints between the root and the link that the mask frees, ascending.
inline std::vector<int> ikFreeJoints(const Model& model, int link_index, const std::vector<bool>& mask) {
  std::vector<int> free;
  for (int k = link_index; k > 0; k = model.parentLink(k)) {
    const int qi = model.jointQIndex(k - 1);
    if (qi >= 0 && (mask.empty() || mask[qi])) free.push_back(qi);
  }
  std::sort(free.begin(), free.end());
  return free;
}

/// A restart's start: the free joints drawn uniformly within their limits (unbounded joints within
/// seed +- random_range), the others at the seed.
inline Eigen::VectorXd ikRandomStart(const IkProblem& P, const Eigen::VectorXd& seed, std::mt19937& rng,
                                     std::uniform_real_distribution<double>& unit) {
  const Eigen::VectorXd& lo = P.model.lowerLimits();
  const Eigen::VectorXd& hi = P.model.upperLimits();
  Eigen::VectorXd q = seed;
  for (int i : P.free) {
    const double a = std::isfinite(lo[i]) ? lo[i] : seed[i] - P.options.random_range;
    const double b = std::isfinite(hi[i]) ? hi[i] : seed[i] + P.options.random_range;
    q[i] = a + (b - a) * unit(rng);
  }
  return q;
}

/// The status and reason of solveIk() from how the best attempt ended.
inline void ikReportOutcome(IkResult& result, IkAttemptEnd best_end, const IkOptions& options) {
  const double best_residual = result.residual;
  if (best_end == IkAttemptEnd::Converged) {
    result.status = IkStatus::Converged;
  } else if (best_end == IkAttemptEnd::TimedOut) {
    result.status = IkStatus::TimeLimit;
    result.reason = detail::cat("solveIk: the deadline passed after ", result.iterations, " iterations (",
                                result.restarts + 1, " attempts); best weighted error ", best_residual);
  } else if (best_end == IkAttemptEnd::OutOfIterations) {
    result.status = IkStatus::MaxIterations;
    result.reason = detail::cat("solveIk: no attempt reached the tolerance ", options.tolerance, " within ",
                                options.max_iterations, " iterations (", options.max_restarts + 1,
                                " attempts); best weighted error ", best_residual);
  } else {
    result.status = IkStatus::NotReached;
    result.reason = detail::cat("solveIk: every attempt (", options.max_restarts + 1,
                                ") stalled above the tolerance ", options.tolerance, "; best weighted error ",
                                best_residual, " (target likely out of reach or blocked by joint limits)");
  }
}

}  // namespace detail

/// @brief Solve for a configuration that puts a link's tool frame at a target pose.
///
/// Minimizes \f$\tfrac12\|W e(q)\|^2\f$ with \f$e\f$ the pose error of poseError() (translation in the target
/// frame and rotation vector) by Levenberg-Marquardt: \f$(J^\top J + \lambda(I + \mathrm{diag}\,J^\top J))\,
/// \delta q = -J^\top W e\f$, \f$J = W\,\partial e/\partial\xi\;J_{link}\f$ (poseErrorJacobian() times the
/// geometric Jacobian), restricted to the joints the mask frees, the damping scaled per joint by
/// IkOptions::joint_weights (if given). Joint limits are kept by projecting every
/// step into them and freezing joints that sit on a limit while the gradient pushes outward (an active set).
/// The damping adapts (divided by 3 after a successful step, multiplied by 4 after a failed one). An attempt
/// ends when the error is below the tolerance, when it stalls (no descent possible: a local minimum) or after
/// `max_iterations`; then up to `max_restarts` attempts start from random configurations drawn with
/// `std::mt19937(options.seed)`. The best configuration over all attempts is returned. Once `options.deadline`
/// has passed the solve stops (IkStatus::TimeLimit, checked every iteration).
///
/// Never throws on bad input: wrong sizes, non-finite values, a bad link index, invalid weights or a mask that
/// frees no joint moving the link give IkStatus::InvalidInput with a reason naming the problem.
/// On return `data` holds the forward kinematics of `result.q` (unless the input was invalid).
/// Each iteration costs one forward kinematics of the joints between the root and the link (forwardKinematicsPath())
/// and one Jacobian; nothing is cached between calls.
/// @note Used to find goal configurations for the Cartesian goals of Eq. (3) of the paper.
/// @param model the kinematic model.
/// @param data its workspace (overwritten).
/// @param link_index the link that carries the tool frame.
/// @param target the target pose of the tool frame in the world.
/// @param q_seed the start configuration (clamped into the limits); entries the mask keeps fixed stay at it.
/// @param options weights, tool frame, mask, tolerance, iteration and restart limits, random seed.
/// @return the status, reason, best q, its residual, the iterations and restarts used.
inline IkResult solveIk(const Model& model, Data& data, int link_index, const Eigen::Isometry3d& target,
                        const Eigen::Ref<const Eigen::VectorXd>& q_seed, const IkOptions& options = {}) {
  IkResult result;
  result.q = q_seed;
  auto invalid = [&](std::string why) {
    result.status = IkStatus::InvalidInput;
    result.reason = "solveIk: " + std::move(why);
    return result;
  };
  if (std::string why = detail::ikInputError(model, data, link_index, target, q_seed, options); !why.empty())
    return invalid(std::move(why));
  const int nq = model.nq();
  detail::IkProblem P{model, data, link_index, target, options, {}, {}, {}, {}, Eigen::Isometry3d::Identity(), {}};
  P.free = detail::ikFreeJoints(model, link_index, options.mask);
  P.path = jointPath(model, link_index);
  if (P.free.empty())
    return invalid(detail::cat("no free joint moves link '", model.link(link_index).name,
                               "' (check the mask and the link)"));
  P.J_link.resize(6, nq);
  P.J_err.resize(6, static_cast<int>(P.free.size()));

  const Eigen::VectorXd& lo = model.lowerLimits();
  const Eigen::VectorXd& hi = model.upperLimits();
  Eigen::VectorXd seed = q_seed;
  for (int i = 0; i < nq; ++i) seed[i] = std::min(hi[i], std::max(lo[i], seed[i]));
  std::mt19937 rng(options.seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  double best_residual = std::numeric_limits<double>::infinity();
  Eigen::VectorXd best_q = seed;
  detail::IkAttemptEnd best_end = detail::IkAttemptEnd::Stalled;
  for (int attempt = 0; attempt <= options.max_restarts; ++attempt) {  // the seed, then random restarts
    Eigen::VectorXd q = attempt > 0 ? detail::ikRandomStart(P, seed, rng, unit) : seed;
    double residual = 0.0;
    const detail::IkAttemptEnd end = detail::ikAttempt(P, q, residual, result.iterations);
    if (residual < best_residual) {
      best_residual = residual;
      best_q = q;
      best_end = end;
    }
    result.restarts = attempt;
    if (end == detail::IkAttemptEnd::Converged) break;
    if (end == detail::IkAttemptEnd::TimedOut || detail::ikPastDeadline(options)) {
      best_end = detail::IkAttemptEnd::TimedOut;
      break;
    }
  }
  result.q = best_q;
  result.residual = best_residual;
  forwardKinematics(model, data, best_q);
  detail::ikReportOutcome(result, best_end, options);
  return result;
}

}  // namespace vkc
