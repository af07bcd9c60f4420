/// @file
/// @brief Planar obstacle shapes (oriented box, disc, convex polygon) rasterized into an OccupancyGrid.
///
/// The shapes are given directly in 2-D (the floor plane). An adapter elsewhere projects the 3-D static
/// obstacles of the collision scene (everything below the base's height) onto these.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <string>
#include <variant>
#include <vector>

#include "vkc/core/exceptions.hpp"

namespace vkc {

/// @brief A rectangle rotated by `yaw` about its centre.
struct OrientedBox2 {
  Eigen::Vector2d center = Eigen::Vector2d::Zero();        ///< Centre (m, world frame).
  Eigen::Vector2d half_extents = Eigen::Vector2d::Zero();  ///< Half side lengths along the box's own x and y (m, > 0).
  double yaw = 0.0;                                        ///< Rotation of the box's x axis from the world x axis (rad).
};

/// @brief A filled circle.
struct Disc2 {
  Eigen::Vector2d center = Eigen::Vector2d::Zero();  ///< Centre (m, world frame).
  double radius = 0.0;                               ///< Radius (m, > 0).
};

/// @brief A filled convex polygon; vertices in either winding order, at least 3, non-zero area.
struct ConvexPolygon2 {
  std::vector<Eigen::Vector2d> vertices;  ///< Corners in order around the boundary (m, world frame).
};

/// @brief Any planar obstacle shape.
using Shape2 = std::variant<OrientedBox2, Disc2, ConvexPolygon2>;

/// @brief Make an axis-aligned box from its centre and full side lengths.
/// @param center_x centre x (m).
/// @param center_y centre y (m).
/// @param size_x full side length along x (m).
/// @param size_y full side length along y (m).
/// @param yaw rotation about the centre (rad).
/// @return the box.
inline OrientedBox2 makeBox2(double center_x, double center_y, double size_x, double size_y, double yaw = 0.0) {
  OrientedBox2 box;
  box.center = Eigen::Vector2d(center_x, center_y);
  box.half_extents = Eigen::Vector2d(0.5 * size_x, 0.5 * size_y);
  box.yaw = yaw;
  return box;
}

/// @brief The four corners of an oriented box, counter-clockwise.
/// @param box the box.
/// @return corners (-x-y, +x-y, +x+y, -x+y in the box frame) in world coordinates.
inline std::vector<Eigen::Vector2d> boxCorners(const OrientedBox2& box) {
  const double c = std::cos(box.yaw), s = std::sin(box.yaw);
  const Eigen::Vector2d ex = box.half_extents.x() * Eigen::Vector2d(c, s);
  const Eigen::Vector2d ey = box.half_extents.y() * Eigen::Vector2d(-s, c);
  return {box.center - ex - ey, box.center + ex - ey, box.center + ex + ey, box.center - ex + ey};
}

/// @brief Throw vkc::InvalidArgument unless `shape` is well formed.
///
/// Boxes need finite centre/yaw and positive finite half extents; discs a finite centre and positive finite
/// radius; polygons at least 3 finite vertices, strictly convex or with collinear runs, non-zero area.
/// @param shape the shape to check.
/// @param name how the shape is named in the message (e.g. "obstacle 3").
inline void checkShape(const Shape2& shape, const std::string& name) {
  if (const auto* box = std::get_if<OrientedBox2>(&shape)) {
    check(box->center.allFinite() && std::isfinite(box->yaw), name, ": box centre/yaw must be finite, got centre (",
          box->center.x(), ", ", box->center.y(), ") yaw ", box->yaw);
    check(box->half_extents.allFinite() && (box->half_extents.array() > 0.0).all(), name,
          ": box half extents must be finite and > 0, got (", box->half_extents.x(), ", ", box->half_extents.y(), ")");
  } else if (const auto* disc = std::get_if<Disc2>(&shape)) {
    check(disc->center.allFinite(), name, ": disc centre must be finite, got (", disc->center.x(), ", ",
          disc->center.y(), ")");
    check(std::isfinite(disc->radius) && disc->radius > 0.0, name, ": disc radius must be finite and > 0, got ",
          disc->radius);
  } else {
    const auto& v = std::get<ConvexPolygon2>(shape).vertices;
    check(v.size() >= 3, name, ": convex polygon needs at least 3 vertices, got ", v.size());
    for (std::size_t i = 0; i < v.size(); ++i)
      check(v[i].allFinite(), name, ": polygon vertex ", i, " must be finite, got (", v[i].x(), ", ", v[i].y(), ")");
    double area2 = 0.0, scale = 0.0;
    for (std::size_t i = 0; i < v.size(); ++i) {
      const Eigen::Vector2d& a = v[i];
      const Eigen::Vector2d& b = v[(i + 1) % v.size()];
      area2 += a.x() * b.y() - a.y() * b.x();
      scale = std::max(scale, (b - a).squaredNorm());
    }
    check(std::abs(area2) > 1e-12 * scale, name, ": convex polygon has zero area");
    const double sign = area2 > 0.0 ? 1.0 : -1.0;
    for (std::size_t i = 0; i < v.size(); ++i) {
      const Eigen::Vector2d e0 = v[(i + 1) % v.size()] - v[i];
      const Eigen::Vector2d e1 = v[(i + 2) % v.size()] - v[(i + 1) % v.size()];
      const double cross = e0.x() * e1.y() - e0.y() * e1.x();
      check(sign * cross >= -1e-12 * scale, name, ": polygon is not convex at vertex ", (i + 1) % v.size(),
            " (expected all turns in one direction)");
    }
  }
}

namespace detail {

/// True if the convex polygon `poly` and the axis-aligned square [lo, hi] overlap with positive area
/// (separating-axis test; touching along an edge or at a corner, within `tol`, is not an overlap).
inline bool polygonOverlapsBox(const std::vector<Eigen::Vector2d>& poly, const Eigen::Vector2d& lo,
                               const Eigen::Vector2d& hi, double tol) {
  // Axes of the square.
  double pminx = poly[0].x(), pmaxx = poly[0].x(), pminy = poly[0].y(), pmaxy = poly[0].y();
  for (const auto& p : poly) {
    pminx = std::min(pminx, p.x());
    pmaxx = std::max(pmaxx, p.x());
    pminy = std::min(pminy, p.y());
    pmaxy = std::max(pmaxy, p.y());
  }
  if (pmaxx <= lo.x() + tol || hi.x() <= pminx + tol || pmaxy <= lo.y() + tol || hi.y() <= pminy + tol) return false;
  // Edge normals of the polygon.
  const Eigen::Vector2d sq[4] = {lo, Eigen::Vector2d(hi.x(), lo.y()), hi, Eigen::Vector2d(lo.x(), hi.y())};
  for (std::size_t i = 0; i < poly.size(); ++i) {
    const Eigen::Vector2d e = poly[(i + 1) % poly.size()] - poly[i];
    const double len = e.norm();
    if (len <= 0.0) continue;
    const Eigen::Vector2d n(-e.y() / len, e.x() / len);
    double a0 = n.dot(poly[0]), a1 = a0;
    for (const auto& p : poly) {
      const double d = n.dot(p);
      a0 = std::min(a0, d);
      a1 = std::max(a1, d);
    }
    double b0 = n.dot(sq[0]), b1 = b0;
    for (const auto& p : sq) {
      const double d = n.dot(p);
      b0 = std::min(b0, d);
      b1 = std::max(b1, d);
    }
    if (a1 <= b0 + tol || b1 <= a0 + tol) return false;
  }
  return true;
}

/// True if the disc overlaps the axis-aligned square [lo, hi] with positive area (tangency within tol is not).
inline bool discOverlapsBox(const Disc2& disc, const Eigen::Vector2d& lo, const Eigen::Vector2d& hi, double tol) {
  const Eigen::Vector2d closest = disc.center.cwiseMax(lo).cwiseMin(hi);
  const double r = disc.radius - tol;
  return r > 0.0 && (disc.center - closest).squaredNorm() < r * r;
}

/// Axis-aligned bounds of a (checked) shape: writes lo and hi.
inline void shapeBounds(const Shape2& shape, Eigen::Vector2d& lo, Eigen::Vector2d& hi) {
  if (const auto* disc = std::get_if<Disc2>(&shape)) {
    lo = disc->center.array() - disc->radius;
    hi = disc->center.array() + disc->radius;
    return;
  }
  const std::vector<Eigen::Vector2d> corners =
      std::holds_alternative<OrientedBox2>(shape) ? boxCorners(std::get<OrientedBox2>(shape))
                                                  : std::get<ConvexPolygon2>(shape).vertices;
  lo = hi = corners[0];
  for (const auto& p : corners) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
}

}  // namespace detail

}  // namespace vkc
