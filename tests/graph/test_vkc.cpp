// The VKC (Sec. III-A, Fig. 2): virtual base, objects, attach/detach and chain extraction. Oracle: the world pose of
// every link computed by composing the ORIGINAL robot and object models (never the combined model) must equal the
// combined model's forward kinematics, before and after every graph operation.
#include <catch2/catch.hpp>

#include "graph_helpers.hpp"

using namespace graph_test;
using vkc::VkcState;

namespace {

struct Scene {
  Model robot;
  std::string base;
  VkcState s;
};

/// World poses of all links from the original models and the records (not from the combined model).
std::map<std::string, Eigen::Isometry3d> oraclePoses(const Scene& sc, const VkcState& s) {
  std::map<std::string, Eigen::Isometry3d> out;
  const double x = s.jointValue("base_x"), y = s.jointValue("base_y"), yaw = s.jointValue("base_yaw");
  out[s.world_link] = Eigen::Isometry3d::Identity();
  out["base_x_link"] = Eigen::Isometry3d(Eigen::Translation3d(x, 0, 0));
  out["base_y_link"] = Eigen::Isometry3d(Eigen::Translation3d(x, y, 0));
  const Eigen::Isometry3d T_w_base =
      Eigen::Translation3d(x, y, s.model.joint(s.model.jointIndex("base_yaw")).origin.translation().z()) *
      Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ());
  Eigen::VectorXd qr(sc.robot.nq());
  for (int i = 0; i < sc.robot.nq(); ++i) qr[i] = s.jointValue(sc.robot.joint(sc.robot.qJoint(i)).name);
  const auto Pr = fkByName(sc.robot, qr);
  const Eigen::Isometry3d Tb_inv = Pr.at(sc.base).inverse();
  for (const auto& [name, T] : Pr) out[name] = T_w_base * Tb_inv * T;
  bool progress = true;
  while (progress) {
    progress = false;
    for (const auto& o : s.objects) {
      if (out.count(o.links[0]) || !out.count(o.parent_link)) continue;
      const auto Po = fkByName(o.original, vkc::objectConfiguration(s, o.name));
      Eigen::Isometry3d T_w_oroot;  // world pose of the object's original root frame
      if (!o.attached) {
        T_w_oroot = out.at(o.parent_link) * o.T_parent_root;
      } else {
        const JointSpec& vj = s.model.joint(s.model.jointIndex(o.attach_joint));
        const double qv = vj.type == JointType::Fixed ? 0.0 : s.jointValue(o.attach_joint);
        const std::string grasp_orig = o.grasp_link.substr(o.prefix.size());
        T_w_oroot = out.at(o.parent_link) * o.T_parent_grasp * vkc::jointMotion<double>(vj.type, vj.axis, qv) *
                    Po.at(grasp_orig).inverse();
      }
      for (const auto& l : o.original.links()) out[o.prefix + l.name] = T_w_oroot * Po.at(l.name);
      progress = true;
    }
  }
  return out;
}

double worstFkError(const Scene& sc, const VkcState& s) {
  const auto P = fkByName(s.model, s.q);
  const auto O = oraclePoses(sc, s);
  REQUIRE(P.size() == O.size());
  double worst = 0.0;
  for (const auto& [name, T] : P) worst = std::max(worst, poseDiff(T, O.at(name)));
  return worst;
}

double worstPoseChange(const VkcState& a, const VkcState& b) {
  const auto Pa = fkByName(a.model, a.q);
  const auto Pb = fkByName(b.model, b.q);
  REQUIRE(Pa.size() == Pb.size());
  double worst = 0.0;
  for (const auto& [name, T] : Pa) worst = std::max(worst, poseDiff(T, Pb.at(name)));
  return worst;
}

/// A random robot on a virtual base plus two random objects "a" (anchored, prefix "a/") and "b" (free, "b/").
Scene randomScene(std::mt19937& rng) {
  Scene sc;
  sc.robot = randomModel(rng, 8, true, "robot");
  sc.base = sc.robot.link(std::uniform_int_distribution<int>(0, 2)(rng)).name;  // sometimes not the root
  vkc::VirtualBaseOptions vb;
  vb.z_offset = 0.3;
  sc.s = vkc::makeVkcState(sc.robot, sc.base, vb, randomQ(sc.robot, rng));
  const Model a = randomModel(rng, 5, true, "obj_a");
  const Model b = randomModel(rng, 4, true, "obj_b");
  vkc::ObjectOptions oa;
  oa.prefix = "a/";
  oa.q = randomQ(a, rng);
  sc.s = vkc::addObject(sc.s, "a", a, randomPose(rng, 2.0), oa);
  vkc::ObjectOptions ob;
  ob.prefix = "b/";
  ob.mount = vkc::BaseMount::Free;
  ob.q = randomQ(b, rng);
  sc.s = vkc::addObject(sc.s, "b", b, randomPose(rng, 2.0), ob);
  sc.s.q = randomQ(sc.s.model, rng);
  return sc;
}

