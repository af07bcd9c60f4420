// Generic A* (include/vkc/search/astar.hpp) against a Bellman-Ford oracle on random weighted digraphs.
#include <catch2/catch.hpp>

#include <cmath>
#include <functional>
#include <limits>
#include <random>
#include <vector>

#include "search_test_oracles.hpp"
#include "vkc/search/astar.hpp"

namespace {

using vkc_test::kInf;

struct Edge {
  int to;
  double cost;
};
using Graph = std::vector<std::vector<Edge>>;

// Bellman-Ford single-source distances (the oracle: no heap, no priority order, just N-1 relaxation rounds).
std::vector<double> bellmanFord(const Graph& g, int source) {
  std::vector<double> d(g.size(), kInf);
  d[source] = 0.0;
  for (std::size_t round = 0; round + 1 < g.size(); ++round)
    for (std::size_t u = 0; u < g.size(); ++u)
      if (d[u] < kInf)
        for (const auto& e : g[u]) d[e.to] = std::min(d[e.to], d[u] + e.cost);
  return d;
}

Graph reversed(const Graph& g) {
  Graph r(g.size());
  for (std::size_t u = 0; u < g.size(); ++u)
    for (const auto& e : g[u]) r[e.to].push_back(Edge{static_cast<int>(u), e.cost});
  return r;
}

Graph randomGraph(std::mt19937& rng, int n, double edge_probability) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  Graph g(n);
  for (int u = 0; u < n; ++u)
    for (int v = 0; v < n; ++v)
      if (u != v && unit(rng) < edge_probability) {
        // a few zero-cost edges, otherwise costs in [0, 10)
        const double c = unit(rng) < 0.1 ? 0.0 : 10.0 * unit(rng);
        g[u].push_back(Edge{v, c});
      }
  return g;
}

// Check that `path` is a walk start..goal along edges of g whose cost sums to `cost`.
void requireValidPath(const Graph& g, const std::vector<int>& path, int start, int goal, double cost) {
  REQUIRE(!path.empty());
  REQUIRE(path.front() == start);
  REQUIRE(path.back() == goal);
  double sum = 0.0;
  for (std::size_t i = 1; i < path.size(); ++i) {
    double best = kInf;
    for (const auto& e : g[path[i - 1]])
      if (e.to == path[i]) best = std::min(best, e.cost);
    REQUIRE(best < kInf);  // the step is an edge
    sum += best;
  }
  REQUIRE(sum == Approx(cost).margin(1e-9));
}

}  // namespace

TEST_CASE("astar: optimal cost equals a Bellman-Ford oracle on random digraphs", "[search][astar]") {
  std::mt19937 rng(20210901u);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  int found = 0, no_path = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const int n = 2 + static_cast<int>(rng() % 39);
    const double p = 0.02 + 0.25 * unit(rng);
    const Graph g = randomGraph(rng, n, p);
    const int start = static_cast<int>(rng() % n), goal = static_cast<int>(rng() % n);
    const std::vector<double> d_start = bellmanFord(g, start);
    const std::vector<double> d_goal = bellmanFord(reversed(g), goal);  // exact cost-to-go
    auto neighbours = [&](int u, auto&& visit) {
      for (const auto& e : g[u]) visit(e.to, e.cost);
    };
    // Heuristics: zero; scaled exact cost-to-go (consistent); per-node random fraction of it (admissible but
    // inconsistent: needs reopening for optimality).
    const double lambda = unit(rng);
    std::vector<double> frac(n);
    for (auto& f : frac) f = unit(rng);
    const auto finite = [](double v) { return std::isfinite(v) ? v : 1e6; };  // any finite value is admissible when unreachable
    std::vector<std::function<double(int)>> heuristics = {
        [](int) { return 0.0; }, [&](int v) { return finite(lambda * d_goal[v]); },
        [&](int v) { return finite(frac[v] * d_goal[v]); }};
    CAPTURE(trial, n, start, goal);
    for (std::size_t hi = 0; hi < heuristics.size(); ++hi) {
      CAPTURE(hi);
      const vkc::SearchResult r = vkc::astar(n, start, goal, neighbours, heuristics[hi]);
      if (d_start[goal] < kInf) {
        REQUIRE(r.status == vkc::SearchStatus::Found);
        REQUIRE(r.reason.empty());
        REQUIRE(r.cost == Approx(d_start[goal]).margin(1e-9));
        requireValidPath(g, r.path, start, goal, r.cost);
        ++found;
      } else {
        REQUIRE(r.status == vkc::SearchStatus::NoPath);
        REQUIRE(r.path.empty());
        REQUIRE(std::isinf(r.cost));
        REQUIRE(!r.reason.empty());
        ++no_path;
      }
    }
    // dijkstra() agrees too
    const vkc::SearchResult rd = vkc::dijkstra(n, start, goal, neighbours);
    if (d_start[goal] < kInf) {
      REQUIRE(rd.cost == Approx(d_start[goal]).margin(1e-9));
    } else {
      REQUIRE(rd.status == vkc::SearchStatus::NoPath);
    }
  }
  REQUIRE(found > 300);   // both outcomes are exercised
  REQUIRE(no_path > 30);
}

