/// @file
/// @brief The kinematic model: links and joints as flat arrays in topological order (Model / Data split).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>
#include <limits>
#include <string>
#include <unordered_map>
#include <vector>

#include "vkc/core/detail/normalize.hpp"
#include "vkc/core/exceptions.hpp"
#include "vkc/core/se3.hpp"
#include "vkc/model/detail/joint_kinematics.hpp"
#include "vkc/model/geometry.hpp"

namespace vkc {

/// @brief Joint types vkc plans with (URDF floating and planar joints are refused by the loader).
enum class JointType {
  Fixed,       ///< no motion; contributes no entry to q
  Revolute,    ///< rotation about `axis` by q radians, within position limits
  Continuous,  ///< rotation about `axis` without position limits
  Prismatic    ///< translation along `axis` by q metres, within position limits
};

/// @brief Name of a joint type, for messages and pictures.
/// @param type the joint type.
/// @return "fixed", "revolute", "continuous" or "prismatic".
inline const char* toString(JointType type) {
  switch (type) {
    case JointType::Fixed: return "fixed";
    case JointType::Revolute: return "revolute";
    case JointType::Continuous: return "continuous";
    case JointType::Prismatic: return "prismatic";
  }
  return "unknown";
}

/// @brief Position, velocity and effort limits of a joint (SI units; infinities mean "unlimited").
struct JointLimits {
  double lower = -std::numeric_limits<double>::infinity();    ///< lower position limit (rad or m)
  double upper = std::numeric_limits<double>::infinity();     ///< upper position limit (rad or m)
  double velocity = std::numeric_limits<double>::infinity();  ///< velocity limit (rad/s or m/s), > 0
  double effort = std::numeric_limits<double>::infinity();    ///< effort limit (N m or N), kept for reference
};

/// @brief Description of a joint, used to build a Model (always in double precision).
///
/// The transform from the parent link frame to the child link frame is
/// \f$T_{pc}(q) = A \cdot \mathrm{Motion}(\text{axis}, q) \cdot B\f$ with A = `origin` and B = `post`.
/// URDF joints have B = identity; reversing a joint (kinematic inversion) gives
/// \f$B^{-1}\cdot\mathrm{Motion}(-\text{axis}, q)\cdot A^{-1}\f$.
struct JointSpec {
  std::string name;                                        ///< unique joint name
  JointType type = JointType::Fixed;                       ///< joint type
  std::string parent;                                      ///< parent link name
  std::string child;                                       ///< child link name
  Eigen::Isometry3d origin = Eigen::Isometry3d::Identity(); ///< A: parent link frame to joint frame
  Eigen::Vector3d axis = Eigen::Vector3d::UnitX();          ///< motion axis in the joint frame (normalized on build)
  Eigen::Isometry3d post = Eigen::Isometry3d::Identity();   ///< B: joint frame (after motion) to child link frame
  JointLimits limits;                                      ///< limits (position limits ignored for fixed/continuous)
};

/// @brief Description of a link: a name and its collision and visual geometry.
struct LinkSpec {
  std::string name;                ///< unique link name
  std::vector<Geometry> collision; ///< collision geometry in the link frame (what planning uses)
  std::vector<Geometry> visual;    ///< visual geometry in the link frame (for pictures)
};

/// @brief A kinematic tree: links and joints in topological order, immutable once built.
///
/// Link 0 is the root; the parent of link i comes before i. Joint j is the parent joint of link j + 1, so
/// there are `nlinks() - 1` joints. Movable joints (revolute, continuous, prismatic) own one entry of the
/// configuration vector q each, numbered in joint order. Algorithms (forwardKinematics(), linkJacobian(), ...)
/// are free functions that read a Model and write into a DataTpl.
///
/// Construct from link and joint descriptions in any order; the constructor validates them (unique names,
/// one root, a tree, finite numbers, non-zero axes, ordered limits) and throws vkc::InvalidArgument naming
/// the offending link or joint. Graph operations (reroot, attach, ...) return new models.
/// @tparam Scalar the scalar type of the kinematic quantities (double, float, Eigen::AutoDiffScalar).
template <typename Scalar>
class ModelTpl {
 public:
  /// Rigid transform with this model's scalar.
  using Transform = Transform3<Scalar>;
  /// 3-vector with this model's scalar.
  using Vector3 = Eigen::Matrix<Scalar, 3, 1>;
  /// Dynamic vector with this model's scalar.
  using VectorX = Eigen::Matrix<Scalar, Eigen::Dynamic, 1>;
  /// 6 x nq matrix (geometric Jacobian) with this model's scalar.
  using Matrix6X = Eigen::Matrix<Scalar, 6, Eigen::Dynamic>;
  /// 3 x nq matrix (position Jacobian) with this model's scalar.
  using Matrix3X = Eigen::Matrix<Scalar, 3, Eigen::Dynamic>;

