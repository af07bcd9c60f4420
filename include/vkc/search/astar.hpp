/// @file
/// @brief Generic A* (and Dijkstra) over an implicit graph with dense node indices.
///
/// The search module gives the planner an A*-based initial base path (Sec. IV-B of the paper, the
/// "A*-based" initialization). This header knows nothing about grids: see occupancy_grid.hpp for the
/// 2-D occupancy grid that feeds it.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <string>
#include <type_traits>
#include <vector>

#include "vkc/core/exceptions.hpp"

namespace vkc {

/// @brief Outcome of a graph search.
enum class SearchStatus {
  Found,           ///< An optimal path from start to goal was found (see SearchResult::path).
  NoPath,          ///< Every node reachable from the start was expanded and the goal was not among them.
  ExpansionLimit,  ///< SearchOptions::max_expansions nodes were expanded before the goal was reached.
  InvalidInput     ///< The query or the graph broke the graph concept (reason says how); nothing was searched or the search was aborted.
};

/// @brief Human-readable name of a SearchStatus ("Found", "NoPath", ...).
/// @param status the status to name.
/// @return a static string naming the enumerator.
inline const char* toString(SearchStatus status) {
  switch (status) {
    case SearchStatus::Found: return "Found";
    case SearchStatus::NoPath: return "NoPath";
    case SearchStatus::ExpansionLimit: return "ExpansionLimit";
    case SearchStatus::InvalidInput: return "InvalidInput";
  }
  return "Unknown";
}

/// @brief Result of astar() / dijkstra().
///
/// `path` is non-empty only when `status == SearchStatus::Found`: a partial path is never returned.
struct SearchResult {
  SearchStatus status = SearchStatus::InvalidInput;  ///< What happened.
  std::string reason;                                ///< Human-readable explanation (empty when Found).
  std::vector<int> path;  ///< Node indices start..goal inclusive when Found (a single node when start == goal); else empty.
  double cost = std::numeric_limits<double>::infinity();  ///< Sum of the edge costs along `path`; +inf unless Found.
  std::size_t expanded = 0;  ///< Number of node expansions (a node re-expanded after reopening counts again).
};

/// @brief Limits for astar() / dijkstra().
struct SearchOptions {
  /// Stop with SearchStatus::ExpansionLimit after this many expansions; 0 means no limit (the search still
  /// terminates: the graph is finite and costs are non-negative).
  std::size_t max_expansions = 0;
};

class AStarWorkspace;

namespace detail {
template <typename Heuristic>
class AStarSearch;
}  // namespace detail

// Declared here (the workspace befriends it), documented and defined below.
template <typename Neighbours, typename Heuristic>
SearchResult astar(int num_nodes, int start, int goal, Neighbours&& neighbours, Heuristic&& heuristic,
                   AStarWorkspace& workspace, const SearchOptions& options = {});

/// @brief Reusable memory for repeated searches on graphs of similar size (avoids re-allocation per query).
///
/// Entries are invalidated lazily with a generation counter, so a new query costs O(1) set-up rather than
/// O(N). One workspace must not be used by two searches at the same time.
class AStarWorkspace {
 public:
  /// @brief Construct an empty workspace; it grows on first use.
  AStarWorkspace() = default;

  /// @brief Predecessor of `node` on its best known route in the search in progress (or the last search run
  /// with this workspace); -1 for the start, for a node not reached, or an index out of range.
  ///
  /// Inside the `neighbours(u, visit)` callback the parent of `u` is final, so graph definitions that depend
  /// on the incoming direction (jump point search, any-angle variants) can read it here.
  /// @param node a node index.
  /// @return the parent's index or -1.
  int parentOf(int node) const {
    if (node < 0 || static_cast<std::size_t>(node) >= nodes_.size() || nodes_[node].stamp != generation_) return -1;
    return nodes_[node].parent;
  }

 private:
  struct Entry {
    double f;
    double g;
    int node;
  };
  template <typename N, typename H>
  friend SearchResult astar(int, int, int, N&&, H&&, AStarWorkspace&, const SearchOptions&);
  template <typename H>
  friend class detail::AStarSearch;

