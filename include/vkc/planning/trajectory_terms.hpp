/// @file
/// @brief The terms of the trajectory-optimization problem on a VKC (paper Eqs. (1)-(7)) over the flattened
/// variable vector \f$X = [q_1; \dots; q_T]\f$.
///
/// Every term can `evaluate(X)` (its values) and `linearize(X)` (values and a sparse Jacobian as triplets over all
/// \f$T n\f$ variables). Three families:
/// - SmoothnessCost: the cost of Eq. (1) as exact linear residuals \f$r = RX\f$ with cost \f$\|r\|^2 = X^\top R^\top R X\f$;
/// - LinearTerm: rows \f$l \le AX \le u\f$ (velocity / acceleration limits of Eq. (5), joint goals of Eq. (3));
/// - NonlinearTerm: equality (\f$h(X) = 0\f$) or inequality (\f$g(X) \le 0\f$) rows: the closed chain of
///   Eq. (2), Cartesian goals of Eq. (3), and the collision hinges of Eqs. (6), (7).
/// Joint limits (Eq. (4)) and the fixed start \f$q_1\f$ are variable bounds (variableBounds()).
///
/// The chain is a vkc::Model whose q IS the chain configuration (every joint of the model is a planning
/// variable): that is what a VKC built by the graph operations gives.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <Eigen/SparseCore>
#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "vkc/core/exceptions.hpp"
#include "vkc/core/se3.hpp"
#include "vkc/kinematics/forward_kinematics.hpp"
#include "vkc/kinematics/jacobian.hpp"
#include "vkc/model/data.hpp"
#include "vkc/model/model.hpp"
#include "vkc/planning/base_model.hpp"
#include "vkc/planning/latch.hpp"

namespace vkc {

/// @brief Sparse matrix entries (row, column, value); duplicates are summed when assembled.
using Triplets = std::vector<Eigen::Triplet<double>>;

/// @brief Layout of the flattened trajectory \f$X = [q_1; \dots; q_T]\f$: T waypoints of n chain DoF.
struct TrajectoryLayout {
  int steps = 0;  ///< T, the number of waypoints (>= 2)
  int dof = 0;    ///< n, the chain's number of joints

  /// @brief Total number of variables \f$T n\f$.
  /// @return steps * dof.
  int size() const { return steps * dof; }
  /// @brief Index of joint j of waypoint t in X.
  /// @param t waypoint index in [0, steps).
  /// @param j joint index in [0, dof).
  /// @return t * dof + j.
  int index(int t, int j) const { return t * dof + j; }
  /// @brief Waypoint t of X.
  /// @param X the flattened trajectory.
  /// @param t waypoint index.
  /// @return a copy of \f$q_t\f$.
  Eigen::VectorXd waypoint(const Eigen::VectorXd& X, int t) const { return X.segment(t * dof, dof); }
  /// @brief Check that X has size T n and finite entries.
  /// @param X the flattened trajectory.
  /// @param who the caller, for the message.
  void checkVector(const Eigen::VectorXd& X, const std::string& who) const {
    check(X.size() == size(), who, ": trajectory vector has size ", X.size(), ", expected T * n = ", steps, " * ",
          dof, " = ", size());
  }
};

/// @brief Flatten a T x n trajectory (one waypoint per row) into X.
/// @param trajectory T x n matrix.
/// @return the vector \f$[q_1; \dots; q_T]\f$.
inline Eigen::VectorXd flatten(const Eigen::MatrixXd& trajectory) {
  Eigen::VectorXd X(trajectory.size());
  for (int t = 0; t < trajectory.rows(); ++t) X.segment(t * trajectory.cols(), trajectory.cols()) = trajectory.row(t);
  return X;
}

/// @brief Reshape X back into a T x n trajectory.
/// @param X the flattened trajectory.
/// @param layout its layout.
/// @return T x n matrix, row t = \f$q_{t+1}\f$.
inline Eigen::MatrixXd unflatten(const Eigen::VectorXd& X, const TrajectoryLayout& layout) {
  layout.checkVector(X, "unflatten");
  Eigen::MatrixXd traj(layout.steps, layout.dof);
  for (int t = 0; t < layout.steps; ++t) traj.row(t) = X.segment(t * layout.dof, layout.dof).transpose();
  return traj;
}

/// @brief Which kind of constraint a term is (used to report the worst violation per type).
enum class ConstraintType {
  ClosedChain,   ///< Eq. (2): the object's old root keeps its world pose
  JointGoal,     ///< Eq. (3): a joint value at the last waypoint
  PoseGoal,      ///< Eq. (3): a link pose at the last waypoint
  JointLimit,    ///< Eq. (4): position limits
  Velocity,      ///< Eq. (5): per-step velocity limit
  Acceleration,  ///< Eq. (5): per-step acceleration limit
  Collision,     ///< Eqs. (6), (7): signed distance at least the safety distance
  Latch,         ///< a joint latch of an object (latch.hpp): the door opens only with its lever turned
  LateralSlip,   ///< a differential-drive base's no-side-slip constraint (base_model.hpp), per step (m)
  BaseMotion     ///< a differential-drive base's forward / backward, yaw-rate and turning-radius limits
};

/// @brief Name of a constraint type.
/// @param type the type.
/// @return a static string, e.g. "closed_chain".
inline const char* toString(ConstraintType type) {
  switch (type) {
    case ConstraintType::ClosedChain: return "closed_chain";
    case ConstraintType::JointGoal: return "joint_goal";
    case ConstraintType::PoseGoal: return "pose_goal";
    case ConstraintType::JointLimit: return "joint_limit";
    case ConstraintType::Velocity: return "velocity";
    case ConstraintType::Acceleration: return "acceleration";
    case ConstraintType::Collision: return "collision";
    case ConstraintType::Latch: return "latch";
    case ConstraintType::LateralSlip: return "lateral_slip";
    case ConstraintType::BaseMotion: return "base_motion";
  }
  return "unknown";
}

/// @brief Number of constraint types (for arrays indexed by ConstraintType).
inline constexpr int kNumConstraintTypes = 10;

/// @brief Values of a term at X and their Jacobian with respect to X.
struct TermLinearization {
  Eigen::VectorXd values;  ///< term values (one per row)
  Triplets jacobian;       ///< d values / d X, rows index `values`, columns index X
};

/// @brief Rows \f$l \le A X \le u\f$ that are exactly linear in X.
///
/// Used for the velocity and acceleration limits of Eq. (5) and for joint goals of Eq. (3).
class LinearTerm {
 public:
  /// @brief Build from the rows.
  /// @param name a name for messages and reports.
  /// @param type which constraint type the rows implement.
  /// @param rows number of rows m.
  /// @param entries the entries of A (m x T n).
  /// @param lower l (size m; -inf allowed).
  /// @param upper u (size m; +inf allowed).
  LinearTerm(std::string name, ConstraintType type, int rows, Triplets entries, Eigen::VectorXd lower,
             Eigen::VectorXd upper)
      : name_(std::move(name)), type_(type), rows_(rows), entries_(std::move(entries)), lower_(std::move(lower)),
        upper_(std::move(upper)) {
    check(lower_.size() == rows_ && upper_.size() == rows_, "linear term '", name_, "': bounds have sizes ",
          lower_.size(), " and ", upper_.size(), ", expected ", rows_);
  }
  /// @brief The term's name.
  /// @return the name.
  const std::string& name() const { return name_; }
  /// @brief The constraint type.
  /// @return the type.
  ConstraintType type() const { return type_; }
  /// @brief Number of rows m.
  /// @return m.
  int rows() const { return rows_; }
  /// @brief The entries of A.
  /// @return the triplets.
  const Triplets& entries() const { return entries_; }
  /// @brief Lower bounds l.
  /// @return l.
  const Eigen::VectorXd& lower() const { return lower_; }
  /// @brief Upper bounds u.
  /// @return u.
  const Eigen::VectorXd& upper() const { return upper_; }
  /// @brief The values AX.
  /// @param X the flattened trajectory.
  /// @return AX (size m).
  Eigen::VectorXd evaluate(const Eigen::VectorXd& X) const {
    Eigen::VectorXd v = Eigen::VectorXd::Zero(rows_);
    for (const auto& e : entries_) v[e.row()] += e.value() * X[e.col()];
    return v;
  }
  /// @brief Values and Jacobian (A itself).
  /// @param X the flattened trajectory.
  /// @return AX and the entries of A.
  TermLinearization linearize(const Eigen::VectorXd& X) const { return {evaluate(X), entries_}; }
  /// @brief Per-row violation \f$\max(0, l - AX, AX - u)\f$.
  /// @param X the flattened trajectory.
  /// @return the violations (size m).
  Eigen::VectorXd violations(const Eigen::VectorXd& X) const {
    const Eigen::VectorXd v = evaluate(X);
    Eigen::VectorXd out(rows_);
    for (int i = 0; i < rows_; ++i) out[i] = std::max({0.0, lower_[i] - v[i], v[i] - upper_[i]});
    return out;
  }

