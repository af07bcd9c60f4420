/// @file
/// @brief CollisionScene: FCL objects for every link geometry and static obstacle, broad phase, signed-distance queries.
#pragma once

#include <fcl/fcl.h>

#include <algorithm>
#include <cstdint>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include "vkc/collision/allowed_collision_matrix.hpp"
#include "vkc/collision/detail/fcl_narrowphase.hpp"
#include "vkc/kinematics/forward_kinematics.hpp"
#include "vkc/model/data.hpp"
#include "vkc/model/model.hpp"

namespace vkc {

/// @brief One close or penetrating pair: a moving link against another moving link or a static obstacle.
///
/// Distances are signed (negative when penetrating, minus the penetration depth). The witness points satisfy
/// \f$p_B - p_A = d\,n\f$: when separated they are the closest points, when penetrating the deepest points of A
/// inside B and of B inside A. The normal is a unit vector pointing from A to B: moving B along +n (or A along
/// -n) increases the distance.
struct Contact {
  int link_a = -1;    ///< index of the first link (always a moving link of the scene's model)
  int link_b = -1;    ///< index of the second link for a link–link pair, else -1
  int obstacle = -1;  ///< index of the static obstacle for a link–obstacle pair, else -1
  int geom_a = -1;    ///< index of the geometry in link_a's collision list
  int geom_b = -1;    ///< index of the geometry in link_b's collision list or in the obstacle's geometry list
  std::string name_a; ///< name of link_a
  std::string name_b; ///< name of link_b or of the obstacle
  double distance = 0.0;                              ///< signed distance (m), negative when penetrating
  Eigen::Vector3d point_a = Eigen::Vector3d::Zero();  ///< witness point on A (world)
  Eigen::Vector3d point_b = Eigen::Vector3d::Zero();  ///< witness point on B (world)
  Eigen::Vector3d normal = Eigen::Vector3d::UnitX();  ///< unit normal from A to B (world)
  Eigen::Vector3d local_a = Eigen::Vector3d::Zero();  ///< point_a in link_a's frame
  Eigen::Vector3d local_b = Eigen::Vector3d::Zero();  ///< point_b in link_b's frame (link–link) or the world frame
  /// false when a query with an `exact_below` distance settled the pair by a separating-axis lower bound:
  /// `distance` is then only a lower bound (>= exact_below) and the points and normal are not set.
  bool exact = true;

  /// @brief Whether the pair is link–link (self-collision, Eq. (7)) rather than link–obstacle (Eq. (6)).
  /// @return true for link–link.
  bool isSelfCollision() const { return link_b >= 0; }
};

/// @brief A free-standing static obstacle: a name, a world pose and one or more shapes placed in its frame.
struct StaticObstacle {
  std::string name;                                       ///< unique name (not shared with a link)
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity(); ///< pose of the obstacle frame in the world
  std::vector<Geometry> geometries;                       ///< shapes, each with its origin in the obstacle frame
};

/// @brief Collision world for one Model: its links (which move with q) and static obstacles, over FCL.
///
/// Every collision Geometry of every link becomes an FCL object (boxes, cylinders, spheres and capsules as FCL
/// primitives, meshes as `fcl::BVHModel<fcl::OBBRSSd>`); every obstacle Geometry too. Link objects live in one
/// `fcl::DynamicAABBTreeCollisionManagerd`, obstacles in another, so a query only runs the narrow phase on the
/// pairs whose AABBs are closer than the query threshold. Link–link pairs of contacts() and isColliding() come from
/// a list of the pairs the allowed-collision matrix checks (rebuilt when it changes, AllowedCollisionMatrix::revision()),
/// each culled by its AABBs: a robot's links are mostly allowed pairs (neighbours), which a tree walk visits one by one.
///
/// Design (Model / Data split): the FCL objects carry mutable transforms, so the scene is the workspace. Build it
/// once, then per state call forwardKinematics(model, data, q) and update(model, data), then query. One scene per
/// thread: copying a scene is cheap (the FCL geometries, which are immutable, are shared; objects and broad-phase
/// trees are rebuilt). Obstacles are added before the first query (adding one later is allowed and rebuilds the
/// obstacle tree).
///
/// Narrow phase (FCL 0.7 for the broad phase and meshes; GST_INDEP is never used, its box–box signed distance
/// asserts):
/// - separated primitive pairs: our own GJK (detail/gjk.hpp: spheres and capsules as margins on a point or segment,
///   exact closest features for cylinders), distance and closest points to about 1e-9 m; pairs with a mesh:
///   fcl::distance (libccd GJK) without signed distance;
/// - closed forms, separated or penetrating, without FCL: capsule–box (the signed distance of the axis segment to
///   the box minus the radius: exact segment–box closest points while the axis is outside the box, the
///   separating-axis minimum over the box faces and segment × box edges once it enters) and sphere–cylinder
///   (signed distance of the centre to the solid cylinder minus the radius);
/// - penetrating pairs (GJK found no positive distance): FCL's dedicated sphere routines (sphere–sphere/box/capsule)
///   are exact as they are; capsule–capsule is computed exactly from the axis segments; box–box takes the
///   separating-axis minimum over its 15 axes (FCL's box-box depth is too large for some edge–edge contacts);
///   cylinder–box minimizes the projection overlap of the two analytic support functions over the directions
///   where the minimum can lie (box face normals, cylinder axis, axis × box edges, and the great circles
///   perpendicular to the axis and to each box edge): exact up to the 1-D search on those circles; the remaining
///   pairs (cylinder/capsule against cylinder/capsule with crossing axes) minimize that overlap from candidates,
///   those great circles and a 240-direction grid with a short local search. Any direction's overlap separates
///   the pair along it, so the reported depth is never too small. Witness points are the closest pair of the two
///   support sets along ±n, so \f$p_B - p_A = d\,n\f$ also when penetrating. FCL's own signed distance (libccd
///   EPA) is never called: in the Debian build of FCL 0.7 it fails an assertion (abort) on some configurations,
///   and throws on others.
/// - meshes: the penetration depth is that of FCL's triangle contacts (a mesh is a surface there: a primitive
///   entirely inside a closed mesh is not seen as penetrating).
class CollisionScene {
 public:
  /// @brief A scene for a model: one FCL object per collision geometry of every link, no obstacles yet.
  /// @param model the model whose links move with q (robot links and attached object links).
  /// @throws vkc::InvalidArgument naming the link for a geometry with zero, negative or non-finite sizes.
  explicit CollisionScene(const Model& model) : acm_(model), model_name_(model.name()) {
    for (int i = 0; i < model.nlinks(); ++i) {
      link_names_.push_back(model.link(i).name);
      const auto& geoms = model.link(i).collision;
      for (int g = 0; g < static_cast<int>(geoms.size()); ++g) {
        const std::string owner = detail::cat("link '", model.link(i).name, "' collision geometry ", g);
        check(geoms[g].origin.matrix().allFinite(), owner, ": origin is not finite");
        Item it;
        it.link = i;
        it.geom = g;
        it.origin = geoms[g].origin;
        it.geometry = detail::makeFclGeometry(geoms[g].shape, owner);
        it.radius = detail::boundingRadius(geoms[g].shape);
        link_items_.push_back(std::move(it));
      }
    }
    link_has_geometry_.assign(model.nlinks(), 0);
    for (const Item& it : link_items_) link_has_geometry_[it.link] = 1;
    rebuildLinkObjects();
    rebuildObstacleObjects();
  }

