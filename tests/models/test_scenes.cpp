// Tests of include/vkc/scenes/scene.hpp: every scene's objects load, nothing overlaps, everything lies in its
// room, the robot fits in every start region, task goals are reachable joint values that hit nothing, and the
// numbers shared with other modules (arena obstacles, door position, narrow-door width) are the documented ones.
#include <catch2/catch.hpp>

#include <cmath>
#include <fstream>
#include <random>
#include <set>
#include <sstream>
#include <utility>

#include "model_geometry.hpp"
#include "vkc/io/urdf.hpp"
#include "vkc/kinematics/forward_kinematics.hpp"
#include "vkc/scenes/scene_file.hpp"

using namespace vkc;

namespace {

std::vector<Scene> allScenes() {
  return {arenaScene(1), arenaScene(2), arenaScene(3), doorRoomScene(), drawerRoomScene(), householdScene()};
}

using testing::config;

/// Every collision primitive of a scene: objects at their initial (or overridden) joint values, and obstacles.
std::vector<testing::PlacedGeometry> sceneGeometry(const Scene& s,
                                                   const std::map<std::string, std::map<std::string, double>>& q_override = {}) {
  std::vector<testing::PlacedGeometry> out;
  for (const SceneObject& o : s.objects) {
    const Model m = loadUrdf(o.urdf);
    std::map<std::string, double> values = o.initial_joint_values;
    if (auto it = q_override.find(o.name); it != q_override.end())
      for (const auto& [j, v] : it->second) values[j] = v;
    for (auto& g : testing::placedGeometry(m, config(m, values), o.pose, o.name)) out.push_back(g);
  }
  for (const SceneObstacle& ob : s.obstacles)
    out.push_back({ob.name, "", ob.shape, ob.pose, testing::worldAabb(ob.shape, ob.pose)});
  return out;
}

bool isOuterWall(const std::string& name) {
  return name == "wall_west" || name == "wall_east" || name == "wall_south" || name == "wall_north";
}

const testing::PlacedGeometry* find(const std::vector<testing::PlacedGeometry>& g, const std::string& owner,
                                    const std::string& link) {
  for (const auto& x : g)
    if (x.owner == owner && x.link == link) return &x;
  return nullptr;
}

// The whole text of a file (the scene files edited in memory by the key tests below).
std::string fileText(const std::string& path) {
  std::ifstream in(path);
  REQUIRE(in.good());
  std::stringstream buf;
  buf << in.rdbuf();
  return buf.str();
}

}  // namespace

TEST_CASE("every scene's objects load and its names, joints, grasps and goals are consistent", "[models][scenes]") {
  for (const Scene& s : allScenes()) {
    CAPTURE(s.name);
    CHECK_FALSE(s.description.empty());
    std::set<std::string> names, files;
    for (const SceneObject& o : s.objects) {
      CAPTURE(o.name);
      CHECK(names.insert(o.name).second);
      CHECK(files.insert(o.urdf).second);  // never the same URDF twice (link names stay unique)
      CHECK(std::filesystem::path(o.urdf).is_absolute());
      const Model m = loadUrdf(o.urdf);
      CHECK(m.link(m.rootLink()).name == o.root_link);
      CHECK(o.root_link == objectInfo(o.type).root_link);
      for (const auto& [j, v] : o.initial_joint_values) {
        CAPTURE(j);
        const int qi = m.qIndex(j);
        CHECK(v >= m.lowerLimits()[qi]);
        CHECK(v <= m.upperLimits()[qi]);
      }
      if (o.grasp) CHECK(m.hasLink(o.grasp->link));
      if (!o.tip_link.empty()) CHECK(m.hasLink(o.tip_link));
      CHECK(o.pose.linear().isApprox(Eigen::AngleAxisd(std::atan2(o.pose.linear()(1, 0), o.pose.linear()(0, 0)),
                                                       Eigen::Vector3d::UnitZ()).toRotationMatrix()));
    }
    for (const SceneObstacle& ob : s.obstacles) {
      CHECK(names.insert(ob.name).second);
      CHECK(ob.shape.type == ShapeType::Box);
    }
    REQUIRE_FALSE(s.tasks.empty());
    CHECK(s.start.min == s.tasks.front().start.min);
    for (const SceneTask& t : s.tasks) {
      CAPTURE(t.name);
      const SceneObject& o = sceneObject(s, t.object);
      CHECK(o.grasp.has_value());  // the robot holds what it manipulates
      if (!t.target.empty()) CHECK_NOTHROW(sceneObject(s, t.target));
      const Model m = loadUrdf(o.urdf);
      for (const auto& [j, v] : t.joint_goals) {
        CAPTURE(j);
        const int qi = m.qIndex(j);
        CHECK(v > m.lowerLimits()[qi]);
        CHECK(v <= m.upperLimits()[qi]);
      }
      CHECK(sceneTask(s, t.name).name == t.name);
    }
    CHECK_THROWS_AS(sceneObject(s, "nothing"), InvalidArgument);
    CHECK_THROWS_AS(sceneTask(s, "nothing"), InvalidArgument);
  }
  CHECK_THROWS_AS(arenaScene(0), InvalidArgument);
  CHECK_THROWS_AS(arenaScene(4), InvalidArgument);
}

