// The GJK distance of separated convex primitives (detail/gjk.hpp) and its use in pairDistance(): distances
// against closed forms and a duality certificate, witness points on the surfaces, distance gradients against
// central finite differences, and the fallback of touching / penetrating pairs.
#include <catch2/catch.hpp>

#include <limits>

#include "collision_helpers.hpp"
#include "vkc/collision/detail/fcl_narrowphase.hpp"

using namespace vkc;
using namespace vkc::detail;
using vkc::testing::randomPose;

namespace {

using GeomPtr = std::shared_ptr<fcl::CollisionGeometryd>;
const char* kNames[4] = {"box", "cylinder", "sphere", "capsule"};

GeomPtr randomGeometry(int type, std::mt19937& rng) {
  std::uniform_real_distribution<double> s(0.04, 0.5);
  switch (type) {
    case 0: return std::make_shared<fcl::Boxd>(s(rng), s(rng), s(rng));
    case 1: return std::make_shared<fcl::Cylinderd>(0.5 * s(rng), s(rng));
    case 2: return std::make_shared<fcl::Sphered>(0.5 * s(rng));
    default: return std::make_shared<fcl::Capsuled>(0.5 * s(rng), s(rng));
  }
}

/// Independent oracle: signed distance of a world point to a posed primitive (closed forms per shape).
double pointSignedDistance(const fcl::CollisionObjectd& o, const Eigen::Vector3d& p) {
  const Eigen::Vector3d l = o.getTransform().inverse() * p;
  const fcl::CollisionGeometryd& g = *o.collisionGeometry();
  switch (g.getNodeType()) {
    case fcl::GEOM_BOX: {
      const Eigen::Vector3d q = l.cwiseAbs() - 0.5 * static_cast<const fcl::Boxd&>(g).side;
      return q.cwiseMax(0.0).norm() + std::min(q.maxCoeff(), 0.0);
    }
    case fcl::GEOM_SPHERE: return l.norm() - static_cast<const fcl::Sphered&>(g).radius;
    case fcl::GEOM_CYLINDER: {
      const auto& c = static_cast<const fcl::Cylinderd&>(g);
      const Eigen::Vector2d q(std::hypot(l.x(), l.y()) - c.radius, std::abs(l.z()) - 0.5 * c.lz);
      return q.cwiseMax(0.0).norm() + std::min(q.maxCoeff(), 0.0);
    }
    case fcl::GEOM_CAPSULE: {
      const auto& c = static_cast<const fcl::Capsuled&>(g);
      const Eigen::Vector3d a(0, 0, std::clamp(l.z(), -0.5 * c.lz, 0.5 * c.lz));
      return (l - a).norm() - c.radius;
    }
    default: return std::numeric_limits<double>::quiet_NaN();
  }
}

/// Lower bound of the distance of a separated pair: \f$\max_u -(h_A(u) + h_B(-u))\f$ over a direction grid and
/// the candidate normals of the penetration code, refined by its pattern search (any direction is a lower bound).
double dualLowerBound(const fcl::CollisionObjectd& a, const fcl::CollisionObjectd& b) {
  Support A, B;
  A.init(a);
  B.init(b);
  std::vector<Eigen::Vector3d> cand = sphereDirections();
  discreteCandidates(A, B, (B.c - A.c).normalized(), cand);
  double best = std::numeric_limits<double>::infinity();
  Eigen::Vector3d u = cand.front();
  for (const auto& c : cand)
    if (overlap(A, B, c) < best) {
      best = overlap(A, B, c);
      u = c;
    }
  best = std::min(best, refineDirection(A, B, u, 0.05));
  return -best;
}

/// Exact distance and normal derivatives: pairDistance() of A and B with B translated / rotated about its centre.
PairDistance moved(const fcl::CollisionObjectd& a, const GeomPtr& gb, const Eigen::Isometry3d& tb, int dof, double h) {
  Eigen::Isometry3d T = tb;
  const Eigen::Vector3d e = Eigen::Vector3d::Unit(dof % 3);
  if (dof < 3)
    T.translation() += h * e;
  else
    T.linear() = Eigen::AngleAxisd(h, e).toRotationMatrix() * T.linear();
  fcl::CollisionObjectd b(gb, T);
  return pairDistance(a, b);
}

}  // namespace

