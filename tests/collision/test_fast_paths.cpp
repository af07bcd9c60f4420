// Closed-form / finite-candidate narrow-phase paths: capsule–box (segment–box distance minus the radius; SAT when
// the axis enters the box), cylinder–box (finite candidates plus four great circles), sphere–cylinder. Oracles:
// analytic configurations, an independent segment-sampling distance, a dense direction grid of the projection
// overlap (an upper bound of the depth: the reported depth must not exceed it), FCL's boolean collision test
// (moving B by depth + eps along the normal separates), and central finite differences of the distance gradient.
#include <catch2/catch.hpp>

#include "collision_helpers.hpp"

using namespace vkc;
using namespace vkc::testing;

namespace {

bool collidingAfter(const std::shared_ptr<fcl::CollisionGeometryd>& a, const Eigen::Isometry3d& ta,
                    const std::shared_ptr<fcl::CollisionGeometryd>& b, Eigen::Isometry3d tb,
                    const Eigen::Vector3d& shift) {
  tb.translation() += shift;
  return fclColliding(a, ta, b, tb);
}

// support value max_{x in S} u.x, written independently of the library
double supportOf(const Shape& s, const Eigen::Isometry3d& T, const Eigen::Vector3d& u) {
  const Eigen::Vector3d l = T.linear().transpose() * u;
  double h = u.dot(T.translation());
  switch (s.type) {
    case ShapeType::Box: return h + 0.5 * (s.size.array() * l.array().abs()).sum();
    case ShapeType::Cylinder: return h + 0.5 * s.length * std::abs(l.z()) + s.radius * std::hypot(l.x(), l.y());
    case ShapeType::Capsule: return h + 0.5 * s.length * std::abs(l.z()) + s.radius;
    default: return h + s.radius;
  }
}

// min over a dense Fibonacci grid of directions (plus a local polish of the best) of the projection overlap:
// an upper bound of the penetration depth, close to it
double denseOverlapMin(const Shape& sa, const Eigen::Isometry3d& ta, const Shape& sb, const Eigen::Isometry3d& tb) {
  auto ov = [&](const Eigen::Vector3d& u) { return supportOf(sa, ta, u) + supportOf(sb, tb, -u); };
  const int n = 20000;
  double best = 1e300;
  Eigen::Vector3d ub = Eigen::Vector3d::UnitX();
  const double golden = 3.14159265358979323846 * (3.0 - std::sqrt(5.0));
  for (int i = 0; i < n; ++i) {
    const double z = 1.0 - (2.0 * i + 1.0) / n, r = std::sqrt(1.0 - z * z), phi = golden * i;
    const Eigen::Vector3d u(r * std::cos(phi), r * std::sin(phi), z);
    const double o = ov(u);
    if (o < best) {
      best = o;
      ub = u;
    }
  }
  // random local polish (compass search on the sphere)
  double step = 0.03;
  std::mt19937 rng(5);
  while (step > 1e-9) {
    bool improved = false;
    for (int k = 0; k < 200 && !improved; ++k) {
      const Eigen::Vector3d v = (ub + step * Eigen::Vector3d::Random()).normalized();
      const double o = ov(v);
      if (o < best) {
        best = o;
        ub = v;
        improved = true;
      }
    }
    if (!improved) step *= 0.7;
  }
  return best;
}

// signed distance capsule-box while the capsule's axis stays outside the box: sampled segment-to-box distance
double sampledCapsuleBox(const Shape& cap, const Eigen::Isometry3d& tc, const Shape& box, const Eigen::Isometry3d& tbx) {
  const Eigen::Vector3d h = 0.5 * box.size;
  auto dist = [&](double s) {
    const Eigen::Vector3d p = tbx.inverse() * (tc * Eigen::Vector3d(0, 0, (s - 0.5) * cap.length));
    return (p - p.cwiseMax(-h).cwiseMin(h)).norm();
  };
  double best = 1e300, sb = 0.0;
  for (int k = 0; k <= 4000; ++k)
    if (dist(k / 4000.0) < best) {
      best = dist(k / 4000.0);
      sb = k / 4000.0;
    }
  double lo = std::max(0.0, sb - 1.0 / 4000), hi = std::min(1.0, sb + 1.0 / 4000);
  for (int it = 0; it < 100; ++it) {
    const double m1 = lo + (hi - lo) / 3, m2 = hi - (hi - lo) / 3;
    if (dist(m1) < dist(m2)) hi = m2; else lo = m1;
  }
  return std::min(best, dist(0.5 * (lo + hi))) - cap.radius;
}

detail::PairDistance query(const Shape& sa, const Eigen::Isometry3d& ta, const Shape& sb, const Eigen::Isometry3d& tb) {
  auto ga = detail::makeFclGeometry(sa, "a"), gb = detail::makeFclGeometry(sb, "b");
  fcl::CollisionObjectd oa(ga, ta), ob(gb, tb);
  return detail::pairDistance(oa, ob);
}

}  // namespace

