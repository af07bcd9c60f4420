/// @file
/// @brief Load a URDF robot description into a vkc::Model (urdfdom parses it; vkc checks it first).
#pragma once

#include <urdf_parser/urdf_parser.h>

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "vkc/core/exceptions.hpp"
#include "vkc/io/detail/urdf_scan.hpp"
#include "vkc/io/stl.hpp"
#include "vkc/model/model.hpp"

namespace vkc {

/// @brief How parseUrdf() and loadUrdf() find meshes and fill in what URDF leaves open.
struct UrdfOptions {
  /// Package name -> folder, for `package://name/...` mesh URIs (looked up before `ROS_PACKAGE_PATH`).
  std::map<std::string, std::string> package_paths;
  /// Also search the folders of the `ROS_PACKAGE_PATH` environment variable for `package://` URIs.
  bool use_ros_package_path = true;
  /// Folder for relative mesh paths; empty means the URDF file's folder (loadUrdf()) or the current folder
  /// (parseUrdf()).
  std::string base_dir;
  /// false: a mesh that is missing, unreadable or in an unsupported format (anything but STL) is an error naming
  /// the link and the file. true: such a mesh is skipped and a UrdfWarning naming the link and the file is recorded
  /// in the UrdfLoadReport (pass one to the three-argument parseUrdf() or loadUrdf() to read it).
  bool skip_unsupported_meshes = false;
  /// false: a malformed `<collision>` or `<visual>` element (no `<geometry>`, no or several shapes, an unsupported
  /// shape, a missing required attribute such as a cylinder's `length` or a mesh's `filename`, or a size that is
  /// zero or negative) is an error naming the link, the element and what is missing. true: the element is skipped
  /// and a UrdfWarning is recorded in the UrdfLoadReport instead. Non-finite or malformed numbers stay errors.
  bool skip_malformed_geometry = false;
  /// Read `<visual>` elements (false: only `<collision>` geometry is kept; visual meshes are often COLLADA).
  bool load_visuals = true;
  /// Velocity limit given to movable joints without `<limit>` (continuous joints) or with `velocity="0"`
  /// (common in real files for "not specified"); infinity means unlimited. URDF requires the `velocity` and
  /// `effort` attributes on every `<limit>`; a negative velocity is an error.
  double default_velocity_limit = std::numeric_limits<double>::infinity();
};

/// @brief Deepest element nesting parseUrdf() and loadUrdf() accept (`<robot>` is depth 1; a URDF needs about 5).
///
/// Deeper documents are refused with vkc::InvalidArgument before any XML parser runs, because the parsers recurse
/// once per level and would overflow the stack.
inline constexpr int kUrdfMaxElementDepth = 100;

/// @brief Something parseUrdf() or loadUrdf() skipped or was told instead of refusing the file.
struct UrdfWarning {
  std::string link;     ///< the link concerned, or empty for a message about the whole document (urdfdom's)
  std::string element;  ///< what was skipped: "collision #i" or "visual #i" (document index within the link), or
                        ///< "urdfdom" for a message of urdfdom's parser
  std::string message;  ///< the complete message: source, link, element, what was expected and what was given
};

/// @brief What a URDF load skipped (see UrdfOptions::skip_unsupported_meshes and
/// UrdfOptions::skip_malformed_geometry) and what urdfdom warned about; vkc itself never prints.
struct UrdfLoadReport {
  /// One entry per skipped element or urdfdom message: first the elements the pre-scan skipped (malformed
  /// `<collision>`/`<visual>`), then urdfdom's messages, then what the conversion skipped (meshes that cannot be
  /// loaded, invalid sizes), each group in document order.
  std::vector<UrdfWarning> warnings;
};

namespace detail {

inline Eigen::Isometry3d toIsometry(const urdf::Pose& p) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::Quaterniond(p.rotation.w, p.rotation.x, p.rotation.y, p.rotation.z).normalized()
                   .toRotationMatrix();
  T.translation() = Eigen::Vector3d(p.position.x, p.position.y, p.position.z);
  return T;
}

struct MeshLoader {
  const UrdfOptions& options;
  std::filesystem::path base_dir;
  UrdfLoadReport& report;
  std::map<std::pair<std::string, std::string>, std::shared_ptr<const MeshData>> cache;

