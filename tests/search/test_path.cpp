// Line of sight, shortcutting and resampling (include/vkc/search/path.hpp).
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "search_test_oracles.hpp"
#include "vkc/search/path.hpp"

using vkc::GridCell;
using vkc::OccupancyGrid;

namespace {

const double kPi = 3.14159265358979323846;

// Minimum distance from a point to the squares of the occupied cells of g (inf if none).
double clearance(const OccupancyGrid& g, const Eigen::Vector2d& p) {
  double best = vkc_test::kInf;
  for (int i = 0; i < g.numCells(); ++i) {
    const GridCell c = g.cellAt(i);
    if (!g.isOccupied(c)) continue;
    Eigen::Vector2d lo, hi;
    vkc_test::cellSquare(g, c, lo, hi);
    best = std::min(best, std::sqrt(vkc_test::pointBoxDistance2(p, lo, hi)));
  }
  return best;
}

// Arc-length position of point q on polyline p (q must lie on it).
double arcPosition(const std::vector<Eigen::Vector2d>& p, const Eigen::Vector2d& q) {
  double s = 0.0, best_d = vkc_test::kInf, best_s = 0.0;
  for (std::size_t i = 1; i < p.size(); ++i) {
    const Eigen::Vector2d d = p[i] - p[i - 1];
    const double l = d.norm();
    const double t = std::clamp((q - p[i - 1]).dot(d) / (l * l), 0.0, 1.0);
    const double dist = (q - (p[i - 1] + t * d)).norm();
    if (dist < best_d) {
      best_d = dist;
      best_s = s + t * l;
    }
    s += l;
  }
  REQUIRE(best_d < 1e-9);
  return best_s;
}

}  // namespace

TEST_CASE("path: line of sight uses the closed supercover of the segment", "[search][path]") {
  OccupancyGrid g({0, 0}, {5, 5}, 1.0);
  g.setOccupied({2, 2});
  REQUIRE(vkc::lineOfSight(g, {0.5, 0.5}, {4.5, 0.5}));
  REQUIRE(!vkc::lineOfSight(g, {0.5, 2.5}, {4.5, 2.5}));  // straight through
  REQUIRE(!vkc::lineOfSight(g, {0.5, 0.5}, {4.5, 4.5}));  // diagonal through the centre
  REQUIRE(!vkc::lineOfSight(g, {1.0, 4.0}, {4.0, 1.0}));  // the anti-diagonal of the occupied cell
  REQUIRE(!vkc::lineOfSight(g, {0.5, 2.0}, {4.5, 2.0}));  // along the lower edge of the occupied cell
  REQUIRE(vkc::lineOfSight(g, {0.5, 1.99}, {4.5, 1.99}));  // just below it
  REQUIRE(!vkc::lineOfSight(g, {0.5, 1.5}, {4.5, 5.5}));  // leaves the grid (and hits nothing else)
  REQUIRE(!vkc::lineOfSight(g, {0.5, 0.5}, {0.5, -0.5}));
  REQUIRE(!vkc::lineOfSight(g, {2.5, 2.5}, {2.5, 2.5}));  // a point in an occupied cell
  REQUIRE(vkc::lineOfSight(g, {0.5, 4.5}, {0.5, 4.5}));
  // the visited cells of a generic segment are exactly those whose closed square it meets
  std::mt19937 rng(3u);
  std::uniform_real_distribution<double> u(0.0, 5.0);
  for (int trial = 0; trial < 200; ++trial) {
    const Eigen::Vector2d a(u(rng), u(rng)), b(u(rng), u(rng));
    std::vector<GridCell> seen;
    vkc::forEachSupercoverCell(g, a, b, [&](const GridCell& c) {
      seen.push_back(c);
      return true;
    });
    for (int y = -1; y <= 5; ++y) {
      for (int x = -1; x <= 5; ++x) {
        Eigen::Vector2d lo(x, y), hi(x + 1, y + 1);
        // segment-square intersection by dense sampling along the segment (a square touched only at an
        // isolated point could be missed by sampling: only check "sampled inside => visited")
        bool hit = false;
        for (int k = 0; k <= 2000 && !hit; ++k) {
          const Eigen::Vector2d p = a + (b - a) * (k / 2000.0);
          hit = vkc_test::pointBoxDistance2(p, lo, hi) == 0.0;
        }
        const bool visited = std::find(seen.begin(), seen.end(), GridCell{x, y}) != seen.end();
        if (hit) REQUIRE(visited);
        if (visited) {  // a visited square is really met by the segment (distance segment-square ~ 0)
          double dmin = vkc_test::kInf;
          for (int k = 0; k <= 2000; ++k) {
            const Eigen::Vector2d p = a + (b - a) * (k / 2000.0);
            dmin = std::min(dmin, std::sqrt(vkc_test::pointBoxDistance2(p, lo, hi)));
          }
          REQUIRE(dmin <= (b - a).norm() / 2000.0 + 1e-9);
        }
      }
    }
  }
  REQUIRE_THROWS_AS(vkc::lineOfSight(g, {std::nan(""), 0}, {1, 1}), vkc::InvalidArgument);
}