  /// @brief Copy: shares the immutable FCL geometries, rebuilds objects and broad-phase trees (one per thread).
  /// @param other the scene to copy (its current link transforms are kept).
  CollisionScene(const CollisionScene& other)
      : acm_(other.acm_),
        model_name_(other.model_name_),
        link_names_(other.link_names_),
        link_has_geometry_(other.link_has_geometry_),
        link_items_(other.link_items_),
        obstacle_items_(other.obstacle_items_),
        obstacles_(other.obstacles_) {
    rebuildLinkObjects();
    rebuildObstacleObjects();
    for (size_t k = 0; k < link_objects_.size(); ++k) {
      link_objects_[k]->setTransform(other.link_objects_[k]->getTransform());
      link_objects_[k]->computeAABB();
    }
    link_pose_cache_ = other.link_pose_cache_;
    link_manager_->update();
  }
  /// @brief Copy assignment (see the copy constructor).
  /// @param other the scene to copy.
  /// @return this scene.
  CollisionScene& operator=(const CollisionScene& other) {
    if (this != &other) {
      CollisionScene tmp(other);
      *this = std::move(tmp);
    }
    return *this;
  }
  /// @brief Move construction.
  /// @param other the scene to move from (left empty).
  CollisionScene(CollisionScene&& other) noexcept = default;
  /// @brief Move assignment.
  /// @param other the scene to move from (left empty).
  /// @return this scene.
  CollisionScene& operator=(CollisionScene&& other) noexcept = default;