std::string randomRobotLink(const Scene& sc, std::mt19937& rng) {
  return sc.robot.link(std::uniform_int_distribution<int>(0, sc.robot.nlinks() - 1)(rng)).name;
}
std::string randomObjectLink(const VkcState& s, const std::string& object, std::mt19937& rng) {
  const auto& o = s.object(object).original;
  return o.link(std::uniform_int_distribution<int>(0, o.nlinks() - 1)(rng)).name;
}

}  // namespace

TEST_CASE("virtual base: world -> x -> y -> yaw -> base link, limits and names", "[graph][base]") {
  std::mt19937 rng(1);
  const Model robot = randomModel(rng, 6, true, "robot");
  const Model m = vkc::addVirtualBase(robot, robot.link(2).name);
  CHECK(m.link(0).name == "world");
  CHECK(m.nq() == robot.nq() + 3);
  CHECK(m.qIndex("base_x") == 0);
  CHECK(m.qIndex("base_y") == 1);
  CHECK(m.qIndex("base_yaw") == 2);
  CHECK(m.lowerLimits()[0] == -10.0);
  CHECK(m.upperLimits()[1] == 10.0);
  CHECK(m.lowerLimits()[2] == Approx(-M_PI));
  CHECK(m.upperLimits()[2] == Approx(M_PI));
  CHECK(m.joint(m.jointIndex("base_yaw")).child == robot.link(2).name);
  vkc::VirtualBaseOptions o;
  o.z_offset = 0.25;
  o.x.lower = -3;
  o.yaw_joint = "theta";
  const Model m2 = vkc::addVirtualBase(robot, robot.link(0).name, o);
  CHECK(m2.lowerLimits()[0] == -3.0);
  CHECK(m2.hasJoint("theta"));
  Eigen::VectorXd q = m2.neutralConfiguration();
  q[0] = 1.5;
  q[1] = -2.0;
  q[2] = 0.7;
  const auto P = fkByName(m2, q);
  const Eigen::Isometry3d expected = Eigen::Translation3d(1.5, -2.0, 0.25) * Eigen::AngleAxisd(0.7, Eigen::Vector3d::UnitZ());
  CHECK(poseDiff(P.at(robot.link(0).name), expected) < 1e-15);
}

TEST_CASE("scene FK equals the composition of the original robot and object models", "[graph][vkc][fk]") {
  std::mt19937 rng(42);
  for (int trial = 0; trial < 20; ++trial) {
    Scene sc = randomScene(rng);
    CAPTURE(trial, sc.base);
    for (int k = 0; k < 3; ++k) {
      sc.s.q = randomQ(sc.s.model, rng);
      CHECK(worstFkError(sc, sc.s) < 1e-12);
    }
  }
}

TEST_CASE("attach with the default grasp moves nothing; then FK follows robot + grasp + object", "[graph][vkc][attach]") {
  std::mt19937 rng(43);
  for (int trial = 0; trial < 20; ++trial) {
    Scene sc = randomScene(rng);
    const std::string ee = randomRobotLink(sc, rng);
    const std::string grasp = randomObjectLink(sc.s, "a", rng);
    CAPTURE(trial, ee, grasp);
    const VkcState before = sc.s;
    const VkcState att = vkc::attach(sc.s, ee, "a", grasp);
    // the input is untouched
    CHECK_FALSE(sc.s.object("a").attached);
    CHECK(sc.s.model.hasJoint("a_mount"));
    // no jump: every link where it was, and the grasp transform is the relative pose at attach time
    CHECK(worstPoseChange(before, att) < 1e-12);
    const auto P = fkByName(before.model, before.q);
    CHECK(poseDiff(att.object("a").T_parent_grasp, P.at(ee).inverse() * P.at("a/" + grasp)) < 1e-12);
    const auto& rec = att.object("a");
    CHECK(rec.attached);
    CHECK(rec.closed_chain);  // "a" is anchored
    CHECK(poseDiff(rec.T_world_root, P.at("a/link_0")) < 1e-15);
    CHECK(att.model.joint(att.model.jointIndex("a_attach")).parent == ee);
    CHECK(att.model.joint(att.model.jointIndex("a_attach")).child == "a/" + grasp);
    CHECK_FALSE(att.model.hasJoint("a_mount"));
    // every joint value is kept by name
    for (int i = 0; i < before.model.nq(); ++i) {
      const std::string n = before.model.joint(before.model.qJoint(i)).name;
      CHECK(att.jointValue(n) == before.q[i]);
    }
    // now move everything: FK of the VKC equals the composition of the original models
    Scene sc2 = sc;
    for (int k = 0; k < 3; ++k) {
      sc2.s = att.withConfiguration(randomQ(att.model, rng));
      CHECK(worstFkError(sc2, sc2.s) < 1e-12);
    }
  }
}

