/// @file
/// @brief Trajectories as CSV: a header of joint names, one waypoint per line; writer and reader.
///
/// Format (RFC 4180 with `\n` line ends): the header `step,<name_1>,...,<name_n>`, then one line
/// `t,q_1,...,q_n` per waypoint with t = 0, 1, 2, ... A name that contains a comma or a double quote is written
/// quoted (`"a,b"`, inner quotes doubled: `"say ""hi"""`); a name with a line break (`\n` or `\r`) is refused.
/// Values must be finite. By default every value is written in the shortest form that reads back to the same
/// double (std::to_chars), so writeTrajectoryCsv() followed by readTrajectoryCsv() is bit-identical; the text does
/// not depend on the C++ locale. readTrajectoryCsv() / parseTrajectoryCsv() are the exact inverse, as strict as
/// the writer.
#pragma once

#include <Eigen/Core>

#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>
#include <system_error>
#include <vector>

#include "vkc/core/exceptions.hpp"

namespace vkc {

/// @brief A trajectory read from CSV: the column names and the waypoints.
struct TrajectoryCsv {
  std::vector<std::string> names;  ///< column names (the header without its leading `step`), size n.
  Eigen::MatrixXd trajectory;      ///< T x n waypoints, row t = step t.
};

namespace detail {

/// A header field as RFC 4180 text: quoted (inner quotes doubled) when it contains a comma or a quote.
inline std::string csvField(const std::string& field) {
  if (field.find_first_of(",\"") == std::string::npos) return field;
  std::string out = "\"";
  for (const char c : field) {
    if (c == '"') out += '"';
    out += c;
  }
  return out + '"';
}

/// A double as text: shortest round-trip form (precision 0) or `precision` significant digits; locale-free.
inline void csvAppendNumber(std::string& out, double v, int precision) {
  char buf[64];
  const std::to_chars_result r = precision == 0 ? std::to_chars(buf, buf + sizeof(buf), v)
                                                : std::to_chars(buf, buf + sizeof(buf), v, std::chars_format::general,
                                                                precision);
  out.append(buf, r.ptr);
}

/// Split one CSV line into fields (RFC 4180 quoting). Returns an empty string, or what is wrong and the 1-based
/// column where it is.
inline std::string csvSplit(const std::string& line, std::vector<std::string>& fields) {
  fields.assign(1, std::string());
  bool quoted = false, was_quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted) {
      if (c != '"') fields.back() += c;
      else if (i + 1 < line.size() && line[i + 1] == '"') fields.back() += '"', ++i;
      else quoted = false;
    } else if (c == ',') {
      fields.emplace_back();
      was_quoted = false;
    } else if (c == '"' && fields.back().empty() && !was_quoted) {
      quoted = was_quoted = true;
    } else if (was_quoted || c == '"') {
      return cat("column ", fields.size(), ": a quote inside an unquoted field or text after a closing quote");
    } else {
      fields.back() += c;
    }
  }
  if (quoted) return cat("column ", fields.size(), ": quoted field not closed before the end of the line");
  return {};
}

/// Parse a whole field as a finite double (std::from_chars: no spaces, no leading '+').
inline bool csvParseNumber(const std::string& field, double& value) {
  const char* end = field.data() + field.size();
  const std::from_chars_result r = std::from_chars(field.data(), end, value);
  return r.ec == std::errc() && r.ptr == end && !field.empty() && std::isfinite(value);
}

/// The lines of a text ('\n' separated, a trailing '\r' removed, no final empty line).
inline std::vector<std::string> csvLines(const std::string& text) {
  std::vector<std::string> lines;
  std::size_t start = 0;
  while (start < text.size()) {
    std::size_t end = text.find('\n', start);
    if (end == std::string::npos) end = text.size();
    std::string line = text.substr(start, end - start);
    if (!line.empty() && line.back() == '\r') line.pop_back();
    lines.push_back(std::move(line));
    start = end + 1;
  }
  return lines;
}

/// Parse one data line (1-based line number `ln`, step `t`) into row t of M.
inline void csvParseRow(const std::string& source, std::size_t ln, const std::string& line,
                        const std::vector<std::string>& names, Eigen::Index t, Eigen::MatrixXd& M) {
  std::vector<std::string> f;
  if (std::string bad = csvSplit(line, f); !bad.empty()) throw InvalidArgument(cat(source, ":", ln, ": ", bad));
  check(f.size() == names.size() + 1, source, ":", ln, ": expected ", names.size() + 1,
        " fields (as many as the header), got ", f.size());
  const char* end = f[0].data() + f[0].size();
  long long step = -1;
  const std::from_chars_result r = std::from_chars(f[0].data(), end, step);
  check(r.ec == std::errc() && r.ptr == end && step == t, source, ":", ln, ", column 1 (step): expected ", t,
        ", got '", f[0], "'");
  for (std::size_t j = 0; j < names.size(); ++j) {
    double v = 0.0;
    check(csvParseNumber(f[j + 1], v), source, ":", ln, ", column ", j + 2, " ('", names[j],
          "'): expected a finite number, got '", f[j + 1], "'");
    M(t, static_cast<Eigen::Index>(j)) = v;
  }
}

}  // namespace detail

