/// @file
/// @brief Initial trajectories for the optimizer (Sec. IV-B of the paper): Stationary, Interpolated, and A*-based
/// (an A* base path on an occupancy grid, the other joints interpolated), and the goal configuration they aim at
/// (whole-chain IK honouring the goal and the closed chain, collision-free).
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <chrono>
#include <limits>
#include <cmath>
#include <functional>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "vkc/collision/collision_scene.hpp"
#include "vkc/kinematics/forward_kinematics.hpp"
#include "vkc/kinematics/inverse_kinematics.hpp"
#include "vkc/planning/base_model.hpp"
#include "vkc/planning/detail/timing.hpp"
#include "vkc/planning/problem.hpp"
#include "vkc/search/occupancy_grid.hpp"
#include "vkc/search/path.hpp"
#include "vkc/search/shapes2d.hpp"

namespace vkc {

/// @brief Stationary initialization: every waypoint equals the start.
/// @param start \f$q_{init}\f$.
/// @param steps T (>= 2).
/// @return T x n trajectory.
inline Eigen::MatrixXd stationaryInitialization(const Eigen::VectorXd& start, int steps) {
  check(steps >= 2, "stationaryInitialization: expected T >= 2, got ", steps);
  return start.transpose().replicate(steps, 1);
}

/// @brief Interpolated initialization: waypoints linearly spaced from the start to a goal configuration.
/// @param start \f$q_{init}\f$.
/// @param goal the goal configuration (same size).
/// @param steps T (>= 2).
/// @return T x n trajectory (first row start, last row goal).
inline Eigen::MatrixXd interpolatedInitialization(const Eigen::VectorXd& start, const Eigen::VectorXd& goal,
                                                  int steps) {
  check(steps >= 2, "interpolatedInitialization: expected T >= 2, got ", steps);
  check(start.size() == goal.size(), "interpolatedInitialization: start has size ", start.size(), ", goal has ",
        goal.size());
  Eigen::MatrixXd traj(steps, start.size());
  for (int t = 0; t < steps; ++t) {
    const double s = static_cast<double>(t) / (steps - 1);
    traj.row(t) = ((1.0 - s) * start + s * goal).transpose();
  }
  return traj;
}

/// @brief Options of the occupancy grid built from a problem's obstacles for A*.
struct GridOptions {
  double resolution = 0.1;        ///< cell side (m): the paper's 10 m / 100 cells
  double footprint_radius = 0.5;  ///< disc radius of the base footprint used to inflate (the authors' 0.5 m)
  double margin = 1.5;            ///< extra extent around start, goal and obstacles (m)
  double z_min = 0.0;             ///< obstacle parts below this height are ignored (m)
  /// Obstacle parts above this height are ignored (m): the robot passes under them. The tucked Husky+UR5e is
  /// 1.1 m high (its forearm), so a table top at 0.75 m blocks it although the base alone would pass under.
  double z_max = 1.1;
};

/// @brief Check every field of GridOptions.
///
/// Rules: resolution finite and in [0.01, 10] m (finer grids over a room cost more than the optimization they
/// initialize; the paper uses 0.1 m); footprint_radius and margin finite and >= 0; z_min and z_max finite with
/// z_min <= z_max.
/// @param options the options.
/// @param prefix prepended to the field name in the message (e.g. "options.grid.").
/// @return empty when valid, else `<prefix><field>: expected ..., got <value>` for the first invalid field.
inline std::string validateGridOptions(const GridOptions& options, const std::string& prefix = "grid.") {
  auto bad = [&](const char* name, double v, const char* expected) {
    return detail::cat(prefix, name, ": expected ", expected, ", got ", v);
  };
  if (!(options.resolution >= 0.01 && options.resolution <= 10.0))
    return bad("resolution", options.resolution, "a cell side in [0.01, 10] m");
  if (!(options.footprint_radius >= 0.0 && std::isfinite(options.footprint_radius)))
    return bad("footprint_radius", options.footprint_radius, "a finite value >= 0");
  if (!(options.margin >= 0.0 && std::isfinite(options.margin))) return bad("margin", options.margin, "a finite value >= 0");
  if (!std::isfinite(options.z_min)) return bad("z_min", options.z_min, "a finite value");
  if (!(std::isfinite(options.z_max) && options.z_max >= options.z_min))
    return bad("z_max", options.z_max, "a finite value >= z_min");
  return {};
}

namespace detail {

inline std::vector<Eigen::Vector2d> convexHull2(std::vector<Eigen::Vector2d> p) {
  std::sort(p.begin(), p.end(), [](const auto& a, const auto& b) { return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y()); });
  if (p.size() < 3) return p;
  auto cross = [](const Eigen::Vector2d& o, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    return (a - o).x() * (b - o).y() - (a - o).y() * (b - o).x();
  };
  std::vector<Eigen::Vector2d> h(2 * p.size());
  std::size_t k = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    while (k >= 2 && cross(h[k - 2], h[k - 1], p[i]) <= 0) --k;
    h[k++] = p[i];
  }
  for (std::size_t i = p.size() - 1, t = k + 1; i > 0; --i) {
    while (k >= t && cross(h[k - 2], h[k - 1], p[i - 1]) <= 0) --k;
    h[k++] = p[i - 1];
  }
  h.resize(k - 1);
  return h;
}

/// Top-down footprint of a geometry at a world pose, if its height range meets [z_min, z_max].
inline bool footprint2(const Geometry& g, const Eigen::Isometry3d& T_world_frame, double z_min, double z_max,
                       Shape2& out) {
  const Eigen::Isometry3d T = T_world_frame * g.origin;
  const Shape& s = g.shape;
  std::vector<Eigen::Vector3d> pts;
  if (s.type == ShapeType::Box) {
    for (int i = 0; i < 8; ++i)
      pts.push_back(T * Eigen::Vector3d((i & 1 ? 0.5 : -0.5) * s.size.x(), (i & 2 ? 0.5 : -0.5) * s.size.y(),
                                        (i & 4 ? 0.5 : -0.5) * s.size.z()));
  } else if (s.type == ShapeType::Mesh) {
    for (const auto& v : s.mesh->vertices) pts.push_back(T * v);
  } else {
    const double half = s.type == ShapeType::Sphere ? 0.0 : 0.5 * s.length;
    const Eigen::Vector3d a = T * Eigen::Vector3d(0, 0, -half), b = T * Eigen::Vector3d(0, 0, half);
    const double zlo = std::min(a.z(), b.z()) - s.radius, zhi = std::max(a.z(), b.z()) + s.radius;
    if (zhi < z_min || zlo > z_max) return false;
    if ((a - b).head<2>().norm() < 1e-6) {
      out = Disc2{a.head<2>(), s.radius};
      return true;
    }
    for (const Eigen::Vector3d& c : {a, b})
      for (int k = 0; k < 8; ++k) {
        const double ang = k * M_PI / 4;
        pts.push_back(c + s.radius / std::cos(M_PI / 8) * Eigen::Vector3d(std::cos(ang), std::sin(ang), 0));
      }
  }
  double zlo = 1e300, zhi = -1e300;
  for (const auto& p : pts) zlo = std::min(zlo, p.z()), zhi = std::max(zhi, p.z());
  if (zhi < z_min || zlo > z_max) return false;
  std::vector<Eigen::Vector2d> p2;
  for (const auto& p : pts) p2.push_back(p.head<2>());
  ConvexPolygon2 poly{convexHull2(p2)};
  if (poly.vertices.size() < 3) return false;
  out = poly;
  return true;
}

}  // namespace detail

/// @brief The (non-inflated) occupancy grid of a problem's static obstacles, seen from above.
///
/// The grid covers the given points and every obstacle footprint (up to 50 m beyond the points), plus the margin.
/// @param problem the problem (its obstacles).
/// @param around points the grid must cover (start and goal base positions).
/// @param options resolution, margin, height band.
/// @return the grid with every obstacle part inside the height band rasterized.
inline OccupancyGrid obstacleGrid(const PlanningProblem& problem, const std::vector<Eigen::Vector2d>& around,
                                  const GridOptions& options = {}) {
  std::vector<Shape2> shapes;
  Eigen::Vector2d lo = Eigen::Vector2d::Constant(1e300), hi = Eigen::Vector2d::Constant(-1e300);
  for (const auto& p : around) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  for (const StaticObstacle& o : problem.obstacles)
    for (const Geometry& g : o.geometries) {
      Shape2 s;
      if (!detail::footprint2(g, o.pose, options.z_min, options.z_max, s)) continue;
      shapes.push_back(s);
    }
  // cover the obstacles too (clipped to 50 m around the points): a detour may leave the start-goal box, e.g.
  // through a gap beside a long wall
  const Eigen::Vector2d clip_lo = lo.array() - 50.0, clip_hi = hi.array() + 50.0;
  for (const Shape2& s : shapes) {
    Eigen::Vector2d slo, shi;
    detail::shapeBounds(s, slo, shi);
    lo = lo.cwiseMin(slo.cwiseMax(clip_lo));
    hi = hi.cwiseMax(shi.cwiseMin(clip_hi));
  }
  lo.array() -= options.margin;
  hi.array() += options.margin;
  OccupancyGrid grid(lo, hi, options.resolution);
  for (const auto& s : shapes) rasterize(grid, s);
  return grid;
}

/// @brief Result of the A*-based initialization.
struct AStarInitResult {
  bool found = false;          ///< whether A* found a base path
  std::string reason;          ///< why not (names the start or goal cell)
  Eigen::MatrixXd trajectory;  ///< T x n initial trajectory (interpolated when no path was found)
  std::vector<Eigen::Vector2d> base_path;  ///< the shortcut A* path (world x, y)
  double time = 0.0;           ///< seconds spent in grid building and A*
};