TEST_CASE("scene objects and obstacles do not overlap and lie inside their rooms", "[models][scenes][layout]") {
  for (const Scene& s : allScenes()) {
    CAPTURE(s.name);
    const auto geoms = sceneGeometry(s);
    for (const auto& g : geoms) {
      if (isOuterWall(g.owner)) continue;
      CAPTURE(g.owner, g.link);
      CHECK(g.box.min().x() >= s.bounds_min.x() - 1e-9);
      CHECK(g.box.min().y() >= s.bounds_min.y() - 1e-9);
      CHECK(g.box.max().x() <= s.bounds_max.x() + 1e-9);
      CHECK(g.box.max().y() <= s.bounds_max.y() + 1e-9);
      CHECK(g.box.min().z() >= -1e-9);
    }
    for (std::size_t i = 0; i < geoms.size(); ++i)
      for (std::size_t j = i + 1; j < geoms.size(); ++j) {
        if (geoms[i].owner == geoms[j].owner) continue;
        if (isOuterWall(geoms[i].owner) && isOuterWall(geoms[j].owner)) continue;  // corners overlap
        CAPTURE(geoms[i].owner, geoms[i].link, geoms[j].owner, geoms[j].link);
        CHECK(testing::overlapDepth(geoms[i].box, geoms[j].box) <= 1e-9);
      }
  }
}

TEST_CASE("the robot's footprint fits everywhere in every start region", "[models][scenes][start]") {
  const RobotInfo robot = huskyUr5eInfo();
  const Eigen::Vector2d half(robot.length / 2, robot.width / 2);
  const double robot_top = 1.0;  // base_link height + the arm at home (0.13 + 0.82), rounded up
  std::mt19937 rng(4);
  for (const Scene& s : allScenes()) {
    const auto geoms = sceneGeometry(s);
    for (const SceneTask& t : s.tasks) {
      CAPTURE(s.name, t.name);
      const StartRegion& r = t.start;
      CHECK(r.min.x() <= r.max.x());
      CHECK(r.min.y() <= r.max.y());
      CHECK(r.yaw_min <= r.yaw_max);
      CHECK(r.nominal.x() >= r.min.x());
      CHECK(r.nominal.x() <= r.max.x());
      CHECK(r.nominal.y() >= r.min.y());
      CHECK(r.nominal.y() <= r.max.y());
      CHECK(r.nominal.z() >= r.yaw_min);
      CHECK(r.nominal.z() <= r.yaw_max);
      std::vector<Eigen::Vector3d> poses;
      for (double x : {r.min.x(), r.max.x()})
        for (double y : {r.min.y(), r.max.y()})
          for (double yaw : {r.yaw_min, 0.5 * (r.yaw_min + r.yaw_max), r.yaw_max}) poses.emplace_back(x, y, yaw);
      std::uniform_real_distribution<double> ux(r.min.x(), r.max.x()), uy(r.min.y(), r.max.y()),
          uyaw(r.yaw_min, r.yaw_max);
      for (int k = 0; k < 200; ++k) poses.emplace_back(ux(rng), uy(rng), uyaw(rng));
      poses.push_back(r.nominal);
      for (const Eigen::Vector3d& p : poses) {
        for (const auto& g : geoms) {
          if (g.box.min().z() > robot_top) continue;  // door headers etc. pass above the robot
          CAPTURE(p.transpose(), g.owner, g.link);
          CHECK_FALSE(testing::rectangleOverlapsBox(p.head<2>(), half, p.z(), g.box.min().head<2>(),
                                                    g.box.max().head<2>()));
        }
      }
    }
  }
}

