// Tests of include/vkc/scenes/scene_file.hpp: the scene-file format (every key read into the right field, angles,
// rotations, shapes, action kinds), the errors (each names the file, the line and the key), and the paper's scene
// files (their tasks as action lists).
#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include "vkc/planning/task_plan.hpp"
#include "vkc/scenes/placement.hpp"
#include "vkc/scenes/scene_file.hpp"

using namespace vkc;
using Catch::Matchers::Contains;

namespace {

constexpr double kPi = 3.141592653589793;

// A scene exercising most keys. Relative URDF paths are relative to the (notional) file in models/scenes/.
const char* kScene = R"({
  // comments are allowed
  "format": "vkc-scene 1",
  "name": "test_room",
  "description": "a room for the tests",
  "floor": {"min": [0, 0], "max": [6, 4]},
  "walls": {"height": 2.0},
  "obstacles": [
    {"name": "crate", "box": [0.5, 0.4, 0.3], "pose": {"xyz": [3, 1, 0.15], "yaw": "90deg"}},
    {"name": "pillar", "cylinder": {"radius": 0.1, "length": 2.0}, "pose": {"xyz": [5, 3, 1]}},
    {"name": "ball", "sphere": {"radius": 0.2}, "pose": {"xyz": [1, 3, 0.2]}}
  ],
  "objects": [
    {"name": "cab", "urdf": "../objects/drawer_cabinet.urdf",
     "pose": {"xyz": [5.5, 2, 0], "rpy": [0, 0, "pi"]},
     "joints": {"drawer_joint": 0.1},
     "grasp": {"link": "drawer_handle", "xyz": [0, 0, 0.01],
               "axes": {"x": [0, -1, 0], "y": [0, 0, 1], "z": [-1, 0, 0]}, "description": "bar"}},
    {"name": "door", "model": "door", "pose": {"xyz": [0.5, 2, 0]}, "fixed_joints": ["door_handle_joint"],
     "latches": []},
    {"name": "table", "model": "dining_table", "pose": {"xyz": [2, 3, 0]}},
    {"name": "cube", "model": "target_cube", "pose": {"xyz": [2, 3, 0.8]},
     "pose_region": {"half_extent": [0.2, 0.1], "yaw": ["-pi/4", "pi/2"]}}
  ],
  "tasks": [
    {"name": "drawer", "description": "open it",
     "start": {"x": [1, 2], "y": [1, 2], "yaw": ["-pi/4", "pi/4"], "nominal": [1.5, 1.5, 0]},
     "actions": [{"action": "operate", "object": "cab", "joint": "drawer_joint", "value": 0.5, "tolerance": 0.02,
                  "release": false}],
     "regions": {"reach": {"center": [4.5, 2], "half_extent": [0.2, 0.3], "yaw": 0, "free_yaw": false},
                 "final": {"center": [4, 2]}}},
    {"name": "carry",
     "start": {"x": [1, 2], "y": [1, 2], "yaw": [-3.2, 3.2], "nominal": [1.5, 1.5, "-3pi/4"]},
     "actions": [{"action": "pick", "object": "cube", "lift_height": 0.05},
                 {"action": "place", "object": "cube", "pose": {"xyz": [2.2, 3.1, 0.8]}, "half_extent": [0.1, 0.2],
                  "free_yaw": true, "support": "table", "approach_height": 0.04, "retreat_distance": 0.0},
                 {"action": "goto", "center": [4, 1], "half_extent": [0.3, 0.3], "yaw": "pi/2", "free_yaw": false},
                 {"action": "grasp", "object": "cab"}]}
  ]
})";

std::string fileIn(const std::string& name) { return (std::filesystem::path(modelsDirectory()) / "scenes" / name).string(); }

Scene parse(const std::string& text) { return parseScene(text, fileIn("test_room.json")); }

// kScene with the first occurrence of `from` replaced by `to` (the replacement must exist).
std::string edited(const std::string& from, const std::string& to) {
  std::string s = kScene;
  const std::size_t at = s.find(from);
  REQUIRE(at != std::string::npos);
  return s.replace(at, from.size(), to);
}

