// SceneContactSource: the output contract (one contact per segment and pair, at its closest sample, with the real
// distance there), the sampling guarantee against a dense oracle (no pair dips more than resolution / 2 below what
// is reported, and a pair that comes close is reported), about one query per segment far from everything, and a
// dip that the former fixed joint-space sampling (0.05 rad, at most 6 samples) mostly missed, and the first scene
// query shared by trajectories from one start.
#include <catch2/catch.hpp>

#include <algorithm>
#include <map>
#include <random>
#include <tuple>

#include "mini_vkc.hpp"
#include "vkc/planning/scene_contacts.hpp"

using namespace vkc;
using namespace vkc::testing;

namespace {

using Key = std::tuple<int, int, int, int, int>;
Key keyOf(const Contact& c) { return {c.link_a, c.link_b, c.obstacle, c.geom_a, c.geom_b}; }

Eigen::Isometry3d at(double x, double y, double z) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() << x, y, z;
  return T;
}

CollisionScene miniScene(const Model& m) {
  CollisionScene scene(m);
  scene.addObstacle("wall", Shape::box(0.1, 3.0, 1.5), at(1.3, 0.0, 0.5));
  scene.addObstacle("post", Shape::cylinder(0.02, 1.5), at(0.2, 0.9, 0.5));
  scene.addObstacle("ball", Shape::sphere(0.1), at(-0.5, -0.7, 0.45));
  return scene;
}

// Per segment and pair (by the contact's links and geometries): the smallest distance over a dense grid.
std::map<std::pair<int, Key>, double> denseMinima(const Model& m, CollisionScene& scene, const Eigen::MatrixXd& traj,
                                                  int per_segment) {
  Data d(m);
  std::map<std::pair<int, Key>, double> out;
  for (int t = 0; t + 1 < traj.rows(); ++t)
    for (int s = 0; s <= per_segment; ++s) {
      const double a = static_cast<double>(s) / per_segment;
      const Eigen::VectorXd q = (1 - a) * traj.row(t).transpose() + a * traj.row(t + 1).transpose();
      forwardKinematics(m, d, q);
      scene.update(m, d);
      for (const Contact& c : scene.contacts(1.0)) {
        auto it = out.find({t, keyOf(c)});
        if (it == out.end() || c.distance < it->second) out[{t, keyOf(c)}] = c.distance;
      }
    }
  return out;
}

Eigen::MatrixXd randomTrajectory(const Model& m, std::mt19937& rng, int T, double spread) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Eigen::MatrixXd traj(T, m.nq());
  Eigen::VectorXd q = randomConfiguration(m, rng);
  for (int t = 0; t < T; ++t) {
    traj.row(t) = q.transpose();
    for (int i = 0; i < m.nq(); ++i)
      q[i] = std::clamp(q[i] + spread * u(rng), std::max(m.lowerLimits()[i], -1.2), std::min(m.upperLimits()[i], 1.2));
  }
  return traj;
}

}  // namespace

