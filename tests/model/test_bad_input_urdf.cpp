// Bad URDF and STL input (issue #16, defects D1-D7 and D12): every case is refused with the right exception type and
// a message naming the offending item, or loads with the right values; nothing crashes, nothing is dropped silently.
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <random>
#include <string>

#include "vkc/core/detail/normalize.hpp"
#include "vkc/io/stl.hpp"
#include "vkc/io/urdf.hpp"
#include "urdf_test_helpers.hpp"

using Catch::Contains;
namespace fs = std::filesystem;
using vkc_test::robot;
using vkc_test::TempDir;

namespace {

const std::string kBad = std::string(VKC_TEST_DATA_DIR) + "/bad_input/";

vkc::JointSpec spec(const std::string& name, vkc::JointType type, const std::string& parent,
                    const std::string& child) {
  vkc::JointSpec j;
  j.name = name;
  j.type = type;
  j.parent = parent;
  j.child = child;
  return j;
}

std::string twoLinks(const std::string& joint_extra,
                     const std::string& limit = "<limit lower=\"-1\" upper=\"1\" effort=\"1\" velocity=\"1\"/>",
                     const std::string& type = "revolute") {
  return robot("<link name=\"a\"/><link name=\"b\"/><joint name=\"j\" type=\"" + type +
               "\"><parent link=\"a\"/><child link=\"b\"/>" + joint_extra + limit + "</joint>");
}

// `depth` nested <e> elements (open tags, then close tags).
std::string nested(int depth) {
  std::string s;
  s.reserve(static_cast<std::size_t>(depth) * 7);
  for (int i = 0; i < depth; ++i) s += "<e>";
  for (int i = 0; i < depth; ++i) s += "</e>";
  return s;
}

// Matches an exception whose what() satisfies a string matcher (Catch2 v2's Message() only compares equality).
template <typename StringMatcher>
struct WhatMatcher : Catch::MatcherBase<std::exception> {
  StringMatcher m;
  explicit WhatMatcher(StringMatcher matcher) : m(std::move(matcher)) {}
  bool match(const std::exception& e) const override { return m.match(std::string(e.what())); }
  std::string describe() const override { return "what() " + m.describe(); }
};
template <typename StringMatcher>
WhatMatcher<StringMatcher> what(StringMatcher m) {
  return WhatMatcher<StringMatcher>(std::move(m));
}


}  // namespace

TEST_CASE("bad input D1: a URDF with a joint builds without forming out-of-range elements", "[urdf][bad_input]") {
  // Under UBSan (VKC_SANITIZE=ON) the old build() reported a pointer overflow here (joints[-1], links[-1]).
  const vkc::Model m = vkc::loadUrdf(kBad + "ub_model_build_negative_index.urdf");
  REQUIRE(m.nlinks() == 2);
  REQUIRE(m.njoints() == 1);
  REQUIRE(m.nq() == 0);
  REQUIRE(m.link(1).name == "b");
  REQUIRE(m.joint(0).type == vkc::JointType::Fixed);
  // The messages that used those elements still name both items when the check fails.
  using vkc::JointSpec;
  using vkc::LinkSpec;
  JointSpec j1 = spec("j1", vkc::JointType::Fixed, "a", "c");
  JointSpec j2 = spec("j2", vkc::JointType::Fixed, "b", "c");
  std::vector<LinkSpec> abc{{"a", {}, {}}, {"b", {}, {}}, {"c", {}, {}}};
  REQUIRE_THROWS_MATCHES(vkc::Model("m", abc, {j1, j2}), vkc::InvalidArgument,
                         Catch::Matchers::Message("link 'c' has two parent joints: 'j1' and 'j2'"));
  REQUIRE_THROWS_MATCHES(vkc::Model("m", abc, {j1}), vkc::InvalidArgument,
                         Catch::Matchers::Message("model 'm': several root links ('a' and 'b'); expected exactly one "
                                                  "link without a parent joint"));
}

