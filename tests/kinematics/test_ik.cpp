// Numerical IK: success on random reachable targets, limits, masks, position-only goals, failure statuses.
#include <catch2/catch.hpp>

#include <random>

#include "../common/ur5e.hpp"
#include "kinematics_helpers.hpp"
#include "vkc/io/urdf.hpp"
#include "vkc/kinematics/inverse_kinematics.hpp"

using Catch::Contains;
using vkc::IkStatus;

using vkc_test::randomQ;

namespace {

// Independent check of a result: FK at result.q, pose error against the target, limits.
void checkSolution(const vkc::Model& m, int tip, const Eigen::Isometry3d& target, const vkc::IkResult& r,
                   const vkc::IkOptions& o) {
  vkc::Data d(m);
  vkc::forwardKinematics(m, d, r.q);
  const Eigen::Isometry3d T = d.link_poses[tip] * o.tool;
  const vkc::Vector6<double> e = o.weights.cwiseProduct(vkc::poseError(target, T));
  REQUIRE(e.norm() <= o.tolerance);
  REQUIRE(r.residual == Approx(e.norm()).margin(1e-15));
  for (int i = 0; i < m.nq(); ++i) {
    REQUIRE(r.q[i] >= m.lowerLimits()[i]);
    REQUIRE(r.q[i] <= m.upperLimits()[i]);
  }
}

// Sample q, FK, IK from a random seed; returns the number of Converged results (each checked).
int successCount(const vkc::Model& m, int samples, unsigned seed, const vkc::IkOptions& o = {}) {
  std::mt19937 rng(seed);
  const int tip = m.linkIndex("tool0");
  vkc::Data d(m);
  int ok = 0;
  for (int s = 0; s < samples; ++s) {
    const Eigen::VectorXd q_goal = randomQ(m, rng), q_seed = randomQ(m, rng);
    vkc::forwardKinematics(m, d, q_goal);
    const Eigen::Isometry3d target = d.link_poses[tip] * o.tool;
    const vkc::IkResult r = vkc::solveIk(m, d, tip, target, q_seed, o);
    if (r.status == IkStatus::Converged) {
      ++ok;
      checkSolution(m, tip, target, r, o);
      REQUIRE(r.reason.empty());
      REQUIRE(r.iterations >= 1);
      REQUIRE(r.restarts <= o.max_restarts);
      // data holds the FK of the returned q
      REQUIRE(d.q == r.q);
    }
  }
  return ok;
}

}  // namespace

TEST_CASE("IK converges on random reachable targets (UR5e and UR5e on a planar base)", "[ik]") {
  const vkc::Model ur5e = vkc::parseUrdf(vkc::testing::ur5eUrdf());
  const vkc::Model mobile = vkc::parseUrdf(vkc::testing::mobileUr5eUrdf());
  // Measured: 200/200 for both (see the report); require at least 98 % so that a tuning change shows up.
  const int n = 200;
  const int ok6 = successCount(ur5e, n, 1);
  const int ok9 = successCount(mobile, n, 2);
  WARN("IK success: UR5e " << ok6 << "/" << n << ", 9-DoF " << ok9 << "/" << n);
  REQUIRE(ok6 >= 0.98 * n);
  REQUIRE(ok9 >= 0.98 * n);
}

TEST_CASE("IK with a tool frame and position-only weights", "[ik]") {
  const vkc::Model m = vkc::parseUrdf(vkc::testing::ur5eUrdf());
  vkc::IkOptions o;
  o.tool.translation() = Eigen::Vector3d(0, 0, 0.15);
  REQUIRE(successCount(m, 50, 3, o) >= 49);
  // Position only: any orientation is fine; a target position inside the workspace.
  vkc::IkOptions pos;
  pos.weights << 1, 1, 1, 0, 0, 0;
  vkc::Data d(m);
  const int tip = m.linkIndex("tool0");
  Eigen::Isometry3d target = Eigen::Isometry3d::Identity();
  target.translation() = Eigen::Vector3d(0.4, -0.2, 0.5);
  const vkc::IkResult r = vkc::solveIk(m, d, tip, target, m.neutralConfiguration(), pos);
  REQUIRE(r.status == IkStatus::Converged);
  checkSolution(m, tip, target, r, pos);
  vkc::forwardKinematics(m, d, r.q);
  REQUIRE((d.link_poses[tip].translation() - target.translation()).norm() < 1e-6);
}

