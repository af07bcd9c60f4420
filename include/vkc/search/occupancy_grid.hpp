/// @file
/// @brief 2-D occupancy grid: rasterization of planar obstacles, inflation by the robot footprint, and
/// A* grid path planning for the base (the "A*-based" initialization of Sec. IV-B of the paper).
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "vkc/core/exceptions.hpp"
#include "vkc/search/astar.hpp"
#include "vkc/search/shapes2d.hpp"

namespace vkc {

/// @brief Integer cell coordinates: column `x` (along world x) and row `y` (along world y).
struct GridCell {
  int x = 0;  ///< Column index, 0 at the grid's minimum x.
  int y = 0;  ///< Row index, 0 at the grid's minimum y.
  /// @brief Equality of both indices.
  /// @param other the cell to compare with.
  /// @return true if both indices agree.
  bool operator==(const GridCell& other) const { return x == other.x && y == other.y; }
  /// @brief Inequality of either index.
  /// @param other the cell to compare with.
  /// @return true if an index differs.
  bool operator!=(const GridCell& other) const { return !(*this == other); }
};

/// @brief A rectangular occupancy grid of square cells over an axis-aligned world rectangle.
///
/// Cell (x, y) covers the closed square \f$[x_0 + x r, x_0 + (x+1) r] \times [y_0 + y r, y_0 + (y+1) r]\f$
/// with \f$(x_0, y_0)\f$ = minCorner() and r = resolution(); its linear index is `y * width() + x`.
/// Cells outside the grid count as occupied. The default grid is the IV-B arena: 100 x 100 cells of
/// 0.1 m over [0, 10] x [0, 10] m.
class OccupancyGrid {
 public:
  /// @brief The default grid: [0, 10] x [0, 10] m at 0.1 m (100 x 100 cells), all free.
  OccupancyGrid() : OccupancyGrid(Eigen::Vector2d(0.0, 0.0), Eigen::Vector2d(10.0, 10.0), 0.1) {}

  /// @brief A grid over [min_corner, max_corner] with square cells of side `resolution`, all free.
  ///
  /// The number of cells per axis is ceil(extent / resolution) (an extent within 1e-9 cells of a whole
  /// number of cells is rounded to it), so the grid may reach slightly beyond `max_corner`; maxCorner()
  /// gives the exact upper bound.
  /// @param min_corner lower-left corner (m), finite.
  /// @param max_corner upper-right corner (m), finite and strictly greater than min_corner in x and y.
  /// @param resolution cell side (m), finite and > 0; at most 10^8 cells in total.
  /// @throws vkc::InvalidArgument on a non-finite or empty extent, a non-positive or NaN resolution, or too many cells.
  OccupancyGrid(const Eigen::Vector2d& min_corner, const Eigen::Vector2d& max_corner, double resolution)
      : min_corner_(min_corner), resolution_(resolution) {
    check(std::isfinite(resolution) && resolution > 0.0,
          "OccupancyGrid: resolution must be finite and > 0 (metres per cell), got ", resolution);
    check(min_corner.allFinite() && max_corner.allFinite(), "OccupancyGrid: bounds must be finite, got min (",
          min_corner.x(), ", ", min_corner.y(), ") max (", max_corner.x(), ", ", max_corner.y(), ")");
    check(max_corner.x() > min_corner.x() && max_corner.y() > min_corner.y(),
          "OccupancyGrid: max corner must exceed min corner in x and y, got min (", min_corner.x(), ", ",
          min_corner.y(), ") max (", max_corner.x(), ", ", max_corner.y(), ")");
    const double cx = std::ceil((max_corner.x() - min_corner.x()) / resolution - 1e-9);
    const double cy = std::ceil((max_corner.y() - min_corner.y()) / resolution - 1e-9);
    check(cx >= 1.0 && cy >= 1.0 && cx * cy <= 1e8, "OccupancyGrid: ", cx, " x ", cy,
          " cells requested (resolution ", resolution, "), expected between 1 and 1e8 cells");
    width_ = static_cast<int>(cx);
    height_ = static_cast<int>(cy);
    cells_.assign(static_cast<std::size_t>(width_) * static_cast<std::size_t>(height_), 0);
  }