TEST_CASE("astar: start == goal gives a one-node path of cost 0", "[search][astar]") {
  const Graph g = {{{1, 1.0}}, {{0, 1.0}}};
  auto nb = [&](int u, auto&& visit) {
    for (const auto& e : g[u]) visit(e.to, e.cost);
  };
  const auto r = vkc::astar(2, 1, 1, nb, [](int) { return 0.0; });
  REQUIRE(r.status == vkc::SearchStatus::Found);
  REQUIRE(r.path == std::vector<int>{1});
  REQUIRE(r.cost == 0.0);
  REQUIRE(r.expanded == 0);
}

TEST_CASE("astar: deterministic tie breaking (lower f, then higher g, then lower index)", "[search][astar]") {
  // 3 x 3 four-connected unit grid, nodes y*3+x, neighbours in the order east, north, west, south,
  // Manhattan heuristic to (2,2): every monotone path has f = 4. Worked by hand: expand 0; pop 1 (g 1, lower
  // index than 3); push 2 and 4 (g 2); pop 2 (higher g than 3, lower index than 4); push 5 (g 3); pop 5;
  // push 8 (g 4); pop 8 = goal. Path 0-1-2-5-8, 4 expansions.
  auto nb = [](int u, auto&& visit) {
    const int x = u % 3, y = u / 3;
    if (x < 2) visit(u + 1, 1.0);
    if (y < 2) visit(u + 3, 1.0);
    if (x > 0) visit(u - 1, 1.0);
    if (y > 0) visit(u - 3, 1.0);
  };
  auto h = [](int v) { return static_cast<double>((2 - v % 3) + (2 - v / 3)); };
  for (int repeat = 0; repeat < 3; ++repeat) {
    const auto r = vkc::astar(9, 0, 8, nb, h);
    REQUIRE(r.status == vkc::SearchStatus::Found);
    REQUIRE(r.path == std::vector<int>{0, 1, 2, 5, 8});
    REQUIRE(r.cost == 4.0);
    REQUIRE(r.expanded == 4);
  }
}

TEST_CASE("astar: a reused workspace gives the same results as fresh ones", "[search][astar]") {
  std::mt19937 rng(7u);
  vkc::AStarWorkspace ws;
  for (int trial = 0; trial < 50; ++trial) {
    const int n = 2 + static_cast<int>(rng() % 60);
    const Graph g = randomGraph(rng, n, 0.1);
    auto nb = [&](int u, auto&& visit) {
      for (const auto& e : g[u]) visit(e.to, e.cost);
    };
    const int s = static_cast<int>(rng() % n), t = static_cast<int>(rng() % n);
    const auto a = vkc::astar(n, s, t, nb, [](int) { return 0.0; }, ws);
    const auto b = vkc::astar(n, s, t, nb, [](int) { return 0.0; });
    REQUIRE(a.status == b.status);
    REQUIRE(a.path == b.path);
    REQUIRE(a.expanded == b.expanded);
    if (a.status == vkc::SearchStatus::Found) REQUIRE(a.cost == b.cost);
  }
}

