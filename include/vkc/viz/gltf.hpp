/// @file
/// @brief glTF 2.0 export of a plan in 3D (one binary `.glb` file: the robot's and the objects' links, the static
/// obstacles, the base path and regions, and the motion as a glTF animation) and the offline HTML replay page.
///
/// The file's node hierarchy is flat: one root node turns the library's z-up world into glTF's y-up, and every link
/// (and obstacle, path, region) is a child of it whose translation and rotation are the link's **world pose**
/// (forwardKinematics()). A moving link gets one translation and one rotation channel, keyed at the waypoint times,
/// interpolated LINEAR (glTF: linear in translation, spherical linear in rotation), so that the pose at a waypoint
/// time is exactly the forward kinematics of that waypoint (to float precision) and both stages of a task, planned on
/// different models (the act stage on the VKC where the object is inverted), join in one animation. Every node
/// carries `extras.vkc_role` ("robot", "object", "obstacle", "path", "region") and, for links, `extras.vkc_link`.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "vkc/collision/collision_scene.hpp"
#include "vkc/core/exceptions.hpp"
#include "vkc/graph/vkc_state.hpp"
#include "vkc/kinematics/forward_kinematics.hpp"
#include "vkc/viz/detail/glb.hpp"
#include "vkc/viz/detail/gltf_mesh.hpp"

namespace vkc {

namespace detail {

// Write bytes to a file, creating its parent folders; `who` names the caller in the message.
inline void writeFileBytes(const std::string& path, const std::vector<std::uint8_t>& bytes, const char* who) {
  const std::filesystem::path p(path);
  std::error_code ec;
  if (p.has_parent_path()) std::filesystem::create_directories(p.parent_path(), ec);
  std::ofstream f(path, std::ios::binary);
  if (!f) throw RuntimeError(cat(who, ": cannot open '", path, "' for writing"));
  f.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
  if (!f) throw RuntimeError(cat(who, ": cannot write '", path, "'"));
}

}  // namespace detail

/// @brief What a node of an exported glTF file shows: selects its material and the replay page's toggles.
enum class GltfRole {
  Robot,     ///< a link of the robot (orange)
  Object,    ///< a link of a scene object (blue)
  Obstacle,  ///< a static obstacle (grey, translucent)
  Path,      ///< the base path (a red line)
  Region     ///< a start or goal region of the base (green, translucent)
};

/// @brief Name of a role as written in the file's `extras.vkc_role`.
/// @param role the role.
/// @return "robot", "object", "obstacle", "path" or "region".
inline const char* toString(GltfRole role) {
  switch (role) {
    case GltfRole::Robot: return "robot";
    case GltfRole::Object: return "object";
    case GltfRole::Obstacle: return "obstacle";
    case GltfRole::Path: return "path";
    case GltfRole::Region: return "region";
  }
  return "unknown";
}

/// @brief Options of the glTF export.
struct GltfOptions {
  int circle_segments = 32;    ///< segments around a cylinder, sphere or capsule (>= 8; more: rounder, larger file)
  bool visual_geometry = true; ///< export a link's visual geometry if it has any (else, and if false: its collision)
};

/// @brief A 3D scene with an animation, built node by node and written as one binary glTF 2.0 file (`.glb`).
///
/// Every animated node has one pose per entry of the time axis given to the constructor; a static node has one pose.
/// Usage: construct with the waypoint times, addVkcState() (or addLinks()) with the trajectory, addObstacles(),
/// addPath(), addRegion(), then write() or glb().
class GltfScene {
 public:
  /// @brief An empty scene whose animation is keyed at `times`.
  /// @param times the waypoint times (seconds, finite, strictly increasing, at least one).
  /// @param options the export options.
  /// @throws vkc::InvalidArgument naming the first bad time.
  explicit GltfScene(std::vector<double> times, GltfOptions options = {}) : times_(std::move(times)), opt_(options) {
    check(!times_.empty(), "GltfScene: expected at least one waypoint time, got none");
    for (std::size_t i = 0; i < times_.size(); ++i)
      check(std::isfinite(times_[i]), "GltfScene: waypoint time ", i, " is not finite (", times_[i], ")");
    for (std::size_t i = 1; i < times_.size(); ++i)  // (check() evaluates its message pieces even when it passes)
      check(times_[i] > times_[i - 1], "GltfScene: waypoint time ", i, " = ", times_[i], " is not after time ", i - 1,
            " = ", times_[i - 1], " (expected strictly increasing times)");
    check(opt_.circle_segments >= 8, "GltfOptions::circle_segments: expected >= 8, got ", opt_.circle_segments);
  }