 private:
  std::string name_;
  ConstraintType type_;
  int rows_;
  Triplets entries_;
  Eigen::VectorXd lower_, upper_;
};

/// @brief A term with nonlinear rows: equalities \f$h(X) = 0\f$ or inequalities \f$g(X) \le 0\f$.
///
/// The number of rows may depend on X (collision terms keep only nearby contacts). Implementations own the
/// kinematics workspace they need, so evaluate() and linearize() are not const.
class NonlinearTerm {
 public:
  virtual ~NonlinearTerm() = default;
  /// @brief The term's name.
  /// @return the name.
  virtual const std::string& name() const = 0;
  /// @brief Which constraint of the paper this is.
  /// @return the type.
  virtual ConstraintType type() const = 0;
  /// @brief True for equality rows (\f$h = 0\f$), false for inequality rows (\f$g \le 0\f$).
  /// @return whether the rows are equalities.
  virtual bool isEquality() const = 0;
  /// @brief The term's values at X.
  /// @param X the flattened trajectory.
  /// @return h(X) or g(X).
  virtual Eigen::VectorXd evaluate(const Eigen::VectorXd& X) = 0;
  /// @brief Values and Jacobian at X.
  /// @param X the flattened trajectory.
  /// @return the values and d values / d X.
  virtual TermLinearization linearize(const Eigen::VectorXd& X) = 0;
  /// @brief Per-row violation: \f$|h|\f$ for equalities, \f$\max(0, g)\f$ for inequalities.
  /// @param values values from evaluate().
  /// @return the violations.
  Eigen::VectorXd violations(const Eigen::VectorXd& values) const {
    return isEquality() ? Eigen::VectorXd(values.cwiseAbs()) : Eigen::VectorXd(values.cwiseMax(0.0));
  }
};

/// @brief The cost of Eq. (1) as exact linear residuals: \f$c(X) = \|RX\|^2\f$.
///
/// Rows: \f$\sqrt{w^{vel}_j}\,(q_{t+1,j} - q_{t,j})\f$ for t = 1..T-1 and
/// \f$\sqrt{w^{acc}_j}\,(q_{t-1,j} - 2q_{t,j} + q_{t+1,j})\f$ for t = 2..T-1, per joint j.
/// The QP Hessian is \f$2R^\top R\f$ (block-banded).
/// @note Implements Eq. (1) of the paper.
class SmoothnessCost {
 public:
  /// @brief Build the residual rows.
  /// @param layout the trajectory layout.
  /// @param velocity_weights \f$W_{vel}\f$ diagonal (size n, >= 0).
  /// @param acceleration_weights \f$W_{acc}\f$ diagonal (size n, >= 0).
  SmoothnessCost(const TrajectoryLayout& layout, const Eigen::VectorXd& velocity_weights,
                 const Eigen::VectorXd& acceleration_weights)
      : layout_(layout) {
    const int n = layout.dof, T = layout.steps;
    check(T >= 2, "SmoothnessCost: expected at least 2 waypoints, got ", T);
    check(velocity_weights.size() == n, "SmoothnessCost: velocity weights have size ", velocity_weights.size(),
          ", expected n = ", n);
    check(acceleration_weights.size() == n, "SmoothnessCost: acceleration weights have size ",
          acceleration_weights.size(), ", expected n = ", n);
    check(velocity_weights.minCoeff() >= 0.0 && acceleration_weights.minCoeff() >= 0.0,
          "SmoothnessCost: weights must be >= 0");
    int r = 0;
    for (int t = 0; t + 1 < T; ++t)
      for (int j = 0; j < n; ++j, ++r) {
        const double s = std::sqrt(velocity_weights[j]);
        R_.emplace_back(r, layout.index(t, j), -s);
        R_.emplace_back(r, layout.index(t + 1, j), s);
      }
    for (int t = 1; t + 1 < T; ++t)
      for (int j = 0; j < n; ++j, ++r) {
        const double s = std::sqrt(acceleration_weights[j]);
        R_.emplace_back(r, layout.index(t - 1, j), s);
        R_.emplace_back(r, layout.index(t, j), -2.0 * s);
        R_.emplace_back(r, layout.index(t + 1, j), s);
      }
    rows_ = r;
  }
  /// @brief Number of residual rows.
  /// @return (T-1) n + (T-2) n.
  int rows() const { return rows_; }
  /// @brief The residuals RX.
  /// @param X the flattened trajectory.
  /// @return RX.
  Eigen::VectorXd residuals(const Eigen::VectorXd& X) const {
    layout_.checkVector(X, "SmoothnessCost");
    Eigen::VectorXd r = Eigen::VectorXd::Zero(rows_);
    for (const auto& e : R_) r[e.row()] += e.value() * X[e.col()];
    return r;
  }
  /// @brief The cost value \f$\|RX\|^2\f$.
  /// @param X the flattened trajectory.
  /// @return the cost.
  double evaluate(const Eigen::VectorXd& X) const { return residuals(X).squaredNorm(); }
  /// @brief Residuals and their (constant) Jacobian R.
  /// @param X the flattened trajectory.
  /// @return RX and the entries of R.
  TermLinearization linearize(const Eigen::VectorXd& X) const { return {residuals(X), R_}; }
  /// @brief The cost's Hessian \f$2R^\top R\f$ (so that the cost is \f$\tfrac12 X^\top H X\f$).
  /// @return the T n x T n sparse Hessian.
  Eigen::SparseMatrix<double> hessian() const {
    Eigen::SparseMatrix<double> R(rows_, layout_.size());
    R.setFromTriplets(R_.begin(), R_.end());
    Eigen::SparseMatrix<double> H = 2.0 * Eigen::SparseMatrix<double>(R.transpose() * R);
    H.makeCompressed();
    return H;
  }

