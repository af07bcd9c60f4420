// OccupancyGrid, rasterization, inflation and planGridPath (include/vkc/search/occupancy_grid.hpp).
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "search_test_oracles.hpp"
#include "vkc/search/occupancy_grid.hpp"

using vkc::GridCell;
using vkc::OccupancyGrid;
using vkc_test::kInf;

namespace {

const double kNaN = std::numeric_limits<double>::quiet_NaN();

std::vector<int> toInts(const OccupancyGrid& g) { return std::vector<int>(g.data().begin(), g.data().end()); }

// A random world point strictly inside a cell (not on its boundary).
Eigen::Vector2d pointInCell(const OccupancyGrid& g, const GridCell& c, std::mt19937& rng) {
  std::uniform_real_distribution<double> u(0.05, 0.95);
  return g.minCorner() + g.resolution() * Eigen::Vector2d(c.x + u(rng), c.y + u(rng));
}

}  // namespace

TEST_CASE("grid: default grid is the 100 x 100 arena at 0.1 m; world <-> cell conversions", "[search][grid]") {
  const OccupancyGrid g;
  REQUIRE(g.width() == 100);
  REQUIRE(g.height() == 100);
  REQUIRE(g.numCells() == 10000);
  REQUIRE(g.resolution() == 0.1);
  REQUIRE(g.minCorner() == Eigen::Vector2d(0, 0));
  REQUIRE(g.maxCorner().isApprox(Eigen::Vector2d(10, 10)));
  REQUIRE(g.countOccupied() == 0);
  // boundaries belong to the upper cell, robustly (1.5 / 0.1 is not exactly 15 in floating point)
  REQUIRE(g.worldToCell({1.5, 5.0}) == GridCell{15, 50});
  REQUIRE(g.worldToCell({8.3, 5.0}) == GridCell{83, 50});
  REQUIRE(g.worldToCell({0.0, 0.0}) == GridCell{0, 0});
  REQUIRE(g.worldToCell({9.999, 9.999}) == GridCell{99, 99});
  REQUIRE(g.worldToCell({10.0, 5.0}) == GridCell{100, 50});  // outside
  REQUIRE(g.worldToCell({-0.01, 5.0}) == GridCell{-1, 50});
  REQUIRE(!g.containsPoint({10.0, 5.0}));
  REQUIRE(g.containsPoint({0.0, 0.0}));
  REQUIRE(g.cellCenter({15, 50}).isApprox(Eigen::Vector2d(1.55, 5.05)));
  REQUIRE(g.index({3, 2}) == 203);
  REQUIRE(g.cellAt(203) == GridCell{3, 2});
  // round trip for every cell
  for (int i = 0; i < g.numCells(); i += 37) REQUIRE(g.index(g.worldToCell(g.cellCenter(g.cellAt(i)))) == i);
  // out-of-grid cells are occupied
  REQUIRE(g.isOccupied({-1, 0}));
  REQUIRE(g.isOccupied({0, 100}));
  REQUIRE(g.isOccupiedAt({11.0, 3.0}));
  REQUIRE(!g.isOccupied({0, 0}));

  const OccupancyGrid h({-2.0, 1.0}, {3.05, 2.0}, 0.5);  // 5.05 / 0.5 = 10.1 -> 11 columns
  REQUIRE(h.width() == 11);
  REQUIRE(h.height() == 2);
  REQUIRE(h.maxCorner().isApprox(Eigen::Vector2d(3.5, 2.0)));
  REQUIRE(h.worldToCell({-2.0, 1.0}) == GridCell{0, 0});
  REQUIRE(h.worldToCell({-1.4, 1.6}) == GridCell{1, 1});
}

