// Tests of core/: SO(3)/SE(3) exp and log, the pose error and its Jacobian, the exception helpers.
#include <catch2/catch.hpp>

#include <random>

#include "vkc/core/exceptions.hpp"
#include "vkc/core/se3.hpp"

namespace {

template <typename S>
S tol() {
  return std::is_same<S, float>::value ? S(2e-4) : S(1e-10);
}

template <typename S>
Eigen::Matrix<S, 3, 1> randomUnit(std::mt19937& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  Eigen::Vector3d v(n(rng), n(rng), n(rng));
  return v.normalized().cast<S>();
}

template <typename S>
vkc::Transform3<S> randomPose(std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-M_PI, M_PI);
  std::uniform_real_distribution<double> t(-2.0, 2.0);
  vkc::Transform3<S> T = vkc::Transform3<S>::Identity();
  T.linear() = vkc::expSO3((randomUnit<S>(rng) * S(u(rng))).eval());
  T.translation() << S(t(rng)), S(t(rng)), S(t(rng));
  return T;
}

}  // namespace

TEMPLATE_TEST_CASE("expSO3 and logSO3 are inverse, also for tiny angles and angles near pi", "[core][so3]", double,
                   float) {
  using S = TestType;
  std::mt19937 rng(7);
  const std::vector<double> angles = {0.0, 1e-8, 1e-5, 1e-3, 0.3, 1.0, 2.0, 3.0, M_PI - 1e-4, M_PI - 1e-7};
  for (double angle : angles) {
    for (int k = 0; k < 20; ++k) {
      const Eigen::Matrix<S, 3, 1> phi = randomUnit<S>(rng) * S(angle);
      const Eigen::Matrix<S, 3, 3> R = vkc::expSO3(phi);
      CAPTURE(angle, k);
      REQUIRE((R.transpose() * R - Eigen::Matrix<S, 3, 3>::Identity()).norm() < tol<S>());
      REQUIRE(R.determinant() == Approx(1.0).margin(double(tol<S>())));
      // Compare against Eigen's own axis-angle (independent formula).
      if (angle > 0) {
        const Eigen::Matrix<S, 3, 3> R_ref = Eigen::AngleAxis<S>(S(angle), phi.normalized()).toRotationMatrix();
        REQUIRE((R - R_ref).norm() < tol<S>());
      }
      const Eigen::Matrix<S, 3, 1> back = vkc::logSO3(R);
      // Near pi the axis sign is ambiguous: compare rotations, and the angle.
      REQUIRE(double(back.norm()) == Approx(angle).margin(std::is_same<S, float>::value ? 1e-3 : 1e-7));
      REQUIRE((vkc::expSO3(back) - R).norm() < tol<S>() * S(10));
      if (angle < 3.0) REQUIRE((back - phi).norm() < tol<S>() * S(10));
    }
  }
}

TEMPLATE_TEST_CASE("logSO3 of the identity is exactly zero", "[core][so3]", double, float) {
  using S = TestType;
  REQUIRE(vkc::logSO3(Eigen::Matrix<S, 3, 3>::Identity().eval()).norm() == S(0));
}

TEMPLATE_TEST_CASE("expSE3 and logSE3 round trip on random twists", "[core][se3]", double, float) {
  using S = TestType;
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int k = 0; k < 200; ++k) {
    vkc::Vector6<S> xi;
    for (int i = 0; i < 6; ++i) xi[i] = S(u(rng) * (k < 20 ? 1e-6 : 2.0));
    if (xi.template tail<3>().norm() > S(3.0)) continue;  // keep inside the principal branch
    const vkc::Transform3<S> T = vkc::expSE3(xi);
    const vkc::Vector6<S> back = vkc::logSE3(T);
    CAPTURE(k);
    REQUIRE((back - xi).norm() < tol<S>() * S(50));
  }
  // The exponential of a pure translation is that translation.
  vkc::Vector6<S> xi = vkc::Vector6<S>::Zero();
  xi.template head<3>() << S(1), S(-2), S(3);
  REQUIRE((vkc::expSE3(xi).translation() - xi.template head<3>()).norm() < tol<S>());
}