TEST_CASE("at every task's goal the moving parts hit nothing else", "[models][scenes][goals]") {
  for (const Scene& s : allScenes()) {
    for (const SceneTask& t : s.tasks) {
      if (t.joint_goals.empty()) continue;
      CAPTURE(s.name, t.name);
      const auto geoms = sceneGeometry(s, {{t.object, t.joint_goals}});
      const SceneObject& o = sceneObject(s, t.object);
      for (const auto& a : geoms) {
        if (a.owner != t.object || a.link == o.root_link) continue;  // the moving links
        for (const auto& b : geoms) {
          if (b.owner == t.object) continue;
          CAPTURE(a.link, b.owner, b.link);
          CHECK(testing::fclDistance(a, b) > 0.0);
        }
      }
    }
  }
}

TEST_CASE("IV-B arena: the numbers shared with the A* module", "[models][scenes][arena]") {
  for (int n = 1; n <= 3; ++n) {
    const Scene s = arenaScene(n);
    CAPTURE(n);
    CHECK(s.bounds_min == Eigen::Vector2d(0, 0));
    CHECK(s.bounds_max == Eigen::Vector2d(10, 10));
    CHECK(s.start.nominal == Eigen::Vector3d(1.5, 5.0, 0.0));
    std::map<std::string, std::pair<Eigen::Vector2d, Eigen::Vector2d>> boxes;  // name -> (centre, size)
    for (const SceneObstacle& ob : s.obstacles)
      boxes[ob.name] = {ob.pose.translation().head<2>(), ob.shape.size.head<2>()};
    const std::size_t walls = 4, pedestal = 1;
    CHECK(s.obstacles.size() == walls + pedestal + (n == 1 ? 0 : 2));
    if (n == 2) {
      CHECK(boxes.at("box_1").first == Eigen::Vector2d(5.0, 4.0));
      CHECK(boxes.at("box_1").second == Eigen::Vector2d(1.0, 1.0));
      CHECK(boxes.at("box_2").first == Eigen::Vector2d(6.5, 6.2));
      CHECK(boxes.at("box_2").second == Eigen::Vector2d(1.0, 1.0));
    }
    if (n == 3) {
      CHECK(boxes.at("long_box").first == Eigen::Vector2d(5.0, 5.0));
      CHECK(boxes.at("long_box").second == Eigen::Vector2d(1.2, 7.0));
      CHECK(boxes.at("low_box").first == Eigen::Vector2d(7.0, 1.0));
      CHECK(boxes.at("low_box").second == Eigen::Vector2d(1.2, 2.0));
    }
    // The stick rests on the small table near (9, 5), its tip toward +x, its grasp toward the robot.
    const auto geoms = sceneGeometry(s);
    const auto* stick = find(geoms, "stick", "stick");
    REQUIRE(stick != nullptr);
    double table_top = 0.0;
    for (const auto& g : geoms)
      if (g.owner == "small_table") table_top = std::max(table_top, g.box.max().z());
    CHECK(stick->box.min().z() == Approx(table_top).margin(1e-9));
    CHECK((stick->box.center().head<2>() - Eigen::Vector2d(9.0, 5.0)).norm() < 1e-9);
    const SceneObject& so = sceneObject(s, "stick");
    const Model sm = loadUrdf(so.urdf);
    Data d(sm);
    forwardKinematics(sm, d, Eigen::VectorXd::Zero(0));
    const Eigen::Vector3d tip = so.pose * d.link_poses[sm.linkIndex("stick_tip")].translation();
    const Eigen::Vector3d grasp = (so.pose * so.grasp->T_grasp_ee).translation();
    CHECK(tip.x() == Approx(9.4).margin(1e-9));
    CHECK(grasp.x() == Approx(8.7).margin(1e-9));
    // The cube sits on its pedestal.
    const auto* cube = find(geoms, "target_cube", "target_cube");
    REQUIRE(cube != nullptr);
    CHECK(cube->box.min().z() == Approx(0.6).margin(1e-9));
  }
  // Scenario 3 closes the way below the long box: the gap to the low box is narrower than the robot's disc.
  const double gap = std::hypot(6.4 - 5.6, 2.0 - 1.5);
  CHECK(gap < 2 * huskyUr5eInfo().footprint_radius);
  CHECK(10.0 - 8.5 > 2 * huskyUr5eInfo().footprint_radius);  // the gap above it is wide enough
}