TEST_CASE("grid: bad construction and conversion input throws vkc::InvalidArgument", "[search][grid]") {
  using Catch::Contains;
  REQUIRE_THROWS_AS(OccupancyGrid({0, 0}, {1, 1}, 0.0), vkc::InvalidArgument);
  REQUIRE_THROWS_WITH(OccupancyGrid({0, 0}, {1, 1}, 0.0), Contains("resolution must be finite and > 0") && Contains("got 0"));
  REQUIRE_THROWS_WITH(OccupancyGrid({0, 0}, {1, 1}, -0.1), Contains("resolution") && Contains("-0.1"));
  REQUIRE_THROWS_WITH(OccupancyGrid({0, 0}, {1, 1}, kNaN), Contains("resolution") && Contains("nan"));
  REQUIRE_THROWS_WITH(OccupancyGrid({0, kNaN}, {1, 1}, 0.1), Contains("bounds must be finite"));
  REQUIRE_THROWS_WITH(OccupancyGrid({1, 0}, {1, 1}, 0.1), Contains("max corner must exceed min corner"));
  REQUIRE_THROWS_WITH(OccupancyGrid({0, 0}, {1e6, 1e6}, 0.01), Contains("cells requested"));
  const OccupancyGrid g;
  REQUIRE_THROWS_WITH(g.worldToCell({kNaN, 1.0}), Contains("worldToCell: point must be finite"));
  REQUIRE_THROWS_WITH(g.isOccupiedAt({1.0, kNaN}), Contains("finite"));
  REQUIRE_THROWS_WITH(g.index({100, 0}), Contains("cell (100, 0) is outside"));
  REQUIRE_THROWS_WITH(g.cellAt(10000), Contains("index 10000"));
  OccupancyGrid m;
  REQUIRE_THROWS_AS(m.setOccupied({-1, 3}), vkc::InvalidArgument);
  REQUIRE_THROWS_WITH(vkc::inflate(g, -0.1), Contains("radius must be finite and >= 0") && Contains("-0.1"));
  REQUIRE_THROWS_WITH(vkc::inflate(g, kNaN), Contains("radius"));
  REQUIRE_THROWS_WITH(vkc::circumscribedRadius(0.0, 1.0), Contains("length"));
  REQUIRE(vkc::circumscribedRadius(0.99, 0.67) == Approx(0.5 * std::sqrt(0.99 * 0.99 + 0.67 * 0.67)));
}

