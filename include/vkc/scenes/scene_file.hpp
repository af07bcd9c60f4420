/// @file
/// @brief Scenes as data: load a scene file (JSON, format "vkc-scene 1", documented on @ref scene_format) into a
/// vkc::Scene, and the paper's experiment scenes, which are such files under `models/scenes/`.
///
/// A scene file holds the floor area and its walls, static obstacles, the objects (a shipped model by its catalogue
/// name or any URDF, a pose, initial and fixed joints, grasp, tool tip, latches), and the tasks: each a start region
/// and an action list (actions.hpp) for planSequence(). Every error names the file, the line and the key, and says
/// what was expected, e.g. `scene file 'room.json', line 12, at 'objects[1].pose.xyz': expected an array of 3
/// numbers, got an array of 2 element(s)`.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <memory>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "vkc/core/exceptions.hpp"
#include "vkc/io/urdf.hpp"
#include "vkc/planning/actions.hpp"
#include "vkc/scenes/catalogue.hpp"
#include "vkc/scenes/detail/json_cursor.hpp"
#include "vkc/scenes/placement.hpp"
#include "vkc/scenes/scene.hpp"

namespace vkc {

/// @brief The scene-file format version this library reads (the value of the file's `format` key).
/// @return the format string, "vkc-scene 1".
inline const char* sceneFileFormat() { return "vkc-scene 1"; }

namespace detail {

/// What a scene file is read with: its folder (relative URDF paths) and the models folder (catalogue models).
struct SceneFileContext {
  std::filesystem::path folder;  ///< the scene file's folder
  std::string models_dir;        ///< the shipped models folder
};

/// A 3-vector from an array of three numbers.
inline Eigen::Vector3d readVector3(const JsonCursor& c) {
  const std::vector<double> v = c.numbers(3);
  return {v[0], v[1], v[2]};
}

/// A 2-vector from an array of two numbers.
inline Eigen::Vector2d readVector2(const JsonCursor& c) {
  const std::vector<double> v = c.numbers(2);
  return {v[0], v[1]};
}

/// A rotation from "axes" {x, y, z: the rotated frame's axes in the parent frame}: checked orthonormal, right-handed.
inline Eigen::Matrix3d readAxes(const JsonCursor& c) {
  c.object({"x", "y", "z"});
  const Eigen::Matrix3d R = rotationFromColumns(readVector3(c.at("x")), readVector3(c.at("y")), readVector3(c.at("z")));
  if (!(R.transpose() * R).isIdentity(1e-9) || R.determinant() < 0.0)
    c.fail("expected the three unit axes of a right-handed frame (orthonormal, det +1)");
  return R;
}

/// The pose keys of an object already checked: xyz (default 0), and at most one of yaw (about z), rpy (the URDF
/// convention R = Rz(y) Ry(p) Rx(r)) and axes.
inline Eigen::Isometry3d readPoseKeys(const JsonCursor& c) {
  if (c.has("yaw") + c.has("rpy") + c.has("axes") > 1) c.fail("give the rotation once: 'yaw', 'rpy' or 'axes'");
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  if (c.has("xyz")) T.translation() = readVector3(c.at("xyz"));
  if (c.has("yaw")) T.linear() = Eigen::AngleAxisd(c.at("yaw").angle(), Eigen::Vector3d::UnitZ()).toRotationMatrix();
  if (c.has("rpy")) {
    const std::vector<double> r = c.at("rpy").angles(3);
    T.linear() = (Eigen::AngleAxisd(r[2], Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(r[1], Eigen::Vector3d::UnitY()) *
                  Eigen::AngleAxisd(r[0], Eigen::Vector3d::UnitX()))
                     .toRotationMatrix();
  }
  if (c.has("axes")) T.linear() = readAxes(c.at("axes"));
  return T;
}

/// A pose {xyz, yaw | rpy | axes}.
inline Eigen::Isometry3d readPose(const JsonCursor& c) {
  c.object({"xyz", "yaw", "rpy", "axes"});
  return readPoseKeys(c);
}

/// A grasp {link, the pose of ee_link in the link's frame (xyz, yaw | rpy | axes), description}.
inline GraspSpec readGrasp(const JsonCursor& c) {
  c.object({"link", "xyz", "yaw", "rpy", "axes", "description"});
  GraspSpec g;
  g.link = c.at("link").name();
  g.T_grasp_ee = readPoseKeys(c);
  if (c.has("description")) g.description = c.at("description").string();
  return g;
}

/// A joint latch (latch.hpp) in the object's own joint names.
inline JointLatch readLatch(const JsonCursor& c) {
  c.object({"name", "latched_joint", "key_joint", "closed_value", "play", "unlatch_angle", "direction"});
  JointLatch l;
  l.name = c.at("name").name();
  l.latched_joint = c.at("latched_joint").name();
  l.key_joint = c.at("key_joint").name();
  if (c.has("closed_value")) l.closed_value = c.at("closed_value").number();
  if (c.has("play")) l.play = c.at("play").nonNegative();
  if (c.has("unlatch_angle")) l.unlatch_angle = c.at("unlatch_angle").number();
  if (c.has("direction")) {
    l.direction = c.at("direction").integer();
    if (l.direction != 1 && l.direction != -1) c.at("direction").fail("expected +1 or -1, got ", l.direction);
  }
  return l;
}

/// The object's URDF: a catalogue model's file, or a path (relative to the scene file's folder) that must exist.
inline std::string readObjectUrdf(const JsonCursor& c, const SceneFileContext& ctx) {
  const JsonCursor u = c.at("urdf");
  std::filesystem::path p = u.name();
  if (p.is_relative()) p = ctx.folder / p;
  std::error_code ec;
  if (!std::filesystem::is_regular_file(p, ec)) u.fail("the URDF file '", p.lexically_normal().string(), "' does not exist");
  return p.lexically_normal().string();
}

/// A pose region {half_extent [hx, hy] (>= 0), yaw [lo, hi]}.
inline PoseRegion readPoseRegion(const JsonCursor& c) {
  c.object({"half_extent", "yaw"});
  PoseRegion r;
  r.half_extent = readVector2(c.at("half_extent"));
  if ((r.half_extent.array() < 0.0).any()) c.at("half_extent").fail("expected two half sizes >= 0 (m)");
  if (c.has("yaw")) {
    const std::vector<double> y = c.at("yaw").angles(2);
    if (!(y[0] <= y[1])) c.at("yaw").fail("expected [lower, upper] with lower <= upper, got [", y[0], ", ", y[1], "]");
    r.yaw_min = y[0];
    r.yaw_max = y[1];
  }
  return r;
}

/// An object's fields that a catalogue model gives and the file may override (or must give, for a plain URDF).
inline void readObjectOverrides(const JsonCursor& c, SceneObject& o) {
  if (c.has("root_link")) o.root_link = c.at("root_link").name();
  if (c.has("pose")) o.pose = readPose(c.at("pose"));
  if (c.has("joints"))
    for (const auto& [joint, value] : c.at("joints").entries()) o.initial_joint_values[joint] = value.number();
  if (c.has("fixed_joints"))
    for (const JsonCursor& j : c.at("fixed_joints").elements()) o.fixed_joints.push_back(j.name());
  if (c.has("grasp")) o.grasp = readGrasp(c.at("grasp"));
  if (c.has("tip_link")) o.tip_link = c.at("tip_link").name();
  if (c.has("pose_region")) o.pose_region = readPoseRegion(c.at("pose_region"));
  if (c.has("latches")) {
    o.latches.clear();
    for (const JsonCursor& l : c.at("latches").elements()) o.latches.push_back(readLatch(l));
  }
}

/// Load the object's model once to check its names: the root link, joint names, grasp link, tip link.
inline void checkObjectAgainstModel(const JsonCursor& c, SceneObject& o) {
  try {
    const auto [m, q] = loadSceneObjectModel(o);
    (void)q;
    const std::string root = m.link(0).name;
    if (o.root_link.empty()) o.root_link = root;
    if (o.root_link != root)
      c.fail("root_link '", o.root_link, "' is not the root of ", o.urdf, " (its root is '", root, "')");
    if (o.grasp && !m.hasLink(o.grasp->link)) c.fail("grasp link '", o.grasp->link, "' is not a link of ", o.urdf);
    if (!o.tip_link.empty() && !m.hasLink(o.tip_link)) c.fail("tip_link '", o.tip_link, "' is not a link of ", o.urdf);
    for (std::size_t i = 0; i < o.latches.size(); ++i)
      if (std::string e = validateJointLatch(o.latches[i], m, cat("latches[", i, "]")); !e.empty()) c.fail(e);
  } catch (const RuntimeError& e) {
    c.fail(e.what());
  } catch (const InvalidArgument& e) {
    const std::string what = e.what();
    if (what.rfind("scene file '", 0) == 0) throw;  // already located
    c.fail(what);
  }
}

/// One object: {name, model | urdf, root_link, pose, joints, fixed_joints, grasp, tip_link, latches}.
inline SceneObject readObject(const JsonCursor& c, const SceneFileContext& ctx) {
  c.object({"name", "model", "urdf", "root_link", "pose", "joints", "fixed_joints", "grasp", "tip_link", "latches",
            "pose_region"});
  if (c.has("model") == c.has("urdf"))
    c.fail("give exactly one of 'model' (a shipped model's name, e.g. \"door\") and 'urdf' (a file)");
  SceneObject o;
  o.name = c.at("name").name();
  if (c.has("model")) {
    const JsonCursor mc = c.at("model");
    ObjectInfo info;
    try {
      info = objectInfo(mc.name());
    } catch (const InvalidArgument& e) {
      mc.fail(e.what());
    }
    o.type = info.name;
    o.urdf = modelPath(info.file, ctx.models_dir);
    o.root_link = info.root_link;
    o.initial_joint_values = info.initial_joint_values;
    o.grasp = info.grasp;
    o.tip_link = info.tip_link;
    o.latches = info.latches;
  } else {
    o.urdf = readObjectUrdf(c, ctx);
  }
  readObjectOverrides(c, o);
  checkObjectAgainstModel(c, o);
  return o;
}

/// One static obstacle: {name, one of box [sx, sy, sz] | cylinder {radius, length} | sphere {radius}, pose}.
inline SceneObstacle readObstacle(const JsonCursor& c) {
  c.object({"name", "box", "cylinder", "sphere", "pose"});
  if (c.has("box") + c.has("cylinder") + c.has("sphere") != 1) c.fail("give exactly one shape: 'box', 'cylinder' or 'sphere'");
  SceneObstacle ob;
  ob.name = c.at("name").name();
  if (c.has("box")) {
    const JsonCursor b = c.at("box");
    const Eigen::Vector3d s = readVector3(b);
    if (!(s.array() > 0.0).all()) b.fail("expected three sizes > 0 (m), got [", s.transpose(), "]");
    ob.shape = Shape::box(s.x(), s.y(), s.z());
  } else if (c.has("cylinder")) {
    const JsonCursor y = c.at("cylinder");
    y.object({"radius", "length"});
    ob.shape = Shape::cylinder(y.at("radius").positive(), y.at("length").positive());
  } else {
    const JsonCursor s = c.at("sphere");
    s.object({"radius"});
    ob.shape = Shape::sphere(s.at("radius").positive());
  }
  if (c.has("pose")) ob.pose = readPose(c.at("pose"));
  return ob;
}

/// A start region {x: [lo, hi], y: [lo, hi], yaw: [lo, hi], nominal: [x, y, yaw]}; the nominal start inside it.
inline StartRegion readStartRegion(const JsonCursor& c) {
  c.object({"x", "y", "yaw", "nominal"});
  auto interval = [&](const char* key, bool angle) {
    const JsonCursor k = c.at(key);
    const std::vector<double> v = angle ? k.angles(2) : k.numbers(2);
    if (!(v[0] <= v[1])) k.fail("expected [lower, upper] with lower <= upper, got [", v[0], ", ", v[1], "]");
    return std::pair<double, double>(v[0], v[1]);
  };
  StartRegion r;
  const auto [x0, x1] = interval("x", false);
  const auto [y0, y1] = interval("y", false);
  const auto [w0, w1] = interval("yaw", true);
  r.min = {x0, y0};
  r.max = {x1, y1};
  r.yaw_min = w0;
  r.yaw_max = w1;
  const JsonCursor n = c.at("nominal");
  if (!n.isArray() || n.json().size() != 3) n.fail("expected [x, y, yaw]");
  const std::vector<JsonCursor> e = n.elements();
  const std::vector<double> v = {e[0].number(), e[1].number(), e[2].angle()};
  r.nominal = {v[0], v[1], v[2]};
  if (v[0] < x0 || v[0] > x1 || v[1] < y0 || v[1] > y1 || v[2] < w0 || v[2] > w1)
    n.fail("the nominal start (", v[0], ", ", v[1], ", ", v[2], ") is outside the region");
  return r;
}

/// A name that must be one of the scene's objects.
inline std::string readObjectName(const JsonCursor& c, const Scene& scene) {
  const std::string name = c.name();
  for (const SceneObject& o : scene.objects)
    if (o.name == name) return name;
  std::string known;
  for (const SceneObject& o : scene.objects) known += (known.empty() ? "" : ", ") + o.name;
  c.fail("no object named '", name, "' in this scene (objects: ", known, ")");
}

/// A name that must be one of the scene's objects or obstacles (what a placed object rests on).
inline std::string readSupportName(const JsonCursor& c, const Scene& scene) {
  const std::string name = c.name();
  for (const SceneObject& o : scene.objects)
    if (o.name == name) return name;
  for (const SceneObstacle& o : scene.obstacles)
    if (o.name == name) return name;
  c.fail("no object or obstacle named '", name, "' in this scene");
}

/// Place: {object, on (an object: anywhere on its top, `margin` from its edges) | pose + half_extent + free_yaw +
/// support; approach_height, tolerance, retreat_distance}.
inline Action readPlace(const JsonCursor& c, const Scene& scene) {
  c.object({"action", "object", "on", "margin", "pose", "half_extent", "free_yaw", "support", "approach_height",
            "tolerance", "retreat_distance"});
  const std::string object = readObjectName(c.at("object"), scene);
  if (c.has("on") == c.has("pose")) c.fail("give exactly one of 'on' (an object to put it on) and 'pose'");
  Placement p;
  if (c.has("on")) {
    const std::string on = readObjectName(c.at("on"), scene);
    try {
      p = placementOn(scene, object, on, c.has("margin") ? c.at("margin").nonNegative() : 0.15);
    } catch (const InvalidArgument& e) {
      c.at("on").fail(e.what());
    }
  } else {
    p.pose = readPose(c.at("pose"));
    if (c.has("half_extent")) p.half_extent = readVector2(c.at("half_extent"));
    if (c.has("free_yaw")) p.free_yaw = c.at("free_yaw").boolean();
    if (c.has("support")) p.support = readSupportName(c.at("support"), scene);
  }
  if (c.has("approach_height")) p.approach_height = c.at("approach_height").nonNegative();
  if (c.has("tolerance")) p.tolerance = c.at("tolerance").positive();
  Action a = place(object, p);
  if (c.has("retreat_distance")) a.retreat_distance = c.at("retreat_distance").nonNegative();
  return a;
}

/// Use: {object (the held tool), target, tip (the tip's pose in the target's root frame), weights [6], tolerance}.
inline Action readUse(const JsonCursor& c, const Scene& scene) {
  c.object({"action", "object", "target", "tip", "weights", "tolerance"});
  ToolGoal g;
  if (c.has("tip")) g.T_target_tip = readPose(c.at("tip"));
  if (c.has("weights")) {
    const std::vector<double> w = c.at("weights").numbers(6);
    for (int i = 0; i < 6; ++i) g.weights[i] = w[i];
    if ((g.weights.array() < 0.0).any()) c.at("weights").fail("expected six weights >= 0");
  }
  if (c.has("tolerance")) g.tolerance = c.at("tolerance").positive();
  return use(readObjectName(c.at("object"), scene), readObjectName(c.at("target"), scene), g);
}

/// The keys of a base region already checked: center [x, y], half_extent [hx, hy], yaw, free_yaw, tolerance.
inline BaseRegion readBaseRegionKeys(const JsonCursor& c) {
  BaseRegion r;
  r.center = readVector2(c.at("center"));
  if (c.has("half_extent")) r.half_extent = readVector2(c.at("half_extent"));
  if ((r.half_extent.array() < 0.0).any()) c.at("half_extent").fail("expected two half sizes >= 0 (m)");
  if (c.has("yaw")) r.yaw = c.at("yaw").angle();
  if (c.has("free_yaw")) r.free_yaw = c.at("free_yaw").boolean();
  if (c.has("tolerance")) r.tolerance = c.at("tolerance").positive();
  return r;
}

/// Goto: {center [x, y], half_extent [hx, hy], yaw, free_yaw, tolerance, stow_arm, turn_first}.
inline Action readGoto(const JsonCursor& c) {
  c.object({"action", "center", "half_extent", "yaw", "free_yaw", "tolerance", "stow_arm", "turn_first"});
  Action a = goTo(readBaseRegionKeys(c));
  if (c.has("stow_arm")) a.region.stow_arm = c.at("stow_arm").boolean();
  if (c.has("turn_first")) a.region.turn_first = c.at("turn_first").boolean();
  return a;
}

/// Grasp, pick and operate: {object, grasp, and pick's lift_height, operate's joint, value, tolerance, release,
/// retreat_distance, base_on_start_side}.
inline Action readGraspingAction(const JsonCursor& c, const Scene& scene, const std::string& kind) {
  if (kind == "grasp") c.object({"action", "object", "grasp"});
  if (kind == "pick") c.object({"action", "object", "grasp", "lift_height"});
  if (kind == "operate")
    c.object({"action", "object", "grasp", "joint", "value", "tolerance", "release", "retreat_distance",
              "base_on_start_side"});
  const std::string object = readObjectName(c.at("object"), scene);
  std::optional<GraspSpec> spec;
  if (c.has("grasp")) spec = readGrasp(c.at("grasp"));
  if (kind == "grasp") return grasp(object, spec);
  if (kind == "pick") return pick(object, spec, c.has("lift_height") ? c.at("lift_height").positive() : 0.1);
  const JsonCursor j = c.at("joint");
  const std::string joint = j.name();
  const Model m = loadSceneObjectModel(sceneObject(scene, object)).first;
  if (!m.hasJoint(joint) || m.jointQIndex(m.jointIndex(joint)) < 0) {
    std::string movable;
    for (const std::string& n : m.qNames()) movable += (movable.empty() ? "" : ", ") + n;
    j.fail("'", joint, "' is not a movable joint of object '", object, "' (", m.nq(), " movable: ", movable, ")");
  }
  Action a = operate(object, joint, c.at("value").number(), spec, c.has("release") ? c.at("release").boolean() : true);
  if (c.has("tolerance")) a.joint_tolerance = c.at("tolerance").positive();
  if (c.has("retreat_distance")) a.retreat_distance = c.at("retreat_distance").nonNegative();
  if (c.has("base_on_start_side")) a.base_on_start_side = c.at("base_on_start_side").boolean();
  return a;
}

/// One action {action: grasp | pick | place | operate | use | goto, and that kind's keys}.
inline Action readAction(const JsonCursor& c, const Scene& scene) {
  if (!c.isObject()) c.fail("expected an action object {\"action\": \"pick\", ...}");
  const JsonCursor k = c.at("action");
  const std::string kind = k.string();
  if (kind == "grasp" || kind == "pick" || kind == "operate") return readGraspingAction(c, scene, kind);
  if (kind == "place") return readPlace(c, scene);
  if (kind == "use") return readUse(c, scene);
  if (kind == "goto") return readGoto(c);
  k.fail("unknown action '", kind, "' (expected one of: grasp, pick, place, operate, use, goto)");
}

/// The task's summary fields (object, joint_goals, target, base_goal) from its actions, for setupTask() and the
/// baselines: the first action's object, the first operate's joint goal, the place's support or the use's target,
/// the goto's region centre and yaw.
inline void summarizeTask(SceneTask& t) {
  for (const Action& a : t.actions) {
    if (t.object.empty() && !a.object.empty()) t.object = a.object;
    if (a.kind == ActionKind::Operate && t.joint_goals.empty()) t.joint_goals[a.joint] = a.value;
    if (a.kind == ActionKind::Place && t.target.empty()) t.target = a.placement.support;
    if (a.kind == ActionKind::Use && t.target.empty()) t.target = a.target;
    if (a.kind == ActionKind::Goto && !t.base_goal)
      t.base_goal = Eigen::Vector3d(a.region.center.x(), a.region.center.y(), a.region.yaw);
  }
}

/// One task {name, description, start, actions, regions}.
inline SceneTask readTask(const JsonCursor& c, const Scene& scene) {
  c.object({"name", "description", "start", "actions", "regions"});
  SceneTask t;
  t.name = c.at("name").name();
  if (c.has("description")) t.description = c.at("description").string();
  t.start = readStartRegion(c.at("start"));
  if (c.has("regions"))
    for (const auto& [name, region] : c.at("regions").entries()) {
      region.object({"center", "half_extent", "yaw", "free_yaw", "tolerance"});
      t.regions[name] = readBaseRegionKeys(region);
    }
  for (const JsonCursor& a : c.at("actions").elements(1)) t.actions.push_back(readAction(a, scene));
  summarizeTask(t);
  return t;
}

/// Names must be unique within a list.
template <typename T>
void checkUniqueNames(const JsonCursor& list, const std::vector<T>& items, const char* what) {
  std::set<std::string> seen;
  for (std::size_t i = 0; i < items.size(); ++i)
    if (!seen.insert(items[i].name).second)
      list.elements()[i].at("name").fail("a second ", what, " named '", items[i].name, "' (names must be unique)");
}

/// The scene's floor, walls and obstacles.
inline void readLayout(const JsonCursor& c, Scene& s) {
  const JsonCursor floor = c.at("floor");
  floor.object({"min", "max"});
  s.bounds_min = readVector2(floor.at("min"));
  s.bounds_max = readVector2(floor.at("max"));
  if (!(s.bounds_min.array() < s.bounds_max.array()).all())
    floor.fail("expected min < max in x and y, got min [", s.bounds_min.transpose(), "], max [",
               s.bounds_max.transpose(), "]");
  if (c.has("walls")) {
    const JsonCursor w = c.at("walls");
    w.object({"height"});
    addBorderWalls(s, w.at("height").positive());
  }
  if (!c.has("obstacles")) return;
  for (const JsonCursor& o : c.at("obstacles").elements()) {
    SceneObstacle ob = readObstacle(o);
    for (const SceneObstacle& other : s.obstacles)
      if (other.name == ob.name)
        o.at("name").fail("a second obstacle named '", ob.name, "' (names must be unique; the walls are wall_west, "
                          "wall_east, wall_south, wall_north)");
    s.obstacles.push_back(std::move(ob));
  }
}

}  // namespace detail

/// @brief Read a scene from the text of a scene file (format "vkc-scene 1", see @ref scene_format).
///
/// Objects are loaded to check their names (root link, joints, grasp and tip links, latches); a place action `on`
/// an object is resolved to a region on its top (placementOn()). Comments (// and /* */) are allowed.
/// @param text the file's content.
/// @param file the file's path: named in errors, and relative URDF paths are relative to its folder (the current
///   folder if it is empty).
/// @param models_dir the shipped models folder for `model` objects; empty means modelsDirectory().
/// @return the scene; each task's action list (SceneTask::actions) and the fields summarizing it.
/// @throws vkc::InvalidArgument naming the file, the line and the key of the first problem, and what was expected.
inline Scene parseScene(const std::string& text, const std::string& file, const std::string& models_dir = "") {
  const auto doc = detail::parseJsonDocument(text, file);
  const detail::JsonCursor c = detail::JsonCursor::root(doc);
  c.object({"format", "name", "description", "floor", "walls", "obstacles", "objects", "tasks"});
  const detail::JsonCursor format = c.at("format");
  if (format.string() != sceneFileFormat())
    format.fail("this library reads scene files of format \"", sceneFileFormat(), "\", got \"", format.string(), "\"");
  std::error_code ec;  // an empty or odd `file` resolves relative URDF paths against the current folder
  const std::filesystem::path absolute = std::filesystem::absolute(file, ec);
  const detail::SceneFileContext ctx{ec ? std::filesystem::current_path() : absolute.parent_path(),
                                     models_dir.empty() ? modelsDirectory() : models_dir};
  Scene s;
  s.name = c.at("name").name();
  if (c.has("description")) s.description = c.at("description").string();
  detail::readLayout(c, s);
  for (const detail::JsonCursor& o : c.at("objects").elements()) s.objects.push_back(detail::readObject(o, ctx));
  detail::checkUniqueNames(c.at("objects"), s.objects, "object");
  for (const detail::JsonCursor& t : c.at("tasks").elements(1)) s.tasks.push_back(detail::readTask(t, s));
  detail::checkUniqueNames(c.at("tasks"), s.tasks, "task");
  s.start = s.tasks.front().start;
  return s;
}

/// @brief Load a scene file (format "vkc-scene 1", see @ref scene_format).
/// @param path the file.
/// @param models_dir the shipped models folder for `model` objects; empty means modelsDirectory().
/// @return the scene (see parseScene()).
/// @throws vkc::RuntimeError naming the file if it cannot be read; vkc::InvalidArgument naming the file, line and
///   key of a problem in it.
inline Scene loadScene(const std::string& path, const std::string& models_dir = "") {
  std::ifstream in(path, std::ios::binary);
  std::error_code ec;
  if (!in || std::filesystem::is_directory(path, ec))
    throw RuntimeError(detail::cat("loadScene: cannot read the scene file '", path, "'"));
  std::ostringstream text;
  text << in.rdbuf();
  return parseScene(text.str(), path, models_dir);
}

/// @brief The Sec. IV-B trajectory-initialization arena (Fig. 3), scenario 1, 2 or 3: `models/scenes/arena_scenario_<n>.json`.
///
/// Floor [0, 10] x [0, 10] with 1 m walls; the stick on a side table at (9, 5), the red cube on a pedestal at (2, 8);
/// scenario 1 has no obstacle, 2 two 1 m boxes, 3 a long wall and a box that leave one passage. One task,
/// "stick_to_cube": pick the stick, then touch the cube with its tip.
/// @param scenario 1, 2 or 3.
/// @param models_dir the models folder; empty means modelsDirectory().
/// @return the scene "arena_scenario_<n>".
/// @throws vkc::InvalidArgument if scenario is not 1, 2 or 3.
inline Scene arenaScene(int scenario, const std::string& models_dir = "") {
  check(scenario >= 1 && scenario <= 3, "arenaScene: scenario must be 1, 2 or 3, got ", scenario);
  const std::string dir = models_dir.empty() ? modelsDirectory() : models_dir;
  return loadScene(modelPath(detail::cat("scenes/arena_scenario_", scenario, ".json"), dir), dir);
}

/// @brief The Sec. IV-C door room (Fig. 4e): `models/scenes/door_room.json`, task "open_door" (the door to 1.5 rad,
/// the authors' target; the lever must be turned first).
/// @param models_dir the models folder; empty means modelsDirectory().
/// @return the scene "door_room".
inline Scene doorRoomScene(const std::string& models_dir = "") {
  const std::string dir = models_dir.empty() ? modelsDirectory() : models_dir;
  return loadScene(modelPath("scenes/door_room.json", dir), dir);
}

/// @brief The Sec. IV-C drawer room (Fig. 4m): `models/scenes/drawer_room.json`, task "open_drawer" (0.6 m).
/// @param models_dir the models folder; empty means modelsDirectory().
/// @return the scene "drawer_room".
inline Scene drawerRoomScene(const std::string& models_dir = "") {
  const std::string dir = models_dir.empty() ? modelsDirectory() : models_dir;
  return loadScene(modelPath("scenes/drawer_room.json", dir), dir);
}

/// @brief The Sec. IV-D household (Fig. 5a): `models/scenes/household.json`, two rooms joined by a narrow door and
/// six tasks in the paper's order: pick_place, open_narrow_door, open_low_drawer, pull_dishwasher_rack,
/// open_fridge, open_cabinet, each with its own start region.
/// @param models_dir the models folder; empty means modelsDirectory().
/// @return the scene "household".
inline Scene householdScene(const std::string& models_dir = "") {
  const std::string dir = models_dir.empty() ? modelsDirectory() : models_dir;
  return loadScene(modelPath("scenes/household.json", dir), dir);
}

}  // namespace vkc
