// Tests of include/vkc/viz/gltf.hpp: the glTF 2.0 export of the door room read back from the .glb file (every link's
// node pose at every waypoint time equals forward kinematics), the primitive meshes (on the surface, normals and
// winding agree), STL meshes kept, the GLB container, base64, the replay page and bad input. The files written here
// (tests/gltf_output/ in the build tree) are checked by the Khronos glTF-Validator in scripts/check_replay.sh.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <set>
#include <string>

#include "vkc/io/stl.hpp"
#include "vkc/kinematics/forward_kinematics.hpp"
#include "vkc/planning/task_plan.hpp"
#include "vkc/scenes/scene_file.hpp"
#include "vkc/viz/gltf.hpp"

using namespace vkc;

namespace {

using Times = std::vector<double>;

std::vector<std::uint8_t> readBytes(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>()};
}

// The output (sampler) floats of the channel of `node` on `path` ("translation", "rotation"), or empty.
std::vector<float> channelValues(const detail::GlbContents& g, int node, const std::string& path,
                                 std::vector<float>* times = nullptr) {
  if (!g.document.contains("animations")) return {};
  const nlohmann::json& a = g.document["animations"][0];
  for (const nlohmann::json& c : a["channels"]) {
    if (c["target"]["node"] != node || c["target"]["path"] != path) continue;
    const nlohmann::json& s = a["samplers"][c["sampler"].get<int>()];
    CHECK(s["interpolation"] == "LINEAR");
    if (times) *times = detail::glbFloats(g, s["input"].get<int>());
    return detail::glbFloats(g, s["output"].get<int>());
  }
  return {};
}

// Every triangle's geometric normal points the way its vertex normals do (counter-clockwise seen from outside), and
// every normal has unit length.
void checkWinding(const detail::GltfMeshData& m) {
  REQUIRE(m.indices.size() % 3 == 0);
  for (std::size_t t = 0; t < m.indices.size(); t += 3) {
    const Eigen::Vector3f a = m.positions[m.indices[t]], b = m.positions[m.indices[t + 1]],
                          c = m.positions[m.indices[t + 2]];
    const Eigen::Vector3f n = (b - a).cross(c - a);
    REQUIRE(n.norm() > 0.0f);
    for (int k = 0; k < 3; ++k) REQUIRE(n.dot(m.normals[m.indices[t + k]]) > 0.0f);
  }
  for (const Eigen::Vector3f& n : m.normals) REQUIRE(std::abs(n.norm() - 1.0f) < 1e-6f);
}

}  // namespace

