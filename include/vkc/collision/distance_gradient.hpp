/// @file
/// @brief Gradient of a pair's signed distance with respect to q, from point Jacobians at the witness points.
#pragma once

#include "vkc/collision/collision_scene.hpp"
#include "vkc/kinematics/jacobian.hpp"

namespace vkc {

/// @brief The 1 x nq gradient of a contact's signed distance: \f$\nabla_q d = -n^\top J_A(p_A) + n^\top J_B(p_B)\f$.
///
/// With it the distance is linearized as
/// \f$d(q) \approx d_0 - n^\top J_A(p_A)(q - q_0) + n^\top J_B(p_B)(q - q_0)\f$, where \f$J_X\f$ is the 3 x nq
/// position Jacobian of the witness point (rigidly attached to its link), n the unit normal from A to B, and the
/// B term is zero for a static obstacle. Exact for the separated case wherever the closest points are unique;
/// for penetration, the gradient of the depth along the contact normal. Both witness points lie on one line along
/// n, so the choice of point on that line does not change the result.
/// @note Linearizes the signed distances of Eqs. (6) (link–obstacle) and (7) (link–link) of the paper, as in
///   TrajOpt (Schulman et al., IJRR 2014).
/// @param model the model the scene was built for.
/// @param data its workspace at the state the contact was computed at (after forwardKinematics()).
/// @param contact the contact (its link-frame points local_a / local_b are used).
/// @param out the gradient row (1 x nq), overwritten; may be a row of a larger matrix.
/// @throws vkc::InvalidArgument if out does not have nq columns or the contact's links are out of range.
inline void distanceGradient(const Model& model, const Data& data, const Contact& contact,
                             Eigen::Ref<Eigen::RowVectorXd, 0, Eigen::InnerStride<>> out) {
  check(out.size() == model.nq(), "distanceGradient: output has ", out.size(), " entries, expected nq = ", model.nq());
  check(contact.link_a >= 0 && contact.link_a < model.nlinks(), "distanceGradient: contact link_a ", contact.link_a,
        " out of range [0, ", model.nlinks(), ")");
  Eigen::Matrix3Xd J(3, model.nq());
  linkPositionJacobian(model, data, contact.link_a, contact.local_a, J);
  out = -contact.normal.transpose() * J;
  if (contact.link_b >= 0) {
    check(contact.link_b < model.nlinks(), "distanceGradient: contact link_b ", contact.link_b, " out of range [0, ",
          model.nlinks(), ")");
    linkPositionJacobian(model, data, contact.link_b, contact.local_b, J);
    out += contact.normal.transpose() * J;
  }
}

/// @brief Convenience overload returning the gradient as a new row vector.
/// @param model the model the scene was built for.
/// @param data its workspace at the contact's state.
/// @param contact the contact.
/// @return the 1 x nq gradient.
inline Eigen::RowVectorXd distanceGradient(const Model& model, const Data& data, const Contact& contact) {
  Eigen::RowVectorXd g(model.nq());
  distanceGradient(model, data, contact, g);
  return g;
}

}  // namespace vkc