  /// @brief Waypoint times 0, dt, 2 dt, ... for a trajectory of `waypoints` rows.
  /// @param waypoints number of waypoints (>= 1).
  /// @param seconds_per_waypoint time between waypoints (s, finite, > 0).
  /// @return the times.
  static std::vector<double> uniformTimes(int waypoints, double seconds_per_waypoint) {
    check(waypoints >= 1, "GltfScene::uniformTimes: expected at least one waypoint, got ", waypoints);
    check(std::isfinite(seconds_per_waypoint) && seconds_per_waypoint > 0.0,
          "GltfScene::uniformTimes: seconds_per_waypoint: expected a finite value > 0, got ", seconds_per_waypoint);
    std::vector<double> t(static_cast<std::size_t>(waypoints));
    for (int i = 0; i < waypoints; ++i) t[static_cast<std::size_t>(i)] = i * seconds_per_waypoint;
    return t;
  }

  /// @brief The waypoint times given to the constructor.
  /// @return the times (s).
  const std::vector<double>& times() const { return times_; }

  /// @brief Add one node: its shapes (in the node's frame) and its world pose, fixed or at every waypoint.
  /// @param name the node's name (for viewers; need not be unique).
  /// @param geometries the shapes, each placed by its origin in the node frame (may be empty: an empty node).
  /// @param role what it shows (material, toggles).
  /// @param poses world poses: one (a static node) or one per waypoint time (an animated node).
  /// @return the node's index among the scene's nodes (0 is the first added).
  /// @throws vkc::InvalidArgument if the pose count is neither 1 nor the number of times, or a pose is not finite.
  int addNode(const std::string& name, const std::vector<Geometry>& geometries, GltfRole role,
              const std::vector<Eigen::Isometry3d>& poses) {
    check(poses.size() == 1 || poses.size() == times_.size(), "GltfScene::addNode '", name, "': ", poses.size(),
          " poses, expected 1 (static) or ", times_.size(), " (one per waypoint time)");
    for (std::size_t i = 0; i < poses.size(); ++i)
      check(poses[i].matrix().allFinite(), "GltfScene::addNode '", name, "': pose ", i, " is not finite");
    NodeEntry node{name, role, {}, poses, {}, {}};
    for (const Geometry& g : geometries) {
      detail::GltfMeshData m = detail::gltfShapeMesh(g.shape, g.origin, opt_.circle_segments);
      if (!m.indices.empty()) node.meshes.push_back(std::move(m));
    }
    nodes_.push_back(std::move(node));
    return static_cast<int>(nodes_.size() - 1);
  }