TEST_CASE("glTF: the door room's node poses at the waypoint times equal forward kinematics, read back from the file",
          "[gltf]") {
  const Scene scene = doorRoomScene();
  const SceneTask& task = sceneTask(scene, "open_door");
  const TaskSetup setup = setupTask(scene, "open_door", task.start.nominal);
  REQUIRE(setup.ok);
  const Model& model = setup.state.model;
  // Six waypoints: the start, then every movable joint (base, arm, gripper, door hinge and lever) moved at random
  // (fixed seed) by up to 0.6 (m or rad), so that every link moves and rotations cross large angles.
  const int T = 6;
  std::mt19937 rng(2021);
  std::uniform_real_distribution<double> step(-0.6, 0.6);
  Eigen::MatrixXd q(T, model.nq());
  q.row(0) = setup.state.q.transpose();
  for (int t = 1; t < T; ++t)
    for (int i = 0; i < model.nq(); ++i) q(t, i) = q(t - 1, i) + step(rng);
  const std::vector<double> times{0.0, 0.25, 0.5, 1.0, 1.75, 2.0};
  GltfScene gltf(times);
  gltf.setTitle("door room, random motion");
  gltf.addVkcState(setup.state, q);
  gltf.addObstacles(setup.obstacles);
  gltf.addPath("base path", {{0, 0, 0.01}, {1, 0, 0.01}, {1, 1, 0.01}});
  gltf.addRegion("start region", task.start.min, task.start.max);
  std::filesystem::create_directories("gltf_output");
  gltf.write("gltf_output/door_room_random.glb");
  const detail::GlbContents g = detail::parseGlb(readBytes("gltf_output/door_room_random.glb"));
  const nlohmann::json& nodes = g.document["nodes"];

  // The root turns z up into y up; every other node is its child.
  REQUIRE(nodes[0]["rotation"].size() == 4);
  CHECK(nodes[0]["rotation"][0].get<double>() == Approx(-std::sqrt(0.5)).margin(1e-15));
  CHECK(nodes[0]["rotation"][3].get<double>() == Approx(std::sqrt(0.5)).margin(1e-15));
  CHECK(nodes[0]["children"].size() == nodes.size() - 1);
  CHECK(g.document["scenes"][0]["extras"]["vkc"]["waypoint_times"].get<std::vector<double>>() == times);

  std::set<std::string> object_links;
  for (const VkcObject& o : setup.state.objects) object_links.insert(o.links.begin(), o.links.end());
  Data data(model);
  std::set<std::string> exported;
  int animated = 0;
  for (int n = 1; n < static_cast<int>(nodes.size()); ++n) {
    const nlohmann::json& node = nodes[n];
    const std::string role = node["extras"]["vkc_role"];
    if (!node["extras"].contains("vkc_link")) {
      CHECK((role == "obstacle" || role == "path" || role == "region"));
      continue;
    }
    const std::string link = node["extras"]["vkc_link"];
    INFO("link " << link);
    CHECK(role == (object_links.count(link) ? "object" : "robot"));
    exported.insert(link);
    std::vector<float> tt;
    const std::vector<float> tr = channelValues(g, n, "translation", &tt), rot = channelValues(g, n, "rotation");
    bool moving = false;  // by forward kinematics: a link whose pose changes must be animated, and only then
    for (int t = 1; t < T; ++t) {
      forwardKinematics(model, data, q.row(t).transpose());
      const Eigen::Isometry3d p1 = data.link_poses[model.linkIndex(link)];
      forwardKinematics(model, data, q.row(0).transpose());
      moving = moving || !p1.isApprox(data.link_poses[model.linkIndex(link)], 1e-12);
    }
    CHECK(tr.empty() == !moving);
    if (!tr.empty()) {
      ++animated;
      REQUIRE(tt.size() == times.size());
      for (int t = 0; t < T; ++t) CHECK(tt[t] == static_cast<float>(times[t]));
      REQUIRE(tr.size() == 3u * T);
      REQUIRE(rot.size() == 4u * T);
    }
    for (int t = 0; t < T; ++t) {
      forwardKinematics(model, data, q.row(t).transpose());
      const Eigen::Isometry3d& fk = data.link_poses[model.linkIndex(link)];
      Eigen::Vector3d p;
      Eigen::Quaterniond r;
      if (!tr.empty()) {
        p = Eigen::Vector3d(tr[3 * t], tr[3 * t + 1], tr[3 * t + 2]);
        r = Eigen::Quaterniond(rot[4 * t + 3], rot[4 * t], rot[4 * t + 1], rot[4 * t + 2]);
      } else {  // a link that does not move: its node's fixed pose
        const std::vector<double> tj = node.value("translation", std::vector<double>{0, 0, 0});
        const std::vector<double> rj = node.value("rotation", std::vector<double>{0, 0, 0, 1});
        p = Eigen::Vector3d(tj[0], tj[1], tj[2]);
        r = Eigen::Quaterniond(rj[3], rj[0], rj[1], rj[2]);
      }
      CHECK((p - fk.translation()).norm() < 1e-6);
      CHECK((r.toRotationMatrix() - fk.linear()).norm() < 1e-6);
      if (t > 0 && !tr.empty()) {  // consecutive quaternions in one hemisphere (LINEAR turns the short way)
        const Eigen::Vector4f a(rot[4 * t - 4], rot[4 * t - 3], rot[4 * t - 2], rot[4 * t - 1]);
        CHECK(a.dot(Eigen::Vector4f(rot[4 * t], rot[4 * t + 1], rot[4 * t + 2], rot[4 * t + 3])) >= 0.0f);
      }
    }
  }
  // Every link with geometry is exported, and all but the world-fixed ones (door frame, walls' links) move.
  int with_geometry = 0;
  for (const LinkSpec& l : model.links()) {
    if (l.visual.empty() && l.collision.empty()) continue;
    ++with_geometry;
    CHECK(exported.count(l.name) == 1);
  }
  CHECK(static_cast<int>(exported.size()) == with_geometry);
  CHECK(animated >= 10);  // the robot's links and the door's panel and lever
  // Obstacles: one node each, at the obstacle's pose, with the translucent material.
  int obstacles = 0;
  for (const nlohmann::json& node : nodes)
    if (node.contains("extras") && node["extras"]["vkc_role"] == "obstacle") ++obstacles;
  CHECK(obstacles == static_cast<int>(setup.obstacles.size()));
  // Materials: one per role used, the obstacles' translucent; every mesh of a node has its role's material.
  std::map<std::string, int> material;
  for (std::size_t m = 0; m < g.document["materials"].size(); ++m) material[g.document["materials"][m]["name"]] = int(m);
  CHECK(material.size() == 5);
  CHECK(g.document["materials"][material.at("obstacle")]["alphaMode"] == "BLEND");
  CHECK_FALSE(g.document["materials"][material.at("robot")].contains("alphaMode"));
  for (const nlohmann::json& node : nodes)
    if (node.contains("mesh"))
      for (const nlohmann::json& p : g.document["meshes"][node["mesh"].get<int>()]["primitives"])
        CHECK(p["material"].get<int>() == material.at(node["extras"]["vkc_role"]));
}