  /// Returns false when the mesh is skipped (skip_unsupported_meshes, recorded in the report), throws otherwise.
  bool load(const urdf::Mesh& mesh, const std::string& link, const std::string& element, const std::string& where,
            Shape& shape) {
    std::string why;
    const std::filesystem::path path =
        resolveMeshUri(mesh.filename, options.package_paths, options.use_ros_package_path, base_dir, why);
    std::string ext = path.extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
    if (why.empty()) why = fileProblem(path);
    if (why.empty() && ext != ".stl")
      why = cat("format '", ext, "' is not supported (vkc reads STL meshes only)");
    const Eigen::Vector3d scale(mesh.scale.x, mesh.scale.y, mesh.scale.z);
    if (why.empty()) {
      std::ostringstream key;
      key.precision(17);
      key << scale.transpose();
      auto& slot = cache[{path.string(), key.str()}];
      try {
        if (!slot) slot = loadStl(path.string(), scale);
        shape = Shape::fromMesh(slot, mesh.filename);
        return true;
      } catch (const std::exception& e) {
        why = e.what();
      }
    }
    const std::string message = cat(where, ": mesh '", mesh.filename, "': ", why);
    if (!options.skip_unsupported_meshes)
      throw RuntimeError(message + " (set UrdfOptions::skip_unsupported_meshes to skip such meshes)");
    report.warnings.push_back({link, element, "skipped " + message});
    return false;
  }
};

/// Convert urdfdom's collision or visual elements of one link; `doc_index[i]` is the document index of elements[i]
/// among the link's elements of that kind (they differ when the pre-scan skipped malformed ones).
template <typename UrdfGeometryElement>
void convertGeometry(const std::vector<std::shared_ptr<UrdfGeometryElement>>& elements,
                     const std::vector<int>& doc_index, const std::string& link, const std::string& where,
                     const char* kind, MeshLoader& meshes, std::vector<Geometry>& out) {
  // The pre-scan checked every element urdfdom reads; if urdfdom still dropped one, refuse rather than lose it.
  if (elements.size() != doc_index.size())
    throw InvalidArgument(cat(where, ": urdfdom read ", elements.size(), " <", kind, "> element(s), expected ",
                              doc_index.size(), " (an element was dropped by urdfdom)"));
  for (std::size_t i = 0; i < elements.size(); ++i) {
    const auto& e = elements[i];
    const std::string element = cat(kind, " #", doc_index[i]);
    const std::string here = cat(where, " ", element);
    if (!e || !e->geometry) throw InvalidArgument(cat(here, ": urdfdom returned no geometry for it"));
    Geometry g;
    g.name = e->name;
    g.origin = toIsometry(e->origin);
    try {
      switch (e->geometry->type) {
        case urdf::Geometry::BOX: {
          const auto& b = static_cast<const urdf::Box&>(*e->geometry);
          g.shape = Shape::box(b.dim.x, b.dim.y, b.dim.z);
          break;
        }
        case urdf::Geometry::CYLINDER: {
          const auto& c = static_cast<const urdf::Cylinder&>(*e->geometry);
          g.shape = Shape::cylinder(c.radius, c.length);
          break;
        }
        case urdf::Geometry::SPHERE: {
          g.shape = Shape::sphere(static_cast<const urdf::Sphere&>(*e->geometry).radius);
          break;
        }
        case urdf::Geometry::MESH: {
          if (!meshes.load(static_cast<const urdf::Mesh&>(*e->geometry), link, element, here, g.shape)) continue;
          break;
        }
        default:
          throw InvalidArgument("unknown geometry type");
      }
    } catch (const InvalidArgument& ex) {
      const std::string message = cat(here, ": ", ex.what());
      if (!meshes.options.skip_malformed_geometry)
        throw InvalidArgument(message + " (set UrdfOptions::skip_malformed_geometry to skip such elements)");
      meshes.report.warnings.push_back({link, element, message});
      continue;
    }
    out.push_back(std::move(g));
  }
}

// urdfdom's model of the (rewritten) URDF text; its warnings go into the report, a rejection throws with its
// messages.
inline urdf::ModelInterfaceSharedPtr parseWithUrdfdom(const std::string& xml, const UrdfScan& scan,
                                                      const std::string& source, UrdfLoadReport& report) {
  urdf::ModelInterfaceSharedPtr urdf_model;
  std::string urdfdom_messages;
  {
    ConsoleCapture capture;
    try {
      urdf_model = urdf::parseURDF(scan.rewritten_xml.empty() ? xml : scan.rewritten_xml);
    } catch (const std::exception& e) {
      urdfdom_messages = e.what();
    }
    if (!urdf_model && urdfdom_messages.empty()) urdfdom_messages = capture.messages();
    if (urdf_model && !capture.messages().empty())
      report.warnings.push_back({"", "urdfdom", cat(source, ": urdfdom warned: ", capture.messages())});
  }
  if (!urdf_model)
    throw InvalidArgument(cat(source, ": urdfdom rejected the robot description: ",
                              urdfdom_messages.empty() ? std::string("(no message)") : urdfdom_messages));
  return urdf_model;
}

// The LinkSpec of a URDF link: its collision geometry and (with UrdfOptions::load_visuals) its visual geometry.
inline LinkSpec linkSpecFromUrdf(const urdf::ModelInterface& urdf_model, const std::string& name, const UrdfScan& scan,
                                 const UrdfOptions& options, const std::string& source, MeshLoader& meshes) {
  const urdf::LinkConstSharedPtr l = urdf_model.getLink(name);
  check(l != nullptr, source, ": link '", name, "' vanished in urdfdom");
  LinkSpec spec;
  spec.name = name;
  const std::string where = cat(source, ": link '", name, "'");
  std::vector<urdf::CollisionSharedPtr> col = l->collision_array;
  if (col.empty() && l->collision) col.push_back(l->collision);
  convertGeometry(col, scan.collision_index.at(name), name, where, "collision", meshes, spec.collision);
  if (options.load_visuals) {
    std::vector<urdf::VisualSharedPtr> vis = l->visual_array;
    if (vis.empty() && l->visual) vis.push_back(l->visual);
    convertGeometry(vis, scan.visual_index.at(name), name, where, "visual", meshes, spec.visual);
  }
  return spec;
}

// The JointSpec of a URDF joint: type, frames, axis (URDF default x when not given) and the limits the text gives
// (velocity UrdfOptions::default_velocity_limit when it gives none).
inline JointSpec jointSpecFromUrdf(const urdf::ModelInterface& urdf_model, const std::string& name,
                                   const UrdfScan& scan, const UrdfOptions& options, const std::string& source) {
  const urdf::JointConstSharedPtr j = urdf_model.getJoint(name);
  check(j != nullptr, source, ": joint '", name, "' vanished in urdfdom");
  JointSpec spec;
  spec.name = name;
  spec.parent = j->parent_link_name;
  spec.child = j->child_link_name;
  spec.origin = toIsometry(j->parent_to_joint_origin_transform);
  spec.axis = Eigen::Vector3d(j->axis.x, j->axis.y, j->axis.z);
  switch (j->type) {
    case urdf::Joint::REVOLUTE: spec.type = JointType::Revolute; break;
    case urdf::Joint::CONTINUOUS: spec.type = JointType::Continuous; break;
    case urdf::Joint::PRISMATIC: spec.type = JointType::Prismatic; break;
    case urdf::Joint::FIXED: spec.type = JointType::Fixed; break;
    default:
      throw InvalidArgument(cat(source, ": joint '", name, "': unsupported joint type"));
  }
  // A fixed joint's axis is unused; a movable joint without <axis xyz> gets the URDF default x. A given axis is
  // kept as written (the Model normalizes it, robustly for any finite non-zero size).
  if (spec.type == JointType::Fixed || scan.has_axis.count(name) == 0) spec.axis = Eigen::Vector3d::UnitX();
  spec.limits.velocity = options.default_velocity_limit;
  if (j->limits) {
    if (spec.type == JointType::Revolute || spec.type == JointType::Prismatic) {
      spec.limits.lower = j->limits->lower;
      spec.limits.upper = j->limits->upper;
    }
    auto v = scan.has_velocity.find(name);
    if (v != scan.has_velocity.end() && v->second) spec.limits.velocity = j->limits->velocity;
    auto e = scan.has_effort.find(name);
    if (e != scan.has_effort.end() && e->second) spec.limits.effort = j->limits->effort;
  }
  return spec;
}

// Scan the text (our own checks, skipped elements), parse it with urdfdom, convert links and joints in document
// order, build the Model; errors name the source.
inline Model buildModelFromUrdf(const std::string& xml, const UrdfOptions& options, const std::string& source,
                                const std::filesystem::path& default_base, UrdfLoadReport& report) {
  report.warnings.clear();
  UrdfScanOptions scan_options;
  scan_options.max_depth = kUrdfMaxElementDepth;
  scan_options.skip_malformed_geometry = options.skip_malformed_geometry;
  const UrdfScan scan = scanUrdf(xml, source, scan_options);
  for (const UrdfScanSkip& s : scan.skipped) report.warnings.push_back({s.link, s.element, "skipped " + s.message});
  const urdf::ModelInterfaceSharedPtr urdf_model = parseWithUrdfdom(xml, scan, source, report);
  MeshLoader meshes{options, options.base_dir.empty() ? default_base : std::filesystem::path(options.base_dir),
                    report, {}};
  std::vector<LinkSpec> links;
  links.reserve(scan.links.size());
  for (const std::string& name : scan.links)
    links.push_back(linkSpecFromUrdf(*urdf_model, name, scan, options, source, meshes));
  std::vector<JointSpec> joints;
  joints.reserve(scan.joints.size());
  for (const std::string& name : scan.joints) joints.push_back(jointSpecFromUrdf(*urdf_model, name, scan, options, source));
  try {
    return Model(scan.robot_name, std::move(links), std::move(joints));
  } catch (const InvalidArgument& e) {
    throw InvalidArgument(cat(source, ": ", e.what()));
  }
}

}  // namespace detail