  /// @brief Add links of a model moving along a trajectory: one node per link that has geometry, at the link's world
  /// pose at every waypoint (forwardKinematics()).
  /// @param model the model.
  /// @param trajectory waypoints x nq (one row per waypoint time), or one row for a model at rest.
  /// @param role the role of these links.
  /// @param links the links to add (empty: every link of the model that has geometry).
  /// @throws vkc::InvalidArgument if the trajectory's size does not fit, a value is not finite or a link is unknown.
  void addLinks(const Model& model, const Eigen::MatrixXd& trajectory, GltfRole role,
                const std::vector<std::string>& links = {}) {
    check(trajectory.cols() == model.nq(), "GltfScene::addLinks: the trajectory of model '", model.name(), "' has ",
          trajectory.cols(), " columns, expected nq = ", model.nq());
    check(trajectory.rows() == 1 || trajectory.rows() == static_cast<Eigen::Index>(times_.size()),
          "GltfScene::addLinks: the trajectory of model '", model.name(), "' has ", trajectory.rows(),
          " rows, expected 1 or ", times_.size(), " (one per waypoint time)");
    check(trajectory.allFinite(), "GltfScene::addLinks: the trajectory of model '", model.name(),
          "' holds a non-finite value");
    std::vector<int> chosen;
    for (const std::string& name : links) chosen.push_back(model.linkIndex(name));
    if (links.empty())
      for (int l = 0; l < model.nlinks(); ++l) chosen.push_back(l);
    std::vector<std::vector<Eigen::Isometry3d>> poses(chosen.size());
    Data data(model);
    for (Eigen::Index t = 0; t < trajectory.rows(); ++t) {
      forwardKinematics(model, data, trajectory.row(t).transpose());
      for (std::size_t k = 0; k < chosen.size(); ++k) poses[k].push_back(data.link_poses[chosen[k]]);
    }
    for (std::size_t k = 0; k < chosen.size(); ++k) {
      const LinkSpec& link = model.link(chosen[k]);
      const std::vector<Geometry>& g = opt_.visual_geometry && !link.visual.empty() ? link.visual : link.collision;
      if (g.empty() && links.empty()) continue;
      addNode(link.name, g, role, poses[k]);
      nodes_.back().link = link.name;
    }
  }

  /// @brief Add every link of a VKC state's model along a trajectory of that model: the links of its objects as
  /// GltfRole::Object, all others (the robot) as GltfRole::Robot.
  /// @param state the state (its model and objects).
  /// @param trajectory waypoints x state.model.nq(), e.g. from fullTrajectory().
  /// @throws vkc::InvalidArgument as addLinks().
  void addVkcState(const VkcState& state, const Eigen::MatrixXd& trajectory) {
    std::vector<std::string> robot, objects;
    std::map<std::string, bool> is_object;
    for (const VkcObject& o : state.objects)
      for (const std::string& l : o.links) is_object[l] = true;
    for (const LinkSpec& l : state.model.links()) {
      if (l.visual.empty() && l.collision.empty()) continue;
      (is_object.count(l.name) ? objects : robot).push_back(l.name);
    }
    if (!robot.empty()) addLinks(state.model, trajectory, GltfRole::Robot, robot);
    if (!objects.empty()) addLinks(state.model, trajectory, GltfRole::Object, objects);
  }

  /// @brief Add static obstacles (GltfRole::Obstacle), one node each.
  /// @param obstacles the obstacles (world poses, shapes).
  void addObstacles(const std::vector<StaticObstacle>& obstacles) {
    for (const StaticObstacle& o : obstacles) addNode(o.name, o.geometries, GltfRole::Obstacle, {o.pose});
  }

  /// @brief Add a polyline in the world (a glTF LINE_STRIP, GltfRole::Path), e.g. the base path.
  /// @param name the node's name.
  /// @param points world points (m; at least two, finite).
  /// @throws vkc::InvalidArgument if there are fewer than two points or one is not finite.
  void addPath(const std::string& name, const std::vector<Eigen::Vector3d>& points) {
    check(points.size() >= 2, "GltfScene::addPath '", name, "': expected at least 2 points, got ", points.size());
    NodeEntry node{name, GltfRole::Path, {}, {Eigen::Isometry3d::Identity()}, {}, {}};
    for (std::size_t i = 0; i < points.size(); ++i) {
      check(points[i].allFinite(), "GltfScene::addPath '", name, "': point ", i, " is not finite");
      node.line.push_back(points[i].cast<float>());
    }
    nodes_.push_back(std::move(node));
  }

