// Collision benchmarks: a mobile manipulator (Husky-like base + UR5e-like arm, built in code) among household
// obstacles at random states: all pairs within 5 cm with gradients; and per-pair narrow-phase times against
// FCL's raw calls. Signed distance and its gradient implement Eqs. (6) and (7) of the paper.
// (Eigen's alignment is pinned for all benchmarks in benchmarks/CMakeLists.txt: see there.)
#include <benchmark/benchmark.h>

#include <random>

#include "vkc/collision/collision.hpp"
#include "vkc/io/urdf.hpp"
#include "vkc/scenes/scene_file.hpp"

#include <filesystem>
#include <iostream>

namespace {

using namespace vkc;

Eigen::Isometry3d pose(double x, double y, double z, double yaw = 0.0, double roll = 0.0) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()))
                   .toRotationMatrix();
  T.translation() << x, y, z;
  return T;
}

JointSpec joint(const std::string& name, JointType type, const std::string& parent, const std::string& child,
                const Eigen::Isometry3d& origin, const Eigen::Vector3d& axis, double lo, double hi) {
  JointSpec j;
  j.name = name;
  j.type = type;
  j.parent = parent;
  j.child = child;
  j.origin = origin;
  j.axis = axis;
  j.limits.lower = lo;
  j.limits.upper = hi;
  j.limits.velocity = 1.0;
  return j;
}

// world -x-y-yaw-> base (Husky-sized box + 4 wheel cylinders + top plate) -fixed-> UR5e-like arm (6 revolute,
// cylinders and capsules sized after the UR5e) -fixed-> gripper (palm box + 2 finger boxes). 9 DoF, 11 links with
// geometry, 17 shapes.
Model mobileManipulator() {
  const double inf = std::numeric_limits<double>::infinity();
  auto g = [](const Shape& s, const Eigen::Isometry3d& o) { return Geometry{s, o, ""}; };
  const Eigen::Vector3d X = Eigen::Vector3d::UnitX(), Y = Eigen::Vector3d::UnitY(), Z = Eigen::Vector3d::UnitZ();
  std::vector<LinkSpec> links{
      {"world", {}, {}},
      {"base_x", {}, {}},
      {"base_y", {}, {}},
      {"base_link",
       {g(Shape::box(0.99, 0.67, 0.25), pose(0, 0, 0.2)), g(Shape::cylinder(0.165, 0.11), pose(0.256, 0.285, 0.165, 0, M_PI / 2)),
        g(Shape::cylinder(0.165, 0.11), pose(0.256, -0.285, 0.165, 0, M_PI / 2)),
        g(Shape::cylinder(0.165, 0.11), pose(-0.256, 0.285, 0.165, 0, M_PI / 2)),
        g(Shape::cylinder(0.165, 0.11), pose(-0.256, -0.285, 0.165, 0, M_PI / 2)),
        g(Shape::box(0.6, 0.5, 0.05), pose(0.05, 0, 0.35))},
       {}},
      {"ur_base", {g(Shape::cylinder(0.075, 0.08), pose(0, 0, 0.04))}, {}},
      {"shoulder", {g(Shape::cylinder(0.075, 0.18), pose(0, 0, 0))}, {}},
      {"upper_arm", {g(Shape::capsule(0.06, 0.36), pose(0.0, 0.0, 0.212, 0, 0) * pose(0, 0, 0))}, {}},
      {"forearm", {g(Shape::capsule(0.05, 0.33), pose(0, 0, 0.196))}, {}},
      {"wrist_1", {g(Shape::cylinder(0.045, 0.12), pose(0, 0, 0))}, {}},
      {"wrist_2", {g(Shape::cylinder(0.045, 0.12), pose(0, 0, 0))}, {}},
      {"wrist_3", {g(Shape::cylinder(0.045, 0.05), pose(0, 0, 0.0))}, {}},
      {"gripper",
       {g(Shape::box(0.08, 0.12, 0.06), pose(0, 0, 0.06)), g(Shape::box(0.02, 0.02, 0.06), pose(0, 0.04, 0.12)),
        g(Shape::box(0.02, 0.02, 0.06), pose(0, -0.04, 0.12))},
       {}},
  };
  std::vector<JointSpec> joints{
      joint("base_x_joint", JointType::Prismatic, "world", "base_x", Eigen::Isometry3d::Identity(), X, -inf, inf),
      joint("base_y_joint", JointType::Prismatic, "base_x", "base_y", Eigen::Isometry3d::Identity(), Y, -inf, inf),
      joint("base_yaw_joint", JointType::Continuous, "base_y", "base_link", Eigen::Isometry3d::Identity(), Z, -inf, inf),
      joint("arm_mount", JointType::Fixed, "base_link", "ur_base", pose(0.3, 0, 0.375), Z, 0, 0),
      joint("shoulder_pan", JointType::Revolute, "ur_base", "shoulder", pose(0, 0, 0.1625), Z, -6.28, 6.28),
      joint("shoulder_lift", JointType::Revolute, "shoulder", "upper_arm", pose(0, 0, 0), Y, -6.28, 6.28),
      joint("elbow", JointType::Revolute, "upper_arm", "forearm", pose(0, 0, 0.425), Y, -3.14, 3.14),
      joint("wrist_1_joint", JointType::Revolute, "forearm", "wrist_1", pose(0, 0, 0.392), Y, -6.28, 6.28),
      joint("wrist_2_joint", JointType::Revolute, "wrist_1", "wrist_2", pose(0, 0.133, 0.0), Z, -6.28, 6.28),
      joint("wrist_3_joint", JointType::Revolute, "wrist_2", "wrist_3", pose(0, 0, 0.0997), Y, -6.28, 6.28),
      joint("gripper_mount", JointType::Fixed, "wrist_3", "gripper", pose(0, 0.0996, 0, 0, -M_PI / 2), Z, 0, 0),
  };
  return Model("mobile_manipulator", links, joints);
}