/// @brief Build a Model from URDF text.
///
/// Links and joints keep their document order wherever the tree allows it (the Model's topological order is a
/// depth-first preorder from the root with children in the document order of their joints). What is read:
/// joint origins, axes (normalized; a movable joint without `<axis>` gets the URDF default x), types,
/// position limits of revolute and prismatic joints, velocity limits (see UrdfOptions::default_velocity_limit)
/// and effort limits (infinity without `<limit>`); collision and visual geometry (box, cylinder, sphere, STL mesh).
/// Ignored: inertia, dynamics, safety controllers, calibration, materials, `<gazebo>` and `<transmission>`.
/// A continuous joint needs no `<limit>`; a fixed joint may carry any axis or none.
///
/// Refused with vkc::InvalidArgument (the message names the source and the offending link, joint or element,
/// and says what was expected and what was given): malformed XML, elements nested deeper than
/// kUrdfMaxElementDepth (checked before parsing), a missing `<robot>` element or a second top-level element, no
/// link, duplicate link or joint names, unknown parent or child links, a link with two parent joints, no root or
/// several roots, unknown joint types, floating and planar joints (unsupported), mimic joints (unsupported), a
/// revolute or prismatic joint without `<limit>`, lower > upper, a `<limit>` without effort or velocity, a negative
/// velocity or effort limit, an exactly zero axis on a movable joint (any finite non-zero axis is normalized, however
/// small or large its entries), NaN, infinite or malformed numbers, and a malformed `<collision>` or `<visual>`
/// element (or a warning, see UrdfOptions::skip_malformed_geometry). Mesh problems raise vkc::RuntimeError (or a
/// warning, see UrdfOptions::skip_unsupported_meshes). Nothing is printed: warnings go to the UrdfLoadReport.
/// @param xml the URDF document.
/// @param options package paths, mesh base folder and defaults.
/// @param[out] report cleared, then filled with one UrdfWarning per skipped element and per urdfdom message.
/// @return the model, named after the `<robot name>`.
inline Model parseUrdf(const std::string& xml, const UrdfOptions& options, UrdfLoadReport& report) {
  std::error_code ec;
  std::filesystem::path cwd = std::filesystem::current_path(ec);  // never throws; empty if the folder is gone
  if (ec) cwd.clear();
  return detail::buildModelFromUrdf(xml, options, "URDF string", cwd, report);
}

