// URDF loading (vkc/io/urdf.hpp) and STL loading (vkc/io/stl.hpp): what loads, what is refused and how.
#include <catch2/catch.hpp>

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>

#include "../common/random_model.hpp"
#include "../common/ur5e.hpp"
#include "vkc/io/stl.hpp"
#include "vkc/io/urdf.hpp"
#include "urdf_test_helpers.hpp"

using Catch::Contains;
namespace fs = std::filesystem;
using vkc_test::robot;
using vkc_test::TempDir;

namespace {

std::string revolute(const std::string& name, const std::string& parent, const std::string& child,
                     const std::string& extra = "<limit lower=\"-1\" upper=\"1\" velocity=\"1\" effort=\"1\"/>") {
  return "<joint name=\"" + name + "\" type=\"revolute\"><parent link=\"" + parent + "\"/><child link=\"" + child +
         "\"/><axis xyz=\"0 0 1\"/>" + extra + "</joint>";
}


// A binary STL of a unit tetrahedron (4 facets).
std::string binaryTetra(const std::string& header = "binary tetra") {
  const float v[4][3] = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  const int f[4][3] = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
  std::string s(80, '\0');
  std::memcpy(&s[0], header.data(), std::min<std::size_t>(80, header.size()));
  const std::uint32_t n = 4;
  s.append(reinterpret_cast<const char*>(&n), 4);
  for (const auto& t : f) {
    const float normal[3] = {0, 0, 0};
    s.append(reinterpret_cast<const char*>(normal), 12);
    for (int k = 0; k < 3; ++k) s.append(reinterpret_cast<const char*>(v[t[k]]), 12);
    s.append(2, '\0');
  }
  return s;
}

const char* kAsciiTetra =
    "solid tetra\n"
    " facet normal 0 0 -1\n  outer loop\n   vertex 0 0 0\n   vertex 0 1 0\n   vertex 1 0 0\n  endloop\n endfacet\n"
    " facet normal 0 -1 0\n  outer loop\n   vertex 0 0 0\n   vertex 1 0 0\n   vertex 0 0 1\n  endloop\n endfacet\n"
    " facet normal -1 0 0\n  outer loop\n   vertex 0 0 0\n   vertex 0 0 1\n   vertex 0 1 0\n  endloop\n endfacet\n"
    " facet normal 1 1 1\n  outer loop\n   vertex 1 0 0\n   vertex 0 1 0\n   vertex 0 0 1\n  endloop\n endfacet\n"
    "endsolid tetra\n";

}  // namespace

TEST_CASE("URDF: a random tree loads to the same model as the generator's", "[urdf]") {
  std::mt19937 rng(2024);
  for (int n : {0, 1, 5, 17, 30}) {
    for (bool branches : {false, true}) {
      const auto t = vkc::testing::randomTree(rng, n, branches);
      const vkc::Model m = vkc::parseUrdf(t.urdf);
      REQUIRE(m.name() == "random_tree");
      REQUIRE(m.nlinks() == t.model.nlinks());
      REQUIRE(m.nq() == t.model.nq());
      for (int i = 0; i < m.nlinks(); ++i) {
        REQUIRE(m.link(i).name == t.model.link(i).name);
        REQUIRE(m.link(i).collision.size() == t.model.link(i).collision.size());
        REQUIRE(m.link(i).visual.size() == t.model.link(i).visual.size());
        for (std::size_t g = 0; g < m.link(i).collision.size(); ++g) {
          const auto& a = m.link(i).collision[g];
          const auto& b = t.model.link(i).collision[g];
          REQUIRE(a.shape.type == vkc::ShapeType::Box);
          REQUIRE(a.shape.size.isApprox(b.shape.size, 1e-15));
          REQUIRE(a.origin.isApprox(b.origin, 1e-14));
        }
      }
      for (int j = 0; j < m.njoints(); ++j) {
        const auto& a = m.joint(j);
        const auto& b = t.model.joint(j);
        CAPTURE(n, j, a.name);
        REQUIRE(a.name == b.name);
        REQUIRE(a.type == b.type);
        REQUIRE(a.parent == b.parent);
        REQUIRE(a.origin.isApprox(b.origin, 1e-14));
        if (a.type != vkc::JointType::Fixed) REQUIRE(a.axis.isApprox(b.axis, 1e-15));
        if (a.type == vkc::JointType::Revolute || a.type == vkc::JointType::Prismatic) {
          REQUIRE(a.limits.lower == b.limits.lower);
          REQUIRE(a.limits.upper == b.limits.upper);
          REQUIRE(a.limits.velocity == b.limits.velocity);
          REQUIRE(a.limits.effort == 10.0);
        }
      }
    }
  }
}