  struct Node {
    double g;             // best known cost from the start
    int parent;           // predecessor on that route, -1 for none
    std::uint32_t stamp;  // generation in which g/parent/closed were last reset
    std::uint32_t closed;
  };

  void prepare(int num_nodes) {
    const auto n = static_cast<std::size_t>(num_nodes);
    if (nodes_.size() < n) nodes_.resize(n, Node{0.0, -1, 0u, 0u});
    heap_.clear();
    ++generation_;
    if (generation_ == 0) {  // wrapped around: every stamp could collide, reset them all
      for (auto& node : nodes_) node.stamp = 0u;
      generation_ = 1;
    }
  }

  std::vector<Node> nodes_;
  std::vector<Entry> heap_;
  std::uint32_t generation_ = 0;
};

namespace detail {

// One A* query over a prepared AStarWorkspace: the open list (a binary heap of (f, g, node) entries with lazy
// deletion), the closed set, and edge relaxation. A broken graph (neighbour out of range, bad cost or heuristic) is
// recorded by relax() (first problem only) and reported by astar() after that expansion.
template <typename Heuristic>
class AStarSearch {
 public:
  using Entry = AStarWorkspace::Entry;
  using Node = AStarWorkspace::Node;

  AStarSearch(AStarWorkspace& ws, int num_nodes, Heuristic& heuristic)
      : nodes_(ws.nodes_.data()), heap_(ws.heap_), gen_(ws.generation_), num_nodes_(num_nodes), heuristic_(heuristic) {}

  // Open the start node with g = 0; false (reason filled) when its heuristic is not a finite value >= 0.
  bool openStart(int start, SearchResult& result) {
    const double h_start = heuristic_(start);
    if (!(h_start >= 0.0 && h_start <= kMax)) {
      result.reason = detail::cat("astar: heuristic(", start, ") = ", h_start, ", expected a finite value >= 0");
      return false;
    }
    nodes_[start] = Node{0.0, -1, gen_, 0u};
    heap_.push_back(Entry{h_start, 0.0, start});
    return true;
  }

  // Remove and return the open node popped first (lowest f, then highest g, then lowest index), skipping stale
  // entries; -1 when the open list is empty.
  int popBest() {
    while (!heap_.empty()) {
      std::pop_heap(heap_.begin(), heap_.end(), Later{});
      const Entry top = heap_.back();
      heap_.pop_back();
      const int u = top.node;
      if (nodes_[u].closed || top.g > nodes_[u].g) continue;  // stale entry (lazy deletion)
      return u;
    }
    return -1;
  }

  // Close u: the node whose edges relax() receives next.
  void close(int u) {
    nodes_[u].closed = 1u;
    current_ = u;
    current_g_ = nodes_[u].g;
  }

  // Edge current -> v of the given cost: on a strict improvement of g(v), set its parent and (re)open it.
  void relax(int v, double cost) {
    if (static_cast<unsigned>(v) >= static_cast<unsigned>(num_nodes_) || !(cost >= 0.0 && cost <= kMax)) {
      if (broken_ == Broken::None) {
        broken_ = static_cast<unsigned>(v) >= static_cast<unsigned>(num_nodes_) ? Broken::Neighbour : Broken::Cost;
        bad_node_ = v;
        bad_value_ = cost;
      }
      return;
    }
    Node& n = nodes_[v];
    if (n.stamp != gen_) n = Node{kInf, -1, gen_, 0u};
    const double g_new = current_g_ + cost;
    if (!(g_new < n.g)) return;  // only strict improvements change a parent: deterministic
    const double h = heuristic_(v);
    if (!(h >= 0.0 && h <= kMax)) {
      if (broken_ == Broken::None) {
        broken_ = Broken::BadHeuristic;
        bad_node_ = v;
        bad_value_ = h;
      }
      return;
    }
    n.g = g_new;
    n.parent = current_;
    n.closed = 0u;  // reopen (only happens with an inconsistent heuristic)
    heap_.push_back(Entry{g_new + h, g_new, v});
    std::push_heap(heap_.begin(), heap_.end(), Later{});
  }