  /// @brief Add a static obstacle made of one shape.
  /// @param name unique obstacle name (not a link name).
  /// @param shape the shape, centred on the obstacle frame.
  /// @param pose world pose of the obstacle frame.
  /// @return the obstacle's index.
  /// @throws vkc::InvalidArgument for a duplicate or empty name, bad sizes or a non-finite pose.
  int addObstacle(const std::string& name, const Shape& shape, const Eigen::Isometry3d& pose) {
    return addObstacle(StaticObstacle{name, pose, {Geometry{shape, Eigen::Isometry3d::Identity(), name}}});
  }
  /// @brief Add a static obstacle made of several shapes.
  /// @param obstacle name, pose and geometries (at least one).
  /// @return the obstacle's index.
  /// @throws vkc::InvalidArgument for a duplicate or empty name, no geometry, bad sizes or a non-finite pose.
  int addObstacle(const StaticObstacle& obstacle) {
    check(!obstacle.name.empty(), "CollisionScene::addObstacle: obstacle name is empty");
    check(!obstacle.geometries.empty(), "obstacle '", obstacle.name, "': expected at least one geometry, got none");
    check(obstacle.pose.matrix().allFinite(), "obstacle '", obstacle.name, "': pose is not finite");
    std::vector<Item> items;
    for (int g = 0; g < static_cast<int>(obstacle.geometries.size()); ++g) {
      const std::string owner = detail::cat("obstacle '", obstacle.name, "' geometry ", g);
      check(obstacle.geometries[g].origin.matrix().allFinite(), owner, ": origin is not finite");
      Item it;
      it.obstacle = static_cast<int>(obstacles_.size());
      it.geom = g;
      it.origin = obstacle.geometries[g].origin;
      it.geometry = detail::makeFclGeometry(obstacle.geometries[g].shape, owner);
      it.radius = detail::boundingRadius(obstacle.geometries[g].shape);
      items.push_back(std::move(it));
    }
    acm_.addObstacle(obstacle.name);  // throws on a duplicate name
    obstacles_.push_back(obstacle);
    for (Item& it : items) obstacle_items_.push_back(std::move(it));
    rebuildObstacleObjects();
    return static_cast<int>(obstacles_.size()) - 1;
  }
  /// @brief Add every link with collision geometry of a fixed model (furniture, a wall, a room) as obstacles.
  ///
  /// Each such link becomes one obstacle named `prefix + link name`, posed at `base_pose * T_link(q)`.
  /// @param fixed the model (its joints are frozen at q).
  /// @param q its configuration (size fixed.nq()).
  /// @param base_pose world pose of the fixed model's root.
  /// @param prefix prepended to link names to form obstacle names.
  /// @return the new obstacles' indices.
  /// @throws vkc::InvalidArgument for a wrong q size or a name clash.
  template <typename Derived>
  std::vector<int> addStaticModel(const Model& fixed, const Eigen::MatrixBase<Derived>& q,
                                  const Eigen::Isometry3d& base_pose = Eigen::Isometry3d::Identity(),
                                  const std::string& prefix = "") {
    Data d(fixed);
    forwardKinematics(fixed, d, q);
    std::vector<int> out;
    for (int i = 0; i < fixed.nlinks(); ++i) {
      if (fixed.link(i).collision.empty()) continue;
      out.push_back(addObstacle(StaticObstacle{prefix + fixed.link(i).name, base_pose * d.link_poses[i],
                                               fixed.link(i).collision}));
    }
    return out;
  }
  /// @brief Add every link of a fixed model at its neutral configuration (see the overload with q).
  /// @param fixed the model.
  /// @param base_pose world pose of its root.
  /// @param prefix prepended to link names to form obstacle names.
  /// @return the new obstacles' indices.
  std::vector<int> addStaticModel(const Model& fixed, const Eigen::Isometry3d& base_pose = Eigen::Isometry3d::Identity(),
                                  const std::string& prefix = "") {
    return addStaticModel(fixed, fixed.neutralConfiguration(), base_pose, prefix);
  }

  /// @brief Move every link object to the link poses in data (call after forwardKinematics()).
  /// @param model the model the scene was built for.
  /// @param data its workspace, filled by forwardKinematics().
  /// @throws vkc::InvalidArgument if the model has another number of links than the scene.
  void update(const Model& model, const Data& data) {
    check(model.nlinks() == nlinks() && static_cast<int>(data.link_poses.size()) == nlinks(),
          "CollisionScene::update: scene was built for model '", model_name_, "' with ", nlinks(),
          " links, got model '", model.name(), "' with ", model.nlinks(), " links");
    for (size_t k = 0; k < link_items_.size(); ++k) {
      const Item& it = link_items_[k];
      const Eigen::Isometry3d T = data.link_poses[it.link] * it.origin;
      fcl::CollisionObjectd& o = *link_objects_[k];
      o.setTransform(T);
      o.computeAABB();
      link_pose_cache_[it.link] = data.link_poses[it.link];
    }
    link_manager_->update();
  }

