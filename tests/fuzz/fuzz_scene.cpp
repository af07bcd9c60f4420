// libFuzzer target: vkc::parseScene() (the scene-file loader: JSON with comments, line tracking, every key's
// checks, the objects' URDFs loaded to check names) on arbitrary bytes.
//
// Allowed outcomes: a scene that satisfies the invariants checked below, or a vkc::InvalidArgument /
// vkc::RuntimeError. Anything else - another exception escaping, a crash, a sanitizer report or a broken
// invariant (std::abort) - is a finding.
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <set>
#include <string>

#include "vkc/scenes/scene_file.hpp"

namespace {

void fail(const char* what) {
  std::fprintf(stderr, "fuzz_scene: invariant broken: %s\n", what);
  std::abort();
}

template <typename T>
void uniqueNames(const std::vector<T>& items, const char* what) {
  std::set<std::string> seen;
  for (const T& i : items)
    if (i.name.empty() || !seen.insert(i.name).second) fail(what);
}

void check(const vkc::Scene& s) {
  if (s.name.empty()) fail("scene without a name");
  if (s.tasks.empty()) fail("scene without a task");
  if (!(s.bounds_min.array() < s.bounds_max.array()).all()) fail("floor min not below max");
  uniqueNames(s.objects, "object names empty or not unique");
  uniqueNames(s.obstacles, "obstacle names empty or not unique");
  uniqueNames(s.tasks, "task names empty or not unique");
  for (const vkc::SceneObject& o : s.objects)
    if (!o.pose.matrix().allFinite() || o.urdf.empty() || o.root_link.empty()) fail("object incomplete");
  for (const vkc::SceneTask& t : s.tasks) {
    if (t.actions.empty()) fail("task without an action");
    const vkc::StartRegion& r = t.start;
    if (!(r.min.x() <= r.nominal.x() && r.nominal.x() <= r.max.x() && r.yaw_min <= r.nominal.z() &&
          r.nominal.z() <= r.yaw_max))
      fail("nominal start outside its region");
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    check(vkc::parseScene(text, VKC_MODELS_DIR "/scenes/fuzz.json", VKC_MODELS_DIR));
  } catch (const vkc::InvalidArgument&) {
  } catch (const vkc::RuntimeError&) {
  }
  return 0;
}
