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

#include "vkc/collision/detail/gjk.hpp"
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
/// sphere–box, sphere–capsule. Capsule–box, sphere–cylinder (pairDistance()), cylinder–box and capsule–capsule
/// (penetrationByContacts()) have their own exact paths; the other pairs get their normal from
/// refinePenetration(): box–box by the separating-axis theorem over its 15 axes (FCL's box-box depth is too large
/// for some edge-edge contacts), the others (libccd's MPR is approximate) by a minimization of the overlap.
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
  double value(const Eigen::Vector3d& u) const { return u.dot(c) + extent(R.transpose() * u); }
  /// max over the centred, unrotated shape of l.x for a unit l (shape frame): the support value minus u.c.
  double extent(const Eigen::Vector3d& l) const {
    switch (type) {
      case fcl::GEOM_BOX: return half.x() * std::abs(l.x()) + half.y() * std::abs(l.y()) + half.z() * std::abs(l.z());
      case fcl::GEOM_SPHERE: return radius;
      case fcl::GEOM_CYLINDER:
        return half_length * std::abs(l.z()) + radius * std::sqrt(std::max(0.0, l.x() * l.x() + l.y() * l.y()));
      case fcl::GEOM_CAPSULE: return half_length * std::abs(l.z()) + radius;
      default: return 0.0;
    }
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
                        Eigen::Vector3d& pa, Eigen::Vector3d& pb, int max_iter = 200) {
  pb = B.point(-u, hint);
  pa = A.point(u, pb);
  for (int it = 0; it < max_iter; ++it) {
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
inline double refineDirection(const Support& A, const Support& B, Eigen::Vector3d& u, double step,
                              int max_iter = 500, int polish_iter = 30, int polish_pair_iter = 200) {
  double best = overlap(A, B, u);
  double angle = 0.0;
  for (int it = 0; it < max_iter && step > 1e-10; ++it) {
    const Eigen::Vector3d e1 = u.unitOrthogonal(), e2 = u.cross(e1);
    const Eigen::Vector3d g = A.point(u, A.c) - B.point(-u, B.c);  // gradient of overlap (where smooth)
    const Eigen::Vector3d gt = g - g.dot(u) * u;
    const double gn = gt.norm();
    bool improved = false;
    double ca = std::cos(angle), sa = std::sin(angle);  // pattern direction k: angle + k pi/4, by rotation
    constexpr double r45 = 0.70710678118654752;
    for (int k = -1; k < 8 && !improved; ++k) {
      Eigen::Vector3d d;
      if (k < 0) {
        if (gn <= 1e-12) continue;
        d = -gt / gn;
      } else {
        if (k > 0) {
          const double c2 = r45 * (ca - sa), s2 = r45 * (sa + ca);
          ca = c2;
          sa = s2;
        }
        d = ca * e1 + sa * e2;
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
  for (int it = 0; it < polish_iter; ++it) {
    supportPair(A, B, u, it == 0 ? A.c : pb, pa, pb, polish_pair_iter);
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

/// Closest point parameter of the segment \f$p + t\,d,\ t \in [0, 1]\f$ to the solid box \f$[-h, h]\f$ (all in box
/// coordinates): the squared distance is convex and piecewise quadratic in t with breakpoints where a coordinate
/// crosses a slab boundary, so it is minimized exactly piece by piece. Returns the squared distance, t in `t_out`.
inline double segmentBoxClosest(const Eigen::Vector3d& p, const Eigen::Vector3d& d, const Eigen::Vector3d& h,
                                double& t_out) {
  auto sq = [&](double t) {
    double s = 0.0;
    for (int i = 0; i < 3; ++i) {
      const double x = p[i] + t * d[i];
      const double e = x > h[i] ? x - h[i] : (x < -h[i] ? x + h[i] : 0.0);
      s += e * e;
    }
    return s;
  };
  double ts[8];
  int n = 0;
  ts[n++] = 0.0;
  ts[n++] = 1.0;
  for (int i = 0; i < 3; ++i)
    if (std::abs(d[i]) > 1e-300)
      for (double b : {h[i], -h[i]}) {
        const double t = (b - p[i]) / d[i];
        if (t > 0.0 && t < 1.0) ts[n++] = t;
      }
  for (int i = 1; i < n; ++i)  // insertion sort of at most 8 breakpoints
    for (int j = i; j > 0 && ts[j - 1] > ts[j]; --j) std::swap(ts[j - 1], ts[j]);
  double best = sq(0.0);
  t_out = 0.0;
  auto tryT = [&](double t) {
    const double v = sq(t);
    if (v < best) {
      best = v;
      t_out = t;
    }
  };
  tryT(1.0);
  for (int k = 0; k + 1 < n; ++k) {
    const double a = ts[k], b = ts[k + 1];
    tryT(a);
    if (b - a <= 0.0) continue;
    const double mid = 0.5 * (a + b);
    double A = 0.0, B = 0.0;  // active quadratic: sum (p_i - bound_i + t d_i)^2
    for (int i = 0; i < 3; ++i) {
      const double x = p[i] + mid * d[i];
      const double bound = x > h[i] ? h[i] : (x < -h[i] ? -h[i] : std::numeric_limits<double>::quiet_NaN());
      if (std::isnan(bound)) continue;
      A += d[i] * d[i];
      B += d[i] * (p[i] - bound);
    }
    if (A > 0.0) tryT(std::clamp(-B / A, a, b));
  }
  return best;
}

/// Whether a Support pair is (box, cylinder/capsule) in some order; `box` / `round` get the roles.
inline bool boxWith(const Support& A, const Support& B, fcl::NODE_TYPE other, const Support*& box,
                    const Support*& round) {
  if (A.type == fcl::GEOM_BOX && B.type == other) {
    box = &A;
    round = &B;
    return true;
  }
  if (B.type == fcl::GEOM_BOX && A.type == other) {
    box = &B;
    round = &A;
    return true;
  }
  return false;
}

/// Fill `out` from a penetration normal n (A to B): depth = overlap(n) >= 0, witness points the closest pair of
/// the support sets of A along +n and of B along -n (from `hint`), projected so that p_B - p_A = d n.
inline void fillFromNormal(const Support& A, const Support& B, const Eigen::Vector3d& n, const Eigen::Vector3d& hint,
                           PairDistance& out) {
  const double sa = A.value(n), sb = -B.value(-n);
  out.normal = n;
  out.distance = -std::max(sa - sb, 0.0);
  Eigen::Vector3d pa, pb;
  supportPair(A, B, n, hint, pa, pb);
  const Eigen::Vector3d mid = 0.5 * (pa + pb);
  out.point_a = mid + (sa - n.dot(mid)) * n;
  out.point_b = mid + (sb - n.dot(mid)) * n;
  out.valid = true;
}

/// Index of the least overlap among `cand` (unit directions); its value in `best`.
inline int bestCandidate(const Support& A, const Support& B, const std::vector<Eigen::Vector3d>& cand, double& best) {
  int k = 0;
  best = std::numeric_limits<double>::infinity();
  for (int i = 0; i < static_cast<int>(cand.size()); ++i) {
    const double o = overlap(A, B, cand[i]);
    if (o < best) {
      best = o;
      k = i;
    }
  }
  return k;
}

/// Minimum of overlap(u) over the great circle \f$u(\theta) = \cos\theta\, e_1 + \sin\theta\, e_2\f$ (e1, e2
/// orthonormal): 48 samples, then golden-section search (32 steps, to ~1e-7 rad) around the two best local minima
/// of the samples. Returns the minimum; the minimizer in `u`.
inline double minimizeOnCircle(const Support& A, const Support& B, const Eigen::Vector3d& e1, const Eigen::Vector3d& e2,
                               Eigen::Vector3d& u) {
  constexpr int N = 48;
  constexpr double step = 2.0 * 3.14159265358979323846 / N;
  static const std::vector<std::pair<double, double>> cs = [] {
    std::vector<std::pair<double, double>> v;
    for (int i = 0; i < N; ++i) v.emplace_back(std::cos(i * step), std::sin(i * step));
    return v;
  }();
  // overlap(u) = u.(cA - cB) + extA(RA^T u) + extB(-RB^T u), linear in (cos, sin) inside the extents
  const Eigen::Vector3d dc = A.c - B.c;
  const double c1 = e1.dot(dc), c2 = e2.dot(dc);
  const Eigen::Vector3d a1 = A.R.transpose() * e1, a2 = A.R.transpose() * e2;
  const Eigen::Vector3d b1 = -(B.R.transpose() * e1), b2 = -(B.R.transpose() * e2);
  auto ov = [&](double co, double si) {
    return co * c1 + si * c2 + A.extent(co * a1 + si * a2) + B.extent(co * b1 + si * b2);
  };
  auto ovAt = [&](double t) { return ov(std::cos(t), std::sin(t)); };
  double f[N];
  for (int i = 0; i < N; ++i) f[i] = ov(cs[i].first, cs[i].second);
  int m1 = -1, m2 = -1;  // the two best sampled local minima
  for (int i = 0; i < N; ++i) {
    const double l = f[(i + N - 1) % N], r = f[(i + 1) % N];
    if (!(f[i] <= l && f[i] <= r)) continue;
    if (m1 < 0 || f[i] < f[m1]) {
      m2 = m1;
      m1 = i;
    } else if (m2 < 0 || f[i] < f[m2]) {
      m2 = i;
    }
  }
  if (m1 < 0) m1 = 0;
  double best = f[m1], t_best = m1 * step;
  for (int m : {m1, m2}) {
    if (m < 0) continue;
    double a = (m - 1) * step, b = (m + 1) * step;
    const double g = 0.61803398874989485;
    double x1 = b - g * (b - a), x2 = a + g * (b - a);
    double f1 = ovAt(x1), f2 = ovAt(x2);
    for (int it = 0; it < 32; ++it) {
      if (f1 < f2) {
        b = x2;
        x2 = x1;
        f2 = f1;
        x1 = b - g * (b - a);
        f1 = ovAt(x1);
      } else {
        a = x1;
        x1 = x2;
        f1 = f2;
        x2 = a + g * (b - a);
        f2 = ovAt(x2);
      }
    }
    const double x = f1 < f2 ? x1 : x2, fx = std::min(f1, f2);
    if (fx < best) {
      best = fx;
      t_best = x;
    }
  }
  u = std::cos(t_best) * e1 + std::sin(t_best) * e2;
  return overlap(A, B, u);
}

/// Candidate normals for a pair: n0 (may be zero: skipped), ± face normals and axes, ± cross products of box
/// edges / cylinder and capsule axes of A with those of B.
inline void discreteCandidates(const Support& A, const Support& B, const Eigen::Vector3d& n0,
                               std::vector<Eigen::Vector3d>& cand) {
  if (n0.norm() > 0.5) cand.push_back(n0);
  A.axes(cand);
  B.axes(cand);
  auto edgeDirs = [](const Support& S, Eigen::Vector3d* e) {
    if (S.type == fcl::GEOM_BOX) {
      for (int i = 0; i < 3; ++i) e[i] = S.R.col(i);
      return 3;
    }
    if (S.type == fcl::GEOM_CYLINDER || S.type == fcl::GEOM_CAPSULE) {
      e[0] = S.R.col(2);
      return 1;
    }
    return 0;
  };
  Eigen::Vector3d ea[3], eb[3];
  const int na = edgeDirs(A, ea), nb = edgeDirs(B, eb);
  for (int i = 0; i < na; ++i)
    for (int j = 0; j < nb; ++j) {
      const Eigen::Vector3d x = ea[i].cross(eb[j]);
      if (x.norm() < 1e-9) continue;
      cand.push_back(x.normalized());
      cand.push_back(-x.normalized());
    }
}

/// Exact signed distance between a capsule and a box (either order), separated or penetrating.
///
/// A capsule is its axis segment dilated by its radius r, so its signed distance to the box is that of the
/// segment minus r. While the segment stays outside the box (penetration depth < r, the usual case) this is the
/// segment–box distance (segmentBoxClosest()) minus r. Once the segment touches or enters the box, the depth is
/// r plus the segment–box penetration depth, which the separating-axis theorem gives exactly over the face
/// normals of their Minkowski difference (a zonotope generated by the three box edges and the segment): the three
/// box face normals and the segment direction crossed with the three box edges. Both branches meet at depth r
/// (continuous), witness points satisfy \f$p_B - p_A = d\,n\f$.
inline void capsuleBoxDistance(const Support& A, const Support& B, const Support& box, const Support& cap,
                               PairDistance& out) {
  const Eigen::Vector3d axis = cap.R.col(2);
  const Eigen::Vector3d p0 = box.R.transpose() * (cap.c - cap.half_length * axis - box.c);
  const Eigen::Vector3d d = box.R.transpose() * (2.0 * cap.half_length * axis);
  double t = 0.0;
  const double dist = std::sqrt(segmentBoxClosest(p0, d, box.half, t));
  if (dist > 1e-9) {
    const Eigen::Vector3d q = p0 + t * d, b = q.cwiseMax(-box.half).cwiseMin(box.half);
    const Eigen::Vector3d nb = box.R * ((q - b) / dist);  // from the box to the capsule
    const Eigen::Vector3d pbox = box.c + box.R * b, pcap = box.c + box.R * q - cap.radius * nb;
    const bool cap_is_a = &cap == &A;
    out.distance = dist - cap.radius;
    out.normal = cap_is_a ? Eigen::Vector3d(-nb) : nb;
    out.point_a = cap_is_a ? pcap : pbox;
    out.point_b = cap_is_a ? pbox : pcap;
    out.valid = true;
    return;
  }
  std::vector<Eigen::Vector3d> cand;
  cand.reserve(16);
  discreteCandidates(A, B, Eigen::Vector3d::Zero(), cand);
  double best = 0.0;
  const int k = bestCandidate(A, B, cand, best);
  fillFromNormal(A, B, cand[k], 0.5 * (A.c + B.c), out);
}

/// Penetration normal between a cylinder and a box (either order) whose overlap is positive.
///
/// The minimum of overlap(u) (the depth) is attained where the deepest point of the Minkowski difference has a
/// unique normal, which rules out the cylinder-rim-point / box-vertex combination; every other combination of
/// support features has its normal either in a finite set (box face normals, cylinder axis, axis × box edges) or
/// on a great circle (perpendicular to the cylinder axis: the cylinder's side; perpendicular to a box edge: a box
/// edge). So the global minimum is the least of the finite candidates and of the minima of overlap on those four
/// great circles (each found by sampling plus golden-section search, minimizeOnCircle()). Any direction's overlap
/// separates the pair, so the result is never too small; it is the exact depth unless a circle's minimum is
/// missed by its 48-sample grid (two minima within 7.5 degrees).
inline Eigen::Vector3d cylinderBoxNormal(const Support& A, const Support& B, const Support& box, const Support& cyl,
                                         const Eigen::Vector3d& n0) {
  std::vector<Eigen::Vector3d> cand;
  cand.reserve(24);
  discreteCandidates(A, B, n0, cand);
  const Eigen::Vector3d dc = B.c - A.c;
  if (dc.norm() > 1e-12) cand.push_back(dc.normalized());
  double best = 0.0;
  Eigen::Vector3d u = cand[bestCandidate(A, B, cand, best)];
  auto circle = [&](const Eigen::Vector3d& normal) {
    const Eigen::Vector3d e1 = normal.unitOrthogonal(), e2 = normal.cross(e1);
    Eigen::Vector3d v;
    const double o = minimizeOnCircle(A, B, e1, e2, v);
    if (o < best) {
      best = o;
      u = v;
    }
  };
  circle(cyl.R.col(2));
  for (int i = 0; i < 3; ++i) circle(box.R.col(i));
  return u;
}

/// The direction of least overlap (the penetration normal, from A to B) for the pairs without a closed form.
///
/// Box–box: the separating-axis minimum over the 15 axes (exact). Others (cylinder–cylinder, cylinder–capsule):
/// the least of the finite candidates (n0 = MPR's normal, face normals, axes, cross products of axes/edges, the
/// centre line), of the minima of overlap on the great circles perpendicular to each axis / box edge (where the
/// side of a cylinder or capsule, or a box edge, is a support feature; minimizeOnCircle()) and of a 240-direction
/// grid; the best two at least 25 degrees apart are refined by a short pattern search (30 steps, 10 polish
/// steps) and the best result is kept. Any direction's overlap separates the pair, so the depth is never too small; rim–rim contacts
/// of two cylinders (a curved patch off those circles) rely on the local search and may be slightly too large.
inline Eigen::Vector3d refinePenetration(const Support& A, const Support& B, const Eigen::Vector3d& n0) {
  std::vector<Eigen::Vector3d> cand;
  cand.reserve(280);
  discreteCandidates(A, B, n0, cand);
  double best = 0.0;
  if (A.type == fcl::GEOM_BOX && B.type == fcl::GEOM_BOX) return cand[bestCandidate(A, B, cand, best)];
  const Eigen::Vector3d dc = B.c - A.c;
  if (dc.norm() > 1e-12) cand.push_back(dc.normalized());
  for (const Support* S : {&A, &B}) {
    const int ne = S->type == fcl::GEOM_BOX ? 3 : (S->type == fcl::GEOM_CYLINDER || S->type == fcl::GEOM_CAPSULE);
    for (int i = 0; i < ne; ++i) {
      const Eigen::Vector3d axis = S->R.col(S->type == fcl::GEOM_BOX ? i : 2);
      const Eigen::Vector3d e1 = axis.unitOrthogonal(), e2 = axis.cross(e1);
      Eigen::Vector3d v;
      minimizeOnCircle(A, B, e1, e2, v);
      cand.push_back(v);
    }
  }
  for (const auto& d : sphereDirections()) cand.push_back(d);
  std::vector<std::pair<double, int>> order;
  order.reserve(cand.size());
  for (int i = 0; i < static_cast<int>(cand.size()); ++i) order.emplace_back(overlap(A, B, cand[i]), i);
  std::sort(order.begin(), order.end());
  std::vector<int> starts;
  for (const auto& oi : order) {
    bool far = true;
    for (int s : starts) far = far && cand[s].dot(cand[oi.second]) < 0.94;
    if (far) starts.push_back(oi.second);
    if (starts.size() == 2) break;
  }
  Eigen::Vector3d u_best = cand[order.front().second];
  best = order.front().first;
  for (int s : starts) {
    Eigen::Vector3d u = cand[s];
    const double o = refineDirection(A, B, u, 0.05, 30, 10, 20);
    if (o < best) {
      best = o;
      u_best = u;
    }
  }
  return u_best;
}

/// Exact signed distance between a sphere and a cylinder (either order), separated or penetrating: the signed
/// distance of the sphere's centre to the solid cylinder (a rectangle in the (radial, axial) half-plane) minus the
/// sphere's radius.
inline void sphereCylinderDistance(const Support& A, const Support& B, const Support& sph, const Support& cyl,
                                   PairDistance& out) {
  const Eigen::Vector3d l = cyl.R.transpose() * (sph.c - cyl.c);
  const double rho = std::hypot(l.x(), l.y()), h = cyl.half_length, r = cyl.radius;
  const Eigen::Vector3d er = rho > 1e-12 ? Eigen::Vector3d(l.x() / rho, l.y() / rho, 0.0) : Eigen::Vector3d::UnitX();
  const double dr = rho - r, dz = std::abs(l.z()) - h, sz = l.z() >= 0.0 ? 1.0 : -1.0;
  double sd = 0.0;
  Eigen::Vector3d nl, bl;  // outward normal and nearest boundary point, cylinder frame
  if (dr > 0.0 || dz > 0.0) {
    bl = std::min(rho, r) * er;
    bl.z() = std::clamp(l.z(), -h, h);
    const Eigen::Vector3d v = l - bl;
    sd = v.norm();
    nl = sd > 1e-300 ? Eigen::Vector3d(v / sd) : (dr > dz ? er : Eigen::Vector3d(0, 0, sz));
  } else if (dr > dz) {
    sd = dr;
    nl = er;
    bl = l - sd * nl;
  } else {
    sd = dz;
    nl = Eigen::Vector3d(0, 0, sz);
    bl = l - sd * nl;
  }
  const Eigen::Vector3d n = cyl.R * nl, pcyl = cyl.c + cyl.R * bl, psph = sph.c - sph.radius * n;
  const bool sph_is_a = &sph == &A;
  out.distance = sd - sph.radius;
  out.normal = sph_is_a ? Eigen::Vector3d(-n) : n;
  out.point_a = sph_is_a ? psph : pcyl;
  out.point_b = sph_is_a ? pcyl : psph;
  out.valid = true;
  (void)B;
}

/// Penetration of two overlapping objects (GJK found no positive distance).
///
/// Fast paths without fcl::collide: cylinder–box (cylinderBoxNormal()) and capsule–capsule (axis segments minus
/// the radii, exact while the axes do not cross). Otherwise fcl::collide gives the deepest contact (the centroid
/// of the contacts sharing the deepest depth and normal, i.e. a face contact) and a first normal; for primitives
/// the normal is refined to the direction of least overlap (FCL's dedicated sphere routines are exact already; the
/// remaining pairs get refinePenetration()) and the witness points are the support points of A along +n and of B
/// along -n at the contact's lateral position, so that point_b - point_a = distance * normal.
inline bool penetrationByContacts(const fcl::CollisionObjectd& a, const fcl::CollisionObjectd& b, PairDistance& out) {
  Support A, B;
  const bool prim = A.init(a) && B.init(b);
  if (prim) {
    const Support *box = nullptr, *cyl = nullptr;
    if (boxWith(A, B, fcl::GEOM_CYLINDER, box, cyl)) {
      fillFromNormal(A, B, cylinderBoxNormal(A, B, *box, *cyl, Eigen::Vector3d::Zero()), 0.5 * (A.c + B.c), out);
      return true;
    }
    if (A.type == fcl::GEOM_CAPSULE && B.type == fcl::GEOM_CAPSULE) {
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
        out.valid = true;
        return true;
      }
    }
  }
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
  if (prim) {
    // Support points of A along +n and of B along -n; where a support set is a face or an edge, the closest pair
    // between the two support sets (so a vertex-face contact gets the vertex, an edge-edge contact the crossing).
    if (!exactContacts(*a.collisionGeometry(), *b.collisionGeometry())) n = refinePenetration(A, B, n);
    fillFromNormal(A, B, n, pos, out);
    return true;
  }
  depth = std::max(depth, 0.0);
  out.normal = n;
  out.distance = -depth;
  out.point_a = pos + 0.5 * depth * n;
  out.point_b = pos - 0.5 * depth * n;
  return true;
}

/// A lower bound of the distance between two primitives (box, sphere, cylinder, capsule) by separating axes: for a
/// unit axis u, the gap between A's largest and B's smallest support value along u (either way round) never exceeds
/// the distance, so the largest gap over the axes tried (the line of centres and both shapes' frame axes) bounds
/// it below. Costs a few support evaluations, against a GJK run; -infinity for other geometry (meshes) or when no
/// axis separates the shapes.
///
/// With `enough` finite, the axes stop as soon as one gives a gap >= `enough`, and that gap is returned: a value
/// >= `enough` but possibly below the full bound, for callers that only ask whether the bound reaches `enough`
/// (below it the result is the full bound, bit for bit).
inline double separationLowerBound(const fcl::CollisionObjectd& a, const fcl::CollisionObjectd& b,
                                   double enough = std::numeric_limits<double>::infinity()) {
  Support A, B;
  double best = -std::numeric_limits<double>::infinity();
  if (!A.init(a) || !B.init(b)) return best;
  auto gap = [&](const Eigen::Vector3d& u) {  // u need not point from A to B: both orders are tried
    // the gaps -h_B(-u) - h_A(u) and -h_A(-u) - h_B(u), with h(-u) = -(u.c) + extent(R' u) bit for bit as value()
    // computes it (negation is exact and every extent is even in its argument): two extents per direction, not four
    const double ua = u.dot(A.c), ub = u.dot(B.c);
    const double ea = A.extent(A.R.transpose() * u), eb = B.extent(B.R.transpose() * u);
    const double ab = -(-ub + eb) - (ua + ea), ba = -(-ua + ea) - (ub + eb);
    best = std::max(best, std::max(ab, ba));
    return best >= enough;
  };
  const Eigen::Vector3d d = B.c - A.c;
  const double len = d.norm();
  if (len > 1e-12 && gap(d / len)) return best;  // the line of centres first: it separates most far pairs
  for (const Support* S : {&A, &B}) {
    if (S->type == fcl::GEOM_SPHERE) continue;
    if (S->type == fcl::GEOM_BOX) {
      for (int i = 0; i < 3; ++i)
        if (gap(S->R.col(i))) return best;
    } else if (gap(S->R.col(2))) {  // cylinder and capsule axes
      return best;
    }
  }
  return best;
}

/// Signed distance between two FCL objects (policy documented at CollisionScene). libccd's EPA (FCL's signed
/// distance) is never called: in the Debian build of FCL 0.7 it can fail an assertion and abort on some
/// configurations. Capsule–box and sphere–cylinder: closed form (capsuleBoxDistance(), sphereCylinderDistance());
/// other separated pairs of primitives: our GJK (gjkDistance(): exact for polytopes, spheres and capsules, with
/// exact closest features for cylinders); pairs with a mesh: FCL's GJK distance (libccd); penetrating pairs:
/// penetrationByContacts().
inline PairDistance pairDistance(const fcl::CollisionObjectd& a, const fcl::CollisionObjectd& b) {
  PairDistance out;
  bool ok = true, have = false;
  Eigen::Vector3d pa = Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN()), pb = pa;
  double d = std::numeric_limits<double>::quiet_NaN();
  {
    // closed-form pairs, separated or penetrating: capsule–box, sphere–cylinder
    Support A, B;
    const Support *box = nullptr, *other = nullptr;
    if (A.init(a) && B.init(b)) {
      if (boxWith(A, B, fcl::GEOM_CAPSULE, box, other)) {
        capsuleBoxDistance(A, B, *box, *other, out);
        return out;
      }
      if (A.type == fcl::GEOM_SPHERE && B.type == fcl::GEOM_CYLINDER) {
        sphereCylinderDistance(A, B, A, B, out);
        return out;
      }
      if (B.type == fcl::GEOM_SPHERE && A.type == fcl::GEOM_CYLINDER) {
        sphereCylinderDistance(A, B, B, A, out);
        return out;
      }
      // the other primitive pairs: GJK on the cores, in a frame centred at A (round-off relative to the pair)
      const Eigen::Vector3d origin = A.c;
      GjkShape ga, gb;
      ga.init(a, origin);
      gb.init(b, origin);
      const GjkResult g = gjkDistance(ga, gb);
      if (g.status == GjkStatus::Separated) {
        out.distance = g.distance;
        out.point_a = g.point_a + origin;
        out.point_b = g.point_b + origin;
        out.normal = g.normal;
        out.valid = true;
        return out;
      }
      have = true;
      d = std::max(g.distance, 0.0);
      pa = g.point_a + origin;
      pb = g.point_b + origin;
    }
  }
  if (!have) {
    fcl::DistanceRequestd req(true, false, 0.0, 0.0, 1e-9, fcl::GST_LIBCCD);
    fcl::DistanceResultd res;
    try {
      fcl::distance(&a, &b, req, res);
    } catch (const std::exception&) {
      ok = false;
    }
    pa = res.nearest_points[0];
    pb = res.nearest_points[1];
    d = res.min_distance;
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