  /// @brief Add a flat rectangle on the floor (GltfRole::Region), e.g. a task's start region.
  /// @param name the node's name.
  /// @param min lower (x, y) corner (m).
  /// @param max upper (x, y) corner (m; > min in both).
  /// @param z height of its top (m).
  /// @throws vkc::InvalidArgument if the corners are not finite or out of order.
  void addRegion(const std::string& name, const Eigen::Vector2d& min, const Eigen::Vector2d& max, double z = 0.005) {
    check(min.allFinite() && max.allFinite() && std::isfinite(z), "GltfScene::addRegion '", name,
          "': expected finite corners and height");
    check((max - min).minCoeff() > 0.0, "GltfScene::addRegion '", name, "': max (", max.transpose(),
          ") must exceed min (", min.transpose(), ") in x and y");
    const double thickness = 0.004;
    Geometry g;
    g.shape = Shape::box(max.x() - min.x(), max.y() - min.y(), thickness);
    Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
    pose.translation() << 0.5 * (min + max), z - 0.5 * thickness;
    addNode(name, {g}, GltfRole::Region, {pose});
  }

  /// @brief The title written into the file (`asset.extras.title`, the scene's name) and shown by the replay page.
  /// @param title the title.
  void setTitle(const std::string& title) { title_ = title; }

  /// @brief The binary glTF 2.0 file (GLB) of everything added.
  /// @return the file's bytes.
  std::vector<std::uint8_t> glb() const {
    detail::GltfBufferBuilder buffer;
    nlohmann::json doc;
    doc["asset"] = {{"version", "2.0"}, {"generator", "vkc (include/vkc/viz/gltf.hpp)"}};
    if (!title_.empty()) doc["asset"]["extras"] = {{"title", title_}};
    std::vector<int> material(5, -1);  // per role: its index among the materials used
    nlohmann::json used = nlohmann::json::array();
    for (const NodeEntry& n : nodes_) {
      int& m = material[static_cast<std::size_t>(n.role)];
      if (m < 0 && (!n.meshes.empty() || !n.line.empty())) {
        m = static_cast<int>(used.size());
        used.push_back(materials()[static_cast<std::size_t>(n.role)]);
      }
    }
    if (!used.empty()) doc["materials"] = used;
    nlohmann::json nodes = nlohmann::json::array(), meshes = nlohmann::json::array();
    // Node 0 turns z up (vkc) into y up (glTF): a rotation of -90 degrees about x.
    nodes.push_back({{"name", "world (z up)"}, {"rotation", {-M_SQRT1_2, 0.0, 0.0, M_SQRT1_2}},
                     {"children", nlohmann::json::array()}});
    nlohmann::json channels = nlohmann::json::array(), samplers = nlohmann::json::array();
    int time_accessor = -1;
    for (const NodeEntry& n : nodes_) {
      nlohmann::json node = {{"name", n.name}, {"extras", {{"vkc_role", toString(n.role)}}}};
      if (!n.link.empty()) node["extras"]["vkc_link"] = n.link;
      const int mesh = addMesh(n, material[static_cast<std::size_t>(n.role)], buffer, meshes);
      if (mesh >= 0) node["mesh"] = mesh;
      const std::vector<Eigen::Quaterniond> q = continuousQuaternions(n.poses);
      setPose(node, n.poses.front().translation(), q.front());
      const int index = static_cast<int>(nodes.size());
      if (n.poses.size() > 1 && moves(n.poses)) {
        if (time_accessor < 0) time_accessor = buffer.addFloats(floats(times_), 1, 0);
        std::vector<float> tr, rot;
        for (std::size_t i = 0; i < n.poses.size(); ++i) {
          for (int k = 0; k < 3; ++k) tr.push_back(static_cast<float>(n.poses[i].translation()[k]));
          const Eigen::Vector4f c = q[i].coeffs().cast<float>().normalized();  // x, y, z, w as glTF
          rot.insert(rot.end(), c.data(), c.data() + 4);
        }
        auto channel = [&](const char* path, const std::vector<float>& values, int dim) {
          samplers.push_back({{"input", time_accessor},
                              {"output", buffer.addFloats(values, dim, 0)},
                              {"interpolation", "LINEAR"}});
          channels.push_back({{"sampler", samplers.size() - 1}, {"target", {{"node", index}, {"path", path}}}});
        };
        channel("translation", tr, 3);
        channel("rotation", rot, 4);
      }
      nodes[0]["children"].push_back(index);
      nodes.push_back(node);
    }
    if (nodes[0]["children"].empty()) nodes[0].erase("children");
    doc["nodes"] = nodes;
    if (!meshes.empty()) doc["meshes"] = meshes;
    if (!channels.empty())
      doc["animations"] = nlohmann::json::array({{{"name", "plan"}, {"channels", channels}, {"samplers", samplers}}});
    nlohmann::json scene = {{"name", title_.empty() ? "vkc plan" : title_}, {"nodes", {0}}};
    scene["extras"] = {{"vkc", {{"waypoint_times", times_}}}};
    doc["scenes"] = nlohmann::json::array({scene});
    doc["scene"] = 0;
    if (!buffer.views().empty()) doc["bufferViews"] = buffer.views();
    if (!buffer.accessors().empty()) doc["accessors"] = buffer.accessors();
    return detail::makeGlb(doc, buffer.bytes());
  }