TEST_CASE("IK respects joint limits and the mask", "[ik]") {
  const vkc::Model m = vkc::parseUrdf(vkc::testing::mobileUr5eUrdf());
  const int tip = m.linkIndex("tool0");
  vkc::Data d(m);
  std::mt19937 rng(4);
  // Arm only: the base joints (q 0..2) keep the seed's values exactly.
  vkc::IkOptions arm;
  arm.mask = {false, false, false, true, true, true, true, true, true};
  int ok = 0;
  for (int s = 0; s < 30; ++s) {
    const Eigen::VectorXd goal = randomQ(m, rng);
    Eigen::VectorXd seed = randomQ(m, rng);
    seed.head<3>() = goal.head<3>();  // the base is already where it must be
    vkc::forwardKinematics(m, d, goal);
    const Eigen::Isometry3d target = d.link_poses[tip];
    const vkc::IkResult r = vkc::solveIk(m, d, tip, target, seed, arm);
    REQUIRE(r.q.head<3>() == seed.head<3>());
    if (r.status == IkStatus::Converged) {
      ++ok;
      checkSolution(m, tip, target, r, arm);
    }
  }
  REQUIRE(ok >= 29);
  // A target 3 m away cannot be reached by the arm alone: NotReached, limits still respected.
  vkc::forwardKinematics(m, d, m.neutralConfiguration());
  Eigen::Isometry3d far = d.link_poses[tip];
  far.translation().x() += 3.0;
  const vkc::IkResult r_arm = vkc::solveIk(m, d, tip, far, m.neutralConfiguration(), arm);
  REQUIRE(r_arm.status == IkStatus::NotReached);
  REQUIRE(r_arm.residual > 1.0);
  REQUIRE(r_arm.restarts == arm.max_restarts);
  REQUIRE_THAT(r_arm.reason, Contains("stalled above the tolerance"));
  for (int i = 0; i < m.nq(); ++i) REQUIRE((r_arm.q[i] >= m.lowerLimits()[i] && r_arm.q[i] <= m.upperLimits()[i]));
  // The whole chain reaches it by moving the base.
  const vkc::IkResult r_all = vkc::solveIk(m, d, tip, far, m.neutralConfiguration());
  REQUIRE(r_all.status == IkStatus::Converged);
  REQUIRE(r_all.q[0] > 2.0);
  // Beyond the base's x limit (10 m): the base stops at its limit.
  Eigen::Isometry3d too_far = far;
  too_far.translation().x() = 12.0;
  vkc::IkOptions quick;
  quick.max_restarts = 2;
  const vkc::IkResult r_lim = vkc::solveIk(m, d, tip, too_far, m.neutralConfiguration(), quick);
  REQUIRE(r_lim.status != IkStatus::Converged);
  REQUIRE(r_lim.q[0] <= 10.0);
  REQUIRE(r_lim.q[0] == Approx(10.0));
}

TEST_CASE("IK: iteration limit and invalid inputs", "[ik]") {
  const vkc::Model m = vkc::parseUrdf(vkc::testing::ur5eUrdf());
  const int tip = m.linkIndex("tool0");
  vkc::Data d(m);
  std::mt19937 rng(9);
  vkc::forwardKinematics(m, d, randomQ(m, rng));
  const Eigen::Isometry3d target = d.link_poses[tip];
  vkc::IkOptions two;
  two.max_iterations = 2;
  two.max_restarts = 0;
  const vkc::IkResult r = vkc::solveIk(m, d, tip, target, m.neutralConfiguration(), two);
  REQUIRE(r.status == IkStatus::MaxIterations);
  REQUIRE(r.iterations == 2);
  REQUIRE_THAT(r.reason, Contains("within 2 iterations"));

  auto expectInvalid = [&](const vkc::IkResult& res, const std::string& text) {
    REQUIRE(res.status == IkStatus::InvalidInput);
    REQUIRE_THAT(res.reason, Contains(text));
  };
  const Eigen::VectorXd q0 = m.neutralConfiguration();
  expectInvalid(vkc::solveIk(m, d, 42, target, q0), "link index 42 out of range");
  expectInvalid(vkc::solveIk(m, d, tip, target, Eigen::VectorXd::Zero(5)), "seed has size 5, expected nq = 6");
  Eigen::VectorXd nan_seed = q0;
  nan_seed[2] = std::nan("");
  expectInvalid(vkc::solveIk(m, d, tip, target, nan_seed), "seed has non-finite entries");
  Eigen::Isometry3d bad_target = target;
  bad_target.translation().x() = std::numeric_limits<double>::infinity();
  expectInvalid(vkc::solveIk(m, d, tip, bad_target, q0), "target pose is not finite");
  vkc::IkOptions o;
  o.weights.setZero();
  expectInvalid(vkc::solveIk(m, d, tip, target, q0, o), "weights must be finite, >= 0 and not all zero");
  o = {};
  o.mask = {true, true};
  expectInvalid(vkc::solveIk(m, d, tip, target, q0, o), "mask has size 2, expected nq = 6");
  o.mask = std::vector<bool>(6, false);
  expectInvalid(vkc::solveIk(m, d, tip, target, q0, o), "no free joint moves link 'tool0'");
  expectInvalid(vkc::solveIk(m, d, 0, target, q0), "no free joint moves link 'base_link'");
  o = {};
  o.tolerance = 0.0;
  expectInvalid(vkc::solveIk(m, d, tip, target, q0, o), "tolerance must be > 0");
  const vkc::Model other = vkc::parseUrdf(vkc::testing::mobileUr5eUrdf());
  vkc::Data d_other(other);
  expectInvalid(vkc::solveIk(m, d_other, tip, target, q0), "data was made for another model");
  REQUIRE(std::string(vkc::toString(IkStatus::NotReached)) == "NotReached");
}