  /// @brief An empty model with one link named "world" and no joints.
  ModelTpl() : ModelTpl("empty", {LinkSpec{"world", {}, {}}}, {}) {}

  /// @brief Build and validate a model.
  /// @param name the model's name (the URDF robot name).
  /// @param links every link, in any order.
  /// @param joints every joint, in any order; each names existing parent and child links.
  /// @throws vkc::InvalidArgument for duplicate or unknown names, no or several roots, a link with two parents,
  ///   a cycle, non-finite numbers, NaN limits, a negative effort limit, a velocity limit <= 0 on a movable
  ///   joint, an exactly zero axis on a movable joint, or lower > upper.
  ModelTpl(std::string name, std::vector<LinkSpec> links, std::vector<JointSpec> joints) : name_(std::move(name)) {
    build(std::move(links), std::move(joints));
  }

  /// @brief The same model with another scalar type (e.g. float or an AutoDiff scalar).
  /// @tparam NewScalar the new scalar type.
  /// @return the converted model.
  template <typename NewScalar>
  ModelTpl<NewScalar> cast() const {
    return ModelTpl<NewScalar>(name_, links_, joints_);
  }

  /// @brief The model's name.
  /// @return the name.
  const std::string& name() const { return name_; }
  /// @brief Size of the configuration vector q (number of movable joints).
  /// @return nq.
  int nq() const { return static_cast<int>(q_joint_.size()); }
  /// @brief Number of links (the root included).
  /// @return the link count.
  int nlinks() const { return static_cast<int>(links_.size()); }
  /// @brief Number of joints, always nlinks() - 1.
  /// @return the joint count.
  int njoints() const { return static_cast<int>(joints_.size()); }

  /// @brief Description of link i (topological order).
  /// @param i link index in [0, nlinks()).
  /// @return the link's name and geometry.
  const LinkSpec& link(int i) const { return links_.at(checkLink(i)); }
  /// @brief Description of joint j (joint j is the parent joint of link j + 1).
  /// @param j joint index in [0, njoints()).
  /// @return the joint's description (axis normalized).
  const JointSpec& joint(int j) const { return joints_.at(checkJoint(j)); }
  /// @brief All link descriptions in topological order.
  /// @return the links.
  const std::vector<LinkSpec>& links() const { return links_; }
  /// @brief All joint descriptions in topological order.
  /// @return the joints.
  const std::vector<JointSpec>& joints() const { return joints_; }

