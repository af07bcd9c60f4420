// Tutorial 02: build the Virtual Kinematic Chain of the door-opening task (Sec. III-A and Fig. 2 of Jiao et al.,
// "Consolidating Kinematic Models to Promote Coordinated Mobile Manipulations", IROS 2021).
//
// Loads the Husky + UR5e robot and the door, adds the virtual base (Sec. III-A d), grasps the door handle and
// attaches the door (kinematic inversion, Sec. III-A b-c), prints both trees and the chain's joints, shows that
// no link moved (FK invariance), opens the door along the closed-chain constraint of Eq. (2) with a few
// Gauss-Newton steps, detaches the door, and writes DOT pictures of the trees before/after.
//
// Usage: tutorial_02_vkc_door [output folder]   (default vkc_output/02_vkc_door)
#include <Eigen/Dense>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <random>
#include <string>

#include "vkc/graph/graph.hpp"
#include "vkc/io/urdf.hpp"
#include "vkc/kinematics/jacobian.hpp"

namespace {

void writeFile(const std::filesystem::path& path, const std::string& text) {
  std::ofstream(path) << text;
  std::cout << "  wrote " << path.string() << "\n";
}

double maxPoseDifference(const vkc::VkcState& a, const vkc::VkcState& b) {
  vkc::Data da(a.model), db(b.model);
  vkc::forwardKinematics(a.model, da, a.q);
  vkc::forwardKinematics(b.model, db, b.q);
  double worst = 0.0;
  for (int i = 0; i < a.model.nlinks(); ++i) {
    const int k = b.model.linkIndex(a.model.link(i).name);
    worst = std::max(worst, (da.link_poses[i].matrix() - db.link_poses[k].matrix()).cwiseAbs().maxCoeff());
  }
  return worst;
}

/// Damped Gauss-Newton on the chain's joints (those not `held`): drive the pose error of `link` to `target`.
/// Returns the final max-norm error.
double solvePose(const vkc::Model& model, const vkc::Chain& chain, Eigen::VectorXd& q_chain, int link,
                 const Eigen::Isometry3d& target, const std::vector<int>& held = {}) {
  vkc::Data data(model);
  double err = 0.0;
  for (int it = 0; it < 200; ++it) {
    vkc::forwardKinematics(model, data, chain.toModelQ(q_chain));
    const vkc::Vector6<double> e = vkc::poseError(vkc::Transform3<double>(target), data.link_poses[link]);
    err = e.cwiseAbs().maxCoeff();
    if (err < 1e-12) break;
    Eigen::MatrixXd J = vkc::poseErrorJacobian(vkc::Transform3<double>(target), data.link_poses[link]) *
                        chain.gatherColumns(vkc::linkJacobian(model, data, link));
    for (int h : held) J.col(h).setZero();
    const Eigen::MatrixXd JJt = J * J.transpose() + 1e-6 * Eigen::MatrixXd::Identity(6, 6);
    Eigen::VectorXd dq = J.transpose() * JJt.ldlt().solve(e);
    if (dq.cwiseAbs().maxCoeff() > 0.2) dq *= 0.2 / dq.cwiseAbs().maxCoeff();  // small steps
    q_chain -= dq;
  }
  return err;
}

}  // namespace

