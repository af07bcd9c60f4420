/// @file
/// @brief Internals of the scene-file loader: a JSON document with the line of every value, and a cursor that
/// reads typed values from it and reports errors naming the file, the line and the key.
#pragma once

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstddef>
#include <cstdlib>
#include <initializer_list>
#include <iterator>
#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "vkc/core/exceptions.hpp"

namespace vkc {
namespace detail {

/// A character iterator over a text that publishes how far any copy of it has advanced, so that a SAX handler
/// learns where the parser is (nlohmann-json's SAX events carry no position).
class TrackingCharIterator {
 public:
  using iterator_category = std::forward_iterator_tag;
  using value_type = char;
  using difference_type = std::ptrdiff_t;
  using pointer = const char*;
  using reference = const char&;

  TrackingCharIterator() = default;
  TrackingCharIterator(const char* p, const char* begin, std::size_t* furthest)
      : p_(p), begin_(begin), furthest_(furthest) {}
  reference operator*() const { return *p_; }
  TrackingCharIterator& operator++() {
    ++p_;
    if (furthest_ != nullptr) *furthest_ = std::max(*furthest_, static_cast<std::size_t>(p_ - begin_));
    return *this;
  }
  TrackingCharIterator operator++(int) {
    TrackingCharIterator old = *this;
    ++*this;
    return old;
  }
  bool operator==(const TrackingCharIterator& o) const { return p_ == o.p_; }
  bool operator!=(const TrackingCharIterator& o) const { return p_ != o.p_; }

 private:
  const char* p_ = nullptr;
  const char* begin_ = nullptr;
  std::size_t* furthest_ = nullptr;
};

/// SAX handler recording the line of every value by its path ("objects[2].pose.xyz"; "" is the document).
class JsonLineRecorder : public nlohmann::json_sax<nlohmann::json> {
 public:
  JsonLineRecorder(const std::string& text, const std::size_t* consumed) : consumed_(consumed) {
    for (std::size_t i = 0; i < text.size(); ++i)
      if (text[i] == '\n') newlines_.push_back(i);
  }
  std::map<std::string, int> lines;  ///< path -> 1-based line

  bool null() override { return value(); }
  bool boolean(bool) override { return value(); }
  bool number_integer(number_integer_t) override { return value(); }
  bool number_unsigned(number_unsigned_t) override { return value(); }
  bool number_float(number_float_t, const string_t&) override { return value(); }
  bool string(string_t&) override { return value(); }
  bool binary(binary_t&) override { return value(); }
  bool start_object(std::size_t) override { return open(false); }
  bool start_array(std::size_t) override { return open(true); }
  bool end_object() override { return close(); }
  bool end_array() override { return close(); }
  bool key(string_t& k) override {
    stack_.back().key = k;
    lines[path()] = line();
    return true;
  }
  bool parse_error(std::size_t, const std::string&, const nlohmann::detail::exception&) override { return false; }