 private:
  TrajectoryLayout layout_;
  Triplets R_;
  int rows_ = 0;
};

/// @brief Variable bounds: joint limits at every waypoint (Eq. (4)) and \f$q_1\f$ fixed to the start.
/// @note Implements Eq. (4) of the paper.
/// @param model the chain.
/// @param start the start configuration \f$q_1\f$ (size n).
/// @param steps T.
/// @param lower output lower bounds (size T n).
/// @param upper output upper bounds (size T n).
inline void variableBounds(const Model& model, const Eigen::VectorXd& start, int steps, Eigen::VectorXd& lower,
                           Eigen::VectorXd& upper) {
  const int n = model.nq();
  model.checkConfiguration(start, "start state");
  check(steps >= 2, "variableBounds: expected at least 2 waypoints, got ", steps);
  lower.resize(steps * n);
  upper.resize(steps * n);
  for (int t = 0; t < steps; ++t) {
    lower.segment(t * n, n) = t == 0 ? start : model.lowerLimits();
    upper.segment(t * n, n) = t == 0 ? start : model.upperLimits();
  }
}

/// @brief Per-step velocity limits \f$|q_{t+1,j} - q_{t,j}| \le \xi_{vel,j}\f$, t = 1..T-1.
/// @note Implements the first half of Eq. (5) of the paper.
/// @param layout the trajectory layout.
/// @param limits per-joint limit (size n, > 0; +inf disables a joint's rows).
/// @return the linear rows.
inline LinearTerm velocityLimits(const TrajectoryLayout& layout, const Eigen::VectorXd& limits) {
  check(limits.size() == layout.dof, "velocityLimits: limits have size ", limits.size(), ", expected n = ",
        layout.dof);
  Triplets A;
  std::vector<double> lo, hi;
  int r = 0;
  for (int t = 0; t + 1 < layout.steps; ++t)
    for (int j = 0; j < layout.dof; ++j) {
      if (!std::isfinite(limits[j])) continue;
      A.emplace_back(r, layout.index(t, j), -1.0);
      A.emplace_back(r, layout.index(t + 1, j), 1.0);
      lo.push_back(-limits[j]);
      hi.push_back(limits[j]);
      ++r;
    }
  return LinearTerm("velocity_limits", ConstraintType::Velocity, r, std::move(A),
                    Eigen::Map<Eigen::VectorXd>(lo.data(), r), Eigen::Map<Eigen::VectorXd>(hi.data(), r));
}

/// @brief Per-step acceleration limits \f$|q_{t-1,j} - 2q_{t,j} + q_{t+1,j}| \le \xi_{acc,j}\f$, t = 2..T-1.
/// @note Implements the second half of Eq. (5) of the paper.
/// @param layout the trajectory layout.
/// @param limits per-joint limit (size n, > 0; +inf disables a joint's rows).
/// @return the linear rows.
inline LinearTerm accelerationLimits(const TrajectoryLayout& layout, const Eigen::VectorXd& limits) {
  check(limits.size() == layout.dof, "accelerationLimits: limits have size ", limits.size(), ", expected n = ",
        layout.dof);
  Triplets A;
  std::vector<double> lo, hi;
  int r = 0;
  for (int t = 1; t + 1 < layout.steps; ++t)
    for (int j = 0; j < layout.dof; ++j) {
      if (!std::isfinite(limits[j])) continue;
      A.emplace_back(r, layout.index(t - 1, j), 1.0);
      A.emplace_back(r, layout.index(t, j), -2.0);
      A.emplace_back(r, layout.index(t + 1, j), 1.0);
      lo.push_back(-limits[j]);
      hi.push_back(limits[j]);
      ++r;
    }
  return LinearTerm("acceleration_limits", ConstraintType::Acceleration, r, std::move(A),
                    Eigen::Map<Eigen::VectorXd>(lo.data(), r), Eigen::Map<Eigen::VectorXd>(hi.data(), r));
}

/// @brief A joint goal at the last waypoint: \f$|q_{T,j} - g| \le \text{tolerance}\f$ (one linear row).
/// @note Implements Eq. (3) of the paper for a joint-space goal (e.g. the door angle).
/// @param model the chain (to resolve the joint name).
/// @param layout the trajectory layout.
/// @param joint_name the goal joint.
/// @param target the goal value g.
/// @param tolerance the band half-width (>= 0).
/// @return the linear row.
/// @throws vkc::InvalidArgument if the joint is not a movable joint of the chain.
inline LinearTerm jointGoal(const Model& model, const TrajectoryLayout& layout, const std::string& joint_name,
                            double target, double tolerance) {
  check(model.hasJoint(joint_name), "jointGoal: joint '", joint_name, "' is not in the chain '", model.name(), "'");
  check(std::isfinite(target) && std::isfinite(tolerance) && tolerance >= 0.0, "jointGoal: joint '", joint_name,
        "': expected a finite target and tolerance >= 0, got ", target, " and ", tolerance);
  const int qi = model.qIndex(joint_name);
  Triplets A{{0, layout.index(layout.steps - 1, qi), 1.0}};
  Eigen::VectorXd lo(1), hi(1);
  lo << target - tolerance;
  hi << target + tolerance;
  return LinearTerm("joint_goal:" + joint_name, ConstraintType::JointGoal, 1, std::move(A), lo, hi);
}

/// @brief Weighted pose error of a link at chosen waypoints: rows \f$w \odot e(T_{link}(q_t))\f$, equality.
///
/// \f$e = \text{poseError}(T_{target}, T_{link})\f$ = [translation in the target frame; rotation vector];
/// components with weight 0 are dropped (a position-only goal has angular weights 0). Linearized exactly as
/// \f$\partial e/\partial q = J_{e,\xi}\,J_{link}(q)\f$ with poseErrorJacobian() and linkJacobian().
/// Used with every waypoint for the closed chain of Eq. (2) and with the last waypoint for a Cartesian goal of
/// Eq. (3).
/// @note Implements Eqs. (2) and (3) of the paper.
class LinkPoseTerm : public NonlinearTerm {
 public:
  /// @brief Build the term.
  /// @param model the chain (copied).
  /// @param layout the trajectory layout.
  /// @param link_name the link whose pose is constrained (e.g. the door frame at the chain's tip).
  /// @param target its target world pose.
  /// @param weights per-component weights [x, y, z, rx, ry, rz] (>= 0, at least one > 0).
  /// @param steps the waypoints (0-based) the term applies to.
  /// @param type ConstraintType::ClosedChain or ConstraintType::PoseGoal.
  /// @throws vkc::InvalidArgument for an unknown link, bad weights or an out-of-range step.
  LinkPoseTerm(const Model& model, const TrajectoryLayout& layout, const std::string& link_name,
               const Eigen::Isometry3d& target, const Vector6<double>& weights, std::vector<int> steps,
               ConstraintType type)
      : model_(model), data_(model_), layout_(layout), target_(target), steps_(std::move(steps)), type_(type) {
    check(model_.hasLink(link_name), "LinkPoseTerm: link '", link_name, "' is not in the chain '", model_.name(),
          "'");
    check(layout.dof == model_.nq(), "LinkPoseTerm: layout has ", layout.dof, " DoF, chain has ", model_.nq());
    check(weights.allFinite() && weights.minCoeff() >= 0.0 && weights.maxCoeff() > 0.0, "LinkPoseTerm: link '",
          link_name, "': weights must be finite, >= 0, and not all 0");
    for (int t : steps_)
      check(t >= 0 && t < layout.steps, "LinkPoseTerm: step ", t, " out of range [0, ", layout.steps, ")");
    link_ = model_.linkIndex(link_name);
    for (int k = 0; k < 6; ++k)
      if (weights[k] > 0.0) {
        components_.push_back(k);
        weights_.push_back(weights[k]);
      }
    name_ = std::string(type == ConstraintType::ClosedChain ? "closed_chain:" : "pose_goal:") + link_name;
    J_.resize(6, model_.nq());
  }
  /// @copydoc NonlinearTerm::name
  const std::string& name() const override { return name_; }
  /// @copydoc NonlinearTerm::type
  ConstraintType type() const override { return type_; }
  /// @copydoc NonlinearTerm::isEquality
  bool isEquality() const override { return true; }
  /// @copydoc NonlinearTerm::evaluate
  Eigen::VectorXd evaluate(const Eigen::VectorXd& X) override { return compute(X, nullptr); }
  /// @copydoc NonlinearTerm::linearize
  TermLinearization linearize(const Eigen::VectorXd& X) override {
    TermLinearization lin;
    lin.values = compute(X, &lin.jacobian);
    return lin;
  }
  /// @brief The raw 6-D pose error at one configuration (unweighted).
  /// @param q a chain configuration.
  /// @return poseError(target, T_link(q)).
  Vector6<double> poseErrorAt(const Eigen::VectorXd& q) {
    forwardKinematics(model_, data_, q);
    return poseError<double>(target_, linkPose(model_, data_, link_));
  }