/// @brief Build a Model from URDF text, discarding the warnings (see the overload with a UrdfLoadReport).
///
/// Without a skip option in `options` a load either succeeds completely or throws, so nothing is lost; with
/// UrdfOptions::skip_unsupported_meshes or UrdfOptions::skip_malformed_geometry, pass a UrdfLoadReport to the
/// three-argument overload to learn what was skipped.
/// @param xml the URDF document.
/// @param options package paths, mesh base folder and defaults.
/// @return the model, named after the `<robot name>`.
inline Model parseUrdf(const std::string& xml, const UrdfOptions& options = {}) {
  UrdfLoadReport report;
  return parseUrdf(xml, options, report);
}

/// @brief Read a URDF file and build a Model from it (see parseUrdf() for what is read and refused).
/// @param path the URDF file; relative mesh paths are resolved against its folder unless
///   UrdfOptions::base_dir is set.
/// @param options package paths, mesh base folder and defaults.
/// @param[out] report cleared, then filled with one UrdfWarning per skipped element and per urdfdom message.
/// @return the model.
/// @throws vkc::RuntimeError naming the file if it does not exist, is a directory or another non-regular file, or
///   cannot be read; vkc::InvalidArgument for invalid content.
inline Model loadUrdf(const std::string& path, const UrdfOptions& options, UrdfLoadReport& report) {
  const std::string problem = detail::fileProblem(std::filesystem::path(path));
  if (!problem.empty())
    throw RuntimeError(detail::cat("URDF '", path, "': cannot open the file for reading: ", problem));
  std::ifstream file(path, std::ios::binary);
  if (!file) throw RuntimeError(detail::cat("URDF '", path, "': cannot open the file for reading"));
  std::ostringstream content;
  content << file.rdbuf();
  if (file.bad()) throw RuntimeError(detail::cat("URDF '", path, "': reading the file failed"));
  std::error_code ec;
  std::filesystem::path folder = std::filesystem::absolute(std::filesystem::path(path), ec);
  folder = ec ? std::filesystem::path(path).parent_path() : folder.parent_path();
  return detail::buildModelFromUrdf(content.str(), options, detail::cat("URDF '", path, "'"), folder, report);
}

/// @brief Read a URDF file and build a Model from it, discarding the warnings (see the overload with a
/// UrdfLoadReport, and parseUrdf()).
/// @param path the URDF file; relative mesh paths are resolved against its folder unless
///   UrdfOptions::base_dir is set.
/// @param options package paths, mesh base folder and defaults.
/// @return the model.
/// @throws vkc::RuntimeError naming the file if it does not exist, is a directory or another non-regular file, or
///   cannot be read; vkc::InvalidArgument for invalid content.
inline Model loadUrdf(const std::string& path, const UrdfOptions& options = {}) {
  UrdfLoadReport report;
  return loadUrdf(path, options, report);
}

}  // namespace vkc