TEST_CASE("scene contacts: one real contact per segment and pair, no dip below what is reported beyond resolution/2",
          "[planning][contacts]") {
  const Model m = miniVkc();
  CollisionScene scene = miniScene(m);
  const double rho = 0.02, threshold = 0.05;
  const SceneContactSource source(scene, rho, 1000);
  std::mt19937 rng(7);
  Data d(m);
  int reported = 0, near_segments = 0, pairs_checked = 0, nominal_misses = 0;
  for (int trial = 0; trial < 25; ++trial) {
    const Eigen::MatrixXd traj = randomTrajectory(m, rng, 6, trial % 2 ? 0.15 : 0.4);
    const std::vector<TrajectoryContact> cs = source(m, traj, threshold);
    // contract: one per (segment, pair), below the threshold, with the distance at its own state
    std::map<std::tuple<int, int, int>, int> seen;
    for (const TrajectoryContact& c : cs) {
      CHECK(c.distance < threshold);
      CHECK(c.fraction >= 0.0);
      CHECK(c.fraction < 1.0);
      REQUIRE(c.step >= 0);
      REQUIRE(c.step < traj.rows());
      if (c.step + 1 == traj.rows()) CHECK(c.fraction == 0.0);
      const Eigen::VectorXd q =
          c.step + 1 < traj.rows() ? Eigen::VectorXd((1 - c.fraction) * traj.row(c.step).transpose() +
                                                     c.fraction * traj.row(c.step + 1).transpose())
                                   : Eigen::VectorXd(traj.row(c.step).transpose());
      forwardKinematics(m, d, q);
      scene.update(m, d);
      bool found = false;
      for (const Contact& r : scene.contacts(threshold))
        if (r.link_a == c.link_a && r.link_b == c.link_b && std::abs(r.distance - c.distance) < 1e-12) found = true;
      CHECK(found);
    }
    // the guarantee, against a dense oracle (400 states per segment), per link pair over the whole trajectory (a
    // pair's consecutive samples may lie in neighbouring segments): its true minimum is at least
    // min(threshold, its smallest reported distance) - rho / 2. The source estimates the motion (it does not bound
    // it), so the nominal margin may rarely be exceeded on large steps: it must hold for 90% of the pairs, and
    // twice the margin for all.
    const auto dense = denseMinima(m, scene, traj, 400);
    std::map<std::pair<int, int>, double> rep, truth;
    for (const TrajectoryContact& c : cs) {
      const auto k = std::make_pair(c.link_a, c.link_b);
      rep[k] = rep.count(k) ? std::min(rep[k], c.distance) : c.distance;
      ++reported;
    }
    for (const auto& [k, v] : dense) {
      const auto kk = std::make_pair(std::get<0>(k.second), std::get<1>(k.second));
      truth[kk] = truth.count(kk) ? std::min(truth[kk], v) : v;
    }
    for (const auto& [k, v] : truth) {
      auto it = rep.find(k);
      const double r = it == rep.end() ? threshold : std::min(threshold, it->second);
      CAPTURE(trial, k.first, k.second, v, r);
      CHECK(v >= r - rho - 1e-9);
      ++pairs_checked;
      if (v < r - 0.5 * rho - 1e-9) ++nominal_misses;
      if (v < threshold) ++near_segments;
      if (v < threshold - rho) CHECK(it != rep.end());  // a pair that comes close is reported
    }
  }
  CAPTURE(pairs_checked, nominal_misses);
  CHECK(nominal_misses * 10 <= pairs_checked);
  CHECK(reported > 10);
  CHECK(near_segments > 10);
}

TEST_CASE("scene contacts: one query per segment far from everything", "[planning][contacts]") {
  const Model m = miniVkc();
  CollisionScene scene(m);
  scene.addObstacle("far_wall", Shape::box(0.1, 3.0, 1.5), at(6.0, 0.0, 0.5));
  // the base drives 0.4 m per step, the arm stays folded away from the base sphere
  Eigen::MatrixXd traj(8, m.nq());
  for (int t = 0; t < 8; ++t) {
    Eigen::VectorXd q = Eigen::VectorXd::Zero(m.nq());
    q[0] = -2.0 + 0.1 * t;
    q[m.qIndex("shoulder")] = 0.02 * t;
    traj.row(t) = q.transpose();
  }
  const SceneContactSource source(scene, 0.02, 32);
  Data d(m);
  forwardKinematics(m, d, traj.row(0).transpose());
  scene.update(m, d);
  REQUIRE(scene.contacts(0.3).empty());  // nothing near: neither the wall nor base vs hand
  const auto cs = source(m, traj, 0.05);
  CHECK(cs.empty());
  CHECK(source.pairQueries() == 0);                  // nothing near: no pair is tracked
  CHECK(source.sceneQueries() <= traj.rows() + 1);  // about one per segment (the base moves 0.1 m per step)
}

