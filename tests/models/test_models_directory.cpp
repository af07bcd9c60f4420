// Tests of vkc::modelsDirectory() / vkc::modelPath(): the lookup order (environment, compile definition, next to
// the header in a source or installed tree) and the errors naming the places tried. Also the test helpers' own
// geometry (rectangle/box overlap) against hand-worked cases.
#include <catch2/catch.hpp>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "model_geometry.hpp"
#include "vkc/scenes/catalogue.hpp"

using namespace vkc;
namespace fs = std::filesystem;

namespace {

/// Sets an environment variable for the lifetime of the object, restoring the previous value.
struct ScopedEnv {
  std::string name;
  bool had = false;
  std::string old;
  ScopedEnv(std::string n, const char* value) : name(std::move(n)) {
    if (const char* v = std::getenv(name.c_str())) {
      had = true;
      old = v;
    }
    if (value) {
      setenv(name.c_str(), value, 1);
    } else {
      unsetenv(name.c_str());
    }
  }
  ~ScopedEnv() {
    if (had) {
      setenv(name.c_str(), old.c_str(), 1);
    } else {
      unsetenv(name.c_str());
    }
  }
};

fs::path scratchDir(const std::string& leaf) {
  const fs::path p = fs::temp_directory_path() / ("vkc_test_models_" + leaf);
  fs::remove_all(p);
  fs::create_directories(p);
  return p;
}

}  // namespace

TEST_CASE("modelsDirectory uses the compile definition when the environment is silent", "[models][dir]") {
  ScopedEnv env("VKC_MODELS_DIR", nullptr);
  const std::string dir = modelsDirectory();
  CHECK(fs::equivalent(dir, VKC_MODELS_DIR));
  CHECK(fs::path(dir).is_absolute());
  CHECK(fs::is_regular_file(fs::path(dir) / "husky_ur5e.urdf"));
  CHECK(fs::is_regular_file(modelPath("objects/door.urdf")));
  CHECK_THROWS_AS(modelPath("objects/no_such.urdf"), RuntimeError);
  CHECK_THROWS_WITH(modelPath("objects/no_such.urdf"), Catch::Contains("no_such.urdf"));
}

TEST_CASE("modelsDirectory: the environment variable wins, and a wrong one is an error", "[models][dir]") {
  const fs::path fake = scratchDir("env");
  std::ofstream(fake / "husky_ur5e.urdf") << "<robot name=\"x\"><link name=\"a\"/></robot>\n";
  {
    ScopedEnv env("VKC_MODELS_DIR", fake.c_str());
    CHECK(fs::equivalent(modelsDirectory(), fake));
    CHECK_THROWS_AS(modelPath("objects/door.urdf"), RuntimeError);  // not in the fake folder
    CHECK(fs::equivalent(modelPath("objects/door.urdf", VKC_MODELS_DIR), fs::path(VKC_MODELS_DIR) / "objects/door.urdf"));
  }
  const fs::path empty = scratchDir("empty");
  {
    ScopedEnv env("VKC_MODELS_DIR", empty.c_str());
    CHECK_THROWS_AS(modelsDirectory(), RuntimeError);
    CHECK_THROWS_WITH(modelsDirectory(), Catch::Contains("VKC_MODELS_DIR") && Catch::Contains(empty.string()));
  }
  {
    ScopedEnv env("VKC_MODELS_DIR", "");  // empty means "not set"
    CHECK(fs::equivalent(modelsDirectory(), VKC_MODELS_DIR));
  }
  fs::remove_all(fake);
  fs::remove_all(empty);
}

