/// @file
/// @brief Contacts of a whole trajectory from a CollisionScene: at the waypoints and swept along every segment by
/// adaptive interpolation (conservative advancement), each attributed to its segment by interpolation fraction.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <exception>
#include <limits>
#include <map>
#include <memory>
#include <thread>
#include <tuple>
#include <vector>

#include "vkc/collision/collision_scene.hpp"
#include "vkc/collision/swept.hpp"
#include "vkc/kinematics/forward_kinematics.hpp"
#include "vkc/planning/detail/timing.hpp"
#include "vkc/planning/trajectory_terms.hpp"

namespace vkc {

/// Default lookahead of SceneContactSource (m): pairs up to this far beyond the threshold size the sampling steps.
inline constexpr double kContactLookahead = 0.3;

/// @brief Wall time spent in the planner's kinematics and collision queries (seconds), accumulated.
struct PlanningClock {
  double kinematics = 0.0;  ///< forward kinematics and Jacobians
  double collision = 0.0;   ///< collision-scene updates and distance queries
};

/// @brief A ContactSource over a CollisionScene (for CollisionTerm), sampling every segment adaptively by
///   conservative advancement, pair by pair.
///
/// Per segment \f$[q_t, q_{t+1}]\f$, a scene query `contacts(threshold + lookahead)` at the waypoint (fraction 0)
/// returns the pairs closer than that; each such pair p is then re-evaluated on its own
/// (CollisionScene::pairContact()) at fractions spaced by
/// \f$\Delta_p = \max(\rho,\ d_p - \text{threshold} + \rho/2) / B_p\f$, with \f$d_p\f$ its last distance, \f$B_p\f$
/// the motion of its geometry on the segment (m; for a link–link pair, the sum of both links' motions in the frame
/// of their lowest common ancestor: the joints above it move both rigidly) and \f$\rho\f$ =
/// `resolution`; the pairs not reported are covered until \f$(\text{lookahead} + \rho/2) / B_{max}\f$ (the
/// largest motion of a pair the scene checks), where the scene is queried again; budgets carry over waypoints, so
/// a slow stretch of trajectory far from everything costs one scene query for several segments. A link's motion is **estimated** from its
/// actual poses at fractions 0, 1/2 and 1 (per piece: translation change + rotation angle x geometry reach,
/// times 1.25), not bounded: the rigorous chain bounds (PairMotionBounds) add the levers of every joint without
/// the cancellations of a closed chain (the door frame at the tip of the door VKC never moves, yet its bound
/// is ~1.5 m per step), which made the optimizer sample ten times more than needed. The guarantee below therefore
/// holds as far as the estimate bounds the true motion (second-order accurate in the step); the independent
/// validateTrajectory() remains the rigorous check. The next waypoint is the first sample of the next segment; the last
/// waypoint is queried too. This gives, for every pair and every state between two consecutive evaluations of it
/// (as long as the step is not clamped by `max_substeps`):
/// \f[ d_p(a) \ge \min(\text{threshold},\ d_p(a_i),\ d_p(a_{i+1})) - \rho/2, \f]
/// because the pair either moves at most \f$\rho\f$ between the two (so it cannot dip more than \f$\rho/2\f$ below
/// both) or cannot come closer than threshold \f$- \rho/2\f$ from \f$a_i\f$. Hence a pair that comes closer than
/// threshold \f$- \rho/2\f$ anywhere on a segment is reported for that segment, at a sample at most \f$\rho/2\f$ above
/// its true minimum; and if every sample keeps \f$d \ge d_{safe}\f$ with \f$\rho \le 2 d_{safe}\f$, the motion is
/// collision free between the samples too. Segments far from everything cost one scene query; near pairs are
/// sampled at most \f$\rho\f$ of relative motion apart (finer than a fixed joint-space step when levers are long)
/// at the cost of one narrow-phase call each. Per segment and geometry pair only the closest sample is kept, so a
/// pair contributes one hinge per segment, linearized at its interpolation fraction (a continuous check in the
/// sense of TrajOpt: a contact between waypoints pulls on both neighbours).
///
/// A call whose first waypoint is bit for bit the previous call's, with the same threshold (the optimizer's iterates
/// all start at the fixed \f$q_1\f$), reuses that waypoint's scene query: the contacts are the same, one scene
/// query fewer (sceneQueries()).
///
/// Runs and threads: with `chunks` > 1 the segments are cut into that many consecutive runs, each swept as above
/// from a scene query at its first waypoint (so the guarantee holds per run, and a run's start is one more scene
/// query); the contacts are gathered in run order. With `threads` > 1 the runs are shared out among threads (run
/// c to thread c mod threads), each over its own copy of the scene and its own kinematics workspaces, and the
/// calling thread waits for them: the contacts depend on `chunks` alone, bit for bit.
class SceneContactSource {
 public:
  /// @brief Build over a scene (copied; its allowed-collision matrix as of now).
  /// @param scene the collision scene of the chain model.
  /// @param resolution \f$\rho\f$: largest relative motion (m) of a near pair between two samples; the guarantee
  ///   above bounds missed dips by \f$\rho/2\f$ (choose \f$\rho \le 2\,d_{safe}\f$), > 0.
  /// @param max_substeps no step is shorter than 1 / max_substeps of a segment (>= 1): at most that many
  ///   evaluations per pair and segment; where a pair would need more, the guarantee is lost for it there.
  /// @param clock optional timing accumulator (may be null); with several threads it gets their summed times.
  /// @param lookahead extra distance beyond the threshold up to which pairs are queried to size the steps (m,
  ///   >= 0): larger values make steps far from obstacles longer and queries slower (pairs beyond the threshold
  ///   are only bounded by separating axes, which is cheap).
  /// @param chunks the segments are swept in this many consecutive runs of (almost) equal length, each started
  ///   afresh by a scene query at its first waypoint (>= 1; at most the T - 1 segments are used): the unit of
  ///   the threads' work. The contacts depend on `chunks`, never on `threads`.
  /// @param threads threads that sweep the chunks (>= 1), each over its own copy of the scene (the copies share
  ///   the FCL geometries); the calling thread is one of them. The contacts are the same for every count.
  /// @throws vkc::InvalidArgument for a non-positive resolution, max_substeps < 1, a negative lookahead, chunks < 1
  ///   or threads < 1.
  SceneContactSource(const CollisionScene& scene, double resolution = 0.02, int max_substeps = 32,
                     std::shared_ptr<PlanningClock> clock = nullptr, double lookahead = kContactLookahead,
                     int chunks = 1, int threads = 1)
      : scene_(std::make_shared<CollisionScene>(scene)), resolution_(resolution), max_substeps_(max_substeps),
        lookahead_(lookahead), chunks_(chunks), clock_(std::move(clock)) {
    check(std::isfinite(resolution) && resolution > 0.0, "SceneContactSource: resolution must be finite and > 0, got ",
          resolution);
    check(max_substeps >= 1, "SceneContactSource: max_substeps must be >= 1, got ", max_substeps);
    check(std::isfinite(lookahead) && lookahead >= 0.0, "SceneContactSource: lookahead must be finite and >= 0, got ",
          lookahead);
    check(chunks >= 1, "SceneContactSource: chunks must be >= 1, got ", chunks);
    check(threads >= 1, "SceneContactSource: threads must be >= 1, got ", threads);
    for (int w = 1; w < std::min(threads, chunks); ++w)
      helpers_.push_back(std::make_shared<SceneContactSource>(scene, resolution, max_substeps,
                                                              std::make_shared<PlanningClock>(), lookahead));
  }