/// @brief A*-based initialization (Sec. IV-B): A* base path on the inflated grid from the start's base position
/// to the goal configuration's (if the start or goal lies in the inflated zone, or the inflation closes every
/// path, e.g. through a doorway narrower than the footprint's diameter: with half the footprint radius, then with
/// none), shortcut and resampled to T waypoints; base yaw, arm and object joints
/// interpolated linearly (yaw optionally following the path heading in the middle of the path).
/// @param problem the problem (base joint names, obstacles).
/// @param goal the goal configuration (e.g. from goalConfiguration()).
/// @param steps T.
/// @param options grid options.
/// @param follow_heading blend the base yaw toward the path heading in the middle of the path.
/// @return the trajectory, the base path and whether A* found a path.
inline AStarInitResult astarInitialization(const PlanningProblem& problem, const Eigen::VectorXd& goal, int steps,
                                           const GridOptions& options = {}, bool follow_heading = false) {
  const auto t0 = std::chrono::steady_clock::now();
  AStarInitResult res;
  res.trajectory = interpolatedInitialization(problem.start, goal, steps);
  const Model& m = problem.model;
  check(problem.base_joints.size() == 3 && m.hasJoint(problem.base_joints[0]) && m.hasJoint(problem.base_joints[1]) &&
            m.hasJoint(problem.base_joints[2]),
        "astarInitialization: the chain has no virtual base joints (x, y, yaw) named in problem.base_joints");
  const int ix = m.qIndex(problem.base_joints[0]), iy = m.qIndex(problem.base_joints[1]),
            iyaw = m.qIndex(problem.base_joints[2]);
  const Eigen::Vector2d s(problem.start[ix], problem.start[iy]), g(goal[ix], goal[iy]);
  const OccupancyGrid grid = obstacleGrid(problem, {s, g}, options);
  // A base that starts or ends close to a wall (a robot at a door) sits in the inflated zone, and a doorway
  // narrower than the inflated disc (0.754 m < 2 x 0.5 m) is closed on the grid: retry with a smaller footprint
  // (the path only initializes the optimizer, which keeps the true geometry collision-free).
  OccupancyGrid inflated = inflate(grid, options.footprint_radius);
  GridPathResult path = planGridPath(inflated, s, g, GridPathOptions{});
  for (double f : {0.5, 0.0}) {
    if (path.status != GridPathStatus::StartOccupied && path.status != GridPathStatus::GoalOccupied &&
        path.status != GridPathStatus::NoPath)
      break;
    inflated = f > 0 ? inflate(grid, f * options.footprint_radius) : grid;
    path = planGridPath(inflated, s, g, GridPathOptions{});
  }
  if (path.status != GridPathStatus::Found) {
    res.reason = std::string("A* base path: ") + toString(path.status) + ": " + path.reason;
    res.time = detail::secondsSince(t0);
    return res;
  }
  res.found = true;
  res.base_path = shortcutPath(inflated, path.path);
  const Eigen::MatrixXd xyyaw = resamplePath(res.base_path, steps, problem.start[iyaw]);
  for (int t = 0; t < steps; ++t) {
    res.trajectory(t, ix) = xyyaw(t, 0);
    res.trajectory(t, iy) = xyyaw(t, 1);
    if (follow_heading) {
      const double sfrac = static_cast<double>(t) / (steps - 1);
      const double lin = (1 - sfrac) * problem.start[iyaw] + sfrac * goal[iyaw];
      const double w = std::sin(M_PI * sfrac);  // 0 at both ends, 1 in the middle
      double h = xyyaw(t, 2);
      while (h - lin > M_PI) h -= 2 * M_PI;
      while (h - lin < -M_PI) h += 2 * M_PI;
      res.trajectory(t, iyaw) = (1 - w) * lin + w * h;
    }
  }
  res.time = detail::secondsSince(t0);
  return res;
}

namespace detail {

/// One piece of a differential-drive motion: a straight drive at a fixed heading, a turn in place, or (radius > 0)
/// a circular arc about `center` from `from` to `to` whose heading turns from `yaw_from` to `yaw_to`.
struct DrivePiece {
  Eigen::Vector2d from, to;  ///< positions at the piece's ends (equal for a turn)
  double yaw_from, yaw_to;   ///< headings at its ends (equal for a drive)
  double duration;           ///< steps it needs at the step limits (> 0)
  Eigen::Vector2d center = Eigen::Vector2d::Zero();  ///< centre of an arc
  double radius = 0.0;       ///< radius of an arc (m; 0: a straight drive or a turn in place)
};

/// The pose at fraction f in [0, 1] of a piece: linear in position and yaw along a drive or a turn, along the
/// circle of an arc (the heading then stays tangent to it, so every chord of the arc has zero lateral slip).
inline Eigen::Vector3d drivePieceAt(const DrivePiece& p, double f) {
  const double yaw = (1.0 - f) * p.yaw_from + f * p.yaw_to;
  if (p.radius > 0.0) {
    const Eigen::Vector2d a = p.from - p.center;
    const double phi = std::atan2(a.y(), a.x()) + f * (p.yaw_to - p.yaw_from);
    return {p.center.x() + p.radius * std::cos(phi), p.center.y() + p.radius * std::sin(phi), yaw};
  }
  const Eigen::Vector2d xy = (1.0 - f) * p.from + f * p.to;
  return {xy.x(), xy.y(), yaw};
}

/// The tangent length r tan(|a| / 2) of the fillet of radius `r` at every inner corner of `pts` (index 1..k-1 of
/// k + 1 points; 0 at the ends and where no fillet fits): a corner gets one when both segments are driven in the
/// same direction (forward or backward, by `heads`), it turns by less than 170 degrees, and the tangent length is
/// at most half of each of its two segments.
inline std::vector<double> filletLengths(const std::vector<Eigen::Vector2d>& pts, const std::vector<double>& heads,
                                         double r) {
  const int k = static_cast<int>(pts.size()) - 1;
  std::vector<double> L(pts.size(), 0.0);
  if (!(r > 0.0)) return L;
  for (int i = 1; i < k; ++i) {
    const Eigen::Vector2d a = pts[i] - pts[i - 1], b = pts[i + 1] - pts[i];
    const Eigen::Vector2d ha(std::cos(heads[i - 1]), std::sin(heads[i - 1])), hb(std::cos(heads[i]), std::sin(heads[i]));
    if ((a.dot(ha) >= 0.0) != (b.dot(hb) >= 0.0)) continue;  // a cusp: forward to backward or back
    const double turn = std::abs(heads[i] - heads[i - 1]);
    if (turn < 1e-9 || turn > 170.0 * M_PI / 180.0) continue;
    const double l = r * std::tan(0.5 * turn);
    if (l <= 0.5 * a.norm() && l <= 0.5 * b.norm()) L[i] = l;
  }
  return L;
}

/// The heading h of driving along direction `phi` (forward) or `phi + pi` (backward), as the representative
/// h + 2 pi k within [lo, hi] nearest `yaw`; NaN if none lies within the limits.
inline double driveHeading(double phi, double yaw, double lo, double hi) {
  double h = phi + 2.0 * M_PI * std::round((yaw - phi) / (2.0 * M_PI));
  double best = std::numeric_limits<double>::quiet_NaN();
  for (double c : {h, h - 2.0 * M_PI, h + 2.0 * M_PI})
    if (c >= lo - 1e-12 && c <= hi + 1e-12 && !(std::abs(c - yaw) >= std::abs(best - yaw))) best = c;
  return best;
}

/// The headings of driving the segments of `path` (forward or backward, whichever needs the least total turning
/// from `yaw0` through the segments to `goal_yaw`; backward only if `backward`), by dynamic programming over the
/// two directions per segment. A segment with no admissible heading keeps the previous one.
inline std::vector<double> driveHeadings(const std::vector<Eigen::Vector2d>& path, double yaw0, double goal_yaw,
                                         bool backward, double lo, double hi) {
  const int k = static_cast<int>(path.size()) - 1;
  std::vector<std::array<double, 2>> head(k), cost(k);
  std::vector<std::array<int, 2>> from(k);
  const double inf = std::numeric_limits<double>::infinity();
  for (int i = 0; i < k; ++i) {
    const Eigen::Vector2d d = path[i + 1] - path[i];
    const double phi = std::atan2(d.y(), d.x());
    for (int c = 0; c < 2; ++c) {
      cost[i][c] = inf;
      head[i][c] = std::numeric_limits<double>::quiet_NaN();
      from[i][c] = 0;
      if (c == 1 && !backward) continue;
      for (int p = 0; p < (i == 0 ? 1 : 2); ++p) {
        const double prev = i == 0 ? yaw0 : head[i - 1][p];
        const double prev_cost = i == 0 ? 0.0 : cost[i - 1][p];
        if (!std::isfinite(prev_cost)) continue;
        const double h = driveHeading(phi + c * M_PI, prev, lo, hi);
        if (std::isnan(h)) continue;
        const double total = prev_cost + std::abs(h - prev) + (c == 1 ? 1e-9 : 0.0);  // ties: forward
        if (total < cost[i][c]) cost[i][c] = total, head[i][c] = h, from[i][c] = p;
      }
    }
  }
  std::vector<double> out(k, yaw0);
  if (k == 0) return out;
  int c = 0;
  double best = inf;
  for (int e = 0; e < 2; ++e)
    if (std::isfinite(cost[k - 1][e]) && cost[k - 1][e] + std::abs(goal_yaw - head[k - 1][e]) < best)
      best = cost[k - 1][e] + std::abs(goal_yaw - head[k - 1][e]), c = e;
  if (!std::isfinite(best)) return out;  // no admissible heading: keep the start's (the optimizer turns)
  for (int i = k - 1; i >= 0; --i) {
    out[i] = head[i][c];
    c = from[i][c];
  }
  return out;
}

/// Integer step counts (each >= 1, sum `steps`) for pieces of the given durations, proportional to them (largest
/// remainders); requires steps >= durations.size().
inline std::vector<int> allocateSteps(const std::vector<double>& durations, int steps) {
  const int k = static_cast<int>(durations.size());
  double total = 0.0;
  for (double d : durations) total += d;
  std::vector<int> n(k, 1);
  std::vector<double> rem(k, 0.0);
  int used = k;
  for (int i = 0; i < k; ++i) {
    const double share = (steps - k) * durations[i] / total;
    n[i] += static_cast<int>(std::floor(share));
    rem[i] = share - std::floor(share);
    used += n[i] - 1;
  }
  while (used < steps) {
    const int i = static_cast<int>(std::max_element(rem.begin(), rem.end()) - rem.begin());
    ++n[i], ++used, rem[i] = -1.0;
  }
  return n;
}

}  // namespace detail