TEST_CASE("bad input D2: 10,000 elements nested inside <link> are refused, not a stack overflow", "[urdf][bad_input]") {
  const std::string xml = robot("<link name=\"a\">" + nested(10000) + "</link>");
  REQUIRE_THROWS_MATCHES(vkc::parseUrdf(xml), vkc::InvalidArgument,
                         Catch::Matchers::Message(
                             "URDF string: elements nest deeper than the limit of 100 levels (element <e> at line 1 "
                             "is at depth 101); expected a shallow robot description (a URDF nests about 5 levels)"));
  // The number check walks any depth without recursion: a bad number 3,000 levels down is found and named.
  std::string deep = "<link name=\"a\">";
  for (int i = 0; i < 3000; ++i) deep += "<e>";
  deep += "<origin xyz=\"0 nan 0\"/>";
  for (int i = 0; i < 3000; ++i) deep += "</e>";
  deep += "<sibling rpy=\"1 2\"/></link>";
  TiXmlDocument doc;
  doc.Parse(deep.c_str());
  REQUIRE_FALSE(doc.Error());
  REQUIRE_THROWS_MATCHES(vkc::detail::checkNumbers(doc.RootElement(), "link 'a'", "src"), vkc::InvalidArgument,
                         what(Contains("src: link 'a': <origin xyz=\"0 nan 0\">: expected three finite numbers")));
  // ... and after the deep branch, the walk goes on with the next sibling.
  const std::string sibling = "<link name=\"a\"><e><e><origin xyz=\"0 0 0\"/></e></e><sibling rpy=\"1 2\"/></link>";
  TiXmlDocument doc2;
  doc2.Parse(sibling.c_str());
  REQUIRE_THROWS_MATCHES(vkc::detail::checkNumbers(doc2.RootElement(), "link 'a'", "src"), vkc::InvalidArgument,
                         Catch::Matchers::Message("src: link 'a': <sibling rpy=\"1 2\">: expected 3 number(s), got 2"));
}

TEST_CASE("bad input D3: 100,000 elements nested inside <robot> are refused before any parser runs",
          "[urdf][bad_input]") {
  const std::string xml = "<robot name=\"r\"><link name=\"a\"/>\n" + nested(100000) + "</robot>";
  REQUIRE_THROWS_MATCHES(vkc::parseUrdf(xml), vkc::InvalidArgument,
                         Catch::Matchers::Message(
                             "URDF string: elements nest deeper than the limit of 100 levels (element <e> at line 2 "
                             "is at depth 101); expected a shallow robot description (a URDF nests about 5 levels)"));
  REQUIRE(vkc::kUrdfMaxElementDepth == 100);
  // Exactly at the limit loads: <robot> (1) <link> (2) and 98 more levels.
  const std::string at_limit = robot("<link name=\"a\">" + nested(98) + "</link>");
  REQUIRE(vkc::parseUrdf(at_limit).nlinks() == 1);
  REQUIRE_THROWS_WITH(vkc::parseUrdf(robot("<link name=\"a\">" + nested(99) + "</link>")),
                      Contains("is at depth 101"));
  // Markup that is not an element does not count: comments, CDATA, declarations, quoted '>' and self-closing tags.
  std::string hidden = "<?xml version=\"1.0\"?><!DOCTYPE robot><robot name=\"r\"><!-- " + nested(500) + " -->";
  hidden += "<link name=\"a\"><e><![CDATA[" + nested(500) + "]]></e>";
  for (int i = 0; i < 500; ++i) hidden += "<e note=\"a > b\"/>";
  hidden += "</link></robot>";
  REQUIRE(vkc::parseUrdf(hidden).link(0).name == "a");
  // A quote in markup that no parser takes for an element does not hide the elements after it.
  REQUIRE_THROWS_WITH(vkc::parseUrdf(robot("<link name=\"a\"><1 \">" + nested(200) + "\"</link>")),
                      Contains("elements nest deeper than the limit of 100 levels"));
  REQUIRE_THROWS_MATCHES(vkc::parseUrdf(robot("<link name=\"a\"><:e/></link>")), vkc::InvalidArgument,
                         Catch::Matchers::Message("URDF string: element name starting with ':' at line 1 (not "
                                                  "supported: XML parsers disagree on whether it is an element)"));
  // A processing instruction whose end the parsers could read differently is refused.
  REQUIRE_THROWS_MATCHES(vkc::parseUrdf("<?pi a > b ?>" + robot("<link name=\"a\"/>")), vkc::InvalidArgument,
                         Catch::Matchers::Message("URDF string: processing instruction at line 1 holds a '>' before "
                                                  "its end '?>' (not supported: XML parsers disagree on where it "
                                                  "ends)"));
}