  /// @brief Set a wall-clock deadline: operator() throws the planner's time-limit exception (a std::runtime_error) once the steady clock has passed
  ///   it (checked at every sample), so the planner's time limit holds whatever `resolution` and `max_substeps` are.
  /// @param deadline the deadline (the latest time point, the default, means none).
  void setDeadline(std::chrono::steady_clock::time_point deadline) {
    deadline_ = deadline;
    for (auto& h : helpers_) h->setDeadline(deadline);
  }

  /// @brief The contacts of a trajectory closer than `threshold`.
  /// @param model the chain model the scene was built for.
  /// @param trajectory T x n trajectory.
  /// @param threshold distance of interest (m).
  /// @return the contacts, one per (segment, pair), each at the pair's closest sample of the segment.
  /// @throws std::runtime_error (the planner's time-limit exception) when the deadline of setDeadline() passes.
  std::vector<TrajectoryContact> operator()(const Model& model, const Eigen::MatrixXd& trajectory,
                                            double threshold) const {
    const int T = static_cast<int>(trajectory.rows());
    const int chunks = std::max(1, std::min(chunks_, T - 1));
    if (chunks == 1) return sweep(model, trajectory, threshold, 0, T - 1);
    // chunk c covers segments [bound(c), bound(c + 1)); worker w sweeps chunks w, w + W, ... into its slots
    auto bound = [&](int c) { return static_cast<int>((static_cast<long>(T - 1) * c) / chunks); };
    std::vector<std::vector<TrajectoryContact>> parts(static_cast<std::size_t>(chunks));
    const int workers = std::min(chunks, 1 + static_cast<int>(helpers_.size()));
    std::vector<std::exception_ptr> errors(static_cast<std::size_t>(workers));
    auto work = [&](int w) {
      const SceneContactSource& src = w == 0 ? *this : *helpers_[static_cast<std::size_t>(w - 1)];
      try {
        for (int c = w; c < chunks; c += workers)
          parts[static_cast<std::size_t>(c)] = src.sweep(model, trajectory, threshold, bound(c), bound(c + 1));
      } catch (...) {
        errors[static_cast<std::size_t>(w)] = std::current_exception();
      }
    };
    std::vector<std::thread> pool;
    for (int w = 1; w < workers; ++w) pool.emplace_back(work, w);
    work(0);
    for (std::thread& th : pool) th.join();
    for (auto& h : helpers_) h->addCountsTo(*this);
    for (const std::exception_ptr& e : errors)
      if (e) std::rethrow_exception(e);
    std::vector<TrajectoryContact> out;
    for (auto& p : parts) out.insert(out.end(), p.begin(), p.end());
    return out;
  }

