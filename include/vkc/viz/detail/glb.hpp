/// @file
/// @brief Internals of viz/gltf.hpp: the binary glTF container (GLB: header, JSON chunk, BIN chunk), the binary
/// buffer with its buffer views and accessors, a GLB reader (for tests and tools), and base64.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "vkc/core/exceptions.hpp"

namespace vkc {
namespace detail {

// glTF constants (glTF 2.0 specification, 3.6 and 5.x).
constexpr int kGltfFloat = 5126;         // componentType FLOAT
constexpr int kGltfUnsignedInt = 5125;   // componentType UNSIGNED_INT
constexpr int kGltfArrayBuffer = 34962;  // bufferView target: vertex attributes
constexpr int kGltfElementArrayBuffer = 34963;  // bufferView target: indices
constexpr std::uint32_t kGlbMagic = 0x46546C67;      // "glTF"
constexpr std::uint32_t kGlbChunkJson = 0x4E4F534A;  // "JSON"
constexpr std::uint32_t kGlbChunkBin = 0x004E4942;   // "BIN\0"

/// The binary buffer of a glTF file being written and the `bufferViews` / `accessors` arrays that describe it: one
/// buffer view per accessor, every view starting at a multiple of 4 bytes.
class GltfBufferBuilder {
 public:
  /// Float vectors (`dim` floats each: 1 SCALAR, 3 VEC3, 4 VEC4) as an accessor with min and max; target 0: none
  /// (animation data). Returns the accessor index.
  int addFloats(const std::vector<float>& values, int dim, int target) {
    check(dim == 1 || dim == 3 || dim == 4, "glTF buffer: float accessor of dimension ", dim, " (expected 1, 3 or 4)");
    check(!values.empty() && values.size() % static_cast<std::size_t>(dim) == 0,
          "glTF buffer: expected a non-empty multiple of ", dim, " floats, got ", values.size());
    std::vector<float> lo(dim, std::numeric_limits<float>::infinity()), hi(dim, -std::numeric_limits<float>::infinity());
    for (std::size_t i = 0; i < values.size(); ++i) {
      check(std::isfinite(values[i]), "glTF buffer: value ", i, " is not finite (", values[i], ")");
      lo[i % dim] = std::min(lo[i % dim], values[i]);
      hi[i % dim] = std::max(hi[i % dim], values[i]);
    }
    const int view = addView(values.data(), values.size() * sizeof(float), target);
    static const char* types[] = {"", "SCALAR", "", "VEC3", "VEC4"};
    accessors_.push_back({{"bufferView", view},
                          {"componentType", kGltfFloat},
                          {"count", values.size() / dim},
                          {"type", types[dim]},
                          {"min", lo},
                          {"max", hi}});
    return static_cast<int>(accessors_.size() - 1);
  }
  /// Triangle (or line) indices as an UNSIGNED_INT SCALAR accessor. Returns the accessor index.
  int addIndices(const std::vector<std::uint32_t>& indices) {
    check(!indices.empty(), "glTF buffer: expected indices, got none");
    const int view = addView(indices.data(), indices.size() * sizeof(std::uint32_t), kGltfElementArrayBuffer);
    accessors_.push_back({{"bufferView", view},
                          {"componentType", kGltfUnsignedInt},
                          {"count", indices.size()},
                          {"type", "SCALAR"},
                          {"min", {*std::min_element(indices.begin(), indices.end())}},
                          {"max", {*std::max_element(indices.begin(), indices.end())}}});
    return static_cast<int>(accessors_.size() - 1);
  }
  /// The bytes (a multiple of 4).
  const std::vector<std::uint8_t>& bytes() const { return bytes_; }
  /// The `bufferViews` array.
  const nlohmann::json& views() const { return views_; }
  /// The `accessors` array.
  const nlohmann::json& accessors() const { return accessors_; }

