// Tutorial 01: kinematics of a mobile manipulator (paper Sec. III-A: the robot as a kinematic tree whose
// serial chains give the forward kinematics f_fk and Jacobians used by the planner's Eqs. (2), (3), (6), (7)).
//
// Loads the Husky + UR5e (models/husky_ur5e.urdf, or a small inline arm if the file is missing), prints the
// kinematic tree in vkc's topological order, the end effector's pose (forward kinematics) and its 6 x nq
// geometric Jacobian, and solves one inverse kinematics problem. Writes link_poses.csv and ik.txt into the
// folder given as argv[1] (default vkc_output/01_kinematics).
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <string>

#include "vkc/io/urdf.hpp"
#include "vkc/kinematics/inverse_kinematics.hpp"
#include "vkc/kinematics/jacobian.hpp"

namespace {

// Used when models/husky_ur5e.urdf is not there: a 3-DoF arm on a fixed base.
const char* kFallbackUrdf = R"(<robot name="small_arm">
  <link name="base_link"><collision><geometry><box size="0.4 0.4 0.2"/></geometry></collision></link>
  <link name="link1"/><link name="link2"/><link name="ee_link"/>
  <joint name="yaw" type="revolute"><parent link="base_link"/><child link="link1"/>
    <origin xyz="0 0 0.2"/><axis xyz="0 0 1"/><limit lower="-3.14" upper="3.14" velocity="1" effort="10"/></joint>
  <joint name="shoulder" type="revolute"><parent link="link1"/><child link="link2"/>
    <origin xyz="0 0 0.1"/><axis xyz="0 1 0"/><limit lower="-2" upper="2" velocity="1" effort="10"/></joint>
  <joint name="elbow" type="revolute"><parent link="link2"/><child link="ee_link"/>
    <origin xyz="0.5 0 0"/><axis xyz="0 1 0"/><limit lower="-2.5" upper="2.5" velocity="1" effort="10"/></joint>
</robot>)";

// Print the tree: one line per link, indented by depth, with the joint that creates it.
void printTree(const vkc::Model& m, int link, int depth) {
  std::cout << std::string(2 * depth, ' ') << "[" << link << "] " << m.link(link).name;
  if (link > 0) {
    const vkc::JointSpec& j = m.joint(link - 1);
    std::cout << "  <- " << j.name << " (" << vkc::toString(j.type);
    if (j.type != vkc::JointType::Fixed) {
      std::cout << ", q[" << m.jointQIndex(link - 1) << "], axis " << j.axis.transpose();
      if (j.type != vkc::JointType::Continuous) std::cout << ", [" << j.limits.lower << ", " << j.limits.upper << "]";
    }
    std::cout << ")";
  }
  std::cout << "  geometry: " << m.link(link).collision.size() << " collision\n";
  for (int c : m.childLinks(link)) printTree(m, c, depth + 1);
}

}  // namespace

int main(int argc, char** argv) {
  const std::filesystem::path out = argc > 1 ? argv[1] : "vkc_output/01_kinematics";
  std::filesystem::create_directories(out);
  std::cout << std::fixed << std::setprecision(4);

  // 1. Load the robot. Links come out in topological order: link 0 is the root, joint j creates link j + 1.
  const std::filesystem::path urdf = std::filesystem::path(VKC_MODELS_DIR) / "husky_ur5e.urdf";
  const vkc::Model model = std::filesystem::exists(urdf) ? vkc::loadUrdf(urdf.string()) : vkc::parseUrdf(kFallbackUrdf);
  std::cout << "model '" << model.name() << "': " << model.nlinks() << " links, " << model.njoints() << " joints, nq = "
            << model.nq() << "\n\n";
  printTree(model, model.rootLink(), 0);

  // 2. Forward kinematics of every link at a configuration q; read the end effector's pose.
  const int ee = model.hasLink("ee_link") ? model.linkIndex("ee_link") : model.nlinks() - 1;
  vkc::Data data(model);  // workspace: allocate once, reuse
  Eigen::VectorXd q = model.neutralConfiguration();
  for (int i = 0; i < model.nq(); ++i) q[i] = std::max(model.lowerLimits()[i], std::min(model.upperLimits()[i], (3 * i - 6) / 10.0));
  vkc::forwardKinematics(model, data, q);
  const Eigen::Isometry3d& T_ee = vkc::linkPose(model, data, ee);
  std::cout << "\nq = " << q.transpose() << "\n";
  std::cout << "end effector '" << model.link(ee).name << "' position " << T_ee.translation().transpose() << "\n";
  std::cout << "rotation\n" << T_ee.linear() << "\n";
  std::ofstream poses(out / "link_poses.csv");
  poses << "link,x,y,z\n";
  for (int l = 0; l < model.nlinks(); ++l)
    poses << model.link(l).name << "," << data.link_poses[l].translation().transpose().format(
                                               Eigen::IOFormat(Eigen::FullPrecision, 0, ",")) << "\n";

  // 3. The geometric Jacobian of the end effector: rows [linear; angular] in world axes, one column per q.
  const Eigen::Matrix<double, 6, Eigen::Dynamic> J = vkc::linkJacobian(model, data, ee);
  std::cout << "\nJacobian (6 x " << model.nq() << "), rows vx vy vz wx wy wz:\n" << J << "\n";

  // 4. Inverse kinematics: put the end effector at a pose reached by another configuration, starting from q.
  Eigen::VectorXd q_goal = q;
  q_goal[0] += 0.5;
  if (model.nq() > 2) q_goal[2] -= 0.4;
  vkc::forwardKinematics(model, data, q_goal);
  const Eigen::Isometry3d target = data.link_poses[ee];
  vkc::IkOptions options;  // full 6-D pose, tolerance 1e-6, up to 20 seeded random restarts
  const vkc::IkResult ik = vkc::solveIk(model, data, ee, target, q, options);
  std::cout << "\nIK: " << vkc::toString(ik.status) << " after " << ik.iterations << " iterations, " << ik.restarts
            << " restarts, weighted error " << std::scientific << ik.residual << std::fixed << "\n";
  std::cout << "q_ik = " << ik.q.transpose() << "\n";
  const vkc::Vector6<double> e = vkc::poseError(target, vkc::linkPose(model, data, ee));  // data holds FK(q_ik)
  std::cout << "pose error at q_ik [m, rad]: " << std::scientific << e.transpose() << std::fixed << "\n";
  std::ofstream(out / "ik.txt") << "status " << vkc::toString(ik.status) << "\niterations " << ik.iterations
                                << "\nresidual " << ik.residual << "\nq " << ik.q.transpose() << "\n";
  std::cout << "\nwrote " << (out / "link_poses.csv").string() << " and " << (out / "ik.txt").string() << "\n";
  return ik.status == vkc::IkStatus::Converged ? 0 : 1;
}
