/// @file
/// @brief Geometric Jacobians of points on links, templated on the scalar type.
#pragma once

#include "vkc/kinematics/forward_kinematics.hpp"

namespace vkc {

/// @brief The 6 x nq geometric Jacobian of a point on a link (world axes).
///
/// Rows 0-2 are the linear velocity of the point, rows 3-5 the angular velocity of the link, both in world
/// axes: \f$[\dot p; \omega] = J\dot q\f$. For a revolute joint with world axis \f$\omega_j\f$ through
/// \f$o_j\f$ the column is \f$[\omega_j \times (p - o_j);\ \omega_j]\f$, for a prismatic joint \f$[a_j; 0]\f$;
/// joints not between the link and the root give zero columns. Call forwardKinematics() on the same q first.
/// @note Linearizes the forward kinematics in Eqs. (2), (3), (6) and (7) of the paper.
/// @param model the kinematic model.
/// @param data its workspace, filled by forwardKinematics().
/// @param link_index the link that carries the point.
/// @param point_in_link the point in the link's frame (the link origin for zero).
/// @param J output, 6 x nq (overwritten).
/// @throws vkc::InvalidArgument if J has the wrong size or the link index is out of range.
template <typename Scalar>
void linkJacobian(const ModelTpl<Scalar>& model, const DataTpl<Scalar>& data, int link_index,
                  const typename ModelTpl<Scalar>::Vector3& point_in_link,
                  Eigen::Ref<typename ModelTpl<Scalar>::Matrix6X> J) {
  check(J.cols() == model.nq(), "linkJacobian: J has ", J.cols(), " columns, expected nq = ", model.nq());
  const Eigen::Matrix<Scalar, 3, 1> p = linkPose(model, data, link_index) * point_in_link;
  J.setZero();
  const auto& kin = model.jointKinematics();
  for (int k = link_index; k > 0; k = kin[k - 1].parent) {
    const int j = k - 1;
    const int qi = kin[j].q_index;
    if (qi < 0) continue;
    const Transform3<Scalar>& F = data.joint_frames[j];
    const Eigen::Matrix<Scalar, 3, 1> a = data.link_poses[kin[j].parent].linear() * kin[j].Ra;  // = F.linear() * axis
    if (kin[j].type == JointType::Prismatic) {
      J.template block<3, 1>(0, qi) = a;
    } else {
      J.template block<3, 1>(0, qi) = a.cross(p - F.translation());
      J.template block<3, 1>(3, qi) = a;
    }
  }
}

/// @brief The 3 x nq position Jacobian of a point on a link (rows 0-2 of linkJacobian()).
/// @note Used to linearize the signed distances of Eqs. (6) and (7) of the paper at witness points.
/// @param model the kinematic model.
/// @param data its workspace, filled by forwardKinematics().
/// @param link_index the link that carries the point.
/// @param point_in_link the point in the link's frame.
/// @param J output, 3 x nq (overwritten).
/// @throws vkc::InvalidArgument if J has the wrong size or the link index is out of range.
template <typename Scalar>
void linkPositionJacobian(const ModelTpl<Scalar>& model, const DataTpl<Scalar>& data, int link_index,
                          const typename ModelTpl<Scalar>::Vector3& point_in_link,
                          Eigen::Ref<typename ModelTpl<Scalar>::Matrix3X> J) {
  check(J.cols() == model.nq(), "linkPositionJacobian: J has ", J.cols(), " columns, expected nq = ", model.nq());
  const Eigen::Matrix<Scalar, 3, 1> p = linkPose(model, data, link_index) * point_in_link;
  J.setZero();
  const auto& kin = model.jointKinematics();
  for (int k = link_index; k > 0; k = kin[k - 1].parent) {
    const int j = k - 1;
    const int qi = kin[j].q_index;
    if (qi < 0) continue;
    const Transform3<Scalar>& F = data.joint_frames[j];
    const Eigen::Matrix<Scalar, 3, 1> a = data.link_poses[kin[j].parent].linear() * kin[j].Ra;  // = F.linear() * axis
    if (kin[j].type == JointType::Prismatic) {
      J.col(qi) = a;
    } else {
      J.col(qi) = a.cross(p - F.translation());
    }
  }
}

/// @brief Convenience overload returning the 6 x nq geometric Jacobian of a link's origin.
/// @param model the kinematic model.
/// @param data its workspace, filled by forwardKinematics().
/// @param link_index the link.
/// @return the Jacobian [linear; angular] in world axes.
template <typename Scalar>
Eigen::Matrix<Scalar, 6, Eigen::Dynamic> linkJacobian(const ModelTpl<Scalar>& model, const DataTpl<Scalar>& data,
                                                      int link_index) {
  Eigen::Matrix<Scalar, 6, Eigen::Dynamic> J(6, model.nq());
  const typename ModelTpl<Scalar>::Vector3 origin = ModelTpl<Scalar>::Vector3::Zero();
  linkJacobian(model, data, link_index, origin, J);
  return J;
}

}  // namespace vkc