// A 6 m x 5 m room: 4 walls, a wall with a door opening, a table with 4 legs, 2 chairs, a cabinet, a fridge, a
// sofa, a lamp (cylinder), a shelf with 3 boards, a vase (sphere): 30 shapes.
void addHousehold(CollisionScene& scene) {
  scene.addObstacle("wall_n", Shape::box(6.0, 0.1, 2.5), pose(0, 2.5, 1.25));
  scene.addObstacle("wall_s", Shape::box(6.0, 0.1, 2.5), pose(0, -2.5, 1.25));
  scene.addObstacle("wall_e", Shape::box(0.1, 5.0, 2.5), pose(3.0, 0, 1.25));
  scene.addObstacle("wall_w", Shape::box(0.1, 5.0, 2.5), pose(-3.0, 0, 1.25));
  scene.addObstacle("partition_a", Shape::box(0.1, 1.8, 2.5), pose(0.8, 1.6, 1.25));
  scene.addObstacle("partition_b", Shape::box(0.1, 1.8, 2.5), pose(0.8, -1.6, 1.25));
  StaticObstacle table{"table", pose(-1.5, 1.2, 0), {}};
  table.geometries.push_back(Geometry{Shape::box(1.2, 0.8, 0.04), pose(0, 0, 0.74), "top"});
  for (int i = 0; i < 4; ++i)
    table.geometries.push_back(
        Geometry{Shape::cylinder(0.025, 0.72), pose(i & 1 ? 0.55 : -0.55, i & 2 ? 0.35 : -0.35, 0.36), "leg"});
  scene.addObstacle(table);
  for (int c = 0; c < 2; ++c) {
    StaticObstacle chair{c ? "chair_2" : "chair_1", pose(-1.5 + (c ? 0.4 : -0.4), 0.6, 0, c ? 0.2 : -0.3), {}};
    chair.geometries.push_back(Geometry{Shape::box(0.45, 0.45, 0.45), pose(0, 0, 0.225), "seat"});
    chair.geometries.push_back(Geometry{Shape::box(0.45, 0.05, 0.5), pose(0, -0.2, 0.7), "back"});
    scene.addObstacle(chair);
  }
  scene.addObstacle("cabinet", Shape::box(0.6, 0.45, 0.9), pose(2.2, -2.1, 0.45));
  scene.addObstacle("fridge", Shape::box(0.7, 0.7, 1.8), pose(2.5, 1.9, 0.9));
  scene.addObstacle("sofa", Shape::box(2.0, 0.9, 0.8), pose(-1.8, -1.9, 0.4));
  scene.addObstacle("lamp", Shape::cylinder(0.15, 1.6), pose(-2.6, 2.1, 0.8));
  StaticObstacle shelf{"shelf", pose(1.5, 2.25, 0), {}};
  for (int b = 0; b < 3; ++b) shelf.geometries.push_back(Geometry{Shape::box(1.0, 0.3, 0.03), pose(0, 0, 0.4 + 0.5 * b), "board"});
  shelf.geometries.push_back(Geometry{Shape::box(0.03, 0.3, 1.5), pose(-0.5, 0, 0.75), "side"});
  shelf.geometries.push_back(Geometry{Shape::box(0.03, 0.3, 1.5), pose(0.5, 0, 0.75), "side"});
  scene.addObstacle(shelf);
  scene.addObstacle("vase", Shape::sphere(0.1), pose(1.3, 2.25, 0.52));
  scene.addObstacle("counter", Shape::box(1.5, 0.6, 0.9), pose(2.0, 0.0, 0.45));
  scene.addObstacle("stool", Shape::cylinder(0.18, 0.6), pose(1.7, -0.7, 0.3));
}