/// @brief A differential-drive base motion along a polyline (BaseModel::DifferentialDrive, base_model.hpp): turn
/// in place to the first segment's heading, drive it straight, turn in place at every corner, drive on, and turn in
/// place to the goal yaw at the end; every segment is driven forward or backward (if `base.max_backward_step` > 0),
/// whichever turns least overall, with headings inside the yaw limits [yaw_lower, yaw_upper].
///
/// The pieces get whole steps in proportion to the steps they need at the limits (a drive of length L needs
/// L / min(step_limit, forward or backward limit), a turn of angle a needs a / min(step_limit, max_yaw_step)), so
/// every step lies inside one piece and has no lateral slip (\f$s_t = 0\f$). With more pieces than steps the motion
/// is sampled uniformly in that time instead (steps across a corner then slip). With `base.min_turning_radius`
/// r > 0, a corner between two segments driven in the same direction becomes the circular arc of radius r tangent
/// to both (its tangent length r tan(a / 2) for a turn by a, if that is at most half of each segment): the heading
/// stays tangent to the arc, so its steps have no slip either and turn with radius exactly r. The turns at the
/// start and the end, at a cusp (forward to backward), and at a corner too sharp for its segments stay turns in
/// place (the optimizer has to widen them; a Reeds-Shepp connection would not).
/// @param path the base path (world x, y); its first point is replaced by the start's, its last is the goal's (a
///   path of one point: the straight drive from the start to it).
/// @param start the start pose (x, y, yaw).
/// @param goal_yaw the yaw at the end.
/// @param steps T (>= 2).
/// @param base the base model's limits.
/// @param step_limit the per-step velocity limit of every joint (Eq. (5), \f$\xi_{vel}\f$; > 0).
/// @param yaw_lower lower yaw limit (rad).
/// @param yaw_upper upper yaw limit (rad).
/// @return T x 3 poses (x, y, yaw); row 0 is `start`, the last row is (path's end, goal_yaw).
/// @throws vkc::InvalidArgument for T < 2, an empty path, step_limit <= 0 or invalid base options.
inline Eigen::MatrixXd driveAlongPath(std::vector<Eigen::Vector2d> path, const Eigen::Vector3d& start,
                                      double goal_yaw, int steps, const BaseModelOptions& base, double step_limit,
                                      double yaw_lower, double yaw_upper) {
  check(steps >= 2, "driveAlongPath: expected T >= 2, got ", steps);
  check(!path.empty(), "driveAlongPath: expected a path with at least one point, got none");
  check(step_limit > 0.0, "driveAlongPath: expected step_limit > 0, got ", step_limit);
  if (std::string e = validateBaseModelOptions(base); !e.empty()) throw InvalidArgument("driveAlongPath: " + e);
  if (path.size() == 1) path.insert(path.begin(), start.head<2>());
  path.front() = start.head<2>();
  std::vector<Eigen::Vector2d> pts{path.front()};
  for (const Eigen::Vector2d& p : path)
    if ((p - pts.back()).norm() > 1e-9) pts.push_back(p);
  if (pts.size() > 1 && (path.back() - pts.back()).norm() <= 1e-9) pts.back() = path.back();
  const bool backward = base.max_backward_step > 0.0;
  const std::vector<double> heads = detail::driveHeadings(pts, start.z(), goal_yaw, backward, yaw_lower, yaw_upper);
  const double turn_rate = std::min(step_limit, base.max_yaw_step);
  const std::vector<double> fillet = detail::filletLengths(pts, heads, base.min_turning_radius);
  std::vector<detail::DrivePiece> pieces;
  double yaw = start.z();
  auto turn = [&](const Eigen::Vector2d& at, double to) {
    if (std::abs(to - yaw) > 1e-9) pieces.push_back({at, at, yaw, to, std::abs(to - yaw) / turn_rate});
    yaw = to;
  };
  auto rateOf = [&](bool fwd) { return std::max(std::min(step_limit, fwd ? base.max_forward_step : base.max_backward_step), 1e-9); };
  for (std::size_t i = 0; i + 1 < pts.size(); ++i) {
    const Eigen::Vector2d d = pts[i + 1] - pts[i], u = d.normalized();
    const bool fwd = d.dot(Eigen::Vector2d(std::cos(heads[i]), std::sin(heads[i]))) >= 0.0;
    if (fillet[i] > 0.0) {  // the arc of radius min_turning_radius tangent to both segments
      const Eigen::Vector2d u0 = (pts[i] - pts[i - 1]).normalized(), from = pts[i] - fillet[i] * u0;
      const double left = u0.x() * u.y() - u0.y() * u.x() > 0.0 ? 1.0 : -1.0;
      const double r = base.min_turning_radius, sweep = heads[i] - yaw;
      detail::DrivePiece arc{from, pts[i] + fillet[i] * u, yaw, heads[i],
                             std::max(r * std::abs(sweep) / rateOf(fwd), std::abs(sweep) / turn_rate)};
      arc.center = from + left * r * Eigen::Vector2d(-u0.y(), u0.x());
      arc.radius = r;
      pieces.push_back(arc);
      yaw = heads[i];
    } else {
      turn(pts[i], heads[i]);
    }
    const Eigen::Vector2d a = pts[i] + fillet[i] * u, b = pts[i + 1] - fillet[i + 1] * u;
    if ((b - a).norm() > 1e-9) pieces.push_back({a, b, yaw, yaw, (b - a).norm() / rateOf(fwd)});
  }
  turn(pts.back(), goal_yaw);
  Eigen::MatrixXd out(steps, 3);
  out.row(0) = start.transpose();
  if (pieces.empty()) {
    for (int t = 1; t < steps; ++t) out.row(t) << pts.back().x(), pts.back().y(), goal_yaw;
    return out;
  }
  auto poseAt = [](const detail::DrivePiece& p, double f) { return detail::drivePieceAt(p, f); };
  std::vector<double> durations;
  for (const auto& p : pieces) durations.push_back(p.duration);
  if (static_cast<int>(pieces.size()) <= steps - 1) {  // whole steps per piece: no step crosses a corner
    const std::vector<int> n = detail::allocateSteps(durations, steps - 1);
    int t = 0;
    for (std::size_t i = 0; i < pieces.size(); ++i)
      for (int k = 1; k <= n[i]; ++k) out.row(++t) = poseAt(pieces[i], static_cast<double>(k) / n[i]).transpose();
  } else {  // uniform in time over all pieces
    double total = 0.0;
    for (double d : durations) total += d;
    for (int t = 1; t < steps; ++t) {
      double tau = total * t / (steps - 1.0);
      std::size_t i = 0;
      while (i + 1 < pieces.size() && tau > durations[i]) tau -= durations[i++];
      out.row(t) = poseAt(pieces[i], std::clamp(tau / durations[i], 0.0, 1.0)).transpose();
    }
  }
  out(steps - 1, 2) = goal_yaw;
  return out;
}

/// @brief A smooth differential-drive connection of two base poses (the "yaw along the path" initialization): the
/// cubic Hermite curve from the start's to the goal's position whose end tangents are the two headings (scaled by
/// the distance), driven forward (its heading is the curve's tangent) or backward (the tangent + pi), whichever is
/// shorter and stays within the yaw limits without a loop; sampled at T equally spaced curve parameters, the yaw
/// being the (continuous) heading of the tangent there.
///
/// Each step then moves along its chord with a heading close to the chord's direction, so the lateral slip of a
/// step is small (third order in the step), not zero: it is an initialization for the no-side-slip rows of
/// LateralSlipTerm, which the optimizer meets exactly.
/// @param start the start pose (x, y, yaw).
/// @param goal the goal pose (x, y, yaw).
/// @param steps T (>= 2).
/// @param backward whether driving backward is allowed.
/// @param yaw_lower lower yaw limit (rad).
/// @param yaw_upper upper yaw limit (rad).
/// @param out T x 3 poses; row 0 is `start`, the last row `goal`.
/// @return false (`out` untouched) if neither direction gives a curve without a loop inside the yaw limits, or the
///   two positions coincide (a turn in place, not a drive).
inline bool smoothDrive(const Eigen::Vector3d& start, const Eigen::Vector3d& goal, int steps, bool backward,
                        double yaw_lower, double yaw_upper, Eigen::MatrixXd& out) {
  check(steps >= 2, "smoothDrive: expected T >= 2, got ", steps);
  const Eigen::Vector2d p0 = start.head<2>(), p1 = goal.head<2>();
  const double k = (p1 - p0).norm();
  if (!(k > 1e-6)) return false;
  double best_len = std::numeric_limits<double>::infinity();
  for (double sigma : {1.0, -1.0}) {
    if (sigma < 0 && !backward) continue;
    const Eigen::Vector2d m0 = sigma * k * Eigen::Vector2d(std::cos(start.z()), std::sin(start.z()));
    const Eigen::Vector2d m1 = sigma * k * Eigen::Vector2d(std::cos(goal.z()), std::sin(goal.z()));
    Eigen::MatrixXd c(steps, 3);
    double len = 0.0, yaw = start.z();
    bool ok = true;
    for (int t = 0; t < steps && ok; ++t) {
      const double u = static_cast<double>(t) / (steps - 1), u2 = u * u, u3 = u2 * u;
      const Eigen::Vector2d p = (2 * u3 - 3 * u2 + 1) * p0 + (u3 - 2 * u2 + u) * m0 + (-2 * u3 + 3 * u2) * p1 +
                                (u3 - u2) * m1;
      const Eigen::Vector2d d = (6 * u2 - 6 * u) * p0 + (3 * u2 - 4 * u + 1) * m0 + (-6 * u2 + 6 * u) * p1 +
                                (3 * u2 - 2 * u) * m1;
      if (t > 0) {
        len += (p - c.row(t - 1).head<2>().transpose()).norm();
        if (d.norm() > 1e-9) {
          const double h = std::atan2(sigma * d.y(), sigma * d.x());
          yaw = h + 2.0 * M_PI * std::round((yaw - h) / (2.0 * M_PI));  // continuous
        }
      }
      c.row(t) << p.x(), p.y(), yaw;
      ok = yaw >= yaw_lower - 1e-9 && yaw <= yaw_upper + 1e-9;
    }
    // the continuous heading must end at the goal's yaw itself (else the curve loops)
    if (!ok || std::abs(c(steps - 1, 2) - goal.z()) > 1e-6 || !(len < best_len)) continue;
    best_len = len;
    c(steps - 1, 2) = goal.z();
    out = c;
  }
  return std::isfinite(best_len);
}

