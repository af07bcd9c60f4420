/// @file
/// @brief STL mesh loading (binary and ASCII) into vkc::MeshData.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <locale>
#include <memory>
#include <sstream>
#include <string>
#include <unordered_map>

#include "vkc/core/exceptions.hpp"
#include "vkc/model/geometry.hpp"

namespace vkc {

namespace detail {

/// Why `path` cannot be read as a regular file, or "" if it can be opened; never throws (error_code overloads).
inline std::string fileProblem(const std::filesystem::path& path) {
  std::error_code ec;
  const std::filesystem::file_status st = std::filesystem::status(path, ec);
  if (ec && ec != std::errc::no_such_file_or_directory)
    return cat("file '", path.string(), "' cannot be accessed (", ec.message(), ")");
  if (!std::filesystem::exists(st)) return cat("file '", path.string(), "' does not exist");
  if (std::filesystem::is_directory(st)) return cat("'", path.string(), "' is a directory, expected a regular file");
  if (!std::filesystem::is_regular_file(st)) return cat("'", path.string(), "' is not a regular file");
  return "";
}

/// Hash of an exact vertex position (bit pattern), for merging the repeated corners of STL facets.
struct StlVertexHash {
  std::size_t operator()(const std::array<double, 3>& v) const {
    std::size_t h = 1469598103934665603ull;
    for (double d : v) {
      if (d == 0.0) d = 0.0;  // -0 and +0 are the same vertex
      std::uint64_t bits;
      std::memcpy(&bits, &d, sizeof bits);
      h = (h ^ bits) * 1099511628211ull;
    }
    return h;
  }
};

/// Collects facets, merges identical vertices, applies the scale and drops degenerate triangles.
class StlBuilder {
 public:
  StlBuilder(const std::string& name, const Eigen::Vector3d& scale)
      : name_(name), scale_(scale), mirror_((scale.array() < 0.0).count() % 2 == 1) {}  // prod() may under/overflow
  void facet(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c, std::size_t index) {
    // Check after scaling: finite coordinates times a finite scale can overflow to infinity.
    const Eigen::Vector3d sa = a.cwiseProduct(scale_), sb = b.cwiseProduct(scale_), sc = c.cwiseProduct(scale_);
    if (!(a.allFinite() && b.allFinite() && c.allFinite()))
      throw InvalidArgument(cat("STL '", name_, "': facet ", index, " has a non-finite vertex coordinate"));
    if (!(sa.allFinite() && sb.allFinite() && sc.allFinite()))
      throw InvalidArgument(cat("STL '", name_, "': facet ", index, " has a vertex coordinate that is not finite "
                                "after scaling by [", scale_.transpose(), "] (expected finite scaled coordinates)"));
    // One call per statement: the vertex numbering must not depend on the compiler's argument evaluation order.
    Eigen::Vector3i t;
    t[0] = vertex(sa);
    t[1] = vertex(sb);
    t[2] = vertex(sc);
    if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2]) return;  // degenerate (repeated corner)
    if (mirror_) std::swap(t[1], t[2]);                          // a mirroring scale flips the winding
    mesh_->triangles.push_back(t);
  }
  std::shared_ptr<MeshData> finish(std::size_t facets) {
    check(!mesh_->triangles.empty(), "STL '", name_, "': expected at least one non-degenerate triangle, got ",
          facets, " facet(s) and none usable");
    return std::move(mesh_);
  }

 private:
  int vertex(const Eigen::Vector3d& s) {  // s: already scaled
    const std::array<double, 3> key{s.x(), s.y(), s.z()};
    auto it = index_.find(key);
    if (it != index_.end()) return it->second;
    const int i = static_cast<int>(mesh_->vertices.size());
    mesh_->vertices.push_back(s);
    index_.emplace(key, i);
    return i;
  }
  std::string name_;
  Eigen::Vector3d scale_;
  bool mirror_;
  std::shared_ptr<MeshData> mesh_ = std::make_shared<MeshData>();
  std::unordered_map<std::array<double, 3>, int, StlVertexHash> index_;
};

inline float readFloatLE(const unsigned char* p) {
  std::uint32_t u = std::uint32_t(p[0]) | (std::uint32_t(p[1]) << 8) | (std::uint32_t(p[2]) << 16) |
                    (std::uint32_t(p[3]) << 24);
  float f;
  std::memcpy(&f, &u, sizeof f);
  return f;
}

inline std::shared_ptr<MeshData> parseBinaryStl(const std::string& bytes, const std::string& name,
                                                const Eigen::Vector3d& scale, std::uint32_t n) {
  StlBuilder builder(name, scale);
  const auto* base = reinterpret_cast<const unsigned char*>(bytes.data()) + 84;
  for (std::uint32_t f = 0; f < n; ++f) {
    const unsigned char* rec = base + 50 * std::size_t(f) + 12;  // skip the normal
    Eigen::Vector3d v[3];
    for (int k = 0; k < 3; ++k)
      for (int c = 0; c < 3; ++c) v[k][c] = readFloatLE(rec + 12 * k + 4 * c);
    builder.facet(v[0], v[1], v[2], f);
  }
  return builder.finish(n);
}

