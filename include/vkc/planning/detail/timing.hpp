// Internal: wall-clock helpers of the planning module (elapsed time, deadlines, the time-limit exception).
#pragma once

#include <chrono>
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace vkc::detail {

/// Seconds elapsed since t0 (steady clock).
inline double secondsSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

/// No deadline: the latest representable time point.
inline std::chrono::steady_clock::time_point noDeadline() { return std::chrono::steady_clock::time_point::max(); }

/// The time point `seconds` after t0; noDeadline() for +infinity or more than a year (no overflow).
inline std::chrono::steady_clock::time_point deadlineAfter(std::chrono::steady_clock::time_point t0, double seconds) {
  if (!(seconds < 3.2e7)) return noDeadline();
  return t0 + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                  std::chrono::duration<double>(std::max(seconds, 0.0)));
}

/// Whether the steady clock has passed `deadline` (never for noDeadline(), without reading the clock).
inline bool pastDeadline(std::chrono::steady_clock::time_point deadline) {
  return deadline != noDeadline() && std::chrono::steady_clock::now() >= deadline;
}

/// Seconds left until `deadline` (+infinity for noDeadline(), negative once passed).
inline double secondsUntil(std::chrono::steady_clock::time_point deadline) {
  if (deadline == noDeadline()) return std::numeric_limits<double>::infinity();
  return std::chrono::duration<double>(deadline - std::chrono::steady_clock::now()).count();
}

/// Thrown by the planner's long loops that run inside callbacks (the optimizer's collision sampling) when the
/// planning deadline has passed; plan() turns it into PlanStatus::TimeLimit.
struct PlanningTimeLimit : std::runtime_error {
  /// @param where what was running (part of the message).
  explicit PlanningTimeLimit(const std::string& where) : std::runtime_error("time limit reached during " + where) {}
};

}  // namespace vkc::detail