 private:
  Eigen::VectorXd compute(const Eigen::VectorXd& X, Triplets* jac) {
    layout_.checkVector(X, name_);
    const int nc = static_cast<int>(components_.size());
    Eigen::VectorXd values(nc * static_cast<int>(steps_.size()));
    const int n = layout_.dof;
    int row = 0;
    for (int t : steps_) {
      forwardKinematics(model_, data_, X.segment(t * n, n));
      const Eigen::Isometry3d& T = linkPose(model_, data_, link_);
      const Vector6<double> e = poseError<double>(target_, T);
      Eigen::Matrix<double, 6, Eigen::Dynamic> G;
      if (jac) {
        linkJacobian(model_, data_, link_, Eigen::Vector3d::Zero(), J_);
        G = poseErrorJacobian<double>(target_, T) * J_;
      }
      for (int c = 0; c < nc; ++c, ++row) {
        values[row] = weights_[c] * e[components_[c]];
        if (jac)
          for (int j = 0; j < n; ++j) {
            const double v = weights_[c] * G(components_[c], j);
            if (v != 0.0) jac->emplace_back(row, layout_.index(t, j), v);
          }
      }
    }
    return values;
  }

  Model model_;
  Data data_;
  TrajectoryLayout layout_;
  Eigen::Isometry3d target_;
  std::vector<int> steps_;
  ConstraintType type_;
  int link_ = 0;
  std::vector<int> components_;
  std::vector<double> weights_;
  std::string name_;
  Eigen::Matrix<double, 6, Eigen::Dynamic> J_;
};

/// @brief The closed-chain constraint of Eq. (2): the pose of `link_name` equals `pose` at every waypoint.
/// @note Implements Eq. (2) of the paper (6 rows per waypoint).
/// @param model the chain.
/// @param layout the trajectory layout.
/// @param link_name the object's old root (e.g. the door frame), at the chain's tip.
/// @param pose its fixed world pose.
/// @param weight weight of every component (> 0).
/// @return the term.
inline std::unique_ptr<LinkPoseTerm> closedChainTerm(const Model& model, const TrajectoryLayout& layout,
                                                     const std::string& link_name, const Eigen::Isometry3d& pose,
                                                     double weight = 1.0) {
  std::vector<int> steps(layout.steps);
  for (int t = 0; t < layout.steps; ++t) steps[t] = t;
  return std::make_unique<LinkPoseTerm>(model, layout, link_name, pose, Vector6<double>::Constant(weight),
                                        std::move(steps), ConstraintType::ClosedChain);
}

/// @brief A Cartesian goal of Eq. (3): the pose of `link_name` at the last waypoint, with per-component weights.
/// @note Implements Eq. (3) of the paper for a Cartesian goal (position-only: angular weights 0).
/// @param model the chain.
/// @param layout the trajectory layout.
/// @param link_name the goal link (e.g. the end effector).
/// @param pose the goal world pose.
/// @param weights per-component weights [x, y, z, rx, ry, rz].
/// @return the term.
inline std::unique_ptr<LinkPoseTerm> poseGoalTerm(const Model& model, const TrajectoryLayout& layout,
                                                  const std::string& link_name, const Eigen::Isometry3d& pose,
                                                  const Vector6<double>& weights) {
  return std::make_unique<LinkPoseTerm>(model, layout, link_name, pose, weights,
                                        std::vector<int>{layout.steps - 1}, ConstraintType::PoseGoal);
}

/// @brief One signed-distance contact between a chain link and an obstacle or another chain link.
///
/// Found at the configuration \f$q_\alpha = (1-\alpha) q_t + \alpha q_{t+1}\f$ (\f$\alpha = 0\f$ for a discrete
/// check at waypoint t). Normal points from A to B; \f$d\f$ is negative in penetration.
struct TrajectoryContact {
  int step = 0;                                        ///< waypoint t (0-based)
  double fraction = 0.0;                               ///< \f$\alpha \in [0, 1]\f$ toward waypoint t + 1
  int link_a = -1;                                     ///< chain link index of A
  int link_b = -1;                                     ///< chain link index of B, or -1 for a static obstacle
  Eigen::Vector3d point_a = Eigen::Vector3d::Zero();   ///< witness point on A (world, at \f$q_\alpha\f$)
  Eigen::Vector3d point_b = Eigen::Vector3d::Zero();   ///< witness point on B (world, at \f$q_\alpha\f$)
  Eigen::Vector3d normal = Eigen::Vector3d::UnitX();   ///< unit normal from A to B
  double distance = 0.0;                               ///< signed distance
};

/// @brief Something that finds the contacts of a trajectory closer than a given distance.
///
/// Arguments: the chain, the T x n trajectory (one waypoint per row), the distance of interest; returns the
/// contacts. The planner wires the collision module in here; tests may use analytic geometry.
using ContactSource =
    std::function<std::vector<TrajectoryContact>(const Model&, const Eigen::MatrixXd&, double)>;

/// @brief Collision constraints of Eqs. (6), (7): hinge rows \f$d_{safe} - d \le 0\f$ per contact.
///
/// Linearization: \f$d(q) \approx d_0 - n^\top J_A(p_A)\,\delta q + n^\top J_B(p_B)\,\delta q\f$ with the position
/// Jacobians of the witness points at \f$q_\alpha\f$; a contact found at fraction \f$\alpha\f$ between waypoints t
/// and t + 1 contributes \f$(1-\alpha)\f$ of that gradient to \f$q_t\f$ and \f$\alpha\f$ to \f$q_{t+1}\f$.
/// Only contacts with \f$d < d_{safe} + \text{buffer}\f$ are rows.
/// @note Implements Eqs. (6) and (7) of the paper.
class CollisionTerm : public NonlinearTerm {
 public:
  /// @brief Build the term.
  /// @param model the chain (copied).
  /// @param layout the trajectory layout.
  /// @param source where the contacts come from.
  /// @param safety_distance \f$d_{safe}\f$ (m).
  /// @param buffer extra distance within which contacts become rows (m, >= 0).
  CollisionTerm(const Model& model, const TrajectoryLayout& layout, ContactSource source, double safety_distance,
                double buffer)
      : model_(model), data_(model_), layout_(layout), source_(std::move(source)), safety_(safety_distance),
        buffer_(buffer) {
    check(static_cast<bool>(source_), "CollisionTerm: expected a contact source, got an empty function");
    check(std::isfinite(safety_distance) && std::isfinite(buffer) && buffer >= 0.0,
          "CollisionTerm: expected a finite safety distance and buffer >= 0, got ", safety_distance, " and ", buffer);
    Ja_.resize(3, model_.nq());
    Jb_.resize(3, model_.nq());
  }
  /// @copydoc NonlinearTerm::name
  const std::string& name() const override { return name_; }
  /// @copydoc NonlinearTerm::type
  ConstraintType type() const override { return ConstraintType::Collision; }
  /// @copydoc NonlinearTerm::isEquality
  bool isEquality() const override { return false; }
  /// @copydoc NonlinearTerm::evaluate
  Eigen::VectorXd evaluate(const Eigen::VectorXd& X) override {
    const auto contacts = findContacts(X);
    Eigen::VectorXd v(contacts.size());
    for (std::size_t i = 0; i < contacts.size(); ++i) v[i] = safety_ - contacts[i].distance;
    return v;
  }
  /// @copydoc NonlinearTerm::linearize
  TermLinearization linearize(const Eigen::VectorXd& X) override {
    const auto contacts = findContacts(X);
    TermLinearization lin;
    lin.values.resize(contacts.size());
    const int n = layout_.dof;
    int fk_step = -1;  // the state of data_: contacts of one sample (step, fraction) share its kinematics
    double fk_fraction = -1.0;
    for (std::size_t i = 0; i < contacts.size(); ++i) {
      const TrajectoryContact& c = contacts[i];
      lin.values[i] = safety_ - c.distance;
      const int t = c.step;
      const double a = t + 1 < layout_.steps ? c.fraction : 0.0;
      if (t != fk_step || a != fk_fraction) {
        Eigen::VectorXd q = X.segment(t * n, n);
        if (a > 0.0) q = (1.0 - a) * q + a * X.segment((t + 1) * n, n);
        forwardKinematics(model_, data_, q);
        fk_step = t;
        fk_fraction = a;
      }
      // gradient of (d_safe - d) wrt q: n^T J_A - n^T J_B
      Eigen::RowVectorXd g = Eigen::RowVectorXd::Zero(n);
      if (c.link_a >= 0) {
        const Eigen::Vector3d pa = linkPose(model_, data_, c.link_a).inverse() * c.point_a;
        linkPositionJacobian(model_, data_, c.link_a, pa, Ja_);
        g += c.normal.transpose() * Ja_;
      }
      if (c.link_b >= 0) {
        const Eigen::Vector3d pb = linkPose(model_, data_, c.link_b).inverse() * c.point_b;
        linkPositionJacobian(model_, data_, c.link_b, pb, Jb_);
        g -= c.normal.transpose() * Jb_;
      }
      for (int j = 0; j < n; ++j) {
        if (g[j] == 0.0) continue;
        if (1.0 - a > 0.0) lin.jacobian.emplace_back(static_cast<int>(i), layout_.index(t, j), (1.0 - a) * g[j]);
        if (a > 0.0) lin.jacobian.emplace_back(static_cast<int>(i), layout_.index(t + 1, j), a * g[j]);
      }
    }
    return lin;
  }
  /// @brief The contacts within \f$d_{safe}\f$ + buffer at X.
  /// @param X the flattened trajectory.
  /// @return the contacts.
  /// The last query is cached: SCO evaluates a trial point and, once it is accepted, linearizes at the same point.
  std::vector<TrajectoryContact> findContacts(const Eigen::VectorXd& X) const {
    layout_.checkVector(X, name_);
    if (cache_valid_ && cache_x_.size() == X.size() && cache_x_ == X) return cache_contacts_;
    cache_contacts_ = source_(model_, unflatten(X, layout_), safety_ + buffer_);
    cache_x_ = X;
    cache_valid_ = true;
    return cache_contacts_;
  }
  /// @brief The safety distance.
  /// @return \f$d_{safe}\f$.
  double safetyDistance() const { return safety_; }

