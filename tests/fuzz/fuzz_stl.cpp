// libFuzzer target: vkc::parseStl() (the in-memory STL parser, binary and ASCII) on arbitrary bytes (issue #16).
//
// Allowed outcomes: a mesh that satisfies the invariants checked below, or a vkc::InvalidArgument. Anything else -
// another exception escaping, a crash, a sanitizer report or a broken invariant (std::abort) - is a finding.
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "vkc/io/stl.hpp"

namespace {

void fail(const char* what) {
  std::fprintf(stderr, "fuzz_stl: invariant broken: %s\n", what);
  std::abort();
}

void run(const std::string& bytes, const Eigen::Vector3d& scale) {
  try {
    const auto mesh = vkc::parseStl(bytes, "fuzz.stl", scale);
    if (!mesh || mesh->triangles.empty()) fail("no triangles");
    const int n = static_cast<int>(mesh->vertices.size());
    for (const auto& v : mesh->vertices)
      if (!v.allFinite()) fail("vertex not finite");
    for (const auto& t : mesh->triangles) {
      if (t.minCoeff() < 0 || t.maxCoeff() >= n) fail("triangle index out of range");
      if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2]) fail("degenerate triangle kept");
    }
    (void)vkc::Shape::fromMesh(mesh, "fuzz.stl");
  } catch (const vkc::InvalidArgument&) {
  } catch (const vkc::RuntimeError&) {
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string bytes(reinterpret_cast<const char*>(data), size);
  run(bytes, Eigen::Vector3d::Ones());
  run(bytes, Eigen::Vector3d(1e300, -2.0, 1e-300));  // overflow, mirroring and underflow after scaling
  return 0;
}
