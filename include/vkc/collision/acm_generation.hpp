/// @file
/// @brief Automatic allowed-collision pass: sample random states and allow link pairs that never or always touch.
#pragma once

#include <cmath>
#include <cstdint>
#include <random>
#include <set>
#include <vector>

#include "vkc/collision/collision_scene.hpp"

namespace vkc {

/// @brief Settings of generateAllowedCollisions().
struct AcmGenerationOptions {
  int samples = 1000;            ///< number of random states (> 0)
  std::uint32_t seed = 42;       ///< seed of the std::mt19937 sampler
  double always_fraction = 0.95; ///< a pair in contact in at least this fraction of samples is marked Always
  double contact_distance = 0.0; ///< "in contact" means signed distance < this (m)
  bool mark_never = true;        ///< mark pairs never in contact as Never
  bool mark_always = true;       ///< mark pairs (nearly) always in contact as Always
  double unbounded_range = 3.14159265358979323846; ///< joints without limits are sampled in [-r, r]
};

/// @brief What generateAllowedCollisions() added.
struct AcmGenerationReport {
  int samples = 0;                                   ///< states sampled
  std::vector<AllowedCollisionMatrix::Entry> added;  ///< pairs added, with reason Never or Always
};

/// @brief The setup-assistant pass: sample random states within the joint limits and allow the link–link pairs
///   that are never in contact (reason Never) or in contact in nearly every sample (reason Always).
///
/// Only link pairs that both carry geometry and are not already allowed are considered; link–obstacle pairs are
/// left alone (they depend on where the robot stands). Save the result with AllowedCollisionMatrix::save() and
/// reload it with load() to skip the pass next time. The scene is left at the last sample. "Never" is a
/// statistical statement: with too few samples a rarely-touching pair would be wrongly skipped.
/// @param model the model the scene was built for.
/// @param scene the scene; its allowed-collision matrix is extended.
/// @param options samples, seed and thresholds.
/// @return the pairs added.
/// @throws vkc::InvalidArgument for samples <= 0 or a fraction outside (0, 1].
inline AcmGenerationReport generateAllowedCollisions(const Model& model, CollisionScene& scene,
                                                     const AcmGenerationOptions& options = {}) {
  check(options.samples > 0, "generateAllowedCollisions: samples must be > 0, got ", options.samples);
  check(options.always_fraction > 0.0 && options.always_fraction <= 1.0,
        "generateAllowedCollisions: always_fraction must be in (0, 1], got ", options.always_fraction);
  check(scene.nlinks() == model.nlinks(), "generateAllowedCollisions: scene has ", scene.nlinks(),
        " links, model '", model.name(), "' has ", model.nlinks());
  const int n = model.nlinks();
  std::mt19937 rng(options.seed);
  std::vector<int> count(static_cast<size_t>(n) * n, 0);
  Data data(model);
  Eigen::VectorXd q(model.nq());
  std::vector<Contact> cs;
  std::set<std::pair<int, int>> seen;
  for (int s = 0; s < options.samples; ++s) {
    for (int i = 0; i < model.nq(); ++i) {
      double lo = model.lowerLimits()[i], hi = model.upperLimits()[i];
      if (!std::isfinite(lo)) lo = -options.unbounded_range;
      if (!std::isfinite(hi)) hi = options.unbounded_range;
      q[i] = std::uniform_real_distribution<double>(lo, hi)(rng);
    }
    forwardKinematics(model, data, q);
    scene.update(model, data);
    scene.selfContacts(options.contact_distance, cs);
    seen.clear();
    for (const Contact& c : cs) seen.emplace(c.link_a, c.link_b);
    for (const auto& p : seen) ++count[static_cast<size_t>(p.first) * n + p.second];
  }
  AcmGenerationReport report;
  report.samples = options.samples;
  AllowedCollisionMatrix& acm = scene.allowedCollisions();
  for (int a = 0; a < n; ++a) {
    if (!scene.hasCollisionGeometry(a)) continue;
    for (int b = a + 1; b < n; ++b) {
      if (!scene.hasCollisionGeometry(b) || acm.linksAllowed(a, b)) continue;
      const int c = count[static_cast<size_t>(a) * n + b];
      std::optional<AllowedReason> r;
      if (options.mark_never && c == 0) r = AllowedReason::Never;
      if (options.mark_always && c >= options.always_fraction * options.samples) r = AllowedReason::Always;
      if (!r) continue;
      acm.allow(model.link(a).name, model.link(b).name, *r);
      report.added.push_back({model.link(a).name, model.link(b).name, *r});
    }
  }
  return report;
}

}  // namespace vkc
