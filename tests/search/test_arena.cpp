// The reconstructed IV-B arena scenarios (include/vkc/search/arena.hpp) end to end: rasterize, inflate, plan,
// shortcut, resample; the robot disc stays clear of the original obstacle shapes.
#include <catch2/catch.hpp>

#include <cmath>
#include <variant>
#include <vector>

#include "search_test_oracles.hpp"
#include "vkc/search/arena.hpp"
#include "vkc/search/path.hpp"

namespace {

// Exact distance from a point to a box obstacle (all arena obstacles are boxes).
double distanceToShapes(const std::vector<vkc::Shape2>& shapes, const Eigen::Vector2d& p) {
  double best = vkc_test::kInf;
  for (const auto& s : shapes) {
    const auto corners = vkc::boxCorners(std::get<vkc::OrientedBox2>(s));
    best = std::min(best, vkc_test::pointPolygonSignedDistance(p, corners));
  }
  return best;
}

}  // namespace

TEST_CASE("arena: the three scenarios are as documented", "[search][arena]") {
  REQUIRE_THROWS_WITH(vkc::arenaScenario(0), Catch::Contains("must be 1, 2 or 3, got 0"));
  REQUIRE_THROWS_AS(vkc::arenaScenario(4), vkc::InvalidArgument);
  const std::size_t expected_obstacles[] = {4, 6, 6};
  for (int k = 1; k <= 3; ++k) {
    const auto s = vkc::arenaScenario(k);
    REQUIRE(s.id == k);
    REQUIRE(s.obstacles.size() == expected_obstacles[k - 1]);
    REQUIRE(s.start == Eigen::Vector2d(1.5, 5.0));
    REQUIRE(s.goal == Eigen::Vector2d(8.3, 5.0));
    REQUIRE(s.robot_radius == 0.55);
    const vkc::OccupancyGrid g = vkc::arenaGrid(s);
    REQUIRE(g.width() == 100);
    REQUIRE(g.height() == 100);
    // walls: the one-cell border ring (396 cells) plus the boxes, exactly (they lie on cell boundaries)
    const int boxes[] = {0, 100 + 100, 12 * 70 + 12 * 20 - 12};  // the small box overlaps the bottom wall
    REQUIRE(g.countOccupied() == 396 + boxes[k - 1]);
  }
}

TEST_CASE("arena: A* finds clear paths in all three scenarios; scenario 3 goes around the top",
          "[search][arena]") {
  for (int k = 1; k <= 3; ++k) {
    const auto s = vkc::arenaScenario(k);
    const vkc::OccupancyGrid inflated = vkc::inflate(vkc::arenaGrid(s), s.robot_radius);
    for (const auto conn : {vkc::Connectivity::Four, vkc::Connectivity::Eight}) {
      vkc::GridPathOptions o;
      o.connectivity = conn;
      const auto r = vkc::planGridPath(inflated, s.start, s.goal, o);
      CAPTURE(k, static_cast<int>(conn));
      REQUIRE(r.status == vkc::GridPathStatus::Found);
      const auto sc = vkc::shortcutPath(inflated, r.path);
      const Eigen::MatrixXd wp = vkc::resamplePath(sc, 30, 0.0);
      REQUIRE(wp(0, 0) == 1.5);
      REQUIRE(wp(29, 0) == 8.3);
      if (k == 1) {
        REQUIRE(r.cost == Approx(6.8));  // straight along row 50: cells 15 .. 83
        REQUIRE(sc.size() == 2);         // one straight segment
        REQUIRE(vkc::pathLength(sc) == Approx(6.8));
        if (conn == vkc::Connectivity::Four) REQUIRE(r.expansions == 68);
      }
      if (k == 3) {
        double top = 0.0;
        for (const auto& p : sc) top = std::max(top, p.y());
        REQUIRE(top > 8.5 + s.robot_radius);  // above the large box (which ends at y = 8.5)
      }
      // every sampled point of the raw and the shortcut path keeps the robot disc clear of every obstacle
      for (const auto* path : {&r.path, &sc}) {
        for (std::size_t i = 1; i < path->size(); ++i) {
          const Eigen::Vector2d a = (*path)[i - 1], b = (*path)[i];
          const int n = 1 + static_cast<int>((b - a).norm() / 0.01);
          for (int j = 0; j <= n; ++j)
            REQUIRE(distanceToShapes(s.obstacles, a + (b - a) * (static_cast<double>(j) / n)) >= s.robot_radius);
        }
      }
    }
  }
}

TEST_CASE("arena: scenario 3 is closed below the large box for this robot", "[search][arena]") {
  auto s = vkc::arenaScenario(3);
  s.obstacles.push_back(vkc::makeBox2(5.0, 9.25, 1.2, 1.5));  // close the gap above the large box
  const vkc::OccupancyGrid inflated = vkc::inflate(vkc::arenaGrid(s), s.robot_radius);
  const auto r = vkc::planGridPath(inflated, s.start, s.goal);
  REQUIRE(r.status == vkc::GridPathStatus::NoPath);
  REQUIRE(r.path.empty());
}
