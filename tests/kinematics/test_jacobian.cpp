// Jacobians against central finite differences and against forward-mode automatic differentiation
// (Eigen's AutoDiffScalar with a fixed-size derivative vector); FK in float; explicit instantiations.
#include <catch2/catch.hpp>

#include <Eigen/Core>
#include <unsupported/Eigen/AutoDiff>
#include <random>

#include "../common/random_model.hpp"
#include "../common/ur5e.hpp"
#include "kinematics_helpers.hpp"
#include "vkc/io/urdf.hpp"
#include "vkc/kinematics/jacobian.hpp"

using vkc_test::maxAbs;
using vkc_test::randomQ;

namespace {
constexpr int kMaxDer = 32;  // random trees have at most 30 joints
using AD = Eigen::AutoDiffScalar<Eigen::Matrix<double, kMaxDer, 1>>;
using ADVec = Eigen::Matrix<AD, Eigen::Dynamic, 1>;
}  // namespace

// Every algorithm template compiles for double, float and AutoDiff.
template void vkc::forwardKinematics<double, Eigen::VectorXd>(const vkc::ModelTpl<double>&, vkc::DataTpl<double>&,
                                                              const Eigen::MatrixBase<Eigen::VectorXd>&);
template void vkc::forwardKinematics<float, Eigen::VectorXf>(const vkc::ModelTpl<float>&, vkc::DataTpl<float>&,
                                                             const Eigen::MatrixBase<Eigen::VectorXf>&);
template void vkc::forwardKinematics<AD, ADVec>(const vkc::ModelTpl<AD>&, vkc::DataTpl<AD>&,
                                                const Eigen::MatrixBase<ADVec>&);
template void vkc::linkJacobian<float>(const vkc::ModelTpl<float>&, const vkc::DataTpl<float>&, int,
                                       const vkc::ModelTpl<float>::Vector3&,
                                       Eigen::Ref<vkc::ModelTpl<float>::Matrix6X>);
template void vkc::linkJacobian<AD>(const vkc::ModelTpl<AD>&, const vkc::DataTpl<AD>&, int,
                                    const vkc::ModelTpl<AD>::Vector3&, Eigen::Ref<vkc::ModelTpl<AD>::Matrix6X>);
template void vkc::linkPositionJacobian<float>(const vkc::ModelTpl<float>&, const vkc::DataTpl<float>&, int,
                                               const vkc::ModelTpl<float>::Vector3&,
                                               Eigen::Ref<vkc::ModelTpl<float>::Matrix3X>);
template void vkc::linkPositionJacobian<AD>(const vkc::ModelTpl<AD>&, const vkc::DataTpl<AD>&, int,
                                            const vkc::ModelTpl<AD>::Vector3&,
                                            Eigen::Ref<vkc::ModelTpl<AD>::Matrix3X>);

namespace {



std::vector<vkc::Model> testModels() {
  std::vector<vkc::Model> models{vkc::parseUrdf(vkc::testing::ur5eUrdf()),
                                 vkc::parseUrdf(vkc::testing::mobileUr5eUrdf())};
  std::mt19937 rng(77);
  for (int n : {1, 4, 9, 16, 30}) models.push_back(vkc::testing::randomTree(rng, n, n % 2 == 0).model);
  return models;
}

}  // namespace

TEST_CASE("Jacobians match central finite differences", "[kinematics][jacobian]") {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-0.3, 0.3);
  for (const vkc::Model& m : testModels()) {
    vkc::Data d(m), dp(m), dm(m);
    Eigen::Matrix<double, 6, Eigen::Dynamic> J(6, m.nq());
    for (int s = 0; s < 3; ++s) {
      const Eigen::VectorXd q = randomQ(m, rng);
      vkc::forwardKinematics(m, d, q);
      for (int l = 0; l < m.nlinks(); ++l) {
        const Eigen::Vector3d p(u(rng), u(rng), u(rng));
        vkc::linkJacobian(m, d, l, p, J);
        const double h = 1e-6;
        for (int i = 0; i < m.nq(); ++i) {
          Eigen::VectorXd qp = q, qm = q;
          qp[i] += h;
          qm[i] -= h;
          vkc::forwardKinematics(m, dp, qp);
          vkc::forwardKinematics(m, dm, qm);
          Eigen::Matrix<double, 6, 1> fd;
          fd.head<3>() = (dp.link_poses[l] * p - dm.link_poses[l] * p) / (2 * h);
          fd.tail<3>() =
              vkc::logSO3((dp.link_poses[l].linear() * dm.link_poses[l].linear().transpose()).eval()) / (2 * h);
          CAPTURE(m.name(), m.nq(), l, i);
          REQUIRE((J.col(i) - fd).cwiseAbs().maxCoeff() < 1e-8);
        }
      }
    }
  }
}