TEST_CASE("GJK distance of random separated primitive pairs: certificate, witness points, libccd",
          "[collision][gjk]") {
  std::mt19937 rng(20261213);
  for (int ta = 0; ta < 4; ++ta)
    for (int tb = 0; tb < 4; ++tb) {
      int count = 0;
      for (int trial = 0; trial < 2000 && count < 40; ++trial) {
        const GeomPtr ga = randomGeometry(ta, rng), gb = randomGeometry(tb, rng);
        const fcl::CollisionObjectd a(ga, randomPose(rng, 0.5)), b(gb, randomPose(rng, 0.5));
        const PairDistance pd = pairDistance(a, b);
        REQUIRE(pd.valid);
        if (pd.distance < 1e-3) continue;
        ++count;
        CAPTURE(kNames[ta], kNames[tb], trial, pd.distance, pd.normal.transpose());
        // the witness points lie on the surfaces and p_b - p_a = d n with a unit normal
        CHECK(std::abs(pointSignedDistance(a, pd.point_a)) < 1e-9);
        CHECK(std::abs(pointSignedDistance(b, pd.point_b)) < 1e-9);
        CHECK(pd.normal.norm() == Approx(1.0).margin(1e-12));
        CHECK((pd.point_b - pd.point_a - pd.distance * pd.normal).norm() < 1e-12);
        // duality certificate: the normal separates the shapes by exactly d (the points give d >= the true
        // distance, the normal's separation gives <= it)
        Support A, B;
        A.init(a);
        B.init(b);
        CHECK(-overlap(A, B, pd.normal) == Approx(pd.distance).margin(1e-10));
        // an independent lower bound (a direction search, only ~1e-4 accurate) and libccd's GJK (which may be
        // slightly too large): never below either
        const double lower = dualLowerBound(a, b);
        CHECK(pd.distance >= lower - 1e-12);
        CHECK(pd.distance <= lower + 5e-3);
        fcl::DistanceRequestd req(true, false, 0.0, 0.0, 1e-9, fcl::GST_LIBCCD);
        fcl::DistanceResultd res;
        fcl::distance(&a, &b, req, res);
        CHECK(pd.distance <= res.min_distance + 1e-9);
        CHECK(pd.distance == Approx(res.min_distance).margin(1e-5));
      }
      CHECK(count == 40);
    }
}