TEST_CASE("grid: rasterization of boxes, discs and polygons", "[search][grid]") {
  SECTION("an axis-aligned box on cell boundaries covers exactly the cells inside it") {
    OccupancyGrid g;
    vkc::rasterize(g, vkc::makeBox2(5.0, 4.0, 1.0, 1.0));
    REQUIRE(g.countOccupied() == 100);
    for (int y = 0; y < 100; ++y)
      for (int x = 0; x < 100; ++x) REQUIRE(g.isOccupied({x, y}) == (x >= 45 && x <= 54 && y >= 35 && y <= 44));
  }
  SECTION("a disc of radius 0.3 centred in a cell: 7 x 7 cells minus the 4 corners") {
    OccupancyGrid g;
    vkc::Disc2 d;
    d.center = {5.05, 5.05};
    d.radius = 0.3;
    vkc::rasterize(g, d);
    REQUIRE(g.countOccupied() == 45);
    REQUIRE(g.isOccupied({53, 52}));
    REQUIRE(!g.isOccupied({53, 53}));
  }
  SECTION("a wall crossing the border is clipped to the grid") {
    OccupancyGrid g;
    vkc::rasterize(g, vkc::makeBox2(0.0, 5.0, 1.0, 20.0));  // x in [-0.5, 0.5]
    REQUIRE(g.countOccupied() == 500);
  }
  SECTION("rotated boxes and polygons agree with a point-sampling oracle") {
    std::mt19937 rng(42u);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    for (int trial = 0; trial < 30; ++trial) {
      OccupancyGrid g({0, 0}, {4, 4}, 0.2);
      std::vector<Eigen::Vector2d> poly;
      if (trial % 2 == 0) {
        poly = vkc::boxCorners(vkc::makeBox2(0.5 + 3 * u(rng), 0.5 + 3 * u(rng), 0.1 + 2 * u(rng), 0.1 + 2 * u(rng),
                                             6.3 * u(rng)));
        vkc::rasterize(g, vkc::makeBox2(0.5 + 3 * u(rng), 0.5 + 3 * u(rng), 0.3, 0.3));
        REQUIRE(g.countOccupied() > 0);
        g.clear();
        REQUIRE(g.countOccupied() == 0);
        vkc::ConvexPolygon2 p;  // the box as a polygon of its corners
        p.vertices = poly;
        vkc::rasterize(g, p);
      } else {
        // a random triangle, clockwise or counter-clockwise
        for (int i = 0; i < 3; ++i) poly.emplace_back(4 * u(rng), 4 * u(rng));
        vkc::ConvexPolygon2 p;
        p.vertices = poly;
        vkc::rasterize(g, p);
      }
      CAPTURE(trial);
      const double res = g.resolution();
      for (int y = 0; y < g.height(); ++y) {
        for (int x = 0; x < g.width(); ++x) {
          bool any_inside = false;
          for (int sy = 0; sy < 10 && !any_inside; ++sy)
            for (int sx = 0; sx < 10 && !any_inside; ++sx) {
              const Eigen::Vector2d q = g.minCorner() + res * Eigen::Vector2d(x + (sx + 0.5) / 10, y + (sy + 0.5) / 10);
              any_inside = vkc_test::pointPolygonSignedDistance(q, poly) < 0.0;
            }
          if (any_inside) REQUIRE(g.isOccupied({x, y}));  // no shape point is missed
          if (g.isOccupied({x, y})) {                      // and no cell is marked that the shape misses
            const Eigen::Vector2d c = g.cellCenter({x, y});
            REQUIRE(vkc_test::pointPolygonSignedDistance(c, poly) <= res * std::sqrt(0.5) + 1e-12);
          }
        }
      }
    }
  }
  SECTION("a box shape and the polygon of its corners rasterize identically") {
    OccupancyGrid a, b;
    const auto box = vkc::makeBox2(3.3, 6.1, 2.2, 0.7, 0.6);
    vkc::rasterize(a, box);
    vkc::ConvexPolygon2 p;
    p.vertices = vkc::boxCorners(box);
    std::reverse(p.vertices.begin(), p.vertices.end());  // clockwise
    vkc::rasterize(b, p);
    REQUIRE(a.countOccupied() > 100);
    REQUIRE(a.data() == b.data());
  }
  SECTION("malformed shapes throw, naming the shape") {
    using Catch::Contains;
    OccupancyGrid g;
    REQUIRE_THROWS_WITH(vkc::rasterize(g, vkc::makeBox2(1, 1, 0.0, 1)), Contains("half extents"));
    vkc::Disc2 d;
    d.radius = -1;
    REQUIRE_THROWS_WITH(vkc::rasterize(g, d), Contains("disc radius must be finite and > 0") && Contains("-1"));
    vkc::ConvexPolygon2 p;
    p.vertices = {{0, 0}, {1, 0}};
    REQUIRE_THROWS_WITH(vkc::rasterize(g, p), Contains("at least 3 vertices"));
    p.vertices = {{0, 0}, {2, 0}, {1, 0.2}, {2, 2}, {0, 2}};  // dent
    REQUIRE_THROWS_WITH(vkc::rasterize(g, p), Contains("not convex"));
    p.vertices = {{0, 0}, {1, 1}, {2, 2}};
    REQUIRE_THROWS_WITH(vkc::rasterize(g, p), Contains("zero area"));
    std::vector<vkc::Shape2> shapes = {vkc::makeBox2(1, 1, 1, 1), vkc::makeBox2(1, kNaN, 1, 1)};
    REQUIRE_THROWS_WITH(vkc::rasterize(g, shapes), Contains("obstacle 1"));
    REQUIRE(g.countOccupied() == 0);  // all shapes are checked before any is drawn
  }
}