/// @brief Make the base columns of an initial trajectory a differential-drive motion along `path` from the
/// trajectory's first row to its last row's base pose; the other columns are kept. Along a path with corners the
/// base turns in place at its ends and drives the corners (driveAlongPath()) as the smoothest of: turns in place
/// (arcs of `base.min_turning_radius` if > 0), arcs of radius 0.5 m, arcs of radius 1 m (where the segments are
/// long enough; arcs have no slip and need no stop; radii below `min_turning_radius` are not tried). A path without
/// a corner (two points, or none: the straight line is free) is connected by the smoothest of: turn, drive
/// straight, turn; the smooth connection of smoothDrive(); drive along the start's heading line to where it meets
/// the goal's, turn there and drive along the goal's (what a base holding a door handle does: little turning).
/// "Smoothest": the least smoothness cost of Eq. (1) over the base columns with unit weights (sum of the squared
/// steps and squared second differences of x, y and yaw), what the optimizer then minimizes: a start closer to its
/// optimum needs fewer SCO iterations to round off the turns.
/// @param problem the problem (base joint names, yaw limits).
/// @param path the base path (e.g. AStarInitResult::base_path; {start, goal} for a straight drive).
/// @param base the base model's limits.
/// @param step_limit the per-step velocity limit \f$\xi_{vel}\f$ of Eq. (5).
/// @param trajectory T x n initial trajectory, changed in place.
/// @throws vkc::InvalidArgument if the chain lacks the base joints of `problem.base_joints`.
inline void driveInitialization(const PlanningProblem& problem, const std::vector<Eigen::Vector2d>& path,
                                const BaseModelOptions& base, double step_limit, Eigen::MatrixXd& trajectory) {
  const Model& m = problem.model;
  check(problem.base_joints.size() == 3 && m.hasJoint(problem.base_joints[0]) && m.hasJoint(problem.base_joints[1]) &&
            m.hasJoint(problem.base_joints[2]),
        "driveInitialization: the chain has no virtual base joints (x, y, yaw) named in problem.base_joints");
  check(trajectory.cols() == m.nq() && trajectory.rows() >= 2, "driveInitialization: trajectory is ",
        trajectory.rows(), " x ", trajectory.cols(), ", expected T x ", m.nq(), " with T >= 2");
  const int ix = m.qIndex(problem.base_joints[0]), iy = m.qIndex(problem.base_joints[1]),
            iyaw = m.qIndex(problem.base_joints[2]);
  const int T = static_cast<int>(trajectory.rows());
  std::vector<Eigen::Vector2d> p = path;
  const Eigen::Vector2d goal(trajectory(T - 1, ix), trajectory(T - 1, iy));
  if (p.empty()) p.push_back(goal);
  if ((p.back() - goal).norm() > 1e-9) p.push_back(goal);
  const Eigen::Vector3d from(trajectory(0, ix), trajectory(0, iy), trajectory(0, iyaw));
  const double lo = m.lowerLimits()[iyaw], hi = m.upperLimits()[iyaw], goal_yaw = trajectory(T - 1, iyaw);
  Eigen::MatrixXd drive = driveAlongPath(p, from, goal_yaw, T, base, step_limit, lo, hi);
  // the smoothness of Eq. (1) over the base columns with unit weights: squared steps and second differences
  auto cost = [](const Eigen::MatrixXd& d) {
    double c = 0.0;
    for (int t = 0; t + 1 < d.rows(); ++t) c += (d.row(t + 1) - d.row(t)).squaredNorm();
    for (int t = 1; t + 1 < d.rows(); ++t) c += (d.row(t + 1) - 2 * d.row(t) + d.row(t - 1)).squaredNorm();
    return c;
  };
  if (p.size() > 2) {  // corners: arcs of radius 0.5 m or 1 m where they fit, if smoother
    double best = cost(drive);
    for (double r : {0.5, 1.0}) {
      if (r <= base.min_turning_radius) continue;
      BaseModelOptions wide = base;
      wide.min_turning_radius = r;
      Eigen::MatrixXd c = driveAlongPath(p, from, goal_yaw, T, wide, step_limit, lo, hi);
      if (cost(c) < best - 1e-9) best = cost(c), drive = c;
    }
  } else {  // no corner: the smoothest of three connections of the two poses
    double best = cost(drive);
    Eigen::MatrixXd c;
    if (smoothDrive(from, {goal.x(), goal.y(), goal_yaw}, T, base.max_backward_step > 0.0, lo, hi, c) &&
        cost(c) < best)
      best = cost(c), drive = c;
    // drive along the start's heading line to where it meets the goal's, turn there, drive along the goal's
    const Eigen::Vector2d h0(std::cos(from.z()), std::sin(from.z())), h1(std::cos(goal_yaw), std::sin(goal_yaw));
    const Eigen::Vector2d d = goal - from.head<2>();
    const double det = h0.x() * (-h1.y()) - h0.y() * (-h1.x());  // [h0, -h1] (a, b) = d
    if (std::abs(det) > 1e-3) {
      const double a = (d.x() * (-h1.y()) - d.y() * (-h1.x())) / det;
      const Eigen::Vector2d corner = from.head<2>() + a * h0;
      if ((corner - from.head<2>()).norm() + (goal - corner).norm() <= 3.0 * d.norm() + 1e-9) {
        c = driveAlongPath({from.head<2>(), corner, goal}, from, goal_yaw, T, base, step_limit, lo, hi);
        if (cost(c) < best) best = cost(c), drive = c;
      }
    }
  }
  trajectory.col(ix) = drive.col(0);
  trajectory.col(iy) = drive.col(1);
  trajectory.col(iyaw) = drive.col(2);
}

/// @brief Options of goalConfiguration().
struct GoalIkOptions {
  int max_attempts = 60;          ///< seeded IK attempts (the authors: up to 100 random seeds)
  int keep_solutions = 3;         ///< stop after this many collision-free solutions; the nearest is returned
  double base_radius = 1.5;       ///< base x, y seeds are drawn within this radius of the start / the target (m)
  double arm_noise = 0.6;         ///< std. dev. of arm-joint seed noise (rad)
  double tolerance = 1e-4;        ///< IK tolerance (weighted pose error norm)
  /// Iterations of each seeded IK attempt (IkOptions::max_iterations). Fewer make a search whose seeds mostly fail
  /// cheaper (an attempt that converges needs far fewer), at the risk of losing the solutions of slow ones.
  int ik_iterations = 150;
  double penetration_tolerance = 0.0;  ///< a solution with deeper penetration than this is rejected (m)
  /// A solution must keep at least this distance to everything it may collide with (m; 0: touching is enough).
  /// Set it to the planner's \f$d_{safe}\f$ (Eqs. (6), (7)) so that a stage ends, and the next one starts, where
  /// the collision constraint can hold: a goal configuration closer than \f$d_{safe}\f$ to a table leaves the
  /// optimizer a constant violation it can only trade against the other constraints. Only used when positive.
  double clearance = 0.0;
  /// Extra attempts made only when the `max_attempts` seeds above gave no collision-free solution: the base seeded
  /// on a ring of radius [0.45, 1.05] m around the target, facing it, or turned by +-pi/2 so the arm reaches to the
  /// side, the arm at the start's values plus noise; every other one is solved with the base held at the seed
  /// (the arm alone reaches the goal). The start- and target-centred seeds rarely land in a narrow free region
  /// beside a handle (a rack beside an open dishwasher door), and whole-chain IK from any seed tends to pull the
  /// base under a low table to reach an object on it; these seeds do not. 0 disables them.
  int facing_attempts = 60;
  unsigned int seed = 1;          ///< seed of the std::mt19937 drawing the seeds
  /// Seeds the caller knows to be good (full configurations of nq entries; the goal joints are set to their goal
  /// values in each), solved in order before the drawn ones. A task layer puts here what it knows of the goal: the
  /// arm in another branch of the closed-form IK (urIkSolutions()), the base on the start's side of a wall. They are
  /// deterministic, so they are tried only with `try_unperturbed_seed` (the planner's first attempt; its retries
  /// draw new seeds). Empty (the default): none.
  std::vector<Eigen::VectorXd> seeds;
  /// Seeds solved like `seeds` (and only with `try_unperturbed_seed`), but after the drawn ones and only when those
  /// gave fewer than `keep_solutions` collision-free solutions; theirs join the others. For goals the drawn seeds
  /// rarely reach where the caller knows a family of solutions (the planner's act on a closed chain with the base
  /// following the object, PlannerOptions::act_follow_seeds). Empty (the default): none.
  std::vector<Eigen::VectorXd> fallback_seeds;
  /// More fallback seeds, made only when they are tried: called at most once per goalConfiguration() call, when
  /// `fallback_seeds` are tried (same conditions, also when `fallback_seeds` is empty), and its seeds are solved
  /// after those. For seeds that cost time to make and are rarely needed (the planner's act follow seeds: a
  /// closed-form IK and collision checks at each base placement). Empty (the default): none.
  std::function<std::vector<Eigen::VectorXd>()> fallback_seed_source;
  /// Ranks the collision-free solutions: the one with the least score is returned instead of the one nearest the
  /// start (for example the arm's clearance from a door jamb over the swing that follows). Empty (the default):
  /// the nearest.
  std::function<double(const Eigen::VectorXd&)> score;
  /// A bounded form of `score`, used instead of it when set: `score_below(q, below)` is q's score when that is less
  /// than `below`, else any value >= `below` (a lower bound of it, for a score whose work can stop once it cannot
  /// win). The solutions are scored in turn, each bounded by the least score so far, and the first of the least is
  /// returned, as with `score`. Empty (the default): `score`.
  std::function<double(const Eigen::VectorXd&, double)> score_below;
  /// Other configurations that meet the same goal as a found solution, e.g. the arm in the other branches of the
  /// closed-form IK (solveUrIk()) with the base where the solution put it: called with every collision-free
  /// solution (nq entries) once the search has ended; each variant with nq finite entries inside the joint limits
  /// that is collision-free joins the solutions (a variant of a facing solution keeps its base, so it faces too),
  /// unchecked against the goal, before the one returned is picked (by `score`, or the nearest). Lets `score`
  /// choose among arm branches that random seeds rarely reach (the other shoulder root of a UR arm). Empty (the
  /// default): none.
  std::function<std::vector<Eigen::VectorXd>(const Eigen::VectorXd&)> variants;
  /// Prefer goal placements that a differential-drive base (BaseModel::DifferentialDrive) reaches and leaves well.
/// For a pose-goal target (a reach; not a closed chain): look first for a base placement that faces the target,
  /// i.e. whose heading (the base link's x axis, the yaw joint) points at the target's position within
  /// `facing_tolerance`. A differential-drive base (BaseModel::DifferentialDrive) needs it: the stage after a reach
  /// pushes or pulls the object along the base's heading (through a doorway, or backing up with a drawer), which it
  /// can only drive forward or backward, while a base left side-on to the handle has to back up and turn while it
  /// holds it. The first `max_attempts` seeds are then on a ring around the target, facing it (every other one
  /// solved with the base held there); the nearest facing solution is returned, and only when none is found the
  /// ordinary search below runs. For a closed chain (an act on the VKC: the base holds the handle): the ordinary
  /// search, keeping first the placements that lie on a straight drive from the start (the start's heading and the
  /// placement's both within `facing_tolerance` of the line between their positions, forward or backward), the
  /// others only when there is none (plan() with a differential-drive base then ranks those placements by the
  /// initial trajectory toward each, initialTrajectoryDefect(), added to `score`). Off (the default): the ordinary
  /// search only.
  bool face_target = false;
  /// Largest angle between the base heading and the bearing of the target that counts as facing (rad, in
  /// (0, pi]; used with `face_target`).
  double facing_tolerance = 0.5;
  /// Also try the unperturbed seed (the start with the goal joints set) first. The planner's retries turn this off:
  /// the unperturbed seed converges to the same configuration every time, so a retry would repeat the failed run.
  bool try_unperturbed_seed = true;
};