TEST_CASE("attach with an explicit grasp and revolute / prismatic virtual joints", "[graph][vkc][attach]") {
  std::mt19937 rng(44);
  for (int trial = 0; trial < 15; ++trial) {
    Scene sc = randomScene(rng);
    const std::string ee = randomRobotLink(sc, rng);
    const std::string grasp = randomObjectLink(sc.s, "b", rng);
    const Eigen::Isometry3d T = randomPose(rng, 0.3);
    vkc::VirtualJoint vj;
    if (trial % 3 == 1) vj = vkc::VirtualJoint::revolute(Eigen::Vector3d(0.3, -1, 0.2));
    if (trial % 3 == 2) vj = vkc::VirtualJoint::prismatic(Eigen::Vector3d::UnitX(), -0.1, 0.1);
    vj.name = "grip";
    const VkcState att = vkc::attach(sc.s, ee, "b", "b/" + grasp, T, vj);  // combined name accepted too
    CAPTURE(trial, ee, grasp);
    CHECK_FALSE(att.object("b").closed_chain);  // "b" is free
    CHECK(att.object("b").attach_joint == "grip");
    if (trial % 3 != 0) CHECK(att.jointValue("grip") == 0.0);
    // the grasp link sits exactly at T in the ee frame
    const auto P = fkByName(att.model, att.q);
    CHECK(poseDiff(P.at(ee).inverse() * P.at("b/" + grasp), T) < 1e-12);
    Scene sc2 = sc;
    for (int k = 0; k < 3; ++k) {
      sc2.s = att.withConfiguration(randomQ(att.model, rng));
      CHECK(worstFkError(sc2, sc2.s) < 1e-12);
    }
  }
}

TEST_CASE("tool use: robot -> stick -> marker, then detach the stick with the marker on it", "[graph][vkc][attach]") {
  std::mt19937 rng(45);
  for (int trial = 0; trial < 10; ++trial) {
    Scene sc = randomScene(rng);
    const std::string ee = randomRobotLink(sc, rng);
    VkcState s = vkc::attach(sc.s, ee, "b", randomObjectLink(sc.s, "b", rng), randomPose(rng, 0.2),
                             vkc::VirtualJoint::revolute(Eigen::Vector3d::UnitZ()));
    const std::string stick_tip = "b/" + randomObjectLink(s, "b", rng);
    const VkcState s2 = vkc::attach(s, stick_tip, "a", randomObjectLink(s, "a", rng));
    CHECK(worstPoseChange(s, s2) < 1e-12);
    Scene sc2 = sc;
    sc2.s = s2.withConfiguration(randomQ(s2.model, rng));
    CHECK(worstFkError(sc2, sc2.s) < 1e-12);
    // the chain to the marker's old root runs through the stick: base, arm, attachment, object, attachment, object
    const vkc::Chain c = vkc::extractChain(sc2.s, "a/link_0");
    int n_att = 0;
    for (auto r : c.roles) n_att += r == vkc::JointRole::Attachment;
    CHECK(n_att == 1);  // the stick's revolute grip; the marker's grasp is fixed (no q entry)
    std::vector<std::string> path;
    for (int j : c.path_joints) path.push_back(s2.model.joint(j).name);
    CHECK(std::count(path.begin(), path.end(), "b_attach") == 1);
    CHECK(std::count(path.begin(), path.end(), "a_attach") == 1);
    CHECK(c.roles[0] == vkc::JointRole::Base);
    // detach the stick: the marker stays on it
    const VkcState s3 = vkc::detach(sc2.s, "b");
    CHECK(worstPoseChange(sc2.s, s3) < 1e-12);
    CHECK(s3.object("a").attached);
    CHECK(s3.object("a").parent_link == stick_tip);
    Scene sc3 = sc;
    sc3.s = s3.withConfiguration(randomQ(s3.model, rng));
    CHECK(worstFkError(sc3, sc3.s) < 1e-12);
  }
}