  /// @brief Write glb() to a file (parent folders created).
  /// @param path the file (by convention ending in `.glb`).
  /// @throws vkc::RuntimeError if it cannot be written.
  void write(const std::string& path) const { detail::writeFileBytes(path, glb(), "GltfScene::write"); }

 private:
  struct NodeEntry {
    std::string name;
    GltfRole role;
    std::vector<detail::GltfMeshData> meshes;  // one glTF primitive each
    std::vector<Eigen::Isometry3d> poses;      // 1 or one per time
    std::vector<Eigen::Vector3f> line;         // a path's points (then no meshes)
    std::string link;                          // the model link it shows, if any
  };

  static std::vector<float> floats(const std::vector<double>& v) { return {v.begin(), v.end()}; }

  static bool moves(const std::vector<Eigen::Isometry3d>& poses) {
    for (const Eigen::Isometry3d& p : poses)
      if (!p.isApprox(poses.front(), 1e-12)) return true;
    return false;
  }

  // The rotations as unit quaternions, each in the hemisphere of the one before, so that glTF's LINEAR (slerp between
  // the stored quaternions, without choosing the shorter arc) turns the short way.
  static std::vector<Eigen::Quaterniond> continuousQuaternions(const std::vector<Eigen::Isometry3d>& poses) {
    std::vector<Eigen::Quaterniond> q;
    for (const Eigen::Isometry3d& p : poses) {
      Eigen::Quaterniond r(p.linear());
      r.normalize();
      if (!q.empty() && q.back().dot(r) < 0.0) r.coeffs() *= -1.0;
      q.push_back(r);
    }
    return q;
  }

  static void setPose(nlohmann::json& node, const Eigen::Vector3d& t, const Eigen::Quaterniond& q) {
    if (!t.isZero(0.0)) node["translation"] = {t.x(), t.y(), t.z()};
    if (!q.isApprox(Eigen::Quaterniond::Identity(), 0.0)) node["rotation"] = {q.x(), q.y(), q.z(), q.w()};
  }

  static nlohmann::json materials() {
    nlohmann::json out = nlohmann::json::array();
    const std::vector<std::vector<double>> colours = {{0.88, 0.48, 0.10, 1.0},   // robot
                                  {0.24, 0.49, 0.79, 1.0},   // object
                                  {0.60, 0.60, 0.60, 0.35},  // obstacle
                                  {0.84, 0.15, 0.16, 1.0},   // path
                                  {0.17, 0.63, 0.17, 0.20}}; // region
    for (int r = 0; r < 5; ++r) {
      nlohmann::json m = {{"name", toString(static_cast<GltfRole>(r))},
                          {"pbrMetallicRoughness",
                           {{"baseColorFactor", colours[r]}, {"metallicFactor", 0.0}, {"roughnessFactor", 0.7}}}};
      if (colours[r][3] < 1.0) m["alphaMode"] = "BLEND";
      if (r == static_cast<int>(GltfRole::Region)) m["doubleSided"] = true;
      out.push_back(m);
    }
    return out;
  }