TEST_CASE("IV-C door room and drawer room: positions as the authors' benchmark", "[models][scenes][ivc]") {
  const Scene door = doorRoomScene();
  const SceneObject& d = sceneObject(door, "door");
  const Model dm = loadUrdf(d.urdf);
  Data dd(dm);
  forwardKinematics(dm, dd, Eigen::VectorXd::Zero(dm.nq()));
  const Eigen::Vector3d hinge = d.pose * dd.joint_frames[dm.jointIndex("door_hinge")].translation();
  CHECK((hinge.head<2>() - Eigen::Vector2d(5.025, 0.545)).norm() < 1e-9);  // "door at about (5, 0.55)"
  CHECK(door.start.min.x() == Approx(5.0 - 2.5));
  CHECK(door.start.max.x() == Approx(5.0 - 0.8));
  CHECK(door.start.min.y() == Approx(-3.0));
  CHECK(door.start.max.y() == Approx(3.0));
  CHECK(door.bounds_max - door.bounds_min == Eigen::Vector2d(10.0, 10.0));
  // The handle is at 0.95 m on the robot's side of the door.
  const Eigen::Isometry3d grasp = d.pose * dd.link_poses[dm.linkIndex("door_handle")] * d.grasp->T_grasp_ee;
  CHECK(grasp.translation().z() == Approx(0.95).margin(1e-9));
  CHECK(grasp.translation().x() < 5.0);
  CHECK(grasp.linear().col(2).isApprox(Eigen::Vector3d::UnitX()));  // the hand pushes toward +x

  const Scene drawer = drawerRoomScene();
  const SceneObject& c = sceneObject(drawer, "drawer_cabinet");
  const Model cm = loadUrdf(c.urdf);
  Data cd(cm);
  forwardKinematics(cm, cd, Eigen::VectorXd::Zero(cm.nq()));
  const Eigen::Isometry3d handle = c.pose * cd.link_poses[cm.linkIndex("drawer_handle")];
  CHECK((handle.translation() - Eigen::Vector3d(3.95, 2.5, 0.9)).norm() < 1e-9);  // (4, 2.5, 0.9) + the handle
  CHECK(handle.linear().col(0).isApprox(-Eigen::Vector3d::UnitX()));               // facing -x
  CHECK(drawer.start.min == Eigen::Vector2d(0.0, 0.0));
  CHECK(drawer.start.max == Eigen::Vector2d(1.0, 5.0));
}

TEST_CASE("IV-D household: narrow door 1.1 x robot width, chair and dishwasher confinement", "[models][scenes][ivd]") {
  const Scene s = householdScene();
  const RobotInfo robot = huskyUr5eInfo();
  REQUIRE(s.tasks.size() == 6);
  const std::vector<std::string> order = {"pick_place",           "open_narrow_door", "open_low_drawer",
                                          "pull_dishwasher_rack", "open_fridge",      "open_cabinet"};
  for (std::size_t i = 0; i < order.size(); ++i) CHECK(s.tasks[i].name == order[i]);
  const auto geoms = sceneGeometry(s);
  // The narrow door's clear opening, measured in the world between its jambs.
  double left = 1e9, right = -1e9;
  for (const auto& g : geoms) {
    if (g.owner != "narrow_door" || g.link != "narrow_door_frame" || g.box.sizes().z() < 2.0) continue;
    if (g.box.center().y() > 3.0) left = std::min(left, g.box.min().y());
    if (g.box.center().y() < 3.0) right = std::max(right, g.box.max().y());
  }
  CHECK((left - right) / robot.width == Approx(1.1).margin(0.002));
  CHECK(sceneTask(s, "open_narrow_door").base_goal.has_value());
  CHECK(sceneTask(s, "open_narrow_door").base_goal->x() > 4.55 + robot.length / 2);

  // The chair stays out of the cabinet door's sweep over its whole range ...
  const SceneObject& cab = sceneObject(s, "cabinet");
  double closest = 1e9;
  for (int i = 0; i <= 20; ++i) {
    const double a = (M_PI / 2) * i / 20.0;
    const auto g = sceneGeometry(s, {{"cabinet", {{"cabinet_door_joint", a}}}});
    for (const auto& door : g)
      if (door.owner == "cabinet" && (door.link == "cabinet_door" || door.link == "cabinet_handle"))
        for (const auto& chair : g)
          if (chair.owner == "chair") closest = std::min(closest, testing::fclDistance(door, chair));
  }
  CHECK(closest > 0.1);
  // ... but inside the ring (up to the handle radius + 0.5 m) where the robot base stands to follow the handle.
  const Model cm = loadUrdf(cab.urdf);
  Data cd(cm);
  forwardKinematics(cm, cd, Eigen::VectorXd::Zero(cm.nq()));
  const Eigen::Vector3d hinge = cab.pose * cd.joint_frames[cm.jointIndex("cabinet_door_joint")].translation();
  const Eigen::Vector3d handle = cab.pose * cd.link_poses[cm.linkIndex("cabinet_handle")].translation();
  const double handle_radius = (handle - hinge).head<2>().norm();
  Eigen::AlignedBox3d chair;
  for (const auto& g : geoms)
    if (g.owner == "chair") chair.extend(g.box);
  const Eigen::Vector2d nearest = hinge.head<2>().cwiseMax(chair.min().head<2>()).cwiseMin(chair.max().head<2>());
  CHECK((nearest - hinge.head<2>()).norm() < handle_radius + 0.5);

  // Beside the open dishwasher door the corridor to the island is narrower than the robot.
  const auto* dw_door = find(geoms, "dishwasher", "dishwasher_door");
  REQUIRE(dw_door != nullptr);
  double island_south = 1e9;
  for (const auto& g : geoms)
    if (g.owner == "kitchen_island") island_south = g.box.min().y();
  CHECK(dw_door->box.max().z() < 0.2);  // lying open
  CHECK(island_south - dw_door->box.max().y() < robot.width);
  CHECK(island_south - dw_door->box.max().y() > 0.0);

  // The corner drawer is low, the fridge opens a half turn without touching a wall.
  const SceneObject& ld = sceneObject(s, "low_drawer_cabinet");
  const Model lm = loadUrdf(ld.urdf);
  Data ldd(lm);
  forwardKinematics(lm, ldd, Eigen::VectorXd::Zero(lm.nq()));
  CHECK((ld.pose * ldd.link_poses[lm.linkIndex("low_drawer_handle")]).translation().z() == Approx(0.45));
  const auto open_fridge = sceneGeometry(s, {{"fridge", {{"fridge_door_joint", M_PI}}}});
  for (const auto& a : open_fridge)
    if (a.owner == "fridge" && a.link == "fridge_door")
      for (const auto& b : open_fridge)
        if (b.owner != "fridge") CHECK(testing::fclDistance(a, b) > 0.0);
}