  /// @brief Number of states sampled (forward kinematics) by all calls so far.
  /// @return the count.
  long samples() const { return samples_; }
  /// @brief Number of scene-wide queries by all calls so far.
  /// @return the count.
  long sceneQueries() const { return scene_queries_; }
  /// @brief Number of single-pair re-evaluations by all calls so far.
  /// @return the count.
  long pairQueries() const { return pair_queries_; }

 private:
  // The sampling of segments [t_begin, t_end) (t_end = T - 1: and the last waypoint), started by a scene query at
  // waypoint t_begin.
  std::vector<TrajectoryContact> sweep(const Model& model, const Eigen::MatrixXd& trajectory, double threshold,
                                       int t_begin, int t_end) const {
    if (!data_ || static_cast<int>(data_->link_poses.size()) != model.nlinks()) cacheModel(model);
    Sweep s(model, trajectory, threshold, lookahead_, resolution_, max_substeps_);
    s.pairs.resize(1);
    s.t = t_begin;
    s.end = t_end;
    motion_next_segment_ = -1;  // no poses of this trajectory yet (estimateMotion())
    {
      const auto t0 = std::chrono::steady_clock::now();
      sceneQuery(s, s.t, 0.0);
      setRates(s, s.t);
      if (clock_) clock_->collision += detail::secondsSince(t0);
    }
    while (s.t < s.end) {
      // the next event: the first pair (or the untracked ones) to use up its allowance, at most 1/max_substeps of a
      // segment after its last evaluation
      double next = nextEvent(s);
      if (!(next < 1.0)) {  // nothing due on this segment: carry the motion into the next one
        moveToNextSegment(s);
        continue;
      }
      next = std::max(next, s.a + std::min(s.min_step, 1.0 - s.a) * 0.5);  // progress on every event
      if (!(next < 1.0)) next = s.a + 0.5 * (1.0 - s.a);
      for (Tracked& p : s.pairs) p.used += (next - s.a) * p.rate;
      s.a = next;
      if (s.pairs[0].used >= s.pairs[0].allowance * (1.0 - 1e-12)) {
        requeryScene(s);
        continue;
      }
      reevaluateDuePairs(s);
    }
    // the last waypoint: the pairs closer than the threshold there (a pair tracked across it keeps its closest
    // sample in the last segment); a chunk that ends before it leaves its end to the next chunk's first query
    flushSegment(s);
    if (s.T > 1 && s.end == s.T - 1) sampleLastWaypoint(s);
    return std::move(s.out);
  }

