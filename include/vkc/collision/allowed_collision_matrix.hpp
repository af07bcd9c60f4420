/// @file
/// @brief AllowedCollisionMatrix: which link–link and link–obstacle pairs collision queries skip, and why.
#pragma once

#include <algorithm>
#include <cstdint>
#include <fstream>
#include <optional>
#include <sstream>
#include <string>
#include <unordered_map>
#include <vector>

#include "vkc/core/exceptions.hpp"
#include "vkc/model/model.hpp"

namespace vkc {

/// @brief Why a pair is excluded from collision checking.
enum class AllowedReason {
  Adjacent,  ///< the links are rigidly connected or joined by one joint (set automatically from the model)
  Never,     ///< the sampling pass never saw the pair in contact (see generateAllowedCollisions())
  Always,    ///< the sampling pass saw the pair in contact in (nearly) every sample
  User       ///< added by the user (e.g. a gripper and the handle it holds, a door frame and its wall)
};

/// @brief Name of an AllowedReason as written in ACM files.
/// @param reason the reason.
/// @return "adjacent", "never", "always" or "user".
inline const char* toString(AllowedReason reason) {
  switch (reason) {
    case AllowedReason::Adjacent: return "adjacent";
    case AllowedReason::Never: return "never";
    case AllowedReason::Always: return "always";
    case AllowedReason::User: return "user";
  }
  return "user";
}

/// @brief Parse an AllowedReason from its file name ("adjacent", "never", "always", "user").
/// @param text the name.
/// @return the reason.
/// @throws vkc::InvalidArgument for any other text.
inline AllowedReason allowedReasonFromString(const std::string& text) {
  if (text == "adjacent") return AllowedReason::Adjacent;
  if (text == "never") return AllowedReason::Never;
  if (text == "always") return AllowedReason::Always;
  if (text == "user") return AllowedReason::User;
  throw InvalidArgument(detail::cat("allowed-collision reason '", text,
                                    "': expected one of adjacent, never, always, user"));
}

/// @brief A symmetric table of allowed (skipped) pairs over the links of one Model and a list of named obstacles.
///
/// Links and obstacles share one name space (the CollisionScene refuses an obstacle named like a link).
/// Every pair involves at least one link: obstacle–obstacle pairs are never checked anyway.
///
/// Construction from a Model marks as `Adjacent` every pair of links that is
/// - joined by a fixed-joint-only path (the same rigid body), or
/// - joined by exactly one movable joint between their rigid bodies (parent and child, also when fixed joints
///   sit on either side of that movable joint).
///
/// Unknown names in any call throw vkc::InvalidArgument naming the offending item. Lookups by index
/// (linksAllowed(), linkObstacleAllowed()) are O(1) and are what the collision queries use.
class AllowedCollisionMatrix {
 public:
  /// @brief One allowed pair as listed by entries() and written by save().
  struct Entry {
    std::string a;         ///< first name (a link)
    std::string b;         ///< second name (a link or an obstacle)
    AllowedReason reason;  ///< why it is allowed
  };

  /// @brief An empty matrix with no links and no obstacles.
  AllowedCollisionMatrix() = default;

  /// @brief A matrix over the links of a model, with every adjacent pair already allowed.
  /// @param model the model whose link names and kinematic structure define the matrix.
  explicit AllowedCollisionMatrix(const Model& model) {
    nlinks_ = model.nlinks();
    for (int i = 0; i < nlinks_; ++i) addName(model.link(i).name);
    table_.assign(static_cast<size_t>(names_.size() * names_.size()), kNone);
    // Rigid bodies: union links joined by fixed joints.
    std::vector<int> body(nlinks_);
    for (int i = 0; i < nlinks_; ++i) {
      const int p = model.parentLink(i);
      body[i] = (p >= 0 && model.jointType(i - 1) == JointType::Fixed) ? body[p] : i;
    }
    // Parent body of each body across one movable joint.
    std::vector<int> parent_body(nlinks_, -1);
    for (int i = 1; i < nlinks_; ++i)
      if (model.jointType(i - 1) != JointType::Fixed) parent_body[body[i]] = body[model.parentLink(i)];
    for (int a = 0; a < nlinks_; ++a)
      for (int b = a + 1; b < nlinks_; ++b) {
        const int ba = body[a], bb = body[b];
        if (ba == bb || parent_body[ba] == bb || parent_body[bb] == ba) set(a, b, AllowedReason::Adjacent);
      }
  }

