// Conservative advancement: the per-pair motion bounds against measured motion and distance changes, and
// validateTrajectory() against the dense 1-cm sampler it replaced (kept here as the oracle): same verdict, same
// first colliding state, a reported collision is real, far fewer states checked away from obstacles.
#include <catch2/catch.hpp>

#include "collision_helpers.hpp"

using namespace vkc;
using namespace vkc::testing;

namespace {

// The dense validator as it was before conservative advancement: every grid state of every segment is checked.
TrajectoryCheck denseValidate(const Model& model, Data& data, CollisionScene& scene, const Eigen::MatrixXd& trajectory,
                              double max_step, double tolerance) {
  TrajectoryCheck r;
  const int T = static_cast<int>(trajectory.rows());
  Eigen::VectorXd q(model.nq());
  auto test = [&](int step, double t) {
    forwardKinematics(model, data, q);
    scene.update(model, data);
    ++r.states_checked;
    if (!scene.isColliding(tolerance)) return false;
    r.collision_free = false;
    r.step = step;
    r.fraction = t;
    r.q = q;
    for (const Contact& c : scene.contacts(-tolerance))
      if (!r.contact || c.distance < r.contact->distance) r.contact = c;
    return true;
  };
  for (int k = 0; k + 1 < T; ++k) {
    const Eigen::VectorXd a = trajectory.row(k).transpose(), b = trajectory.row(k + 1).transpose();
    const int N = sweptSubsteps(model, scene, a, b, max_step);
    for (int s = 0; s < N; ++s) {
      const double t = static_cast<double>(s) / N;
      q = (1.0 - t) * a + t * b;
      if (test(k, t)) return r;
    }
  }
  q = trajectory.row(T - 1).transpose();
  test(T - 1, 0.0);
  return r;
}

// The test arm on a planar base: world -x-y-> carriage -yaw-> base -> (the test arm's links and joints).
Model mobileArm() {
  const Model arm = testArm();
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<LinkSpec> links{{"world", {}, {}}, {"px", {}, {}}, {"py", {}, {}}};
  for (int i = 1; i < arm.nlinks(); ++i) links.push_back(arm.link(i));
  const Eigen::Isometry3d I = Eigen::Isometry3d::Identity();
  std::vector<JointSpec> joints{joint("jx", JointType::Prismatic, "world", "px", I, Eigen::Vector3d::UnitX(), -inf, inf),
                                joint("jy", JointType::Prismatic, "px", "py", I, Eigen::Vector3d::UnitY(), -inf, inf),
                                joint("jbase", JointType::Revolute, "py", "base", I, Eigen::Vector3d::UnitZ())};
  for (int j = 1; j < arm.njoints(); ++j) joints.push_back(arm.joint(j));
  return Model("mobile_arm", links, joints);
}

// Points on every geometry of a link (box corners, extreme points of round shapes), in the link frame.
std::vector<Eigen::Vector3d> linkPoints(const Model& model, int link) {
  std::vector<Eigen::Vector3d> pts;
  for (const Geometry& g : model.link(link).collision) {
    const double r = g.shape.type == ShapeType::Box ? 0.0 : g.shape.radius;
    const Eigen::Vector3d h = g.shape.type == ShapeType::Box ? Eigen::Vector3d(0.5 * g.shape.size)
                                                              : Eigen::Vector3d(r, r, 0.5 * g.shape.length + r);
    for (int s = 0; s < 8; ++s)
      pts.push_back(g.origin * Eigen::Vector3d((s & 1 ? 1 : -1) * h.x(), (s & 2 ? 1 : -1) * h.y(),
                                               (s & 4 ? 1 : -1) * h.z()));
  }
  return pts;
}

void requireSameResult(const TrajectoryCheck& fast, const TrajectoryCheck& dense) {
  REQUIRE(fast.collision_free == dense.collision_free);
  CHECK(fast.states_checked <= dense.states_checked);
  if (dense.collision_free) return;
  CHECK(fast.step == dense.step);
  CHECK(fast.fraction == dense.fraction);
  CHECK(fast.q == dense.q);
  REQUIRE(fast.contact.has_value());
  REQUIRE(dense.contact.has_value());
  CHECK(keyOf(*fast.contact) == keyOf(*dense.contact));
  CHECK(fast.contact->distance == dense.contact->distance);
}

}  // namespace

