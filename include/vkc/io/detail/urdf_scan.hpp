// Internals of vkc/io/urdf.hpp: a tinyxml pre-scan that checks what urdfdom would reject silently, reject with a
// vague message, or accept although vkc cannot use it; mesh path resolution; console_bridge capture.
#pragma once

#include <console_bridge/console.h>
#include <tinyxml.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <locale>
#include <mutex>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "vkc/core/exceptions.hpp"

namespace vkc::detail {

/// What the pre-scan learns from the XML: names in document order and which attributes were given.
struct UrdfScan {
  std::string robot_name;
  std::vector<std::string> links;   ///< link names in document order
  std::vector<std::string> joints;  ///< joint names in document order
  std::map<std::string, bool> has_velocity;  ///< joint -> <limit velocity=...> given
  std::map<std::string, bool> has_effort;    ///< joint -> <limit effort=...> given
};

/// Parse whitespace-separated numbers; false if a token is not a number.
inline bool parseNumbers(const std::string& text, std::vector<double>& out) {
  out.clear();
  std::istringstream in(text);
  in.imbue(std::locale::classic());
  std::string token;
  while (in >> token) {
    std::istringstream t(token);
    t.imbue(std::locale::classic());
    double v;
    if (!(t >> v)) return false;
    char extra;
    if (t >> extra) return false;
    out.push_back(v);
  }
  return true;
}

/// Check every numeric attribute vkc or urdfdom reads inside a <link> or <joint> element.
inline void checkNumbers(const TiXmlElement* e, const std::string& owner, const std::string& source) {
  static const std::map<std::string, int> kNumeric = {
      {"xyz", 3},      {"rpy", 3},       {"size", 3},      {"scale", 3},     {"radius", 1},
      {"length", 1},   {"lower", 1},     {"upper", 1},     {"velocity", 1},  {"effort", 1},
      {"damping", 1},  {"friction", 1},  {"soft_lower_limit", 1},            {"soft_upper_limit", 1},
      {"k_position", 1}, {"k_velocity", 1}, {"rising", 1}, {"falling", 1},   {"multiplier", 1},
      {"offset", 1},   {"ixx", 1},       {"ixy", 1},       {"ixz", 1},       {"iyy", 1},
      {"iyz", 1},      {"izz", 1}};
  for (const TiXmlAttribute* a = e->FirstAttribute(); a; a = a->Next()) {
    std::string name = a->Name();
    if (name == "value" && e->ValueStr() != "mass") continue;
    int count = 1;
    if (name != "value") {
      auto it = kNumeric.find(name);
      if (it == kNumeric.end()) continue;
      count = it->second;
    }
    if (e->ValueStr() == "color" || e->ValueStr() == "texture") continue;
    std::vector<double> values;
    const std::string text = a->ValueStr();
    const std::string where = cat(source, ": ", owner, ": <", e->ValueStr(), " ", name, "=\"", text, "\">");
    check(parseNumbers(text, values), where, ": expected ", count == 3 ? "three finite numbers" : "a finite number",
          ", got text that is not a number");
    check(static_cast<int>(values.size()) == count, where, ": expected ", count, " number(s), got ", values.size());
    for (double v : values) check(std::isfinite(v), where, ": expected finite numbers, got ", v);
  }
  for (const TiXmlElement* c = e->FirstChildElement(); c; c = c->NextSiblingElement()) checkNumbers(c, owner, source);
}

inline std::vector<double> attributeNumbers(const TiXmlElement* e, const char* name) {
  std::vector<double> v;
  if (e && e->Attribute(name)) parseNumbers(e->Attribute(name), v);
  return v;
}

/// The pre-scan: throws vkc::InvalidArgument with a precise message for every problem it knows.
inline UrdfScan scanUrdf(const std::string& xml, const std::string& source) {
  TiXmlDocument doc;
  doc.Parse(xml.c_str());
  if (doc.Error())
    throw InvalidArgument(cat(source, ": malformed XML", doc.ErrorRow() > 0 ? cat(" at line ", doc.ErrorRow(), ", column ", doc.ErrorCol()) : std::string(),
                              ": ", doc.ErrorDesc()));
  const TiXmlElement* robot = doc.RootElement();
  check(robot != nullptr, source, ": expected a <robot> element, got an empty document");
  check(robot->ValueStr() == "robot", source, ": expected the root element <robot>, got <", robot->ValueStr(), ">");
  UrdfScan scan;
  scan.robot_name = robot->Attribute("name") ? robot->Attribute("name") : "";
  check(!scan.robot_name.empty(), source, ": <robot> has no name attribute");

  std::set<std::string> link_set;
  int k = 0;
  for (const TiXmlElement* l = robot->FirstChildElement("link"); l; l = l->NextSiblingElement("link"), ++k) {
    const char* name = l->Attribute("name");
    check(name != nullptr && *name, source, ": link #", k, " (in document order) has no name attribute");
    check(link_set.insert(name).second, source, ": duplicate link name '", name, "' (link names must be unique)");
    scan.links.push_back(name);
    checkNumbers(l, cat("link '", name, "'"), source);
  }
  check(!scan.links.empty(), source, ": robot '", scan.robot_name, "' has no <link> (expected at least one)");

  std::set<std::string> joint_set;
  std::map<std::string, std::string> parent_joint_of;  // child link -> joint
  k = 0;
  for (const TiXmlElement* j = robot->FirstChildElement("joint"); j; j = j->NextSiblingElement("joint"), ++k) {
    const char* name_c = j->Attribute("name");
    check(name_c != nullptr && *name_c, source, ": joint #", k, " (in document order) has no name attribute");
    const std::string name = name_c;
    check(joint_set.insert(name).second, source, ": duplicate joint name '", name, "' (joint names must be unique)");
    scan.joints.push_back(name);
    const std::string who = cat(source, ": joint '", name, "'");
    const char* type_c = j->Attribute("type");
    check(type_c != nullptr, who, " has no type attribute (expected revolute, continuous, prismatic or fixed)");
    const std::string type = type_c;
    if (type == "floating" || type == "planar")
      throw InvalidArgument(cat(who, ": joint type '", type,
                                "' is not supported (vkc supports revolute, continuous, prismatic and fixed joints; "
                                "model a mobile base as prismatic x, prismatic y and revolute yaw joints)"));
    check(type == "revolute" || type == "continuous" || type == "prismatic" || type == "fixed", who,
          ": unknown joint type '", type, "' (expected revolute, continuous, prismatic or fixed)");
    checkNumbers(j, cat("joint '", name, "'"), source);
    const TiXmlElement* parent = j->FirstChildElement("parent");
    const TiXmlElement* child = j->FirstChildElement("child");
    check(parent && parent->Attribute("link"), who, " has no <parent link=\"...\"/>");
    check(child && child->Attribute("link"), who, " has no <child link=\"...\"/>");
    const std::string p = parent->Attribute("link"), c = child->Attribute("link");
    check(link_set.count(p) != 0, who, ": parent link '", p, "' is not defined (no <link name=\"", p, "\">)");
    check(link_set.count(c) != 0, who, ": child link '", c, "' is not defined (no <link name=\"", c, "\">)");
    check(p != c, who, ": parent and child are the same link '", p, "'");
    auto dup = parent_joint_of.emplace(c, name);
    check(dup.second, source, ": link '", c, "' is the child of two joints: '", dup.first->second, "' and '", name,
          "' (a URDF must be a tree)");
    if (const TiXmlElement* mimic = j->FirstChildElement("mimic")) {
      const char* other = mimic->Attribute("joint");
      throw InvalidArgument(cat(who, ": mimic joints are not supported (it mimics '", other ? other : "?",
                                "'); replace it by an independent joint or a fixed joint"));
    }
    const TiXmlElement* limit = j->FirstChildElement("limit");
    const bool movable = type != "fixed";
    if (type == "revolute" || type == "prismatic") {
      check(limit != nullptr, who, " (", type, ") has no <limit> element (the URDF format requires one for ", type,
            " joints; use type=\"continuous\" for an unlimited revolute joint)");
      const std::vector<double> lo = attributeNumbers(limit, "lower"), hi = attributeNumbers(limit, "upper");
      const double l = lo.empty() ? 0.0 : lo[0], u = hi.empty() ? 0.0 : hi[0];
      check(l <= u, who, ": lower limit ", l, " is above upper limit ", u);
    }
    if (limit) {
      check(limit->Attribute("effort") != nullptr, who, ": <limit> has no effort attribute (the URDF format requires "
            "effort and velocity on every <limit>)");
      check(limit->Attribute("velocity") != nullptr, who, ": <limit> has no velocity attribute (the URDF format requires "
            "effort and velocity on every <limit>; write velocity=\"0\" for UrdfOptions::default_velocity_limit)");
      const std::vector<double> vel = attributeNumbers(limit, "velocity");
      if (movable && !vel.empty()) check(vel[0] >= 0.0, who, ": velocity limit must be >= 0, got ", vel[0]);
      scan.has_velocity[name] = !vel.empty() && vel[0] > 0.0;
      const std::vector<double> eff = attributeNumbers(limit, "effort");
      scan.has_effort[name] = !eff.empty();
    }
    if (movable) {
      const TiXmlElement* axis = j->FirstChildElement("axis");
      if (axis && axis->Attribute("xyz")) {
        const std::vector<double> a = attributeNumbers(axis, "xyz");
        check(a.size() == 3 && std::sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]) > 1e-9, who, " (", type,
              "): axis has zero length (expected a non-zero 3-vector, got '", axis->Attribute("xyz"), "')");
      }
    }
  }
  std::vector<std::string> roots;
  for (const std::string& l : scan.links)
    if (parent_joint_of.count(l) == 0) roots.push_back(l);
  check(!roots.empty(), source, ": no root link: every link is the child of a joint (the joints form a cycle)");
  if (roots.size() > 1) {
    std::string list;
    for (std::size_t i = 0; i < roots.size() && i < 5; ++i) list += (i ? ", '" : "'") + roots[i] + "'";
    if (roots.size() > 5) list += ", ...";
    throw InvalidArgument(cat(source, ": several root links (", roots.size(), "): ", list,
                              "; expected exactly one link that is no joint's child (the tree is disconnected)"));
  }
  return scan;
}