TEST_CASE("detach after a motion: the object stays where it was, in original form, with its joint values",
          "[graph][vkc][detach]") {
  std::mt19937 rng(46);
  for (int trial = 0; trial < 15; ++trial) {
    Scene sc = randomScene(rng);
    const std::string ee = randomRobotLink(sc, rng);
    VkcState s = vkc::attach(sc.s, ee, "a", randomObjectLink(sc.s, "a", rng), randomPose(rng, 0.3),
                             vkc::VirtualJoint::revolute(Eigen::Vector3d::UnitZ()));
    s = s.withConfiguration(randomQ(s.model, rng));  // "the motion"
    const VkcState d = vkc::detach(s, "a");
    CAPTURE(trial);
    CHECK(worstPoseChange(s, d) < 1e-12);
    CHECK_FALSE(d.object("a").attached);
    CHECK_FALSE(d.model.hasJoint("a_attach"));
    CHECK(d.model.joint(d.model.jointIndex("a_mount")).parent == "world");
    CHECK(s.object("a").attached);  // the input is untouched
    // original (un-inverted) joints, exactly
    const auto& o = d.object("a");
    for (const JointSpec& j : o.original.joints()) {
      const JointSpec& jd = d.model.joint(d.model.jointIndex("a/" + j.name));
      CHECK(jd.parent == "a/" + j.parent);
      CHECK(jd.child == "a/" + j.child);
      CHECK(jd.origin.matrix() == j.origin.matrix());
      CHECK(jd.post.matrix() == j.post.matrix());
      CHECK((jd.axis - j.axis).norm() < 1e-15);
    }
    // joint values in the object's own terms
    const auto values = vkc::objectJointValues(d, "a");
    REQUIRE(static_cast<int>(values.size()) == o.original.nq());
    for (const auto& v : values) CHECK(v.value == s.jointValue("a/" + v.joint));
    // the robot moves on; the object does not
    const VkcState moved = d.withConfiguration(randomQ(d.model, rng));
    const auto P0 = fkByName(d.model, d.q);
    VkcState moved_same_obj = moved;
    for (const auto& v : values) moved_same_obj.q[moved.model.qIndex(v.combined_name)] = v.value;
    const auto P1 = fkByName(moved_same_obj.model, moved_same_obj.q);
    for (const auto& l : o.links) CHECK(poseDiff(P0.at(l), P1.at(l)) < 1e-12);
    Scene sc2 = sc;
    sc2.s = moved;
    CHECK(worstFkError(sc2, sc2.s) < 1e-12);
    // attach -> detach -> attach again works
    CHECK_NOTHROW(vkc::attach(d, ee, "a", o.original.link(0).name));
  }
}

TEST_CASE("detach into a container link: the object then moves with the container", "[graph][vkc][detach]") {
  std::mt19937 rng(47);
  for (int trial = 0; trial < 10; ++trial) {
    Scene sc = randomScene(rng);
    VkcState s = vkc::attach(sc.s, randomRobotLink(sc, rng), "b", randomObjectLink(sc.s, "b", rng));
    s = s.withConfiguration(randomQ(s.model, rng));
    const std::string container = "a/" + randomObjectLink(s, "a", rng);
    const VkcState d = vkc::detach(s, "b", container);
    CHECK(worstPoseChange(s, d) < 1e-12);
    CHECK(d.object("b").parent_link == container);
    Scene sc2 = sc;
    sc2.s = d.withConfiguration(randomQ(d.model, rng));
    CHECK(worstFkError(sc2, sc2.s) < 1e-12);
  }
}