TEST_CASE("URDF: untidy but valid files load", "[urdf]") {
  const std::string xml = robot(
      // joints before their links, a link name with '/', gazebo and transmission blocks
      "<gazebo reference=\"arm/base\"><material>Gazebo/Grey</material></gazebo>"
      "<joint name=\"spin\" type=\"continuous\"><parent link=\"arm/base\"/><child link=\"wheel\"/>"
      "<origin xyz=\"0.1 0 0\"/><axis xyz=\"0 0 -2\"/></joint>"  // no rpy, negative non-unit axis, no limit
      "<joint name=\"weld\" type=\"fixed\"><parent link=\"arm/base\"/><child link=\"plate\"/>"
      "<axis xyz=\"0 0 0\"/></joint>"  // fixed with a zero axis
      "<joint name=\"weld2\" type=\"fixed\"><parent link=\"plate\"/><child link=\"plate2\"/></joint>"  // no axis
      "<joint name=\"hinge\" type=\"revolute\"><parent link=\"arm/base\"/><child link=\"door\"/>"
      "<axis xyz=\"0.0001 0 0.99\"/><limit lower=\"-1.5\" upper=\"1.5\" effort=\"3\" velocity=\"0\"/></joint>"
      "<joint name=\"slide\" type=\"prismatic\"><parent link=\"door\"/><child link=\"drawer\"/>"
      "<limit lower=\"0\" upper=\"0.4\" velocity=\"0.2\" effort=\"5\"/></joint>"  // no axis: default x
      "<transmission name=\"t\"><type>transmission_interface/SimpleTransmission</type>"
      "<joint name=\"hinge\"><hardwareInterface>EffortJointInterface</hardwareInterface></joint></transmission>"
      "<link name=\"wheel\"><collision><geometry><cylinder radius=\"0.1\" length=\"0.05\"/></geometry></collision>"
      "<visual><geometry><sphere radius=\"0.1\"/></geometry><material name=\"black\"><color rgba=\"0 0 0 1\"/>"
      "</material></visual><inertial><mass value=\"1\"/><inertia ixx=\"1\" ixy=\"0\" ixz=\"0\" iyy=\"1\" "
      "iyz=\"0\" izz=\"1\"/></inertial></link>"
      "<link name=\"arm/base\"><collision name=\"body\"><origin xyz=\"0 0 0.1\" rpy=\"0 0 1.5707963267948966\"/>"
      "<geometry><box size=\"0.4 0.3 0.2\"/></geometry></collision>"
      "<collision><geometry><sphere radius=\"0.05\"/></geometry></collision></link>"
      "<link name=\"plate\"/><link name=\"plate2\"/><link name=\"door\"/><link name=\"drawer\"/>");
  const vkc::Model m = vkc::parseUrdf(xml);
  REQUIRE(m.link(0).name == "arm/base");
  REQUIRE(m.nq() == 3);
  REQUIRE(m.qNames() == std::vector<std::string>{"spin", "hinge", "slide"});
  const auto& spin = m.joint(m.jointIndex("spin"));
  REQUIRE(spin.type == vkc::JointType::Continuous);
  REQUIRE(spin.axis.isApprox(Eigen::Vector3d(0, 0, -1), 0.0));
  REQUIRE(spin.origin.translation().isApprox(Eigen::Vector3d(0.1, 0, 0)));
  REQUIRE(spin.origin.linear().isIdentity(0.0));
  REQUIRE(std::isinf(spin.limits.lower));
  REQUIRE(std::isinf(spin.limits.velocity));  // UrdfOptions::default_velocity_limit
  const auto& hinge = m.joint(m.jointIndex("hinge"));
  REQUIRE(hinge.axis.norm() == Approx(1.0).epsilon(1e-15));
  REQUIRE(hinge.axis.isApprox(Eigen::Vector3d(0.0001, 0, 0.99).normalized(), 1e-15));
  REQUIRE(hinge.limits.lower == -1.5);
  REQUIRE(hinge.limits.effort == 3.0);
  REQUIRE(std::isinf(hinge.limits.velocity));
  const auto& slide = m.joint(m.jointIndex("slide"));
  REQUIRE(slide.axis == Eigen::Vector3d::UnitX());
  REQUIRE(slide.limits.velocity == 0.2);
  REQUIRE(slide.limits.upper == 0.4);
  const auto& base = m.link(0);
  REQUIRE(base.collision.size() == 2);
  REQUIRE(base.collision[0].name == "body");
  REQUIRE(base.collision[0].shape.type == vkc::ShapeType::Box);
  REQUIRE(base.collision[0].shape.size.isApprox(Eigen::Vector3d(0.4, 0.3, 0.2)));
  REQUIRE(base.collision[0].origin.translation().isApprox(Eigen::Vector3d(0, 0, 0.1)));
  REQUIRE((base.collision[0].origin.linear() * Eigen::Vector3d::UnitX()).isApprox(Eigen::Vector3d::UnitY(), 1e-15));
  REQUIRE(base.collision[1].shape.type == vkc::ShapeType::Sphere);
  const auto& wheel = m.link(m.linkIndex("wheel"));
  REQUIRE(wheel.collision.at(0).shape.type == vkc::ShapeType::Cylinder);
  REQUIRE(wheel.collision[0].shape.radius == 0.1);
  REQUIRE(wheel.collision[0].shape.length == 0.05);
  REQUIRE(wheel.visual.at(0).shape.type == vkc::ShapeType::Sphere);

  vkc::UrdfOptions no_visuals;
  no_visuals.load_visuals = false;
  no_visuals.default_velocity_limit = 2.0;
  const vkc::Model m2 = vkc::parseUrdf(xml, no_visuals);
  REQUIRE(m2.link(m2.linkIndex("wheel")).visual.empty());
  REQUIRE(m2.joint(m2.jointIndex("spin")).limits.velocity == 2.0);
  REQUIRE(m2.joint(m2.jointIndex("slide")).limits.velocity == 0.2);
}

