/// @file
/// @brief The exception types vkc throws for bad input and broken resources.
#pragma once

#include <sstream>
#include <stdexcept>
#include <string>

namespace vkc {

/// @brief Thrown when an argument is malformed: a wrong size, an unknown name, a NaN, a limit out of order.
///
/// The message always names the offending item and says what was expected and what was given,
/// e.g. `joint 'door_hinge': axis has zero length (expected a non-zero 3-vector)`.
class InvalidArgument : public std::invalid_argument {
 public:
  /// @brief Construct from a complete, human-readable message.
  /// @param what the message: the offending item, what was expected, what was given.
  explicit InvalidArgument(const std::string& what) : std::invalid_argument(what) {}
};

/// @brief Thrown when an external resource fails: a file that cannot be read, a parser that rejects its input.
class RuntimeError : public std::runtime_error {
 public:
  /// @brief Construct from a complete, human-readable message.
  /// @param what the message: which resource failed and why.
  explicit RuntimeError(const std::string& what) : std::runtime_error(what) {}
};

namespace detail {

/// Concatenate anything streamable into one string (used to build exception messages).
template <typename... Args>
std::string cat(const Args&... args) {
  std::ostringstream os;
  (os << ... << args);
  return os.str();
}

}  // namespace detail

/// @brief Throw vkc::InvalidArgument with a message built from the streamed pieces unless `condition` holds.
/// @param condition the precondition that must be true.
/// @param pieces message pieces, streamed one after another (name the item, the expectation and the value).
template <typename... Args>
inline void check(bool condition, const Args&... pieces) {
  if (!condition) throw InvalidArgument(detail::cat(pieces...));
}

}  // namespace vkc
