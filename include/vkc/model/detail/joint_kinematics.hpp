// Internal: the per-joint numbers forward kinematics needs, precomputed and packed by ModelTpl.
#pragma once

#include <Eigen/Core>

namespace vkc {
enum class JointType;
}

namespace vkc::detail {

/// Packed kinematics of one joint, in the model's scalar. With \f$R_A, p_A\f$ the joint origin and
/// \f$K = [a]_\times\f$ the unit axis, the local transform before the post-transform is
/// revolute: \f$(R_A + \sin q\, R_A K + (1-\cos q)\, R_A K^2,\ p_A)\f$, prismatic: \f$(R_A,\ p_A + q R_A a)\f$.
template <typename Scalar>
struct JointKinematics {
  Eigen::Matrix<Scalar, 3, 3> R;    // origin rotation R_A
  Eigen::Matrix<Scalar, 3, 3> RK;   // R_A K
  Eigen::Matrix<Scalar, 3, 3> RK2;  // R_A K^2
  Eigen::Matrix<Scalar, 3, 1> p;    // origin translation p_A
  Eigen::Matrix<Scalar, 3, 1> Ra;   // R_A a (the axis in the parent link frame)
  int parent = 0;                   // parent link index
  int q_index = -1;                 // index in q, -1 for fixed joints
  JointType type{};                 // joint type
  bool has_post = false;            // post-transform B is not the identity
};

}  // namespace vkc::detail