  /// @brief Index of a link by name.
  /// @param name the link name.
  /// @return its index.
  /// @throws vkc::InvalidArgument naming the link if there is none of that name.
  int linkIndex(const std::string& name) const {
    auto it = link_index_.find(name);
    check(it != link_index_.end(), "model '", name_, "': no link named '", name, "'");
    return it->second;
  }
  /// @brief Whether a link of that name exists.
  /// @param name the link name.
  /// @return true if it exists.
  bool hasLink(const std::string& name) const { return link_index_.count(name) != 0; }
  /// @brief Index of a joint by name.
  /// @param name the joint name.
  /// @return its index.
  /// @throws vkc::InvalidArgument naming the joint if there is none of that name.
  int jointIndex(const std::string& name) const {
    auto it = joint_index_.find(name);
    check(it != joint_index_.end(), "model '", name_, "': no joint named '", name, "'");
    return it->second;
  }
  /// @brief Whether a joint of that name exists.
  /// @param name the joint name.
  /// @return true if it exists.
  bool hasJoint(const std::string& name) const { return joint_index_.count(name) != 0; }
  /// @brief Index in q of a movable joint, by name.
  /// @param joint_name the joint name.
  /// @return its index in q.
  /// @throws vkc::InvalidArgument if there is no such joint or it is fixed.
  int qIndex(const std::string& joint_name) const {
    const int j = jointIndex(joint_name);
    check(q_index_[j] >= 0, "model '", name_, "': joint '", joint_name, "' is fixed and has no entry in q");
    return q_index_[j];
  }
  /// @brief Index in q of joint j, or -1 for a fixed joint.
  /// @param j joint index.
  /// @return the q index or -1.
  int jointQIndex(int j) const { return q_index_[checkJoint(j)]; }
  /// @brief The joint that owns entry i of q.
  /// @param i index in [0, nq()).
  /// @return the joint index.
  int qJoint(int i) const {
    check(i >= 0 && i < nq(), "model '", name_, "': q index ", i, " out of range [0, ", nq(), ")");
    return q_joint_[i];
  }
  /// @brief Names of the movable joints in q order.
  /// @return one name per entry of q.
  std::vector<std::string> qNames() const {
    std::vector<std::string> names;
    for (int j : q_joint_) names.push_back(joints_[j].name);
    return names;
  }

  /// @brief Parent link of link i (-1 for the root).
  /// @param i link index.
  /// @return the parent link index or -1.
  int parentLink(int i) const { return parent_link_[checkLink(i)]; }
  /// @brief Parent joint of link i (-1 for the root); always i - 1.
  /// @param i link index.
  /// @return the joint index or -1.
  int parentJoint(int i) const { return checkLink(i) - 1; }
  /// @brief Child links of link i, in topological order.
  /// @param i link index.
  /// @return the children.
  const std::vector<int>& childLinks(int i) const { return children_[checkLink(i)]; }
  /// @brief Index of the root link (always 0).
  /// @return 0.
  int rootLink() const { return 0; }
  /// @brief Whether link `ancestor` lies on the path from link i to the root (a link is its own ancestor).
  /// @param ancestor candidate ancestor link.
  /// @param i link index.
  /// @return true if `ancestor` is i or one of its ancestors.
  bool isAncestor(int ancestor, int i) const {
    checkLink(ancestor);
    for (int k = checkLink(i); k >= 0; k = parent_link_[k])
      if (k == ancestor) return true;
    return false;
  }

  /// @brief Lower position limits in q order (-inf for continuous joints).
  /// @return a vector of size nq().
  const VectorX& lowerLimits() const { return lower_; }
  /// @brief Upper position limits in q order (+inf for continuous joints).
  /// @return a vector of size nq().
  const VectorX& upperLimits() const { return upper_; }
  /// @brief Velocity limits in q order.
  /// @return a vector of size nq().
  const VectorX& velocityLimits() const { return velocity_; }

  /// @brief Joint j's type.
  /// @param j joint index.
  /// @return the type.
  JointType jointType(int j) const { return joints_[checkJoint(j)].type; }
  /// @brief Joint j's origin A (parent frame to joint frame) in this model's scalar.
  /// @param j joint index.
  /// @return A.
  const Transform& jointOrigin(int j) const { return origin_[checkJoint(j)]; }
  /// @brief Joint j's post-transform B in this model's scalar.
  /// @param j joint index.
  /// @return B.
  const Transform& jointPost(int j) const { return post_[checkJoint(j)]; }
  /// @brief Whether joint j has a post-transform other than the identity.
  /// @param j joint index.
  /// @return true if B is not the identity.
  bool jointHasPost(int j) const { return has_post_[checkJoint(j)] != 0; }
  /// @brief Joint j's unit axis (in the joint frame) in this model's scalar.
  /// @param j joint index.
  /// @return the axis.
  const Vector3& jointAxis(int j) const { return axis_[checkJoint(j)]; }

  /// @brief Packed per-joint numbers for the kinematics algorithms (origin rotation and its products with the
  /// axis' cross-product matrix, parent link, q index), in joint order.
  ///
  /// An internal fast path for forwardKinematics() and the Jacobians; use the named accessors elsewhere.
  /// @return one entry per joint.
  const std::vector<detail::JointKinematics<Scalar>>& jointKinematics() const { return kin_; }

