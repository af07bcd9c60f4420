// Penetration depth of random convex primitive pairs, checked with FCL's boolean collision test as the oracle:
// moving B by (depth + eps) along the normal separates the pair (the depth suffices) and moving it by
// (depth - eps) along any of many directions leaves it colliding (the depth is minimal). Plus an analytic
// capsule-capsule oracle and the sign/continuity of the distance through contact.
#include <catch2/catch.hpp>

#include "collision_helpers.hpp"

using namespace vkc;
using namespace vkc::testing;

namespace {

Shape randomShape(std::mt19937& rng, int kind) {
  std::uniform_real_distribution<double> s(0.05, 0.3);
  switch (kind) {
    case 0: return Shape::box(s(rng), s(rng), s(rng));
    case 1: return Shape::cylinder(s(rng), s(rng) * 2);
    case 2: return Shape::capsule(s(rng), s(rng) * 2);
    default: return Shape::sphere(s(rng));
  }
}

// distance between segments [p0,p1] and [q0,q1] by dense sampling plus ternary refinement (oracle)
double segmentDistance(const Eigen::Vector3d& p0, const Eigen::Vector3d& p1, const Eigen::Vector3d& q0,
                       const Eigen::Vector3d& q1) {
  auto pointSeg = [&](const Eigen::Vector3d& p) {
    const Eigen::Vector3d d = q1 - q0;
    const double t = std::clamp((p - q0).dot(d) / d.squaredNorm(), 0.0, 1.0);
    return (q0 + t * d - p).norm();
  };
  double lo = 0, hi = 1;
  double best = 1e9;
  for (int k = 0; k <= 1000; ++k) best = std::min(best, pointSeg(p0 + (k / 1000.0) * (p1 - p0)));
  // the function of s is convex: ternary search
  for (int it = 0; it < 200; ++it) {
    const double m1 = lo + (hi - lo) / 3, m2 = hi - (hi - lo) / 3;
    if (pointSeg(p0 + m1 * (p1 - p0)) < pointSeg(p0 + m2 * (p1 - p0))) hi = m2; else lo = m1;
  }
  return std::min(best, pointSeg(p0 + lo * (p1 - p0)));
}

}  // namespace

TEST_CASE("penetration depth is sufficient and minimal for random primitive pairs", "[collision][penetration]") {
  std::mt19937 rng(2024);
  int checked = 0, minimal = 0;
  for (int kind_a = 0; kind_a < 4; ++kind_a)
    for (int kind_b = 0; kind_b < 3; ++kind_b)
      for (int trial = 0; trial < 40; ++trial) {
        const Shape sa = randomShape(rng, kind_a), sb = randomShape(rng, kind_b);
        const Eigen::Isometry3d ta = randomPose(rng, 0.0), tb = randomPose(rng, 0.25);
        auto ga = detail::makeFclGeometry(sa, "a"), gb = detail::makeFclGeometry(sb, "b");
        fcl::CollisionObjectd oa(ga, ta), ob(gb, tb);
        const detail::PairDistance pd = detail::pairDistance(oa, ob);
        if (!(pd.distance < -1e-3)) continue;
        ++checked;
        CAPTURE(kind_a, kind_b, trial, pd.distance, pd.normal.transpose());
        CHECK((pd.point_b - pd.point_a - pd.distance * pd.normal).norm() < 1e-9);
        const double depth = -pd.distance;
        Eigen::Isometry3d moved = tb;
        moved.translation() += (depth + 1e-4) * pd.normal;
        CHECK_FALSE(fclColliding(ga, ta, gb, moved));  // the depth suffices along the normal
        // and no shorter translation separates: 60 random directions plus perturbations of the normal
        int separated = 0;
        for (int k = 0; k < 80; ++k) {
          Eigen::Vector3d u;
          if (k < 60) {
            u = Eigen::Vector3d::Random().normalized();
          } else {
            u = (pd.normal + 0.05 * Eigen::Vector3d::Random()).normalized();
          }
          Eigen::Isometry3d m = tb;
          m.translation() += std::max(depth - 2e-4, 0.0) * u;
          separated += !fclColliding(ga, ta, gb, m);
        }
        // exact: box-box (SAT), sphere with anything (FCL's routines, closed-form sphere-cylinder), capsule-box
        // (segment-box distance / SAT) and cylinder-box (finite candidates and great circles); for cylinder and
        // capsule pairs the depth is a local minimum of the projection overlap: never too small (the line above),
        // rarely too large
        const auto round = [](int k) { return k == 1 || k == 2; };
        const bool exact = !(round(kind_a) && round(kind_b));
        if (exact) CHECK(separated == 0);
        minimal += separated == 0;
      }
  INFO("minimal depth in " << minimal << " of " << checked);
  CHECK(minimal >= 0.9 * checked);
  CHECK(checked > 150);
}

TEST_CASE("capsule-capsule signed distance against the segment-distance formula", "[collision][penetration]") {
  std::mt19937 rng(99);
  std::uniform_real_distribution<double> ur(0.05, 0.2), ul(0.1, 0.6);
  int pen = 0, sep = 0;
  for (int trial = 0; trial < 150; ++trial) {
    const double r1 = ur(rng), r2 = ur(rng), l1 = ul(rng), l2 = ul(rng);
    const Eigen::Isometry3d ta = randomPose(rng, 0.0), tb = randomPose(rng, 0.4);
    auto ga = detail::makeFclGeometry(Shape::capsule(r1, l1), "a");
    auto gb = detail::makeFclGeometry(Shape::capsule(r2, l2), "b");
    fcl::CollisionObjectd oa(ga, ta), ob(gb, tb);
    const detail::PairDistance pd = detail::pairDistance(oa, ob);
    const Eigen::Vector3d a0 = ta * Eigen::Vector3d(0, 0, -l1 / 2), a1 = ta * Eigen::Vector3d(0, 0, l1 / 2);
    const Eigen::Vector3d b0 = tb * Eigen::Vector3d(0, 0, -l2 / 2), b1 = tb * Eigen::Vector3d(0, 0, l2 / 2);
    const double seg = segmentDistance(a0, a1, b0, b1);
    if (seg < 1e-3) continue;  // axes crossing: the formula no longer gives the depth
    const double expected = seg - r1 - r2;
    CAPTURE(trial, expected, pd.distance);
    CHECK(pd.distance == Approx(expected).margin(2e-6));
    ++(expected < 0 ? pen : sep);
  }
  CHECK(pen > 20);
  CHECK(sep > 20);
}