TEST_CASE("capsule-box and cylinder-box: analytic configurations", "[collision][fastpath]") {
  const Shape box = Shape::box(2.0, 2.0, 1.0);
  const Eigen::Isometry3d I = Eigen::Isometry3d::Identity();
  SECTION("capsule lying on the top face, shallow") {
    const Shape cap = Shape::capsule(0.1, 0.6);
    const Eigen::Isometry3d tc = pose(0.2, -0.1, 0.5 + 0.1 - 0.03, 0.4, M_PI / 2);
    for (bool box_first : {true, false}) {
      const auto pd = box_first ? query(box, I, cap, tc) : query(cap, tc, box, I);
      CHECK(pd.distance == Approx(-0.03).margin(1e-12));
      CHECK(pd.normal.isApprox(Eigen::Vector3d(0, 0, box_first ? 1.0 : -1.0), 1e-12));
      CHECK((pd.point_b - pd.point_a - pd.distance * pd.normal).norm() < 1e-12);
    }
  }
  SECTION("capsule whose axis is inside the box (SAT branch)") {
    const Shape cap = Shape::capsule(0.05, 0.4);
    const auto pd = query(box, I, cap, pose(0.1, 0.3, 0.45, 0.7, M_PI / 2));  // axis 5 cm below the top face
    CHECK(pd.distance == Approx(-0.1).margin(1e-12));
    CHECK(pd.normal.isApprox(Eigen::Vector3d::UnitZ(), 1e-12));
    CHECK((pd.point_b - pd.point_a - pd.distance * pd.normal).norm() < 1e-12);
  }
  SECTION("capsule separated above an edge") {
    const Shape cap = Shape::capsule(0.1, 0.5);
    // axis parallel to the edge x = 1, z = 0.5, at 0.3 m diagonal distance
    const double s = 0.3 / std::sqrt(2.0);
    const auto pd = query(cap, pose(1.0 + s, 0.0, 0.5 + s, 0.0, 0.0, M_PI / 2), box, I);
    CHECK(pd.distance == Approx(0.2).margin(1e-12));
    CHECK(pd.normal.isApprox(-Eigen::Vector3d(1, 0, 1).normalized(), 1e-12));
  }
  SECTION("cylinder standing on the top face") {
    const Shape cyl = Shape::cylinder(0.1, 0.4);
    for (bool box_first : {true, false}) {
      const Eigen::Isometry3d tc = pose(-0.3, 0.2, 0.5 + 0.2 - 0.05, 0.3);
      const auto pd = box_first ? query(box, I, cyl, tc) : query(cyl, tc, box, I);
      CHECK(pd.distance == Approx(-0.05).margin(1e-9));
      CHECK(pd.normal.isApprox(Eigen::Vector3d(0, 0, box_first ? 1.0 : -1.0), 1e-9));
      CHECK((pd.point_b - pd.point_a - pd.distance * pd.normal).norm() < 1e-9);
    }
  }
  SECTION("tilted cylinder resting on its rim") {
    const Shape cyl = Shape::cylinder(0.1, 0.4);
    const double th = 0.5, lowest = 0.2 * std::cos(th) + 0.1 * std::sin(th);
    const auto pd = query(box, I, cyl, pose(0.1, 0.0, 0.5 + lowest - 0.02, 0.2, th));
    CHECK(pd.distance == Approx(-0.02).margin(1e-9));
    CHECK(pd.normal.isApprox(Eigen::Vector3d::UnitZ(), 1e-9));
    // the witness point on the cylinder is its lowest rim point, 2 cm below the face
    CHECK(std::min(pd.point_a.z(), pd.point_b.z()) == Approx(0.48).margin(1e-9));
  }
  SECTION("cylinder lying across a box edge, side against the side face") {
    const Shape cyl = Shape::cylinder(0.1, 0.6);
    const auto pd = query(box, I, cyl, pose(1.0 + 0.1 - 0.04, 0.0, 0.1, 0.0, 0.0, M_PI / 2));
    CHECK(pd.distance == Approx(-0.04).margin(1e-9));
    CHECK(pd.normal.isApprox(Eigen::Vector3d::UnitX(), 1e-9));
  }
  SECTION("sphere inside a cylinder near its side, and outside its rim") {
    const Shape cyl = Shape::cylinder(0.2, 0.6), sph = Shape::sphere(0.05);
    const Eigen::Isometry3d tc = pose(0.1, 0.2, 0.3, 0.4, 0.3, 0.2);
    auto pd = query(cyl, tc, sph, tc * pose(0.15, 0.0, 0.1));
    CHECK(pd.distance == Approx(-0.1).margin(1e-12));
    CHECK(pd.normal.isApprox(tc.linear() * Eigen::Vector3d::UnitX(), 1e-12));
    pd = query(sph, tc * pose(0.0, 0.2 + 0.03, 0.3 + 0.04), cyl, tc);
    CHECK(pd.distance == Approx(0.05 - 0.05).margin(1e-12));
    pd = query(sph, tc * pose(0.0, 0.2 + 0.06, 0.3 + 0.08), cyl, tc);
    CHECK(pd.distance == Approx(0.1 - 0.05).margin(1e-12));
    CHECK(pd.normal.isApprox(-(tc.linear() * Eigen::Vector3d(0, 0.6, 0.8)), 1e-12));
  }
}