  /// @brief Every pair closer than a threshold, allowed pairs skipped.
  ///
  /// One Contact per geometry pair with signed distance < threshold, sorted by (link_a, link_b, obstacle,
  /// geom_a, geom_b). Link–link pairs have link_a < link_b.
  /// @note These are the terms of Eqs. (6) (link–obstacle) and (7) (link–link) of the paper; use a threshold
  ///   of safety distance + buffer so nearly-active pairs are linearized too.
  /// @param threshold distance below which a pair is reported (m; may be negative).
  /// @param out the contacts (overwritten).
  /// @param exact_below pairs whose separating-axis lower bound is at least this far apart are reported with that
  ///   bound as their distance and Contact::exact false, without the narrow phase (for callers that only need to
  ///   know that such pairs are at least that far, e.g. to size steps); default: every reported pair exact.
  /// @param sorted false leaves the contacts in the broad phase's order (the same entries, for callers that do not
  ///   depend on the order; sorting them is a few percent of a planner's collision sampling).
  void contacts(double threshold, std::vector<Contact>& out,
                double exact_below = std::numeric_limits<double>::infinity(), bool sorted = true) {
    out.clear();
    Query q{this, Mode::All, threshold, &out, false, std::nullopt};
    q.exact_below = exact_below;
    runQuery(q);
    if (sorted) sortContacts(out);
  }
  /// @brief Every pair closer than a threshold (see the overload with an output argument).
  /// @param threshold distance below which a pair is reported (m).
  /// @return the contacts.
  std::vector<Contact> contacts(double threshold) {
    std::vector<Contact> out;
    contacts(threshold, out);
    return out;
  }
  /// @brief Whether any pair not in the allowed-collision matrix penetrates (signed distance < -tolerance).
  /// @param tolerance penetration depth tolerated (m, >= 0).
  /// @return true if some pair is in collision.
  bool isColliding(double tolerance = 0.0) {
    Query q{this, Mode::First, -tolerance, nullptr, false, std::nullopt};
    runQuery(q);
    return q.found;
  }
  /// @brief The pair with the smallest signed distance, allowed pairs skipped.
  /// @param max_distance pairs farther than this are not looked at (m); nothing is returned if all are.
  /// @return the closest pair, or nothing if no pair is within max_distance (or there is no pair at all).
  std::optional<Contact> minimumDistance(double max_distance = std::numeric_limits<double>::infinity()) {
    Query q{this, Mode::Min, max_distance, nullptr, false, std::nullopt};
    runQuery(q);
    return q.best;
  }
  /// @brief Signed distance of one geometry pair at the link poses in data: the narrow phase of contacts() on that
  ///   pair alone (no broad phase, no allowed-collision matrix, no threshold), for re-evaluating pairs that are
  ///   known to be the only ones close enough to matter (conservative advancement).
  ///
  /// Does not move the scene's objects (the next scene-wide query still needs update()); the result is
  /// bit-identical to the pair's entry in contacts() after update(model, data).
  /// @param data link poses (forwardKinematics() of the scene's model).
  /// @param link_a first link (the lower index of a link–link pair).
  /// @param geom_a geometry index in link_a's collision list.
  /// @param link_b second link (> link_a), or -1 for an obstacle.
  /// @param obstacle obstacle index if link_b is -1, else ignored.
  /// @param geom_b geometry index in link_b's or the obstacle's list.
  /// @param exact_below as in contacts(): a pair whose separating-axis lower bound is at least this is returned with
  ///   that bound and Contact::exact false (default: always exact).
  /// @param names false leaves Contact::name_a and name_b empty (callers that only need the indices save the string
  ///   copies); default: filled.
  /// @return the contact (distance, witness points, normal, names, local points).
  /// @throws vkc::InvalidArgument for indices that name no geometry, link_b <= link_a, or a Data of another size.
  /// @note Places the scene's own probe objects (one per link geometry, not those of update()): calls on one scene
  ///   must not run concurrently (give each thread its own copy of the scene, as for the other queries).
  Contact pairContact(const Data& data, int link_a, int geom_a, int link_b, int obstacle, int geom_b,
                      double exact_below = std::numeric_limits<double>::infinity(), bool names = true) const {
    check(static_cast<int>(data.link_poses.size()) == nlinks(), "CollisionScene::pairContact: data has ",
          data.link_poses.size(), " link poses, the scene has ", nlinks(), " links");
    auto find = [](const std::vector<Item>& items, int owner, bool link, int geom) -> int {
      auto it = std::lower_bound(items.begin(), items.end(), std::make_pair(owner, geom),
                                 [link](const Item& x, const std::pair<int, int>& k) {
                                   return std::make_pair(link ? x.link : x.obstacle, x.geom) < k;
                                 });
      if (it == items.end() || (link ? it->link : it->obstacle) != owner || it->geom != geom) return -1;
      return static_cast<int>(it - items.begin());
    };
    const int ia = find(link_items_, link_a, true, geom_a);
    check(ia >= 0, "CollisionScene::pairContact: link ", link_a, " has no collision geometry ", geom_a);
    const Item& A = link_items_[ia];
    const fcl::CollisionObjectd& oa = placedProbe(ia, data.link_poses[link_a] * A.origin);
    Contact c;
    c.link_a = link_a;
    c.geom_a = geom_a;
    if (names) c.name_a = link_names_[link_a];
    c.geom_b = geom_b;
    detail::PairDistance pd;
    if (link_b >= 0) {
      check(link_b > link_a, "CollisionScene::pairContact: expected link_b > link_a, got ", link_b, " and ", link_a);
      const int ib = find(link_items_, link_b, true, geom_b);
      check(ib >= 0, "CollisionScene::pairContact: link ", link_b, " has no collision geometry ", geom_b);
      const Item& B = link_items_[ib];
      const fcl::CollisionObjectd& ob = placedProbe(ib, data.link_poses[link_b] * B.origin);
      c.link_b = link_b;
      if (names) c.name_b = link_names_[link_b];
      if (boundOnly(oa, ob, exact_below, c)) return c;
      pd = detail::pairDistance(oa, ob);
      c.local_b = data.link_poses[link_b].inverse() * pd.point_b;
    } else {
      const int ib = find(obstacle_items_, obstacle, false, geom_b);
      check(ib >= 0, "CollisionScene::pairContact: obstacle ", obstacle, " has no geometry ", geom_b);
      c.obstacle = obstacle;
      if (names) c.name_b = obstacles_[obstacle].name;
      if (boundOnly(oa, *obstacle_objects_[ib], exact_below, c)) return c;
      pd = detail::pairDistance(oa, *obstacle_objects_[ib]);
      c.local_b = pd.point_b;
    }
    c.distance = pd.distance;
    c.point_a = pd.point_a;
    c.point_b = pd.point_b;
    c.normal = pd.normal;
    c.local_a = data.link_poses[link_a].inverse() * pd.point_a;
    return c;
  }
  /// @brief The contacts of one link pair closer than a threshold at the link poses in data: every geometry of
  ///   link_a against every geometry of link_b (link_b > link_a), or against every obstacle (link_b = -1), exactly
  ///   the entries of contacts() for that link pair after update(model, data), bit for bit, sorted the same way;
  ///   for re-checking one link pair without moving the scene (conservative advancement, validateTrajectory()).
  ///
  /// Does not move the scene's objects (the next scene-wide query still needs update()). An allowed link pair has
  /// no contacts; link–obstacle pairs are culled by the obstacles' broad phase as in contacts().
  /// @param data link poses (forwardKinematics() of the scene's model).
  /// @param link_a first link.
  /// @param link_b second link (> link_a), or -1 for the obstacles.
  /// @param threshold distance below which a pair is reported (m).
  /// @param out the contacts (overwritten).
  /// @param exact_below as in contacts().
  /// @throws vkc::InvalidArgument for a link index out of range, link_b <= link_a (other than -1), or a Data of
  ///   another size.
  void linkPairContacts(const Data& data, int link_a, int link_b, double threshold, std::vector<Contact>& out,
                        double exact_below = std::numeric_limits<double>::infinity()) {
    check(static_cast<int>(data.link_poses.size()) == nlinks(), "CollisionScene::linkPairContacts: data has ",
          data.link_poses.size(), " link poses, the scene has ", nlinks(), " links");
    check(link_a >= 0 && link_a < nlinks(), "CollisionScene::linkPairContacts: link_a = ", link_a,
          " is not a link index in [0, ", nlinks(), ")");
    check(link_b == -1 || (link_b > link_a && link_b < nlinks()), "CollisionScene::linkPairContacts: expected link_b = -1 or in (",
          link_a, ", ", nlinks(), "), got ", link_b);
    out.clear();
    if (link_b >= 0 && acm_.linksAllowed(link_a, link_b)) return;
    auto range = [&](int link) {  // link_items_ are sorted by (link, geom)
      auto lo = std::lower_bound(link_items_.begin(), link_items_.end(), link,
                                 [](const Item& x, int l) { return x.link < l; });
      auto hi = std::upper_bound(lo, link_items_.end(), link, [](int l, const Item& x) { return l < x.link; });
      return std::make_pair(lo, hi);
    };
    // the FCL object update() would place (a probe object, with its item as user data)
    auto object = [&](std::vector<Item>::iterator it) {
      const auto k = static_cast<std::size_t>(it - link_items_.begin());
      return &placedProbe(k, data.link_poses[it->link] * it->origin);
    };
    const auto [a0, a1] = range(link_a);
    if (link_b >= 0) {
      const auto [b0, b1] = range(link_b);
      for (auto ib = b0; ib != b1; ++ib) object(ib);
      for (auto ia = a0; ia != a1; ++ia) {
        fcl::CollisionObjectd* oa = object(ia);
        for (auto ib = b0; ib != b1; ++ib)
          pairCallback(oa, probe_objects_[static_cast<std::size_t>(ib - link_items_.begin())].get(), threshold, out,
                       false, nullptr, exact_below);
      }
    } else if (!obstacle_objects_.empty()) {
      for (auto ia = a0; ia != a1; ++ia) {
        fcl::CollisionObjectd* oa = object(ia);
        Query q{this, Mode::All, threshold, &out, false, std::nullopt};
        q.exact_below = exact_below;
        obstacle_manager_->distance(oa, &q, &CollisionScene::distanceCallback);
      }
    }
    for (Contact& c : out) {  // pairCallback's local points use the poses of the last update(): those of data here
      if (!c.exact) continue;
      c.local_a = data.link_poses[c.link_a].inverse() * c.point_a;
      c.local_b = c.link_b >= 0 ? Eigen::Vector3d(data.link_poses[c.link_b].inverse() * c.point_b) : c.point_b;
    }
    sortContacts(out);
  }
  /// @brief Like contacts() but for link–link pairs only, unsorted (used by generateAllowedCollisions()).
  /// @param threshold distance below which a pair is reported (m).
  /// @param out the contacts (overwritten).
  void selfContacts(double threshold, std::vector<Contact>& out) {
    out.clear();
    Query q{this, Mode::All, threshold, &out, false, std::nullopt};
    q.self_only = true;
    runQuery(q);
  }

