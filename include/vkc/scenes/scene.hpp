/// @file
/// @brief Descriptions of the paper's experiment scenes (Sec. IV-B, IV-C, IV-D): which objects stand where,
/// which boxes are obstacles, where the robot starts and what each task asks for.
///
/// A Scene only DESCRIBES. Turning it into planning structures is other modules' work: the graph module fixes
/// each object's root to the world (and later attaches a grasped object to the hand), the collision module turns
/// the obstacles and object links into FCL objects, the search module rasterizes them into an occupancy grid.
///
/// Common conventions: world frame z up, the floor is z = 0, metres and radians; every pose is that of an
/// object's ROOT link (see catalogue.hpp for each root's frame); all object yaws are multiples of pi/2; box
/// obstacles are vkc::Shape boxes posed at their centre; walls are 0.1 m thick and stand just OUTSIDE the floor
/// area `[bounds_min, bounds_max]` (interior walls are inside it); the robot's base_link moves at height
/// RobotInfo::base_height (0.13228 m) and start regions give base_link's (x, y, yaw).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "vkc/core/exceptions.hpp"
#include "vkc/model/geometry.hpp"
#include "vkc/planning/actions.hpp"
#include "vkc/scenes/catalogue.hpp"

namespace vkc {

/// @brief Where the robot's base_link may start: an x/y rectangle and a yaw interval (sample uniformly).
struct StartRegion {
  Eigen::Vector2d min = Eigen::Vector2d::Zero(); ///< lower x, y corner (m)
  Eigen::Vector2d max = Eigen::Vector2d::Zero(); ///< upper x, y corner (m)
  double yaw_min = 0.0;                          ///< lowest yaw (rad; the interval may extend beyond pi)
  double yaw_max = 0.0;                          ///< highest yaw (rad)
  Eigen::Vector3d nominal = Eigen::Vector3d::Zero(); ///< a representative start (x, y, yaw) inside the region
};

/// @brief One object model placed in a scene.
struct SceneObject {
  std::string name;  ///< unique within the scene
  std::string type;  ///< catalogue name (ObjectInfo::name), e.g. "door"
  std::string urdf;  ///< absolute path of the URDF file (load it with vkc::loadUrdf())
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity(); ///< world pose of the object's root link
  std::string root_link;                                  ///< the root link (fixed to the world at `pose`)
  std::map<std::string, double> initial_joint_values;     ///< joints not listed start at 0 (closed)
  std::optional<GraspSpec> grasp; ///< grasp link + \f$T_{grasp,ee}\f$ if the robot may hold it
  std::string tip_link;           ///< a tool's functional frame (the stick's tip), empty if none
  std::vector<JointLatch> latches; ///< couplings between its joints (ObjectInfo::latches), in its own joint names
  /// Joints welded at their initial values: planning never moves them (a scene file's `fixed_joints`).
  std::vector<std::string> fixed_joints;
};

/// @brief A static obstacle: a primitive at a world pose (walls, counters, box obstacles).
struct SceneObstacle {
  std::string name;                                       ///< unique within the scene
  Shape shape;                                            ///< the primitive, centred in its own frame
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity(); ///< world pose of the primitive's centre
};

/// @brief One task of a scene, as the paper states it.
struct SceneTask {
  std::string name;        ///< short key, e.g. "open_door"
  std::string description; ///< the task in words, with the paper's section
  std::string object;      ///< the SceneObject manipulated (empty if none)
  std::map<std::string, double> joint_goals; ///< goal values of the object's joints (the paper's one goal)
  std::string target;      ///< another SceneObject the task ends at (the cube to touch, the table to place on)
  std::optional<Eigen::Vector3d> base_goal;  ///< a base (x, y, yaw) to reach afterwards, if the task has one
  StartRegion start;       ///< where the robot starts for this task
  /// The task as an action list (a scene file's `actions`), for planSequence(); empty: sceneTaskActions() derives
  /// the list from `object`, `joint_goals`, `target` and `base_goal`.
  std::vector<Action> actions;
};

/// @brief A complete experiment scene.
struct Scene {
  std::string name;        ///< e.g. "arena_scenario_2"
  std::string description; ///< a sentence about the scene and its source
  Eigen::Vector2d bounds_min = Eigen::Vector2d::Zero(); ///< floor area lower x, y corner (inside the walls)
  Eigen::Vector2d bounds_max = Eigen::Vector2d::Zero(); ///< floor area upper x, y corner
  std::vector<SceneObject> objects;     ///< placed object models
  std::vector<SceneObstacle> obstacles; ///< static boxes
  StartRegion start;                    ///< the default start region (the first task's)
  std::vector<SceneTask> tasks;         ///< the tasks, in the paper's order
};

/// @brief A scene object by name.
/// @param scene the scene.
/// @param name the object's name.
/// @return the object.
/// @throws vkc::InvalidArgument naming the object and the scene if there is none of that name.
inline const SceneObject& sceneObject(const Scene& scene, const std::string& name) {
  for (const SceneObject& o : scene.objects)
    if (o.name == name) return o;
  throw InvalidArgument(detail::cat("scene '", scene.name, "': no object named '", name, "'"));
}

/// @brief A scene task by name.
/// @param scene the scene.
/// @param name the task's name.
/// @return the task.
/// @throws vkc::InvalidArgument naming the task and the scene if there is none of that name.
inline const SceneTask& sceneTask(const Scene& scene, const std::string& name) {
  for (const SceneTask& t : scene.tasks)
    if (t.name == name) return t;
  throw InvalidArgument(detail::cat("scene '", scene.name, "': no task named '", name, "'"));
}

namespace detail {

/// pi, without relying on M_PI.
inline constexpr double kPi = 3.141592653589793;

/// Pose at (x, y, z) rotated by yaw about z.
inline Eigen::Isometry3d planarPose(double x, double y, double z, double yaw) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  T.translation() = Eigen::Vector3d(x, y, z);
  return T;
}

/// A scene object from a catalogue entry; `initial` overrides the entry's initial joint values.
inline SceneObject sceneObjectFrom(const ObjectInfo& info, const std::string& name, const Eigen::Isometry3d& pose,
                                   const std::string& models_dir,
                                   const std::map<std::string, double>& initial = {}) {
  SceneObject o;
  o.name = name;
  o.type = info.name;
  o.urdf = modelPath(info.file, models_dir);
  o.pose = pose;
  o.root_link = info.root_link;
  o.initial_joint_values = info.initial_joint_values;
  for (const auto& [joint, value] : initial) o.initial_joint_values[joint] = value;
  o.grasp = info.grasp;
  o.tip_link = info.tip_link;
  o.latches = info.latches;
  return o;
}

/// Mutable access to a task by name (the scene builders' own use).
inline SceneTask& sceneTaskByName(Scene& scene, const std::string& name) {
  for (SceneTask& t : scene.tasks)
    if (t.name == name) return t;
  throw InvalidArgument(cat("scene '", scene.name, "': no task named '", name, "'"));
}

/// An axis-aligned box obstacle given by its centre and full sizes.
inline SceneObstacle boxObstacle(const std::string& name, const Eigen::Vector3d& centre, const Eigen::Vector3d& size) {
  SceneObstacle ob;
  ob.name = name;
  ob.shape = Shape::box(size.x(), size.y(), size.z());
  ob.pose = Eigen::Isometry3d::Identity();
  ob.pose.translation() = centre;
  return ob;
}

/// Four walls (0.1 m thick) just outside the floor area [lo, hi], overlapping at the corners.
inline void addBorderWalls(Scene& scene, double height) {
  const Eigen::Vector2d lo = scene.bounds_min, hi = scene.bounds_max;
  const double t = 0.1, cx = 0.5 * (lo.x() + hi.x()), cy = 0.5 * (lo.y() + hi.y());
  const double lx = hi.x() - lo.x() + 2 * t, ly = hi.y() - lo.y() + 2 * t;
  scene.obstacles.push_back(boxObstacle("wall_west", {lo.x() - t / 2, cy, height / 2}, {t, ly, height}));
  scene.obstacles.push_back(boxObstacle("wall_east", {hi.x() + t / 2, cy, height / 2}, {t, ly, height}));
  scene.obstacles.push_back(boxObstacle("wall_south", {cx, lo.y() - t / 2, height / 2}, {lx, t, height}));
  scene.obstacles.push_back(boxObstacle("wall_north", {cx, hi.y() + t / 2, height / 2}, {lx, t, height}));
}

/// A start region.
inline StartRegion startRegion(double x0, double x1, double y0, double y1, double yaw0, double yaw1,
                               const Eigen::Vector3d& nominal) {
  StartRegion r;
  r.min = Eigen::Vector2d(x0, y0);
  r.max = Eigen::Vector2d(x1, y1);
  r.yaw_min = yaw0;
  r.yaw_max = yaw1;
  r.nominal = nominal;
  return r;
}

}  // namespace detail

