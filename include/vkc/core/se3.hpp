/// @file
/// @brief SO(3)/SE(3) helpers: hat, exp and log maps, the 6-D pose error and its Jacobian.
///
/// Conventions used everywhere in vkc:
/// - a twist or pose error is ordered \f$[\text{linear};\ \text{angular}]\f$ (like the rows of a
///   geometric Jacobian: rows 0-2 linear velocity in world axes, rows 3-5 angular velocity);
/// - poses are `Eigen::Transform<Scalar, 3, Eigen::Isometry>`.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>

namespace vkc {

/// @brief Rigid transform type used throughout vkc.
/// @tparam Scalar the floating-point (or automatic-differentiation) scalar type.
template <typename Scalar>
using Transform3 = Eigen::Transform<Scalar, 3, Eigen::Isometry>;

/// @brief A 6-vector ordered [linear; angular].
/// @tparam Scalar the scalar type.
template <typename Scalar>
using Vector6 = Eigen::Matrix<Scalar, 6, 1>;

/// @brief The skew-symmetric (hat) matrix \f$[v]_\times\f$ with \f$[v]_\times w = v \times w\f$.
/// @param v a 3-vector.
/// @return the 3x3 skew-symmetric matrix of v.
template <typename Derived>
Eigen::Matrix<typename Derived::Scalar, 3, 3> skew(const Eigen::MatrixBase<Derived>& v) {
  using S = typename Derived::Scalar;
  Eigen::Matrix<S, 3, 3> m;
  m << S(0), -v(2), v(1), v(2), S(0), -v(0), -v(1), v(0), S(0);
  return m;
}

/// @brief Exponential map of SO(3): rotation by angle \f$\|\phi\|\f$ about \f$\phi/\|\phi\|\f$ (Rodrigues).
///
/// Uses a Taylor expansion below a small angle so that it is exact to rounding near the identity.
/// @param phi rotation vector (angle times unit axis).
/// @return the rotation matrix \f$\exp([\phi]_\times)\f$.
template <typename Derived>
Eigen::Matrix<typename Derived::Scalar, 3, 3> expSO3(const Eigen::MatrixBase<Derived>& phi) {
  using S = typename Derived::Scalar;
  using std::cos;
  using std::sin;
  using std::sqrt;
  const S theta2 = phi.squaredNorm();
  const Eigen::Matrix<S, 3, 3> K = skew(phi);
  S a, b;  // R = I + a K + b K^2
  if (theta2 < S(std::sqrt(Eigen::NumTraits<S>::epsilon()))) {
    a = S(1) - theta2 / S(6) + theta2 * theta2 / S(120);
    b = S(0.5) - theta2 / S(24) + theta2 * theta2 / S(720);
  } else {
    const S theta = sqrt(theta2);
    a = sin(theta) / theta;
    b = (S(1) - cos(theta)) / theta2;
  }
  return Eigen::Matrix<S, 3, 3>::Identity() + a * K + b * K * K;
}

/// @brief Logarithm of SO(3): the rotation vector \f$\phi\f$ with \f$\exp([\phi]_\times) = R\f$, \f$\|\phi\| \le \pi\f$.
///
/// Goes through a unit quaternion, which is accurate for small angles and for angles near \f$\pi\f$.
/// @param R a rotation matrix (orthonormal, det +1).
/// @return the rotation vector (angle times unit axis).
template <typename Derived>
Eigen::Matrix<typename Derived::Scalar, 3, 1> logSO3(const Eigen::MatrixBase<Derived>& R) {
  using S = typename Derived::Scalar;
  using std::atan2;
  Eigen::Quaternion<S> quat(R.template topLeftCorner<3, 3>().eval());
  if (quat.w() < S(0)) quat.coeffs() = -quat.coeffs();
  const Eigen::Matrix<S, 3, 1> v = quat.vec();
  const S n = v.norm();
  if (n < S(std::sqrt(Eigen::NumTraits<S>::epsilon()))) {
    // theta = 2 atan2(n, w) ~ 2 n / w (1 - n^2 / (3 w^2)): first terms of the series.
    const S w = quat.w();
    return (S(2) / w - S(2) * n * n / (S(3) * w * w * w)) * v;
  }
  const S theta = S(2) * atan2(n, quat.w());
  return (theta / n) * v;
}

/// @brief Left Jacobian \f$V(\phi)\f$ of SO(3), the matrix that maps a twist's linear part to the translation of its exponential.
/// @param phi rotation vector.
/// @return \f$V = I + \frac{1-\cos\theta}{\theta^2}K + \frac{\theta-\sin\theta}{\theta^3}K^2\f$, \f$K = [\phi]_\times\f$.
template <typename Derived>
Eigen::Matrix<typename Derived::Scalar, 3, 3> leftJacobianSO3(const Eigen::MatrixBase<Derived>& phi) {
  using S = typename Derived::Scalar;
  using std::cos;
  using std::sin;
  using std::sqrt;
  const S theta2 = phi.squaredNorm();
  const Eigen::Matrix<S, 3, 3> K = skew(phi);
  S a, b;
  if (theta2 < S(std::sqrt(Eigen::NumTraits<S>::epsilon()))) {
    a = S(0.5) - theta2 / S(24);
    b = S(1) / S(6) - theta2 / S(120);
  } else {
    const S theta = sqrt(theta2);
    a = (S(1) - cos(theta)) / theta2;
    b = (theta - sin(theta)) / (theta2 * theta);
  }
  return Eigen::Matrix<S, 3, 3>::Identity() + a * K + b * K * K;
}

/// @brief Inverse of the right Jacobian of SO(3), \f$J_r^{-1}(\phi)\f$: \f$\log(R\exp([\delta]_\times)) \approx \phi + J_r^{-1}(\phi)\delta\f$.
///
/// Singular at \f$\|\phi\| = 2\pi\f$ only; accurate near 0 by a series and well defined up to and near \f$\pi\f$.
/// @param phi rotation vector with \f$\|\phi\| \le \pi\f$.
/// @return \f$J_r^{-1} = I + \tfrac12 K + \left(\frac{1}{\theta^2} - \frac{1+\cos\theta}{2\theta\sin\theta}\right)K^2\f$, \f$K=[\phi]_\times\f$.
template <typename Derived>
Eigen::Matrix<typename Derived::Scalar, 3, 3> rightJacobianInverseSO3(const Eigen::MatrixBase<Derived>& phi) {
  using S = typename Derived::Scalar;
  using std::cos;
  using std::sin;
  using std::sqrt;
  const S theta2 = phi.squaredNorm();
  const Eigen::Matrix<S, 3, 3> K = skew(phi);
  S c;
  if (theta2 < S(std::sqrt(Eigen::NumTraits<S>::epsilon()))) {
    c = S(1) / S(12) + theta2 / S(720);
  } else {
    const S theta = sqrt(theta2);
    c = S(1) / theta2 - (S(1) + cos(theta)) / (S(2) * theta * sin(theta));
  }
  return Eigen::Matrix<S, 3, 3>::Identity() + S(0.5) * K + c * K * K;
}

/// @brief Exponential map of SE(3) for a twist \f$\xi = [\rho; \phi]\f$: \f$(\exp\phi,\ V(\phi)\rho)\f$.
/// @param xi the 6-D twist [linear; angular].
/// @return the rigid transform \f$\exp(\xi^\wedge)\f$.
template <typename Derived>
Transform3<typename Derived::Scalar> expSE3(const Eigen::MatrixBase<Derived>& xi) {
  using S = typename Derived::Scalar;
  const Eigen::Matrix<S, 3, 1> rho = xi.template head<3>();
  const Eigen::Matrix<S, 3, 1> phi = xi.template tail<3>();
  Transform3<S> T = Transform3<S>::Identity();
  T.linear() = expSO3(phi);
  T.translation() = leftJacobianSO3(phi) * rho;
  return T;
}

/// @brief Logarithm of SE(3): the twist \f$\xi = [V^{-1}(\phi)t;\ \phi]\f$ with \f$\exp(\xi^\wedge) = T\f$.
/// @param T a rigid transform.
/// @return the 6-D twist [linear; angular].
template <typename Scalar>
Vector6<Scalar> logSE3(const Transform3<Scalar>& T) {
  const Eigen::Matrix<Scalar, 3, 1> phi = logSO3(T.linear());
  Vector6<Scalar> xi;
  xi.template head<3>() = leftJacobianSO3(phi).inverse() * T.translation();
  xi.template tail<3>() = phi;
  return xi;
}

/// @brief The 6-D pose error of a pose T against a target: \f$e = [R_g^\top(p - p_g);\ \log(R_g^\top R)]\f$.
///
/// This is \f$\log(T_g^{-1}T)\f$ written as [translation; angle-axis]: the translation part is the plain
/// relative translation (not \f$V^{-1}t\f$), so each component has a direct physical meaning and can be
/// weighted separately (position-only goals set the angular weights to zero).
/// @note Used for the Cartesian goals of Eq. (3) and the closed-chain constraint of Eq. (2) of the paper.
/// @param T_target the target pose \f$T_g\f$ (world frame).
/// @param T the current pose (world frame).
/// @return the error [translation (target frame); rotation vector].
template <typename Scalar>
Vector6<Scalar> poseError(const Transform3<Scalar>& T_target, const Transform3<Scalar>& T) {
  Vector6<Scalar> e;
  e.template head<3>() = T_target.linear().transpose() * (T.translation() - T_target.translation());
  e.template tail<3>() = logSO3((T_target.linear().transpose() * T.linear()).eval());
  return e;
}

/// @brief Jacobian of poseError() with respect to a world-frame twist of T.
///
/// With \f$T \leftarrow T + (v, \omega)\,dt\f$, i.e. \f$p' = p + v\,dt\f$ and \f$R' = \exp([\omega]_\times dt)R\f$
/// (exactly what the rows of a geometric Jacobian describe), this is
/// \f$\partial e / \partial[v;\omega] = \mathrm{blkdiag}(R_g^\top,\ J_r^{-1}(e_\omega) R^\top)\f$.
/// Multiply it by a link's geometric Jacobian to get \f$\partial e/\partial q\f$.
/// @param T_target the target pose \f$T_g\f$.
/// @param T the current pose.
/// @return the 6x6 Jacobian \f$J_{e,\xi}\f$.
template <typename Scalar>
Eigen::Matrix<Scalar, 6, 6> poseErrorJacobian(const Transform3<Scalar>& T_target, const Transform3<Scalar>& T) {
  const Eigen::Matrix<Scalar, 3, 1> e_rot = logSO3((T_target.linear().transpose() * T.linear()).eval());
  Eigen::Matrix<Scalar, 6, 6> J = Eigen::Matrix<Scalar, 6, 6>::Zero();
  J.template topLeftCorner<3, 3>() = T_target.linear().transpose();
  J.template bottomRightCorner<3, 3>() = rightJacobianInverseSO3(e_rot) * T.linear().transpose();
  return J;
}

}  // namespace vkc
