// Tutorial 04: A* base paths in the three arena scenarios of the paper's trajectory-initialization
// experiment (Sec. IV-B, Fig. 3): rasterize the obstacles, inflate them by the robot footprint, search the
// grid with A*, shortcut the path by line of sight and resample it to T waypoints (x, y, yaw) — the base part
// of the "A*-based" initial trajectory.
//
// Usage: tutorial_04_astar [output_folder]   (default vkc_output/04_astar)
// Writes scenario<k>.svg (grid, inflated obstacles, raw and shortcut paths, waypoints) and
// scenario<k>_waypoints.csv (k, x, y, yaw) for k = 1, 2, 3.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

#include "vkc/search/search.hpp"

namespace {

constexpr double kScale = 6.0;  // SVG pixels per grid cell

// Draw the occupied cells of `grid` that satisfy `pick`, merging horizontal runs into one rectangle.
template <typename Pick>
void drawCells(std::ostream& svg, const vkc::OccupancyGrid& grid, Pick pick, const char* colour) {
  const double px = kScale;  // one cell
  for (int y = 0; y < grid.height(); ++y) {
    int x = 0;
    while (x < grid.width()) {
      if (!pick(vkc::GridCell{x, y})) {
        ++x;
        continue;
      }
      const int x0 = x;
      while (x < grid.width() && pick(vkc::GridCell{x, y})) ++x;
      svg << "<rect x=\"" << x0 * px << "\" y=\"" << (grid.height() - 1 - y) * px << "\" width=\"" << (x - x0) * px
          << "\" height=\"" << px << "\" fill=\"" << colour << "\"/>\n";
    }
  }
}

struct Svg {
  const vkc::OccupancyGrid& grid;
  double sx(double x) const { return (x - grid.minCorner().x()) / grid.resolution() * kScale; }
  double sy(double y) const { return (grid.maxCorner().y() - y) / grid.resolution() * kScale; }
};

void polyline(std::ostream& svg, const Svg& m, const std::vector<Eigen::Vector2d>& path, const char* colour,
              double width, const char* dash) {
  svg << "<polyline fill=\"none\" stroke=\"" << colour << "\" stroke-width=\"" << width << "\"" << dash
      << " points=\"";
  for (const auto& p : path) svg << m.sx(p.x()) << "," << m.sy(p.y()) << " ";
  svg << "\"/>\n";
}

}  // namespace

int main(int argc, char** argv) {
  const std::filesystem::path out = argc > 1 ? argv[1] : "vkc_output/04_astar";
  std::filesystem::create_directories(out);
  const int T = 30;  // waypoints, as in the authors' settings

  std::printf("%-34s %-9s %9s %9s %9s %10s %5s\n", "scenario", "search", "cost[m]", "raw[m]", "short[m]",
              "expansions", "vert");
  for (int k = 1; k <= 3; ++k) {
    const vkc::ArenaScenario s = vkc::arenaScenario(k);
    const vkc::OccupancyGrid raw = vkc::arenaGrid(s);                      // obstacles, rasterized
    const vkc::OccupancyGrid inflated = vkc::inflate(raw, s.robot_radius);  // configuration space of the disc

    // Plain A* 4- and 8-connected, and the default: 8-connected with jump point search (same optimal cost).
    vkc::GridPathResult best;
    for (int variant = 0; variant < 3; ++variant) {
      vkc::GridPathOptions options;
      options.connectivity = variant == 0 ? vkc::Connectivity::Four : vkc::Connectivity::Eight;
      options.jump_point_search = variant == 2;
      const char* label = variant == 0 ? "A* 4" : variant == 1 ? "A* 8" : "JPS 8";
      const vkc::GridPathResult r = vkc::planGridPath(inflated, s.start, s.goal, options);
      if (r.status != vkc::GridPathStatus::Found) {  // never a partial path: a status and a reason
        std::printf("%-34s %-9s %s: %s\n", s.name.c_str(), label, vkc::toString(r.status), r.reason.c_str());
        continue;
      }
      const auto shortcut = vkc::shortcutPath(inflated, r.path);
      std::printf("%-34s %-9s %9.3f %9.3f %9.3f %10zu %5zu\n", s.name.c_str(), label, r.cost, vkc::pathLength(r.path),
                  vkc::pathLength(shortcut), r.expansions, shortcut.size());
      if (variant == 2) best = r;
    }
    if (best.status != vkc::GridPathStatus::Found) continue;

    // Shortcut and resample the default (JPS, 8-connected) path: T waypoints, equal arc-length spacing, tangent headings.
    const std::vector<Eigen::Vector2d> shortcut = vkc::shortcutPath(inflated, best.path);
    const Eigen::MatrixXd waypoints = vkc::resamplePath(shortcut, T, /*start_yaw=*/0.0);

    // CSV of the waypoints.
    const auto csv_path = out / ("scenario" + std::to_string(k) + "_waypoints.csv");
    std::ofstream csv(csv_path);
    csv << "k,x,y,yaw\n";
    for (int i = 0; i < T; ++i) csv << i << "," << waypoints(i, 0) << "," << waypoints(i, 1) << "," << waypoints(i, 2) << "\n";

    // SVG: inflated band light, obstacles dark, raw path blue, shortcut green, waypoints red with headings.
    const Svg m{inflated};
    const auto svg_path = out / ("scenario" + std::to_string(k) + ".svg");
    std::ofstream svg(svg_path);
    const double size = inflated.width() * kScale;
    svg << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << size << "\" height=\""
        << inflated.height() * kScale << "\" viewBox=\"0 0 " << size << " " << inflated.height() * kScale << "\">\n"
        << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
    drawCells(svg, inflated, [&](const vkc::GridCell& c) { return inflated.isOccupied(c) && !raw.isOccupied(c); },
              "#d9d9d9");
    drawCells(svg, raw, [&](const vkc::GridCell& c) { return raw.isOccupied(c); }, "#404040");
    polyline(svg, m, best.path, "#1f77b4", 2.0, "");
    polyline(svg, m, shortcut, "#2ca02c", 2.0, " stroke-dasharray=\"6,3\"");
    for (int i = 0; i < T; ++i) {
      const double x = waypoints(i, 0), y = waypoints(i, 1), yaw = waypoints(i, 2);
      svg << "<circle cx=\"" << m.sx(x) << "\" cy=\"" << m.sy(y) << "\" r=\"3\" fill=\"#d62728\"/>\n";
      svg << "<line x1=\"" << m.sx(x) << "\" y1=\"" << m.sy(y) << "\" x2=\"" << m.sx(x + 0.3 * std::cos(yaw))
          << "\" y2=\"" << m.sy(y + 0.3 * std::sin(yaw)) << "\" stroke=\"#d62728\" stroke-width=\"1.5\"/>\n";
    }
    for (const auto& p : {s.start, s.goal})  // the robot footprint at start and goal
      svg << "<circle cx=\"" << m.sx(p.x()) << "\" cy=\"" << m.sy(p.y()) << "\" r=\""
          << s.robot_radius / inflated.resolution() * kScale << "\" fill=\"none\" stroke=\"black\"/>\n";
    svg << "<text x=\"10\" y=\"20\" font-family=\"sans-serif\" font-size=\"14\">" << s.name
        << ": blue A* path (8-connected), green shortcut, red " << T << " waypoints</text>\n</svg>\n";
    std::printf("  wrote %s and %s\n", svg_path.string().c_str(), csv_path.string().c_str());
  }
  return 0;
}