/// @brief The Sec. IV-B trajectory-initialization arena (Fig. 3), scenario 1, 2 or 3.
///
/// Floor [0, 10] x [0, 10] (the 100 x 100 grid of 0.1 m cells), border walls 1.0 m high. Task (one, three
/// stages): drive to the stick, pick it up, drive to the red cube and touch it with the stick's tip.
/// \verbatim
///  y=10 +------------------------------------------+
///       |       cube (2.0, 8.0) on a pedestal       |     scenario 2: boxes 1.0 x 1.0 at (5.0, 4.0), (6.5, 6.2)
///       |   [c]                                     |     scenario 3: box 1.2 x 7.0 at (5.0, 5.0)  (x 4.4..5.6,
///       |                 ####                      |                 y 1.5..8.5: only the 1.5 m gap above
///       |  start          ####          stick on    |                 it lets the robot through) and
///       |  (1.5, 5.0)     ####          table at    |                 box 1.2 x 2.0 at (7.0, 1.0) (x 6.4..7.6,
///       |  region         ####         (9.0, 5.0)   |                 y 0..2: closes the passage below)
///       |  x 1..2, y 4..6 ####   ##                 |
///  y=0  +------------------------------------------+
///      x=0                                       x=10
/// \endverbatim
/// - small_table (top 0.9 x 0.5 at 0.6 m) centred at (9.0, 5.0); the stick lies on it along world x
///   (yaw -pi/2: its tip toward +x, its grasp 0.1 m from the -x end at x = 8.7), centre (9.0, 5.0, 0.65);
/// - target_cube (edge 0.1) at (2.0, 8.0, 0.65) on a pedestal obstacle 0.3 x 0.3 x 0.6;
/// - start region x in [1, 2], y in [4, 6], any yaw in [-pi, pi], nominal (1.5, 5.0, 0);
/// - obstacles are 1.0 m high boxes; scenario 1 has none. These numbers are shared with the A* engineer.
/// @param scenario 1 (no obstacle), 2 (two small boxes) or 3 (one long wall and a box).
/// @param models_dir the models folder; empty means modelsDirectory().
/// @return the scene, named "arena_scenario_<n>", with one task "stick_to_cube".
/// @throws vkc::InvalidArgument if scenario is not 1, 2 or 3.
inline Scene arenaScene(int scenario, const std::string& models_dir = "") {
  using detail::kPi;
  const std::string dir = models_dir.empty() ? modelsDirectory() : models_dir;  // looked up once
  check(scenario >= 1 && scenario <= 3, "arenaScene: scenario must be 1, 2 or 3, got ", scenario);
  Scene s;
  s.name = detail::cat("arena_scenario_", scenario);
  s.description = detail::cat("Sec. IV-B arena 10 x 10 m, scenario ", scenario,
                              ": pick up the stick near (9, 5) and touch the red cube at (2, 8) with its tip");
  s.bounds_min = Eigen::Vector2d(0.0, 0.0);
  s.bounds_max = Eigen::Vector2d(10.0, 10.0);
  detail::addBorderWalls(s, 1.0);
  s.objects.push_back(
      detail::sceneObjectFrom(smallTableInfo(), "small_table", detail::planarPose(9.0, 5.0, 0.0, 0.0), dir));
  s.objects.push_back(
      detail::sceneObjectFrom(stickInfo(), "stick", detail::planarPose(9.0, 5.0, 0.65, -kPi / 2), dir));
  s.objects.push_back(detail::sceneObjectFrom(targetCubeInfo(), "target_cube",
                                              detail::planarPose(2.0, 8.0, 0.65, 0.0), dir));
  s.obstacles.push_back(detail::boxObstacle("cube_pedestal", {2.0, 8.0, 0.3}, {0.3, 0.3, 0.6}));
  if (scenario == 2) {
    s.obstacles.push_back(detail::boxObstacle("box_1", {5.0, 4.0, 0.5}, {1.0, 1.0, 1.0}));
    s.obstacles.push_back(detail::boxObstacle("box_2", {6.5, 6.2, 0.5}, {1.0, 1.0, 1.0}));
  } else if (scenario == 3) {
    s.obstacles.push_back(detail::boxObstacle("long_box", {5.0, 5.0, 0.5}, {1.2, 7.0, 1.0}));
    s.obstacles.push_back(detail::boxObstacle("low_box", {7.0, 1.0, 0.5}, {1.2, 2.0, 1.0}));
  }
  s.start = detail::startRegion(1.0, 2.0, 4.0, 6.0, -kPi, kPi, {1.5, 5.0, 0.0});
  SceneTask t;
  t.name = "stick_to_cube";
  t.description = "Sec. IV-B: navigate to the stick, pick it up, navigate to the red cube and touch it with the "
                  "stick's tip (three stages on a changing VKC)";
  t.object = "stick";
  t.target = "target_cube";
  t.start = s.start;
  s.tasks.push_back(t);
  return s;
}

