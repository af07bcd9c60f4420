/// @file
/// @brief Kinematic inversion (reroot) of a model, and moving configurations between models by joint name.
///
/// @note Implements step b) "Kinematic Inversion" of Sec. III-A of the paper.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "vkc/core/exceptions.hpp"
#include "vkc/graph/detail/tree_edit.hpp"
#include "vkc/model/model.hpp"

namespace vkc {

/// @brief The joint with parent and child swapped, so that it transforms the old parent from the old child.
///
/// A joint \f$T_{pc}(q) = A\,\mathrm{Motion}(a, q)\,B\f$ becomes
/// \f$T_{cp}(q) = B^{-1}\,\mathrm{Motion}(-a, q)\,A^{-1} = T_{pc}(q)^{-1}\f$: origin' = \f$B^{-1}\f$,
/// axis' = \f$-a\f$, post' = \f$A^{-1}\f$. Name, type, joint value and limits stay the same, so no link frame
/// moves and reversing twice gives the original joint back (to rounding).
/// @param joint the joint description.
/// @return the reversed joint description.
inline JointSpec reverseJoint(const JointSpec& joint) { return detail::reversedJoint(joint); }

/// @brief Kinematic inversion: the same mechanism with `new_root` as the root link.
///
/// Every joint on the path from `new_root` to the old root is reversed with reverseJoint(); all other joints
/// (side branches) keep their parent. Link frames and geometry do not move relative to each other: for every
/// q (mapped by joint name) the pose of link i relative to link k is the same in both models. Joint names,
/// values and limits are kept, so `qIndex(name)` still finds each joint; the ORDER of q may change (the new
/// model is sorted topologically from its new root): use qMap() or transferConfiguration() to move a q.
/// The world pose of the new root becomes the identity (it is the new root).
/// @note Implements the kinematic inversion of Sec. III-A b) of the paper (architecture.md: "Kinematic
///   inversion without moving any link frame").
/// @param model the model (not modified).
/// @param new_root index of the link that becomes the root.
/// @return the rerooted model (same name, same links, reversed joints on the path).
/// @throws vkc::InvalidArgument if the index is out of range.
inline Model reroot(const Model& model, int new_root) {
  check(new_root >= 0 && new_root < model.nlinks(), "reroot: link index ", new_root, " out of range [0, ",
        model.nlinks(), ") for model '", model.name(), "'");
  std::vector<JointSpec> joints = model.joints();
  detail::reversePathInPlace(joints, model.link(new_root).name, model.link(model.rootLink()).name);
  return Model(model.name(), model.links(), std::move(joints));
}

/// @brief Kinematic inversion by link name (see reroot(const Model&, int)).
/// @param model the model (not modified).
/// @param new_root name of the link that becomes the root.
/// @return the rerooted model.
/// @throws vkc::InvalidArgument naming the link if the model has no link of that name.
inline Model reroot(const Model& model, const std::string& new_root) {
  check(model.hasLink(new_root), "reroot: model '", model.name(), "' has no link named '", new_root, "'");
  return reroot(model, model.linkIndex(new_root));
}

/// @brief For every entry of `to`'s q, the index of the same-named joint in `from`'s q (or -1 if `from` has none).
///
/// Graph operations keep joint names, so this is how a configuration follows a model through reroot(),
/// addVirtualBase(), attach() and detach().
/// @param from the model the configuration is given for.
/// @param to the model the configuration is wanted for.
/// @return a vector of size `to.nq()`: `q_to[i] = q_from[map[i]]` where `map[i] >= 0`.
inline std::vector<int> qMap(const Model& from, const Model& to) {
  std::vector<int> map(to.nq(), -1);
  for (int i = 0; i < to.nq(); ++i) {
    const std::string& name = to.joint(to.qJoint(i)).name;
    if (from.hasJoint(name) && from.jointQIndex(from.jointIndex(name)) >= 0)
      map[i] = from.jointQIndex(from.jointIndex(name));
  }
  return map;
}

/// @brief Move a configuration to another model by joint name.
/// @param from the model `q_from` belongs to.
/// @param q_from a configuration of `from` (size `from.nq()`).
/// @param to the target model.
/// @param q_default values for the joints of `to` that `from` does not have (size `to.nq()`).
/// @return the configuration of `to`: same-named joints copied from `q_from`, the others from `q_default`.
/// @throws vkc::InvalidArgument if a size is wrong.
template <typename D1, typename D2>
Eigen::VectorXd transferConfiguration(const Model& from, const Eigen::MatrixBase<D1>& q_from, const Model& to,
                                      const Eigen::MatrixBase<D2>& q_default) {
  from.checkConfiguration(q_from, "transferConfiguration: q_from");
  check(q_default.size() == to.nq(), "transferConfiguration: q_default has size ", q_default.size(),
        ", expected nq = ", to.nq(), " of model '", to.name(), "'");
  Eigen::VectorXd q = q_default;
  const std::vector<int> map = qMap(from, to);
  for (int i = 0; i < to.nq(); ++i)
    if (map[i] >= 0) q[i] = q_from[map[i]];
  return q;
}

/// @brief Move a configuration to another model by joint name; joints `from` lacks take their neutral value.
/// @param from the model `q_from` belongs to.
/// @param q_from a configuration of `from`.
/// @param to the target model.
/// @return the configuration of `to`.
template <typename D1>
Eigen::VectorXd transferConfiguration(const Model& from, const Eigen::MatrixBase<D1>& q_from, const Model& to) {
  return transferConfiguration(from, q_from, to, to.neutralConfiguration());
}

}  // namespace vkc