TEST_CASE("URDF: every bad file is refused with a message saying what is wrong", "[urdf]") {
  using vkc::InvalidArgument;
  const std::string ab = "<link name=\"a\"/><link name=\"b\"/>";
  auto bad = [](const std::string& xml) { return vkc::parseUrdf(xml); };

  REQUIRE_THROWS_AS(bad("<robot name=\"r\"><link name=\"a\">"), InvalidArgument);
  REQUIRE_THROWS_WITH(bad("<robot name=\"r\"><link name=\"a\">"), Contains("URDF string: malformed XML"));
  REQUIRE_THROWS_WITH(bad("<robot name=\"r\">\n<link name=\"a\"/>\n<link name=\"b\"\n</robot>"),
                      Contains("malformed XML at line 4"));
  REQUIRE_THROWS_WITH(bad(""), Contains("malformed XML"));
  REQUIRE_THROWS_WITH(bad("<robt name=\"r\"/>"), Contains("expected the root element <robot>, got <robt>"));
  REQUIRE_THROWS_WITH(bad("<robot><link name=\"a\"/></robot>"), Contains("<robot> has no name attribute"));
  REQUIRE_THROWS_WITH(bad(robot("")), Contains("robot 'r' has no <link>"));
  REQUIRE_THROWS_WITH(bad(robot("<link/>")), Contains("link #0 (in document order) has no name attribute"));
  REQUIRE_THROWS_WITH(bad(robot("<link name=\"a\"/><link name=\"a\"/>")), Contains("duplicate link name 'a'"));
  REQUIRE_THROWS_WITH(bad(robot(ab + "<link name=\"c\"/>" + revolute("j", "a", "b") + revolute("j", "b", "c"))),
                      Contains("duplicate joint name 'j'"));
  REQUIRE_THROWS_WITH(bad(robot(ab + "<link name=\"c\"/>" + revolute("j", "a", "b"))),
                      Contains("several root links (2): 'a', 'c'"));
  REQUIRE_THROWS_WITH(bad(robot(ab + revolute("j1", "a", "b") + revolute("j2", "b", "a"))),
                      Contains("no root link: every link is the child of a joint"));
  REQUIRE_THROWS_WITH(bad(robot(ab + "<link name=\"c\"/>" + revolute("j1", "a", "c") + revolute("j2", "b", "c"))),
                      Contains("link 'c' is the child of two joints: 'j1' and 'j2'"));
  REQUIRE_THROWS_WITH(bad(robot(ab + revolute("j", "x", "b"))), Contains("joint 'j': parent link 'x' is not defined"));
  REQUIRE_THROWS_WITH(bad(robot(ab + revolute("j", "a", "y"))), Contains("joint 'j': child link 'y' is not defined"));
  REQUIRE_THROWS_WITH(bad(robot(ab + "<joint name=\"j\"><parent link=\"a\"/><child link=\"b\"/></joint>")),
                      Contains("joint 'j' has no type attribute"));
  REQUIRE_THROWS_WITH(
      bad(robot(ab + "<joint name=\"j\" type=\"hinge\"><parent link=\"a\"/><child link=\"b\"/></joint>")),
      Contains("joint 'j': unknown joint type 'hinge'"));
  for (const char* type : {"floating", "planar"}) {
    const std::string xml = robot(ab + "<joint name=\"j\" type=\"" + type +
                                  "\"><parent link=\"a\"/><child link=\"b\"/></joint>");
    REQUIRE_THROWS_WITH(bad(xml), Contains("joint 'j': joint type '" + std::string(type) + "' is not supported"));
  }
  REQUIRE_THROWS_WITH(bad(robot(ab + "<joint name=\"j\" type=\"revolute\"><child link=\"b\"/></joint>")),
                      Contains("joint 'j' has no <parent link="));
  REQUIRE_THROWS_WITH(bad(robot(ab + revolute("j", "a", "b", ""))),
                      Contains("joint 'j' (revolute) has no <limit> element"));
  REQUIRE_THROWS_WITH(
      bad(robot(ab + "<joint name=\"j\" type=\"prismatic\"><parent link=\"a\"/><child link=\"b\"/></joint>")),
      Contains("joint 'j' (prismatic) has no <limit> element"));
  REQUIRE_THROWS_WITH(bad(robot(ab + revolute("j", "a", "b", "<limit lower=\"1\" upper=\"-1\" velocity=\"1\" effort=\"1\"/>"))),
                      Contains("joint 'j': lower limit 1 is above upper limit -1"));
  REQUIRE_THROWS_WITH(bad(robot(ab + revolute("j", "a", "b", "<limit lower=\"-1\" upper=\"1\" velocity=\"1\"/>"))),
                      Contains("joint 'j': <limit> has no effort attribute"));
  REQUIRE_THROWS_WITH(bad(robot(ab + revolute("j", "a", "b", "<limit lower=\"-1\" upper=\"1\" effort=\"1\"/>"))),
                      Contains("joint 'j': <limit> has no velocity attribute"));
  REQUIRE_THROWS_WITH(bad(robot(ab + revolute("j", "a", "b", "<limit lower=\"-1\" upper=\"1\" velocity=\"-1\" effort=\"1\"/>"))),
                      Contains("joint 'j': velocity limit must be >= 0, got -1"));
  REQUIRE_THROWS_WITH(
      bad(robot(ab + "<joint name=\"j\" type=\"continuous\"><parent link=\"a\"/><child link=\"b\"/>"
                     "<axis xyz=\"0 0 0\"/></joint>")),
      Contains("joint 'j' (continuous): axis has zero length (expected a non-zero 3-vector, got '0 0 0')"));
  REQUIRE_THROWS_WITH(
      bad(robot(ab + "<link name=\"c\"/>" + revolute("j", "a", "b") +
                "<joint name=\"m\" type=\"revolute\"><parent link=\"b\"/><child link=\"c\"/>"
                "<limit lower=\"-1\" upper=\"1\" velocity=\"1\" effort=\"1\"/><mimic joint=\"j\" multiplier=\"2\"/></joint>")),
      Contains("joint 'm': mimic joints are not supported (it mimics 'j')"));
  // Non-finite and malformed numbers, named with their element and owner.
  REQUIRE_THROWS_WITH(bad(robot(ab + revolute("j", "a", "b", "<origin xyz=\"0 nan 0\"/><limit lower=\"-1\" "
                                                             "upper=\"1\" velocity=\"1\"/>"))),
                      Contains("joint 'j': <origin xyz=\"0 nan 0\">: expected three finite numbers"));
  REQUIRE_THROWS_WITH(bad(robot(ab + revolute("j", "a", "b", "<limit lower=\"-inf\" upper=\"1\" velocity=\"1\"/>"))),
                      Contains("joint 'j': <limit lower=\"-inf\">"));
  REQUIRE_THROWS_WITH(bad(robot(ab + revolute("j", "a", "b", "<limit lower=\"-1\" upper=\"1e999\" velocity=\"1\"/>"))),
                      Contains("joint 'j': <limit upper=\"1e999\">"));
  REQUIRE_THROWS_WITH(bad(robot(ab + revolute("j", "a", "b", "<origin rpy=\"0 0\"/><limit lower=\"-1\" upper=\"1\" "
                                                             "velocity=\"1\"/>"))),
                      Contains("joint 'j': <origin rpy=\"0 0\">: expected 3 number(s), got 2"));
  REQUIRE_THROWS_WITH(bad(robot("<link name=\"a\"><collision><geometry><sphere radius=\"abc\"/></geometry>"
                                "</collision></link>")),
                      Contains("link 'a': <sphere radius=\"abc\">: expected a finite number"));
  REQUIRE_THROWS_WITH(bad(robot("<link name=\"a\"><collision><geometry><box size=\"1 -1 1\"/></geometry>"
                                "</collision></link>")),
                      Contains("link 'a' collision #0: box size y: expected a finite value > 0, got -1"));
  // A file that cannot be read.
  REQUIRE_THROWS_AS(vkc::loadUrdf("/nonexistent/robot.urdf"), vkc::RuntimeError);
  REQUIRE_THROWS_WITH(vkc::loadUrdf("/nonexistent/robot.urdf"),
                      Contains("URDF '/nonexistent/robot.urdf': cannot open the file"));
}