/// @brief The Sec. IV-C door room (Fig. 4e): turn the lever and push the door open.
///
/// Floor x in [0, 10], y in [-5, 5], walls 2.2 m high. An interior wall at x = 5 (x 4.95..5.05) spans the room
/// but for the door frame (|y| <= 0.65). Coordinates follow the authors' benchmark: the door centred on the
/// wall at (5, 0), its hinge at (5.025, 0.545) ("door at about (5, 0.55)"), opening away from the robot into
/// x > 5; the start region is the authors' x in [-2.5, -0.5], y in [-3, 3] relative to the door, except that
/// x stops at -0.8: at -0.5 the Husky's bumper (0.495 m ahead of base_link, 0.59 m at 45 deg) is inside the wall.
/// \verbatim
///  y=5  +---------------------+---------------------+
///       |   start region      |                     |
///       |   x 2.5..4.2        |                     |
///       |   y -3..3           D  door 1.1 m, hinge   |
///       |   yaw -pi/4..pi/4   D  at y = +0.545,      |
///       |                     |  opens to +x         |
///  y=-5 +---------------------+---------------------+
///      x=0                  x=5                    x=10
/// \endverbatim
/// @param models_dir the models folder; empty means modelsDirectory().
/// @return the scene "door_room" with one task "open_door" (goal door_hinge = 1.5 rad, the authors' target).
inline Scene doorRoomScene(const std::string& models_dir = "") {
  using detail::kPi;
  const std::string dir = models_dir.empty() ? modelsDirectory() : models_dir;  // looked up once
  Scene s;
  s.name = "door_room";
  s.description = "Sec. IV-C door room 10 x 10 m: the 1.1 m door in the wall at x = 5, robot starts 0.8-2.5 m "
                  "in front of it";
  s.bounds_min = Eigen::Vector2d(0.0, -5.0);
  s.bounds_max = Eigen::Vector2d(10.0, 5.0);
  detail::addBorderWalls(s, 2.2);
  s.obstacles.push_back(detail::boxObstacle("wall_door_south", {5.0, -2.825, 1.1}, {0.1, 4.35, 2.2}));
  s.obstacles.push_back(detail::boxObstacle("wall_door_north", {5.0, 2.825, 1.1}, {0.1, 4.35, 2.2}));
  s.objects.push_back(detail::sceneObjectFrom(doorInfo(), "door", detail::planarPose(5.0, 0.0, 0.0, 0.0), dir));
  s.start = detail::startRegion(2.5, 4.2, -3.0, 3.0, -kPi / 4, kPi / 4, {3.5, 0.0, 0.0});
  SceneTask t;
  t.name = "open_door";
  t.description = "Sec. IV-C task 1: turn the door's lever and push the door open (two revolute joints); the one "
                  "goal is the door angle";
  t.object = "door";
  t.joint_goals = {{"door_hinge", 1.5}};
  t.start = s.start;
  s.tasks.push_back(t);
  return s;
}

