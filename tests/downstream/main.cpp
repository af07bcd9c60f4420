// Compiles the umbrella header from an installed vkc and runs a tiny kinematics check.
#include <vkc/vkc.hpp>

#include <cmath>
#include <filesystem>
#include <iostream>

int main() {
  vkc::JointSpec j;
  j.name = "j";
  j.type = vkc::JointType::Revolute;
  j.parent = "a";
  j.child = "b";
  j.axis = Eigen::Vector3d::UnitZ();
  j.limits.lower = -1.0;
  j.limits.upper = 1.0;
  j.limits.velocity = 1.0;
  j.post.translation() = Eigen::Vector3d(1.0, 0.0, 0.0);
  vkc::Model model("downstream", {{"a", {}, {}}, {"b", {}, {}}}, {j});
  vkc::Data data(model);
  Eigen::VectorXd q(1);
  q << M_PI / 2;
  vkc::forwardKinematics(model, data, q);
  const Eigen::Vector3d p = vkc::linkPose(model, data, 1).translation();
  const bool ok = (p - Eigen::Vector3d(0.0, 1.0, 0.0)).norm() < 1e-12 &&
                  std::filesystem::is_directory(VKC_INSTALLED_MODELS_DIR);
  std::cout << "vkc downstream: link b at " << p.transpose() << ", models in " << VKC_INSTALLED_MODELS_DIR
            << (ok ? " -- ok" : " -- WRONG") << "\n";
  return ok ? 0 : 1;
}