/// One lock for every vkc URDF parse: console_bridge's output handler is process-global.
inline std::mutex& consoleCaptureMutex() {
  static std::mutex m;
  return m;
}

/// Collects urdfdom's console_bridge messages while it parses, so that a failure can say what urdfdom said.
/// Holds consoleCaptureMutex() for its lifetime, so concurrent vkc::parseUrdf() calls do not mix messages.
class ConsoleCapture : public console_bridge::OutputHandler {
 public:
  ConsoleCapture() : lock_(consoleCaptureMutex()) { console_bridge::useOutputHandler(this); }
  ~ConsoleCapture() override { console_bridge::restorePreviousOutputHandler(); }
  ConsoleCapture(const ConsoleCapture&) = delete;
  ConsoleCapture& operator=(const ConsoleCapture&) = delete;
  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_WARN) messages_ += (messages_.empty() ? "" : "; ") + text;
  }
  const std::string& messages() const { return messages_; }

 private:
  std::lock_guard<std::mutex> lock_;
  std::string messages_;
};

/// Resolve a mesh URI (package://, file://, absolute or relative path). Returns an empty path with `why`
/// set if it cannot be resolved.
inline std::filesystem::path resolveMeshUri(const std::string& uri,
                                            const std::map<std::string, std::string>& package_paths,
                                            bool use_ros_package_path, const std::filesystem::path& base_dir,
                                            std::string& why) {
  namespace fs = std::filesystem;
  const std::string pkg_prefix = "package://", file_prefix = "file://";
  if (uri.compare(0, pkg_prefix.size(), pkg_prefix) == 0) {
    const std::string rest = uri.substr(pkg_prefix.size());
    const std::size_t slash = rest.find('/');
    const std::string pkg = rest.substr(0, slash);
    const std::string rel = slash == std::string::npos ? "" : rest.substr(slash + 1);
    auto it = package_paths.find(pkg);
    if (it != package_paths.end()) return fs::path(it->second) / rel;
    if (use_ros_package_path) {
      if (const char* env = std::getenv("ROS_PACKAGE_PATH")) {
        std::stringstream ss(env);
        std::string dir;
        while (std::getline(ss, dir, ':')) {
          if (dir.empty()) continue;
          if (fs::exists(fs::path(dir) / pkg)) return fs::path(dir) / pkg / rel;
          if (fs::path(dir).filename() == pkg) return fs::path(dir) / rel;
        }
      }
    }
    why = cat("package '", pkg, "' is unknown (give UrdfOptions::package_paths[\"", pkg,
              "\"] or set ROS_PACKAGE_PATH)");
    return {};
  }
  if (uri.compare(0, file_prefix.size(), file_prefix) == 0) return fs::path(uri.substr(file_prefix.size()));
  const std::size_t scheme = uri.find("://");
  if (scheme != std::string::npos) {
    why = cat("URI scheme '", uri.substr(0, scheme), "://' is not supported (expected package://, file:// or a path)");
    return {};
  }
  const fs::path p(uri);
  return p.is_absolute() ? p : base_dir / p;
}

}  // namespace vkc::detail