  /// @brief Number of columns (cells along x).
  /// @return the width in cells.
  int width() const { return width_; }
  /// @brief Number of rows (cells along y).
  /// @return the height in cells.
  int height() const { return height_; }
  /// @brief Total number of cells, width() * height().
  /// @return the cell count.
  int numCells() const { return width_ * height_; }
  /// @brief Cell side length (m).
  /// @return the resolution.
  double resolution() const { return resolution_; }
  /// @brief Lower-left world corner of cell (0, 0).
  /// @return the minimum corner (m).
  const Eigen::Vector2d& minCorner() const { return min_corner_; }
  /// @brief Upper-right world corner of the last cell: minCorner() + (width, height) * resolution.
  /// @return the maximum corner (m).
  Eigen::Vector2d maxCorner() const {
    return min_corner_ + resolution_ * Eigen::Vector2d(static_cast<double>(width_), static_cast<double>(height_));
  }

  /// @brief True if the cell lies inside the grid.
  /// @param cell the cell.
  /// @return whether 0 <= x < width and 0 <= y < height.
  bool contains(const GridCell& cell) const {
    return cell.x >= 0 && cell.y >= 0 && cell.x < width_ && cell.y < height_;
  }

  /// @brief The cell containing a world point (it may lie outside the grid: check with contains()).
  ///
  /// Uses floor((p - min) / resolution) with points within 1e-9 cells below a cell boundary snapped up, so a
  /// point on a boundary belongs to the cell above/right of it (robust to rounding, e.g. 1.5 / 0.1).
  /// @param point world point (m), finite.
  /// @return its cell.
  /// @throws vkc::InvalidArgument if the point is not finite.
  GridCell worldToCell(const Eigen::Vector2d& point) const {
    check(point.allFinite(), "OccupancyGrid::worldToCell: point must be finite, got (", point.x(), ", ", point.y(),
          ")");
    const double fx = std::floor((point.x() - min_corner_.x()) / resolution_ + 1e-9);
    const double fy = std::floor((point.y() - min_corner_.y()) / resolution_ + 1e-9);
    const double lim = 4e9;  // keep far-away points representable as int (they are outside anyway)
    return GridCell{static_cast<int>(std::clamp(fx, -lim / 2, lim / 2)), static_cast<int>(std::clamp(fy, -lim / 2, lim / 2))};
  }

  /// @brief True if the world point lies in a cell of the grid.
  /// @param point world point (m), finite.
  /// @return contains(worldToCell(point)).
  /// @throws vkc::InvalidArgument if the point is not finite.
  bool containsPoint(const Eigen::Vector2d& point) const { return contains(worldToCell(point)); }

  /// @brief World centre of a cell (defined for any cell, inside the grid or not).
  /// @param cell the cell.
  /// @return the centre (m).
  Eigen::Vector2d cellCenter(const GridCell& cell) const {
    return min_corner_ + resolution_ * Eigen::Vector2d(cell.x + 0.5, cell.y + 0.5);
  }

  /// @brief Linear index `y * width() + x` of an in-grid cell.
  /// @param cell a cell with contains(cell).
  /// @return the index in [0, numCells()).
  /// @throws vkc::InvalidArgument if the cell is outside the grid.
  int index(const GridCell& cell) const {
    check(contains(cell), "OccupancyGrid::index: cell (", cell.x, ", ", cell.y, ") is outside the ", width_, " x ",
          height_, " grid");
    return cell.y * width_ + cell.x;
  }

  /// @brief The cell with a given linear index.
  /// @param index an index in [0, numCells()).
  /// @return the cell.
  /// @throws vkc::InvalidArgument if the index is out of range.
  GridCell cellAt(int index) const {
    check(index >= 0 && index < numCells(), "OccupancyGrid::cellAt: index ", index, " is outside [0, ", numCells(),
          ")");
    return GridCell{index % width_, index / width_};
  }

  /// @brief Occupancy of a cell; cells outside the grid are occupied.
  /// @param cell any cell.
  /// @return true if occupied or outside.
  bool isOccupied(const GridCell& cell) const {
    return !contains(cell) || cells_[static_cast<std::size_t>(cell.y * width_ + cell.x)] != 0;
  }

  /// @brief Occupancy of the cell holding a world point; points outside the grid are occupied.
  /// @param point world point (m), finite.
  /// @return true if occupied or outside.
  /// @throws vkc::InvalidArgument if the point is not finite.
  bool isOccupiedAt(const Eigen::Vector2d& point) const { return isOccupied(worldToCell(point)); }