  // The node's mesh (its shapes, or its polyline; material: an index into the file's materials) into `meshes`;
  // returns its index, or -1 if it has none.
  static int addMesh(const NodeEntry& n, int material, detail::GltfBufferBuilder& buffer, nlohmann::json& meshes) {
    nlohmann::json primitives = nlohmann::json::array();
    auto flat = [](const std::vector<Eigen::Vector3f>& v) {
      std::vector<float> out;
      for (const Eigen::Vector3f& p : v) out.insert(out.end(), p.data(), p.data() + 3);
      return out;
    };
    if (!n.line.empty()) {
      primitives.push_back(
          {{"attributes", {{"POSITION", buffer.addFloats(flat(n.line), 3, detail::kGltfArrayBuffer)}}},
           {"mode", 3},  // LINE_STRIP
           {"material", material}});
    }
    for (const detail::GltfMeshData& m : n.meshes) {
      const int position = buffer.addFloats(flat(m.positions), 3, detail::kGltfArrayBuffer);
      const int normal = buffer.addFloats(flat(m.normals), 3, detail::kGltfArrayBuffer);
      primitives.push_back({{"attributes", {{"POSITION", position}, {"NORMAL", normal}}},
                            {"indices", buffer.addIndices(m.indices)},
                            {"material", material}});
    }
    if (primitives.empty()) return -1;
    meshes.push_back({{"name", n.name}, {"primitives", primitives}});
    return static_cast<int>(meshes.size() - 1);
  }