// The loaded robot on a planar virtual base: world -x-> -y-> -yaw-> robot root.
Model withPlanarBase(const Model& robot) {
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<LinkSpec> links{{"world", {}, {}}, {"base_x", {}, {}}, {"base_y", {}, {}}};
  for (const auto& l : robot.links()) links.push_back(l);
  std::vector<JointSpec> joints{
      joint("base_x_joint", JointType::Prismatic, "world", "base_x", Eigen::Isometry3d::Identity(), Eigen::Vector3d::UnitX(), -inf, inf),
      joint("base_y_joint", JointType::Prismatic, "base_x", "base_y", Eigen::Isometry3d::Identity(), Eigen::Vector3d::UnitY(), -inf, inf),
      joint("base_yaw_joint", JointType::Continuous, "base_y", robot.link(0).name, Eigen::Isometry3d::Identity(),
            Eigen::Vector3d::UnitZ(), -inf, inf)};
  for (const auto& j : robot.joints()) joints.push_back(j);
  return Model(robot.name() + "_planar", links, joints);
}

struct Setup {
  std::string what;  // declared first: makeModel() writes it before the model is built
  Model model;
  Data data{model};
  CollisionScene scene{model};
  std::vector<Eigen::VectorXd> states;
  static Model makeModel(std::string& what) {
    const std::string urdf = std::string(VKC_MODELS_DIR) + "/husky_ur5e.urdf";
    if (std::filesystem::exists(urdf)) {
      what = "Husky+UR5e (models/husky_ur5e.urdf) on a planar base in householdScene()";
      return withPlanarBase(loadUrdf(urdf));
    }
    what = "programmatic Husky-like + UR5e-like in a programmatic room";
    return mobileManipulator();
  }
  Setup() : model(makeModel(what)), data(model), scene(model) {
    Eigen::Vector2d lo(-2.4, -2.0), hi(2.4, 2.0);
    if (what.rfind("Husky", 0) == 0) {
      const Scene hs = householdScene(VKC_MODELS_DIR);
      for (const auto& o : hs.obstacles) scene.addObstacle(o.name, o.shape, o.pose);
      for (const auto& obj : hs.objects) {
        const Model m = loadUrdf(obj.urdf);
        Eigen::VectorXd q = m.neutralConfiguration();
        for (const auto& kv : obj.initial_joint_values)
          if (m.hasJoint(kv.first) && m.jointQIndex(m.jointIndex(kv.first)) >= 0) q[m.qIndex(kv.first)] = kv.second;
        scene.addStaticModel(m, q, obj.pose, obj.name + "/");
      }
      lo = hs.bounds_min + Eigen::Vector2d(0.4, 0.4);
      hi = hs.bounds_max - Eigen::Vector2d(0.4, 0.4);
    } else {
      addHousehold(scene);
    }
    std::mt19937 rng(1);
    std::uniform_real_distribution<double> ux(lo.x(), hi.x()), uy(lo.y(), hi.y()), ua(-3.0, 3.0);
    for (int k = 0; k < 256; ++k) {
      Eigen::VectorXd q(model.nq());
      q[0] = ux(rng);
      q[1] = uy(rng);
      for (int i = 2; i < model.nq(); ++i) {
        const double l = std::max(model.lowerLimits()[i], -3.0), u = std::min(model.upperLimits()[i], 3.0);
        q[i] = std::uniform_real_distribution<double>(l, u)(rng);
      }
      states.push_back(q);
    }
    std::cerr << "setup: " << what << ": nq " << model.nq() << ", " << scene.numLinkObjects() << " link shapes, "
              << scene.nobstacles() << " obstacles with " << scene.numObstacleObjects() << " shapes\n";
  }
};