  /// @brief Mark an in-grid cell occupied or free.
  /// @param cell a cell inside the grid.
  /// @param occupied the new state.
  /// @throws vkc::InvalidArgument if the cell is outside the grid.
  void setOccupied(const GridCell& cell, bool occupied = true) {
    cells_[static_cast<std::size_t>(index(cell))] = occupied ? 1 : 0;
  }

  /// @brief Number of occupied in-grid cells.
  /// @return the count.
  int countOccupied() const {
    return static_cast<int>(std::count_if(cells_.begin(), cells_.end(), [](std::uint8_t c) { return c != 0; }));
  }

  /// @brief Mark every cell free.
  void clear() { std::fill(cells_.begin(), cells_.end(), std::uint8_t{0}); }

  /// @brief Raw cell states in linear-index order (0 free, 1 occupied).
  /// @return the cell array, numCells() long.
  const std::vector<std::uint8_t>& data() const { return cells_; }

 private:
  Eigen::Vector2d min_corner_;
  double resolution_;
  int width_ = 0;
  int height_ = 0;
  std::vector<std::uint8_t> cells_;
};

/// @brief Mark every cell that overlaps `shape` with positive area as occupied (conservative rasterization).
///
/// A cell is marked when the shape and the cell's square share interior points, exactly (separating-axis test
/// for boxes and polygons, closest point for discs). Touching along an edge or a corner (within 1e-9 cells)
/// does not mark a cell, so a box whose sides lie on cell boundaries covers exactly the cells inside it.
/// Every point of the shape's interior is therefore inside an occupied cell. Parts outside the grid are ignored.
/// @param grid the grid to mark (cells are only ever set, never cleared).
/// @param shape the obstacle.
/// @throws vkc::InvalidArgument if the shape is malformed (see checkShape()).
inline void rasterize(OccupancyGrid& grid, const Shape2& shape) {
  checkShape(shape, "rasterize: shape");
  Eigen::Vector2d lo, hi;
  detail::shapeBounds(shape, lo, hi);
  const double r = grid.resolution();
  const double tol = 1e-9 * r;
  const Eigen::Vector2d o = grid.minCorner();
  const auto clampIndex = [](double v, int n) {
    return static_cast<int>(std::clamp(v, -1.0, static_cast<double>(n)));
  };
  const int x0 = std::max(0, clampIndex(std::floor((lo.x() - o.x()) / r), grid.width()));
  const int x1 = std::min(grid.width() - 1, clampIndex(std::floor((hi.x() - o.x()) / r), grid.width()));
  const int y0 = std::max(0, clampIndex(std::floor((lo.y() - o.y()) / r), grid.height()));
  const int y1 = std::min(grid.height() - 1, clampIndex(std::floor((hi.y() - o.y()) / r), grid.height()));
  std::vector<Eigen::Vector2d> poly;
  if (const auto* box = std::get_if<OrientedBox2>(&shape)) poly = boxCorners(*box);
  if (const auto* p = std::get_if<ConvexPolygon2>(&shape)) poly = p->vertices;
  const Disc2* disc = std::get_if<Disc2>(&shape);
  for (int y = y0; y <= y1; ++y) {
    for (int x = x0; x <= x1; ++x) {
      const Eigen::Vector2d clo = o + r * Eigen::Vector2d(x, y);
      const Eigen::Vector2d chi = clo + Eigen::Vector2d(r, r);
      const bool hit = disc ? detail::discOverlapsBox(*disc, clo, chi, tol) : detail::polygonOverlapsBox(poly, clo, chi, tol);
      if (hit) grid.setOccupied(GridCell{x, y});
    }
  }
}

/// @brief Rasterize several shapes (see rasterize(OccupancyGrid&, const Shape2&)).
/// @param grid the grid to mark.
/// @param shapes the obstacles.
/// @throws vkc::InvalidArgument naming the index of the first malformed shape.
inline void rasterize(OccupancyGrid& grid, const std::vector<Shape2>& shapes) {
  for (std::size_t i = 0; i < shapes.size(); ++i) checkShape(shapes[i], detail::cat("rasterize: obstacle ", i));
  for (const auto& s : shapes) rasterize(grid, s);
}

/// @brief How inflate() decides that a cell is blocked for a disc robot of radius R.
enum class InflationMode {
  /// Blocked if the distance between the cell's square and an occupied cell's square is < R. Then a disc
  /// of radius R centred at ANY point of a free cell's (closed) square misses every occupied square, so
  /// any path that stays in free cells (grid moves, off-centre start/goal, line-of-sight shortcuts) is
  /// collision-free with respect to the rasterized obstacles. Conservative by up to one cell. The default.
  CellConservative,
  /// Blocked if the distance from the cell's CENTRE to an occupied square is < R: exact for the robot at
  /// cell centres, and also along 4-/8-connected moves between centres when corner cutting is forbidden
  /// (the swept disc stays clear), but not for off-centre points or shortcuts.
  CellCentre
};

/// @brief Options of inflate().
struct InflationOptions {
  InflationMode mode = InflationMode::CellConservative;  ///< Distance rule, see InflationMode.
  bool outside_is_obstacle = true;  ///< Treat the region outside the grid as an obstacle that inflates inwards.
};

/// @brief Radius of the disc circumscribing a rectangular footprint (the conservative disc model of an
/// oriented rectangle, valid for every heading; exact per-heading footprints are not implemented).
/// @param length footprint length (m), finite and > 0.
/// @param width footprint width (m), finite and > 0.
/// @return \f$ \sqrt{l^2 + w^2} / 2 \f$.
/// @throws vkc::InvalidArgument on a non-positive or non-finite side.
inline double circumscribedRadius(double length, double width) {
  check(std::isfinite(length) && length > 0.0, "circumscribedRadius: length must be finite and > 0, got ", length);
  check(std::isfinite(width) && width > 0.0, "circumscribedRadius: width must be finite and > 0, got ", width);
  return 0.5 * std::hypot(length, width);
}

/// @brief The configuration-space grid of a disc robot: every cell where the robot (radius `radius`) could
/// touch an occupied cell is marked occupied (see InflationMode for the exact rule).
///
/// Implemented as a dilation with a precomputed disc-shaped offset mask, stamped only from occupied cells
/// that border a free cell (an exact shortcut because the mask is monotone in |dx| and |dy|).
/// With `radius == 0` the result equals the input.
/// @param grid the rasterized obstacles.
/// @param radius footprint disc radius (m), finite and >= 0 (use circumscribedRadius() for a rectangle).
/// @param options distance rule and border handling.
/// @return the inflated grid (same bounds and resolution).
/// @throws vkc::InvalidArgument on a negative or non-finite radius.
inline OccupancyGrid inflate(const OccupancyGrid& grid, double radius, const InflationOptions& options = {}) {
  check(std::isfinite(radius) && radius >= 0.0, "inflate: radius must be finite and >= 0 (metres), got ", radius);
  OccupancyGrid out = grid;
  const double rc = radius / grid.resolution();  // radius in cells
  const double rc2 = rc * rc;
  const double shift = options.mode == InflationMode::CellConservative ? 1.0 : 0.5;
  const auto blocked = [&](int dx, int dy) {
    const double a = std::max(std::abs(dx) - shift, 0.0), b = std::max(std::abs(dy) - shift, 0.0);
    return a * a + b * b < rc2;
  };
  std::vector<GridCell> mask;
  const int k = static_cast<int>(std::ceil(rc)) + 1;
  for (int dy = -k; dy <= k; ++dy)
    for (int dx = -k; dx <= k; ++dx)
      if (blocked(dx, dy)) mask.push_back(GridCell{dx, dy});

  const int w = grid.width(), h = grid.height();
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      if (!grid.isOccupied(GridCell{x, y})) continue;
      bool border = false;  // has a free in-grid 8-neighbour
      for (int dy = -1; dy <= 1 && !border; ++dy)
        for (int dx = -1; dx <= 1 && !border; ++dx) {
          const GridCell n{x + dx, y + dy};
          border = grid.contains(n) && !grid.isOccupied(n);
        }
      if (!border) continue;
      for (const auto& m : mask) {
        const GridCell c{x + m.x, y + m.y};
        if (out.contains(c)) out.setOccupied(c);
      }
    }
  }
  if (options.outside_is_obstacle) {
    for (int y = 0; y < h; ++y) {
      for (int x = 0; x < w; ++x) {
        const int d = std::min(std::min(x, w - 1 - x), std::min(y, h - 1 - y));  // whole cells to the edge
        const double dist = options.mode == InflationMode::CellConservative ? d : d + 0.5;
        if (dist < rc) out.setOccupied(GridCell{x, y});
      }
    }
  }
  return out;
}