  // A helper's counts and clock, added to the owner's (after a parallel sweep), then cleared.
  void addCountsTo(const SceneContactSource& owner) const {
    owner.samples_ += samples_;
    owner.scene_queries_ += scene_queries_;
    owner.pair_queries_ += pair_queries_;
    samples_ = scene_queries_ = pair_queries_ = 0;
    if (owner.clock_ && clock_) {
      owner.clock_->kinematics += clock_->kinematics;
      owner.clock_->collision += clock_->collision;
    }
    if (clock_) *clock_ = PlanningClock{};
  }

  using Key = std::tuple<int, int, int, int, int>;  // link_a, link_b, obstacle, geom_a, geom_b
  // A pair of the last scene query, tracked along the trajectory (pairs[0] of a Sweep: all the others).
  struct Tracked {
    Contact c;         // the pair (indices) and its last distance
    double allowance;  // motion allowed from its last evaluation to the next one (m)
    double used;       // motion since its last evaluation (m)
    double rate;       // its motion per unit fraction on the current segment (m)
  };
  // The state of one operator() call: the trajectory, where the sampling is, the tracked pairs and contacts.
  struct Sweep {
    Sweep(const Model& m, const Eigen::MatrixXd& traj, double thr, double lookahead, double resolution, int max_substeps)
        : model(m), trajectory(traj), threshold(thr), T(static_cast<int>(traj.rows())), query(thr + lookahead),
          half(0.5 * resolution), min_step(1.0 / max_substeps), q(m.nq()) {}
    const Model& model;
    const Eigen::MatrixXd& trajectory;
    double threshold;  // distance of interest (m)
    int T;             // waypoints
    double query;      // threshold + lookahead: distance of the scene queries (m)
    double half;       // resolution / 2 (m)
    double min_step;   // 1 / max_substeps: shortest step (fraction of a segment)
    std::vector<TrajectoryContact> out;     // the contacts of the finished segments
    std::map<Key, TrajectoryContact> best;  // the current segment's closest samples
    std::vector<Tracked> pairs;             // the pairs of the last scene query; pairs[0]: all the others
    Eigen::VectorXd q;                      // the sampled state
    double far = 0.0;  // motion estimate of the pairs not tracked, per unit fraction of the current segment
    int t = 0;         // current segment
    int end = 0;       // the sweep stops at this waypoint (T - 1: the whole trajectory)
    double a = 0.0;    // current fraction of it
  };

  // Per-model caches: every collision geometry's centre and bounding radius per link.
  void cacheGeometries(const Model& model) const {
    data_ = std::make_shared<Data>(model);
    probe_ = std::make_shared<Data>(model);
    geom_offset_.assign(model.nlinks() + 1, 0);
    centres_.clear();
    radii_.clear();
    for (int l = 0; l < model.nlinks(); ++l) {
      geom_offset_[l + 1] = geom_offset_[l] + static_cast<int>(model.link(l).collision.size());
      for (const Geometry& g : model.link(l).collision) {
        centres_.push_back(g.origin.translation());
        radii_.push_back(detail::boundingRadius(g.shape));
      }
    }
    motion_.assign(centres_.size(), 0.0);
    link_motion_.assign(model.nlinks(), 0.0);
  }

  // Per-model caches: the link pairs and the links against obstacles the scene checks (allowed-collision matrix).
  void cacheCheckedPairs(const Model& model) const {
    self_pairs_.clear();
    obstacle_links_.clear();
    const AllowedCollisionMatrix& acm = scene_->allowedCollisions();
    for (int a = 0; a < model.nlinks(); ++a) {
      if (!scene_->hasCollisionGeometry(a)) continue;
      for (int o = 0; o < scene_->nobstacles(); ++o)
        if (!acm.linkObstacleAllowed(a, o)) {
          obstacle_links_.push_back(a);
          break;
        }
      for (int b = a + 1; b < model.nlinks(); ++b)
        if (scene_->hasCollisionGeometry(b) && !acm.linksAllowed(a, b)) self_pairs_.emplace_back(a, b);
    }
  }

