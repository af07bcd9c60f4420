/// @file
/// @brief Internals of the graph operations: joint reversal and path walking on lists of JointSpec.
#pragma once

#include <string>
#include <unordered_map>
#include <unordered_set>
#include <vector>

#include "vkc/core/exceptions.hpp"
#include "vkc/model/model.hpp"

namespace vkc::detail {

/// The reversed joint: parent and child swapped, origin' = B^-1, axis' = -axis, post' = A^-1; same name,
/// type, value and limits.
inline JointSpec reversedJoint(const JointSpec& js) {
  JointSpec r = js;
  r.parent = js.child;
  r.child = js.parent;
  r.origin = js.post.inverse();
  r.axis = -js.axis;
  r.post = js.origin.inverse();
  return r;
}

/// Map child link name -> index of its parent joint in `joints`.
inline std::unordered_map<std::string, int> parentJointMap(const std::vector<JointSpec>& joints) {
  std::unordered_map<std::string, int> m;
  for (int j = 0; j < static_cast<int>(joints.size()); ++j) m[joints[j].child] = j;
  return m;
}

/// Indices (into `joints`) of the joints on the path from link `from` up to its ancestor `to`, from `from` upwards.
inline std::vector<int> pathUp(const std::vector<JointSpec>& joints, const std::string& from, const std::string& to) {
  const auto parent_joint = parentJointMap(joints);
  std::vector<int> path;
  std::string cur = from;
  while (cur != to) {
    auto it = parent_joint.find(cur);
    check(it != parent_joint.end(), "graph: link '", to, "' is not an ancestor of link '", from, "'");
    path.push_back(it->second);
    cur = joints[it->second].parent;
    check(path.size() <= joints.size(), "graph: cycle found while walking up from link '", from, "'");
  }
  return path;
}

/// Reverse, in place, every joint on the path from link `from` up to its ancestor `to`: afterwards `from` is the
/// top of that part of the tree and `to` hangs below it. No link frame moves.
inline void reversePathInPlace(std::vector<JointSpec>& joints, const std::string& from, const std::string& to) {
  for (int j : pathUp(joints, from, to)) joints[j] = reversedJoint(joints[j]);
}

/// Names of `link` and of every link below it in `model` (the subtree rooted at `link`).
inline std::unordered_set<std::string> subtreeLinks(const Model& model, int link) {
  std::unordered_set<std::string> out;
  std::vector<int> stack{link};
  while (!stack.empty()) {
    const int l = stack.back();
    stack.pop_back();
    out.insert(model.link(l).name);
    for (int c : model.childLinks(l)) stack.push_back(c);
  }
  return out;
}

/// Index of the joint named `name` in `joints`, or -1.
inline int findJoint(const std::vector<JointSpec>& joints, const std::string& name) {
  for (int j = 0; j < static_cast<int>(joints.size()); ++j)
    if (joints[j].name == name) return j;
  return -1;
}

}  // namespace vkc::detail