 private:
  std::vector<double> times_;
  GltfOptions opt_;
  std::vector<NodeEntry> nodes_;
  std::string title_;
};

/// @brief A trajectory of a whole model from some of its joints' columns: every other joint keeps its value in
/// `q_default`. E.g. a task's joined trajectory (TaskPlanResult::trajectory, in the robot's and the objects' own joint
/// names) on the scene's VkcState model, for GltfScene::addVkcState().
/// @param model the model.
/// @param q_default the values of the joints not in `names` (size nq).
/// @param names the joints of the columns of `trajectory` (movable joints of `model`).
/// @param trajectory waypoints x names.size().
/// @return waypoints x model.nq().
/// @throws vkc::InvalidArgument naming an unknown or fixed joint, or a size that does not fit.
inline Eigen::MatrixXd fullTrajectory(const Model& model, const Eigen::VectorXd& q_default,
                                      const std::vector<std::string>& names, const Eigen::MatrixXd& trajectory) {
  check(q_default.size() == model.nq(), "fullTrajectory: q_default has size ", q_default.size(), ", expected nq = ",
        model.nq(), " of model '", model.name(), "'");
  check(trajectory.cols() == static_cast<Eigen::Index>(names.size()), "fullTrajectory: the trajectory has ",
        trajectory.cols(), " columns, expected one per name (", names.size(), ")");
  Eigen::MatrixXd out = q_default.transpose().replicate(trajectory.rows(), 1);
  for (std::size_t c = 0; c < names.size(); ++c)
    out.col(model.qIndex(names[c])) = trajectory.col(static_cast<Eigen::Index>(c));
  return out;
}

/// @brief Where the replay page's template is (`replay_template.html`, three.js inlined; made by `npm ci && npm run
/// build` in `tools/replay/`, which the setup script `scripts/vkc.sh` runs).
///
/// Looked up, first found wins: the environment variable `VKC_REPLAY_TEMPLATE`; the compile definition
/// `VKC_REPLAY_TEMPLATE` (a string literal); next to this header, installed (`<prefix>/share/vkc/replay/`) or in the
/// source tree (`tools/replay/build/`).
/// @return the path of the template, or "" if none exists.
inline std::string replayTemplatePath() {
  namespace fs = std::filesystem;
  std::error_code ec;
  auto exists = [&ec](const fs::path& p) { return !p.empty() && fs::is_regular_file(p, ec); };
  if (const char* env = std::getenv("VKC_REPLAY_TEMPLATE"); env != nullptr && env[0] != '\0')
    return exists(env) ? std::string(env) : std::string();
#ifdef VKC_REPLAY_TEMPLATE
  if (exists(VKC_REPLAY_TEMPLATE)) return VKC_REPLAY_TEMPLATE;
#endif
  const fs::path header(__FILE__);  // <root>/include/vkc/viz/gltf.hpp
  if (header.is_absolute()) {
    const fs::path root = header.parent_path().parent_path().parent_path().parent_path();
    for (const fs::path& p : {root / "share" / "vkc" / "replay" / "replay_template.html",
                              root / "tools" / "replay" / "build" / "replay_template.html"})
      if (exists(p)) return p.lexically_normal().string();
  }
  return "";
}

/// @brief Write the offline replay page of a glTF file: the template (replayTemplatePath()) with the file inlined
/// (base64) and the title, one self-contained HTML file that opens from disk (file://) with no server and no network:
/// play/pause, a time slider, an orbit camera (drag, scroll), toggles for the obstacles and the path.
/// @param html_path the page to write (parent folders created).
/// @param glb the glTF file's bytes (GltfScene::glb()).
/// @param title the page's title (plain text; escaped here).
/// @param template_path the template; empty: replayTemplatePath().
/// @throws vkc::RuntimeError if no template is found or a file cannot be read or written; vkc::InvalidArgument if
/// the template lacks its placeholders or `glb` is empty.
inline void writeReplayHtml(const std::string& html_path, const std::vector<std::uint8_t>& glb,
                            const std::string& title, const std::string& template_path = "") {
  check(!glb.empty(), "writeReplayHtml '", html_path, "': the glTF data is empty");
  const std::string tpl_path = template_path.empty() ? replayTemplatePath() : template_path;
  if (tpl_path.empty())
    throw RuntimeError(
        "writeReplayHtml: no replay template found (replay_template.html): run `npm ci && npm run build` in "
        "tools/replay (scripts/vkc.sh demo and test do), or set VKC_REPLAY_TEMPLATE to the file");
  std::ifstream in(tpl_path, std::ios::binary);
  if (!in) throw RuntimeError("writeReplayHtml: cannot read the template '" + tpl_path + "'");
  std::string page((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::string escaped;
  for (char c : title) {
    switch (c) {
      case '&': escaped += "&amp;"; break;
      case '<': escaped += "&lt;"; break;
      case '>': escaped += "&gt;"; break;
      case '"': escaped += "&quot;"; break;
      case '@': escaped += "&#64;"; break;  // no placeholder can be formed
      default: escaped += c;
    }
  }
  const std::string glb_key = "@@VKC_GLB_BASE64@@", title_key = "@@VKC_TITLE@@";
  const std::size_t at = page.find(glb_key);
  check(at != std::string::npos && page.find(glb_key, at + 1) == std::string::npos, "writeReplayHtml: template '",
        tpl_path, "' must hold ", glb_key, " exactly once");
  page.replace(at, glb_key.size(), detail::base64(glb));
  std::size_t titles = 0;
  for (std::size_t p = page.find(title_key); p != std::string::npos; p = page.find(title_key, p + escaped.size())) {
    page.replace(p, title_key.size(), escaped);
    ++titles;
  }
  check(titles > 0, "writeReplayHtml: template '", tpl_path, "' holds no ", title_key);
  detail::writeFileBytes(html_path, std::vector<std::uint8_t>(page.begin(), page.end()), "writeReplayHtml");
}

}  // namespace vkc