 private:
  Model model_;
  Data data_;
  TrajectoryLayout layout_;
  ContactSource source_;
  double safety_, buffer_;
  std::string name_ = "collision";
  Eigen::Matrix<double, 3, Eigen::Dynamic> Ja_, Jb_;
  mutable bool cache_valid_ = false;
  mutable Eigen::VectorXd cache_x_;
  mutable std::vector<TrajectoryContact> cache_contacts_;
};

/// @brief A joint latch (latch.hpp) as inequality rows \f$g \le 0\f$ of the trajectory optimization.
///
/// Waypoint rows (`swept` = false): \f$g_t = \min(a_t, b_t)\f$ for t = 1..T, with the branches a, b of
/// latchBranches(). Swept rows (`swept` = true, what plan() uses): for every segment t = 1..T-1
/// \f[ g_{t,t+1} = \min\big(\max(a_t, a_{t+1}),\ \max(b_t, b_{t+1})\big) \le 0, \f]
/// i.e. both ends closed, or both ends with the key past its unlatch value. Each of the two sets
/// \f$\{a \le 0\}\f$ (a convex band around the closed value) and \f$\{b \le 0\}\f$ (a half-space) is convex, and
/// the motion between waypoints is the straight line in joint space (validatePlan() checks that line), so a
/// segment whose two ends are in the same set stays in it: the swept rows guarantee the latch along the whole
/// interpolated motion, and they imply the waypoint rows (each waypoint ends a segment). They ask for one waypoint
/// with the key turned and the latched joint still closed between the two phases, which a trajectory of T = 30
/// waypoints has room for.
///
/// Linearization: the gradient of the active piece (the smaller branch of the min; ties go to the key branch,
/// so the optimizer turns the key rather than pushing the goal joint back; within a max, the larger end). Both
/// branches are linear in q wherever \f$h \ne h_{closed}\f$ (and \f$|h - h_{closed}|\f$ is given the slope +1 at
/// \f$h = h_{closed}\f$, the opening direction of the shipped objects), so for waypoint rows the linear model of the
/// chosen branch is an upper bound of the exact min: the \f$\ell_1\f$ penalty of SCO never predicts more decrease
/// than it gets from this term, and the trust region only has to handle the branch switch. A smooth variant
/// (a soft-min) would change the feasible set by its smoothing width and gain nothing in a penalty method whose
/// other rows (collision hinges) are just as piecewise.
class LatchTerm : public NonlinearTerm {
 public:
  /// @brief Build the term.
  /// @param model the chain (to resolve the joint names).
  /// @param layout the trajectory layout.
  /// @param latch the latch, in the chain's joint names.
  /// @param swept segment rows (true) or waypoint rows (false).
  /// @throws vkc::InvalidArgument naming the field for a latch that validateJointLatch() refuses.
  LatchTerm(const Model& model, const TrajectoryLayout& layout, JointLatch latch, bool swept = true)
      : layout_(layout), latch_(std::move(latch)), swept_(swept) {
    if (std::string e = validateJointLatch(latch_, model, "latch"); !e.empty())
      throw InvalidArgument("LatchTerm: " + e);
    check(layout.dof == model.nq(), "LatchTerm: layout has ", layout.dof, " DoF, chain has ", model.nq());
    check(layout.steps >= 2, "LatchTerm: expected at least 2 waypoints, got ", layout.steps);
    hi_ = model.qIndex(latch_.latched_joint);
    ki_ = model.qIndex(latch_.key_joint);
    name_ = "latch:" + latch_.name;
  }
  /// @copydoc NonlinearTerm::name
  const std::string& name() const override { return name_; }
  /// @copydoc NonlinearTerm::type
  ConstraintType type() const override { return ConstraintType::Latch; }
  /// @copydoc NonlinearTerm::isEquality
  bool isEquality() const override { return false; }
  /// @copydoc NonlinearTerm::evaluate
  Eigen::VectorXd evaluate(const Eigen::VectorXd& X) override { return compute(X, nullptr); }
  /// @copydoc NonlinearTerm::linearize
  TermLinearization linearize(const Eigen::VectorXd& X) override {
    TermLinearization lin;
    lin.values = compute(X, &lin.jacobian);
    return lin;
  }
  /// @brief The latch (chain joint names).
  /// @return the latch.
  const JointLatch& latch() const { return latch_; }