  /// @brief The allowed-collision matrix the queries use (adjacent links are already allowed).
  /// @return a mutable reference.
  AllowedCollisionMatrix& allowedCollisions() { return acm_; }
  /// @brief The allowed-collision matrix the queries use.
  /// @return a const reference.
  const AllowedCollisionMatrix& allowedCollisions() const { return acm_; }

  /// @brief Number of links of the model the scene was built for.
  /// @return the link count.
  int nlinks() const { return static_cast<int>(link_names_.size()); }
  /// @brief Number of static obstacles.
  /// @return the obstacle count.
  int nobstacles() const { return static_cast<int>(obstacles_.size()); }
  /// @brief Name of link i.
  /// @param i link index.
  /// @return the name.
  const std::string& linkName(int i) const { return link_names_.at(i); }
  /// @brief Whether link i has collision geometry.
  /// @param i link index.
  /// @return true if it has at least one collision shape.
  bool hasCollisionGeometry(int i) const { return link_has_geometry_.at(i) != 0; }
  /// @brief The obstacle with index i.
  /// @param i obstacle index.
  /// @return its description.
  const StaticObstacle& obstacle(int i) const {
    check(i >= 0 && i < nobstacles(), "CollisionScene: obstacle index ", i, " out of range [0, ", nobstacles(), ")");
    return obstacles_[i];
  }
  /// @brief Index of an obstacle by name.
  /// @param name the obstacle name.
  /// @return its index.
  /// @throws vkc::InvalidArgument if there is no obstacle of that name.
  int obstacleIndex(const std::string& name) const {
    for (int i = 0; i < nobstacles(); ++i)
      if (obstacles_[i].name == name) return i;
    throw InvalidArgument(detail::cat("CollisionScene: no obstacle named '", name, "'"));
  }
  /// @brief Number of link geometries (FCL objects that move with q).
  /// @return the count.
  int numLinkObjects() const { return static_cast<int>(link_items_.size()); }
  /// @brief Number of obstacle geometries (static FCL objects).
  /// @return the count.
  int numObstacleObjects() const { return static_cast<int>(obstacle_items_.size()); }
  /// @brief Narrow-phase pairs evaluated by the last query (what the broad phase and the matrix left).
  /// @return the count.
  int lastNarrowPhaseCount() const { return last_narrow_phase_; }
  /// @brief Bounding radius of every collision geometry of a link about the link origin, max over geometries.
  /// @param i link index.
  /// @return \f$\max_g \|o_g\| + r_g\f$ (0 for a link without geometry).
  double linkReach(int i) const {
    double r = 0.0;
    for (const Item& it : link_items_)
      if (it.link == i) r = std::max(r, it.origin.translation().norm() + it.radius);
    return r;
  }
  /// @brief Brute-force reference: the narrow phase on every non-allowed geometry pair whose bounding boxes are
  ///   within the threshold (no broad phase, no separating-axis bound). For tests and benchmarks.
  /// @param threshold distance below which a pair is reported (m).
  /// @return the contacts, sorted like contacts().
  std::vector<Contact> contactsBruteForce(double threshold) {
    std::vector<Contact> out;
    for (size_t i = 0; i < link_objects_.size(); ++i) {
      for (size_t j = i + 1; j < link_objects_.size(); ++j)
        pairCallback(link_objects_[i].get(), link_objects_[j].get(), threshold, out, false, nullptr, kInf, false);
      for (size_t j = 0; j < obstacle_objects_.size(); ++j)
        pairCallback(link_objects_[i].get(), obstacle_objects_[j].get(), threshold, out, false, nullptr, kInf, false);
    }
    sortContacts(out);
    return out;
  }