 private:
  struct Level {
    bool array = false;
    std::size_t index = 0;
    std::string key;
  };
  // The line of the last character the parser consumed (a number's one character of lookahead excluded).
  int line() const {
    const std::size_t last = *consumed_ == 0 ? 0 : *consumed_ - 1;
    return 1 + static_cast<int>(std::lower_bound(newlines_.begin(), newlines_.end(), last) - newlines_.begin());
  }
  std::string path() const {
    std::string p;
    for (const Level& l : stack_)
      p += l.array ? cat("[", l.index, "]") : (p.empty() ? l.key : "." + l.key);
    return p;
  }
  bool value() {
    lines[path()] = line();
    if (!stack_.empty() && stack_.back().array) ++stack_.back().index;
    return true;
  }
  bool open(bool array) {
    lines[path()] = line();
    stack_.push_back(Level{array, 0, {}});
    return true;
  }
  bool close() {
    stack_.pop_back();
    if (!stack_.empty() && stack_.back().array) ++stack_.back().index;
    return true;
  }
  const std::size_t* consumed_;
  std::vector<std::size_t> newlines_;
  std::vector<Level> stack_;
};

/// A parsed JSON file: the document and the line of every value.
struct JsonDocument {
  std::string file;               ///< the file's path, for messages
  nlohmann::json root;            ///< the document
  std::map<std::string, int> lines;  ///< value path -> 1-based line
};

/// Parse `text` (JSON; // and /* */ comments allowed) read from `file`.
/// @throws vkc::InvalidArgument naming the file, line and column of a syntax error.
inline std::shared_ptr<const JsonDocument> parseJsonDocument(const std::string& text, const std::string& file) {
  auto doc = std::make_shared<JsonDocument>();
  doc->file = file;
  try {
    doc->root = nlohmann::json::parse(text, nullptr, true, true);
  } catch (const nlohmann::json::exception& e) {  // a syntax error, or a number out of range (1e999)
    std::string what = e.what();  // "[json.exception.parse_error.101] parse error at line 3, column 5: ..."
    const std::size_t close = what.find("] ");
    if (what.rfind("[json.exception.", 0) == 0 && close != std::string::npos) what = what.substr(close + 2);
    throw InvalidArgument(cat("scene file '", file, "': not valid JSON: ", what));
  }
  std::size_t consumed = 0;
  JsonLineRecorder recorder(text, &consumed);
  const TrackingCharIterator first(text.data(), text.data(), &consumed);
  const TrackingCharIterator last(text.data() + text.size(), text.data(), nullptr);
  nlohmann::json::sax_parse(first, last, &recorder, nlohmann::json::input_format_t::json, true, true);
  doc->lines = std::move(recorder.lines);
  return doc;
}

/// A position in a JsonDocument: a value and its path. Reads typed values; every error names the file, the line
/// and the path, and says what was expected.
class JsonCursor {
 public:
  JsonCursor(std::shared_ptr<const JsonDocument> doc, const nlohmann::json* value, std::string path)
      : doc_(std::move(doc)), value_(value), path_(std::move(path)) {}

  /// The document's root.
  static JsonCursor root(const std::shared_ptr<const JsonDocument>& doc) { return {doc, &doc->root, ""}; }

  const std::string& path() const { return path_; }
  const nlohmann::json& json() const { return *value_; }

  /// Throw InvalidArgument: "scene file 'F', line L, at 'P': <message>".
  template <typename... Args>
  [[noreturn]] void fail(const Args&... message) const {
    auto it = doc_->lines.find(path_);
    const std::string where = path_.empty() ? std::string("the document") : cat("'", path_, "'");
    throw InvalidArgument(cat("scene file '", doc_->file, "'", it == doc_->lines.end() ? "" : cat(", line ", it->second),
                              ", at ", where, ": ", message...));
  }

  bool isObject() const { return value_->is_object(); }
  bool isArray() const { return value_->is_array(); }
  bool isString() const { return value_->is_string(); }
  bool isNumber() const { return value_->is_number(); }

  /// This value as an object whose keys are all among `allowed` (a typo is an error listing them).
  const JsonCursor& object(std::initializer_list<const char*> allowed) const {
    if (!value_->is_object()) fail("expected an object, got ", typeName());
    for (auto it = value_->begin(); it != value_->end(); ++it) {
      if (std::find_if(allowed.begin(), allowed.end(), [&](const char* a) { return it.key() == a; }) != allowed.end())
        continue;
      std::string list;
      for (const char* a : allowed) list += (list.empty() ? "" : ", ") + std::string(a);
      child(it.key()).fail("unknown key '", it.key(), "' (expected one of: ", list, ")");
    }
    return *this;
  }
  /// Whether this object has `key`.
  bool has(const char* key) const { return value_->is_object() && value_->contains(key); }
  /// The value of a required key.
  JsonCursor at(const char* key) const {
    if (!value_->is_object()) fail("expected an object, got ", typeName());
    if (!value_->contains(key)) fail("missing key '", key, "'");
    return child(key);
  }
  /// The elements of an array (at least `min_size`).
  std::vector<JsonCursor> elements(std::size_t min_size = 0) const {
    if (!value_->is_array()) fail("expected an array, got ", typeName());
    if (value_->size() < min_size) fail("expected at least ", min_size, " element(s), got ", value_->size());
    std::vector<JsonCursor> out;
    for (std::size_t i = 0; i < value_->size(); ++i) out.emplace_back(doc_, &(*value_)[i], cat(path_, "[", i, "]"));
    return out;
  }
  /// The entries of an object, in alphabetical key order (nlohmann::json keeps objects sorted).
  std::vector<std::pair<std::string, JsonCursor>> entries() const {
    if (!value_->is_object()) fail("expected an object, got ", typeName());
    std::vector<std::pair<std::string, JsonCursor>> out;
    for (auto it = value_->begin(); it != value_->end(); ++it) out.emplace_back(it.key(), child(it.key()));
    return out;
  }

