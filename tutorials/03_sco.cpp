// Tutorial 03: sequential convex optimization (SCO) on a 2-D point-robot trajectory.
//
// The paper plans with TrajOpt-style SCO (Sec. III-B, Eqs. (1)-(7)): a smoothness cost (Eq. (1)) and collision
// constraints (Eqs. (6)-(7), signed distance >= safety distance) are convexified around the current trajectory,
// every convex subproblem is a QP restricted to a trust region, and violated constraints get larger penalties.
// Here the robot is a point in the plane: T = 20 waypoints from start to goal, a circular obstacle on the straight
// line between them, velocity cost + hinge distance constraint. The program prints every QP solve (merit, trust
// radius, worst violation) and writes the iterates as an SVG and a CSV.
//
// Usage: tutorial_03_sco [output folder]   (default vkc_output/03_sco)
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <string>
#include <vector>

#include "vkc/optim/sco.hpp"

namespace {

constexpr int kT = 20;                  // waypoints
constexpr int kN = 2 * kT;              // variables: x = (x_0, y_0, x_1, y_1, ...)
const Eigen::Vector2d kStart(0.0, 0.0);
const Eigen::Vector2d kGoal(1.0, 0.0);
const Eigen::Vector2d kCenter(0.5, 0.04);  // slightly above the straight line, so the path goes below
constexpr double kRadius = 0.2;
constexpr double kSafety = 0.03;        // required clearance (the "safety distance" of Eq. (6))
constexpr double kBuffer = 0.05;        // report waypoints up to safety + buffer away (nearly-active contacts)

// [cost] The smoothness cost sum_t |p_{t+1} - p_t|^2 as an exact sparse quadratic 1/2 x' H x.
Eigen::SparseMatrix<double> velocityCost() {
  std::vector<Eigen::Triplet<double>> h;
  for (int t = 0; t + 1 < kT; ++t)
    for (int k = 0; k < 2; ++k) {
      const int a = 2 * t + k, b = 2 * (t + 1) + k;
      h.emplace_back(a, a, 2.0);
      h.emplace_back(b, b, 2.0);
      h.emplace_back(a, b, -2.0);
      h.emplace_back(b, a, -2.0);
    }
  Eigen::SparseMatrix<double> H(kN, kN);
  H.setFromTriplets(h.begin(), h.end());
  return H;
}

// [constraint] One row per waypoint near the obstacle: g_t(x) = safety - (|p_t - c| - r) <= 0, with the
// Jacobian row -n_t' on the waypoint's two variables (n_t: unit normal from the obstacle to the point).
// Like a collision checker it reports only the nearby waypoints, so the number of rows changes.
vkc::ScoLinearization obstacleRows(const Eigen::VectorXd& x) {
  std::vector<double> values;
  std::vector<Eigen::Triplet<double>> jac;
  for (int t = 0; t < kT; ++t) {
    const Eigen::Vector2d d = x.segment<2>(2 * t) - kCenter;
    const double distance = d.norm() - kRadius;  // signed distance to the disk
    if (distance > kSafety + kBuffer) continue;
    const Eigen::Vector2d normal = d / std::max(d.norm(), 1e-12);
    const int row = static_cast<int>(values.size());
    values.push_back(kSafety - distance);
    jac.emplace_back(row, 2 * t, -normal.x());
    jac.emplace_back(row, 2 * t + 1, -normal.y());
  }
  Eigen::VectorXd v = Eigen::Map<Eigen::VectorXd>(values.data(), static_cast<Eigen::Index>(values.size()));
  return vkc::ScoLinearization::fromTriplets(v, jac, kN);
}

void writeSvg(const std::filesystem::path& file, const std::vector<Eigen::VectorXd>& iterates) {
  const double scale = 500.0, ox = 50.0, oy = 250.0;  // world (x, y) -> svg (ox + s x, oy - s y)
  auto px = [&](double x) { return ox + scale * x; };
  auto py = [&](double y) { return oy - scale * y; };
  std::ofstream svg(file);
  svg << "<svg xmlns='http://www.w3.org/2000/svg' width='600' height='420' viewBox='0 0 600 420'>\n"
      << "<rect width='600' height='420' fill='white'/>\n"
      << "<circle cx='" << px(kCenter.x()) << "' cy='" << py(kCenter.y()) << "' r='" << scale * kRadius
      << "' fill='#888' fill-opacity='0.6'/>\n"
      << "<circle cx='" << px(kCenter.x()) << "' cy='" << py(kCenter.y()) << "' r='" << scale * (kRadius + kSafety)
      << "' fill='none' stroke='#555' stroke-dasharray='4 3'/>\n";
  for (std::size_t k = 0; k < iterates.size(); ++k) {
    const double s = iterates.size() > 1 ? static_cast<double>(k) / (iterates.size() - 1) : 1.0;
    const bool last = k + 1 == iterates.size();
    const int red = static_cast<int>(220 * (1 - s)), blue = static_cast<int>(220 * s);
    svg << "<polyline fill='none' stroke='rgb(" << red << ",60," << blue << ")' stroke-width='"
        << (last ? 2.5 : 1.0) << "' stroke-opacity='" << (last ? 1.0 : 0.5) << "' points='";
    for (int t = 0; t < kT; ++t) svg << px(iterates[k][2 * t]) << "," << py(iterates[k][2 * t + 1]) << " ";
    svg << "'/>\n";
  }
  for (int t = 0; t < kT; ++t)
    svg << "<circle cx='" << px(iterates.back()[2 * t]) << "' cy='" << py(iterates.back()[2 * t + 1])
        << "' r='3' fill='rgb(0,60,220)'/>\n";
  svg << "<text x='10' y='20' font-family='sans-serif' font-size='13'>SCO iterates: initial straight line (red) "
         "to the converged path (blue); dashed: safety distance</text>\n</svg>\n";
}

}  // namespace