 private:
  int addView(const void* data, std::size_t size, int target) {
    nlohmann::json v = {{"buffer", 0}, {"byteOffset", bytes_.size()}, {"byteLength", size}};
    if (target != 0) v["target"] = target;
    const auto* p = static_cast<const std::uint8_t*>(data);
    bytes_.insert(bytes_.end(), p, p + size);
    bytes_.resize((bytes_.size() + 3) / 4 * 4, 0);
    views_.push_back(v);
    return static_cast<int>(views_.size() - 1);
  }
  std::vector<std::uint8_t> bytes_;
  nlohmann::json views_ = nlohmann::json::array();
  nlohmann::json accessors_ = nlohmann::json::array();
};

inline void glbPut32(std::vector<std::uint8_t>& out, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) out.push_back(static_cast<std::uint8_t>((v >> (8 * i)) & 0xFF));  // little endian
}

inline std::uint32_t glbGet32(const std::vector<std::uint8_t>& in, std::size_t at) {
  std::uint32_t v = 0;
  for (int i = 0; i < 4; ++i) v |= static_cast<std::uint32_t>(in[at + i]) << (8 * i);
  return v;
}

/// A GLB file from its JSON document (without `buffers`: added here) and its binary buffer (glTF 2.0, 4.4).
inline std::vector<std::uint8_t> makeGlb(nlohmann::json document, const std::vector<std::uint8_t>& bin) {
  if (!bin.empty()) document["buffers"] = nlohmann::json::array({{{"byteLength", bin.size()}}});
  std::string json = document.dump();
  json.resize((json.size() + 3) / 4 * 4, ' ');  // the JSON chunk is padded with spaces
  const std::size_t bin_padded = (bin.size() + 3) / 4 * 4;
  const std::size_t total = 12 + 8 + json.size() + (bin.empty() ? 0 : 8 + bin_padded);
  check(total <= std::numeric_limits<std::uint32_t>::max(), "glTF export: the file would be ", total,
        " bytes, more than GLB's 4 GiB limit");
  std::vector<std::uint8_t> out;
  out.reserve(total);
  glbPut32(out, kGlbMagic);
  glbPut32(out, 2);
  glbPut32(out, static_cast<std::uint32_t>(total));
  glbPut32(out, static_cast<std::uint32_t>(json.size()));
  glbPut32(out, kGlbChunkJson);
  out.insert(out.end(), json.begin(), json.end());
  if (!bin.empty()) {
    glbPut32(out, static_cast<std::uint32_t>(bin_padded));
    glbPut32(out, kGlbChunkBin);
    out.insert(out.end(), bin.begin(), bin.end());
    out.resize(total, 0);  // the BIN chunk is padded with zeros
  }
  return out;
}

/// A GLB file read back: its JSON document and its binary chunk.
struct GlbContents {
  nlohmann::json document;         ///< the JSON chunk, parsed
  std::vector<std::uint8_t> bin;   ///< the BIN chunk (empty if there is none)
};

/// Parse a GLB file (header, JSON chunk, optional BIN chunk); throws vkc::InvalidArgument naming what is wrong.
inline GlbContents parseGlb(const std::vector<std::uint8_t>& glb) {
  check(glb.size() >= 20, "GLB: ", glb.size(), " bytes, expected at least a 12-byte header and a chunk header");
  check(glbGet32(glb, 0) == kGlbMagic, "GLB: the file does not start with the magic 'glTF'");
  check(glbGet32(glb, 4) == 2, "GLB: version ", glbGet32(glb, 4), ", expected 2");
  check(glbGet32(glb, 8) == glb.size(), "GLB: the header says ", glbGet32(glb, 8), " bytes, the file has ", glb.size());
  GlbContents out;
  std::size_t at = 12;
  for (int chunk = 0; at + 8 <= glb.size(); ++chunk) {
    const std::size_t length = glbGet32(glb, at), type = glbGet32(glb, at + 4);
    check(length % 4 == 0 && at + 8 + length <= glb.size(), "GLB: chunk ", chunk, " of ", length,
          " bytes does not fit the file or is not a multiple of 4");
    const auto begin = glb.begin() + static_cast<std::ptrdiff_t>(at + 8);
    if (chunk == 0) {
      check(type == kGlbChunkJson, "GLB: the first chunk is not JSON");
      out.document = nlohmann::json::parse(begin, begin + static_cast<std::ptrdiff_t>(length), nullptr, false);
      check(!out.document.is_discarded(), "GLB: the JSON chunk is not valid JSON");
    } else if (type == kGlbChunkBin) {
      out.bin.assign(begin, begin + static_cast<std::ptrdiff_t>(length));
    }
    at += 8 + length;
  }
  check(at == glb.size(), "GLB: ", glb.size() - at, " trailing bytes after the last chunk");
  return out;
}

/// The floats of accessor `index` of a parsed GLB (FLOAT components, tightly packed views), row-major.
inline std::vector<float> glbFloats(const GlbContents& glb, int index) {
  const nlohmann::json& a = glb.document.at("accessors").at(index);
  check(a.at("componentType").get<int>() == kGltfFloat, "GLB: accessor ", index, " is not FLOAT");
  const std::string type = a.at("type").get<std::string>();
  const std::size_t dim = type == "SCALAR" ? 1 : type == "VEC2" ? 2 : type == "VEC3" ? 3 : type == "VEC4" ? 4 : 0;
  check(dim > 0, "GLB: accessor ", index, " has type ", type, ", expected SCALAR or VEC2-4");
  const nlohmann::json& v = glb.document.at("bufferViews").at(a.at("bufferView").get<int>());
  const std::size_t offset = v.value("byteOffset", 0u) + a.value("byteOffset", 0u);
  const std::size_t n = a.at("count").get<std::size_t>() * dim;
  check(!v.contains("byteStride") && offset + n * sizeof(float) <= glb.bin.size(), "GLB: accessor ", index,
        " is strided or does not fit the binary chunk");
  std::vector<float> out(n);
  std::memcpy(out.data(), glb.bin.data() + offset, n * sizeof(float));
  return out;
}

/// Base64 (RFC 4648, with padding) of some bytes.
inline std::string base64(const std::vector<std::uint8_t>& bytes) {
  static const char* table = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  for (std::size_t i = 0; i < bytes.size(); i += 3) {
    const std::uint32_t b0 = bytes[i], b1 = i + 1 < bytes.size() ? bytes[i + 1] : 0u,
                        b2 = i + 2 < bytes.size() ? bytes[i + 2] : 0u;
    const std::uint32_t triple = (b0 << 16) | (b1 << 8) | b2;
    out += table[(triple >> 18) & 63];
    out += table[(triple >> 12) & 63];
    out += i + 1 < bytes.size() ? table[(triple >> 6) & 63] : '=';
    out += i + 2 < bytes.size() ? table[triple & 63] : '=';
  }
  return out;
}

}  // namespace detail
}  // namespace vkc
