/// @file
/// @brief Internals of the collision module: GJK distance between two separated convex primitives (box,
/// cylinder, sphere, capsule) given by support functions, with exact closest features for cylinder pairs.
#pragma once

#include <fcl/fcl.h>

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <limits>

namespace vkc::detail {

/// A posed convex primitive for GJK: a core (point, segment, box or cylinder) dilated by a ball of radius
/// `margin` (sphere = point + radius, capsule = axis segment + radius). GJK runs on the cores, whose distance minus
/// the two margins is the exact distance of the shapes: the curved surfaces of spheres and capsules cost nothing.
struct GjkShape {
  /// The core's kind.
  enum class Kind { Point, Segment, Box, Cylinder };
  Kind kind = Kind::Point;                          ///< core kind
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();  ///< orientation (world)
  Eigen::Vector3d c = Eigen::Vector3d::Zero();      ///< centre, relative to the query's origin (see gjkDistance())
  Eigen::Vector3d half = Eigen::Vector3d::Zero();   ///< box half sizes
  double radius = 0.0;                              ///< cylinder radius
  double half_length = 0.0;                         ///< segment / cylinder half length (along R's z axis)
  double margin = 0.0;                              ///< radius of the ball dilating the core

  /// Set up from an FCL object (box, sphere, cylinder, capsule), centre relative to `origin`; false otherwise.
  bool init(const fcl::CollisionObjectd& o, const Eigen::Vector3d& origin) {
    const fcl::CollisionGeometryd& g = *o.collisionGeometry();
    R = o.getTransform().linear();
    c = o.getTransform().translation() - origin;
    half.setZero();
    radius = half_length = margin = 0.0;
    switch (g.getNodeType()) {
      case fcl::GEOM_BOX: kind = Kind::Box; half = 0.5 * static_cast<const fcl::Boxd&>(g).side; return true;
      case fcl::GEOM_SPHERE: kind = Kind::Point; margin = static_cast<const fcl::Sphered&>(g).radius; return true;
      case fcl::GEOM_CYLINDER:
        kind = Kind::Cylinder;
        radius = static_cast<const fcl::Cylinderd&>(g).radius;
        half_length = 0.5 * static_cast<const fcl::Cylinderd&>(g).lz;
        return true;
      case fcl::GEOM_CAPSULE:
        kind = Kind::Segment;
        margin = static_cast<const fcl::Capsuled&>(g).radius;
        half_length = 0.5 * static_cast<const fcl::Capsuled&>(g).lz;
        return true;
      default: return false;
    }
  }
  /// A point of the core maximizing d.x (d need not be unit; ties broken towards +).
  Eigen::Vector3d support(const Eigen::Vector3d& d) const {
    switch (kind) {
      case Kind::Point: return c;
      case Kind::Segment: return c + (R.col(2).dot(d) >= 0.0 ? half_length : -half_length) * R.col(2);
      case Kind::Box: {
        const Eigen::Vector3d l = R.transpose() * d;
        return c + R * Eigen::Vector3d(l.x() >= 0.0 ? half.x() : -half.x(), l.y() >= 0.0 ? half.y() : -half.y(),
                                       l.z() >= 0.0 ? half.z() : -half.z());
      }
      case Kind::Cylinder: {
        const Eigen::Vector3d l = R.transpose() * d;
        const double rho = std::sqrt(l.x() * l.x() + l.y() * l.y());
        Eigen::Vector3d x(0.0, 0.0, l.z() >= 0.0 ? half_length : -half_length);
        if (rho > 0.0) {
          x.x() = radius * l.x() / rho;
          x.y() = radius * l.y() / rho;
        }
        return c + R * x;
      }
    }
    return c;
  }
  /// Radius of a ball about c containing the core (a length scale for tolerances).
  double size() const {
    switch (kind) {
      case Kind::Point: return 0.0;
      case Kind::Segment: return half_length;
      case Kind::Box: return half.norm();
      case Kind::Cylinder: return std::sqrt(radius * radius + half_length * half_length);
    }
    return 0.0;
  }
};

/// Outcome of gjkDistance().
enum class GjkStatus {
  Separated,     ///< distance > the separation epsilon; distance, witness points and normal are set
  NotSeparated,  ///< distance below the separation epsilon (touching or penetrating): use a penetration method
};

/// Result of gjkDistance(): world-frame quantities relative to the query's origin (add it back).
struct GjkResult {
  GjkStatus status = GjkStatus::NotSeparated;                  ///< separated or not (then only approximate)
  double distance = 0.0;                                       ///< distance of the shapes (margins included)
  Eigen::Vector3d point_a = Eigen::Vector3d::Zero();           ///< witness point on A
  Eigen::Vector3d point_b = Eigen::Vector3d::Zero();           ///< witness point on B, point_a + distance normal
  Eigen::Vector3d normal = Eigen::Vector3d::UnitX();           ///< unit normal from A to B
  int iterations = 0;                                          ///< GJK iterations (support evaluations)
  double gap = std::numeric_limits<double>::infinity();        ///< final duality gap (upper - lower bound)
};

/// Options of gjkDistance().
struct GjkOptions {
  int max_iterations = 128;        ///< iteration cap (the best simplex so far is returned)
  double relative_gap = 1e-14;     ///< stop when upper - lower bound <= relative_gap * upper + absolute_gap
  double absolute_gap = 0.0;       ///< see relative_gap; a floor of 1e-15 x the problem's size is always added
  double separation_eps = 1e-9;    ///< distances below this are reported as NotSeparated
  bool polish_cylinders = true;    ///< exact closest features for pairs with a cylinder (polishCylinder())
  double polish_gap = 1e-6;        ///< relative gap of the GJK run before the cylinder polish (normal within 1.5e-3 rad)
};

/// One GJK simplex vertex: w = a - b with a, b support points of the cores of A and B.
struct GjkVertex {
  Eigen::Vector3d w, a, b;
};

/// Closest point of the segment [p, q] (of Minkowski-difference points) to the origin: barycentric weight of q
/// in `t`.
inline double gjkSegmentParam(const Eigen::Vector3d& p, const Eigen::Vector3d& q) {
  const Eigen::Vector3d e = q - p;
  const double ee = e.squaredNorm();
  if (ee <= 0.0) return 0.0;
  return std::clamp(-p.dot(e) / ee, 0.0, 1.0);
}

/// Closest point to the origin of the simplex s[0..n) (n = 1..4): the simplex is reduced in place to the vertices
/// whose convex hull contains it, with their barycentric weights in lambda. Returns the closest point; sets
/// `inside` when the origin is inside a full-dimensional tetrahedron.
inline Eigen::Vector3d gjkClosest(GjkVertex* s, int& n, double* lambda, bool& inside) {
  inside = false;
  if (n == 1) {
    lambda[0] = 1.0;
    return s[0].w;
  }
  if (n == 2) {
    const double t = gjkSegmentParam(s[0].w, s[1].w);
    if (t <= 0.0) {
      n = 1;
      lambda[0] = 1.0;
      return s[0].w;
    }
    if (t >= 1.0) {
      s[0] = s[1];
      n = 1;
      lambda[0] = 1.0;
      return s[0].w;
    }
    lambda[0] = 1.0 - t;
    lambda[1] = t;
    return lambda[0] * s[0].w + t * s[1].w;
  }
  if (n == 3) {
    // Ericson, Real-Time Collision Detection 5.1.5, the point being the origin
    const Eigen::Vector3d &a = s[0].w, &b = s[1].w, &c = s[2].w;
    const Eigen::Vector3d ab = b - a, ac = c - a, ap = -a;
    const double d1 = ab.dot(ap), d2 = ac.dot(ap);
    auto keep = [&](std::initializer_list<int> idx, std::initializer_list<double> w) {
      GjkVertex tmp[3];
      int k = 0;
      for (int i : idx) tmp[k++] = s[i];
      k = 0;
      for (double x : w) lambda[k++] = x;
      for (int i = 0; i < k; ++i) s[i] = tmp[i];
      n = k;
      Eigen::Vector3d v = Eigen::Vector3d::Zero();
      for (int i = 0; i < n; ++i) v += lambda[i] * s[i].w;
      return v;
    };
    if (d1 <= 0.0 && d2 <= 0.0) return keep({0}, {1.0});
    const Eigen::Vector3d bp = -b;
    const double d3 = ab.dot(bp), d4 = ac.dot(bp);
    if (d3 >= 0.0 && d4 <= d3) return keep({1}, {1.0});
    const double vc = d1 * d4 - d3 * d2;
    if (vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0) {
      const double v = d1 / (d1 - d3);
      return keep({0, 1}, {1.0 - v, v});
    }
    const Eigen::Vector3d cp = -c;
    const double d5 = ab.dot(cp), d6 = ac.dot(cp);
    if (d6 >= 0.0 && d5 <= d6) return keep({2}, {1.0});
    const double vb = d5 * d2 - d1 * d6;
    if (vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0) {
      const double w = d2 / (d2 - d6);
      return keep({0, 2}, {1.0 - w, w});
    }
    const double va = d3 * d6 - d5 * d4;
    if (va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0) {
      const double w = (d4 - d3) / ((d4 - d3) + (d5 - d6));
      return keep({1, 2}, {1.0 - w, w});
    }
    const double denom = va + vb + vc;
    if (!(denom > 0.0)) {
      // degenerate (collinear) triangle: the best of its edges
      Eigen::Vector3d best = Eigen::Vector3d::Zero();
      double bd = std::numeric_limits<double>::infinity();
      int bi = 0;
      double bt = 0.0;
      const int e[3][2] = {{0, 1}, {0, 2}, {1, 2}};
      for (int k = 0; k < 3; ++k) {
        const double t = gjkSegmentParam(s[e[k][0]].w, s[e[k][1]].w);
        const Eigen::Vector3d p = (1.0 - t) * s[e[k][0]].w + t * s[e[k][1]].w;
        if (p.squaredNorm() < bd) {
          bd = p.squaredNorm();
          best = p;
          bi = k;
          bt = t;
        }
      }
      const GjkVertex v0 = s[e[bi][0]], v1 = s[e[bi][1]];
      s[0] = v0;
      s[1] = v1;
      n = 2;
      lambda[0] = 1.0 - bt;
      lambda[1] = bt;
      return best;
    }
    const double v = vb / denom, w = vc / denom;
    lambda[0] = 1.0 - v - w;
    lambda[1] = v;
    lambda[2] = w;
    return a + v * ab + w * ac;
  }
  // tetrahedron (the last vertex the new support point): inside if the origin is on the inner side of all its
  // faces, else the best of the faces through the new vertex (the old face's closest point is not improved on)
  const int faces[3][4] = {{0, 1, 3, 2}, {0, 2, 3, 1}, {1, 2, 3, 0}};  // face + opposite vertex
  // a flat (degenerate) tetrahedron cannot contain the origin in its interior: only its faces count
  const Eigen::Vector3d e1 = s[1].w - s[0].w, e2 = s[2].w - s[0].w, e3 = s[3].w - s[0].w;
  const double l2 = std::max({e1.squaredNorm(), e2.squaredNorm(), e3.squaredNorm()});
  const double vol = e1.dot(e2.cross(e3));
  const bool solid = vol * vol > 1e-18 * l2 * l2 * l2;
  Eigen::Vector3d best = Eigen::Vector3d::Zero();
  double bd = std::numeric_limits<double>::infinity();
  GjkVertex bs[3];
  double bl[3] = {0, 0, 0};
  int bn = 0;
  bool any_face = false;
  for (int pass = 0; pass < (solid ? 1 : 2) && !any_face; ++pass)
  for (const auto& f : faces) {
    const Eigen::Vector3d &p0 = s[f[0]].w, &p1 = s[f[1]].w, &p2 = s[f[2]].w, &opp = s[f[3]].w;
    const Eigen::Vector3d nrm = (p1 - p0).cross(p2 - p0);
    const double so = -p0.dot(nrm), sv = (opp - p0).dot(nrm);
    if (pass == 0 && so * sv > 0.0) continue;  // origin strictly on the opposite vertex's side of this face
    any_face = true;
    GjkVertex tri[3] = {s[f[0]], s[f[1]], s[f[2]]};
    int tn = 3;
    double tl[3];
    bool dummy = false;
    const Eigen::Vector3d p = gjkClosest(tri, tn, tl, dummy);
    if (p.squaredNorm() < bd) {
      bd = p.squaredNorm();
      best = p;
      bn = tn;
      for (int i = 0; i < tn; ++i) {
        bs[i] = tri[i];
        bl[i] = tl[i];
      }
    }
  }
  if (!any_face) {
    inside = true;
    return Eigen::Vector3d::Zero();
  }
  n = bn;
  for (int i = 0; i < bn; ++i) {
    s[i] = bs[i];
    lambda[i] = bl[i];
  }
  return best;
}

/// Closest point q of a cylinder core to a point p outside it (both relative to the query's origin); returns
/// |p - q| (0 when p is inside).
inline double pointCylinderClosest(const GjkShape& cyl, const Eigen::Vector3d& p, Eigen::Vector3d& q) {
  const Eigen::Vector3d l = cyl.R.transpose() * (p - cyl.c);
  const double rho = std::sqrt(l.x() * l.x() + l.y() * l.y());
  Eigen::Vector3d x(l.x(), l.y(), std::clamp(l.z(), -cyl.half_length, cyl.half_length));
  if (rho > cyl.radius) {
    x.x() *= cyl.radius / rho;
    x.y() *= cyl.radius / rho;
  }
  q = cyl.c + cyl.R * x;
  return (l - x).norm();
}

/// Closest points between a cylinder core and the segment [p0, p1] (separated): the distance to the cylinder,
/// convex and C1 along the segment, is minimized by a root search of its derivative (Illinois regula falsi) to
/// round-off. Returns false if the segment touches the cylinder. Parameter in t, points in on_seg / on_cyl.
inline bool segmentCylinderClosest(const GjkShape& cyl, const Eigen::Vector3d& p0, const Eigen::Vector3d& p1, double& t,
                                   Eigen::Vector3d& on_seg, Eigen::Vector3d& on_cyl, double& dist) {
  // the search runs in the cylinder's frame (no rotations per evaluation)
  const Eigen::Vector3d l0 = cyl.R.transpose() * (p0 - cyl.c), e = cyl.R.transpose() * (p1 - p0);
  const double elen = e.norm(), r = cyl.radius, hz = cyl.half_length;
  bool ok = true;
  auto deriv = [&](double tt, Eigen::Vector3d& ps, Eigen::Vector3d& q, double& d) {
    ps = l0 + tt * e;
    const double rho = std::sqrt(ps.x() * ps.x() + ps.y() * ps.y());
    q = ps;
    q.z() = std::clamp(ps.z(), -hz, hz);
    if (rho > r) {
      q.x() *= r / rho;
      q.y() *= r / rho;
    }
    d = (ps - q).norm();
    if (!(d > 0.0)) {
      ok = false;
      return 0.0;
    }
    return (ps - q).dot(e) / d;
  };
  Eigen::Vector3d ps, q;
  double d = 0.0;
  double t_lo = 0.0, t_hi = 1.0;
  double g_lo = deriv(0.0, ps, q, d);
  if (!ok) return false;
  if (g_lo >= 0.0 || e.squaredNorm() == 0.0) {
    t = 0.0;
  } else {
    Eigen::Vector3d ps1, q1;
    double d1 = 0.0;
    double g_hi = deriv(1.0, ps1, q1, d1);
    if (!ok) return false;
    if (g_hi <= 0.0) {
      t = 1.0;
      ps = ps1;
      q = q1;
      d = d1;
    } else {
      int side = 0;
      t = 0.5;
      for (int it = 0; it < 100; ++it) {
        double tn = (t_lo * g_hi - t_hi * g_lo) / (g_hi - g_lo);
        if (!(tn > t_lo && tn < t_hi)) tn = 0.5 * (t_lo + t_hi);
        const double g = deriv(tn, ps, q, d);
        if (!ok) return false;
        const double step = std::abs(tn - t);
        t = tn;
        if (g == 0.0) break;
        if (g < 0.0) {
          t_lo = tn;
          g_lo = g;
          if (side == -1) g_hi *= 0.5;
          side = -1;
        } else {
          t_hi = tn;
          g_hi = g;
          if (side == 1) g_lo *= 0.5;
          side = 1;
        }
        if (step * elen <= 1e-13 || t_hi - t_lo <= 1e-16) break;  // t to 1e-13 m: normal to ~1e-12 / d
      }
    }
  }
  on_seg = cyl.c + cyl.R * ps;
  on_cyl = cyl.c + cyl.R * q;
  dist = d;
  return true;
}

/// Exact closest features of two cylinders from a GJK result `r`, where one of the two closest points lies on
/// the other cylinder's side or in the interior of one of its caps (the rim–rim contact, curved on both sides,
/// keeps the GJK result). For each cylinder Y (against the other, X): the side candidate is the distance of X to
/// Y's axis segment minus Y's radius (Y lies inside that capsule, so this bounds the distance below, and it is
/// attained by a point of Y's side when the axis point is interior); the cap candidate is X's support point along
/// the inward normal of the cap GJK's witness is on, valid when it projects inside the cap. The least valid
/// candidate replaces the GJK result when it does not exceed it (up to round-off). Returns whether it did.
inline bool polishCylinderPair(const GjkShape& A, const GjkShape& B, GjkResult& r) {
  const double scale = A.c.norm() + B.c.norm() + A.size() + B.size() + 1e-3;
  double best = std::numeric_limits<double>::infinity();
  Eigen::Vector3d best_a = Eigen::Vector3d::Zero(), best_b = best_a;
  for (int k = 0; k < 2; ++k) {
    const GjkShape& Y = k == 0 ? B : A;
    const GjkShape& X = k == 0 ? A : B;
    const Eigen::Vector3d axis = Y.R.col(2);
    const Eigen::Vector3d wy = k == 0 ? r.point_b : r.point_a;  // GJK's witness on Y
    const Eigen::Vector3d n_xy = k == 0 ? r.normal : Eigen::Vector3d(-r.normal);  // from X to Y
    // side: X against Y's axis segment, minus Y's radius
    {
      double t = 0.0, d = 0.0;
      Eigen::Vector3d ps, q;
      if (segmentCylinderClosest(X, Y.c - Y.half_length * axis, Y.c + Y.half_length * axis, t, ps, q, d) && t > 0.0 &&
          t < 1.0 && d > Y.radius) {
        const Eigen::Vector3d n = (ps - q) / d;  // from X to Y's axis
        const double dist = d - Y.radius;
        if (dist < best) {
          best = dist;
          const Eigen::Vector3d px = q, py = ps - Y.radius * n;
          best_a = k == 0 ? px : py;
          best_b = k == 0 ? py : px;
        }
      }
    }
    // cap: the one GJK's witness is on (or nearest to)
    {
      const double side = axis.dot(wy - Y.c) >= 0.0 ? 1.0 : -1.0;
      const Eigen::Vector3d nc = side * axis;  // outward cap normal
      if (nc.dot(n_xy) < -0.5) {               // the cap faces X
        // X's support set along -nc may be a segment or a disk: take the point nearest to GJK's witness on X
        Eigen::Vector3d pxh;
        {
          const Eigen::Vector3d wx = k == 0 ? r.point_a : r.point_b;
          const Eigen::Vector3d l = X.R.transpose() * (-nc), hl = X.R.transpose() * (wx - X.c);
          const double eps = 1e-12;
          Eigen::Vector3d y;
          y.z() = l.z() > eps ? X.half_length : (l.z() < -eps ? -X.half_length : std::clamp(hl.z(), -X.half_length, X.half_length));
          const double rho = std::sqrt(l.x() * l.x() + l.y() * l.y());
          if (rho > eps) {
            y.x() = X.radius * l.x() / rho;
            y.y() = X.radius * l.y() / rho;
          } else {
            Eigen::Vector2d p(hl.x(), hl.y());
            if (p.norm() > X.radius) p *= X.radius / p.norm();
            y.x() = p.x();
            y.y() = p.y();
          }
          pxh = X.c + X.R * y;
        }
        // X's lowest point above the cap plane, its height h and its projection on the plane
        const Eigen::Vector3d cap_c = Y.c + side * Y.half_length * axis;
        const double h = (pxh - cap_c).dot(nc);
        const Eigen::Vector3d proj = pxh - h * nc;
        if (h > 0.0 && (proj - cap_c).norm() <= Y.radius && h < best) {
          best = h;
          best_a = k == 0 ? pxh : proj;
          best_b = k == 0 ? proj : pxh;
        }
      }
    }
  }
  const double core_gjk = r.distance;
  if (!(best < std::numeric_limits<double>::infinity()) || !(best > 0.0) || best > core_gjk + 1e-12 * scale)
    return false;
  const Eigen::Vector3d diff = best_b - best_a;
  const double len = diff.norm();
  if (!(len > 0.0)) return false;
  r.normal = diff / len;
  r.distance = best;
  r.point_a = best_a;
  r.point_b = best_a + best * r.normal;
  return true;
}

/// Exact closest features for a cylinder against a box or a segment core (the capsule), from a GJK result `r`
/// (A, B in either order): GJK converges only geometrically on the cylinder's curved parts, and its normal's
/// error is about the square root of its distance gap, too coarse for distance gradients. The box feature
/// holding GJK's witness (a face: the cylinder's support point along the face's inward normal; an edge, or the
/// three edges at a vertex, or the four of a face whose projection test fails: segmentCylinderClosest()) gives
/// the exact distance of the cylinder to that feature, an upper bound of the true distance; it replaces the GJK
/// result when it does not exceed it (up to round-off). Returns whether it did.
inline bool polishCylinder(const GjkShape& A, const GjkShape& B, GjkResult& r) {
  const bool cyl_a = A.kind == GjkShape::Kind::Cylinder;
  const GjkShape& cyl = cyl_a ? A : B;
  const GjkShape& other = cyl_a ? B : A;
  if (cyl.kind != GjkShape::Kind::Cylinder) return false;
  if (other.kind == GjkShape::Kind::Cylinder) return polishCylinderPair(A, B, r);
  const double scale = cyl.c.norm() + other.c.norm() + cyl.size() + other.size() + 1e-3;
  const Eigen::Vector3d w_other = cyl_a ? Eigen::Vector3d(r.point_b + other.margin * r.normal)
                                        : Eigen::Vector3d(r.point_a - other.margin * r.normal);
  double best = std::numeric_limits<double>::infinity();
  Eigen::Vector3d best_o = Eigen::Vector3d::Zero(), best_c = best_o;  // closest points on the other core and on the cylinder
  auto trySeg = [&](const Eigen::Vector3d& p0, const Eigen::Vector3d& p1) {
    double t = 0.0, d = 0.0;
    Eigen::Vector3d ps, q;
    if (segmentCylinderClosest(cyl, p0, p1, t, ps, q, d) && d < best) {
      best = d;
      best_o = ps;
      best_c = q;
    }
  };
  if (other.kind == GjkShape::Kind::Segment) {
    trySeg(other.c - other.half_length * other.R.col(2), other.c + other.half_length * other.R.col(2));
  } else if (other.kind == GjkShape::Kind::Box) {
    // the box's support feature along the direction to the cylinder: axes whose component is below 0.01 are free
    // (GJK's normal is within sqrt(2 gap / d) rad of the true one, so the true feature is contained)
    const Eigen::Vector3d l = other.R.transpose() * (cyl_a ? Eigen::Vector3d(-r.normal) : r.normal);
    int free_axes[3], nf = 0;
    Eigen::Vector3d sgn;
    for (int i = 0; i < 3; ++i) {
      sgn[i] = l[i] >= 0.0 ? 1.0 : -1.0;
      if (std::abs(l[i]) < 0.01) free_axes[nf++] = i;
    }
    auto corner = [&](const Eigen::Vector3d& s) { return Eigen::Vector3d(other.c + other.R * s.cwiseProduct(other.half)); };
    auto edge = [&](const Eigen::Vector3d& s, int axis) {  // the edge along `axis` through corner s
      Eigen::Vector3d s0 = s, s1 = s;
      s0[axis] = -1.0;
      s1[axis] = 1.0;
      trySeg(corner(s0), corner(s1));
    };
    if (nf == 0) {
      // the vertex, if it and its closest cylinder point are mutually closest (then exact); else its three edges
      const Eigen::Vector3d v = corner(sgn);
      Eigen::Vector3d q;
      const double dv = pointCylinderClosest(cyl, v, q);
      const Eigen::Vector3d ql = other.R.transpose() * (q - other.c);
      bool vertex = dv > 0.0;
      for (int i = 0; i < 3; ++i) vertex = vertex && sgn[i] * ql[i] >= other.half[i];
      if (vertex) {
        best = dv;
        best_o = v;
        best_c = q;
      } else {
        for (int i = 0; i < 3; ++i) edge(sgn, i);
      }
    } else if (nf == 1) {
      edge(sgn, free_axes[0]);
    } else if (nf == 2) {
      const int k = 3 - free_axes[0] - free_axes[1];  // the face's normal axis
      const Eigen::Vector3d nf_w = sgn[k] * other.R.col(k);  // outward face normal (world)
      // the cylinder's support point along the normal pointing from the face into the cylinder's side
      const Eigen::Vector3d u = -nf_w;
      const Eigen::Vector3d l = cyl.R.transpose() * u, hl = cyl.R.transpose() * (w_other - cyl.c);
      const double eps = 1e-12;
      Eigen::Vector3d y;
      y.z() = l.z() > eps ? cyl.half_length : (l.z() < -eps ? -cyl.half_length : std::clamp(hl.z(), -cyl.half_length, cyl.half_length));
      const double rho = std::sqrt(l.x() * l.x() + l.y() * l.y());
      if (rho > eps) {
        y.x() = cyl.radius * l.x() / rho;
        y.y() = cyl.radius * l.y() / rho;
      } else {
        Eigen::Vector2d p(hl.x(), hl.y());
        if (p.norm() > cyl.radius) p *= cyl.radius / p.norm();
        y.x() = p.x();
        y.y() = p.y();
      }
      const Eigen::Vector3d sc = cyl.c + cyl.R * y;
      Eigen::Vector3d xl = other.R.transpose() * (sc - other.c);
      const double dist = sgn[k] * xl[k] - other.half[k];
      bool in_face = dist > 0.0;
      for (int j = 0; j < 2; ++j) in_face = in_face && std::abs(xl[free_axes[j]]) <= other.half[free_axes[j]];
      if (in_face) {
        best = dist;
        best_c = sc;
        xl[k] = sgn[k] * other.half[k];
        best_o = other.c + other.R * xl;
      } else {
        // the closest point is on the face's boundary, on the side(s) where the projection leaves the face
        int tried = 0;
        for (int j = 0; j < 2; ++j) {
          const int a = free_axes[j];
          if (std::abs(xl[a]) <= other.half[a]) continue;
          Eigen::Vector3d s = sgn;
          s[a] = xl[a] > 0.0 ? 1.0 : -1.0;
          edge(s, free_axes[1 - j]);
          ++tried;
        }
        if (tried == 0)  // X below the face's plane (not separated through it): all four edges
          for (int j = 0; j < 2; ++j)
            for (double sj : {-1.0, 1.0}) {
              Eigen::Vector3d s = sgn;
              s[free_axes[j]] = sj;
              edge(s, free_axes[1 - j]);
            }
      }
    } else {
      return false;
    }
  } else {
    return false;
  }
  const double core_gjk = r.distance + A.margin + B.margin;
  if (!(best < std::numeric_limits<double>::infinity()) || !(best > 0.0) || best > core_gjk + 1e-12 * scale)
    return false;
  const Eigen::Vector3d pa = cyl_a ? best_c : best_o, pb = cyl_a ? best_o : best_c;
  const Eigen::Vector3d diff = pb - pa;
  const double len = diff.norm();
  if (!(len > 0.0)) return false;
  r.normal = diff / len;
  r.distance = best - A.margin - B.margin;
  r.point_a = pa + A.margin * r.normal;
  r.point_b = r.point_a + r.distance * r.normal;
  return true;
}

/// GJK distance between the cores of A and B, minus their margins (no polish).
///
/// Gilbert–Johnson–Keerthi on the Minkowski difference of the cores (Ericson's closest-point-on-simplex
/// sub-algorithm), started from the centre difference. Termination on the duality gap: the simplex's closest
/// point v bounds the core distance above by |v|, every support point w along -v bounds it below by
/// \f$v \cdot w / |v|\f$; the loop stops when the gap is below relative_gap |v| (plus a floor of 1e-15 of the
/// problem's size), when a support point brings no progress, or at the iteration cap (best simplex kept).
/// Exact for polytopes and for spheres/capsules (point/segment cores); on a cylinder's curved parts the gap
/// converges geometrically.
/// @param A first shape (centre relative to the query's origin).
/// @param B second shape (same origin).
/// @param opt tolerances.
/// @return distance, witness points, normal A -> B, or NotSeparated below opt.separation_eps.
inline GjkResult gjkRun(const GjkShape& A, const GjkShape& B, const GjkOptions& opt) {
  GjkResult out;
  const double scale = A.c.norm() + B.c.norm() + A.size() + B.size() + A.margin + B.margin + 1e-3;
  const double floor_gap = opt.absolute_gap + 1e-15 * scale;
  GjkVertex s[4];
  int n = 0;
  double lambda[4] = {1, 0, 0, 0};
  Eigen::Vector3d d = A.c - B.c;
  if (d.squaredNorm() < 1e-30) d = Eigen::Vector3d::UnitX();
  s[0].a = A.support(-d);
  s[0].b = B.support(d);
  s[0].w = s[0].a - s[0].b;
  n = 1;
  Eigen::Vector3d v = s[0].w;
  double lower = 0.0;
  GjkVertex best_s[4] = {s[0]};
  double best_l[4] = {1, 0, 0, 0};
  int best_n = 1;
  double best_v2 = v.squaredNorm();
  const double sep_core = std::max(0.0, opt.separation_eps + A.margin + B.margin);
  int it = 0;
  bool touching = false;
  for (; it < opt.max_iterations; ++it) {
    const double vn = std::sqrt(best_v2);
    if (vn <= 1e-13 * scale) {
      touching = true;
      break;
    }
    GjkVertex nv;
    nv.a = A.support(-v);
    nv.b = B.support(v);
    nv.w = nv.a - nv.b;
    lower = std::max(lower, v.dot(nv.w) / vn);
    if (lower > 0.0 && vn - lower <= opt.relative_gap * vn + floor_gap) break;
    if (vn < sep_core) {  // the upper bound already says "not separated"
      touching = true;
      break;
    }
    bool dup = false;
    for (int i = 0; i < n; ++i) dup = dup || (nv.w - s[i].w).squaredNorm() <= 1e-30 * scale * scale;
    if (dup) break;
    s[n++] = nv;
    bool inside = false;
    const Eigen::Vector3d nvv = gjkClosest(s, n, lambda, inside);
    if (inside) {
      touching = lower <= sep_core;  // a positive lower bound proves separation: then it is round-off
      break;
    }
    const double v2 = nvv.squaredNorm();
    if (!(v2 < best_v2)) break;  // no progress (numerics): keep the best simplex
    v = nvv;
    best_v2 = v2;
    best_n = n;
    for (int i = 0; i < n; ++i) {
      best_s[i] = s[i];
      best_l[i] = lambda[i];
    }
  }
  out.iterations = it + 1;
  const double core = std::sqrt(best_v2);
  out.gap = core - lower;
  Eigen::Vector3d pa = Eigen::Vector3d::Zero(), pb = Eigen::Vector3d::Zero();
  for (int i = 0; i < best_n; ++i) {
    pa += best_l[i] * best_s[i].a;
    pb += best_l[i] * best_s[i].b;
  }
  // v = pa - pb; the normal from A to B is -v / |v|
  if (touching || core - A.margin - B.margin <= opt.separation_eps) {
    out.status = GjkStatus::NotSeparated;
    out.distance = std::min(core - A.margin - B.margin, 0.0);
    if (core > 0.0) out.normal = -v / core;
    out.point_a = pa + A.margin * out.normal;
    out.point_b = pb - B.margin * out.normal;
    return out;
  }
  out.normal = -v / core;
  out.distance = core - A.margin - B.margin;
  out.point_a = pa + A.margin * out.normal;
  out.point_b = out.point_a + out.distance * out.normal;
  out.status = GjkStatus::Separated;
  return out;
}

/// @brief GJK distance between two convex primitives (cores minus margins), exact closest features for cylinders.
///
/// Pairs with a cylinder (and polish_cylinders set) first run GJK to a loose gap (polish_gap), then take the exact
/// closest features (polishCylinder(), polishCylinderPair()); if none applies (two cylinder rims) GJK is rerun to
/// relative_gap. Other pairs run gjkRun() to relative_gap directly.
/// @param A first shape (centre relative to the query's origin).
/// @param B second shape (same origin).
/// @param opt tolerances.
/// @return distance, witness points, normal A -> B, or NotSeparated below opt.separation_eps.
inline GjkResult gjkDistance(const GjkShape& A, const GjkShape& B, const GjkOptions& opt = GjkOptions()) {
  const bool cyl = A.kind == GjkShape::Kind::Cylinder || B.kind == GjkShape::Kind::Cylinder;
  if (!cyl || !opt.polish_cylinders) return gjkRun(A, B, opt);
  GjkOptions loose = opt;
  loose.relative_gap = std::max(opt.relative_gap, opt.polish_gap);
  GjkResult out = gjkRun(A, B, loose);
  if (out.status != GjkStatus::Separated) return out;
  const int it = out.iterations;
  if (!polishCylinder(A, B, out)) {
    out = gjkRun(A, B, opt);
    out.iterations += it;
  }
  if (!(out.distance > opt.separation_eps)) out.status = GjkStatus::NotSeparated;
  return out;
}

}  // namespace vkc::detail