TEST_CASE("grid: inflation counts on known layouts", "[search][grid][inflate]") {
  vkc::InflationOptions conservative, centre;
  conservative.outside_is_obstacle = false;
  centre.outside_is_obstacle = false;
  centre.mode = vkc::InflationMode::CellCentre;
  SECTION("one occupied cell, radius 0.25 m = 2.5 cells") {
    OccupancyGrid g({0, 0}, {2.1, 2.1}, 0.1);
    g.setOccupied({10, 10});
    // square-to-square distance < 2.5 cells: |dx|,|dy| <= 3 except where both gaps are 2 (hand count 45)
    REQUIRE(vkc::inflate(g, 0.25, conservative).countOccupied() == 45);
    // centre-to-square distance < 2.5 cells: the 5 x 5 block (hand count 25)
    REQUIRE(vkc::inflate(g, 0.25, centre).countOccupied() == 25);
    REQUIRE(vkc::inflate(g, 0.0, conservative).countOccupied() == 1);
    REQUIRE(vkc::inflate(g, 0.05, conservative).countOccupied() == 9);  // touching squares are blocked
    REQUIRE(vkc::inflate(g, 0.05, centre).countOccupied() == 1);  // neighbour centres at exactly 0.05: not < R
    REQUIRE(vkc::inflate(g, 0.06, centre).countOccupied() == 5);
  }
  SECTION("a 1 x 1 m box, radius 0.25 m (hand count 252)") {
    OccupancyGrid g;
    vkc::rasterize(g, vkc::makeBox2(5.0, 4.0, 1.0, 1.0));
    REQUIRE(vkc::inflate(g, 0.25, conservative).countOccupied() == 252);
  }
  SECTION("the outside of the grid inflates inwards when asked") {
    OccupancyGrid g({0, 0}, {1, 1}, 0.1);
    vkc::InflationOptions o;  // defaults: conservative, outside is an obstacle
    REQUIRE(vkc::inflate(g, 0.25, o).countOccupied() == 100 - 16);  // 3 border columns/rows blocked
    o.mode = vkc::InflationMode::CellCentre;
    REQUIRE(vkc::inflate(g, 0.25, o).countOccupied() == 100 - 36);  // 2 border columns/rows blocked
    REQUIRE(vkc::inflate(g, 0.25, conservative).countOccupied() == 0);
  }
  SECTION("random layouts agree with a brute-force geometric oracle") {
    std::mt19937 rng(5u);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    for (int trial = 0; trial < 40; ++trial) {
      const double res = trial % 2 ? 0.1 : 0.25;
      OccupancyGrid g({-1.0, 0.5}, {-1.0 + 18 * res, 0.5 + 15 * res}, res);
      for (int i = 0; i < g.numCells(); ++i)
        if (u(rng) < 0.08) g.setOccupied(g.cellAt(i));
      const double radius = 4.0 * res * u(rng);
      for (const bool outside : {false, true}) {
        for (const auto mode : {vkc::InflationMode::CellConservative, vkc::InflationMode::CellCentre}) {
          vkc::InflationOptions o;
          o.mode = mode;
          o.outside_is_obstacle = outside;
          const OccupancyGrid inf = vkc::inflate(g, radius, o);
          CAPTURE(trial, radius, outside, static_cast<int>(mode));
          for (int i = 0; i < g.numCells(); ++i) {
            const GridCell c = g.cellAt(i);
            Eigen::Vector2d clo, chi;
            vkc_test::cellSquare(g, c, clo, chi);
            if (mode == vkc::InflationMode::CellCentre) clo = chi = g.cellCenter(c);
            bool expect = g.isOccupied(c);
            for (int j = 0; j < g.numCells() && !expect; ++j) {
              if (!g.isOccupied(g.cellAt(j))) continue;
              Eigen::Vector2d olo, ohi;
              vkc_test::cellSquare(g, g.cellAt(j), olo, ohi);
              expect = vkc_test::boxBoxDistance2(clo, chi, olo, ohi) < radius * radius;
            }
            if (outside && !expect) {
              const Eigen::Vector2d lo = g.minCorner(), hi = g.maxCorner();
              const double d = std::min({clo.x() - lo.x(), clo.y() - lo.y(), hi.x() - chi.x(), hi.y() - chi.y()});
              expect = d < radius;
            }
            REQUIRE(inf.isOccupied(c) == expect);
          }
        }
      }
    }
  }
}

