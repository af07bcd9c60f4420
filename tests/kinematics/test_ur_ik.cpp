// The closed-form UR5e IK (kinematics/ur_ik.hpp) against vkc's forward kinematics on models/husky_ur5e.urdf:
// every solution reproduces the target to 1e-9, the configuration that made the target is among the solutions,
// eight branches where all reach, limits, out-of-reach and singular targets, the nearest-solution chooser, and a
// model that is not a UR arm.
#include <catch2/catch.hpp>

#include <filesystem>
#include <random>

#include "vkc/io/urdf.hpp"
#include "vkc/kinematics/forward_kinematics.hpp"
#include "vkc/kinematics/ur_ik.hpp"

using namespace vkc;
using Vector6d = Eigen::Matrix<double, 6, 1>;

namespace {

Model huskyUr5e() { return loadUrdf((std::filesystem::path(VKC_MODELS_DIR) / "husky_ur5e.urdf").string()); }

// The flange (wrist_3_link) in ur_base_link by vkc's forward kinematics, the arm at qa, the rest neutral.
Eigen::Isometry3d flangePose(const Model& m, const UrIkGeometry& g, const Vector6d& qa, int link = -1) {
  Eigen::VectorXd q = m.neutralConfiguration();
  for (int i = 0; i < 6; ++i) q[g.q_index[i]] = qa[i];
  Data d(m);
  forwardKinematics(m, d, q);
  const Eigen::Isometry3d base(d.link_poses[g.base_link].matrix());
  return base.inverse() * Eigen::Isometry3d(d.link_poses[link < 0 ? g.flange_link : link].matrix());
}

Vector6d randomArm(const UrIkGeometry& g, std::mt19937& rng) {
  Vector6d q;
  for (int i = 0; i < 6; ++i) q[i] = std::uniform_real_distribution<double>(g.lower[i], g.upper[i])(rng);
  return q;
}

// Equal modulo 2 pi, to tol.
bool sameAngles(const Vector6d& a, const Vector6d& b, double tol) {
  for (int i = 0; i < 6; ++i)
    if (std::abs(std::remainder(a[i] - b[i], 2 * M_PI)) > tol) return false;
  return true;
}

}  // namespace

TEST_CASE("ur_ik: the geometry is read from the Husky + UR5e model", "[kinematics][ur_ik]") {
  const Model m = huskyUr5e();
  const UrIkGeometry g = urIkGeometry(m);
  CHECK(g.d1 == Approx(0.1625).margin(1e-12));
  CHECK(g.a2 == Approx(-0.425).margin(1e-12));
  CHECK(g.a3 == Approx(-0.3922).margin(1e-12));
  CHECK(g.d4 == Approx(0.1333).margin(1e-12));
  CHECK(g.d5 == Approx(0.0997).margin(1e-12));
  CHECK(g.d6 == Approx(0.0996).margin(1e-12));
  CHECK(m.link(g.base_link).name == "ur_base_link");
  CHECK(m.link(g.flange_link).name == "wrist_3_link");
  // tool0 is the flange itself; ee_link 0.12 m along its z
  CHECK(urFlangeToLink(m, g, "tool0").isApprox(Eigen::Isometry3d::Identity(), 1e-12));
  const Eigen::Isometry3d ee = urFlangeToLink(m, g, "ee_link");
  CHECK((ee.translation() - Eigen::Vector3d(0, 0, 0.12)).norm() < 1e-12);
  CHECK(ee.linear().isIdentity(1e-12));
  // the closed form's own DH product equals vkc's forward kinematics
  std::mt19937 rng(11);
  for (int k = 0; k < 20; ++k) {
    const Vector6d q = randomArm(g, rng);
    CHECK((urForwardKinematics(g, q).matrix() - flangePose(m, g, q).matrix()).norm() < 1e-12);
  }
}

TEST_CASE("ur_ik: every solution reproduces the target and the generating configuration is among them",
          "[kinematics][ur_ik]") {
  const Model m = huskyUr5e();
  const UrIkGeometry g = urIkGeometry(m);
  std::mt19937 rng(2021);
  int eight = 0;
  for (int k = 0; k < 500; ++k) {
    const Vector6d q0 = randomArm(g, rng);
    const Eigen::Isometry3d T = flangePose(m, g, q0);
    const UrIkResult r = solveUrIk(g, T, q0);
    CAPTURE(k, q0.transpose(), r.reason);
    REQUIRE(r.found());
    CHECK(r.status == UrIkStatus::Success);
    bool generating = false;
    for (const UrIkSolution& s : r.solutions) {
      CHECK((flangePose(m, g, s.q).matrix() - T.matrix()).norm() < 1e-9);
      CHECK((s.q.array() >= g.lower.array()).all());
      CHECK((s.q.array() <= g.upper.array()).all());
      generating = generating || sameAngles(s.q, q0, 1e-7);
    }
    CHECK(generating);
    CHECK(r.solutions.size() <= 8);
    eight += r.solutions.size() == 8;
  }
  CHECK(eight > 100);  // 8 solutions wherever every branch reaches (with these seeds: 386 of 500)
}

