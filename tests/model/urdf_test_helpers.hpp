// Helpers shared by the URDF test files: a URDF document around a body, and a temporary folder.
#pragma once

#include <filesystem>
#include <fstream>
#include <random>
#include <string>

namespace vkc_test {

/// A URDF document named "r" around `body`.
inline std::string robot(const std::string& body) { return "<robot name=\"r\">" + body + "</robot>"; }

/// A temporary folder removed at the end of the test.
struct TempDir {
  std::filesystem::path path;
  TempDir() {
    std::random_device rd;
    path = std::filesystem::temp_directory_path() / ("vkc_test_urdf_" + std::to_string(rd()));
    std::filesystem::create_directories(path);
  }
  ~TempDir() { std::filesystem::remove_all(path); }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  /// Write `content` to `name` inside the folder (parent folders are created); returns its path.
  std::filesystem::path write(const std::string& name, const std::string& content) const {
    const std::filesystem::path p = path / name;
    std::filesystem::create_directories(p.parent_path());
    std::ofstream(p, std::ios::binary) << content;
    return p;
  }
};

}  // namespace vkc_test