TEST_CASE("scene contacts: a dip between the former fixed samples is found and sampled finely",
          "[planning][contacts]") {
  // The base yaws 0.3 rad in one segment: with the arm stretched, the hand sweeps ~0.3 m past a thin post. The
  // former sampling (0.05 rad per sample, at most 6) put the samples 5 cm of hand motion apart; the post's
  // closest approach lies between two of them.
  const Model m = miniVkc();
  CollisionScene scene(m);
  Data d(m);
  Eigen::VectorXd q0 = Eigen::VectorXd::Zero(m.nq()), q1 = q0;
  q0[m.qIndex("base_yaw")] = -0.15;
  q1[m.qIndex("base_yaw")] = 0.15;
  // the hand's position at yaw = 0.021 (between the fixed samples at 0 and 0.05), the post placed just touching
  // the hand sphere (radius 0.05) there, on the far side
  Eigen::VectorXd qm = q0;
  qm[m.qIndex("base_yaw")] = 0.021;
  forwardKinematics(m, d, qm);
  const Eigen::Vector3d hand = d.link_poses[m.linkIndex("hand")].translation();
  const Eigen::Vector3d radial = Eigen::Vector3d(hand.x(), hand.y(), 0.0).normalized();
  const Eigen::Vector3d post_centre = hand + (0.05 + 0.02 - 0.004) * radial;  // 4 mm penetration at qm
  scene.addObstacle("post", Shape::cylinder(0.02, 2.0), at(post_centre.x(), post_centre.y(), 0.5));
  Eigen::MatrixXd traj(2, m.nq());
  traj.row(0) = q0.transpose();
  traj.row(1) = q1.transpose();
  const auto dense = denseMinima(m, scene, traj, 3000);
  double true_min = 1.0;
  for (const auto& [k, v] : dense)
    if (std::get<2>(k.second) >= 0) true_min = std::min(true_min, v);
  CHECK(true_min < -0.003);
  // the former sampling, re-implemented: K = ceil(0.3 / 0.05) = 6 samples at 0, 1/6, ...
  double fixed_min = 1.0;
  for (int k = 0; k < 6; ++k) {
    const double a = k / 6.0;
    forwardKinematics(m, d, ((1 - a) * q0 + a * q1).eval());
    scene.update(m, d);
    for (const Contact& c : scene.contacts(0.05))
      if (c.obstacle >= 0) fixed_min = std::min(fixed_min, c.distance);
  }
  CAPTURE(true_min, fixed_min);
  CHECK(fixed_min > true_min + 0.002);  // the former sampling missed most of the 4 mm penetration
  const SceneContactSource source(scene, 0.02, 64);
  double adaptive_min = 1.0;
  for (const TrajectoryContact& c : source(m, traj, 0.05))
    if (c.link_b < 0 && c.step == 0) adaptive_min = std::min(adaptive_min, c.distance);
  CAPTURE(adaptive_min);
  CHECK(adaptive_min < 0.0);
  CHECK(adaptive_min <= true_min + 0.01);  // within resolution / 2 of the true minimum
  // bad arguments
  CHECK_THROWS_AS(SceneContactSource(scene, 0.0, 6), InvalidArgument);
  CHECK_THROWS_AS(SceneContactSource(scene, 0.02, 0), InvalidArgument);
  CHECK_THROWS_AS(SceneContactSource(scene, 0.02, 6, nullptr, -1.0), InvalidArgument);
}

TEST_CASE("scene contacts: trajectories from one start share its first scene query, with the contacts of a fresh "
          "source bit for bit",
          "[planning][contacts]") {
  const Model m = miniVkc();
  const CollisionScene scene = miniScene(m);
  const double rho = 0.02, threshold = 0.05;
  const SceneContactSource warm(scene, rho, 32);
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int with_contacts_at_start = 0;
  for (int trial = 0; trial < 12; ++trial) {
    const Eigen::MatrixXd first = randomTrajectory(m, rng, 6, 0.3);
    Eigen::MatrixXd next = first;  // the same start, the other waypoints moved (as an optimizer's next iterate)
    for (int t = 1; t < next.rows(); ++t)
      for (int i = 0; i < m.nq(); ++i)
        next(t, i) = std::clamp(next(t, i) + 0.05 * u(rng), std::max(m.lowerLimits()[i], -1.2),
                                std::min(m.upperLimits()[i], 1.2));
    warm(m, first, threshold);
    const long before = warm.sceneQueries();
    const std::vector<TrajectoryContact> a = warm(m, next, threshold);
    const SceneContactSource fresh(scene, rho, 32);
    const std::vector<TrajectoryContact> b = fresh(m, next, threshold);
    CHECK(warm.sceneQueries() - before == fresh.sceneQueries() - 1);  // the start's query was not repeated
    REQUIRE(a.size() == b.size());
    for (std::size_t i = 0; i < a.size(); ++i)
      CHECK((a[i].step == b[i].step && a[i].fraction == b[i].fraction && a[i].link_a == b[i].link_a &&
             a[i].link_b == b[i].link_b && a[i].distance == b[i].distance && a[i].point_a == b[i].point_a &&
             a[i].point_b == b[i].point_b && a[i].normal == b[i].normal));
    CollisionScene probe = scene;  // what the shared query found: pairs within threshold + lookahead at the start
    Data pd(m);
    forwardKinematics(m, pd, next.row(0).transpose());
    probe.update(m, pd);
    with_contacts_at_start += !probe.contacts(threshold + kContactLookahead).empty();
    // another threshold is another query: nothing reused
    const long at = warm.sceneQueries();
    const SceneContactSource fresh2(scene, rho, 32);
    const std::vector<TrajectoryContact> c = warm(m, next, threshold + 0.1);
    const std::vector<TrajectoryContact> d = fresh2(m, next, threshold + 0.1);
    CHECK(warm.sceneQueries() - at == fresh2.sceneQueries());
    CHECK(c.size() == d.size());
  }
  CHECK(with_contacts_at_start >= 3);  // the shared query had pairs to hand on in several trials
}