  /// @brief Register an obstacle name (the CollisionScene calls this for every obstacle it adds).
  /// @param name the obstacle's name, not used by a link or another obstacle.
  /// @return the obstacle's index (0-based, in order of registration).
  /// @throws vkc::InvalidArgument if the name is empty or already used.
  int addObstacle(const std::string& name) {
    check(!name.empty(), "allowed-collision matrix: obstacle name is empty");
    check(index_.count(name) == 0, "allowed-collision matrix: name '", name,
          "' is already used by a link or an obstacle (expected a unique obstacle name)");
    const size_t n_old = names_.size();
    std::vector<signed char> old = std::move(table_);
    addName(name);
    const size_t n = names_.size();
    table_.assign(n * n, kNone);
    for (size_t i = 0; i < n_old; ++i)
      for (size_t j = 0; j < n_old; ++j) table_[i * n + j] = old[i * n_old + j];
    ++revision_;
    return static_cast<int>(n - 1) - nlinks_;
  }

  /// @brief Number of links the matrix covers.
  /// @return the link count of the model it was made for.
  int nlinks() const { return nlinks_; }
  /// @brief A counter that every change of the matrix increments (allow(), disallow(), addObstacle(), read()):
  ///   callers that cache something derived from the matrix compare it to know when to rebuild.
  /// @return the number of changes so far.
  std::uint64_t revision() const { return revision_; }

  /// @brief Number of registered obstacles.
  /// @return the obstacle count.
  int nobstacles() const { return static_cast<int>(names_.size()) - nlinks_; }

  /// @brief Allow (skip) a pair, by names.
  /// @param a a link or obstacle name.
  /// @param b a link or obstacle name (at least one of a, b must be a link; a != b).
  /// @param reason why (User by default); an existing entry's reason is replaced.
  /// @throws vkc::InvalidArgument for unknown names, a pair of obstacles, or a == b.
  void allow(const std::string& a, const std::string& b, AllowedReason reason = AllowedReason::User) {
    const auto [i, j] = pairIndices(a, b, "allow");
    set(i, j, reason);
  }
  /// @brief Remove a pair from the matrix (it will be checked again), by names.
  /// @param a a link or obstacle name.
  /// @param b a link or obstacle name.
  /// @throws vkc::InvalidArgument for unknown names, a pair of obstacles, or a == b.
  void disallow(const std::string& a, const std::string& b) {
    const auto [i, j] = pairIndices(a, b, "disallow");
    table_[i * names_.size() + j] = table_[j * names_.size() + i] = kNone;
    ++revision_;
  }
  /// @brief Whether a pair is allowed (skipped), by names.
  /// @param a a link or obstacle name.
  /// @param b a link or obstacle name.
  /// @return true if the pair is in the matrix.
  /// @throws vkc::InvalidArgument for unknown names, a pair of obstacles, or a == b.
  bool isAllowed(const std::string& a, const std::string& b) const { return reason(a, b).has_value(); }
  /// @brief Why a pair is allowed, by names.
  /// @param a a link or obstacle name.
  /// @param b a link or obstacle name.
  /// @return the reason, or nothing if the pair is checked.
  /// @throws vkc::InvalidArgument for unknown names, a pair of obstacles, or a == b.
  std::optional<AllowedReason> reason(const std::string& a, const std::string& b) const {
    const auto [i, j] = pairIndices(a, b, "reason");
    const signed char v = table_[i * names_.size() + j];
    if (v == kNone) return std::nullopt;
    return static_cast<AllowedReason>(v);
  }
  /// @brief Fast lookup of a link–link pair by link indices (no range check beyond debug asserts).
  /// @param link_a a link index.
  /// @param link_b a link index.
  /// @return true if the pair is skipped.
  bool linksAllowed(int link_a, int link_b) const {
    return table_[static_cast<size_t>(link_a) * names_.size() + static_cast<size_t>(link_b)] != kNone;
  }
  /// @brief Fast lookup of a link–obstacle pair by indices.
  /// @param link a link index.
  /// @param obstacle an obstacle index (registration order).
  /// @return true if the pair is skipped.
  bool linkObstacleAllowed(int link, int obstacle) const {
    return table_[static_cast<size_t>(link) * names_.size() + static_cast<size_t>(nlinks_ + obstacle)] != kNone;
  }