TEST_CASE("glTF: primitive meshes lie on their surfaces, normals and winding agree; STL meshes are kept", "[gltf]") {
  const int segments = 24;
  SECTION("box") {
    const detail::GltfMeshData m = detail::gltfShapeMesh(Shape::box(0.2, 0.4, 0.6), Eigen::Isometry3d::Identity(), 8);
    CHECK(m.indices.size() == 36);
    checkWinding(m);
    for (const Eigen::Vector3f& p : m.positions)
      CHECK(std::abs(p.x()) == Approx(0.1f));
  }
  SECTION("sphere and capsule") {
    for (const double length : {0.0, 0.5}) {
      const Shape s = length > 0.0 ? Shape::capsule(0.3, length) : Shape::sphere(0.3);
      const detail::GltfMeshData m = detail::gltfShapeMesh(s, Eigen::Isometry3d::Identity(), segments);
      checkWinding(m);
      for (const Eigen::Vector3f& p : m.positions) {
        const double z = std::max(0.0, std::abs(p.z()) - 0.5 * length);  // distance from the cylindrical part
        CHECK(std::hypot(std::hypot(p.x(), p.y()), z) == Approx(0.3).epsilon(1e-6));
      }
    }
  }
  SECTION("cylinder, placed by an origin") {
    Eigen::Isometry3d origin = Eigen::Isometry3d::Identity();
    origin.linear() = Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitX()).toRotationMatrix();  // axis along -y
    origin.translation() << 1, 2, 3;
    const detail::GltfMeshData m = detail::gltfShapeMesh(Shape::cylinder(0.1, 0.8), origin, segments);
    checkWinding(m);
    for (const Eigen::Vector3f& p : m.positions) {
      CHECK(std::abs(p.y() - 2.0f) <= 0.4f + 1e-6f);
      CHECK(std::hypot(p.x() - 1.0f, p.z() - 3.0f) <= 0.1f + 1e-6f);
    }
  }
  SECTION("an STL mesh: its triangles as they are, flat normals") {
    const std::string stl =
        "solid t\n"
        "facet normal 0 0 -1\nouter loop\nvertex 0 0 0\nvertex 0 1 0\nvertex 1 0 0\nendloop\nendfacet\n"
        "facet normal 0 -1 0\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 0 1\nendloop\nendfacet\n"
        "facet normal -1 0 0\nouter loop\nvertex 0 0 0\nvertex 0 0 1\nvertex 0 1 0\nendloop\nendfacet\n"
        "facet normal 1 1 1\nouter loop\nvertex 1 0 0\nvertex 0 1 0\nvertex 0 0 1\nendloop\nendfacet\n"
        "endsolid t\n";
    const Shape s = Shape::fromMesh(parseStl(stl, "tetrahedron.stl"), "tetrahedron.stl");
    const detail::GltfMeshData m = detail::gltfShapeMesh(s, Eigen::Isometry3d::Identity(), segments);
    REQUIRE(m.indices.size() == 12);
    checkWinding(m);
    for (std::size_t t = 0; t < 4; ++t)
      for (int k = 0; k < 3; ++k)
        CHECK((m.positions[m.indices[3 * t + k]] - s.mesh->vertices[s.mesh->triangles[t][k]].cast<float>()).norm() == 0);
    // every shape kind in one file, for the validator
    GltfScene all(Times{0.0});
    Geometry box, cyl, sph, cap, mesh;
    box.shape = Shape::box(0.2, 0.3, 0.4);
    cyl.shape = Shape::cylinder(0.1, 0.3);
    sph.shape = Shape::sphere(0.1);
    cap.shape = Shape::capsule(0.1, 0.2);
    mesh.shape = s;
    cyl.origin.translation() << 0.5, 0, 0;
    sph.origin.translation() << 1.0, 0, 0;
    cap.origin.translation() << 1.5, 0, 0;
    mesh.origin.translation() << 2.0, 0, 0;
    all.addNode("shapes", {box, cyl, sph, cap, mesh}, GltfRole::Object, {Eigen::Isometry3d::Identity()});
    std::filesystem::create_directories("gltf_output");
    all.write("gltf_output/all_shapes.glb");
    const detail::GlbContents g = detail::parseGlb(readBytes("gltf_output/all_shapes.glb"));
    CHECK(g.document["meshes"][0]["primitives"].size() == 5);
    CHECK_FALSE(g.document.contains("animations"));  // nothing moves
    CHECK(g.document["materials"].size() == 1);       // only the materials used
  }
}

