// Internals of vkc/io/urdf.hpp: a tinyxml pre-scan that checks what urdfdom would reject silently, reject with a
// vague message, or accept although vkc cannot use it; mesh path resolution; console_bridge capture.
#pragma once

#include <console_bridge/console.h>
#include <tinyxml.h>

#include <Eigen/Core>
#include <algorithm>
#include <cctype>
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

#include "vkc/core/detail/normalize.hpp"
#include "vkc/core/exceptions.hpp"

namespace vkc::detail {

/// A `<collision>` or `<visual>` element the pre-scan removed (UrdfOptions::skip_malformed_geometry).
struct UrdfScanSkip {
  std::string link;     ///< the link it belonged to
  std::string element;  ///< e.g. "collision #0" (document index among the link's elements of that kind)
  std::string message;  ///< the full message: source, link, element, what was expected and what was given
};

/// How the pre-scan treats what it finds.
struct UrdfScanOptions {
  int max_depth = 100;                   ///< deepest element nesting accepted (checked before any parser runs)
  bool skip_malformed_geometry = false;  ///< remove malformed <collision>/<visual> elements instead of throwing
};

/// What the pre-scan learns from the XML: names in document order and which attributes were given.
struct UrdfScan {
  std::string robot_name;
  std::vector<std::string> links;   ///< link names in document order
  std::vector<std::string> joints;  ///< joint names in document order
  std::map<std::string, bool> has_velocity;  ///< joint -> <limit velocity=...> given
  std::map<std::string, bool> has_effort;    ///< joint -> <limit effort=...> given
  std::set<std::string> has_axis;            ///< movable joints with <axis xyz=...> (the others get the default x)
  /// link -> document indices of its <collision> elements that urdfdom will read (all, unless some were skipped)
  std::map<std::string, std::vector<int>> collision_index;
  /// link -> document indices of its <visual> elements that urdfdom will read
  std::map<std::string, std::vector<int>> visual_index;
  std::vector<UrdfScanSkip> skipped;  ///< elements removed under skip_malformed_geometry, in document order
  /// The document to hand to urdfdom when elements were removed (empty: use the original text).
  std::string rewritten_xml;
};

/// 1-based line number of byte offset `pos` in `text` (for messages).
inline std::size_t lineOf(const std::string& text, std::size_t pos) {
  return 1 + static_cast<std::size_t>(std::count(text.begin(), text.begin() + std::min(pos, text.size()), '\n'));
}

/// Reject a document whose elements nest deeper than `max_depth`, by one linear pass over the text and before any
/// recursive parser (TinyXML here, urdfdom's parser later) sees it: both recurse once per nesting level and
/// overflow the stack on deep input. Comments, CDATA sections, `<!...>` declarations and quoted attribute values
/// are skipped as the parsers skip them; a processing instruction holding a '>' before its closing "?>", and a tag
/// name starting with ':' or DEL, are refused because the parsers disagree on them. Unterminated markup ends the scan
/// (the parser reports it).
inline void checkElementDepth(const std::string& xml, const std::string& source, int max_depth) {
  const std::size_t n = xml.size(), npos = std::string::npos;
  int depth = 0;
  std::size_t i = 0;
  while (i < n) {
    const std::size_t lt = xml.find('<', i);
    if (lt == npos || lt + 1 >= n) return;
    std::size_t end;
    if (xml.compare(lt, 4, "<!--") == 0) {
      end = xml.find("-->", lt + 4);
      if (end == npos) return;
      i = end + 3;
      continue;
    }
    if (xml.compare(lt, 9, "<![CDATA[") == 0) {
      end = xml.find("]]>", lt + 9);
      if (end == npos) return;
      i = end + 3;
      continue;
    }
    const char c = xml[lt + 1];
    if (c == '?') {
      end = xml.find('>', lt + 2);
      if (end == npos) return;
      if (xml[end - 1] != '?' && xml.find("?>", end) != npos)
        throw InvalidArgument(cat(source, ": processing instruction at line ", lineOf(xml, lt),
                                  " holds a '>' before its end '?>' (not supported: XML parsers disagree on where "
                                  "it ends)"));
      i = end + 1;
      continue;
    }
    if (c == '!' || c == '/') {
      end = xml.find('>', lt + 2);
      if (end == npos) return;
      if (c == '/' && depth > 0) --depth;
      i = end + 1;
      continue;
    }
    const unsigned char u = static_cast<unsigned char>(c);
    if (c == ':' || u == 0x7f)
      throw InvalidArgument(cat(source, ": element name starting with '", c == ':' ? ":" : "\\x7f", "' at line ",
                                lineOf(xml, lt), " (not supported: XML parsers disagree on whether it is an element)"));
    if (!((u >= 'a' && u <= 'z') || (u >= 'A' && u <= 'Z') || c == '_' || u >= 0x80)) {
      // No element for either parser (TinyXML: unknown markup up to the first '>'; tinyxml2: an error).
      end = xml.find('>', lt + 1);
      if (end == npos) return;
      i = end + 1;
      continue;
    }
    // A start tag: up to the '>' outside quoted attribute values.
    char quote = 0;
    std::size_t j = lt + 1;
    for (; j < n; ++j) {
      const char d = xml[j];
      if (quote) {
        if (d == quote) quote = 0;
      } else if (d == '"' || d == '\'') {
        quote = d;
      } else if (d == '>') {
        break;
      }
    }
    if (j >= n) return;
    if (xml[j - 1] != '/' && ++depth > max_depth) {
      std::size_t name_end = lt + 1;
      while (name_end < j && name_end - lt < 41 && !std::isspace(static_cast<unsigned char>(xml[name_end])) &&
             xml[name_end] != '/')
        ++name_end;
      throw InvalidArgument(cat(source, ": elements nest deeper than the limit of ", max_depth,
                                " levels (element <", xml.substr(lt + 1, name_end - lt - 1), "> at line ",
                                lineOf(xml, lt), " is at depth ", depth,
                                "); expected a shallow robot description (a URDF nests about 5 levels)"));
    }
    i = j + 1;
  }
}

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

/// Check every numeric attribute vkc or urdfdom reads on one element.
inline void checkElementNumbers(const TiXmlElement* e, const std::string& owner, const std::string& source) {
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
}

/// Check every numeric attribute vkc or urdfdom reads inside a <link> or <joint> element and its descendants.
/// Walks the subtree in document order without recursion (constant stack, any depth).
inline void checkNumbers(const TiXmlElement* root, const std::string& owner, const std::string& source) {
  const TiXmlElement* e = root;
  while (e) {
    checkElementNumbers(e, owner, source);
    if (const TiXmlElement* child = e->FirstChildElement()) {
      e = child;
      continue;
    }
    // No child: the next sibling of e or of its nearest ancestor below root that has one.
    while (e != root && !e->NextSiblingElement()) {
      const TiXmlNode* parent = e->Parent();
      e = parent ? parent->ToElement() : nullptr;
      if (!e) return;
    }
    if (e == root) return;
    e = e->NextSiblingElement();
  }
}

/// What is wrong with a <collision> or <visual> element, or "" if urdfdom reads it completely (exactly one
/// <geometry> holding exactly one box, cylinder, sphere or mesh with its required attributes). urdfdom itself drops
/// such an element with only a console message, so vkc checks it first.
inline std::string geometryProblem(const TiXmlElement* e) {
  const TiXmlElement* g = e->FirstChildElement("geometry");
  if (!g) return "has no <geometry> element (expected one holding a <box>, <cylinder>, <sphere> or <mesh>)";
  if (g->NextSiblingElement("geometry")) return "has more than one <geometry> element (expected exactly one)";
  const TiXmlElement* shape = g->FirstChildElement();
  if (!shape) return "<geometry> is empty (expected one <box>, <cylinder>, <sphere> or <mesh>)";
  if (const TiXmlElement* other = shape->NextSiblingElement())
    return cat("<geometry> holds more than one shape (<", shape->ValueStr(), "> and <", other->ValueStr(),
               ">; expected exactly one)");
  const std::string type = shape->ValueStr();
  auto missing = [&](const char* attribute, const char* expected) {
    return cat("<", type, "> has no ", attribute, " attribute (expected ", expected, ")");
  };
  if (type == "box") return shape->Attribute("size") ? "" : missing("size", "size=\"x y z\"");
  if (type == "sphere") return shape->Attribute("radius") ? "" : missing("radius", "radius=\"r\"");
  if (type == "cylinder") {
    if (!shape->Attribute("radius")) return missing("radius", "radius=\"r\" and length=\"l\"");
    if (!shape->Attribute("length")) return missing("length", "radius=\"r\" and length=\"l\"");
    return "";
  }
  if (type == "mesh") {
    const char* file = shape->Attribute("filename");
    if (!file) return missing("filename", "filename=\"path or package:// URI\"");
    if (!*file) return "<mesh> has an empty filename (expected a path or package:// URI)";
    return "";
  }
  return cat("<geometry> holds an unsupported shape <", type, "> (expected <box>, <cylinder>, <sphere> or <mesh>)");
}

inline std::vector<double> attributeNumbers(const TiXmlElement* e, const char* name) {
  std::vector<double> v;
  if (e && e->Attribute(name)) parseNumbers(e->Attribute(name), v);
  return v;
}

/// The pre-scan: throws vkc::InvalidArgument with a precise message for every problem it knows.
inline UrdfScan scanUrdf(const std::string& xml, const std::string& source, const UrdfScanOptions& options = {}) {
  checkElementDepth(xml, source, options.max_depth);
  TiXmlDocument doc;
  doc.Parse(xml.c_str());
  if (doc.Error())
    throw InvalidArgument(cat(source, ": malformed XML", doc.ErrorRow() > 0 ? cat(" at line ", doc.ErrorRow(), ", column ", doc.ErrorCol()) : std::string(),
                              ": ", doc.ErrorDesc()));
  TiXmlElement* robot = doc.RootElement();
  check(robot != nullptr, source, ": expected a <robot> element, got an empty document");
  check(robot->ValueStr() == "robot", source, ": expected the root element <robot>, got <", robot->ValueStr(), ">");
  if (const TiXmlElement* second = robot->NextSiblingElement())
    throw InvalidArgument(cat(source, ": a second top-level element <", second->ValueStr(), "> at line ",
                              second->Row(), " after <robot> (expected exactly one <robot> element and nothing else "
                              "at the top level)"));
  UrdfScan scan;
  scan.robot_name = robot->Attribute("name") ? robot->Attribute("name") : "";
  check(!scan.robot_name.empty(), source, ": <robot> has no name attribute");

  std::set<std::string> link_set;
  int k = 0;
  for (TiXmlElement* l = robot->FirstChildElement("link"); l; l = l->NextSiblingElement("link"), ++k) {
    const char* name = l->Attribute("name");
    check(name != nullptr && *name, source, ": link #", k, " (in document order) has no name attribute");
    check(link_set.insert(name).second, source, ": duplicate link name '", name, "' (link names must be unique)");
    scan.links.push_back(name);
    checkNumbers(l, cat("link '", name, "'"), source);
    for (const char* kind : {"collision", "visual"}) {
      std::vector<int>& kept = (kind[0] == 'c' ? scan.collision_index : scan.visual_index)[name];
      int index = 0;
      for (TiXmlElement* e = l->FirstChildElement(kind); e; ++index) {
        TiXmlElement* next = e->NextSiblingElement(kind);
        const std::string problem = geometryProblem(e);
        if (problem.empty()) {
          kept.push_back(index);
        } else {
          const std::string element = cat(kind, " #", index);
          const std::string message = cat(source, ": link '", name, "' ", element, " (line ", e->Row(), "): ", problem);
          if (!options.skip_malformed_geometry)
            throw InvalidArgument(message + " (set UrdfOptions::skip_malformed_geometry to skip such elements and "
                                            "record a warning in the UrdfLoadReport)");
          scan.skipped.push_back({name, element, message});
          l->RemoveChild(e);
        }
        e = next;
      }
    }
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
      if (!vel.empty()) check(vel[0] >= 0.0, who, ": velocity limit must be >= 0, got ", vel[0]);
      scan.has_velocity[name] = !vel.empty() && vel[0] > 0.0;
      const std::vector<double> eff = attributeNumbers(limit, "effort");
      if (!eff.empty()) check(eff[0] >= 0.0, who, ": effort limit must be >= 0, got ", eff[0]);
      scan.has_effort[name] = !eff.empty();
    }
    if (movable) {
      const TiXmlElement* axis = j->FirstChildElement("axis");
      if (axis && axis->Attribute("xyz")) {
        const std::vector<double> a = attributeNumbers(axis, "xyz");
        Eigen::Vector3d unit;
        check(a.size() == 3 && robustNormalize(Eigen::Vector3d(a[0], a[1], a[2]), unit), who, " (", type,
              "): axis has zero length (expected a non-zero 3-vector, got '", axis->Attribute("xyz"), "')");
        scan.has_axis.insert(name);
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
  if (!scan.skipped.empty()) {
    TiXmlPrinter printer;
    printer.SetStreamPrinting();
    doc.Accept(&printer);
    scan.rewritten_xml = printer.Str();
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
          std::error_code ec;  // never throw (e.g. a name too long for the file system): just not found here
          if (fs::exists(fs::path(dir) / pkg, ec)) return fs::path(dir) / pkg / rel;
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