 private:
  struct Item {
    int link = -1;
    int obstacle = -1;
    int geom = -1;
    Eigen::Isometry3d origin = Eigen::Isometry3d::Identity();
    std::shared_ptr<fcl::CollisionGeometryd> geometry;
    double radius = 0.0;
  };
  enum class Mode { All, First, Min };
  static constexpr double kInf = std::numeric_limits<double>::infinity();
  // The order of contacts() (and of every query that must equal it entry for entry): by link pair, obstacle, geometries.
  static void sortContacts(std::vector<Contact>& out) {
    std::sort(out.begin(), out.end(), [](const Contact& x, const Contact& y) {
      return std::make_tuple(x.link_a, x.link_b, x.obstacle, x.geom_a, x.geom_b) <
             std::make_tuple(y.link_a, y.link_b, y.obstacle, y.geom_a, y.geom_b);
    });
  }

  struct Query {
    CollisionScene* scene;
    Mode mode;
    double threshold;
    std::vector<Contact>* out;
    bool found;
    std::optional<Contact> best;
    bool self_only = false;
    int narrow = 0;
    double exact_below = std::numeric_limits<double>::infinity();
  };

  // A pair settled by its separating-axis lower bound (>= exact_below): c gets the bound as distance, not exact.
  static bool boundOnly(const fcl::CollisionObjectd& a, const fcl::CollisionObjectd& b, double exact_below,
                        Contact& c) {
    if (!(exact_below < std::numeric_limits<double>::infinity())) return false;
    const double lower = detail::separationLowerBound(a, b);
    if (!(lower >= exact_below)) return false;
    c.distance = lower;
    c.exact = false;
    return true;
  }