  // Found: cost and path start..goal by following the parents back from the goal.
  void tracePath(int goal, SearchResult& result) const {
    result.status = SearchStatus::Found;
    result.cost = nodes_[goal].g;
    for (int v = goal; v != -1; v = nodes_[v].parent) {
      result.path.push_back(v);
      if (result.path.size() > static_cast<std::size_t>(num_nodes_)) break;  // cannot happen; never loop forever
    }
    std::reverse(result.path.begin(), result.path.end());
  }

  // After expanding u: false when relax() saw a broken graph (result then says what).
  bool graphValid(int u, SearchResult& result) const {
    if (broken_ == Broken::None) return true;
    result.status = SearchStatus::InvalidInput;
    if (broken_ == Broken::Neighbour)
      result.reason = detail::cat("astar: neighbour ", bad_node_, " of node ", u, " is outside [0, ", num_nodes_, ")");
    else if (broken_ == Broken::Cost)
      result.reason = detail::cat("astar: edge ", u, " -> ", bad_node_, " has cost ", bad_value_,
                                  ", expected a finite value >= 0");
    else
      result.reason = detail::cat("astar: heuristic(", bad_node_, ") = ", bad_value_, ", expected a finite value >= 0");
    return false;
  }

 private:
  static constexpr double kInf = std::numeric_limits<double>::infinity();
  static constexpr double kMax = std::numeric_limits<double>::max();
  enum class Broken { None, Neighbour, Cost, BadHeuristic };

  // "a is popped after b": higher f, or equal f and lower g, or equal f and g and higher index.
  struct Later {
    bool operator()(const Entry& a, const Entry& b) const {
      if (a.f != b.f) return a.f > b.f;
      if (a.g != b.g) return a.g < b.g;
      return a.node > b.node;
    }
  };