/// @brief Grid neighbourhood used by planGridPath().
enum class Connectivity {
  Four = 4,  ///< Moves to the 4 edge neighbours, cost = resolution.
  Eight = 8  ///< Also the 4 diagonal neighbours, cost = sqrt(2) * resolution, only if both cells sharing the
             ///< diagonal's edges are free too (no corner cutting).
};

/// @brief Options of planGridPath().
struct GridPathOptions {
  Connectivity connectivity = Connectivity::Eight;  ///< Neighbourhood (8-connected as in the authors' later code).
  std::size_t max_expansions = 0;                   ///< Expansion limit (0 = none; the search always terminates).
  /// With 8-connectivity, search with jump point search (Harabor & Grastien 2011, in the variant without
  /// corner cutting): the same optimal cost, far fewer (but costlier) expansions on open maps. The cells of the
  /// path are the straight runs between jump points, so the path may differ from plain A*'s among equally
  /// short ones. Ignored with 4-connectivity.
  bool jump_point_search = true;
};

/// @brief Outcome of planGridPath().
enum class GridPathStatus {
  Found,             ///< An optimal grid path was found.
  NoPath,            ///< Start and goal cells are free but not connected.
  StartOutsideGrid,  ///< The start point is outside the grid.
  GoalOutsideGrid,   ///< The goal point is outside the grid.
  StartOccupied,     ///< The start point is in an occupied cell.
  GoalOccupied,      ///< The goal point is in an occupied cell.
  ExpansionLimit     ///< GridPathOptions::max_expansions reached first.
};