TEST_CASE("glTF: the GLB container, base64 and the replay page", "[gltf]") {
  SECTION("base64 (RFC 4648 test vectors)") {
    auto b = [](const std::string& s) { return detail::base64(std::vector<std::uint8_t>(s.begin(), s.end())); };
    CHECK(b("") == "");
    CHECK(b("f") == "Zg==");
    CHECK(b("fo") == "Zm8=");
    CHECK(b("foo") == "Zm9v");
    CHECK(b("foobar") == "Zm9vYmFy");
  }
  GltfScene gltf(Times{0.0, 1.0});
  Geometry box;
  box.shape = Shape::box(1, 1, 1);
  Eigen::Isometry3d moved = Eigen::Isometry3d::Identity();
  moved.translation() << 1, 2, 3;
  gltf.addNode("box", {box}, GltfRole::Robot, {Eigen::Isometry3d::Identity(), moved});
  const std::vector<std::uint8_t> glb = gltf.glb();
  SECTION("GLB header, chunk alignment, and the animated node") {
    REQUIRE(glb.size() % 4 == 0);
    CHECK(detail::glbGet32(glb, 0) == detail::kGlbMagic);
    CHECK(detail::glbGet32(glb, 8) == glb.size());
    const detail::GlbContents g = detail::parseGlb(glb);
    CHECK(g.document["asset"]["version"] == "2.0");
    CHECK(g.document["buffers"][0]["byteLength"].get<std::size_t>() == g.bin.size());
    const std::vector<float> tr = channelValues(g, 1, "translation");
    REQUIRE(tr.size() == 6);
    CHECK(tr[3] == 1.0f);
    CHECK(tr[5] == 3.0f);
    std::vector<std::uint8_t> truncated(glb.begin(), glb.end() - 4);
    CHECK_THROWS_WITH(detail::parseGlb(truncated), Catch::Contains("the header says"));
  }
  SECTION("replay page: the data and the escaped title replace the placeholders") {
    std::filesystem::create_directories("gltf_output");
    {
      std::ofstream f("gltf_output/template.html");
      f << "<title>@@VKC_TITLE@@</title><b>@@VKC_TITLE@@</b><script>@@VKC_GLB_BASE64@@</script>";
    }
    writeReplayHtml("gltf_output/page.html", glb, "a<b & @", "gltf_output/template.html");
    const std::vector<std::uint8_t> page = readBytes("gltf_output/page.html");
    const std::string text(page.begin(), page.end());
    CHECK(text == "<title>a&lt;b &amp; &#64;</title><b>a&lt;b &amp; &#64;</b><script>" + detail::base64(glb) +
                      "</script>");
    {
      std::ofstream f("gltf_output/no_placeholder.html");
      f << "<title>@@VKC_TITLE@@</title>";
    }
    CHECK_THROWS_WITH(writeReplayHtml("gltf_output/page2.html", glb, "t", "gltf_output/no_placeholder.html"),
                      Catch::Contains("@@VKC_GLB_BASE64@@ exactly once"));
    CHECK_THROWS_AS(writeReplayHtml("gltf_output/page2.html", glb, "t", "gltf_output/missing.html"), RuntimeError);
  }
}