  /// @brief A configuration with every joint at 0, clamped into its limits.
  /// @return a vector of size nq().
  VectorX neutralConfiguration() const {
    VectorX q(nq());
    for (int i = 0; i < nq(); ++i) q[i] = clampScalar(Scalar(0), lower_[i], upper_[i]);
    return q;
  }

  /// @brief Check that q has size nq() and finite entries.
  /// @param q a configuration.
  /// @param what how to call q in the message (e.g. "start state").
  /// @throws vkc::InvalidArgument naming the size or the joint with a non-finite value.
  template <typename Derived>
  void checkConfiguration(const Eigen::MatrixBase<Derived>& q, const std::string& what = "q") const {
    check(q.size() == nq(), "model '", name_, "': ", what, " has size ", q.size(), ", expected nq = ", nq());
    for (int i = 0; i < nq(); ++i) {
      using std::isfinite;
      check(isfinite(static_cast<double>(toDouble(q[i]))), "model '", name_, "': ", what, " entry ", i, " (joint '",
            joints_[q_joint_[i]].name, "') is not finite");
    }
  }

 private:
  template <typename T>
  static double toDouble(const T& v) {
    if constexpr (std::is_arithmetic_v<T>) {
      return static_cast<double>(v);
    } else {
      return static_cast<double>(v.value());
    }
  }
  static Scalar clampScalar(Scalar v, Scalar lo, Scalar hi) { return v < lo ? lo : (v > hi ? hi : v); }

  int checkLink(int i) const {
    check(i >= 0 && i < nlinks(), "model '", name_, "': link index ", i, " out of range [0, ", nlinks(), ")");
    return i;
  }
  int checkJoint(int j) const {
    check(j >= 0 && j < njoints(), "model '", name_, "': joint index ", j, " out of range [0, ", njoints(), ")");
    return j;
  }

  static bool finiteTransform(const Eigen::Isometry3d& T) { return T.matrix().allFinite(); }

  // Check the specs and build the model: index the links by name, check and connect the joints, find the root,
  // order the links depth-first from it, store links and joints in that order, then cache the per-joint
  // kinematics and the limits.
  void build(std::vector<LinkSpec> links, std::vector<JointSpec> joints) {
    check(!links.empty(), "model '", name_, "': expected at least one link, got none");
    std::unordered_map<std::string, int> in_index = indexLinkNames(links);
    std::vector<int> parent_joint_of(links.size(), -1);
    std::vector<std::vector<int>> child_joints(links.size());
    connectJoints(joints, in_index, parent_joint_of, child_joints);
    const int root = findRoot(links, parent_joint_of);
    const std::vector<int> order = depthFirstOrder(links, joints, root, in_index, child_joints);
    links_.clear();
    joints_.clear();
    for (int k = 0; k < static_cast<int>(order.size()); ++k) {
      links_.push_back(std::move(links[order[k]]));
      if (k > 0) joints_.push_back(std::move(joints[parent_joint_of[order[k]]]));
    }
    cacheJointKinematics();
    cacheLimits();
  }

  // Link name -> input index; every name non-empty and unique.
  std::unordered_map<std::string, int> indexLinkNames(const std::vector<LinkSpec>& links) const {
    std::unordered_map<std::string, int> in_index;
    for (int i = 0; i < static_cast<int>(links.size()); ++i) {
      check(!links[i].name.empty(), "model '", name_, "': link ", i, " has an empty name");
      check(in_index.emplace(links[i].name, i).second, "model '", name_, "': duplicate link name '", links[i].name,
            "'");
    }
    return in_index;
  }

