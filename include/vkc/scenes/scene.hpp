/// @file
/// @brief What a scene is: which objects stand where, which boxes are obstacles, where the robot starts and what
/// each task asks for. Scenes are files (scene_file.hpp: loadScene(); the paper's scenes are under `models/scenes/`).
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
#include <random>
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

/// @brief Where a movable object may stand when a scene is sampled (sampleObjectPoses()): its (x, y) within
/// `half_extent` of its pose, its yaw turned about its own z axis by an angle in [yaw_min, yaw_max].
struct PoseRegion {
  Eigen::Vector2d half_extent = Eigen::Vector2d::Zero(); ///< half sizes in world x, y (m)
  double yaw_min = 0.0;                                  ///< lowest turn (rad)
  double yaw_max = 0.0;                                  ///< highest turn (rad)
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
  /// Where sampleObjectPoses() may move it (a scene file's `pose_region`, e.g. the object "sampled on the table" of
  /// Sec. IV-D task 1); none: it stays at `pose`.
  std::optional<PoseRegion> pose_region;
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
  /// Named base regions of the task (a scene file's `regions`), for methods that need hand-given intermediate base
  /// poses: the paper's baselines sample their base poses from regions found by hand (Sec. IV-C, Fig. 4e/4m).
  /// The VKC planner never reads them.
  std::map<std::string, BaseRegion> regions;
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

/// @brief The scene with every object that has a PoseRegion moved to a pose drawn uniformly from it.
///
/// The same seed gives the same scene: trials of a task with a sampled object (Sec. IV-D task 1) compare methods on
/// equal scenes. Objects are drawn in their order, three numbers each (x, y, yaw offsets). Nothing is checked: a
/// region is the scene author's promise that every pose in it is free and on its support.
/// @param scene the scene.
/// @param seed seed of the std::mt19937.
/// @return the sampled scene (objects without a region, obstacles and tasks unchanged).
inline Scene sampleObjectPoses(const Scene& scene, unsigned int seed) {
  Scene out = scene;
  std::mt19937 rng(seed);
  for (SceneObject& o : out.objects) {
    if (!o.pose_region) continue;
    const PoseRegion& r = *o.pose_region;
    std::uniform_real_distribution<double> ux(-r.half_extent.x(), r.half_extent.x()),
        uy(-r.half_extent.y(), r.half_extent.y()), uyaw(r.yaw_min, r.yaw_max);
    const double dx = ux(rng), dy = uy(rng), dyaw = uyaw(rng);
    o.pose.translation() += Eigen::Vector3d(dx, dy, 0.0);
    o.pose.linear() = Eigen::AngleAxisd(dyaw, Eigen::Vector3d::UnitZ()).toRotationMatrix() * o.pose.linear();
  }
  return out;
}

namespace detail {

/// Pose at (x, y, z) rotated by yaw about z.
inline Eigen::Isometry3d planarPose(double x, double y, double z, double yaw) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  T.translation() = Eigen::Vector3d(x, y, z);
  return T;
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

}  // namespace detail

}  // namespace vkc