TEST_CASE("bad input D4: a mesh name too long for the file system is a RuntimeError naming link and file",
          "[urdf][mesh][bad_input]") {
  const std::string file = kBad + "mesh_name_too_long.urdf";
  const std::string mesh = std::string(300, 'a') + ".stl";
  REQUIRE_THROWS_AS(vkc::loadUrdf(file), vkc::RuntimeError);
  REQUIRE_THROWS_WITH(vkc::loadUrdf(file), Contains("URDF '" + file + "': link 'a' collision #0: mesh '" + mesh +
                                                    "': file '") &&
                                               Contains("' cannot be accessed (File name too long)"));
  // Skipping unsupported meshes: no exception escapes, the mesh is skipped and recorded.
  vkc::UrdfOptions skip;
  skip.skip_unsupported_meshes = true;
  vkc::UrdfLoadReport report;
  const vkc::Model m = vkc::loadUrdf(file, skip, report);
  REQUIRE(m.link(0).collision.empty());
  REQUIRE(report.warnings.size() == 1);
  REQUIRE(report.warnings[0].link == "a");
  REQUIRE(report.warnings[0].element == "collision #0");
  REQUIRE_THAT(report.warnings[0].message, Contains("skipped URDF '" + file + "': link 'a' collision #0: mesh '" +
                                                    mesh + "'") &&
                                               Contains("File name too long"));
  // The same through loadStl and a package path: RuntimeError, never std::filesystem::filesystem_error.
  REQUIRE_THROWS_MATCHES(vkc::loadStl("/tmp/" + mesh), vkc::RuntimeError,
                         Catch::Matchers::Message("STL '/tmp/" + mesh + "': cannot open the file for reading: file "
                                                  "'/tmp/" + mesh + "' cannot be accessed (File name too long)"));
}

TEST_CASE("bad input D5/D12: huge and tiny axes are normalized, only an exactly zero axis is refused",
          "[urdf][bad_input]") {
  const vkc::Model huge = vkc::loadUrdf(kBad + "axis_huge_becomes_zero.urdf");
  REQUIRE(huge.joint(0).axis == Eigen::Vector3d(0, 0, 1));
  REQUIRE(huge.jointAxis(0) == Eigen::Vector3d(0, 0, 1));
  const vkc::Model tiny = vkc::parseUrdf(twoLinks("<axis xyz=\"0 0 1e-160\"/>"));
  REQUIRE(tiny.joint(0).axis == Eigen::Vector3d(0, 0, 1));
  const vkc::Model diag = vkc::parseUrdf(twoLinks("<axis xyz=\"1e200 -1e200 0\"/>"));
  REQUIRE(diag.joint(0).axis.isApprox(Eigen::Vector3d(1, -1, 0) / std::sqrt(2.0), 1e-15));
  REQUIRE_THROWS_MATCHES(vkc::parseUrdf(twoLinks("<axis xyz=\"0 0 0\"/>")), vkc::InvalidArgument,
                         Catch::Matchers::Message("URDF string: joint 'j' (revolute): axis has zero length (expected "
                                                  "a non-zero 3-vector, got '0 0 0')"));
  // The Model normalizes the same way (graph operations and hand-built specs go through it).
  vkc::JointSpec j = spec("j", vkc::JointType::Prismatic, "a", "b");
  j.limits.lower = -1;
  j.limits.upper = 1;
  std::vector<vkc::LinkSpec> ab{{"a", {}, {}}, {"b", {}, {}}};
  for (double s : {1e-300, 4.9e-324, 1e155, 1e308}) {
    j.axis = Eigen::Vector3d(0, s, 0);
    REQUIRE(vkc::Model("m", ab, {j}).joint(0).axis == Eigen::Vector3d(0, 1, 0));
  }
  j.axis = Eigen::Vector3d(0, std::numeric_limits<double>::infinity(), 0);
  REQUIRE_THROWS_MATCHES(vkc::Model("m", ab, {j}), vkc::InvalidArgument,
                         what(Contains("joint 'j': axis has zero length or is not finite (expected a finite non-zero "
                                       "3-vector, got [") && Contains("inf")));
  // The shared helper (also for graph/attach.hpp).
  Eigen::Vector3d u(7, 7, 7);
  REQUIRE_FALSE(vkc::detail::robustNormalize(Eigen::Vector3d::Zero(), u));
  REQUIRE(u == Eigen::Vector3d(7, 7, 7));  // unchanged on failure
  REQUIRE(vkc::detail::robustNormalize(Eigen::Vector3d(3e-320, 0, 4e-320), u));
  REQUIRE(u.isApprox(Eigen::Vector3d(0.6, 0, 0.8), 1e-15));
}

