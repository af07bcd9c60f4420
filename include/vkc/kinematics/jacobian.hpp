/// @file
/// @brief Geometric Jacobians of points on links, templated on the scalar type.
#pragma once

#include "vkc/kinematics/forward_kinematics.hpp"

namespace vkc {

namespace detail {

/// Visit every movable joint between a link and the root: visit(q index, world axis, is prismatic, joint origin).
template <typename Scalar, typename Visit>
void visitJointColumns(const ModelTpl<Scalar>& model, const DataTpl<Scalar>& data, int link_index, Visit&& visit) {
  const auto& kin = model.jointKinematics();
  for (int k = link_index; k > 0; k = kin[k - 1].parent) {
    const int j = k - 1;
    const int qi = kin[j].q_index;
    if (qi < 0) continue;
    const Eigen::Matrix<Scalar, 3, 1> a = data.link_poses[kin[j].parent].linear() * kin[j].Ra;  // = F.linear() * axis
    visit(qi, a, kin[j].type == JointType::Prismatic, data.joint_frames[j].translation());
  }
}

}  // namespace detail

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
  detail::visitJointColumns(model, data, link_index, [&](int qi, const auto& a, bool prismatic, const auto& o) {
    if (prismatic) {
      J.template block<3, 1>(0, qi) = a;
    } else {
      J.template block<3, 1>(0, qi) = a.cross(p - o);
      J.template block<3, 1>(3, qi) = a;
    }
  });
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
  detail::visitJointColumns(model, data, link_index, [&](int qi, const auto& a, bool prismatic, const auto& o) {
    J.col(qi) = prismatic ? Eigen::Matrix<Scalar, 3, 1>(a) : Eigen::Matrix<Scalar, 3, 1>(a.cross(p - o));
  });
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