  // Per-model caches: lowest common ancestors; a link-link pair's distance only changes with the joints below it.
  void cacheCommonAncestors(const Model& model) const {
    relative_index_.clear();
    relative_.clear();
    self_pair_rel_.clear();
    auto lca = [&](int a, int b) {
      while (a != b) (a > b ? a : b) = model.parentLink(a > b ? a : b);  // parents have smaller indices
      return a;
    };
    auto relIndex = [&](int l, int c) {
      auto it = relative_index_.find({l, c});
      if (it != relative_index_.end()) return it->second;
      const int k = static_cast<int>(relative_.size());
      relative_.emplace_back(l, c);
      relative_index_[{l, c}] = k;
      return k;
    };
    for (const auto& [a, b] : self_pairs_) {
      const int c = lca(a, b);
      self_pair_rel_[{a, b}] = {relIndex(a, c), relIndex(b, c)};
    }
    relative_motion_.assign(relative_.size(), 0.0);
    ancestors_.clear();
    for (const auto& [l, c] : relative_)
      if (l != c && std::find(ancestors_.begin(), ancestors_.end(), c) == ancestors_.end()) ancestors_.push_back(c);
  }

  // The per-model caches, rebuilt when operator() sees another model.
  void cacheModel(const Model& model) const {
    first_cached_ = false;
    cacheGeometries(model);
    cacheCheckedPairs(model);
    cacheCommonAncestors(model);
  }

  // What a tracked pair keeps of a contact: the indices and the distance (no name strings to copy).
  static Contact trackedPair(const Contact& c) {
    Contact k;
    k.link_a = c.link_a;
    k.link_b = c.link_b;
    k.obstacle = c.obstacle;
    k.geom_a = c.geom_a;
    k.geom_b = c.geom_b;
    k.distance = c.distance;
    return k;
  }

  // Keep a contact closer than the threshold if it is its pair's closest sample of the current segment.
  void record(Sweep& s, const Contact& c, int t, double a) const {
    if (!(c.distance < s.threshold)) return;
    const Key key{c.link_a, c.link_b, c.obstacle, c.geom_a, c.geom_b};
    auto it = s.best.find(key);
    if (it != s.best.end() && it->second.distance <= c.distance) return;
    TrajectoryContact tc;
    tc.step = t;
    tc.fraction = a;
    tc.link_a = c.link_a;
    tc.link_b = c.link_b;
    tc.point_a = c.point_a;
    tc.point_b = c.point_b;
    tc.normal = c.normal;
    tc.distance = c.distance;
    s.best[key] = tc;
  }

  // Motion a pair at distance d may make before it is evaluated again (m).
  double allowance(const Sweep& s, double d) const { return std::max(resolution_, d - s.threshold + s.half); }

  // The motion rates of the tracked pairs on segment t (the untracked ones: `far`).
  void assignRates(Sweep& s, int t) const {
    s.pairs[0].rate = s.far;
    for (size_t i = 1; i < s.pairs.size(); ++i)
      s.pairs[i].rate = t + 1 >= s.T ? 0.0
                        : s.pairs[i].c.link_b >= 0 ? selfPairMotion(s.pairs[i].c.link_a, s.pairs[i].c.link_b)
                                                   : geometryMotion(s.pairs[i].c.link_a, s.pairs[i].c.geom_a);
  }

  // Estimate the motions of segment t, then the rates.
  void setRates(Sweep& s, int t) const {
    s.far = t + 1 < s.T ? estimateMotion(s.model, s.trajectory, t) : 0.0;
    assignRates(s, t);
  }

  // Forward kinematics at fraction a of segment t (checks the deadline).
  void stateAt(Sweep& s, int t, double a) const {
    if (detail::pastDeadline(deadline_))
      throw detail::PlanningTimeLimit(detail::cat("the collision sampling of the optimizer (segment ", t, " of ", s.T, ")"));
    s.q = s.trajectory.row(t).transpose();
    if (a > 0.0) s.q = (1.0 - a) * s.q + a * s.trajectory.row(t + 1).transpose();
    const auto t0 = std::chrono::steady_clock::now();
    forwardKinematics(s.model, *data_, s.q);
    if (clock_) clock_->kinematics += detail::secondsSince(t0);
    ++samples_;
  }