TEST_CASE("capsule-box, cylinder-box, sphere-cylinder: random pairs against oracles", "[collision][fastpath]") {
  std::mt19937 rng(31);
  std::uniform_real_distribution<double> s(0.05, 0.3);
  int pen[3] = {0, 0, 0}, sep[3] = {0, 0, 0}, axis_inside = 0;
  double worst_gap[3] = {0, 0, 0};
  for (int kind = 0; kind < 3; ++kind)
    for (int trial = 0; trial < 150; ++trial) {
      Shape sa, sb;
      if (kind == 0) { sa = Shape::capsule(s(rng), 2 * s(rng)); sb = Shape::box(s(rng), s(rng), 2 * s(rng)); }
      if (kind == 1) { sa = Shape::cylinder(s(rng), 2 * s(rng)); sb = Shape::box(2 * s(rng), s(rng), s(rng)); }
      if (kind == 2) { sa = Shape::sphere(s(rng)); sb = Shape::cylinder(s(rng), 2 * s(rng)); }
      const bool swap = trial % 2 == 1;
      if (swap) std::swap(sa, sb);
      const Eigen::Isometry3d ta = randomPose(rng, 0.0), tb = randomPose(rng, 0.3);
      const auto pd = query(sa, ta, sb, tb);
      CAPTURE(kind, trial, pd.distance, pd.normal.transpose());
      REQUIRE(pd.valid);
      CHECK(std::abs(pd.normal.norm() - 1.0) < 1e-9);
      CHECK((pd.point_b - pd.point_a - pd.distance * pd.normal).norm() < 1e-9);
      auto ga = detail::makeFclGeometry(sa, "a"), gb = detail::makeFclGeometry(sb, "b");
      if (kind == 0) {
        const bool cap_a = sa.type == ShapeType::Capsule;
        const double sampled = cap_a ? sampledCapsuleBox(sa, ta, sb, tb) : sampledCapsuleBox(sb, tb, sa, ta);
        const double r = cap_a ? sa.radius : sb.radius;
        if (sampled > -r + 1e-6) CHECK(pd.distance == Approx(sampled).margin(1e-7));
        else ++axis_inside;
      }
      if (pd.distance > 1e-4) {
        ++sep[kind];
        CHECK_FALSE(collidingAfter(ga, ta, gb, tb, Eigen::Vector3d::Zero()));
        // closest points: moving B by -(d - eps) n makes it collide (d is not too large)
        CHECK(collidingAfter(ga, ta, gb, tb, -(pd.distance + 1e-4) * pd.normal));
        continue;
      }
      if (pd.distance > -1e-4) continue;
      ++pen[kind];
      const double depth = -pd.distance;
      CHECK(collidingAfter(ga, ta, gb, tb, Eigen::Vector3d::Zero()));
      CHECK_FALSE(collidingAfter(ga, ta, gb, tb, (depth + 1e-5) * pd.normal));  // the depth suffices
      const double grid = denseOverlapMin(sa, ta, sb, tb);                      // >= true depth, close to it
      CHECK(depth <= grid + 1e-9);                                              // never above the oracle
      worst_gap[kind] = std::max(worst_gap[kind], grid - depth);
      CHECK(grid - depth < 2e-3);  // and close to it (the grid's resolution; the FCL check below is the tight one)
      // no shorter translation separates: 60 random directions and 20 perturbations of the normal
      int separated = 0;
      for (int k = 0; k < 80; ++k) {
        const Eigen::Vector3d u = k < 60 ? Eigen::Vector3d(Eigen::Vector3d::Random().normalized())
                                         : Eigen::Vector3d((pd.normal + 0.05 * Eigen::Vector3d::Random()).normalized());
        separated += !collidingAfter(ga, ta, gb, tb, std::max(depth - 2e-4, 0.0) * u);
      }
      CHECK(separated == 0);
    }
  INFO("penetrating " << pen[0] << " " << pen[1] << " " << pen[2] << ", separated " << sep[0] << " " << sep[1] << " "
                      << sep[2] << ", capsule axis inside the box " << axis_inside << ", largest oracle gap "
                      << worst_gap[0] << " " << worst_gap[1] << " " << worst_gap[2]);
  for (int k = 0; k < 3; ++k) {
    CHECK(pen[k] >= 30);
    CHECK(sep[k] >= 10);
  }
  CHECK(axis_inside >= 5);
}