Setup& setup() {
  static Setup s;
  return s;
}

void BM_QueryWithin5cmWithGradients(benchmark::State& state) {
  Setup& s = setup();
  std::vector<Contact> cs;
  Eigen::MatrixXd G(64, s.model.nq());
  size_t k = 0;
  double contacts = 0, narrow = 0, n = 0;
  for (auto _ : state) {
    const Eigen::VectorXd& q = s.states[k++ % s.states.size()];
    forwardKinematics(s.model, s.data, q);
    s.scene.update(s.model, s.data);
    s.scene.contacts(0.05, cs);
    if (static_cast<int>(cs.size()) > G.rows()) G.resize(static_cast<Eigen::Index>(cs.size()), s.model.nq());
    for (size_t i = 0; i < cs.size(); ++i) distanceGradient(s.model, s.data, cs[i], G.row(static_cast<Eigen::Index>(i)));
    benchmark::DoNotOptimize(G.data());
    contacts += static_cast<double>(cs.size());
    narrow += s.scene.lastNarrowPhaseCount();
    n += 1;
  }
  state.counters["contacts"] = contacts / n;
  state.counters["narrow_pairs"] = narrow / n;
}
BENCHMARK(BM_QueryWithin5cmWithGradients);

void BM_QueryWithin5cmBruteForce(benchmark::State& state) {
  Setup& s = setup();
  size_t k = 0;
  for (auto _ : state) {
    const Eigen::VectorXd& q = s.states[k++ % s.states.size()];
    forwardKinematics(s.model, s.data, q);
    s.scene.update(s.model, s.data);
    auto cs = s.scene.contactsBruteForce(0.05);
    benchmark::DoNotOptimize(cs.data());
  }
  // geometry pairs the brute force evaluates (not allowed by the matrix, AABB pre-check included)
  int pairs = 0;
  const auto& acm = s.scene.allowedCollisions();
  std::vector<int> geoms(s.model.nlinks(), 0);
  for (int i = 0; i < s.model.nlinks(); ++i) geoms[i] = static_cast<int>(s.model.link(i).collision.size());
  for (int a = 0; a < s.model.nlinks(); ++a) {
    for (int b = a + 1; b < s.model.nlinks(); ++b)
      if (!acm.linksAllowed(a, b)) pairs += geoms[a] * geoms[b];
    for (int o = 0; o < s.scene.nobstacles(); ++o)
      pairs += geoms[a] * static_cast<int>(s.scene.obstacle(o).geometries.size());
  }
  state.counters["all_pairs"] = pairs;
}
BENCHMARK(BM_QueryWithin5cmBruteForce);

void BM_IsColliding(benchmark::State& state) {
  Setup& s = setup();
  size_t k = 0;
  int hits = 0, n = 0;
  for (auto _ : state) {
    const Eigen::VectorXd& q = s.states[k++ % s.states.size()];
    forwardKinematics(s.model, s.data, q);
    s.scene.update(s.model, s.data);
    hits += s.scene.isColliding();
    ++n;
  }
  state.counters["colliding_fraction"] = static_cast<double>(hits) / n;
}
BENCHMARK(BM_IsColliding);

void BM_UpdateOnly(benchmark::State& state) {
  Setup& s = setup();
  size_t k = 0;
  for (auto _ : state) {
    const Eigen::VectorXd& q = s.states[k++ % s.states.size()];
    forwardKinematics(s.model, s.data, q);
    s.scene.update(s.model, s.data);
  }
}
BENCHMARK(BM_UpdateOnly);