/// @brief A trajectory as CSV text: header `step,<name_1>,...,<name_n>`, then `t,q_1,...,q_n` per waypoint.
///
/// Names containing a comma or a double quote are quoted per RFC 4180; see the file comment for the format.
/// @param names the column names (size n); none may contain a line break.
/// @param trajectory T x n trajectory, every entry finite.
/// @param precision 0 (default): the shortest text that reads back to the same double (bit-identical round
///   trip); 1..17: that many significant digits (17 also round-trips).
/// @return the CSV text.
/// @throws vkc::InvalidArgument if the name count differs from the column count, a name contains a line break
///   (naming the column), an entry is NaN or infinite (naming the row and the column), or precision is outside
///   [0, 17].
inline std::string trajectoryCsv(const std::vector<std::string>& names, const Eigen::MatrixXd& trajectory,
                                 int precision = 0) {
  check(static_cast<Eigen::Index>(names.size()) == trajectory.cols(), "trajectoryCsv: ", names.size(),
        " names for ", trajectory.cols(), " columns");
  check(precision >= 0 && precision <= 17, "trajectoryCsv: precision: expected 0 (shortest round trip) or 1..17, got ",
        precision);
  std::string out = "step";
  for (std::size_t j = 0; j < names.size(); ++j) {
    check(names[j].find_first_of("\r\n") == std::string::npos, "trajectoryCsv: column ", j + 2, " name '",
          names[j], "': contains a line break (not allowed in a CSV header)");
    out += ',';
    out += detail::csvField(names[j]);
  }
  out += '\n';
  for (Eigen::Index t = 0; t < trajectory.rows(); ++t) {
    out += std::to_string(t);
    for (Eigen::Index j = 0; j < trajectory.cols(); ++j) {
      const double v = trajectory(t, j);
      check(std::isfinite(v), "trajectoryCsv: row ", t, " (step ", t, "), column ", j + 2, " ('",
            names[static_cast<std::size_t>(j)], "'): expected a finite value, got ", v);
      out += ',';
      detail::csvAppendNumber(out, v, precision);
    }
    out += '\n';
  }
  return out;
}

/// @brief Write trajectoryCsv() to a file (parent folders are created).
/// @param path the file.
/// @param names the column names.
/// @param trajectory T x n trajectory.
/// @param precision as trajectoryCsv() (0: shortest round-trip text).
/// @throws vkc::RuntimeError if a parent folder cannot be created (e.g. a path component is a file) or the file
///   cannot be written; vkc::InvalidArgument as trajectoryCsv().
inline void writeTrajectoryCsv(const std::string& path, const std::vector<std::string>& names,
                               const Eigen::MatrixXd& trajectory, int precision = 0) {
  const std::string text = trajectoryCsv(names, trajectory, precision);
  const std::filesystem::path p(path);
  if (p.has_parent_path()) {
    std::error_code ec;
    std::filesystem::create_directories(p.parent_path(), ec);
    if (ec)
      throw RuntimeError(detail::cat("writeTrajectoryCsv: cannot create the folder '", p.parent_path().string(),
                                     "' for '", path, "': ", ec.message()));
  }
  std::ofstream f(path, std::ios::binary);
  if (!f) throw RuntimeError("writeTrajectoryCsv: cannot open '" + path + "' for writing");
  f << text;
  f.flush();
  if (!f) throw RuntimeError("writeTrajectoryCsv: writing '" + path + "' failed");
}

/// @brief Parse trajectory CSV text (the inverse of trajectoryCsv()).
///
/// Strict: the header's first field must be `step`; every line has as many fields as the header; the step column
/// counts 0, 1, 2, ...; every value parses completely as a finite double; no empty lines (a final line break is
/// optional; `\r\n` line ends are accepted). Quoted header fields follow RFC 4180.
/// @param text the CSV text.
/// @param source name of the text used in messages (a file name).
/// @return the names and the T x n trajectory (T = 0 for a header without rows).
/// @throws vkc::InvalidArgument naming the source, the 1-based line and, for a field, the 1-based column and its
///   name: missing or wrong header, a ragged line, a wrong step, a value that is not a finite number.
inline TrajectoryCsv parseTrajectoryCsv(const std::string& text, const std::string& source = "<csv text>") {
  const std::vector<std::string> lines = detail::csvLines(text);
  check(!lines.empty(), source, ": empty, expected a header line starting with 'step'");
  std::vector<std::string> header;
  if (std::string bad = detail::csvSplit(lines[0], header); !bad.empty())
    throw InvalidArgument(detail::cat(source, ":1: header: ", bad));
  check(header[0] == "step", source, ":1, column 1: expected the header to start with 'step', got '", header[0],
        "'");
  TrajectoryCsv out;
  out.names.assign(header.begin() + 1, header.end());
  const Eigen::Index T = static_cast<Eigen::Index>(lines.size()) - 1;
  out.trajectory.resize(T, static_cast<Eigen::Index>(out.names.size()));
  for (Eigen::Index t = 0; t < T; ++t) {
    const std::size_t ln = static_cast<std::size_t>(t) + 2;
    const std::string& line = lines[static_cast<std::size_t>(t) + 1];
    check(!line.empty(), source, ":", ln, ": empty line, expected step ", t);
    detail::csvParseRow(source, ln, line, out.names, t, out.trajectory);
  }
  return out;
}

/// @brief Read a trajectory CSV file written by writeTrajectoryCsv() (see parseTrajectoryCsv() for the rules).
/// @param path the file.
/// @return the names and the T x n trajectory; bit-identical to what was written with the default precision.
/// @throws vkc::RuntimeError if the file cannot be opened or read; vkc::InvalidArgument naming the file, line and
///   column for malformed content.
inline TrajectoryCsv readTrajectoryCsv(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec))
    throw RuntimeError("readTrajectoryCsv: '" + path + "' is a folder, expected a CSV file");
  std::ifstream f(path, std::ios::binary);
  if (!f) throw RuntimeError("readTrajectoryCsv: cannot open '" + path + "' for reading");
  std::string text((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  if (f.bad()) throw RuntimeError("readTrajectoryCsv: reading '" + path + "' failed");
  return parseTrajectoryCsv(text, path);
}

}  // namespace vkc