  void rebuildLinkObjects() {
    link_objects_.clear();
    link_pose_cache_.assign(link_names_.size(), Eigen::Isometry3d::Identity());
    for (const Item& it : link_items_) link_objects_.push_back(std::make_unique<fcl::CollisionObjectd>(it.geometry, it.origin));
    for (size_t k = 0; k < link_items_.size(); ++k) link_objects_[k]->setUserData(&link_items_[k]);
    probe_objects_.clear();
    for (const Item& it : link_items_) probe_objects_.push_back(std::make_unique<fcl::CollisionObjectd>(it.geometry, it.origin));
    for (size_t k = 0; k < link_items_.size(); ++k) probe_objects_[k]->setUserData(&link_items_[k]);
    link_manager_ = std::make_unique<fcl::DynamicAABBTreeCollisionManagerd>();
    for (auto& o : link_objects_) link_manager_->registerObject(o.get());
    link_manager_->setup();
  }
  void rebuildObstacleObjects() {
    obstacle_objects_.clear();
    for (const Item& it : obstacle_items_) {
      const Eigen::Isometry3d T = obstacles_[it.obstacle].pose * it.origin;
      obstacle_objects_.push_back(std::make_unique<fcl::CollisionObjectd>(it.geometry, T));
    }
    for (size_t k = 0; k < obstacle_items_.size(); ++k) obstacle_objects_[k]->setUserData(&obstacle_items_[k]);
    obstacle_manager_ = std::make_unique<fcl::DynamicAABBTreeCollisionManagerd>();
    for (auto& o : obstacle_objects_) obstacle_manager_->registerObject(o.get());
    obstacle_manager_->setup();
  }
  // Probe object k (link item k) placed at T, as a new fcl::CollisionObjectd(geometry, T) would be (the same
  // transform and AABB, bit for bit) without allocating: pairContact() and linkPairContacts() leave the objects of
  // update() where they are.
  fcl::CollisionObjectd& placedProbe(std::size_t k, const Eigen::Isometry3d& T) const {
    fcl::CollisionObjectd& o = *probe_objects_[k];
    o.setTransform(fcl::Transform3d(T));
    o.computeAABB();
    return o;
  }

  // FCL's tree traversal descends while the AABB distance is < dist; AABB distances of overlapping boxes are 0.
  static double pruneDistance(double threshold) { return threshold > 0.0 ? threshold : 1e-12; }

  // Narrow phase on one pair; appends a Contact if closer than threshold. Returns the distance, a lower bound of it
  // when a separating axis settles the pair, or inf if the pair is skipped.
  double pairCallback(fcl::CollisionObjectd* o1, fcl::CollisionObjectd* o2, double threshold,
                      std::vector<Contact>& out, bool self_only = false, int* narrow = nullptr,
                      double exact_below = kInf, bool separating_axes = true) {
    const Item* i1 = static_cast<const Item*>(o1->getUserData());
    const Item* i2 = static_cast<const Item*>(o2->getUserData());
    if (i1->link < 0) {
      std::swap(o1, o2);
      std::swap(i1, i2);
    }
    if (i1->link < 0) return std::numeric_limits<double>::infinity();  // two obstacles
    if (i2->link >= 0) {
      if (i1->link == i2->link) return std::numeric_limits<double>::infinity();
      if (i1->link > i2->link) {
        std::swap(o1, o2);
        std::swap(i1, i2);
      }
      if (acm_.linksAllowed(i1->link, i2->link)) return std::numeric_limits<double>::infinity();
    } else {
      if (self_only) return std::numeric_limits<double>::infinity();
      if (acm_.linkObstacleAllowed(i1->link, i2->obstacle)) return std::numeric_limits<double>::infinity();
    }
    // AABB pre-check against the threshold (the broad phase already did it for tree queries).
    const double aabb_distance = o1->getAABB().distance(o2->getAABB());
    if (aabb_distance > 0.0 && aabb_distance >= threshold) return std::numeric_limits<double>::infinity();
    // A separating-axis lower bound (a few support evaluations) settles most pairs whose AABBs overlap but whose
    // shapes are beyond the threshold (a mobile base's box against the arm above it) without the narrow phase.
    // (the axes stop once one settles the pair: only whether the bound reaches max(threshold, > 0) matters then)
    const double settled = threshold > 0.0    ? threshold
                           : threshold <= 0.0 ? std::numeric_limits<double>::denorm_min()
                                              : kInf;  // a NaN threshold: the full bound
    const double lower = separating_axes ? detail::separationLowerBound(*o1, *o2, settled) : -kInf;
    if (lower > 0.0 && lower >= threshold) return lower;
    auto named = [&]() {
      Contact c;
      c.link_a = i1->link;
      c.geom_a = i1->geom;
      c.name_a = link_names_[i1->link];
      c.geom_b = i2->geom;
      if (i2->link >= 0) {
        c.link_b = i2->link;
        c.name_b = link_names_[i2->link];
      } else {
        c.obstacle = i2->obstacle;
        c.name_b = obstacles_[i2->obstacle].name;
      }
      return c;
    };
    if (lower >= exact_below) {  // far enough for the caller: the bound will do
      Contact c = named();
      c.distance = lower;
      c.exact = false;
      out.push_back(std::move(c));
      return lower;
    }
    if (narrow) ++*narrow;
    const detail::PairDistance pd = detail::pairDistance(*o1, *o2);
    if (!(pd.distance < threshold)) return pd.distance;
    Contact c = named();
    c.local_b = i2->link >= 0 ? Eigen::Vector3d(link_pose_cache_[i2->link].inverse() * pd.point_b) : pd.point_b;
    c.distance = pd.distance;
    c.point_a = pd.point_a;
    c.point_b = pd.point_b;
    c.normal = pd.normal;
    c.local_a = link_pose_cache_[i1->link].inverse() * pd.point_a;
    out.push_back(std::move(c));
    return pd.distance;
  }

