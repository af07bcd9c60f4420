/// @file
/// @brief Forward kinematics of every link, templated on the scalar type.
#pragma once

#include <algorithm>
#include <cmath>
#include <vector>
#include <type_traits>

#include "vkc/kinematics/detail/sincos.hpp"

#include "vkc/model/data.hpp"
#include "vkc/model/model.hpp"

namespace vkc {

/// @brief The motion part \f$\mathrm{Motion}(\text{axis}, q)\f$ of a joint transform.
/// @param type joint type (fixed gives the identity).
/// @param axis unit axis in the joint frame.
/// @param q joint value (rad or m).
/// @return rotation about the axis by q, or translation along it by q.
template <typename Scalar>
Transform3<Scalar> jointMotion(JointType type, const Eigen::Matrix<Scalar, 3, 1>& axis, const Scalar& q) {
  Transform3<Scalar> M = Transform3<Scalar>::Identity();
  switch (type) {
    case JointType::Fixed:
      break;
    case JointType::Revolute:
    case JointType::Continuous: {
      using std::cos;
      using std::sin;
      const Scalar s = sin(q), c = cos(q), v = Scalar(1) - c;
      const Scalar x = axis.x(), y = axis.y(), z = axis.z();
      M.linear() << c + x * x * v, x * y * v - z * s, x * z * v + y * s,  //
          y * x * v + z * s, c + y * y * v, y * z * v - x * s,            //
          z * x * v - y * s, z * y * v + x * s, c + z * z * v;
      break;
    }
    case JointType::Prismatic:
      M.translation() = axis * q;
      break;
  }
  return M;
}

namespace detail {

/// Joint j of forwardKinematics(): its frame and its child link's pose from its parent link's pose (and data.q).
template <typename Scalar>
void forwardKinematicsJoint(const ModelTpl<Scalar>& model, DataTpl<Scalar>& data, int j) {
  // Packed loop: the local rotation L = R_A Motion_R(q) from precomputed R_A, R_A K, R_A K^2 (Rodrigues), then
  // F = P [L t; 0 1] as combinations of the parent's 4-vector columns (vectorizes well); no 4x4 products and no
  // identity post-transforms.
  const auto& kin = model.jointKinematics();
  const JointKinematics<Scalar>& k = kin[j];
  const auto& P = data.link_poses[k.parent].matrix();
  auto& F = data.joint_frames[j].matrix();
  Eigen::Matrix<Scalar, 3, 3> L;
  Eigen::Matrix<Scalar, 3, 1> t = k.p;
  if (k.q_index < 0) {
    L = k.R;
  } else if (k.type == JointType::Prismatic) {
    L = k.R;
    t += k.Ra * Scalar(data.q[k.q_index]);
  } else {
    using std::cos;
    using std::sin;
    const Scalar qj = data.q[k.q_index];
    Scalar s, c;
    if constexpr (std::is_same_v<Scalar, double>) {
      detail::fastSinCos(qj, s, c);
    } else {
      s = sin(qj);
      c = cos(qj);
    }
    L = k.R + s * k.RK + (Scalar(1) - c) * k.RK2;
  }
  for (int col = 0; col < 3; ++col) F.col(col) = P.col(0) * L(0, col) + P.col(1) * L(1, col) + P.col(2) * L(2, col);
  F.col(3) = P.col(0) * t(0) + P.col(1) * t(1) + P.col(2) * t(2) + P.col(3);
  if (k.has_post) {
    data.link_poses[j + 1] = data.joint_frames[j] * model.jointPost(j);
  } else {
    data.link_poses[j + 1] = data.joint_frames[j];
  }
}

// The argument checks of forwardKinematics() and forwardKinematicsPath() (`who` names the caller).
template <typename Scalar>
void checkFkArguments(const ModelTpl<Scalar>& model, const DataTpl<Scalar>& data, Eigen::Index q_size,
                      const char* who) {
  check(q_size == model.nq(), who, ": q has size ", q_size, ", expected nq = ", model.nq(), " for model '",
        model.name(), "'");
  check(static_cast<int>(data.link_poses.size()) == model.nlinks(), who, ": data was made for another model (",
        data.link_poses.size(), " links, model '", model.name(), "' has ", model.nlinks(), ")");
}

}  // namespace detail

/// @brief Forward kinematics: the world pose of every link (and every joint frame) at configuration q.
///
/// Link 0 (the root) is at the identity; every other link is
/// \f$T_{w,i} = T_{w,parent(i)}\, A_j\, \mathrm{Motion}(\text{axis}_j, q_j)\, B_j\f$ with j its parent joint.
/// Results go to `data.link_poses` and `data.joint_frames`; read them with linkPose().
/// @note This is the chain's forward kinematics \f$f_{fk}\f$ used by Eqs. (2), (3), (6) and (7) of the paper.
/// @param model the kinematic model.
/// @param data workspace of the same model (written).
/// @param q configuration of size `model.nq()`.
/// @throws vkc::InvalidArgument if q has the wrong size.
template <typename Scalar, typename Derived>
void forwardKinematics(const ModelTpl<Scalar>& model, DataTpl<Scalar>& data, const Eigen::MatrixBase<Derived>& q) {
  detail::checkFkArguments(model, data, q.size(), "forwardKinematics");
  data.q = q.template cast<Scalar>();
  data.link_poses[0].setIdentity();
  const int nj = static_cast<int>(model.jointKinematics().size());
  for (int j = 0; j < nj; ++j) detail::forwardKinematicsJoint(model, data, j);
}

/// @brief Forward kinematics of the joints on the way from the root to one link only (see forwardKinematics()):
///   the poses of that link and of its ancestors (and their joint frames), bit for bit those of
///   forwardKinematics(); the other links' poses are left as they were.
/// @param model the kinematic model.
/// @param data workspace of the same model (written: q and the path's poses).
/// @param q configuration of size `model.nq()`.
/// @param path the joint indices from the root to the link, ascending (jointPath()).
/// @throws vkc::InvalidArgument if q has the wrong size or a path entry is not a joint index.
template <typename Scalar, typename Derived>
void forwardKinematicsPath(const ModelTpl<Scalar>& model, DataTpl<Scalar>& data, const Eigen::MatrixBase<Derived>& q,
                           const std::vector<int>& path) {
  detail::checkFkArguments(model, data, q.size(), "forwardKinematicsPath");
  const int nj = static_cast<int>(model.jointKinematics().size());
  for (int j : path)
    check(j >= 0 && j < nj, "forwardKinematicsPath: joint index ", j, " in the path is out of range [0, ", nj,
          ") for model '", model.name(), "'");
  data.q = q.template cast<Scalar>();
  data.link_poses[0].setIdentity();
  for (int j : path) detail::forwardKinematicsJoint(model, data, j);
}

/// @brief The joints on the way from the root to a link, ascending (the argument of forwardKinematicsPath()).
/// @param model the kinematic model.
/// @param link_index the link.
/// @return the indices of the joints whose child links are the link and its ancestors, root first.
/// @throws vkc::InvalidArgument if the link index is out of range.
template <typename Scalar>
std::vector<int> jointPath(const ModelTpl<Scalar>& model, int link_index) {
  check(link_index >= 0 && link_index < model.nlinks(), "jointPath: link index ", link_index, " out of range [0, ",
        model.nlinks(), ") for model '", model.name(), "'");
  std::vector<int> path;
  for (int k = link_index; k > 0; k = model.jointKinematics()[k - 1].parent) path.push_back(k - 1);
  std::reverse(path.begin(), path.end());
  return path;
}

/// @brief World pose of a link after forwardKinematics().
/// @param model the kinematic model.
/// @param data its workspace, filled by forwardKinematics().
/// @param link_index the link.
/// @return the link frame's pose in the world.
template <typename Scalar>
const Transform3<Scalar>& linkPose(const ModelTpl<Scalar>& model, const DataTpl<Scalar>& data, int link_index) {
  check(link_index >= 0 && link_index < model.nlinks(), "linkPose: link index ", link_index, " out of range [0, ",
        model.nlinks(), ") for model '", model.name(), "'");
  return data.link_poses[link_index];
}

}  // namespace vkc