TEST_CASE("grid: planGridPath cost equals an O(N^2) Dijkstra oracle on hundreds of random grids",
          "[search][grid][plan]") {
  std::mt19937 rng(1234567u);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const double densities[] = {0.0, 0.1, 0.2, 0.3, 0.4, 0.5};
  const double resolutions[] = {0.1, 0.25, 1.0};
  int found = 0, no_path = 0, queries = 0;
  vkc::AStarWorkspace ws;
  for (int trial = 0; trial < 240; ++trial) {
    const int w = 3 + static_cast<int>(rng() % 23), h = 3 + static_cast<int>(rng() % 23);
    const double res = resolutions[trial % 3];
    const double density = densities[(trial / 3) % 6];
    const Eigen::Vector2d origin(-5.0 * u(rng), 3.0 * u(rng));
    OccupancyGrid g(origin, origin + res * Eigen::Vector2d(w, h), res);
    REQUIRE(g.width() == w);
    REQUIRE(g.height() == h);
    for (int i = 0; i < g.numCells(); ++i)
      if (u(rng) < density) g.setOccupied(g.cellAt(i));
    std::vector<int> free_cells;
    for (int i = 0; i < g.numCells(); ++i)
      if (!g.isOccupied(g.cellAt(i))) free_cells.push_back(i);
    if (free_cells.empty()) continue;
    const std::vector<int> occ = toInts(g);
    for (const bool eight : {false, true}) {
      const GridCell sc = g.cellAt(free_cells[rng() % free_cells.size()]);
      const std::vector<double> dist = vkc_test::oracleGridDistances(occ, w, h, sc.x, sc.y, eight, res);
      for (int q = 0; q < 3; ++q) {
        const GridCell gc = g.cellAt(free_cells[rng() % free_cells.size()]);
        const Eigen::Vector2d start = pointInCell(g, sc, rng), goal = pointInCell(g, gc, rng);
        for (const bool jps : {false, true}) {
        if (jps && !eight) continue;
        vkc::GridPathOptions opt;
        opt.connectivity = eight ? vkc::Connectivity::Eight : vkc::Connectivity::Four;
        opt.jump_point_search = jps;
        const vkc::GridPathResult r = (q % 2) ? vkc::planGridPath(g, start, goal, opt, ws) : vkc::planGridPath(g, start, goal, opt);
        const double expected = dist[g.index(gc)];
        CAPTURE(trial, w, h, res, density, eight, jps, sc.x, sc.y, gc.x, gc.y);
        ++queries;
        if (expected == kInf) {
          REQUIRE(r.status == vkc::GridPathStatus::NoPath);
          REQUIRE(r.path.empty());
          REQUIRE(r.cells.empty());
          REQUIRE_THAT(r.reason, Catch::Contains("no path"));
          ++no_path;
          continue;
        }
        REQUIRE(r.status == vkc::GridPathStatus::Found);
        REQUIRE(r.cost == Approx(expected).margin(1e-9));
        // the cells form a legal walk of exactly that cost
        REQUIRE(r.cells.front() == sc);
        REQUIRE(r.cells.back() == gc);
        double sum = 0.0;
        for (std::size_t i = 1; i < r.cells.size(); ++i) {
          const int dx = r.cells[i].x - r.cells[i - 1].x, dy = r.cells[i].y - r.cells[i - 1].y;
          REQUIRE(std::max(std::abs(dx), std::abs(dy)) == 1);
          REQUIRE(!g.isOccupied(r.cells[i]));
          if (dx != 0 && dy != 0) {
            REQUIRE(eight);
            REQUIRE(!g.isOccupied({r.cells[i - 1].x + dx, r.cells[i - 1].y}));  // no corner cutting
            REQUIRE(!g.isOccupied({r.cells[i - 1].x, r.cells[i - 1].y + dy}));
            sum += std::sqrt(2.0) * res;
          } else {
            sum += res;
          }
        }
        REQUIRE(sum == Approx(r.cost).margin(1e-9));
        // world path: exact start and goal, centres in between
        REQUIRE(r.path.front() == start);
        REQUIRE(r.path.back() == goal);
        if (sc == gc) {
          REQUIRE(r.path.size() == 2);
          REQUIRE(r.cost == 0.0);
        } else {
          REQUIRE(r.path.size() == r.cells.size());
          for (std::size_t i = 1; i + 1 < r.cells.size(); ++i) REQUIRE(r.path[i] == g.cellCenter(r.cells[i]));
        }
        ++found;
        }
      }
    }
  }
  REQUIRE(queries > 1500);
  REQUIRE(found > 1000);
  REQUIRE(no_path > 80);
}