/// @brief Human-readable name of a GridPathStatus.
/// @param status the status to name.
/// @return a static string naming the enumerator.
inline const char* toString(GridPathStatus status) {
  switch (status) {
    case GridPathStatus::Found: return "Found";
    case GridPathStatus::NoPath: return "NoPath";
    case GridPathStatus::StartOutsideGrid: return "StartOutsideGrid";
    case GridPathStatus::GoalOutsideGrid: return "GoalOutsideGrid";
    case GridPathStatus::StartOccupied: return "StartOccupied";
    case GridPathStatus::GoalOccupied: return "GoalOccupied";
    case GridPathStatus::ExpansionLimit: return "ExpansionLimit";
  }
  return "Unknown";
}

/// @brief Result of planGridPath(). Paths are empty unless `status == GridPathStatus::Found`.
struct GridPathResult {
  GridPathStatus status = GridPathStatus::NoPath;  ///< What happened.
  std::string reason;                              ///< Explanation naming start or goal (empty when Found).
  /// World path: the exact start point, the centres of the intermediate cells, the exact goal point
  /// (a single point if start == goal, two if they share a cell).
  std::vector<Eigen::Vector2d> path;
  std::vector<GridCell> cells;  ///< Grid cells start..goal (one per cell, consecutive cells adjacent).
  double cost = std::numeric_limits<double>::infinity();  ///< Optimal grid cost (m, cell centre to cell centre).
  std::size_t expansions = 0;  ///< A* node expansions (jump points expanded, with jump point search).
};

namespace detail {

// The free cells of an occupancy grid as an A* graph over linear indices y * width + x: 4- or 8-connected moves
// without corner cutting, or jump point search (8-connected, no corner cutting), with the octile / Manhattan
// heuristic.
//
// Costs are exact integer units (held in doubles): an edge move costs 2^32, a diagonal round(sqrt(2) 2^32). Sums
// stay exact integers, so equal-cost paths tie exactly (the tie rule works and a consistent heuristic never reopens
// a node because of rounding); the rounding of sqrt(2) (relative 1e-10) can only matter between paths whose true
// costs differ by less than about 1e-10 of their length.
class GridSearchGraph {
 public:
  static constexpr double kOrth = 4294967296.0;

  GridSearchGraph(const OccupancyGrid& grid, const GridCell& goal, bool eight, const AStarWorkspace& workspace)
      : w_(grid.width()),
        h_(grid.height()),
        occ_(grid.data().data()),
        kDiag_(std::round(std::sqrt(2.0) * kOrth)),
        eight_(eight),
        goal_x_(goal.x),
        goal_y_(goal.y),
        goal_index_(goal.y * grid.width() + goal.x),
        inv_w_(1.0 / static_cast<double>(grid.width())),
        workspace_(workspace) {}