  /// @brief Every allowed pair, link–link pairs first (in index order), then link–obstacle pairs.
  /// @return the entries.
  std::vector<Entry> entries() const {
    std::vector<Entry> out;
    const size_t n = names_.size();
    for (size_t i = 0; i < static_cast<size_t>(nlinks_); ++i)
      for (size_t j = i + 1; j < n; ++j) {
        const signed char v = table_[i * n + j];
        if (v != kNone) out.push_back(Entry{names_[i], names_[j], static_cast<AllowedReason>(v)});
      }
    return out;
  }

  /// @brief Write the matrix as text: one `name_a name_b reason` line per pair, `#` comments.
  /// @param os the stream.
  /// @throws vkc::InvalidArgument if a name contains white space (it could not be read back).
  void write(std::ostream& os) const {
    os << "# vkc allowed-collision matrix v1: <name_a> <name_b> <adjacent|never|always|user>\n";
    for (const Entry& e : entries()) {
      for (const std::string* s : {&e.a, &e.b})
        check(s->find_first_of(" \t\r\n") == std::string::npos, "allowed-collision matrix: name '", *s,
              "' contains white space and cannot be saved");
      os << e.a << ' ' << e.b << ' ' << toString(e.reason) << '\n';
    }
  }
  /// @brief Read pairs written by write() and add them (existing entries stay).
  /// @param is the stream.
  /// @param source how to call the stream in messages (e.g. the file path).
  /// @throws vkc::InvalidArgument naming the line for a malformed line, an unknown name or reason.
  void read(std::istream& is, const std::string& source = "stream") {
    std::string line;
    int line_no = 0;
    while (std::getline(is, line)) {
      ++line_no;
      const auto hash = line.find('#');
      if (hash != std::string::npos) line.resize(hash);
      std::istringstream ls(line);
      std::string a, b, r, extra;
      if (!(ls >> a)) continue;
      check(static_cast<bool>(ls >> b >> r) && !(ls >> extra), source, ":", line_no,
            ": expected '<name_a> <name_b> <reason>', got '", line, "'");
      try {
        allow(a, b, allowedReasonFromString(r));
      } catch (const InvalidArgument& e) {
        throw InvalidArgument(detail::cat(source, ":", line_no, ": ", e.what()));
      }
    }
  }
  /// @brief Save to a text file (see write()).
  /// @param path the file to (over)write.
  /// @throws vkc::RuntimeError if the file cannot be written.
  void save(const std::string& path) const {
    std::ofstream f(path);
    if (!f) throw RuntimeError(detail::cat("allowed-collision matrix: cannot write '", path, "'"));
    write(f);
    if (!f) throw RuntimeError(detail::cat("allowed-collision matrix: writing '", path, "' failed"));
  }
  /// @brief Load pairs from a text file written by save() and add them (register obstacles first).
  /// @param path the file.
  /// @throws vkc::RuntimeError if the file cannot be read; vkc::InvalidArgument for bad content (see read()).
  void load(const std::string& path) {
    std::ifstream f(path);
    if (!f) throw RuntimeError(detail::cat("allowed-collision matrix: cannot read '", path, "'"));
    read(f, path);
  }

 private:
  static constexpr signed char kNone = -1;

  void addName(const std::string& name) {
    index_.emplace(name, static_cast<int>(names_.size()));
    names_.push_back(name);
  }
  void set(size_t i, size_t j, AllowedReason r) {
    table_[i * names_.size() + j] = table_[j * names_.size() + i] = static_cast<signed char>(r);
    ++revision_;
  }
  int lookup(const std::string& name, const char* what) const {
    auto it = index_.find(name);
    check(it != index_.end(), "allowed-collision matrix (", what, "): unknown name '", name,
          "' (expected a link of the model or a registered obstacle)");
    return it->second;
  }
  std::pair<size_t, size_t> pairIndices(const std::string& a, const std::string& b, const char* what) const {
    const int i = lookup(a, what), j = lookup(b, what);
    check(i != j, "allowed-collision matrix (", what, "): pair '", a, "'-'", b, "' names the same item twice");
    check(i < nlinks_ || j < nlinks_, "allowed-collision matrix (", what, "): pair '", a, "'-'", b,
          "' has two obstacles (expected at least one link)");
    return {static_cast<size_t>(i), static_cast<size_t>(j)};
  }

  int nlinks_ = 0;
  std::vector<std::string> names_;
  std::unordered_map<std::string, int> index_;
  std::vector<signed char> table_;  // row-major names_.size()^2, kNone or an AllowedReason
  std::uint64_t revision_ = 0;      // see revision()
};

}  // namespace vkc