TEST_CASE("path: shortcut paths never touch occupied cells and keep the robot clear of obstacles",
          "[search][path]") {
  std::mt19937 rng(99u);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const double radius = 0.25;
  int checked = 0;
  for (int trial = 0; trial < 60; ++trial) {
    OccupancyGrid raw({0, 0}, {5, 5}, 0.1);
    for (int k = 0; k < 6; ++k) {
      if (k % 2) {
        vkc::rasterize(raw, vkc::makeBox2(5 * u(rng), 5 * u(rng), 0.2 + 1.2 * u(rng), 0.2 + 1.2 * u(rng), 3 * u(rng)));
      } else {
        vkc::Disc2 d;
        d.center = {5 * u(rng), 5 * u(rng)};
        d.radius = 0.1 + 0.4 * u(rng);
        vkc::rasterize(raw, d);
      }
    }
    const OccupancyGrid inflated = vkc::inflate(raw, radius);
    const Eigen::Vector2d start(0.4 + 0.5 * u(rng), 0.4 + 4.2 * u(rng)), goal(4.1 + 0.5 * u(rng), 0.4 + 4.2 * u(rng));
    if (inflated.isOccupiedAt(start) || inflated.isOccupiedAt(goal)) continue;
    for (const auto conn : {vkc::Connectivity::Four, vkc::Connectivity::Eight}) {
      vkc::GridPathOptions o;
      o.connectivity = conn;
      const auto r = vkc::planGridPath(inflated, start, goal, o);
      if (r.status != vkc::GridPathStatus::Found) continue;
      const auto sc = vkc::shortcutPath(inflated, r.path);
      CAPTURE(trial, static_cast<int>(conn));
      REQUIRE(sc.front() == start);
      REQUIRE(sc.back() == goal);
      REQUIRE(sc.size() <= r.path.size());
      REQUIRE(vkc::pathLength(sc) <= vkc::pathLength(r.path) + 1e-12);
      // a subsequence of the raw path
      std::size_t j = 0;
      for (const auto& p : sc) {
        while (j < r.path.size() && r.path[j] != p) ++j;
        REQUIRE(j < r.path.size());
      }
      // every point of both paths (sampled every 5 mm) is at least `radius` from every occupied raw square
      for (const auto* path : {&r.path, &sc}) {
        for (std::size_t i = 1; i < path->size(); ++i) {
          const Eigen::Vector2d a = (*path)[i - 1], b = (*path)[i];
          const int n = 1 + static_cast<int>((b - a).norm() / 0.005);
          for (int k = 0; k <= n; ++k) {
            const Eigen::Vector2d p = a + (b - a) * (static_cast<double>(k) / n);
            REQUIRE(clearance(raw, p) >= radius - 1e-9);
          }
        }
      }
      // and every shortcut segment is in line of sight on the inflated grid (the shortcut's own guarantee)
      for (std::size_t i = 1; i < sc.size(); ++i) {
        const bool visible = vkc::lineOfSight(inflated, sc[i - 1], sc[i]);
        const bool raw_step = std::find(r.path.begin(), r.path.end(), sc[i - 1]) + 1 ==
                              std::find(r.path.begin(), r.path.end(), sc[i]);
        REQUIRE((visible || raw_step));
      }
      ++checked;
    }
  }
  REQUIRE(checked > 30);
  REQUIRE_THROWS_WITH(vkc::shortcutPath(OccupancyGrid(), {}), Catch::Contains("empty path"));
}