  static bool distanceCallback(fcl::CollisionObjectd* o1, fcl::CollisionObjectd* o2, void* cdata, double& dist) {
    Query& q = *static_cast<Query*>(cdata);
    CollisionScene& s = *q.scene;
    switch (q.mode) {
      case Mode::All: {
        s.pairCallback(o1, o2, q.threshold, *q.out, q.self_only, &q.narrow, q.exact_below);
        dist = pruneDistance(q.threshold);
        return false;
      }
      case Mode::First: {
        s.scratch_.clear();
        s.pairCallback(o1, o2, q.threshold, s.scratch_, false, &q.narrow);
        dist = pruneDistance(q.threshold);
        if (!s.scratch_.empty()) {
          q.found = true;
          return true;
        }
        return false;
      }
      case Mode::Min: {
        s.scratch_.clear();
        const double limit = q.best ? q.best->distance : q.threshold;
        s.pairCallback(o1, o2, std::isfinite(limit) ? limit : std::numeric_limits<double>::infinity(),
                       s.scratch_, false, &q.narrow);
        if (!s.scratch_.empty()) q.best = s.scratch_.front();
        const double cur = q.best ? q.best->distance : q.threshold;
        dist = std::isfinite(cur) ? pruneDistance(cur) : std::numeric_limits<double>::max();
        return false;
      }
    }
    return false;
  }

  // The link-link pairs a query must look at (link items on different links, not allowed), rebuilt when the
  // allowed-collision matrix changes: a robot's tree holds many adjacent, allowed pairs that FCL's self-distance
  // traversal would visit one by one.
  const std::vector<std::pair<int, int>>& selfPairs() {
    if (self_pairs_revision_ == acm_.revision()) return self_pairs_;
    self_pairs_.clear();
    for (int a = 0; a < static_cast<int>(link_items_.size()); ++a)
      for (int b = a + 1; b < static_cast<int>(link_items_.size()); ++b) {
        const int la = link_items_[a].link, lb = link_items_[b].link;
        if (la != lb && !acm_.linksAllowed(std::min(la, lb), std::max(la, lb))) self_pairs_.emplace_back(a, b);
      }
    self_pairs_revision_ = acm_.revision();
    return self_pairs_;
  }

  void runQuery(Query& q) {
    q.found = false;
    q.narrow = 0;
    if (!link_objects_.empty()) {
      if (q.mode == Mode::Min) {
        link_manager_->distance(&q, &CollisionScene::distanceCallback);
      } else {
        // All and First: the pairs the tree walk would skip (AABBs not closer than the threshold) are the ones
        // pairCallback rejects by its own AABB test, so the list of checked pairs gives the same contacts (in
        // another order: contacts() sorts them unless told not to) and the same verdict, without the tree walk.
        double dist = 0.0;
        for (const auto& [a, b] : selfPairs())
          if (distanceCallback(link_objects_[static_cast<std::size_t>(a)].get(),
                               link_objects_[static_cast<std::size_t>(b)].get(), &q, dist))
            break;
      }
      if (!(q.mode == Mode::First && q.found) && !q.self_only && !obstacle_objects_.empty())
        link_manager_->distance(obstacle_manager_.get(), &q, &CollisionScene::distanceCallback);
    }
    last_narrow_phase_ = q.narrow;
  }

  AllowedCollisionMatrix acm_;
  std::string model_name_;
  std::vector<std::string> link_names_;
  std::vector<char> link_has_geometry_;
  std::vector<Item> link_items_;
  std::vector<Item> obstacle_items_;
  std::vector<StaticObstacle> obstacles_;
  std::vector<std::unique_ptr<fcl::CollisionObjectd>> link_objects_;
  std::vector<std::unique_ptr<fcl::CollisionObjectd>> obstacle_objects_;
  // per link item, an object outside the broad phase for the single-pair queries (placedProbe())
  mutable std::vector<std::unique_ptr<fcl::CollisionObjectd>> probe_objects_;
  std::unique_ptr<fcl::DynamicAABBTreeCollisionManagerd> link_manager_;
  std::unique_ptr<fcl::DynamicAABBTreeCollisionManagerd> obstacle_manager_;
  std::vector<Eigen::Isometry3d, Eigen::aligned_allocator<Eigen::Isometry3d>> link_pose_cache_;
  std::vector<Contact> scratch_;
  int last_narrow_phase_ = 0;
  std::vector<std::pair<int, int>> self_pairs_;  // selfPairs(): link item pairs to check
  // the matrix's revision() they were built for (none yet: a revision the matrix never reaches)
  std::uint64_t self_pairs_revision_ = std::numeric_limits<std::uint64_t>::max();
};

}  // namespace vkc