TEST_CASE("ur_ik: a generic pose has 8 solutions, one per branch, minus those outside the limits",
          "[kinematics][ur_ik]") {
  const Model m = huskyUr5e();
  const UrIkGeometry g = urIkGeometry(m);
  Vector6d q0;
  q0 << 0.3, -1.2, 1.4, -1.1, 1.2, 0.4;  // a generic pose well inside the workspace
  const Eigen::Isometry3d T = flangePose(m, g, q0);
  const UrIkResult r = solveUrIk(g, T, q0);
  REQUIRE(r.status == UrIkStatus::Success);
  REQUIRE(r.solutions.size() == 8);
  int branches = 0;
  for (const UrIkSolution& s : r.solutions) branches |= 1 << s.branch;
  CHECK(branches == 0xff);
  // tighter limits: the shoulder-lift joint in [-pi, 0] keeps exactly the solutions with theta2 <= 0
  UrIkGeometry tight = g;
  tight.upper[1] = 0.0;
  int expected = 0;
  for (const UrIkSolution& s : r.solutions) expected += s.q[1] <= 0.0;
  REQUIRE(expected > 0);
  REQUIRE(expected < 8);
  const UrIkResult rt = solveUrIk(tight, T, q0);
  CHECK(static_cast<int>(rt.solutions.size()) == expected);
  for (const UrIkSolution& s : rt.solutions) CHECK(s.q[1] <= 0.0);
  // no room at all for the elbow: every solution is outside the limits
  UrIkGeometry none = g;
  none.lower[2] = none.upper[2] = 3.0;
  const UrIkResult rn = solveUrIk(none, T, q0);
  CHECK(rn.status == UrIkStatus::OutsideLimits);
  CHECK_FALSE(rn.found());
  CHECK(rn.reason.find("limits") != std::string::npos);
}

TEST_CASE("ur_ik: wrapping prefers the turn of wrist 3 nearest the reference", "[kinematics][ur_ik]") {
  const Model m = huskyUr5e();
  const UrIkGeometry g = urIkGeometry(m);  // wrist_3 in [-2 pi, 2 pi]
  Vector6d q0;
  q0 << 0.3, -1.2, 1.4, -1.1, 1.2, 2.0 - 2 * M_PI;  // atan2 gives 2.0; the limits allow both turns
  const UrIkResult r = solveUrIk(g, flangePose(m, g, q0), q0);
  const int k = nearestUrIkSolution(r.solutions, q0);
  REQUIRE(k >= 0);
  CHECK((r.solutions[k].q - q0).norm() < 1e-9);  // not 2.0: the reference is a turn down
  Vector6d ref0 = q0;
  ref0[5] = 0.0;  // the same target from a reference near 0 takes the other turn
  const UrIkResult r0 = solveUrIk(g, flangePose(m, g, q0), ref0);
  const int k0 = nearestUrIkSolution(r0.solutions, ref0);
  REQUIRE(k0 >= 0);
  CHECK(r0.solutions[k0].q[5] == Approx(2.0).margin(1e-9));
  CHECK((r0.solutions[k0].q.head<5>() - q0.head<5>()).norm() < 1e-9);
}

TEST_CASE("ur_ik: out-of-reach, singular and invalid targets give a status, never NaN", "[kinematics][ur_ik]") {
  const Model m = huskyUr5e();
  const UrIkGeometry g = urIkGeometry(m);
  Eigen::Isometry3d far = Eigen::Isometry3d::Identity();
  far.translation() << 1.5, 0.2, 0.3;  // beyond a2 + a3 + wrist (about 1 m)
  const UrIkResult r1 = solveUrIk(g, far);
  CHECK(r1.status == UrIkStatus::OutOfReach);
  CHECK_FALSE(r1.found());
  CHECK(r1.reason.find("reach") != std::string::npos);
  // the wrist point on the shoulder axis: inside the d4 offset cylinder
  Eigen::Isometry3d axis = Eigen::Isometry3d::Identity();
  axis.translation() << 0.0, 0.0, 0.5 + g.d6;
  const UrIkResult r2 = solveUrIk(g, axis);
  CHECK(r2.status == UrIkStatus::OutOfReach);
  CHECK(r2.reason.find("shoulder") != std::string::npos);
  // wrist singularity (theta5 = 0): theta6 is taken from the reference, the pose is still met
  Vector6d qs;
  qs << 0.2, -1.0, 1.2, -0.7, 0.0, 0.5;
  Vector6d ref = qs;
  ref[5] = -0.8;
  const Eigen::Isometry3d Ts = flangePose(m, g, qs);
  const UrIkResult r3 = solveUrIk(g, Ts, ref);
  CHECK(r3.status == UrIkStatus::Singular);
  CHECK(r3.wrist_singular);
  REQUIRE(r3.found());
  for (const UrIkSolution& s : r3.solutions) {
    CHECK(s.q.allFinite());
    CHECK((flangePose(m, g, s.q).matrix() - Ts.matrix()).norm() < 1e-9);
  }
  CHECK(r3.solutions[nearestUrIkSolution(r3.solutions, ref)].q[5] == Approx(-0.8).margin(1e-12));
  // the arm stretched out: the elbow roots merge
  Vector6d qe;
  qe << 0.1, -0.5, 0.0, -1.0, 1.0, 0.2;
  const UrIkResult r4 = solveUrIk(g, flangePose(m, g, qe), qe);
  CHECK(r4.elbow_singular);
  CHECK(r4.status == UrIkStatus::Singular);
  REQUIRE(r4.found());
  CHECK(sameAngles(r4.solutions[nearestUrIkSolution(r4.solutions, qe)].q, qe, 1e-6));
  // non-finite and non-orthonormal targets
  Eigen::Isometry3d nan = Eigen::Isometry3d::Identity();
  nan.translation().x() = std::nan("");
  CHECK(solveUrIk(g, nan).status == UrIkStatus::InvalidTarget);
  Eigen::Isometry3d skew = Eigen::Isometry3d::Identity();
  skew.linear()(0, 1) = 0.5;
  CHECK(solveUrIk(g, skew).status == UrIkStatus::InvalidTarget);
}