  std::string string() const {
    if (!value_->is_string()) fail("expected a string, got ", typeName());
    return value_->get<std::string>();
  }
  /// A non-empty string.
  std::string name() const {
    std::string s = string();
    if (s.empty()) fail("expected a non-empty name");
    return s;
  }
  double number() const {
    if (!value_->is_number()) fail("expected a number, got ", typeName());
    return value_->get<double>();
  }
  bool boolean() const {
    if (!value_->is_boolean()) fail("expected true or false, got ", typeName());
    return value_->get<bool>();
  }
  int integer() const {
    if (!value_->is_number_integer()) fail("expected an integer, got ", typeName());
    const double v = value_->get<double>();
    if (v < -2147483648.0 || v > 2147483647.0) fail("expected an integer of at most 10 digits, got ", v);
    return static_cast<int>(v);
  }
  /// A number > 0.
  double positive() const {
    const double v = number();
    if (!(v > 0.0)) fail("expected a number > 0, got ", v);
    return v;
  }
  /// A number >= 0.
  double nonNegative() const {
    const double v = number();
    if (!(v >= 0.0)) fail("expected a number >= 0, got ", v);
    return v;
  }
  /// An angle in radians: a number (rad), or a string "<k>pi/<d>" (k, d optional: "pi/2", "-pi/4", "3pi/4") or
  /// "<number>deg".
  double angle() const {
    if (value_->is_number()) return value_->get<double>();
    if (!value_->is_string()) fail("expected an angle (a number in rad, or a string like \"pi/2\" or \"90deg\"), got ",
                                   typeName());
    const std::string s = value_->get<std::string>();
    double v = 0.0;
    if (!parseAngleString(s, v))
      fail("expected an angle: a number in rad, or a string like \"pi/2\", \"-3pi/4\" or \"90deg\", got \"", s, "\"");
    return v;
  }
  /// An array of exactly `n` numbers.
  std::vector<double> numbers(std::size_t n) const {
    if (!value_->is_array() || value_->size() != n) fail("expected an array of ", n, " numbers, got ", describe());
    std::vector<double> out;
    for (const JsonCursor& e : elements()) out.push_back(e.number());
    return out;
  }
  /// An array of exactly `n` angles (see angle()).
  std::vector<double> angles(std::size_t n) const {
    if (!value_->is_array() || value_->size() != n) fail("expected an array of ", n, " angles, got ", describe());
    std::vector<double> out;
    for (const JsonCursor& e : elements()) out.push_back(e.angle());
    return out;
  }

 private:
  JsonCursor child(const std::string& key) const {
    return {doc_, &(*value_)[key], path_.empty() ? key : path_ + "." + key};
  }
  std::string typeName() const {
    return value_->is_number() ? "a number" : value_->is_string() ? cat("the string \"", value_->get<std::string>(), "\"")
           : value_->is_array()  ? "an array"
           : value_->is_object() ? "an object"
           : value_->is_boolean() ? "a boolean"
                                  : "null";
  }
  std::string describe() const {
    return value_->is_array() ? cat("an array of ", value_->size(), " element(s)") : typeName();
  }
  static bool parseNumber(const std::string& s, double& v) {
    if (s.empty()) return false;
    char* end = nullptr;
    v = std::strtod(s.c_str(), &end);
    return end == s.c_str() + s.size();
  }
  static bool parseAngleString(const std::string& s, double& v) {
    constexpr double kPi = 3.141592653589793;
    if (s.size() > 3 && s.compare(s.size() - 3, 3, "deg") == 0) {
      if (!parseNumber(s.substr(0, s.size() - 3), v)) return false;
      v = v * kPi / 180.0;
      return true;
    }
    const std::size_t p = s.find("pi");
    if (p == std::string::npos) return false;
    const std::string k = s.substr(0, p), d = s.substr(p + 2);
    double kv = 1.0, dv = 1.0;
    if (k == "-") kv = -1.0;
    else if (!k.empty() && !parseNumber(k, kv)) return false;
    if (!d.empty() && (d[0] != '/' || !parseNumber(d.substr(1), dv) || dv == 0.0)) return false;
    v = kv * kPi / dv;
    return true;
  }

  std::shared_ptr<const JsonDocument> doc_;
  const nlohmann::json* value_;
  std::string path_;
};

}  // namespace detail
}  // namespace vkc