TEST_CASE("astar: invalid queries and graphs are reported as InvalidInput, never a partial path",
          "[search][astar]") {
  auto chain = [](int u, auto&& visit) { visit(u + 1, 1.0); };  // 0 -> 1 -> 2 -> ... (3 leaves the graph)
  auto zero = [](int) { return 0.0; };
  const auto expectInvalid = [](const vkc::SearchResult& r, const std::string& word) {
    REQUIRE(r.status == vkc::SearchStatus::InvalidInput);
    REQUIRE(r.path.empty());
    REQUIRE(std::isinf(r.cost));
    REQUIRE_THAT(r.reason, Catch::Contains(word));
  };
  expectInvalid(vkc::astar(0, 0, 0, chain, zero), "num_nodes");
  expectInvalid(vkc::astar(3, -1, 2, chain, zero), "start node -1");
  expectInvalid(vkc::astar(3, 0, 3, chain, zero), "goal node 3");
  // node 2's neighbour 3 does not exist; goal 2 is reached before that, goal unreachable forces it
  auto two_nodes_then_leak = [](int u, auto&& visit) {
    if (u == 0) visit(1, 1.0);
    if (u == 1) visit(7, 1.0);
  };
  expectInvalid(vkc::astar(3, 0, 2, two_nodes_then_leak, zero), "neighbour 7");
  auto negative = [](int u, auto&& visit) {
    if (u == 0) visit(1, -0.5);
  };
  expectInvalid(vkc::astar(2, 0, 1, negative, zero), "cost -0.5");
  auto nan_cost = [](int u, auto&& visit) {
    if (u == 0) visit(1, std::numeric_limits<double>::quiet_NaN());
  };
  expectInvalid(vkc::astar(2, 0, 1, nan_cost, zero), "cost nan");
  auto good = [](int u, auto&& visit) {
    if (u == 0) visit(1, 1.0);
  };
  expectInvalid(vkc::astar(2, 0, 1, good, [](int v) { return v == 1 ? -1.0 : 0.0; }), "heuristic(1)");
  expectInvalid(vkc::astar(2, 0, 1, good, [](int) { return kInf; }), "heuristic(0)");
}

TEST_CASE("astar: the expansion limit stops the search without a path", "[search][astar]") {
  auto line = [](int u, auto&& visit) {
    if (u + 1 < 100) visit(u + 1, 1.0);
  };
  vkc::SearchOptions opt;
  opt.max_expansions = 10;
  const auto r = vkc::astar(100, 0, 99, line, [](int) { return 0.0; }, opt);
  REQUIRE(r.status == vkc::SearchStatus::ExpansionLimit);
  REQUIRE(r.path.empty());
  REQUIRE(r.expanded == 10);
  opt.max_expansions = 99;  // exactly enough: nodes 0..98 are expanded, 99 is popped as the goal
  const auto ok = vkc::astar(100, 0, 99, line, [](int) { return 0.0; }, opt);
  REQUIRE(ok.status == vkc::SearchStatus::Found);
  REQUIRE(ok.cost == 99.0);
  REQUIRE(ok.path.size() == 100);
}

TEST_CASE("astar: a std::function neighbour callback works too", "[search][astar]") {
  std::function<void(int, const std::function<void(int, double)>&)> nb = [](int u, const std::function<void(int, double)>& visit) {
    if (u < 4) visit(u + 1, 0.5);
  };
  const auto r = vkc::astar(5, 0, 4, nb, [](int) { return 0.0; });
  REQUIRE(r.status == vkc::SearchStatus::Found);
  REQUIRE(r.cost == 2.0);
  REQUIRE(vkc::toString(r.status) == std::string("Found"));
}

TEST_CASE("astar: the workspace exposes each node's parent during and after the search", "[search][astar]") {
  vkc::AStarWorkspace ws;
  std::vector<int> seen_parent(6, -2);
  auto line = [&](int u, auto&& visit) {
    seen_parent[u] = ws.parentOf(u);  // final when u is expanded
    if (u + 1 < 6) visit(u + 1, 1.0);
  };
  const auto r = vkc::astar(6, 0, 5, line, [](int) { return 0.0; }, ws);
  REQUIRE(r.status == vkc::SearchStatus::Found);
  REQUIRE(seen_parent == std::vector<int>{-1, 0, 1, 2, 3, -2});  // the goal is popped, not expanded
  REQUIRE(ws.parentOf(5) == 4);
  REQUIRE(ws.parentOf(0) == -1);
  REQUIRE(ws.parentOf(-3) == -1);
  REQUIRE(ws.parentOf(99) == -1);
}