TEST_CASE("per-link and per-pair motion bounds bound measured motion and distance change", "[collision][advancement]") {
  const Model model = mobileArm();
  Data data(model);
  CollisionScene scene(model);
  addArmObstacles(scene);
  PairMotionBounds bounds(model, scene);
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const int nl = model.nlinks();
  std::vector<std::vector<Eigen::Vector3d>> pts(nl);
  for (int l = 0; l < nl; ++l) pts[l] = linkPoints(model, l);
  int self_pairs_seen = 0;
  for (int trial = 0; trial < 30; ++trial) {
    Eigen::VectorXd q0(model.nq()), q1(model.nq());
    for (int i = 0; i < model.nq(); ++i) {
      q0[i] = u(rng);
      q1[i] = q0[i] + 0.4 * u(rng);
    }
    bounds.setSegment(model, q0, q1);
    const double global = motionBound(model, scene, q0, q1);
    CHECK(bounds.maxPairBound() <= 2.0 * global + 1e-12);
    std::map<PairKey, std::pair<double, double>> range;  // pair distance: min, max over the segment
    std::map<PairKey, std::pair<int, int>> links_of;
    for (int s = 0; s <= 100; ++s) {
      const double t = s / 100.0;
      const Eigen::VectorXd q = (1 - t) * q0 + t * q1;
      forwardKinematics(model, data, q);
      scene.update(model, data);
      for (const Contact& c : scene.contacts(10.0)) {
        auto it = range.find(keyOf(c));
        if (it == range.end())
          range[keyOf(c)] = {c.distance, c.distance};
        else
          it->second = {std::min(it->second.first, c.distance), std::max(it->second.second, c.distance)};
        links_of[keyOf(c)] = {c.link_a, c.link_b};
      }
    }
    // per-point path lengths of every link
    for (int l = 0; l < nl; ++l) {
      if (pts[l].empty()) continue;
      std::vector<double> len(pts[l].size(), 0.0);
      std::vector<Eigen::Vector3d> last(pts[l].size());
      for (int s = 0; s <= 200; ++s) {
        const double t = s / 200.0;
        forwardKinematics(model, data, ((1 - t) * q0 + t * q1).eval());
        for (size_t p = 0; p < pts[l].size(); ++p) {
          const Eigen::Vector3d x = data.link_poses[l] * pts[l][p];
          if (s > 0) len[p] += (x - last[p]).norm();
          last[p] = x;
        }
      }
      const double longest = *std::max_element(len.begin(), len.end());
      CAPTURE(trial, l, longest, bounds.linkBound(l), global);
      CHECK(longest <= bounds.linkBound(l) + 1e-12);
      CHECK(bounds.linkBound(l) <= global + 1e-12);
    }
    // a pair's distance changes by at most its bound (links above the common ancestor do not count)
    for (const auto& [key, mm] : range) {
      const auto [a, b] = links_of[key];
      const double change = mm.second - mm.first;
      CAPTURE(trial, a, b, change, bounds.pairBound(a, b));
      CHECK(change <= bounds.pairBound(a, b) + 1e-9);
      CHECK(change <= bounds.maxPairBound() + 1e-9);
      if (b >= 0) ++self_pairs_seen;
    }
  }
  CHECK(self_pairs_seen > 0);
  // the base joints move every link, but no link relative to another
  Eigen::VectorXd q0 = Eigen::VectorXd::Zero(model.nq()), q1 = q0;
  q1[0] = 0.7;
  q1[1] = -0.4;
  q1[2] = 1.1;
  bounds.setSegment(model, q0, q1);
  CHECK(bounds.pairBound(model.linkIndex("upper_arm"), model.linkIndex("hand")) == 0.0);
  CHECK(bounds.pairBound(model.linkIndex("hand"), -1) > 0.7);
  CHECK(bounds.maxPairBound() >= bounds.linkBound(model.linkIndex("hand")));
  CHECK_THROWS_AS(bounds.setSegment(model, Eigen::VectorXd::Zero(2), q1), InvalidArgument);
}