TEST_CASE("chain: path, roles, limits, q scatter/gather with passive joints", "[graph][chain]") {
  std::mt19937 rng(48);
  for (int trial = 0; trial < 10; ++trial) {
    Scene sc = randomScene(rng);
    const std::string ee = randomRobotLink(sc, rng);
    VkcState s = vkc::attach(sc.s, ee, "a", randomObjectLink(sc.s, "a", rng), std::nullopt,
                             vkc::VirtualJoint::revolute(Eigen::Vector3d::UnitY()));
    const vkc::Chain c = vkc::extractChain(s, "a/link_0");
    REQUIRE(c.links.front() == 0);
    REQUIRE(c.links.back() == s.model.linkIndex("a/link_0"));
    for (std::size_t i = 1; i < c.links.size(); ++i) CHECK(s.model.parentLink(c.links[i]) == c.links[i - 1]);
    REQUIRE(c.nq() >= 4);
    CHECK(c.joint_names[0] == "base_x");
    CHECK(c.joint_names[1] == "base_y");
    CHECK(c.joint_names[2] == "base_yaw");
    for (int i = 0; i < c.nq(); ++i) {
      const std::string& n = c.joint_names[i];
      const vkc::JointRole expect = i < 3 ? vkc::JointRole::Base
                                    : n == "a_attach" ? vkc::JointRole::Attachment
                                    : n.rfind("a/", 0) == 0 ? vkc::JointRole::Object
                                                            : vkc::JointRole::Arm;
      CHECK(c.roles[i] == expect);
      CHECK(c.lower[i] == s.model.lowerLimits()[s.model.qIndex(n)]);
      CHECK(c.q_indices[i] == s.model.qIndex(n));
      CHECK(c.indexOf(n) == i);
    }
    CHECK(c.indexOf("a_attach") >= 3);
    REQUIRE(c.closed_chains.size() == 1);
    CHECK(c.closed_chains[0].on_chain);
    CHECK(c.closed_chains[0].link == "a/link_0");
    // scatter/gather
    const Eigen::VectorXd qc = c.fromModelQ(s.q);
    CHECK((c.toModelQ(qc) - s.q).norm() == 0.0);
    const Eigen::VectorXd qc2 = Eigen::VectorXd::Random(c.nq());
    const Eigen::VectorXd qm2 = c.toModelQ(qc2);
    CHECK((c.fromModelQ(qm2) - qc2).norm() == 0.0);
    for (int i = 0; i < s.model.nq(); ++i) {  // passive joints held
      bool on = false;
      for (int k : c.q_indices) on = on || k == i;
      if (!on) CHECK(qm2[i] == s.q[i]);
    }
    // a passive joint does not move any chain link: the model Jacobian columns off the chain are zero at the tip
    vkc::Data d(s.model);
    vkc::forwardKinematics(s.model, d, qm2);
    const Eigen::MatrixXd J = vkc::linkJacobian(s.model, d, c.tip_index);
    CHECK(std::abs(J.cwiseAbs().sum() - c.gatherColumns(J).cwiseAbs().sum()) < 1e-12);
  }
}

TEST_CASE("Jacobians on the VKC match central finite differences (model and chain)", "[graph][vkc][jacobian]") {
  std::mt19937 rng(49);
  for (int trial = 0; trial < 8; ++trial) {
    Scene sc = randomScene(rng);
    VkcState s = vkc::attach(sc.s, randomRobotLink(sc, rng), "a", randomObjectLink(sc.s, "a", rng),
                             randomPose(rng, 0.2), vkc::VirtualJoint::revolute(Eigen::Vector3d::UnitX()));
    s = s.withConfiguration(randomQ(s.model, rng));
    vkc::Data d(s.model);
    vkc::forwardKinematics(s.model, d, s.q);
    for (int link = 0; link < s.model.nlinks(); ++link) {
      const Eigen::MatrixXd J = vkc::linkJacobian(s.model, d, link);
      CHECK((J - fdJacobian(s.model, s.q, link)).cwiseAbs().maxCoeff() < 1e-7);
    }
    // chain Jacobian = gathered columns = finite differences in chain coordinates
    const vkc::Chain c = vkc::extractChain(s, "a/link_0");
    const Eigen::MatrixXd Jc = c.gatherColumns(vkc::linkJacobian(s.model, d, c.tip_index));
    const Eigen::VectorXd qc = c.fromModelQ(s.q);
    const double h = 1e-6;
    for (int i = 0; i < c.nq(); ++i) {
      Eigen::VectorXd qp = qc, qm = qc;
      qp[i] += h;
      qm[i] -= h;
      const auto Pp = fkByName(s.model, c.toModelQ(qp)), Pm = fkByName(s.model, c.toModelQ(qm));
      const Eigen::Vector3d v = (Pp.at(c.tip_link).translation() - Pm.at(c.tip_link).translation()) / (2 * h);
      const Eigen::Vector3d w =
          vkc::logSO3((Pp.at(c.tip_link).linear() * Pm.at(c.tip_link).linear().transpose()).eval()) / (2 * h);
      CHECK((Jc.block<3, 1>(0, i) - v).norm() < 1e-7);
      CHECK((Jc.block<3, 1>(3, i) - w).norm() < 1e-7);
    }
  }
}