/// @brief The Sec. IV-C drawer room (Fig. 4m): pull the drawer open.
///
/// Floor x in [-1.5, 5.1], y in [-1.5, 6.5], walls 2.2 m high. The drawer cabinet stands against the east wall
/// with its front at x = 4, centred on y = 2.5, facing -x (yaw pi), the drawer centred at 0.9 m: the authors'
/// "drawer at (4, 2.5, height 0.9) facing -x". Two tables, as 1.0 x 1.2 x 0.75 box obstacles at (3.4, 0.8) and
/// (3.4, 4.2), flank the space in front of the drawer (a 2.2 m gap, y 1.4..3.6). Start region: the authors'
/// x in [0, 1], y in [0, 5], yaw in [-pi/4, pi/4].
/// \verbatim
///  y=6.5 +--------------------------------+
///        |  start          [table 4.2]  |C|
///        |  x 0..1         (gap)        |C| drawer cabinet, front at x = 4, drawer at y = 2.5
///        |  y 0..5         [table 0.8]  |C|
///  y=-1.5+--------------------------------+
///      x=-1.5                          x=5.1
/// \endverbatim
/// @param models_dir the models folder; empty means modelsDirectory().
/// @return the scene "drawer_room" with one task "open_drawer" (goal drawer_joint = 0.6 m, the authors' target).
inline Scene drawerRoomScene(const std::string& models_dir = "") {
  using detail::kPi;
  const std::string dir = models_dir.empty() ? modelsDirectory() : models_dir;  // looked up once
  Scene s;
  s.name = "drawer_room";
  s.description = "Sec. IV-C drawer room: a drawer at (4, 2.5, 0.9) facing -x between two tables";
  s.bounds_min = Eigen::Vector2d(-1.5, -1.5);
  s.bounds_max = Eigen::Vector2d(5.1, 6.5);
  detail::addBorderWalls(s, 2.2);
  s.objects.push_back(detail::sceneObjectFrom(drawerCabinetInfo(), "drawer_cabinet",
                                              detail::planarPose(4.0, 2.5, 0.0, kPi), dir));
  s.obstacles.push_back(detail::boxObstacle("table_south", {3.4, 0.8, 0.375}, {1.0, 1.2, 0.75}));
  s.obstacles.push_back(detail::boxObstacle("table_north", {3.4, 4.2, 0.375}, {1.0, 1.2, 0.75}));
  s.start = detail::startRegion(0.0, 1.0, 0.0, 5.0, -kPi / 4, kPi / 4, {0.5, 2.5, 0.0});
  SceneTask t;
  t.name = "open_drawer";
  t.description = "Sec. IV-C task 2: pull the drawer open (one prismatic joint); the one goal is the extension";
  t.object = "drawer_cabinet";
  t.joint_goals = {{"drawer_joint", 0.6}};
  t.start = s.start;
  s.tasks.push_back(t);
  return s;
}