 private:
  // the value and the (variable index, slope) of one branch at waypoint t
  struct Piece {
    double value;
    int column;
    double slope;
  };
  Piece latchedPiece(const Eigen::VectorXd& X, int t) const {
    const double h = X[layout_.index(t, hi_)];
    return {std::abs(h - latch_.closed_value) - latch_.play, layout_.index(t, hi_),
            h >= latch_.closed_value ? 1.0 : -1.0};
  }
  Piece keyPiece(const Eigen::VectorXd& X, int t) const {
    return {latch_.direction * (latch_.unlatch_angle - X[layout_.index(t, ki_)]), layout_.index(t, ki_),
            -static_cast<double>(latch_.direction)};
  }
  Eigen::VectorXd compute(const Eigen::VectorXd& X, Triplets* jac) const {
    layout_.checkVector(X, name_);
    const int rows = swept_ ? layout_.steps - 1 : layout_.steps;
    Eigen::VectorXd v(rows);
    for (int r = 0; r < rows; ++r) {
      Piece a = latchedPiece(X, r), b = keyPiece(X, r);
      if (swept_) {  // the larger end of each branch
        const Piece a1 = latchedPiece(X, r + 1), b1 = keyPiece(X, r + 1);
        if (a1.value >= a.value) a = a1;
        if (b1.value >= b.value) b = b1;
      }
      const Piece& p = b.value <= a.value ? b : a;
      v[r] = p.value;
      if (jac) jac->emplace_back(r, p.column, p.slope);
    }
    return v;
  }