  // Check every joint (unique non-empty name, known and distinct parent and child, one parent joint per link, its
  // own data) and record the parent joint of each link and the child joints of each link, in input order.
  void connectJoints(std::vector<JointSpec>& joints, const std::unordered_map<std::string, int>& in_index,
                     std::vector<int>& parent_joint_of, std::vector<std::vector<int>>& child_joints) const {
    std::unordered_map<std::string, int> joint_names;
    for (int j = 0; j < static_cast<int>(joints.size()); ++j) {
      JointSpec& js = joints[j];
      check(!js.name.empty(), "model '", name_, "': joint ", j, " has an empty name");
      check(joint_names.emplace(js.name, j).second, "model '", name_, "': duplicate joint name '", js.name, "'");
      auto p = in_index.find(js.parent);
      check(p != in_index.end(), "joint '", js.name, "': unknown parent link '", js.parent, "'");
      auto c = in_index.find(js.child);
      check(c != in_index.end(), "joint '", js.name, "': unknown child link '", js.child, "'");
      check(p->second != c->second, "joint '", js.name, "': parent and child are the same link '", js.parent, "'");
      // Not check(): its message would index joints[] with -1 even when the check passes.
      if (parent_joint_of[c->second] >= 0)
        throw InvalidArgument(detail::cat("link '", js.child, "' has two parent joints: '",
                                          joints[parent_joint_of[c->second]].name, "' and '", js.name, "'"));
      parent_joint_of[c->second] = j;
      child_joints[p->second].push_back(j);
      checkJointData(js);
    }
  }

  // A joint's transforms, limits and axis: finite origin and post-transform, limits without NaN, effort >= 0,
  // velocity > 0 and a unit axis (normalized) unless fixed, lower <= upper for revolute and prismatic joints;
  // continuous joints get infinite limits.
  static void checkJointData(JointSpec& js) {
    check(finiteTransform(js.origin), "joint '", js.name, "': origin is not finite");
    check(finiteTransform(js.post), "joint '", js.name, "': post-transform is not finite");
    const JointLimits& L = js.limits;
    check(!std::isnan(L.lower) && !std::isnan(L.upper) && !std::isnan(L.velocity) && !std::isnan(L.effort),
          "joint '", js.name, "': limits contain NaN (expected numbers, got lower ", L.lower, ", upper ", L.upper,
          ", velocity ", L.velocity, ", effort ", L.effort, ")");
    check(L.effort >= 0.0, "joint '", js.name, "': effort limit must be >= 0, got ", L.effort);
    if (js.type != JointType::Fixed) {
      // Normalize robustly (any finite non-zero axis, 1e-160 or 1e155 alike), but leave an already unit axis
      // alone so that cast() and rebuilt models keep it bit for bit.
      const double n2 = js.axis.squaredNorm();
      if (!(std::abs(n2 - 1.0) <= 8.0 * std::numeric_limits<double>::epsilon())) {
        Eigen::Vector3d unit;
        check(detail::robustNormalize(js.axis, unit), "joint '", js.name,
              "': axis has zero length or is not finite (expected a finite non-zero 3-vector, got [",
              js.axis.transpose(), "])");
        js.axis = unit;
      }
      check(L.velocity > 0.0, "joint '", js.name, "': velocity limit must be > 0, got ", L.velocity);
    }
    if (js.type == JointType::Revolute || js.type == JointType::Prismatic) {
      check(L.lower <= L.upper, "joint '", js.name, "': lower limit ", L.lower, " is above upper limit ", L.upper);
    }
    if (js.type == JointType::Continuous) {
      js.limits.lower = -std::numeric_limits<double>::infinity();
      js.limits.upper = std::numeric_limits<double>::infinity();
    }
  }

  // The one link without a parent joint.
  int findRoot(const std::vector<LinkSpec>& links, const std::vector<int>& parent_joint_of) const {
    int root = -1;
    for (int i = 0; i < static_cast<int>(links.size()); ++i) {
      if (parent_joint_of[i] >= 0) continue;
      // Not check(): its message would index links[] with -1 even when the check passes.
      if (root >= 0)
        throw InvalidArgument(detail::cat("model '", name_, "': several root links ('", links[root].name, "' and '",
                                          links[i].name, "'); expected exactly one link without a parent joint"));
      root = i;
    }
    check(root >= 0, "model '", name_, "': no root link (the joints form a cycle)");
    return root;
  }