int main(int argc, char** argv) {
  const std::filesystem::path out = argc > 1 ? argv[1] : "vkc_output/03_sco";
  std::filesystem::create_directories(out);

  // [problem] Variables with bounds: start and goal are fixed by lb = ub, the rest is free.
  const double inf = std::numeric_limits<double>::infinity();
  Eigen::VectorXd lb = Eigen::VectorXd::Constant(kN, -inf), ub = Eigen::VectorXd::Constant(kN, inf);
  lb.head<2>() = ub.head<2>() = kStart;
  lb.tail<2>() = ub.tail<2>() = kGoal;
  vkc::ScoProblem problem;
  problem.setVariables(kN, lb, ub);
  problem.addQuadraticCost(velocityCost(), Eigen::VectorXd::Zero(kN), 0.0, "velocity");
  vkc::ScoConstraintTerm obstacle;
  obstacle.name = "obstacle clearance";
  obstacle.kind = vkc::ScoConstraintKind::Inequality;
  obstacle.initial_penalty = 10.0;
  obstacle.linearize = obstacleRows;                                           // for the QP, at x0
  obstacle.evaluate = [](const Eigen::VectorXd& x) { return obstacleRows(x).values; };  // for the merit
  problem.addConstraint(obstacle);

  // [solve] Initial trajectory: the straight line, which runs through the obstacle.
  Eigen::VectorXd x0(kN);
  for (int t = 0; t < kT; ++t) x0.segment<2>(2 * t) = kStart + (kGoal - kStart) * (t / (kT - 1.0));
  vkc::ScoSettings settings;
  settings.record_iterates = true;
  std::printf("%4s %4s %12s %12s %10s %10s %9s %7s %s\n", "iter", "pen", "merit", "model impr.", "ratio", "trust",
              "worst", "QP it.", "step");
  settings.callback = [&settings](const vkc::ScoIterationRecord& r) {
    const char* step = r.accepted ? "accepted"
                       : r.model_improvement < settings.min_approx_improve ? "converged (tiny model improvement)"
                                                                            : "rejected, shrink";
    std::printf("%4d %4d %12.6f %12.3e %10.3f %10.2e %9.2e %7d %s%s\n", r.iteration, r.penalty_iteration, r.merit,
                r.model_improvement, r.ratio, r.trust_radius, r.worst_violation, r.qp_iterations, step,
                r.second_order_correction ? " (second-order correction)" : "");
  };
  const vkc::ScoResult result = vkc::solveSco(problem, x0, settings);

  std::printf("\nstatus %s: %s\n", vkc::toString(result.status), result.reason.c_str());
  std::printf("cost %.6f (straight line: %.6f), worst violation %.2e, %d SQP iterations, %d QP solves\n",
              result.cost, 1.0 / (kT - 1), result.worst_violation, result.iterations, result.qp_solves);
  std::printf("time %.2f ms: %.2f ms in QP solves, %.2f ms in term callbacks\n", 1e3 * result.total_time,
              1e3 * result.qp_time, 1e3 * result.callback_time);
  double clearance = inf;
  for (int t = 0; t < kT; ++t)
    clearance = std::min(clearance, (result.x.segment<2>(2 * t) - kCenter).norm() - kRadius);
  std::printf("smallest waypoint clearance %.4f (required %.4f)\n", clearance, kSafety);

  // [output] Accepted iterates: the initial line, then every accepted trial point.
  std::vector<Eigen::VectorXd> iterates{x0.cwiseMax(lb).cwiseMin(ub)};
  for (const vkc::ScoIterationRecord& r : result.history)
    if (r.accepted) iterates.push_back(r.x);
  writeSvg(out / "iterates.svg", iterates);
  std::ofstream csv(out / "iterates.csv");
  csv << "iterate,waypoint,x,y\n";
  for (std::size_t k = 0; k < iterates.size(); ++k)
    for (int t = 0; t < kT; ++t) csv << k << "," << t << "," << iterates[k][2 * t] << "," << iterates[k][2 * t + 1] << "\n";
  std::cout << "wrote " << (out / "iterates.svg").string() << " and " << (out / "iterates.csv").string() << " ("
            << iterates.size() << " iterates)\n";
  return result.status == vkc::ScoStatus::Converged ? 0 : 1;
}