/// @brief Check every field of GoalIkOptions.
///
/// Rules: max_attempts in [1, 100000]; keep_solutions >= 1; ik_iterations in [1, 100000]; base_radius, arm_noise (a standard deviation) and
/// penetration_tolerance and clearance finite and >= 0; facing_attempts in [0, 100000]; tolerance finite and > 0 (it becomes IkOptions::tolerance, which
/// solveIk() requires > 0); facing_tolerance in (0, pi].
/// @param options the options.
/// @param prefix prepended to the field name in the message (e.g. "options.ik.").
/// @return empty when valid, else `<prefix><field>: expected ..., got <value>` for the first invalid field.
inline std::string validateGoalIkOptions(const GoalIkOptions& options, const std::string& prefix = "ik.") {
  auto bad = [&](const char* name, double v, const char* expected) {
    return detail::cat(prefix, name, ": expected ", expected, ", got ", v);
  };
  auto nonNegFinite = [](double v) { return v >= 0.0 && std::isfinite(v); };
  if (options.max_attempts < 1 || options.max_attempts > 100000)
    return bad("max_attempts", options.max_attempts, "a count in [1, 100000]");
  if (options.keep_solutions < 1) return bad("keep_solutions", options.keep_solutions, ">= 1");
  if (options.ik_iterations < 1 || options.ik_iterations > 100000)
    return bad("ik_iterations", options.ik_iterations, "a count in [1, 100000]");
  if (!nonNegFinite(options.base_radius)) return bad("base_radius", options.base_radius, "a finite value >= 0");
  if (!nonNegFinite(options.arm_noise)) return bad("arm_noise", options.arm_noise, "a finite value >= 0 (rad)");
  if (!(options.tolerance > 0.0 && std::isfinite(options.tolerance)))
    return bad("tolerance", options.tolerance, "a finite value > 0");
  if (!nonNegFinite(options.penetration_tolerance))
    return bad("penetration_tolerance", options.penetration_tolerance, "a finite value >= 0 (m)");
  if (!nonNegFinite(options.clearance)) return bad("clearance", options.clearance, "a finite value >= 0 (m)");
  if (options.facing_attempts < 0 || options.facing_attempts > 100000)
    return bad("facing_attempts", options.facing_attempts, "a count in [0, 100000]");
  if (!(options.facing_tolerance > 0.0 && options.facing_tolerance <= M_PI))
    return bad("facing_tolerance", options.facing_tolerance, "an angle in (0, pi] (rad)");
  return {};
}

/// @brief Result of goalConfiguration().
struct GoalConfigurationResult {
  bool found = false;   ///< a collision-free configuration satisfying the goal was found
  std::string reason;   ///< why not
  Eigen::VectorXd q;    ///< the configuration (the best attempt when not found)
  int attempts = 0;     ///< IK attempts made
  double time = 0.0;    ///< seconds spent
  bool timed_out = false;  ///< the deadline passed before the search finished (`found` is then false)
};