TEST_CASE("GJK distance against closed forms", "[collision][gjk]") {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0), s(0.05, 0.4);
  auto gjk = [](const fcl::CollisionObjectd& a, const fcl::CollisionObjectd& b) {
    const Eigen::Vector3d o = a.getTransform().translation();
    GjkShape A, B;
    REQUIRE(A.init(a, o));
    REQUIRE(B.init(b, o));
    GjkResult r = gjkDistance(A, B);
    r.point_a += o;
    r.point_b += o;
    return r;
  };
  for (int trial = 0; trial < 200; ++trial) {
    CAPTURE(trial);
    // sphere–sphere
    {
      const double ra = s(rng), rb = s(rng);
      const fcl::CollisionObjectd a(std::make_shared<fcl::Sphered>(ra), randomPose(rng, 0.6));
      const fcl::CollisionObjectd b(std::make_shared<fcl::Sphered>(rb), randomPose(rng, 0.6));
      const double d = (b.getTranslation() - a.getTranslation()).norm() - ra - rb;
      const GjkResult r = gjk(a, b);
      if (d > 1e-6) {
        REQUIRE(r.status == GjkStatus::Separated);
        CHECK(r.distance == Approx(d).margin(1e-13));
        CHECK((r.normal - (b.getTranslation() - a.getTranslation()).normalized()).norm() < 1e-12);
      } else if (d < -1e-6) {
        CHECK(r.status == GjkStatus::NotSeparated);
      }
    }
    // sphere–box: the distance of the centre to the box minus the radius
    {
      const double rs = s(rng);
      const Eigen::Vector3d side(2 * s(rng), 2 * s(rng), 2 * s(rng));
      const fcl::CollisionObjectd a(std::make_shared<fcl::Boxd>(side), randomPose(rng, 0.6));
      const fcl::CollisionObjectd b(std::make_shared<fcl::Sphered>(rs), randomPose(rng, 0.6));
      const Eigen::Vector3d l = a.getTransform().inverse() * b.getTranslation();
      const Eigen::Vector3d q = l.cwiseAbs() - 0.5 * side;
      const double d = q.cwiseMax(0.0).norm() - rs;
      const GjkResult r = gjk(a, b);
      if (d > 1e-6 && q.maxCoeff() > 0.0) {
        REQUIRE(r.status == GjkStatus::Separated);
        CHECK(r.distance == Approx(d).margin(1e-13));
      } else if (d < -1e-6) {
        CHECK(r.status == GjkStatus::NotSeparated);
      }
    }
    // box–box, axis-aligned: per-axis gaps
    {
      const Eigen::Vector3d sa(2 * s(rng), 2 * s(rng), 2 * s(rng)), sb(2 * s(rng), 2 * s(rng), 2 * s(rng));
      const Eigen::Vector3d ca(u(rng), u(rng), u(rng)), cb(u(rng), u(rng), u(rng));
      const fcl::CollisionObjectd a(std::make_shared<fcl::Boxd>(sa), Eigen::Isometry3d(Eigen::Translation3d(ca)));
      const fcl::CollisionObjectd b(std::make_shared<fcl::Boxd>(sb), Eigen::Isometry3d(Eigen::Translation3d(cb)));
      const Eigen::Vector3d gap = (cb - ca).cwiseAbs() - 0.5 * (sa + sb);
      const double d = gap.cwiseMax(0.0).norm();
      const GjkResult r = gjk(a, b);
      if (gap.maxCoeff() > 1e-6) {
        REQUIRE(r.status == GjkStatus::Separated);
        CHECK(r.distance == Approx(d).margin(1e-13));
      } else if (gap.maxCoeff() < -1e-6) {
        CHECK(r.status == GjkStatus::NotSeparated);
      }
    }
    // capsule–box and sphere–cylinder: the closed forms pairDistance() uses, against GJK called directly
    {
      const fcl::CollisionObjectd a(std::make_shared<fcl::Capsuled>(s(rng), 2 * s(rng)), randomPose(rng, 0.6));
      const fcl::CollisionObjectd b(std::make_shared<fcl::Boxd>(2 * s(rng), 2 * s(rng), 2 * s(rng)),
                                    randomPose(rng, 0.6));
      const PairDistance closed = pairDistance(a, b);
      const GjkResult r = gjk(a, b);
      if (closed.distance > 1e-6) {
        REQUIRE(r.status == GjkStatus::Separated);
        CHECK(r.distance == Approx(closed.distance).margin(1e-12));
        CHECK((r.normal - closed.normal).norm() < 1e-9);
        CHECK((r.point_a - closed.point_a).norm() < 1e-7);
      } else if (closed.distance < -1e-6) {
        CHECK(r.status == GjkStatus::NotSeparated);
      }
    }
    {
      const fcl::CollisionObjectd a(std::make_shared<fcl::Cylinderd>(s(rng), 2 * s(rng)), randomPose(rng, 0.6));
      const fcl::CollisionObjectd b(std::make_shared<fcl::Sphered>(s(rng)), randomPose(rng, 0.6));
      const PairDistance closed = pairDistance(a, b);
      const GjkResult r = gjk(a, b);
      if (closed.distance > 1e-6) {
        REQUIRE(r.status == GjkStatus::Separated);
        CHECK(r.distance == Approx(closed.distance).margin(1e-12));
        CHECK((r.normal - closed.normal).norm() < 1e-6);
      } else if (closed.distance < -1e-6) {
        CHECK(r.status == GjkStatus::NotSeparated);
      }
    }
  }
}