TEST_CASE("door: along a motion satisfying Eq. (2) the frame stays and the door swings like the original model",
          "[graph][vkc][closed_chain]") {
  const Model robot = ur5eArm();
  const Model door = doorModel();
  Eigen::VectorXd q_arm(6);
  q_arm << 0.3, -1.2, 1.5, -1.9, -1.57, 0.2;
  VkcState s = vkc::makeVkcState(robot, "base_link", vkc::VirtualBaseOptions{}, q_arm);
  s = s.withJointValue("base_x", 0.3).withJointValue("base_y", -0.2).withJointValue("base_yaw", 0.4);
  const Eigen::Isometry3d T_w_tool = s.linkPose("tool0");
  const Eigen::Isometry3d T_tool_handle = xyzRpy(0, 0, 0.05, 0.1, 0, 0);  // handle 5 cm beyond tool0, tilted
  const auto Pd0 = fkByName(door, door.neutralConfiguration());
  const Eigen::Isometry3d T_w_frame = T_w_tool * T_tool_handle * Pd0.at("handle").inverse();
  s = vkc::addObject(s, "door", door, T_w_frame);  // anchored by default
  s = vkc::attach(s, "tool0", "door", "handle");
  CHECK(poseDiff(s.object("door").T_parent_grasp, T_tool_handle) < 1e-12);
  CHECK(poseDiff(s.object("door").T_world_root, T_w_frame) < 1e-12);

  vkc::Chain c = vkc::extractChain(s, s.object("door").root_link);
  const std::vector<std::string> names{"base_x",      "base_y",        "base_yaw",      "shoulder_pan_joint",
                                       "shoulder_lift_joint", "elbow_joint", "wrist_1_joint", "wrist_2_joint",
                                       "wrist_3_joint", "door_hinge"};
  CHECK(c.joint_names == names);
  CHECK(c.roles.back() == vkc::JointRole::Object);
  CHECK(c.roles[5] == vkc::JointRole::Arm);
  REQUIRE(c.closed_chains.size() == 1);
  CHECK(c.closed_chains[0].link == "frame");
  const int hinge = c.indexOf("door_hinge");
  Eigen::VectorXd qc = c.fromModelQ(s.q);
  for (int step = 1; step <= 12; ++step) {
    const double theta = 0.05 * step;
    qc[hinge] = theta;
    const double res = solveClosedChain(s.model, c, qc, hinge);
    REQUIRE(res < 1e-10);
    REQUIRE(qc[hinge] == theta);
    const VkcState st = s.withConfiguration(c.toModelQ(qc));
    const auto P = fkByName(st.model, st.q);
    Eigen::VectorXd qd(1);
    qd << theta;
    const auto Pd = fkByName(door, qd);
    CAPTURE(step);
    CHECK(poseDiff(P.at("frame"), T_w_frame) < 1e-9);                    // Eq. (2) holds
    CHECK(poseDiff(P.at("door"), T_w_frame * Pd.at("door")) < 1e-9);      // the door swings about its hinge
    CHECK(poseDiff(P.at("handle"), T_w_frame * Pd.at("handle")) < 1e-9);
    CHECK(poseDiff(P.at("tool0") * T_tool_handle, P.at("handle")) < 1e-12);  // and the hand holds the handle
    const auto v = vkc::objectJointValues(st, "door");
    REQUIRE(v.size() == 1);
    CHECK(v[0].joint == "door_hinge");
    CHECK(v[0].value == theta);
  }
  // the base moved: the motion was coordinated, not arm-only
  CHECK((c.fromModelQ(s.q).head<3>() - qc.head<3>()).norm() > 1e-3);
  // detach: the door is back in its original form, fixed at its frame pose, open by 0.6 rad
  const VkcState st = s.withConfiguration(c.toModelQ(qc));
  const VkcState d = vkc::detach(st, "door");
  CHECK(worstPoseChange(st, d) < 1e-12);
  CHECK(poseDiff(d.object("door").T_parent_root, T_w_frame) < 1e-9);
  CHECK(d.jointValue("door_hinge") == Approx(0.6).epsilon(0).margin(1e-15));
  CHECK(d.model.joint(d.model.jointIndex("door_hinge")).parent == "frame");
}