TEMPLATE_TEST_CASE("poseError is zero at the target and reads translation and angle-axis", "[core][pose_error]",
                   double, float) {
  using S = TestType;
  std::mt19937 rng(3);
  const vkc::Transform3<S> Tg = randomPose<S>(rng);
  REQUIRE(vkc::poseError(Tg, Tg).norm() < tol<S>());
  // Move by a known offset expressed in the target frame: the error reports exactly that.
  vkc::Transform3<S> offset = vkc::Transform3<S>::Identity();
  offset.translation() << S(0.1), S(-0.2), S(0.3);
  const Eigen::Matrix<S, 3, 1> phi(S(0.2), S(0.1), S(-0.4));
  offset.linear() = vkc::expSO3(phi);
  const vkc::Vector6<S> e = vkc::poseError(Tg, vkc::Transform3<S>(Tg * offset));
  REQUIRE((e.template head<3>() - offset.translation()).norm() < tol<S>());
  REQUIRE((e.template tail<3>() - phi).norm() < tol<S>());
}

TEST_CASE("poseErrorJacobian matches central finite differences of world-frame twists", "[core][pose_error]") {
  std::mt19937 rng(5);
  const double h = 1e-6;
  for (int k = 0; k < 100; ++k) {
    const vkc::Transform3<double> Tg = randomPose<double>(rng);
    vkc::Transform3<double> T = randomPose<double>(rng);
    if (k < 10) T = Tg * vkc::expSE3((vkc::Vector6<double>() << 0.01, 0, 0, 1e-9, 0, 0).finished());  // near target
    if (vkc::poseError(Tg, T).tail<3>().norm() > 3.0) continue;  // stay away from the pi branch cut
    const Eigen::Matrix<double, 6, 6> J = vkc::poseErrorJacobian(Tg, T);
    Eigen::Matrix<double, 6, 6> J_fd;
    for (int i = 0; i < 6; ++i) {
      vkc::Vector6<double> d = vkc::Vector6<double>::Zero();
      d[i] = h;
      auto perturb = [&](double sign) {
        vkc::Transform3<double> Tp = T;
        Tp.translation() += sign * d.head<3>();
        Tp.linear() = vkc::expSO3((sign * d.tail<3>()).eval()) * T.linear();
        return vkc::poseError(Tg, Tp);
      };
      J_fd.col(i) = (perturb(1.0) - perturb(-1.0)) / (2 * h);
    }
    CAPTURE(k, J, J_fd);
    REQUIRE((J - J_fd).cwiseAbs().maxCoeff() < 1e-6);
  }
}

TEST_CASE("poseErrorJacobian in float agrees with double", "[core][pose_error]") {
  std::mt19937 rng(9);
  const vkc::Transform3<double> Tg = randomPose<double>(rng), T = randomPose<double>(rng);
  const Eigen::Matrix<double, 6, 6> Jd = vkc::poseErrorJacobian(Tg, T);
  const Eigen::Matrix<float, 6, 6> Jf =
      vkc::poseErrorJacobian(vkc::Transform3<float>(Tg.cast<float>()), vkc::Transform3<float>(T.cast<float>()));
  REQUIRE((Jf.cast<double>() - Jd).cwiseAbs().maxCoeff() < 1e-4);
}

TEST_CASE("check() throws vkc::InvalidArgument with the streamed message", "[core][errors]") {
  REQUIRE_NOTHROW(vkc::check(true, "never"));
  REQUIRE_THROWS_AS(vkc::check(false, "x"), vkc::InvalidArgument);
  REQUIRE_THROWS_AS(vkc::check(false, "x"), std::invalid_argument);
  REQUIRE_THROWS_WITH(vkc::check(false, "joint '", "door_hinge", "': axis has length ", 0.0),
                      "joint 'door_hinge': axis has length 0");
  try {
    throw vkc::RuntimeError("file 'x.urdf' cannot be read");
  } catch (const std::runtime_error& e) {
    REQUIRE(std::string(e.what()) == "file 'x.urdf' cannot be read");
  }
}