TEST_CASE("modelsDirectory finds the models next to the header in source and installed trees", "[models][dir]") {
  // Source tree: <root>/include/vkc/scenes/catalogue.hpp -> <root>/models.
  const auto source = detail::headerRelativeModelDirs("/src/vkc/include/vkc/scenes/catalogue.hpp");
  REQUIRE(source.size() == 2);
  CHECK(source[0] == fs::path("/src/vkc/models"));
  CHECK(source[1] == fs::path("/src/vkc/share/vkc/models"));
  CHECK(detail::headerRelativeModelDirs("include/vkc/scenes/catalogue.hpp").empty());  // relative: unusable
  // This very header, seen through __FILE__, points at the repository's models folder.
  const auto here = detail::headerRelativeModelDirs(fs::path(VKC_MODELS_DIR).parent_path() / "include" / "vkc" /
                                                    "models" / "catalogue.hpp");
  CHECK(detail::isModelsDirectory(here[0]));
  // An installed tree: <prefix>/include/vkc/scenes/catalogue.hpp -> <prefix>/share/vkc/models.
  const fs::path prefix = scratchDir("prefix");
  fs::create_directories(prefix / "include/vkc/models");
  fs::create_directories(prefix / "share/vkc/models");
  std::ofstream(prefix / "share/vkc/models/husky_ur5e.urdf") << "<robot name=\"x\"/>\n";
  const auto installed = detail::headerRelativeModelDirs(prefix / "include/vkc/scenes/catalogue.hpp");
  CHECK_FALSE(detail::isModelsDirectory(installed[0]));
  CHECK(detail::isModelsDirectory(installed[1]));
  fs::remove_all(prefix);
}

TEST_CASE("test helpers: rectangle/box overlap and box depth on hand-worked cases", "[models][helpers]") {
  const Eigen::Vector2d half(0.5, 0.25);
  // Axis-aligned: touching is not overlapping, 1 cm in is.
  CHECK_FALSE(testing::rectangleOverlapsBox({0, 0}, half, 0.0, {0.5, -1}, {1.5, 1}));
  CHECK(testing::rectangleOverlapsBox({0.01, 0}, half, 0.0, {0.5, -1}, {1.5, 1}));
  // Rotated by 90 deg the long side points along y: x extent 0.25.
  CHECK_FALSE(testing::rectangleOverlapsBox({0, 0}, half, M_PI / 2, {0.3, -1}, {1.5, 1}));
  CHECK(testing::rectangleOverlapsBox({0, 0}, half, 0.0, {0.3, -1}, {1.5, 1}));
  // At 45 deg the corner (0.5, -0.25) moves to ((0.5 + 0.25) / sqrt(2), (0.5 - 0.25) / sqrt(2)) = (0.530, 0.177);
  // on the x axis itself the rectangle only reaches 0.354.
  CHECK(testing::rectangleOverlapsBox({0, 0}, half, M_PI / 4, {0.52, 0.17}, {1.0, 0.19}));
  CHECK_FALSE(testing::rectangleOverlapsBox({0, 0}, half, M_PI / 4, {0.54, 0.17}, {1.0, 0.19}));
  CHECK(testing::rectangleOverlapsBox({0, 0}, half, M_PI / 4, {0.34, -0.01}, {1.0, 0.01}));
  CHECK_FALSE(testing::rectangleOverlapsBox({0, 0}, half, M_PI / 4, {0.37, -0.01}, {1.0, 0.01}));
  // A box diagonal to a rotated rectangle's corner region: separated along the rectangle's own axis.
  CHECK_FALSE(testing::rectangleOverlapsBox({0, 0}, half, M_PI / 4, {0.45, 0.45}, {0.6, 0.6}));
  const Eigen::AlignedBox3d a(Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(1, 1, 1));
  const Eigen::AlignedBox3d b(Eigen::Vector3d(0.9, 0.5, -1), Eigen::Vector3d(2, 2, 2));
  CHECK(testing::overlapDepth(a, b) == Approx(0.1));
  // Cylinder along x (rpy (0, pi/2, 0)): box half sizes (length / 2, r, r).
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitY()).toRotationMatrix();
  const Eigen::AlignedBox3d c = testing::worldAabb(Shape::cylinder(0.1, 1.0), T);
  CHECK((c.max() - Eigen::Vector3d(0.5, 0.1, 0.1)).norm() < 1e-12);
}