TEST_CASE("Jacobians match forward-mode automatic differentiation to 1e-12", "[kinematics][jacobian][autodiff]") {
  std::mt19937 rng(6);
  std::uniform_real_distribution<double> u(-0.3, 0.3);
  for (const vkc::Model& m : testModels()) {
    REQUIRE(m.nq() <= kMaxDer);
    const vkc::ModelTpl<AD> ma = m.cast<AD>();
    vkc::Data d(m);
    vkc::DataTpl<AD> da(ma);
    Eigen::Matrix<double, 6, Eigen::Dynamic> J(6, m.nq());
    for (int s = 0; s < 3; ++s) {
      const Eigen::VectorXd q = randomQ(m, rng);
      ADVec qa(m.nq());
      for (int i = 0; i < m.nq(); ++i) qa[i] = AD(q[i], kMaxDer, i);
      vkc::forwardKinematics(ma, da, qa);
      vkc::forwardKinematics(m, d, q);
      for (int l = 0; l < m.nlinks(); ++l) {
        const Eigen::Vector3d p(u(rng), u(rng), u(rng));
        vkc::linkJacobian(m, d, l, p, J);
        const vkc::Transform3<AD>& Ta = da.link_poses[l];
        const Eigen::Matrix<AD, 3, 1> pa = Ta * p.cast<AD>();
        Eigen::Matrix3d R;
        for (int r = 0; r < 3; ++r)
          for (int c = 0; c < 3; ++c) R(r, c) = Ta.linear()(r, c).value();
        REQUIRE((R - d.link_poses[l].linear()).cwiseAbs().maxCoeff() < 1e-14);
        for (int i = 0; i < m.nq(); ++i) {
          Eigen::Matrix3d dR;
          for (int r = 0; r < 3; ++r)
            for (int c = 0; c < 3; ++c) dR(r, c) = Ta.linear()(r, c).derivatives()[i];
          const Eigen::Matrix3d W = dR * R.transpose();  // [omega]_x
          Eigen::Matrix<double, 6, 1> ad;
          ad << pa[0].derivatives()[i], pa[1].derivatives()[i], pa[2].derivatives()[i], W(2, 1), W(0, 2), W(1, 0);
          CAPTURE(m.name(), l, i);
          REQUIRE((W + W.transpose()).cwiseAbs().maxCoeff() < 1e-12);
          REQUIRE((J.col(i) - ad).cwiseAbs().maxCoeff() < 1e-12);
        }
      }
      // The AutoDiff model's own Jacobian agrees with the double one in value.
      Eigen::Matrix<AD, 6, Eigen::Dynamic> Ja(6, m.nq());
      const int tip = m.nlinks() - 1;
      vkc::linkJacobian(ma, da, tip, Eigen::Matrix<AD, 3, 1>::Zero(), Ja);
      vkc::linkJacobian(m, d, tip, Eigen::Vector3d::Zero(), J);
      for (int r = 0; r < 6; ++r)
        for (int c = 0; c < m.nq(); ++c) REQUIRE(std::abs(Ja(r, c).value() - J(r, c)) < 1e-14);
    }
  }
}