TEST_CASE("distance gradient of separated pairs against central finite differences", "[collision][gjk][gradient]") {
  // moving B by a translation e or a rotation about e through its centre changes d at the rate n.e or
  // (e x (p_B - c_B)).n: the normal and the witness point are what vkc::distanceGradient() uses
  std::mt19937 rng(99);
  const double h = 1e-5;
  for (int ta = 0; ta < 4; ++ta)
    for (int tb = 0; tb < 4; ++tb) {
      int count = 0;
      double worst = 0.0;
      for (int trial = 0; trial < 3000 && count < (ta + tb == 1 ? 150 : 25); ++trial) {
        const GeomPtr ga = randomGeometry(ta, rng), gb = randomGeometry(tb, rng);
        const Eigen::Isometry3d tb0 = randomPose(rng, 0.5);
        const fcl::CollisionObjectd a(ga, randomPose(rng, 0.5)), b(gb, tb0);
        const PairDistance pd = pairDistance(a, b);
        if (pd.distance < 2e-3) continue;
        ++count;
        for (int dof = 0; dof < 6; ++dof) {
          const Eigen::Vector3d e = Eigen::Vector3d::Unit(dof % 3);
          const double analytic =
              dof < 3 ? pd.normal.dot(e) : e.cross(pd.point_b - tb0.translation()).dot(pd.normal);
          const double fd = (moved(a, gb, tb0, dof, h).distance - moved(a, gb, tb0, dof, -h).distance) / (2 * h);
          CAPTURE(kNames[ta], kNames[tb], trial, dof, pd.distance, analytic, fd);
          CHECK(std::abs(analytic - fd) < 1e-6);
          worst = std::max(worst, std::abs(analytic - fd));
        }
      }
      CAPTURE(kNames[ta], kNames[tb], worst);
      CHECK(count == (ta + tb == 1 ? 150 : 25));
    }
}

TEST_CASE("GJK: touching and penetrating pairs fall back to the penetration path", "[collision][gjk]") {
  const auto box = std::make_shared<fcl::Boxd>(0.4, 0.3, 0.2);
  const auto cyl = std::make_shared<fcl::Cylinderd>(0.1, 0.3);
  auto at = [](double x, double y, double z) { return Eigen::Isometry3d(Eigen::Translation3d(x, y, z)); };
  SECTION("touching boxes: not separated, distance within [0, 1e-9]") {
    for (double gap : {0.0, 1e-12, 5e-10}) {
      const fcl::CollisionObjectd a(box, at(0, 0, 0)), b(box, at(0.4 + gap, 0.05, 0.02));
      GjkShape A, B;
      A.init(a, Eigen::Vector3d::Zero());
      B.init(b, Eigen::Vector3d::Zero());
      CHECK(gjkDistance(A, B).status == GjkStatus::NotSeparated);
      const PairDistance pd = pairDistance(a, b);
      CAPTURE(gap, pd.distance);
      CHECK(pd.valid);
      CHECK(pd.distance >= -1e-9);
      CHECK(pd.distance <= 1e-9);
    }
    // just above the epsilon: separated, exact
    const fcl::CollisionObjectd a(box, at(0, 0, 0)), b(box, at(0.4 + 1e-6, 0.05, 0.02));
    CHECK(pairDistance(a, b).distance == Approx(1e-6).margin(1e-14));
  }
  SECTION("deep box–box: the separating-axis depth") {
    const fcl::CollisionObjectd a(box, at(0, 0, 0)), b(box, at(0.3, 0.05, 0.02));
    GjkShape A, B;
    A.init(a, Eigen::Vector3d::Zero());
    B.init(b, Eigen::Vector3d::Zero());
    CHECK(gjkDistance(A, B).status == GjkStatus::NotSeparated);
    const PairDistance pd = pairDistance(a, b);
    CHECK(pd.distance == Approx(-0.1).margin(1e-9));
    CHECK((pd.normal - Eigen::Vector3d::UnitX()).norm() < 1e-9);
  }
  SECTION("cylinder in a box, deep and shallow") {
    for (double x : {0.0, 0.1, 0.28}) {
      const fcl::CollisionObjectd a(cyl, at(x, 0, 0)), b(box, at(0, 0, 0));
      GjkShape A, B;
      A.init(a, Eigen::Vector3d::Zero());
      B.init(b, Eigen::Vector3d::Zero());
      CHECK(gjkDistance(A, B).status == GjkStatus::NotSeparated);
      const PairDistance pd = pairDistance(a, b);
      Support SA, SB;
      SA.init(a);
      SB.init(b);
      CAPTURE(x, pd.distance, pd.normal.transpose());
      CHECK(pd.distance < 0.0);
      CHECK(-pd.distance == Approx(overlap(SA, SB, pd.normal)).margin(1e-9));
      // the depth is the least overlap: no axis-aligned direction does better
      for (int i = 0; i < 3; ++i)
        for (double sg : {-1.0, 1.0})
          CHECK(-pd.distance <= overlap(SA, SB, sg * Eigen::Vector3d::Unit(i)) + 1e-9);
    }
  }
  SECTION("separated cylinders / capsules touching within the epsilon") {
    const auto cap = std::make_shared<fcl::Capsuled>(0.05, 0.2);
    const fcl::CollisionObjectd a(cyl, at(0, 0, 0)), b(cap, at(0.15 + 2e-10, 0, 0));
    const PairDistance pd = pairDistance(a, b);
    CHECK(pd.valid);
    CHECK(std::abs(pd.distance) <= 1e-9);
  }
}