namespace detail {

// Step 1 of goalConfiguration(): the start with every joint goal set (clamped to its limits); the IK mask holds
// those joints.
inline void goalSeedAndMask(const PlanningProblem& problem, Eigen::VectorXd& seed, std::vector<bool>& mask) {
  const Model& m = problem.model;
  seed = problem.start;
  mask.assign(m.nq(), true);
  for (const JointGoalSpec& g : problem.joint_goals) {
    const int qi = m.qIndex(g.joint);
    seed[qi] = std::clamp(g.value, m.lowerLimits()[qi], m.upperLimits()[qi]);
    mask[qi] = false;
  }
}

// Whether `q` is collision-free for goalConfiguration(): with a clearance, nothing closer than it; else no
// penetration deeper than the tolerance.
inline bool goalCollisionFree(const Model& m, Data& data, CollisionScene& scene, const GoalIkOptions& options,
                              const Eigen::VectorXd& q) {
  forwardKinematics(m, data, q);
  scene.update(m, data);
  if (options.clearance > 0.0) return !scene.isColliding(-options.clearance);
  return !scene.isColliding(options.penetration_tolerance);
}

// The result of a goal search that found `q`.
inline GoalConfigurationResult goalFound(GoalConfigurationResult& res, Eigen::VectorXd q,
                                         std::chrono::steady_clock::time_point t0) {
  res.q = std::move(q);
  res.found = true;
  res.time = secondsSince(t0);
  return res;
}

// The result of a goal search stopped by its deadline.
inline GoalConfigurationResult goalTimedOut(GoalConfigurationResult& res, std::chrono::steady_clock::time_point t0) {
  res.timed_out = true;
  res.reason = cat("time limit reached after ", res.attempts, " IK attempts");
  res.time = secondsSince(t0);
  return res;
}

// The IK options of every goal attempt: one start each (the restarts are goalConfiguration()'s), at most
// GoalIkOptions::ik_iterations iterations, the goal joints held by `mask`.
inline IkOptions goalIkOptions(const GoalIkOptions& options, const std::vector<bool>& mask,
                               std::chrono::steady_clock::time_point deadline) {
  IkOptions ik;
  ik.mask = mask;
  ik.tolerance = options.tolerance;
  ik.max_restarts = 0;
  ik.max_iterations = options.ik_iterations;
  ik.deadline = deadline;
  return ik;
}

// The q indices of a planar base (x, y, yaw), or all -1 when the problem has no three base joints in its model.
inline void planarBaseIndices(const PlanningProblem& problem, int& ix, int& iy, int& iyaw) {
  const Model& m = problem.model;
  ix = iy = iyaw = -1;
  if (problem.base_joints.size() == 3 && m.hasJoint(problem.base_joints[0])) {
    ix = m.qIndex(problem.base_joints[0]);
    iy = m.qIndex(problem.base_joints[1]);
    iyaw = m.qIndex(problem.base_joints[2]);
  }
}

// Step 2: the IK target: the first closed chain's link and fixed pose, or else the first pose goal's (with its
// weights). Returns the link index, -1 when the problem has neither.
inline int goalIkTarget(const PlanningProblem& problem, Eigen::Isometry3d& target, IkOptions& ik) {
  const Model& m = problem.model;
  target = Eigen::Isometry3d::Identity();
  if (!problem.closed_chains.empty()) {
    target = problem.closed_chains.front().pose;
    return m.linkIndex(problem.closed_chains.front().link);
  }
  if (!problem.pose_goals.empty()) {
    target = problem.pose_goals.front().pose;
    ik.weights = problem.pose_goals.front().weights;
    return m.linkIndex(problem.pose_goals.front().link);
  }
  return -1;
}

// Step 3 (no IK target): the goal configuration is the seed itself, if it is collision-free.
inline GoalConfigurationResult goalWithoutIk(const Model& m, Data& data, CollisionScene& scene,
                                             const GoalIkOptions& options, const Eigen::VectorXd& seed,
                                             std::chrono::steady_clock::time_point t0) {
  GoalConfigurationResult res;
  res.q = seed;
  res.found = goalCollisionFree(m, data, scene, options, seed);
  if (!res.found) {  // not the start (checked before): the goal configuration = start + goal joint values
    const std::vector<Contact> cs = scene.contacts(-options.penetration_tolerance);
    res.reason = cs.empty() ? std::string("the goal configuration (the start with the goal joint values set) is in collision")
                            : cat("the goal configuration (the start with the goal joint values set) is in "
                                  "collision: '", cs.front().name_a, "' and '", cs.front().name_b,
                                  "' penetrate by ", -cs.front().distance, " m");
  }
  res.time = secondsSince(t0);
  return res;
}

// The random streams of the IK seeds (one engine, so the seeds depend on GoalIkOptions::seed only).
struct GoalSeedSampler {
  std::mt19937 rng;
  std::uniform_real_distribution<double> U{-1.0, 1.0};
  std::normal_distribution<double> N{0.0, 1.0};
  explicit GoalSeedSampler(unsigned seed) : rng(seed) {}
};

// Step 4a: a restart seed for attempts 1..max_attempts-1 (and 0 unless the unperturbed seed is tried): the base
// half around the start, half around the target, the yaw and the arm perturbed around the seed.
inline Eigen::VectorXd perturbedGoalSeed(const Model& m, const Eigen::VectorXd& seed, const std::vector<bool>& mask,
                                         const std::vector<JointRole>& roles, int ix, int iy, int iyaw,
                                         const Eigen::Isometry3d& target, const GoalIkOptions& options, int a,
                                         GoalSeedSampler& smp) {
  Eigen::VectorXd s = seed;
  for (int i = 0; i < m.nq(); ++i) {
    if (!mask[i]) continue;
    if (i == ix || i == iy) {
      // half the seeds around the start, half around the target (inside the reach of the arm)
      const double c = (a % 2 == 0) ? seed[i] : target.translation()[i == ix ? 0 : 1];
      s[i] = c + options.base_radius * smp.U(smp.rng);
    } else if (i == iyaw) {
      s[i] = seed[i] + M_PI * smp.U(smp.rng);
    } else if (roles[i] == JointRole::Arm || roles[i] == JointRole::Other) {
      s[i] = seed[i] + options.arm_noise * smp.N(smp.rng);
    }
    s[i] = std::clamp(s[i], m.lowerLimits()[i], m.upperLimits()[i]);
  }
  return s;
}

// Step 4b: a fallback "facing" seed (attempts >= max_attempts): the base on a ring around the target, facing it or
// turned sideways, the arm near its start values.
inline Eigen::VectorXd facingGoalSeed(const Model& m, const Eigen::VectorXd& seed, const std::vector<bool>& mask,
                                      const std::vector<JointRole>& roles, int ix, int iy, int iyaw,
                                      const Eigen::Isometry3d& target, const GoalIkOptions& options, int a,
                                      GoalSeedSampler& smp) {
  Eigen::VectorXd s = seed;
  const Eigen::Vector2d c = target.translation().head<2>();
  const double phi = M_PI * smp.U(smp.rng), r = 0.75 + 0.3 * smp.U(smp.rng);
  s[ix] = c.x() + r * std::cos(phi);
  s[iy] = c.y() + r * std::sin(phi);
  const double turn = (a % 3 == 0) ? 0.0 : (a % 3 == 1 ? M_PI / 2 : -M_PI / 2);
  double yaw = std::atan2(-std::sin(phi), -std::cos(phi)) + turn + 0.3 * smp.U(smp.rng);
  while (yaw - seed[iyaw] > M_PI) yaw -= 2 * M_PI;
  while (yaw - seed[iyaw] < -M_PI) yaw += 2 * M_PI;
  s[iyaw] = yaw;
  for (int i = 0; i < m.nq(); ++i) {
    if (mask[i] && (roles[i] == JointRole::Arm || roles[i] == JointRole::Other))
      s[i] = seed[i] + 0.5 * options.arm_noise * smp.N(smp.rng);
    s[i] = std::clamp(s[i], m.lowerLimits()[i], m.upperLimits()[i]);
  }
  return s;
}

// Whether the base of `q` faces `target` (its heading within `tolerance` of the bearing of the target's position).
inline bool baseFacesTarget(const Eigen::VectorXd& q, int ix, int iy, int iyaw, const Eigen::Isometry3d& target,
                            double tolerance) {
  const Eigen::Vector2d d = target.translation().head<2>() - Eigen::Vector2d(q[ix], q[iy]);
  if (!(d.norm() > 1e-9)) return false;
  const double e = std::remainder(q[iyaw] - std::atan2(d.y(), d.x()), 2.0 * M_PI);
  return std::abs(e) <= tolerance;
}

// Whether a base placement `q` lies on a straight drive from the start's base position: its heading and the start's
// both within `tolerance` of the line between their positions, both forward or both backward, and its yaw within
// 2 `tolerance` of the start's (not a whole turn away); true for a placement within 5 cm of the start (no drive). A
// placement ahead of the start but turned about needs a half turn in place, which the base cannot make while it
// holds an object on a closed chain.
inline bool baseAlignedWithDrive(const Eigen::VectorXd& q, const Eigen::VectorXd& start, int ix, int iy, int iyaw,
                                 double tolerance) {
  const Eigen::Vector2d d(q[ix] - start[ix], q[iy] - start[iy]);
  if (d.norm() < 0.05) return true;
  if (std::abs(q[iyaw] - start[iyaw]) > 2.0 * tolerance) return false;
  const double line = std::atan2(d.y(), d.x());
  auto off = [](double yaw, double dir) { return std::abs(std::remainder(yaw - dir, 2.0 * M_PI)); };
  for (double dir : {line, line + M_PI})  // forward, backward
    if (off(q[iyaw], dir) <= tolerance && off(start[iyaw], dir) <= tolerance) return true;
  return false;
}

// Step 5a (GoalIkOptions::variants): every variant of the solutions found (nq finite entries within the limits,
// collision-free) appended to them.
inline void addGoalVariants(const Model& m, Data& data, CollisionScene& scene, const GoalIkOptions& options,
                            std::vector<Eigen::VectorXd>& solutions) {
  if (!options.variants) return;
  const std::size_t found = solutions.size();
  for (std::size_t k = 0; k < found; ++k)
    for (const Eigen::VectorXd& v : options.variants(solutions[k])) {
      if (v.size() != m.nq() || !v.allFinite()) continue;
      if ((v.array() < m.lowerLimits().array() - 1e-9).any() || (v.array() > m.upperLimits().array() + 1e-9).any())
        continue;
      if (goalCollisionFree(m, data, scene, options, v)) solutions.push_back(v);
    }
}

// Step 5: the solution nearest the start in joint space (squared Euclidean; the first of equals).
inline Eigen::VectorXd nearestGoalSolution(const std::vector<Eigen::VectorXd>& solutions, const Eigen::VectorXd& start,
                                           const Eigen::VectorXd& fallback,
                                           const std::function<double(const Eigen::VectorXd&)>& score = {}) {
  Eigen::VectorXd q = fallback;
  double best = std::numeric_limits<double>::infinity();
  for (const auto& s : solutions) {
    const double d = score ? score(s) : (s - start).squaredNorm();
    if (d < best) best = d, q = s;
  }
  return q;
}

// Step 5 with GoalIkOptions::score_below (else the one above with GoalIkOptions::score): the first solution of the
// least score, each scored bounded by the least score so far (a later one cannot win a tie).
inline Eigen::VectorXd nearestGoalSolution(const std::vector<Eigen::VectorXd>& solutions, const Eigen::VectorXd& start,
                                           const Eigen::VectorXd& fallback, const GoalIkOptions& options) {
  if (!options.score_below) return nearestGoalSolution(solutions, start, fallback, options.score);
  Eigen::VectorXd q = fallback;
  double best = std::numeric_limits<double>::infinity();
  for (const auto& s : solutions) {
    const double d = options.score_below(s, best);
    if (d < best) best = d, q = s;
  }
  return q;
}

// Step 5b (GoalIkOptions::face_target on a closed chain, no placement on a straight drive found): the converged
// placements off a straight drive, kept in the order found without a collision check (most searches find aligned
// ones, and then never use these), checked now. Without GoalIkOptions::score, score_below and variants the result is
// the nearest collision-free one (squared distance from `start`, the first of equals), so they are checked nearest
// first until one is free: `solutions` gets it alone and the function returns true (the caller returns it). With a
// hook, `solutions` gets every collision-free one, in the order found, and the function returns false (the caller
// goes on as with aligned solutions). Either way the configuration returned is the one checking every placement as
// it was found gives.
inline bool unalignedGoalFallback(const Model& m, Data& data, CollisionScene& scene, const GoalIkOptions& options,
                                  const Eigen::VectorXd& start, const std::vector<Eigen::VectorXd>& unaligned,
                                  std::vector<Eigen::VectorXd>& solutions) {
  if (options.score || options.score_below || options.variants) {
    for (const Eigen::VectorXd& q : unaligned)
      if (goalCollisionFree(m, data, scene, options, q)) solutions.push_back(q);
    return false;
  }
  std::vector<std::pair<double, std::size_t>> order;
  order.reserve(unaligned.size());
  for (std::size_t k = 0; k < unaligned.size(); ++k) order.emplace_back((unaligned[k] - start).squaredNorm(), k);
  std::sort(order.begin(), order.end());  // by distance, then by the order found (the first of equals wins)
  for (const auto& [d, k] : order)
    if (goalCollisionFree(m, data, scene, options, unaligned[k])) {
      solutions.push_back(unaligned[k]);
      return true;
    }
  return false;
}

// Step 4c (GoalIkOptions::face_target): up to `max_attempts` IK solves from seeds on a ring around the target,
// facing it (every other one with the base held at the seed); the collision-free solutions whose base faces the
// target, at most `keep_solutions`. Counts the attempts and keeps the best unconverged residual in `res`; false if
// the deadline passed.
inline bool facingGoalSearch(const Model& m, Data& data, CollisionScene& scene, int link, const Eigen::Isometry3d& target,
                             const Eigen::VectorXd& seed, const std::vector<bool>& mask,
                             const std::vector<JointRole>& roles, int ix, int iy, int iyaw, const IkOptions& ik,
                             const IkOptions& ik_fixed_base, const GoalIkOptions& options, GoalSeedSampler& smp,
                             std::chrono::steady_clock::time_point deadline, GoalConfigurationResult& res,
                             double& best_residual, std::vector<Eigen::VectorXd>& solutions) {
  for (int a = 0; a < options.max_attempts && static_cast<int>(solutions.size()) < options.keep_solutions; ++a) {
    if (pastDeadline(deadline)) return false;
    const Eigen::VectorXd s = facingGoalSeed(m, seed, mask, roles, ix, iy, iyaw, target, options, 0, smp);
    const IkResult r = solveIk(m, data, link, target, s, a % 2 == 0 ? ik_fixed_base : ik);
    ++res.attempts;
    if (r.status == IkStatus::TimeLimit) return false;
    if (r.status != IkStatus::Converged) {
      if (r.residual < best_residual) best_residual = r.residual, res.q = r.q;
      continue;
    }
    if (!baseFacesTarget(r.q, ix, iy, iyaw, target, options.facing_tolerance)) continue;
    if (goalCollisionFree(m, data, scene, options, r.q)) solutions.push_back(r.q);
  }
  return true;
}

// Step 4a (GoalIkOptions::seeds): one IK solve from each caller seed (the goal joints set as in `seed`); the
// collision-free solutions go to `solutions` (or, with `align` and a placement off a straight drive, to
// `unaligned`). Counts the attempts and keeps the best unconverged residual in `res`; false if the deadline passed.
inline bool callerSeedSearch(const Model& m, Data& data, CollisionScene& scene, int link, const Eigen::Isometry3d& target,
                             const Eigen::VectorXd& seed, const std::vector<bool>& mask, const IkOptions& ik,
                             const GoalIkOptions& options, bool align, const Eigen::VectorXd& start, int ix, int iy,
                             int iyaw, GoalConfigurationResult& res, double& best_residual,
                             std::vector<Eigen::VectorXd>& solutions, std::vector<Eigen::VectorXd>& unaligned) {
  for (std::size_t k = 0; k < options.seeds.size(); ++k) {
    const Eigen::VectorXd& given = options.seeds[k];
    if (given.size() != m.nq() || !given.allFinite())
      throw InvalidArgument(cat("goalConfiguration: ik.seeds[", k, "]: expected ", m.nq(),
                                " finite entries (the chain's nq), got ", given.size(),
                                given.allFinite() ? "" : " with a non-finite one"));
    Eigen::VectorXd s = given;
    for (int i = 0; i < m.nq(); ++i)
      if (!mask[i]) s[i] = seed[i];  // the goal joints at their goal values
    const IkResult r = solveIk(m, data, link, target, s, ik);
    ++res.attempts;
    if (r.status == IkStatus::TimeLimit) return false;
    if (r.status != IkStatus::Converged) {
      if (r.residual < best_residual) best_residual = r.residual, res.q = r.q;
      continue;
    }
    if (align && !baseAlignedWithDrive(r.q, start, ix, iy, iyaw, options.facing_tolerance))
      unaligned.push_back(r.q);  // checked for collisions only if needed (unalignedGoalFallback())
    else if (goalCollisionFree(m, data, scene, options, r.q))
      solutions.push_back(r.q);
  }
  return true;
}

// The fallback seeds of a goal search, solved like the caller's seeds (callerSeedSearch()): GoalIkOptions::
// fallback_seeds, then those of GoalIkOptions::fallback_seed_source, made here. False once the deadline has passed.
inline bool fallbackSeedSearch(const Model& m, Data& data, CollisionScene& scene, int link,
                               const Eigen::Isometry3d& target, const Eigen::VectorXd& seed,
                               const std::vector<bool>& mask, const IkOptions& ik, const GoalIkOptions& options,
                               bool align, const Eigen::VectorXd& start, int ix, int iy, int iyaw,
                               GoalConfigurationResult& res, double& best_residual,
                               std::vector<Eigen::VectorXd>& solutions, std::vector<Eigen::VectorXd>& unaligned) {
  GoalIkOptions fallback = options;
  fallback.seeds = options.fallback_seeds;
  if (options.fallback_seed_source)
    for (Eigen::VectorXd& s : options.fallback_seed_source()) fallback.seeds.push_back(std::move(s));
  return fallback.seeds.empty() || callerSeedSearch(m, data, scene, link, target, seed, mask, ik, fallback, align,
                                                    start, ix, iy, iyaw, res, best_residual, solutions, unaligned);
}

}  // namespace detail