TEST_CASE("grid: start == goal, statuses for occupied / outside end points, NaN end points throw",
          "[search][grid][plan]") {
  OccupancyGrid g({0, 0}, {1, 1}, 0.1);
  g.setOccupied({5, 5});
  const auto same = vkc::planGridPath(g, {0.22, 0.33}, {0.22, 0.33});
  REQUIRE(same.status == vkc::GridPathStatus::Found);
  REQUIRE(same.path.size() == 1);
  REQUIRE(same.cells.size() == 1);
  REQUIRE(same.cost == 0.0);

  const auto s_occ = vkc::planGridPath(g, {0.55, 0.55}, {0.1, 0.1});
  REQUIRE(s_occ.status == vkc::GridPathStatus::StartOccupied);
  REQUIRE_THAT(s_occ.reason, Catch::Contains("start") && Catch::Contains("occupied"));
  REQUIRE(s_occ.path.empty());
  const auto g_occ = vkc::planGridPath(g, {0.1, 0.1}, {0.55, 0.55});
  REQUIRE(g_occ.status == vkc::GridPathStatus::GoalOccupied);
  REQUIRE_THAT(g_occ.reason, Catch::Contains("goal"));
  const auto s_out = vkc::planGridPath(g, {-0.1, 0.5}, {0.1, 0.1});
  REQUIRE(s_out.status == vkc::GridPathStatus::StartOutsideGrid);
  REQUIRE_THAT(s_out.reason, Catch::Contains("start") && Catch::Contains("outside"));
  const auto g_out = vkc::planGridPath(g, {0.1, 0.1}, {0.5, 1.0});  // y = 1.0 is the first row outside
  REQUIRE(g_out.status == vkc::GridPathStatus::GoalOutsideGrid);
  REQUIRE(std::string(vkc::toString(g_out.status)) == "GoalOutsideGrid");

  REQUIRE_THROWS_WITH(vkc::planGridPath(g, {kNaN, 0.1}, {0.5, 0.5}), Catch::Contains("start must be finite"));
  REQUIRE_THROWS_WITH(vkc::planGridPath(g, {0.1, 0.1}, {0.5, kNaN}), Catch::Contains("goal must be finite"));
  REQUIRE_THROWS_AS(vkc::planGridPath(g, {0.1, 0.1}, {std::numeric_limits<double>::infinity(), 0.5}),
                    vkc::InvalidArgument);

  vkc::GridPathOptions limited;
  limited.max_expansions = 3;
  const auto lim = vkc::planGridPath(g, {0.05, 0.05}, {0.95, 0.95}, limited);
  REQUIRE(lim.status == vkc::GridPathStatus::ExpansionLimit);
  REQUIRE(lim.path.empty());
}

TEST_CASE("grid: no path when a wall separates start and goal", "[search][grid][plan]") {
  OccupancyGrid g;
  vkc::rasterize(g, vkc::makeBox2(5.0, 5.0, 0.2, 10.0));
  for (const auto c : {vkc::Connectivity::Four, vkc::Connectivity::Eight}) {
    for (const bool jps : {false, true}) {
      vkc::GridPathOptions o;
      o.connectivity = c;
      o.jump_point_search = jps;
      const auto r = vkc::planGridPath(g, {1.0, 1.0}, {9.0, 9.0}, o);
      REQUIRE(r.status == vkc::GridPathStatus::NoPath);
      REQUIRE(r.path.empty());
      REQUIRE(r.cells.empty());
      REQUIRE(std::isinf(r.cost));
      // plain A*: everything left of the wall (49 columns x 100 rows) was expanded
      if (!jps || c == vkc::Connectivity::Four) REQUIRE(r.expansions == 4900);
      if (jps && c == vkc::Connectivity::Eight) REQUIRE(r.expansions < 100);
    }
  }
}