TEST_CASE("scene files: a goto's stow_arm and turn_first keys", "[models][scenes]") {
  const std::string path = modelPath("scenes/household.json");
  const std::string text = fileText(path);
  // the narrow door's goto, the only one in the file, sets both keys
  auto with = [&](const std::string& stow, const std::string& turn) {
    std::string t = text;
    for (const auto& [key, value] : {std::pair<std::string, std::string>{R"("stow_arm": true)", stow},
                                     std::pair<std::string, std::string>{R"("turn_first": true)", turn}}) {
      const std::size_t at = t.find(key);
      REQUIRE(at != std::string::npos);
      t.replace(at, key.size(), value);
    }
    return parseScene(t, path);
  };
  const Action both = sceneTask(parseScene(text, path), "open_narrow_door").actions.at(1);
  CHECK(both.kind == ActionKind::Goto);
  CHECK(both.region.stow_arm);
  CHECK(both.region.turn_first);
  const Action plain =
      sceneTask(with(R"("stow_arm": false)", R"("turn_first": false)"), "open_narrow_door").actions.at(1);
  CHECK_FALSE(plain.region.stow_arm);
  CHECK_FALSE(plain.region.turn_first);
  const Action one = sceneTask(with(R"("stow_arm": true)", R"("turn_first": false)"), "open_narrow_door").actions.at(1);
  CHECK(one.region.stow_arm);
  CHECK_FALSE(one.region.turn_first);
  CHECK_THROWS_WITH(with(R"("stow_arm": 1)", R"("turn_first": true)"), Catch::Contains("stow_arm"));
  CHECK_THROWS_WITH(with(R"("stow_arm": true)", R"("turn_first": true, "fold": true)"), Catch::Contains("fold"));
}

TEST_CASE("scene files: an operate's base_on_start_side key", "[models][scenes]") {
  const std::string path = modelPath("scenes/household.json");
  const std::string text = fileText(path);
  const std::string key = R"("base_on_start_side": true)";
  REQUIRE(text.find(key) != std::string::npos);  // the narrow door's push, the only one in the file
  auto with = [&](const std::string& value) {
    std::string t = text;
    t.replace(t.find(key), key.size(), value);
    return parseScene(t, path);
  };
  const Scene s = parseScene(text, path);
  CHECK(sceneTask(s, "open_narrow_door").actions.at(0).base_on_start_side);
  CHECK_FALSE(sceneTask(s, "open_fridge").actions.at(0).base_on_start_side);  // the default
  CHECK_FALSE(sceneTask(with(R"("base_on_start_side": false)"), "open_narrow_door").actions.at(0).base_on_start_side);
  CHECK_THROWS_WITH(with(R"("base_on_start_side": 1)"), Catch::Contains("base_on_start_side"));
}
