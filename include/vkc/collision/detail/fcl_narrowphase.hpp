/// @file
/// @brief Internals of the collision module: Shape -> FCL geometry, the signed-distance narrow phase.
#pragma once

#include <fcl/fcl.h>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <exception>
#include <limits>
#include <memory>

#include "vkc/core/exceptions.hpp"
#include "vkc/model/geometry.hpp"

namespace vkc::detail {

/// FCL geometry for a vkc Shape: primitives native, meshes as a BVH of OBBRSS nodes.
inline std::shared_ptr<fcl::CollisionGeometryd> makeFclGeometry(const Shape& s, const std::string& owner) {
  switch (s.type) {
    case ShapeType::Box:
      check(s.size.allFinite() && s.size.minCoeff() > 0.0, owner, ": box sizes must be finite and > 0, got [",
            s.size.transpose(), "]");
      return std::make_shared<fcl::Boxd>(s.size.x(), s.size.y(), s.size.z());
    case ShapeType::Cylinder:
      check(std::isfinite(s.radius) && s.radius > 0.0 && std::isfinite(s.length) && s.length > 0.0, owner,
            ": cylinder radius and length must be finite and > 0, got radius ", s.radius, ", length ", s.length);
      return std::make_shared<fcl::Cylinderd>(s.radius, s.length);
    case ShapeType::Sphere:
      check(std::isfinite(s.radius) && s.radius > 0.0, owner, ": sphere radius must be finite and > 0, got ",
            s.radius);
      return std::make_shared<fcl::Sphered>(s.radius);
    case ShapeType::Capsule:
      check(std::isfinite(s.radius) && s.radius > 0.0 && std::isfinite(s.length) && s.length >= 0.0, owner,
            ": capsule radius must be > 0 and length >= 0, got radius ", s.radius, ", length ", s.length);
      return std::make_shared<fcl::Capsuled>(s.radius, s.length);
    case ShapeType::Mesh: {
      check(s.mesh != nullptr && !s.mesh->triangles.empty(), owner, ": mesh '", s.mesh_uri,
            "' has no triangles");
      auto bvh = std::make_shared<fcl::BVHModel<fcl::OBBRSSd>>();
      std::vector<fcl::Vector3d> v(s.mesh->vertices.begin(), s.mesh->vertices.end());
      std::vector<fcl::Triangle> t;
      t.reserve(s.mesh->triangles.size());
      const int nv = static_cast<int>(v.size());
      for (const auto& tri : s.mesh->triangles) {
        check(tri.minCoeff() >= 0 && tri.maxCoeff() < nv, owner, ": mesh '", s.mesh_uri,
              "' has a triangle index out of range");
        t.emplace_back(tri[0], tri[1], tri[2]);
      }
      bvh->beginModel(static_cast<int>(t.size()), nv);
      bvh->addSubModel(v, t);
      bvh->endModel();
      return bvh;
    }
  }
  throw InvalidArgument(detail::cat(owner, ": unknown shape type"));
}

/// Radius of a ball about the shape's origin that contains the shape.
inline double boundingRadius(const Shape& s) {
  switch (s.type) {
    case ShapeType::Box: return 0.5 * s.size.norm();
    case ShapeType::Cylinder: return std::hypot(s.radius, 0.5 * s.length);
    case ShapeType::Sphere: return s.radius;
    case ShapeType::Capsule: return s.radius + 0.5 * s.length;
    case ShapeType::Mesh: {
      double r = 0.0;
      if (s.mesh)
        for (const auto& v : s.mesh->vertices) r = std::max(r, v.norm());
      return r;
    }
  }
  return 0.0;
}

/// Whether FCL has an exact dedicated intersection routine (with contacts) for the pair, or a mesh is involved
/// (then FCL's own signed distance falls back to triangle contacts anyway). Such pairs take their penetration
/// from collide(); the others from libccd's EPA (GJK signed distance).
inline bool penetrationFromContacts(const fcl::CollisionGeometryd& a, const fcl::CollisionGeometryd& b) {
  const fcl::NODE_TYPE ta = a.getNodeType(), tb = b.getNodeType();
  if (a.getObjectType() == fcl::OT_BVH || b.getObjectType() == fcl::OT_BVH) return true;
  if (ta == fcl::GEOM_BOX && tb == fcl::GEOM_BOX) return true;
  auto sphereWith = [](fcl::NODE_TYPE s, fcl::NODE_TYPE o) {
    return s == fcl::GEOM_SPHERE &&
           (o == fcl::GEOM_SPHERE || o == fcl::GEOM_BOX || o == fcl::GEOM_CAPSULE || o == fcl::GEOM_CYLINDER);
  };
  return sphereWith(ta, tb) || sphereWith(tb, ta);
}

/// Result of one narrow-phase query between two FCL objects.
struct PairDistance {
  double distance = std::numeric_limits<double>::infinity();  // signed, < 0 when penetrating
  Eigen::Vector3d point_a = Eigen::Vector3d::Zero();           // world witness point on A
  Eigen::Vector3d point_b = Eigen::Vector3d::Zero();           // world witness point on B
  Eigen::Vector3d normal = Eigen::Vector3d::UnitX();           // unit, from A to B
  bool valid = false;
};

/// Support value \f$\max_{x \in S} u^\top x\f$ of a posed primitive (box, sphere, cylinder, capsule) along a unit
/// direction u; false for other geometry (meshes).
inline bool supportValue(const fcl::CollisionObjectd& o, const Eigen::Vector3d& u, double& value) {
  const fcl::CollisionGeometryd& g = *o.collisionGeometry();
  const Eigen::Isometry3d T(o.getTransform().matrix());
  const Eigen::Vector3d ul = T.linear().transpose() * u;  // direction in the shape frame
  const double c = u.dot(T.translation());
  switch (g.getNodeType()) {
    case fcl::GEOM_BOX: {
      const Eigen::Vector3d h = 0.5 * static_cast<const fcl::Boxd&>(g).side;
      value = c + h.x() * std::abs(ul.x()) + h.y() * std::abs(ul.y()) + h.z() * std::abs(ul.z());
      return true;
    }
    case fcl::GEOM_SPHERE:
      value = c + static_cast<const fcl::Sphered&>(g).radius;
      return true;
    case fcl::GEOM_CYLINDER: {
      const auto& cy = static_cast<const fcl::Cylinderd&>(g);
      value = c + 0.5 * cy.lz * std::abs(ul.z()) + cy.radius * std::sqrt(std::max(0.0, 1.0 - ul.z() * ul.z()));
      return true;
    }
    case fcl::GEOM_CAPSULE: {
      const auto& ca = static_cast<const fcl::Capsuled&>(g);
      value = c + 0.5 * ca.lz * std::abs(ul.z()) + ca.radius;
      return true;
    }
    default:
      return false;
  }
}

/// Penetration from FCL contacts: the deepest contact; when several contacts share the deepest depth and normal
/// (a face contact), their centroid. Witness points straddle the contact point along the normal so that
/// point_b - point_a = distance * normal.
inline bool penetrationByContacts(const fcl::CollisionObjectd& a, const fcl::CollisionObjectd& b, PairDistance& out) {
  fcl::CollisionRequestd req(8, true);
  req.gjk_solver_type = fcl::GST_LIBCCD;
  fcl::CollisionResultd res;
  try {
    fcl::collide(&a, &b, req, res);
  } catch (const std::exception&) {
    return false;
  }
  if (!res.isCollision() || res.numContacts() == 0) return false;
  double depth = -std::numeric_limits<double>::infinity();
  size_t best = 0;
  for (size_t i = 0; i < res.numContacts(); ++i)
    if (res.getContact(i).penetration_depth > depth) {
      depth = res.getContact(i).penetration_depth;
      best = i;
    }
  Eigen::Vector3d n = res.getContact(best).normal;
  if (!n.allFinite() || n.norm() < 1e-12) return false;
  n.normalize();
  Eigen::Vector3d pos = Eigen::Vector3d::Zero();
  int count = 0;
  for (size_t i = 0; i < res.numContacts(); ++i) {
    const auto& c = res.getContact(i);
    if (c.penetration_depth >= depth - 1e-9 && c.normal.normalized().dot(n) > 1.0 - 1e-9) {
      pos += c.pos;
      ++count;
    }
  }
  pos /= count;
  out.normal = n;
  out.valid = true;
  double sa = 0.0, sb = 0.0;
  if (supportValue(a, n, sa) && supportValue(b, -n, sb)) {
    // Deepest points along n: A's support plane along +n and B's along -n, at the contact's lateral position.
    sb = -sb;
    depth = std::max(sa - sb, 0.0);
    out.distance = -depth;
    out.point_a = pos + (sa - n.dot(pos)) * n;
    out.point_b = pos + (sb - n.dot(pos)) * n;
    return true;
  }
  depth = std::max(depth, 0.0);
  out.distance = -depth;
  out.point_a = pos + 0.5 * depth * n;
  out.point_b = pos - 0.5 * depth * n;
  return true;
}

/// Signed distance between two FCL objects (see CollisionScene for the policy).
inline PairDistance pairDistance(const fcl::CollisionObjectd& a, const fcl::CollisionObjectd& b) {
  PairDistance out;
  const bool by_contacts = penetrationFromContacts(*a.collisionGeometry(), *b.collisionGeometry());
  fcl::DistanceRequestd req(true, !by_contacts, 0.0, 0.0, 1e-9, fcl::GST_LIBCCD);
  fcl::DistanceResultd res;
  bool ok = true;
  try {
    fcl::distance(&a, &b, req, res);
  } catch (const std::exception&) {
    ok = false;  // libccd EPA throws on some touching configurations; fall back to contacts
  }
  const Eigen::Vector3d pa = res.nearest_points[0], pb = res.nearest_points[1];
  const double d = res.min_distance;
  if (ok && std::isfinite(d) && d > 1e-9 && pa.allFinite() && pb.allFinite()) {
    const Eigen::Vector3d diff = pb - pa;
    const double len = diff.norm();
    if (len > 1e-12) {
      out.distance = d;
      out.point_a = pa;
      out.point_b = pb;
      out.normal = diff / len;
      out.valid = true;
      return out;
    }
  }
  if (ok && !by_contacts && std::isfinite(d) && d <= 0.0 && pa.allFinite() && pb.allFinite()) {
    // EPA: pa, pb are the deepest points of A in B and of B in A, pb - pa = d n.
    const Eigen::Vector3d diff = pa - pb;
    const double len = diff.norm();
    if (len > 1e-9 && std::abs(len + d) < 1e-6 + 1e-3 * len) {
      out.distance = d;
      out.point_a = pa;
      out.point_b = pb;
      out.normal = diff / len;
      out.valid = true;
      return out;
    }
  }
  if (penetrationByContacts(a, b, out)) return out;
  // Touching without a reported contact (or every routine failed): distance 0, normal between the AABB centres.
  out.distance = (ok && std::isfinite(d)) ? std::max(d, 0.0) : 0.0;
  out.point_a = (ok && pa.allFinite()) ? pa : a.getAABB().center();
  out.point_b = (ok && pb.allFinite()) ? pb : b.getAABB().center();
  Eigen::Vector3d n = b.getAABB().center() - a.getAABB().center();
  out.normal = n.norm() > 1e-12 ? Eigen::Vector3d(n.normalized()) : Eigen::Vector3d::UnitZ();
  out.valid = true;
  return out;
}

}  // namespace vkc::detail