  Node* nodes_;
  std::vector<Entry>& heap_;
  std::uint32_t gen_;
  int num_nodes_;
  Heuristic& heuristic_;
  Broken broken_ = Broken::None;
  int bad_node_ = -1;
  double bad_value_ = 0.0;
  int current_ = -1;
  double current_g_ = 0.0;
};

// astar()'s query checks: the reason when num_nodes, start or goal is invalid, else "".
inline std::string astarQueryError(int num_nodes, int start, int goal) {
  if (num_nodes <= 0) return detail::cat("astar: num_nodes must be positive, got ", num_nodes);
  if (start < 0 || start >= num_nodes)
    return detail::cat("astar: start node ", start, " is outside [0, ", num_nodes, ")");
  if (goal < 0 || goal >= num_nodes) return detail::cat("astar: goal node ", goal, " is outside [0, ", num_nodes, ")");
  return {};
}

}  // namespace detail

/// @brief A* search from `start` to `goal` on an implicit graph, reusing `workspace`.
///
/// **Graph concept.** Nodes are the dense indices `0 .. num_nodes-1`. `neighbours(u, visit)` must call
/// `visit(v, cost)` once for every edge `u -> v` (v an `int` in range, cost a finite `double >= 0`).
/// `visit` is a generic callable, so `neighbours` is best written as a generic lambda
/// `[&](int u, auto&& visit) { ... visit(v, c); ... }` (a `const std::function<void(int,double)>&`
/// parameter works too, but is slower). `heuristic(v)` returns an estimate of the cost from v to the goal,
/// finite and `>= 0`; it must be *admissible* (never above the true cost) for the result to be optimal.
/// It need not be consistent: a closed node is reopened when a cheaper route to it is found, so with an
/// admissible but inconsistent heuristic the result is still optimal (at the price of re-expansions);
/// with a consistent one (Euclidean, octile, Manhattan on a grid) every node is expanded at most once.
///
/// **Algorithm.** A binary heap (std::push_heap / std::pop_heap) of (f, g, node) entries with lazy deletion, a closed set, and the
/// goal test when a node is *popped*, not when it is generated (so the cost is optimal).
///
/// **Tie breaking (deterministic).** Among open entries the one popped first has the lower
/// \f$ f = g + h \f$; on equal f the HIGHER g (deeper, closer to the goal); on equal g the LOWER node index.
/// Edges are relaxed in the order `neighbours` reports them, and a node's parent only changes on a strict
/// improvement, so the same query always returns the same path.
///
/// **Invalid input** (reported as SearchStatus::InvalidInput with a reason, never thrown, never a partial
/// path): `num_nodes <= 0`, start or goal outside `[0, num_nodes)`, and — found during the search — a
/// neighbour index out of range, a negative / NaN / infinite edge cost, a negative / NaN / infinite heuristic.
///
/// @tparam Neighbours callable `void(int u, Visit&& visit)` as described above.
/// @tparam Heuristic callable `double(int v)`.
/// @param num_nodes number of nodes N (indices 0..N-1).
/// @param start start node index.
/// @param goal goal node index.
/// @param neighbours edge enumerator (see the graph concept above).
/// @param heuristic admissible cost-to-goal estimate.
/// @param workspace memory reused between calls (grown as needed).
/// @param options expansion limit.
/// @return status, path (start..goal), cost and expansion count.
template <typename Neighbours, typename Heuristic>
SearchResult astar(int num_nodes, int start, int goal, Neighbours&& neighbours, Heuristic&& heuristic,
                   AStarWorkspace& workspace, const SearchOptions& options) {
  SearchResult result;
  result.reason = detail::astarQueryError(num_nodes, start, goal);
  if (!result.reason.empty()) return result;
  workspace.prepare(num_nodes);
  detail::AStarSearch<std::remove_reference_t<Heuristic>> search(workspace, num_nodes, heuristic);
  if (!search.openStart(start, result)) return result;
  const auto visit = [&search](int v, double cost) { search.relax(v, cost); };
  for (int u = search.popBest(); u >= 0; u = search.popBest()) {
    if (u == goal) {  // the goal test on popping, so the cost is optimal
      search.tracePath(goal, result);
      return result;
    }
    if (options.max_expansions != 0 && result.expanded >= options.max_expansions) {
      result.status = SearchStatus::ExpansionLimit;
      result.reason = detail::cat("astar: expansion limit of ", options.max_expansions, " reached before the goal");
      return result;
    }
    search.close(u);
    ++result.expanded;
    neighbours(u, visit);
    if (!search.graphValid(u, result)) return result;
  }
  result.status = SearchStatus::NoPath;
  result.reason = detail::cat("astar: goal node ", goal, " is not reachable from start node ", start, " (",
                              result.expanded, " nodes expanded)");
  return result;
}

/// @brief A* search from `start` to `goal` with a fresh workspace (see the overload taking an AStarWorkspace).
/// @tparam Neighbours callable `void(int u, Visit&& visit)` calling `visit(v, cost)` per edge.
/// @tparam Heuristic callable `double(int v)`, admissible.
/// @param num_nodes number of nodes N (indices 0..N-1).
/// @param start start node index.
/// @param goal goal node index.
/// @param neighbours edge enumerator.
/// @param heuristic admissible cost-to-goal estimate.
/// @param options expansion limit.
/// @return status, path (start..goal), cost and expansion count.
template <typename Neighbours, typename Heuristic>
SearchResult astar(int num_nodes, int start, int goal, Neighbours&& neighbours, Heuristic&& heuristic,
                   const SearchOptions& options = {}) {
  AStarWorkspace workspace;
  return astar(num_nodes, start, goal, neighbours, heuristic, workspace, options);
}

/// @brief Dijkstra's algorithm: astar() with the zero heuristic (same graph concept, same tie breaking).
/// @tparam Neighbours callable `void(int u, Visit&& visit)` calling `visit(v, cost)` per edge.
/// @param num_nodes number of nodes N (indices 0..N-1).
/// @param start start node index.
/// @param goal goal node index.
/// @param neighbours edge enumerator.
/// @param options expansion limit.
/// @return status, path (start..goal), cost and expansion count.
template <typename Neighbours>
SearchResult dijkstra(int num_nodes, int start, int goal, Neighbours&& neighbours, const SearchOptions& options = {}) {
  return astar(num_nodes, start, goal, neighbours, [](int) { return 0.0; }, options);
}

}  // namespace vkc