TEST_CASE("advancing validation gives the dense validator's result on random trajectories through obstacles",
          "[collision][advancement]") {
  std::mt19937 rng(2024);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int collided = 0, free = 0;
  long fast_states = 0, dense_states = 0, fast_link_queries = 0;
  for (int variant = 0; variant < 2; ++variant) {
    const Model model = variant == 0 ? testArm() : mobileArm();
    Data data(model);
    CollisionScene scene(model);
    addArmObstacles(scene);
    for (int trial = 0; trial < 40; ++trial) {
      const int T = 3 + trial % 6;
      const double spread = trial % 3 == 0 ? 0.05 : 0.25;  // small motions are often collision-free
      const double max_step = trial % 4 == 0 ? 0.03 : 0.01;
      const double tolerance = trial % 5 == 0 ? 0.003 : 0.0;
      Eigen::MatrixXd traj(T, model.nq());
      Eigen::VectorXd q(model.nq());
      for (int i = 0; i < model.nq(); ++i) q[i] = 0.8 * u(rng);
      if (variant == 1) q[0] = 1.5 * u(rng), q[1] = 1.5 * u(rng);
      for (int k = 0; k < T; ++k) {
        traj.row(k) = q.transpose();
        for (int i = 0; i < model.nq(); ++i) q[i] = std::clamp(q[i] + spread * u(rng), -1.9, 1.9);
      }
      CAPTURE(variant, trial, T, max_step, tolerance);
      const TrajectoryCheck dense = denseValidate(model, data, scene, traj, max_step, tolerance);
      const TrajectoryCheck fast = validateTrajectory(model, data, scene, traj, max_step, tolerance);
      requireSameResult(fast, dense);
      for (int threads : {2, 3, 8}) {  // the segments shared among threads: the same result (and reason)
        CAPTURE(threads);
        const TrajectoryCheck par = validateTrajectory(model, data, scene, traj, max_step, tolerance,
                                                       std::chrono::steady_clock::time_point::max(), threads);
        REQUIRE(par.collision_free == fast.collision_free);
        CHECK(par.step == fast.step);
        CHECK(par.fraction == fast.fraction);
        CHECK(par.q == fast.q);
        REQUIRE(par.contact.has_value() == fast.contact.has_value());
        if (fast.contact) CHECK(keyOf(*par.contact) == keyOf(*fast.contact));
        CHECK(par.reason == fast.reason);
        CHECK(par.scene_queries == std::min(threads, T - 1));  // one per run
      }
      if (trial == 0)
        CHECK_THROWS_AS(validateTrajectory(model, data, scene, traj, max_step, tolerance,
                                           std::chrono::steady_clock::time_point::max(), 0),
                        InvalidArgument);
      // one scene query at the start; after it only the link pairs whose budget runs out are queried again
      CHECK(fast.scene_queries == 1);
      fast_link_queries += fast.link_pair_queries;
      fast_states += fast.states_checked;
      dense_states += dense.states_checked;
      if (fast.collision_free) {
        ++free;
        CHECK(fast.reason == "collision free");
        continue;
      }
      ++collided;
      // the collision is real: at the reported state some pair penetrates beyond the tolerance (brute force)
      forwardKinematics(model, data, fast.q);
      scene.update(model, data);
      double deepest = std::numeric_limits<double>::infinity();
      for (const Contact& c : scene.contactsBruteForce(0.0)) deepest = std::min(deepest, c.distance);
      CHECK(deepest < -tolerance);
      CHECK(fast.contact->distance == Approx(deepest).margin(1e-12));
      CHECK(fast.reason.find(fast.contact->name_b) != std::string::npos);
    }
  }
  CAPTURE(collided, free, fast_states, dense_states, fast_link_queries);
  CHECK(fast_link_queries > 0);
  CHECK(collided >= 10);
  CHECK(free >= 10);
  CHECK(fast_states < dense_states);
}