  // A scene query at fraction a of segment t: every pair closer than `query` becomes tracked (and recorded).
  void sceneQuery(Sweep& s, int t, double a) const {
    const bool cached = firstQueryCached(s, t, a);
    if (!cached) stateAt(s, t, a);
    const auto t0 = std::chrono::steady_clock::now();
    if (!cached) {
      scene_->update(s.model, *data_);
      // pairs beyond the threshold only size steps: bounds do; the order of the pairs does not matter (each one is
      // tracked and recorded on its own, the closest samples per pair are kept in key order)
      scene_->contacts(s.query, buffer_, s.threshold, false);
      ++scene_queries_;
      if (t == 0 && a == 0.0) rememberFirstQuery(s);
    }
    s.pairs.resize(1);
    s.pairs[0].allowance = lookahead_ + s.half;
    s.pairs[0].used = 0.0;
    for (const Contact& c : buffer_) {
      record(s, c, t, a);
      s.pairs.push_back(Tracked{trackedPair(c), allowance(s, c.distance), 0.0, 0.0});
    }
    if (clock_) clock_->collision += detail::secondsSince(t0);
  }

  // The first waypoint's scene query of the previous sweep, if this one's is the same (same state bit for bit,
  // same distances): the optimizer's trajectories all start at the fixed start state q_1, so every sweep of a plan
  // begins with the same query. Reads the contacts into buffer_ (what the query would have returned) and returns
  // true; the scene and data_ are not moved, which no later step relies on (each one sets its own state).
  bool firstQueryCached(const Sweep& s, int t, double a) const {
    if (t != 0 || a != 0.0 || !first_cached_ || first_query_ != s.query || first_threshold_ != s.threshold) return false;
    if (first_q_.size() != s.trajectory.cols() || !(first_q_.transpose().array() == s.trajectory.row(0).array()).all())
      return false;
    buffer_ = first_contacts_;
    return true;
  }
  void rememberFirstQuery(const Sweep& s) const {
    first_q_ = s.trajectory.row(0).transpose();
    first_contacts_ = buffer_;
    first_query_ = s.query;
    first_threshold_ = s.threshold;
    first_cached_ = true;
  }

  // The fraction at which the first pair (or the untracked ones) uses up its allowance (infinity: none moves).
  double nextEvent(const Sweep& s) const {
    double next = std::numeric_limits<double>::infinity();
    for (const Tracked& p : s.pairs)
      if (p.rate > 0.0) next = std::min(next, s.a + std::max((p.allowance - p.used) / p.rate, 0.0));
    return next;
  }

  // Move the current segment's closest samples to the output.
  void flushSegment(Sweep& s) const {
    for (auto& kv : s.best) s.out.push_back(kv.second);
    s.best.clear();
  }

  // Nothing due on this segment: carry the motion into the next one.
  void moveToNextSegment(Sweep& s) const {
    for (Tracked& p : s.pairs) p.used += (1.0 - s.a) * p.rate;
    flushSegment(s);
    ++s.t;
    s.a = 0.0;
    if (s.t >= s.end) return;  // the end of this sweep: no rates for the next segment
    const auto t0 = std::chrono::steady_clock::now();
    setRates(s, s.t);
    if (clock_) clock_->collision += detail::secondsSince(t0);
  }

  // The untracked pairs used up their allowance: query the scene again here.
  void requeryScene(Sweep& s) const {
    sceneQuery(s, s.t, s.a);
    const auto t0 = std::chrono::steady_clock::now();
    assignRates(s, s.t);
    if (clock_) clock_->collision += detail::secondsSince(t0);
  }

  // Re-evaluate every pair that is due or within a quarter of its allowance of being due (batching).
  void reevaluateDuePairs(Sweep& s) const {
    stateAt(s, s.t, s.a);
    const auto t0 = std::chrono::steady_clock::now();
    for (size_t i = 1; i < s.pairs.size(); ++i) {
      Tracked& p = s.pairs[i];
      if (p.used < 0.75 * p.allowance) continue;
      p.c = scene_->pairContact(*data_, p.c.link_a, p.c.geom_a, p.c.link_b, p.c.obstacle, p.c.geom_b, s.threshold,
                               false);  // the indices are all a tracked pair needs
      ++pair_queries_;
      record(s, p.c, s.t, s.a);
      p.allowance = std::max(allowance(s, p.c.distance), p.rate * s.min_step);
      p.used = 0.0;
    }
    if (clock_) clock_->collision += detail::secondsSince(t0);
  }