/// @brief The Sec. IV-D household (Fig. 5a): six tasks in one confined two-room home.
///
/// Floor [0, 8.5] x [0, 6], outer walls 2.2 m high; an interior wall at x = 4.5 (x 4.45..4.55) with the narrow
/// door (clear opening 0.754 m = 1.1 x the robot's 0.6851 m width) centred at y = 3.0, opening east.
/// \verbatim
///  y=6 +-------------------------------+---------------------------------+
///      |[LD] low drawer (corner)       |                      [fridge]   |
///      |                               |                   (7.4, 5.25)   |
///      |       [coffee table]  start 1 |                  start 5        |
///      |        (2.2, 4.6)   x 3.4..3.8|                  x 6.6..7.6     |
///      | start 3                       D narrow door (4.5, 3)            |
///      |       [dining table]  start 2 D opens east                      |
///      |        (1.6, 2.85) x 3.0..3.6 |       [======= island =======]  |
///      |  start 6  [chair]             |start 4                          |
///      | [cabinet]                     |              [DW][counter]      |
///  y=0 +-------------------------------+---------------------------------+
///     x=0                            x=4.5                             x=8.5
/// \endverbatim
/// Objects (root poses; see catalogue.hpp for each root frame):
/// - coffee_table at (2.2, 4.6), top 1.0 x 0.5 at 0.45; target_cube (task 1's object) on it at (2.45, 4.6, 0.5),
///   toward the table's east end, within reach from the start side (the paper: an object sampled on the table,
///   "reachable by the robot"); at the table's centre the robot has to park with its bumper under the table
///   top to reach it;
/// - dining_table at (1.6, 2.85), top 1.4 x 0.9 at 0.75 (task 1 places the cube anywhere on it): 0.95 m from the
///   coffee table, leaving room in front of the cabinet for its start region;
/// - narrow_door at (4.5, 3.0), yaw 0, hinge at (4.52, 3.372);
/// - low_drawer_cabinet in the north-west corner at (0.30, 5.49), yaw -pi/2 (facing -y), drawer at 0.45 m;
/// - dishwasher against the south wall at (6.6, 0.62), yaw pi/2 (facing +y), at the west end of the counter,
///   its door starting OPEN (pi/2) and lying on y 0.62..1.34: with the island 1.28 m away the corridor beside
///   the open door is 0.56 m, narrower than the robot, so the robot stands west of the dishwasher (x < 6.3),
///   beside its open door, and pulls the rack out to its side (with a counter also west of the dishwasher no base
///   pose reaches the handle collision-free);
/// - fridge against the north wall at (7.4, 5.25), yaw -pi/2 (facing -y), hinge at (7.1, 5.25) on its west edge:
///   the door swings south-west into the open kitchen, its handle side facing west, toward the room, so there is
///   room to pull it (the paper: the baselines "perform well in the pulling action, likely due to the empty space
///   for the furniture doors to swing");
/// - cabinet against the south wall at (1.0, 0.62), yaw pi/2 (facing +y), hinge at (1.45, 0.62) on its east
///   edge, its 0.9 m door sweeping the quarter disc north-WEST of the hinge (closed it points west, open it
///   points north with its handle side facing east, toward the room); the chair at (2.2, 1.5) stands east of
///   the hinge, outside that sweep (so the door can open fully) but where the robot's base would stand to pull
///   the handle near the goal, so the robot must work around it (the paper: "the chair ... will block the
///   robot's movement"). The robot starts in front of the cabinet, west of the chair (from east of it, the way to
///   the closed handle leads through 0.63-0.75 m gaps beside the chair);
/// Obstacles: the walls, counter_east (x 6.92..7.8, y 0..0.62, 0.9 high), and the kitchen island x 5.6..7.6,
/// y 1.9..2.5, 0.9 high.
/// @param models_dir the models folder; empty means modelsDirectory().
/// @return the scene "household" with the tasks pick_place, open_narrow_door, open_low_drawer,
///   pull_dishwasher_rack, open_fridge, open_cabinet (the paper's order), each with its own start region.
inline Scene householdScene(const std::string& models_dir = "") {
  using detail::kPi;
  const std::string dir = models_dir.empty() ? modelsDirectory() : models_dir;  // looked up once
  using detail::planarPose;
  Scene s;
  s.name = "household";
  s.description = "Sec. IV-D household 8.5 x 6 m, two rooms joined by a narrow door, six tasks";
  s.bounds_min = Eigen::Vector2d(0.0, 0.0);
  s.bounds_max = Eigen::Vector2d(8.5, 6.0);
  detail::addBorderWalls(s, 2.2);
  // Interior wall at x = 4.5 around the narrow door's frame (|y - 3| <= 0.477).
  s.obstacles.push_back(detail::boxObstacle("wall_interior_south", {4.5, 1.2615, 1.1}, {0.1, 2.523, 2.2}));
  s.obstacles.push_back(detail::boxObstacle("wall_interior_north", {4.5, 4.7385, 1.1}, {0.1, 2.523, 2.2}));
  s.obstacles.push_back(detail::boxObstacle("counter_east", {7.36, 0.31, 0.45}, {0.88, 0.62, 0.9}));
  s.obstacles.push_back(detail::boxObstacle("kitchen_island", {6.6, 2.2, 0.45}, {2.0, 0.6, 0.9}));

  s.objects.push_back(detail::sceneObjectFrom(coffeeTableInfo(), "coffee_table", planarPose(2.2, 4.6, 0.0, 0.0),
                                              dir));
  s.objects.push_back(detail::sceneObjectFrom(targetCubeInfo(), "target_cube", planarPose(2.45, 4.6, 0.5, 0.0),
                                              dir));
  s.objects.push_back(detail::sceneObjectFrom(diningTableInfo(), "dining_table", planarPose(1.6, 2.85, 0.0, 0.0),
                                              dir));
  s.objects.push_back(detail::sceneObjectFrom(narrowDoorInfo(), "narrow_door", planarPose(4.5, 3.0, 0.0, 0.0),
                                              dir));
  s.objects.push_back(detail::sceneObjectFrom(lowDrawerCabinetInfo(), "low_drawer_cabinet",
                                              planarPose(0.30, 5.49, 0.0, -kPi / 2), dir));
  s.objects.push_back(detail::sceneObjectFrom(dishwasherInfo(), "dishwasher", planarPose(6.6, 0.62, 0.0, kPi / 2),
                                              dir));  // door open (the catalogue's initial value)
  s.objects.push_back(
      detail::sceneObjectFrom(fridgeInfo(), "fridge", planarPose(7.4, 5.25, 0.0, -kPi / 2), dir));
  s.objects.push_back(
      detail::sceneObjectFrom(cabinetInfo(), "cabinet", planarPose(1.0, 0.62, 0.0, kPi / 2), dir));
  s.objects.push_back(
      detail::sceneObjectFrom(chairInfo(), "chair", planarPose(2.2, 1.5, 0.0, kPi / 2), dir));

  auto task = [&](const char* name, const char* description, const char* object,
                  std::map<std::string, double> goals, const char* target, const StartRegion& start) {
    SceneTask t;
    t.name = name;
    t.description = description;
    t.object = object;
    t.joint_goals = std::move(goals);
    t.target = target;
    t.start = start;
    s.tasks.push_back(t);
  };
  task("pick_place",
       "Sec. IV-D task 1: pick the object on the coffee table (the cube; sample its position on the table top) and "
       "place it on the dining table",
       "target_cube", {}, "dining_table",
       detail::startRegion(3.4, 3.8, 3.9, 4.6, kPi - kPi / 4, kPi + kPi / 4, {3.6, 4.2, kPi}));
  task("open_narrow_door",
                         "Sec. IV-D task 2: push open the narrow door (1.1 x the robot's width) and pass through "
                         "to the kitchen",
                         "narrow_door", {{"narrow_door_hinge", 1.5}}, "",
                         detail::startRegion(3.0, 3.6, 2.6, 3.4, -kPi / 6, kPi / 6, {3.3, 3.0, 0.0}));
  task("open_low_drawer",
       "Sec. IV-D task 3: open the low drawer in the corner (a backward motion, but the handle is at 0.45 m)",
       "low_drawer_cabinet", {{"low_drawer_joint", 0.3}}, "",
       detail::startRegion(0.6, 1.1, 3.92, 4.3, kPi / 2 - kPi / 6, kPi / 2 + kPi / 6, {0.85, 4.1, kPi / 2}));
  task("pull_dishwasher_rack",
       "Sec. IV-D task 4: pull out the dishwasher's rack in a confined corridor; the open door keeps the robot to "
       "the side, so it manipulates sideways",
       "dishwasher", {{"dishwasher_rack_joint", 0.4}}, "",
       detail::startRegion(5.2, 5.6, 1.1, 1.4, -0.1, 0.1, {5.4, 1.25, 0.0}));
  task("open_fridge", "Sec. IV-D task 5: pull the refrigerator's door open", "fridge", {{"fridge_door_joint", 1.5}},
       "", detail::startRegion(6.6, 7.6, 3.7, 4.2, kPi / 2 - kPi / 6, kPi / 2 + kPi / 6, {7.1, 3.95, kPi / 2}));
  task("open_cabinet",
       "Sec. IV-D task 6: pull the cabinet's large door open; the chair blocks where the robot would stand",
       "cabinet", {{"cabinet_door_joint", 1.3}}, "",
       detail::startRegion(0.6, 1.35, 1.5, 1.75, -kPi / 2 - kPi / 6, -kPi / 2 + kPi / 6, {1.0, 1.62, -kPi / 2}));
  detail::sceneTaskByName(s, "open_narrow_door").base_goal = Eigen::Vector3d(5.6, 3.0, 0.0);
  s.start = s.tasks.front().start;
  return s;
}

}  // namespace vkc
