/// @file
/// @brief The three 2-D arena scenarios of the paper's trajectory-initialization experiment (Sec. IV-B, Fig. 3),
/// as reconstructed by us: the paper gives no coordinates, only "no obstacles", "two small obstacles" and
/// "one much larger obstacle" in a 10 m x 10 m arena on a 100 x 100 grid.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "vkc/core/exceptions.hpp"
#include "vkc/search/occupancy_grid.hpp"
#include "vkc/search/shapes2d.hpp"

namespace vkc {

/// @brief One arena scenario: bounds, 2-D obstacles, start and goal base positions, robot footprint radius.
struct ArenaScenario {
  int id = 0;                                                  ///< Scenario number 1, 2 or 3.
  std::string name;                                            ///< Short description.
  Eigen::Vector2d min_corner = Eigen::Vector2d(0.0, 0.0);      ///< Arena lower-left corner (m).
  Eigen::Vector2d max_corner = Eigen::Vector2d(10.0, 10.0);    ///< Arena upper-right corner (m).
  double resolution = 0.1;                                     ///< Grid cell size (m): 100 x 100 cells.
  std::vector<Shape2> obstacles;                               ///< Walls (first four) then the scenario's boxes.
  Eigen::Vector2d start = Eigen::Vector2d(1.5, 5.0);           ///< Robot base start position (m).
  Eigen::Vector2d goal = Eigen::Vector2d(8.3, 5.0);            ///< Goal base position in front of the stick (m).
  double robot_radius = 0.55;  ///< Footprint disc radius (m): Husky 0.99 x 0.67 m with margin.
};

/// @brief Wall thickness of the reconstructed arena (m): each border wall is a box lying inside the arena.
inline constexpr double kArenaWallThickness = 0.1;

/// @brief The IV-B arena scenario `k` (our reconstruction; the paper gives no coordinates).
///
/// All three: arena [0, 10] x [0, 10] m with 0.1 m thick walls along the inside of its border; robot start
/// (1.5, 5.0), goal base position (8.3, 5.0) in front of the stick; robot footprint disc of radius 0.55 m.
/// - Scenario 1: no obstacles.
/// - Scenario 2: two 1.0 x 1.0 m boxes centred at (5.0, 4.0) and (6.5, 6.2).
/// - Scenario 3: a 1.2 x 7.0 m box centred at (5.0, 5.0) and a 1.2 x 2.0 m box centred at (7.0, 1.0):
///   the gap below the large box is closed by the second box for a robot of this size, so the path must go
///   around the top.
/// @note Reconstructs the layout of Sec. IV-B / Fig. 3 of the paper.
/// @param k scenario number, 1, 2 or 3.
/// @return the scenario.
/// @throws vkc::InvalidArgument if k is not 1, 2 or 3.
inline ArenaScenario arenaScenario(int k) {
  check(k >= 1 && k <= 3, "arenaScenario: scenario number must be 1, 2 or 3, got ", k);
  ArenaScenario s;
  s.id = k;
  const double t = kArenaWallThickness;
  s.obstacles.push_back(makeBox2(5.0, 0.5 * t, 10.0, t));          // bottom wall
  s.obstacles.push_back(makeBox2(5.0, 10.0 - 0.5 * t, 10.0, t));   // top wall
  s.obstacles.push_back(makeBox2(0.5 * t, 5.0, t, 10.0));          // left wall
  s.obstacles.push_back(makeBox2(10.0 - 0.5 * t, 5.0, t, 10.0));   // right wall
  if (k == 1) {
    s.name = "scenario 1: no obstacles";
  } else if (k == 2) {
    s.name = "scenario 2: two small obstacles";
    s.obstacles.push_back(makeBox2(5.0, 4.0, 1.0, 1.0));
    s.obstacles.push_back(makeBox2(6.5, 6.2, 1.0, 1.0));
  } else {
    s.name = "scenario 3: one large obstacle";
    s.obstacles.push_back(makeBox2(5.0, 5.0, 1.2, 7.0));
    s.obstacles.push_back(makeBox2(7.0, 1.0, 1.2, 2.0));
  }
  return s;
}

/// @brief Rasterize a scenario's obstacles into a fresh grid over its bounds (not inflated).
/// @param scenario the scenario.
/// @return the occupancy grid of the obstacles.
inline OccupancyGrid arenaGrid(const ArenaScenario& scenario) {
  OccupancyGrid grid(scenario.min_corner, scenario.max_corner, scenario.resolution);
  rasterize(grid, scenario.obstacles);
  return grid;
}

}  // namespace vkc
