// Kinematics speed: vkc forward kinematics (all links) and the end-effector Jacobian, side by side with KDL
// (ChainFkSolverPos_recursive, ChainJntToJacSolver) on the UR5e alone and on a 9-DoF planar base + UR5e;
// plus one inverse kinematics solve. Paper context: Sec. III (the VKC is one serial chain whose FK and
// Jacobian the optimizer evaluates at every waypoint of every SQP iteration).
#include <benchmark/benchmark.h>

#include <kdl/chain.hpp>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainjnttojacsolver.hpp>
#include <kdl/tree.hpp>
#include <kdl_parser/kdl_parser.hpp>

#include <algorithm>
#include <random>
#include <stdexcept>
#include <vector>

#include "../tests/common/ur5e.hpp"
#include "vkc/io/urdf.hpp"
#include "vkc/kinematics/inverse_kinematics.hpp"
#include "vkc/kinematics/jacobian.hpp"

namespace {

struct Setup {
  vkc::Model model;
  int tip;
  KDL::Chain chain;
  Eigen::VectorXd q;
  KDL::JntArray q_kdl;

  explicit Setup(const std::string& urdf) : model(vkc::parseUrdf(urdf)), tip(model.linkIndex("tool0")) {
    KDL::Tree tree;
    if (!kdl_parser::treeFromString(urdf, tree)) throw std::runtime_error("kdl_parser failed");
    if (!tree.getChain(model.link(0).name, "tool0", chain)) throw std::runtime_error("no KDL chain");
    std::mt19937 rng(1);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    q.resize(model.nq());
    for (int i = 0; i < model.nq(); ++i) q[i] = u(rng);
    // KDL joint k is vkc q index k for these chains (both in root-to-tip order).
    q_kdl.resize(chain.getNrOfJoints());
    for (unsigned k = 0; k < chain.getNrOfJoints(); ++k) q_kdl(k) = q[k];
  }
};

const Setup& ur5e() {
  static const Setup s(vkc::testing::ur5eUrdf());
  return s;
}
const Setup& mobile() {
  static const Setup s(vkc::testing::mobileUr5eUrdf());
  return s;
}
const Setup& pick(int which) { return which == 0 ? ur5e() : mobile(); }

void nameRobot(benchmark::State& state) { state.SetLabel(state.range(0) == 0 ? "UR5e 6-DoF" : "base+UR5e 9-DoF"); }

void BM_vkc_FK(benchmark::State& state) {
  const Setup& s = pick(static_cast<int>(state.range(0)));
  vkc::Data data(s.model);
  for (auto _ : state) {
    vkc::forwardKinematics(s.model, data, s.q);
    benchmark::DoNotOptimize(data.link_poses.back());
  }
  nameRobot(state);
}

void BM_KDL_FK(benchmark::State& state) {
  const Setup& s = pick(static_cast<int>(state.range(0)));
  KDL::ChainFkSolverPos_recursive solver(s.chain);
  std::vector<KDL::Frame> frames(s.chain.getNrOfSegments());
  for (auto _ : state) {
    solver.JntToCart(s.q_kdl, frames);  // every segment, like vkc's FK of every link
    benchmark::DoNotOptimize(frames.back());
  }
  nameRobot(state);
}

void BM_vkc_FK_Jacobian(benchmark::State& state) {
  const Setup& s = pick(static_cast<int>(state.range(0)));
  vkc::Data data(s.model);
  Eigen::Matrix<double, 6, Eigen::Dynamic> J(6, s.model.nq());
  const Eigen::Vector3d origin = Eigen::Vector3d::Zero();
  for (auto _ : state) {
    vkc::forwardKinematics(s.model, data, s.q);
    vkc::linkJacobian(s.model, data, s.tip, origin, J);
    benchmark::DoNotOptimize(J.data());
  }
  nameRobot(state);
}

void BM_vkc_Jacobian_only(benchmark::State& state) {
  const Setup& s = pick(static_cast<int>(state.range(0)));
  vkc::Data data(s.model);
  Eigen::Matrix<double, 6, Eigen::Dynamic> J(6, s.model.nq());
  const Eigen::Vector3d origin = Eigen::Vector3d::Zero();
  vkc::forwardKinematics(s.model, data, s.q);
  for (auto _ : state) {
    vkc::linkJacobian(s.model, data, s.tip, origin, J);
    benchmark::DoNotOptimize(J.data());
  }
  nameRobot(state);
}

void BM_KDL_Jacobian(benchmark::State& state) {  // JntToJac runs its own forward pass
  const Setup& s = pick(static_cast<int>(state.range(0)));
  KDL::ChainJntToJacSolver solver(s.chain);
  KDL::Jacobian jac(s.chain.getNrOfJoints());
  for (auto _ : state) {
    solver.JntToJac(s.q_kdl, jac);
    benchmark::DoNotOptimize(jac.data.data());
  }
  nameRobot(state);
}

void BM_vkc_IK(benchmark::State& state) {
  const Setup& s = pick(static_cast<int>(state.range(0)));
  vkc::Data data(s.model);
  vkc::forwardKinematics(s.model, data, s.q);
  const Eigen::Isometry3d target = data.link_poses[s.tip];
  const Eigen::VectorXd seed = s.model.neutralConfiguration();
  int iterations = 0, converged = 0;
  for (auto _ : state) {
    const vkc::IkResult r = vkc::solveIk(s.model, data, s.tip, target, seed);
    iterations = r.iterations;
    converged = r.status == vkc::IkStatus::Converged;
    benchmark::DoNotOptimize(r.q.data());
  }
  state.counters["iterations"] = iterations;
  state.counters["converged"] = converged;
  nameRobot(state);
}

}  // namespace

// On a shared machine the minimum over repetitions (--benchmark_repetitions=N) is the least disturbed number.
double minimum(const std::vector<double>& v) { return *std::min_element(v.begin(), v.end()); }

BENCHMARK(BM_vkc_FK)->Arg(0)->Arg(1)->ComputeStatistics("min", minimum);
BENCHMARK(BM_KDL_FK)->Arg(0)->Arg(1)->ComputeStatistics("min", minimum);
BENCHMARK(BM_vkc_FK_Jacobian)->Arg(0)->Arg(1)->ComputeStatistics("min", minimum);
BENCHMARK(BM_vkc_Jacobian_only)->Arg(0)->Arg(1)->ComputeStatistics("min", minimum);
BENCHMARK(BM_KDL_Jacobian)->Arg(0)->Arg(1)->ComputeStatistics("min", minimum);
BENCHMARK(BM_vkc_IK)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond)->ComputeStatistics("min", minimum);

BENCHMARK_MAIN();