/// @brief A goal configuration: joint goals set, the closed chain (or else the first pose goal) reached by
/// whole-chain IK with the goal joints held by the IK mask, collision-free, from seeded restarts.
///
/// With a closed chain the IK target is the closed-chain link's fixed pose with the goal joints fixed at their
/// goal values (door at 1.5 rad, hand on the handle, frame in place). The nearest (in joint space) of up to
/// `keep_solutions` collision-free solutions is returned. With GoalIkOptions::face_target, the nearest of the
/// solutions whose base faces the target (pose goal) or lies on a straight drive from the start (closed chain), if
/// there is one. GoalIkOptions::seeds are solved first and their solutions join the others (they are not tested
/// for facing); GoalIkOptions::fallback_seeds (and those of GoalIkOptions::fallback_seed_source, made then) after the
/// drawn ones, when those found fewer than `keep_solutions`;
/// GoalIkOptions::score, when set, picks the solution returned instead of the distance to the start.
/// @param problem the problem.
/// @param scene its collision scene (updated in place).
/// @param options attempts, seeds, tolerances.
/// @param deadline the search stops once the steady clock passes it (`timed_out`; checked at every IK iteration).
/// @return the configuration and whether it is valid.
/// @throws vkc::InvalidArgument for a GoalIkOptions::seeds entry without nq finite entries.
inline GoalConfigurationResult goalConfiguration(
    const PlanningProblem& problem, CollisionScene& scene, const GoalIkOptions& options = {},
    std::chrono::steady_clock::time_point deadline = std::chrono::steady_clock::time_point::max()) {
  const auto t0 = std::chrono::steady_clock::now();
  const Model& m = problem.model;
  Eigen::VectorXd seed;
  std::vector<bool> mask;
  detail::goalSeedAndMask(problem, seed, mask);
  Data data(m);
  IkOptions ik = detail::goalIkOptions(options, mask, deadline);
  Eigen::Isometry3d target;
  const int link = detail::goalIkTarget(problem, target, ik);
  if (link < 0) return detail::goalWithoutIk(m, data, scene, options, seed, t0);
  const std::vector<JointRole> roles = jointRoles(problem);
  int ix = -1, iy = -1, iyaw = -1;
  detail::planarBaseIndices(problem, ix, iy, iyaw);
  detail::GoalSeedSampler smp(options.seed);
  GoalConfigurationResult res;
  std::vector<Eigen::VectorXd> solutions;
  double best_residual = std::numeric_limits<double>::infinity();
  res.q = seed;
  const int total = options.max_attempts + (ix >= 0 ? options.facing_attempts : 0);
  IkOptions ik_fixed_base = ik;
  if (ix >= 0) ik_fixed_base.mask[ix] = ik_fixed_base.mask[iy] = ik_fixed_base.mask[iyaw] = false;
  // face_target on a closed chain (an act on the VKC): placements on a straight drive from the start first
  const bool align = options.face_target && ix >= 0 && !problem.closed_chains.empty();
  std::vector<Eigen::VectorXd> unaligned;
  if (options.try_unperturbed_seed &&
      !detail::callerSeedSearch(m, data, scene, link, target, seed, mask, ik, options, align, problem.start, ix, iy,
                                iyaw, res, best_residual, solutions, unaligned))
    return detail::goalTimedOut(res, t0);
  if (options.face_target && ix >= 0 && problem.closed_chains.empty()) {
    if (!detail::facingGoalSearch(m, data, scene, link, target, seed, mask, roles, ix, iy, iyaw, ik, ik_fixed_base,
                                  options, smp, deadline, res, best_residual, solutions))
      return detail::goalTimedOut(res, t0);
    if (!solutions.empty()) {
      detail::addGoalVariants(m, data, scene, options, solutions);
      return detail::goalFound(res, detail::nearestGoalSolution(solutions, problem.start, res.q, options), t0);
    }
  }
  for (int a = 0; a < total && static_cast<int>(solutions.size()) < options.keep_solutions; ++a) {
    if (detail::pastDeadline(deadline)) return detail::goalTimedOut(res, t0);
    if (a == options.max_attempts && !solutions.empty()) break;  // the facing seeds are a fallback only
    Eigen::VectorXd s = seed;
    if (a >= options.max_attempts)
      s = detail::facingGoalSeed(m, seed, mask, roles, ix, iy, iyaw, target, options, a, smp);
    else if (a > 0 || !options.try_unperturbed_seed)
      s = detail::perturbedGoalSeed(m, seed, mask, roles, ix, iy, iyaw, target, options, a, smp);
    // every other facing seed keeps the base where it was put (the arm alone reaches): whole-chain IK from a seed
    // beside a low table drags the base under it
    const bool fixed_base = a >= options.max_attempts && a % 2 == 0;
    const IkResult r = solveIk(m, data, link, target, s, fixed_base ? ik_fixed_base : ik);
    ++res.attempts;
    if (r.status == IkStatus::TimeLimit) return detail::goalTimedOut(res, t0);
    if (r.status != IkStatus::Converged) {
      if (r.residual < best_residual) best_residual = r.residual, res.q = r.q;
      continue;
    }
    if (align && !detail::baseAlignedWithDrive(r.q, problem.start, ix, iy, iyaw, options.facing_tolerance))
      unaligned.push_back(r.q);  // checked for collisions only if needed (unalignedGoalFallback())
    else if (detail::goalCollisionFree(m, data, scene, options, r.q))
      solutions.push_back(r.q);
  }
  if (options.try_unperturbed_seed && (!options.fallback_seeds.empty() || options.fallback_seed_source) &&
      static_cast<int>(solutions.size()) < options.keep_solutions &&
      !detail::fallbackSeedSearch(m, data, scene, link, target, seed, mask, ik, options, align, problem.start, ix, iy,
                                  iyaw, res, best_residual, solutions, unaligned))
    return detail::goalTimedOut(res, t0);
  if (solutions.empty() && !unaligned.empty() &&
      detail::unalignedGoalFallback(m, data, scene, options, problem.start, unaligned, solutions))
    return detail::goalFound(res, solutions.front(), t0);  // the nearest free one (no hook ranks them otherwise)
  if (solutions.empty()) {
    res.reason = detail::cat("no collision-free goal configuration in ", res.attempts,
                             " IK attempts (best IK residual ", best_residual, ")");
    res.time = detail::secondsSince(t0);
    return res;
  }
  detail::addGoalVariants(m, data, scene, options, solutions);
  return detail::goalFound(res, detail::nearestGoalSolution(solutions, problem.start, res.q, options), t0);
}

/// @brief Damping weight of the base joints in a hinge act's projection onto the closed chain
/// (closedChainBaseWeight()).
inline constexpr double kClosedChainBaseWeight = 100.0;

/// @brief The base weight of projectOntoClosedChain() (the closed chain of Eq. (2)) for `problem`'s fresh
/// initialization: kClosedChainBaseWeight when its first joint goal is a revolute joint (a hinge act: the door, the
/// cabinet, the fridge), else 1.
///
/// The door act's A* base path turns the base inside the doorway, and the equal-damping projection turns it further
/// (0.078 rad on good goals, 0.37-0.48 rad on the goals of the slow starts): the first QPs only undo that. Damped 100x
/// the base keeps its heading within 0.009 rad and the arm closes the chain: over 20 door starts (issue #20's helper
/// h21, damping every act's base) the act's QPs fell 184 -> 106, SCO iterations 143 -> 98, rejected steps 60 -> 27
/// (weights 10, 30 and 1000 gave 147, 145 and 170 QPs). For prismatic acts (drawers) the same weight cost tutorial 06's
/// authors' drawer room a start (41 -> 40/50), so they keep equal damping.
/// @param problem the planning problem (its model and first joint goal are read)
/// @return kClosedChainBaseWeight or 1.
inline double closedChainBaseWeight(const PlanningProblem& problem) {
  if (problem.joint_goals.empty() || !problem.model.hasJoint(problem.joint_goals.front().joint)) return 1.0;
  const auto& j = problem.model.joint(problem.model.jointIndex(problem.joint_goals.front().joint));
  return j.type == JointType::Revolute ? kClosedChainBaseWeight : 1.0;
}