TEST_CASE("bad input: clear vkc::InvalidArgument naming the item", "[graph][errors]") {
  std::mt19937 rng(50);
  Scene sc = randomScene(rng);
  const VkcState& s = sc.s;
  using Catch::Contains;
  CHECK_THROWS_AS(vkc::attach(s, "no_such_ee", "a", "link_0"), vkc::InvalidArgument);
  CHECK_THROWS_WITH(vkc::attach(s, "no_such_ee", "a", "link_0"), Contains("no_such_ee"));
  CHECK_THROWS_WITH(vkc::attach(s, sc.robot.link(1).name, "a", "not_a_link"),
                    Contains("not_a_link") && Contains("object 'a'"));
  CHECK_THROWS_WITH(vkc::attach(s, sc.robot.link(1).name, "a", "arm/link_7"), Contains("object 'a'"));  // a robot link
  CHECK_THROWS_WITH(vkc::attach(s, sc.robot.link(1).name, "ghost", "link_0"), Contains("ghost"));
  const VkcState att = vkc::attach(s, sc.robot.link(1).name, "a", "link_0");
  CHECK_THROWS_WITH(vkc::attach(att, sc.robot.link(1).name, "a", "link_0"), Contains("'a' is already attached"));
  CHECK_THROWS_WITH(vkc::detach(s, "a"), Contains("'a' is not attached"));
  CHECK_THROWS_WITH(vkc::detach(s, "ghost"), Contains("ghost"));
  CHECK_THROWS_WITH(vkc::detach(att, "a", "no_container"), Contains("no_container"));
  CHECK_THROWS_WITH(vkc::detach(att, "a", "a/link_0"), Contains("a/link_0") && Contains("hangs from the object"));
  CHECK_THROWS_WITH(vkc::attach(s, "a/link_1", "a", "link_0"), Contains("a/link_1") && Contains("loop"));
  CHECK_THROWS_WITH(vkc::attach(s, sc.robot.link(1).name, "a", "link_0", std::nullopt,
                                vkc::VirtualJoint::revolute(Eigen::Vector3d::Zero())),
                    Contains("axis"));
  // objects
  CHECK_THROWS_WITH(vkc::addObject(s, "a", s.object("a").original, Eigen::Isometry3d::Identity()),
                    Contains("already has an object named 'a'"));
  CHECK_THROWS_WITH(vkc::addObject(s, "c", s.object("a").original, Eigen::Isometry3d::Identity(),
                                   vkc::ObjectOptions{"", vkc::BaseMount::Free, "", {}, ""}),
                    Contains("link name 'link_0'") && Contains("prefix"));  // robot has link_0 too
  CHECK_THROWS_WITH(vkc::addObject(s, "c", s.object("a").original, Eigen::Isometry3d::Identity(),
                                   vkc::ObjectOptions{"shelf", vkc::BaseMount::Free, "c/", {}, ""}),
                    Contains("unknown parent link 'shelf'"));
  CHECK_THROWS_WITH(vkc::addObject(s, "c", s.object("a").original, Eigen::Isometry3d::Identity(),
                                   vkc::ObjectOptions{"", vkc::BaseMount::Free, "c/", Eigen::VectorXd::Zero(99), ""}),
                    Contains("size 99"));
  // base and chain
  CHECK_THROWS_WITH(vkc::addVirtualBase(sc.robot, "no_base"), Contains("no_base"));
  CHECK_THROWS_WITH(vkc::addVirtualBase(vkc::addVirtualBase(sc.robot, sc.base), "world"), Contains("world"));
  CHECK_THROWS_WITH(vkc::extractChain(s, "no_tip"), Contains("no_tip"));
  CHECK_THROWS_WITH(vkc::extractChain(s, "a/link_0").indexOf("bogus_joint"), Contains("bogus_joint"));
  CHECK_THROWS_WITH(s.object("a").linkName("nope"), Contains("nope"));
  const vkc::Chain c = vkc::extractChain(s, "a/link_0");
  CHECK_THROWS_WITH(c.toModelQ(Eigen::VectorXd::Zero(c.nq() + 1)), Contains("size"));
}