TEST_CASE("ur_ik: the nearest-solution chooser returns the known nearest", "[kinematics][ur_ik]") {
  std::vector<UrIkSolution> s(3);
  s[0].q << 1, 0, 0, 0, 0, 0;
  s[1].q << 0, 0.9, 0, 0, 0, 0;
  s[2].q << 0, 0, 0, 0, 0, 2;
  const Vector6d ref = Vector6d::Zero();
  CHECK(nearestUrIkSolution(s, ref) == 1);  // plain Euclidean: 0.9 < 1 < 2
  Vector6d w = Vector6d::Ones();
  w[1] = 2.0;  // 2 * 0.81 = 1.62 > 1
  CHECK(nearestUrIkSolution(s, ref, w) == 0);
  CHECK(nearestUrIkSolution({}, ref) == -1);
  w[3] = -1.0;
  CHECK_THROWS_WITH(nearestUrIkSolution(s, ref, w), Catch::Contains("weights[3]"));
  // on a real target, the chooser picks the generating configuration from a reference near it
  const Model m = huskyUr5e();
  const UrIkGeometry g = urIkGeometry(m);
  std::mt19937 rng(7);
  for (int k = 0; k < 50; ++k) {
    const Vector6d q0 = randomArm(g, rng);
    Vector6d near = q0;
    for (int i = 0; i < 6; ++i) near[i] += std::uniform_real_distribution<double>(-0.01, 0.01)(rng);
    const UrIkResult r = solveUrIk(g, flangePose(m, g, q0), near);
    const int i = nearestUrIkSolution(r.solutions, near);
    REQUIRE(i >= 0);
    CHECK((r.solutions[i].q - q0).norm() < 1e-7);
  }
}

TEST_CASE("ur_ik: ee_link targets and models that are not a UR arm", "[kinematics][ur_ik]") {
  const Model m = huskyUr5e();
  const UrIkGeometry g = urIkGeometry(m);
  Vector6d q0;
  q0 << -0.4, -1.5, 1.1, -0.9, -1.3, 2.0;
  const Eigen::Isometry3d T_ee = flangePose(m, g, q0, m.linkIndex("ee_link"));
  const UrIkResult r = solveUrIkForLink(g, T_ee, urFlangeToLink(m, g, "ee_link"), q0);
  REQUIRE(r.found());
  for (const UrIkSolution& s : r.solutions)
    CHECK((flangePose(m, g, s.q, m.linkIndex("ee_link")).matrix() - T_ee.matrix()).norm() < 1e-9);
  CHECK_THROWS_WITH(urFlangeToLink(m, g, "base_link"), Catch::Contains("not carried by the flange"));
  CHECK_THROWS_WITH(urFlangeToLink(m, g, "no_link"), Catch::Contains("no_link"));
  // a missing joint, and a joint whose origin is not the UR geometry, are named
  std::array<std::string, 6> names = ur5eJointNames();
  names[4] = "no_such_joint";
  CHECK_THROWS_WITH(urIkGeometry(m, names), Catch::Contains("no_such_joint"));
  std::vector<LinkSpec> links = m.links();
  std::vector<JointSpec> joints = m.joints();
  for (JointSpec& j : joints)
    if (j.name == "wrist_2_joint") j.origin.translation().x() = 0.05;  // a4 != 0
  const Model bent("bent", links, joints);
  CHECK_THROWS_WITH(urIkGeometry(bent), Catch::Contains("wrist_2_joint"));
  for (JointSpec& j : joints)
    if (j.name == "elbow_joint") j.axis = Eigen::Vector3d::UnitY();
  CHECK_THROWS_WITH(urIkGeometry(Model("tilted", links, joints)), Catch::Contains("elbow_joint"));
}