TEST_CASE("advancing validation needs a handful of states far from everything, dense ones near a thin wall",
          "[collision][advancement]") {
  const Model model = floatingShape(Shape::sphere(0.05));
  Data data(model);
  CollisionScene scene(model);
  scene.addObstacle("wall", Shape::box(0.02, 2.0, 2.0), pose(0.103, 0, 0));
  // 1.2 m of translation far from the wall: the dense check needs 121 states
  Eigen::MatrixXd far(3, model.nq());
  far.row(0) = poseQ(-1.5, -0.6, 0.2).transpose();
  far.row(1) = poseQ(-1.5, 0.0, 0.2).transpose();
  far.row(2) = poseQ(-1.5, 0.6, 0.2).transpose();
  const TrajectoryCheck dense_far = denseValidate(model, data, scene, far, 0.01, 0.0);
  const TrajectoryCheck fast_far = validateTrajectory(model, data, scene, far);
  requireSameResult(fast_far, dense_far);
  CHECK(dense_far.states_checked == 121);
  CHECK(fast_far.collision_free);
  CHECK(fast_far.states_checked <= 20);  // ~1.5 m clear: bounded by the 0.2 m query distance per check
  // sliding past the wall at 2 mm clearance: no advancement possible, every grid state is checked
  Eigen::MatrixXd graze(2, model.nq());
  graze.row(0) = poseQ(0.043, -0.3, 0.0).transpose();
  graze.row(1) = poseQ(0.043, 0.3, 0.0).transpose();
  const TrajectoryCheck dense_g = denseValidate(model, data, scene, graze, 0.01, 0.0);
  const TrajectoryCheck fast_g = validateTrajectory(model, data, scene, graze);
  requireSameResult(fast_g, dense_g);
  CHECK(fast_g.collision_free);
  CHECK(fast_g.states_checked >= 0.9 * dense_g.states_checked);
  // through the wall: the first penetrating grid state, as found densely
  Eigen::MatrixXd through(2, model.nq());
  through.row(0) = poseQ(-0.6, 0.1, 0.2).transpose();
  through.row(1) = poseQ(0.6, 0.1, 0.2).transpose();
  const TrajectoryCheck dense_t = denseValidate(model, data, scene, through, 0.01, 0.0);
  const TrajectoryCheck fast_t = validateTrajectory(model, data, scene, through);
  requireSameResult(fast_t, dense_t);
  CHECK_FALSE(fast_t.collision_free);
  CHECK(fast_t.states_checked < dense_t.states_checked);
  // one waypoint only
  const TrajectoryCheck one = validateTrajectory(model, data, scene, far.topRows(1));
  CHECK(one.collision_free);
  CHECK(one.states_checked == 1);
}