TEST_CASE("URDF: meshes are found, loaded, shared, or refused with the link and file named", "[urdf][mesh]") {
  TempDir dir;
  dir.write("pkg_a/meshes/tetra.stl", binaryTetra());
  dir.write("robot/meshes/ascii.STL", kAsciiTetra);
  dir.write("robot/meshes/cube.dae", "<COLLADA/>");
  const std::string body =
      "<link name=\"base\"><collision><geometry><mesh filename=\"package://pkg_a/meshes/tetra.stl\" "
      "scale=\"2 2 2\"/></geometry></collision><visual><geometry><mesh "
      "filename=\"package://pkg_a/meshes/tetra.stl\" scale=\"2 2 2\"/></geometry></visual>"
      "<collision><geometry><mesh filename=\"meshes/ascii.STL\"/></geometry></collision></link>";
  const fs::path urdf = dir.write("robot/r.urdf", robot(body));
  vkc::UrdfOptions options;
  options.package_paths["pkg_a"] = (dir.path / "pkg_a").string();
  const vkc::Model m = vkc::loadUrdf(urdf.string(), options);
  const auto& l = m.link(0);
  REQUIRE(l.collision.size() == 2);
  REQUIRE(l.collision[0].shape.type == vkc::ShapeType::Mesh);
  REQUIRE(l.collision[0].shape.mesh_uri == "package://pkg_a/meshes/tetra.stl");
  REQUIRE(l.collision[0].shape.mesh->vertices.size() == 4);
  REQUIRE(l.collision[0].shape.mesh->triangles.size() == 4);
  REQUIRE(l.collision[0].shape.mesh->vertices[3] == Eigen::Vector3d(0, 0, 2));  // scaled
  REQUIRE(l.collision[0].shape.mesh == l.visual.at(0).shape.mesh);              // loaded once, shared
  REQUIRE(l.collision[1].shape.mesh->triangles.size() == 4);                    // relative to the URDF's folder

  // The same through ROS_PACKAGE_PATH.
  ::setenv("ROS_PACKAGE_PATH", (std::string("/nonexistent:") + dir.path.string()).c_str(), 1);
  REQUIRE(vkc::loadUrdf(urdf.string()).link(0).collision.size() == 2);
  vkc::UrdfOptions no_ros;
  no_ros.use_ros_package_path = false;
  REQUIRE_THROWS_WITH(vkc::loadUrdf(urdf.string(), no_ros), Contains("package 'pkg_a' is unknown"));
  ::unsetenv("ROS_PACKAGE_PATH");
  REQUIRE_THROWS_AS(vkc::loadUrdf(urdf.string()), vkc::RuntimeError);
  REQUIRE_THROWS_WITH(vkc::loadUrdf(urdf.string()),
                      Contains("link 'base' collision #0: mesh 'package://pkg_a/meshes/tetra.stl': package 'pkg_a' "
                               "is unknown"));

  // Missing file, unsupported format, corrupt STL: errors by default, warnings when skipping.
  const std::string broken =
      "<link name=\"arm/l1\"><collision><geometry><mesh filename=\"meshes/missing.stl\"/></geometry></collision>"
      "<collision><geometry><mesh filename=\"meshes/cube.dae\"/></geometry></collision>"
      "<collision><geometry><box size=\"1 1 1\"/></geometry></collision></link>";
  const fs::path broken_urdf = dir.write("robot/broken.urdf", robot(broken));
  REQUIRE_THROWS_WITH(vkc::loadUrdf(broken_urdf.string()),
                      Contains("link 'arm/l1' collision #0: mesh 'meshes/missing.stl': file '") &&
                          Contains("missing.stl' does not exist"));
  vkc::UrdfOptions skip;
  skip.skip_unsupported_meshes = true;
  vkc::UrdfLoadReport report;
  const vkc::Model skipped = vkc::loadUrdf(broken_urdf.string(), skip, report);  // two warnings, nothing printed
  REQUIRE(skipped.link(0).collision.size() == 1);
  REQUIRE(skipped.link(0).collision[0].shape.type == vkc::ShapeType::Box);
  REQUIRE(report.warnings.size() == 2);
  REQUIRE(report.warnings[0].link == "arm/l1");
  REQUIRE(report.warnings[0].element == "collision #0");
  REQUIRE_THAT(report.warnings[0].message, Contains("skipped URDF '") &&
                                               Contains("link 'arm/l1' collision #0: mesh 'meshes/missing.stl': file '") &&
                                               Contains("missing.stl' does not exist"));
  REQUIRE(report.warnings[1].element == "collision #1");
  REQUIRE_THAT(report.warnings[1].message, Contains("mesh 'meshes/cube.dae': format '.dae' is not supported"));
  REQUIRE(vkc::loadUrdf(broken_urdf.string(), skip).link(0).collision.size() == 1);  // the report is optional
  const std::string dae = "<link name=\"l\"><visual><geometry><mesh filename=\"meshes/cube.dae\"/></geometry>"
                          "</visual></link>";
  vkc::UrdfOptions base;
  base.base_dir = (dir.path / "robot").string();
  REQUIRE_THROWS_WITH(vkc::parseUrdf(robot(dae), base),
                      Contains("link 'l' visual #0: mesh 'meshes/cube.dae': format '.dae' is not supported"));
  dir.write("robot/meshes/bad.stl", "this is not an STL file at all");
  const std::string corrupt = "<link name=\"l\"><collision><geometry><mesh filename=\"meshes/bad.stl\"/></geometry>"
                              "</collision></link>";
  REQUIRE_THROWS_WITH(vkc::parseUrdf(robot(corrupt), base), Contains("link 'l' collision #0: mesh 'meshes/bad.stl'") &&
                                                                Contains("not an STL file"));
  REQUIRE_THROWS_WITH(vkc::parseUrdf(robot("<link name=\"l\"><collision><geometry><mesh filename=\"http://x/y.stl\"/>"
                                           "</geometry></collision></link>")),
                      Contains("URI scheme 'http://' is not supported"));
}

