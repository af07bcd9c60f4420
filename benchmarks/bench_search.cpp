// Benchmarks of the search module: A* on the three reconstructed IV-B arena maps (Sec. IV-B of the paper) and
// on random 100 x 100 maps, plus the grid preparation (rasterize, inflate) and path post-processing.
#include <benchmark/benchmark.h>

#include <random>
#include <vector>

#include "vkc/search/search.hpp"

namespace {

vkc::Connectivity connectivity(int64_t c) { return c == 4 ? vkc::Connectivity::Four : vkc::Connectivity::Eight; }

const vkc::OccupancyGrid& arenaInflated(int k) {
  static const std::vector<vkc::OccupancyGrid> grids = [] {
    std::vector<vkc::OccupancyGrid> g;
    for (int i = 1; i <= 3; ++i) {
      const auto s = vkc::arenaScenario(i);
      g.push_back(vkc::inflate(vkc::arenaGrid(s), s.robot_radius));
    }
    return g;
  }();
  return grids[k - 1];
}

// 16 random 100 x 100 maps of 20% density with the two corner cells free and connected (8-connected).
const std::vector<vkc::OccupancyGrid>& randomMaps() {
  static const std::vector<vkc::OccupancyGrid> maps = [] {
    std::vector<vkc::OccupancyGrid> out;
    std::mt19937 rng(2021u);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    while (out.size() < 16) {
      vkc::OccupancyGrid g;
      for (int i = 0; i < g.numCells(); ++i)
        if (u(rng) < 0.2) g.setOccupied(g.cellAt(i));
      g.setOccupied({0, 0}, false);
      g.setOccupied({99, 99}, false);
      vkc::GridPathOptions o;
      o.connectivity = vkc::Connectivity::Four;  // connected 4-way implies connected 8-way
      if (vkc::planGridPath(g, {0.05, 0.05}, {9.95, 9.95}, o).status == vkc::GridPathStatus::Found) out.push_back(g);
    }
    return out;
  }();
  return maps;
}

// Args: scenario, connectivity (4/8), jump point search (0/1; only used with 8).
void BM_ArenaSearch(benchmark::State& state) {
  const int k = static_cast<int>(state.range(0));
  const auto s = vkc::arenaScenario(k);
  const vkc::OccupancyGrid& grid = arenaInflated(k);
  vkc::GridPathOptions o;
  o.connectivity = connectivity(state.range(1));
  o.jump_point_search = state.range(2) != 0;
  vkc::AStarWorkspace ws;
  vkc::GridPathResult r;
  for (auto _ : state) {
    r = vkc::planGridPath(grid, s.start, s.goal, o, ws);
    benchmark::DoNotOptimize(r.path.data());
  }
  state.counters["expansions"] = static_cast<double>(r.expansions);
  state.counters["cost_m"] = r.cost;
}
BENCHMARK(BM_ArenaSearch)
    ->Args({1, 4, 0})->Args({2, 4, 0})->Args({3, 4, 0})
    ->Args({1, 8, 0})->Args({2, 8, 0})->Args({3, 8, 0})
    ->Args({1, 8, 1})->Args({2, 8, 1})->Args({3, 8, 1})
    ->ArgNames({"scenario", "conn", "jps"})->Unit(benchmark::kMicrosecond);

void BM_ArenaSearchFreshWorkspace(benchmark::State& state) {  // default options (8-connected, JPS)
  const int k = static_cast<int>(state.range(0));
  const auto s = vkc::arenaScenario(k);
  const vkc::OccupancyGrid& grid = arenaInflated(k);
  vkc::GridPathOptions o;
  vkc::GridPathResult r;
  for (auto _ : state) {
    r = vkc::planGridPath(grid, s.start, s.goal, o);
    benchmark::DoNotOptimize(r.path.data());
  }
  state.counters["expansions"] = static_cast<double>(r.expansions);
}
BENCHMARK(BM_ArenaSearchFreshWorkspace)->Arg(1)->Arg(2)->Arg(3)->ArgName("scenario")->Unit(benchmark::kMicrosecond);

void BM_Random20(benchmark::State& state) {  // Args: connectivity, jump point search
  const auto& maps = randomMaps();
  vkc::GridPathOptions o;
  o.connectivity = connectivity(state.range(0));
  o.jump_point_search = state.range(1) != 0;
  vkc::AStarWorkspace ws;
  std::size_t i = 0, expansions = 0, runs = 0;
  for (auto _ : state) {
    const auto r = vkc::planGridPath(maps[i++ % maps.size()], {0.05, 0.05}, {9.95, 9.95}, o, ws);
    expansions += r.expansions;
    ++runs;
    benchmark::DoNotOptimize(r.path.data());
  }
  state.counters["mean_expansions"] = static_cast<double>(expansions) / static_cast<double>(runs);
}
BENCHMARK(BM_Random20)->Args({4, 0})->Args({8, 0})->Args({8, 1})->ArgNames({"conn", "jps"})->Unit(benchmark::kMicrosecond);

void BM_Empty(benchmark::State& state) {  // Args: connectivity, jump point search
  const vkc::OccupancyGrid grid;
  vkc::GridPathOptions o;
  o.connectivity = connectivity(state.range(0));
  o.jump_point_search = state.range(1) != 0;
  vkc::AStarWorkspace ws;
  vkc::GridPathResult r;
  for (auto _ : state) {
    r = vkc::planGridPath(grid, {0.05, 0.05}, {9.95, 9.95}, o, ws);
    benchmark::DoNotOptimize(r.path.data());
  }
  state.counters["expansions"] = static_cast<double>(r.expansions);
}
BENCHMARK(BM_Empty)->Args({4, 0})->Args({8, 0})->Args({8, 1})->ArgNames({"conn", "jps"})->Unit(benchmark::kMicrosecond);

void BM_ArenaPrepareGrid(benchmark::State& state) {  // rasterize + inflate
  const auto s = vkc::arenaScenario(static_cast<int>(state.range(0)));
  for (auto _ : state) {
    const auto g = vkc::inflate(vkc::arenaGrid(s), s.robot_radius);
    benchmark::DoNotOptimize(g.data().data());
  }
}
BENCHMARK(BM_ArenaPrepareGrid)->Arg(1)->Arg(3)->ArgName("scenario")->Unit(benchmark::kMicrosecond);

void BM_ArenaShortcutResample(benchmark::State& state) {  // shortcut + resample to T = 30
  const int k = static_cast<int>(state.range(0));
  const auto s = vkc::arenaScenario(k);
  const auto r = vkc::planGridPath(arenaInflated(k), s.start, s.goal);
  for (auto _ : state) {
    const auto sc = vkc::shortcutPath(arenaInflated(k), r.path);
    const Eigen::MatrixXd w = vkc::resamplePath(sc, 30, 0.0);
    benchmark::DoNotOptimize(w.data());
  }
}
BENCHMARK(BM_ArenaShortcutResample)->Arg(1)->Arg(2)->Arg(3)->ArgName("scenario")->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
