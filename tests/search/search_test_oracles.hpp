// Independent reference implementations used as oracles by the search tests (deliberately simple: no heap,
// no shared code with include/vkc/search/).
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "vkc/search/occupancy_grid.hpp"

namespace vkc_test {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Grid neighbour rule, written out independently: 4 edge moves; diagonal moves only if the target and both
// cells sharing an edge with start and target are in the grid and free.
inline bool oracleFree(const std::vector<int>& occ, int w, int h, int x, int y) {
  return x >= 0 && y >= 0 && x < w && y < h && occ[y * w + x] == 0;
}

// O(N^2) Dijkstra (linear scan for the minimum) over a grid; returns distances (in cells * res) to every cell.
inline std::vector<double> oracleGridDistances(const std::vector<int>& occ, int w, int h, int sx, int sy, bool eight,
                                               double res) {
  const int n = w * h;
  std::vector<double> dist(n, kInf);
  std::vector<char> done(n, 0);
  dist[sy * w + sx] = 0.0;
  for (int it = 0; it < n; ++it) {
    int u = -1;
    for (int v = 0; v < n; ++v)
      if (!done[v] && dist[v] < kInf && (u < 0 || dist[v] < dist[u])) u = v;
    if (u < 0) break;
    done[u] = 1;
    const int ux = u % w, uy = u / w;
    for (int dy = -1; dy <= 1; ++dy) {
      for (int dx = -1; dx <= 1; ++dx) {
        if (dx == 0 && dy == 0) continue;
        const bool diagonal = dx != 0 && dy != 0;
        if (diagonal && !eight) continue;
        if (!oracleFree(occ, w, h, ux + dx, uy + dy)) continue;
        if (diagonal && (!oracleFree(occ, w, h, ux + dx, uy) || !oracleFree(occ, w, h, ux, uy + dy))) continue;
        const double c = diagonal ? std::sqrt(2.0) * res : res;
        const int v = (uy + dy) * w + ux + dx;
        if (dist[u] + c < dist[v]) dist[v] = dist[u] + c;
      }
    }
  }
  return dist;
}

// Squared distance between two closed axis-aligned rectangles [alo, ahi] and [blo, bhi].
inline double boxBoxDistance2(const Eigen::Vector2d& alo, const Eigen::Vector2d& ahi, const Eigen::Vector2d& blo,
                              const Eigen::Vector2d& bhi) {
  const double gx = std::max({0.0, blo.x() - ahi.x(), alo.x() - bhi.x()});
  const double gy = std::max({0.0, blo.y() - ahi.y(), alo.y() - bhi.y()});
  return gx * gx + gy * gy;
}

// Squared distance from a point to a closed axis-aligned rectangle.
inline double pointBoxDistance2(const Eigen::Vector2d& p, const Eigen::Vector2d& lo, const Eigen::Vector2d& hi) {
  return boxBoxDistance2(p, p, lo, hi);
}

// Square of a grid cell.
inline void cellSquare(const vkc::OccupancyGrid& g, const vkc::GridCell& c, Eigen::Vector2d& lo, Eigen::Vector2d& hi) {
  lo = g.minCorner() + g.resolution() * Eigen::Vector2d(c.x, c.y);
  hi = lo + Eigen::Vector2d::Constant(g.resolution());
}

// Distance from a point to a segment.
inline double pointSegmentDistance(const Eigen::Vector2d& p, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  const Eigen::Vector2d d = b - a;
  const double l2 = d.squaredNorm();
  const double t = l2 > 0.0 ? std::clamp((p - a).dot(d) / l2, 0.0, 1.0) : 0.0;
  return (p - (a + t * d)).norm();
}

// Signed distance from a point to a convex polygon (negative inside), any winding.
inline double pointPolygonSignedDistance(const Eigen::Vector2d& p, const std::vector<Eigen::Vector2d>& poly) {
  double area2 = 0.0;
  for (std::size_t i = 0; i < poly.size(); ++i) {
    const auto& a = poly[i];
    const auto& b = poly[(i + 1) % poly.size()];
    area2 += a.x() * b.y() - a.y() * b.x();
  }
  bool inside = true;
  double dmin = kInf;
  for (std::size_t i = 0; i < poly.size(); ++i) {
    const auto& a = poly[i];
    const auto& b = poly[(i + 1) % poly.size()];
    const Eigen::Vector2d e = b - a, q = p - a;
    const double cross = e.x() * q.y() - e.y() * q.x();
    if ((area2 > 0 && cross < 0) || (area2 < 0 && cross > 0)) inside = false;
    dmin = std::min(dmin, pointSegmentDistance(p, a, b));
  }
  return inside ? -dmin : dmin;
}

}  // namespace vkc_test