  // The last waypoint: the pairs closer than the threshold there.
  void sampleLastWaypoint(Sweep& s) const {
    stateAt(s, s.T - 1, 0.0);
    const auto t0 = std::chrono::steady_clock::now();
    scene_->update(s.model, *data_);
    scene_->contacts(s.threshold, buffer_, std::numeric_limits<double>::infinity(), false);
    ++scene_queries_;
    for (const Contact& c : buffer_) record(s, c, s.T - 1, 0.0);
    if (clock_) clock_->collision += detail::secondsSince(t0);
    flushSegment(s);
  }

  // Motion estimate of every collision geometry on segment t (m): the polyline through its poses at fractions 0,
  // 1/2 and 1, each piece |change of the geometry's centre| + rotation angle x bounding radius (exact for a rigid
  // body that moves along those chords), times kMotionSafety; returns the largest estimate of a pair the scene
  // checks (link-obstacle: one link's, link-link: both links' summed).
  double estimateMotion(const Model& model, const Eigen::MatrixXd& trajectory, int t) const {
    const int n = model.nlinks();
    const Eigen::VectorXd q0 = trajectory.row(t).transpose(), q1 = trajectory.row(t + 1).transpose();
    const auto t0 = std::chrono::steady_clock::now();
    std::fill(motion_.begin(), motion_.end(), 0.0);
    std::fill(relative_motion_.begin(), relative_motion_.end(), 0.0);
    for (auto& P : poses_) P.resize(n);
    for (auto& P : ancestor_inverses_) P.resize(n);
    for (auto& P : relative_poses_) P.resize(relative_.size());
    const Eigen::VectorXd qm = 0.5 * (q0 + q1);
    // the sweep estimates segments in order: the poses at the end of segment t - 1 are those at the start of t
    // (the links', the ancestors' inverses and the relative poses)
    const bool reuse = t == motion_next_segment_;
    if (reuse) {
      std::swap(poses_[0], poses_[2]);
      std::swap(ancestor_inverses_[0], ancestor_inverses_[2]);
      std::swap(relative_poses_[0], relative_poses_[2]);
    }
    for (int i = reuse ? 1 : 0; i < 3; ++i) {
      forwardKinematics(model, *probe_, i == 0 ? q0 : i == 1 ? qm : q1);
      for (int l = 0; l < n; ++l) poses_[i][l] = probe_->link_poses[l];
      for (int c : ancestors_) ancestor_inverses_[i][c] = poses_[i][c].inverse();
      for (size_t r = 0; r < relative_.size(); ++r) {  // link l in the frame of its ancestor c
        const auto [l, c] = relative_[r];
        if (l != c) relative_poses_[i][r] = ancestor_inverses_[i][c] * poses_[i][l];
      }
    }
    motion_next_segment_ = t + 1;
    // displacement of every geometry of link l between two poses: centre change + rotation angle x radius (the
    // angle, one per pair of poses, computed once for all of the link's geometries)
    auto rotationAngle = [](const Eigen::Isometry3d& A, const Eigen::Isometry3d& B) {
      return std::abs(Eigen::AngleAxisd(A.linear().transpose() * B.linear()).angle());
    };
    auto geometryDisplacement = [&](const Eigen::Isometry3d& A, const Eigen::Isometry3d& B, double angle, int k) {
      return (B * centres_[k] - A * centres_[k]).norm() + angle * radii_[k];
    };
    for (int piece = 0; piece < 2; ++piece) {
      for (int l = 0; l < n; ++l) {
        if (geom_offset_[l] == geom_offset_[l + 1]) continue;
        const double angle = rotationAngle(poses_[piece][l], poses_[piece + 1][l]);
        for (int k = geom_offset_[l]; k < geom_offset_[l + 1]; ++k)
          motion_[k] += geometryDisplacement(poses_[piece][l], poses_[piece + 1][l], angle, k);
      }
    }
    for (size_t r = 0; r < relative_.size(); ++r) {  // motion of link l in the frame of its ancestor c
      const auto [l, c] = relative_[r];
      if (l == c) continue;
      // its poses at fractions 0, 1/2 and 1 (relative_poses_)
      for (int piece = 0; piece < 2; ++piece) {
        const Eigen::Isometry3d& A = relative_poses_[static_cast<std::size_t>(piece)][r];
        const Eigen::Isometry3d& B = relative_poses_[static_cast<std::size_t>(piece) + 1][r];
        const double angle = rotationAngle(A, B);
        double m = 0.0;
        for (int k = geom_offset_[l]; k < geom_offset_[l + 1]; ++k)
          m = std::max(m, geometryDisplacement(A, B, angle, k));
        relative_motion_[r] += m;
      }
    }
    for (double& m : relative_motion_) m *= kMotionSafety;
    if (clock_) clock_->kinematics += detail::secondsSince(t0);
    for (double& m : motion_) m *= kMotionSafety;
    for (int l = 0; l < n; ++l) {
      link_motion_[l] = 0.0;
      for (int k = geom_offset_[l]; k < geom_offset_[l + 1]; ++k) link_motion_[l] = std::max(link_motion_[l], motion_[k]);
    }
    double far = 0.0;  // the largest estimate of a pair the scene checks
    for (int l : obstacle_links_) far = std::max(far, link_motion_[l]);
    for (const auto& [a, b] : self_pairs_) far = std::max(far, selfPairMotion(a, b));
    return far;
  }
  double geometryMotion(int link, int geom) const { return motion_[geom_offset_[link] + geom]; }
  // motion estimate of a link-link pair: both links in the frame of their lowest common ancestor
  double selfPairMotion(int a, int b) const {
    auto it = self_pair_rel_.find({a, b});
    if (it == self_pair_rel_.end()) return link_motion_[a] + link_motion_[b];
    return relative_motion_[it->second.first] + relative_motion_[it->second.second];
  }
  static constexpr double kMotionSafety = 1.25;  // margin on the polyline estimate for the path's curvature

