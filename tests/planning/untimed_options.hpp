// Planner options for tests: no wall-time limits, so that an outcome never depends on the machine's speed (a
// sanitizer build is ~10x slower); the SCO and QP iteration limits still bound the work.
#pragma once

#include "vkc/planning/planner.hpp"

namespace vkc::testing {

inline PlannerOptions untimedOptions() {
  PlannerOptions o;
  o.time_limit = 1e6;
  o.sco.max_time = 1e6;
  return o;
}

}  // namespace vkc::testing