TEST_CASE("bad input D6: a malformed <collision> is an error naming link, element and attribute",
          "[urdf][bad_input]") {
  const std::string cyl = kBad + "collision_dropped_cylinder_no_length.urdf";
  REQUIRE_THROWS_MATCHES(vkc::loadUrdf(cyl), vkc::InvalidArgument,
                         Catch::Matchers::Message(
                             "URDF '" + cyl + "': link 'b' collision #0 (line 3): <cylinder> has no length attribute "
                             "(expected radius=\"r\" and length=\"l\") (set UrdfOptions::skip_malformed_geometry to "
                             "skip such elements and record a warning in the UrdfLoadReport)"));
  const std::string mesh = kBad + "collision_dropped_mesh_no_filename.urdf";
  REQUIRE_THROWS_AS(vkc::loadUrdf(mesh), vkc::InvalidArgument);
  REQUIRE_THROWS_WITH(vkc::loadUrdf(mesh), Contains("URDF '" + mesh + "': link 'b' collision #0 (line 3): <mesh> has "
                                                    "no filename attribute"));
  // Every way urdfdom would drop an element.
  const std::pair<std::string, std::string> cases[] = {
      {"<collision/>", "collision #0 (line 1): has no <geometry> element"},
      {"<visual><geometry/></visual>", "visual #0 (line 1): <geometry> is empty"},
      {"<collision><geometry><capsule radius=\"1\" length=\"1\"/></geometry></collision>",
       "collision #0 (line 1): <geometry> holds an unsupported shape <capsule>"},
      {"<collision><geometry><box size=\"1 1 1\"/><sphere radius=\"1\"/></geometry></collision>",
       "collision #0 (line 1): <geometry> holds more than one shape (<box> and <sphere>; expected exactly one)"},
      {"<collision><geometry><box size=\"1 1 1\"/></geometry><geometry><box size=\"1 1 1\"/></geometry></collision>",
       "collision #0 (line 1): has more than one <geometry> element"},
      {"<collision><geometry><box/></geometry></collision>", "collision #0 (line 1): <box> has no size attribute"},
      {"<visual><geometry><sphere/></geometry></visual>", "visual #0 (line 1): <sphere> has no radius attribute"},
      {"<collision><geometry><cylinder length=\"1\"/></geometry></collision>",
       "collision #0 (line 1): <cylinder> has no radius attribute"},
      {"<collision><geometry><mesh filename=\"\"/></geometry></collision>",
       "collision #0 (line 1): <mesh> has an empty filename"},
  };
  for (const auto& c : cases) {
    INFO(c.first);
    REQUIRE_THROWS_MATCHES(vkc::parseUrdf(robot("<link name=\"l\">" + c.first + "</link>")), vkc::InvalidArgument,
                           what(Contains("URDF string: link 'l' " + c.second)));
  }
}