  std::shared_ptr<CollisionScene> scene_;
  double resolution_;
  int max_substeps_;
  double lookahead_;
  int chunks_ = 1;
  std::shared_ptr<PlanningClock> clock_;
  std::vector<std::shared_ptr<SceneContactSource>> helpers_;  // the other threads' sources (own scene copies)
  std::chrono::steady_clock::time_point deadline_ = std::chrono::steady_clock::time_point::max();
  mutable std::shared_ptr<Data> data_;
  mutable std::shared_ptr<Data> probe_;
  mutable std::vector<int> geom_offset_;  // first geometry of each link in centres_ / radii_ / motion_
  mutable std::vector<Eigen::Vector3d> centres_;
  mutable std::vector<double> radii_, motion_, link_motion_;
  mutable std::vector<std::pair<int, int>> self_pairs_;  // link pairs the scene checks
  mutable std::vector<int> obstacle_links_;              // links checked against some obstacle
  mutable std::array<std::vector<Eigen::Isometry3d, Eigen::aligned_allocator<Eigen::Isometry3d>>, 3> poses_;
  mutable std::map<std::pair<int, int>, int> relative_index_;            // (link, ancestor) -> relative_ index
  mutable std::vector<std::pair<int, int>> relative_;                    // (link, ancestor)
  mutable std::vector<double> relative_motion_;                          // estimate per relative_ entry
  mutable std::vector<int> ancestors_;                                   // the ancestors c of relative_ (l != c)
  // estimateMotion(): at fractions 0, 1/2, 1 of the segment, the inverse pose of each ancestor (by link index) and
  // the pose of each relative_ entry's link in its ancestor's frame
  mutable std::array<std::vector<Eigen::Isometry3d, Eigen::aligned_allocator<Eigen::Isometry3d>>, 3> ancestor_inverses_;
  mutable std::array<std::vector<Eigen::Isometry3d, Eigen::aligned_allocator<Eigen::Isometry3d>>, 3> relative_poses_;
  mutable std::map<std::pair<int, int>, std::pair<int, int>> self_pair_rel_;  // (a, b) -> relative_ of a, of b
  mutable std::vector<Contact> buffer_;
  mutable Eigen::VectorXd first_q_;             // firstQueryCached(): the state of the cached first query
  mutable std::vector<Contact> first_contacts_;  // its contacts
  mutable double first_query_ = 0.0, first_threshold_ = 0.0;  // its query distance and threshold (m)
  mutable bool first_cached_ = false;
  mutable int motion_next_segment_ = -1;  // estimateMotion(): poses_[2] are the start of this segment of this sweep
  mutable long samples_ = 0, scene_queries_ = 0, pair_queries_ = 0;
};

}  // namespace vkc