  int goalIndex() const { return goal_index_; }

  // Plain A* successors: the free 4-neighbours, then (8-connected) the diagonals whose two sides are free.
  template <typename Visit>
  void neighbours(int u, Visit&& visit) const {
    const int y = rowOf(u), x = u - y * w_;
    const bool e = freeCell(x + 1, y), n = freeCell(x, y + 1), wst = freeCell(x - 1, y), s = freeCell(x, y - 1);
    if (e) visit(u + 1, kOrth);
    if (n) visit(u + w_, kOrth);
    if (wst) visit(u - 1, kOrth);
    if (s) visit(u - w_, kOrth);
    if (!eight_) return;
    if (e && n && freeCell(x + 1, y + 1)) visit(u + w_ + 1, kDiag_);
    if (wst && n && freeCell(x - 1, y + 1)) visit(u + w_ - 1, kDiag_);
    if (wst && s && freeCell(x - 1, y - 1)) visit(u - w_ - 1, kDiag_);
    if (e && s && freeCell(x + 1, y - 1)) visit(u - w_ + 1, kDiag_);
  }

  // Jump point search successors: the jump points reached by straight or diagonal runs in the directions left
  // after pruning by the incoming direction (every direction from the start).
  template <typename Visit>
  void jumpPointNeighbours(int u, Visit&& visit) const {
    const int y = rowOf(u), x = u - y * w_;
    const auto emit = [&](int dx, int dy) {
      const int j = (dx != 0 && dy != 0) ? jumpDiagonal(x, y, dx, dy) : jumpStraight(x, y, dx, dy);
      if (j < 0) return;
      const int jy = rowOf(j);
      const int steps = std::max(std::abs(j - jy * w_ - x), std::abs(jy - y));
      visit(j, steps * ((dx != 0 && dy != 0) ? kDiag_ : kOrth));
    };
    const int p = workspace_.parentOf(u);
    if (p < 0) {  // the start: every direction
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx)
          if (dx != 0 || dy != 0) emit(dx, dy);
      return;
    }
    const int py = rowOf(p), px = p - py * w_;
    const int dx = (x > px) - (x < px), dy = (y > py) - (y < py);
    if (dx != 0 && dy != 0) {
      emit(0, dy);
      emit(dx, 0);
      emit(dx, dy);
    } else if (dx != 0) {
      const bool next = freeCell(x + dx, y), up = freeCell(x, y + 1), down = freeCell(x, y - 1);
      if (next) emit(dx, 0);
      if (next && up) emit(dx, 1);
      if (next && down) emit(dx, -1);
      if (up) emit(0, 1);
      if (down) emit(0, -1);
    } else {
      const bool next = freeCell(x, y + dy), right = freeCell(x + 1, y), left = freeCell(x - 1, y);
      if (next) emit(0, dy);
      if (next && right) emit(1, dy);
      if (next && left) emit(-1, dy);
      if (right) emit(1, 0);
      if (left) emit(-1, 0);
    }
  }

  // Octile (8-connected) or Manhattan (4-connected) distance to the goal in cost units: consistent.
  double heuristic(int v) const {
    const int vy = rowOf(v);
    const int dx = std::abs(v - vy * w_ - goal_x_), dy = std::abs(vy - goal_y_);
    if (!eight_) return kOrth * (dx + dy);
    return kOrth * std::max(dx, dy) + (kDiag_ - kOrth) * std::min(dx, dy);
  }

 private:
  bool freeCell(int x, int y) const { return x >= 0 && y >= 0 && x < w_ && y < h_ && occ_[y * w_ + x] == 0; }

  // Row of a linear index without an integer division (the hot loop does one per generated node):
  // (u + 0.5) / w is at least 0.5 / w away from an integer, far above the rounding of the product.
  int rowOf(int u) const { return static_cast<int>((static_cast<double>(u) + 0.5) * inv_w_); }