TEST_CASE("bad input D6: with skip_malformed_geometry the load records exactly the skipped elements",
          "[urdf][bad_input]") {
  const std::string xml = robot(
      "<link name=\"a\"/>\n"
      "<link name=\"b\">\n"
      "<collision name=\"ok0\"><geometry><box size=\"1 2 3\"/></geometry></collision>\n"
      "<collision name=\"bad1\"><geometry><cylinder radius=\"1\"/></geometry></collision>\n"
      "<collision name=\"ok2\"><geometry><sphere radius=\"0.5\"/></geometry></collision>\n"
      "<collision name=\"bad3\"><geometry><box size=\"1 -1 1\"/></geometry></collision>\n"
      "<visual><geometry><mesh/></geometry></visual>\n"
      "<visual name=\"v1\"><geometry><sphere radius=\"2\"/></geometry></visual>\n"
      "</link>\n"
      "<joint name=\"j\" type=\"fixed\"><parent link=\"a\"/><child link=\"b\"/></joint>");
  // By default the first problem is an error.
  REQUIRE_THROWS_WITH(vkc::parseUrdf(xml), Contains("link 'b' collision #1 (line 4): <cylinder> has no length"));
  vkc::UrdfOptions options;
  options.skip_malformed_geometry = true;
  vkc::UrdfLoadReport report;
  report.warnings.push_back({"stale", "stale", "stale"});  // cleared by the load
  const vkc::Model m = vkc::parseUrdf(xml, options, report);
  const auto& b = m.link(m.linkIndex("b"));
  REQUIRE(b.collision.size() == 2);
  REQUIRE(b.collision[0].name == "ok0");
  REQUIRE(b.collision[0].shape.size == Eigen::Vector3d(1, 2, 3));
  REQUIRE(b.collision[1].name == "ok2");
  REQUIRE(b.collision[1].shape.radius == 0.5);
  REQUIRE(b.visual.size() == 1);
  REQUIRE(b.visual[0].name == "v1");
  REQUIRE(b.visual[0].shape.radius == 2.0);
  REQUIRE(report.warnings.size() == 3);
  REQUIRE(report.warnings[0].link == "b");
  REQUIRE(report.warnings[0].element == "collision #1");
  REQUIRE(report.warnings[0].message ==
          "skipped URDF string: link 'b' collision #1 (line 4): <cylinder> has no length attribute (expected "
          "radius=\"r\" and length=\"l\")");
  REQUIRE(report.warnings[1].link == "b");
  REQUIRE(report.warnings[1].element == "visual #0");
  REQUIRE(report.warnings[1].message ==
          "skipped URDF string: link 'b' visual #0 (line 7): <mesh> has no filename attribute (expected "
          "filename=\"path or package:// URI\")");
  REQUIRE(report.warnings[2].link == "b");
  REQUIRE(report.warnings[2].element == "collision #3");  // document index, although #1 was removed before it
  REQUIRE_THAT(report.warnings[2].message,
               Contains("URDF string: link 'b' collision #3: box size y: expected a finite value > 0, got -1"));
  // A valid file gives an empty report.
  vkc::UrdfLoadReport clean;
  vkc::parseUrdf(twoLinks("<axis xyz=\"0 0 1\"/>"), options, clean);
  REQUIRE(clean.warnings.empty());
}