TEST_CASE("GJK: iteration cap returns an upper bound and never hangs", "[collision][gjk]") {
  std::mt19937 rng(3);
  for (int trial = 0; trial < 50; ++trial) {
    const fcl::CollisionObjectd a(randomGeometry(1, rng), randomPose(rng, 0.5));
    const fcl::CollisionObjectd b(randomGeometry(1, rng), randomPose(rng, 0.5));
    GjkShape A, B;
    A.init(a, Eigen::Vector3d::Zero());
    B.init(b, Eigen::Vector3d::Zero());
    const GjkResult full = gjkDistance(A, B);
    if (full.status != GjkStatus::Separated) continue;
    GjkOptions opt;
    opt.max_iterations = 2;
    opt.polish_cylinders = false;
    const GjkResult capped = gjkDistance(A, B, opt);
    CHECK(capped.iterations <= 3);
    // the simplex's closest point is a point of the Minkowski difference: an upper bound of the distance
    if (capped.status == GjkStatus::Separated) CHECK(capped.distance >= full.distance - 1e-12);
    CHECK(full.iterations <= GjkOptions().max_iterations + 1);
  }
}

TEST_CASE("separating-axis lower bound never exceeds the distance and is exact on the line of centres",
          "[collision][gjk]") {
  std::mt19937 rng(7);
  for (int ta = 0; ta < 4; ++ta)
    for (int tb = 0; tb < 4; ++tb) {
      int separated = 0, bounded = 0;
      for (int trial = 0; trial < 300; ++trial) {
        const GeomPtr ga = randomGeometry(ta, rng), gb = randomGeometry(tb, rng);
        const fcl::CollisionObjectd a(ga, randomPose(rng, 0.6)), b(gb, randomPose(rng, 0.6));
        const PairDistance pd = pairDistance(a, b);
        REQUIRE(pd.valid);
        const double lower = separationLowerBound(a, b);
        CAPTURE(kNames[ta], kNames[tb], trial, pd.distance, lower);
        REQUIRE(std::isfinite(lower));
        CHECK(lower <= pd.distance + 1e-12);  // also for penetrating pairs (signed distance)
        // stopping at `enough`: below it the full bound bit for bit, else some gap >= enough and <= the full bound
        for (const double enough : {-0.05, std::numeric_limits<double>::denorm_min(), 0.02, 0.1, 0.3}) {
          const double early = separationLowerBound(a, b, enough);
          CAPTURE(enough, early);
          if (lower < enough) CHECK(early == lower);
          else CHECK((early >= enough && early <= lower));
        }
        separated += pd.distance > 0.0;
        bounded += lower > 0.0;
      }
      CAPTURE(kNames[ta], kNames[tb], separated, bounded);
      CHECK(bounded > 0);  // it settles some separated pairs of every kind
    }
  // two spheres: the line of centres gives the exact distance
  const fcl::CollisionObjectd s1(std::make_shared<fcl::Sphered>(0.1), Eigen::Isometry3d::Identity());
  const fcl::CollisionObjectd s2(std::make_shared<fcl::Sphered>(0.2),
                                 Eigen::Isometry3d(Eigen::Translation3d(0.3, 0.4, 0.0)));
  CHECK(separationLowerBound(s1, s2) == Approx(0.2).margin(1e-12));
}