  // First jump point along a straight run (exactly one of dx, dy non-zero): the goal or a cell with a forced
  // neighbour; -1 when the run hits an occupied cell.
  int jumpStraight(int x, int y, int dx, int dy) const {
    for (;;) {
      x += dx;
      y += dy;
      if (!freeCell(x, y)) return -1;
      const int i = y * w_ + x;
      if (i == goal_index_) return i;
      if (dx != 0) {
        if ((freeCell(x, y - 1) && !freeCell(x - dx, y - 1)) || (freeCell(x, y + 1) && !freeCell(x - dx, y + 1))) return i;
      } else {
        if ((freeCell(x - 1, y) && !freeCell(x - 1, y - dy)) || (freeCell(x + 1, y) && !freeCell(x + 1, y - dy))) return i;
      }
    }
  }

  // First jump point along a diagonal run: the goal or a cell from which a straight run finds one; -1 when the run
  // is blocked (no corner cutting).
  int jumpDiagonal(int x, int y, int dx, int dy) const {
    for (;;) {
      if (!freeCell(x + dx, y) || !freeCell(x, y + dy)) return -1;  // no corner cutting
      x += dx;
      y += dy;
      if (!freeCell(x, y)) return -1;
      const int i = y * w_ + x;
      if (i == goal_index_) return i;
      if (jumpStraight(x, y, dx, 0) >= 0 || jumpStraight(x, y, 0, dy) >= 0) return i;
    }
  }

  int w_, h_;
  const std::uint8_t* occ_;
  double kDiag_;
  bool eight_;
  int goal_x_, goal_y_, goal_index_;
  double inv_w_;
  const AStarWorkspace& workspace_;
};

// planGridPath()'s end-point checks: fills result (status and reason) and returns false when the start or the goal
// is outside the grid or occupied.
inline bool gridPathEndpointsValid(const OccupancyGrid& grid, const Eigen::Vector2d& start, const Eigen::Vector2d& goal,
                                   GridPathResult& result) {
  const GridCell sc = grid.worldToCell(start), gc = grid.worldToCell(goal);
  const auto where = [](const Eigen::Vector2d& p, const GridCell& c) {
    return detail::cat("(", p.x(), ", ", p.y(), ") in cell (", c.x, ", ", c.y, ")");
  };
  if (!grid.contains(sc)) {
    result.status = GridPathStatus::StartOutsideGrid;
    result.reason = detail::cat("planGridPath: start ", where(start, sc), " is outside the ", grid.width(), " x ",
                                grid.height(), " grid");
    return false;
  }
  if (!grid.contains(gc)) {
    result.status = GridPathStatus::GoalOutsideGrid;
    result.reason = detail::cat("planGridPath: goal ", where(goal, gc), " is outside the ", grid.width(), " x ",
                                grid.height(), " grid");
    return false;
  }
  if (grid.isOccupied(sc)) {
    result.status = GridPathStatus::StartOccupied;
    result.reason = detail::cat("planGridPath: start ", where(start, sc), " is occupied");
    return false;
  }
  if (grid.isOccupied(gc)) {
    result.status = GridPathStatus::GoalOccupied;
    result.reason = detail::cat("planGridPath: goal ", where(goal, gc), " is occupied");
    return false;
  }
  return true;
}

// The A* node path as grid cells, filling in the straight runs between consecutive nodes (jump points); then its
// cost (m) and the world path: exact start, intermediate cell centres, exact goal.
inline void gridPathFromNodes(const OccupancyGrid& grid, const std::vector<int>& nodes, const Eigen::Vector2d& start,
                              const Eigen::Vector2d& goal, GridPathResult& result) {
  const int w = grid.width();
  result.cells.reserve(nodes.size());
  for (std::size_t k = 0; k < nodes.size(); ++k) {
    const GridCell c{nodes[k] % w, nodes[k] / w};
    if (k > 0) {  // fill in the straight run from the previous node (a single step without jump points)
      GridCell p = result.cells.back();
      const int dx = (c.x > p.x) - (c.x < p.x), dy = (c.y > p.y) - (c.y < p.y);
      while (p.x + dx != c.x || p.y + dy != c.y) {
        p = GridCell{p.x + dx, p.y + dy};
        result.cells.push_back(p);
      }
    }
    result.cells.push_back(c);
  }
  std::size_t n_orth = 0, n_diag = 0;
  for (std::size_t i = 1; i < result.cells.size(); ++i)
    ++((result.cells[i].x != result.cells[i - 1].x && result.cells[i].y != result.cells[i - 1].y) ? n_diag : n_orth);
  result.cost = grid.resolution() * (static_cast<double>(n_orth) + std::sqrt(2.0) * static_cast<double>(n_diag));
  result.path.reserve(nodes.size());
  result.path.push_back(start);
  for (std::size_t i = 1; i + 1 < result.cells.size(); ++i) result.path.push_back(grid.cellCenter(result.cells[i]));
  if (result.cells.size() > 1 || goal != start) result.path.push_back(goal);
}

}  // namespace detail