TEST_CASE("bad input D7: STL vertices that overflow when scaled are refused", "[stl][mesh][bad_input]") {
  const std::string file = kBad + "stl_scale_overflow.urdf";
  REQUIRE_THROWS_AS(vkc::loadUrdf(file), vkc::RuntimeError);
  REQUIRE_THROWS_WITH(vkc::loadUrdf(file),
                      Contains("link 'a' collision #0: mesh 'stl_scale_overflow_big.stl': STL '") &&
                          Contains("stl_scale_overflow_big.stl': facet 0 has a vertex coordinate that is not finite "
                                   "after scaling by [10 10 10]"));
  std::ifstream in(kBad + "stl_scale_overflow_big.stl", std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const auto unscaled = vkc::parseStl(bytes, "big.stl");  // 1e308 itself is finite
  REQUIRE(unscaled->vertices.size() == 3);
  REQUIRE(unscaled->vertices[0] == Eigen::Vector3d(1e308, 0, 0));
  REQUIRE_THROWS_MATCHES(vkc::parseStl(bytes, "big.stl", Eigen::Vector3d(1, 2, 1)), vkc::InvalidArgument,
                         Catch::Matchers::Message("STL 'big.stl': facet 0 has a vertex coordinate that is not finite "
                                                  "after scaling by [1 2 1] (expected finite scaled coordinates)"));
  // A tiny mirroring scale still flips the winding (the product of the factors underflows to -0).
  const std::string tri = "solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\n"
                          "endloop\nendfacet\nendsolid t\n";
  const auto mirrored = vkc::parseStl(tri, "t.stl", Eigen::Vector3d(1e-200, 1e-200, -1e-200));
  REQUIRE(mirrored->triangles.at(0) == Eigen::Vector3i(0, 2, 1));
  REQUIRE(vkc::parseStl(tri, "t.stl")->triangles.at(0) == Eigen::Vector3i(0, 1, 2));
}

TEST_CASE("bad input D12: negative or NaN limits, directories and a second <robot> are refused",
          "[urdf][stl][bad_input]") {
  const std::string eff = kBad + "effort_negative_accepted.urdf";
  REQUIRE_THROWS_MATCHES(vkc::loadUrdf(eff), vkc::InvalidArgument,
                         Catch::Matchers::Message("URDF '" + eff + "': joint 'j': effort limit must be >= 0, got -5"));
  // A negative velocity or effort is refused on fixed joints too.
  REQUIRE_THROWS_MATCHES(
      vkc::parseUrdf(twoLinks("", "<limit effort=\"1\" velocity=\"-2\"/>", "fixed")), vkc::InvalidArgument,
      Catch::Matchers::Message("URDF string: joint 'j': velocity limit must be >= 0, got -2"));
  REQUIRE_THROWS_WITH(vkc::parseUrdf(twoLinks("", "<limit effort=\"-0.5\" velocity=\"1\"/>", "continuous")),
                      Contains("joint 'j': effort limit must be >= 0, got -0.5"));
  REQUIRE_THROWS_WITH(vkc::parseUrdf(twoLinks("", "<limit lower=\"nan\" upper=\"1\" effort=\"1\" velocity=\"1\"/>")),
                      Contains("joint 'j': <limit lower=\"nan\">: expected a finite number"));
  REQUIRE_THROWS_WITH(vkc::parseUrdf(twoLinks("", "<limit lower=\"2\" upper=\"1\" effort=\"1\" velocity=\"1\"/>")),
                      Contains("joint 'j': lower limit 2 is above upper limit 1"));
  // The Model refuses them as well.
  vkc::JointSpec j = spec("j", vkc::JointType::Revolute, "a", "b");
  j.limits.lower = -1;
  j.limits.upper = 1;
  j.limits.effort = -1;
  std::vector<vkc::LinkSpec> ab{{"a", {}, {}}, {"b", {}, {}}};
  REQUIRE_THROWS_MATCHES(vkc::Model("m", ab, {j}), vkc::InvalidArgument,
                         Catch::Matchers::Message("joint 'j': effort limit must be >= 0, got -1"));
  j.limits.effort = 1;
  j.limits.velocity = std::nan("");
  REQUIRE_THROWS_WITH(vkc::Model("m", ab, {j}), Contains("joint 'j': limits contain NaN") && Contains("velocity nan"));
  // A directory is not a file.
  TempDir dir;
  const std::string d = dir.path.string();
  REQUIRE_THROWS_MATCHES(vkc::loadUrdf(d), vkc::RuntimeError,
                         Catch::Matchers::Message("URDF '" + d + "': cannot open the file for reading: '" + d +
                                                  "' is a directory, expected a regular file"));
  REQUIRE_THROWS_MATCHES(vkc::loadStl(d), vkc::RuntimeError,
                         Catch::Matchers::Message("STL '" + d + "': cannot open the file for reading: '" + d +
                                                  "' is a directory, expected a regular file"));
  REQUIRE_THROWS_MATCHES(vkc::loadUrdf("/dev/null"), vkc::RuntimeError,
                         Catch::Matchers::Message("URDF '/dev/null': cannot open the file for reading: '/dev/null' "
                                                  "is not a regular file"));
  fs::create_directories(dir.path / "m.stl");
  const std::string in_dir = robot("<link name=\"a\"><collision><geometry><mesh filename=\"m.stl\"/></geometry>"
                                   "</collision></link>");
  const fs::path urdf = dir.write("r.urdf", in_dir);
  REQUIRE_THROWS_MATCHES(vkc::loadUrdf(urdf.string()), vkc::RuntimeError,
                         what(Contains("link 'a' collision #0: mesh 'm.stl': '") &&
                              Contains("m.stl' is a directory, expected a regular file")));
  // A second <robot> (or any second top-level element) is not ignored.
  REQUIRE_THROWS_MATCHES(
      vkc::parseUrdf(robot("<link name=\"a\"/>") + "\n<robot name=\"s\"><link name=\"b\"/></robot>"),
      vkc::InvalidArgument,
      Catch::Matchers::Message("URDF string: a second top-level element <robot> at line 2 after <robot> (expected "
                               "exactly one <robot> element and nothing else at the top level)"));
  REQUIRE_THROWS_WITH(vkc::parseUrdf(robot("<link name=\"a\"/>") + "<gazebo/>"),
                      Contains("a second top-level element <gazebo>"));
}