TEST_CASE("STL: binary and ASCII, scale, winding, errors", "[stl][mesh]") {
  const auto bin = vkc::parseStl(binaryTetra(), "tetra.stl");
  REQUIRE(bin->vertices.size() == 4);
  REQUIRE(bin->triangles.size() == 4);
  // A binary file whose header starts with "solid" is still binary (recognised by its size).
  REQUIRE(vkc::parseStl(binaryTetra("solid but binary"), "x.stl")->triangles.size() == 4);
  const auto ascii = vkc::parseStl(kAsciiTetra, "tetra_ascii.stl", Eigen::Vector3d(1, 2, 3));
  REQUIRE(ascii->vertices.size() == 4);
  REQUIRE(ascii->triangles.size() == 4);
  REQUIRE(ascii->vertices[1] == Eigen::Vector3d(0, 2, 0));
  // Outward winding: the signed volume of a closed CCW mesh is positive, also after a mirroring scale.
  auto volume = [](const vkc::MeshData& m) {
    double v = 0;
    for (const auto& t : m.triangles)
      v += m.vertices[t[0]].dot(m.vertices[t[1]].cross(m.vertices[t[2]])) / 6.0;
    return v;
  };
  REQUIRE(volume(*bin) == Approx(1.0 / 6.0));
  REQUIRE(volume(*ascii) == Approx(1.0));
  REQUIRE(volume(*vkc::parseStl(binaryTetra(), "m.stl", Eigen::Vector3d(-1, 1, 1))) == Approx(1.0 / 6.0));

  using vkc::InvalidArgument;
  REQUIRE_THROWS_AS(vkc::parseStl(binaryTetra(), "s.stl", Eigen::Vector3d(0, 1, 1)), InvalidArgument);
  REQUIRE_THROWS_WITH(vkc::parseStl(binaryTetra(), "s.stl", Eigen::Vector3d(0, 1, 1)),
                      Contains("STL 's.stl': expected a finite non-zero scale"));
  std::string truncated = binaryTetra();
  truncated.resize(truncated.size() - 10);
  REQUIRE_THROWS_WITH(vkc::parseStl(truncated, "t.stl"),
                      Contains("binary STL announces 4 facets (284 bytes) but has 274 bytes"));
  REQUIRE_THROWS_WITH(vkc::parseStl("hello", "h.stl"), Contains("STL 'h.stl': not an STL file"));
  REQUIRE_THROWS_WITH(vkc::parseStl("solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0\nendloop\nendfacet\n", "a.stl"),
                      Contains("STL 'a.stl' (ASCII): facet 0: expected three numbers after 'vertex'"));
  REQUIRE_THROWS_WITH(vkc::parseStl("solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nendloop\n"
                                    "endfacet\nendsolid\n",
                                    "b.stl"),
                      Contains("facet 0 has 2 vertices, expected 3"));
  REQUIRE_THROWS_WITH(vkc::parseStl("solid empty\nendsolid empty\n", "e.stl"),
                      Contains("STL 'e.stl': expected at least one non-degenerate triangle, got 0 facet(s)"));
  REQUIRE_THROWS_WITH(vkc::parseStl("solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 0 0 0\nvertex 1 0 0\n"
                                    "endloop\nendfacet\nendsolid\n",
                                    "d.stl"),
                      Contains("got 1 facet(s) and none usable"));
  REQUIRE_THROWS_AS(vkc::loadStl("/nonexistent.stl"), vkc::RuntimeError);
  REQUIRE_THROWS_WITH(vkc::loadStl("/nonexistent.stl"), Contains("STL '/nonexistent.stl': cannot open the file"));
}

TEST_CASE("URDF: the UR5e test models and the shipped Husky + UR5e load", "[urdf]") {
  const vkc::Model ur5e = vkc::parseUrdf(vkc::testing::ur5eUrdf());
  REQUIRE(ur5e.nq() == 6);
  REQUIRE(ur5e.link(ur5e.nlinks() - 1).name == "tool0");
  const vkc::Model mobile = vkc::parseUrdf(vkc::testing::mobileUr5eUrdf());
  REQUIRE(mobile.nq() == 9);
  REQUIRE(mobile.qNames().front() == "base_x");
  const fs::path husky = fs::path(VKC_MODELS_DIR) / "husky_ur5e.urdf";
  if (fs::exists(husky)) {
    vkc::UrdfOptions options;
    options.skip_unsupported_meshes = true;
    const vkc::Model m = vkc::loadUrdf(husky.string(), options);
    REQUIRE(m.nq() >= 6);
  }
}