TEST_CASE("FK of one link's path gives that path's poses bit for bit and leaves the others", "[kinematics][fk_path]") {
  std::mt19937 rng(11);
  int compared = 0;
  for (const vkc::Model& m : testModels()) {
    vkc::Data full(m), part(m);
    for (int trial = 0; trial < 4; ++trial) {
      const Eigen::VectorXd q = randomQ(m, rng);
      vkc::forwardKinematics(m, full, q);
      for (int link = 0; link < m.nlinks(); ++link) {
        const std::vector<int> path = vkc::jointPath(m, link);
        // the path: root first, each joint's child the next joint's parent, ending at the link
        for (std::size_t i = 0; i < path.size(); ++i) {
          CHECK(m.parentLink(path[i] + 1) == (i == 0 ? 0 : path[i - 1] + 1));
        }
        if (!path.empty()) CHECK(path.back() + 1 == link);
        for (auto& T : part.link_poses) T.matrix().setConstant(7.0);  // a marker the path FK must not touch
        vkc::forwardKinematicsPath(m, part, q, path);
        std::vector<char> on(m.nlinks(), 0);
        on[0] = 1;
        for (int j : path) on[j + 1] = 1;
        for (int l = 0; l < m.nlinks(); ++l) {
          CAPTURE(m.name(), link, l);
          if (on[l]) {
            CHECK(part.link_poses[l].matrix() == full.link_poses[l].matrix());
            ++compared;
          } else {
            CHECK((part.link_poses[l].matrix().array() == 7.0).all());
          }
        }
      }
    }
    CHECK_THROWS_AS(vkc::jointPath(m, m.nlinks()), vkc::InvalidArgument);
    CHECK_THROWS_AS(vkc::forwardKinematicsPath(m, part, Eigen::VectorXd::Zero(m.nq() + 1), {}), vkc::InvalidArgument);
    const int past_last_joint = m.nlinks() - 1;  // one joint per link but the root
    CHECK_THROWS_WITH(vkc::forwardKinematicsPath(m, part, Eigen::VectorXd::Zero(m.nq()), {past_last_joint}),
                      Catch::Contains("joint index " + std::to_string(past_last_joint)) &&
                          Catch::Contains("out of range"));
  }
  CHECK(compared > 100);
}

TEST_CASE("FK and Jacobians in float agree with double", "[kinematics][float]") {
  std::mt19937 rng(8);
  for (const vkc::Model& m : testModels()) {
    const vkc::ModelTpl<float> mf = m.cast<float>();
    vkc::Data d(m);
    vkc::DataTpl<float> df(mf);
    const Eigen::VectorXd q = randomQ(m, rng);
    vkc::forwardKinematics(m, d, q);
    vkc::forwardKinematics(mf, df, q.cast<float>());
    Eigen::Matrix<double, 6, Eigen::Dynamic> J(6, m.nq());
    Eigen::Matrix<float, 6, Eigen::Dynamic> Jf(6, m.nq());
    for (int l = 0; l < m.nlinks(); ++l) {
      REQUIRE((df.link_poses[l].matrix().cast<double>() - d.link_poses[l].matrix()).cwiseAbs().maxCoeff() < 1e-4);
      vkc::linkJacobian(m, d, l, Eigen::Vector3d::Zero(), J);
      vkc::linkJacobian(mf, df, l, Eigen::Vector3f::Zero(), Jf);
      REQUIRE(maxAbs(Jf.cast<double>() - J) < 1e-4);
    }
  }
}

TEST_CASE("Kinematics: bad sizes are refused", "[kinematics]") {
  const vkc::Model m = vkc::parseUrdf(vkc::testing::ur5eUrdf());
  vkc::Data d(m);
  REQUIRE_THROWS_WITH(vkc::forwardKinematics(m, d, Eigen::VectorXd::Zero(5)),
                      Catch::Contains("forwardKinematics: q has size 5, expected nq = 6"));
  const vkc::Model other = vkc::parseUrdf(vkc::testing::mobileUr5eUrdf());
  vkc::Data d_other(other);
  REQUIRE_THROWS_WITH(vkc::forwardKinematics(m, d_other, Eigen::VectorXd::Zero(6)),
                      Catch::Contains("data was made for another model"));
  vkc::forwardKinematics(m, d, Eigen::VectorXd::Zero(6));
  Eigen::Matrix<double, 6, Eigen::Dynamic> J(6, 5);
  REQUIRE_THROWS_WITH(vkc::linkJacobian(m, d, 1, Eigen::Vector3d::Zero(), J),
                      Catch::Contains("linkJacobian: J has 5 columns, expected nq = 6"));
  Eigen::Matrix<double, 6, Eigen::Dynamic> J6(6, 6);
  REQUIRE_THROWS_WITH(vkc::linkJacobian(m, d, 99, Eigen::Vector3d::Zero(), J6),
                      Catch::Contains("link index 99 out of range"));
  REQUIRE_THROWS_WITH(vkc::linkPose(m, d, -1), Catch::Contains("linkPose: link index -1 out of range"));
}