TEST_CASE("a single pair's contact is the one the scene query reports, bit for bit", "[collision][advancement]") {
  const Model model = mobileArm();
  Data data(model);
  CollisionScene scene(model);
  addArmObstacles(scene);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int compared = 0;
  for (int trial = 0; trial < 20; ++trial) {
    Eigen::VectorXd q(model.nq());
    for (int i = 0; i < model.nq(); ++i) q[i] = 1.2 * u(rng);
    forwardKinematics(model, data, q);
    scene.update(model, data);
    for (const Contact& c : scene.contacts(0.3)) {
      const Contact p = scene.pairContact(data, c.link_a, c.geom_a, c.link_b, c.obstacle, c.geom_b);
      CHECK(p.distance == c.distance);
      CHECK(p.point_a == c.point_a);
      CHECK(p.point_b == c.point_b);
      CHECK(p.normal == c.normal);
      CHECK(p.name_b == c.name_b);
      CHECK(keyOf(p) == keyOf(c));
      // without the names: the same pair and numbers, the names left empty
      const Contact u = scene.pairContact(data, c.link_a, c.geom_a, c.link_b, c.obstacle, c.geom_b,
                                          std::numeric_limits<double>::infinity(), false);
      CHECK(u.distance == c.distance);
      CHECK(u.point_a == c.point_a);
      CHECK(u.local_a == c.local_a);
      CHECK(keyOf(u) == keyOf(c));
      CHECK(u.name_a.empty());
      CHECK(u.name_b.empty());
      ++compared;
    }
  }
  CHECK(compared > 20);
  {  // each call places the pair where its own data says: a call at other poses in between changes nothing
    Eigen::VectorXd q0 = Eigen::VectorXd::Constant(model.nq(), 0.3), q1 = Eigen::VectorXd::Constant(model.nq(), -0.7);
    Data d0(model), d1(model);
    forwardKinematics(model, d0, q0);
    forwardKinematics(model, d1, q1);
    scene.update(model, d0);
    int checked = 0;
    const std::vector<Contact> before = scene.contacts(0.3);
    for (const Contact& c : before) {
      scene.pairContact(d1, c.link_a, c.geom_a, c.link_b, c.obstacle, c.geom_b);
      const Contact p = scene.pairContact(d0, c.link_a, c.geom_a, c.link_b, c.obstacle, c.geom_b);
      CHECK(p.distance == c.distance);
      CHECK(p.point_b == c.point_b);
      ++checked;
    }
    CHECK(checked > 0);
    // nor do they move the scene's own objects: the scene query after them is the one before
    const std::vector<Contact> again = scene.contacts(0.3);
    REQUIRE(again.size() == before.size());
    for (std::size_t i = 0; i < again.size(); ++i) CHECK(again[i].distance == before[i].distance);
  }
  CHECK_THROWS_AS(scene.pairContact(data, 0, 0, -1, 0, 0), InvalidArgument);  // the world link has no geometry
  const int hand = model.linkIndex("hand");
  CHECK_THROWS_AS(scene.pairContact(data, hand, 0, hand - 1, -1, 0), InvalidArgument);  // link_b < link_a
}

TEST_CASE("one link pair's contacts are the scene query's entries of that pair, bit for bit", "[collision][advancement]") {
  const Model model = mobileArm();
  Data data(model);
  CollisionScene scene(model);
  addArmObstacles(scene);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int compared = 0, bounded = 0;
  std::vector<Contact> part;
  for (int trial = 0; trial < 20; ++trial) {
    Eigen::VectorXd q(model.nq());
    for (int i = 0; i < model.nq(); ++i) q[i] = 1.2 * u(rng);
    forwardKinematics(model, data, q);
    scene.update(model, data);
    const double exact_below = trial % 2 == 0 ? std::numeric_limits<double>::infinity() : 0.03;
    std::vector<Contact> all;
    scene.contacts(0.3, all, exact_below);
    // the scene is left at the last state: the link-pair query must read data, not the scene's poses
    Eigen::VectorXd other(model.nq());
    for (int i = 0; i < model.nq(); ++i) other[i] = 1.2 * u(rng);
    Data moved(model);
    forwardKinematics(model, moved, other);
    scene.update(model, moved);
    for (int a = 0; a < model.nlinks(); ++a)
      for (int b = -1; b < model.nlinks(); ++b) {
        if (b >= 0 && b <= a) continue;
        scene.linkPairContacts(data, a, b, 0.3, part, exact_below);
        std::vector<Contact> expected;
        for (const Contact& c : all)
          if (c.link_a == a && c.link_b == b) expected.push_back(c);
        CAPTURE(trial, a, b);
        REQUIRE(part.size() == expected.size());
        for (std::size_t i = 0; i < part.size(); ++i) {
          CHECK(keyOf(part[i]) == keyOf(expected[i]));
          CHECK(part[i].distance == expected[i].distance);
          CHECK(part[i].exact == expected[i].exact);
          CHECK(part[i].point_a == expected[i].point_a);
          CHECK(part[i].normal == expected[i].normal);
          CHECK(part[i].local_a == expected[i].local_a);
          CHECK(part[i].local_b == expected[i].local_b);
          ++compared;
          bounded += !part[i].exact;
        }
      }
  }
  CHECK(compared > 40);
  CHECK(bounded > 0);
  const int hand = model.linkIndex("hand");
  CHECK_THROWS_AS(scene.linkPairContacts(data, hand, hand - 1, 0.3, part), InvalidArgument);
  CHECK_THROWS_AS(scene.linkPairContacts(data, model.nlinks(), -1, 0.3, part), InvalidArgument);
}