/// @brief Move every waypoint of an initial trajectory onto the closed chain of Eq. (2), keeping the goal joints.
///
/// An interpolated or A* initialization of a VKC with a closed chain (the door frame fixed in its wall) breaks the
/// chain between its ends: interpolating the joints does not keep the frame in place. For t = 2..T this runs the
/// whole-chain IK of solveIk() to the first closed-chain link's fixed pose, with the goal joints held at their
/// waypoint values (the door angle keeps its schedule), seeded at the waypoint shifted by the previous waypoint's
/// correction (so consecutive corrections agree). A waypoint whose IK does not converge, or whose correction
/// exceeds `max_change` in some joint, gets that seed, the last correction added (within the limits): left as it was,
/// it would make the trajectory jump by the whole correction there (up to 0.6 m of base and 1 rad of elbow in the
/// door's act, which no trust region can bridge). The first waypoint (the start) is never changed. The
/// optimizer then starts with the closed chain satisfied everywhere instead of recovering it through the
/// \f$\ell_1\f$ penalty of Eq. (2).
/// @param problem the problem (model, closed chains, joint goals, limits).
/// @param trajectory T x n initial trajectory, changed in place.
/// @param max_change largest correction of one joint at one waypoint (rad or m, > 0).
/// @param deadline once the steady clock passes it, the remaining waypoints are left as they are.
/// @param held_joints joints the IK keeps at their waypoint values besides the goal joints (e.g. the base joints of
///   a differential-drive base, whose initialization is a drive without lateral slip that a whole-chain correction
///   would break); names not in the chain are ignored.
/// @param base_weight damping weight of the base joints (problem.base_joints) in the IK (IkOptions::joint_weights;
///   the other joints 1): 1 (the default) gives every joint the same damping; a large value keeps the base at its
///   initialized pose, its heading above all, and leaves the chain's error to the arm (closedChainBaseWeight()).
/// @return the number of waypoints moved onto the closed chain.
/// @throws vkc::InvalidArgument for a trajectory with the wrong number of columns, max_change <= 0 or a
///   base_weight that is not finite and > 0.
inline int projectOntoClosedChain(const PlanningProblem& problem, Eigen::MatrixXd& trajectory,
                                  double max_change = 1.0,
                                  std::chrono::steady_clock::time_point deadline = std::chrono::steady_clock::time_point::max(),
                                  const std::vector<std::string>& held_joints = {}, double base_weight = 1.0) {
  const Model& m = problem.model;
  check(trajectory.cols() == m.nq(), "projectOntoClosedChain: trajectory has ", trajectory.cols(),
        " columns, expected the chain's nq = ", m.nq());
  check(max_change > 0.0, "projectOntoClosedChain: max_change must be > 0, got ", max_change);
  check(base_weight > 0.0 && std::isfinite(base_weight),
        "projectOntoClosedChain: base_weight must be finite and > 0, got ", base_weight);
  if (problem.closed_chains.empty() || trajectory.rows() < 2) return 0;
  const ClosedChainSpec& cc = problem.closed_chains.front();
  check(m.hasLink(cc.link), "projectOntoClosedChain: closed-chain link '", cc.link, "' is not in the chain");
  IkOptions ik;
  ik.mask.assign(m.nq(), true);
  for (const JointGoalSpec& g : problem.joint_goals)
    if (m.hasJoint(g.joint) && m.jointQIndex(m.jointIndex(g.joint)) >= 0) ik.mask[m.qIndex(g.joint)] = false;
  for (const std::string& j : held_joints)
    if (m.hasJoint(j) && m.jointQIndex(m.jointIndex(j)) >= 0) ik.mask[m.qIndex(j)] = false;
  ik.tolerance = 1e-6;
  ik.max_iterations = 60;
  ik.max_restarts = 0;
  ik.deadline = deadline;
  if (base_weight != 1.0) {
    ik.joint_weights.assign(m.nq(), 1.0);
    for (const std::string& j : problem.base_joints)
      if (m.hasJoint(j) && m.jointQIndex(m.jointIndex(j)) >= 0) ik.joint_weights[m.qIndex(j)] = base_weight;
  }
  const int link = m.linkIndex(cc.link);
  Data data(m);
  Eigen::VectorXd correction = Eigen::VectorXd::Zero(m.nq());
  int moved = 0;
  for (int t = 1; t < trajectory.rows() && !detail::pastDeadline(deadline); ++t) {
    const Eigen::VectorXd row = trajectory.row(t).transpose();
    Eigen::VectorXd seed = row + correction;
    seed = seed.cwiseMax(m.lowerLimits()).cwiseMin(m.upperLimits());
    for (int i = 0; i < m.nq(); ++i)
      if (!ik.mask[i]) seed[i] = row[i];
    const IkResult r = solveIk(m, data, link, cc.pose, seed, ik);
    if (r.status != IkStatus::Converged || (r.q - row).cwiseAbs().maxCoeff() > max_change) {
      trajectory.row(t) = seed.transpose();  // shifted by the last correction: no jump where the IK fails
      continue;
    }
    correction = r.q - row;
    trajectory.row(t) = r.q.transpose();
    ++moved;
  }
  return moved;
}

/// @brief The initial trajectory of an act on a closed chain for a differential-drive base
/// (BaseModel::DifferentialDrive): the base drives its path in step with the object, and the arm alone takes up
/// the closed chain of Eq. (2).
///
/// projectOntoClosedChain() moves every joint, the base too, and so breaks the drive that driveInitialization()
/// built: each waypoint's base is pulled toward wherever whole-chain IK lands (centimetres of lateral slip per
/// step). Here the base instead follows the hand. The hand's path is fixed by the object joints' schedule (the door
/// angle, the lever): at waypoint t the wrist (the child link of the last Arm joint) must be at
/// \f$T_{world,cc} \, T_{wrist,cc}(q_t)^{-1}\f$ for the closed chain to hold, with \f$T_{wrist,cc}\f$ from the
/// object joints alone. Its progress \f$f_t \in [0, 1]\f$ is the horizontal path length of the wrist up to t over
/// the whole (a lever turning in place adds almost nothing; the door swinging adds the rest). Every column but the
/// object joints (the base drive and the interpolated arm) is then resampled at the fraction \f$f_t\f$ of its own
/// schedule, so the base waits while the lever turns and drives along its path as the handle moves along its arc,
/// with the heading tangent to its own path (the drive's); last, every waypoint is projected onto the closed chain
/// with the base joints held (projectOntoClosedChain() with `held_joints`), so the drive keeps its zero slip.
/// A resampled step inside one piece of the drive (a straight drive or a turn in place) has no slip, one across two
/// pieces (a turn and a drive) a little (sub-millimetre for the door of tutorial 09), which the optimizer's
/// no-side-slip rows then remove. The straight drive matters: the planner gives this function the drive to the
/// goal placement, not the A* path, whose turns in place would swing the held handle around the base.
/// @param problem the problem (model, roles, base joints, the first closed chain, joint goals).
/// @param trajectory T x n initial trajectory whose base columns are a drive (driveInitialization()), changed in
///   place.
/// @param max_change largest correction of one joint at one waypoint in the projection (rad or m, > 0).
/// @param deadline once the steady clock passes it, the remaining waypoints are left unprojected.
/// @return the number of waypoints moved onto the closed chain; -1 (and `trajectory` unchanged) when the problem
///   has no closed chain, no planar base joints or no Arm joint (the caller then projects as usual).
/// @throws vkc::InvalidArgument for a trajectory with the wrong number of columns or max_change <= 0.
inline int closedChainDriveInitialization(
    const PlanningProblem& problem, Eigen::MatrixXd& trajectory, double max_change = 1.0,
    std::chrono::steady_clock::time_point deadline = std::chrono::steady_clock::time_point::max()) {
  const Model& m = problem.model;
  check(trajectory.cols() == m.nq(), "closedChainDriveInitialization: trajectory has ", trajectory.cols(),
        " columns, expected the chain's nq = ", m.nq());
  check(max_change > 0.0, "closedChainDriveInitialization: max_change must be > 0, got ", max_change);
  int ix = -1, iy = -1, iyaw = -1;
  detail::planarBaseIndices(problem, ix, iy, iyaw);
  const std::vector<JointRole> roles = jointRoles(problem);
  int last_arm = -1;
  for (int i = 0; i < m.nq(); ++i)
    if (roles[i] == JointRole::Arm) last_arm = i;
  if (problem.closed_chains.empty() || ix < 0 || last_arm < 0 || trajectory.rows() < 3) return -1;
  const ClosedChainSpec& cc = problem.closed_chains.front();
  check(m.hasLink(cc.link), "closedChainDriveInitialization: closed-chain link '", cc.link, "' is not in the chain");
  const int T = static_cast<int>(trajectory.rows());
  const int wrist = m.qJoint(last_arm) + 1, link = m.linkIndex(cc.link);  // the child link of joint j is j + 1
  // the wrist's horizontal position where the closed chain holds at every waypoint, and its path length so far
  Data data(m);
  std::vector<double> length(T, 0.0);
  Eigen::Vector2d prev = Eigen::Vector2d::Zero();
  for (int t = 0; t < T; ++t) {
    forwardKinematics(m, data, trajectory.row(t).transpose());
    const Eigen::Isometry3d wrist_cc = data.link_poses[wrist].inverse() * data.link_poses[link];
    const Eigen::Vector2d w = (cc.pose * wrist_cc.inverse()).translation().head<2>();
    if (t > 0) length[t] = length[t - 1] + (w - prev).norm();
    prev = w;
  }
  const bool moves = length[T - 1] > 1e-6;
  const Eigen::MatrixXd original = trajectory;
  for (int t = 1; t + 1 < T; ++t) {
    const double u = (moves ? length[t] / length[T - 1] : static_cast<double>(t) / (T - 1)) * (T - 1);
    const int k = std::min(static_cast<int>(u), T - 2);
    const double a = u - k;
    for (int i = 0; i < m.nq(); ++i)
      if (roles[i] != JointRole::Object) trajectory(t, i) = (1.0 - a) * original(k, i) + a * original(k + 1, i);
  }
  return projectOntoClosedChain(problem, trajectory, max_change, deadline, problem.base_joints);
}

/// @brief How far an initial trajectory is from one the optimizer can keep: a cost that ranks candidate
/// initializations (e.g. the goal placements of a differential-drive act, whose straight drive may pass a door
/// jamb), not a check.
///
/// The sum over the waypoints of (a) \f$\max(0, m - d)\f$ over every geometry pair closer than the margin m
/// (signed distance d, the scene's allowed pairs skipped; the collision rows of Eqs. (6), (7) the optimizer has to
/// fix) and (b) the largest entry of the pose error of each closed chain of Eq. (2) (where the projection onto the
/// chain failed). 0 when every waypoint keeps the margin and every closed chain holds.
/// @param problem the problem (model, closed chains).
/// @param scene its collision scene (updated in place).
/// @param trajectory T x n trajectory.
/// @param margin the clearance below which a pair counts (m, >= 0; e.g. the planner's \f$d_{safe}\f$ plus its
///   collision buffer).
/// @param counts if set, only the pairs it accepts count, and the closed-chain error does not (e.g. the arm's links
///   against a door frame: the clearance of what the optimizer cannot move out of the way).
/// @return the cost (metres and radians summed; >= 0).
/// @throws vkc::InvalidArgument for a trajectory with the wrong number of columns or a negative margin.
inline double initialTrajectoryDefect(const PlanningProblem& problem, CollisionScene& scene,
                                      const Eigen::MatrixXd& trajectory, double margin,
                                      const std::function<bool(const Contact&)>& counts = {}) {
  const Model& m = problem.model;
  check(trajectory.cols() == m.nq(), "initialTrajectoryDefect: trajectory has ", trajectory.cols(),
        " columns, expected the chain's nq = ", m.nq());
  check(margin >= 0.0 && std::isfinite(margin), "initialTrajectoryDefect: margin must be finite and >= 0, got ", margin);
  Data data(m);
  double cost = 0.0;
  for (int t = 0; t < trajectory.rows(); ++t) {
    forwardKinematics(m, data, trajectory.row(t).transpose());
    scene.update(m, data);
    for (const Contact& c : scene.contacts(margin))
      if (!counts || counts(c)) cost += margin - c.distance;
    if (counts) continue;
    for (const ClosedChainSpec& cc : problem.closed_chains)
      if (m.hasLink(cc.link))
        cost += poseError<double>(cc.pose, data.link_poses[m.linkIndex(cc.link)]).cwiseAbs().maxCoeff();
  }
  return cost;
}

}  // namespace vkc
