/// @file
/// @brief DataTpl: the per-call results and workspace of the kinematics algorithms, allocated once per model.
#pragma once

#include <vector>

#include "vkc/model/model.hpp"

namespace vkc {

/// @brief Results and workspace for one ModelTpl: world pose of every link and of every joint frame.
///
/// Create one Data per Model (and per thread) and reuse it: algorithms never allocate in it after
/// construction. It is only meaningful for the model it was made for, after forwardKinematics().
/// @tparam Scalar the model's scalar type.
template <typename Scalar>
struct DataTpl {
  /// Rigid transform with this scalar.
  using Transform = Transform3<Scalar>;
  /// Dynamic vector with this scalar.
  using VectorX = Eigen::Matrix<Scalar, Eigen::Dynamic, 1>;

  /// @brief Allocate the workspace for a model.
  /// @param model the model this data belongs to.
  explicit DataTpl(const ModelTpl<Scalar>& model)
      : link_poses(model.nlinks(), Transform::Identity()),
        joint_frames(model.njoints(), Transform::Identity()),
        q(VectorX::Zero(model.nq())) {}

  /// World pose of every link (link frame to world), filled by forwardKinematics().
  std::vector<Transform, Eigen::aligned_allocator<Transform>> link_poses;
  /// World pose of every joint's frame after its motion, \f$T_{w,parent} A\,\mathrm{Motion}(q)\f$; the
  /// joint axis is expressed in it. Filled by forwardKinematics(), read by the Jacobians.
  std::vector<Transform, Eigen::aligned_allocator<Transform>> joint_frames;
  /// The configuration of the last forwardKinematics() call.
  VectorX q;
};

/// @brief The workspace in double precision.
using Data = DataTpl<double>;

}  // namespace vkc