// The 1-based line of the first occurrence of `marker` in `text`.
int lineOf(const std::string& text, const std::string& marker) {
  const std::size_t at = text.find(marker);
  REQUIRE(at != std::string::npos);
  return 1 + static_cast<int>(std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(at), '\n'));
}

// The message of the InvalidArgument that parsing `text` throws ("" if none).
std::string errorOf(const std::string& text) {
  try {
    parse(text);
  } catch (const InvalidArgument& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST_CASE("a scene file's keys go into the right fields", "[scene_file]") {
  const Scene s = parse(kScene);
  CHECK(s.name == "test_room");
  CHECK(s.description == "a room for the tests");
  CHECK(s.bounds_min == Eigen::Vector2d(0, 0));
  CHECK(s.bounds_max == Eigen::Vector2d(6, 4));
  REQUIRE(s.obstacles.size() == 4 + 3);  // four walls, then the file's obstacles in order
  CHECK(s.obstacles[0].name == "wall_west");
  CHECK(s.obstacles[0].shape.size.z() == 2.0);
  const SceneObstacle& crate = s.obstacles[4];
  CHECK(crate.name == "crate");
  CHECK(crate.shape.type == ShapeType::Box);
  CHECK(crate.shape.size == Eigen::Vector3d(0.5, 0.4, 0.3));
  CHECK(crate.pose.translation() == Eigen::Vector3d(3, 1, 0.15));
  CHECK(crate.pose.linear().isApprox(Eigen::AngleAxisd(kPi / 2, Eigen::Vector3d::UnitZ()).toRotationMatrix(), 1e-15));
  CHECK(s.obstacles[5].shape.type == ShapeType::Cylinder);
  CHECK(s.obstacles[5].shape.radius == 0.1);
  CHECK(s.obstacles[5].shape.length == 2.0);
  CHECK(s.obstacles[6].shape.type == ShapeType::Sphere);
  CHECK(s.obstacles[6].shape.radius == 0.2);

  const SceneObject& cab = sceneObject(s, "cab");
  CHECK(cab.type.empty());
  CHECK(cab.urdf == std::filesystem::path(modelPath("objects/drawer_cabinet.urdf")).lexically_normal().string());
  CHECK(cab.root_link == "drawer_cabinet");  // the model's root, as none was given
  CHECK(cab.initial_joint_values.at("drawer_joint") == 0.1);
  const Eigen::Matrix3d Rz = Eigen::AngleAxisd(kPi, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  CHECK(cab.pose.linear().isApprox(Rz, 1e-15));
  REQUIRE(cab.grasp.has_value());
  CHECK(cab.grasp->link == "drawer_handle");
  CHECK(cab.grasp->description == "bar");
  CHECK(cab.grasp->T_grasp_ee.translation() == Eigen::Vector3d(0, 0, 0.01));
  Eigen::Matrix3d axes;
  axes << 0, 0, -1, -1, 0, 0, 0, 1, 0;  // columns x = -y, y = z, z = -x
  CHECK(cab.grasp->T_grasp_ee.linear() == axes);
  CHECK(cab.latches.empty());

  const SceneObject& door = sceneObject(s, "door");
  CHECK(door.type == "door");
  CHECK(door.root_link == "door_frame");
  CHECK(door.grasp->link == objectInfo("door").grasp->link);  // the catalogue's grasp
  CHECK(door.latches.empty());                                // the file's empty list replaces the catalogue's
  CHECK(door.fixed_joints == std::vector<std::string>{"door_handle_joint"});
  const auto [door_model, door_q] = loadSceneObjectModel(door);
  CHECK(door_model.nq() == 1);  // only the hinge is left movable
  CHECK(door_model.qNames() == std::vector<std::string>{"door_hinge"});
  CHECK(door_q.size() == 1);
}

TEST_CASE("sampleObjectPoses moves only the objects with a pose region, within it, the same for the same seed",
          "[scene_file]") {
  const Scene s = parse(kScene);
  const SceneObject& cube = sceneObject(s, "cube");
  REQUIRE(cube.pose_region.has_value());
  CHECK(cube.pose_region->half_extent == Eigen::Vector2d(0.2, 0.1));
  CHECK(cube.pose_region->yaw_min == -kPi / 4);
  CHECK(cube.pose_region->yaw_max == kPi / 2);
  CHECK_FALSE(sceneObject(s, "table").pose_region.has_value());
  double lo = 1e9, hi = -1e9;
  for (unsigned int seed = 1; seed <= 200; ++seed) {
    const Scene t = sampleObjectPoses(s, seed);
    const Eigen::Isometry3d& T = sceneObject(t, "cube").pose;
    const Eigen::Vector3d d = T.translation() - cube.pose.translation();
    CHECK(std::abs(d.x()) <= 0.2);
    CHECK(std::abs(d.y()) <= 0.1);
    CHECK(d.z() == 0.0);
    const double yaw = std::atan2(T.linear()(1, 0), T.linear()(0, 0));  // the cube starts unrotated
    CHECK(yaw >= -kPi / 4 - 1e-12);
    CHECK(yaw <= kPi / 2 + 1e-12);
    CHECK(T.linear()(2, 2) == Approx(1.0));
    lo = std::min(lo, yaw);
    hi = std::max(hi, yaw);
    for (const char* other : {"cab", "door", "table"})
      CHECK(sceneObject(t, other).pose.matrix() == sceneObject(s, other).pose.matrix());
  }
  CHECK(lo < -kPi / 4 + 0.1);  // 200 draws cover the interval
  CHECK(hi > kPi / 2 - 0.1);
  CHECK(sampleObjectPoses(s, 7).objects[3].pose.matrix() == sampleObjectPoses(s, 7).objects[3].pose.matrix());
  CHECK(sampleObjectPoses(s, 7).objects[3].pose.matrix() != sampleObjectPoses(s, 8).objects[3].pose.matrix());
}

TEST_CASE("a scene file's tasks are action lists with every key read", "[scene_file]") {
  const Scene s = parse(kScene);
  REQUIRE(s.tasks.size() == 2);
  const SceneTask& drawer = s.tasks[0];
  CHECK(drawer.description == "open it");
  CHECK(drawer.start.min == Eigen::Vector2d(1, 1));
  CHECK(drawer.start.max == Eigen::Vector2d(2, 2));
  CHECK(drawer.start.yaw_min == -kPi / 4);  // "-pi/4" is exactly -(pi/4)
  CHECK(drawer.start.yaw_max == kPi / 4);
  CHECK(s.start.nominal == drawer.start.nominal);  // the scene's start is the first task's
  REQUIRE(drawer.actions.size() == 1);
  const Action& op = drawer.actions[0];
  CHECK(op.kind == ActionKind::Operate);
  CHECK(op.object == "cab");
  CHECK(op.joint == "drawer_joint");
  CHECK(op.value == 0.5);
  CHECK(op.joint_tolerance == 0.02);
  CHECK_FALSE(op.release);
  CHECK(drawer.object == "cab");  // the summary fields setupTask() reads
  CHECK(drawer.joint_goals == std::map<std::string, double>{{"drawer_joint", 0.5}});
  CHECK(sceneTaskActions(s, "drawer").size() == 1);
  REQUIRE(drawer.regions.size() == 2);
  CHECK(drawer.regions.at("reach").center == Eigen::Vector2d(4.5, 2));
  CHECK(drawer.regions.at("reach").half_extent == Eigen::Vector2d(0.2, 0.3));
  CHECK_FALSE(drawer.regions.at("reach").free_yaw);
  CHECK(drawer.regions.at("final").center == Eigen::Vector2d(4, 2));
  CHECK(drawer.regions.at("final").half_extent == Eigen::Vector2d::Zero());
  CHECK(s.tasks[1].regions.empty());

  const SceneTask& carry = s.tasks[1];
  CHECK(carry.start.nominal.z() == -3 * kPi / 4);
  REQUIRE(carry.actions.size() == 4);
  CHECK(carry.actions[0].kind == ActionKind::Pick);
  CHECK(carry.actions[0].lift_height == 0.05);
  const Action& pl = carry.actions[1];
  CHECK(pl.kind == ActionKind::Place);
  CHECK(pl.placement.pose.translation() == Eigen::Vector3d(2.2, 3.1, 0.8));
  CHECK(pl.placement.half_extent == Eigen::Vector2d(0.1, 0.2));
  CHECK(pl.placement.free_yaw);
  CHECK(pl.placement.support == "table");
  CHECK(pl.placement.approach_height == 0.04);
  CHECK(pl.retreat_distance == 0.0);
  const Action& go = carry.actions[2];
  CHECK(go.kind == ActionKind::Goto);
  CHECK(go.region.center == Eigen::Vector2d(4, 1));
  CHECK(go.region.half_extent == Eigen::Vector2d(0.3, 0.3));
  CHECK(go.region.yaw == kPi / 2);
  CHECK_FALSE(go.region.free_yaw);
  CHECK(carry.actions[3].kind == ActionKind::Grasp);
  CHECK(carry.object == "cube");
  CHECK(carry.target == "table");
  REQUIRE(carry.base_goal.has_value());
  CHECK(*carry.base_goal == Eigen::Vector3d(4, 1, kPi / 2));
}

TEST_CASE("angles are radians, k pi / d, or degrees", "[scene_file]") {
  auto yaw = [](const std::string& a) -> Eigen::Matrix3d {  // a copy: the parsed scene is a temporary
    return parse(edited(R"("yaw": "90deg")", "\"yaw\": " + a)).obstacles[4].pose.linear();
  };
  auto R = [](double a) -> Eigen::Matrix3d { return Eigen::AngleAxisd(a, Eigen::Vector3d::UnitZ()).toRotationMatrix(); };
  CHECK(yaw("1.25") == R(1.25));
  CHECK(yaw("\"pi\"") == R(kPi));
  CHECK(yaw("\"-pi\"") == R(-kPi));
  CHECK(yaw("\"pi/6\"") == R(kPi / 6));
  CHECK(yaw("\"-2pi/3\"") == R(-2 * kPi / 3));
  CHECK(yaw("\"0.5pi\"") == R(0.5 * kPi));
  CHECK(yaw("\"-45deg\"").isApprox(R(-kPi / 4), 1e-15));
  for (const char* bad : {"\"pi/0\"", "\"2 pi\"", "\"pie\"", "\"45 degrees\"", "\"deg\"", "true"})
    CHECK_THAT(errorOf(edited(R"("yaw": "90deg")", std::string("\"yaw\": ") + bad)),
               Contains("at 'obstacles[0].pose.yaw': expected an angle"));
}

TEST_CASE("every scene-file error names the file, the line and the key", "[scene_file]") {
  struct Case {
    const char* from;
    const char* to;
    const char* marker;   // where the error is (its line is expected in the message)
    const char* message;  // part of the message
  };
  const Case cases[] = {
      {R"("xyz": [3, 1, 0.15])", R"("xyz": [3, 1])", R"("xyz": [3, 1])",
       "at 'obstacles[0].pose.xyz': expected an array of 3 numbers, got an array of 2 element(s)"},
      {R"("pose": {"xyz": [5, 3, 1]})", R"("psoe": {"xyz": [5, 3, 1]})", "psoe",
       "at 'obstacles[1].psoe': unknown key 'psoe' (expected one of: name, box, cylinder, sphere, pose)"},
      {R"("radius": 0.2)", R"("radius": -0.2)", R"("radius": -0.2)",
       "at 'obstacles[2].sphere.radius': expected a number > 0, got -0.2"},
      {R"("box": [0.5, 0.4, 0.3])", R"("box": [0.5, 0.4, 0.3], "sphere": {"radius": 1})", R"("name": "crate")",
       "at 'obstacles[0]': give exactly one shape"},
      {R"("model": "door")", R"("model": "dor")", R"("model": "dor")",
       "at 'objects[1].model': vkc::objectInfo: no object model named 'dor'"},
      {R"("model": "dining_table")", R"("model": "dining_table", "urdf": "x.urdf")", R"("name": "table")",
       "at 'objects[2]': give exactly one of 'model'"},
      {R"("../objects/drawer_cabinet.urdf")", R"("missing.urdf")", "missing.urdf",
       "at 'objects[0].urdf': the URDF file '"},
      {R"("drawer_joint": 0.1)", R"("drawer_jiont": 0.1)", R"("name": "cab")",
       "at 'objects[0]': scene object 'cab': initial joint value of 'drawer_jiont' is not a movable joint"},
      {R"("fixed_joints": ["door_handle_joint"])", R"("fixed_joints": ["door_frame"])", R"("name": "door")",
       "at 'objects[1]': scene object 'door': fixed joint 'door_frame' is not a movable joint"},
      {R"("link": "drawer_handle")", R"("link": "drawer_handel")", R"("name": "cab")",
       "at 'objects[0]': grasp link 'drawer_handel' is not a link of"},
      {R"("z": [-1, 0, 0])", R"("z": [1, 0, 0])", R"("axes")",
       "at 'objects[0].grasp.axes': expected the three unit axes of a right-handed frame"},
      {R"("name": "table")", R"("name": "cube")", R"("name": "cube", "model": "target_cube")",
       "at 'objects[3].name': a second object named 'cube'"},
      {R"("name": "pillar")", R"("name": "wall_east")", R"("name": "wall_east")",
       "at 'obstacles[1].name': a second obstacle named 'wall_east'"},
      {R"("joint": "drawer_joint", "value": 0.5)", R"("joint": "drawer", "value": 0.5)", R"("joint": "drawer")",
       "at 'tasks[0].actions[0].joint': 'drawer' is not a movable joint of object 'cab' (1 movable: drawer_joint)"},
      {R"("action": "pick", "object": "cube")", R"("action": "pick", "object": "cubes")", R"("object": "cubes")",
       "at 'tasks[1].actions[0].object': no object named 'cubes' in this scene (objects: cab, door, table, cube)"},
      {R"("action": "grasp")", R"("action": "hold")", R"("action": "hold")",
       "at 'tasks[1].actions[3].action': unknown action 'hold' (expected one of: grasp, pick, place, operate, use, goto)"},
      {R"("lift_height": 0.05)", R"("lift_hieght": 0.05)", "lift_hieght", "unknown key 'lift_hieght'"},
      {R"("nominal": [1.5, 1.5, 0])", R"("nominal": [2.5, 1.5, 0])", R"("nominal": [2.5)",
       "at 'tasks[0].start.nominal': the nominal start (2.5, 1.5, 0) is outside the region"},
      {R"("x": [1, 2], "y": [1, 2], "yaw": ["-pi/4")", R"("x": [2, 1], "y": [1, 2], "yaw": ["-pi/4")", R"("x": [2, 1])",
       "at 'tasks[0].start.x': expected [lower, upper] with lower <= upper, got [2, 1]"},
      {R"("actions": [{"action": "operate")", R"("actions": [], "x": [{"action": "operate")", R"("actions": [])",
       "unknown key 'x'"},
      {R"("floor": {"min": [0, 0], "max": [6, 4]})", R"("floor": {"min": [0, 0], "max": [6, 0]})", R"("floor")",
       "at 'floor': expected min < max in x and y"},
      {R"("format": "vkc-scene 1")", R"("format": "vkc-scene 2")", R"("format")",
       "at 'format': this library reads scene files of format \"vkc-scene 1\", got \"vkc-scene 2\""},
      {R"("name": "test_room",)", "", "{", "at the document: missing key 'name'"},
      {R"("support": "table")", R"("support": "tabel")", R"("support": "tabel")",
       "at 'tasks[1].actions[1].support': no object or obstacle named 'tabel'"},
      {R"("half_extent": [0.2, 0.1])", R"("half_extent": [0.2, -0.1])", R"("half_extent": [0.2, -0.1])",
       "at 'objects[3].pose_region.half_extent': expected two half sizes >= 0 (m)"},
      {R"("final": {"center": [4, 2]})", R"("final": {"centre": [4, 2]})", R"("centre")",
       "at 'tasks[0].regions.final.centre': unknown key 'centre'"},
      {R"("walls": {"height": 2.0})", R"("walls": {"height": "2.0"})", R"("walls")",
       "at 'walls.height': expected a number, got the string \"2.0\""},
  };
  for (const Case& c : cases) {
    const std::string text = edited(c.from, c.to);
    const std::string what = errorOf(text);
    INFO("edit: " << c.from << " -> " << c.to << "\nmessage: " << what);
    CHECK_THAT(what, Contains(c.message));
    CHECK_THAT(what, Contains("scene file '" + fileIn("test_room.json") + "', line " +
                              std::to_string(lineOf(text, c.marker)) + ","));
  }
}

TEST_CASE("an empty action list, a syntax error and an unreadable file are reported", "[scene_file]") {
  std::string no_actions = kScene;
  const std::size_t from = no_actions.find(R"("actions": [{"action": "operate")");
  const std::size_t to = no_actions.find("\"release\": false}]", from) + std::string("\"release\": false}]").size();
  no_actions.replace(from, to - from, R"("actions": [])");
  CHECK_THAT(errorOf(no_actions), Contains("at 'tasks[0].actions': expected at least 1 element(s), got 0"));
  CHECK_THAT(errorOf(edited(R"("name": "test_room",)", R"("name": "test_room")")),
             Contains("not valid JSON: parse error at line 5,"));
  // a number out of double's range (found by fuzz_scene: it escaped as nlohmann's out_of_range)
  CHECK_THAT(errorOf("46333333333333333E3333333333333333333333"),
             Contains("not valid JSON: number overflow parsing '46333333333333333E3333333333333333333333'"));
  CHECK_THAT(errorOf(edited(R"("height": 2.0)", R"("height": 2e999)")), Contains("not valid JSON: number overflow"));
  // no file name: a scene all the same (relative URDF paths would be relative to the current folder)
  const std::string no_relative_urdf =
      edited(R"("urdf": "../objects/drawer_cabinet.urdf")", R"("model": "drawer_cabinet")");
  CHECK(parseScene(no_relative_urdf, "", modelsDirectory()).name == "test_room");
  CHECK_THROWS_AS(loadScene(fileIn("no_such_scene.json")), RuntimeError);
  CHECK_THROWS_WITH(loadScene(fileIn("no_such_scene.json")), Contains("no_such_scene.json"));
}

TEST_CASE("the paper's scene files hold their tasks as action lists", "[scene_file]") {
  const Scene door = doorRoomScene();
  REQUIRE(door.tasks.size() == 1);
  REQUIRE(door.tasks[0].actions.size() == 1);
  CHECK(door.tasks[0].actions[0].kind == ActionKind::Operate);
  CHECK(door.tasks[0].actions[0].joint == "door_hinge");
  CHECK(door.tasks[0].actions[0].value == 1.5);
  CHECK(door.tasks[0].joint_goals == std::map<std::string, double>{{"door_hinge", 1.5}});

  const Scene home = householdScene();
  const std::vector<Action> pp = sceneTaskActions(home, "pick_place");
  REQUIRE(pp.size() == 2);
  CHECK(pp[1].kind == ActionKind::Place);
  const Placement on = placementOn(home, "target_cube", "dining_table");  // what "on" means
  CHECK(pp[1].placement.pose.matrix() == on.pose.matrix());
  CHECK(pp[1].placement.half_extent == on.half_extent);
  CHECK(pp[1].placement.support == "dining_table");
  const std::vector<Action> nd = sceneTaskActions(home, "open_narrow_door");
  REQUIRE(nd.size() == 2);
  CHECK(nd[1].kind == ActionKind::Goto);
  CHECK(nd[0].value == 1.56);
  CHECK(nd[0].joint_tolerance == 0.01);
  CHECK(nd[0].base_on_start_side);
  CHECK(nd[1].region.center == Eigen::Vector2d(5.9, 2.98));  // on the doorway's centre line
  CHECK(nd[1].region.half_extent == Eigen::Vector2d(0.2, 0.2));
  CHECK(nd[1].region.yaw == 0.0);
  CHECK_FALSE(nd[1].region.free_yaw);  // heading east through the doorway
  CHECK(nd[1].region.stow_arm);
  CHECK(nd[1].region.turn_first);

  const Scene arena = arenaScene(3);
  const std::vector<Action> st = sceneTaskActions(arena, "stick_to_cube");
  REQUIRE(st.size() == 2);
  CHECK(st[1].kind == ActionKind::Use);
  CHECK(st[1].target == "target_cube");
  CHECK(st[1].tool_goal.T_target_tip.translation() == Eigen::Vector3d(0.0, -0.08, 0.03));
  CHECK(st[1].tool_goal.weights == (Vector6<double>() << 1, 1, 1, 1, 0, 1).finished());
  CHECK_THROWS_WITH(arenaScene(4), Contains("scenario must be 1, 2 or 3, got 4"));
}