TEST_CASE("path: resampling by arc length, exact end points, tangent headings", "[search][path]") {
  SECTION("an L-shaped path of length 7 into 8 waypoints, 1 m apart") {
    const std::vector<Eigen::Vector2d> p = {{0, 0}, {3, 0}, {3, 4}};
    const Eigen::MatrixXd w = vkc::resamplePath(p, 8, 0.0);
    REQUIRE(w.rows() == 8);
    REQUIRE(w.cols() == 3);
    const double ex[] = {0, 1, 2, 3, 3, 3, 3, 3}, ey[] = {0, 0, 0, 0, 1, 2, 3, 4};
    for (int k = 0; k < 8; ++k) {
      REQUIRE(w(k, 0) == Approx(ex[k]).margin(1e-12));
      REQUIRE(w(k, 1) == Approx(ey[k]).margin(1e-12));
      REQUIRE(w(k, 2) == Approx(k < 3 ? 0.0 : kPi / 2).margin(1e-12));  // at the vertex: the outgoing segment
    }
    REQUIRE(w(0, 0) == 0.0);
    REQUIRE(w(7, 1) == 4.0);
  }
  SECTION("random polylines: end points bit-exact, equal arc-length spacing, continuous headings") {
    std::mt19937 rng(11u);
    std::uniform_real_distribution<double> u(-5.0, 5.0);
    for (int trial = 0; trial < 100; ++trial) {
      std::vector<Eigen::Vector2d> p;
      const int n = 2 + static_cast<int>(rng() % 8);
      for (int i = 0; i < n; ++i) p.emplace_back(u(rng), u(rng));
      const int T = 2 + static_cast<int>(rng() % 40);
      const double yaw0 = u(rng);
      const Eigen::MatrixXd w = vkc::resamplePath(p, T, yaw0);
      CAPTURE(trial, n, T);
      REQUIRE(w(0, 0) == p.front().x());
      REQUIRE(w(0, 1) == p.front().y());
      REQUIRE(w(T - 1, 0) == p.back().x());
      REQUIRE(w(T - 1, 1) == p.back().y());
      const double L = vkc::pathLength(p);
      for (int k = 0; k < T; ++k) {
        REQUIRE(arcPosition(p, w.row(k).head<2>().transpose()) == Approx(L * k / (T - 1)).margin(1e-9));
        if (k > 0) REQUIRE(std::abs(w(k, 2) - w(k - 1, 2)) <= kPi + 1e-12);
      }
      REQUIRE(std::abs(w(0, 2) - yaw0) <= kPi + 1e-12);  // the branch nearest to the reference heading
      // the heading of each waypoint is the direction of a path segment holding the waypoint
      for (int k = 0; k < T; ++k) {
        const Eigen::Vector2d q = w.row(k).head<2>().transpose();
        bool match = false;
        for (std::size_t i = 1; i < p.size() && !match; ++i) {
          const Eigen::Vector2d d = p[i] - p[i - 1];
          if (vkc_test::pointSegmentDistance(q, p[i - 1], p[i]) > 1e-9) continue;
          const double diff = std::remainder(w(k, 2) - std::atan2(d.y(), d.x()), 2 * kPi);
          match = std::abs(diff) < 1e-9;
        }
        REQUIRE(match);
      }
    }
  }
  SECTION("headings are unwrapped around a loop traversed twice") {
    std::vector<Eigen::Vector2d> p;
    for (int lap = 0; lap < 2; ++lap)
      for (const auto& q : std::vector<Eigen::Vector2d>{{0, 0}, {1, 0}, {1, 1}, {0, 1}}) p.push_back(q);
    p.emplace_back(0, 0);
    const Eigen::MatrixXd w = vkc::resamplePath(p, 33, 0.0);  // 8 m, 0.25 m apart
    for (int k = 1; k < 33; ++k) REQUIRE(w(k, 2) >= w(k - 1, 2) - 1e-12);  // counter-clockwise: non-decreasing
    REQUIRE(w(32, 2) == Approx(2 * kPi + 1.5 * kPi));  // the last segment (0,1)->(0,0) heads -pi/2 + 4 pi
    // a different reference branch shifts everything by 2 pi
    const Eigen::MatrixXd w2 = vkc::resamplePath(p, 33, 2 * kPi);
    REQUIRE((w2.col(2).array() - w.col(2).array() - 2 * kPi).abs().maxCoeff() < 1e-12);
  }
  SECTION("a zero-length path keeps the given start heading") {
    for (const auto& p : {std::vector<Eigen::Vector2d>{{1, 2}}, std::vector<Eigen::Vector2d>{{1, 2}, {1, 2}, {1, 2}}}) {
      const Eigen::MatrixXd w = vkc::resamplePath(p, 5, 0.7);
      for (int k = 0; k < 5; ++k) {
        REQUIRE(w(k, 0) == 1.0);
        REQUIRE(w(k, 1) == 2.0);
        REQUIRE(w(k, 2) == 0.7);
      }
    }
    // repeated points inside a path are skipped, not given a heading of their own
    const Eigen::MatrixXd w = vkc::resamplePath({{0, 0}, {0, 0}, {0, 2}, {0, 2}}, 3, 0.0);
    REQUIRE(w(1, 1) == Approx(1.0));
    REQUIRE(w(0, 2) == Approx(kPi / 2));
    REQUIRE(w(2, 2) == Approx(kPi / 2));
  }
  SECTION("bad input throws vkc::InvalidArgument") {
    using Catch::Contains;
    REQUIRE_THROWS_WITH(vkc::resamplePath({{0, 0}, {1, 0}}, 1, 0.0), Contains("num_waypoints must be >= 2, got 1"));
    REQUIRE_THROWS_WITH(vkc::resamplePath({}, 5, 0.0), Contains("empty path"));
    REQUIRE_THROWS_WITH(vkc::resamplePath({{0, 0}, {std::nan(""), 0}}, 5, 0.0), Contains("path point 1 must be finite"));
    REQUIRE_THROWS_WITH(vkc::resamplePath({{0, 0}, {1, 0}}, 5, std::nan("")), Contains("start_yaw"));
  }
}

TEST_CASE("path: cellsToWorld gives the cell centres", "[search][path]") {
  const OccupancyGrid g;
  const auto w = vkc::cellsToWorld(g, {{0, 0}, {99, 10}});
  REQUIRE(w[0].isApprox(Eigen::Vector2d(0.05, 0.05)));
  REQUIRE(w[1].isApprox(Eigen::Vector2d(9.95, 1.05)));
}