TEST_CASE("capsule-box and cylinder-box signed distance: continuous across contact", "[collision][fastpath]") {
  const Shape box = Shape::box(0.8, 0.6, 0.5);
  const Eigen::Isometry3d tb = pose(0.0, 0.0, 0.0, 0.3, 0.1, -0.2);
  for (const Shape& round : {Shape::capsule(0.07, 0.3), Shape::cylinder(0.07, 0.3)}) {
    const Eigen::Vector3d dir = Eigen::Vector3d(1.0, 0.4, 0.3).normalized();
    double prev = std::numeric_limits<double>::quiet_NaN();
    for (int k = 0; k <= 400; ++k) {  // slide the shape from deep inside to outside the box
      const double t = -0.1 + 0.8 * k / 400.0;
      const auto pd = query(round, pose(t * dir.x(), t * dir.y(), t * dir.z(), 0.5, 0.7, 0.2), box, tb);
      CAPTURE(k, t, pd.distance, prev);
      if (!std::isnan(prev)) CHECK(std::abs(pd.distance - prev) <= 0.8 / 400.0 + 1e-9);  // 1-Lipschitz in t
      prev = pd.distance;
    }
    CHECK(prev > 0.0);
  }
}

TEST_CASE("distance gradient of capsule-box and cylinder-box pairs vs central finite differences",
          "[collision][fastpath][gradient]") {
  std::mt19937 rng(17);
  std::uniform_real_distribution<double> ux(-0.45, 0.45), ua(-3.0, 3.0);
  const double h = 1e-6;
  for (const Shape& round : {Shape::capsule(0.08, 0.35), Shape::cylinder(0.08, 0.35)}) {
    const Model model = floatingShape(round);
    Data data(model);
    CollisionScene scene(model);
    scene.addObstacle("box", Shape::box(0.6, 0.5, 0.4), pose(0.0, 0.0, 0.0, 0.2, 0.1, 0.05));
    int checked_pen = 0, checked_sep = 0, ok = 0, total = 0;
    for (int trial = 0; trial < 120; ++trial) {
      const Eigen::VectorXd q = poseQ(ux(rng), ux(rng), ux(rng), ua(rng), ua(rng), ua(rng));
      forwardKinematics(model, data, q);
      scene.update(model, data);
      const auto cs = scene.contacts(0.1);
      if (cs.size() != 1 || std::abs(cs[0].distance) < 2e-3) continue;
      const Eigen::RowVectorXd g = distanceGradient(model, data, cs[0]);
      Eigen::RowVectorXd fd(model.nq());
      for (int i = 0; i < model.nq(); ++i) {
        Eigen::VectorXd qp = q, qm = q;
        qp[i] += h;
        qm[i] -= h;
        fd[i] = (pairDistanceAt(model, data, scene, qp, keyOf(cs[0])) -
                 pairDistanceAt(model, data, scene, qm, keyOf(cs[0]))) / (2 * h);
      }
      const double err = (g - fd).lpNorm<Eigen::Infinity>();
      CAPTURE(trial, cs[0].distance, g, fd, err);
      if (cs[0].distance < 0.0 || round.type == ShapeType::Capsule) {
        // closed-form / finite-candidate paths: exact, smooth away from kinks
        ++total;
        ok += err < 1e-4 * std::max(1.0, fd.lpNorm<Eigen::Infinity>());
      } else {
        // separated cylinder-box: FCL's GJK (libccd), whose closest points are less precise
        CHECK(err < 2e-2);
      }
      ++(cs[0].distance < 0 ? checked_pen : checked_sep);
    }
    INFO("shape " << static_cast<int>(round.type) << ": gradient matches in " << ok << " of " << total);
    CHECK(ok >= 0.98 * total);
    CHECK(checked_pen >= 20);
    CHECK(checked_sep >= 10);
  }
}