TEST_CASE("glTF: bad input is refused with the item named", "[gltf]") {
  CHECK_THROWS_WITH(GltfScene(Times{}), Catch::Contains("at least one waypoint time"));
  CHECK_THROWS_WITH(GltfScene(Times{0.0, 1.0, 1.0}), Catch::Contains("waypoint time 2 = 1 is not after time 1"));
  CHECK_THROWS_WITH(GltfScene(Times{0.0, std::nan("")}), Catch::Contains("waypoint time 1 is not finite"));
  CHECK_THROWS_WITH(GltfScene::uniformTimes(0, 0.1), Catch::Contains("at least one waypoint"));
  CHECK_THROWS_WITH(GltfScene::uniformTimes(3, -0.1), Catch::Contains("seconds_per_waypoint"));
  GltfOptions coarse;
  coarse.circle_segments = 3;
  CHECK_THROWS_WITH(GltfScene(Times{0.0}, coarse), Catch::Contains("circle_segments"));

  GltfScene gltf(GltfScene::uniformTimes(5, 0.2));
  const std::vector<Eigen::Isometry3d> two(2, Eigen::Isometry3d::Identity());
  CHECK_THROWS_WITH(gltf.addNode("thing", {}, GltfRole::Object, two),
                    Catch::Contains("'thing': 2 poses, expected 1 (static) or 5"));
  const Scene scene = doorRoomScene();
  const TaskSetup setup = setupTask(scene, "open_door", sceneTask(scene, "open_door").start.nominal);
  REQUIRE(setup.ok);
  const Model& model = setup.state.model;
  CHECK_THROWS_WITH(gltf.addLinks(model, Eigen::MatrixXd::Zero(5, model.nq() - 1), GltfRole::Robot),
                    Catch::Contains("columns, expected nq"));
  CHECK_THROWS_WITH(gltf.addLinks(model, Eigen::MatrixXd::Zero(4, model.nq()), GltfRole::Robot),
                    Catch::Contains("has 4 rows, expected 1 or 5"));
  CHECK_THROWS_WITH(gltf.addLinks(model, Eigen::MatrixXd::Zero(1, model.nq()), GltfRole::Robot, {"no_such_link"}),
                    Catch::Contains("no link named 'no_such_link'"));
  CHECK_THROWS_WITH(gltf.addPath("p", {Eigen::Vector3d::Zero()}), Catch::Contains("at least 2 points"));
  CHECK_THROWS_WITH(gltf.addRegion("r", Eigen::Vector2d(1, 1), Eigen::Vector2d(0, 2)), Catch::Contains("must exceed"));
  CHECK_THROWS_WITH(fullTrajectory(model, setup.state.q, {"no_such_joint"}, Eigen::MatrixXd::Zero(3, 1)),
                    Catch::Contains("no joint named 'no_such_joint'"));
  CHECK_THROWS_WITH(fullTrajectory(model, setup.state.q, {}, Eigen::MatrixXd::Zero(3, 1)),
                    Catch::Contains("expected one per name"));
  CHECK_THROWS_WITH(writeReplayHtml("gltf_output/x.html", {}, "t", "any"), Catch::Contains("glTF data is empty"));

  // Files that cannot be written, and no template: vkc::RuntimeError naming the file or saying what to do.
  std::filesystem::create_directories("gltf_output");
  { std::ofstream("gltf_output/a_file") << "x"; }
  GltfScene one(Times{0.0});
  CHECK_THROWS_AS(one.write("gltf_output/a_file/inside.glb"), RuntimeError);
  CHECK_THROWS_WITH(one.write("gltf_output/a_file/inside.glb"), Catch::Contains("gltf_output/a_file/inside.glb"));
  ::setenv("VKC_REPLAY_TEMPLATE", "gltf_output/no_such_template.html", 1);
  CHECK(replayTemplatePath().empty());
  CHECK_THROWS_WITH(writeReplayHtml("gltf_output/x.html", one.glb(), "t"), Catch::Contains("npm ci && npm run build"));
  ::setenv("VKC_REPLAY_TEMPLATE", "gltf_output/template.html", 1);
  { std::ofstream("gltf_output/template.html") << "@@VKC_TITLE@@ @@VKC_GLB_BASE64@@"; }
  CHECK(replayTemplatePath() == "gltf_output/template.html");
  ::unsetenv("VKC_REPLAY_TEMPLATE");
}