TEST_CASE("grid: diagonal moves never cut a corner", "[search][grid][plan]") {
  OccupancyGrid g({0, 0}, {3, 3}, 1.0);
  vkc::GridPathOptions eight;
  // free diagonal
  auto r = vkc::planGridPath(g, {0.5, 0.5}, {1.5, 1.5}, eight);
  REQUIRE(r.status == vkc::GridPathStatus::Found);
  REQUIRE(r.cost == Approx(std::sqrt(2.0)));
  // one corner cell blocked: the diagonal is forbidden, two edge moves instead
  g.setOccupied({1, 0});
  r = vkc::planGridPath(g, {0.5, 0.5}, {1.5, 1.5}, eight);
  REQUIRE(r.status == vkc::GridPathStatus::Found);
  REQUIRE(r.cost == Approx(2.0));
  REQUIRE(r.cells == std::vector<GridCell>{{0, 0}, {0, 1}, {1, 1}});
  // both corner cells blocked: (0,0) is sealed off
  g.setOccupied({0, 1});
  r = vkc::planGridPath(g, {0.5, 0.5}, {1.5, 1.5}, eight);
  REQUIRE(r.status == vkc::GridPathStatus::NoPath);
}

TEST_CASE("grid: paths along the borders (outside counts as occupied)", "[search][grid][plan]") {
  // only the border ring of a 12 x 9 grid is free
  OccupancyGrid g({0, 0}, {12, 9}, 1.0);
  for (int y = 1; y < 8; ++y)
    for (int x = 1; x < 11; ++x) g.setOccupied({x, y});
  for (const auto c : {vkc::Connectivity::Four, vkc::Connectivity::Eight}) {
    vkc::GridPathOptions o;
    o.connectivity = c;
    const auto r = vkc::planGridPath(g, {0.5, 0.5}, {11.5, 8.5}, o);
    REQUIRE(r.status == vkc::GridPathStatus::Found);
    REQUIRE(r.cost == Approx(11.0 + 8.0));  // no diagonal is possible along the ring
    for (const auto& cell : r.cells) REQUIRE((cell.x == 0 || cell.y == 0 || cell.x == 11 || cell.y == 8));
    const auto rr = vkc::planGridPath(g, {11.5, 0.5}, {0.5, 8.5}, o);
    REQUIRE(rr.cost == Approx(19.0));
  }
}

TEST_CASE("grid: on an empty grid the cost is the octile / Manhattan distance and A* expands few cells",
          "[search][grid][plan]") {
  OccupancyGrid g;
  vkc::GridPathOptions four, eight, jps;
  four.connectivity = vkc::Connectivity::Four;
  eight.jump_point_search = false;
  const auto r8 = vkc::planGridPath(g, {0.55, 0.55}, {7.05, 3.05}, eight);  // 65 x 25 cells apart
  REQUIRE(r8.cost == Approx(0.1 * (40 + 25 * std::sqrt(2.0))));
  REQUIRE(r8.expansions == 65);  // exactly the cells of the path except the goal (tie breaking on higher g)
  const auto r4 = vkc::planGridPath(g, {0.55, 0.55}, {7.05, 3.05}, four);
  REQUIRE(r4.cost == Approx(0.1 * 90));
  REQUIRE(r4.expansions == 90);
  const auto rj = vkc::planGridPath(g, {0.55, 0.55}, {7.05, 3.05}, jps);
  REQUIRE(rj.cost == Approx(r8.cost));
  REQUIRE(rj.cells.size() == 66);  // jump points filled in: one cell per move
  REQUIRE(rj.expansions <= 3);
}