int main(int argc, char** argv) {
  const std::filesystem::path out = argc > 1 ? argv[1] : "vkc_output/02_vkc_door";
  std::filesystem::create_directories(out);
  const std::string models = VKC_MODELS_DIR;

  // ---- a) Original structure: the robot tree T^R and the object tree T^O.
  const vkc::Model robot = vkc::loadUrdf(models + "/husky_ur5e.urdf");
  const vkc::Model door = vkc::loadUrdf(models + "/objects/door.urdf");
  std::cout << "Robot '" << robot.name() << "': " << robot.nlinks() << " links, " << robot.nq() << " DoF\n"
            << vkc::toTreeString(robot) << "\nDoor '" << door.name() << "': " << door.nlinks() << " links, "
            << door.nq() << " DoF\n"
            << vkc::toTreeString(door) << "\n";

  // ---- d) Virtual base: world -> base_x -> base_y -> base_yaw -> base_link (base_link 0.13228 m above the floor).
  vkc::VirtualBaseOptions base;
  base.z_offset = 0.13228;
  vkc::VkcState s = vkc::makeVkcState(robot, "base_link", base);
  // The door frame stands 1.6 m ahead of the world origin; the robot pushes it open from the -x side.
  const Eigen::Isometry3d T_world_frame(Eigen::Translation3d(1.6, 0.0, 0.0));
  s = vkc::addObject(s, "door", door, T_world_frame);  // BaseMount::Anchored: the frame belongs to the wall

  // ---- Reach the handle with the whole body (base + arm), the grasp from door.urdf: ee_link in door_handle.
  Eigen::Isometry3d T_handle_ee = Eigen::Isometry3d::Identity();
  T_handle_ee.linear() << 0, 0, 1,  //
      1, 0, 0,                      //
      0, 1, 0;
  T_handle_ee.translation() = Eigen::Vector3d(-0.07, 0.07, 0.0);
  const Eigen::Isometry3d T_world_ee_goal = s.linkPose("door_handle") * T_handle_ee;
  {
    const vkc::Chain to_ee = vkc::extractChain(s, "ee_link");
    Eigen::VectorXd q = to_ee.fromModelQ(s.q);
    q[to_ee.indexOf("shoulder_lift_joint")] = -1.0;  // a bent-elbow seed, away from the stretched-arm singularity
    q[to_ee.indexOf("elbow_joint")] = 1.5;
    q[to_ee.indexOf("wrist_1_joint")] = -0.5;
    q[to_ee.indexOf("wrist_2_joint")] = 1.57;
    const double err = solvePose(s.model, to_ee, q, to_ee.tip_index, T_world_ee_goal);
    s = s.withConfiguration(to_ee.toModelQ(q));
    std::printf("Reached the handle: pose error %.2e; base at x = %.3f m, y = %.3f m, yaw = %.3f rad\n", err,
                s.jointValue("base_x"), s.jointValue("base_y"), s.jointValue("base_yaw"));
    writeFile(out / "before.dot", vkc::toDot(s.model, to_ee, vkc::DotOptions{"robot + door, before attach", "TB"}));
  }

  // ---- b) + c) Kinematic inversion and the virtual joint: attach the door at its handle.
  const vkc::VkcState before = s;
  s = vkc::attach(s, "ee_link", "door", "door_handle");
  std::cout << "\nVKC after attach (door rerooted at door_handle, hanging from ee_link):\n"
            << vkc::toTreeString(s.model);
  const vkc::Chain chain = vkc::extractChain(s, s.object("door").root_link);
  std::cout << "\nChain world -> " << chain.tip_link << ": " << chain.nq() << " joints\n";
  for (int i = 0; i < chain.nq(); ++i)
    std::printf("  %2d  %-20s %-10s [%8.3f, %8.3f]\n", i, chain.joint_names[i].c_str(), vkc::toString(chain.roles[i]),
                chain.lower[i], chain.upper[i]);
  for (const vkc::ClosedChainLink& c : chain.closed_chains)
    std::printf("Closed chain (Eq. 2): link '%s' must stay at (%.3f, %.3f, %.3f)\n", c.link.c_str(),
                c.T_world_link.translation().x(), c.T_world_link.translation().y(), c.T_world_link.translation().z());

  // ---- FK invariance: attaching moved nothing, and the VKC's FK is the composition of robot and door FK.
  std::printf("\nFK invariance: max |T_before - T_after| over all %d links at attach: %.2e\n", s.model.nlinks(),
              maxPoseDifference(before, s));
  {
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> u(-0.5, 0.5);
    Eigen::VectorXd qc = chain.fromModelQ(s.q);
    for (int i = 0; i < chain.nq(); ++i) qc[i] += u(rng);
    const vkc::VkcState moved = s.withConfiguration(chain.toModelQ(qc));
    // oracle: door links = ee pose * grasp * (door FK at its own joint values) re-based at the handle
    const Eigen::VectorXd qd = vkc::objectConfiguration(moved, "door");
    vkc::Data dd(door);
    vkc::forwardKinematics(door, dd, qd);
    const Eigen::Isometry3d T_world_doorroot = moved.linkPose("ee_link") * s.object("door").T_parent_grasp *
                                               dd.link_poses[door.linkIndex("door_handle")].inverse();
    double worst = 0.0;
    for (int i = 0; i < door.nlinks(); ++i)
      worst = std::max(worst, (moved.linkPose(door.link(i).name).matrix() - (T_world_doorroot * dd.link_poses[i]).matrix())
                                  .cwiseAbs()
                                  .maxCoeff());
    std::printf("FK invariance at a random chain state: max error of the door links vs the door's own FK: %.2e\n",
                worst);
  }

  // ---- Open the door to 0.5 rad along Eq. (2): only the hinge is given, base and arm follow.
  Eigen::VectorXd qc = chain.fromModelQ(s.q);
  const int hinge = chain.indexOf("door_hinge"), lever = chain.indexOf("door_handle_joint");
  std::cout << "\nOpening the door (hinge given, base + arm solved for the closed chain):\n";
  for (int step = 1; step <= 5; ++step) {
    qc[hinge] = 0.1 * step;
    const double err = solvePose(s.model, chain, qc, chain.tip_index, chain.closed_chains[0].T_world_link, {hinge, lever});
    std::printf("  hinge %.1f rad: frame error %.1e, base (%.3f, %.3f, %.3f)\n", qc[hinge], err, qc[0], qc[1], qc[2]);
  }
  s = s.withConfiguration(chain.toModelQ(qc));
  for (const vkc::ObjectJointValue& v : vkc::objectJointValues(s, "door"))
    std::printf("  %s: %s = %.3f %s\n", v.object.c_str(), v.joint.c_str(), v.value,
                v.type == vkc::JointType::Prismatic ? "m" : "rad");
  writeFile(out / "after.dot", vkc::toDot(s.model, chain, vkc::DotOptions{"VKC: door attached at its handle", "TB"}));

  // ---- Detach: the door is fixed to the world again, in its original form, where it now is.
  const vkc::VkcState released = vkc::detach(s, "door");
  std::printf("\nDetached: max link motion %.2e; door_hinge = %.3f rad; its parent is '%s' again\n",
              maxPoseDifference(s, released), released.jointValue("door_hinge"),
              released.model.joint(released.model.jointIndex("door_hinge")).parent.c_str());
  writeFile(out / "released.dot", vkc::toDot(released.model, vkc::DotOptions{"door released", "TB"}));

  // ---- The small door of the documentation figure: frame -> panel -> handle, inverted at the handle.
  vkc::VkcState small = vkc::makeVkcState(vkc::Model("gripper", {vkc::LinkSpec{"world", {}, {}}, vkc::LinkSpec{"ee", {}, {}}},
                                                     {vkc::JointSpec{"arm", vkc::JointType::Prismatic, "world", "ee",
                                                                     Eigen::Isometry3d::Identity(),
                                                                     Eigen::Vector3d::UnitX(), Eigen::Isometry3d::Identity(),
                                                                     vkc::JointLimits{-1, 1, 1, 1}}}));
  small = vkc::addObject(small, "door", door, T_world_frame);
  small = vkc::attach(small, "ee", "door", "door_handle");
  writeFile(out / "small_door_vkc.dot",
            vkc::toDot(small.model, vkc::extractChain(small, "door_frame"), vkc::DotOptions{"VKC of the door", "LR"}));
  return 0;
}