  TrajectoryLayout layout_;
  JointLatch latch_;
  bool swept_ = true;
  int hi_ = 0, ki_ = 0;
  std::string name_;
};

/// @brief The no-side-slip constraint of a differential-drive base (base_model.hpp): equality rows
/// \f$s_t = -\sin\bar\theta_t\,\Delta x_t + \cos\bar\theta_t\,\Delta y_t = 0\f$, t = 1..T-1, with
/// \f$\bar\theta_t = (\theta_t + \theta_{t+1})/2\f$.
///
/// Linearization (exact gradient): \f$\partial s_t / \partial(x_t, x_{t+1}) = (\sin\bar\theta_t, -\sin\bar\theta_t)\f$,
/// \f$\partial s_t / \partial(y_t, y_{t+1}) = (-\cos\bar\theta_t, \cos\bar\theta_t)\f$ and
/// \f$\partial s_t / \partial\theta_t = \partial s_t / \partial\theta_{t+1} = -v_t / 2\f$ with the step's forward
/// motion \f$v_t\f$. The paper names nonholonomic constraints as an extension of its problem (Sec. III-C).
class LateralSlipTerm : public NonlinearTerm {
 public:
  /// @brief Build the term.
  /// @param layout the trajectory layout.
  /// @param ix column of base x.
  /// @param iy column of base y.
  /// @param iyaw column of base yaw.
  /// @throws vkc::InvalidArgument for a column out of range or fewer than 2 waypoints.
  LateralSlipTerm(const TrajectoryLayout& layout, int ix, int iy, int iyaw)
      : layout_(layout), ix_(ix), iy_(iy), iyaw_(iyaw) {
    check(layout.steps >= 2, "LateralSlipTerm: expected at least 2 waypoints, got ", layout.steps);
    for (int c : {ix, iy, iyaw})
      check(c >= 0 && c < layout.dof, "LateralSlipTerm: base column ", c, " out of range [0, ", layout.dof, ")");
  }
  /// @copydoc NonlinearTerm::name
  const std::string& name() const override { return name_; }
  /// @copydoc NonlinearTerm::type
  ConstraintType type() const override { return ConstraintType::LateralSlip; }
  /// @copydoc NonlinearTerm::isEquality
  bool isEquality() const override { return true; }
  /// @copydoc NonlinearTerm::evaluate
  Eigen::VectorXd evaluate(const Eigen::VectorXd& X) override { return compute(X, nullptr); }
  /// @copydoc NonlinearTerm::linearize
  TermLinearization linearize(const Eigen::VectorXd& X) override {
    TermLinearization lin;
    lin.values = compute(X, &lin.jacobian);
    return lin;
  }

 private:
  Eigen::VectorXd compute(const Eigen::VectorXd& X, Triplets* jac) const {
    layout_.checkVector(X, name_);
    Eigen::VectorXd v(layout_.steps - 1);
    for (int t = 0; t + 1 < layout_.steps; ++t) {
      auto at = [&](int w, int j) { return X[layout_.index(w, j)]; };
      const BaseStep b = baseStep({at(t, ix_), at(t, iy_), at(t, iyaw_)}, {at(t + 1, ix_), at(t + 1, iy_), at(t + 1, iyaw_)});
      v[t] = b.slip;
      if (!jac) continue;
      const double mid = 0.5 * (at(t, iyaw_) + at(t + 1, iyaw_)), c = std::cos(mid), s = std::sin(mid);
      jac->emplace_back(t, layout_.index(t, ix_), s);
      jac->emplace_back(t, layout_.index(t + 1, ix_), -s);
      jac->emplace_back(t, layout_.index(t, iy_), -c);
      jac->emplace_back(t, layout_.index(t + 1, iy_), c);
      jac->emplace_back(t, layout_.index(t, iyaw_), -0.5 * b.forward);
      jac->emplace_back(t, layout_.index(t + 1, iyaw_), -0.5 * b.forward);
    }
    return v;
  }

