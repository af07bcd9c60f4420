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
#include <vector>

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

/// Whether FCL 0.7 has an exact dedicated intersection routine (with contacts) for the pair: sphere–sphere,
/// sphere–box, sphere–capsule. The other pairs get their normal from refinePenetration(): box–box by the
/// separating-axis theorem over its 15 axes (FCL's box-box depth is too large for some edge-edge contacts), the
/// others (libccd's MPR is approximate) by a multi-start minimization of the projection overlap.
inline bool exactContacts(const fcl::CollisionGeometryd& a, const fcl::CollisionGeometryd& b) {
  const fcl::NODE_TYPE ta = a.getNodeType(), tb = b.getNodeType();
  auto sphereWith = [](fcl::NODE_TYPE s, fcl::NODE_TYPE o) {
    return s == fcl::GEOM_SPHERE && (o == fcl::GEOM_SPHERE || o == fcl::GEOM_BOX || o == fcl::GEOM_CAPSULE);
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

/// A posed convex primitive with its support function (box, sphere, cylinder, capsule).
struct Support {
  fcl::NODE_TYPE type = fcl::BV_UNKNOWN;
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  Eigen::Vector3d half = Eigen::Vector3d::Zero();  // box half sizes
  double radius = 0.0, half_length = 0.0;

  /// Set up from an FCL object; false for geometry without an analytic support function (meshes, ...).
  bool init(const fcl::CollisionObjectd& o) {
    const fcl::CollisionGeometryd& g = *o.collisionGeometry();
    R = o.getTransform().linear();
    c = o.getTransform().translation();
    type = g.getNodeType();
    switch (type) {
      case fcl::GEOM_BOX: half = 0.5 * static_cast<const fcl::Boxd&>(g).side; return true;
      case fcl::GEOM_SPHERE: radius = static_cast<const fcl::Sphered&>(g).radius; return true;
      case fcl::GEOM_CYLINDER:
        radius = static_cast<const fcl::Cylinderd&>(g).radius;
        half_length = 0.5 * static_cast<const fcl::Cylinderd&>(g).lz;
        return true;
      case fcl::GEOM_CAPSULE:
        radius = static_cast<const fcl::Capsuled&>(g).radius;
        half_length = 0.5 * static_cast<const fcl::Capsuled&>(g).lz;
        return true;
      default: return false;
    }
  }
  /// h(u) = max over the shape of u.x for a unit u (world).
  double value(const Eigen::Vector3d& u) const {
    const Eigen::Vector3d l = R.transpose() * u;
    double h = u.dot(c);
    switch (type) {
      case fcl::GEOM_BOX: h += half.x() * std::abs(l.x()) + half.y() * std::abs(l.y()) + half.z() * std::abs(l.z()); break;
      case fcl::GEOM_SPHERE: h += radius; break;
      case fcl::GEOM_CYLINDER:
        h += half_length * std::abs(l.z()) + radius * std::sqrt(std::max(0.0, l.x() * l.x() + l.y() * l.y()));
        break;
      case fcl::GEOM_CAPSULE: h += half_length * std::abs(l.z()) + radius; break;
      default: break;
    }
    return h;
  }
  /// A point attaining h(u); where the support set is a face or an edge, the one closest to `hint` (world).
  Eigen::Vector3d point(const Eigen::Vector3d& u, const Eigen::Vector3d& hint) const {
    const double eps = 1e-6;
    const Eigen::Vector3d l = R.transpose() * u, hl = R.transpose() * (hint - c);
    auto pick = [eps](double dir, double hint_coord, double extent) {
      if (dir > eps) return extent;
      if (dir < -eps) return -extent;
      return std::clamp(hint_coord, -extent, extent);
    };
    Eigen::Vector3d x = Eigen::Vector3d::Zero();
    switch (type) {
      case fcl::GEOM_BOX:
        for (int i = 0; i < 3; ++i) x[i] = pick(l[i], hl[i], half[i]);
        break;
      case fcl::GEOM_SPHERE: x = radius * l; break;
      case fcl::GEOM_CYLINDER: {
        x.z() = pick(l.z(), hl.z(), half_length);
        const Eigen::Vector2d rho(l.x(), l.y());
        Eigen::Vector2d p;
        if (rho.norm() > eps) {
          p = radius * rho.normalized();
        } else {
          p = Eigen::Vector2d(hl.x(), hl.y());
          if (p.norm() > radius) p *= radius / p.norm();
        }
        x.x() = p.x();
        x.y() = p.y();
        break;
      }
      case fcl::GEOM_CAPSULE: x = Eigen::Vector3d(0, 0, pick(l.z(), hl.z(), half_length)) + radius * l; break;
      default: break;
    }
    return c + R * x;
  }
  /// Unit directions worth trying as the penetration normal: the shape's face normals / axis.
  void axes(std::vector<Eigen::Vector3d>& out) const {
    if (type == fcl::GEOM_BOX) {
      for (int i = 0; i < 3; ++i) {
        out.push_back(R.col(i));
        out.push_back(-R.col(i));
      }
    } else if (type == fcl::GEOM_CYLINDER || type == fcl::GEOM_CAPSULE) {
      out.push_back(R.col(2));
      out.push_back(-R.col(2));
    }
  }
};

/// Overlap of the projections of A and B on u: translating B by overlap(u) u separates them; the penetration
/// depth is its minimum over unit directions (separating-axis theorem for convex sets).
inline double overlap(const Support& A, const Support& B, const Eigen::Vector3d& u) {
  return A.value(u) + B.value(-u);
}

/// Unit directions spread evenly over the sphere (Fibonacci lattice), the coarse grid of refinePenetration().
inline const std::vector<Eigen::Vector3d>& sphereDirections() {
  static const std::vector<Eigen::Vector3d> dirs = [] {
    const int n = 240;
    std::vector<Eigen::Vector3d> d;
    const double golden = 3.14159265358979323846 * (3.0 - std::sqrt(5.0));
    for (int i = 0; i < n; ++i) {
      const double z = 1.0 - (2.0 * i + 1.0) / n, r = std::sqrt(1.0 - z * z), phi = golden * i;
      d.emplace_back(r * std::cos(phi), r * std::sin(phi), z);
    }
    return d;
  }();
  return dirs;
}

/// Closest pair between the support sets of A along u and of B along -u (faces, edges or points), by alternating
/// projections from a hint: the touching features' contact point, needed for the rotational part of the gradient.
inline void supportPair(const Support& A, const Support& B, const Eigen::Vector3d& u, const Eigen::Vector3d& hint,
                        Eigen::Vector3d& pa, Eigen::Vector3d& pb) {
  pb = B.point(-u, hint);
  pa = A.point(u, pb);
  for (int it = 0; it < 200; ++it) {
    const Eigen::Vector3d nb = B.point(-u, pa);
    const Eigen::Vector3d na = A.point(u, nb);
    const double change = (na - pa).squaredNorm() + (nb - pb).squaredNorm();
    pa = na;
    pb = nb;
    if (change < 1e-26) break;
  }
}

/// Local minimization of overlap(u) on the sphere from u: a pattern search whose 8 directions rotate from one
/// iteration to the next (so it does not stall in the creases a box's support function has), the negative
/// gradient tried first, steps shrinking to 1e-10 rad; then a polish by the fixed point
/// \f$u \leftarrow (s_A(u) - s_B(-u)) / \|\cdot\|\f$ of the support points, which lands exactly on creases.
inline double refineDirection(const Support& A, const Support& B, Eigen::Vector3d& u, double step) {
  double best = overlap(A, B, u);
  double angle = 0.0;
  for (int it = 0; it < 500 && step > 1e-10; ++it) {
    const Eigen::Vector3d e1 = u.unitOrthogonal(), e2 = u.cross(e1);
    const Eigen::Vector3d g = A.point(u, A.c) - B.point(-u, B.c);  // gradient of overlap (where smooth)
    const Eigen::Vector3d gt = g - g.dot(u) * u;
    const double gn = gt.norm();
    bool improved = false;
    for (int k = -1; k < 8 && !improved; ++k) {
      Eigen::Vector3d d;
      if (k < 0) {
        if (gn <= 1e-12) continue;
        d = -gt / gn;
      } else {
        const double a = angle + k * 0.78539816339744831;
        d = std::cos(a) * e1 + std::sin(a) * e2;
      }
      const Eigen::Vector3d v = (u + step * d).normalized();
      const double o = overlap(A, B, v);
      if (o < best - 1e-15) {
        best = o;
        u = v;
        improved = true;
      }
    }
    angle += 0.61803398874989485;  // golden-ratio turn of the pattern
    step = improved ? step * 1.5 : step * 0.5;
  }
  Eigen::Vector3d pa, pb;
  for (int it = 0; it < 30; ++it) {
    supportPair(A, B, u, it == 0 ? A.c : pb, pa, pb);
    Eigen::Vector3d v = pa - pb;
    const double len = v.norm();
    if (len < 1e-12) break;
    v /= len;
    const double o = overlap(A, B, v);
    if (!(o < best - 1e-15)) break;
    best = o;
    u = v;
  }
  return best;
}

/// The direction of least overlap (the penetration normal, from A to B): overlap(u) is evaluated on a coarse
/// grid of 240 directions plus the candidates (MPR's normal n0, face normals, axes, the centre line); the best
/// ones at least 25 degrees apart (up to four) are refined locally and the best result is kept. overlap(u) has several local minima (a capsule crossing
/// the edge of a thin plate), hence the multi-start.
inline Eigen::Vector3d refinePenetration(const Support& A, const Support& B, const Eigen::Vector3d& n0) {
  std::vector<Eigen::Vector3d> cand{n0};
  cand.reserve(280);
  A.axes(cand);
  B.axes(cand);
  // edge-edge directions: cross products of the box edges / cylinder and capsule axes of A and B
  auto edgeDirs = [](const Support& S) {
    std::vector<Eigen::Vector3d> e;
    if (S.type == fcl::GEOM_BOX) for (int i = 0; i < 3; ++i) e.push_back(S.R.col(i));
    if (S.type == fcl::GEOM_CYLINDER || S.type == fcl::GEOM_CAPSULE) e.push_back(S.R.col(2));
    return e;
  };
  for (const auto& ea : edgeDirs(A))
    for (const auto& eb : edgeDirs(B)) {
      const Eigen::Vector3d x = ea.cross(eb);
      if (x.norm() < 1e-9) continue;
      cand.push_back(x.normalized());
      cand.push_back(-x.normalized());
    }
  if (A.type == fcl::GEOM_BOX && B.type == fcl::GEOM_BOX) {
    // separating-axis theorem: the minimum overlap of two boxes is attained on one of these 15 axes
    Eigen::Vector3d u = n0;
    double best = overlap(A, B, u);
    for (const auto& v : cand) {
      const double o = overlap(A, B, v);
      if (o < best) {
        best = o;
        u = v;
      }
    }
    return u;
  }
  const Eigen::Vector3d dc = B.c - A.c;
  if (dc.norm() > 1e-12) cand.push_back(dc.normalized());
  for (const auto& d : sphereDirections()) cand.push_back(d);
  // up to four starts: the best directions at least 25 degrees apart (one per basin of overlap(u))
  std::vector<std::pair<double, int>> order;
  order.reserve(cand.size());
  for (int i = 0; i < static_cast<int>(cand.size()); ++i) order.emplace_back(overlap(A, B, cand[i]), i);
  std::sort(order.begin(), order.end());
  std::vector<int> starts;
  for (const auto& oi : order) {
    bool far = true;
    for (int s : starts) far = far && cand[s].dot(cand[oi.second]) < 0.94;
    if (far) starts.push_back(oi.second);
    if (starts.size() == 8) break;
  }
  Eigen::Vector3d u_best = cand[order.front().second];
  double best = 1e300;
  for (int s : starts) {
    Eigen::Vector3d u = cand[s];
    const double o = refineDirection(A, B, u, 0.1);
    if (o < best) {
      best = o;
      u_best = u;
    }
  }
  return u_best;
}

/// Closest points between segments [p1, q1] and [p2, q2] (Ericson, Real-Time Collision Detection, 5.1.9).
inline void closestSegmentPoints(const Eigen::Vector3d& p1, const Eigen::Vector3d& q1, const Eigen::Vector3d& p2,
                                 const Eigen::Vector3d& q2, Eigen::Vector3d& c1, Eigen::Vector3d& c2) {
  const Eigen::Vector3d d1 = q1 - p1, d2 = q2 - p2, r = p1 - p2;
  const double a = d1.squaredNorm(), e = d2.squaredNorm(), f = d2.dot(r);
  double s = 0.0, t = 0.0;
  if (a <= 1e-18 && e <= 1e-18) {
    s = t = 0.0;
  } else if (a <= 1e-18) {
    t = std::clamp(f / e, 0.0, 1.0);
  } else {
    const double c = d1.dot(r);
    if (e <= 1e-18) {
      s = std::clamp(-c / a, 0.0, 1.0);
    } else {
      const double b = d1.dot(d2), denom = a * e - b * b;
      s = denom > 1e-18 ? std::clamp((b * f - c * e) / denom, 0.0, 1.0) : 0.0;
      t = (b * s + f) / e;
      if (t < 0.0) {
        t = 0.0;
        s = std::clamp(-c / a, 0.0, 1.0);
      } else if (t > 1.0) {
        t = 1.0;
        s = std::clamp((b - c) / a, 0.0, 1.0);
      }
    }
  }
  c1 = p1 + s * d1;
  c2 = p2 + t * d2;
}

/// Penetration from FCL contacts (the deepest contact; the centroid of the contacts sharing the deepest depth
/// and normal, i.e. a face contact). For primitives the normal is refined to the direction of least overlap
/// (FCL's dedicated routines are exact already) and the witness points are the support points of A along +n and
/// of B along -n at the contact's lateral position, so that point_b - point_a = distance * normal.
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
  out.valid = true;
  Support A, B;
  if (A.init(a) && B.init(b) && A.type == fcl::GEOM_CAPSULE && B.type == fcl::GEOM_CAPSULE) {
    // exact: distance between the axis segments minus the radii
    const Eigen::Vector3d p1 = A.c - A.half_length * A.R.col(2), q1 = A.c + A.half_length * A.R.col(2);
    const Eigen::Vector3d p2 = B.c - B.half_length * B.R.col(2), q2 = B.c + B.half_length * B.R.col(2);
    Eigen::Vector3d c1, c2;
    closestSegmentPoints(p1, q1, p2, q2, c1, c2);
    const Eigen::Vector3d v = c2 - c1;
    if (v.norm() > 1e-9) {
      const Eigen::Vector3d nn = v.normalized();
      out.normal = nn;
      out.distance = v.norm() - A.radius - B.radius;
      out.point_a = c1 + A.radius * nn;
      out.point_b = out.point_a + out.distance * nn;
      return true;
    }
  }
  if (A.init(a) && B.init(b)) {
    const bool exact = exactContacts(*a.collisionGeometry(), *b.collisionGeometry());
    if (!exact) n = refinePenetration(A, B, n);
    const double sa = A.value(n), sb = -B.value(-n);
    depth = std::max(sa - sb, 0.0);
    out.normal = n;
    out.distance = -depth;
    // Support points of A along +n and of B along -n; where a support set is a face or an edge, the closest pair
    // between the two support sets (so a vertex-face contact gets the vertex, an edge-edge contact the crossing).
    Eigen::Vector3d pa, pb;
    supportPair(A, B, n, pos, pa, pb);
    const Eigen::Vector3d mid = 0.5 * (pa + pb);
    out.point_a = mid + (sa - n.dot(mid)) * n;
    out.point_b = mid + (sb - n.dot(mid)) * n;
    return true;
  }
  depth = std::max(depth, 0.0);
  out.normal = n;
  out.distance = -depth;
  out.point_a = pos + 0.5 * depth * n;
  out.point_b = pos - 0.5 * depth * n;
  return true;
}

/// Signed distance between two FCL objects (policy documented at CollisionScene). libccd's EPA (FCL's signed
/// distance) is never called: in the Debian build of FCL 0.7 it can fail an assertion and abort on some
/// configurations. Separated pairs: GJK distance and closest points; penetrating pairs: penetrationByContacts().
inline PairDistance pairDistance(const fcl::CollisionObjectd& a, const fcl::CollisionObjectd& b) {
  PairDistance out;
  fcl::DistanceRequestd req(true, false, 0.0, 0.0, 1e-9, fcl::GST_LIBCCD);
  fcl::DistanceResultd res;
  bool ok = true;
  try {
    fcl::distance(&a, &b, req, res);
  } catch (const std::exception&) {
    ok = false;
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
  if (penetrationByContacts(a, b, out)) return out;
  // Touching without a reported contact: distance 0, normal between the AABB centres.
  out.distance = (ok && std::isfinite(d)) ? std::clamp(d, 0.0, 1e-9) : 0.0;
  out.point_a = (ok && pa.allFinite()) ? pa : a.getAABB().center();
  out.point_b = (ok && pb.allFinite()) ? pb : b.getAABB().center();
  const Eigen::Vector3d n = b.getAABB().center() - a.getAABB().center();
  out.normal = n.norm() > 1e-12 ? Eigen::Vector3d(n.normalized()) : Eigen::Vector3d::UnitZ();
  out.valid = true;
  return out;
}

}  // namespace vkc::detail