TEST_CASE("IK is deterministic for a given seed", "[ik]") {
  const vkc::Model m = vkc::parseUrdf(vkc::testing::mobileUr5eUrdf());
  const int tip = m.linkIndex("tool0");
  vkc::Data d(m);
  std::mt19937 rng(10);
  vkc::forwardKinematics(m, d, randomQ(m, rng));
  const Eigen::Isometry3d target = d.link_poses[tip];
  const Eigen::VectorXd seed = randomQ(m, rng);
  const vkc::IkResult a = vkc::solveIk(m, d, tip, target, seed), b = vkc::solveIk(m, d, tip, target, seed);
  REQUIRE(a.q == b.q);
  REQUIRE(a.iterations == b.iterations);
}

TEST_CASE("IK joint weights: the weighted least-change solution of a linear error", "[ik]") {
  // Two prismatic joints along x in series: the tip's x is q0 + q1, so reaching x = 0.9 leaves a line of solutions.
  // With position-only weights J = [e_x e_x] and (J'J)_ii = 1, so the damping is D = lambda diag(2 w_0, 2 w_1), every
  // step lies along D^-1 J' and the result is the solution of least sum_i w_i q_i^2 from the seed 0:
  // q_i = 0.9 (1 / w_i) / (1 / w_0 + 1 / w_1), solved here directly from its KKT system.
  const vkc::Model m = vkc::parseUrdf(R"(<robot name="rails">
    <link name="root"/><link name="carriage"/><link name="tip"/>
    <joint name="rail_0" type="prismatic"><parent link="root"/><child link="carriage"/><axis xyz="1 0 0"/>
      <limit lower="-2" upper="2" effort="1" velocity="1"/></joint>
    <joint name="rail_1" type="prismatic"><parent link="carriage"/><child link="tip"/><axis xyz="1 0 0"/>
      <limit lower="-2" upper="2" effort="1" velocity="1"/></joint>
  </robot>)");
  const int tip = m.linkIndex("tip");
  vkc::Data d(m);
  const Eigen::Isometry3d target(Eigen::Translation3d(0.9, 0.0, 0.0));
  vkc::IkOptions o;
  o.weights << 1, 1, 1, 0, 0, 0;
  o.tolerance = 1e-10;
  o.max_restarts = 0;
  for (const std::vector<double>& w : {std::vector<double>{1.0, 1.0}, {1.0, 100.0}, {5.0, 0.5}}) {
    o.joint_weights = w;
    const vkc::IkResult r = vkc::solveIk(m, d, tip, target, Eigen::VectorXd::Zero(2), o);
    REQUIRE(r.status == IkStatus::Converged);
    vkc::forwardKinematics(m, d, r.q);
    CHECK(d.link_poses[tip].translation().x() == Approx(0.9).margin(1e-9));  // on the constraint
    // KKT of min 1/2 q' W q s.t. [1 1] q = 0.9
    Eigen::Matrix3d K;
    K << w[0], 0, 1, 0, w[1], 1, 1, 1, 0;
    const Eigen::Vector3d sol = K.fullPivLu().solve(Eigen::Vector3d(0, 0, 0.9));
    CHECK(r.q[0] == Approx(sol[0]).margin(1e-8));
    CHECK(r.q[1] == Approx(sol[1]).margin(1e-8));
  }
  // the heavy joint moves 1/100 as far as the light one
  o.joint_weights = {1.0, 100.0};
  const vkc::IkResult heavy = vkc::solveIk(m, d, tip, target, Eigen::VectorXd::Zero(2), o);
  CHECK(heavy.q[1] == Approx(heavy.q[0] / 100.0).margin(1e-9));

  o.joint_weights = {1.0};
  auto bad = vkc::solveIk(m, d, tip, target, Eigen::VectorXd::Zero(2), o);
  CHECK(bad.status == IkStatus::InvalidInput);
  CHECK_THAT(bad.reason, Contains("joint_weights has size 1, expected nq = 2"));
  o.joint_weights = {1.0, 0.0};
  bad = vkc::solveIk(m, d, tip, target, Eigen::VectorXd::Zero(2), o);
  CHECK(bad.status == IkStatus::InvalidInput);
  CHECK_THAT(bad.reason, Contains("joint_weights[1] (joint 'rail_1') must be finite and > 0"));
}