/// @brief Shortest grid path between two world points with A* (octile heuristic for 8-, Manhattan for
/// 4-connectivity, both consistent), reusing `workspace`.
///
/// Search the grid as given: pass the INFLATED grid (inflate()) to plan for a robot of non-zero size.
/// A path never leaves the grid (outside cells are occupied) and never cuts a corner.
/// @note Provides the A*-based base-path initialization of Sec. IV-B (the authors' A* returned a partial path
/// when no path existed; this one reports NoPath and an empty path).
/// @param grid the (inflated) occupancy grid.
/// @param start start point (m), finite.
/// @param goal goal point (m), finite.
/// @param options connectivity and expansion limit.
/// @param workspace A* memory reused between calls.
/// @return status with reason, world path, cells, cost (m) and expansions.
/// @throws vkc::InvalidArgument if start or goal is not finite.
inline GridPathResult planGridPath(const OccupancyGrid& grid, const Eigen::Vector2d& start, const Eigen::Vector2d& goal,
                                   const GridPathOptions& options, AStarWorkspace& workspace) {
  check(start.allFinite(), "planGridPath: start must be finite, got (", start.x(), ", ", start.y(), ")");
  check(goal.allFinite(), "planGridPath: goal must be finite, got (", goal.x(), ", ", goal.y(), ")");
  GridPathResult result;
  if (!detail::gridPathEndpointsValid(grid, start, goal, result)) return result;
  const GridCell sc = grid.worldToCell(start), gc = grid.worldToCell(goal);
  const bool eight = options.connectivity == Connectivity::Eight;
  const detail::GridSearchGraph graph(grid, gc, eight, workspace);
  auto neighbours = [&graph](int u, auto&& visit) { graph.neighbours(u, visit); };
  auto jpsNeighbours = [&graph](int u, auto&& visit) { graph.jumpPointNeighbours(u, visit); };
  auto heuristic = [&graph](int v) { return graph.heuristic(v); };
  SearchOptions so;
  so.max_expansions = options.max_expansions;
  const int s = sc.y * grid.width() + sc.x;
  const SearchResult sr = eight && options.jump_point_search
                              ? astar(grid.numCells(), s, graph.goalIndex(), jpsNeighbours, heuristic, workspace, so)
                              : astar(grid.numCells(), s, graph.goalIndex(), neighbours, heuristic, workspace, so);
  result.expansions = sr.expanded;
  if (sr.status == SearchStatus::NoPath) {
    const auto where = [](const Eigen::Vector2d& p, const GridCell& c) {
      return detail::cat("(", p.x(), ", ", p.y(), ") in cell (", c.x, ", ", c.y, ")");
    };
    result.status = GridPathStatus::NoPath;
    result.reason = detail::cat("planGridPath: no path from start ", where(start, sc), " to goal ", where(goal, gc),
                                " (", sr.expanded, " cells expanded)");
    return result;
  }
  if (sr.status != SearchStatus::Found) {  // ExpansionLimit (InvalidInput cannot happen on a well-formed grid)
    result.status = GridPathStatus::ExpansionLimit;
    result.reason = detail::cat("planGridPath: ", sr.reason);
    return result;
  }
  result.status = GridPathStatus::Found;
  detail::gridPathFromNodes(grid, sr.path, start, goal, result);
  return result;
}

/// @brief planGridPath() with a fresh A* workspace.
/// @param grid the (inflated) occupancy grid.
/// @param start start point (m), finite.
/// @param goal goal point (m), finite.
/// @param options connectivity and expansion limit.
/// @return status with reason, world path, cells, cost (m) and expansions.
/// @throws vkc::InvalidArgument if start or goal is not finite.
inline GridPathResult planGridPath(const OccupancyGrid& grid, const Eigen::Vector2d& start, const Eigen::Vector2d& goal,
                                   const GridPathOptions& options = {}) {
  AStarWorkspace workspace;
  return planGridPath(grid, start, goal, options, workspace);
}

}  // namespace vkc