// ---- per-pair times: vkc's narrow phase vs FCL's raw calls on the same pair
struct Pair {
  std::shared_ptr<fcl::CollisionGeometryd> a, b;
  fcl::Transform3d ta, tb;
};
const char* const kPairNames[] = {"box-box", "cylinder-box", "capsule-box", "cylinder-cylinder"};
Pair makePair(int kind, bool penetrating) {
  Pair p;
  p.b = std::make_shared<fcl::Boxd>(1.0, 1.0, 1.0);
  p.tb = fcl::Transform3d::Identity();
  p.ta = fcl::Transform3d::Identity();
  p.ta.linear() = Eigen::AngleAxisd(0.3, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  if (kind == 0) p.a = std::make_shared<fcl::Boxd>(0.4, 0.3, 0.5);
  else if (kind == 1) p.a = std::make_shared<fcl::Cylinderd>(0.15, 0.5);
  else if (kind == 2) p.a = std::make_shared<fcl::Capsuled>(0.15, 0.5);
  else p.a = std::make_shared<fcl::Cylinderd>(0.15, 0.5);
  if (kind == 3) p.b = std::make_shared<fcl::Cylinderd>(0.5, 1.0);  // the generic (no closed form) path
  p.ta.translation() << (penetrating ? 0.65 : 0.85), 0.1, 0.05;
  return p;
}

void BM_PairVkc(benchmark::State& state) {
  const Pair p = makePair(static_cast<int>(state.range(0)), state.range(1) != 0);
  fcl::CollisionObjectd a(p.a, p.ta), b(p.b, p.tb);
  double d = 0;
  for (auto _ : state) {
    const auto r = detail::pairDistance(a, b);
    d = r.distance;
    benchmark::DoNotOptimize(d);
  }
  state.SetLabel(std::string(kPairNames[state.range(0)]) + (state.range(1) ? " penetrating" : " separated"));
}
BENCHMARK(BM_PairVkc)->Args({0, 0})->Args({0, 1})->Args({1, 0})->Args({1, 1})->Args({2, 0})->Args({2, 1})->Args({3, 0})->Args({3, 1});

void BM_PairFclSignedDistance(benchmark::State& state) {
  const Pair p = makePair(static_cast<int>(state.range(0)), state.range(1) != 0);
  fcl::CollisionObjectd a(p.a, p.ta), b(p.b, p.tb);
  fcl::DistanceRequestd req(true, true, 0.0, 0.0, 1e-6, fcl::GST_LIBCCD);
  double d = 0;
  for (auto _ : state) {
    fcl::DistanceResultd res;
    fcl::distance(&a, &b, req, res);
    d = res.min_distance;
    benchmark::DoNotOptimize(d);
  }
  state.SetLabel(std::string(kPairNames[state.range(0)]) + (state.range(1) ? " penetrating" : " separated"));
}
BENCHMARK(BM_PairFclSignedDistance)->Args({0, 0})->Args({0, 1})->Args({1, 0})->Args({1, 1})->Args({2, 0})->Args({2, 1})->Args({3, 0})->Args({3, 1});

void BM_PairFclCollideContacts(benchmark::State& state) {
  const Pair p = makePair(static_cast<int>(state.range(0)), true);
  fcl::CollisionObjectd a(p.a, p.ta), b(p.b, p.tb);
  fcl::CollisionRequestd req(8, true);
  req.gjk_solver_type = fcl::GST_LIBCCD;
  double depth = 0;
  for (auto _ : state) {
    fcl::CollisionResultd res;
    fcl::collide(&a, &b, req, res);
    depth = res.numContacts() ? res.getContact(0).penetration_depth : 0.0;
    benchmark::DoNotOptimize(depth);
  }
  state.counters["depth"] = depth;
  state.SetLabel(std::string(kPairNames[state.range(0)]) + " penetrating");
}
BENCHMARK(BM_PairFclCollideContacts)->Arg(0)->Arg(1)->Arg(2)->Arg(3);

}  // namespace

BENCHMARK_MAIN();
