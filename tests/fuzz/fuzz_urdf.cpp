// libFuzzer target: vkc::parseUrdf() on arbitrary bytes (issue #16).
//
// Allowed outcomes: a Model that satisfies the invariants checked below, or a vkc::InvalidArgument /
// vkc::RuntimeError. Anything else - another exception escaping, a crash, a hang, a sanitizer report or a broken
// invariant (std::abort) - is a finding. Build and run with scripts/fuzz.sh.
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "vkc/io/urdf.hpp"

namespace {

void fail(const char* what) {
  std::fprintf(stderr, "fuzz_urdf: invariant broken: %s\n", what);
  std::abort();
}

void checkShape(const vkc::Shape& s) {
  switch (s.type) {
    case vkc::ShapeType::Box:
      if (!s.size.allFinite() || (s.size.array() <= 0.0).any()) fail("box size not finite and > 0");
      break;
    case vkc::ShapeType::Sphere:
    case vkc::ShapeType::Cylinder:
    case vkc::ShapeType::Capsule:
      if (!std::isfinite(s.radius) || s.radius <= 0.0) fail("radius not finite and > 0");
      break;
    case vkc::ShapeType::Mesh:
      if (!s.mesh || s.mesh->triangles.empty()) fail("mesh without triangles");
      for (const auto& v : s.mesh->vertices)
        if (!v.allFinite()) fail("mesh vertex not finite");
      break;
  }
}

void checkModel(const vkc::Model& m, const vkc::UrdfLoadReport& report, bool skipping) {
  if (m.nlinks() < 1 || m.njoints() != m.nlinks() - 1) fail("link/joint count");
  if (!skipping && !report.warnings.empty()) {
    for (const auto& w : report.warnings)
      if (w.element != "urdfdom") fail("a skip warning without a skip option");
  }
  for (int j = 0; j < m.njoints(); ++j) {
    const vkc::JointSpec& js = m.joint(j);
    const vkc::JointLimits& L = js.limits;
    if (std::isnan(L.lower) || std::isnan(L.upper) || std::isnan(L.velocity) || std::isnan(L.effort))
      fail("NaN limit");
    if (L.effort < 0.0) fail("negative effort");
    if (js.type == vkc::JointType::Fixed) continue;
    if (!js.axis.allFinite() || std::abs(js.axis.norm() - 1.0) > 1e-12) fail("movable joint axis not unit");
    if (!(L.velocity > 0.0)) fail("velocity limit not > 0");
    if (L.lower > L.upper) fail("lower > upper");
  }
  for (const vkc::LinkSpec& l : m.links()) {
    for (const auto& g : l.collision) checkShape(g.shape);
    for (const auto& g : l.visual) checkShape(g.shape);
  }
}

void run(const std::string& xml, const vkc::UrdfOptions& options) {
  vkc::UrdfLoadReport report;
  try {
    const vkc::Model m = vkc::parseUrdf(xml, options, report);
    checkModel(m, report, options.skip_malformed_geometry || options.skip_unsupported_meshes);
  } catch (const vkc::InvalidArgument&) {
  } catch (const vkc::RuntimeError&) {
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string xml(reinterpret_cast<const char*>(data), size);
  vkc::UrdfOptions strict;
  strict.use_ros_package_path = false;
  run(xml, strict);
  vkc::UrdfOptions lenient = strict;
  lenient.skip_malformed_geometry = true;
  lenient.skip_unsupported_meshes = true;
  lenient.load_visuals = size % 2 == 0;
  run(xml, lenient);
  return 0;
}