  TrajectoryLayout layout_;
  int ix_, iy_, iyaw_;
  std::string name_ = "lateral_slip";
};

/// @brief The optional motion limits of a differential-drive base (BaseModelOptions) as inequality rows
/// \f$g \le 0\f$, per step t = 1..T-1 and in this order for the finite ones: \f$v_t - v_{fwd}\f$,
/// \f$-v_t - v_{bwd}\f$, \f$\Delta\theta_t - \omega_{max}\f$, \f$-\Delta\theta_t - \omega_{max}\f$ and (for
/// \f$r_{min} > 0\f$) \f$r_{min}|\Delta\theta_t| - |v_t|\f$ (turning radius at least \f$r_{min}\f$).
///
/// Linearization: exact gradients, with \f$\partial v_t / \partial(x_t, x_{t+1}) = (-\cos\bar\theta_t,
/// \cos\bar\theta_t)\f$, \f$\partial v_t / \partial(y_t, y_{t+1}) = (-\sin\bar\theta_t, \sin\bar\theta_t)\f$,
/// \f$\partial v_t / \partial\theta_t = \partial v_t / \partial\theta_{t+1} = s_t / 2\f$; the absolute values take
/// the sign of their argument (+1 at 0: forward, turning left).
class BaseMotionTerm : public NonlinearTerm {
 public:
  /// @brief Build the term.
  /// @param layout the trajectory layout.
  /// @param ix column of base x.
  /// @param iy column of base y.
  /// @param iyaw column of base yaw.
  /// @param options the limits (validateBaseModelOptions()).
  /// @throws vkc::InvalidArgument for a column out of range, fewer than 2 waypoints or invalid options.
  BaseMotionTerm(const TrajectoryLayout& layout, int ix, int iy, int iyaw, const BaseModelOptions& options)
      : layout_(layout), ix_(ix), iy_(iy), iyaw_(iyaw), options_(options) {
    check(layout.steps >= 2, "BaseMotionTerm: expected at least 2 waypoints, got ", layout.steps);
    for (int c : {ix, iy, iyaw})
      check(c >= 0 && c < layout.dof, "BaseMotionTerm: base column ", c, " out of range [0, ", layout.dof, ")");
    if (std::string e = validateBaseModelOptions(options); !e.empty()) throw InvalidArgument("BaseMotionTerm: " + e);
  }
  /// @brief Rows per step (the number of finite limits).
  /// @return 0 to 5.
  int rowsPerStep() const {
    return std::isfinite(options_.max_forward_step) + std::isfinite(options_.max_backward_step) +
           2 * std::isfinite(options_.max_yaw_step) + (options_.min_turning_radius > 0.0);
  }
  /// @copydoc NonlinearTerm::name
  const std::string& name() const override { return name_; }
  /// @copydoc NonlinearTerm::type
  ConstraintType type() const override { return ConstraintType::BaseMotion; }
  /// @copydoc NonlinearTerm::isEquality
  bool isEquality() const override { return false; }
  /// @copydoc NonlinearTerm::evaluate
  Eigen::VectorXd evaluate(const Eigen::VectorXd& X) override { return compute(X, nullptr); }
  /// @copydoc NonlinearTerm::linearize
  TermLinearization linearize(const Eigen::VectorXd& X) override {
    TermLinearization lin;
    lin.values = compute(X, &lin.jacobian);
    return lin;
  }

 private:
  Eigen::VectorXd compute(const Eigen::VectorXd& X, Triplets* jac) const {
    layout_.checkVector(X, name_);
    const BaseModelOptions& o = options_;
    Eigen::VectorXd v(rowsPerStep() * (layout_.steps - 1));
    int r = 0;
    for (int t = 0; t + 1 < layout_.steps; ++t) {
      auto at = [&](int w, int j) { return X[layout_.index(w, j)]; };
      const BaseStep b = baseStep({at(t, ix_), at(t, iy_), at(t, iyaw_)}, {at(t + 1, ix_), at(t + 1, iy_), at(t + 1, iyaw_)});
      const double mid = 0.5 * (at(t, iyaw_) + at(t + 1, iyaw_)), c = std::cos(mid), s = std::sin(mid);
      // a row: value, d/dv scale (the forward motion's gradient times it), d/d(delta yaw) scale
      auto row = [&](double value, double dv, double dyaw) {
        v[r] = value;
        if (jac) {
          const int x0 = layout_.index(t, ix_), x1 = layout_.index(t + 1, ix_), y0 = layout_.index(t, iy_),
                    y1 = layout_.index(t + 1, iy_), a0 = layout_.index(t, iyaw_), a1 = layout_.index(t + 1, iyaw_);
          if (dv != 0.0) {
            jac->emplace_back(r, x0, -c * dv);
            jac->emplace_back(r, x1, c * dv);
            jac->emplace_back(r, y0, -s * dv);
            jac->emplace_back(r, y1, s * dv);
          }
          // d/d theta_t = dv s/2 - dyaw, d/d theta_{t+1} = dv s/2 + dyaw
          const double half = 0.5 * b.slip * dv;
          if (half - dyaw != 0.0) jac->emplace_back(r, a0, half - dyaw);
          if (half + dyaw != 0.0) jac->emplace_back(r, a1, half + dyaw);
        }
        ++r;
      };
      if (std::isfinite(o.max_forward_step)) row(b.forward - o.max_forward_step, 1.0, 0.0);
      if (std::isfinite(o.max_backward_step)) row(-b.forward - o.max_backward_step, -1.0, 0.0);
      if (std::isfinite(o.max_yaw_step)) {
        row(b.yaw - o.max_yaw_step, 0.0, 1.0);
        row(-b.yaw - o.max_yaw_step, 0.0, -1.0);
      }
      if (o.min_turning_radius > 0.0) {
        const double sv = b.forward >= 0.0 ? 1.0 : -1.0, sy = b.yaw >= 0.0 ? 1.0 : -1.0;
        row(o.min_turning_radius * std::abs(b.yaw) - std::abs(b.forward), -sv, o.min_turning_radius * sy);
      }
    }
    return v;
  }

  TrajectoryLayout layout_;
  int ix_, iy_, iyaw_;
  BaseModelOptions options_;
  std::string name_ = "base_motion";
};

}  // namespace vkc
