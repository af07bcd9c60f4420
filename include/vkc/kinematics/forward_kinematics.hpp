/// @file
/// @brief Forward kinematics of every link, templated on the scalar type.
#pragma once

#include <cmath>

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
  check(q.size() == model.nq(), "forwardKinematics: q has size ", q.size(), ", expected nq = ", model.nq(),
        " for model '", model.name(), "'");
  check(static_cast<int>(data.link_poses.size()) == model.nlinks(),
        "forwardKinematics: data was made for another model (", data.link_poses.size(), " links, model '",
        model.name(), "' has ", model.nlinks(), ")");
  data.q = q.template cast<Scalar>();
  data.link_poses[0].setIdentity();
  const int nj = model.njoints();
  for (int j = 0; j < nj; ++j) {
    const int child = j + 1;
    const int parent = model.parentLink(child);
    const int qi = model.jointQIndex(j);
    Transform3<Scalar>& F = data.joint_frames[j];
    F = data.link_poses[parent] * model.jointOrigin(j);
    if (qi >= 0) F = F * jointMotion(model.jointType(j), model.jointAxis(j), Scalar(data.q[qi]));
    if (model.jointHasPost(j)) {
      data.link_poses[child] = F * model.jointPost(j);
    } else {
      data.link_poses[child] = F;
    }
  }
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
