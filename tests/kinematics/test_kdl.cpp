// Forward kinematics and Jacobians against KDL (ChainFkSolverPos_recursive, ChainJntToJacSolver) on the UR5e,
// the UR5e on a planar base, the shipped Husky + UR5e (if present) and random URDF trees.
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

#include "../common/random_model.hpp"
#include "../common/ur5e.hpp"
#include "kinematics_helpers.hpp"
#include "kdl_oracle.hpp"
#include "vkc/io/urdf.hpp"
#include "vkc/kinematics/jacobian.hpp"

using vkc_test::maxAbs;
using vkc_test::randomQ;

namespace {



// Compare FK of every link and the Jacobian of every link (at its origin and at an offset point) with KDL.
void compareWithKdl(const vkc::Model& m, const std::string& urdf, std::mt19937& rng, int samples, double tol) {
  const KDL::Tree tree = vkc::testing::kdlTree(urdf);
  std::vector<vkc::testing::KdlChain> chains;
  for (int l = 0; l < m.nlinks(); ++l) chains.emplace_back(tree, m, l);
  vkc::Data data(m);
  Eigen::Matrix<double, 6, Eigen::Dynamic> J(6, m.nq());
  std::uniform_real_distribution<double> u(-0.3, 0.3);
  for (int s = 0; s < samples; ++s) {
    const Eigen::VectorXd q = randomQ(m, rng);
    vkc::forwardKinematics(m, data, q);
    for (int l = 0; l < m.nlinks(); ++l) {
      CAPTURE(m.name(), s, l, m.link(l).name);
      const Eigen::Isometry3d T_kdl = chains[l].fk(q);
      const Eigen::Isometry3d& T = vkc::linkPose(m, data, l);
      REQUIRE((T.matrix() - T_kdl.matrix()).cwiseAbs().maxCoeff() < tol);
      vkc::linkJacobian(m, data, l, Eigen::Vector3d::Zero(), J);
      REQUIRE(maxAbs(J - chains[l].jacobian(q, m.nq())) < tol);
      const Eigen::Vector3d p_link(u(rng), u(rng), u(rng));
      vkc::linkJacobian(m, data, l, p_link, J);
      const Eigen::Vector3d shift = T.linear() * p_link;  // from the link origin to the point, world axes
      REQUIRE(maxAbs(J - chains[l].jacobian(q, m.nq(), shift)) < tol);
      Eigen::Matrix<double, 3, Eigen::Dynamic> Jp(3, m.nq());
      vkc::linkPositionJacobian(m, data, l, p_link, Jp);
      REQUIRE(maxAbs(Jp - J.topRows<3>()) == 0.0);
    }
  }
}

}  // namespace

TEST_CASE("FK and Jacobians match KDL on the UR5e", "[kinematics][kdl]") {
  std::mt19937 rng(1);
  const std::string urdf = vkc::testing::ur5eUrdf();
  const vkc::Model m = vkc::parseUrdf(urdf);
  compareWithKdl(m, urdf, rng, 50, 1e-12);
  // A hand-checked pose: at q = 0 the UR5e's tool0 sits at (a2 + a3, -(d4 + d6)... ) in DH terms.
  vkc::Data d(m);
  vkc::forwardKinematics(m, d, Eigen::VectorXd::Zero(6));
  const Eigen::Vector3d p = d.link_poses[m.linkIndex("tool0")].translation();
  REQUIRE(p.x() == Approx(-0.425 - 0.3922).margin(1e-12));
  REQUIRE(p.y() == Approx(-0.1333 - 0.0996).margin(1e-12));
  REQUIRE(p.z() == Approx(0.1625 - 0.0997).margin(1e-12));
}

TEST_CASE("FK and Jacobians match KDL on the UR5e on a planar base", "[kinematics][kdl]") {
  std::mt19937 rng(2);
  const std::string urdf = vkc::testing::mobileUr5eUrdf();
  compareWithKdl(vkc::parseUrdf(urdf), urdf, rng, 50, 1e-12);
}

TEST_CASE("FK and Jacobians match KDL on random URDF trees", "[kinematics][kdl][random]") {
  std::mt19937 rng(20241213);
  for (int trial = 0; trial < 60; ++trial) {
    const int n = 1 + trial % 30;
    const bool branches = trial % 2 == 1;
    const auto t = vkc::testing::randomTree(rng, n, branches);
    CAPTURE(trial, n, branches);
    compareWithKdl(t.model, t.urdf, rng, 3, 1e-12);           // the generator's model
    compareWithKdl(vkc::parseUrdf(t.urdf), t.urdf, rng, 2, 1e-12);  // the same tree through vkc's URDF loader
  }
}

TEST_CASE("FK and Jacobians match KDL on the shipped Husky + UR5e", "[kinematics][kdl]") {
  const std::filesystem::path path = std::filesystem::path(VKC_MODELS_DIR) / "husky_ur5e.urdf";
  if (!std::filesystem::exists(path)) {
    WARN("models/husky_ur5e.urdf not found; skipped");
    return;
  }
  std::ifstream file(path);
  std::stringstream text;
  text << file.rdbuf();
  vkc::UrdfOptions options;
  options.skip_unsupported_meshes = true;
  options.load_visuals = false;
  const vkc::Model m = vkc::loadUrdf(path.string(), options);
  std::mt19937 rng(3);
  compareWithKdl(m, text.str(), rng, 20, 1e-12);
}
