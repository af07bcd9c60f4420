/// @file
/// @brief Post-processing of grid paths: cells to world points, line-of-sight shortcutting, and resampling
/// to T waypoints with headings (the base part of the A*-based initial trajectory of Sec. IV-B).
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <vector>

#include "vkc/core/exceptions.hpp"
#include "vkc/search/occupancy_grid.hpp"

namespace vkc {

namespace detail {

/// Wrap an angle to [-pi, pi).
inline double searchWrapAngle(double a) {
  const double two_pi = 2.0 * 3.14159265358979323846;
  a = std::fmod(a + 3.14159265358979323846, two_pi);
  if (a < 0.0) a += two_pi;
  return a - 3.14159265358979323846;
}

inline void checkPoints(const std::vector<Eigen::Vector2d>& path, const char* who) {
  check(!path.empty(), who, ": path must contain at least one point, got an empty path");
  for (std::size_t i = 0; i < path.size(); ++i)
    check(path[i].allFinite(), who, ": path point ", i, " must be finite, got (", path[i].x(), ", ", path[i].y(), ")");
}

}  // namespace detail

/// @brief World centres of a sequence of cells.
/// @param grid the grid defining the cell geometry.
/// @param cells the cells.
/// @return one centre per cell.
inline std::vector<Eigen::Vector2d> cellsToWorld(const OccupancyGrid& grid, const std::vector<GridCell>& cells) {
  std::vector<Eigen::Vector2d> out;
  out.reserve(cells.size());
  for (const auto& c : cells) out.push_back(grid.cellCenter(c));
  return out;
}

/// @brief Total length of a polyline (m).
/// @param path the points (may be empty).
/// @return the sum of the segment lengths.
inline double pathLength(const std::vector<Eigen::Vector2d>& path) {
  double length = 0.0;
  for (std::size_t i = 1; i < path.size(); ++i) length += (path[i] - path[i - 1]).norm();
  return length;
}

/// @brief Call `visit(cell)` for every cell whose closed square touches the segment [a, b] (supercover,
/// including cells touched only at a corner or along an edge, within 1e-9 cells), column by column.
///
/// Stops early and returns false as soon as `visit` returns false; cells may lie outside the grid.
/// @tparam Visit callable `bool(const GridCell&)`.
/// @param grid the grid defining the cell geometry.
/// @param a segment start (m), finite.
/// @param b segment end (m), finite.
/// @param visit called per touched cell; return false to stop.
/// @return true if every call returned true.
/// @throws vkc::InvalidArgument if a or b is not finite.
template <typename Visit>
bool forEachSupercoverCell(const OccupancyGrid& grid, const Eigen::Vector2d& a, const Eigen::Vector2d& b,
                           Visit&& visit) {
  check(a.allFinite() && b.allFinite(), "forEachSupercoverCell: segment end points must be finite, got (", a.x(),
        ", ", a.y(), ") and (", b.x(), ", ", b.y(), ")");
  const double res = grid.resolution();
  const double tol = 1e-9 * res;
  const Eigen::Vector2d o = grid.minCorner();
  const double lim = 1e9;
  const auto cellOf = [&](double v, double origin) {
    return static_cast<int>(std::clamp(std::floor((v - origin) / res), -lim, lim));
  };
  const int cx0 = cellOf(std::min(a.x(), b.x()) - tol, o.x());
  const int cx1 = cellOf(std::max(a.x(), b.x()) + tol, o.x());
  const double dx = b.x() - a.x(), dy = b.y() - a.y();
  for (int cx = cx0; cx <= cx1; ++cx) {
    double t0 = 0.0, t1 = 1.0;
    if (dx != 0.0) {
      const double xl = o.x() + cx * res - tol, xr = o.x() + (cx + 1) * res + tol;
      double ta = (xl - a.x()) / dx, tb = (xr - a.x()) / dx;
      if (ta > tb) std::swap(ta, tb);
      t0 = std::max(0.0, ta);
      t1 = std::min(1.0, tb);
      if (t0 > t1) continue;
    }
    const double ya = a.y() + t0 * dy, yb = a.y() + t1 * dy;
    const int cy0 = cellOf(std::min(ya, yb) - tol, o.y());
    const int cy1 = cellOf(std::max(ya, yb) + tol, o.y());
    for (int cy = cy0; cy <= cy1; ++cy)
      if (!visit(GridCell{cx, cy})) return false;
  }
  return true;
}

/// @brief True if the segment [a, b] touches only free in-grid cells (supercover of forEachSupercoverCell()).
///
/// On a grid inflated with InflationMode::CellConservative this certifies the whole segment collision-free
/// for the disc robot.
/// @param grid the (inflated) grid.
/// @param a segment start (m), finite.
/// @param b segment end (m), finite.
/// @return whether every touched cell is inside the grid and free.
/// @throws vkc::InvalidArgument if a or b is not finite.
inline bool lineOfSight(const OccupancyGrid& grid, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return forEachSupercoverCell(grid, a, b, [&](const GridCell& c) { return !grid.isOccupied(c); });
}

/// @brief Greedy line-of-sight shortcutting ("string pulling") of a path over the inflated grid.
///
/// From the current anchor point, jump to the FARTHEST later point visible by lineOfSight(); if not even the
/// next point is visible (possible when a raw segment runs along a cell boundary next to an occupied cell),
/// keep the next point as it is. End points are kept exactly; the result is a subsequence of the input.
/// @param grid the (inflated) grid the path was planned on.
/// @param path the points, e.g. GridPathResult::path (non-empty, finite).
/// @return the shortcut path (same first and last point, never longer than the input).
/// @throws vkc::InvalidArgument on an empty path or a non-finite point.
inline std::vector<Eigen::Vector2d> shortcutPath(const OccupancyGrid& grid, const std::vector<Eigen::Vector2d>& path) {
  detail::checkPoints(path, "shortcutPath");
  std::vector<Eigen::Vector2d> out{path.front()};
  const std::size_t n = path.size();
  std::size_t i = 0;
  while (i + 1 < n) {
    std::size_t next = i + 1;
    for (std::size_t j = n - 1; j > i + 1; --j) {
      if (lineOfSight(grid, path[i], path[j])) {
        next = j;
        break;
      }
    }
    out.push_back(path[next]);
    i = next;
  }
  return out;
}

/// @brief Resample a polyline to `num_waypoints` points evenly spaced by arc length, with a heading each.
///
/// Waypoint k lies at arc length \f$ s_k = L k / (T-1) \f$; the first and last waypoints are the path's end
/// points exactly. The heading is the tangent direction of the segment holding the waypoint (at a vertex: the
/// outgoing segment; the last waypoint: the last segment), unwrapped so that consecutive headings differ by at
/// most pi and the first heading is the tangent's representative nearest to `start_yaw`. A path of zero length
/// (a single point, or repeated points) gives T copies of its point, all with heading `start_yaw`.
/// @param path the polyline (non-empty, finite), e.g. the output of shortcutPath().
/// @param num_waypoints T >= 2.
/// @param start_yaw reference heading (rad, finite): the heading of a degenerate path, and the branch the
///        unwrapped headings start from.
/// @return a T x 3 matrix, row k = (x, y, yaw).
/// @throws vkc::InvalidArgument on an empty path, a non-finite point or yaw, or T < 2.
inline Eigen::MatrixXd resamplePath(const std::vector<Eigen::Vector2d>& path, int num_waypoints, double start_yaw) {
  detail::checkPoints(path, "resamplePath");
  check(num_waypoints >= 2, "resamplePath: num_waypoints must be >= 2, got ", num_waypoints);
  check(std::isfinite(start_yaw), "resamplePath: start_yaw must be finite, got ", start_yaw);
  // Drop repeated points (zero-length segments have no tangent).
  std::vector<Eigen::Vector2d> p{path.front()};
  double scale = 1.0;
  for (const auto& q : path) scale = std::max(scale, q.cwiseAbs().maxCoeff());
  for (std::size_t i = 1; i < path.size(); ++i)
    if ((path[i] - p.back()).norm() > 1e-12 * scale) p.push_back(path[i]);
  if (p.size() > 1) p.back() = path.back();  // the last point exactly

  const int T = num_waypoints;
  Eigen::MatrixXd out(T, 3);
  if (p.size() == 1) {
    for (int k = 0; k < T; ++k) out.row(k) << path.front().x(), path.front().y(), start_yaw;
    return out;
  }
  std::vector<double> s(p.size(), 0.0);
  for (std::size_t i = 1; i < p.size(); ++i) s[i] = s[i - 1] + (p[i] - p[i - 1]).norm();
  const double L = s.back();
  const std::size_t nseg = p.size() - 1;
  std::size_t seg = 0;
  double prev_yaw = start_yaw;
  for (int k = 0; k < T; ++k) {
    const double sk = (k == T - 1) ? L : L * static_cast<double>(k) / static_cast<double>(T - 1);
    while (seg + 1 < nseg && sk >= s[seg + 1]) ++seg;
    const double len = s[seg + 1] - s[seg];
    const double t = std::clamp((sk - s[seg]) / len, 0.0, 1.0);
    Eigen::Vector2d xy = p[seg] + t * (p[seg + 1] - p[seg]);
    if (k == 0) xy = p.front();
    if (k == T - 1) xy = p.back();
    const Eigen::Vector2d d = p[seg + 1] - p[seg];
    const double tangent = std::atan2(d.y(), d.x());
    const double yaw = prev_yaw + detail::searchWrapAngle(tangent - prev_yaw);
    out.row(k) << xy.x(), xy.y(), yaw;
    prev_yaw = yaw;
  }
  return out;
}

}  // namespace vkc