inline std::shared_ptr<MeshData> parseAsciiStl(const std::string& text, const std::string& name,
                                               const Eigen::Vector3d& scale) {
  std::istringstream in(text);
  in.imbue(std::locale::classic());
  StlBuilder builder(name, scale);
  std::string word;
  std::size_t facets = 0, line_vertices = 0;
  Eigen::Vector3d v[3];
  in >> word;  // "solid"; the rest of the line is the solid's name
  std::string rest;
  std::getline(in, rest);
  while (in >> word) {
    if (word == "vertex") {
      double x, y, z;
      check(static_cast<bool>(in >> x >> y >> z), "STL '", name, "' (ASCII): facet ", facets,
            ": expected three numbers after 'vertex'");
      check(line_vertices < 3, "STL '", name, "' (ASCII): facet ", facets, " has more than 3 vertices");
      v[line_vertices++] = Eigen::Vector3d(x, y, z);
    } else if (word == "endfacet") {
      check(line_vertices == 3, "STL '", name, "' (ASCII): facet ", facets, " has ", line_vertices,
            " vertices, expected 3");
      builder.facet(v[0], v[1], v[2], facets);
      ++facets;
      line_vertices = 0;
    } else if (word == "endsolid") {
      break;
    } else if (word == "facet" || word == "normal" || word == "outer" || word == "loop" || word == "endloop") {
      if (word == "normal") {
        double n;
        for (int k = 0; k < 3; ++k) in >> n;
        in.clear();
      }
    } else {
      throw InvalidArgument(detail::cat("STL '", name, "' (ASCII): unexpected token '", word.substr(0, 40),
                                        "' in facet ", facets));
    }
  }
  return builder.finish(facets);
}

}  // namespace detail

/// @brief Parse STL data (binary or ASCII, detected from the content) into a triangle mesh.
///
/// Binary files are recognised by their size (84 + 50 n bytes for the n facets announced in the header),
/// even when their header starts with "solid"; everything else must be ASCII STL starting with "solid".
/// Identical vertices are merged, the scale is applied per axis, and degenerate facets (two equal corners)
/// are dropped; a scale with an odd number of negative factors flips the winding so that it stays
/// counter-clockwise seen from outside.
/// @param bytes the file content.
/// @param name the file name or URI, used in messages.
/// @param scale per-axis scale factors (non-zero, finite).
/// @return the mesh (at least one triangle).
/// @throws vkc::InvalidArgument naming the file for a zero/non-finite scale, truncated or malformed data,
///   coordinates that are not finite (before or after scaling) or a mesh without any usable triangle.
inline std::shared_ptr<MeshData> parseStl(const std::string& bytes, const std::string& name,
                                          const Eigen::Vector3d& scale = Eigen::Vector3d::Ones()) {
  check(scale.allFinite() && (scale.array() != 0.0).all(), "STL '", name,
        "': expected a finite non-zero scale, got [", scale.transpose(), "]");
  if (bytes.size() >= 84) {
    const auto* p = reinterpret_cast<const unsigned char*>(bytes.data()) + 80;
    const std::uint32_t n = std::uint32_t(p[0]) | (std::uint32_t(p[1]) << 8) | (std::uint32_t(p[2]) << 16) |
                            (std::uint32_t(p[3]) << 24);
    if (bytes.size() == 84 + 50 * std::uint64_t(n)) return detail::parseBinaryStl(bytes, name, scale, n);
  }
  std::size_t start = bytes.find_first_not_of(" \t\r\n");
  const bool ascii = start != std::string::npos && bytes.compare(start, 5, "solid") == 0;
  if (!ascii && bytes.size() >= 84) {
    const auto* p = reinterpret_cast<const unsigned char*>(bytes.data()) + 80;
    const std::uint32_t n = std::uint32_t(p[0]) | (std::uint32_t(p[1]) << 8) | (std::uint32_t(p[2]) << 16) |
                            (std::uint32_t(p[3]) << 24);
    throw InvalidArgument(detail::cat("STL '", name, "': binary STL announces ", n, " facets (", 84 + 50 * std::uint64_t(n),
                                      " bytes) but has ", bytes.size(), " bytes (truncated or corrupt)"));
  }
  check(ascii, "STL '", name, "': not an STL file (expected binary STL of 84 + 50 n bytes or ASCII starting with "
        "'solid', got ", bytes.size(), " bytes)");
  return detail::parseAsciiStl(bytes.substr(start), name, scale);
}

/// @brief Load an STL file (binary or ASCII) into a triangle mesh.
/// @param path the file path.
/// @param scale per-axis scale factors (non-zero, finite).
/// @return the mesh, see parseStl().
/// @throws vkc::RuntimeError naming the file if it does not exist, is a directory or another non-regular file, or
///   cannot be read; vkc::InvalidArgument if its content is not valid STL.
inline std::shared_ptr<MeshData> loadStl(const std::string& path,
                                         const Eigen::Vector3d& scale = Eigen::Vector3d::Ones()) {
  const std::string problem = detail::fileProblem(std::filesystem::path(path));
  if (!problem.empty())
    throw RuntimeError(detail::cat("STL '", path, "': cannot open the file for reading: ", problem));
  std::ifstream file(path, std::ios::binary);
  if (!file) throw RuntimeError(detail::cat("STL '", path, "': cannot open the file for reading"));
  std::ostringstream content;
  content << file.rdbuf();
  if (file.bad()) throw RuntimeError(detail::cat("STL '", path, "': reading the file failed"));
  return parseStl(content.str(), path, scale);
}

}  // namespace vkc