  // Input link indices in depth-first preorder from the root, children in the order their joints were given;
  // every link must be reached.
  std::vector<int> depthFirstOrder(const std::vector<LinkSpec>& links, const std::vector<JointSpec>& joints, int root,
                                   const std::unordered_map<std::string, int>& in_index,
                                   const std::vector<std::vector<int>>& child_joints) const {
    std::vector<int> order;
    std::vector<int> stack{root};
    while (!stack.empty()) {
      const int l = stack.back();
      stack.pop_back();
      order.push_back(l);
      const auto& cj = child_joints[l];
      for (auto it = cj.rbegin(); it != cj.rend(); ++it) stack.push_back(in_index.at(joints[*it].child));
    }
    check(order.size() == links.size(), "model '", name_, "': ", links.size() - order.size(),
          " link(s) are not connected to the root '", links[root].name, "' (a cycle or a separate tree)");
    return order;
  }

  // Name indices, tree structure, configuration indices and the per-joint kinematic constants of the ordered
  // links_ and joints_ (joint j is the parent joint of link j + 1).
  void cacheJointKinematics() {
    const int n = static_cast<int>(links_.size());
    link_index_.clear();
    joint_index_.clear();
    parent_link_.assign(n, -1);
    children_.assign(n, {});
    for (int i = 0; i < n; ++i) link_index_[links_[i].name] = i;
    q_index_.assign(joints_.size(), -1);
    q_joint_.clear();
    origin_.resize(joints_.size());
    post_.resize(joints_.size());
    axis_.resize(joints_.size());
    has_post_.assign(joints_.size(), 0);
    kin_.assign(joints_.size(), detail::JointKinematics<Scalar>{});
    for (int j = 0; j < static_cast<int>(joints_.size()); ++j) {
      const JointSpec& js = joints_[j];
      joint_index_[js.name] = j;
      const int parent = link_index_[js.parent];
      parent_link_[j + 1] = parent;
      children_[parent].push_back(j + 1);
      if (js.type != JointType::Fixed) {
        q_index_[j] = static_cast<int>(q_joint_.size());
        q_joint_.push_back(j);
      }
      origin_[j] = js.origin.cast<Scalar>();
      post_[j] = js.post.cast<Scalar>();
      axis_[j] = js.axis.cast<Scalar>();
      has_post_[j] = js.post.isApprox(Eigen::Isometry3d::Identity(), 0.0) ? 0 : 1;
      detail::JointKinematics<Scalar>& k = kin_[j];
      const Eigen::Matrix3d R = js.origin.linear();
      const Eigen::Matrix3d K = skew(js.axis);
      k.R = R.cast<Scalar>();
      k.RK = (R * K).cast<Scalar>();
      k.RK2 = (R * K * K).cast<Scalar>();
      k.p = js.origin.translation().cast<Scalar>();
      k.Ra = (R * js.axis).cast<Scalar>();
      k.parent = parent;
      k.q_index = q_index_[j];
      k.type = js.type;
      k.has_post = has_post_[j] != 0;
    }
  }

  // Position and velocity limits per configuration entry.
  void cacheLimits() {
    const int nq_ = nq();
    lower_.resize(nq_);
    upper_.resize(nq_);
    velocity_.resize(nq_);
    for (int i = 0; i < nq_; ++i) {
      const JointLimits& L = joints_[q_joint_[i]].limits;
      lower_[i] = Scalar(L.lower);
      upper_[i] = Scalar(L.upper);
      velocity_[i] = Scalar(L.velocity);
    }
  }

  std::string name_;
  std::vector<LinkSpec> links_;
  std::vector<JointSpec> joints_;
  std::unordered_map<std::string, int> link_index_;
  std::unordered_map<std::string, int> joint_index_;
  std::vector<int> parent_link_;
  std::vector<std::vector<int>> children_;
  std::vector<int> q_index_;
  std::vector<int> q_joint_;
  std::vector<Transform, Eigen::aligned_allocator<Transform>> origin_;
  std::vector<Transform, Eigen::aligned_allocator<Transform>> post_;
  std::vector<Vector3, Eigen::aligned_allocator<Vector3>> axis_;
  std::vector<char> has_post_;
  std::vector<detail::JointKinematics<Scalar>> kin_;
  VectorX lower_, upper_, velocity_;
};

/// @brief The kinematic model in double precision (what tutorials and planners use).
using Model = ModelTpl<double>;

}  // namespace vkc
